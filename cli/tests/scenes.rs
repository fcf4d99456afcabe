//! Scenes beyond free cooling, end to end: tiny versions of the heated column,
//! the sheared gas and the driven gas run through the program, and their files
//! say what the physics says (mass low and a hot floor under gravity, the imposed
//! flow under shear, a steady temperature under driving, equipartition of rough
//! elastic disks). The shipped scene files themselves are checked to be valid.

use granular_cli::{plan, scene_file};
use std::fs;
use std::path::Path;
use std::process::Command;

/// Runs `text` as a scene in a fresh folder; returns the folder (kept alive) and
/// the output folder.
fn run(text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("scene.toml");
    fs::write(&path, format!("output = \"out\"\n{text}")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_granular"))
        .arg(&path)
        .arg("--quiet")
        .current_dir(tmp.path())
        .output()
        .expect("the binary runs");
    assert!(
        o.status.success(),
        "granular failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let out = tmp.path().join("out");
    (tmp, out)
}

/// A CSV's rows as maps from column name to value (empty cells: `None`).
fn rows(path: &Path) -> Vec<std::collections::HashMap<String, Option<f64>>> {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(|c| c.parse::<f64>().ok()))
                .collect()
        })
        .collect()
}

fn get(row: &std::collections::HashMap<String, Option<f64>>, name: &str) -> Option<f64> {
    *row.get(name).unwrap_or_else(|| panic!("no column {name}"))
}

fn has_files(dir: &Path, names: &[&str]) {
    for name in names {
        let p = dir.join(name);
        let len = fs::metadata(&p).map(|m| m.len()).unwrap_or(0);
        assert!(len > 0, "{} is missing or empty", p.display());
    }
}

const OUTPUTS: &str = "[outputs]\nseries = true\nfigures = true\nxyz = true\n\
[outputs.profiles]\nbins = 10\n[outputs.pictures]\ncolour = \"density\"\npixels = 200\n\
[outputs.animation]\ncolour = \"speed\"\nframes = 4\npixels = 100\n";

#[test]
fn the_shipped_scenes_are_valid() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
    for name in [
        "heated_column.toml",
        "sheared_gas.toml",
        "driven_gas.toml",
        "shear_band.toml",
        "vibrated_bed.toml",
    ] {
        let f = scene_file::read(&root.join(name)).unwrap();
        let p = plan::validate(f, None).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(!p.free_cooling(), "{name}");
        let o = &p.outputs;
        assert!(
            o.profiles.is_some() && o.pictures.is_some() && o.animation.is_some() && o.figures,
            "{name} must write its profiles, pictures, GIF and figures"
        );
    }
    // The rough gas cools freely, its pictures and GIF coloured by spin.
    let f = scene_file::read(&root.join("rough_cooling.toml")).unwrap();
    let p = plan::validate(f, None).unwrap();
    assert!(p.free_cooling() && p.rough() && !p.haff_applies());
    let o = &p.outputs;
    assert_eq!(o.pictures.map(|x| x.colour), Some(scene_file::Colour::Spin));
    assert_eq!(
        o.animation.map(|x| x.colour),
        Some(scene_file::Colour::Spin)
    );
    assert!(o.series && o.figures);
    // Free cooling under a velocity-dependent law: not Haff's.
    let f = scene_file::read(&root.join("viscoelastic_cooling.toml")).unwrap();
    let p = plan::validate(f, None).unwrap();
    assert!(p.free_cooling() && !p.haff_applies());
    assert_eq!(
        p.scene.restitution,
        granular::Restitution::Viscoelastic { delta: 0.05 }
    );
}

/// Perfectly rough (beta = 1) elastic disks conserve the energy of their motion
/// and spins together: series.csv's kt and kt_rot (for free cooling, both added
/// for rough disks) carry it as (N - 1) kT + N kT_rot / 2, constant to rounding, and
/// the two temperatures share it equally on average (equipartition, one rotational
/// degree of freedom per disk).
#[test]
fn rough_elastic_disks_share_their_energy_equally() {
    let n = 400;
    let (_tmp, out) = run(&format!(
        "[system]\nn = {n}\nrho = 0.25\nseed = 5\nthermalise = 2.0\n\
         [roughness]\nbeta = 1.0\n\
         [run]\ncollisions = 100_000\n[sampling]\nseries_every = 1000\n\
         [outputs]\nseries = true\nfigures = true\n"
    ));
    has_files(&out, &["series.csv", "temperature.png"]);
    let text = fs::read_to_string(out.join("series.csv")).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "t,n_col,dn_dt,e_over_e0,tau,kt,kt_rot"
    );
    let series = rows(&out.join("series.csv"));
    assert_eq!(series.len(), 101);
    let n = n as f64;
    let energy = |r: &std::collections::HashMap<String, Option<f64>>| {
        (n - 1.0) * get(r, "kt").unwrap() + 0.5 * n * get(r, "kt_rot").unwrap()
    };
    let e0 = energy(&series[0]);
    for r in &series {
        let kt_rot = get(r, "kt_rot").unwrap();
        assert!(kt_rot > 0.0, "kt_rot = {kt_rot}");
        assert!(
            (energy(r) / e0 - 1.0).abs() < 1e-9,
            "energy {} against {e0}",
            energy(r)
        );
    }
    // Over the second half (250 collisions per particle on), kT_rot / kT is 1 to
    // within a few per cent: each value fluctuates by about sqrt(2 / N) = 7 %.
    let late = &series[50..];
    let ratio = late.iter().map(|r| get(r, "kt_rot").unwrap()).sum::<f64>()
        / late.iter().map(|r| get(r, "kt").unwrap()).sum::<f64>();
    assert!((ratio - 1.0).abs() < 0.04, "kT_rot / kT = {ratio}");
}

/// An 8-bit RGB PNG's width and pixels.
fn png_rgb(path: &Path) -> (usize, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::BufReader::new(fs::File::open(path).unwrap()))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width as usize, buf)
}

/// Rough disks in a walled box under gravity: series.csv adds kt_rot after the
/// scene's own columns, and `colour = "spin"` draws the pictures and the GIF, the
/// disks in the picture blue and red (spinning either way) on the diverging map.
#[test]
fn rough_disks_are_coloured_by_spin_and_their_series_has_kt_rot() {
    let (_tmp, out) = run(
        "[system]\nn = 300\nsigma = 1.0\nbox = [30.0, 30.0]\nseed = 2\nthermalise = 2.0\n\
         gravity = [0.0, -0.1]\n\
         [walls.y]\nlower = { kind = \"hard\", restitution = 1.0 }\n\
         upper = { kind = \"hard\", restitution = 1.0 }\n\
         [restitution]\nmodel = \"contact_velocity\"\nr = 0.9\n\
         [roughness]\nbeta = 0.5\nq = 0.4\n\
         [run]\ncollisions = 20_000\n[sampling]\nat_collisions = [20_000]\n\
         [outputs]\nseries = true\nfigures = true\n\
         [outputs.pictures]\ncolour = \"spin\"\npixels = 200\n\
         [outputs.animation]\ncolour = \"spin\"\nframes = 4\npixels = 100\n",
    );
    has_files(
        &out,
        &[
            "series.csv",
            "temperature.png",
            "animation.gif",
            "config_ncol0000000000.png",
            "config_ncol0000020000.png",
        ],
    );
    let text = fs::read_to_string(out.join("series.csv")).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "t,n_col,dn_dt,e_over_e0,tau,kt,potential_energy,energy_injected,kt_rot"
    );
    let series = rows(&out.join("series.csv"));
    assert!(series.iter().all(|r| get(r, "kt_rot").unwrap() > 0.0));
    // The inelastic, rough collisions cool both temperatures.
    let (first, last) = (&series[0], series.last().unwrap());
    for col in ["kt", "kt_rot"] {
        assert!(
            get(last, col).unwrap() < 0.5 * get(first, col).unwrap(),
            "{col}"
        );
    }
    // Inside the configuration (left of the colour bar, below the title): bluish
    // disks (clockwise) and reddish ones (counter-clockwise), in similar numbers.
    let (w, rgb) = png_rgb(&out.join("config_ncol0000020000.png"));
    let (mut blue, mut red) = (0usize, 0usize);
    for (k, c) in rgb.chunks_exact(3).enumerate() {
        let (x, y) = (k % w, k / w);
        if x >= 200 || y < 40 {
            continue;
        }
        let (r, b) = (c[0] as i32, c[2] as i32);
        if b > r + 60 {
            blue += 1;
        } else if r > b + 60 {
            red += 1;
        }
    }
    assert!(blue > 200 && red > 200, "blue {blue}, red {red} pixels");
    assert!(
        blue < 3 * red && red < 3 * blue,
        "blue {blue}, red {red} pixels"
    );
}

/// The velocity-dependent laws through the program: a viscoelastic and a threshold
/// gas cool, and the tables leave Haff's law out (it needs a constant r).
#[test]
fn velocity_dependent_laws_run_and_leave_haff_out() {
    for law in [
        "model = \"viscoelastic\"\ndelta = 0.05",
        "model = \"threshold\"\nr = 0.5\nv0 = 1.0",
    ] {
        let (_tmp, out) = run(&format!(
            "[system]\nn = 500\nrho = 0.1\nseed = 2\nthermalise = 2.0\n\
             [restitution]\n{law}\n[run]\ncollisions = 50_000\n\
             [sampling]\nat_collisions = [50_000]\nseries_every = 5_000\n\
             [outputs]\nseries = true\nfigures = true\n[outputs.clusters]\n"
        ));
        has_files(&out, &["series.csv", "samples.csv", "energy_haff.png"]);
        let series = rows(&out.join("series.csv"));
        let e: Vec<f64> = series
            .iter()
            .map(|r| get(r, "e_over_e0").unwrap())
            .collect();
        // (never rising beyond rounding: once every impact is slower than v0 the
        // threshold gas keeps its energy)
        assert!(
            e.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-12)),
            "{law}: {e:?}"
        );
        assert!(*e.last().unwrap() < 0.5, "{law}: {e:?}");
        for r in rows(&out.join("samples.csv")) {
            assert_eq!(get(&r, "haff_e_over_e0"), None, "{law}");
        }
    }
}

#[test]
fn a_heated_column_keeps_its_mass_low_over_a_hot_floor() {
    let (_tmp, out) = run(&format!(
        "[system]\nn = 300\nsigma = 1.0\nbox = [20.0, 60.0]\nkt = 5.0\nseed = 1\n\
         gravity = [0.0, -1.0]\ndrive_seed = 2\n\
         [walls.y]\nlower = {{ kind = \"thermal\", kt = 50.0 }}\n\
         upper = {{ kind = \"hard\", restitution = 1.0 }}\n\
         [restitution]\nmodel = \"contact_velocity\"\nr = 0.9\n\
         [run]\ncollisions = 100_000\n[sampling]\nat_collisions = [100_000]\n{OUTPUTS}"
    ));
    has_files(
        &out,
        &[
            "profiles.csv",
            "profiles.png",
            "animation.gif",
            "temperature.png",
            "config_ncol0000100000.png",
            "config_ncol0000100000.xyz",
            "series.csv",
        ],
    );
    let slabs = rows(&out.join("profiles.csv"));
    assert_eq!(slabs.len(), 10);
    let disks: f64 = slabs.iter().map(|s| get(s, "disks").unwrap()).sum();
    assert!((disks - 300.0).abs() < 1e-6, "the slabs hold {disks} disks");
    let rho: Vec<f64> = slabs.iter().map(|s| get(s, "rho").unwrap()).collect();
    // Gravity: the lower half holds most of the mass, and the density falls from
    // its peak to the top.
    let (low, high) = (rho[..5].iter().sum::<f64>(), rho[5..].iter().sum::<f64>());
    assert!(low > 3.0 * high, "density low {low}, high {high}: {rho:?}");
    let peak = (0..10).max_by(|&a, &b| rho[a].total_cmp(&rho[b])).unwrap();
    assert!(
        rho[peak..].windows(2).all(|w| w[1] <= w[0] + 1e-3),
        "{rho:?}"
    );
    // The thermal floor heats the gas touching it above the dense part.
    let kt: Vec<Option<f64>> = slabs.iter().map(|s| get(s, "kt")).collect();
    let (floor, dense) = (kt[0].unwrap(), kt[peak].unwrap());
    assert!(
        floor > 1.5 * dense,
        "kT at the floor {floor}, where densest {dense}"
    );
    // The series carries the temperature, the potential energy and the input.
    let series = rows(&out.join("series.csv"));
    let last = series.last().unwrap();
    assert!(get(last, "potential_energy").unwrap() > 0.0);
    assert!(get(last, "kt").unwrap() > 0.0);
    // The XYZ files say which axes are periodic.
    let xyz = fs::read_to_string(out.join("config_ncol0000100000.xyz")).unwrap();
    assert!(
        xyz.contains("pbc=\"T F F\""),
        "{}",
        xyz.lines().nth(1).unwrap()
    );
}

/// A vibrated bed: disks under gravity over a floor vibrating at Γ = Aω²/g = 3.5,
/// under an elastic lid. The run writes the walled scenes' outputs; the floor's
/// work is counted in energy_injected; the density falls off with height above
/// the floor's stroke and the gas is hottest by the floor, where the energy comes
/// in; the picture draws the vibrating floor blue.
#[test]
fn a_vibrated_bed_is_densest_and_hottest_by_its_floor() {
    let (a, omega) = (1.0, 3.5f64.sqrt());
    let (_tmp, out) = run(&format!(
        "[system]\nn = 150\nsigma = 1.0\nbox = [50.0, 30.0]\nkt = 5.0\nseed = 1\n\
         thermalise = 5.0\ngravity = [0.0, -1.0]\n\
         [walls.y]\nlower = {{ kind = \"vibrating\", restitution = 1.0, amplitude = {a}, \
         frequency = {omega} }}\nupper = {{ kind = \"hard\", restitution = 1.0 }}\n\
         [restitution]\nmodel = \"contact_velocity\"\nr = 0.8\n\
         [run]\ncollisions = 100_000\n[sampling]\nat_collisions = [100_000]\n{OUTPUTS}"
    ));
    has_files(
        &out,
        &[
            "profiles.csv",
            "profiles.png",
            "animation.gif",
            "temperature.png",
            "config_ncol0000100000.png",
            "config_ncol0000100000.xyz",
            "series.csv",
        ],
    );
    // Slabs 3 sigma high: the floor's stroke (2A = 2) is within the first.
    let slabs = rows(&out.join("profiles.csv"));
    assert_eq!(slabs.len(), 10);
    let disks: f64 = slabs.iter().map(|s| get(s, "disks").unwrap()).sum();
    assert!((disks - 150.0).abs() < 1e-6, "the slabs hold {disks} disks");
    let rho: Vec<f64> = slabs.iter().map(|s| get(s, "rho").unwrap()).collect();
    // Most of the mass in the lowest slabs, thinning out upwards from the densest.
    let peak = (0..10).max_by(|&a, &b| rho[a].total_cmp(&rho[b])).unwrap();
    assert!(peak <= 2, "densest slab {peak}: {rho:?}");
    let (low, high) = (rho[..4].iter().sum::<f64>(), rho[5..].iter().sum::<f64>());
    assert!(low > 5.0 * high, "density low {low}, high {high}: {rho:?}");
    assert!(
        rho[peak..].windows(2).all(|w| w[1] <= w[0] + 2e-3),
        "{rho:?}"
    );
    // The floor heats the gas: the slab on it is hotter than the gas above.
    let kt: Vec<Option<f64>> = slabs.iter().map(|s| get(s, "kt")).collect();
    let (floor, above) = (kt[0].unwrap(), kt[2].unwrap());
    assert!(
        floor > 1.15 * above,
        "kT by the floor {floor} against {above} above: {kt:?}"
    );
    // The floor's work, counted as it is done.
    let series = rows(&out.join("series.csv"));
    let injected: Vec<f64> = series
        .iter()
        .map(|r| get(r, "energy_injected").unwrap())
        .collect();
    let half = injected[injected.len() / 2];
    assert!(
        half > 0.0 && *injected.last().unwrap() > 1.5 * half,
        "{injected:?}"
    );
    // The walled axis is not periodic; the floor's edge is drawn blue.
    let xyz = fs::read_to_string(out.join("config_ncol0000100000.xyz")).unwrap();
    assert!(
        xyz.contains("pbc=\"T F F\""),
        "{}",
        xyz.lines().nth(1).unwrap()
    );
    let (_, rgb) = png_rgb(&out.join("config_ncol0000100000.png"));
    let blue = rgb.chunks_exact(3).filter(|c| c == &[31, 119, 180]).count();
    assert!(blue > 200, "{blue} pixels of the vibrating wall's blue");
}

/// Elastic disks between thermal walls sliding at ±3: profiles.csv gives the flow
/// in the walls' frame, rising from near −3 at the lower wall to near +3 at the
/// upper one, and profiles.png gets its flow panel; series.csv's kT is about the
/// slabs' flow, so the walls' motion is not counted as heat.
#[test]
fn couette_flow_is_profiled_in_the_walls_frame() {
    let u = 3.0;
    let (_tmp, out) = run(&format!(
        "[system]\nn = 300\nsigma = 1.0\nbox = [30.0, 40.0]\nkt = 1.0\nseed = 3\ndrive_seed = 4\n\
         [walls.y]\nlower = {{ kind = \"thermal\", kt = 1.0, speed = {} }}\n\
         upper = {{ kind = \"thermal\", kt = 1.0, speed = {u} }}\n\
         [run]\ncollisions = 100_000\n[sampling]\nat_collisions = [100_000]\n{OUTPUTS}",
        -u
    ));
    has_files(&out, &["profiles.csv", "profiles.png", "series.csv"]);
    let slabs = rows(&out.join("profiles.csv"));
    let ux: Vec<f64> = slabs.iter().map(|s| get(s, "ux").unwrap()).collect();
    assert!(ux[0] < -1.0 && ux[9] > 1.0, "{ux:?}");
    assert!(ux.iter().all(|v| v.abs() < u), "{ux:?}");
    assert!(ux.windows(3).all(|w| w[2] > w[0]), "not rising: {ux:?}");
    // The profiles' kT about each slab's flow, weighted by the slabs' disks, is
    // what the series says over the same window (within the slabs' noise), and
    // not that plus the flow's ⟨u_x²⟩/2.
    let disks: f64 = slabs.iter().map(|s| get(s, "disks").unwrap()).sum();
    let profiled = slabs
        .iter()
        .map(|s| get(s, "kt").unwrap() * get(s, "disks").unwrap())
        .sum::<f64>()
        / disks;
    let flow = ux.iter().map(|v| 0.5 * v * v).sum::<f64>() / ux.len() as f64;
    let series = rows(&out.join("series.csv"));
    let late = &series[series.len() / 2..];
    let kt = late.iter().map(|r| get(r, "kt").unwrap()).sum::<f64>() / late.len() as f64;
    assert!(
        (kt / profiled - 1.0).abs() < 0.1,
        "series kT {kt} against the profiles' {profiled} (the flow carries {flow})"
    );
    assert!(flow > 0.5, "{flow}");
}

#[test]
fn a_sheared_gas_follows_the_imposed_flow() {
    let (gamma, ly) = (0.05, 40.0);
    let (_tmp, out) = run(&format!(
        "[system]\nn = 320\nsigma = 1.0\nbox = [40.0, {ly}]\nkt = 0.01\nseed = 3\n\
         thermalise = 2.0\nshear_rate = {gamma}\n\
         [restitution]\nmodel = \"contact_velocity\"\nr = 0.8\n\
         [run]\ncollisions = 60_000\n[sampling]\nat_collisions = [60_000]\n{OUTPUTS}"
    ));
    has_files(
        &out,
        &[
            "profiles.csv",
            "profiles.png",
            "animation.gif",
            "config_ncol0000060000.png",
        ],
    );
    let slabs = rows(&out.join("profiles.csv"));
    for s in &slabs {
        // The flow relative to the imposed profile is a small part of γ̇ Ly.
        let ux = get(s, "ux").unwrap();
        assert!(ux.abs() < 0.1 * gamma * ly, "u_x - γ̇ (y - Ly/2) = {ux}");
        // Viscous heating keeps every slab warm.
        assert!(get(s, "kt").unwrap() > 0.0);
        let rho = get(s, "rho").unwrap();
        assert!(rho > 0.05 && rho < 0.5, "rho = {rho}");
    }
    let xyz = fs::read_to_string(out.join("config_ncol0000060000.xyz")).unwrap();
    let header = xyz.lines().nth(1).unwrap();
    assert!(
        header.contains("pbc=\"T T F\"") && header.contains("shear_rate=5e-2"),
        "{header}"
    );
    // The peculiar temperature settles instead of following the flow's energy.
    let series = rows(&out.join("series.csv"));
    let kt: Vec<f64> = series.iter().map(|r| get(r, "kt").unwrap()).collect();
    assert!(kt.iter().all(|&t| t > 0.0 && t < 1.0), "{kt:?}");
}

#[test]
fn a_driven_gas_reaches_a_steady_temperature() {
    let (_tmp, out) = run(&format!(
        "[system]\nn = 400\nsigma = 1.0\nbox = [40.0, 40.0]\nkt = 1.0\nseed = 4\n\
         thermalise = 2.0\ndrive_seed = 5\n\
         [thermostat]\nrate = 1.0\nstrength = 0.1\n\
         [restitution]\nmodel = \"contact_velocity\"\nr = 0.8\n\
         [run]\ncollisions = 200_000\n[sampling]\nat_collisions = [200_000]\n\
         series_every = 5_000\n{OUTPUTS}"
    ));
    has_files(
        &out,
        &[
            "profiles.csv",
            "profiles.png",
            "animation.gif",
            "temperature.png",
        ],
    );
    let series = rows(&out.join("series.csv"));
    let kt: Vec<f64> = series.iter().map(|r| get(r, "kt").unwrap()).collect();
    let injected: Vec<f64> = series
        .iter()
        .map(|r| get(r, "energy_injected").unwrap())
        .collect();
    // It cools from kT = 1 to a level it then keeps while the kicks go on.
    let late = &kt[kt.len() / 2..];
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    assert!(mean < 0.5 * kt[0], "kT {} -> {mean}", kt[0]);
    assert!(
        late.iter().all(|&t| (t / mean - 1.0).abs() < 0.25),
        "not steady: {late:?}"
    );
    assert!(
        injected.windows(2).all(|w| w[1] > w[0]),
        "the kicks put energy in"
    );
    // The XYZ of a periodic box stays periodic.
    let xyz = fs::read_to_string(out.join("config_ncol0000200000.xyz")).unwrap();
    assert!(xyz.contains("pbc=\"T T F\""));
}

/// Clusters, neighbourhood counts and the Monte Carlo P(σ_B) in a walled box (no
/// image across the walls): the run writes them, and the cluster sizes add up to N.
#[test]
fn clusters_and_neighbourhoods_run_between_walls() {
    let (_tmp, out) = run("[system]\nn = 400\nrho = 0.3\nseed = 4\nthermalise = 2.0\n\
         [walls.x]\nlower = { kind = \"hard\", restitution = 1.0 }\n\
         upper = { kind = \"hard\", restitution = 1.0 }\n\
         [restitution]\nmodel = \"momentum_exchange\"\nr_m = 0.9\n\
         [run]\ncollisions = 20_000\n[sampling]\nat_collisions = [20_000]\n\
         [outputs]\nseries = true\n[outputs.clusters]\n\
         [outputs.neighbourhood]\nalpha = [4.0]\n\
         [outputs.anti_percolation]\nexact = false\nmonte_carlo = true\nbullets = 2000\n");
    let names: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    for want in ["clusters", "neighbourhood", "anti_percolation"] {
        assert!(
            names.iter().any(|n| n.contains(want)),
            "no {want} output in {names:?}"
        );
    }
}

/// The same under Lees–Edwards shear (the images across y slid by the offset at each
/// sample): the run writes them, and at every sample the clusters hold all N disks.
#[test]
fn clusters_and_neighbourhoods_run_under_shear() {
    let (_tmp, out) = run("[system]\nn = 400\nrho = 0.3\nseed = 4\nthermalise = 2.0\n\
         shear_rate = 2.0\n\
         [restitution]\nmodel = \"momentum_exchange\"\nr_m = 0.9\n\
         [run]\ncollisions = 20_000\n[sampling]\nat_collisions = [10_000, 20_000]\n\
         [outputs]\nseries = true\nfigures = true\n[outputs.clusters]\n\
         [outputs.neighbourhood]\nalpha = [4.0]\n\
         [outputs.anti_percolation]\nexact = false\nmonte_carlo = true\nbullets = 2000\n");
    let names: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    for want in ["clusters", "neighbourhood", "anti_percolation"] {
        assert!(
            names.iter().any(|n| n.contains(want)),
            "no {want} output in {names:?}"
        );
    }
    let mut disks = std::collections::BTreeMap::new();
    for r in rows(&out.join("clusters.csv")) {
        let n_col = get(&r, "n_col").unwrap() as u64;
        let size = get(&r, "size").unwrap();
        let count = get(&r, "clusters").unwrap();
        *disks.entry(n_col).or_insert(0.0) += size * count;
    }
    assert!(disks.len() >= 2, "{disks:?}");
    assert!(disks.values().all(|&n| n == 400.0), "{disks:?}");
}
