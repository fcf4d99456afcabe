//! Collision laws: how much of the normal relative velocity survives a collision.

use crate::error::SceneError;

/// The dissipation model of the paper (Section 2), as the user states it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Restitution {
    /// Elastic collisions, r = 1.
    Elastic,
    /// Contact-velocity model (Eqs. 2–4): the normal relative velocity is reversed
    /// and scaled by r ∈ [0, 1]; the tangential one is unchanged. Both disks get the
    /// factor ½(1 + r) (Eq. 4 of the paper has a typo, a stray 2).
    ContactVelocity(f64),
    /// Momentum-exchange model (Eqs. 10–12): the normal momentum exchanged is r_M
    /// times the elastic one, r_M ∈ [0.5, 1]; equivalent to r = 2 r_M − 1.
    MomentumExchange(f64),
}

impl Restitution {
    /// The coefficient of normal restitution r of this law.
    pub fn r(&self) -> f64 {
        match *self {
            Restitution::Elastic => 1.0,
            Restitution::ContactVelocity(r) => r,
            Restitution::MomentumExchange(rm) => 2.0 * rm - 1.0,
        }
    }

    /// The exchange factor α = ½(1 + r) = r_M applied to the elastic exchange.
    ///
    /// It is taken as given for the momentum-exchange model and computed for the
    /// contact-velocity model, so `MomentumExchange(x)` and `ContactVelocity(2x − 1)`
    /// give bit-identical trajectories whenever ½(1 + (2x − 1)) rounds back to x.
    pub fn alpha(&self) -> f64 {
        match *self {
            Restitution::Elastic => 1.0,
            Restitution::ContactVelocity(r) => 0.5 * (1.0 + r),
            Restitution::MomentumExchange(rm) => rm,
        }
    }

    /// Checks the law together with a TC model duration `tc` (≥ 0, 0 = off), as a
    /// scene does: the same typed errors, without building anything.
    pub fn validate_with_tc(&self, tc: f64) -> Result<(), SceneError> {
        Law::new(*self, tc).map(|_| ())
    }

    pub(crate) fn validate(&self) -> Result<(), SceneError> {
        match *self {
            Restitution::Elastic => Ok(()),
            Restitution::ContactVelocity(r) => {
                if r.is_finite() && (0.0..=1.0).contains(&r) {
                    Ok(())
                } else {
                    Err(SceneError::InvalidParameter {
                        name: "restitution r",
                        value: r,
                        allowed: "0 <= r <= 1",
                    })
                }
            }
            Restitution::MomentumExchange(rm) => {
                if rm.is_finite() && (0.5..=1.0).contains(&rm) {
                    Ok(())
                } else {
                    Err(SceneError::InvalidParameter {
                        name: "momentum exchange r_M",
                        value: rm,
                        allowed:
                            "0.5 <= r_M <= 1 (r_M < 0.5 leaves the disks overlapping: nonphysical)",
                    })
                }
            }
        }
    }
}

/// The law as the event loop applies it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Law {
    pub restitution: Restitution,
    /// α = ½(1 + r).
    pub alpha: f64,
    /// TC model duration t_c (Luding & McNamara 1998): a collision is elastic when
    /// either disk collided less than t_c before. 0 switches the model off.
    pub tc: f64,
}

impl Law {
    pub fn new(restitution: Restitution, tc: f64) -> Result<Self, SceneError> {
        restitution.validate()?;
        if !(tc.is_finite() && tc >= 0.0) {
            return Err(SceneError::InvalidParameter {
                name: "tc",
                value: tc,
                allowed: "finite, >= 0 (0 switches the TC model off)",
            });
        }
        Ok(Law {
            restitution,
            alpha: restitution.alpha(),
            tc,
        })
    }
}
