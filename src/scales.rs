//! The scales a scene implies: every speed, energy, rate and moment of inertia the
//! engine will compute from it. A parameter can be finite and in its range and still
//! imply a scale whose square overflows (a thermal wall at kT = 1e300 emits disks at
//! 1e150) or whose inverse does (a thermostat rate of 5e-324 waits forever), and the
//! run then fills with inf and NaN. So each implied scale is bounded here, once, for
//! scenes (`check_scene`, from `build`) and for states (`check_disk`, from the state
//! check that every state entering the engine passes).
//!
//! The bound, in the scene's own units: a speed times the longer box side, an
//! energy (N disks' worth), a rate or its inverse all lie below [`SCALE_LIMIT`], and
//! a moment of inertia is a normal number with 64 bits to spare. The engine squares
//! such scales and multiplies two of them (a prediction forms (Δr·Δv)²), which then
//! stays below 1e200, far from f64's 1.8e308. Any sensible unit system lies many
//! orders of magnitude inside.

use crate::error::SceneError;
use crate::math::sqrt;
use crate::scene::{Initial, Scene};
use crate::world::{Thermostat, Walls};

/// The bound on every scale a scene or a state implies (docs/validation.md, "the
/// scales a scene implies").
pub const SCALE_LIMIT: f64 = 1e100;

/// The least moment of inertia: f64's least normal number with 64 bits to spare, so
/// that an angular impulse divided by it stays finite and normal.
const MIN_INERTIA: f64 = f64::MIN_POSITIVE * 18_446_744_073_709_551_616.0;

/// What the scales of a scene are measured against.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Extent {
    /// The longer box side.
    pub length: f64,
    /// N.
    pub n: f64,
    /// The least and the largest disk mass.
    pub m_min: f64,
    pub m_max: f64,
    /// The least diameter.
    pub d_min: f64,
}

impl Extent {
    /// The extent of `n` disks whose (mass, diameter) pairs `disks` gives (one pair
    /// stands for all when they are alike), in a box of longer side `length`.
    pub fn of(length: f64, n: usize, disks: impl Iterator<Item = (f64, f64)>) -> Extent {
        let (mut m_min, mut m_max, mut d_min) = (f64::INFINITY, 0.0f64, f64::INFINITY);
        for (m, d) in disks {
            (m_min, m_max, d_min) = (m_min.min(m), m_max.max(m), d_min.min(d));
        }
        Extent {
            length,
            n: n as f64,
            m_min,
            m_max,
            d_min,
        }
    }

    /// Whether a speed (≥ 0, possibly inf or NaN) is within bounds.
    pub fn speed_ok(&self, v: f64) -> bool {
        v * self.length <= SCALE_LIMIT
    }

    /// Whether an energy per disk (≥ 0) is within bounds for N disks.
    pub fn energy_ok(&self, e: f64) -> bool {
        e * self.n <= SCALE_LIMIT
    }

    /// The disks' masses and sizes and the box themselves within the bounds: a mass,
    /// a diameter or a box side between 1e-100 and 1e100 (a subnormal mass passes
    /// every range check and then gives energies of 0/0).
    pub fn check(&self) -> Result<(), SceneError> {
        let within = |x: f64| (1.0 / SCALE_LIMIT..=SCALE_LIMIT).contains(&x);
        let allowed = "a value between 1e-100 and 1e100 (the engine's range of scales)";
        if !(within(self.m_min) && within(self.m_max)) {
            let m = if within(self.m_min) {
                self.m_max
            } else {
                self.m_min
            };
            return refuse("mass", m, allowed);
        }
        if !within(self.d_min) {
            return refuse("diameter", self.d_min, allowed);
        }
        if !within(self.length) {
            return refuse("box_size", self.length, allowed);
        }
        Ok(())
    }

    /// The thermal speed √(kT/m) of the lightest disk at temperature `kt`.
    fn thermal_speed(&self, kt: f64) -> f64 {
        sqrt(kt / self.m_min)
    }
}

fn refuse(name: &'static str, value: f64, allowed: &'static str) -> Result<(), SceneError> {
    Err(SceneError::InvalidParameter {
        name,
        value,
        allowed,
    })
}

/// A temperature: its thermal speed (√(kT/m) of the lightest disk) times the box
/// side, and N kT, within the bound.
pub(crate) fn check_temperature(name: &'static str, kt: f64, x: &Extent) -> Result<(), SceneError> {
    if x.speed_ok(x.thermal_speed(kt)) && x.energy_ok(kt) {
        Ok(())
    } else {
        refuse(
            name,
            kt,
            "a temperature whose thermal speed sqrt(kT/m) times the box side and N kT stay below 1e100",
        )
    }
}

/// A speed imposed by the scene (a sliding wall, the shear flow, a kick's spread):
/// times the box side, and N m v² of the heaviest disk, within the bound.
fn check_speed(
    name: &'static str,
    value: f64,
    speed: f64,
    x: &Extent,
    allowed: &'static str,
) -> Result<(), SceneError> {
    let v = libm::fabs(speed);
    if x.speed_ok(v) && x.energy_ok(x.m_max * v * v) {
        Ok(())
    } else {
        refuse(name, value, allowed)
    }
}

/// The parameters whose implied scales are checked: a scene's, or those a
/// restored state carries (with no lattice temperature).
pub(crate) struct Drives<'a> {
    /// The lattice start's temperature, if any.
    pub kt: Option<f64>,
    pub walls: &'a Walls,
    pub gravity: [f64; 2],
    pub box_size: [f64; 2],
    pub thermostat: Option<&'a Thermostat>,
    pub shear_rate: f64,
    /// The moment-of-inertia factor of rough disks.
    pub q: Option<f64>,
}

/// Everything a scene's parameters imply, beyond each one's own range (checked
/// first, where the parameter is defined).
pub(crate) fn check_scene(x: &Extent, scene: &Scene) -> Result<(), SceneError> {
    check_drives(
        x,
        &Drives {
            kt: match &scene.initial {
                Initial::Lattice { kt, .. } => Some(*kt),
                Initial::Given(_) => None,
            },
            walls: &scene.walls,
            gravity: scene.gravity,
            box_size: scene.box_size,
            thermostat: scene.thermostat.as_ref(),
            shear_rate: scene.shear_rate,
            q: scene.roughness.filter(|r| r.is_rough()).map(|r| r.q),
        },
    )
}

/// The disks' extent, then the temperatures, wall speeds, field, thermostat, shear
/// and roughness against the disks and the box.
pub(crate) fn check_drives(x: &Extent, d: &Drives) -> Result<(), SceneError> {
    x.check()?;
    let (kt, walls, gravity, box_size) = (d.kt, d.walls, d.gravity, d.box_size);
    let (shear_rate, q) = (d.shear_rate, d.q);
    if let Some(kt) = kt {
        check_temperature("kt", kt, x)?;
    }
    for (axis, pair) in [(0, walls.x), (1, walls.y)] {
        let Some(pair) = pair else { continue };
        for (end, wall) in [(0, pair.lower), (1, pair.upper)] {
            let name = crate::world::wall_name(axis, end);
            if let Some(kt) = wall.temperature() {
                check_temperature(name, kt, x)?;
            }
            if let Some(u) = wall.speed() {
                check_speed(
                    name,
                    u,
                    u,
                    x,
                    "a wall speed that times the box side and N m u^2 stays below 1e100",
                )?;
            }
            if let Some(stroke) = wall.stroke() {
                check_speed(
                    name,
                    stroke.frequency,
                    stroke.peak_speed(),
                    x,
                    "a peak wall speed A*omega that times the box side and N m (A*omega)^2 stays below 1e100",
                )?;
            }
        }
    }
    for (k, (g, l)) in gravity.into_iter().zip(box_size).enumerate() {
        // A fall across the box: speed √(2 g L), energy m g L per disk.
        let fall = libm::fabs(g) * l;
        if !(x.speed_ok(sqrt(2.0 * fall)) && x.energy_ok(x.m_max * fall)) {
            return refuse(
                ["gravity[0]", "gravity[1]"][k],
                g,
                "a field whose fall across the box (speed sqrt(2 g L) times the box side, N m g L) stays below 1e100",
            );
        }
    }
    if let Some(t) = d.thermostat {
        // Kicks come at total rate N λ: it and the mean wait between them within bounds.
        let rate = t.rate * x.n;
        if !(rate <= SCALE_LIMIT && 1.0 / rate <= SCALE_LIMIT) {
            return refuse(
                "thermostat.rate",
                t.rate,
                "a rate whose total N rate and mean wait 1/(N rate) both stay below 1e100",
            );
        }
        check_speed(
            "thermostat.strength",
            t.strength,
            t.strength,
            x,
            "a kick spread that times the box side and N m strength^2 stays below 1e100",
        )?;
    }
    // The flow's velocity difference across the box, u = γ̇ Ly.
    check_speed(
        "shear_rate",
        shear_rate,
        shear_rate * box_size[1],
        x,
        "a rate whose flow speed rate Ly times the box side and N m (rate Ly)^2 stay below 1e100",
    )?;
    if let Some(q) = q {
        let inertia = q * x.m_min * 0.25 * x.d_min * x.d_min;
        if !(inertia >= MIN_INERTIA) {
            return refuse(
                "roughness.q",
                q,
                "a factor whose moment of inertia q m (sigma/2)^2 is a normal number (above 1e-288)",
            );
        }
        if let Some(kt) = kt {
            // Spins drawn at kT: contact speed ω σ/2 = √(kT/(q m)) for the lightest.
            if !x.speed_ok(sqrt(kt / (q * x.m_min))) {
                return refuse(
                    "roughness.q",
                    q,
                    "a factor whose thermal spin speed sqrt(kT/(q m)) times the box side stays below 1e100",
                );
            }
        }
    }
    Ok(())
}

/// One disk's velocity and spin (ω σ/2 is its rim's speed) within the bounds; the
/// invariant that `Engine::check_state` checks for every disk.
pub(crate) fn disk_speeds_ok(x: &Extent, v2: f64, rim: f64) -> bool {
    // v L ≤ limit as v² L² ≤ limit² (no root per disk).
    let l2 = x.length * x.length;
    v2 * l2 <= SCALE_LIMIT * SCALE_LIMIT && rim * rim * l2 <= SCALE_LIMIT * SCALE_LIMIT
}
