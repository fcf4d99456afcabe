//! A sliding thermal wall: a thermal wall moving along itself, re-emitting disks
//! from its Maxwell flux distribution in its own frame (plane Couette flow between
//! two of them). The drag of the gas on it is the traction the engine keeps.

use super::{thermal, Incoming, Outgoing};
use crate::random::Random;

pub(super) fn respond(kt: f64, speed: f64, c: Incoming, random: &mut Random) -> Outgoing {
    let (normal, tangential) = thermal::reemit(random, kt, c.mass);
    Outgoing {
        toward: -normal,
        along: tangential + speed,
        inelastic: false,
        works: true,
    }
}

/// (a + b)² ≤ 2a² + 2b²: the wall's speed on top of its spread.
pub(super) fn gain(kt: f64, speed: f64, m: f64) -> f64 {
    2.0 * thermal::gain(kt, m) + 2.0 * speed * speed
}
