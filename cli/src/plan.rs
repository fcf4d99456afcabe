//! The validated plan of a study: the scene file with every value range-checked
//! and every default filled in. An invalid value is reported as
//! `field = value: must be …`, naming the field as it is written in the file (a
//! wall, checked by the library as the file is read, as `walls.y.lower: ` and the
//! library's words: [`crate::scene_file`]).

use crate::scene_file::{self, Colour, Lattice, Render, SceneFile};
use granular::rules;
use granular::{Arrangement, Restitution, Roughness, Scene, Sizes, Thermostat, Walls};
use std::fmt::Display;
use std::path::PathBuf;

/// Where the output folder was named, for messages about it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OutputFrom {
    /// The scene file's `output`.
    Scene,
    /// The command line's `--output`.
    CommandLine,
}

impl OutputFrom {
    /// How the user wrote the folder, e.g. `output = "out"` or `--output out`.
    pub fn describe(&self, dir: &std::path::Path) -> String {
        match self {
            OutputFrom::Scene => format!("output = {:?}", dir.display().to_string()),
            OutputFrom::CommandLine => format!("--output {}", dir.display()),
        }
    }
}

/// What to run and what to write, checked.
#[derive(Clone, Debug)]
pub struct Plan {
    pub output: PathBuf,
    pub output_from: OutputFrom,
    /// The initial arrangement asked for (its name in messages).
    pub lattice: Lattice,
    pub scene: Scene,
    pub n: usize,
    pub sigma: f64,
    pub box_size: [f64; 2],
    pub restitution: Restitution,
    pub tc: f64,
    /// The disks' roughness, for rough disks only (`None`: smooth, also for
    /// `[roughness]` with beta = -1).
    pub roughness: Option<Roughness>,
    pub collisions: u64,
    pub time: Option<f64>,
    pub max_events_per_collision: u64,
    /// Sample points in collisions and in time (each sorted, no duplicates).
    pub at_collisions: Vec<u64>,
    pub at_times: Vec<f64>,
    pub series_every: u64,
    pub outputs: Outputs,
    pub curves: Option<Curves>,
}

#[derive(Clone, Debug)]
pub struct Outputs {
    pub series: bool,
    /// Bond gap when cluster moments are asked for.
    pub clusters: Option<f64>,
    pub neighbourhood: Option<Neighbourhood>,
    pub anti_percolation: Option<AntiPercolation>,
    pub pictures: Option<Pictures>,
    pub animation: Option<Animation>,
    pub profiles: Option<Profiles>,
    pub xyz: bool,
    pub figures: bool,
}

/// Profiles along y, averaged over the configurations at `from`, `from + every`, …
#[derive(Clone, Copy, Debug)]
pub struct Profiles {
    pub bins: u32,
    pub from: u64,
    pub every: u64,
}

#[derive(Clone, Debug)]
pub struct Neighbourhood {
    /// At the sample points.
    pub alpha: Vec<f64>,
    /// At the thermalised start: `alpha` and the homogeneous-only values.
    pub start_alpha: Vec<f64>,
}

#[derive(Clone, Debug)]
pub struct AntiPercolation {
    pub exact: bool,
    /// Bullets per size for the Monte Carlo estimate, if asked for.
    pub monte_carlo: Option<usize>,
    /// Bullet diameters in units of σ.
    pub sizes: Vec<f64>,
}

#[derive(Clone, Copy, Debug)]
pub struct Pictures {
    pub colour: Colour,
    pub pixels: u32,
    /// Binned into pixels (`render`, with `auto` decided), not drawn disk by disk.
    pub binned: bool,
}

#[derive(Clone, Copy, Debug)]
pub struct Animation {
    pub colour: Colour,
    pub frames: u32,
    pub pixels: u32,
    pub delay: u16,
    pub binned: bool,
}

#[derive(Clone, Debug)]
pub struct Curves {
    pub r_m: Vec<f64>,
    pub collisions: u64,
    pub time: f64,
    pub points: u64,
    /// One family of curves per t_c.
    pub tc: Vec<f64>,
}

impl Plan {
    /// Whether anything is measured at the sample points.
    pub fn analyses_samples(&self) -> bool {
        let o = &self.outputs;
        o.clusters.is_some()
            || o.neighbourhood.is_some()
            || o.anti_percolation.is_some()
            || o.pictures.is_some()
            || o.xyz
    }

    /// Whether the disks are copied out of the engine at the sample points (for the
    /// analyses, XYZ files and pictures drawn disk by disk; binned pictures read
    /// the engine's state in place).
    pub fn samples_copy_disks(&self) -> bool {
        let o = &self.outputs;
        o.clusters.is_some()
            || o.neighbourhood.is_some()
            || o.anti_percolation.is_some()
            || o.pictures.is_some_and(|p| !p.binned)
            || o.xyz
    }

    /// Whether the animation's frames copy the disks out of the engine (drawn disk
    /// by disk).
    pub fn frames_copy_disks(&self) -> bool {
        self.outputs.animation.is_some_and(|a| !a.binned)
    }

    /// Whether the scene is the paper's kind: free cooling in a doubly periodic box
    /// (no walls, field, driving or shear).
    pub fn free_cooling(&self) -> bool {
        let s = &self.scene;
        self.periodic() && s.gravity == [0.0; 2] && s.thermostat.is_none()
    }

    /// Whether the disks are rough (they spin, and the series and pictures can
    /// show it).
    pub fn rough(&self) -> bool {
        self.roughness.is_some()
    }

    /// Whether Haff's law describes the cooling: free cooling of smooth disks under
    /// a constant law (rough disks also lose energy to, and through, their spins; a
    /// velocity-dependent restitution cools as t^{-5/3}).
    pub fn haff_applies(&self) -> bool {
        self.free_cooling() && !self.rough() && !self.scene.restitution.is_velocity_dependent()
    }

    /// Whether the box has plain periodic images on both axes (no walls, no
    /// sliding Lees-Edwards boundary): what the structural metrics need.
    pub fn periodic(&self) -> bool {
        self.scene.walls == Walls::default() && self.scene.shear_rate == 0.0
    }
}

/// What surrounds the disks: walls, gravity, shear and the thermostat, checked
/// against each other.
struct Surroundings {
    walls: Walls,
    gravity: [f64; 2],
    shear_rate: f64,
    thermostat: Option<Thermostat>,
    drive_seed: u64,
}

fn surroundings(f: &SceneFile) -> Result<Surroundings, String> {
    // Each wall was checked by the library as the file was read.
    let walls = f.walls.as_ref().map_or(Walls::default(), |w| w.walls());
    if f.walls.is_some() && walls == Walls::default() {
        return Err(
            "walls: give `x` and/or `y` (an axis without walls is periodic), or remove [walls]"
                .into(),
        );
    }
    let gravity = f.system.gravity.unwrap_or([0.0; 2]);
    for (k, (g, axis, walled)) in [
        (gravity[0], "x", walls.x.is_some()),
        (gravity[1], "y", walls.y.is_some()),
    ]
    .into_iter()
    .enumerate()
    {
        let field = format!("system.gravity[{k}]");
        rule(&field, g, &rules::GRAVITY)?;
        need(
            &field,
            g,
            g == 0.0 || walled,
            &format!("0 unless [walls.{axis}] bounds {axis} (along a periodic axis the disks would fall forever)"),
        )?;
    }
    let shear_rate = f.system.shear_rate.unwrap_or(0.0);
    rule("system.shear_rate", shear_rate, &rules::SHEAR_RATE)?;
    need(
        "system.shear_rate",
        shear_rate,
        shear_rate == 0.0 || walls == Walls::default(),
        "0 in a scene with [walls] (Lees-Edwards shear needs both axes periodic)",
    )?;
    // Its ranges are the library's, checked when the scene is built.
    let thermostat = f.thermostat;
    Ok(Surroundings {
        walls,
        gravity,
        shear_rate,
        thermostat,
        drive_seed: f.system.drive_seed.unwrap_or(0),
    })
}

/// The exact P(σ_B), an area integrated over a torus whose images are not offset,
/// cannot describe a box with walls or a sliding boundary: refused, not computed
/// wrongly. Clusters, neighbourhoods and the Monte Carlo P(σ_B) take both (no image
/// across a wall; across a sliding boundary the images slid by the Lees-Edwards
/// offset).
fn refuse_periodic_only(f: &SceneFile, sur: &Surroundings) -> Result<(), String> {
    let o = &f.outputs;
    // (the scene's boundary, what the exact P needs, what the Monte Carlo takes)
    let boundary = if sur.shear_rate != 0.0 {
        Some((
            "Lees-Edwards shear (system.shear_rate)",
            "a doubly periodic box whose images are not offset",
            "a sliding boundary",
        ))
    } else if sur.walls != Walls::default() {
        Some(("walls", "a doubly periodic box", "walls"))
    } else {
        None
    };
    if let (Some((what, needs, takes)), Some(a)) = (boundary, &o.anti_percolation) {
        if a.exact {
            return Err(format!(
                "outputs.anti_percolation.exact: not available in a scene with {what}: the exact \
                 P(sigma_B) integrates over {needs} (set exact = false and monte_carlo = true \
                 for the Monte Carlo estimate, which takes {takes})"
            ));
        }
    }
    Ok(())
}

/// `[restitution]`: the library's form of the law (the model and exactly the
/// values it takes, checked by the law's rules), its refusals named as the file
/// writes them.
fn restitution_law(r: &granular::LawForm) -> Result<Restitution, String> {
    match r.law() {
        Ok((law, _)) => Ok(law),
        Err(granular::LawFormError::Shape(m)) => Err(format!("restitution.{m}")),
        Err(granular::LawFormError::Range(e)) => Err(library_error(&e)),
    }
}

/// The scene file's key (or the command line's option) of every parameter the
/// library names in `SceneError::InvalidParameter`, so that its refusals name the
/// field as the user wrote it: the one table from the core's names to the file's.
const CORE_KEYS: &[(&str, &str)] = &[
    ("box_size[0]", "system.box[0]"),
    ("box_size[1]", "system.box[1]"),
    ("rho", "system.rho"),
    ("sigma", "system.sigma"),
    ("mass", "system.mass"),
    ("kt", "system.kt"),
    ("thermalise", "system.thermalise"),
    ("gravity[0]", "system.gravity[0]"),
    ("gravity[1]", "system.gravity[1]"),
    ("shear_rate", "system.shear_rate"),
    ("restitution r", "restitution.r"),
    ("momentum exchange r_M", "restitution.r_m"),
    ("threshold law r", "restitution.r"),
    ("threshold law v0", "restitution.v0"),
    ("viscoelastic delta", "restitution.delta"),
    ("tc", "restitution.tc"),
    ("roughness.beta", "roughness.beta"),
    ("roughness.q", "roughness.q"),
    ("thermostat.rate", "thermostat.rate"),
    ("thermostat.strength", "thermostat.strength"),
    ("walls.x.lower", "walls.x.lower"),
    ("walls.x.upper", "walls.x.upper"),
    ("walls.y.lower", "walls.y.lower"),
    ("walls.y.upper", "walls.y.upper"),
    ("precision", "--precision"),
];

/// Where `[collision_curves]` gives the Fig. 1 runs' laws, its keys take the
/// place of `[restitution]`'s.
const CURVE_KEYS: &[(&str, &str)] = &[
    ("momentum exchange r_M", "collision_curves.r_m"),
    ("tc", "collision_curves.tc"),
];

/// The scene file's key for a parameter the library names, looked up in
/// `first` and then in [`CORE_KEYS`] (the library's own name when neither knows
/// it).
fn file_key<'a>(core_name: &'a str, first: &'a [(&'a str, &'a str)]) -> &'a str {
    first
        .iter()
        .chain(CORE_KEYS)
        .find(|(core, _)| *core == core_name)
        .map_or(core_name, |(_, key)| key)
}

/// The library's refusal of a scene, naming the field as the user wrote it:
/// `key = value: must be …` for a parameter (a precision by its name, as
/// `--precision` takes it), the library's own message otherwise.
pub fn library_error(e: &granular::SceneError) -> String {
    library_error_in(e, &[])
}

/// [`library_error`], with the keys of `first` before the scene's.
fn library_error_in(e: &granular::SceneError, first: &[(&str, &str)]) -> String {
    match e {
        granular::SceneError::InvalidParameter {
            name,
            value,
            allowed,
        } => {
            let key = file_key(name, first);
            let precision = [
                granular::Precision::F32,
                granular::Precision::F64,
                granular::Precision::DoubleDouble,
            ]
            .into_iter()
            .find(|p| *name == "precision" && p.significand_bits() as f64 == *value);
            match precision {
                Some(p) => format!("{key} {}: must be {allowed}", precision_name(p)),
                None => format!("{key} = {value}: must be {allowed}"),
            }
        }
        e => e.to_string(),
    }
}

/// A precision as `--precision` takes it.
pub fn precision_name(p: granular::Precision) -> &'static str {
    match p {
        granular::Precision::F32 => "f32",
        granular::Precision::F64 => "f64",
        granular::Precision::DoubleDouble => "double-double",
    }
}

fn need(field: &str, value: impl Display, ok: bool, allowed: &str) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("{field} = {value}: must be {allowed}"))
    }
}

fn finite(x: f64) -> bool {
    x.is_finite()
}

/// The library's rule for a parameter (`granular::rules`: the range stated once, for
/// every surface), with the message naming the file's key.
fn rule(field: &str, value: f64, r: &granular::rules::Rule) -> Result<(), String> {
    need(field, value, r.allows(value), r.allowed)
}

/// Half the smaller box side over σ: every distance a metric looks out to, in units
/// of σ, must stay below it.
fn reach_limit(box_size: [f64; 2], sigma: f64) -> f64 {
    0.5 * box_size[0].min(box_size[1]) / sigma
}

/// The widest disk, in pixels, that `render = "binned"` takes: binning averages
/// over 4σ, and for wider disks that window (beyond 32 pixels) costs more than the
/// disks drawn one by one would show.
pub const BINNED_MAX_DISK_PIXELS: f64 = 8.0;

/// Whether the configuration is binned into a picture `pixels` wide: as `render`
/// asks, and with `auto` when the disks outnumber the picture's pixels (where no
/// disk can have a pixel of its own).
fn binned(
    field: &str,
    render: Render,
    n: usize,
    sigma: f64,
    box_size: [f64; 2],
    pixels: u32,
) -> Result<bool, String> {
    let (w, h) = crate::picture::raster_size(pixels, box_size);
    match render {
        Render::Disks => Ok(false),
        Render::Auto => Ok(n > w * h),
        Render::Binned => {
            let wide = sigma * w as f64 / box_size[0];
            need(
                field,
                "\"binned\"",
                wide <= BINNED_MAX_DISK_PIXELS,
                &format!(
                    "\"disks\" or \"auto\" here: the disks are {wide:.1} pixels wide (sigma \
                     times pixels over the box width), and binning, which averages over 4 sigma, \
                     takes disks at most {BINNED_MAX_DISK_PIXELS} pixels wide"
                ),
            )?;
            Ok(true)
        }
    }
}

/// A picture (or frame) `pixels` wide of the box stays within
/// [`crate::picture::MAX_SIDE`] pixels a side with its title: a long box would
/// otherwise size buffers past any memory (or past GIF's 16-bit sizes).
fn picture_fits(field: &str, pixels: u32, box_size: [f64; 2], what: &str) -> Result<(), String> {
    let tall = crate::picture::framed_height(pixels, box_size);
    need(
        field,
        pixels,
        tall <= crate::picture::MAX_SIDE as f64,
        &format!(
            "such that {what} are at most {} pixels tall: the box's aspect (box[1]/box[0] = \
             {:.3e}) makes them {tall:.3e} pixels tall with their title (give fewer pixels or \
             a box closer to square)",
            crate::picture::MAX_SIDE,
            box_size[1] / box_size[0]
        ),
    )
}

/// Above this many disks XYZ files are written only when asked for (`xyz_large`).
pub const XYZ_LARGE: usize = 10_000_000;

/// Checks every value of the scene file and fills in the defaults. `output`, the
/// command line's `--output`, replaces the file's `output`, which is then optional.
pub fn validate(f: SceneFile, output: Option<PathBuf>) -> Result<Plan, String> {
    let s = &f.system;
    let (output, output_from) =
        match (output, &f.output) {
            (Some(dir), _) => {
                need(
                    "--output",
                    format!("{:?}", dir.display().to_string()),
                    !dir.as_os_str().is_empty(),
                    "a folder name",
                )?;
                (dir, OutputFrom::CommandLine)
            }
            (None, Some(dir)) => {
                need(
                    "output",
                    format!("{dir:?}"),
                    !dir.trim().is_empty(),
                    "a folder name",
                )?;
                (PathBuf::from(dir), OutputFrom::Scene)
            }
            (None, None) => return Err(
                "output: missing: name the output folder in the scene file (`output = \"DIR\"`, \
                 before the first table) or on the command line (`--output DIR`)"
                    .into(),
            ),
        };
    need("system.n", s.n, s.n >= 2, ">= 2")?;
    need(
        "system.n",
        s.n,
        s.n <= granular::MAX_DISKS as u64,
        &format!("<= {} (the library's maximum)", granular::MAX_DISKS),
    )?;
    let n = s.n as usize;
    for (k, &side) in s.box_size.iter().enumerate() {
        rule(&format!("system.box[{k}]"), side, &rules::BOX_SIDE)?;
    }
    let area = s.box_size[0] * s.box_size[1];
    let sizes;
    let sigma = match (s.rho, s.sigma) {
        (Some(rho), None) => {
            // ρ* above hexagonal close packing (ν = π/(2√3)) cannot be placed.
            need("system.rho", rho, finite(rho) && rho > 0.0 && rho < 1.1547, "in (0, 1.1547) (below close packing)")?;
            sizes = Sizes::Density { rho, mass: s.mass };
            (rho * area / n as f64).sqrt()
        }
        (None, Some(sigma)) => {
            rule("system.sigma", sigma, &rules::DIAMETER)?;
            sizes = Sizes::Diameter { sigma, mass: s.mass };
            sigma
        }
        (Some(_), Some(_)) => return Err("system: give either `rho` or `sigma`, not both".into()),
        (None, None) => return Err("system: give the disk size as `rho` (reduced density N sigma^2 / A) or `sigma` (diameter)".into()),
    };
    rule("system.mass", s.mass, &rules::MASS)?;
    need(
        "system.kt",
        s.kt,
        finite(s.kt) && s.kt > 0.0,
        "finite and > 0",
    )?;
    rule("system.thermalise", s.thermalise, &rules::THERMALISE)?;

    let restitution = restitution_law(&f.restitution)?;
    let r = &f.restitution;

    // The table as written goes to the library, which checks its ranges (also at
    // beta = -1, smooth); the plan keeps it for rough disks only.
    let roughness_asked = f.roughness;
    let roughness = roughness_asked.filter(Roughness::is_rough);

    let run = &f.run;
    need(
        "run.collisions",
        run.collisions,
        run.collisions >= 1,
        ">= 1",
    )?;
    if let Some(t) = run.time {
        need("run.time", t, finite(t) && t > 0.0, "finite and > 0")?;
    }
    let max_events_per_collision = run.max_events_per_collision.unwrap_or(100);
    need(
        "run.max_events_per_collision",
        max_events_per_collision,
        (2..=1_000_000).contains(&max_events_per_collision),
        "in [2, 1000000]",
    )?;

    let sm = &f.sampling;
    let mut at_collisions = sm.at_collisions.clone();
    for &c in &at_collisions {
        need(
            "sampling.at_collisions",
            c,
            c >= 1 && c <= run.collisions,
            &format!("in [1, run.collisions = {}]", run.collisions),
        )?;
    }
    at_collisions.sort_unstable();
    at_collisions.dedup();
    let mut at_times = sm.at_times.clone();
    for &t in &at_times {
        let hi = run.time.unwrap_or(f64::INFINITY);
        need(
            "sampling.at_times",
            t,
            finite(t) && t > 0.0 && t <= hi,
            &match run.time {
                Some(h) => format!("in (0, run.time = {h}]"),
                None => "finite and > 0".into(),
            },
        )?;
    }
    at_times.sort_by(f64::total_cmp);
    at_times.dedup();
    let series_every = sm.series_every.unwrap_or((run.collisions / 200).max(1));
    need(
        "sampling.series_every",
        series_every,
        series_every >= 1 && series_every <= run.collisions,
        &format!("in [1, run.collisions = {}]", run.collisions),
    )?;
    need(
        "sampling.series_every",
        series_every,
        run.collisions / series_every <= 1_000_000,
        &format!(
            ">= run.collisions / 1000000 = {} (at most 10^6 rows)",
            run.collisions.div_ceil(1_000_000)
        ),
    )?;

    let sur = surroundings(&f)?;
    refuse_periodic_only(&f, &sur)?;

    let limit = reach_limit(s.box_size, sigma);
    let o = &f.outputs;
    let clusters = match &o.clusters {
        Some(c) => {
            need(
                "outputs.clusters.gap",
                c.gap,
                finite(c.gap) && c.gap >= 0.0 && 1.0 + c.gap < limit,
                &format!(
                    "in [0, {:.4}) (bond cutoff (1 + gap) sigma below half the box side)",
                    limit - 1.0
                ),
            )?;
            Some(c.gap)
        }
        None => None,
    };
    let neighbourhood = match &o.neighbourhood {
        Some(nb) => {
            if nb.alpha.is_empty() && nb.homogeneous_alpha.is_empty() {
                return Err(
                    "outputs.neighbourhood.alpha: give at least one alpha (R = alpha sigma)".into(),
                );
            }
            for (field, list) in [
                ("outputs.neighbourhood.alpha", &nb.alpha),
                (
                    "outputs.neighbourhood.homogeneous_alpha",
                    &nb.homogeneous_alpha,
                ),
            ] {
                for &a in list {
                    need(
                        field,
                        a,
                        finite(a) && a > 0.0 && a < limit,
                        &format!("in (0, {limit:.4}) (R = alpha sigma below half the box side)"),
                    )?;
                    // The densities written are counts over pi alpha^2, the
                    // largest N / (pi alpha^2): too small an alpha makes them inf.
                    let densest = n as f64 / (std::f64::consts::PI * a * a);
                    need(
                        field,
                        format!("{a:e}"),
                        densest.is_finite(),
                        &format!(
                            "larger than about {:.1e}, so that the densities count / (pi \
                             alpha^2) written for it stay finite",
                            (n as f64 / std::f64::consts::PI).sqrt() / f64::MAX.sqrt()
                        ),
                    )?;
                }
            }
            let mut start_alpha = nb.alpha.clone();
            for &a in &nb.homogeneous_alpha {
                if !start_alpha.contains(&a) {
                    start_alpha.push(a);
                }
            }
            start_alpha.sort_by(f64::total_cmp);
            let mut alpha = nb.alpha.clone();
            alpha.sort_by(f64::total_cmp);
            alpha.dedup();
            Some(Neighbourhood { alpha, start_alpha })
        }
        None => None,
    };
    let anti_percolation = match &o.anti_percolation {
        Some(ap) => {
            if !ap.exact && !ap.monte_carlo {
                return Err(
                    "outputs.anti_percolation: set `exact` and/or `monte_carlo` to true".into(),
                );
            }
            // Covering disks of diameter σ + σ_B must stay below half the box side.
            let max_ok = limit - 1.0;
            need(
                "outputs.anti_percolation.step",
                ap.step,
                finite(ap.step) && ap.step > 0.0,
                "finite and > 0 (in units of sigma)",
            )?;
            need(
                "outputs.anti_percolation.max",
                ap.max,
                finite(ap.max) && ap.max >= ap.step && ap.max < max_ok,
                &format!(
                    "in [step = {}, {max_ok:.4}) (sigma + sigma_B below half the box side)",
                    ap.step
                ),
            )?;
            let count = (ap.max / ap.step + 1e-9).floor() as u64;
            need(
                "outputs.anti_percolation.step",
                ap.step,
                count <= 1000,
                "at least max / 1000 (at most 1000 bullet sizes)",
            )?;
            let sizes = (1..=count).map(|k| k as f64 * ap.step).collect();
            let monte_carlo = if ap.monte_carlo {
                need(
                    "outputs.anti_percolation.bullets",
                    ap.bullets,
                    (1..=100_000_000).contains(&ap.bullets),
                    "in [1, 100000000]",
                )?;
                Some(ap.bullets as usize)
            } else {
                None
            };
            Some(AntiPercolation {
                exact: ap.exact,
                monte_carlo,
                sizes,
            })
        }
        None => None,
    };
    let pictures = match &o.pictures {
        Some(p) => {
            need(
                "outputs.pictures.pixels",
                p.pixels,
                (64..=8192).contains(&p.pixels),
                "in [64, 8192]",
            )?;
            picture_fits(
                "outputs.pictures.pixels",
                p.pixels,
                s.box_size,
                "the pictures",
            )?;
            Some(Pictures {
                colour: p.colour,
                pixels: p.pixels,
                binned: binned(
                    "outputs.pictures.render",
                    p.render,
                    n,
                    sigma,
                    s.box_size,
                    p.pixels,
                )?,
            })
        }
        None => None,
    };
    let animation = match &o.animation {
        Some(a) => {
            need(
                "outputs.animation.frames",
                a.frames,
                (2..=5000).contains(&a.frames),
                "in [2, 5000]",
            )?;
            need(
                "outputs.animation.pixels",
                a.pixels,
                (64..=2048).contains(&a.pixels),
                "in [64, 2048]",
            )?;
            picture_fits(
                "outputs.animation.pixels",
                a.pixels,
                s.box_size,
                "the frames",
            )?;
            need(
                "outputs.animation.delay",
                a.delay,
                (1..=1000).contains(&a.delay),
                "in [1, 1000] (hundredths of a second)",
            )?;
            Some(Animation {
                colour: a.colour,
                frames: a.frames,
                pixels: a.pixels,
                delay: a.delay,
                binned: binned(
                    "outputs.animation.render",
                    a.render,
                    n,
                    sigma,
                    s.box_size,
                    a.pixels,
                )?,
            })
        }
        None => None,
    };
    let profiles = match &o.profiles {
        Some(p) => {
            need(
                "outputs.profiles.bins",
                p.bins,
                (2..=10_000).contains(&p.bins),
                "in [2, 10000]",
            )?;
            let from = p.from.unwrap_or(run.collisions / 2);
            need(
                "outputs.profiles.from",
                from,
                from < run.collisions,
                &format!("< run.collisions = {}", run.collisions),
            )?;
            let every = p.every.unwrap_or(((run.collisions - from) / 100).max(1));
            need(
                "outputs.profiles.every",
                every,
                every >= 1 && every <= run.collisions - from,
                &format!("in [1, run.collisions - from = {}]", run.collisions - from),
            )?;
            need(
                "outputs.profiles.every",
                every,
                (run.collisions - from) / every <= 100_000,
                &format!(
                    ">= (run.collisions - from) / 100000 = {} (at most 10^5 averaged configurations)",
                    (run.collisions - from).div_ceil(100_000)
                ),
            )?;
            Some(Profiles {
                bins: p.bins,
                from,
                every,
            })
        }
        None => None,
    };
    for (field, colour) in [
        ("outputs.pictures.colour", pictures.map(|p| p.colour)),
        ("outputs.animation.colour", animation.map(|a| a.colour)),
    ] {
        // Density colouring counts neighbours within 4σ.
        if colour == Some(Colour::Density) {
            need(
                field,
                "\"density\"",
                4.0 < limit,
                "\"speed\" here: the box is narrower than the 8 sigma of the density colouring",
            )?;
        }
        // Smooth disks have no angular velocity to show.
        if colour == Some(Colour::Spin) {
            need(
                field,
                "\"spin\"",
                roughness.is_some(),
                &format!(
                    "\"density\" or \"speed\" here: the disks are smooth{} and do not spin \
                     (give [roughness] with beta > -1 to colour them by their angular velocity)",
                    if f.roughness.is_some() {
                        " (roughness.beta = -1)"
                    } else {
                        ""
                    }
                ),
            )?;
        }
    }

    let curves = match &f.collision_curves {
        Some(c) => {
            if c.r_m.is_empty() {
                return Err("collision_curves.r_m: give at least one r_M".into());
            }
            need(
                "collision_curves.collisions",
                c.collisions,
                c.collisions >= 1,
                ">= 1",
            )?;
            need(
                "collision_curves.time",
                c.time,
                finite(c.time) && c.time > 0.0,
                "finite and > 0",
            )?;
            need(
                "collision_curves.points",
                c.points,
                (2..=100_000).contains(&c.points) && c.points <= c.collisions,
                "in [2, 100000] and <= collision_curves.collisions",
            )?;
            if c.tc.is_empty() {
                return Err("collision_curves.tc: give at least one t_c (0 = TC model off)".into());
            }
            // Each run's law, checked by the library as the run will set it (r_M
            // = 1 runs elastic), named as [collision_curves] writes it.
            for &tc in &c.tc {
                for &v in &c.r_m {
                    Restitution::MomentumExchange(v)
                        .validate_with_tc(tc)
                        .map_err(|e| library_error_in(&e, CURVE_KEYS))?;
                }
            }
            Some(Curves {
                r_m: c.r_m.clone(),
                collisions: c.collisions,
                time: c.time,
                points: c.points,
                tc: c.tc.clone(),
            })
        }
        None => None,
    };

    let arrangement = match s.lattice {
        Lattice::Square => Arrangement::Square,
        Lattice::Triangular => Arrangement::Triangular,
    };
    let scene = Scene::lattice(n, 0.25)
        .sizes(sizes)
        .box_size(s.box_size[0], s.box_size[1])
        .arrangement(arrangement)
        .seed(s.seed)
        .kt(s.kt)
        .thermalise(s.thermalise)
        .restitution(restitution)
        .tc(r.tc)
        .walls_x(sur.walls.x)
        .walls_y(sur.walls.y)
        .gravity(sur.gravity)
        .thermostat(sur.thermostat)
        .shear_rate(sur.shear_rate)
        .drive_seed(sur.drive_seed)
        .roughness(roughness_asked);
    // An XYZ line is about 100 bytes: 10⁸ disks would write 10 GB per sample.
    if o.xyz && n > XYZ_LARGE && !o.xyz_large {
        let samples = at_collisions.len() + at_times.len();
        return Err(format!(
            "outputs.xyz: {n} disks make XYZ files of about {:.1} GB each ({samples} sample \
             points); set outputs.xyz_large = true to write them anyway",
            n as f64 * 100.0 / 1e9
        ));
    }
    Ok(Plan {
        output,
        output_from,
        lattice: s.lattice,
        scene,
        n,
        sigma,
        box_size: s.box_size,
        restitution,
        tc: r.tc,
        roughness,
        collisions: run.collisions,
        time: run.time,
        max_events_per_collision,
        at_collisions,
        at_times,
        series_every,
        outputs: Outputs {
            series: o.series,
            clusters,
            neighbourhood,
            anti_percolation,
            pictures,
            animation,
            profiles,
            xyz: o.xyz,
            figures: o.figures,
        },
        curves,
    })
}

/// The built-in default study (`output` replaces its output folder).
pub fn default_plan(output: Option<PathBuf>) -> Result<Plan, String> {
    validate(
        scene_file::parse(scene_file::DEFAULT_SCENE, scene_file::DEFAULT_SCENE_NAME)?,
        output,
    )
}
