//! The gas relative to its flow: peculiar velocities c = v − u(y) for a uniform
//! shear flow u = (γ̇ (y − Ly/2) + u₀, v₀) (γ̇ = 0 for a gas at rest or drifting),
//! the kinetic part of the pressure tensor Σ m c ⊗ c and the granular temperature
//! of the peculiar motion. With the collision stress of `Simulation::collision_stress`
//! over a window, the pressure tensor is P A = Σ m c ⊗ c + ΔW / Δt, and the shear
//! viscosity η = −P_xy / γ̇.

use super::error::ObserveError;
use super::series::check_velocities;

/// The peculiar motion of a configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peculiar {
    /// Σ m c ⊗ c over the disks: (xx, xy, yy).
    pub kinetic_stress: [f64; 3],
    /// kT = Σ m |c|² / (2(N − 1)) (the mean flow's two offsets fitted).
    pub kt: f64,
    /// The fitted offsets (u₀, v₀) of the flow.
    pub mean_flow: [f64; 2],
}

/// The peculiar motion for a shear flow of rate `shear_rate` along x, its gradient
/// along y, in a box of height `ly`; the flow's offsets are the mass-weighted means.
pub fn peculiar(
    positions: &[[f64; 2]],
    velocities: &[[f64; 2]],
    masses: &[f64],
    shear_rate: f64,
    ly: f64,
) -> Result<Peculiar, ObserveError> {
    let n = positions.len();
    if n < 2 {
        return Err(ObserveError::Empty {
            what: "peculiar motion (it needs at least two disks)",
        });
    }
    for (name, len) in [("velocities", velocities.len()), ("masses", masses.len())] {
        if len != n {
            return Err(ObserveError::LengthMismatch {
                name,
                len,
                expected: n,
            });
        }
    }
    check_velocities(velocities)?;
    for (i, &m) in masses.iter().enumerate() {
        if !(m.is_finite() && m > 0.0) {
            return Err(ObserveError::InvalidDisk {
                index: i,
                what: "mass",
                value: m,
            });
        }
    }
    if !(shear_rate.is_finite() && ly.is_finite() && ly > 0.0) {
        return Err(ObserveError::InvalidParameter {
            name: "shear_rate",
            value: shear_rate,
            allowed: "finite, with a finite box height > 0",
        });
    }
    let profile = |p: &[f64; 2]| shear_rate * (p[1] - 0.5 * ly);
    let total: f64 = masses.iter().sum();
    let (mut u0, mut v0) = (0.0, 0.0);
    for ((p, v), m) in positions.iter().zip(velocities).zip(masses) {
        u0 += m * (v[0] - profile(p));
        v0 += m * v[1];
    }
    let (u0, v0) = (u0 / total, v0 / total);
    let mut s = [0.0; 3];
    for ((p, v), m) in positions.iter().zip(velocities).zip(masses) {
        let (cx, cy) = (v[0] - profile(p) - u0, v[1] - v0);
        s[0] += m * cx * cx;
        s[1] += m * cx * cy;
        s[2] += m * cy * cy;
    }
    Ok(Peculiar {
        kinetic_stress: s,
        kt: (s[0] + s[2]) / (2.0 * (n - 1) as f64),
        mean_flow: [u0, v0],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pure_shear_profile_has_no_peculiar_motion() {
        let pos = [[0.1, 0.2], [0.5, 0.7], [0.9, 0.4]];
        let vel: Vec<[f64; 2]> = pos
            .iter()
            .map(|p| [2.0 * (p[1] - 0.5) + 0.3, -0.1])
            .collect();
        let p = peculiar(&pos, &vel, &[1.0; 3], 2.0, 1.0).unwrap();
        assert!(p.kt.abs() < 1e-30 && p.kinetic_stress.iter().all(|x| x.abs() < 1e-30));
        assert!((p.mean_flow[0] - 0.3).abs() < 1e-15 && (p.mean_flow[1] + 0.1).abs() < 1e-15);
    }

    #[test]
    fn correlated_motion_gives_a_shear_stress() {
        // c_x = c_y for two disks, opposite for the others: Σ c_x c_y = 2 − 2 = 0;
        // then all along the diagonal: 4.
        let pos = [[0.0, 0.5]; 4];
        let diag = [[1.0, 1.0], [-1.0, -1.0], [1.0, 1.0], [-1.0, -1.0]];
        let p = peculiar(&pos, &diag, &[1.0; 4], 0.0, 1.0).unwrap();
        assert_eq!(p.kinetic_stress, [4.0, 4.0, 4.0]);
        assert_eq!(p.kt, 8.0 / 6.0);
        assert!(peculiar(&pos[..1], &diag[..1], &[1.0], 0.0, 1.0).is_err());
    }
}
