//! The wall kinds. Each kind lives in one file beside this one: its response to a
//! disk that touches it, what it may give a disk (for the clock's speed bound), and
//! for a moving wall the search for its contact. This file registers them: the
//! [`Wall`] type, each kind's code, name, parameters and their rules, and the
//! dispatch from a wall to its kind.
//!
//! # Adding a wall kind
//! One file (`mykind.rs`: `respond`, `gain`, and `contact` if the wall moves),
//! then here: a variant of [`Wall`], a row in [`KINDS`] (code, name, parameters
//! and their rules), and an arm in each `match` below. The hash, the checkpoint, the scene files (the
//! [`WallForm`] names), the messages and the accessors walk the parameter list, so
//! nothing else changes; the C ABI, the command line and Python read walls through
//! the accessors and the parameter list only.

mod hard;
mod sliding;
mod thermal;
mod vibrating;

pub(crate) use vibrating::{contact as moving_contact, Found, Stroke};

/// The gap, in units of the box side plus the stroke, within which a disk counts as
/// touching a moving wall: some 64 roundings of a coordinate.
pub(crate) const CONTACT_TOLERANCE: f64 = 64.0 * f64::EPSILON;

use crate::error::SceneError;
use crate::random::Random;
use crate::rules::{self, Rule};
use serde::{Deserialize, Serialize};

/// One flat wall, normal to its axis, touched by a disk when its centre is σᵢ/2 away
/// (from where the wall is at that moment, if it moves).
///
/// Not exhaustive: read a wall through its accessors ([`Wall::kind`],
/// [`Wall::parameters`], [`Wall::restitution`] …), so that code built against this
/// version keeps working when a kind is added.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "WallForm", into = "WallForm")]
pub enum Wall {
    /// The normal velocity is reversed and scaled by `restitution` ∈ [0, 1]; the
    /// tangential one is kept.
    Hard {
        /// Normal restitution of disk–wall impacts.
        restitution: f64,
    },
    /// A thermal wall at temperature `kt`: it re-emits every disk that touches it
    /// with a velocity drawn from the wall's Maxwell flux distribution (normal speed
    /// with density ∝ v exp(−m v²/2kT), tangential velocity Gaussian of variance kT/m).
    Thermal {
        /// The wall's temperature kT_w (> 0).
        kt: f64,
    },
    /// A thermal wall at temperature `kt` sliding along itself at `speed` (along
    /// the other axis; plane Couette flow between two of them): it re-emits every
    /// disk from the Maxwell flux distribution in its own frame, so the tangential
    /// velocity is Gaussian of mean `speed` and variance kT/m. Scenes with a
    /// sliding wall track each wall's traction ([`crate::Simulation::wall_traction`]).
    SlidingThermal {
        /// The wall's temperature kT_w (> 0) in its own frame.
        kt: f64,
        /// The wall's velocity along itself (finite).
        speed: f64,
    },
    /// A hard wall vibrating along its normal: displaced into the box by
    /// s(t) = A (1 − cos ωt), so at rest on its plane at t = 0 and never beyond
    /// it. A disk that meets it has its normal velocity relative to the wall
    /// reversed and scaled by `restitution`; the energy this gives the disks is
    /// counted in [`crate::Simulation::energy_injected`]. The vibrated bed: a floor
    /// of this kind under gravity.
    Vibrating {
        /// Normal restitution of impacts, in the wall's frame.
        restitution: f64,
        /// The amplitude A (> 0): the wall moves between its plane and 2A into the box.
        amplitude: f64,
        /// The angular frequency ω (> 0).
        frequency: f64,
    },
}

/// A wall kind's registration: its code in checkpoints and hashes, its name in
/// scene files and messages, and its parameters' names and rules, in the order of
/// [`Wall::parameters`]: every surface and every restore checks a wall through them.
pub(crate) struct Kind {
    pub code: u32,
    pub name: &'static str,
    pub parameters: &'static [&'static str],
    pub rules: &'static [Rule],
    /// The first checkpoint format that knows the kind.
    pub since_format: u32,
}

/// Every wall kind, by code.
pub(crate) const KINDS: [Kind; 4] = [
    Kind {
        code: 0,
        name: "hard",
        parameters: &["restitution"],
        rules: &[rules::WALL_RESTITUTION],
        since_format: 0,
    },
    Kind {
        code: 1,
        name: "thermal",
        parameters: &["kt"],
        rules: &[rules::WALL_TEMPERATURE],
        since_format: 0,
    },
    Kind {
        code: 2,
        name: "sliding_thermal",
        parameters: &["kt", "speed"],
        rules: &[rules::WALL_TEMPERATURE, rules::WALL_SPEED],
        since_format: 6,
    },
    Kind {
        code: 3,
        name: "vibrating",
        parameters: &["restitution", "amplitude", "frequency"],
        rules: &[
            rules::WALL_RESTITUTION,
            rules::WALL_AMPLITUDE,
            rules::WALL_FREQUENCY,
        ],
        since_format: 7,
    },
];

/// A wall's parameter values, in its kind's order (at most three).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Parameters {
    values: [f64; 3],
    len: usize,
    names: &'static [&'static str],
}

impl Parameters {
    /// The values, in the kind's order.
    pub fn values(&self) -> &[f64] {
        &self.values[..self.len]
    }
    /// (name, value) pairs, as scene files spell the names.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.names
            .iter()
            .copied()
            .zip(self.values().iter().copied())
    }
}

/// What a disk brings to a wall: its velocity towards the wall (`toward` > 0 when
/// it approaches a fixed wall) and along it, its mass, and whether the TC model
/// makes this contact elastic.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Incoming {
    pub toward: f64,
    pub along: f64,
    pub mass: f64,
    pub tc_elastic: bool,
    /// The wall's own velocity towards the disk at the contact (0 for a fixed wall).
    pub wall_velocity: f64,
}

/// What the wall sends back.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Outgoing {
    pub toward: f64,
    pub along: f64,
    /// The contact dissipated energy (it counts towards a collapse).
    pub inelastic: bool,
    /// The wall does work on the disk (a thermal or moving wall): the energy given
    /// is counted as injected.
    pub works: bool,
}

impl Wall {
    /// A hard wall of normal restitution `restitution`.
    pub fn hard(restitution: f64) -> Wall {
        Wall::Hard { restitution }
    }
    /// A thermal wall at temperature `kt`.
    pub fn thermal(kt: f64) -> Wall {
        Wall::Thermal { kt }
    }
    /// A thermal wall at temperature `kt` sliding along itself at `speed`.
    pub fn sliding_thermal(kt: f64, speed: f64) -> Wall {
        Wall::SlidingThermal { kt, speed }
    }
    /// A hard wall of restitution `restitution` vibrating along its normal with
    /// amplitude `amplitude` and angular frequency `frequency`.
    pub fn vibrating(restitution: f64, amplitude: f64, frequency: f64) -> Wall {
        Wall::Vibrating {
            restitution,
            amplitude,
            frequency,
        }
    }

    /// The kind's registration.
    pub(crate) fn registration(&self) -> &'static Kind {
        &KINDS[self.code() as usize]
    }

    /// The kind's code in checkpoints and hashes.
    pub(crate) fn code(&self) -> u32 {
        match self {
            Wall::Hard { .. } => 0,
            Wall::Thermal { .. } => 1,
            Wall::SlidingThermal { .. } => 2,
            Wall::Vibrating { .. } => 3,
        }
    }

    /// The kind's name, as scene files and messages spell it: `"hard"`,
    /// `"thermal"`, `"sliding_thermal"` or `"vibrating"`.
    pub fn kind(&self) -> &'static str {
        self.registration().name
    }

    /// The parameters, in the kind's order, with their names.
    pub fn parameters(&self) -> Parameters {
        let (values, len) = match *self {
            Wall::Hard { restitution } => ([restitution, 0.0, 0.0], 1),
            Wall::Thermal { kt } => ([kt, 0.0, 0.0], 1),
            Wall::SlidingThermal { kt, speed } => ([kt, speed, 0.0], 2),
            Wall::Vibrating {
                restitution,
                amplitude,
                frequency,
            } => ([restitution, amplitude, frequency], 3),
        };
        Parameters {
            values,
            len,
            names: self.registration().parameters,
        }
    }

    /// The wall of kind `code` with `values` in its order, unchecked; `None` for an
    /// unknown code or the wrong number of values.
    pub(crate) fn from_code(code: u32, values: &[f64]) -> Option<Wall> {
        let kind = KINDS.get(code as usize)?;
        if values.len() != kind.parameters.len() {
            return None;
        }
        Some(match code {
            0 => Wall::Hard {
                restitution: values[0],
            },
            1 => Wall::Thermal { kt: values[0] },
            2 => Wall::SlidingThermal {
                kt: values[0],
                speed: values[1],
            },
            _ => Wall::Vibrating {
                restitution: values[0],
                amplitude: values[1],
                frequency: values[2],
            },
        })
    }

    /// The normal restitution, for the kinds that have one (hard, vibrating).
    #[inline]
    pub fn restitution(&self) -> Option<f64> {
        match *self {
            Wall::Hard { restitution } | Wall::Vibrating { restitution, .. } => Some(restitution),
            _ => None,
        }
    }

    /// The wall's temperature kT, if it is thermal (sliding or not).
    #[inline]
    pub fn temperature(&self) -> Option<f64> {
        match *self {
            Wall::Thermal { kt } | Wall::SlidingThermal { kt, .. } => Some(kt),
            _ => None,
        }
    }

    /// The wall's velocity along itself, if it slides.
    #[inline]
    pub fn speed(&self) -> Option<f64> {
        match *self {
            Wall::SlidingThermal { speed, .. } => Some(speed),
            _ => None,
        }
    }

    /// The amplitude A of a vibrating wall.
    #[inline]
    pub fn amplitude(&self) -> Option<f64> {
        self.stroke().map(|s| s.amplitude)
    }

    /// The angular frequency ω of a vibrating wall.
    #[inline]
    pub fn frequency(&self) -> Option<f64> {
        self.stroke().map(|s| s.frequency)
    }

    /// Whether the wall re-emits disks at a temperature.
    #[inline]
    pub fn is_thermal(&self) -> bool {
        self.temperature().is_some()
    }

    /// The wall's motion along its normal, if it moves.
    #[inline]
    pub(crate) fn stroke(&self) -> Option<Stroke> {
        match *self {
            Wall::Vibrating {
                amplitude,
                frequency,
                ..
            } => Some(Stroke {
                amplitude,
                frequency,
            }),
            _ => None,
        }
    }

    /// Each parameter against its kind's rule; `name` is the wall's (`walls.y.lower`).
    pub(crate) fn check(&self, name: &'static str) -> Result<(), SceneError> {
        let rules = self.registration().rules;
        for (rule, &v) in rules.iter().zip(self.parameters().values()) {
            rule.check(name, v)?;
        }
        Ok(())
    }

    /// The wall's response to a disk that touches it. Thermal walls draw from
    /// `random`.
    #[inline]
    pub(crate) fn respond(&self, c: Incoming, random: &mut Random) -> Outgoing {
        match *self {
            Wall::Hard { restitution } => hard::respond(restitution, c),
            Wall::Thermal { kt } => thermal::respond(kt, c, random),
            Wall::SlidingThermal { kt, speed } => sliding::respond(kt, speed, c, random),
            Wall::Vibrating { restitution, .. } => vibrating::respond(restitution, c),
        }
    }

    /// A bound on the speed² a disk of mass `m` may gain from the wall between two
    /// rebases of the clock (see `Engine::clock_limit`).
    pub(crate) fn gain(&self, m: f64) -> f64 {
        match *self {
            Wall::Hard { .. } => 0.0,
            Wall::Thermal { kt } => thermal::gain(kt, m),
            Wall::SlidingThermal { kt, speed } => sliding::gain(kt, speed, m),
            Wall::Vibrating {
                amplitude,
                frequency,
                ..
            } => vibrating::gain(amplitude, frequency),
        }
    }
}

/// The wall in words, for captions and file headers: `hard r = 0.9`,
/// `thermal kT = 2`, `thermal kT = 1 sliding at 0.5`,
/// `vibrating r = 1, A = 0.1, ω = 20`.
impl core::fmt::Display for Wall {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            Wall::Hard { restitution } => write!(f, "hard r = {restitution}"),
            Wall::Thermal { kt } => write!(f, "thermal kT = {kt}"),
            Wall::SlidingThermal { kt, speed } => write!(f, "thermal kT = {kt} sliding at {speed}"),
            Wall::Vibrating {
                restitution,
                amplitude,
                frequency,
            } => {
                write!(
                    f,
                    "vibrating r = {restitution}, A = {amplitude}, ω = {frequency}"
                )
            }
        }
    }
}

/// A wall as scene files (TOML, JSON) state it: `kind` and the kind's parameters by
/// name, every other key refused. `kind = "thermal"` with a `speed` is a sliding
/// thermal wall.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallForm {
    /// The kind's name ([`Wall::kind`]).
    pub kind: String,
    /// A hard or vibrating wall's restitution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restitution: Option<f64>,
    /// A thermal wall's temperature.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kt: Option<f64>,
    /// A sliding thermal wall's speed along itself.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// A vibrating wall's amplitude.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude: Option<f64>,
    /// A vibrating wall's angular frequency.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
}

impl WallForm {
    fn get(&self, name: &str) -> Option<f64> {
        match name {
            "restitution" => self.restitution,
            "kt" => self.kt,
            "speed" => self.speed,
            "amplitude" => self.amplitude,
            "frequency" => self.frequency,
            _ => None,
        }
    }
}

impl From<Wall> for WallForm {
    fn from(w: Wall) -> WallForm {
        let mut f = WallForm {
            kind: String::from(match w {
                Wall::SlidingThermal { .. } => "thermal",
                _ => w.kind(),
            }),
            ..WallForm::default()
        };
        for (name, v) in w.parameters().iter() {
            let slot = match name {
                "restitution" => &mut f.restitution,
                "kt" => &mut f.kt,
                "speed" => &mut f.speed,
                "amplitude" => &mut f.amplitude,
                _ => &mut f.frequency,
            };
            *slot = Some(v);
        }
        f
    }
}

impl TryFrom<WallForm> for Wall {
    type Error = alloc::string::String;

    /// The wall a scene file states, each parameter checked against its rule; the
    /// messages name the key (`restitution: …`), the reader adds where it sits.
    fn try_from(f: WallForm) -> Result<Wall, String> {
        use alloc::format;
        let kind = match f.kind.as_str() {
            "thermal" if f.speed.is_some() => &KINDS[2],
            "sliding_thermal" => {
                return Err(
                    "kind = \"sliding_thermal\": write kind = \"thermal\" with a `speed`".into(),
                )
            }
            name => KINDS.iter().find(|k| k.name == name).ok_or_else(|| {
                format!(
                    "kind = \"{name}\": unknown; the kinds are \"hard\", \"thermal\" (with `speed`: sliding) and \"vibrating\""
                )
            })?,
        };
        let file_name = if kind.code == 2 { "thermal" } else { kind.name };
        for key in ["restitution", "kt", "speed", "amplitude", "frequency"] {
            if f.get(key).is_some() && !kind.parameters.contains(&key) {
                return Err(format!(
                    "{key}: not used by kind = \"{file_name}\" (it takes {})",
                    list(kind.parameters)
                ));
            }
        }
        let mut values = [0.0; 3];
        for (k, key) in kind.parameters.iter().enumerate() {
            values[k] = f
                .get(key)
                .ok_or_else(|| format!("{key}: required by kind = \"{file_name}\""))?;
        }
        let values = &values[..kind.parameters.len()];
        for ((key, rule), &v) in kind.parameters.iter().zip(kind.rules).zip(values) {
            if !rule.allows(v) {
                return Err(format!("{key} = {v}: must be {}", rule.allowed));
            }
        }
        let wall = Wall::from_code(kind.code, values)
            .ok_or_else(|| String::from("wall: wrong number of parameters"))?;
        Ok(wall)
    }
}

fn list(names: &[&str]) -> String {
    let mut s = String::new();
    for (k, n) in names.iter().enumerate() {
        if k > 0 {
            s.push_str(if k + 1 == names.len() { " and " } else { ", " });
        }
        s.push('`');
        s.push_str(n);
        s.push('`');
    }
    s
}

use alloc::string::String;

/// A wall's name in messages: `walls.x.lower` for the wall at x = 0 (`end` 0) and
/// so on, as [`super::Walls`] names its fields.
pub(crate) fn wall_name(axis: usize, end: usize) -> &'static str {
    [
        ["walls.x.lower", "walls.x.upper"],
        ["walls.y.lower", "walls.y.upper"],
    ][axis & 1][end & 1]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn form(kind: &str) -> WallForm {
        WallForm {
            kind: kind.into(),
            ..WallForm::default()
        }
    }

    #[test]
    fn a_refused_value_is_named_by_its_own_key() {
        // restitution = 0 is allowed and amplitude = 0 is not: the message names the
        // amplitude even though the two values are equal.
        let f = WallForm {
            restitution: Some(0.0),
            amplitude: Some(0.0),
            frequency: Some(1.0),
            ..form("vibrating")
        };
        let e = Wall::try_from(f).unwrap_err();
        assert!(e.starts_with("amplitude = 0: must be finite, > 0"), "{e}");
        let f = WallForm {
            kt: Some(1.0),
            speed: Some(f64::NAN),
            ..form("thermal")
        };
        assert!(Wall::try_from(f).unwrap_err().starts_with("speed = NaN"));
    }

    #[test]
    fn every_kind_has_a_rule_per_parameter_and_round_trips_its_form() {
        for k in &KINDS {
            assert_eq!(k.parameters.len(), k.rules.len(), "{}", k.name);
        }
        for w in [
            Wall::hard(0.9),
            Wall::thermal(2.0),
            Wall::sliding_thermal(1.0, -0.5),
            Wall::vibrating(1.0, 0.1, 20.0),
        ] {
            assert_eq!(Wall::try_from(WallForm::from(w)), Ok(w));
            assert_eq!(w.check("wall"), Ok(()));
        }
        assert!(Wall::vibrating(1.0, -0.1, 20.0)
            .check("walls.y.lower")
            .is_err());
    }
}
