//! What a scene may put around its disks, as the user states it: walls per axis,
//! a constant field, a stochastic thermostat. Validated here; the engine's form of
//! it is [`super::Surroundings`].

use super::wall::{wall_name, Wall};
use crate::error::SceneError;
use crate::rules;
use serde::{Deserialize, Serialize};

/// The two walls bounding one axis: `lower` at 0, `upper` at L.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WallPair {
    /// The wall at coordinate 0.
    pub lower: Wall,
    /// The wall at coordinate L.
    pub upper: Wall,
}

impl WallPair {
    /// Two hard walls of the same restitution.
    pub fn hard(restitution: f64) -> WallPair {
        WallPair {
            lower: Wall::hard(restitution),
            upper: Wall::hard(restitution),
        }
    }
}

/// Which axes are periodic and which are bounded by walls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Walls {
    /// Walls at x = 0 and x = Lx; `None`: periodic in x.
    pub x: Option<WallPair>,
    /// Walls at y = 0 and y = Ly; `None`: periodic in y.
    pub y: Option<WallPair>,
}

/// White-noise driving (Williams & MacKintosh 1996): at Poisson times of total rate
/// N × `rate`, one disk drawn uniformly gets a random velocity kick whose two
/// components are independent Gaussians of standard deviation `strength`. Each disk
/// then gains energy at the mean rate m · strength² · rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Thermostat {
    /// Kicks per disk per unit time (> 0).
    pub rate: f64,
    /// Standard deviation of each velocity component of a kick (> 0).
    pub strength: f64,
}

pub(crate) fn check_walls(w: &Walls) -> Result<(), SceneError> {
    for (axis, pair) in [(0, &w.x), (1, &w.y)] {
        if let Some(p) = pair {
            p.lower.check(wall_name(axis, 0))?;
            p.upper.check(wall_name(axis, 1))?;
        }
    }
    Ok(())
}

/// A field is allowed only along bounded axes: along a periodic one the disks would
/// fall through the images forever, gaining speed without bound.
pub(crate) fn check_gravity(g: [f64; 2], w: &Walls) -> Result<(), SceneError> {
    rules::GRAVITY.check("gravity[0]", g[0])?;
    rules::GRAVITY.check("gravity[1]", g[1])?;
    if g[0] != 0.0 && w.x.is_none() {
        return Err(SceneError::InvalidParameter {
            name: "gravity[0]",
            value: g[0],
            allowed: "0 unless x is bounded by walls (a field along a periodic axis accelerates the disks without bound)",
        });
    }
    if g[1] != 0.0 && w.y.is_none() {
        return Err(SceneError::InvalidParameter {
            name: "gravity[1]",
            value: g[1],
            allowed: "0 unless y is bounded by walls (a field along a periodic axis accelerates the disks without bound)",
        });
    }
    Ok(())
}

pub(crate) fn check_thermostat(t: &Thermostat) -> Result<(), SceneError> {
    rules::THERMOSTAT_RATE.check("thermostat.rate", t.rate)?;
    rules::THERMOSTAT_STRENGTH.check("thermostat.strength", t.strength)?;
    Ok(())
}

/// Lees–Edwards shear needs both axes periodic (the images slide along x across
/// the y boundary) and a finite rate.
pub(crate) fn check_shear(rate: f64, w: &Walls) -> Result<(), SceneError> {
    rules::SHEAR_RATE.check("shear_rate", rate)?;
    if rate != 0.0 && (w.x.is_some() || w.y.is_some()) {
        return Err(SceneError::InvalidParameter {
            name: "shear_rate",
            value: rate,
            allowed:
                "0 unless both axes are periodic (Lees-Edwards boundaries replace the y walls)",
        });
    }
    Ok(())
}
