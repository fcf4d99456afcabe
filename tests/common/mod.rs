//! Helpers shared by the integration tests.

use granular::Simulation;

/// Minimum-image displacement in a periodic box of side `l`.
pub fn min_image(d: f64, l: f64) -> f64 {
    d - l * (d / l).round()
}

/// Smallest centre distance over contact distance, by brute force over all pairs.
pub fn closest_pair_ratio(s: &Simulation) -> f64 {
    let p = s.positions();
    let d = s.diameters();
    let [lx, ly] = s.box_size();
    let mut worst = f64::INFINITY;
    for i in 0..p.len() {
        for j in 0..i {
            let dx = min_image(p[i][0] - p[j][0], lx);
            let dy = min_image(p[i][1] - p[j][1], ly);
            worst = worst.min((dx * dx + dy * dy).sqrt() / (0.5 * (d[i] + d[j])));
        }
    }
    worst
}
