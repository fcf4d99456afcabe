//! Collision laws: how much of the normal relative velocity survives a collision.
//!
//! Three laws are constant (elastic, contact-velocity, momentum-exchange): one
//! exchange factor α = ½(1 + r) for every collision. Two depend on the impact speed
//! v_n = |k·g|, the normal relative speed at contact: the threshold law (elastic
//! below v₀) and the viscoelastic law of Brilliantov, Spahn, Hertzsch & Pöschel
//! (1996). Their ε(v_n) uses +, −, ×, ÷ only (the fifth root by Newton's
//! iteration from a bit-exact guess), so it gives the same bits everywhere; the
//! engine computes v_n (one square root) only when one of them is in force.

use crate::error::SceneError;
use crate::rules;

/// The dissipation model of the paper (Section 2), as the user states it, and the
/// two velocity-dependent laws beyond it.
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
    /// Threshold law: the contact-velocity rule with coefficient `r` ∈ [0, 1] for
    /// impacts at a normal speed v_n ≥ `v0`, and elastic (ε = 1) for slower ones
    /// (v_n < `v0`), a common cure for inelastic collapse. `v0` ≥ 0 is a speed in
    /// the scene's units; `v0 = 0` is `ContactVelocity(r)`, bit for bit.
    Threshold {
        /// The coefficient of restitution of impacts at v_n ≥ v0.
        r: f64,
        /// The threshold speed v₀ (finite, ≥ 0).
        v0: f64,
    },
    /// Viscoelastic spheres (Brilliantov, Spahn, Hertzsch & Pöschel, PRE 53, 5382
    /// (1996); coefficients of Schwager & Pöschel, PRE 57, 650 (1998)): the
    /// coefficient of normal restitution at impact speed v_n is the series
    /// ε = 1 − C₁ δ v_n^{1/5} + C₂ δ² v_n^{2/5}, truncated after the second order,
    /// with C₁ = Γ(3/5)√π/(2^{1/5} 5^{2/5} Γ(21/10)) ≈ 1.15345 and C₂ = 3C₁²/5 ≈ 0.79827.
    ///
    /// `delta` is the material's one parameter δ = A κ^{2/5}, in units of
    /// velocity^{−1/5} (the scene's velocity unit): A is the dissipative time of the
    /// viscoelastic (Kuwabara–Kono) contact and κ = (3/2)^{3/2} Y √R_eff /
    /// (m_eff (1 − ν²)) its elastic constant (Young's modulus Y, Poisson ratio ν,
    /// R_eff and m_eff the pair's reduced radius and mass), as in Brilliantov &
    /// Pöschel, *Kinetic Theory of Granular Gases* (2004). Finite and ≥ 0; 0 is
    /// elastic.
    ///
    /// The truncated series is accurate for β = δ v_n^{1/5} ≲ 0.2 (0.46 % above the
    /// exact viscoelastic ε there, 0.05 % at β = 0.1; docs/physics.md). It falls
    /// until β* = C₁/(2C₂) ≈ 0.7225, where it reaches its minimum 1 − C₁²/(4C₂) =
    /// 7/12, and then would rise again; faster impacts (β > β*) are given ε(β*), so
    /// ε is continuous, never increases with v_n, lies in [7/12, 1] and tends to 1
    /// as v_n → 0. Choose δ so that the gas's typical impacts have β ≲ 0.2.
    Viscoelastic {
        /// δ = A κ^{2/5}, velocity^{−1/5}.
        delta: f64,
    },
}

/// C₁ = Γ(3/5)√π/(2^{1/5} 5^{2/5} Γ(21/10)) of the viscoelastic series, rounded to
/// f64 from a 50-digit evaluation (published as 1.15344).
pub const VISCOELASTIC_C1: f64 = 1.153_448_858_095_288_9;
/// C₂ = 3C₁²/5 of the viscoelastic series, rounded to f64 (published as 0.79826).
pub const VISCOELASTIC_C2: f64 = 0.798_266_560_944_795_4;
/// β* = C₁/(2C₂) = 5/(6C₁): where the truncated series has its minimum; the law
/// holds ε there for all larger δ v_n^{1/5}.
pub const VISCOELASTIC_BETA_MAX: f64 = 0.722_470_985_587_893_2;

impl Restitution {
    /// The coefficient of normal restitution r of a constant law. For a
    /// velocity-dependent law, the coefficient of its fastest impacts: the
    /// threshold law's `r`, the viscoelastic law's floor ε(β*) ≈ 7/12 (1 for
    /// δ = 0); use [`coefficient`](Self::coefficient) for ε at a given speed.
    pub fn r(&self) -> f64 {
        match *self {
            Restitution::Elastic => 1.0,
            Restitution::ContactVelocity(r) => r,
            Restitution::MomentumExchange(rm) => 2.0 * rm - 1.0,
            Restitution::Threshold { r, .. } => r,
            Restitution::Viscoelastic { delta } => {
                if delta > 0.0 {
                    series(VISCOELASTIC_BETA_MAX)
                } else {
                    1.0
                }
            }
        }
    }

    /// The exchange factor α = ½(1 + r) = r_M applied to the elastic exchange.
    ///
    /// It is taken as given for the momentum-exchange model and computed for the
    /// contact-velocity model, so `MomentumExchange(x)` and `ContactVelocity(2x − 1)`
    /// give bit-identical trajectories whenever ½(1 + (2x − 1)) rounds back to x.
    /// For a velocity-dependent law, ½(1 + r()) (its fastest impacts).
    pub fn alpha(&self) -> f64 {
        match *self {
            Restitution::Elastic => 1.0,
            Restitution::MomentumExchange(rm) => rm,
            _ => 0.5 * (1.0 + self.r()),
        }
    }

    /// Whether ε depends on the impact speed (the threshold and viscoelastic laws).
    pub fn is_velocity_dependent(&self) -> bool {
        matches!(
            self,
            Restitution::Threshold { .. } | Restitution::Viscoelastic { .. }
        )
    }

    /// The coefficient of normal restitution ε of an impact at normal relative speed
    /// `v_n` = |k·g| ≥ 0, exactly as the engine applies it (the same bits on every
    /// platform: +, −, ×, ÷ only). Constant laws return [`r`](Self::r). For the
    /// viscoelastic law, v_n^{1/5} comes from [`fifth_root`]; a negative or NaN `v_n`
    /// is taken as 0 (ε = 1) and +∞ as the fastest impact.
    pub fn coefficient(&self, v_n: f64) -> f64 {
        match *self {
            Restitution::Threshold { r, v0 } => {
                if v_n < v0 {
                    1.0
                } else {
                    r
                }
            }
            Restitution::Viscoelastic { delta } => viscoelastic(delta, v_n),
            _ => self.r(),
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
                rules::RESTITUTION.check("restitution r", r).map(|_| ())
            }
            Restitution::MomentumExchange(rm) => rules::MOMENTUM_EXCHANGE
                .check("momentum exchange r_M", rm)
                .map(|_| ()),
            Restitution::Threshold { r, v0 } => {
                rules::THRESHOLD_R.check("threshold law r", r)?;
                rules::THRESHOLD_V0
                    .check("threshold law v0", v0)
                    .map(|_| ())
            }
            Restitution::Viscoelastic { delta } => rules::VISCOELASTIC_DELTA
                .check("viscoelastic delta", delta)
                .map(|_| ()),
        }
    }
}

/// v^{1/5} for v ≥ 0, with +, −, × and ÷ only, so that it gives the same bits on
/// every IEEE 754 platform: an initial guess from the bit pattern (its integer
/// fifth, a linear fit of log₂, within 6.1 % of the root), four Newton steps
/// y ← (4y + v/y⁴)/5 (the error goes 6.1·10⁻² → 7·10⁻³ → 10⁻⁴ → 2·10⁻⁸ → 8·10⁻¹⁶),
/// and a final correction y ← y + (v/y⁴ − y)/5 that rounds a residual instead
/// of the whole sum (within one unit in the last place of the exact root, tested
/// in `tests/collision_laws.rs`). Values below 2⁻⁹⁰⁰ (subnormals included) are
/// scaled by 2¹⁰⁰⁰ first and the root by 2⁻²⁰⁰, both exact. 0 gives 0, +∞ gives
/// +∞; a negative or NaN argument gives 0.
pub fn fifth_root(v: f64) -> f64 {
    if !(v > 0.0) {
        return 0.0;
    }
    if v == f64::INFINITY {
        return v;
    }
    // Exact powers of two: 2⁻⁹⁰⁰, 2¹⁰⁰⁰ and 2⁻²⁰⁰.
    let small = f64::from_bits((1023 - 900) << 52);
    if v < small {
        let up = f64::from_bits((1023 + 1000) << 52);
        let down = f64::from_bits((1023 - 200) << 52);
        return fifth_root(v * up) * down;
    }
    // (4·1023·2⁵²)/5: the bit pattern of 2^(log₂(v)/5) to first order.
    const K: u64 = 0x3326_6666_6666_6666;
    let mut y = f64::from_bits(v.to_bits() / 5 + K);
    for _ in 0..4 {
        let y2 = y * y;
        y = (4.0 * y + v / (y2 * y2)) / 5.0;
    }
    let y2 = y * y;
    y + (v / (y2 * y2) - y) / 5.0
}

/// The truncated series at β = δ v^{1/5} ∈ [0, β*]: 1 − β(C₁ − C₂β). In that
/// range C₁ − C₂β ≥ C₁/2 > 0, so the result is at most 1 and at least 1 − C₁β*.
#[inline]
fn series(beta: f64) -> f64 {
    1.0 - beta * (VISCOELASTIC_C1 - VISCOELASTIC_C2 * beta)
}

/// ε of the viscoelastic law at impact speed v (see [`Restitution::Viscoelastic`]).
fn viscoelastic(delta: f64, v: f64) -> f64 {
    let mut beta = delta * fifth_root(v);
    // Beyond β* (and for δ = 0 with v = ∞, a NaN) the series' minimum.
    if !(beta <= VISCOELASTIC_BETA_MAX) {
        beta = if delta > 0.0 {
            VISCOELASTIC_BETA_MAX
        } else {
            0.0
        };
    }
    series(beta)
}

/// What `collide` does beyond applying one constant factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Speed {
    /// α is `Law::alpha` for every collision.
    Constant,
    /// α = ½(1 + ε(v_n)) from the impact speed.
    Dependent,
}

/// The law as the event loop applies it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Law {
    pub restitution: Restitution,
    /// α = ½(1 + r) (for a velocity-dependent law, that of its fastest impacts;
    /// not used by `collide`, but hashed).
    pub alpha: f64,
    /// TC model duration t_c (Luding & McNamara 1998): a collision is elastic when
    /// either disk collided less than t_c before. 0 switches the model off.
    pub tc: f64,
    /// Whether `collide` leaves its constant path: the TC model is on or the law
    /// depends on the impact speed. A constant law without TC tests this one flag.
    pub special: bool,
    pub speed: Speed,
}

impl Law {
    pub fn new(restitution: Restitution, tc: f64) -> Result<Self, SceneError> {
        restitution.validate()?;
        rules::TC.check("tc", tc)?;
        let speed = if restitution.is_velocity_dependent() {
            Speed::Dependent
        } else {
            Speed::Constant
        };
        Ok(Law {
            restitution,
            alpha: restitution.alpha(),
            tc,
            special: tc > 0.0 || speed == Speed::Dependent,
            speed,
        })
    }

    /// The parameters a velocity-dependent law adds to the state hash and the
    /// checkpoint: (kind, first, second). `None` for the constant laws, whose hash
    /// and bytes are what they were before these laws existed.
    pub fn dependent_words(&self) -> Option<(u32, f64, f64)> {
        match self.restitution {
            Restitution::Threshold { r, v0 } => Some((3, r, v0)),
            Restitution::Viscoelastic { delta } => Some((4, delta, 0.0)),
            _ => None,
        }
    }
}
