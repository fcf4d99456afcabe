//! Criterion benchmark of the event loop: time per 10⁵ collisions at ρ* = 0.25.
//! `cargo bench` runs it; `examples/bench_table.rs` prints the full table.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use granular::{Restitution, Scene, Simulation, Sizes};

fn scene(n: usize, poly: bool, law: Restitution) -> Scene {
    let s = Scene::lattice(n, 0.25)
        .seed(1)
        .thermalise(2.0)
        .restitution(law);
    if poly {
        let sigma = (0.25f64 / n as f64).sqrt();
        s.sizes(Sizes::PerDisk {
            diameters: vec![sigma; n],
            masses: vec![1.0; n],
        })
    } else {
        s
    }
}

fn collisions(c: &mut Criterion) {
    let mut g = c.benchmark_group("collisions");
    g.sample_size(10);
    const K: u64 = 100_000;
    g.throughput(Throughput::Elements(K));
    for &n in &[10_000usize, 90_000] {
        for (name, poly, law) in [
            ("mono-elastic", false, Restitution::Elastic),
            ("poly-elastic", true, Restitution::Elastic),
            ("mono-rM0.9", false, Restitution::MomentumExchange(0.9)),
        ] {
            let start = Simulation::new(&scene(n, poly, law)).expect("valid scene");
            g.bench_function(format!("{name}/N={n}"), |b| {
                b.iter_batched(
                    || start.clone(),
                    |mut s| s.advance_collisions(K),
                    BatchSize::LargeInput,
                )
            });
        }
    }
    g.finish();
}

criterion_group!(benches, collisions);
criterion_main!(benches);
