//! The range of every scalar parameter a scene has, stated once. The core's own
//! checks, the C ABI's setters, the command line's scene files and Python all test a
//! value with the same [`Rule`] and so refuse it with the same words; each surface
//! names the parameter as it spells it (`walls.y.lower` in a scene, `lower_value`
//! in the C header). What a scene implies beyond each parameter's own range is
//! `scales.rs`'s concern.

use crate::error::SceneError;

/// A scalar parameter's allowed range: always finite, and `ok`.
#[derive(Clone, Copy, Debug)]
pub struct Rule {
    ok: fn(f64) -> bool,
    /// The range in words, as error messages give it.
    pub allowed: &'static str,
}

impl Rule {
    /// Whether `value` is allowed.
    pub fn allows(&self, value: f64) -> bool {
        value.is_finite() && (self.ok)(value)
    }

    /// `value` if allowed; otherwise the error naming the parameter `name`.
    pub fn check(&self, name: &'static str, value: f64) -> Result<f64, SceneError> {
        if self.allows(value) {
            Ok(value)
        } else {
            Err(SceneError::InvalidParameter {
                name,
                value,
                allowed: self.allowed,
            })
        }
    }
}

macro_rules! rules {
    ($($(#[$doc:meta])* $name:ident: |$x:ident| $ok:expr, $allowed:expr;)*) => {
        $($(#[$doc])* pub const $name: Rule = Rule { ok: |$x| $ok, allowed: $allowed };)*
    };
}

rules! {
    /// A box side.
    BOX_SIDE: |x| x > 0.0, "finite, > 0";
    /// A diameter σ.
    DIAMETER: |x| x > 0.0, "finite, > 0";
    /// A mass m.
    MASS: |x| x > 0.0, "finite, > 0";
    /// The reduced density ρ* = N σ² / A of a lattice start.
    DENSITY: |x| x > 0.0, "finite, > 0 (rho* = N sigma^2 / A)";
    /// The lattice start's temperature kT.
    TEMPERATURE: |x| x >= 0.0, "finite, >= 0";
    /// The elastic thermalisation's length, in collisions per particle.
    THERMALISE: |x| (0.0..=crate::build::MAX_THERMALISE).contains(&x),
        "in [0, 1e4] (elastic collisions per particle)";
    /// The TC model's duration t_c.
    TC: |x| x >= 0.0, "finite, >= 0 (0 switches the TC model off)";
    /// Contact-velocity restitution r.
    RESTITUTION: |x| (0.0..=1.0).contains(&x), "0 <= r <= 1";
    /// Momentum-exchange restitution r_M.
    MOMENTUM_EXCHANGE: |x| (0.5..=1.0).contains(&x),
        "0.5 <= r_M <= 1 (r_M < 0.5 leaves the disks overlapping: nonphysical)";
    /// The threshold law's restitution above v0.
    THRESHOLD_R: |x| (0.0..=1.0).contains(&x),
        "0 <= r <= 1 (the restitution of impacts at v_n >= v0)";
    /// The threshold law's speed v0.
    THRESHOLD_V0: |x| x >= 0.0, "finite, >= 0 (impacts slower than v0 are elastic)";
    /// The viscoelastic law's δ.
    VISCOELASTIC_DELTA: |x| x >= 0.0,
        "finite, >= 0 (delta = A kappa^(2/5), in velocity^(-1/5); 0 is elastic)";
    /// Tangential restitution β of rough disks.
    ROUGHNESS_BETA: |x| (-1.0..=1.0).contains(&x),
        "-1 <= beta <= 1 (-1 smooth, +1 perfectly rough)";
    /// The moment-of-inertia factor q of rough disks.
    ROUGHNESS_Q: |x| x > 0.0 && x <= 1.0,
        "0 < q <= 1 (I = q m (sigma/2)^2; 1/2 for a uniform disk)";
    /// A hard (or vibrating) wall's normal restitution.
    WALL_RESTITUTION: |x| (0.0..=1.0).contains(&x), "in [0, 1] (a hard wall's normal restitution)";
    /// A thermal wall's temperature.
    WALL_TEMPERATURE: |x| x > 0.0, "finite, > 0 (a thermal wall's kT)";
    /// A sliding wall's speed along itself.
    WALL_SPEED: |_x| true, "finite (a sliding wall's speed)";
    /// A vibrating wall's amplitude A.
    WALL_AMPLITUDE: |x| x > 0.0, "finite, > 0 (a vibrating wall's amplitude A)";
    /// A vibrating wall's angular frequency ω.
    WALL_FREQUENCY: |x| x > 0.0, "finite, > 0 (a vibrating wall's angular frequency)";
    /// A component of the field (gravity).
    GRAVITY: |_x| true, "finite";
    /// The thermostat's kicks per disk per unit time.
    THERMOSTAT_RATE: |x| x > 0.0, "finite, > 0 kicks per disk per unit time";
    /// The standard deviation of a kick's velocity components.
    THERMOSTAT_STRENGTH: |x| x > 0.0, "finite, > 0";
    /// The Lees–Edwards shear rate γ̇.
    SHEAR_RATE: |_x| true, "finite";
    /// Cell side in largest diameters.
    CELL_FACTOR: |x| x >= 1.0, "finite, >= 1 (cells at least one diameter wide)";
    /// Most cells per disk.
    MAX_CELLS_PER_DISK: |x| x > 0.0, "finite, > 0";
    /// The collapse rule's relative interval.
    COLLAPSE_REL: |x| x >= 0.0, "finite, >= 0";
}
