//! The sampling schedule of a run: where to stop and look (time-series rows,
//! sample points in collisions or in time, animation frames), and the loop that
//! drives the simulation exactly to each of them with bounded calls.
//!
//! Collision targets are hit exactly with `advance_collisions_bounded`. A time
//! target that falls inside a chunk is hit exactly by redoing that chunk from a
//! copy with `advance_to_bounded`: observation and chunking never change the
//! trajectory, so the run is the same as one that never looked.

use granular::{CollapseInfo, Outcome, Simulation};

/// What to do at one stopping point (several may coincide).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Marks {
    /// Write a time-series row.
    pub series: bool,
    /// Analyse the configuration fully.
    pub sample: bool,
    /// Draw an animation frame.
    pub frame: bool,
    /// Add the configuration to the averaged profiles.
    pub profile: bool,
}

impl Marks {
    fn any(&self) -> bool {
        self.series || self.sample || self.frame || self.profile
    }
}

/// Where the run stops and looks.
#[derive(Clone, Debug)]
pub struct Schedule {
    /// Collision counts with their marks, ascending, all ≥ 1.
    pub at_collisions: Vec<(u64, Marks)>,
    /// Sample times, ascending.
    pub at_times: Vec<f64>,
    /// The run ends at the last collision target or at this time.
    pub time: Option<f64>,
    /// Event budget per collision for every call.
    pub max_events_per_collision: u64,
}

impl Schedule {
    /// Merges series rows every `series_every` collisions (if `series`), the sample
    /// points and `frames` frames spread evenly over the collisions.
    pub fn new(
        collisions: u64,
        time: Option<f64>,
        series: Option<u64>,
        samples: &[u64],
        sample_times: &[f64],
        frames: Option<u32>,
        max_events_per_collision: u64,
    ) -> Schedule {
        let mut marks: Vec<(u64, Marks)> = Vec::new();
        let mut add = |c: u64, f: &dyn Fn(&mut Marks)| {
            if c == 0 || c > collisions {
                return;
            }
            match marks.binary_search_by_key(&c, |m| m.0) {
                Ok(i) => f(&mut marks[i].1),
                Err(i) => {
                    let mut m = Marks::default();
                    f(&mut m);
                    marks.insert(i, (c, m));
                }
            }
        };
        if let Some(every) = series {
            let mut c = every;
            while c <= collisions {
                add(c, &|m| m.series = true);
                c += every;
            }
            add(collisions, &|m| m.series = true);
        }
        for &c in samples {
            add(c, &|m| m.sample = true);
        }
        if let Some(f) = frames {
            for k in 1..f as u64 {
                add(k * collisions / (f as u64 - 1), &|m| m.frame = true);
            }
        }
        // The end of the run is always a stopping point.
        add(collisions, &|_| {});
        Schedule {
            at_collisions: marks,
            at_times: sample_times.to_vec(),
            time,
            max_events_per_collision,
        }
    }

    /// Adds profile points at `from`, `from + every`, … up to the end.
    pub fn with_profiles(mut self, from: u64, every: u64) -> Schedule {
        let end = self.at_collisions.last().map_or(0, |m| m.0);
        let mut c = from;
        while c <= end {
            if c > 0 {
                match self.at_collisions.binary_search_by_key(&c, |m| m.0) {
                    Ok(i) => self.at_collisions[i].1.profile = true,
                    Err(i) => self.at_collisions.insert(
                        i,
                        (
                            c,
                            Marks {
                                profile: true,
                                ..Marks::default()
                            },
                        ),
                    ),
                }
            }
            c += every;
        }
        self
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum End {
    /// All its collisions were processed.
    Collisions,
    /// It reached its time limit.
    Time,
    /// Inelastic collapse.
    Collapse(CollapseInfo),
    /// An advance call used up its event budget.
    Budget,
    /// Nothing can collide any more.
    NoCollisions,
    /// Time stopped progressing.
    Stalled,
    /// The library could not allocate what a clock rebase needs.
    OutOfMemory,
    /// An early stop of a kind this program does not know (a newer library).
    Other,
}

impl End {
    /// In words, for the report.
    pub fn describe(&self) -> String {
        match self {
            End::Collisions => "reached its collision count".into(),
            End::Time => "reached its time limit".into(),
            End::Collapse(c) => format!(
                "inelastic collapse at t = {:.6e} (disks {} and {}, {} collisions in a burst below {:.2e} time units)",
                c.time, c.disks.0, c.disks.1, c.burst, c.stall_dt
            ),
            End::Budget => "stopped: event budget exhausted (run.max_events_per_collision)".into(),
            End::NoCollisions => "stopped: no collision can happen any more".into(),
            End::Stalled => "stopped: time stalled".into(),
            End::OutOfMemory => "stopped: out of memory (the clock's rebase could not get its room)".into(),
            End::Other => "stopped early for a reason this program does not know".into(),
        }
    }

    /// Short form for CSV files.
    pub fn code(&self) -> &'static str {
        match self {
            End::Collisions => "collisions",
            End::Time => "time",
            End::Collapse(_) => "collapse",
            End::Budget => "budget",
            End::NoCollisions => "no_collisions",
            End::Stalled => "stalled",
            End::OutOfMemory => "out_of_memory",
            End::Other => "other",
        }
    }

    pub fn from(outcome: Outcome) -> Option<End> {
        match outcome {
            Outcome::Reached => None,
            Outcome::Collapse(c) => Some(End::Collapse(c)),
            Outcome::BudgetExhausted => Some(End::Budget),
            Outcome::NoCollisions { .. } => Some(End::NoCollisions),
            Outcome::Stalled => Some(End::Stalled),
            Outcome::OutOfMemory => Some(End::OutOfMemory),
            // `Outcome` is non-exhaustive: an outcome this program does not know
            // stops the run (the state is consistent either way).
            _ => Some(End::Other),
        }
    }
}

pub fn budget(per_collision: u64, collisions: u64) -> u64 {
    per_collision
        .saturating_mul(collisions)
        .saturating_add(100_000)
}

/// Drives `sim` through the schedule, calling `look` at every stopping point
/// (including the start, with every mark set that the caller asks for there).
/// `look` gets the marks and the simulation; an error from it stops the run, as
/// does a signal ([`crate::signal`]), polled before every call into the engine.
pub fn drive<F>(sim: &mut Simulation, schedule: &Schedule, mut look: F) -> Result<End, String>
where
    F: FnMut(Marks, &Simulation) -> Result<(), String>,
{
    let mut times = schedule.at_times.iter().copied().peekable();
    let per = schedule.max_events_per_collision;
    for &(target, marks) in &schedule.at_collisions {
        loop {
            // Ctrl-C or SIGTERM: stop here (the files being written go).
            crate::signal::check()?;
            let now = sim.collisions();
            if now >= target {
                break;
            }
            let limit = schedule.time;
            let next_time = match (times.peek().copied(), limit) {
                (Some(t), Some(l)) => Some(t.min(l)),
                (Some(t), None) => Some(t),
                (None, l) => l,
            };
            let Some(t) = next_time else {
                let outcome =
                    sim.advance_collisions_bounded(target - now, budget(per, target - now));
                if let Some(end) = End::from(outcome) {
                    return Ok(end);
                }
                break;
            };
            // A time target may fall inside this chunk: keep a copy to redo it.
            let before = sim.clone();
            let outcome = sim.advance_collisions_bounded(target - now, budget(per, target - now));
            let end = End::from(outcome);
            if sim.time() <= t && end.is_none() {
                break;
            }
            if sim.time() < t {
                // Stopped early (collapse, budget) before the time target.
                return Ok(end.expect("an early stop has a reason"));
            }
            *sim = before;
            let outcome = sim
                .advance_to_bounded(t, budget(per, target - now))
                .map_err(|e| format!("internal: {e}"))?;
            if let Some(end) = End::from(outcome) {
                return Ok(end);
            }
            let mut sample = false;
            while times.peek().is_some_and(|&s| s <= t) {
                times.next();
                sample = true;
            }
            let at_limit = Some(t) == limit;
            let marks = Marks {
                sample,
                series: at_limit,
                ..Marks::default()
            };
            if marks.any() {
                look(marks, sim)?;
            }
            if at_limit {
                return Ok(End::Time);
            }
        }
        if marks.any() {
            look(marks, sim)?;
        }
    }
    Ok(End::Collisions)
}

#[cfg(test)]
mod tests {
    use super::*;
    use granular::{Restitution, Scene};

    #[test]
    fn schedule_merges_series_samples_and_frames() {
        let s = Schedule::new(1000, None, Some(300), &[500, 1000], &[], Some(3), 100);
        let at: Vec<u64> = s.at_collisions.iter().map(|m| m.0).collect();
        assert_eq!(at, [300, 500, 600, 900, 1000]);
        let m = |c: u64| s.at_collisions.iter().find(|m| m.0 == c).unwrap().1;
        assert_eq!(
            m(500),
            Marks {
                sample: true,
                frame: true,
                ..Marks::default()
            }
        );
        assert_eq!(
            m(1000),
            Marks {
                series: true,
                sample: true,
                frame: true,
                ..Marks::default()
            }
        );
        assert_eq!(
            m(300),
            Marks {
                series: true,
                ..Marks::default()
            }
        );
    }

    #[test]
    fn profile_points_run_from_their_start_to_the_end() {
        let s = Schedule::new(1000, None, Some(500), &[], &[], None, 100).with_profiles(600, 150);
        let at: Vec<u64> = s
            .at_collisions
            .iter()
            .filter(|m| m.1.profile)
            .map(|m| m.0)
            .collect();
        assert_eq!(at, [600, 750, 900]);
        let rows: Vec<u64> = s
            .at_collisions
            .iter()
            .filter(|m| m.1.series)
            .map(|m| m.0)
            .collect();
        assert_eq!(rows, [500, 1000]);
    }

    #[test]
    fn time_targets_are_hit_exactly_without_changing_the_run() {
        let scene = Scene::lattice(200, 0.25)
            .seed(3)
            .thermalise(2.0)
            .restitution(Restitution::MomentumExchange(0.9));
        let start = Simulation::new(&scene).unwrap();
        let mut reference = start.clone();
        assert_eq!(reference.advance_collisions(700), Outcome::Reached);
        let t = 0.999 * reference.time();
        assert_eq!(reference.advance_collisions(1300), Outcome::Reached);

        let mut sim = start.clone();
        let schedule = Schedule::new(2000, None, Some(500), &[], &[t], None, 100);
        let mut seen = Vec::new();
        let end = drive(&mut sim, &schedule, |m, s| {
            seen.push((m, s.collisions(), s.time()));
            Ok(())
        })
        .unwrap();
        assert_eq!(end, End::Collisions);
        let at_t: Vec<_> = seen.iter().filter(|x| x.0.sample).collect();
        assert_eq!(at_t.len(), 1);
        assert_eq!(at_t[0].2, t, "the sample is at exactly t");
        assert!(at_t[0].1 > 500 && at_t[0].1 < 700);
        let rows: Vec<u64> = seen.iter().filter(|x| x.0.series).map(|x| x.1).collect();
        assert_eq!(rows, [500, 1000, 1500, 2000]);
        assert_eq!(
            sim.state_hash(),
            reference.state_hash(),
            "looking changed the run"
        );
    }
}
