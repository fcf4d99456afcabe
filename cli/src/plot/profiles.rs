//! profiles.png: the time-averaged density and temperature along y, height on
//! the vertical axis as in the pictures, and with shear (Lees–Edwards or sliding
//! walls) the flow profile.

use super::chart::{render, Axis, Legend, Panel, Series, Style};
use crate::plan::Plan;
use crate::profiles::ProfileResult;
use std::path::{Path, PathBuf};

pub fn write(plan: &Plan, p: &ProfileResult, dir: &Path) -> Result<PathBuf, String> {
    let height = |y: f64| y / p.sigma;
    let window = format!(
        "{} configurations, N_col = {}–{}",
        p.samples,
        super::chart::tick(p.first as f64),
        super::chart::tick(p.last as f64)
    );
    let mut panels = Vec::new();
    let mut density = Panel::new(
        format!("density along y ({window})"),
        "reduced density ρ* = n σ²",
        "height y / σ",
    );
    density.series.push(
        Series::new(
            "",
            p.slabs.iter().map(|s| (s.rho, height(s.y))).collect(),
            Style::LineMarkers,
            0,
        )
        .width(2),
    );
    density.legend = Legend::Hidden;
    // From zero: a flat profile reads as flat, not as magnified noise.
    let top = p.slabs.iter().map(|s| s.rho).fold(0.0, f64::max);
    if top > 0.0 {
        density.x_range = Some((0.0, 1.05 * top));
    }
    panels.push(density);
    let mut kt = Panel::new(
        "temperature of the peculiar motion",
        "kT in slabs (each about its mean flow)",
        "height y / σ",
    );
    kt.series.push(Series::new(
        "",
        p.slabs
            .iter()
            .filter_map(|s| s.kt.map(|t| (t, height(s.y))))
            .collect(),
        Style::LineMarkers,
        3,
    ));
    kt.legend = Legend::Hidden;
    // A hot floor under a cold layer spans decades: read them on a log axis.
    let (lo, hi) = p
        .slabs
        .iter()
        .filter_map(|s| s.kt)
        .filter(|&t| t > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), t| {
            (lo.min(t), hi.max(t))
        });
    if hi > 20.0 * lo {
        kt.x_axis = Axis::Log;
        kt.x_label = "kT in slabs (each about its mean flow), log scale".into();
    } else if hi > 0.0 {
        kt.x_range = Some((0.0, 1.05 * hi));
    }
    panels.push(kt);
    // The flow: Lees–Edwards profiles are stored relative to the imposed line,
    // sliding walls' in the walls' frame; the reference line joins the edges' speeds.
    let ly = plan.box_size[1];
    let rate = plan.scene.shear_rate;
    let flow = if rate != 0.0 {
        Some((
            rate,
            (-0.5 * rate * ly, 0.5 * rate * ly),
            "imposed shear flow",
        ))
    } else {
        crate::boundary::sliding(&plan.scene.walls)
            .map(|speeds| (0.0, speeds, "walls' speeds, joined"))
    };
    if let Some((rate, (lower, upper), label)) = flow {
        let mut panel = Panel::new("flow profile", "mean x velocity u_x", "height y / σ");
        panel.series.push(Series::new(
            "measured",
            p.slabs
                .iter()
                .filter_map(|s| {
                    s.flow
                        .map(|f| (f[0] + rate * (s.y - 0.5 * ly), height(s.y)))
                })
                .collect(),
            Style::LineMarkers,
            0,
        ));
        panel.series.push(Series::new(
            label,
            vec![(lower, 0.0), (upper, height(ly))],
            Style::Dashed,
            7,
        ));
        panel.legend = Legend::UpperLeft;
        panels.push(panel);
    }
    // Every panel spans the box's height, so their rows line up.
    for panel in &mut panels {
        panel.y_range = Some((0.0, height(plan.box_size[1])));
    }
    let path = dir.join("profiles.png");
    let cols = panels.len();
    render(&path, &panels, cols, 800, 760)?;
    Ok(path)
}
