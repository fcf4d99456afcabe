//! Time series (Sections 3 and 4 of the paper): collision counts and rates,
//! temperature, the dimensionless time τ of Eqs. (14)–(15), and the pressure from
//! the collision virial over a window between two [`Sample`]s.

use super::disks::{check_box, PerDisk};
use super::error::{check, ObserveError};
use crate::Simulation;

/// The scalar state of a simulation at one instant. Take one with
/// [`Sample::of`] at the start and one at the end of a window; the rates and the
/// pressure come from the pair. Plain data: fill it from another code as well.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time t.
    pub time: f64,
    /// Collisions since time zero, N_col(t).
    pub collisions: u64,
    /// Collision virial Σ r_ij·Δp_i since time zero ([`Simulation::collision_virial`]).
    pub virial: f64,
    /// Kinetic energy Σ ½ m v².
    pub kinetic_energy: f64,
    /// Total momentum Σ m v.
    pub momentum: [f64; 2],
    /// Total mass Σ m.
    pub total_mass: f64,
    /// Number of disks N.
    pub n: usize,
    /// Box sides (Lx, Ly).
    pub box_size: [f64; 2],
}

impl Sample {
    /// The simulation's scalars now (pure: the trajectory is untouched).
    pub fn of(sim: &Simulation) -> Sample {
        Sample::with_masses(sim, &sim.masses())
    }

    /// [`of`](Self::of) with its copy of the masses allocated fallibly
    /// ([`ObserveError::OutOfMemory`]).
    pub fn try_of(sim: &Simulation) -> Result<Sample, ObserveError> {
        let masses = sim.try_masses().map_err(super::sim::no_room)?;
        Ok(Sample::with_masses(sim, &masses))
    }

    /// The scalars, with the total mass summed over `masses` (the simulation's, in
    /// the host's order).
    pub(crate) fn with_masses(sim: &Simulation, masses: &[f64]) -> Sample {
        Sample {
            time: sim.time(),
            collisions: sim.collisions(),
            virial: sim.collision_virial(),
            kinetic_energy: sim.kinetic_energy(),
            momentum: sim.momentum(),
            total_mass: masses.iter().sum(),
            n: sim.n(),
            box_size: sim.box_size(),
        }
    }

    /// Granular temperature kT = (E_kin − |P|²/(2M)) / (N − 1): the kinetic energy
    /// in the centre-of-mass frame shared by the 2(N − 1) degrees of freedom left
    /// once the total momentum is fixed (docs/physics.md). Needs N ≥ 2 and a
    /// valid sample ([`Sample::validate`]).
    pub fn temperature(&self) -> Result<f64, ObserveError> {
        self.validate()?;
        if self.n < 2 {
            return Err(ObserveError::TooFewDisks {
                n: self.n,
                needed: 2,
            });
        }
        let [px, py] = self.momentum;
        let internal = self.kinetic_energy - (px * px + py * py) / (2.0 * self.total_mass);
        Ok(internal / (self.n as f64 - 1.0))
    }

    /// `Ok` for a sample a measurement can use: N ≥ 1, a valid box, and finite
    /// time, virial, energy (≥ 0), momentum and total mass (> 0). Every function
    /// of samples checks it, so a hand-filled sample never yields NaN or ∞.
    pub fn validate(&self) -> Result<(), ObserveError> {
        if self.n == 0 {
            return Err(ObserveError::TooFewDisks { n: 0, needed: 1 });
        }
        check_box(self.box_size)?;
        check("sample time", self.time, true, "finite")?;
        check("sample virial", self.virial, true, "finite")?;
        check(
            "sample kinetic_energy",
            self.kinetic_energy,
            self.kinetic_energy >= 0.0,
            "finite, >= 0",
        )?;
        check("sample momentum[0]", self.momentum[0], true, "finite")?;
        check("sample momentum[1]", self.momentum[1], true, "finite")?;
        check(
            "sample total_mass",
            self.total_mass,
            self.total_mass > 0.0,
            "finite, > 0",
        )
    }

    /// Kinetic energy per particle E_kin / N (N ≥ 1).
    pub fn energy_per_particle(&self) -> f64 {
        self.kinetic_energy / self.n as f64
    }

    /// Collisions per particle τ_c = 2 N_col / N.
    pub fn collisions_per_particle(&self) -> f64 {
        collisions_per_particle(self.collisions, self.n)
    }
}

/// Collisions per particle τ_c = 2 N_col / N (each collision involves two disks).
pub fn collisions_per_particle(collisions: u64, n: usize) -> f64 {
    2.0 * collisions as f64 / n as f64
}

/// Granular temperature of plain velocities: kT = Σ m |v − V|² / (2 (N − 1)),
/// V the centre-of-mass velocity (so it equals Σ m v²/(2(N − 1)) at zero momentum).
pub fn granular_temperature<'a>(
    velocities: &[[f64; 2]],
    masses: impl Into<PerDisk<'a>>,
) -> Result<f64, ObserveError> {
    let masses = masses.into();
    let n = velocities.len();
    if n < 2 {
        return Err(ObserveError::TooFewDisks { n, needed: 2 });
    }
    masses.validate("mass", n, |m| m > 0.0)?;
    check_velocities(velocities)?;
    let (mut m_tot, mut p) = (0.0, [0.0; 2]);
    for (i, v) in velocities.iter().enumerate() {
        let m = masses.get(i);
        m_tot += m;
        p[0] += m * v[0];
        p[1] += m * v[1];
    }
    let vc = [p[0] / m_tot, p[1] / m_tot];
    let mut twice_e = 0.0;
    for (i, v) in velocities.iter().enumerate() {
        let (cx, cy) = (v[0] - vc[0], v[1] - vc[1]);
        twice_e += masses.get(i) * (cx * cx + cy * cy);
    }
    Ok(twice_e / (2.0 * (n as f64 - 1.0)))
}

pub(crate) fn check_velocities(velocities: &[[f64; 2]]) -> Result<(), ObserveError> {
    for (index, v) in velocities.iter().enumerate() {
        for &c in v {
            if !c.is_finite() {
                return Err(ObserveError::InvalidDisk {
                    index,
                    what: "velocity",
                    value: c,
                });
            }
        }
    }
    Ok(())
}

fn window(a: &Sample, b: &Sample) -> Result<f64, ObserveError> {
    a.validate()?;
    b.validate()?;
    if a.n != b.n || a.box_size != b.box_size {
        return Err(ObserveError::InvalidWindow {
            why: "the samples describe different systems (N or box differ)",
        });
    }
    let dt = b.time - a.time;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(ObserveError::InvalidWindow {
            why: "the second sample must be strictly later than the first",
        });
    }
    if b.collisions < a.collisions {
        return Err(ObserveError::InvalidWindow {
            why: "the collision count decreased (samples swapped or from different runs)",
        });
    }
    Ok(dt)
}

/// The collision rate dN_col/dt averaged over the window from `a` to `b`
/// (the paper's Figs. 1 and 10), collisions per unit time for the whole system.
pub fn collision_rate(a: &Sample, b: &Sample) -> Result<f64, ObserveError> {
    let dt = window(a, b)?;
    Ok((b.collisions - a.collisions) as f64 / dt)
}

/// The collision frequency per particle ω = 2 ΔN_col / (N Δt) over the window.
pub fn collision_frequency(a: &Sample, b: &Sample) -> Result<f64, ObserveError> {
    Ok(2.0 * collision_rate(a, b)? / a.n as f64)
}

/// The pressure over a window, from the collision virial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pressure {
    /// P = (N kT + ΔΣ / (2 Δt)) / A.
    pub pressure: f64,
    /// The temperature used for the kinetic part: the mean of the two samples' kT.
    pub kt: f64,
    /// Compressibility factor Z = P A / (N kT).
    pub z: f64,
}

/// Virial pressure over the window from `a` to `b` (2D):
/// P·A = N kT + (1/(2Δt)) Σ r_ij·Δp_i, the sum over the collisions in the window,
/// valid for inelastic collisions too. kT is the mean of the endpoint temperatures
/// ([`Sample::temperature`]): exact for an elastic run, a trapezoid estimate of the
/// time average for a cooling one (keep the window short compared with the cooling
/// time there).
///
/// It needs kT > 0 ([`ObserveError::InvalidParameter`] otherwise): Z is a ratio
/// over N kT, and a gas at rest has no collisions to measure a pressure from.
pub fn virial_pressure(a: &Sample, b: &Sample) -> Result<Pressure, ObserveError> {
    let dt = window(a, b)?;
    let kt = 0.5 * (a.temperature()? + b.temperature()?);
    check("kT over the window", kt, kt > 0.0, "> 0 (Z = PA/(N kT))")?;
    let area = a.box_size[0] * a.box_size[1];
    let n = a.n as f64;
    let pa = n * kt + (b.virial - a.virial) / (2.0 * dt);
    Ok(Pressure {
        pressure: pa / area,
        kt,
        z: pa / (n * kt),
    })
}

/// Which kinetic energy per particle sets the time unit t_aver = σ / √(2 E_kin / m)
/// of Eq. (15). The paper writes E_kin = kT without saying when it is taken.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum TauConvention {
    /// E_kin per particle at time zero (after thermalisation): τ is proportional to
    /// t, a fixed rescaling of the clock — the reading that matches the paper's use
    /// of τ as "the time which had passed" (kT = 1 at the start). The default.
    #[default]
    InitialEnergy,
    /// E_kin per particle now: τ = t / t_aver(t), the elapsed time in units of the
    /// current time for a disk to travel its own diameter.
    CurrentEnergy,
}

/// The dimensionless time of Eqs. (14)–(15): τ = t / t_aver with
/// t_aver = σ / v_mean, v_mean = √(2 E_kin / m), E_kin the kinetic energy per
/// particle (so v_mean = √(2kT/m) in 2D, the paper's √(2kT) at m = 1).
/// E_kin must be > 0: at rest t_aver is infinite and τ undefined.
pub fn tau(
    time: f64,
    sigma: f64,
    energy_per_particle: f64,
    mass: f64,
) -> Result<f64, ObserveError> {
    check("time", time, true, "finite")?;
    check("sigma", sigma, sigma > 0.0, "finite, > 0")?;
    check(
        "energy_per_particle",
        energy_per_particle,
        energy_per_particle > 0.0,
        "finite, > 0 (the time unit sigma / v_mean is infinite at rest)",
    )?;
    check("mass", mass, mass > 0.0, "finite, > 0")?;
    Ok(time * crate::math::sqrt(2.0 * energy_per_particle / mass) / sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, c: u64, w: f64, e: f64) -> Sample {
        Sample {
            time: t,
            collisions: c,
            virial: w,
            kinetic_energy: e,
            momentum: [0.0; 2],
            total_mass: 10.0,
            n: 10,
            box_size: [2.0, 1.0],
        }
    }

    #[test]
    fn window_arithmetic() {
        let a = sample(1.0, 100, 5.0, 9.0);
        let b = sample(3.0, 300, 13.0, 9.0);
        assert_eq!(collision_rate(&a, &b).unwrap(), 100.0);
        assert_eq!(collision_frequency(&a, &b).unwrap(), 20.0);
        let p = virial_pressure(&a, &b).unwrap();
        // kT = 9/9 = 1; PA = 10 + 8/4 = 12; P = 6; Z = 1.2.
        assert_eq!(p.kt, 1.0);
        assert_eq!(p.pressure, 6.0);
        assert!((p.z - 1.2).abs() < 1e-15);
        assert!(matches!(
            virial_pressure(&b, &a),
            Err(ObserveError::InvalidWindow { .. })
        ));
        assert!(tau(1.0, 0.0, 1.0, 1.0).is_err());
        assert_eq!(tau(2.0, 0.5, 2.0, 1.0).unwrap(), 8.0);
    }

    #[test]
    fn temperature_is_in_the_centre_of_mass_frame() {
        let v = [[1.0, 0.0], [3.0, 0.0]];
        // V = 2; Σ m c² = 2; kT = 2 / (2·1) = 1.
        assert_eq!(granular_temperature(&v, 1.0).unwrap(), 1.0);
        assert!(granular_temperature(&v[..1], 1.0).is_err());
    }
}
