//! What a scene may put around its disks, as the user states it: walls per axis,
//! a constant field, a stochastic thermostat. Validated here; the engine's form of
//! it is [`super::Surroundings`].

use crate::error::SceneError;
use crate::scene::check_param;
use serde::{Deserialize, Serialize};

/// One flat wall, normal to its axis, touched by a disk when its centre is σᵢ/2 away.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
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
}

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
            lower: Wall::Hard { restitution },
            upper: Wall::Hard { restitution },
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
pub struct Thermostat {
    /// Kicks per disk per unit time (> 0).
    pub rate: f64,
    /// Standard deviation of each velocity component of a kick (> 0).
    pub strength: f64,
}

pub(crate) fn check_wall(name: &'static str, w: &Wall) -> Result<(), SceneError> {
    match *w {
        Wall::Hard { restitution } => check_param(
            name,
            restitution,
            (0.0..=1.0).contains(&restitution),
            "wall restitution 0 <= r <= 1",
        ),
        Wall::Thermal { kt } => check_param(name, kt, kt > 0.0, "wall temperature kt > 0"),
        Wall::SlidingThermal { kt, speed } => {
            check_param(name, kt, kt > 0.0, "wall temperature kt > 0")?;
            check_param(name, speed, true, "a finite wall speed")
        }
    }
}

pub(crate) fn check_walls(w: &Walls) -> Result<(), SceneError> {
    if let Some(p) = &w.x {
        check_wall("walls.x.lower", &p.lower)?;
        check_wall("walls.x.upper", &p.upper)?;
    }
    if let Some(p) = &w.y {
        check_wall("walls.y.lower", &p.lower)?;
        check_wall("walls.y.upper", &p.upper)?;
    }
    Ok(())
}

/// A field is allowed only along bounded axes: along a periodic one the disks would
/// fall through the images forever, gaining speed without bound.
pub(crate) fn check_gravity(g: [f64; 2], w: &Walls) -> Result<(), SceneError> {
    check_param("gravity[0]", g[0], true, "finite")?;
    check_param("gravity[1]", g[1], true, "finite")?;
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
    check_param(
        "thermostat.rate",
        t.rate,
        t.rate > 0.0,
        "finite, > 0 kicks per disk per unit time",
    )?;
    check_param(
        "thermostat.strength",
        t.strength,
        t.strength > 0.0,
        "finite, > 0",
    )
}

/// Lees–Edwards shear needs both axes periodic (the images slide along x across
/// the y boundary) and a finite rate.
pub(crate) fn check_shear(rate: f64, w: &Walls) -> Result<(), SceneError> {
    check_param("shear_rate", rate, true, "finite")?;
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
