//! A thermal wall: it re-emits every disk that touches it from its Maxwell flux
//! distribution at its temperature, whatever the disk brought.

use super::{Incoming, Outgoing};
use crate::random::Random;

/// A disk re-emitted by a thermal wall at temperature kT: (normal speed away from
/// the wall, tangential velocity). The normal speed has the flux density
/// (m/kT) v exp(−m v²/2kT), sampled by inversion, v = √(−2 kT/m · ln u) with u on
/// (0, 1]; the tangential component is Gaussian of variance kT/m.
pub(crate) fn reemit(random: &mut Random, kt: f64, mass: f64) -> (f64, f64) {
    let s2 = kt / mass;
    // libm's log, like its sin and cos elsewhere: the same bits on every host.
    let vn = crate::math::sqrt(-2.0 * s2 * libm::log(random.uniform()));
    let (g, _) = random.gaussian_pair();
    (vn, g * crate::math::sqrt(s2))
}

pub(super) fn respond(kt: f64, c: Incoming, random: &mut Random) -> Outgoing {
    let (speed, tangential) = reemit(random, kt, c.mass);
    Outgoing {
        toward: -speed,
        along: tangential,
        inelastic: false,
        works: true,
    }
}

/// The speed² a re-emission may give, bounded by ten standard deviations of its
/// distribution (where the stream's 53-bit variates end).
pub(super) fn gain(kt: f64, m: f64) -> f64 {
    100.0 * kt / m
}
