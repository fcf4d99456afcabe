//! How the program treats its outputs and limits: every file whole or absent (a
//! write that fails part-way leaves no truncated file), the output folder checked
//! before the work, time limits met exactly, and the memory estimate an upper bound
//! of the measured peak.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_granular"))
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "granular failed ({}): {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Header and rows of a CSV.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// Every file in `dir` is complete: PNGs end with IEND, GIFs with their trailer,
/// CSVs with a newline; no temporary file is left. (No folder: no file.)
fn all_complete(dir: &Path) -> Vec<String> {
    let mut names = Vec::new();
    let Ok(entries) = fs::read_dir(dir) else {
        return names;
    };
    for entry in entries {
        let name = entry.unwrap().file_name().into_string().unwrap();
        assert!(
            !name.ends_with(".partial"),
            "a temporary file is left: {name}"
        );
        let bytes = fs::read(dir.join(&name)).unwrap();
        if name.ends_with(".png") {
            assert!(
                bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.ends_with(b"IEND\xaeB`\x82"),
                "{name} is truncated ({} bytes)",
                bytes.len()
            );
        } else if name.ends_with(".gif") {
            assert!(
                bytes.starts_with(b"GIF89a") && bytes.last() == Some(&0x3b),
                "{name} is truncated ({} bytes)",
                bytes.len()
            );
        } else {
            assert!(bytes.ends_with(b"\n"), "{name} is truncated");
        }
        names.push(name);
    }
    names.sort();
    names
}

const SMALL: &str = "
[system]
n = 400
rho = 0.25
seed = 3
thermalise = 2.0

[restitution]
model = \"momentum_exchange\"
r_m = 0.9

[run]
collisions = 6000

[sampling]
at_collisions = [3000, 6000]
";

/// A full disk, imitated by a file size limit (`ulimit -f`, with SIGXFSZ ignored so
/// that a write past it fails with EFBIG instead of killing the program): the run
/// fails with a message and leaves only complete files.
#[test]
fn a_write_that_fails_part_way_leaves_no_truncated_file() {
    if Command::new("bash").arg("--version").output().is_err() {
        eprintln!("no bash: the file size limit cannot be set here");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        // A configuration picture larger than the limit, after a CSV below it.
        (
            "pictures",
            "[outputs]\nseries = true\n[outputs.pictures]\ncolour = \"speed\"\npixels = 900\n",
            48,
        ),
        // The animation grows past the limit frame by frame, after small pictures.
        (
            "animation",
            "[outputs]\n[outputs.pictures]\ncolour = \"speed\"\npixels = 128\n\
             [outputs.animation]\ncolour = \"speed\"\nframes = 40\npixels = 400\n",
            // KB: a frame is about 32 KB, a picture 27 KB, the whole GIF 1.3 MB.
            1000,
        ),
    ];
    for (what, outputs, kb) in cases {
        let scene = tmp.path().join(format!("{what}.toml"));
        fs::write(&scene, format!("{SMALL}{outputs}")).unwrap();
        let out = tmp.path().join(what);
        let o = Command::new("bash")
            .arg("-c")
            .arg(format!("trap '' XFSZ; ulimit -f {kb}; exec \"$0\" \"$@\""))
            .arg(env!("CARGO_BIN_EXE_granular"))
            .arg(&scene)
            .arg("--quiet")
            .arg("--output")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {}\n{err}", o.status);
        assert!(err.contains("File too large"), "{what}: {err}");
        let names = all_complete(&out);
        let kind = if what == "pictures" { ".png" } else { ".gif" };
        assert!(
            !names.iter().any(|n| n.ends_with(kind)),
            "{what}: a {kind} file is left: {names:?}"
        );
        if what == "animation" {
            // The pictures written before the failure are there, whole.
            assert!(
                names.contains(&"config_ncol0000003000.png".to_string()),
                "{names:?}"
            );
        }
    }
    // Without the limit the same scenes write their files whole.
    for what in ["pictures", "animation"] {
        let out = tmp.path().join(format!("{what}-free"));
        ok(&bin()
            .arg(tmp.path().join(format!("{what}.toml")))
            .arg("--quiet")
            .arg("--output")
            .arg(&out)
            .output()
            .unwrap());
        let names = all_complete(&out);
        assert!(names
            .iter()
            .any(|n| n.ends_with(".png") || n.ends_with(".gif")));
    }
}

/// A folder that cannot be created is reported before the scene is built and
/// thermalised (here a thermalisation of many seconds).
#[test]
fn the_output_folder_is_checked_before_the_work() {
    let tmp = tempfile::tempdir().unwrap();
    fs::write(tmp.path().join("a_file"), "").unwrap();
    let scene = tmp.path().join("slow.toml");
    let text = SMALL
        .replace("n = 400", "n = 40000")
        .replace("thermalise = 2.0", "thermalise = 2000.0");
    fs::write(&scene, format!("output = \"a_file/out\"\n{text}")).unwrap();
    let t0 = std::time::Instant::now();
    let o = bin().arg(&scene).current_dir(tmp.path()).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("output = \"a_file/out\": cannot create the folder"),
        "{err}"
    );
    assert!(
        !err.contains("thermalising"),
        "the scene was built before the folder was checked:\n{err}"
    );
    assert!(t0.elapsed().as_secs() < 20, "{:?}", t0.elapsed());
}

/// `--output` stands in for a missing `output`.
#[test]
fn output_may_be_left_to_the_command_line() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("s.toml");
    fs::write(&scene, format!("{SMALL}[outputs]\nseries = true\n")).unwrap();
    let out = tmp.path().join("given");
    ok(&bin()
        .arg(&scene)
        .args(["--quiet", "--output"])
        .arg(&out)
        .output()
        .unwrap());
    assert_eq!(all_complete(&out), ["series.csv"]);
}

/// Fig. 1 runs and the main run stop at their time limits exactly, and the limit
/// changes nothing before it.
#[test]
fn time_limits_are_met_exactly() {
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("limits.toml");
    // The main run's limit t = 1.05 and the curves' t = 0.83 both fall inside a
    // chunk of 200 collisions (about 0.02 time units here).
    let text = SMALL
        .replace("collisions = 6000", "collisions = 60000\ntime = 1.05")
        .replace("at_collisions = [3000, 6000]", "series_every = 200");
    let curves =
        "[collision_curves]\nr_m = [1.0, 0.9]\ncollisions = 60000\ntime = 0.83\npoints = 300\n";
    fs::write(&scene, format!("{text}[outputs]\nseries = true\n{curves}")).unwrap();
    let out = tmp.path().join("o");
    let report = ok(&bin()
        .arg(&scene)
        .args(["--quiet", "--output"])
        .arg(&out)
        .output()
        .unwrap());

    let (h, rows) = table(&out.join("series.csv"));
    let (t, n) = (column(&h, "t"), column(&h, "n_col"));
    let last = rows.last().unwrap();
    assert_eq!(last[t].parse::<f64>().unwrap(), 1.05, "main run: {last:?}");
    assert!(rows.len() > 10, "{} rows", rows.len());
    let before: Vec<u64> = rows[..rows.len() - 1]
        .iter()
        .map(|r| r[n].parse().unwrap())
        .collect();
    assert!(before.iter().enumerate().all(|(k, &c)| c == 200 * k as u64));

    let (h, rows) = table(&out.join("collision_curves_end.csv"));
    let (t, end) = (column(&h, "t"), column(&h, "end"));
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r[end], "time", "{r:?}");
        assert_eq!(r[t].parse::<f64>().unwrap(), 0.83, "Fig. 1 run: {r:?}");
    }
    let (h, rows) = table(&out.join("collision_curves.csv"));
    let (r_m, t, n) = (column(&h, "r_m"), column(&h, "t"), column(&h, "n_col"));
    for law in ["1e0", "9e-1"] {
        let curve: Vec<&Vec<String>> = rows.iter().filter(|r| r[r_m] == law).collect();
        let times: Vec<f64> = curve.iter().map(|r| r[t].parse().unwrap()).collect();
        assert_eq!(*times.last().unwrap(), 0.83, "r_M = {law}");
        assert!(times.iter().all(|&x| x <= 0.83), "r_M = {law}: {times:?}");
        assert!(curve.len() > 10, "r_M = {law}: {} points", curve.len());
        // Every point before the limit is on the chunk grid (200 collisions), or
        // the early point at half a chunk.
        let counts: Vec<u64> = curve.iter().map(|r| r[n].parse().unwrap()).collect();
        assert_eq!(counts[..3], [0, 100, 200], "r_M = {law}");
        for &c in &counts[2..counts.len() - 1] {
            assert_eq!(c % 200, 0, "r_M = {law}: {counts:?}");
        }
    }
    assert!(report.contains("reached its time limit"), "{report}");
}

/// The peak memory the program reports stays within its estimate, which is not
/// more than 3 times the peak, at four sizes with different outputs.
#[test]
fn the_memory_estimate_bounds_the_peak() {
    if !Path::new("/proc/self/status").exists() {
        eprintln!("no /proc: the peak is not measured here");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let scenes = [
        (2_000, "[outputs]\nseries = true\nfigures = true\n[outputs.pictures]\npixels = 600\n"),
        (
            40_000,
            "[outputs]\nseries = true\nxyz = true\n[outputs.clusters]\n[outputs.anti_percolation]\nexact = false\nmonte_carlo = true\n",
        ),
        (
            150_000,
            "[outputs]\nseries = true\n[collision_curves]\nr_m = [0.9]\ncollisions = 20000\ntime = 1.0\npoints = 4\n",
        ),
        // Binned pictures and frames (more disks than pixels): no copy of the disks.
        (
            300_000,
            "[outputs.pictures]\npixels = 400\n[outputs.animation]\npixels = 200\nframes = 3\n",
        ),
    ];
    for (n, outputs) in scenes {
        let scene = tmp.path().join(format!("m{n}.toml"));
        let text = SMALL
            .replace("n = 400", &format!("n = {n}"))
            .replace("thermalise = 2.0", "thermalise = 0.5")
            .replace("at_collisions = [3000, 6000]", "at_collisions = [6000]");
        fs::write(&scene, format!("{text}{outputs}")).unwrap();
        let report = ok(&bin()
            .arg(&scene)
            .arg("--quiet")
            .arg("--output")
            .arg(tmp.path().join(format!("o{n}")))
            .output()
            .unwrap());
        let line = report
            .lines()
            .find(|l| l.starts_with("peak memory "))
            .unwrap_or_else(|| panic!("no peak memory line:\n{report}"));
        // "peak memory 60 MB (estimated beforehand: at most 75 MB)"
        let mb: Vec<f64> = line
            .split_whitespace()
            .zip(line.split_whitespace().skip(1))
            .filter(|(_, unit)| *unit == "MB" || unit.starts_with("MB"))
            .map(|(v, _)| v.parse().unwrap())
            .collect();
        let [peak, estimate] = mb[..] else {
            panic!("{line}")
        };
        assert!(peak <= estimate, "N = {n}: {line}");
        assert!(
            estimate <= 3.0 * peak,
            "N = {n}: the estimate is too loose: {line}"
        );
    }
}
