//! The scalar of the dynamical state: f64 (default), f32, or double-double.
//!
//! The event loop is generic over [`Real`], so each precision is a separate
//! compiled engine and the default f64 engine is exactly the code it was before the
//! choice existed (its bits and speed are pinned by the golden tests and the
//! benchmark). f32 halves nothing that matters here (a disk record stays one cache
//! line) but shows what single precision costs in accuracy; [`Dd`] (double-double,
//! about 106 bits) is the reference that f64 trajectories are measured against.
//!
//! Determinism: every implementation uses only +, −, ×, ÷ and √ of IEEE binary32 or
//! binary64, correctly rounded, and no fused multiply-add, so the bits are the same
//! on every platform.

use core::cmp::Ordering;
use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};
use serde::{Deserialize, Serialize};

/// Floating-point format of the dynamical state (positions, velocities, times).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Precision {
    /// IEEE binary32: fast to move, accurate to about 6·10⁻⁸ relative.
    F32,
    /// IEEE binary64, the default.
    #[default]
    F64,
    /// Double-double (an unevaluated sum of two f64, about 106 bits): the
    /// high-precision reference.
    DoubleDouble,
}

impl Precision {
    /// Bits of significand.
    pub fn significand_bits(self) -> u32 {
        match self {
            Precision::F32 => 24,
            Precision::F64 => 53,
            Precision::DoubleDouble => 106,
        }
    }
}

/// Arithmetic the engine needs of its scalar.
pub(crate) trait Real:
    Copy
    + Debug
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + Send
    + Sync
    + 'static
{
    const PRECISION: Precision;
    const ZERO: Self;
    const INFINITY: Self;
    const NEG_INFINITY: Self;
    /// 64-bit words per value in checkpoints and state hashes.
    const WORDS: usize;
    /// The relative rounding unit (machine epsilon), as an f64.
    const EPSILON: f64;
    /// A zero-sized type whose alignment the disk record takes.
    type Align: Copy + Debug + PartialEq + Send + Sync + 'static;
    /// Nearest value (exact for f64 and double-double).
    fn from_f64(x: f64) -> Self;
    /// Nearest f64 (exact for f32 and f64).
    fn to_f64(self) -> f64;
    /// The value as an unevaluated sum hi + lo of two f64 (lo = 0 but for double-double).
    fn parts(self) -> (f64, f64);
    fn sqrt(self) -> Self;
    /// The exact bits, `WORDS` words (the rest zero).
    fn to_words(self) -> [u64; 2];
    /// Inverse of `to_words`; `None` for bits no value of this type has.
    fn from_words(w: [u64; 2]) -> Option<Self>;
}

/// Cache-line alignment (a 64-byte f64 record is exactly one line).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(64))]
pub(crate) struct LineAligned;

/// Natural alignment (a 40-byte f32 record packs 8 records into 5 lines).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct WordAligned;

impl Real for f64 {
    const PRECISION: Precision = Precision::F64;
    type Align = LineAligned;
    const ZERO: f64 = 0.0;
    const INFINITY: f64 = f64::INFINITY;
    const NEG_INFINITY: f64 = f64::NEG_INFINITY;
    const WORDS: usize = 1;
    const EPSILON: f64 = f64::EPSILON;
    #[inline(always)]
    fn from_f64(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn parts(self) -> (f64, f64) {
        (self, 0.0)
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        crate::math::sqrt(self)
    }
    fn to_words(self) -> [u64; 2] {
        [self.to_bits(), 0]
    }
    fn from_words(w: [u64; 2]) -> Option<f64> {
        (w[1] == 0).then(|| f64::from_bits(w[0]))
    }
}

impl Real for f32 {
    const PRECISION: Precision = Precision::F32;
    type Align = WordAligned;
    const ZERO: f32 = 0.0;
    const INFINITY: f32 = f32::INFINITY;
    const NEG_INFINITY: f32 = f32::NEG_INFINITY;
    const WORDS: usize = 1;
    const EPSILON: f64 = f32::EPSILON as f64;
    #[inline(always)]
    fn from_f64(x: f64) -> f32 {
        x as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn parts(self) -> (f64, f64) {
        (self as f64, 0.0)
    }
    #[inline(always)]
    fn sqrt(self) -> f32 {
        #[cfg(feature = "std")]
        {
            f32::sqrt(self)
        }
        #[cfg(not(feature = "std"))]
        {
            libm::sqrtf(self)
        }
    }
    /// Stored widened to f64 (exact), so the checkpoint layout is the f64 one.
    fn to_words(self) -> [u64; 2] {
        [(self as f64).to_bits(), 0]
    }
    fn from_words(w: [u64; 2]) -> Option<f32> {
        let x = f64::from_bits(w[0]);
        let y = x as f32;
        // NaN never round-trips bitwise; every other f32 does.
        (w[1] == 0 && (y as f64).to_bits() == w[0]).then_some(y)
    }
}

/// A double-double number hi + lo with |lo| ≤ ½ ulp(hi) (Dekker 1971; Hida, Li &
/// Bailey's QD library): about 106 significant bits from f64 operations only.
/// Infinite values have lo = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dd {
    hi: f64,
    lo: f64,
}

/// a + b = s + e exactly (Knuth's TwoSum).
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// a + b = s + e exactly, given |a| ≥ |b| (Dekker's FastTwoSum).
#[inline(always)]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// Veltkamp's split of a into two 26-bit halves.
#[inline(always)]
fn split(a: f64) -> (f64, f64) {
    const SPLITTER: f64 = 134_217_729.0; // 2^27 + 1
    let c = SPLITTER * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// a × b = p + e exactly (Dekker's TwoProduct, without fused multiply-add so the
/// bits do not depend on the platform).
#[inline(always)]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

impl Dd {
    /// The double-double hi + lo (normalised).
    pub fn new(hi: f64, lo: f64) -> Dd {
        let (hi, lo) = two_sum(hi, lo);
        Dd::finish(hi, lo)
    }
    /// Infinities and NaN carry no low part (the error terms would be NaN).
    #[inline(always)]
    fn finish(hi: f64, lo: f64) -> Dd {
        if hi.is_finite() {
            Dd { hi, lo }
        } else {
            Dd { hi, lo: 0.0 }
        }
    }
}

impl Add for Dd {
    type Output = Dd;
    /// The accurate ("IEEE") double-double sum.
    #[inline(always)]
    fn add(self, b: Dd) -> Dd {
        let (s1, s2) = two_sum(self.hi, b.hi);
        if !s1.is_finite() {
            return Dd { hi: s1, lo: 0.0 };
        }
        let (t1, t2) = two_sum(self.lo, b.lo);
        let (s1, s2) = quick_two_sum(s1, s2 + t1);
        let (hi, lo) = quick_two_sum(s1, s2 + t2);
        Dd::finish(hi, lo)
    }
}

impl Neg for Dd {
    type Output = Dd;
    #[inline(always)]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    #[inline(always)]
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    #[inline(always)]
    fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        if !p.is_finite() || p == 0.0 {
            // ∞, NaN and zero products: the f64 rules (the error terms would be NaN).
            return Dd { hi: p, lo: 0.0 };
        }
        let (hi, lo) = quick_two_sum(p, e + (self.hi * b.lo + self.lo * b.hi));
        Dd::finish(hi, lo)
    }
}

impl Div for Dd {
    type Output = Dd;
    /// Long division with three f64 quotient digits.
    #[inline(always)]
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        if !q1.is_finite() || !b.hi.is_finite() || q1 == 0.0 {
            return Dd { hi: q1, lo: 0.0 };
        }
        let r = self - b * Dd { hi: q1, lo: 0.0 };
        let q2 = r.hi / b.hi;
        let r = r - b * Dd { hi: q2, lo: 0.0 };
        let q3 = r.hi / b.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo } + Dd { hi: q3, lo: 0.0 }
    }
}

impl AddAssign for Dd {
    #[inline(always)]
    fn add_assign(&mut self, b: Dd) {
        *self = *self + b;
    }
}

impl SubAssign for Dd {
    #[inline(always)]
    fn sub_assign(&mut self, b: Dd) {
        *self = *self - b;
    }
}

impl PartialOrd for Dd {
    /// Normalised values order by (hi, lo).
    #[inline(always)]
    fn partial_cmp(&self, b: &Dd) -> Option<Ordering> {
        match self.hi.partial_cmp(&b.hi)? {
            Ordering::Equal => self.lo.partial_cmp(&b.lo),
            o => Some(o),
        }
    }
}

impl Real for Dd {
    const PRECISION: Precision = Precision::DoubleDouble;
    type Align = LineAligned;
    const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    const INFINITY: Dd = Dd {
        hi: f64::INFINITY,
        lo: 0.0,
    };
    const NEG_INFINITY: Dd = Dd {
        hi: f64::NEG_INFINITY,
        lo: 0.0,
    };
    const WORDS: usize = 2;
    /// 2⁻¹⁰⁴: two f64 significands.
    const EPSILON: f64 = f64::EPSILON * f64::EPSILON;
    #[inline(always)]
    fn from_f64(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self.hi
    }
    #[inline(always)]
    fn parts(self) -> (f64, f64) {
        (self.hi, self.lo)
    }
    /// One Newton step from the f64 root (Karp & Markstein): r = s + (a − s²)/(2s).
    #[inline(always)]
    fn sqrt(self) -> Dd {
        if !(self.hi > 0.0) || !self.hi.is_finite() {
            return Dd {
                hi: crate::math::sqrt(self.hi),
                lo: 0.0,
            };
        }
        let s = crate::math::sqrt(self.hi);
        let (p, e) = two_prod(s, s);
        let r = self - Dd { hi: p, lo: e };
        let (hi, lo) = quick_two_sum(s, r.hi / (2.0 * s));
        Dd::finish(hi, lo)
    }
    fn to_words(self) -> [u64; 2] {
        [self.hi.to_bits(), self.lo.to_bits()]
    }
    fn from_words(w: [u64; 2]) -> Option<Dd> {
        let (hi, lo) = (f64::from_bits(w[0]), f64::from_bits(w[1]));
        // Only normalised values (hi the rounded sum) are states the engine makes.
        let normal = if hi.is_finite() {
            lo.is_finite() && hi + lo == hi
        } else {
            lo == 0.0
        };
        normal.then_some(Dd { hi, lo })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dd(x: f64) -> Dd {
        Dd::from_f64(x)
    }

    /// Checks a double-double against exact rational arithmetic on i128 multiples of
    /// 2^-k, where the operands are chosen so the exact result is representable.
    #[test]
    fn sums_and_products_are_exact_where_106_bits_suffice() {
        // (1 + 2^-60) + 2^-100 needs 101 bits: exact in double-double.
        let a = Dd::new(1.0, 2f64.powi(-60));
        let s = a + dd(2f64.powi(-100));
        assert_eq!(s.hi, 1.0);
        assert_eq!(s.lo, 2f64.powi(-60) + 2f64.powi(-100));
        // (1 + 2^-30)² = 1 + 2^-29 + 2^-60 exactly.
        let b = dd(1.0 + 2f64.powi(-30));
        let p = b * b;
        assert_eq!(p.hi, 1.0 + 2f64.powi(-29));
        assert_eq!(p.lo, 2f64.powi(-60));
        // Subtraction recovers the low part exactly.
        assert_eq!((p - dd(1.0 + 2f64.powi(-29))).hi, 2f64.powi(-60));
    }

    #[test]
    fn division_and_root_reach_about_106_bits() {
        let third = dd(1.0) / dd(3.0);
        let back = third * dd(3.0) - dd(1.0);
        assert!(back.hi.abs() < 1e-31, "{back:?}");
        let r2 = dd(2.0).sqrt();
        let err = r2 * r2 - dd(2.0);
        assert!(err.hi.abs() < 1e-31, "{err:?}");
        // Against a known expansion: √2 = 1.41421356237309504880168872420969807856967…
        assert_eq!(r2.hi, core::f64::consts::SQRT_2);
        // Low part to within a few units of 2^-106 of the true -9.6672933134529130e-17.
        assert!(
            (r2.lo - (-9.667293313452913e-17)).abs() < 4e-32,
            "{:e}",
            r2.lo
        );
    }

    #[test]
    fn infinities_propagate_without_nan() {
        let inf = Dd::INFINITY;
        assert_eq!(inf + dd(1.0), inf);
        assert_eq!(dd(1.0) + inf, inf);
        assert_eq!(inf * dd(2.0), inf);
        assert_eq!(dd(1.0) / dd(0.0), inf);
        assert_eq!(dd(-1.0) / dd(0.0), Dd::NEG_INFINITY);
        assert!(dd(1.0) < inf && Dd::NEG_INFINITY < dd(1.0));
        assert!(dd(-1.0).sqrt().hi.is_nan());
        assert_eq!(dd(0.0).sqrt(), dd(0.0));
    }

    #[test]
    fn order_follows_the_low_part() {
        let a = Dd::new(1.0, 1e-20);
        let b = Dd::new(1.0, 2e-20);
        // Each operator on its own: they are separate impls.
        assert!(a < b);
        assert!(b > a);
        assert!(a != b);
        assert!(a > dd(1.0));
    }

    #[test]
    fn words_round_trip_and_reject_impossible_bits() {
        for x in [0.0, -0.0, 1.5, f64::INFINITY, 1e-300] {
            assert_eq!(
                f64::from_words(x.to_words()).map(f64::to_bits),
                Some(x.to_bits())
            );
            let f = x as f32;
            assert_eq!(
                f32::from_words(f.to_words()).map(f32::to_bits),
                Some(f.to_bits())
            );
        }
        let d = Dd::new(1.0, 1e-20);
        assert_eq!(Dd::from_words(d.to_words()), Some(d));
        // An f64 that is not an f32, and an unnormalised double-double.
        assert_eq!(f32::from_words([0.1f64.to_bits(), 0]), None);
        assert_eq!(Dd::from_words([1.0f64.to_bits(), 1.0f64.to_bits()]), None);
    }

    #[test]
    fn f64_and_f32_are_their_own_arithmetic() {
        assert_eq!(<f64 as Real>::from_f64(0.1).to_bits(), 0.1f64.to_bits());
        assert_eq!(<f32 as Real>::from_f64(0.1), 0.1f32);
        assert_eq!(Real::sqrt(2.0f64), 2.0f64.sqrt());
    }
}
