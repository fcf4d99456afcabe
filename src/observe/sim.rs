//! Thin wrappers: every metric on a running [`Simulation`], at its observation
//! time. Each copies only the state it needs (the geometric metrics the centres,
//! and a mixture's diameters) and never touches the trajectory. To compute several metrics of one instant, take one
//! [`Snapshot`] and call the plain-data functions on [`Snapshot::disks`].

use super::antipercolation::{McEstimate, MonteCarlo};
use super::clusters::Clusters;
use super::disks::{Disks, PerDisk};
use super::error::ObserveError;
use super::neighbourhood::{CentralDisk, Neighbourhood};
use super::series::{Sample, TauConvention};
use super::structure::{RadialDistribution, SkPoint};
use super::velocity::VelocityStats;
use crate::Simulation;
use alloc::vec::Vec;

/// A copy of a simulation's configuration at one instant: plain data for the
/// metrics, independent of the simulation afterwards.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Centres, wrapped into the box.
    pub positions: Vec<[f64; 2]>,
    /// Velocities.
    pub velocities: Vec<[f64; 2]>,
    /// Diameters.
    pub diameters: Vec<f64>,
    /// Masses.
    pub masses: Vec<f64>,
    /// Box sides.
    pub box_size: [f64; 2],
    /// The scalar state (time, collisions, virial, energy, momentum).
    pub sample: Sample,
    /// Whether all disks have one diameter and one mass.
    pub monodisperse: bool,
    /// Which axes are periodic (an axis between walls is not).
    pub periodic: [bool; 2],
    /// Whether the box has a sliding (Lees–Edwards) boundary (a nonzero shear rate):
    /// its images are offset by `shear_offset`.
    pub sheared: bool,
    /// The Lees–Edwards offset δ at this instant ([`Simulation::shear_offset`]): the
    /// image one box up sits δ further along x (0 without shear).
    pub shear_offset: f64,
}

impl Snapshot {
    /// [`of`](Self::of) with its copies allocated fallibly: a host short of memory
    /// gets [`ObserveError::OutOfMemory`] instead of an abort.
    pub fn try_of(sim: &Simulation) -> Result<Snapshot, ObserveError> {
        let masses = sim.try_masses().map_err(no_room)?;
        Ok(Snapshot {
            positions: sim.try_positions().map_err(no_room)?,
            velocities: sim.try_velocities().map_err(no_room)?,
            diameters: sim.try_diameters().map_err(no_room)?,
            sample: Sample::with_masses(sim, &masses),
            masses,
            box_size: sim.box_size(),
            monodisperse: !sim.is_polydisperse(),
            periodic: periodic_axes(sim),
            sheared: sim.shear_rate() != 0.0,
            shear_offset: sim.shear_offset(),
        })
    }

    /// Copies the simulation's state now.
    pub fn of(sim: &Simulation) -> Snapshot {
        Snapshot {
            positions: sim.positions(),
            velocities: sim.velocities(),
            diameters: sim.diameters(),
            masses: sim.masses(),
            box_size: sim.box_size(),
            sample: Sample::of(sim),
            monodisperse: !sim.is_polydisperse(),
            periodic: periodic_axes(sim),
            sheared: sim.shear_rate() != 0.0,
            shear_offset: sim.shear_offset(),
        }
    }

    /// The configuration as the metrics' input, with the box's walls or, for a
    /// sheared simulation, its sliding boundary at this instant's offset
    /// ([`Disks::with_shear_offset`]; the exact P(σ_B) and S(k) refuse it).
    pub fn disks(&self) -> Result<Disks<'_>, ObserveError> {
        let d = if self.monodisperse {
            PerDisk::All(self.diameters[0])
        } else {
            PerDisk::Each(&self.diameters)
        };
        let shear = self.sheared.then_some(self.shear_offset);
        with_edges(
            Disks::new(&self.positions, self.box_size, d)?,
            self.periodic,
            shear,
        )
    }

    /// Mean diameter.
    pub fn mean_diameter(&self) -> f64 {
        self.diameters.iter().sum::<f64>() / self.diameters.len() as f64
    }

    /// Mean mass.
    pub fn mean_mass(&self) -> f64 {
        self.masses.iter().sum::<f64>() / self.masses.len() as f64
    }
}

/// Runs a geometric metric on the current configuration with the least copy it
/// needs: the centres and, for a mixture only, the diameters (16 bytes a disk for
/// one size, against a [`Snapshot`]'s 48). The same input as [`Snapshot::disks`],
/// so the same result.
fn with_disks<T>(
    sim: &Simulation,
    metric: impl FnOnce(&Disks<'_>) -> Result<T, ObserveError>,
) -> Result<T, ObserveError> {
    let positions = sim.try_positions().map_err(no_room)?;
    let diameters = match sim.is_polydisperse() {
        true => Some(sim.try_diameters().map_err(no_room)?),
        false => None,
    };
    let per = match &diameters {
        Some(d) => PerDisk::Each(d),
        None => PerDisk::All(sim.first_diameter()),
    };
    let shear = (sim.shear_rate() != 0.0).then(|| sim.shear_offset());
    metric(&with_edges(
        Disks::new(&positions, sim.box_size(), per)?,
        periodic_axes(sim),
        shear,
    )?)
}

/// A copy of the state that could not be allocated.
pub(crate) fn no_room(e: crate::pages::OutOfMemory) -> ObserveError {
    ObserveError::OutOfMemory {
        what: "a copy of the simulation's state",
        bytes: e.bytes,
    }
}

/// The velocities at the observation time ([`Simulation::velocities`]), copied
/// fallibly ([`ObserveError::OutOfMemory`]).
pub fn velocities(sim: &Simulation) -> Result<Vec<[f64; 2]>, ObserveError> {
    sim.try_velocities().map_err(no_room)
}

/// Which axes of the simulation's box are periodic (an axis between walls is not).
fn periodic_axes(sim: &Simulation) -> [bool; 2] {
    let w = sim.walls();
    [w.x.is_none(), w.y.is_none()]
}

/// A configuration with the box's edges: walls on the axes that are not `periodic`,
/// and with `shear_offset` a sliding Lees–Edwards boundary at that offset.
fn with_edges<'a>(
    disks: Disks<'a>,
    periodic: [bool; 2],
    shear_offset: Option<f64>,
) -> Result<Disks<'a>, ObserveError> {
    let disks = disks.with_walls(periodic);
    match shear_offset {
        Some(offset) => disks.with_shear_offset(offset),
        None => Ok(disks),
    }
}

/// [`super::peculiar`] of the current configuration, relative to the scene's
/// shear flow (none without Lees–Edwards shear).
pub fn peculiar(sim: &Simulation) -> Result<super::Peculiar, ObserveError> {
    super::peculiar(
        &sim.positions(),
        &sim.velocities(),
        &sim.masses(),
        sim.shear_rate(),
        sim.box_size()[1],
    )
}

/// [`super::clusters`] of the current configuration.
pub fn clusters(sim: &Simulation, gap: f64) -> Result<Clusters, ObserveError> {
    with_disks(sim, |d| super::clusters(d, gap))
}

/// [`super::neighbourhood`] of the current configuration.
pub fn neighbourhood(
    sim: &Simulation,
    alpha: f64,
    central: CentralDisk,
) -> Result<Neighbourhood, ObserveError> {
    with_disks(sim, |d| super::neighbourhood(d, alpha, central))
}

/// Exact [`super::anti_percolation`] of the current configuration.
pub fn anti_percolation(sim: &Simulation, sigma_b: f64) -> Result<f64, ObserveError> {
    with_disks(sim, |d| super::anti_percolation(d, sigma_b))
}

/// Monte Carlo [`super::anti_percolation_mc`] of the current configuration.
pub fn anti_percolation_mc(
    sim: &Simulation,
    sigma_b: &[f64],
    mc: MonteCarlo,
) -> Result<Vec<McEstimate>, ObserveError> {
    with_disks(sim, |d| super::anti_percolation_mc(d, sigma_b, mc))
}

/// [`super::radial_distribution`] of the current configuration.
pub fn radial_distribution(
    sim: &Simulation,
    r_min: f64,
    r_max: f64,
    bins: usize,
) -> Result<RadialDistribution, ObserveError> {
    with_disks(sim, |d| super::radial_distribution(d, r_min, r_max, bins))
}

/// The number of bins [`radial_distribution`] gives for `sim` (`bins`), checked
/// exactly as it checks them (walls, the range against the box), without copying or
/// measuring anything: for hosts that size a buffer first.
pub fn radial_distribution_bins(
    sim: &Simulation,
    r_min: f64,
    r_max: f64,
    bins: usize,
) -> Result<usize, ObserveError> {
    let g = RadialDistribution::new(r_min, r_max, bins)?;
    g.check_geometry(sim.box_size(), periodic_axes(sim))?;
    Ok(g.bins())
}

/// [`super::structure_factor`] of the current configuration.
pub fn structure_factor(sim: &Simulation, k_max: f64) -> Result<Vec<SkPoint>, ObserveError> {
    with_disks(sim, |d| super::structure_factor(d, k_max))
}

/// [`VelocityStats`] (for a₂) of the current velocities.
pub fn velocity_stats(sim: &Simulation) -> Result<VelocityStats, ObserveError> {
    VelocityStats::of(&sim.velocities())
}

/// Granular temperature kT = (E_kin − |P|²/(2M)) / (N − 1).
pub fn temperature(sim: &Simulation) -> Result<f64, ObserveError> {
    Sample::of(sim).temperature()
}

/// Collisions per particle τ_c = 2 N_col / N.
pub fn collisions_per_particle(sim: &Simulation) -> f64 {
    super::collisions_per_particle(sim.collisions(), sim.n())
}

/// The paper's τ (Eqs. 14–15) at the current time, σ and m the mean diameter and
/// mass, E_kin per particle from [`Simulation::initial_energy`] or
/// [`Simulation::kinetic_energy`] as `convention` says.
pub fn tau(sim: &Simulation, convention: TauConvention) -> Result<f64, ObserveError> {
    let n = sim.n() as f64;
    let e = match convention {
        TauConvention::InitialEnergy => sim.initial_energy(),
        TauConvention::CurrentEnergy => sim.kinetic_energy(),
    } / n;
    let d = sim.diameters();
    let m = sim.masses();
    let sigma = d.iter().sum::<f64>() / n;
    let mass = m.iter().sum::<f64>() / n;
    super::tau(sim.time(), sigma, e, mass)
}
