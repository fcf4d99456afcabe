//! The only floating-point functions the trajectory may use.
//!
//! Determinism rule: the trajectory uses +, −, ×, ÷ and √ only, all correctly
//! rounded in IEEE 754. `sqrt` is the hardware instruction, through std or
//! through libm's `arch` feature without it; correctly rounded, so the bits agree.
//! Transcendentals (used only when sampling initial velocities) always come
//! from `libm`, never from the platform's math library.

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
