//! The plain data every metric reads: disk centres in a periodic box (or one with
//! walls, or with a sliding Lees–Edwards boundary), and their diameters; validated
//! once, borrowed by every metric.

use super::cells::CellList;
use super::error::{check, ObserveError};

/// One value for every disk, or one per disk (diameters, masses, radii).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PerDisk<'a> {
    /// The same value for all disks.
    All(f64),
    /// One value per disk, in the order of the positions.
    Each(&'a [f64]),
}

impl<'a> PerDisk<'a> {
    /// The value of disk `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> f64 {
        match *self {
            PerDisk::All(v) => v,
            PerDisk::Each(v) => v[i],
        }
    }

    /// The largest value (the value itself for [`PerDisk::All`]); NaN-free input assumed.
    pub fn max(&self) -> f64 {
        match *self {
            PerDisk::All(v) => v,
            PerDisk::Each(v) => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }

    /// The arithmetic mean (NaN for an empty slice).
    pub fn mean(&self) -> f64 {
        match *self {
            PerDisk::All(v) => v,
            PerDisk::Each(v) => v.iter().sum::<f64>() / v.len() as f64,
        }
    }

    /// Checks that there is one value per disk (for [`PerDisk::Each`]) and that
    /// every value is finite and passes `ok`.
    pub(crate) fn validate(
        &self,
        name: &'static str,
        n: usize,
        ok: impl Fn(f64) -> bool,
    ) -> Result<(), ObserveError> {
        match *self {
            PerDisk::All(v) => {
                if v.is_finite() && ok(v) {
                    Ok(())
                } else {
                    Err(ObserveError::InvalidParameter {
                        name,
                        value: v,
                        allowed: "finite and > 0",
                    })
                }
            }
            PerDisk::Each(values) => {
                if values.len() != n {
                    return Err(ObserveError::LengthMismatch {
                        name,
                        len: values.len(),
                        expected: n,
                    });
                }
                match values.iter().position(|&v| !(v.is_finite() && ok(v))) {
                    Some(index) => Err(ObserveError::InvalidDisk {
                        index,
                        what: name,
                        value: values[index],
                    }),
                    None => Ok(()),
                }
            }
        }
    }
}

impl From<f64> for PerDisk<'_> {
    fn from(v: f64) -> Self {
        PerDisk::All(v)
    }
}
impl<'a> From<&'a [f64]> for PerDisk<'a> {
    fn from(v: &'a [f64]) -> Self {
        PerDisk::Each(v)
    }
}
impl<'a> From<&'a alloc::vec::Vec<f64>> for PerDisk<'a> {
    fn from(v: &'a alloc::vec::Vec<f64>) -> Self {
        PerDisk::Each(v)
    }
}

/// A configuration of disks in a doubly periodic box, borrowed and validated:
/// N ≥ 1 centres inside [0, Lx) × [0, Ly), finite positive box sides and diameters.
/// Overlaps are allowed (an ideal-gas configuration is a valid input).
///
/// Every metric computes the displacement from disk i to disk j as
/// `(minimum_image(x_j − x_i, Lx), minimum_image(y_j − y_i, Ly))` and the squared
/// distance as `dx·dx + dy·dy`, in that order, so an independent O(N²) reference
/// written the same way reproduces every count bit for bit.
///
/// Two other boundaries are available: walls along an axis
/// ([`with_walls`](Self::with_walls)), and a sliding Lees–Edwards boundary
/// ([`with_shear_offset`](Self::with_shear_offset)), where the image of the box
/// one box up sits δ further along x. With a sliding boundary the displacement is
/// [`displacement`](Self::displacement): the y image first, then the x image of
/// the x difference shifted by that image's offset.
#[derive(Clone, Copy, Debug)]
pub struct Disks<'a> {
    positions: &'a [[f64; 2]],
    box_size: [f64; 2],
    /// Which axes are periodic (both, unless built with [`Disks::with_walls`]).
    pub(crate) periodic: [bool; 2],
    /// The Lees–Edwards offset reduced into (−Lx/2, Lx/2] (exactly, by the IEEE
    /// remainder), or `None` for a box whose images are not offset.
    shear: Option<f64>,
    diameters: PerDisk<'a>,
    max_diameter: f64,
}

impl<'a> Disks<'a> {
    /// Validates and wraps the data. `diameters` is a number (all alike) or a slice
    /// with one diameter per disk.
    pub fn new(
        positions: &'a [[f64; 2]],
        box_size: [f64; 2],
        diameters: impl Into<PerDisk<'a>>,
    ) -> Result<Disks<'a>, ObserveError> {
        let diameters = diameters.into();
        check_box(box_size)?;
        check_positions(positions, box_size)?;
        diameters.validate("diameter", positions.len(), |d| d > 0.0)?;
        Ok(Disks {
            positions,
            box_size,
            periodic: [true, true],
            shear: None,
            diameters,
            max_diameter: diameters.max(),
        })
    }

    /// The same disks in a box bounded by walls along the axes that are not
    /// `periodic`: displacements along those are plain differences, never an image.
    /// Clusters and neighbourhood counts take such boxes (a neighbourhood circle
    /// reaching past a wall counts no disks there); the metrics that integrate over
    /// the torus (g(r), S(k), P(σ_B)) refuse them with [`ObserveError::NotPeriodic`].
    ///
    /// A wall ends any sliding boundary: with an axis bounded, an offset set by
    /// [`with_shear_offset`](Self::with_shear_offset) is dropped (`[true, true]`
    /// keeps it).
    pub fn with_walls(mut self, periodic: [bool; 2]) -> Disks<'a> {
        self.periodic = periodic;
        if periodic != [true, true] {
            self.shear = None;
        }
        self
    }

    /// Which axes are periodic.
    pub fn periodic(&self) -> [bool; 2] {
        self.periodic
    }

    /// The same disks in a doubly periodic box with a sliding (Lees–Edwards)
    /// boundary, as [`Simulation::shear_offset`](crate::Simulation::shear_offset)
    /// gives it: the image of the box one box up, (x, y + Ly), sits `offset`
    /// further along x, at (x + δ, y + Ly); the one below at (x − δ, y − Ly). The
    /// images then form the lattice spanned by (Lx, 0) and (δ, Ly).
    ///
    /// The displacement from disk i to disk j ([`displacement`](Self::displacement))
    /// takes the y image first, `(dy, k_y) = minimum_image(y_j − y_i, Ly)` with
    /// dy = y_j − y_i + k_y·Ly, then the x image of the x difference shifted by that
    /// image's offset: `dx = minimum_image((x_j − x_i) + k_y·δ, Lx)` (for k_y = ±1 the
    /// sum `(x_j − x_i) + δ` or the difference `(x_j − x_i) − δ`; for k_y = 0 exactly
    /// the periodic box's dx). Every metric's range is below half the smaller box side,
    /// and the images of a disk are at least min(Lx, Ly) apart, so this is the one image
    /// within that range, if any.
    ///
    /// `offset` must be finite (else [`ObserveError::InvalidParameter`]); it is
    /// reduced into (−Lx/2, Lx/2] by the IEEE remainder, which is exact, so offsets
    /// that differ by a whole multiple of Lx give bit-identical results, and δ = 0
    /// gives those of the plain periodic box. The box must be doubly periodic (a
    /// wall and a sliding boundary do not mix): after [`with_walls`](Self::with_walls)
    /// with a bounded axis this is [`ObserveError::InvalidParameter`].
    ///
    /// Clusters, neighbourhood counts, g(r) and the Monte Carlo P(σ_B) take a sliding
    /// boundary; the exact P(σ_B) and S(k) refuse it with [`ObserveError::Sheared`].
    pub fn with_shear_offset(mut self, offset: f64) -> Result<Disks<'a>, ObserveError> {
        if !offset.is_finite() {
            return Err(ObserveError::InvalidParameter {
                name: "shear offset",
                value: offset,
                allowed: "finite",
            });
        }
        if self.periodic != [true, true] {
            return Err(ObserveError::InvalidParameter {
                name: "shear offset",
                value: offset,
                allowed: "only in a doubly periodic box (a sliding boundary and walls do not mix)",
            });
        }
        let lx = self.box_size[0];
        // The remainder lands in [−Lx/2, Lx/2] (ties to an even quotient): −Lx/2 is
        // the same slide as +Lx/2, which is kept, and −0 is 0.
        let r = libm::remainder(offset, lx);
        self.shear = Some(if r == -0.5 * lx {
            0.5 * lx
        } else if r == 0.0 {
            0.0
        } else {
            r
        });
        Ok(self)
    }

    /// The Lees–Edwards offset reduced into (−Lx/2, Lx/2], or `None` for a box whose
    /// images are not offset.
    pub fn shear_offset(&self) -> Option<f64> {
        self.shear
    }

    /// The displacement every metric uses from the point `from` to the point `to`
    /// (both inside the box): minimum image along periodic axes, with the
    /// Lees–Edwards offset across the sliding boundary (see
    /// [`with_shear_offset`](Self::with_shear_offset)), plain differences between walls.
    pub fn displacement(&self, from: [f64; 2], to: [f64; 2]) -> [f64; 2] {
        let d = [to[0] - from[0], to[1] - from[1]];
        match self.shear {
            Some(delta) => sheared_image(d, self.box_size, delta).0,
            None => {
                let along = |a: usize| {
                    if self.periodic[a] {
                        image(d[a], self.box_size[a])
                    } else {
                        d[a]
                    }
                };
                [along(0), along(1)]
            }
        }
    }

    /// `Ok` for a doubly periodic box, else [`ObserveError::NotPeriodic`].
    pub(crate) fn require_periodic(&self) -> Result<(), ObserveError> {
        if self.periodic == [true, true] {
            Ok(())
        } else {
            Err(ObserveError::NotPeriodic { boundary: "walls" })
        }
    }

    /// `Ok` without a sliding boundary, else [`ObserveError::Sheared`] naming the
    /// metric and `why` it needs images that are not offset.
    pub(crate) fn require_unsheared(
        &self,
        metric: &'static str,
        why: &'static str,
    ) -> Result<(), ObserveError> {
        match self.shear {
            None => Ok(()),
            Some(_) => Err(ObserveError::Sheared { metric, why }),
        }
    }

    /// The cell list of these disks for neighbours within `cutoff` (cells of side
    /// ≥ cutoff / `subdivide`), with their walls or sliding boundary.
    pub(crate) fn cells(&self, cutoff: f64, subdivide: usize) -> Result<CellList, ObserveError> {
        let list = CellList::with_axes(
            self.positions,
            self.box_size,
            self.periodic,
            cutoff,
            subdivide,
        )?;
        Ok(match self.shear {
            Some(delta) => list.with_shear(delta),
            None => list,
        })
    }

    /// Number of disks N.
    pub fn n(&self) -> usize {
        self.positions.len()
    }
    /// The centres.
    pub fn positions(&self) -> &'a [[f64; 2]] {
        self.positions
    }
    /// Box sides (Lx, Ly).
    pub fn box_size(&self) -> [f64; 2] {
        self.box_size
    }
    /// Box area A = Lx·Ly.
    pub fn area(&self) -> f64 {
        self.box_size[0] * self.box_size[1]
    }
    /// The diameters.
    pub fn diameters(&self) -> PerDisk<'a> {
        self.diameters
    }
    /// Diameter of disk `i`.
    #[inline(always)]
    pub fn diameter(&self, i: usize) -> f64 {
        self.diameters.get(i)
    }
    /// The largest diameter.
    pub fn max_diameter(&self) -> f64 {
        self.max_diameter
    }
    /// The mean diameter.
    pub fn mean_diameter(&self) -> f64 {
        self.diameters.mean()
    }
    /// Number density n = N / A.
    pub fn number_density(&self) -> f64 {
        self.n() as f64 / self.area()
    }
    /// Area fraction ν = Σ π σ_i² / (4 A) (overlaps not subtracted).
    pub fn area_fraction(&self) -> f64 {
        let s: f64 = match self.diameters {
            PerDisk::All(d) => self.n() as f64 * d * d,
            PerDisk::Each(d) => d.iter().map(|d| d * d).sum(),
        };
        core::f64::consts::PI * s / (4.0 * self.area())
    }
    /// Half the smaller box side: every distance a metric looks out to must be below it.
    pub fn half_min_side(&self) -> f64 {
        0.5 * self.box_size[0].min(self.box_size[1])
    }
    /// `Ok` if `value < half_min_side()`, else [`ObserveError::RangeTooLarge`].
    pub(crate) fn check_range(&self, what: &'static str, value: f64) -> Result<(), ObserveError> {
        check_range_in(self.box_size, what, value)
    }
}

/// The displacement `d` (a difference of two coordinates inside [0, L)) reduced to
/// the nearest periodic image: `d − L` if `d > L/2`, `d + L` if `d < −L/2`, else `d`.
///
/// `side` must be finite and > 0, and `d` finite within [−L, L] (one shift reaches
/// the nearest image only there): [`ObserveError::InvalidParameter`] otherwise.
pub fn minimum_image(d: f64, side: f64) -> Result<f64, ObserveError> {
    check("side", side, side > 0.0, "finite and > 0 (a box side)")?;
    check(
        "d",
        d,
        d.abs() <= side,
        "finite, within [-side, side] (a difference of two coordinates in the box)",
    )?;
    Ok(image(d, side))
}

/// [`minimum_image`] unchecked, for the metrics' inner loops (their boxes and
/// coordinates are checked once, before).
#[inline(always)]
pub(crate) fn image(d: f64, side: f64) -> f64 {
    let half = 0.5 * side;
    if d > half {
        d - side
    } else if d < -half {
        d + side
    } else {
        d
    }
}

/// As [`minimum_image`], also returning the image shift k ∈ {−1, 0, 1} such that
/// the result is `d + k·L`.
#[inline(always)]
pub(crate) fn minimum_image_shift(d: f64, side: f64) -> (f64, i32) {
    let half = 0.5 * side;
    if d > half {
        (d - side, -1)
    } else if d < -half {
        (d + side, 1)
    } else {
        (d, 0)
    }
}

/// The Lees–Edwards minimum image of the coordinate differences `d` (each between
/// two coordinates inside the box) with the offset `delta` in [−Lx/2, Lx/2]: the
/// displacement and its image (k_x, k_y), such that the displacement is
/// d + k_x·(Lx, 0) + k_y·(δ, Ly): k_y from the y difference, then k_x from the x
/// difference shifted by k_y·δ (within (−3Lx/2, 3Lx/2), so one shift reaches the
/// nearest image).
#[inline(always)]
pub(crate) fn sheared_image(d: [f64; 2], l: [f64; 2], delta: f64) -> ([f64; 2], [i32; 2]) {
    let (dy, ky) = minimum_image_shift(d[1], l[1]);
    let ux = if ky > 0 {
        d[0] + delta
    } else if ky < 0 {
        d[0] - delta
    } else {
        d[0]
    };
    let (dx, kx) = minimum_image_shift(ux, l[0]);
    ([dx, dy], [kx, ky])
}

/// Wraps coordinates into [0, Lx) × [0, Ly) (for configurations from other codes,
/// whose centres may be unwrapped). Non-finite coordinates are left as they are
/// (and rejected later by [`Disks::new`]). Both box sides must be finite and > 0
/// ([`ObserveError::InvalidBox`], nothing changed, otherwise).
pub fn wrap_into_box(positions: &mut [[f64; 2]], box_size: [f64; 2]) -> Result<(), ObserveError> {
    check_box(box_size)?;
    for p in positions.iter_mut() {
        for a in 0..2 {
            p[a] = wrap(p[a], box_size[a]);
        }
    }
    Ok(())
}

/// x mod L in [0, L).
pub(crate) fn wrap(x: f64, l: f64) -> f64 {
    if !x.is_finite() || (0.0..l).contains(&x) {
        return x;
    }
    let w = x - l * libm::floor(x / l);
    if w >= l || w < 0.0 {
        // x/l rounded up to an integer although x is just below a multiple of l.
        if w >= l {
            0.0
        } else {
            f64_below(l)
        }
    } else {
        w
    }
}

/// The largest double below a positive finite `l`.
pub(crate) fn f64_below(l: f64) -> f64 {
    f64::from_bits(l.to_bits() - 1)
}

pub(crate) fn check_box(box_size: [f64; 2]) -> Result<(), ObserveError> {
    if box_size.iter().all(|&l| l.is_finite() && l > 0.0) {
        Ok(())
    } else {
        Err(ObserveError::InvalidBox { box_size })
    }
}

pub(crate) fn check_positions(
    positions: &[[f64; 2]],
    box_size: [f64; 2],
) -> Result<(), ObserveError> {
    if positions.is_empty() {
        return Err(ObserveError::Empty { what: "positions" });
    }
    for (index, p) in positions.iter().enumerate() {
        for (a, &x) in p.iter().enumerate() {
            if !x.is_finite() {
                return Err(ObserveError::InvalidDisk {
                    index,
                    what: "position",
                    value: x,
                });
            }
            if !(0.0..box_size[a]).contains(&x) {
                return Err(ObserveError::OutsideBox {
                    index,
                    position: *p,
                });
            }
        }
    }
    Ok(())
}

/// `Ok` if `value` is below half the smaller side of `box_size`, else
/// [`ObserveError::RangeTooLarge`].
pub(crate) fn check_range_in(
    box_size: [f64; 2],
    what: &'static str,
    value: f64,
) -> Result<(), ObserveError> {
    let limit = 0.5 * box_size[0].min(box_size[1]);
    if value < limit {
        Ok(())
    } else {
        Err(ObserveError::RangeTooLarge { what, value, limit })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_lands_in_box() {
        for &(x, l) in &[
            (-1e-18, 1.0),
            (1.0, 1.0),
            (2.5, 1.0),
            (-3.25, 0.5),
            (0.3, 1.0),
        ] {
            let w = wrap(x, l);
            assert!((0.0..l).contains(&w), "{x} mod {l} = {w}");
        }
        assert_eq!(minimum_image(0.75, 1.0), Ok(-0.25));
        assert_eq!(minimum_image(-0.75, 1.0), Ok(0.25));
        assert_eq!(minimum_image(0.5, 1.0), Ok(0.5));
        assert_eq!(minimum_image_shift(0.75, 1.0), (-0.25, -1));
    }

    /// A side that is no box side, or a difference no two coordinates in the box
    /// make, is refused by name instead of giving a number (`(1, -1)` gave 2).
    #[test]
    fn minimum_image_and_wrapping_refuse_impossible_boxes() {
        let named = |r: Result<f64, ObserveError>| match r {
            Err(ObserveError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(named(minimum_image(1.0, -1.0)), "side");
        assert_eq!(named(minimum_image(0.1, 0.0)), "side");
        assert_eq!(named(minimum_image(0.1, f64::NAN)), "side");
        assert_eq!(named(minimum_image(f64::NAN, 1.0)), "d");
        assert_eq!(named(minimum_image(2.5, 1.0)), "d");
        assert_eq!(minimum_image(-1.0, 1.0), Ok(0.0));
        let mut p = [[0.5, 1.5]];
        for bad in [[0.0, 0.0], [1.0, -1.0], [f64::INFINITY, 1.0]] {
            assert!(matches!(
                wrap_into_box(&mut p, bad),
                Err(ObserveError::InvalidBox { .. })
            ));
            assert_eq!(p, [[0.5, 1.5]], "nothing is changed");
        }
        wrap_into_box(&mut p, [1.0, 1.0]).unwrap();
        assert_eq!(p, [[0.5, 0.5]]);
    }

    #[test]
    fn disks_validate() {
        let p = [[0.1, 0.2], [0.9, 0.5]];
        assert!(Disks::new(&p, [1.0, 1.0], 0.1).is_ok());
        assert!(matches!(
            Disks::new(&[], [1.0, 1.0], 0.1),
            Err(ObserveError::Empty { .. })
        ));
        assert!(matches!(
            Disks::new(&p, [1.0, f64::NAN], 0.1),
            Err(ObserveError::InvalidBox { .. })
        ));
        assert!(matches!(
            Disks::new(&[[1.0, 0.5]], [1.0, 1.0], 0.1),
            Err(ObserveError::OutsideBox { index: 0, .. })
        ));
        assert!(matches!(
            Disks::new(&p, [1.0, 1.0], -0.1),
            Err(ObserveError::InvalidParameter { .. })
        ));
        let d = [0.1];
        assert!(matches!(
            Disks::new(&p, [1.0, 1.0], &d[..]),
            Err(ObserveError::LengthMismatch { .. })
        ));
        let d = [0.1, 0.0];
        assert!(matches!(
            Disks::new(&p, [1.0, 1.0], &d[..]),
            Err(ObserveError::InvalidDisk { index: 1, .. })
        ));
    }
}
