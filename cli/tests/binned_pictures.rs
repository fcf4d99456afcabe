//! Binned configuration pictures (`render = "binned"`): they agree with the
//! disk-by-disk density pictures over coarse blocks, a uniform lattice bins to
//! its own density, periodic, walled and sliding edges are treated as the scene's
//! boundary shows them, `auto` bins exactly when the disks outnumber the pixels,
//! and the program draws binned pictures and frames.

mod common;
use common::run;

use granular::observe::sim::Snapshot;
use granular::{Restitution, Roughness, Scene, Simulation, WallPair, Walls};
use granular_cli::analysis;
use granular_cli::binned::{self, Bins};
use granular_cli::boundary::Boundary;
use granular_cli::picture::{self, Bar};
use granular_cli::scene_file::Colour;
use granular_cli::{plan, scene_file};
use std::fs;
use std::path::Path;

/// The disk-by-disk density raster of `sim`, as the pictures draw it.
fn disk_raster(sim: &Simulation, w: usize, h: usize) -> Vec<u8> {
    let snap = Snapshot::of(sim);
    let b = Boundary::of(sim);
    let values = analysis::local_density(&snap, &b).unwrap();
    picture::rasterise(
        &picture::Scene {
            positions: &snap.positions,
            diameters: &snap.diameters,
            box_size: snap.box_size,
            values: &values,
            bar: &Bar::density(),
            title: "",
            boundary: &b,
        },
        w,
        h,
    )
}

fn binned_raster(sim: &Simulation, colour: Colour, w: usize, h: usize) -> Vec<u8> {
    binned::raster(sim, &Boundary::of(sim), colour, w, h).0
}

/// Mean RGB over blocks of `k` × `k` pixels.
fn blocks(rgb: &[u8], w: usize, h: usize, k: usize) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for by in 0..h / k {
        for bx in 0..w / k {
            let mut s = [0f64; 3];
            for y in by * k..(by + 1) * k {
                for x in bx * k..(bx + 1) * k {
                    for (c, v) in s.iter_mut().enumerate() {
                        *v += rgb[3 * (y * w + x) + c] as f64;
                    }
                }
            }
            out.push(s.map(|v| v / (k * k) as f64));
        }
    }
    out
}

/// Over blocks of 10 × 10 pixels (20σ and 14σ wide, 100 and 50 disks at the
/// mean density), the binned density picture of 4·10⁴ disks (σ of 0.5 and 0.7
/// pixels, where `auto` bins) differs from the disk-by-disk one by less than 2
/// of 255 per channel on average and 8 at most: clustered after cooling in the
/// periodic box, between walls, and under Lees–Edwards shear. Both spread each
/// disk's area exactly once, so a block's coverage differs only by how the disks
/// within a pixel of its edges are split (bilinearly here, by a cone of under a
/// pixel there: a few disks of a hundred where the density is steepest), and its
/// colour by each disk's own circle against the pixel's window: the disk itself
/// counted there (+0.02 in ρ*), and the deposit's blur of up to a pixel here,
/// which darkens where the darkness of the blended colour is concave in the
/// density. Measured: 1.4 on average (1.3 of it the systematic darkening) and 6.3
/// at most at 0.5 pixels, 0.7 and 3.6 at 0.7 pixels.
#[test]
fn the_binned_density_agrees_with_the_disk_by_disk_picture_over_blocks() {
    let n = 40_000;
    let cases = [
        (
            "cooled, periodic",
            Scene::lattice(n, 0.25)
                .seed(1)
                .thermalise(2.0)
                .restitution(Restitution::ContactVelocity(0.8)),
            1_600_000,
        ),
        (
            "walls",
            Scene::lattice(n, 0.25)
                .seed(1)
                .thermalise(2.0)
                .walls_x(Some(WallPair::hard(1.0)))
                .walls_y(Some(WallPair::hard(1.0))),
            0,
        ),
        (
            "shear",
            Scene::lattice(n, 0.25)
                .seed(1)
                .thermalise(2.0)
                .shear_rate(2.0)
                .restitution(Restitution::ContactVelocity(0.8)),
            400_000,
        ),
    ];
    for (name, scene, collisions) in cases {
        let mut sim = Simulation::new(&scene).unwrap();
        let _ = sim.advance_collisions(collisions);
        for w in [100, 140] {
            let a = blocks(&disk_raster(&sim, w, w), w, w, 10);
            let b = blocks(&binned_raster(&sim, Colour::Density, w, w), w, w, 10);
            let (mut sum, mut max, mut darkest) = (0f64, 0f64, 255f64);
            for (p, q) in a.iter().zip(&b) {
                for c in 0..3 {
                    let d = (p[c] - q[c]).abs();
                    sum += d;
                    max = max.max(d);
                    darkest = darkest.min(p[c]);
                }
            }
            let mean = sum / (3 * a.len()) as f64;
            assert!(
                mean < 2.0 && max < 8.0,
                "{name}, {w} px: mean {mean:.2}, max {max:.2}"
            );
            // Not two blank pictures: the blocks are coloured.
            assert!(darkest < 230.0, "{name}, {w} px: darkest {darkest}");
        }
    }
}

/// A square lattice of spacing σ/√ρ* bins to ρ* in every pixel: exactly (to f32
/// rounding) where the spacing is a half or two thirds of a pixel, in a periodic
/// box and between walls (the windows at a wall count only their pixels inside
/// the box); within 6 % where it is 0.6 or 1.46 pixels (the lattice's moiré
/// against the pixels: measured 3.6 % and 5.4 %, and 6.2 % and 15 % with a window
/// of sharp edge), with the area of every disk counted once.
#[test]
fn a_uniform_lattice_bins_to_its_density() {
    let walled = Walls {
        x: Some(WallPair::hard(1.0)),
        y: Some(WallPair::hard(1.0)),
    };
    for (side, walls, tolerance) in [
        (400, Walls::default(), 1e-5),
        (400, walled, 1e-5),
        (300, Walls::default(), 1e-5),
        (300, walled, 1e-5),
        (333, Walls::default(), 0.06),
        (137, Walls::default(), 0.06),
        (137, walled, 0.06),
    ] {
        let scene = Scene::lattice(side * side, 0.25)
            .walls_x(walls.x)
            .walls_y(walls.y);
        let sim = Simulation::new(&scene).unwrap();
        let b = Boundary::of(&sim);
        let w = 200;
        let mut bins = Bins::new(w, w, &b, false);
        sim.for_each_disk(|d| bins.add(d.position, d.diameter, 0.0));
        let radius = 4.0 * bins.mean_diameter() * w as f64;
        let field = bins.smooth(radius, 1.0);
        assert!(!field.per_pixel);
        let rho: Vec<f64> = field.cover.iter().map(|&c| binned::density(c)).collect();
        for (k, r) in rho.iter().enumerate() {
            assert!(
                (r / 0.25 - 1.0).abs() < tolerance,
                "{side}² disks, walls {}: pixel {k}: rho* = {r}",
                walls.x.is_some()
            );
        }
        // The disks' area, all of it, once.
        let area: f64 = bins.smooth(0.0, 1.0).cover.iter().map(|&c| c as f64).sum();
        let sigma = bins.mean_diameter() * w as f64;
        let want = (side * side) as f64 * std::f64::consts::PI * sigma * sigma / 4.0;
        assert!((area / want - 1.0).abs() < 1e-5, "{area} vs {want}");
    }
}

/// Every pixel's average is its window's, by the definition: the pixels within
/// `radius` + ½ weighted by clamp(radius + ½ − distance, 0, 1), the ones beyond a
/// wall left out, across a periodic edge wrapped and across a sliding one
/// shifted by the offset (rounded to a pixel); small windows summed term by term
/// and large ones by prefix sums alike.
#[test]
fn the_window_average_is_its_definition() {
    let (w, h) = (64usize, 48usize);
    let walled = Walls {
        x: Some(WallPair::hard(1.0)),
        y: Some(WallPair::hard(1.0)),
    };
    let mut state = 7u64;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let disks: Vec<[f64; 2]> = (0..3000).map(|_| [uniform(), uniform()]).collect();
    for (b, what) in [
        (boundary(Walls::default(), 0.0), "periodic"),
        (boundary(walled, 0.0), "walls"),
        (boundary(Walls::default(), 0.37), "sliding"),
    ] {
        let mut bins = Bins::new(w, h, &b, false);
        for p in &disks {
            bins.add(*p, 0.004, 0.0);
        }
        let raw = bins.smooth(0.0, 1.0).cover;
        let shift = (b.shear_offset * w as f64).round() as i64;
        for radius in [0.3, 2.5, 12.0] {
            let field = bins.smooth(radius, 1.0);
            let reach = radius + 0.5;
            let r = reach.ceil() as i64;
            for y in 0..h as i64 {
                for x in 0..w as i64 {
                    let (mut sum, mut weights) = (0f64, 0f64);
                    for dy in -r..=r {
                        for dx in -r..=r {
                            let wgt = (reach - ((dx * dx + dy * dy) as f64).sqrt()).clamp(0.0, 1.0);
                            if wgt == 0.0 {
                                continue;
                            }
                            let (mut i, mut j) = (y + dy, x + dx);
                            if !(0..h as i64).contains(&i) {
                                if b.walls.y.is_some() {
                                    continue;
                                }
                                // Above the top: the row at the bottom, shifted back.
                                j += if i < 0 { -shift } else { shift };
                                i = i.rem_euclid(h as i64);
                            }
                            if !(0..w as i64).contains(&j) {
                                if b.walls.x.is_some() {
                                    continue;
                                }
                                j = j.rem_euclid(w as i64);
                            }
                            sum += wgt * raw[i as usize * w + j as usize] as f64;
                            weights += wgt;
                        }
                    }
                    let want = sum / weights;
                    let got = field.cover[y as usize * w + x as usize] as f64;
                    assert!(
                        (got - want).abs() <= 1e-5 * want.max(1e-3),
                        "{what}, radius {radius}: pixel ({x}, {y}): {got} against {want}"
                    );
                }
            }
        }
    }
}

fn boundary(walls: Walls, shear_offset: f64) -> Boundary {
    Boundary {
        box_size: [1.0, 1.0],
        walls,
        shear_rate: if shear_offset != 0.0 { 1.0 } else { 0.0 },
        shear_offset,
    }
}

/// The per-pixel areas of one disk of diameter 0.01 at `p` in a 100-pixel unit
/// box: (row from the top, column, area) of the pixels it reaches.
fn deposit(b: &Boundary, p: [f64; 2]) -> Vec<(usize, usize, f64)> {
    let mut bins = Bins::new(100, 100, b, false);
    bins.add(p, 0.01, 0.0);
    let field = bins.smooth(0.0, 1.0);
    assert!(field.per_pixel);
    field
        .cover
        .iter()
        .enumerate()
        .filter(|(_, &a)| a > 0.0)
        .map(|(k, &a)| (k / 100, k % 100, a as f64))
        .collect()
}

/// A disk at a corner of the periodic box shares its area among the four corner
/// pixels across both edges; between walls it keeps it in the corner pixel; across
/// a sliding edge its share beyond the top lands in the bottom row shifted back
/// by the Lees–Edwards offset (the point one box up is offset further along x),
/// and so does a window reaching across.
#[test]
fn edges_are_periodic_walled_or_sliding_as_the_boundary_says() {
    let a = std::f64::consts::PI * 0.25;
    let total = |d: &[(usize, usize, f64)]| d.iter().map(|p| p.2).sum::<f64>();
    let corner = [0.0, 0.9999];
    let d = deposit(&boundary(Walls::default(), 0.0), corner);
    let rc: Vec<(usize, usize)> = d.iter().map(|p| (p.0, p.1)).collect();
    assert_eq!(rc, [(0, 0), (0, 99), (99, 0), (99, 99)]);
    assert!((total(&d) / a - 1.0).abs() < 1e-6);
    let walled = Walls {
        x: Some(WallPair::hard(1.0)),
        y: Some(WallPair::hard(1.0)),
    };
    let d = deposit(&boundary(walled, 0.0), corner);
    assert_eq!(d.len(), 1);
    assert_eq!((d[0].0, d[0].1), (0, 0));
    assert!((d[0].2 / a - 1.0).abs() < 1e-6);
    // Centred on column 50 a hundredth of a pixel below the top: 0.49 of it
    // beyond the top, shifted 30 pixels back into the bottom row.
    let sliding = boundary(Walls::default(), 0.3);
    let d = deposit(&sliding, [0.505, 0.9999]);
    let rc: Vec<(usize, usize)> = d.iter().map(|p| (p.0, p.1)).collect();
    assert_eq!(rc, [(0, 50), (99, 20)], "{d:?}");
    assert!((d[0].2 / a - 0.51).abs() < 1e-4 && (d[1].2 / a - 0.49).abs() < 1e-4);
    // A window of 3 pixels about the pixel at the top of column 50 sums the
    // bottom rows about column 20.
    let mut bins = Bins::new(100, 100, &sliding, false);
    bins.add([0.205, 0.0055], 0.01, 0.0);
    let field = bins.smooth(3.0, 1.0);
    assert!(
        field.cover[50] > 0.0,
        "the window across the top misses the disk"
    );
    assert_eq!(
        field.cover[20], 0.0,
        "the window across the top is not shifted"
    );
}

/// A scene's plan with `outputs` appended.
fn plan_of(system: &str, outputs: &str) -> Result<plan::Plan, String> {
    let text = format!("output = \"o\"\n[system]\n{system}\n[run]\ncollisions = 10\n{outputs}");
    plan::validate(scene_file::parse(&text, "scene.toml").unwrap(), None)
}

/// `auto` bins when the disks outnumber the picture's pixels (its width times the
/// height the box's aspect gives it), and draws disks otherwise; `disks` and
/// `binned` are kept as asked. The shipped scenes all draw disks, so their
/// pictures are what they were before binning existed.
#[test]
fn auto_bins_when_the_disks_outnumber_the_pixels() {
    for (n, pixels, box_size, binned) in [
        (10_000, 100, "[1.0, 1.0]", false),
        (10_001, 100, "[1.0, 1.0]", true),
        (5_000, 100, "[2.0, 1.0]", false),
        (5_001, 100, "[2.0, 1.0]", true),
        (1_000_000, 1000, "[1.0, 1.0]", false),
        (1_000_001, 1000, "[1.0, 1.0]", true),
    ] {
        let system = format!("n = {n}\nrho = 0.25\nbox = {box_size}");
        let outputs = format!(
            "[outputs.pictures]\npixels = {pixels}\n[outputs.animation]\npixels = {pixels}\n"
        );
        let p = plan_of(&system, &outputs).unwrap();
        assert_eq!(
            p.outputs.pictures.unwrap().binned,
            binned,
            "N = {n}, {box_size}"
        );
        assert_eq!(
            p.outputs.animation.unwrap().binned,
            binned,
            "N = {n}, {box_size}"
        );
    }
    let p = plan_of(
        "n = 100000\nrho = 0.25",
        "[outputs.pictures]\npixels = 100\nrender = \"disks\"\n\
         [outputs.animation]\npixels = 1000\nrender = \"binned\"\n",
    )
    .unwrap();
    assert!(!p.outputs.pictures.unwrap().binned);
    assert!(p.outputs.animation.unwrap().binned);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    for entry in fs::read_dir(&root).unwrap() {
        let path = entry.unwrap().path();
        let p = plan::validate(scene_file::read(&path).unwrap(), None).unwrap();
        let o = &p.outputs;
        assert!(
            o.pictures.is_none_or(|p| !p.binned) && o.animation.is_none_or(|a| !a.binned),
            "{} would bin",
            path.display()
        );
    }
}

/// The mean speed and the mean spin per window: a gas whose left half moves
/// twice as fast as its right half shows it, and rough disks spinning one way on
/// the left and the other on the right are blue and red.
#[test]
fn speeds_and_spins_are_binned_as_window_means() {
    let b = boundary(Walls::default(), 0.0);
    let mut bins = Bins::new(100, 100, &b, true);
    for i in 0..100 {
        for j in 0..100 {
            let x = (i as f64 + 0.5) / 100.0;
            bins.add(
                [x, (j as f64 + 0.5) / 100.0],
                0.005,
                if x < 0.5 { 2.0 } else { 1.0 },
            );
        }
    }
    let field = bins.smooth(2.0, bins.rms());
    let m = field.mean.as_ref().unwrap();
    let rms = (2.5f64).sqrt();
    assert!((m[50 * 100 + 20] as f64 - 2.0 / rms).abs() < 1e-5);
    assert!((m[50 * 100 + 70] as f64 - 1.0 / rms).abs() < 1e-5);
    // Across the edge between the halves (and across the periodic edge), the mean.
    assert!(m[50 * 100 + 50] as f64 > 1.0 / rms && (m[50 * 100 + 50] as f64) < 2.0 / rms);
    let scene = Scene::lattice(10_000, 0.25).roughness(Some(Roughness { beta: 0.5, q: 0.5 }));
    let sim = Simulation::new(&scene).unwrap();
    // The spins as drawn: ±1 by half instead of the start's.
    let mut disks = Vec::new();
    sim.for_each_disk(|mut d| {
        d.spin = if d.position[0] < 0.5 { -1.0 } else { 1.0 };
        disks.push(d)
    });
    let (rgb, bar) = binned::raster(&disks[..], &Boundary::of(&sim), Colour::Spin, 100, 100);
    assert_eq!((bar.scale.lo, bar.scale.hi), (-1.0, 1.0));
    let px = |x: usize| &rgb[3 * (50 * 100 + x)..3 * (50 * 100 + x) + 3];
    assert!(px(20)[2] > px(20)[0] + 20, "left: {:?}", px(20));
    assert!(px(70)[0] > px(70)[2] + 20, "right: {:?}", px(70));
}

/// The estimate in "peak memory 60 MB (estimated beforehand: at most 75 MB)".
fn estimate_mb(report: &str) -> f64 {
    let line = report
        .lines()
        .find(|l| l.starts_with("peak memory "))
        .unwrap_or_else(|| panic!("no peak memory line:\n{report}"));
    let tail = line.split("at most ").nth(1).unwrap();
    tail.split_whitespace().next().unwrap().parse().unwrap()
}

/// Through the program: 2·10⁴ disks in 100-pixel pictures and frames are binned by
/// default (the same files as `render = "binned"`, deterministic, and not the
/// disk-by-disk ones), every colouring draws, and the estimate leaves out the
/// copy of the disks that disk-by-disk pictures take.
#[test]
fn the_program_draws_binned_pictures_and_frames() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = |render: &str, colour: &str, rough: bool| {
        format!(
            "output = \"o\"\n[system]\nn = 20000\nrho = 0.25\nseed = 3\nthermalise = 1.0\n\
             [restitution]\nmodel = \"contact_velocity\"\nr = 0.8\n{}\
             [run]\ncollisions = 40000\n[sampling]\nat_collisions = [40000]\n\
             [outputs.pictures]\npixels = 100\ncolour = \"{colour}\"\n{render}\
             [outputs.animation]\npixels = 100\nframes = 3\ncolour = \"{colour}\"\n{render}",
            if rough {
                "[roughness]\nbeta = 0.5\n"
            } else {
                ""
            }
        )
    };
    let files = [
        "config_ncol0000000000.png",
        "config_ncol0000040000.png",
        "cooling.gif",
    ];
    let mut outputs = Vec::new();
    for (k, (render, colour, rough)) in [
        ("", "density", false),
        ("render = \"binned\"\n", "density", false),
        ("", "density", false),
        ("render = \"disks\"\n", "density", false),
        ("", "speed", false),
        ("", "spin", true),
    ]
    .into_iter()
    .enumerate()
    {
        let path = tmp.path().join(format!("s{k}.toml"));
        fs::write(&path, scene(render, colour, rough)).unwrap();
        let out = tmp.path().join(format!("o{k}"));
        let report = run(&path, &out);
        let bytes: Vec<Vec<u8>> = files
            .iter()
            .map(|f| fs::read(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}")))
            .collect();
        outputs.push((bytes, estimate_mb(&report)));
    }
    assert_eq!(outputs[0].0, outputs[1].0, "auto is binned here");
    assert_eq!(
        outputs[0].0, outputs[2].0,
        "binned pictures are deterministic"
    );
    assert_ne!(
        outputs[0].0[1], outputs[3].0[1],
        "disks are drawn otherwise"
    );
    assert!(
        outputs[0].1 < outputs[3].1,
        "binned {} MB, disks {} MB",
        outputs[0].1,
        outputs[3].1
    );
}
