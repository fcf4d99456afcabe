//! The paper's figures, regenerated from a study's results. Each function draws
//! one figure when its data was computed and returns the file it wrote.

use super::chart::{render, Axis, Legend, Panel, Series, Style, PALETTE};
use crate::analysis::{haff, SampleResult};
use crate::output::tables::reference_peak;
use crate::paper;
use crate::plan::Plan;
use crate::results::Results;
use plotters::style::{RGBColor, BLACK};
use std::path::{Path, PathBuf};

/// Legend text for a sample point in the paper's style (E, N_col, τ).
fn legend(s: &SampleResult) -> String {
    if s.at.collisions == 0 {
        "homogeneous start (N_col = 0)".into()
    } else {
        format!(
            "E = {:.3} %, N_col = {}, τ = {:.0}",
            100.0 * s.at.energy,
            super::chart::tick(s.at.collisions as f64),
            s.at.tau
        )
    }
}

fn samples(res: &Results) -> Vec<&SampleResult> {
    res.start.iter().chain(res.samples.iter()).collect()
}

/// Colour of the k-th sample (the start is black, like the paper's reference curves).
fn sample_colour(s: &SampleResult, k: usize) -> RGBColor {
    if s.at.collisions == 0 {
        BLACK
    } else {
        PALETTE[k % PALETTE.len()]
    }
}

pub fn write_all(plan: &Plan, res: &Results, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for f in [fig1, fig3, fig4, fig7_8, fig10, energy, clusters] {
        out.extend(f(plan, res, dir)?);
    }
    Ok(out)
}

/// The runs of one t_c family, and that family's name.
fn families<'a>(plan: &Plan, res: &'a Results) -> Vec<(String, Vec<&'a crate::results::Curve>)> {
    let Some(c) = &plan.curves else {
        return vec![];
    };
    c.tc.iter()
        .map(|&tc| {
            let name = if tc == 0.0 {
                "TC model off (the paper's model)".to_string()
            } else {
                format!("TC model, t_c = {}", super::chart::tick(tc))
            };
            (name, res.curves.iter().filter(|r| r.tc == tc).collect())
        })
        .collect()
}

fn fig1(plan: &Plan, res: &Results, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let Some(c) = &plan.curves else {
        return Ok(vec![]);
    };
    let mut panels = Vec::new();
    for (name, runs) in families(plan, res) {
        let mut p = Panel::new(
            format!("Fig. 1: collision number N_col(t), N = {}, {name}", plan.n),
            "t",
            "N_col",
        );
        p.x_range = Some((0.0, c.time));
        p.y_range = Some((0.0, c.collisions as f64 * 1.02));
        p.legend = Legend::UpperLeft;
        let mut collapses = Vec::new();
        for (k, curve) in runs.iter().enumerate() {
            let pts = curve
                .points
                .iter()
                .map(|q| (q.at.time, q.at.collisions as f64))
                .collect();
            let label = match (curve.r_m == 1.0, curve.collapse) {
                (true, _) => "r_M = 1 (elastic)".to_string(),
                (false, Some((f, _))) => format!(
                    "r_M = {}: inelastic collapse at t = {}",
                    curve.r_m,
                    super::chart::tick(f.time)
                ),
                (false, None) => format!("r_M = {}", curve.r_m),
            };
            let s = Series::new(label, pts, Style::Line, k);
            let colour = s.colour;
            p.series.push(if curve.r_m == 1.0 {
                s.colour(BLACK).width(3)
            } else {
                s
            });
            if let Some((f, at)) = curve.collapse {
                collapses.push(
                    Series::new("", vec![(f.time, at as f64)], Style::Markers, k).colour(colour),
                );
            }
        }
        if !collapses.is_empty() {
            let grey = RGBColor(110, 110, 110);
            collapses.push(
                Series::new(
                    "collapse reported: the run stops",
                    vec![],
                    Style::Markers,
                    0,
                )
                .colour(grey),
            );
        }
        p.series.extend(collapses);
        panels.push(p);
    }
    let path = dir.join("fig1_collision_number.png");
    render(&path, &panels, 1, 1100, 720)?;
    Ok(vec![path])
}

fn histogram_points(h: &[u64], x: impl Fn(usize) -> f64, scale: f64) -> Vec<(f64, f64)> {
    h.iter()
        .enumerate()
        .map(|(k, &b)| (x(k), b as f64 / scale))
        .collect()
}

fn density_of(alpha: f64) -> impl Fn(usize) -> f64 {
    move |k| k as f64 / (std::f64::consts::PI * alpha * alpha)
}

fn fig3(plan: &Plan, res: &Results, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let Some(start) = &res.start else {
        return Ok(vec![]);
    };
    if start.neighbourhood.is_empty() {
        return Ok(vec![]);
    }
    let mut upper = Panel::new(
        "Fig. 3 (upper): n(ρ*) of the homogeneous gas",
        "number of disks in the box (R = ασ)",
        "number of boxes",
    );
    let mut lower = Panel::new(
        "Fig. 3 (lower): the same against density",
        "ρ* in the box",
        "number of boxes",
    );
    for (k, (alpha, h)) in start.neighbourhood.iter().enumerate() {
        let peak = h
            .iter()
            .enumerate()
            .max_by_key(|&(k, &b)| (b, std::cmp::Reverse(k)))
            .map_or(0, |(k, _)| k);
        let paper = paper::applies(plan)
            .then(|| paper::PEAKS.iter().find(|(a, _)| a == alpha))
            .flatten()
            .map_or(String::new(), |(_, p)| format!(" (paper {p})"));
        let label = format!(
            "α = {alpha}: peak at ρ* = {:.3}{paper}",
            density_of(*alpha)(peak)
        );
        upper.series.push(Series::new(
            &label,
            histogram_points(h, |k| k as f64, 1.0),
            Style::LineMarkers,
            k,
        ));
        lower.series.push(Series::new(
            &label,
            histogram_points(h, density_of(*alpha), 1.0),
            Style::LineMarkers,
            k,
        ));
    }
    lower.x_range = Some((0.0, 0.6));
    let path = dir.join("fig3_neighbourhood_homogeneous.png");
    render(&path, &[upper, lower], 1, 1100, 620)?;
    Ok(vec![path])
}

fn fig4(plan: &Plan, res: &Results, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let Some(nb) = &plan.outputs.neighbourhood else {
        return Ok(vec![]);
    };
    if nb.alpha.is_empty() || res.samples.is_empty() {
        return Ok(vec![]);
    }
    let all = samples(res);
    let mut raw = Vec::new();
    let mut rescaled = Vec::new();
    let letters = "abcdefghijklmnopqrstuvwxyz".as_bytes();
    let n_alpha = nb.alpha.len();
    for (j, &alpha) in nb.alpha.iter().enumerate() {
        let peak = reference_peak(res, alpha);
        let mut p = Panel::new(
            format!("({}) α = {alpha}", letters[j % 26] as char),
            "ρ* in the box",
            "number of boxes",
        );
        let mut q = Panel::new(
            format!(
                "({}) α = {alpha}, rescaled",
                letters[(j + n_alpha) % 26] as char
            ),
            "ρ* in the box",
            "boxes / homogeneous peak",
        );
        for (k, s) in all.iter().enumerate() {
            let Some((_, h)) = s.neighbourhood.iter().find(|(a, _)| *a == alpha) else {
                continue;
            };
            let c = sample_colour(s, k);
            let style = if s.at.collisions == 0 {
                Style::Dashed
            } else {
                Style::LineMarkers
            };
            p.series.push(
                Series::new(
                    legend(s),
                    histogram_points(h, density_of(alpha), 1.0),
                    style,
                    k,
                )
                .colour(c),
            );
            if let Some(peak) = peak {
                q.series.push(
                    Series::new(
                        legend(s),
                        histogram_points(h, density_of(alpha), peak),
                        style,
                        k,
                    )
                    .colour(c),
                );
            }
        }
        p.x_range = Some((0.0, 1.2));
        q.x_range = Some((0.0, 1.2));
        raw.push(p);
        if peak.is_some() {
            rescaled.push(q);
        }
    }
    raw.extend(rescaled);
    let path = dir.join("fig4_neighbourhood_cooling.png");
    render(&path, &raw, n_alpha, 1000, 680)?;
    Ok(vec![path])
}

fn fig7_8(plan: &Plan, res: &Results, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let Some(ap) = &plan.outputs.anti_percolation else {
        return Ok(vec![]);
    };
    let all = samples(res);
    if all.is_empty() {
        return Ok(vec![]);
    }
    let mut out = Vec::new();
    for log in [false, true] {
        let title = if log {
            "Fig. 8: anti-percolation function P(σ_B), logarithmic"
        } else {
            "Fig. 7: anti-percolation function P(σ_B)"
        };
        let mut p = Panel::new(title, "σ_B / σ", if log { "P (log scale)" } else { "P" });
        if log {
            p.y_axis = Axis::Log;
        }
        p.x_range = Some((0.0, ap.sizes.last().copied().unwrap_or(8.0) * 1.02));
        for (k, s) in all.iter().enumerate() {
            let c = sample_colour(s, k);
            if ap.exact {
                let pts = s
                    .anti_percolation
                    .iter()
                    .filter_map(|b| b.exact.map(|e| (b.size, e)))
                    .collect();
                let label = if ap.monte_carlo.is_some() {
                    format!("{} (exact)", legend(s))
                } else {
                    legend(s)
                };
                p.series
                    .push(Series::new(label, pts, Style::Line, k).colour(c));
            }
            if ap.monte_carlo.is_some() {
                let pts = s
                    .anti_percolation
                    .iter()
                    .filter_map(|b| b.mc.map(|m| (b.size, m.p)))
                    .collect();
                let label = if ap.exact { String::new() } else { legend(s) };
                p.series
                    .push(Series::new(label, pts, Style::Markers, k).colour(c));
            }
        }
        if let (true, Some(bullets)) = (ap.exact, ap.monte_carlo) {
            // One legend entry says what the markers are.
            let grey = RGBColor(110, 110, 110);
            p.series.push(
                Series::new(
                    format!("markers: Monte Carlo, {bullets} bullets"),
                    vec![],
                    Style::Markers,
                    0,
                )
                .colour(grey),
            );
        }
        if log {
            p.legend = Legend::LowerLeft;
        }
        let path = dir.join(if log {
            "fig8_anti_percolation_log.png"
        } else {
            "fig7_anti_percolation.png"
        });
        render(&path, &[p], 1, 1100, 760)?;
        out.push(path);
    }
    Ok(out)
}

fn fig10(plan: &Plan, res: &Results, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut panels = Vec::new();
    if res.series.len() > 2 {
        let mut p = Panel::new(
            format!("collision rate dN/dt, main run ({})", law_label(plan)),
            "t",
            "dN/dt",
        );
        p.x_axis = Axis::Log;
        p.y_axis = Axis::Log;
        let pts = res
            .series
            .iter()
            .filter_map(|r| r.rate.map(|v| (r.at.time, v)))
            .collect();
        p.series.push(Series::new(
            format!("every {} collisions", plan.series_every),
            pts,
            Style::Line,
            0,
        ));
        panels.push(p);
    }
    for (name, runs) in families(plan, res) {
        let mut p = Panel::new(
            format!("collision rate dN/dt of the Fig. 1 runs, {name}"),
            "t",
            "dN/dt",
        );
        p.y_axis = Axis::Log;
        p.legend = Legend::UpperRight;
        for (k, c) in runs.iter().enumerate() {
            let pts = c
                .points
                .iter()
                .filter_map(|q| q.rate.map(|v| (q.at.time, v)))
                .collect();
            let s = Series::new(format!("r_M = {}", c.r_m), pts, Style::Line, k);
            p.series.push(if c.r_m == 1.0 {
                s.colour(BLACK).width(3)
            } else {
                s
            });
        }
        if let Some(c) = &plan.curves {
            p.x_range = Some((0.0, c.time));
        }
        panels.push(p);
    }
    if panels.is_empty() {
        return Ok(vec![]);
    }
    let path = dir.join("fig10_collision_rate.png");
    render(&path, &panels, 1, 1100, 620)?;
    Ok(vec![path])
}

fn law_label(plan: &Plan) -> String {
    match plan.restitution {
        granular::Restitution::Elastic => "elastic".into(),
        granular::Restitution::ContactVelocity(r) => format!("r = {r}"),
        granular::Restitution::MomentumExchange(r) => format!("r_M = {r}"),
    }
}

fn energy(plan: &Plan, res: &Results, dir: &Path) -> Result<Vec<PathBuf>, String> {
    if res.series.len() < 2 {
        return Ok(vec![]);
    }
    let n = plan.n;
    let r = plan.restitution.r();
    let cpp = |c: u64| 2.0 * c as f64 / n as f64;
    let mut p = Panel::new(
        format!(
            "energy against collisions per particle, {}, N = {n}",
            law_label(plan)
        ),
        "collisions per particle τ_c = 2 N_col / N",
        "E / E0",
    );
    p.y_axis = Axis::Log;
    let pts: Vec<(f64, f64)> = res
        .series
        .iter()
        .map(|s| (cpp(s.at.collisions), s.at.energy))
        .collect();
    let last = res.series.last().expect("checked").at.collisions;
    p.series
        .push(Series::new("this run", pts, Style::Line, 0).width(3));
    let haff_pts = (0..=100).map(|k| {
        let c = last * k / 100;
        (cpp(c), haff(r, c, n))
    });
    p.series.push(Series::new(
        "Haff's law (homogeneous gas)",
        haff_pts.collect(),
        Style::Dashed,
        3,
    ));
    if paper::applies(plan) {
        let pts = paper::ENERGY
            .iter()
            .filter(|(c, _)| *c <= last)
            .map(|&(c, e)| (cpp(c), e))
            .collect();
        p.series
            .push(Series::new("the paper (Figs. 5-6)", pts, Style::Markers, 1));
    }
    p.legend = Legend::UpperRight;
    let path = dir.join("energy_haff.png");
    render(&path, &[p], 1, 1100, 700)?;
    Ok(vec![path])
}

fn clusters(plan: &Plan, res: &Results, dir: &Path) -> Result<Vec<PathBuf>, String> {
    if plan.outputs.clusters.is_none() || res.series.len() < 2 {
        return Ok(vec![]);
    }
    let mut p = Panel::new(
        format!(
            "cluster moments (gap < {} σ), {}",
            plan.outputs.clusters.unwrap_or(0.1),
            law_label(plan)
        ),
        "N_col",
        "M_k, largest cluster (log scale)",
    );
    p.y_axis = Axis::Log;
    p.legend = Legend::UpperLeft;
    type Moments = ([f64; 3], u32);
    let get = |f: &dyn Fn(&Moments) -> f64| -> Vec<(f64, f64)> {
        res.series
            .iter()
            .filter_map(|s| s.clusters.as_ref().map(|c| (s.at.collisions as f64, f(c))))
            .collect()
    };
    p.series
        .push(Series::new("M_1", get(&|c| c.0[0]), Style::Line, 0));
    p.series
        .push(Series::new("M_2", get(&|c| c.0[1]), Style::Line, 1));
    p.series
        .push(Series::new("M_3", get(&|c| c.0[2]), Style::Line, 2));
    p.series.push(Series::new(
        "largest cluster",
        get(&|c| c.1 as f64),
        Style::Line,
        3,
    ));
    let path = dir.join("clusters.png");
    render(&path, &[p], 1, 1100, 700)?;
    Ok(vec![path])
}
