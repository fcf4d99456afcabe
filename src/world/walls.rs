//! What a wall does to a disk that touches it.

use super::spec::Wall;
use crate::random::Random;

/// A disk re-emitted by a thermal wall at temperature kT: (normal speed away from
/// the wall, tangential velocity). The normal speed has the flux density
/// (m/kT) v exp(−m v²/2kT), sampled by inversion, v = √(−2 kT/m · ln u) with u on
/// (0, 1]; the tangential component is Gaussian of variance kT/m.
pub(crate) fn reemit(random: &mut Random, kt: f64, mass: f64) -> (f64, f64) {
    let s2 = kt / mass;
    let vn = crate::math::sqrt(-2.0 * s2 * libm::log(random.uniform()));
    let (g, _) = random.gaussian_pair();
    (vn, g * crate::math::sqrt(s2))
}

impl Wall {
    /// The wall as a kind code (0 hard, 1 thermal, 2 sliding thermal) and its
    /// value, for checkpoints and hashes; a sliding wall's speed follows as a
    /// second value ([`Wall::speed`]), so the older kinds keep their bytes.
    pub(crate) fn code(&self) -> (u32, f64) {
        match *self {
            Wall::Hard { restitution } => (0, restitution),
            Wall::Thermal { kt } => (1, kt),
            Wall::SlidingThermal { kt, .. } => (2, kt),
        }
    }

    /// The wall's temperature if it is thermal (sliding or not).
    pub(crate) fn thermal_kt(&self) -> Option<f64> {
        match *self {
            Wall::Hard { .. } => None,
            Wall::Thermal { kt } | Wall::SlidingThermal { kt, .. } => Some(kt),
        }
    }

    /// Whether the wall is thermal.
    pub(crate) fn is_thermal(&self) -> bool {
        self.thermal_kt().is_some()
    }

    /// The wall's velocity along itself, if it slides.
    pub(crate) fn speed(&self) -> Option<f64> {
        match *self {
            Wall::SlidingThermal { speed, .. } => Some(speed),
            _ => None,
        }
    }
}
