//! What a study measured, kept in memory until the tables, figures and the final
//! report are written.

use crate::analysis::{SampleResult, Scalars};
use crate::profiles::ProfileResult;
use crate::sampling::End;
use granular::CollapseInfo;

/// One time-series row.
#[derive(Clone, Debug)]
pub struct SeriesRow {
    pub at: Scalars,
    /// dN_col/dt over the window since the previous row.
    pub rate: Option<f64>,
    /// (M_1, M_2, M_3, largest cluster), when clusters are asked for.
    pub clusters: Option<([f64; 3], u32)>,
}

/// One point of a Fig. 1 curve.
#[derive(Clone, Copy, Debug)]
pub struct CurvePoint {
    pub at: Scalars,
    pub rate: Option<f64>,
}

/// One r_M run of Fig. 1.
#[derive(Clone, Debug)]
pub struct Curve {
    pub r_m: f64,
    /// The TC model duration of this run (0 = off).
    pub tc: f64,
    pub points: Vec<CurvePoint>,
    pub end: End,
    /// The inelastic-collapse report that stopped the run, with the collision count.
    pub collapse: Option<(CollapseInfo, u64)>,
}

#[derive(Clone, Debug)]
pub struct Results {
    /// The thermalised start (N_col = 0), analysed when anything is sampled.
    pub start: Option<SampleResult>,
    pub samples: Vec<SampleResult>,
    pub series: Vec<SeriesRow>,
    pub curves: Vec<Curve>,
    pub end: End,
    /// Sample points the run ended before.
    pub missed: Vec<String>,
    /// Profiles along y, when asked for and at least one configuration was reached.
    pub profiles: Option<ProfileResult>,
}
