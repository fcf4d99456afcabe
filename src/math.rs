//! The only floating-point functions the trajectory may use.
//!
//! Determinism rule: the collisions, flights and predictions use +, −, ×, ÷ and √
//! only, all correctly rounded in IEEE 754. `sqrt` is the hardware instruction,
//! through std or through libm's `arch` feature without it; correctly rounded, so
//! the bits agree. Transcendentals (`log`, `sin`, `cos`) enter where random variates
//! are drawn (initial velocities and spins, a thermal wall's re-emission in
//! `world/wall/thermal.rs`, the thermostat's waits and kicks in `world/mod.rs`) and
//! where a wall moves (`world/wall/vibrating.rs`: the wall's position and velocity,
//! its contact search); they always come from `libm`'s portable code, never from the
//! platform's math library, so they too give the same bits on every host.

#[inline(always)]
pub(crate) fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sqrt(x)
    }
}

#[inline(always)]
pub(crate) fn floor(x: f64) -> f64 {
    libm::floor(x)
}

/// Exact sum `a + b = s + e` (Knuth's TwoSum), used to keep the absolute clock
/// as a double-double while the event loop runs on a rebased local clock.
#[inline]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// A float for messages: Rust's shortest round-trip form where it is short
/// (0.3, 1024, 0), the `{:e}` form elsewhere (1e300, 2.5e-12), so no message
/// prints a number with hundreds of digits.
/// The library's messages use it; hosts that word their own may too.
#[derive(Clone, Copy, Debug)]
pub struct Short(pub f64);

impl core::fmt::Display for Short {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let x = self.0;
        let a = if x < 0.0 { -x } else { x };
        if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod short_tests {
    use super::Short;
    use alloc::format;

    #[test]
    fn messages_print_floats_short() {
        assert_eq!(format!("{}", Short(0.3)), "0.3");
        assert_eq!(format!("{}", Short(1e300)), "1e300");
        assert_eq!(format!("{}", Short(-2.5e-12)), "-2.5e-12");
        assert_eq!(format!("{}", Short(f64::NAN)), "NaN");
        assert_eq!(format!("{}", Short(f64::INFINITY)), "inf");
        assert_eq!(format!("{}", Short(0.0)), "0");
        assert!(format!("{}", Short(f64::MAX)).len() < 30);
    }
}
