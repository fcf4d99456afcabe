//! The tests' bidisperse mixture, one home for the suite and for the golden scenes
//! (`golden_scenes.rs`, which programs outside the suite include).

/// A 1:1 mixture of diameters σ and 1.4σ with masses proportional to the area, as
/// per-disk sizes for a lattice scene.
#[allow(dead_code)]
pub fn bidisperse(n: usize, sigma: f64) -> granular::Sizes {
    let diameters: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { sigma } else { 1.4 * sigma })
        .collect();
    let masses = diameters
        .iter()
        .map(|d| (d / sigma) * (d / sigma))
        .collect();
    granular::Sizes::PerDisk { diameters, masses }
}
