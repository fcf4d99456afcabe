//! Runs a tiny scene through the `granular` binary from a scene file in a temporary
//! folder and checks every file it writes: present, well formed, the right columns
//! and row counts, byte-identical CSVs across runs and across TOML and JSON.

mod common;
use common::run;

use std::fs;
use std::path::{Path, PathBuf};

const SCENE_TOML: &str = r#"
output = "unused"   # replaced by --output

[system]
n = 400
rho = 0.25
seed = 11
thermalise = 5.0

[restitution]
model = "momentum_exchange"
r_m = 0.9

[run]
collisions = 8000

[sampling]
at_collisions = [2000, 4000, 8000]
at_times = [0.5]
series_every = 500

[outputs]
series = true
xyz = true
figures = true

[outputs.clusters]
gap = 0.1

[outputs.neighbourhood]
alpha = [4.0]
homogeneous_alpha = [7.0]

[outputs.anti_percolation]
exact = true
monte_carlo = true
bullets = 2000
step = 1.0
max = 4.0

[outputs.pictures]
colour = "density"
pixels = 128

[outputs.animation]
colour = "speed"
frames = 5
pixels = 96

[collision_curves]
r_m = [1.0, 0.8]
collisions = 4000
time = 10.0
points = 10
"#;

/// The same scene as JSON.
const SCENE_JSON: &str = r#"{
  "output": "unused",
  "system": { "n": 400, "rho": 0.25, "seed": 11, "thermalise": 5.0 },
  "restitution": { "model": "momentum_exchange", "r_m": 0.9 },
  "run": { "collisions": 8000 },
  "sampling": { "at_collisions": [2000, 4000, 8000], "at_times": [0.5], "series_every": 500 },
  "outputs": {
    "series": true, "xyz": true, "figures": true,
    "clusters": { "gap": 0.1 },
    "neighbourhood": { "alpha": [4.0], "homogeneous_alpha": [7.0] },
    "anti_percolation": { "exact": true, "monte_carlo": true, "bullets": 2000, "step": 1.0, "max": 4.0 },
    "pictures": { "colour": "density", "pixels": 128 },
    "animation": { "colour": "speed", "frames": 5, "pixels": 96 }
  },
  "collision_curves": { "r_m": [1.0, 0.8], "collisions": 4000, "time": 10.0, "points": 10 }
}"#;

const CSVS: [&str; 7] = [
    "series.csv",
    "samples.csv",
    "clusters.csv",
    "neighbourhood.csv",
    "anti_percolation.csv",
    "collision_curves.csv",
    "collision_curves_end.csv",
];

const FIGURES: [&str; 8] = [
    "fig1_collision_number.png",
    "fig3_neighbourhood_homogeneous.png",
    "fig4_neighbourhood_cooling.png",
    "fig7_anti_percolation.png",
    "fig8_anti_percolation_log.png",
    "fig10_collision_rate.png",
    "energy_haff.png",
    "clusters.png",
];

fn read(dir: &Path, name: &str) -> String {
    fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Header and rows; every row has the header's width.
fn table(dir: &Path, name: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let text = read(dir, name);
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len(), "{name} row {k} has the wrong width");
    }
    (header, rows)
}

fn number(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

fn write_scenes(tmp: &Path) -> (PathBuf, PathBuf) {
    let toml = tmp.join("tiny.toml");
    let json = tmp.join("tiny.json");
    fs::write(&toml, SCENE_TOML).unwrap();
    fs::write(&json, SCENE_JSON).unwrap();
    (toml, json)
}

#[test]
fn tiny_scene_writes_well_formed_deterministic_files() {
    let tmp = tempfile::tempdir().unwrap();
    let (toml, json) = write_scenes(tmp.path());
    let a = tmp.path().join("a");
    let b = tmp.path().join("b");
    let c = tmp.path().join("c");
    let report = run(&toml, &a);
    run(&toml, &b);
    run(&json, &c);

    // Deterministic: same scene and seed, same bytes; TOML and JSON alike.
    for name in CSVS {
        let first = fs::read(a.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            first,
            fs::read(b.join(name)).unwrap(),
            "{name} differs between runs"
        );
        assert_eq!(
            first,
            fs::read(c.join(name)).unwrap(),
            "{name} differs between TOML and JSON"
        );
    }

    // Time series: the start, then every 500 collisions up to 8000.
    let (h, rows) = table(&a, "series.csv");
    assert_eq!(
        h,
        [
            "t",
            "n_col",
            "dn_dt",
            "e_over_e0",
            "tau",
            "m1",
            "m2",
            "m3",
            "largest_cluster"
        ]
    );
    assert_eq!(rows.len(), 1 + 16);
    let cols: Vec<u64> = rows.iter().map(|r| r[1].parse().unwrap()).collect();
    assert_eq!(cols, (0..=16).map(|k| 500 * k).collect::<Vec<u64>>());
    assert_eq!(rows[0][2], "", "no rate without a previous row");
    assert_eq!(number(&rows[0][3]), 1.0, "E/E0 = 1 at the start");
    for w in rows.windows(2) {
        assert!(number(&w[1][0]) > number(&w[0][0]), "time increases");
        assert!(number(&w[1][2]) > 0.0, "rates are positive");
        assert!(number(&w[1][3]) < number(&w[0][3]), "the gas cools");
    }

    // Sample points: the start, the time sample, three collision samples.
    let (h, rows) = table(&a, "samples.csv");
    assert_eq!(
        h,
        [
            "n_col",
            "t",
            "tau",
            "e_over_e0",
            "haff_e_over_e0",
            "m1",
            "m2",
            "m3",
            "largest_cluster",
            "clusters",
            "largest_wraps"
        ]
    );
    assert_eq!(rows.len(), 5);
    for w in rows.windows(2) {
        assert!(number(&w[1][1]) > number(&w[0][1]), "samples in time order");
    }
    let (at_time, at_count): (Vec<_>, Vec<_>) = rows.iter().partition(|r| number(&r[1]) == 0.5);
    assert_eq!(at_time.len(), 1, "the time sample is exactly at t = 0.5");
    let ncol: Vec<&str> = at_count.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(ncol, ["0", "2000", "4000", "8000"]);

    // Cluster sizes add up to N at every sample.
    let (h, rows) = table(&a, "clusters.csv");
    assert_eq!(h, ["n_col", "t", "size", "clusters"]);
    let mut disks = std::collections::BTreeMap::<String, u64>::new();
    for r in &rows {
        *disks.entry(format!("{} {}", r[0], r[1])).or_default() +=
            r[2].parse::<u64>().unwrap() * r[3].parse::<u64>().unwrap();
    }
    assert_eq!(disks.len(), 5);
    assert!(disks.values().all(|&n| n == 400), "{disks:?}");

    // n(ρ*): α = 4 at all five samples, α = 7 at the start only; every histogram
    // counts N boxes; the start's α = 4 peak rescales to exactly 1.
    let (h, rows) = table(&a, "neighbourhood.csv");
    assert_eq!(
        h,
        [
            "alpha",
            "n_col",
            "t",
            "tau",
            "e_over_e0",
            "count",
            "density",
            "boxes",
            "rescaled"
        ]
    );
    let mut boxes = std::collections::BTreeMap::<(String, String, String), u64>::new();
    for r in &rows {
        *boxes
            .entry((r[0].clone(), r[1].clone(), r[2].clone()))
            .or_default() += r[7].parse::<u64>().unwrap();
    }
    assert_eq!(boxes.len(), 6, "{:?}", boxes.keys().collect::<Vec<_>>());
    assert!(boxes.values().all(|&n| n == 400));
    let start4 = rows.iter().filter(|r| number(&r[0]) == 4.0 && r[1] == "0");
    assert_eq!(start4.map(|r| number(&r[8])).fold(0.0, f64::max), 1.0);

    // P(σ_B): 4 sizes at 5 samples, exact and Monte Carlo, P within [0, 1].
    let (h, rows) = table(&a, "anti_percolation.csv");
    assert_eq!(
        h,
        [
            "n_col",
            "t",
            "tau",
            "e_over_e0",
            "sigma_b_over_sigma",
            "p_exact",
            "p_mc",
            "p_mc_std_error",
            "bullets"
        ]
    );
    assert_eq!(rows.len(), 5 * 4);
    for r in &rows {
        for k in [5, 6] {
            let p = number(&r[k]);
            assert!((0.0..=1.0).contains(&p), "P = {p}");
        }
        assert_eq!(r[8], "2000");
    }

    // Fig. 1 curves: both r_M, each from N_col = 0; the end file says how they ended.
    let (h, rows) = table(&a, "collision_curves.csv");
    assert_eq!(h, ["r_m", "tc", "t", "n_col", "dn_dt", "e_over_e0", "tau"]);
    assert!(rows.iter().any(|r| number(&r[0]) == 1.0) && rows.iter().any(|r| number(&r[0]) == 0.8));
    assert_eq!(rows.iter().filter(|r| r[3] == "0").count(), 2);
    let (h, rows) = table(&a, "collision_curves_end.csv");
    assert_eq!(
        h,
        [
            "r_m",
            "tc",
            "end",
            "t",
            "n_col",
            "e_over_e0",
            "collapse_t",
            "collapse_n_col"
        ]
    );
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0][2], "collisions");
    assert_eq!(rows[0][4], "4000");
    assert!(
        (number(&rows[0][5]) - 1.0).abs() < 1e-12,
        "the elastic curve keeps its energy"
    );

    // Figures and pictures are PNGs; the animation is a GIF.
    const PNG: &[u8] = b"\x89PNG\r\n\x1a\n";
    let pictures: Vec<String> = ["0000000000", "0000002000", "0000004000", "0000008000"]
        .iter()
        .map(|c| format!("config_ncol{c}.png"))
        .collect();
    for name in FIGURES.iter().map(|s| s.to_string()).chain(pictures) {
        let bytes = fs::read(a.join(&name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(bytes.starts_with(PNG), "{name} is not a PNG");
        assert!(bytes.ends_with(b"IEND\xaeB`\x82"), "{name} is truncated");
    }
    let gif = fs::read(a.join("cooling.gif")).unwrap();
    assert!(gif.starts_with(b"GIF89a"), "cooling.gif is not a GIF");
    assert_eq!(gif.last(), Some(&0x3b), "cooling.gif has no trailer");
    // Five frames: one image descriptor each (0x2c after a graphic control block).
    let frames = gif.windows(2).filter(|w| w == &[0x00, 0x2c]).count();
    assert!(frames >= 5, "{frames} frames");

    // Extended XYZ: N, a header with the periodic cell, N disk lines.
    let xyz = read(&a, "config_ncol0000008000.xyz");
    let lines: Vec<&str> = xyz.lines().collect();
    assert_eq!(lines[0], "400");
    assert_eq!(lines.len(), 402);
    assert!(
        lines[1].starts_with("Lattice=\"1e0 0 0 0 1e0 0 0 0 "),
        "{}",
        lines[1]
    );
    assert!(lines[1].contains("Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3"));
    assert!(lines[1].contains("pbc=\"T T F\"") && lines[1].contains("N_col=8000"));
    for l in &lines[2..] {
        let f: Vec<&str> = l.split(' ').collect();
        assert_eq!(f.len(), 8, "{l}");
        assert_eq!(f[0], "D");
        let (x, y) = (number(f[1]), number(f[2]));
        assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
        assert!((number(f[4]) - 0.0125).abs() < 1e-15, "radius = sigma / 2");
    }

    // The report lists every sample point.
    for c in ["2000", "4000", "8000"] {
        assert!(
            report
                .lines()
                .any(|l| l.split_whitespace().next() == Some(c)),
            "{report}"
        );
    }
    assert!(report.contains("Fig. 1 runs:"));
}

#[test]
fn a_scene_writes_only_what_it_asks_for() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("bare.toml");
    fs::write(
        &scene,
        "output = \"x\"\n[system]\nn = 100\nrho = 0.2\n[run]\ncollisions = 1000\n[outputs]\nseries = true\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    run(&scene, &out);
    let mut names: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(names, ["series.csv"]);
    let (h, rows) = table(&out, "series.csv");
    assert_eq!(h, ["t", "n_col", "dn_dt", "e_over_e0", "tau"]);
    // Default cadence: run.collisions / 200 = 5 collisions.
    assert_eq!(rows.len(), 1 + 200);
}
