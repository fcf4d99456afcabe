//! The velocity distribution and its fourth cumulant a₂ = ⟨c⁴⟩/(2⟨c²⟩²) − 1 (2D),
//! with c = v − V the peculiar velocity (V the mean velocity of the configuration).
//! For the 2D Maxwell distribution a₂ = 0; a homogeneously cooling gas has the
//! small Sonine value of docs/physics.md.

use super::error::{check, ObserveError};
use super::histogram::Histogram;
use super::series::check_velocities;

/// Sums of c² and c⁴ over one or more configurations (merge them to pool runs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VelocityStats {
    /// Velocities counted.
    pub n: u64,
    /// Σ |c|².
    pub sum_c2: f64,
    /// Σ |c|⁴.
    pub sum_c4: f64,
}

fn mean_velocity(velocities: &[[f64; 2]]) -> [f64; 2] {
    let n = velocities.len() as f64;
    let (sx, sy) = velocities
        .iter()
        .fold((0.0, 0.0), |(x, y), v| (x + v[0], y + v[1]));
    [sx / n, sy / n]
}

impl VelocityStats {
    /// The sums of one configuration, peculiar to its own mean velocity.
    pub fn of(velocities: &[[f64; 2]]) -> Result<VelocityStats, ObserveError> {
        if velocities.is_empty() {
            return Err(ObserveError::Empty { what: "velocities" });
        }
        check_velocities(velocities)?;
        let m = mean_velocity(velocities);
        let mut s = VelocityStats::default();
        for v in velocities {
            let (cx, cy) = (v[0] - m[0], v[1] - m[1]);
            let c2 = cx * cx + cy * cy;
            s.sum_c2 += c2;
            s.sum_c4 += c2 * c2;
        }
        s.n = velocities.len() as u64;
        Ok(s)
    }

    /// Pools another set of sums into this one.
    pub fn merge(&mut self, other: &VelocityStats) {
        self.n += other.n;
        self.sum_c2 += other.sum_c2;
        self.sum_c4 += other.sum_c4;
    }

    /// ⟨c²⟩.
    pub fn mean_square(&self) -> f64 {
        self.sum_c2 / self.n as f64
    }

    /// a₂ = ⟨c⁴⟩ / (2⟨c²⟩²) − 1, NaN when ⟨c²⟩ = 0 (no velocities, or all equal:
    /// [`a2`] reports that case as an error instead).
    pub fn a2(&self) -> f64 {
        let m2 = self.mean_square();
        (self.sum_c4 / self.n as f64) / (2.0 * m2 * m2) - 1.0
    }
}

/// a₂ of one configuration. It needs N ≥ 2 and velocities that are not all equal
/// (a₂ is a ratio over ⟨c²⟩): else [`ObserveError::TooFewDisks`] or
/// [`ObserveError::InvalidParameter`], never NaN.
pub fn a2(velocities: &[[f64; 2]]) -> Result<f64, ObserveError> {
    let s = VelocityStats::of(velocities)?;
    if velocities.len() < 2 {
        return Err(ObserveError::TooFewDisks {
            n: velocities.len(),
            needed: 2,
        });
    }
    let m2 = s.mean_square();
    check(
        "mean square peculiar speed <c^2>",
        m2,
        m2 > 0.0,
        "> 0 (a2 is undefined when every disk moves with the mean velocity)",
    )?;
    Ok(s.a2())
}

/// Validates a histogram request and returns the mean velocity to subtract.
fn checked_mean(
    velocities: &[[f64; 2]],
    v_max: f64,
    bins: usize,
) -> Result<[f64; 2], ObserveError> {
    check_range(v_max, bins)?;
    if velocities.is_empty() {
        return Err(ObserveError::Empty { what: "velocities" });
    }
    check_velocities(velocities)?;
    Ok(mean_velocity(velocities))
}

fn check_range(v_max: f64, bins: usize) -> Result<(), ObserveError> {
    check("v_max", v_max, v_max > 0.0, "finite, > 0")?;
    if bins == 0 {
        return Err(ObserveError::Empty { what: "bins" });
    }
    super::error::within("bins", bins as u64, super::MAX_BINS)
}

/// Histogram of the peculiar speeds |c| over [0, v_max); compare its
/// [`density`](Histogram::density) with [`maxwell_speed_density`].
pub fn speed_distribution(
    velocities: &[[f64; 2]],
    v_max: f64,
    bins: usize,
) -> Result<Histogram, ObserveError> {
    let m = checked_mean(velocities, v_max, bins)?;
    let mut h = Histogram::checked(0.0, v_max, bins)?;
    for v in velocities {
        let (cx, cy) = (v[0] - m[0], v[1] - m[1]);
        h.add(crate::math::sqrt(cx * cx + cy * cy));
    }
    Ok(h)
}

/// Histogram of both Cartesian components of c over [−v_max, v_max) (2N samples);
/// Maxwellian: a Gaussian of variance kT/m.
pub fn component_distribution(
    velocities: &[[f64; 2]],
    v_max: f64,
    bins: usize,
) -> Result<Histogram, ObserveError> {
    let m = checked_mean(velocities, v_max, bins)?;
    let mut h = Histogram::checked(-v_max, v_max, bins)?;
    for v in velocities {
        h.add(v[0] - m[0]);
        h.add(v[1] - m[1]);
    }
    Ok(h)
}

/// The 2D Maxwell speed density (m v / kT) exp(−m v² / (2kT)) of a speed `v` ≥ 0
/// at temperature `kt` > 0 of disks of mass `mass` > 0, all finite
/// ([`ObserveError::InvalidParameter`] naming the first that is not).
pub fn maxwell_speed_density(v: f64, kt: f64, mass: f64) -> Result<f64, ObserveError> {
    check("v", v, v >= 0.0, "finite and >= 0 (a speed)")?;
    check("kt", kt, kt > 0.0, "finite and > 0")?;
    check("mass", mass, mass > 0.0, "finite and > 0")?;
    Ok(mass * v / kt * libm::exp(-mass * v * v / (2.0 * kt)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A negative mass or a zero temperature is refused by name (they gave −1.65
    /// and NaN).
    #[test]
    fn the_maxwell_density_refuses_impossible_parameters() {
        let named = |r: Result<f64, ObserveError>| match r {
            Err(ObserveError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(named(maxwell_speed_density(1.0, -1.0, 1.0)), "kt");
        assert_eq!(named(maxwell_speed_density(1.0, 0.0, 1.0)), "kt");
        assert_eq!(named(maxwell_speed_density(1.0, 1.0, -1.0)), "mass");
        assert_eq!(named(maxwell_speed_density(-1.0, 1.0, 1.0)), "v");
        assert_eq!(named(maxwell_speed_density(f64::NAN, 1.0, 1.0)), "v");
        let d = maxwell_speed_density(1.0, 1.0, 1.0).unwrap();
        assert_eq!(d, libm::exp(-0.5));
    }
}
