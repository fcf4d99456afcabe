//! A hard wall: the normal velocity reversed and scaled by the restitution, the
//! tangential one kept (elastic under the TC rule).

use super::{Incoming, Outgoing};

pub(super) fn respond(restitution: f64, c: Incoming) -> Outgoing {
    let e = if c.tc_elastic { 1.0 } else { restitution };
    Outgoing {
        // A disk already moving away (by rounding) is left alone.
        toward: if c.toward > 0.0 {
            -(e * c.toward)
        } else {
            c.toward
        },
        along: c.along,
        inelastic: e < 1.0,
        works: false,
    }
}
