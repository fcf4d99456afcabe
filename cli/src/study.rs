//! Runs a plan: builds and thermalises the scene, analyses the start, cools it
//! through the sampling schedule (time series, sample points, pictures, XYZ,
//! animation frames), then runs the Fig. 1 collision curves from the same
//! thermalised start. Every call into the engine is bounded.

use crate::analysis::{self, ClusterStats, Scalars};
use crate::animation::Animation;
use crate::binned;
use crate::boundary::Boundary;
use crate::output::xyz;
use crate::picture;
use crate::plan::Plan;
use crate::profiles::Accumulator;
use crate::progress::Progress;
use crate::results::{Curve, CurvePoint, Results, SeriesRow};
use crate::sampling::{self, drive, End, Marks, Schedule};
use crate::scene_file::{Colour, Lattice};
use granular::observe::sim::Snapshot;
use granular::{Restitution, SceneError, Simulation};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The configuration drawn to scale or binned, coloured as asked (pictures and
/// frames alike); `snap` is `sim` now, copied for drawing disk by disk.
fn draw(
    sim: &Simulation,
    snap: Option<&Snapshot>,
    boundary: &Boundary,
    colour: Colour,
    binned: bool,
    title: &str,
    pixels: u32,
) -> Result<picture::Image, String> {
    if binned {
        return binned::render(sim, boundary, colour, title, pixels);
    }
    let snap = snap.ok_or("internal: the picture's disks were not copied")?;
    let (values, bar) = colouring(sim, snap, boundary, colour)?;
    picture::render(
        &picture::Scene {
            positions: &snap.positions,
            diameters: &snap.diameters,
            box_size: snap.box_size,
            values: &values,
            bar: &bar,
            title,
            boundary,
        },
        pixels,
    )
}

/// Per-disk colour values and their colour bar. The fixed scales keep pictures
/// and frames comparable; the density's reaches close packing, 2/√3, so that
/// cluster cores do not saturate. The spin's follows the gas (its spins cool with
/// it): symmetric about 0 at the 99th percentile of |ω| of the picture drawn.
fn colouring(
    sim: &Simulation,
    snap: &Snapshot,
    boundary: &Boundary,
    colour: Colour,
) -> Result<(Vec<f64>, picture::Bar), String> {
    Ok(match colour {
        Colour::Density => (
            analysis::local_density(snap, boundary)?,
            picture::Bar::density(),
        ),
        Colour::Speed => (
            analysis::relative_speed(snap, boundary),
            if boundary.shear_rate != 0.0 {
                picture::Bar::peculiar_speed()
            } else {
                picture::Bar::speed()
            },
        ),
        Colour::Spin => {
            // Validation refuses the spin colouring for smooth disks, which have none.
            let w = sim.spins();
            if w.len() != snap.positions.len() {
                return Err("internal: colour = \"spin\" for disks that do not spin".into());
            }
            let bar = picture::Bar::spin(&w);
            (w, bar)
        }
    })
}

fn law(plan: &Plan) -> String {
    let normal = match plan.restitution {
        Restitution::Elastic => "elastic".into(),
        Restitution::ContactVelocity(r) => format!("r = {r}"),
        Restitution::MomentumExchange(r) => format!("r_M = {r}"),
        Restitution::Threshold { r, v0 } => format!("r = {r} above v0 = {v0}"),
        Restitution::Viscoelastic { delta } => format!("viscoelastic, delta = {delta}"),
    };
    match plan.roughness {
        Some(g) => format!("{normal}, β = {}", g.beta),
        None => normal,
    }
}

fn caption(plan: &Plan, at: &Scalars, sim: &Simulation) -> Result<String, String> {
    if !plan.free_cooling() {
        return Ok(format!(
            "N = {}, {}: N_col = {}, t = {:.1}, kT = {:.4}",
            plan.n,
            law(plan),
            at.collisions,
            at.time,
            analysis::peculiar_kt(sim)?
        ));
    }
    Ok(format!(
        "N = {}, {}: N_col = {}, E/E0 = {:.3} %, τ = {:.1}",
        plan.n,
        law(plan),
        at.collisions,
        100.0 * at.energy,
        at.tau
    ))
}

/// The GIF's name: the paper's scenes cool, the others need not.
pub fn animation_name(plan: &Plan) -> &'static str {
    if plan.free_cooling() {
        "cooling.gif"
    } else {
        "animation.gif"
    }
}

/// Everything that happens at a stopping point of the main run.
struct Looker<'a> {
    plan: &'a Plan,
    dir: &'a Path,
    series: Vec<SeriesRow>,
    start: Option<analysis::SampleResult>,
    samples: Vec<analysis::SampleResult>,
    animation: Option<Animation>,
    /// The averaged profiles and the collision counts of their first and last
    /// configurations.
    profiles: Option<(Accumulator, u64, u64)>,
    written: Vec<PathBuf>,
}

impl Looker<'_> {
    fn look(&mut self, marks: Marks, sim: &Simulation, start: bool) -> Result<(), String> {
        let plan = self.plan;
        let o = &plan.outputs;
        let at = Scalars::of(sim)?;
        // Binned pictures read the engine in place: the disks are copied only for
        // what needs them.
        let needs_snapshot = (marks.series && o.clusters.is_some())
            || (marks.sample && plan.samples_copy_disks())
            || (marks.frame && plan.frames_copy_disks());
        let snap = needs_snapshot.then(|| Snapshot::of(sim));
        let boundary = Boundary::of(sim);
        if marks.profile {
            if let Some((acc, first, last)) = self.profiles.as_mut() {
                acc.add(sim)?;
                if acc.samples == 1 {
                    *first = at.collisions;
                }
                *last = at.collisions;
            }
        }
        if marks.series {
            let rate = self.series.last().and_then(|p| {
                let dt = at.time - p.at.time;
                (dt > 0.0).then(|| (at.collisions - p.at.collisions) as f64 / dt)
            });
            let clusters = match (o.clusters, &snap) {
                (Some(gap), Some(s)) => {
                    let c = ClusterStats::of(s, gap)?;
                    Some((c.moments, c.largest))
                }
                _ => None,
            };
            self.series.push(SeriesRow { at, rate, clusters });
        }
        if marks.sample {
            let result = analysis::analyse(sim, snap.as_ref(), plan, start)?;
            if let Some(p) = o.pictures {
                let img = draw(
                    sim,
                    snap.as_ref(),
                    &boundary,
                    p.colour,
                    p.binned,
                    &caption(plan, &at, sim)?,
                    p.pixels,
                )?;
                let path = self
                    .dir
                    .join(format!("config_ncol{:010}.png", at.collisions));
                crate::plot::save_png(&path, img.width, img.height, &img.rgb)?;
                self.written.push(path);
            }
            if o.xyz {
                let path = self
                    .dir
                    .join(format!("config_ncol{:010}.xyz", at.collisions));
                let snap = snap.as_ref().expect("taken for XYZ files");
                xyz::write(&path, snap, &boundary, at.collisions, at.tau)?;
                self.written.push(path);
            }
            if start {
                self.start = Some(result);
            } else {
                self.samples.push(result);
            }
        }
        if marks.frame {
            if let (Some(anim), Some(a)) = (self.animation.as_mut(), o.animation) {
                let title = if plan.free_cooling() {
                    format!(
                        "{}  N_col = {}  E/E0 = {:.3} %  τ = {:.0}",
                        law(plan),
                        at.collisions,
                        100.0 * at.energy,
                        at.tau
                    )
                } else {
                    format!(
                        "{}  N_col = {}  t = {:.1}  kT = {:.4}",
                        law(plan),
                        at.collisions,
                        at.time,
                        analysis::peculiar_kt(sim)?
                    )
                };
                let img = draw(
                    sim,
                    snap.as_ref(),
                    &boundary,
                    a.colour,
                    a.binned,
                    &title,
                    a.pixels,
                )?;
                anim.push(&img)?;
            }
        }
        Ok(())
    }
}

/// Points of a Fig. 1 curve before the end of its first chunk, at most.
pub const EARLY_POINTS: u32 = 8;

/// Runs one Fig. 1 curve from the thermalised `start`: N_col(t) in `points`
/// chunks (and up to [`EARLY_POINTS`] points halving the first chunk: at chunk/2,
/// chunk/4, … down to 100 collisions) until its collision count or time limit, or
/// an inelastic collapse. The
/// time limit is met exactly: the chunk that would pass it is redone from a copy
/// with `advance_to` (chunking never changes the trajectory, so every point before
/// the limit is the same as without the limit).
fn curve(
    plan: &Plan,
    start: &Simulation,
    r_m: f64,
    tc: f64,
    mut tick: impl FnMut(u64),
) -> Result<Curve, String> {
    let c = plan.curves.as_ref().expect("called for a plan with curves");
    let chunk = (c.collisions / c.points).max(1);
    let law = if r_m == 1.0 {
        Restitution::Elastic
    } else {
        Restitution::MomentumExchange(r_m)
    };
    let begin = || -> Result<Simulation, String> {
        let mut sim = start.clone();
        sim.set_restitution(law, tc)
            .map_err(|e| format!("collision_curves (r_m = {r_m}, tc = {tc}): {e}"))?;
        Ok(sim)
    };
    let mut sim = begin()?;
    let mut points = vec![CurvePoint {
        at: Scalars::of(&sim)?,
        rate: None,
    }];
    let mut collapse = None;
    // Points at chunk/2, chunk/4, … (down to 100 collisions) before the first
    // chunk's end, so that a run that stops early still has a curve on Fig. 1's
    // logarithmic panel.
    let early: Vec<u64> = (1..=EARLY_POINTS)
        .map(|k| chunk >> k)
        .take_while(|&e| e >= 100)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    // The time the previous chunk took: a copy is kept before a chunk that may
    // reach the limit (twice the previous chunk's time from it, and the first).
    let mut last_dt: Option<f64> = None;
    let end = loop {
        crate::signal::check()?;
        let done = sim.collisions();
        if done >= c.collisions {
            break End::Collisions;
        }
        if sim.time() >= c.time {
            break End::Time;
        }
        // The next point: an early one, else the next multiple of the chunk.
        let next = early
            .iter()
            .copied()
            .find(|&e| e > done)
            .unwrap_or((done / chunk + 1) * chunk);
        let step = next.min(c.collisions) - done;
        let events = sampling::budget(plan.max_events_per_collision, step);
        let near = last_dt.is_none_or(|dt| sim.time() + 2.0 * dt >= c.time);
        let before = near.then(|| sim.clone());
        let prev = points.last().expect("starts with one point").at;
        let mut outcome = sim.advance_collisions_bounded(step, events);
        let mut at_limit = false;
        if sim.time() > c.time {
            // Past the limit: redo this chunk from its start up to the limit. Without
            // a copy (the chunk took more than twice as long as the one before), the
            // run is replayed from the start to that point: the same bits.
            let mut redo = match before {
                Some(b) => b,
                None => {
                    let mut r = begin()?;
                    let replay = r.advance_collisions_bounded(
                        prev.collisions,
                        sampling::budget(plan.max_events_per_collision, prev.collisions),
                    );
                    if End::from(replay).is_some() || r.collisions() != prev.collisions {
                        return Err(format!(
                            "internal: collision_curves (r_m = {r_m}, tc = {tc}): the replay to N_col = {} did not retrace the run",
                            prev.collisions
                        ));
                    }
                    r
                }
            };
            outcome = redo
                .advance_to_bounded(c.time, events)
                .map_err(|e| format!("internal: {e}"))?;
            sim = redo;
            at_limit = true;
        }
        let at = Scalars::of(&sim)?;
        let dt = at.time - prev.time;
        last_dt = Some(dt);
        let rate = (dt > 0.0).then(|| (at.collisions - prev.collisions) as f64 / dt);
        points.push(CurvePoint { at, rate });
        tick(sim.collisions());
        if let Some(end) = End::from(outcome) {
            if let End::Collapse(info) = end {
                collapse = Some((info, sim.collisions()));
            }
            break end;
        }
        if at_limit {
            break End::Time;
        }
    };
    Ok(Curve {
        r_m,
        tc,
        points,
        end,
        collapse,
    })
}

/// Runs every Fig. 1 curve: each t_c family, each r_M.
fn curves(plan: &Plan, start: &Simulation, progress: &Progress) -> Result<Vec<Curve>, String> {
    let Some(c) = &plan.curves else {
        return Ok(Vec::new());
    };
    let runs: Vec<(f64, f64)> =
        c.tc.iter()
            .flat_map(|&tc| c.r_m.iter().map(move |&r| (r, tc)))
            .collect();
    let bar = progress.bar(c.collisions * runs.len() as u64, "Fig. 1 curves");
    let mut out = Vec::new();
    for (k, &(r_m, tc)) in runs.iter().enumerate() {
        bar.set_message(format!("Fig. 1: r_M = {r_m}, t_c = {tc}"));
        let base = k as u64 * c.collisions;
        // The TC model changes nothing in an elastic gas: run r_M = 1 once.
        let elastic = out.iter().find(|c: &&Curve| c.r_m == 1.0).cloned();
        let run = match elastic {
            Some(e) if r_m == 1.0 => Curve { tc, ..e },
            _ => curve(plan, start, r_m, tc, |done| bar.set_position(base + done))?,
        };
        bar.set_position(base + c.collisions);
        let last = run.points.last().expect("nonempty").at;
        bar.suspend(|| {
            progress.note(&format!(
                "  Fig. 1, r_M = {r_m}, t_c = {tc}: {} after {} collisions, t = {:.4}, E/E0 = {:.3e}",
                run.end.describe(),
                last.collisions,
                last.time,
                last.energy
            ))
        });
        out.push(run);
    }
    bar.finish_and_clear();
    Ok(out)
}

/// What a study produced.
pub struct Outcome {
    pub results: Results,
    /// Image and XYZ files written during the run.
    pub written: Vec<PathBuf>,
    /// Collisions per second of the main run (engine and sampling together).
    pub rate: f64,
}

/// The library's refusal of the scene, with advice where there is some.
fn scene_error(plan: &Plan, e: SceneError) -> String {
    match e {
        SceneError::TooDenseForLattice { .. } if plan.lattice == Lattice::Square => format!(
            "scene: {e}. The square lattice holds less than a triangular one: \
             try `lattice = \"triangular\"` in [system], or a lower system.rho"
        ),
        SceneError::TooDenseForLattice { .. } => {
            format!("scene: {e}. Give a lower system.rho (or a larger box)")
        }
        e => format!("scene: {}", crate::plan::library_error(&e)),
    }
}

/// Runs the plan, writing pictures, XYZ files and the animation as it goes, into
/// the output folder (which must exist: see [`crate::folder::prepare`]).
pub fn run(plan: &Plan, progress: &Progress) -> Result<Outcome, String> {
    let dir = plan.output.as_path();
    let t0 = Instant::now();
    progress.note(&format!(
        "building {} disks and thermalising them ({} elastic collisions per particle)…",
        plan.n,
        match &plan.scene.initial {
            granular::Initial::Lattice { thermalise, .. } => *thermalise,
            granular::Initial::Given(_) => 0.0,
        }
    ));
    let mut sim = Simulation::new(&plan.scene).map_err(|e| scene_error(plan, e))?;
    progress.note(&format!("  ready in {:.1} s", t0.elapsed().as_secs_f64()));
    let start_state = plan.curves.is_some().then(|| sim.clone());

    let o = &plan.outputs;
    let series = o.series || o.figures;
    let mut looker = Looker {
        plan,
        dir,
        series: Vec::new(),
        start: None,
        samples: Vec::new(),
        animation: o
            .animation
            .map(|a| Animation::new(&dir.join(animation_name(plan)), a.delay, a.colour.map())),
        profiles: o
            .profiles
            .map(|p| (Accumulator::new(p.bins, plan.box_size[1]), 0, 0)),
        written: Vec::new(),
    };
    looker.look(
        Marks {
            series,
            sample: plan.analyses_samples(),
            frame: o.animation.is_some(),
            profile: o.profiles.is_some_and(|p| p.from == 0),
        },
        &sim,
        true,
    )?;
    let schedule = Schedule::new(
        plan.collisions,
        plan.time,
        series.then_some(plan.series_every),
        if plan.analyses_samples() {
            &plan.at_collisions
        } else {
            &[]
        },
        if plan.analyses_samples() {
            &plan.at_times
        } else {
            &[]
        },
        o.animation.map(|a| a.frames),
        plan.max_events_per_collision,
    );
    let schedule = match o.profiles {
        Some(p) => schedule.with_profiles(p.from, p.every),
        None => schedule,
    };
    let verb = if plan.free_cooling() {
        "cooling"
    } else {
        "running"
    };
    let bar = progress.bar(plan.collisions, &format!("{verb}, {}", law(plan)));
    let t1 = Instant::now();
    let end = drive(&mut sim, &schedule, |marks, s| {
        bar.set_position(s.collisions());
        looker.look(marks, s, false)
    })?;
    let rate = sim.collisions() as f64 / t1.elapsed().as_secs_f64().max(1e-9);
    bar.finish_and_clear();
    progress.note(&format!(
        "main run: {} after {} collisions (t = {:.4}) in {:.1} s",
        end.describe(),
        sim.collisions(),
        sim.time(),
        t1.elapsed().as_secs_f64()
    ));
    // A stop that is not the planned end leaves the last state unrecorded: record it.
    if !matches!(end, End::Collisions | End::Time) && series {
        let last = looker.series.last().map(|r| r.at.collisions);
        if last != Some(sim.collisions()) {
            looker.look(
                Marks {
                    series: true,
                    ..Marks::default()
                },
                &sim,
                false,
            )?;
        }
    }
    let mut missed: Vec<String> = Vec::new();
    if plan.analyses_samples() {
        let reached = sim.collisions();
        missed.extend(
            plan.at_collisions
                .iter()
                .filter(|&&c| c > reached)
                .map(|c| format!("N_col = {c}")),
        );
        missed.extend(
            plan.at_times
                .iter()
                .filter(|&&t| t > sim.time())
                .map(|t| format!("t = {t}")),
        );
    }
    if let Some(anim) = looker.animation.take() {
        let frames = anim.finish()?;
        if frames > 0 {
            looker.written.push(dir.join(animation_name(plan)));
        }
    }
    let sigma = sim.diameters().iter().sum::<f64>() / sim.n() as f64;
    let profiles = looker
        .profiles
        .take()
        .filter(|(acc, _, _)| acc.samples > 0)
        .map(|(acc, first, last)| acc.finish(sigma, plan.box_size[0], first, last));
    // The main run's state is not needed any more: its memory goes before the
    // Fig. 1 runs take theirs.
    drop(sim);
    let curves = match &start_state {
        Some(s) => curves(plan, s, progress)?,
        None => Vec::new(),
    };
    Ok(Outcome {
        results: Results {
            start: looker.start,
            samples: looker.samples,
            series: looker.series,
            curves,
            end,
            missed,
            profiles,
        },
        written: looker.written,
        rate,
    })
}
