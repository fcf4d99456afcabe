//! Measurements of one configuration: the scalars of a time-series row, and the
//! full analysis of a sample point (clusters, n(ρ*), P(σ_B)). Only what the plan
//! asks for is computed.

use crate::plan::Plan;
use granular::observe::sim::{self as measure, Snapshot};
use granular::observe::{self, CentralDisk, McEstimate, MonteCarlo, TauConvention};
use granular::Simulation;

/// The scalars of one instant.
#[derive(Clone, Copy, Debug)]
pub struct Scalars {
    pub time: f64,
    pub collisions: u64,
    /// E/E0.
    pub energy: f64,
    /// τ of Eqs. (14)–(15) with the initial energy (a fixed rescaling of t).
    pub tau: f64,
}

impl Scalars {
    pub fn of(sim: &Simulation) -> Result<Scalars, String> {
        Ok(Scalars {
            time: sim.time(),
            collisions: sim.collisions(),
            energy: sim.kinetic_energy() / sim.initial_energy(),
            tau: measure::tau(sim, TauConvention::InitialEnergy)
                .map_err(|e| format!("tau: {e}"))?,
        })
    }
}

/// Cluster statistics (the paper's Eq. 1).
#[derive(Clone, Debug)]
pub struct ClusterStats {
    /// M_1, M_2, M_3.
    pub moments: [f64; 3],
    pub largest: u32,
    pub count: usize,
    /// Whether the largest cluster wraps around the box.
    pub largest_wraps: bool,
    /// n_i: entry i is the number of clusters of size i.
    pub size_distribution: Vec<u64>,
}

impl ClusterStats {
    pub fn of(snap: &Snapshot, gap: f64) -> Result<ClusterStats, String> {
        let disks = snap.disks().map_err(|e| e.to_string())?;
        let c = observe::clusters(&disks, gap).map_err(|e| format!("clusters: {e}"))?;
        let m = c.moments(3);
        Ok(ClusterStats {
            moments: [m[0], m[1], m[2]],
            largest: c.largest().1,
            count: c.count(),
            largest_wraps: c.largest_wrapping().any(),
            size_distribution: c.size_distribution(),
        })
    }
}

/// One bullet size of P(σ_B).
#[derive(Clone, Copy, Debug)]
pub struct BulletPoint {
    /// σ_B / σ.
    pub size: f64,
    pub exact: Option<f64>,
    pub mc: Option<McEstimate>,
}

/// The full analysis of a sample point.
#[derive(Clone, Debug)]
pub struct SampleResult {
    pub at: Scalars,
    pub clusters: Option<ClusterStats>,
    /// (α, histogram: entry k = number of boxes holding k disks).
    pub neighbourhood: Vec<(f64, Vec<u64>)>,
    pub anti_percolation: Vec<BulletPoint>,
}

/// Analyses the current configuration; `start` selects the α list of the
/// thermalised start (Fig. 3) instead of the sample points' (Fig. 4).
pub fn analyse(
    sim: &Simulation,
    snap: &Snapshot,
    plan: &Plan,
    start: bool,
) -> Result<SampleResult, String> {
    let disks = snap.disks().map_err(|e| e.to_string())?;
    let o = &plan.outputs;
    let clusters = match o.clusters {
        Some(gap) => Some(ClusterStats::of(snap, gap)?),
        None => None,
    };
    let mut neighbourhood = Vec::new();
    if let Some(nb) = &o.neighbourhood {
        let alphas = if start { &nb.start_alpha } else { &nb.alpha };
        for &a in alphas {
            let h = observe::neighbourhood(&disks, a, CentralDisk::Counted)
                .map_err(|e| format!("neighbourhood (alpha = {a}): {e}"))?;
            neighbourhood.push((a, h.histogram()));
        }
    }
    let mut anti_percolation = Vec::new();
    if let Some(ap) = &o.anti_percolation {
        let sigma = plan.sigma;
        let sizes: Vec<f64> = ap.sizes.iter().map(|s| s * sigma).collect();
        // An independent bullet set for each size (seed = the size's index): the
        // estimates' errors are independent, not one shared fluctuation.
        let mc = match ap.monte_carlo {
            Some(bullets) => Some(
                sizes
                    .iter()
                    .enumerate()
                    .map(|(k, &size)| {
                        let mc = MonteCarlo {
                            bullets,
                            seed: k as u64,
                        };
                        observe::anti_percolation_mc(&disks, &[size], mc).map(|m| m[0])
                    })
                    .collect::<Result<Vec<McEstimate>, _>>()
                    .map_err(|e| format!("anti-percolation (Monte Carlo): {e}"))?,
            ),
            None => None,
        };
        for (k, &size) in ap.sizes.iter().enumerate() {
            let exact = if ap.exact {
                Some(
                    observe::anti_percolation(&disks, sizes[k])
                        .map_err(|e| format!("anti-percolation (sigma_B = {size} sigma): {e}"))?,
                )
            } else {
                None
            };
            anti_percolation.push(BulletPoint {
                size,
                exact,
                mc: mc.as_ref().map(|m| m[k]),
            });
        }
    }
    Ok(SampleResult {
        at: Scalars::of(sim)?,
        clusters,
        neighbourhood,
        anti_percolation,
    })
}

/// Per-disk local reduced density: the disks within 4σ of each disk (itself
/// included) over the area of that circle, as in Section 4.
pub fn local_density(snap: &Snapshot) -> Result<Vec<f64>, String> {
    let disks = snap.disks().map_err(|e| e.to_string())?;
    let nb = observe::neighbourhood(&disks, 4.0, CentralDisk::Counted)
        .map_err(|e| format!("local density: {e}"))?;
    Ok(nb.counts.iter().map(|&c| nb.density(c)).collect())
}

/// Per-disk speed over the current rms speed.
pub fn relative_speed(snap: &Snapshot) -> Vec<f64> {
    let v = &snap.velocities;
    let ms = v.iter().map(|v| v[0] * v[0] + v[1] * v[1]).sum::<f64>() / v.len() as f64;
    let rms = ms.sqrt();
    v.iter()
        .map(|v| {
            if rms > 0.0 {
                (v[0] * v[0] + v[1] * v[1]).sqrt() / rms
            } else {
                0.0
            }
        })
        .collect()
}

/// Haff's law for a homogeneous gas after N_col collisions:
/// E/E0 = exp(−(1 − r²) τ_c / 2), τ_c = 2 N_col / N.
pub fn haff(r: f64, collisions: u64, n: usize) -> f64 {
    let tau_c = observe::collisions_per_particle(collisions, n);
    (-(1.0 - r * r) * tau_c / 2.0).exp()
}
