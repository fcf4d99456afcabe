//! The scene file: what to simulate, what to sample and what to write, as the user
//! writes it (TOML or JSON, chosen by the file's extension). Every table denies
//! unknown fields, so a typo is an error instead of a silently ignored setting.
//! Ranges are checked in [`crate::plan::validate`], which turns this into a [`crate::plan::Plan`],
//! except the walls': each is the library's own [`granular::Wall`], read through its
//! scene schema ([`granular::WallForm`]) and checked by its rules as it is parsed.
//! Every table is read from a table only: serde's derive would also read a struct
//! from an array of its fields in order (`roughness = [0.5, 0.5]`, or `animation =
//! []` for the defaults), silently dropping whatever the array holds beyond them.
//! A scene file above [`MAX_SCENE_BYTES`] is refused before it is parsed.

use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use std::io::Read;
use std::path::Path;

/// The largest scene file read: a scene is parameters, not data (the shipped ones
/// are under 2 kB), and parsing a huge one could exhaust the memory first.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

/// A struct read from a table (TOML) or an object (JSON) only: the derived
/// `Deserialize` of a struct also takes a sequence, which is refused here.
fn table<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<T, D::Error> {
    struct Table<T>(std::marker::PhantomData<T>);
    impl<'de, T: Deserialize<'de>> Visitor<'de> for Table<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a table")
        }
        fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
            T::deserialize(de::value::MapAccessDeserializer::new(map))
        }
    }
    d.deserialize_map(Table(std::marker::PhantomData))
}

/// An optional table: absent (or JSON `null`) is `None`, else [`table`].
fn optional_table<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<T>, D::Error> {
    struct Optional<T>(std::marker::PhantomData<T>);
    impl<'de, T: Deserialize<'de>> Visitor<'de> for Optional<T> {
        type Value = Option<T>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a table")
        }
        fn visit_none<E: de::Error>(self) -> Result<Option<T>, E> {
            Ok(None)
        }
        fn visit_unit<E: de::Error>(self) -> Result<Option<T>, E> {
            Ok(None)
        }
        fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Option<T>, D::Error> {
            table(d).map(Some)
        }
    }
    d.deserialize_option(Optional(std::marker::PhantomData))
}

/// The paper's study, built in: running with no arguments runs exactly this file.
pub const DEFAULT_SCENE: &str = include_str!("../../scenes/paper.toml");
/// Where the built-in scene says it comes from, for messages.
pub const DEFAULT_SCENE_NAME: &str = "scenes/paper.toml";

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Output folder (created if missing); relative paths are relative to the
    /// current directory. Optional when the command line gives `--output DIR`.
    pub output: Option<String>,
    #[serde(deserialize_with = "table")]
    pub system: System,
    /// The collision law: the library's scene-file form of it.
    #[serde(default, deserialize_with = "law")]
    pub restitution: granular::LawForm,
    #[serde(deserialize_with = "table")]
    pub run: Run,
    #[serde(default, deserialize_with = "table")]
    pub sampling: Sampling,
    #[serde(default, deserialize_with = "table")]
    pub outputs: Outputs,
    /// Walls bounding x and/or y; an axis without them is periodic.
    #[serde(default, deserialize_with = "optional_table")]
    pub walls: Option<WallsFile>,
    /// White-noise driving: random velocity kicks at Poisson times.
    #[serde(default, deserialize_with = "optional_table")]
    pub thermostat: Option<granular::Thermostat>,
    /// Rough disks: tangential restitution and moment of inertia (smooth without).
    #[serde(default, deserialize_with = "optional_table")]
    pub roughness: Option<granular::Roughness>,
    /// Fig. 1: N_col(t) for several r_M from the same thermalised start.
    #[serde(default, deserialize_with = "optional_table")]
    pub collision_curves: Option<CollisionCurves>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct System {
    pub n: u64,
    /// Reduced density ρ* = N σ² / A (give this or `sigma`).
    pub rho: Option<f64>,
    /// Disk diameter σ (give this or `rho`).
    pub sigma: Option<f64>,
    #[serde(rename = "box", default = "unit_box")]
    pub box_size: [f64; 2],
    #[serde(default = "one")]
    pub mass: f64,
    #[serde(default = "one")]
    pub kt: f64,
    #[serde(default)]
    pub seed: u64,
    /// Elastic collisions per particle run before time zero.
    #[serde(default)]
    pub thermalise: f64,
    #[serde(default)]
    pub lattice: Lattice,
    /// A constant acceleration [gx, gy] on every disk (only along walled axes).
    pub gravity: Option<[f64; 2]>,
    /// Lees-Edwards shear rate (the images above and below slide along x).
    pub shear_rate: Option<f64>,
    /// Seed of the stream thermal walls and the thermostat draw from.
    pub drive_seed: Option<u64>,
}

/// `[walls]`: `x` and/or `y`, each with its `lower` and `upper` wall.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallsFile {
    #[serde(default, deserialize_with = "optional_table")]
    pub x: Option<WallPairFile<'x'>>,
    #[serde(default, deserialize_with = "optional_table")]
    pub y: Option<WallPairFile<'y'>>,
}

impl WallsFile {
    /// The walls as the library takes them.
    pub fn walls(&self) -> granular::Walls {
        granular::Walls {
            x: self.x.as_ref().map(WallPairFile::pair),
            y: self.y.as_ref().map(WallPairFile::pair),
        }
    }
}

/// `[walls.AXIS]`: the axis is a parameter only so that a refused wall is named
/// by its place (`walls.y.lower`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallPairFile<const AXIS: char> {
    /// The wall at coordinate 0.
    #[serde(deserialize_with = "wall::<_, AXIS, false>")]
    pub lower: granular::Wall,
    /// The wall at the box side.
    #[serde(deserialize_with = "wall::<_, AXIS, true>")]
    pub upper: granular::Wall,
}

impl<const AXIS: char> WallPairFile<AXIS> {
    fn pair(&self) -> granular::WallPair {
        granular::WallPair {
            lower: self.lower,
            upper: self.upper,
        }
    }
}

/// `[restitution]`, as the library's scene schema states it ([`granular::LawForm`],
/// from a table only), its shape checked here so that a reader points at it (an
/// unknown model, a value missing or not taken: `restitution.r: required by model
/// = "contact_velocity"`); its ranges are checked with the rest of the scene.
fn law<'de, D: Deserializer<'de>>(d: D) -> Result<granular::LawForm, D::Error> {
    let form: granular::LawForm = table(d)?;
    match form.law() {
        Err(granular::LawFormError::Shape(m)) => Err(de::Error::custom(format!("restitution.{m}"))),
        _ => Ok(form),
    }
}

/// One wall, as the library's scene schema states it ([`granular::WallForm`]:
/// `kind` and its parameters by name, read from a table only) and checked by the
/// library's rules (`TryFrom<WallForm> for Wall`). The library's refusal names
/// the key (`restitution: required by kind = "hard"`); this adds where the wall
/// sits: `walls.y.lower: restitution: required by kind = "hard"` (a TOML reader
/// also points at the line). The form's own serde errors (an unknown key, a
/// string for a number) pass through as the parser reports them, with their
/// position.
fn wall<'de, D: Deserializer<'de>, const AXIS: char, const UPPER: bool>(
    d: D,
) -> Result<granular::Wall, D::Error> {
    let form: granular::WallForm = table(d)?;
    granular::Wall::try_from(form).map_err(|e| {
        let end = if UPPER { "upper" } else { "lower" };
        de::Error::custom(format!("walls.{AXIS}.{end}: {e}"))
    })
}

#[derive(Debug, Default, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Lattice {
    #[default]
    Square,
    Triangular,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Run {
    /// Length of the run in collisions after time zero.
    pub collisions: u64,
    /// Optional earlier stop at this time.
    pub time: Option<f64>,
    /// Event budget per collision asked for (bounds every call; default 100).
    pub max_events_per_collision: Option<u64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sampling {
    /// Full analyses (pictures, n(ρ*), P(σ_B), clusters, xyz) at these collision counts…
    #[serde(default)]
    pub at_collisions: Vec<u64>,
    /// …and at these times.
    #[serde(default)]
    pub at_times: Vec<f64>,
    /// A time-series row every so many collisions (default: run.collisions / 200).
    pub series_every: Option<u64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// series.csv: t, N_col, dN/dt, E/E0, τ (and cluster moments with `clusters`).
    #[serde(default)]
    pub series: bool,
    /// Cluster moments M_1–M_3 and the largest cluster (series and sample points).
    #[serde(default, deserialize_with = "optional_table")]
    pub clusters: Option<ClustersOut>,
    #[serde(default, deserialize_with = "optional_table")]
    pub neighbourhood: Option<NeighbourhoodOut>,
    #[serde(default, deserialize_with = "optional_table")]
    pub anti_percolation: Option<AntiPercolationOut>,
    #[serde(default, deserialize_with = "optional_table")]
    pub pictures: Option<PicturesOut>,
    #[serde(default, deserialize_with = "optional_table")]
    pub animation: Option<AnimationOut>,
    /// Density, temperature and flow profiles along y, averaged over time.
    #[serde(default, deserialize_with = "optional_table")]
    pub profiles: Option<ProfilesOut>,
    /// Extended-XYZ configurations at the sample points.
    #[serde(default)]
    pub xyz: bool,
    /// Writes XYZ files even of more than 10⁷ disks (about 100 bytes a disk each).
    #[serde(default)]
    pub xyz_large: bool,
    /// PNG figures of whatever data the scene computes.
    #[serde(default)]
    pub figures: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClustersOut {
    /// Bond when the surface gap is below gap·σ (Luding & Herrmann: 0.1).
    #[serde(default = "default_gap")]
    pub gap: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NeighbourhoodOut {
    /// α values (R = ασ) at the sample points (Fig. 4).
    pub alpha: Vec<f64>,
    /// α values for the thermalised start only (Fig. 3); the start also gets `alpha`.
    #[serde(default)]
    pub homogeneous_alpha: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AntiPercolationOut {
    #[serde(default = "yes")]
    pub exact: bool,
    #[serde(default)]
    pub monte_carlo: bool,
    #[serde(default = "default_bullets")]
    pub bullets: u64,
    /// Bullet sizes step, step·2, …, up to max, in units of σ (paper: 0.2 … 8).
    #[serde(default = "default_step")]
    pub step: f64,
    #[serde(default = "default_max")]
    pub max: f64,
}

#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Colour {
    /// Local reduced density around each disk (R = 4σ).
    #[default]
    Density,
    /// Speed relative to the current rms speed.
    Speed,
    /// Angular velocity ω of rough disks, on a diverging scale symmetric about 0.
    Spin,
}

impl Colour {
    /// The colour map the pictures use.
    pub fn map(&self) -> crate::colour::Map {
        match self {
            Colour::Density | Colour::Speed => crate::colour::Map::Viridis,
            Colour::Spin => crate::colour::Map::Diverging,
        }
    }
}

/// How a configuration is drawn: every disk to scale, or binned into pixels
/// (what the picture can show of disks smaller than a pixel, in memory per pixel).
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Render {
    Disks,
    Binned,
    /// Binned when there are more disks than pixels, else disks.
    #[default]
    Auto,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PicturesOut {
    #[serde(default)]
    pub colour: Colour,
    #[serde(default)]
    pub render: Render,
    /// Width and height of the square configuration in pixels.
    #[serde(default = "default_picture_pixels")]
    pub pixels: u32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnimationOut {
    #[serde(default)]
    pub colour: Colour,
    #[serde(default)]
    pub render: Render,
    #[serde(default = "default_frames")]
    pub frames: u32,
    #[serde(default = "default_animation_pixels")]
    pub pixels: u32,
    /// Hundredths of a second per frame.
    #[serde(default = "default_delay")]
    pub delay: u16,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfilesOut {
    /// Slabs of equal height across the box.
    #[serde(default = "default_bins")]
    pub bins: u32,
    /// First collision count averaged (default: half the run, past the transient).
    pub from: Option<u64>,
    /// Collisions between averaged configurations (default: (run - from) / 100).
    pub every: Option<u64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionCurves {
    pub r_m: Vec<f64>,
    /// Each run stops after this many collisions…
    pub collisions: u64,
    /// …or at this time, whichever comes first.
    pub time: f64,
    /// Points recorded per curve (the collision budget split evenly).
    #[serde(default = "default_points")]
    pub points: u64,
    /// One family of curves per TC model duration t_c (0 = off, the paper's model;
    /// > 0 is Luding & McNamara's cure for the inelastic collapse). Default `[0]`.
    #[serde(default = "default_curve_tc")]
    pub tc: Vec<f64>,
}

fn unit_box() -> [f64; 2] {
    [1.0, 1.0]
}
fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn default_gap() -> f64 {
    granular::observe::DEFAULT_GAP
}
fn default_bullets() -> u64 {
    granular::observe::PAPER_BULLETS as u64
}
fn default_step() -> f64 {
    0.2
}
fn default_max() -> f64 {
    8.0
}
fn default_picture_pixels() -> u32 {
    1000
}
fn default_animation_pixels() -> u32 {
    480
}
fn default_frames() -> u32 {
    100
}
fn default_delay() -> u16 {
    8
}
fn default_bins() -> u32 {
    40
}
fn default_curve_tc() -> Vec<f64> {
    vec![0.0]
}
fn default_points() -> u64 {
    200
}

/// Parses scene text; `name` (a file name) chooses the format by its extension,
/// and a parse error says which format the file was read as, and why.
pub fn parse(text: &str, name: &str) -> Result<SceneFile, String> {
    too_large(name, text.len() as u64)?;
    let ext = Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        // A TOML document is a table by its syntax.
        Some("toml") => toml::from_str(text)
            .map_err(|e| format!("{name} (read as TOML, by its .toml extension): {e}")),
        Some("json") => {
            let mut de = serde_json::Deserializer::from_str(text);
            table(&mut de).and_then(|f| de.end().map(|()| f))
        }
        .map_err(|e| {
            // A syntax error in the first line usually means the file is not JSON.
            let hint = if e.is_syntax() && e.line() == 1 && !text.trim_start().starts_with('{') {
                " (a JSON scene is one object, `{ ... }`; a TOML scene needs a .toml name)"
            } else {
                ""
            };
            format!("{name} (read as JSON, by its .json extension): {e}{hint}")
        }),
        _ => Err(format!(
            "{name}: unknown scene format: the file name must end in .toml or .json"
        )),
    }
}

/// The refusal of a scene file of `bytes` bytes, if above the limit.
fn too_large(name: &str, bytes: u64) -> Result<(), String> {
    if bytes <= MAX_SCENE_BYTES {
        return Ok(());
    }
    Err(format!(
        "{name}: {bytes} bytes: a scene file holds at most {MAX_SCENE_BYTES} bytes (1 MiB); \
         a scene is parameters, not data"
    ))
}

/// Reads and parses a scene file (refused unread when above the size limit).
pub fn read(path: &Path) -> Result<SceneFile, String> {
    let name = path.display().to_string();
    let cannot = |e: std::io::Error| format!("{name}: cannot read: {e}");
    let file = std::fs::File::open(path).map_err(cannot)?;
    too_large(&name, file.metadata().map_err(cannot)?.len())?;
    // At most one byte past the limit, whatever the size said (a pipe, a file
    // still growing).
    let mut text = String::new();
    file.take(MAX_SCENE_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(cannot)?;
    parse(&text, &name)
}
