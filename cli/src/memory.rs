//! The memory a plan needs, estimated before anything is built, and the memory the
//! machine has: a scene that cannot fit is refused with both numbers instead of
//! dying in an allocation failure part-way (`--force` runs it anyway).
//!
//! The estimate is an upper bound built from per-disk and per-pixel costs, each
//! rounded up from measurements of this program's peak resident memory (Linux
//! `VmHWM`) and of the engine's own [`granular::Simulation::heap_bytes`]:
//!
//! - the engine, about 100 bytes per disk (f64 state, cell lists and the event
//!   calendar), counted as [`ENGINE`], once per copy alive at the same time: the
//!   running simulation, the thermalised start kept for the Fig. 1 runs, and the
//!   copy a run keeps to land exactly on a time (a sample time, a time limit);
//! - what building and thermalising allocate besides ([`BUILD`]);
//! - at sample points, the snapshot of the state and the largest analysis
//!   ([`SAMPLE`]), and 8 bytes per disk per kept cluster size distribution
//!   (nothing for binned pictures, which read the engine in place);
//! - per pixel of a framed picture or animation frame (title and colour bar
//!   included: the size [`crate::picture::framed_size`] gives), the coverage and
//!   colour buffers (or the binned sums and window averages) and the encoded
//!   image ([`PIXEL`]), the figures' buffers ([`FIGURES`]) and the program itself
//!   ([`FIXED`]);
//! - the time series and Fig. 1 rows kept for the tables and figures.
//!
//! `cli/tests/outputs.rs` runs scenes of several sizes and checks that the peak the
//! program reports stays below the estimate and above a third of it. Every sum
//! saturates: an absurd scene gets an absurd number, refused, not an overflow.

use crate::plan::Plan;

/// Engine bytes per disk, per copy (`heap_bytes() / N` is 96–100; a unit test
/// checks this bound on the library in use).
pub const ENGINE: u64 = 112;
/// Bytes per disk that building and thermalising allocate besides the engine
/// (measured: 49).
pub const BUILD: u64 = 64;
/// Bytes per disk of a sample point: the snapshot (positions, velocities,
/// diameters: 40) and the largest analysis with its copy of the disks (measured:
/// 30–80 together).
pub const SAMPLE: u64 = 160;
/// Bytes per pixel of a configuration picture or animation frame: coverage (4),
/// colour (12) and RGB (3) buffers, the encoded image and the encoder's window
/// (binned: area and value sums, their window averages (16) and RGB).
pub const PIXEL: u64 = 28;
/// The program itself (measured: 4 MB for 100 disks and a time series).
pub const FIXED: u64 = 8 << 20;
/// The figures' RGB buffers and the font's glyph cache (measured: 5 MB).
pub const FIGURES: u64 = 12 << 20;
/// Bytes per kept time-series row and per Fig. 1 point.
pub const ROW: u64 = 128;

/// The estimate and what it is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Upper bound on the peak resident memory, in bytes.
    pub bytes: u64,
    /// Engine copies alive at the same time.
    pub engines: u64,
    /// The part of `bytes` for the pictures and animation frames.
    pub pictures: u64,
}

/// The bytes a picture or animation frame `pixels` wide of the plan's box takes.
fn picture_bytes(plan: &Plan, pixels: u32) -> u64 {
    let (w, h) = crate::picture::raster_size(pixels, plan.box_size);
    let (w, h) = crate::picture::framed_size(w, h);
    (w as u64).saturating_mul(h as u64).saturating_mul(PIXEL)
}

/// Estimates the peak memory of running `plan`.
pub fn estimate(plan: &Plan) -> Estimate {
    let n = plan.n as u64;
    let o = &plan.outputs;
    let curves = plan.curves.is_some();
    let lands_on_times = !plan.at_times.is_empty() || plan.time.is_some();
    // The running copy; the start kept for Fig. 1; the copy kept to land on a time
    // (in the main run or at a Fig. 1 run's time limit).
    let engines = 1 + curves as u64 + (curves || lands_on_times) as u64;
    let mut per_disk = engines * ENGINE + BUILD;
    // Profiles copy positions, velocities and masses (twice: their own and the
    // peculiar motion's): within a sample point's cost.
    let samples = plan.samples_copy_disks() || plan.frames_copy_disks() || o.profiles.is_some();
    if samples {
        per_disk += SAMPLE;
    }
    if o.clusters.is_some() {
        // The size distribution of the start and of every sample point.
        let kept = 1 + plan.at_collisions.len() as u64 + plan.at_times.len() as u64;
        per_disk = per_disk.saturating_add(kept.saturating_mul(8));
    }
    let mut bytes = FIXED.saturating_add(n.saturating_mul(per_disk));
    if o.figures {
        bytes = bytes.saturating_add(FIGURES);
    }
    // A picture is `pixels` wide and as tall as the box's aspect makes it, with
    // its title and colour bar; one picture and one frame are alive at a time.
    let pictures = o
        .pictures
        .map_or(0, |p| picture_bytes(plan, p.pixels))
        .saturating_add(o.animation.map_or(0, |a| picture_bytes(plan, a.pixels)));
    bytes = bytes.saturating_add(pictures);
    let series = o.series || o.figures;
    if series {
        let rows = (plan.collisions / plan.series_every).saturating_add(2);
        bytes = bytes.saturating_add(rows.saturating_mul(ROW));
    }
    if let Some(c) = &plan.curves {
        let runs = (c.r_m.len() as u64).saturating_mul(c.tc.len() as u64);
        let points = c.points.saturating_add(2).saturating_mul(runs);
        bytes = bytes.saturating_add(points.saturating_mul(ROW));
    }
    Estimate {
        bytes,
        engines,
        pictures,
    }
}

/// The memory available to a new program (Linux: `MemAvailable` of
/// /proc/meminfo), if the system says.
pub fn available() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    meminfo_field(&text, "MemAvailable:")
}

/// This process's peak resident memory so far (Linux: `VmHWM` of
/// /proc/self/status), if the system says.
pub fn peak() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    meminfo_field(&text, "VmHWM:")
}

/// A `NAME:   123 kB` line of /proc/meminfo or /proc/PID/status, in bytes.
fn meminfo_field(text: &str, name: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(name))?;
    let mut words = line[name.len()..].split_whitespace();
    let value: u64 = words.next()?.parse().ok()?;
    match words.next() {
        Some("kB") => Some(value * 1024),
        None => Some(value),
        Some(_) => None,
    }
}

/// Bytes in a short human form (MB below 1 GB, GB above).
pub fn human(bytes: u64) -> String {
    let mb = bytes as f64 / (1 << 20) as f64;
    if mb < 1024.0 {
        format!("{mb:.0} MB")
    } else {
        format!("{:.1} GB", mb / 1024.0)
    }
}

/// Whether a plan estimated at `need` bytes may run with `available` bytes free:
/// an error with both numbers when it cannot fit, unless `force`.
pub fn check(
    plan: &Plan,
    need: Estimate,
    available: Option<u64>,
    force: bool,
) -> Result<(), String> {
    let Some(free) = available else {
        return Ok(());
    };
    if need.bytes <= free || force {
        return Ok(());
    }
    // Named by what takes most of it: the disks, or the pictures.
    let (what, parts, advice) = if need.pictures.saturating_mul(2) > need.bytes {
        (
            "outputs.pictures.pixels / outputs.animation.pixels".to_string(),
            format!(
                "{} for the pictures and animation frames, as wide as `pixels` and as tall as \
                 the box's aspect makes them",
                human(need.pictures)
            ),
            "Give fewer pixels or a box closer to square",
        )
    } else {
        (
            format!("system.n = {}", plan.n),
            format!(
                "{} of the engine at {} bytes per disk, with the sampling and pictures asked for",
                match need.engines {
                    1 => "one copy".to_string(),
                    k => format!("{k} copies"),
                },
                ENGINE
            ),
            "Give fewer disks",
        )
    };
    Err(format!(
        "{what}: this scene needs about {} of memory ({parts}), but the machine has {} \
         available (MemAvailable in /proc/meminfo). {advice}, or pass --force to run it \
         anyway.",
        human(need.bytes),
        human(free)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use granular::{Restitution, Scene, Simulation};

    /// The engine's own count of its heap stays below ENGINE bytes per disk, at low
    /// and high density, in a square and in an elongated box.
    #[test]
    fn the_engine_constant_bounds_the_library_in_use() {
        for (n, rho, lx) in [
            (100, 0.01, 1.0),
            (2000, 0.25, 1.0),
            (2000, 0.7, 1.0),
            (20_000, 0.05, 1.0),
            (5000, 0.25, 4.0),
        ] {
            let scene = Scene::lattice(n, rho)
                .box_size(lx, 1.0)
                .restitution(Restitution::MomentumExchange(0.9));
            let sim = Simulation::new(&scene).unwrap();
            let per = sim.heap_bytes() as f64 / n as f64;
            assert!(
                per <= ENGINE as f64,
                "N = {n}, rho* = {rho}, box {lx}x1: {per:.1} bytes per disk > ENGINE = {ENGINE}"
            );
            assert!(
                per > 0.5 * ENGINE as f64,
                "ENGINE is far too generous: {per:.1}"
            );
        }
    }

    #[test]
    fn proc_fields_are_read_in_bytes() {
        let text = "MemTotal:       24000000 kB\nMemAvailable:   23822320 kB\n";
        assert_eq!(
            meminfo_field(text, "MemAvailable:"),
            Some(23_822_320 * 1024)
        );
        assert_eq!(meminfo_field(text, "MemFree:"), None);
        assert_eq!(
            meminfo_field("VmHWM:\t  65248 kB\n", "VmHWM:"),
            Some(65_248 * 1024)
        );
    }

    /// Binned pictures and frames read the engine in place: 10⁸ disks drawn only
    /// so are estimated at the engine, its build and the pixels (under 24 GB);
    /// drawn disk by disk they add the copy of the disks a sample point takes.
    #[test]
    fn binned_pictures_cost_no_memory_per_disk() {
        let plan = |render: &str| {
            let text = format!(
                "output = \"o\"\n[system]\nn = 100000000\nrho = 0.25\n[run]\ncollisions = 10\n\
                 [sampling]\nat_collisions = [10]\n\
                 [outputs.pictures]\npixels = 8192\nrender = \"{render}\"\n\
                 [outputs.animation]\npixels = 2048\nrender = \"{render}\"\n"
            );
            crate::plan::validate(crate::scene_file::parse(&text, "x.toml").unwrap(), None).unwrap()
        };
        let n = 100_000_000u64;
        let framed = |w: usize| {
            let (w, h) = crate::picture::framed_size(w, w);
            (w * h) as u64
        };
        let pixels = (framed(8192) + framed(2048)) * PIXEL;
        let binned = estimate(&plan("auto"));
        assert_eq!(binned.bytes, FIXED + n * (ENGINE + BUILD) + pixels);
        assert!(binned.bytes < 20 << 30, "{}", human(binned.bytes));
        let disks = estimate(&plan("disks"));
        assert_eq!(disks.bytes, binned.bytes + n * SAMPLE);
    }

    /// A long box's picture is as tall as its aspect makes it: 8192 pixels wide
    /// and 64 858 tall (64 963 with its title) are counted with their frame, and
    /// the refusal names the pictures, not the 100 disks.
    #[test]
    fn pictures_of_long_boxes_are_counted_whole_and_named() {
        let text = "output = \"o\"\n[system]\nn = 100\nsigma = 1.0\nbox = [28.28, 223.9]\n\
                    [run]\ncollisions = 10\n[sampling]\nat_collisions = [10]\n\
                    [outputs.pictures]\npixels = 8192\ncolour = \"speed\"\n";
        let plan =
            crate::plan::validate(crate::scene_file::parse(text, "x.toml").unwrap(), None).unwrap();
        let need = estimate(&plan);
        let (w, h) = crate::picture::raster_size(8192, [28.28, 223.9]);
        assert_eq!((w, h), (8192, 64_858));
        let (w, h) = crate::picture::framed_size(w, h);
        assert_eq!(need.pictures, (w * h) as u64 * PIXEL);
        assert!(need.pictures > 14 << 30, "{}", human(need.pictures));
        let err = check(&plan, need, Some(8 << 30), false).unwrap_err();
        assert!(
            err.starts_with(
                "outputs.pictures.pixels / outputs.animation.pixels: this scene needs about"
            ) && err.contains("for the pictures and animation frames")
                && err.contains("Give fewer pixels or a box closer to square, or pass --force"),
            "{err}"
        );
    }

    #[test]
    fn a_scene_that_cannot_fit_is_refused_unless_forced() {
        let text = "output = \"o\"\n[system]\nn = 200000000\nrho = 0.25\n[run]\ncollisions = 10\n";
        let plan =
            crate::plan::validate(crate::scene_file::parse(text, "x.toml").unwrap(), None).unwrap();
        let need = estimate(&plan);
        // One engine copy and its build: more than 20 GB for 2·10⁸ disks.
        assert_eq!(need.engines, 1);
        assert!(need.bytes > 20 << 30, "{}", human(need.bytes));
        let err = check(&plan, need, Some(8 << 30), false).unwrap_err();
        assert!(
            err.contains("needs about") && err.contains("8.0 GB available"),
            "{err}"
        );
        assert!(err.contains("--force"), "{err}");
        assert!(check(&plan, need, Some(8 << 30), true).is_ok());
        assert!(check(&plan, need, Some(need.bytes), false).is_ok());
        assert!(
            check(&plan, need, None, false).is_ok(),
            "no /proc/meminfo: no refusal"
        );
    }
}
