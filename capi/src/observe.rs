//! The observables and cluster metrics of `granular_core::observe` over the C ABI.
//!
//! Every metric is offered on a simulation handle (`gr_observe_<metric>`: the
//! configuration at its observation time, as `observe::sim` sees it; the trajectory
//! is never touched) and, where it reads only a configuration, on host arrays
//! (`gr_observe_<metric>_arrays`: `positions` 2N doubles inside [0, Lx) × [0, Ly),
//! and either `diameters` N doubles or, with `diameters == NULL`, one `diameter` for
//! all disks), so a host can analyse configurations from other codes. Every
//! `ObserveError` maps to `GR_ERR_INVALID_ARGUMENT` with the metric's message (an
//! allocation that failed to `GR_ERR_OUT_OF_MEMORY`).
//!
//! On a simulation handle the metrics see the box as the simulation has it: walls
//! (no image across them) and Lees–Edwards shear (the image one box up shifted along
//! x by the offset at the observation time, `gr_collision_stress`'s `*offset`).
//! Clusters, neighbourhoods, g(r) (not between walls) and the Monte Carlo P(σ_B)
//! take them; the exact P(σ_B) and S(k) need the plain doubly periodic box. The
//! `_arrays` forms take a doubly periodic box without offset.
//!
//! Clusters are computed once into an opaque `GrClusters` handle read by
//! `gr_clusters_*`; histograms and per-disk arrays use the `(buf, len, written)`
//! size-query convention (the size query computes the metric to learn its length).

#![allow(clippy::too_many_arguments)]

use super::error::Report;
use super::guard::{
    guard, input, output, put, release, require, shared, sim_ref, with_sim, Guarded, Handle, Shared,
};
use super::simulation::{GrSimulation, SimState};
use granular_core::observe::{
    self, sim::Snapshot, CentralDisk, Clusters, Disks, MonteCarlo, ObserveError, PerDisk, Sample,
    TauConvention,
};

/// Neighbourhood convention: the central disk is counted in its own box (the
/// paper's convention, whose peaks it reproduces).
pub const GR_CENTRAL_DISK_COUNTED: i32 = 1;
/// Neighbourhood convention: only the other disks are counted.
pub const GR_CENTRAL_DISK_NOT_COUNTED: i32 = 0;

/// τ convention: E_kin per particle at time zero (after thermalisation), so τ is a
/// fixed rescaling of t (the library's default reading of the paper's Eq. 15).
pub const GR_TAU_INITIAL_ENERGY: i32 = 0;
/// τ convention: E_kin per particle now: τ = t / t_aver(t).
pub const GR_TAU_CURRENT_ENERGY: i32 = 1;

/// The paper's (Luding & Herrmann's) cluster bond gap s = 0.1.
pub const GR_DEFAULT_GAP: f64 = 0.1;
/// The paper's number of Monte Carlo bullets per bullet size.
pub const GR_PAPER_BULLETS: u64 = 10000;
// The GR_MAX_* values are literals so that cbindgen writes them into the header;
// capi/src/tests/hardening.rs checks each against the core's constant.

/// The highest moment order `gr_clusters_moments` computes.
pub const GR_MAX_MOMENT_ORDER: u32 = 1024;
/// The most bins of `gr_observe_radial_distribution` and
/// `gr_observe_speed_histogram` (2^20).
pub const GR_MAX_BINS: usize = 1 << 20;
/// The most wave vectors of `gr_observe_structure_factor` (2^20).
pub const GR_MAX_WAVE_VECTORS: usize = 1 << 20;
/// The floor of the bullet limit of `gr_observe_anti_percolation_mc`: at most
/// max(N, GR_MIN_BULLET_LIMIT) bullets (2^20), so no request allocates more than
/// the configuration itself holds or a few tens of MB.
pub const GR_MIN_BULLET_LIMIT: u64 = 1 << 20;

/// The clusters of one configuration (opaque). Create it with `gr_clusters_new`
/// or `gr_clusters_new_arrays`, read it with `gr_clusters_*`, release it with
/// `gr_clusters_destroy`. It does not refer to the simulation or arrays it was
/// computed from.
pub struct GrClusters(Handle<Clusters>);

impl Guarded for GrClusters {
    type Value = Clusters;
    const KIND: &'static str = "clusters";
    fn handle(&self) -> &Handle<Clusters> {
        &self.0
    }
}

/// A summary of a cluster analysis.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GrClusterSummary {
    /// Number of disks N.
    pub disks: usize,
    /// Number of clusters n_c (isolated disks are clusters of size 1).
    pub count: usize,
    /// Size of the largest cluster.
    pub largest: usize,
    /// Label of the largest cluster (the lowest label among equals); labels are
    /// 0..n_c in order of each cluster's lowest disk index.
    pub largest_label: usize,
    /// Number of bonds.
    pub bonds: u64,
    /// 1 if some loop of bonds in the largest cluster winds around the box along x.
    pub largest_wraps_x: i32,
    /// 1 if some loop of bonds in the largest cluster winds around the box along y
    /// (under Lees–Edwards shear: the cluster is bonded to one of its own images
    /// across the sliding boundary, whatever that image's x shift).
    pub largest_wraps_y: i32,
    /// Independent winding vectors of the largest cluster: 0 (finite), 1 (a band,
    /// possibly diagonal) or 2 (a network spanning both directions).
    pub largest_wrap_rank: i32,
    /// 1 if any cluster wraps the box (percolates), else 0.
    pub percolates: i32,
}

/// The scalar state of a system at one instant, for rates and the virial pressure
/// over a window. Fill it with `gr_observe_sample`, or by hand from another code:
/// the calls that take samples refuse one with n = 0, a non-finite field, a
/// negative energy, a total mass <= 0 or a box side <= 0 (`GR_ERR_INVALID_ARGUMENT`),
/// and the virial pressure needs kT > 0.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GrSample {
    /// Time t.
    pub time: f64,
    /// Collisions since time zero, N_col(t).
    pub collisions: u64,
    /// Collision virial Σ r_ij·Δp_i since time zero (`gr_collision_virial`).
    pub virial: f64,
    /// Kinetic energy Σ ½ m v².
    pub kinetic_energy: f64,
    /// Total momentum along x.
    pub momentum_x: f64,
    /// Total momentum along y.
    pub momentum_y: f64,
    /// Total mass Σ m.
    pub total_mass: f64,
    /// Number of disks N.
    pub n: usize,
    /// Box side Lx.
    pub lx: f64,
    /// Box side Ly.
    pub ly: f64,
}

impl From<Sample> for GrSample {
    fn from(s: Sample) -> GrSample {
        GrSample {
            time: s.time,
            collisions: s.collisions,
            virial: s.virial,
            kinetic_energy: s.kinetic_energy,
            momentum_x: s.momentum[0],
            momentum_y: s.momentum[1],
            total_mass: s.total_mass,
            n: s.n,
            lx: s.box_size[0],
            ly: s.box_size[1],
        }
    }
}

impl From<GrSample> for Sample {
    fn from(s: GrSample) -> Sample {
        Sample {
            time: s.time,
            collisions: s.collisions,
            virial: s.virial,
            kinetic_energy: s.kinetic_energy,
            momentum: [s.momentum_x, s.momentum_y],
            total_mass: s.total_mass,
            n: s.n,
            box_size: [s.lx, s.ly],
        }
    }
}

fn obs(e: ObserveError) -> Report {
    match e {
        ObserveError::OutOfMemory { .. } => Report::new(crate::GR_ERR_OUT_OF_MEMORY, e.to_string()),
        _ => Report::invalid(e.to_string()),
    }
}

fn central(c: i32) -> Result<CentralDisk, Report> {
    match c {
        GR_CENTRAL_DISK_COUNTED => Ok(CentralDisk::Counted),
        GR_CENTRAL_DISK_NOT_COUNTED => Ok(CentralDisk::NotCounted),
        _ => Err(Report::invalid(format!(
            "argument `central` = {c} is invalid: use GR_CENTRAL_DISK_COUNTED (1) or \
             GR_CENTRAL_DISK_NOT_COUNTED (0)"
        ))),
    }
}

fn tau_convention(c: i32) -> Result<TauConvention, Report> {
    match c {
        GR_TAU_INITIAL_ENERGY => Ok(TauConvention::InitialEnergy),
        GR_TAU_CURRENT_ENERGY => Ok(TauConvention::CurrentEnergy),
        _ => Err(Report::invalid(format!(
            "argument `convention` = {c} is invalid: use GR_TAU_INITIAL_ENERGY (0) or \
             GR_TAU_CURRENT_ENERGY (1)"
        ))),
    }
}

/// Runs `f` on the disks of a simulation's current configuration.
fn on_sim<R>(
    s: &SimState,
    f: impl FnOnce(&Disks<'_>) -> Result<R, ObserveError>,
) -> Result<R, Report> {
    let snap = Snapshot::try_of(&s.sim).map_err(obs)?;
    let disks = snap.disks().map_err(obs)?;
    f(&disks).map_err(obs)
}

/// Runs `f` on the disks given by host arrays.
///
/// # Safety
/// `positions` must be NULL or point to `2n` readable doubles; `diameters` NULL or
/// `n` readable doubles.
unsafe fn on_arrays<R>(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    f: impl FnOnce(&Disks<'_>) -> Result<R, ObserveError>,
) -> Result<R, Report> {
    let len = n
        .checked_mul(2)
        .ok_or_else(|| Report::invalid(format!("argument `n` = {n} is impossibly large")))?;
    // SAFETY: per the contract.
    let flat = unsafe { input(positions, len, "positions") }?;
    // SAFETY: `[f64; 2]` has the alignment of `f64` and the size of two; `flat`
    // holds `2n` initialised doubles.
    let pos: &[[f64; 2]] = unsafe { std::slice::from_raw_parts(flat.as_ptr().cast(), n) };
    let d = if diameters.is_null() {
        PerDisk::All(diameter)
    } else {
        // SAFETY: per the contract.
        PerDisk::Each(unsafe { input(diameters, n, "diameters") }?)
    };
    let disks = Disks::new(pos, [lx, ly], d).map_err(obs)?;
    f(&disks).map_err(obs)
}

fn new_clusters(c: Clusters, out: *mut *mut GrClusters) -> Result<(), Report> {
    // SAFETY: `out` was checked non-NULL by the caller and is writable per the contract.
    unsafe { *out = Box::into_raw(Box::new(GrClusters(Handle::new(c)))) };
    Ok(())
}

/// # Safety
/// `c` must be NULL or a live clusters handle.
unsafe fn clusters_ref<'a>(c: *const GrClusters) -> Result<Shared<'a, Clusters>, Report> {
    // SAFETY: per the contract.
    unsafe { shared(c, "clusters") }
}

/// Computes the clusters of the simulation's current configuration for bond gap
/// `gap` (s ≥ 0, finite; `GR_DEFAULT_GAP` = 0.1 is the paper's): disks i and j are
/// bonded iff their minimum-image centre distance d satisfies d² < c², c = (1 + s)
/// (σ_i + σ_j)/2 (strict: a pair exactly at the cutoff is not bonded); clusters
/// across the periodic boundary are one cluster. The largest cutoff must be below
/// half the smaller box side. Between walls no bond crosses a wall; under
/// Lees–Edwards shear bonds cross the sliding boundary to the images slid by the
/// offset, and the winding vectors are counted in the basis (Lx, 0), (δ, Ly).
///
/// Returns `GR_ERR_NULL_POINTER` or `GR_ERR_INVALID_ARGUMENT` (gap NaN, infinite,
/// negative or too large); `*out` receives the new handle, or NULL on error.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// `GrClusters *`.
#[no_mangle]
pub unsafe extern "C" fn gr_clusters_new(
    sim: *const GrSimulation,
    gap: f64,
    out: *mut *mut GrClusters,
) -> i32 {
    guard(|| {
        require(out, "out")?;
        // SAFETY: `out` is non-NULL and writable per the contract.
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: per the contract.
        let s = unsafe { sim_ref(sim) }?;
        let c = on_sim(&s, |d| observe::clusters(d, gap))?;
        new_clusters(c, out)
    })
}

/// As `gr_clusters_new`, for host arrays: `positions` 2N doubles `x0, y0, …`
/// inside [0, Lx) × [0, Ly) (wrap them first), box sides `lx`, `ly`, and
/// `diameters` N doubles, or NULL for one `diameter` for every disk. Overlaps are
/// allowed.
///
/// Returns `GR_ERR_NULL_POINTER` or `GR_ERR_INVALID_ARGUMENT` (N = 0, a bad box,
/// diameter or gap, a centre outside the box); `*out` receives the new handle, or
/// NULL on error.
///
/// # Safety
/// `positions` must point to `2n` readable doubles; `diameters` NULL or `n`
/// readable doubles; `out` a writable `GrClusters *`.
#[no_mangle]
pub unsafe extern "C" fn gr_clusters_new_arrays(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    gap: f64,
    out: *mut *mut GrClusters,
) -> i32 {
    guard(|| {
        require(out, "out")?;
        // SAFETY: `out` is non-NULL and writable per the contract.
        unsafe { *out = std::ptr::null_mut() };
        // SAFETY: per the contract.
        let c = unsafe {
            on_arrays(positions, n, lx, ly, diameters, diameter, |d| {
                observe::clusters(d, gap)
            })
        }?;
        new_clusters(c, out)
    })
}

/// Releases a clusters handle. NULL is accepted (and does nothing). Returns `GR_OK`
/// and leaves the thread's last error message as it was, except while another
/// thread is inside a call on it: then nothing is released (`GR_ERR_BUSY`).
///
/// # Safety
/// `clusters` must be NULL or a live clusters handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn gr_clusters_destroy(clusters: *mut GrClusters) -> i32 {
    // SAFETY: per the contract.
    unsafe { release(clusters) }
}

/// Stores the summary of a cluster analysis (n_c, largest cluster and how it
/// wraps, bonds, percolation) in `*out`.
///
/// # Safety
/// `clusters` must be NULL or a live clusters handle; `out` must point to a
/// writable `GrClusterSummary`.
#[no_mangle]
pub unsafe extern "C" fn gr_clusters_summary(
    clusters: *const GrClusters,
    out: *mut GrClusterSummary,
) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let c = unsafe { clusters_ref(clusters) }?;
        let (label, size) = c.largest();
        let w = c.largest_wrapping();
        let s = GrClusterSummary {
            disks: c.labels.len(),
            count: c.count(),
            largest: size as usize,
            largest_label: label as usize,
            bonds: c.bonds,
            largest_wraps_x: w.x as i32,
            largest_wraps_y: w.y as i32,
            largest_wrap_rank: i32::from(w.rank),
            percolates: c.percolates() as i32,
        };
        // SAFETY: per the contract.
        unsafe { put(out, "out", s) }
    })
}

/// Copies the moments M_1, …, M_max_order (the paper's Eq. 1,
/// M_k = (1/n_c) Σ_i i^k n_i, so M_1 = N / n_c) into `buf`: `max_order` doubles,
/// 1 ≤ max_order ≤ `GR_MAX_MOMENT_ORDER` (else `GR_ERR_INVALID_ARGUMENT`).
///
/// Size convention: `*written` receives the required length; with `buf == NULL`
/// and `len == 0` nothing else happens; a `len` below it returns
/// `GR_ERR_BUFFER_TOO_SMALL` and writes nothing.
///
/// # Safety
/// `clusters` must be NULL or a live clusters handle; `buf` NULL (with `len == 0`)
/// or `len` writable doubles; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_clusters_moments(
    clusters: *const GrClusters,
    max_order: u32,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let c = unsafe { clusters_ref(clusters) }?;
        if !(1..=GR_MAX_MOMENT_ORDER).contains(&max_order) {
            return Err(Report::invalid(format!(
                "argument `max_order` = {max_order} is invalid: it must be in 1 ..= \
                 {GR_MAX_MOMENT_ORDER} (GR_MAX_MOMENT_ORDER)"
            )));
        }
        // SAFETY: per the contract.
        unsafe {
            output(buf, len, written, "buf", max_order as usize, |o| {
                o.copy_from_slice(&c.moments(max_order))
            })
        }
    })
}

/// Copies the size distribution into `buf`: entry i is n_i, the number of clusters
/// of size i (entry 0 is always 0); its length is the largest size plus one.
///
/// Size convention as `gr_clusters_moments`.
///
/// # Safety
/// `clusters` must be NULL or a live clusters handle; `buf` NULL (with `len == 0`)
/// or `len` writable `uint64_t`; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_clusters_size_distribution(
    clusters: *const GrClusters,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let c = unsafe { clusters_ref(clusters) }?;
        let n = c.size_distribution();
        // SAFETY: per the contract.
        unsafe { output(buf, len, written, "buf", n.len(), |o| o.copy_from_slice(&n)) }
    })
}

/// Copies the size of every cluster, by label, into `buf` (n_c entries).
///
/// Size convention as `gr_clusters_moments`.
///
/// # Safety
/// `clusters` must be NULL or a live clusters handle; `buf` NULL (with `len == 0`)
/// or `len` writable `uint32_t`; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_clusters_sizes(
    clusters: *const GrClusters,
    buf: *mut u32,
    len: usize,
    written: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let c = unsafe { clusters_ref(clusters) }?;
        // SAFETY: per the contract.
        unsafe {
            output(buf, len, written, "buf", c.sizes.len(), |o| {
                o.copy_from_slice(&c.sizes)
            })
        }
    })
}

/// Copies the cluster label of every disk into `buf` (N entries, labels 0..n_c in
/// order of each cluster's lowest disk index).
///
/// Size convention as `gr_clusters_moments`.
///
/// # Safety
/// `clusters` must be NULL or a live clusters handle; `buf` NULL (with `len == 0`)
/// or `len` writable `uint32_t`; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_clusters_labels(
    clusters: *const GrClusters,
    buf: *mut u32,
    len: usize,
    written: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let c = unsafe { clusters_ref(clusters) }?;
        // SAFETY: per the contract.
        unsafe {
            output(buf, len, written, "buf", c.labels.len(), |o| {
                o.copy_from_slice(&c.labels)
            })
        }
    })
}

/// Which neighbourhood output to write.
#[derive(Clone, Copy)]
enum NbOut {
    Counts,
    Histogram,
}

fn nb_write(
    nb: &observe::Neighbourhood,
    what: NbOut,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
) -> Result<(), Report> {
    let v: Vec<u64> = match what {
        NbOut::Counts => nb.counts.iter().map(|&c| u64::from(c)).collect(),
        NbOut::Histogram => nb.histogram(),
    };
    // SAFETY: the callers' contracts cover `buf` and `written`.
    unsafe { output(buf, len, written, "buf", v.len(), |o| o.copy_from_slice(&v)) }
}

/// Copies the nearest-neighbourhood count of every disk into `buf` (N entries):
/// the number of disk centres j ≠ i with minimum-image distance strictly below
/// R_i = α σ_i, plus one when `central` is `GR_CENTRAL_DISK_COUNTED` (the paper's
/// convention; `GR_CENTRAL_DISK_NOT_COUNTED` counts only the others). A count k
/// is the reduced density ρ* = k / (π α²). No image is counted across a wall;
/// under Lees–Edwards shear the images across the sliding boundary are the slid ones.
///
/// α must be finite and > 0 and the largest R below half the smaller box side;
/// otherwise (or for another `central`) `GR_ERR_INVALID_ARGUMENT`. Size convention
/// as `gr_positions`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable `uint64_t`; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_neighbourhood_counts(
    sim: *const GrSimulation,
    alpha: f64,
    central: i32,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe { nb_sim(sim, alpha, central, NbOut::Counts, buf, len, written) }
}

/// Copies the histogram of the neighbourhood counts into `buf`: entry k is the
/// number of disks whose box holds k disks (the paper's Fig. 3); its length is the
/// largest count plus one. Arguments and statuses as
/// `gr_observe_neighbourhood_counts`.
///
/// # Safety
/// As `gr_observe_neighbourhood_counts`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_neighbourhood_histogram(
    sim: *const GrSimulation,
    alpha: f64,
    central: i32,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe { nb_sim(sim, alpha, central, NbOut::Histogram, buf, len, written) }
}

/// # Safety
/// As `gr_observe_neighbourhood_counts`.
unsafe fn nb_sim(
    sim: *const GrSimulation,
    alpha: f64,
    c: i32,
    what: NbOut,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(written, "written")?;
            let c = central(c)?;
            let nb = on_sim(s, |d| observe::neighbourhood(d, alpha, c))?;
            nb_write(&nb, what, buf, len, written)
        })
    }
}

/// # Safety
/// As `gr_observe_neighbourhood_counts_arrays`.
unsafe fn nb_arrays(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    alpha: f64,
    c: i32,
    what: NbOut,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
) -> i32 {
    guard(|| {
        require(written, "written")?;
        let c = central(c)?;
        // SAFETY: per the contract.
        let nb = unsafe {
            on_arrays(positions, n, lx, ly, diameters, diameter, |d| {
                observe::neighbourhood(d, alpha, c)
            })
        }?;
        nb_write(&nb, what, buf, len, written)
    })
}

/// As `gr_observe_neighbourhood_counts`, for host arrays (`positions`, `n`, `lx`,
/// `ly`, `diameters`, `diameter` as in `gr_clusters_new_arrays`).
///
/// # Safety
/// `positions` must point to `2n` readable doubles; `diameters` NULL or `n`
/// readable doubles; `buf` NULL (with `len == 0`) or `len` writable `uint64_t`;
/// `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_neighbourhood_counts_arrays(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    alpha: f64,
    central: i32,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        nb_arrays(
            positions,
            n,
            lx,
            ly,
            diameters,
            diameter,
            alpha,
            central,
            NbOut::Counts,
            buf,
            len,
            written,
        )
    }
}

/// As `gr_observe_neighbourhood_histogram`, for host arrays (`positions`, `n`,
/// `lx`, `ly`, `diameters`, `diameter` as in `gr_clusters_new_arrays`).
///
/// # Safety
/// As `gr_observe_neighbourhood_counts_arrays`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_neighbourhood_histogram_arrays(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    alpha: f64,
    central: i32,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        nb_arrays(
            positions,
            n,
            lx,
            ly,
            diameters,
            diameter,
            alpha,
            central,
            NbOut::Histogram,
            buf,
            len,
            written,
        )
    }
}

/// Writes the exact anti-percolation function P(σ_B) for each of the `count`
/// bullet diameters `sigma_b` into `out` (`count` doubles): the fraction of the box
/// not covered by the disks of radius (σ_i + σ_B)/2 around the centres, exact to
/// rounding (no Monte Carlo noise). Each σ_B must be finite and ≥ 0, and σ_max + σ_B
/// below half the smaller box side; else `GR_ERR_INVALID_ARGUMENT` and nothing is
/// written. The area is integrated over the plain doubly periodic box: a simulation
/// with walls or Lees–Edwards shear is `GR_ERR_INVALID_ARGUMENT` too
/// (`gr_observe_anti_percolation_mc` takes both).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `sigma_b` NULL (with
/// `count == 0`) or `count` readable doubles; `out` likewise `count` writable
/// doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_anti_percolation(
    sim: *const GrSimulation,
    sigma_b: *const f64,
    count: usize,
    out: *mut f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            let sb = input(sigma_b, count, "sigma_b")?;
            let o = out_array(out, count, "out")?;
            let p = on_sim(s, |d| observe::anti_percolation_curve(d, sb))?;
            o.copy_from_slice(&p);
            Ok(())
        })
    }
}

/// A caller's output array of exactly `len` elements (NULL only with `len == 0`).
///
/// # Safety
/// `p` must be NULL or point to `len` writable elements.
unsafe fn out_array<'a, T>(p: *mut T, len: usize, name: &str) -> Result<&'a mut [T], Report> {
    // SAFETY: checks NULL, alignment and size; per the contract.
    let r = unsafe { input(p.cast_const(), len, name) }?;
    if r.is_empty() {
        return Ok(&mut []);
    }
    // SAFETY: non-NULL, aligned, `len` writable elements per the contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, len) })
}

/// As `gr_observe_anti_percolation`, for host arrays (`positions`, `n`, `lx`,
/// `ly`, `diameters`, `diameter` as in `gr_clusters_new_arrays`).
///
/// # Safety
/// `positions` must point to `2n` readable doubles; `diameters` NULL or `n`
/// readable doubles; `sigma_b` and `out` as in `gr_observe_anti_percolation`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_anti_percolation_arrays(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    sigma_b: *const f64,
    count: usize,
    out: *mut f64,
) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let sb = unsafe { input(sigma_b, count, "sigma_b") }?;
        // SAFETY: per the contract.
        let o = unsafe { out_array(out, count, "out") }?;
        // SAFETY: per the contract.
        let p = unsafe {
            on_arrays(positions, n, lx, ly, diameters, diameter, |d| {
                observe::anti_percolation_curve(d, sb)
            })
        }?;
        o.copy_from_slice(&p);
        Ok(())
    })
}

fn mc_write(
    est: &[observe::McEstimate],
    p: &mut [f64],
    std_error: &mut [f64],
) -> Result<(), Report> {
    for (i, e) in est.iter().enumerate() {
        p[i] = e.p;
        std_error[i] = e.std_error;
    }
    Ok(())
}

fn mc_settings(bullets: u64, seed: u64) -> Result<MonteCarlo, Report> {
    // Above usize (32-bit hosts) it is over the limit anyway: saturate, and let the
    // library name the limit.
    let bullets = usize::try_from(bullets).unwrap_or(usize::MAX);
    Ok(MonteCarlo { bullets, seed })
}

/// The paper's Monte Carlo estimate of P(σ_B): `bullets` points (> 0;
/// `GR_PAPER_BULLETS` = 10000 is the paper's) uniform in the box from the seeded
/// stream `seed`, the same points for every size; a bullet touching a disk passes.
/// Writes the estimate (passed / bullets) into `p` and its binomial standard error
/// √(p(1 − p)/bullets) into `std_error`, `count` doubles each, one per entry of
/// `sigma_b`. Deterministic for a given seed. Statuses as
/// `gr_observe_anti_percolation` (`bullets == 0` is `GR_ERR_INVALID_ARGUMENT`),
/// except that walls (no image across them) and Lees–Edwards shear (the slid images
/// across the sliding boundary) are taken.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `sigma_b` NULL (with
/// `count == 0`) or `count` readable doubles; `p` and `std_error` likewise `count`
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_anti_percolation_mc(
    sim: *const GrSimulation,
    sigma_b: *const f64,
    count: usize,
    bullets: u64,
    seed: u64,
    p: *mut f64,
    std_error: *mut f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            let sb = input(sigma_b, count, "sigma_b")?;
            let po = out_array(p, count, "p")?;
            let eo = out_array(std_error, count, "std_error")?;
            let mc = mc_settings(bullets, seed)?;
            let est = on_sim(s, |d| observe::anti_percolation_mc(d, sb, mc))?;
            mc_write(&est, po, eo)
        })
    }
}

/// As `gr_observe_anti_percolation_mc`, for host arrays (`positions`, `n`, `lx`,
/// `ly`, `diameters`, `diameter` as in `gr_clusters_new_arrays`).
///
/// # Safety
/// `positions` must point to `2n` readable doubles; `diameters` NULL or `n`
/// readable doubles; the rest as in `gr_observe_anti_percolation_mc`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_anti_percolation_mc_arrays(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    sigma_b: *const f64,
    count: usize,
    bullets: u64,
    seed: u64,
    p: *mut f64,
    std_error: *mut f64,
) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let sb = unsafe { input(sigma_b, count, "sigma_b") }?;
        // SAFETY: per the contract.
        let po = unsafe { out_array(p, count, "p") }?;
        // SAFETY: per the contract.
        let eo = unsafe { out_array(std_error, count, "std_error") }?;
        let mc = mc_settings(bullets, seed)?;
        // SAFETY: per the contract.
        let est = unsafe {
            on_arrays(positions, n, lx, ly, diameters, diameter, |d| {
                observe::anti_percolation_mc(d, sb, mc)
            })
        }?;
        mc_write(&est, po, eo)
    })
}

/// Copies the radial distribution function g(r) (2D normalisation: the pair count
/// of each bin over its ideal-gas expectation N(N − 1)/(2A) · π(r_{k+1}² − r_k²))
/// into `buf`: `bins` doubles for equal bins over [r_min, r_max) (bin k's lower edge
/// is r_min + k (r_max − r_min)/bins). Needs 0 ≤ r_min < r_max below half the
/// smaller box side and bins > 0, else `GR_ERR_INVALID_ARGUMENT`. Size convention
/// as `gr_positions`. Under Lees–Edwards shear pairs are measured through the slid
/// images (the normalisation holds: the box still tiles the plane); a simulation
/// with walls is `GR_ERR_INVALID_ARGUMENT`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable doubles; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_radial_distribution(
    sim: *const GrSimulation,
    r_min: f64,
    r_max: f64,
    bins: usize,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(written, "written")?;
            if buf.is_null() && len == 0 {
                // A size query checks the request as the filling call does (walls
                // included) but measures nothing.
                let bins = observe::sim::radial_distribution_bins(&s.sim, r_min, r_max, bins)
                    .map_err(obs)?;
                return output(buf, len, written, "buf", bins, |_| {});
            }
            let g = on_sim(s, |d| observe::radial_distribution(d, r_min, r_max, bins))?.g();
            output(buf, len, written, "buf", g.len(), |o| o.copy_from_slice(&g))
        })
    }
}

/// As `gr_observe_radial_distribution`, for host arrays (`positions`, `n`, `lx`,
/// `ly`, `diameters`, `diameter` as in `gr_clusters_new_arrays`).
///
/// # Safety
/// `positions` must point to `2n` readable doubles; `diameters` NULL or `n`
/// readable doubles; `buf` and `written` as in `gr_observe_radial_distribution`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_radial_distribution_arrays(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    r_min: f64,
    r_max: f64,
    bins: usize,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    guard(|| {
        require(written, "written")?;
        // SAFETY: per the contract.
        let g = unsafe {
            on_arrays(positions, n, lx, ly, diameters, diameter, |d| {
                observe::radial_distribution(d, r_min, r_max, bins)
            })
        }?
        .g();
        // SAFETY: per the contract.
        unsafe { output(buf, len, written, "buf", g.len(), |o| o.copy_from_slice(&g)) }
    })
}

fn sk_write(
    pts: &[observe::SkPoint],
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> Result<(), Report> {
    // SAFETY: the callers' contracts cover `buf` and `written`.
    unsafe {
        output(buf, len, written, "buf", 4 * pts.len(), |o| {
            for (o, p) in o.chunks_exact_mut(4).zip(pts) {
                o.copy_from_slice(&[p.k[0], p.k[1], p.k_abs, p.s]);
            }
        })
    }
}

/// Copies the static structure factor S(k) = |Σ_j exp(i k·r_j)|² / N at every wave
/// vector of the box's reciprocal lattice k = 2π (n_x / Lx, n_y / Ly) with
/// 0 < |k| ≤ `k_max` (one of each ±k pair), sorted by |k|, into `buf` as 4 doubles
/// per wave vector: `kx, ky, |k|, S`. `k_max` must be finite and > 0 (and give at
/// most 2^20 wave vectors), else `GR_ERR_INVALID_ARGUMENT`. Size convention as
/// `gr_positions` (the length is 4 × the number of wave vectors). A simulation with
/// walls or Lees–Edwards shear is `GR_ERR_INVALID_ARGUMENT`: a sheared box's wave
/// vectors, k = 2π (n_x / Lx, (n_y − n_x δ / Lx) / Ly), move with the offset δ, that
/// is with time.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable doubles; `written` a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_structure_factor(
    sim: *const GrSimulation,
    k_max: f64,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(written, "written")?;
            let pts = on_sim(s, |d| observe::structure_factor(d, k_max))?;
            sk_write(&pts, buf, len, written)
        })
    }
}

/// As `gr_observe_structure_factor`, for host arrays (`positions`, `n`, `lx`,
/// `ly`, `diameters`, `diameter` as in `gr_clusters_new_arrays`).
///
/// # Safety
/// `positions` must point to `2n` readable doubles; `diameters` NULL or `n`
/// readable doubles; `buf` and `written` as in `gr_observe_structure_factor`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_structure_factor_arrays(
    positions: *const f64,
    n: usize,
    lx: f64,
    ly: f64,
    diameters: *const f64,
    diameter: f64,
    k_max: f64,
    buf: *mut f64,
    len: usize,
    written: *mut usize,
) -> i32 {
    guard(|| {
        require(written, "written")?;
        // SAFETY: per the contract.
        let pts = unsafe {
            on_arrays(positions, n, lx, ly, diameters, diameter, |d| {
                observe::structure_factor(d, k_max)
            })
        }?;
        sk_write(&pts, buf, len, written)
    })
}

/// Stores the fourth cumulant a₂ = ⟨c⁴⟩ / (2⟨c²⟩²) − 1 (2D) of the peculiar
/// velocities (relative to the mean velocity) in `*out`. `GR_ERR_INVALID_ARGUMENT`
/// if it is undefined (e.g. all disks at rest).
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// double.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_a2(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(out, "out")?;
            let v = observe::sim::velocities(&s.sim).map_err(obs)?;
            let a2 = observe::a2(&v).map_err(obs)?;
            put(out, "out", a2)
        })
    }
}

/// Copies the histogram of the peculiar speeds |c| (relative to the mean velocity)
/// into `buf`: `bins` counts for equal bins over [0, v_max); `*outside` receives
/// the number of speeds at or above `v_max`. Divide by N · (v_max / bins) for the
/// probability density. Needs v_max finite and > 0 and bins > 0, else
/// `GR_ERR_INVALID_ARGUMENT`. Size convention as `gr_positions`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `buf` NULL (with `len == 0`) or
/// `len` writable `uint64_t`; `written` a writable `size_t`; `outside` a writable
/// `uint64_t`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_speed_histogram(
    sim: *const GrSimulation,
    v_max: f64,
    bins: usize,
    buf: *mut u64,
    len: usize,
    written: *mut usize,
    outside: *mut u64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(written, "written")?;
            require(outside, "outside")?;
            let v = observe::sim::velocities(&s.sim).map_err(obs)?;
            let h = observe::speed_distribution(&v, v_max, bins).map_err(obs)?;
            output(buf, len, written, "buf", h.counts.len(), |o| {
                o.copy_from_slice(&h.counts)
            })?;
            put(outside, "outside", h.below + h.above)
        })
    }
}

/// Stores the granular temperature kT = (E_kin − |P|²/(2M)) / (N − 1) (the kinetic
/// energy in the centre-of-mass frame per remaining pair of degrees of freedom) in
/// `*out`. Needs N ≥ 2, else `GR_ERR_INVALID_ARGUMENT`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// double.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_temperature(sim: *const GrSimulation, out: *mut f64) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(out, "out")?;
            let t = observe::sim::temperature(&s.sim).map_err(obs)?;
            put(out, "out", t)
        })
    }
}

/// Stores the number of collisions per particle τ_c = 2 N_col / N in `*out`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// double.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_collisions_per_particle(
    sim: *const GrSimulation,
    out: *mut f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            put(out, "out", observe::sim::collisions_per_particle(&s.sim))
        })
    }
}

/// Stores the paper's dimensionless time τ = t / t_aver (Eqs. 14–15) in `*out`,
/// t_aver = σ / √(2 E_kin / m) with σ and m the mean diameter and mass and E_kin
/// the kinetic energy per particle at time zero (`GR_TAU_INITIAL_ENERGY`) or now
/// (`GR_TAU_CURRENT_ENERGY`). Another `convention`, or an undefined τ (e.g. zero
/// energy), gives `GR_ERR_INVALID_ARGUMENT`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// double.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_tau(
    sim: *const GrSimulation,
    convention: i32,
    out: *mut f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            require(out, "out")?;
            let c = tau_convention(convention)?;
            let t = observe::sim::tau(&s.sim, c).map_err(obs)?;
            put(out, "out", t)
        })
    }
}

/// Stores the simulation's scalar state now (time, collisions, collision virial,
/// kinetic energy, momentum, total mass, N, box) in `*out`: take one at each end of
/// a window for `gr_observe_virial_pressure` and `gr_observe_collision_rate`.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `out` must point to a writable
/// `GrSample`.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_sample(sim: *const GrSimulation, out: *mut GrSample) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_sim(sim, |s| {
            let sample = Sample::try_of(&s.sim).map_err(obs)?;
            put(out, "out", GrSample::from(sample))
        })
    }
}

/// The virial pressure over the window from sample `a` to the later sample `b`
/// (2D): P·A = N kT + (1/(2Δt)) Σ r_ij·Δp_i over the collisions in the window,
/// valid for inelastic collisions too, kT the mean of the two samples'
/// temperatures. Stores P in `*pressure`, that kT in `*kt` and the compressibility
/// factor Z = P A / (N kT) in `*z`. `GR_ERR_INVALID_ARGUMENT` if the samples do not
/// bound a window (b not later, collisions decreasing, N or box differing) or a
/// temperature is undefined.
///
/// # Safety
/// `a` and `b` must point to readable `GrSample`s; `pressure`, `kt` and `z` to
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_virial_pressure(
    a: *const GrSample,
    b: *const GrSample,
    pressure: *mut f64,
    kt: *mut f64,
    z: *mut f64,
) -> i32 {
    guard(|| {
        require(pressure, "pressure")?;
        require(kt, "kt")?;
        require(z, "z")?;
        // SAFETY: per the contract.
        let (a, b) = unsafe { samples(a, b) }?;
        let p = observe::virial_pressure(&a, &b).map_err(obs)?;
        // SAFETY: per the contract.
        unsafe {
            put(pressure, "pressure", p.pressure)?;
            put(kt, "kt", p.kt)?;
            put(z, "z", p.z)
        }
    })
}

/// # Safety
/// `a` and `b` must be NULL or point to readable `GrSample`s.
unsafe fn samples(a: *const GrSample, b: *const GrSample) -> Result<(Sample, Sample), Report> {
    // SAFETY: per the contract.
    let a = unsafe { a.as_ref() }.ok_or_else(|| Report::null("a"))?;
    // SAFETY: per the contract.
    let b = unsafe { b.as_ref() }.ok_or_else(|| Report::null("b"))?;
    Ok(((*a).into(), (*b).into()))
}

/// The collision rate dN_col/dt (whole system) averaged over the window from
/// sample `a` to the later sample `b` (the paper's Figs. 1 and 10), stored in
/// `*rate`, and the collision frequency per particle ω = 2 ΔN_col / (N Δt) in
/// `*per_particle`. `GR_ERR_INVALID_ARGUMENT` if the samples do not bound a window.
///
/// # Safety
/// `a` and `b` must point to readable `GrSample`s; `rate` and `per_particle` to
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn gr_observe_collision_rate(
    a: *const GrSample,
    b: *const GrSample,
    rate: *mut f64,
    per_particle: *mut f64,
) -> i32 {
    guard(|| {
        require(rate, "rate")?;
        require(per_particle, "per_particle")?;
        // SAFETY: per the contract.
        let (a, b) = unsafe { samples(a, b) }?;
        let r = observe::collision_rate(&a, &b).map_err(obs)?;
        let w = observe::collision_frequency(&a, &b).map_err(obs)?;
        // SAFETY: per the contract.
        unsafe {
            put(rate, "rate", r)?;
            put(per_particle, "per_particle", w)
        }
    })
}
