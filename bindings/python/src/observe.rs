//! `granular.observe`: every metric of the core's `observe`, on a simulation
//! (through the core's `observe::sim::Snapshot`, exactly as `observe::sim` does)
//! or on plain arrays (positions, box and diameters from any code). Results are
//! read-only numpy copies; the computation runs with the GIL released.

use crate::arrays::{self, points_out, vec_out, PerDiskValue};
use crate::errors;
use crate::simulation::Simulation;
use granular::observe::{self as o, sim::Snapshot, Disks, ObserveError};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// A configuration to measure: a simulation's snapshot, or arrays.
enum Config {
    Snapshot(Snapshot),
    Arrays {
        positions: Vec<[f64; 2]>,
        box_size: [f64; 2],
        diameters: PerDiskValue,
    },
}

impl Config {
    fn extract(
        source: &Bound<'_, PyAny>,
        r#box: Option<(f64, f64)>,
        diameters: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Config> {
        if let Ok(sim) = source.cast::<Simulation>() {
            if r#box.is_some() || diameters.is_some() {
                return Err(PyTypeError::new_err(
                    "box and diameters come from the simulation: pass them only with a positions array",
                ));
            }
            let snap = Snapshot::try_of(&sim.try_borrow()?.inner).map_err(errors::observe)?;
            return Ok(Config::Snapshot(snap));
        }
        let (Some(b), Some(d)) = (r#box, diameters) else {
            return Err(PyTypeError::new_err(
                "a positions array needs box=(Lx, Ly) and diameters= (a float, or an array of shape (N,))",
            ));
        };
        Ok(Config::Arrays {
            positions: arrays::points(source, "positions")?,
            box_size: [b.0, b.1],
            diameters: PerDiskValue::extract(d, "diameters")?,
        })
    }

    fn disks(&self) -> Result<Disks<'_>, ObserveError> {
        match self {
            Config::Snapshot(s) => s.disks(),
            Config::Arrays {
                positions,
                box_size,
                diameters,
            } => Disks::new(positions, *box_size, diameters.as_per_disk()),
        }
    }
}

/// Velocities to measure: a simulation's, or an (N, 2) array.
fn velocities(source: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 2]>> {
    match source.cast::<Simulation>() {
        Ok(sim) => o::sim::velocities(&sim.try_borrow()?.inner).map_err(errors::observe),
        Err(_) => arrays::points(source, "velocities"),
    }
}

/// Runs a metric on the configuration with the GIL released.
fn measure<T: Send>(
    py: Python<'_>,
    c: &Config,
    f: impl FnOnce(&Disks<'_>) -> Result<T, ObserveError> + Send,
) -> PyResult<T> {
    py.detach(|| f(&c.disks()?)).map_err(errors::observe)
}

fn count(value: i128, name: &'static str) -> PyResult<usize> {
    let v = arrays::count(value, name)?;
    usize::try_from(v).map_err(|_| PyValueError::new_err(format!("`{name}` = {v} is too large")))
}

// ---- clusters ------------------------------------------------------------------

/// The clusters of one configuration (the paper's Eq. 1): disks bonded when the
/// gap between their surfaces is below ``gap`` times their diameter, on the
/// torus. ``labels`` (per disk, numbered by each cluster's lowest disk),
/// ``sizes``, ``wraps_x``, ``wraps_y`` and ``wrap_rank`` (per cluster: 0 finite,
/// 1 a band, 2 a network) are read-only arrays.
#[pyclass(module = "granular.observe", frozen)]
pub struct Clusters(o::Clusters);

#[pymethods]
impl Clusters {
    /// The bond gap s used.
    #[getter]
    fn gap(&self) -> f64 {
        self.0.gap
    }
    /// Cluster label of each disk (uint32, shape (N,)).
    #[getter]
    fn labels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.labels.clone())
    }
    /// Size of each cluster by label (uint32).
    #[getter]
    fn sizes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.sizes.clone())
    }
    /// Whether each cluster wraps the box along x (bool).
    #[getter]
    fn wraps_x<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.wrapping.iter().map(|w| w.x).collect())
    }
    /// Whether each cluster wraps the box along y (bool).
    #[getter]
    fn wraps_y<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.wrapping.iter().map(|w| w.y).collect())
    }
    /// Independent winding vectors of each cluster (uint8: 0, 1 or 2).
    #[getter]
    fn wrap_rank<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.wrapping.iter().map(|w| w.rank).collect())
    }
    /// Number of bonds.
    #[getter]
    fn bonds(&self) -> u64 {
        self.0.bonds
    }
    /// Number of clusters n_c (isolated disks count).
    #[getter]
    fn count(&self) -> usize {
        self.0.count()
    }
    /// n_i, the number of clusters of size i (uint64; entry 0 is 0).
    fn size_distribution<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.size_distribution())
    }
    /// M_k = (1/n_c) sum_i i^k n_i.
    fn moment(&self, k: u32) -> f64 {
        self.0.moment(k)
    }
    /// M_1 ... M_k_max as a float64 array (k_max <= MAX_MOMENT_ORDER).
    fn moments<'py>(&self, py: Python<'py>, k_max: i128) -> PyResult<Bound<'py, PyAny>> {
        let k = arrays::count(k_max, "k_max")?;
        if k > o::MAX_MOMENT_ORDER as u64 {
            return Err(errors::observe(ObserveError::TooLarge {
                name: "k_max",
                requested: k,
                limit: o::MAX_MOMENT_ORDER as u64,
            }));
        }
        vec_out(py, self.0.moments(k as u32))
    }
    /// The largest cluster as (label, size); the lowest label among equals.
    fn largest(&self) -> (u32, u32) {
        self.0.largest()
    }
    /// How the largest cluster wraps: (x, y, rank).
    fn largest_wrapping(&self) -> (bool, bool, u8) {
        let w = self.0.largest_wrapping();
        (w.x, w.y, w.rank)
    }
    /// Whether any cluster wraps the box.
    fn percolates(&self) -> bool {
        self.0.percolates()
    }
    fn __repr__(&self) -> String {
        format!(
            "<Clusters: {} clusters, {} bonds, largest {}>",
            self.0.count(),
            self.0.bonds,
            self.0.largest().1
        )
    }
}

/// Clusters of ``source`` (a Simulation, or positions with ``box`` and
/// ``diameters``) for bonds with a surface gap below ``gap`` diameters.
#[pyfunction]
#[pyo3(signature = (source, gap=o::DEFAULT_GAP, *, r#box=None, diameters=None))]
fn clusters(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    gap: f64,
    r#box: Option<(f64, f64)>,
    diameters: Option<&Bound<'_, PyAny>>,
) -> PyResult<Clusters> {
    let c = Config::extract(source, r#box, diameters)?;
    measure(py, &c, |d| o::clusters(d, gap)).map(Clusters)
}

// ---- neighbourhood -------------------------------------------------------------

/// Nearest-neighbourhood counts for one alpha (the paper's Section 4): for each
/// disk, the centres within R = alpha sigma (plus itself when "counted").
#[pyclass(module = "granular.observe", frozen)]
pub struct Neighbourhood(o::Neighbourhood);

#[pymethods]
impl Neighbourhood {
    /// alpha, the box radius in diameters.
    #[getter]
    fn alpha(&self) -> f64 {
        self.0.alpha
    }
    /// "counted" or "not_counted".
    #[getter]
    fn central(&self) -> &'static str {
        match self.0.central {
            o::CentralDisk::Counted => "counted",
            o::CentralDisk::NotCounted => "not_counted",
        }
    }
    /// The count of each disk's box (uint32, shape (N,)).
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.counts.clone())
    }
    /// Entry k: the number of boxes holding k disks (uint64; Fig. 3, upper panel).
    fn histogram<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.histogram())
    }
    /// A count as the reduced density k / (pi alpha^2).
    fn density(&self, count: u32) -> f64 {
        self.0.density(count)
    }
    /// (densities, boxes): the histogram against rho* (Fig. 3, lower panel).
    fn density_histogram<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (d, h): (Vec<f64>, Vec<u64>) = self.0.density_histogram().into_iter().unzip();
        Ok((vec_out(py, d)?, vec_out(py, h)?))
    }
    /// Mean count per box.
    fn mean_count(&self) -> f64 {
        self.0.mean_count()
    }
    /// Mean density per box.
    fn mean_density(&self) -> f64 {
        self.0.mean_density()
    }
    /// Variance of the count per box.
    fn count_variance(&self) -> f64 {
        self.0.count_variance()
    }
    fn __repr__(&self) -> String {
        format!(
            "<Neighbourhood: alpha = {:?}, {} boxes, mean count {:?}>",
            self.0.alpha,
            self.0.counts.len(),
            self.0.mean_count()
        )
    }
}

/// Neighbourhood counts within R = ``alpha`` sigma; ``central`` is "counted"
/// (the paper's convention) or "not_counted".
#[pyfunction]
#[pyo3(signature = (source, alpha, *, central="counted", r#box=None, diameters=None))]
fn neighbourhood(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    alpha: f64,
    central: &str,
    r#box: Option<(f64, f64)>,
    diameters: Option<&Bound<'_, PyAny>>,
) -> PyResult<Neighbourhood> {
    let central = match central {
        "counted" => o::CentralDisk::Counted,
        "not_counted" => o::CentralDisk::NotCounted,
        _ => {
            return Err(PyValueError::new_err(format!(
                "central {central:?} is invalid: allowed \"counted\" or \"not_counted\""
            )))
        }
    };
    let c = Config::extract(source, r#box, diameters)?;
    measure(py, &c, |d| o::neighbourhood(d, alpha, central)).map(Neighbourhood)
}

// ---- anti-percolation ----------------------------------------------------------

/// Exact P(sigma_B), the chance that a bullet of diameter ``sigma_b`` hits no
/// disk: a float for a float, a float64 array for an array of sizes.
#[pyfunction]
#[pyo3(signature = (source, sigma_b, *, r#box=None, diameters=None))]
fn anti_percolation<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
    sigma_b: &Bound<'py, PyAny>,
    r#box: Option<(f64, f64)>,
    diameters: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let sizes = PerDiskValue::extract(sigma_b, "sigma_b")?;
    let c = Config::extract(source, r#box, diameters)?;
    match sizes {
        PerDiskValue::All(s) => Ok(measure(py, &c, |d| o::anti_percolation(d, s))?
            .into_pyobject(py)?
            .into_any()),
        PerDiskValue::Each(s) => {
            let p = measure(py, &c, |d| o::anti_percolation_curve(d, &s))?;
            vec_out(py, p)
        }
    }
}

/// Monte Carlo estimates of P(sigma_B), one per bullet size, as arrays.
#[pyclass(module = "granular.observe", frozen, get_all)]
pub struct McEstimates {
    /// Bullet diameters (float64).
    pub sigma_b: Py<PyAny>,
    /// Bullets that passed, per size (uint64).
    pub passed: Py<PyAny>,
    /// Bullets thrown per size.
    pub bullets: u64,
    /// The estimates passed / bullets (float64).
    pub p: Py<PyAny>,
    /// Their binomial standard errors (float64).
    pub std_error: Py<PyAny>,
}

/// The paper's Monte Carlo P(sigma_B): ``bullets`` uniform points from the
/// seeded stream ``seed``, the same for every size in ``sigma_b`` (an array).
#[pyfunction]
#[pyo3(signature = (source, sigma_b, *, bullets=o::PAPER_BULLETS as i128, seed=0, r#box=None, diameters=None))]
fn anti_percolation_mc(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    sigma_b: &Bound<'_, PyAny>,
    bullets: i128,
    seed: u64,
    r#box: Option<(f64, f64)>,
    diameters: Option<&Bound<'_, PyAny>>,
) -> PyResult<McEstimates> {
    let sizes = arrays::values(sigma_b, "sigma_b")?;
    let mc = o::MonteCarlo {
        bullets: count(bullets, "bullets")?,
        seed,
    };
    let c = Config::extract(source, r#box, diameters)?;
    let e = measure(py, &c, |d| o::anti_percolation_mc(d, &sizes, mc))?;
    Ok(McEstimates {
        sigma_b: vec_out(py, e.iter().map(|x| x.sigma_b).collect())?.unbind(),
        passed: vec_out(py, e.iter().map(|x| x.passed).collect())?.unbind(),
        bullets: mc.bullets as u64,
        p: vec_out(py, e.iter().map(|x| x.p).collect())?.unbind(),
        std_error: vec_out(py, e.iter().map(|x| x.std_error).collect())?.unbind(),
    })
}

/// How many of ``bullets`` (points in the box, shape (M, 2)) pass each size
/// in ``sigma_b`` (uint64 array).
#[pyfunction]
#[pyo3(signature = (source, sigma_b, bullets, *, r#box=None, diameters=None))]
fn count_passing<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
    sigma_b: &Bound<'py, PyAny>,
    bullets: &Bound<'py, PyAny>,
    r#box: Option<(f64, f64)>,
    diameters: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let sizes = arrays::values(sigma_b, "sigma_b")?;
    let points = arrays::points(bullets, "bullets")?;
    let c = Config::extract(source, r#box, diameters)?;
    vec_out(
        py,
        measure(py, &c, |d| o::count_passing(d, &sizes, &points))?,
    )
}

/// The fraction of the periodic box not covered by disks of ``radii`` (a float
/// or an array of shape (N,)) around ``centres`` (shape (N, 2)), exact.
#[pyfunction]
fn uncovered_fraction(
    py: Python<'_>,
    centres: &Bound<'_, PyAny>,
    r#box: (f64, f64),
    radii: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    let c = arrays::points(centres, "centres")?;
    let r = PerDiskValue::extract(radii, "radii")?;
    py.detach(|| o::uncovered_fraction(&c, [r#box.0, r#box.1], r.as_per_disk()))
        .map_err(errors::observe)
}

/// The paper's bullet diameters 0.2 sigma ... 8 sigma (40 sizes).
#[pyfunction]
fn paper_bullet_sizes(py: Python<'_>, sigma: f64) -> PyResult<Bound<'_, PyAny>> {
    vec_out(py, o::paper_bullet_sizes(sigma).map_err(errors::observe)?)
}

/// ``count`` uniform points in the box from the seeded stream (the Monte Carlo
/// bullets), shape (count, 2).
#[pyfunction]
fn uniform_points(
    py: Python<'_>,
    r#box: (f64, f64),
    count: i128,
    seed: u64,
) -> PyResult<Bound<'_, PyAny>> {
    let n = self::count(count, "count")?;
    let p = py
        .detach(|| o::uniform_points([r#box.0, r#box.1], n, seed))
        .map_err(errors::observe)?;
    points_out(py, p)
}

// ---- structure -----------------------------------------------------------------

/// g(r) accumulated over configurations: ``add`` more, ``merge`` another.
#[pyclass(module = "granular.observe")]
pub struct RadialDistribution(o::RadialDistribution);

#[pymethods]
impl RadialDistribution {
    /// An empty accumulator of ``bins`` equal bins over [r_min, r_max).
    #[new]
    fn new(r_min: f64, r_max: f64, bins: i128) -> PyResult<Self> {
        o::RadialDistribution::new(r_min, r_max, count(bins, "bins")?)
            .map(RadialDistribution)
            .map_err(errors::observe)
    }
    /// Adds the pairs of one configuration.
    #[pyo3(signature = (source, *, r#box=None, diameters=None))]
    fn add(
        &mut self,
        py: Python<'_>,
        source: &Bound<'_, PyAny>,
        r#box: Option<(f64, f64)>,
        diameters: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let c = Config::extract(source, r#box, diameters)?;
        let g = &mut self.0;
        measure(py, &c, |d| g.add(d))
    }
    /// Pools another accumulator with the same bins into this one.
    fn merge(&mut self, other: PyRef<'_, RadialDistribution>) -> PyResult<()> {
        self.0.merge(&other.0).map_err(errors::observe)
    }
    /// Lower edge of the first bin.
    #[getter]
    fn r_min(&self) -> f64 {
        self.0.r_min
    }
    /// Upper edge of the last bin.
    #[getter]
    fn r_max(&self) -> f64 {
        self.0.r_max
    }
    /// Number of bins.
    #[getter]
    fn bins(&self) -> usize {
        self.0.bins()
    }
    /// Bin width.
    #[getter]
    fn width(&self) -> f64 {
        self.0.width()
    }
    /// Configurations added.
    #[getter]
    fn snapshots(&self) -> u64 {
        self.0.snapshots
    }
    /// Lower bin edges (float64, shape (bins,)).
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, (0..self.0.bins()).map(|k| self.0.edge(k)).collect())
    }
    /// Bin centres (float64).
    #[getter]
    fn centres<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.centres())
    }
    /// Unordered pairs per bin (uint64).
    #[getter]
    fn pair_counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.pair_counts.clone())
    }
    /// g(r) per bin (float64).
    fn g<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.g())
    }
    /// The contact value g(sigma+): a quadratic fit over the bins whose centres
    /// lie in [r_contact, r_contact + fit_width], at r_contact.
    fn contact_value(&self, r_contact: f64, fit_width: f64) -> PyResult<f64> {
        self.0
            .contact_value(r_contact, fit_width)
            .map_err(errors::observe)
    }
}

/// g(r) of one configuration over ``bins`` bins on [r_min, r_max).
#[pyfunction]
#[pyo3(signature = (source, r_min, r_max, bins, *, r#box=None, diameters=None))]
fn radial_distribution(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    r_min: f64,
    r_max: f64,
    bins: i128,
    r#box: Option<(f64, f64)>,
    diameters: Option<&Bound<'_, PyAny>>,
) -> PyResult<RadialDistribution> {
    let bins = count(bins, "bins")?;
    let c = Config::extract(source, r#box, diameters)?;
    measure(py, &c, |d| o::radial_distribution(d, r_min, r_max, bins)).map(RadialDistribution)
}

/// S(k) at the wave vectors of the box's reciprocal lattice with 0 < |k| <=
/// k_max, one of each +-k pair, sorted by |k|: ``n`` (int32, (K, 2)), ``k``
/// (float64, (K, 2)), ``k_abs`` and ``s`` (float64, (K,)).
#[pyclass(module = "granular.observe", frozen)]
pub struct StructureFactor(Vec<o::SkPoint>);

#[pymethods]
impl StructureFactor {
    /// Reciprocal-lattice indices (n_x, n_y).
    #[getter]
    fn n<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<i32> = self.0.iter().flat_map(|p| p.n).collect();
        let a = numpy::PyArray1::from_vec(py, flat);
        let a = numpy::prelude::PyArrayMethods::reshape(&a, [self.0.len(), 2])?.into_any();
        a.call_method1("setflags", (false,))?;
        Ok(a)
    }
    /// Wave vectors k = 2 pi (n_x / Lx, n_y / Ly).
    #[getter]
    fn k<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        points_out(py, self.0.iter().map(|p| p.k).collect())
    }
    /// |k|.
    #[getter]
    fn k_abs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.iter().map(|p| p.k_abs).collect())
    }
    /// S(k).
    #[getter]
    fn s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.iter().map(|p| p.s).collect())
    }
    fn __len__(&self) -> usize {
        self.0.len()
    }
    /// S averaged over shells of |k| of width ``bin_width``: (mean |k|, mean S,
    /// wave vectors) per non-empty shell, as three arrays.
    #[allow(clippy::type_complexity)]
    fn radial_average<'py>(
        &self,
        py: Python<'py>,
        bin_width: f64,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let r = o::radial_average(&self.0, bin_width).map_err(errors::observe)?;
        Ok((
            vec_out(py, r.iter().map(|x| x.0).collect())?,
            vec_out(py, r.iter().map(|x| x.1).collect())?,
            vec_out(py, r.iter().map(|x| x.2 as u64).collect())?,
        ))
    }
}

/// The static structure factor up to ``k_max``.
#[pyfunction]
#[pyo3(signature = (source, k_max, *, r#box=None, diameters=None))]
fn structure_factor(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    k_max: f64,
    r#box: Option<(f64, f64)>,
    diameters: Option<&Bound<'_, PyAny>>,
) -> PyResult<StructureFactor> {
    let c = Config::extract(source, r#box, diameters)?;
    measure(py, &c, |d| o::structure_factor(d, k_max)).map(StructureFactor)
}

// ---- velocities ----------------------------------------------------------------

/// The excess kurtosis a2 = <c^4> / (2 <c^2>^2) - 1 of the peculiar velocities
/// of ``source`` (a Simulation or a velocities array of shape (N, 2)), relative
/// to the mean velocity (a sheared simulation's shear flow included: see
/// ``peculiar``).
#[pyfunction]
fn a2(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<f64> {
    let v = velocities(source)?;
    py.detach(|| o::a2(&v)).map_err(errors::observe)
}

/// A histogram: ``counts`` per bin (uint64), ``below`` and ``above`` the range,
/// ``lo``, ``width``, ``centres`` and the normalised ``density()``.
#[pyclass(module = "granular.observe", frozen)]
pub struct Histogram(o::Histogram);

#[pymethods]
impl Histogram {
    /// Lower edge.
    #[getter]
    fn lo(&self) -> f64 {
        self.0.lo
    }
    /// Bin width.
    #[getter]
    fn width(&self) -> f64 {
        self.0.width
    }
    /// Samples per bin (uint64).
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.counts.clone())
    }
    /// Samples below the range.
    #[getter]
    fn below(&self) -> u64 {
        self.0.below
    }
    /// Samples at or above the range's end.
    #[getter]
    fn above(&self) -> u64 {
        self.0.above
    }
    /// All samples.
    #[getter]
    fn total(&self) -> u64 {
        self.0.total()
    }
    /// Bin centres (float64).
    #[getter]
    fn centres<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(
            py,
            (0..self.0.counts.len()).map(|k| self.0.centre(k)).collect(),
        )
    }
    /// The probability density per bin (float64).
    fn density<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        vec_out(py, self.0.density())
    }
}

/// Histogram of the peculiar speeds over [0, v_max).
#[pyfunction]
fn speed_distribution(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    v_max: f64,
    bins: i128,
) -> PyResult<Histogram> {
    let bins = count(bins, "bins")?;
    let v = velocities(source)?;
    py.detach(|| o::speed_distribution(&v, v_max, bins))
        .map(Histogram)
        .map_err(errors::observe)
}

/// Histogram of both peculiar velocity components over [-v_max, v_max).
#[pyfunction]
fn component_distribution(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    v_max: f64,
    bins: i128,
) -> PyResult<Histogram> {
    let bins = count(bins, "bins")?;
    let v = velocities(source)?;
    py.detach(|| o::component_distribution(&v, v_max, bins))
        .map(Histogram)
        .map_err(errors::observe)
}

/// The 2D Maxwell speed density (m v / kT) exp(-m v^2 / (2 kT)).
#[pyfunction]
fn maxwell_speed_density(v: f64, kt: f64, mass: f64) -> PyResult<f64> {
    o::maxwell_speed_density(v, kt, mass).map_err(errors::observe)
}

/// Granular temperature kT in the centre-of-mass frame: of a Simulation, or
/// of a velocities array with ``masses`` (a float or an array of shape (N,)).
/// A sheared simulation's shear flow counts: ``peculiar(sim).kt`` is relative
/// to it.
#[pyfunction]
#[pyo3(signature = (source, masses=None))]
fn temperature(source: &Bound<'_, PyAny>, masses: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
    if let Ok(sim) = source.cast::<Simulation>() {
        if masses.is_some() {
            return Err(PyTypeError::new_err(
                "masses come from the simulation: pass them only with a velocities array",
            ));
        }
        return o::sim::temperature(&sim.try_borrow()?.inner).map_err(errors::observe);
    }
    let Some(m) = masses else {
        return Err(PyTypeError::new_err(
            "a velocities array needs masses= (a float, or an array of shape (N,))",
        ));
    };
    let v = arrays::points(source, "velocities")?;
    let m = PerDiskValue::extract(m, "masses")?;
    o::granular_temperature(&v, m.as_per_disk()).map_err(errors::observe)
}

/// The peculiar motion of a configuration, relative to a uniform shear flow
/// u = (shear_rate (y - Ly/2) + u0, v0) (shear_rate 0 for a gas at rest or
/// drifting): ``kinetic_stress`` the sum of m c (x) c over the disks as (xx, xy,
/// yy), ``kt`` = sum m |c|^2 / (2 (N - 1)), ``mean_flow`` the fitted offsets
/// (u0, v0), the mass-weighted means.
#[pyclass(module = "granular.observe", frozen, get_all)]
pub struct Peculiar {
    /// The sum of m c (x) c: (xx, xy, yy).
    pub kinetic_stress: (f64, f64, f64),
    /// The temperature of the peculiar motion.
    pub kt: f64,
    /// The flow's fitted offsets (u0, v0).
    pub mean_flow: (f64, f64),
}

impl From<o::Peculiar> for Peculiar {
    fn from(p: o::Peculiar) -> Peculiar {
        let s = p.kinetic_stress;
        Peculiar {
            kinetic_stress: (s[0], s[1], s[2]),
            kt: p.kt,
            mean_flow: (p.mean_flow[0], p.mean_flow[1]),
        }
    }
}

#[pymethods]
impl Peculiar {
    fn __repr__(&self) -> String {
        format!(
            "Peculiar(kinetic_stress={:?}, kt={:?}, mean_flow={:?})",
            self.kinetic_stress, self.kt, self.mean_flow
        )
    }
}

/// The peculiar velocities' stress and temperature. Of a Simulation, relative
/// to its own shear flow (none without Lees-Edwards shear): ``peculiar(sim)``.
/// Of arrays: ``peculiar(positions, velocities, masses, shear_rate=, ly=)`` with
/// positions and velocities of shape (N, 2), masses a float or an array of shape
/// (N,), the flow's rate (0 by default) and the box height ``ly``.
#[pyfunction]
#[pyo3(signature = (source, velocities=None, masses=None, *, shear_rate=None, ly=None))]
fn peculiar(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    velocities: Option<&Bound<'_, PyAny>>,
    masses: Option<&Bound<'_, PyAny>>,
    shear_rate: Option<f64>,
    ly: Option<f64>,
) -> PyResult<Peculiar> {
    if let Ok(sim) = source.cast::<Simulation>() {
        if velocities.is_some() || masses.is_some() || shear_rate.is_some() || ly.is_some() {
            return Err(PyTypeError::new_err(
                "velocities, masses, shear_rate and ly come from the simulation: pass them only with a positions array",
            ));
        }
        let sim = sim.try_borrow()?;
        let inner = &sim.inner;
        return py
            .detach(|| o::sim::peculiar(inner))
            .map(Peculiar::from)
            .map_err(errors::observe);
    }
    let (Some(v), Some(m), Some(ly)) = (velocities, masses, ly) else {
        return Err(PyTypeError::new_err(
            "a positions array needs velocities, masses (a float, or an array of shape (N,)) and ly=",
        ));
    };
    let p = arrays::points(source, "positions")?;
    let v = arrays::points(v, "velocities")?;
    let m = match PerDiskValue::extract(m, "masses")? {
        PerDiskValue::All(x) => vec![x; p.len()],
        PerDiskValue::Each(e) => e,
    };
    let rate = shear_rate.unwrap_or(0.0);
    py.detach(|| o::peculiar(&p, &v, &m, rate, ly))
        .map(Peculiar::from)
        .map_err(errors::observe)
}

// ---- time series ---------------------------------------------------------------

/// The scalar state at one instant: take ``Sample.of(sim)`` at both ends of a
/// window for ``collision_rate`` and ``virial_pressure``, or fill one from
/// another code.
#[pyclass(module = "granular.observe", frozen, get_all)]
#[derive(Clone)]
pub struct Sample {
    /// Time t.
    pub time: f64,
    /// Collisions since time zero.
    pub collisions: u64,
    /// Collision virial since time zero.
    pub virial: f64,
    /// Kinetic energy.
    pub kinetic_energy: f64,
    /// Total momentum (Px, Py).
    pub momentum: (f64, f64),
    /// Total mass.
    pub total_mass: f64,
    /// Number of disks.
    pub n: usize,
    /// Box sides.
    pub r#box: (f64, f64),
}

impl Sample {
    fn rust(&self) -> o::Sample {
        o::Sample {
            time: self.time,
            collisions: self.collisions,
            virial: self.virial,
            kinetic_energy: self.kinetic_energy,
            momentum: [self.momentum.0, self.momentum.1],
            total_mass: self.total_mass,
            n: self.n,
            box_size: [self.r#box.0, self.r#box.1],
        }
    }
}

#[pymethods]
impl Sample {
    #[new]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (time, collisions, virial, kinetic_energy, momentum, total_mass, n, r#box))]
    fn new(
        time: f64,
        collisions: i128,
        virial: f64,
        kinetic_energy: f64,
        momentum: (f64, f64),
        total_mass: f64,
        n: i128,
        r#box: (f64, f64),
    ) -> PyResult<Self> {
        Ok(Sample {
            time,
            collisions: arrays::count(collisions, "collisions")?,
            virial,
            kinetic_energy,
            momentum,
            total_mass,
            n: count(n, "n")?,
            r#box,
        })
    }
    /// The simulation's scalars now.
    #[staticmethod]
    fn of(sim: PyRef<'_, Simulation>) -> PyResult<Sample> {
        let s = o::Sample::try_of(&sim.inner).map_err(errors::observe)?;
        Ok(Sample {
            time: s.time,
            collisions: s.collisions,
            virial: s.virial,
            kinetic_energy: s.kinetic_energy,
            momentum: (s.momentum[0], s.momentum[1]),
            total_mass: s.total_mass,
            n: s.n,
            r#box: (s.box_size[0], s.box_size[1]),
        })
    }
    /// kT = (E_kin - |P|^2 / (2M)) / (N - 1).
    fn temperature(&self) -> PyResult<f64> {
        self.rust().temperature().map_err(errors::observe)
    }
    /// Kinetic energy per particle.
    fn energy_per_particle(&self) -> f64 {
        self.rust().energy_per_particle()
    }
    /// Collisions per particle 2 N_col / N.
    fn collisions_per_particle(&self) -> f64 {
        self.rust().collisions_per_particle()
    }
    fn __repr__(&self) -> String {
        format!(
            "Sample(time={:?}, collisions={}, virial={:?}, kinetic_energy={:?}, momentum={:?}, total_mass={:?}, n={}, box={:?})",
            self.time, self.collisions, self.virial, self.kinetic_energy, self.momentum,
            self.total_mass, self.n, self.r#box
        )
    }
}

/// Collisions per unit time over the window from ``a`` to ``b`` (Samples).
#[pyfunction]
fn collision_rate(a: &Sample, b: &Sample) -> PyResult<f64> {
    o::collision_rate(&a.rust(), &b.rust()).map_err(errors::observe)
}

/// Collisions per particle per unit time, 2 dN_col / (N dt), over the window.
#[pyfunction]
fn collision_frequency(a: &Sample, b: &Sample) -> PyResult<f64> {
    o::collision_frequency(&a.rust(), &b.rust()).map_err(errors::observe)
}

/// The virial pressure over a window: ``pressure`` P, ``kt`` (the mean of the
/// endpoints' kT) and ``z`` = P A / (N kT).
#[pyclass(module = "granular.observe", frozen, get_all)]
pub struct Pressure {
    /// P = (N kT + dSigma / (2 dt)) / A.
    pub pressure: f64,
    /// The kinetic part's temperature.
    pub kt: f64,
    /// Compressibility factor Z.
    pub z: f64,
}

#[pymethods]
impl Pressure {
    fn __repr__(&self) -> String {
        format!(
            "Pressure(pressure={:?}, kt={:?}, z={:?})",
            self.pressure, self.kt, self.z
        )
    }
}

/// The virial pressure over the window from Sample ``a`` to Sample ``b``.
#[pyfunction]
fn virial_pressure(a: &Sample, b: &Sample) -> PyResult<Pressure> {
    let p = o::virial_pressure(&a.rust(), &b.rust()).map_err(errors::observe)?;
    Ok(Pressure {
        pressure: p.pressure,
        kt: p.kt,
        z: p.z,
    })
}

/// The paper's dimensionless time tau (Eqs. 14-15). Of a Simulation:
/// ``tau(sim, convention="initial_energy")`` ("current_energy" takes the kinetic
/// energy now). Of plain numbers: ``tau(time, sigma=, energy_per_particle=, mass=)``.
#[pyfunction]
#[pyo3(signature = (source, *, convention="initial_energy", sigma=None, energy_per_particle=None, mass=None))]
fn tau(
    source: &Bound<'_, PyAny>,
    convention: &str,
    sigma: Option<f64>,
    energy_per_particle: Option<f64>,
    mass: Option<f64>,
) -> PyResult<f64> {
    if let Ok(sim) = source.cast::<Simulation>() {
        if sigma.is_some() || energy_per_particle.is_some() || mass.is_some() {
            return Err(PyTypeError::new_err(
                "sigma, energy_per_particle and mass come from the simulation",
            ));
        }
        let c = match convention {
            "initial_energy" => o::TauConvention::InitialEnergy,
            "current_energy" => o::TauConvention::CurrentEnergy,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "convention {convention:?} is invalid: allowed \"initial_energy\" or \"current_energy\""
                )))
            }
        };
        return o::sim::tau(&sim.try_borrow()?.inner, c).map_err(errors::observe);
    }
    let (Some(s), Some(e), Some(m)) = (sigma, energy_per_particle, mass) else {
        return Err(PyTypeError::new_err(
            "tau of a time needs sigma=, energy_per_particle= and mass=",
        ));
    };
    o::tau(source.extract::<f64>()?, s, e, m).map_err(errors::observe)
}

/// Collisions per particle 2 N_col / N: of a Simulation, or of ``collisions``
/// and ``n``.
#[pyfunction]
#[pyo3(signature = (source, n=None))]
fn collisions_per_particle(source: &Bound<'_, PyAny>, n: Option<i128>) -> PyResult<f64> {
    if let Ok(sim) = source.cast::<Simulation>() {
        return Ok(o::sim::collisions_per_particle(&sim.try_borrow()?.inner));
    }
    let Some(n) = n else {
        return Err(PyTypeError::new_err(
            "collisions_per_particle of a count needs n=",
        ));
    };
    let c = arrays::count(source.extract::<i128>()?, "collisions")?;
    Ok(o::collisions_per_particle(c, count(n, "n")?))
}

// ---- plain geometry ------------------------------------------------------------

/// A coordinate difference reduced to its nearest periodic image.
#[pyfunction]
fn minimum_image(d: f64, side: f64) -> PyResult<f64> {
    o::minimum_image(d, side).map_err(errors::observe)
}

/// A copy of ``positions`` (shape (N, 2)) wrapped into [0, Lx) x [0, Ly).
#[pyfunction]
fn wrap_into_box<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    r#box: (f64, f64),
) -> PyResult<Bound<'py, PyAny>> {
    let mut p = arrays::points(positions, "positions")?;
    o::wrap_into_box(&mut p, [r#box.0, r#box.1]).map_err(errors::observe)?;
    points_out(py, p)
}

/// The most items (bins, bullets, wave vectors) one request may ask for with
/// n disks: max(n, 2^20).
#[pyfunction]
fn item_limit(n: usize) -> usize {
    o::item_limit(n)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Clusters>()?;
    m.add_class::<Neighbourhood>()?;
    m.add_class::<McEstimates>()?;
    m.add_class::<RadialDistribution>()?;
    m.add_class::<StructureFactor>()?;
    m.add_class::<Histogram>()?;
    m.add_class::<Sample>()?;
    m.add_class::<Pressure>()?;
    m.add_class::<Peculiar>()?;
    m.add_function(wrap_pyfunction!(clusters, m)?)?;
    m.add_function(wrap_pyfunction!(neighbourhood, m)?)?;
    m.add_function(wrap_pyfunction!(anti_percolation, m)?)?;
    m.add_function(wrap_pyfunction!(anti_percolation_mc, m)?)?;
    m.add_function(wrap_pyfunction!(count_passing, m)?)?;
    m.add_function(wrap_pyfunction!(uncovered_fraction, m)?)?;
    m.add_function(wrap_pyfunction!(paper_bullet_sizes, m)?)?;
    m.add_function(wrap_pyfunction!(uniform_points, m)?)?;
    m.add_function(wrap_pyfunction!(radial_distribution, m)?)?;
    m.add_function(wrap_pyfunction!(structure_factor, m)?)?;
    m.add_function(wrap_pyfunction!(a2, m)?)?;
    m.add_function(wrap_pyfunction!(speed_distribution, m)?)?;
    m.add_function(wrap_pyfunction!(component_distribution, m)?)?;
    m.add_function(wrap_pyfunction!(maxwell_speed_density, m)?)?;
    m.add_function(wrap_pyfunction!(temperature, m)?)?;
    m.add_function(wrap_pyfunction!(peculiar, m)?)?;
    m.add_function(wrap_pyfunction!(collision_rate, m)?)?;
    m.add_function(wrap_pyfunction!(collision_frequency, m)?)?;
    m.add_function(wrap_pyfunction!(virial_pressure, m)?)?;
    m.add_function(wrap_pyfunction!(tau, m)?)?;
    m.add_function(wrap_pyfunction!(collisions_per_particle, m)?)?;
    m.add_function(wrap_pyfunction!(minimum_image, m)?)?;
    m.add_function(wrap_pyfunction!(wrap_into_box, m)?)?;
    m.add_function(wrap_pyfunction!(item_limit, m)?)?;
    m.add("DEFAULT_GAP", o::DEFAULT_GAP)?;
    m.add("PAPER_BULLETS", o::PAPER_BULLETS)?;
    m.add("MAX_BINS", o::MAX_BINS)?;
    m.add("MAX_MOMENT_ORDER", o::MAX_MOMENT_ORDER)?;
    m.add("MAX_WAVE_VECTORS", o::MAX_WAVE_VECTORS)?;
    Ok(())
}
