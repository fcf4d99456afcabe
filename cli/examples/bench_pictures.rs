//! What a configuration picture costs, drawn disk by disk or binned.
//!
//! ```text
//! cargo run --release -p granular-cli --example bench_pictures -- N PIXELS disks|binned [COLLISIONS]
//! ```
//! Builds N disks at ρ* = 0.25 on the square lattice (no thermalisation), runs
//! COLLISIONS (default 1000) with r = 0.8, then draws one density picture PIXELS
//! wide the way the program does, and prints the time of each stage (copying the
//! disks and their local densities, or binning; the raster and its frame; the PNG
//! encoding) and the memory the picture took on top of the engine: the peak
//! resident memory during the picture (Linux: `VmHWM`, reset just before through
//! `/proc/self/clear_refs`) less the resident memory before it.

use granular::observe::sim::Snapshot;
use granular::{Restitution, Scene, Simulation};
use granular_cli::boundary::Boundary;
use granular_cli::picture::{self, Bar};
use granular_cli::scene_file::Colour;
use granular_cli::{analysis, binned, memory};
use std::time::Instant;

/// This process's resident memory now (`VmRSS`), in bytes.
fn resident() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: bench_pictures N PIXELS disks|binned [COLLISIONS]";
    let n: usize = args.first().and_then(|a| a.parse().ok()).expect(usage);
    let pixels: u32 = args.get(1).and_then(|a| a.parse().ok()).expect(usage);
    let binned = match args.get(2).map(String::as_str) {
        Some("disks") => false,
        Some("binned") => true,
        _ => panic!("{usage}"),
    };
    let collisions: u64 = args.get(3).map_or(1000, |a| a.parse().expect(usage));

    let t = Instant::now();
    let scene = Scene::lattice(n, 0.25).restitution(Restitution::ContactVelocity(0.8));
    let mut sim = Simulation::new(&scene).expect("the scene builds");
    let _ = sim.advance_collisions(collisions);
    println!(
        "N = {n}, {pixels} px, built and ran {collisions} collisions in {:.2} s",
        t.elapsed().as_secs_f64()
    );

    // Resets the peak to the memory in use now (Linux 4.0 and later).
    let reset = std::fs::write("/proc/self/clear_refs", "5").is_ok();
    let before = resident();
    let boundary = Boundary::of(&sim);
    let t = Instant::now();
    let img = if binned {
        binned::render(&sim, &boundary, Colour::Density, "", pixels).unwrap()
    } else {
        let snap = Snapshot::of(&sim);
        let values = analysis::local_density(&snap, &boundary).unwrap();
        let copied = t.elapsed().as_secs_f64();
        let img = picture::render(
            &picture::Scene {
                positions: &snap.positions,
                diameters: &snap.diameters,
                box_size: snap.box_size,
                values: &values,
                bar: &Bar::density(),
                title: "",
                boundary: &boundary,
            },
            pixels,
        )
        .unwrap();
        println!("  copy and local densities {copied:.3} s");
        img
    };
    let drawn = t.elapsed().as_secs_f64();
    let path = std::env::temp_dir().join(format!("bench_pictures_{}.png", std::process::id()));
    let t = Instant::now();
    granular_cli::plot::save_png(&path, img.width, img.height, &img.rgb).unwrap();
    let encoded = t.elapsed().as_secs_f64();
    let _ = std::fs::remove_file(&path);
    drop(img);
    println!(
        "  {}: drawn in {drawn:.3} s, PNG encoded in {encoded:.3} s",
        if binned { "binned" } else { "disks" }
    );
    match (reset, before, memory::peak()) {
        (true, Some(b), Some(p)) => println!(
            "  picture memory {} on top of {} resident",
            memory::human(p.saturating_sub(b)),
            memory::human(b)
        ),
        _ => println!("  picture memory not measured here (no /proc/self/clear_refs)"),
    }
}
