//! Measurements of one configuration: the scalars of a time-series row, and the
//! full analysis of a sample point (clusters, n(ρ*), P(σ_B)). Only what the plan
//! asks for is computed.

use crate::boundary::Boundary;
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
    /// For scenes other than free cooling in a periodic box: the peculiar kT, the
    /// potential energy and the energy injected since time zero.
    pub scene: Option<SceneScalars>,
    /// For rough disks: the translational and the rotational temperatures.
    pub rough: Option<RoughScalars>,
}

/// The two temperatures of rough disks: kT of the peculiar motion (two degrees of
/// freedom per disk, about the mean flow, relative to the shear profile if any)
/// and kT_rot = 2 E_rot / N = Σ I ω² / N (one rotational degree of freedom per disk).
#[derive(Clone, Copy, Debug)]
pub struct RoughScalars {
    pub kt: f64,
    pub kt_rot: f64,
}

impl RoughScalars {
    fn of(sim: &Simulation) -> Result<Option<RoughScalars>, String> {
        if sim.roughness().is_none() {
            return Ok(None);
        }
        Ok(Some(RoughScalars {
            kt: peculiar_kt(sim)?,
            kt_rot: 2.0 * sim.rotational_energy() / sim.n() as f64,
        }))
    }
}

/// The temperature of the peculiar motion: about the mean flow, relative to the
/// Lees–Edwards profile if any; between sliding walls, about the flow of slabs 4σ
/// high ([`crate::profiles::slab_temperature`]: a Couette flow's profile is not
/// known beforehand).
pub fn peculiar_kt(sim: &Simulation) -> Result<f64, String> {
    if crate::boundary::Boundary::of(sim).sliding().is_some() {
        return Ok(crate::profiles::slab_temperature(sim));
    }
    measure::peculiar(sim)
        .map(|p| p.kt)
        .map_err(|e| format!("temperature: {e}"))
}

#[derive(Clone, Copy, Debug)]
pub struct SceneScalars {
    pub kt: f64,
    pub potential: f64,
    pub injected: f64,
}

impl SceneScalars {
    fn of(sim: &Simulation) -> Result<Option<SceneScalars>, String> {
        let plain = sim.walls() == granular::Walls::default()
            && sim.gravity() == [0.0; 2]
            && sim.thermostat().is_none()
            && sim.shear_rate() == 0.0;
        if plain {
            return Ok(None);
        }
        Ok(Some(SceneScalars {
            kt: peculiar_kt(sim)?,
            potential: sim.potential_energy(),
            injected: sim.energy_injected(),
        }))
    }
}

impl Scalars {
    pub fn of(sim: &Simulation) -> Result<Scalars, String> {
        Ok(Scalars {
            time: sim.time(),
            collisions: sim.collisions(),
            energy: sim.kinetic_energy() / sim.initial_energy(),
            tau: measure::tau(sim, TauConvention::InitialEnergy)
                .map_err(|e| format!("tau: {e}"))?,
            scene: SceneScalars::of(sim)?,
            rough: RoughScalars::of(sim)?,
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
/// thermalised start (Fig. 3) instead of the sample points' (Fig. 4). `snap` is
/// the disks copied out of `sim`, where the plan copies them
/// ([`Plan::samples_copy_disks`]).
pub fn analyse(
    sim: &Simulation,
    snap: Option<&Snapshot>,
    plan: &Plan,
    start: bool,
) -> Result<SampleResult, String> {
    let o = &plan.outputs;
    let snap = || snap.ok_or("internal: the analyses' disks were not copied");
    // The disks with the box's walls or sliding boundary (validation keeps the exact
    // P(σ_B) to the plain periodic box).
    let disks = if o.neighbourhood.is_some() || o.anti_percolation.is_some() {
        Some(snap()?.disks().map_err(|e| e.to_string())?)
    } else {
        None
    };
    let clusters = match o.clusters {
        Some(gap) => Some(ClusterStats::of(snap()?, gap)?),
        None => None,
    };
    let mut neighbourhood = Vec::new();
    if let (Some(nb), Some(disks)) = (&o.neighbourhood, &disks) {
        let alphas = if start { &nb.start_alpha } else { &nb.alpha };
        for &a in alphas {
            let h = observe::neighbourhood(disks, a, CentralDisk::Counted)
                .map_err(|e| format!("neighbourhood (alpha = {a}): {e}"))?;
            neighbourhood.push((a, h.histogram()));
        }
    }
    let mut anti_percolation = Vec::new();
    if let (Some(ap), Some(disks)) = (&o.anti_percolation, &disks) {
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
                        observe::anti_percolation_mc(disks, &[size], mc).map(|m| m[0])
                    })
                    .collect::<Result<Vec<McEstimate>, _>>()
                    .map_err(|e| format!("anti-percolation (Monte Carlo): {e}"))?,
            ),
            None => None,
        };
        for (k, &size) in ap.sizes.iter().enumerate() {
            let exact = if ap.exact {
                Some(
                    observe::anti_percolation(disks, sizes[k])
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
/// included) over the area of that circle, as in Section 4. In a box with walls
/// or a sliding boundary, neighbours are counted as the boundary shows them
/// ([`bounded_local_density`]).
pub fn local_density(snap: &Snapshot, boundary: &Boundary) -> Result<Vec<f64>, String> {
    if !boundary.plain() {
        return Ok(bounded_local_density(snap, boundary));
    }
    let disks = snap.disks().map_err(|e| e.to_string())?;
    let nb = observe::neighbourhood(&disks, 4.0, CentralDisk::Counted)
        .map_err(|e| format!("local density: {e}"))?;
    Ok(nb.counts.iter().map(|&c| nb.density(c)).collect())
}

/// Radius of the local density's circle, in mean diameters.
pub const LOCAL_ALPHA: f64 = 4.0;

/// The local density where an axis may be walled (no images across it: the
/// circle's area is what lies inside the box) or sliding (images across y
/// shifted by the Lees-Edwards offset). Cells of side ≥ R; across a sliding
/// edge the whole row of cells is searched, since the offset moves the images.
fn bounded_local_density(snap: &Snapshot, b: &Boundary) -> Vec<f64> {
    let sigma = snap.mean_diameter();
    let radius = LOCAL_ALPHA * sigma;
    let [lx, ly] = b.box_size;
    let m = [
        ((lx / radius).floor() as usize).max(1),
        ((ly / radius).floor() as usize).max(1),
    ];
    let cell_of = |p: &[f64; 2]| {
        let cx = ((p[0] / lx * m[0] as f64) as usize).min(m[0] - 1);
        let cy = ((p[1] / ly * m[1] as f64) as usize).min(m[1] - 1);
        (cx, cy)
    };
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); m[0] * m[1]];
    for (i, p) in snap.positions.iter().enumerate() {
        let (cx, cy) = cell_of(p);
        cells[cy * m[0] + cx].push(i);
    }
    let sliding = b.shear_rate != 0.0;
    let mut near: Vec<usize> = Vec::new();
    snap.positions
        .iter()
        .map(|p| {
            let (cx, cy) = cell_of(p);
            near.clear();
            for dy in -1i64..=1 {
                let mut row = cy as i64 + dy;
                let wrapped = row < 0 || row >= m[1] as i64;
                if wrapped {
                    if !b.periodic(1) {
                        continue;
                    }
                    row = row.rem_euclid(m[1] as i64);
                }
                if wrapped && sliding {
                    near.extend((0..m[0]).map(|x| row as usize * m[0] + x));
                    continue;
                }
                for dx in -1i64..=1 {
                    let mut col = cx as i64 + dx;
                    if col < 0 || col >= m[0] as i64 {
                        if !b.periodic(0) {
                            continue;
                        }
                        col = col.rem_euclid(m[0] as i64);
                    }
                    near.push(row as usize * m[0] + col as usize);
                }
            }
            // Narrow grids wrap onto the same cell twice.
            near.sort_unstable();
            near.dedup();
            let count = near
                .iter()
                .flat_map(|&c| cells[c].iter())
                .filter(|&&j| {
                    let d = b.separation(*p, snap.positions[j]);
                    d[0] * d[0] + d[1] * d[1] <= radius * radius
                })
                .count();
            count as f64 * sigma * sigma / circle_area_inside(*p, radius, b)
        })
        .collect()
}

/// Area of the circle of `radius` about `c` that lies inside the box along its
/// walled axes (all of it along periodic ones), by the midpoint rule over x.
fn circle_area_inside(c: [f64; 2], radius: f64, b: &Boundary) -> f64 {
    let full = std::f64::consts::PI * radius * radius;
    let [lx, ly] = b.box_size;
    let clip_x = !b.periodic(0) && (c[0] < radius || c[0] > lx - radius);
    let clip_y = !b.periodic(1) && (c[1] < radius || c[1] > ly - radius);
    if !clip_x && !clip_y {
        return full;
    }
    let (mut x0, mut x1) = (c[0] - radius, c[0] + radius);
    if !b.periodic(0) {
        x0 = x0.max(0.0);
        x1 = x1.min(lx);
    }
    const SLICES: usize = 256;
    let dx = (x1 - x0) / SLICES as f64;
    (0..SLICES)
        .map(|k| {
            let x = x0 + (k as f64 + 0.5) * dx;
            let half = (radius * radius - (x - c[0]).powi(2)).max(0.0).sqrt();
            let (mut y0, mut y1) = (c[1] - half, c[1] + half);
            if !b.periodic(1) {
                y0 = y0.max(0.0);
                y1 = y1.min(ly);
            }
            (y1 - y0).max(0.0) * dx
        })
        .sum()
}

/// Per-disk speed over the current rms speed; with shear, the peculiar speed
/// |v − u(y)| relative to the imposed flow.
pub fn relative_speed(snap: &Snapshot, boundary: &Boundary) -> Vec<f64> {
    let c: Vec<[f64; 2]> = if boundary.shear_rate != 0.0 {
        snap.velocities
            .iter()
            .zip(&snap.positions)
            .map(|(v, p)| [v[0] - boundary.flow(p[1]), v[1]])
            .collect()
    } else {
        snap.velocities.clone()
    };
    let v = &c;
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

#[cfg(test)]
mod tests {
    use super::*;
    use granular::{Scene, WallPair};

    /// In a doubly periodic box the bounded count is the library's n(ρ*) count.
    #[test]
    fn the_bounded_local_density_matches_the_periodic_one_in_a_periodic_box() {
        let scene = Scene::lattice(900, 0.3).seed(2).thermalise(3.0);
        let sim = Simulation::new(&scene).unwrap();
        let snap = Snapshot::of(&sim);
        let b = Boundary::of(&sim);
        let periodic = local_density(&snap, &b).unwrap();
        let bounded = bounded_local_density(&snap, &b);
        for (p, q) in periodic.iter().zip(&bounded) {
            assert!((p - q).abs() < 1e-12, "{p} vs {q}");
        }
    }

    /// Next to a wall the circle's area is the part inside the box: a gas of
    /// uniform density reads about as dense at the wall as in the middle.
    #[test]
    fn a_wall_does_not_thin_the_local_density() {
        let scene = Scene::lattice(1600, 0.3)
            .seed(2)
            .thermalise(3.0)
            .walls_y(Some(WallPair::hard(1.0)));
        let sim = Simulation::new(&scene).unwrap();
        let snap = Snapshot::of(&sim);
        let rho = local_density(&snap, &Boundary::of(&sim)).unwrap();
        let sigma = snap.mean_diameter();
        let mean = |f: &dyn Fn(f64) -> bool| {
            let v: Vec<f64> = snap
                .positions
                .iter()
                .zip(&rho)
                .filter(|(p, _)| f(p[1]))
                .map(|(_, r)| *r)
                .collect();
            v.iter().sum::<f64>() / v.len() as f64
        };
        let wall = mean(&|y| y < 2.0 * sigma);
        let bulk = mean(&|y| (0.3..0.7).contains(&y));
        assert!((wall / bulk - 1.0).abs() < 0.25, "wall {wall}, bulk {bulk}");
        // The half circle at a wall is half the area.
        let b = Boundary::of(&sim);
        let half = circle_area_inside([0.5, 0.0], 0.1, &b);
        assert!((half / (0.5 * std::f64::consts::PI * 0.01) - 1.0).abs() < 1e-4);
    }

    /// Across a sliding edge the nearest image is shifted by the offset.
    #[test]
    fn sliding_images_are_shifted_by_the_offset() {
        let b = Boundary {
            box_size: [1.0, 1.0],
            walls: granular::Walls::default(),
            shear_rate: 1.0,
            shear_offset: 0.3,
        };
        // b near the bottom, a near the top: b's image one box up is at
        // (0.5 + 0.3, 1.05), 0.1 above a and 0.3 to the right.
        let d = b.separation([0.5, 0.95], [0.5, 0.05]);
        assert!(
            (d[0] - 0.3).abs() < 1e-12 && (d[1] - 0.1).abs() < 1e-12,
            "{d:?}"
        );
        let d = b.separation([0.5, 0.05], [0.5, 0.95]);
        assert!(
            (d[0] + 0.3).abs() < 1e-12 && (d[1] + 0.1).abs() < 1e-12,
            "{d:?}"
        );
    }
}
