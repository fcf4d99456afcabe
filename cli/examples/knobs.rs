//! The speed/accuracy frontier of every knob that trades one for the other.
//!
//! ```text
//! cargo run --release -p granular-cli --example knobs [-- quick] [-- out=DIR]
//! ```
//! (about 2 minutes; `quick` under 1.) Prints one table per knob and writes
//! `DIR/knobs.csv` and `DIR/knobs.png` (default `target/knobs`): one row per setting
//! with its cost (wall seconds of the measured task) and its error against the most
//! accurate setting; the plot shows each knob's settings in the cost/error plane.
//! Knobs: the precision of the state (f32 / f64 / double-double), the TC model's
//! t_c in a clustering run, Monte Carlo bullets against the exact anti-percolation
//! function, the sampling interval of the time series, and the cell size.

use granular::observe::{self, sim as measure, MonteCarlo};
use granular::{EngineOptions, Outcome, Precision, Restitution, Scene, Simulation};
use granular_cli::plot::chart::{render, Axis, Panel, Series, Style};
use std::fmt::Write as _;
use std::time::Instant;

/// One measured setting of a knob.
struct Row {
    knob: &'static str,
    setting: String,
    /// What the row costs (seconds of wall time, or another stated unit).
    cost: f64,
    cost_unit: &'static str,
    /// Its error against the reference setting (stated unit).
    error: f64,
    error_unit: &'static str,
    /// Further measured quantities, printed and written as `name=value`.
    extra: Vec<(&'static str, f64)>,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "quick");
    let out = args
        .iter()
        .find_map(|a| a.strip_prefix("out="))
        .unwrap_or("target/knobs")
        .to_string();
    let size = if quick { Size::Quick } else { Size::Full };
    let mut rows = Vec::new();
    rows.extend(precision(size));
    rows.extend(tc_model(size));
    rows.extend(monte_carlo(size));
    rows.extend(sampling(size));
    rows.extend(cell_size(size));
    std::fs::create_dir_all(&out).expect("output directory");
    let path = format!("{out}/knobs.csv");
    std::fs::write(&path, csv(&rows)).expect("write knobs.csv");
    let png = format!("{out}/knobs.png");
    plot(&rows, std::path::Path::new(&png)).expect("write knobs.png");
    println!("wrote {path} and {png}");
}

/// One panel per knob: each setting a point in the (cost, error) plane, log-log.
/// Settings with no error (the references) cannot sit on a log axis and are named
/// in the title instead. The cell-size panel plots its two costs, memory and time.
fn plot(rows: &[Row], path: &std::path::Path) -> Result<(), String> {
    let mut knobs: Vec<&str> = Vec::new();
    for r in rows {
        if !knobs.contains(&r.knob) {
            knobs.push(r.knob);
        }
    }
    let mut panels = Vec::new();
    for knob in knobs {
        let of: Vec<&Row> = rows.iter().filter(|r| r.knob == knob).collect();
        let cells = knob.starts_with("cell size");
        let reference: Vec<&str> = of
            .iter()
            .filter(|r| !cells && r.error.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater))
            .map(|r| r.setting.as_str())
            .collect();
        let title = if reference.is_empty() {
            knob.to_string()
        } else {
            format!("{knob}; reference: {}", reference.join(", "))
        };
        let mut p = if cells {
            Panel::new(title, "bytes per disk", "seconds per collision")
        } else {
            Panel::new(
                title,
                format!("cost: {}", of[0].cost_unit),
                format!("error: {}", of[0].error_unit),
            )
        };
        for (k, r) in of.iter().enumerate() {
            let point = if cells {
                let bytes = r
                    .extra
                    .iter()
                    .find(|e| e.0 == "bytes_per_disk")
                    .map(|e| e.1);
                bytes.map(|b| (b, r.cost))
            } else {
                (r.error > 0.0 && r.cost > 0.0).then_some((r.cost, r.error))
            };
            if let Some(pt) = point {
                p.series
                    .push(Series::new(r.setting.clone(), vec![pt], Style::Markers, k));
            }
        }
        // Logarithmic only where the values span more than a decade or so.
        let spread = |f: fn(&(f64, f64)) -> f64| {
            let v: Vec<f64> = p
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(f))
                .collect();
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, 0.0f64), |a, &x| (a.0.min(x), a.1.max(x)));
            hi / lo
        };
        p.x_axis = if spread(|q| q.0) > 20.0 {
            Axis::Log
        } else {
            Axis::Linear
        };
        p.y_axis = if spread(|q| q.1) > 20.0 {
            Axis::Log
        } else {
            Axis::Linear
        };
        p.legend = p.emptiest_corner();
        panels.push(p);
    }
    // The precision's second trade: how long a trajectory stays within 1e-6 σ of
    // the double-double reference.
    let mut h = Panel::new(
        "precision: horizon within 1e-6 sigma of double-double",
        "cost: s per collision (N=9e4)",
        "collisions per particle",
    );
    for (k, r) in rows.iter().filter(|r| r.knob == "precision").enumerate() {
        let horizon = r.extra.iter().find(|e| e.0 == "horizon_coll_per_particle");
        if let Some(&(_, c)) = horizon.filter(|e| e.1.is_finite()) {
            h.series.push(Series::new(
                r.setting.clone(),
                vec![(r.cost, c)],
                Style::Markers,
                k,
            ));
        }
    }
    h.legend = h.emptiest_corner();
    panels.insert(1, h);
    render(path, &panels, 2, 900, 620)
}

#[derive(Clone, Copy, PartialEq)]
enum Size {
    Quick,
    Full,
}

fn print(rows: &[Row]) {
    let r0 = &rows[0];
    println!(
        "\n== {} ==\n{:>22} {:>12} {:>14}  extra",
        r0.knob,
        "setting",
        format!("cost [{}]", r0.cost_unit),
        format!("error [{}]", r0.error_unit)
    );
    for r in rows {
        let extra: Vec<String> = r
            .extra
            .iter()
            .map(|(k, v)| format!("{k}={v:.4e}"))
            .collect();
        println!(
            "{:>22} {:>12.4e} {:>14.3e}  {}",
            r.setting,
            r.cost,
            r.error,
            extra.join(" ")
        );
    }
}

fn csv(rows: &[Row]) -> String {
    let mut s = String::from("knob,setting,cost,cost_unit,error,error_unit,extra\n");
    for r in rows {
        let extra: Vec<String> = r.extra.iter().map(|(k, v)| format!("{k}={v:e}")).collect();
        writeln!(
            s,
            "{},{},{:e},{},{:e},{},{}",
            r.knob,
            r.setting,
            r.cost,
            r.cost_unit,
            r.error,
            r.error_unit,
            extra.join(";")
        )
        .unwrap();
    }
    s
}

fn name(p: Precision) -> &'static str {
    match p {
        Precision::F32 => "f32",
        Precision::F64 => "f64",
        Precision::DoubleDouble => "double-double",
    }
}

/// Median of three timings of `f`, which returns its own measured seconds.
fn median3(mut f: impl FnMut() -> f64) -> f64 {
    let mut t = [f(), f(), f()];
    t.sort_by(f64::total_cmp);
    t[1]
}

/// Largest distance between the same disk in two simulations, in diameters.
fn max_separation(a: &Simulation, b: &Simulation) -> f64 {
    let sigma = a.diameters()[0];
    let [lx, ly] = a.box_size();
    let image = |d: f64, l: f64| d - l * (d / l).round();
    a.positions()
        .iter()
        .zip(b.positions())
        .map(|(p, q)| {
            let (dx, dy) = (image(p[0] - q[0], lx), image(p[1] - q[1], ly));
            (dx * dx + dy * dy).sqrt() / sigma
        })
        .fold(0.0, f64::max)
}

/// Closest pair over contact distance, through a cell sweep (O(N)).
fn closest_pair_ratio(s: &Simulation) -> f64 {
    let p = s.positions();
    let sigma = s.diameters()[0];
    let [l, _] = s.box_size();
    let m = ((l / sigma).floor() as usize).clamp(1, 4096);
    let w = l / m as f64;
    let mut cells = vec![Vec::new(); m * m];
    for (i, q) in p.iter().enumerate() {
        let (cx, cy) = (
            ((q[0] / w) as usize).min(m - 1),
            ((q[1] / w) as usize).min(m - 1),
        );
        cells[cy * m + cx].push(i);
    }
    let image = |d: f64| d - l * (d / l).round();
    let mut best = f64::INFINITY;
    for cy in 0..m {
        for cx in 0..m {
            for &i in &cells[cy * m + cx] {
                for oy in [m - 1, 0, 1] {
                    for ox in [m - 1, 0, 1] {
                        for &j in &cells[((cy + oy) % m) * m + (cx + ox) % m] {
                            if j > i {
                                let dx = image(p[i][0] - p[j][0]);
                                let dy = image(p[i][1] - p[j][1]);
                                best = best.min((dx * dx + dy * dy).sqrt() / sigma);
                            }
                        }
                    }
                }
            }
        }
    }
    best
}

// ---- precision ---------------------------------------------------------------------

fn precision(size: Size) -> Vec<Row> {
    let all = [Precision::F32, Precision::F64, Precision::DoubleDouble];
    // Speed: elastic, N = 9e4, the paper's density.
    let speed_collisions: u64 = if size == Size::Quick {
        300_000
    } else {
        2_000_000
    };
    let mut speed = Vec::new();
    for p in all {
        let scene = Scene::lattice(90_000, 0.25)
            .seed(3)
            .thermalise(2.0)
            .precision(p);
        let rate = median3(|| {
            let mut s = Simulation::new(&scene).expect("valid scene");
            let t0 = Instant::now();
            assert_eq!(s.advance_collisions(speed_collisions), Outcome::Reached);
            speed_collisions as f64 / t0.elapsed().as_secs_f64()
        });
        let bytes = Simulation::new(&scene).unwrap().heap_bytes() as f64 / 90_000.0;
        speed.push((rate, bytes));
    }
    // Energy drift per 10⁶ elastic collisions at N = 10⁴.
    let drift_collisions: u64 = if size == Size::Quick {
        200_000
    } else {
        1_000_000
    };
    let drift: Vec<f64> = all
        .iter()
        .map(|&p| {
            let mut s = Simulation::new(
                &Scene::lattice(10_000, 0.25)
                    .seed(4)
                    .thermalise(2.0)
                    .precision(p),
            )
            .expect("valid scene");
            assert_eq!(s.advance_collisions(drift_collisions), Outcome::Reached);
            (s.kinetic_energy() - s.initial_energy()).abs() / s.initial_energy()
        })
        .collect();
    // Horizon: collisions per particle until some disk is 1e-6 σ away from where the
    // double-double reference has it; the separation's growth rate per collision
    // time is the largest Lyapunov exponent in units of the collision frequency.
    let n = 10_000;
    let scene = |p| Scene::lattice(n, 0.25).seed(6).thermalise(2.0).precision(p);
    let mut reference = Simulation::new(&scene(Precision::DoubleDouble)).unwrap();
    let mut runs = [
        Simulation::new(&scene(Precision::F32)).unwrap(),
        Simulation::new(&scene(Precision::F64)).unwrap(),
    ];
    let mut series: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
    let dt = 0.25 / collision_frequency(&reference);
    let steps = if size == Size::Quick { 60 } else { 120 };
    for k in 0..=steps {
        let t = k as f64 * dt;
        assert_eq!(reference.advance_to(t).unwrap(), Outcome::Reached);
        for (s, out) in runs.iter_mut().zip(series.iter_mut()) {
            assert_eq!(s.advance_to(t).unwrap(), Outcome::Reached);
            out.push((
                measure::collisions_per_particle(&reference),
                max_separation(s, &reference),
            ));
        }
    }
    // 0 when the rounded start itself is already 1e-6 σ off (f32).
    let horizon = |s: &[(f64, f64)]| {
        s.iter()
            .find(|&&(_, d)| d > 1e-6)
            .map(|&(c, _)| c)
            .unwrap_or(f64::NAN)
    };
    let growth = |s: &[(f64, f64)]| {
        // Least-squares slope of ln(separation) in the exponential regime.
        let pts: Vec<(f64, f64)> = s
            .iter()
            .filter(|&&(_, d)| d > 1e-13 && d < 1e-2)
            .map(|&(c, d)| (c, d.ln()))
            .collect();
        slope(&pts)
    };
    // Smallest E/E0 a cooling run reaches before the order of events breaks down
    // (a stall, an overlap beyond 1e-4 σ, or the collision budget).
    let cool: Vec<(f64, String, f64, f64)> = all.iter().map(|&p| cooling_floor(p, size)).collect();
    let mut rows = Vec::new();
    for (k, &p) in all.iter().enumerate() {
        let (h, g) = match p {
            Precision::DoubleDouble => (f64::INFINITY, f64::NAN),
            _ => (horizon(&series[k]), growth(&series[k])),
        };
        rows.push(Row {
            knob: "precision",
            setting: name(p).to_string(),
            cost: 1.0 / speed[k].0,
            cost_unit: "s per collision (N=9e4)",
            error: drift[k],
            error_unit: "|dE/E| per 1e6 elastic collisions",
            extra: vec![
                ("Mcoll_per_s", speed[k].0 / 1e6),
                ("bytes_per_disk", speed[k].1),
                ("horizon_coll_per_particle", h),
                ("growth_per_collision_time", g),
                ("smallest_E_over_E0", cool[k].0),
                ("drift_E_over_E0", cool[k].3),
                ("cooling_collisions", cool[k].2),
            ],
        });
        println!("precision {}: cooling stopped by {}", name(p), cool[k].1);
    }
    print(&rows);
    rows
}

/// Collisions per particle per unit time, from a short elastic run of a copy.
fn collision_frequency(s: &Simulation) -> f64 {
    let mut c = s.clone();
    let (t0, n0) = (c.time(), c.collisions());
    assert_eq!(c.advance_collisions(20 * c.n() as u64), Outcome::Reached);
    2.0 * (c.collisions() - n0) as f64 / c.n() as f64 / (c.time() - t0)
}

fn slope(p: &[(f64, f64)]) -> f64 {
    let n = p.len() as f64;
    if p.len() < 2 {
        return f64::NAN;
    }
    let (sx, sy) = p.iter().fold((0.0, 0.0), |a, &(x, y)| (a.0 + x, a.1 + y));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) = p.iter().fold((0.0, 0.0), |a, &(x, y)| {
        (a.0 + (x - mx) * (y - my), a.1 + (x - mx) * (x - mx))
    });
    sxy / sxx
}

/// The cooling run's smallest E/E0, why it stopped, its collisions, and the kinetic
/// energy of the centre of mass (|P|²/2M, over E0) at the end: the floor that the
/// total momentum left by rounding sets (a drifting block cannot cool further).
fn cooling_floor(p: Precision, size: Size) -> (f64, String, f64, f64) {
    // The long-cooling scene of tests/long_cooling.rs, r = 0.6, with the TC model
    // kept effective as the gas cools: t_c is reset after every chunk to 10⁻³ of the
    // chunk's mean collision interval (a fixed t_c would become negligible and let
    // the gas collapse, which is physics, not numerics).
    let r = Restitution::ContactVelocity(0.6);
    let scene = Scene::lattice(400, 0.2)
        .seed(17)
        .thermalise(5.0)
        .restitution(r)
        .tc(1e-6)
        .precision(p);
    let mut s = Simulation::new(&scene).unwrap();
    let e0 = s.initial_energy();
    let budget: u64 = if size == Size::Quick {
        2_000_000
    } else {
        10_000_000
    };
    let chunk = 20_000;
    let mut smallest = 1.0f64;
    while s.collisions() < budget {
        let t0 = s.time();
        let out = s.advance_collisions_bounded(chunk, 1000 * chunk);
        let ratio = s.kinetic_energy() / e0;
        let stop = if out != Outcome::Reached {
            Some(format!("{out:?}"))
        } else if closest_pair_ratio(&s) < 1.0 - 1e-4 {
            Some("an overlap beyond 1e-4 sigma".to_string())
        } else if ratio.is_nan() || ratio <= 0.0 || s.time().is_nan() || s.time() <= t0 {
            Some("energy underflow or a stopped clock".to_string())
        } else {
            None
        };
        if let Some(why) = stop {
            return (smallest, why, s.collisions() as f64, drift(&s) / e0);
        }
        smallest = smallest.min(ratio);
        let interval = (s.time() - t0) * s.n() as f64 / (2.0 * chunk as f64);
        s.set_restitution(r, 1e-3 * interval).unwrap();
    }
    (
        smallest,
        "the collision budget (no failure)".to_string(),
        s.collisions() as f64,
        drift(&s) / e0,
    )
}

/// Kinetic energy of the centre of mass, |P|² / 2M.
fn drift(s: &Simulation) -> f64 {
    let p = s.momentum();
    let m: f64 = s.masses().iter().sum();
    (p[0] * p[0] + p[1] * p[1]) / (2.0 * m)
}

// ---- TC model ------------------------------------------------------------------------

fn tc_model(size: Size) -> Vec<Row> {
    // A clustering run at r_M = 0.8 (r = 0.6), N = 10⁴, averaged over seeds (single
    // clustering runs differ by several per cent by chance). t_c in units of the
    // initial mean time between two collisions of a disk. Every setting runs to the
    // time the smallest t_c reaches in the given number of collisions.
    let n = 10_000;
    let seeds: u64 = if size == Size::Quick { 2 } else { 4 };
    let base = |seed: u64, tc: f64| {
        Scene::lattice(n, 0.25)
            .seed(seed)
            .thermalise(2.0)
            .restitution(Restitution::MomentumExchange(0.8))
            .tc(tc)
    };
    let t_free = 1.0 / collision_frequency(&Simulation::new(&base(8, 0.0)).unwrap());
    let reference_collisions: u64 = if size == Size::Quick {
        400_000
    } else {
        1_500_000
    };
    let factors = [0.0, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1];
    let mut probe = Simulation::new(&base(8, factors[1] * t_free)).unwrap();
    assert_eq!(
        probe.advance_collisions(reference_collisions),
        Outcome::Reached
    );
    let t_end = probe.time();
    let mut rows = Vec::new();
    for &f in &factors {
        let (mut wall, mut collisions, mut reached) = (0.0, 0.0, 0.0);
        let (mut e, mut m2) = (Vec::new(), Vec::new());
        let mut collapses = 0;
        for seed in 8..8 + seeds {
            let mut s = Simulation::new(&base(seed, f * t_free)).unwrap();
            let t0 = Instant::now();
            let out = s
                .advance_to_bounded(t_end, 50 * reference_collisions)
                .expect("valid target");
            wall += t0.elapsed().as_secs_f64();
            collapses += matches!(out, Outcome::Collapse(_)) as u32;
            collisions += s.collisions() as f64;
            reached += s.time() / t_end;
            e.push(s.kinetic_energy() / s.initial_energy());
            m2.push(
                measure::clusters(&s, observe::DEFAULT_GAP)
                    .unwrap()
                    .moment(2),
            );
        }
        let k = seeds as f64;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let sem = |v: &[f64]| {
            let m = mean(v);
            (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (k * (k - 1.0))).sqrt()
        };
        let setting = if f == 0.0 {
            "off".to_string()
        } else {
            format!("{f:e} t_free")
        };
        rows.push(Row {
            knob: "TC model t_c (r_M = 0.8)",
            setting: if collapses > 0 {
                format!("{setting} ({collapses} collapsed)")
            } else {
                setting
            },
            cost: wall / k,
            cost_unit: "s to the reference time",
            error: f64::NAN,
            error_unit: "|dE/E| vs smallest t_c at equal time",
            extra: vec![
                ("time_reached_fraction", reached / k),
                ("collisions", collisions / k),
                ("Mcoll_per_s", collisions / wall / 1e6),
                ("E_over_E0", mean(&e)),
                ("E_over_E0_sem", sem(&e)),
                ("M2", mean(&m2)),
                ("M2_sem", sem(&m2)),
            ],
        });
    }
    let (ref_e, ref_m2) = (rows[1].extra[3].1, rows[1].extra[5].1);
    for r in rows.iter_mut() {
        r.error = (r.extra[3].1 - ref_e).abs() / ref_e;
        r.extra
            .push(("dM2_rel", (r.extra[5].1 - ref_m2).abs() / ref_m2));
    }
    print(&rows);
    rows
}

// ---- Monte Carlo bullets ---------------------------------------------------------------

fn monte_carlo(size: Size) -> Vec<Row> {
    // A clustered state: the paper's cooling after 10⁶ collisions (fewer when quick).
    let mut s = Simulation::new(&Scene::paper(2007)).unwrap();
    let warm = if size == Size::Quick {
        200_000
    } else {
        1_000_000
    };
    assert_eq!(s.advance_collisions(warm), Outcome::Reached);
    let sigma = s.diameters()[0];
    let sizes: Vec<f64> = [0.5, 1.0, 2.0].iter().map(|k| k * sigma).collect();
    let t0 = Instant::now();
    let exact: Vec<f64> = sizes
        .iter()
        .map(|&b| measure::anti_percolation(&s, b).unwrap())
        .collect();
    let exact_time = t0.elapsed().as_secs_f64();
    let mut rows = vec![Row {
        knob: "anti-percolation estimator (3 sizes, N = 9e4)",
        setting: "exact".to_string(),
        cost: exact_time,
        cost_unit: "s",
        error: 0.0,
        error_unit: "rms relative error over 8 seeds",
        extra: vec![],
    }];
    for bullets in [100, 1_000, 10_000, 100_000] {
        let seeds = 8;
        let mut sq = 0.0;
        let mut se2 = 0.0;
        let t0 = Instant::now();
        for seed in 0..seeds {
            let est =
                measure::anti_percolation_mc(&s, &sizes, MonteCarlo { bullets, seed }).unwrap();
            for (e, &x) in est.iter().zip(&exact) {
                sq += ((e.p - x) / x).powi(2);
                se2 += (e.std_error / x).powi(2);
            }
        }
        let wall = t0.elapsed().as_secs_f64() / seeds as f64;
        let m = (seeds as usize * sizes.len()) as f64;
        rows.push(Row {
            knob: "anti-percolation estimator (3 sizes, N = 9e4)",
            setting: format!("MC {bullets} bullets"),
            cost: wall,
            cost_unit: "s",
            error: (sq / m).sqrt(),
            error_unit: "rms relative error over 8 seeds",
            extra: vec![("rms_reported_rel_std_error", (se2 / m).sqrt())],
        });
    }
    print(&rows);
    rows
}

// ---- sampling interval -------------------------------------------------------------------

fn sampling(size: Size) -> Vec<Row> {
    // The paper's cooling, sampled every k collisions: energy, τ and the cluster
    // moments (what the main job records). The error is that of the coarse series
    // interpolated (log-linearly in E, linearly in M_2) at the finest series' points.
    let total: u64 = if size == Size::Quick {
        200_000
    } else {
        1_000_000
    };
    let finest = total / 100;
    let run = |every: u64| -> (f64, Vec<(f64, f64, f64)>) {
        let mut s = Simulation::new(&Scene::paper(2007)).unwrap();
        let e0 = s.initial_energy();
        let t0 = Instant::now();
        let mut out = vec![(
            0.0,
            1.0,
            measure::clusters(&s, observe::DEFAULT_GAP)
                .unwrap()
                .moment(2),
        )];
        while s.collisions() < total {
            let step = every.min(total - s.collisions());
            assert_eq!(s.advance_collisions(step), Outcome::Reached);
            let m2 = measure::clusters(&s, observe::DEFAULT_GAP)
                .unwrap()
                .moment(2);
            out.push((s.collisions() as f64, s.kinetic_energy() / e0, m2));
        }
        (t0.elapsed().as_secs_f64(), out)
    };
    // Medians of three: the overhead of sparse sampling is a few per cent, within the
    // noise of a single run.
    let unsampled = median3(|| {
        let mut s = Simulation::new(&Scene::paper(2007)).unwrap();
        let t0 = Instant::now();
        assert_eq!(s.advance_collisions(total), Outcome::Reached);
        t0.elapsed().as_secs_f64()
    });
    let (_, fine) = run(finest);
    let mut rows = Vec::new();
    for factor in [1u64, 3, 10, 30, 100] {
        let every = finest * factor;
        let mut coarse = Vec::new();
        let wall = median3(|| {
            let (w, c) = run(every);
            coarse = c;
            w
        });
        let mut worst: f64 = 0.0;
        let mut worst_m2: f64 = 0.0;
        for &(c, e, m2) in &fine {
            let k = coarse
                .partition_point(|p| p.0 < c)
                .clamp(1, coarse.len() - 1);
            let (a, b) = (coarse[k - 1], coarse[k]);
            let w = (c - a.0) / (b.0 - a.0);
            let e_i = (a.1.ln() + w * (b.1.ln() - a.1.ln())).exp();
            let m2_i = a.2 + w * (b.2 - a.2);
            worst = worst.max((e_i - e).abs() / e);
            worst_m2 = worst_m2.max((m2_i - m2).abs() / m2);
        }
        if factor == 1 {
            // The finest series is the reference (the interpolation's rounding aside).
            (worst, worst_m2) = (0.0, 0.0);
        }
        rows.push(Row {
            knob: "time-series sampling interval (paper cooling)",
            setting: format!("every {every} collisions"),
            cost: wall / unsampled - 1.0,
            cost_unit: "fraction of the run's time",
            error: worst,
            error_unit: "max rel. error of E/E0 interpolated",
            extra: vec![
                ("samples", coarse.len() as f64),
                ("max_rel_error_M2", worst_m2),
            ],
        });
    }
    print(&rows);
    rows
}

// ---- cell size -------------------------------------------------------------------------

fn cell_size(size: Size) -> Vec<Row> {
    let collisions: u64 = if size == Size::Quick {
        300_000
    } else {
        2_000_000
    };
    let mut rows = Vec::new();
    for (label, cell_factor, max_cells) in [
        ("1.0 sigma", 1.0, 4.0),
        ("1.33 sigma (default)", 1.0, 2.25),
        ("1.5 sigma", 1.5, 2.25),
        ("2 sigma", 2.0, 2.25),
        ("3 sigma", 3.0, 2.25),
    ] {
        let options = EngineOptions {
            cell_factor,
            max_cells_per_disk: max_cells,
            ..EngineOptions::default()
        };
        let scene = Scene::lattice(90_000, 0.25)
            .seed(3)
            .thermalise(2.0)
            .options(options);
        let mut drift = 0.0;
        let mut crossings = 0.0;
        let rate = median3(|| {
            let mut s = Simulation::new(&scene).unwrap();
            let t0 = Instant::now();
            assert_eq!(s.advance_collisions(collisions), Outcome::Reached);
            let r = collisions as f64 / t0.elapsed().as_secs_f64();
            drift = (s.kinetic_energy() - s.initial_energy()).abs() / s.initial_energy();
            crossings = s.counters().crossings as f64 / collisions as f64;
            r
        });
        let s = Simulation::new(&scene).unwrap();
        rows.push(Row {
            knob: "cell size (N = 9e4, elastic)",
            setting: label.to_string(),
            cost: 1.0 / rate,
            cost_unit: "s per collision",
            error: drift,
            error_unit: "|dE/E| (same physics; rounding only)",
            extra: vec![
                ("Mcoll_per_s", rate / 1e6),
                ("bytes_per_disk", s.heap_bytes() as f64 / 90_000.0),
                ("cells_per_side", s.cells()[0] as f64),
                ("crossings_per_collision", crossings),
            ],
        });
    }
    print(&rows);
    rows
}
