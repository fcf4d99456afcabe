//! Speed of the observables on N = 10⁶ disks at ρ* = 0.25 (a benchmark, not a test).
//!
//! ```text
//! cargo run --release --example bench_metrics            # N = 1e6
//! cargo run --release --example bench_metrics -- 90000   # another N
//! ```
//! The configuration: `Scene::lattice(N, 0.25).seed(1)` thermalised for one
//! elastic collision per particle, then run for one more, so the disks are a
//! disordered fluid (no lattice left in the cell occupancy). Each metric runs 3
//! times on one core; the table shows the median wall time and the result.

use granular::observe::{self, sim::Snapshot, CentralDisk, MonteCarlo};
use granular::{Scene, Simulation};
use std::time::Instant;

fn median<T>(mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..3 {
        let t = Instant::now();
        let r = f();
        times.push(t.elapsed().as_secs_f64());
        last = Some(r);
    }
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (times[1], last.unwrap())
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("N"))
        .unwrap_or(1_000_000);
    let t = Instant::now();
    let mut sim = Simulation::new(&Scene::lattice(n, 0.25).seed(1).thermalise(1.0)).unwrap();
    assert_eq!(
        sim.advance_collisions(n as u64 / 2),
        granular::Outcome::Reached
    );
    let snap = Snapshot::of(&sim);
    let disks = snap.disks().unwrap();
    let sigma = snap.diameters[0];
    println!(
        "N = {n}, rho* = 0.25, sigma = {sigma:.3e}; configuration built in {:.1} s\n",
        t.elapsed().as_secs_f64()
    );
    println!("{:<44} {:>10}  result", "metric", "median s");
    let row = |name: &str, secs: f64, result: String| {
        println!("{name:<44} {secs:>10.3}  {result}");
    };

    let (s, c) = median(|| observe::clusters(&disks, observe::DEFAULT_GAP).unwrap());
    row(
        "clusters (s = 0.1)",
        s,
        format!(
            "n_c = {}, largest {}, M_2 = {:.3}, bonds/disk {:.3}",
            c.count(),
            c.largest().1,
            c.moment(2),
            c.bonds as f64 / n as f64
        ),
    );
    for alpha in [4.0, 10.0] {
        let (s, h) =
            median(|| observe::neighbourhood(&disks, alpha, CentralDisk::Counted).unwrap());
        row(
            &format!("neighbourhood histogram (alpha = {alpha})"),
            s,
            format!("mean density {:.4}", h.mean_density()),
        );
    }
    for sb in [1.0, 4.0] {
        let (s, p) = median(|| observe::anti_percolation(&disks, sb * sigma).unwrap());
        row(
            &format!("exact P(sigma_B = {sb} sigma)"),
            s,
            format!("P = {p:.6e}"),
        );
    }
    let (s, g) = median(|| observe::radial_distribution(&disks, 0.0, 5.0 * sigma, 250).unwrap());
    let gc = g.contact_value(sigma, 0.2 * sigma).unwrap_or(f64::NAN);
    row(
        "g(r), r < 5 sigma, 250 bins",
        s,
        format!("g(sigma+) = {gc:.3}"),
    );
    let sizes = observe::paper_bullet_sizes(sigma).unwrap();
    let (s, mc) =
        median(|| observe::anti_percolation_mc(&disks, &sizes, MonteCarlo::default()).unwrap());
    row(
        "MC P, 10^4 bullets x 40 sizes (0.2..8 sigma)",
        s,
        format!("P(sigma) = {:.4} +- {:.4}", mc[4].p, mc[4].std_error),
    );
    let k_max = 20.0 * 2.0 * std::f64::consts::PI / snap.box_size[0];
    let (s, sk) = median(|| observe::structure_factor(&disks, k_max).unwrap());
    row(
        &format!("S(k), {} wave vectors |k| <= 20 (2 pi / L)", sk.len()),
        s,
        format!("S(k_min) = {:.3}", sk[0].s),
    );
    let (s, v) = median(|| observe::VelocityStats::of(&snap.velocities).unwrap());
    row("velocity a2", s, format!("a2 = {:+.4}", v.a2()));
    let (s, _) = median(|| Snapshot::of(&sim));
    row("Snapshot::of (copy of the state)", s, String::new());
}
