//! Rough disks: angular velocity and tangential restitution (Huthmann & Zippelius
//! 1997; Luding, Huthmann, McNamara & Zippelius 1998).
//!
//! A rough disk i has an angular velocity ω_i and a moment of inertia
//! I_i = q m_i (σ_i/2)². At contact, with n̂ the unit vector from j to i and
//! t̂ = ẑ × n̂, the contact points' relative tangential velocity is
//! g_t = (v_i − v_j)·t̂ − (R_i ω_i + R_j ω_j), R = σ/2. A collision reverses it to
//! −β g_t (β ∈ [−1, 1]: −1 smooth, +1 perfectly rough) with the tangential impulse
//! J_t t̂ on i (−J_t t̂ on j), J_t = −(1 + β) q/(1 + q) μ g_t, μ = m_i m_j/(m_i + m_j):
//! Δv_i = J_t t̂/m_i, Δω_i = −R_i J_t/I_i = −J_t/(q m_i R_i), and alike for j with
//! −J_t. The normal part is the scene's law unchanged. Angular momentum about the
//! contact point is conserved (the orbital change r J_t ẑ cancels the spins'
//! −(R_i + R_j) J_t); energy is conserved at β = ±1 with r = 1.
//!
//! A smooth scene (β = −1, or no roughness) stores no angular state at all: the
//! engine's `spin` array is empty and its collisions take the smooth path.

use crate::error::SceneError;
use crate::rules;
use serde::{Deserialize, Serialize};

fn uniform_disk() -> f64 {
    0.5
}

/// The roughness of a scene's disks.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Roughness {
    /// Tangential restitution β ∈ [−1, 1]: −1 smooth (no angular state), 0 sticks the
    /// contact points, +1 perfectly rough (elastic in the tangential direction).
    pub beta: f64,
    /// Moment of inertia factor q ∈ (0, 1]: I = q m (σ/2)² (½ for a uniform disk,
    /// 1 for a ring). Scene files may leave it out: ½.
    #[serde(default = "uniform_disk")]
    pub q: f64,
}

impl Roughness {
    /// Uniform disks (q = ½) with tangential restitution β.
    pub fn disks(beta: f64) -> Roughness {
        Roughness { beta, q: 0.5 }
    }

    /// Whether disks of this roughness ever exchange angular momentum (β ≠ −1).
    pub fn is_rough(&self) -> bool {
        self.beta != -1.0
    }

    pub(crate) fn validate(&self) -> Result<(), SceneError> {
        rules::ROUGHNESS_BETA.check("roughness.beta", self.beta)?;
        rules::ROUGHNESS_Q.check("roughness.q", self.q)?;
        Ok(())
    }
}

/// The roughness as the event loop applies it (rough scenes only).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rough {
    pub beta: f64,
    pub q: f64,
    /// (1 + β) q/(1 + q): J_t = −k μ g_t.
    pub k: f64,
}

impl Rough {
    /// `None` for smooth disks (β = −1): they carry no angular state.
    pub fn of(r: Option<Roughness>) -> Result<Option<Rough>, SceneError> {
        match r {
            None => Ok(None),
            Some(r) => {
                r.validate()?;
                Ok(r.is_rough().then(|| Rough {
                    beta: r.beta,
                    q: r.q,
                    k: (1.0 + r.beta) * r.q / (1.0 + r.q),
                }))
            }
        }
    }

    pub fn roughness(&self) -> Roughness {
        Roughness {
            beta: self.beta,
            q: self.q,
        }
    }

    /// Moment of inertia of a disk of mass m and diameter σ.
    pub fn inertia(&self, m: f64, sigma: f64) -> f64 {
        self.q * m * 0.25 * sigma * sigma
    }
}
