//! Comparing another code's collision log with this build's run from the same
//! initial state, and writing that initial state as plain text for the other code.
//!
//! Two correct codes that round differently agree pair for pair until their
//! rounding differences, amplified by the dynamics' chaos, reach the spacing of
//! nearly simultaneous collisions. Up to there, the relative time difference of
//! equal collisions grows smoothly from the rounding level; at the first differing
//! pair, the other code's collision is still a contact in this build's run, to
//! within that difference. A real disagreement shows otherwise: a time that jumps
//! at one collision far beyond the difference so far, or a pair that is not in
//! contact in this run at the logged time (a pair never seen, or an overlap).

use crate::{Event, Simulation};
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

/// One logged collision: its time and the two disks (0-based).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogCollision {
    /// The time.
    pub time: f64,
    /// One disk.
    pub i: usize,
    /// The other.
    pub j: usize,
}

/// A line of a log that is not `t i j`.
#[derive(Clone, Debug, PartialEq)]
pub struct LogError {
    /// The line number, from 1 (0: the log as a whole).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl core::fmt::Display for LogError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.line {
            0 => write!(f, "{}", self.message),
            line => write!(f, "line {line}: {}", self.message),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for LogError {}

/// Reads a log of lines `t i j` (time, then two 0-based disk numbers below `n`);
/// blank lines and lines starting with `#` are skipped. A log without a collision
/// is refused.
pub fn parse_log(text: &str, n: usize) -> Result<Vec<LogCollision>, LogError> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let err = |message: String| LogError {
            line: k + 1,
            message,
        };
        let s = line.trim();
        if s.is_empty() || s.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = s.split_whitespace().collect();
        if f.len() != 3 {
            return Err(err(format!(
                "expected `t i j`, found {} fields in {s:?}",
                f.len()
            )));
        }
        let time: f64 = f[0]
            .parse()
            .map_err(|_| err(format!("the time {:?} is not a number", f[0])))?;
        if !time.is_finite() {
            return Err(err(format!("the time {time} is not finite")));
        }
        let disk = |x: &str| -> Result<usize, LogError> {
            let d: usize = x
                .parse()
                .map_err(|_| err(format!("the disk {x:?} is not a 0-based disk number")))?;
            if d >= n {
                return Err(err(format!(
                    "disk {d} does not exist (N = {n}, numbers are 0-based)"
                )));
            }
            Ok(d)
        };
        let (i, j) = (disk(f[1])?, disk(f[2])?);
        if i == j {
            return Err(err(format!("a disk colliding with itself ({i})")));
        }
        out.push(LogCollision { time, i, j });
    }
    // An empty log would compare as "every logged collision agrees": nothing to
    // compare is an error, not an agreement.
    if out.is_empty() {
        return Err(LogError {
            line: 0,
            message: "the log holds no collisions (only blank or comment lines)".into(),
        });
    }
    Ok(out)
}

/// The initial state as text: `N Lx Ly`, then one line `x y vx vy σ m` per disk
/// (and a seventh column, the angular velocity ω, for rough disks), every number in
/// the shortest form that reads back to the same bits.
pub fn export_initial(sim: &Simulation) -> String {
    let [lx, ly] = sim.box_size();
    let (p, v, d, m, w) = (
        sim.positions(),
        sim.velocities(),
        sim.diameters(),
        sim.masses(),
        sim.spins(),
    );
    let mut s = String::with_capacity(100 * p.len() + 40);
    let _ = writeln!(s, "{} {lx:e} {ly:e}", p.len());
    for k in 0..p.len() {
        let _ = write!(
            s,
            "{:e} {:e} {:e} {:e} {:e} {:e}",
            p[k][0], p[k][1], v[k][0], v[k][1], d[k], m[k]
        );
        if let Some(w) = w.get(k) {
            let _ = write!(s, " {w:e}");
        }
        s.push('\n');
    }
    s
}

/// [`export_initial`]'s text, read back by [`import_initial`].
#[derive(Clone, Debug, PartialEq)]
pub struct Exported {
    /// The box.
    pub box_size: [f64; 2],
    /// The disks.
    pub state: crate::State,
    /// The angular velocities, for rough disks.
    pub spins: Option<Vec<f64>>,
}

/// Reads [`export_initial`]'s text back: the box, the state and, for rough disks,
/// the angular velocities (every number to the bits written).
pub fn import_initial(text: &str) -> Result<Exported, LogError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let bad = |line: usize, message: String| LogError { line, message };
    let (k0, first) = lines
        .next()
        .ok_or_else(|| bad(0, "the state is empty (no `N Lx Ly` line)".into()))?;
    let head: Vec<&str> = first.split_whitespace().collect();
    let num = |line: usize, s: &str, what: &str| -> Result<f64, LogError> {
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(bad(line, format!("{what} {s:?} is not a finite number"))),
        }
    };
    if head.len() != 3 {
        return Err(bad(
            k0 + 1,
            format!("expected `N Lx Ly`, found {:?}", first.trim()),
        ));
    }
    let n: usize = head[0]
        .parse()
        .map_err(|_| bad(k0 + 1, format!("N {:?} is not a whole number", head[0])))?;
    let box_size = [num(k0 + 1, head[1], "Lx")?, num(k0 + 1, head[2], "Ly")?];
    let (mut p, mut v, mut d, mut m, mut w) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::new(),
    );
    for (k, l) in lines {
        let f: Vec<&str> = l.split_whitespace().collect();
        let line = k + 1;
        if p.len() == n {
            return Err(bad(
                line,
                format!("more than the N = {n} disks of the first line"),
            ));
        }
        let rough = match f.len() {
            6 => false,
            7 => true,
            c => {
                return Err(bad(
                    line,
                    format!("expected `x y vx vy sigma m` (and omega), found {c} fields"),
                ))
            }
        };
        if !p.is_empty() && rough == w.is_empty() {
            return Err(bad(
                line,
                "every disk or none has an angular velocity".into(),
            ));
        }
        let names = ["x", "y", "vx", "vy", "sigma", "m", "omega"];
        let x: Vec<f64> = f
            .iter()
            .zip(names)
            .map(|(s, name)| num(line, s, name))
            .collect::<Result<_, _>>()?;
        p.push([x[0], x[1]]);
        v.push([x[2], x[3]]);
        d.push(x[4]);
        m.push(x[5]);
        if rough {
            w.push(x[6]);
        }
    }
    if p.len() != n {
        return Err(bad(
            0,
            format!("{} disks given, the first line says N = {n}", p.len()),
        ));
    }
    let one = |x: &[f64]| x.iter().all(|y| y.to_bits() == x[0].to_bits());
    let (alike_d, alike_m) = (n > 0 && one(&d), n > 0 && one(&m));
    let state = crate::State {
        positions: p,
        velocities: v,
        diameter: d.first().copied().unwrap_or(0.0),
        mass: m.first().copied().unwrap_or(0.0),
        diameters: (!(alike_d && alike_m)).then(|| d.clone()),
        masses: (!(alike_d && alike_m)).then_some(m),
    };
    Ok(Exported {
        box_size,
        state,
        spins: (!w.is_empty()).then_some(w),
    })
}

/// The simulation another code starts from when given [`export_initial`]'s text
/// of `sim`: the exported disks, with `sim`'s law, TC duration, roughness and
/// precision, built afresh (predictions computed from the exported numbers). This
/// is where [`compare_log`] starts its own run, so that this engine run from the
/// export agrees with it collision for collision. `None` for a state the text
/// does not describe: walls, a field, a thermostat or shear.
pub fn exported_start(sim: &Simulation) -> Option<Simulation> {
    let bare = sim.walls() == crate::Walls::default()
        && sim.gravity() == [0.0, 0.0]
        && sim.thermostat().is_none()
        && sim.shear_rate() == 0.0;
    if !bare {
        return None;
    }
    let Exported {
        box_size,
        state,
        spins,
    } = import_initial(&export_initial(sim)).ok()?;
    let mut scene = crate::Scene::given(box_size, state)
        .restitution(sim.restitution())
        .tc(sim.tc())
        .roughness(sim.roughness())
        .precision(sim.precision());
    if let Some(w) = spins {
        scene = scene.spins(w);
    }
    Simulation::new(&scene).ok()
}

/// A one-collision growth of the time difference beyond this factor of the
/// largest difference so far is a jump, not chaos (chaos multiplies differences by
/// about e per collision per particle; see docs/golden-trajectories.md).
pub const JUMP: f64 = 1e3;
/// The relative time difference two correct codes may start from: a few f64 ulps.
pub const FLOOR: f64 = 8.0 * f64::EPSILON;

/// Why a log disagrees with this build.
#[derive(Clone, Debug, PartialEq)]
pub enum Disagreement {
    /// The pairs agree, but the time differs far more than the difference so far.
    TimeJump {
        /// The relative time difference at the event.
        relative: f64,
        /// The largest relative difference before it.
        before: f64,
    },
    /// The logged pair is not in contact in this build's run at the logged time
    /// (a pair never seen, or disks that overlap or are apart): the nearest contact
    /// of the two in free flight is `time_to_contact` away (NaN: they never touch).
    NotInContact {
        /// The logged pair.
        pair: (usize, usize),
        /// This run's pair at that event.
        expected: (usize, usize),
        /// Time from the logged time to the nearest contact.
        time_to_contact: f64,
        /// The most that chaos explains.
        allowed: f64,
    },
}

/// What a log is, compared with this build.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Every logged collision agrees (pairs, and times without a jump).
    Agree,
    /// The codes part as two correct codes that round differently part.
    Chaos,
    /// A real disagreement at this collision (0-based, as the log's lines).
    Disagreement {
        /// The collision number.
        event: usize,
        /// What disagrees.
        why: Disagreement,
    },
}

/// Where this build's run of a log comparison starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// From the state as [`export_initial`] writes it ([`exported_start`]).
    Exported,
    /// From the state itself (a trace's initial state: its predictions, computed
    /// during thermalisation, carry roundings the exported numbers do not).
    Recorded,
}

/// The comparison of a log with this build's run.
#[derive(Clone, Debug, PartialEq)]
pub struct LogReport {
    /// Where this build's run started.
    pub start: Start,
    /// N.
    pub n: usize,
    /// Collisions in the log.
    pub logged: usize,
    /// Leading collisions with the same pairs.
    pub agreeing: usize,
    /// `agreeing` in collisions per particle (2 per collision).
    pub per_particle: f64,
    /// The largest relative time difference over the first k agreeing collisions,
    /// at k = 1, 2, 4, … and at `agreeing` (relative to the later of the time and
    /// the time of the first N/2 collisions).
    pub growth: Vec<(usize, f64)>,
    /// The exponential growth rate of that difference per collision per particle,
    /// from the first difference above [`FLOOR`] to the last agreeing collision
    /// (NaN if the difference never left the floor).
    pub rate: f64,
    /// The largest one-collision growth factor of the difference (over the floor).
    pub largest_step: f64,
    /// The verdict.
    pub verdict: Verdict,
}

/// The first `k` collisions of `sim`'s run (pairs in increasing order), with the
/// simulation after collision `k`.
fn reference(sim: &Simulation, k: usize) -> Vec<(usize, usize, f64)> {
    let mut s = sim.clone();
    let mut out = Vec::with_capacity(k);
    let mut quiet = 0u64;
    let quiet_limit = 1_000_000u64.max(1000 * s.n() as u64);
    while out.len() < k && quiet <= quiet_limit {
        let st = s.step();
        match st.event {
            Some(Event::Collision { a, b }) => {
                out.push((a.min(b), a.max(b), s.time()));
                quiet = 0;
            }
            Some(_) => quiet += 1,
            None => break,
        }
    }
    out
}

/// The time difference relative to the later of the time and `unit` (the time of
/// the first N/2 collisions, one per particle): early times carry the absolute
/// rounding of the clock, not a relative one.
fn relative(t: f64, r: f64, unit: f64) -> f64 {
    libm::fabs(t - r) / libm::fabs(r).max(unit)
}

/// The nearest contact of disks i and j in free flight from `sim`'s present state,
/// as a time from `t` (NaN if their paths never come to contact).
fn time_to_contact(sim: &Simulation, i: usize, j: usize, t: f64) -> f64 {
    let (p, v, d) = (sim.positions(), sim.velocities(), sim.diameters());
    let [lx, ly] = sim.box_size();
    let mi = |x: f64, l: f64| x - l * libm::round(x / l);
    let (rx, ry) = (mi(p[i][0] - p[j][0], lx), mi(p[i][1] - p[j][1], ly));
    let (gx, gy) = (v[i][0] - v[j][0], v[i][1] - v[j][1]);
    let c = 0.5 * (d[i] + d[j]);
    let a = gx * gx + gy * gy;
    let b = rx * gx + ry * gy;
    let cc = rx * rx + ry * ry - c * c;
    let disc = b * b - a * cc;
    if a == 0.0 || disc < 0.0 {
        return f64::NAN;
    }
    let now = sim.time();
    let root = libm::sqrt(disc);
    let near = |tau: f64| now + tau - t;
    let (x, y) = (near((-b - root) / a), near((-b + root) / a));
    if libm::fabs(x) <= libm::fabs(y) {
        x
    } else {
        y
    }
}

/// Compares a log with this build's run from `initial` (the state the log starts
/// from, at the same time origin) as [`export_initial`] writes it: from
/// [`exported_start`] where the text describes the state, else from `initial`.
pub fn compare_log(initial: &Simulation, log: &[LogCollision]) -> LogReport {
    compare_log_within(initial, log, 0.0)
}

/// As [`compare_log`], with relative time differences up to `tolerance` taken as
/// the starting level (a log of another precision starts from its own rounding,
/// 10⁻⁷ for f32): a difference within it is never a jump, and chaos grows from it.
/// The agreeing pairs are counted however the times compare.
pub fn compare_log_within(initial: &Simulation, log: &[LogCollision], tolerance: f64) -> LogReport {
    // The other code was given the state as exported; a log of this engine's own
    // recorded run (`export-log`) starts from the state itself, whose predictions
    // were computed before the clock was restarted. Both are tried where they
    // differ, and the one that agrees longer (then closer) is reported, named.
    let own = compare_from(initial, log, tolerance, Start::Recorded);
    match exported_start(initial) {
        Some(e) if e.state_hash() != initial.state_hash() => {
            let exported = compare_from(&e, log, tolerance, Start::Exported);
            // Longer agreement, then the smaller time difference over it.
            let last = |r: &LogReport| r.growth.last().map_or(0.0, |g| g.1);
            let better = exported.agreeing > own.agreeing
                || (exported.agreeing == own.agreeing && last(&exported) <= last(&own));
            if better {
                exported
            } else {
                own
            }
        }
        Some(_) => LogReport {
            start: Start::Exported,
            ..own
        },
        None => own,
    }
}

fn compare_from(
    initial: &Simulation,
    log: &[LogCollision],
    tolerance: f64,
    start: Start,
) -> LogReport {
    let floor = FLOOR.max(tolerance);
    let n = initial.n();
    let reference = reference(initial, log.len());
    let unit = reference
        .get(n / 2)
        .or(reference.last())
        .map_or(1.0, |r| r.2)
        .max(f64::MIN_POSITIVE);
    let mut m = 0.0f64;
    let mut growth = Vec::new();
    let mut largest_step = 0.0f64;
    let mut first_above: Option<(usize, f64)> = None;
    let mut verdict = Verdict::Agree;
    let mut agreeing = 0;
    for (k, l) in log.iter().enumerate() {
        let pair = (l.i.min(l.j), l.i.max(l.j));
        let Some(&(a, b, tr)) = reference.get(k) else {
            // This run has no collision k: the log's is not a contact here.
            verdict = Verdict::Disagreement {
                event: k,
                why: Disagreement::NotInContact {
                    pair,
                    expected: (usize::MAX, usize::MAX),
                    time_to_contact: f64::NAN,
                    allowed: 0.0,
                },
            };
            break;
        };
        if pair == (a, b) {
            let rel = relative(l.time, tr, unit);
            let step = rel / m.max(floor);
            if step > JUMP && verdict == Verdict::Agree {
                // The first jump is the verdict; the pairs are still counted.
                verdict = Verdict::Disagreement {
                    event: k,
                    why: Disagreement::TimeJump {
                        relative: rel,
                        before: m,
                    },
                };
            }
            largest_step = largest_step.max(step);
            m = m.max(rel);
            if first_above.is_none() && m > floor {
                first_above = Some((k, m));
            }
            agreeing = k + 1;
            if agreeing.is_power_of_two() {
                growth.push((agreeing, m));
            }
        } else if verdict != Verdict::Agree {
            break;
        } else {
            // Is the logged collision a contact in this run, to within the
            // difference chaos has built up?
            let mut s = initial.clone();
            if k > 0 {
                let _ = s.advance_collisions(k as u64);
            }
            let tau = time_to_contact(&s, pair.0, pair.1, l.time);
            let allowed = JUMP * m.max(floor) * libm::fabs(tr).max(unit);
            verdict = if libm::fabs(tau) <= allowed {
                Verdict::Chaos
            } else {
                Verdict::Disagreement {
                    event: k,
                    why: Disagreement::NotInContact {
                        pair,
                        expected: (a, b),
                        time_to_contact: tau,
                        allowed,
                    },
                }
            };
            break;
        }
    }
    if growth.last().map(|g| g.0) != Some(agreeing) && agreeing > 0 {
        growth.push((agreeing, m));
    }
    let per = |k: usize| 2.0 * k as f64 / n as f64;
    let rate = match first_above {
        Some((k0, m0)) if agreeing > k0 + 1 && m > m0 => {
            libm::log(m / m0) / (per(agreeing - 1) - per(k0))
        }
        _ => f64::NAN,
    };
    LogReport {
        start,
        n,
        logged: log.len(),
        agreeing,
        per_particle: per(agreeing),
        growth,
        rate,
        largest_step,
        verdict,
    }
}

impl core::fmt::Display for LogReport {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        writeln!(
            f,
            "{} of {} logged collisions agree pair for pair ({:.2} collisions per particle, N = {})",
            self.agreeing, self.logged, self.per_particle, self.n
        )?;
        writeln!(
            f,
            "this build's run from {}",
            match self.start {
                Start::Exported => "the initial state as exported (export-initial's numbers)",
                Start::Recorded => "the recorded initial state (as export-log's collisions start)",
            }
        )?;
        writeln!(
            f,
            "largest relative time difference over the first k collisions:"
        )?;
        for (k, m) in &self.growth {
            writeln!(f, "  k = {k:>9}  {m:.3e}")?;
        }
        if self.rate.is_finite() {
            writeln!(
                f,
                "growth rate: {:.2} per collision per particle (e-folds)",
                self.rate
            )?;
        }
        writeln!(
            f,
            "largest one-collision growth: {:.3e} (a jump is over {JUMP:e})",
            self.largest_step
        )?;
        match &self.verdict {
            Verdict::Agree => write!(f, "verdict: every logged collision agrees"),
            Verdict::Chaos => write!(
                f,
                "verdict: consistent with rounding chaos (the first differing pair is a contact in \
                 this run to within the difference built up)"
            ),
            Verdict::Disagreement { event, why } => {
                write!(f, "verdict: disagreement at event {event}: ")?;
                match why {
                    Disagreement::TimeJump { relative, before } => write!(
                        f,
                        "the time differs by {relative:.3e} relative, after at most {before:.3e} before"
                    ),
                    Disagreement::NotInContact { pair, expected, time_to_contact, allowed } => {
                        write!(f, "disks {} and {} are not in contact here", pair.0, pair.1)?;
                        if expected.0 != usize::MAX {
                            write!(f, " (this run's collision is {}-{})", expected.0, expected.1)?;
                        }
                        if time_to_contact.is_nan() {
                            write!(f, "; their paths never touch")
                        } else {
                            write!(f, "; their nearest contact is {time_to_contact:.3e} away, chaos allows {allowed:.3e}")
                        }
                    }
                }
            }
        }
    }
}
