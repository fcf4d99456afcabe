//! Replays: `verify` (a trace against this build) and `diff` (two traces), and the
//! bisection that narrows a divergence down to its exact event.

use super::format::Record;
use super::{
    ulps, Chain, Detail, Divergence, EventKind, Field, Report, Seen, Trace, TraceError,
    VerifyOptions,
};
use crate::{Event, Restitution, Simulation};
use alloc::boxed::Box;
use alloc::format;
use alloc::string::ToString;
use alloc::vec::Vec;

/// Host code that acts on a replayed run after each event (a changed driver, or a
/// planted perturbation). It must act by event number alone: a bisection replays
/// some events more than once, on copies of the simulation.
pub trait Driver {
    /// Called after event `event` (counting from 1) of the replay.
    fn after_event(&mut self, sim: &mut Simulation, event: u64);
}

impl<F: FnMut(&mut Simulation, u64)> Driver for F {
    fn after_event(&mut self, sim: &mut Simulation, event: u64) {
        self(sim, event)
    }
}

#[derive(Clone, Copy, Debug)]
enum Control {
    Law {
        restitution: Restitution,
        tc: f64,
        offset: usize,
    },
    Nudge {
        disk: u64,
        component: u8,
        ulps: i64,
        offset: usize,
    },
}

impl Control {
    /// The same change, bit for bit.
    fn same(&self, other: &Control) -> bool {
        match (*self, *other) {
            (
                Control::Law {
                    restitution: r,
                    tc: t,
                    ..
                },
                Control::Law {
                    restitution: q,
                    tc: u,
                    ..
                },
            ) => {
                let (a, b) = (super::format::law_code(r), super::format::law_code(q));
                a.0 == b.0
                    && a.1.to_bits() == b.1.to_bits()
                    && a.2.map(f64::to_bits) == b.2.map(f64::to_bits)
                    && t.to_bits() == u.to_bits()
            }
            (
                Control::Nudge {
                    disk: d,
                    component: c,
                    ulps: n,
                    ..
                },
                Control::Nudge {
                    disk: e,
                    component: k,
                    ulps: m,
                    ..
                },
            ) => (d, c, n) == (e, k, m),
            _ => false,
        }
    }
}

/// Every law change (and test-only nudge) of a trace, by position.
fn controls(t: &Trace) -> Result<Vec<(u64, Control)>, TraceError> {
    let mut out = Vec::new();
    for r in t.records() {
        let (offset, rec) = r?;
        match rec {
            Record::Law {
                at,
                restitution,
                tc,
            } => out.push((
                at,
                Control::Law {
                    restitution,
                    tc,
                    offset,
                },
            )),
            Record::Nudge {
                at,
                disk,
                component,
                ulps,
            } => out.push((
                at,
                Control::Nudge {
                    disk,
                    component,
                    ulps,
                    offset,
                },
            )),
            _ => {}
        }
    }
    Ok(out)
}

/// One run being regenerated: a simulation, its event count, its trace hash, and
/// the law changes still to make (made just before the next event).
#[derive(Clone)]
struct Side<'c> {
    sim: Simulation,
    events: u64,
    chain: Chain,
    controls: &'c [(u64, Control)],
    next: usize,
    last: Option<Event>,
    time: f64,
    ended: bool,
    /// The trace hash's interval K (0: none).
    hash_every: u64,
}

type Drv<'d> = Option<&'d mut dyn Driver>;

fn reborrow<'a>(d: &'a mut Drv<'_>) -> Option<&'a mut dyn Driver> {
    match d {
        Some(d) => Some(&mut **d),
        None => None,
    }
}

impl<'c> Side<'c> {
    fn start(
        bytes: &[u8],
        offset: usize,
        at: u64,
        chain: Chain,
        controls: &'c [(u64, Control)],
        hash_every: u64,
    ) -> Result<Side<'c>, TraceError> {
        let sim = Simulation::restore(bytes).map_err(|error| TraceError::Checkpoint {
            offset: offset as u64,
            error,
        })?;
        let time = sim.time();
        Ok(Side {
            sim,
            events: at,
            chain,
            controls,
            next: controls.partition_point(|c| c.0 < at),
            last: None,
            time,
            ended: false,
            hash_every,
        })
    }

    /// The trace hash's summary, when event number `events` is a multiple of K.
    fn at_boundary(&mut self) {
        if self.hash_every > 0 && self.events % self.hash_every == 0 {
            self.chain = self.chain.summary(&self.sim);
        }
    }

    /// Makes the law changes recorded after the present event.
    fn apply_pending(&mut self) -> Result<(), TraceError> {
        while let Some(&(at, c)) = self.controls.get(self.next) {
            if at > self.events {
                break;
            }
            self.next += 1;
            match c {
                Control::Law {
                    restitution,
                    tc,
                    offset,
                } => {
                    self.sim
                        .set_restitution(restitution, tc)
                        .map_err(|error| TraceError::Law {
                            offset: offset as u64,
                            error,
                        })?;
                    let (code, value, second) = super::format::law_code(restitution);
                    self.chain = self.chain.law(code, value, second, tc);
                }
                Control::Nudge {
                    disk,
                    component,
                    ulps,
                    offset,
                } => self.nudge(disk, component, ulps, offset)?,
            }
        }
        Ok(())
    }

    #[cfg(feature = "test-hooks")]
    fn nudge(
        &mut self,
        disk: u64,
        component: u8,
        ulps: i64,
        offset: usize,
    ) -> Result<(), TraceError> {
        // (A disk number beyond usize names no disk; it must not wrap to one.)
        let made = usize::try_from(disk)
            .is_ok_and(|d| self.sim.nudge_velocity(d, component as usize, ulps));
        if !made {
            return Err(TraceError::corrupt(
                offset,
                format!(
                    "the nudge names disk {disk}, which does not exist (N = {})",
                    self.sim.n()
                ),
            ));
        }
        self.chain = self.chain.nudge(disk, component, ulps);
        Ok(())
    }

    #[cfg(not(feature = "test-hooks"))]
    fn nudge(&mut self, _: u64, _: u8, _: i64, _: usize) -> Result<(), TraceError> {
        Err(TraceError::Unsupported(
            "the trace holds a test-only velocity nudge, which this build (without the \
             `test-hooks` feature) cannot make"
                .into(),
        ))
    }

    /// One event; false if none could happen.
    fn step(&mut self, driver: Option<&mut dyn Driver>) -> Result<bool, TraceError> {
        if self.ended {
            return Ok(false);
        }
        self.apply_pending()?;
        let s = self.sim.step();
        let Some(ev) = s.event else {
            self.ended = true;
            self.last = None;
            return Ok(false);
        };
        self.events += 1;
        self.time = self.sim.time();
        self.last = Some(ev);
        self.at_boundary();
        if let Some(d) = driver {
            d.after_event(&mut self.sim, self.events);
        }
        Ok(true)
    }

    fn advance_to(&mut self, at: u64, mut driver: Drv<'_>) -> Result<bool, TraceError> {
        if driver.is_some() {
            while self.events < at {
                if !self.step(reborrow(&mut driver))? {
                    return Ok(false);
                }
            }
            return Ok(true);
        }
        // Without a driver, the engine's own loop, in stretches that end at the
        // next trace hash and before the next law change.
        while self.events < at && !self.ended {
            self.apply_pending()?;
            let mut stop = at;
            if let Some(&(c, _)) = self.controls.get(self.next) {
                stop = stop.min(c.max(self.events + 1));
            }
            if let Some(q) = self.events.checked_div(self.hash_every) {
                stop = stop.min((q + 1) * self.hash_every);
            }
            let before = super::recorder::events_of(&self.sim);
            let _ = self
                .sim
                .advance_collisions_bounded(u64::MAX, stop - self.events);
            let done = super::recorder::events_of(&self.sim) - before;
            if done == 0 {
                // Nothing is scheduled (a collapse stops a call after its event).
                self.ended = true;
                self.last = None;
                return Ok(false);
            }
            self.events += done;
            self.time = self.sim.time();
            self.last = None;
            self.at_boundary();
        }
        Ok(!self.ended)
    }

    fn view(&self) -> View<'_> {
        View {
            sim: Some(&self.sim),
            event: if self.ended { None } else { self.last },
            time: if self.ended { f64::NAN } else { self.time },
            known: true,
            ended: self.ended,
        }
    }
}

/// What is known of one run at a point: its state (if at hand) and its last event.
#[derive(Clone, Copy)]
struct View<'a> {
    sim: Option<&'a Simulation>,
    event: Option<Event>,
    time: f64,
    /// Whether `event` and `time` are known (not for a trace of hashes only).
    known: bool,
    ended: bool,
}

/// The first difference between two views, field by field.
struct Found {
    field: Field,
    disk: Option<usize>,
    component: Option<u8>,
    expected: Seen,
    actual: Seen,
    difference: f64,
    ulps: u64,
}

impl Found {
    /// A difference in `field` alone: no disk, component or number to show.
    fn only(field: Field, expected: Seen, actual: Seen) -> Found {
        Found {
            field,
            disk: None,
            component: None,
            expected,
            actual,
            difference: f64::NAN,
            ulps: 0,
        }
    }
}

/// Both sides' values of `field`; their difference where the two are one quantity
/// (not disk numbers or significand bits), and its ulps only for what the run
/// computes (a time, a coordinate): a law's coefficient is a setting, whose ulp
/// distance says nothing.
fn numbers(field: Field, e: &mut Seen, a: &mut Seen, x: f64, y: f64) -> (Field, f64, u64) {
    e.value = x;
    a.value = y;
    match field {
        Field::Time | Field::Velocity | Field::Position => (field, y - x, ulps(x, y)),
        Field::Law => (field, y - x, 0),
        Field::Collisions => (field, y - x, 0),
        _ => (field, f64::NAN, 0),
    }
}

fn compare(e: View<'_>, a: View<'_>) -> Option<Found> {
    let mut se = if e.known {
        Seen::of(e.event.as_ref(), e.time)
    } else {
        Seen::UNKNOWN
    };
    let mut sa = if a.known {
        Seen::of(a.event.as_ref(), a.time)
    } else {
        Seen::UNKNOWN
    };
    let mut disk = None;
    let mut component = None;
    let (field, difference, u) = if e.ended != a.ended {
        (Field::Ended, f64::NAN, 0)
    } else if e.known && a.known && se.kind != sa.kind {
        (Field::Kind, f64::NAN, 0)
    } else if e.known && a.known && se.disks != sa.disks {
        let (x, y) = if se.disks[0] != sa.disks[0] {
            (se.disks[0], sa.disks[0])
        } else {
            (se.disks[1], sa.disks[1])
        };
        let f = |d: Option<usize>| d.map_or(f64::NAN, |d| d as f64);
        numbers(Field::Disks, &mut se, &mut sa, f(x), f(y))
    } else if e.known && a.known && se.time.to_bits() != sa.time.to_bits() {
        numbers(Field::Time, &mut se, &mut sa, e.time, a.time)
    } else if let (Some(x), Some(y)) = (e.sim, a.sim) {
        if x.precision() != y.precision() {
            let b = |s: &Simulation| s.precision().significand_bits() as f64;
            numbers(Field::Precision, &mut se, &mut sa, b(x), b(y))
        } else if x.restitution() != y.restitution() {
            let (cx, px, qx) = super::format::law_code(x.restitution());
            let (cy, py, qy) = super::format::law_code(y.restitution());
            if cx != cy {
                // Two kinds of law: their coefficients are not one quantity.
                (Field::Law, f64::NAN, 0)
            } else if px.to_bits() == py.to_bits() {
                // Only the second parameter (the threshold's v0) differs.
                let q = |v: Option<f64>| v.unwrap_or(f64::NAN);
                numbers(Field::Law, &mut se, &mut sa, q(qx), q(qy))
            } else {
                numbers(Field::Law, &mut se, &mut sa, px, py)
            }
        } else if x.tc().to_bits() != y.tc().to_bits() {
            numbers(Field::Law, &mut se, &mut sa, x.tc(), y.tc())
        } else if let Some((i, c, p, q)) = first_difference(&x.velocities(), &y.velocities()) {
            (disk, component) = (Some(i), Some(c));
            numbers(Field::Velocity, &mut se, &mut sa, p, q)
        } else if let Some((i, c, p, q)) = first_difference(&x.positions(), &y.positions()) {
            (disk, component) = (Some(i), Some(c));
            numbers(Field::Position, &mut se, &mut sa, p, q)
        } else if x.collisions() != y.collisions() {
            numbers(
                Field::Collisions,
                &mut se,
                &mut sa,
                x.collisions() as f64,
                y.collisions() as f64,
            )
        } else if x.state_hash() != y.state_hash() {
            (Field::StateHash, f64::NAN, 0)
        } else {
            return None;
        }
    } else {
        return None;
    };
    Some(Found {
        field,
        disk,
        component,
        expected: se,
        actual: sa,
        difference,
        ulps: u,
    })
}

fn first_difference(p: &[[f64; 2]], q: &[[f64; 2]]) -> Option<(usize, u8, f64, f64)> {
    for (i, (a, b)) in p.iter().zip(q).enumerate() {
        for c in 0..2 {
            if a[c].to_bits() != b[c].to_bits() {
                return Some((i, c as u8, a[c], b[c]));
            }
        }
    }
    None
}

fn divergence(event: u64, last_agreeing: u64, f: Found) -> Divergence {
    Divergence {
        event,
        exact: last_agreeing + 1 == event,
        collision: None,
        last_agreeing,
        field: f.field,
        disk: f.disk,
        component: f.component,
        expected: f.expected,
        actual: f.actual,
        difference: f.difference,
        ulps: f.ulps,
    }
}

/// A divergence seen only through a hash (nothing else at hand to compare).
fn hash_divergence(event: u64, last_agreeing: u64, field: Field) -> Divergence {
    divergence(
        event,
        last_agreeing,
        Found::only(field, Seen::UNKNOWN, Seen::UNKNOWN),
    )
}

/// A recorded item to compare, at a position. The rank orders items at one
/// position as the recorder writes them.
#[derive(Clone, Debug)]
enum Item<'a> {
    Event {
        event: Event,
        time: f64,
    },
    Hash(u64),
    State {
        state_hash: u64,
        chain: Chain,
        bytes: &'a [u8],
        offset: usize,
    },
    End {
        collisions: u64,
        time: f64,
        state_hash: u64,
    },
}

impl Item<'_> {
    fn rank(&self) -> u8 {
        match self {
            Item::Event { .. } => 0,
            Item::Hash(_) => 1,
            Item::State { .. } => 2,
            Item::End { .. } => 3,
        }
    }
}

fn level(d: Detail) -> u8 {
    match d {
        Detail::Hashes => 0,
        Detail::Collisions => 1,
        Detail::Events => 2,
    }
}

/// The items of a trace that are compared at `detail`.
fn items<'t, 'a>(
    t: &'t Trace<'a>,
    detail: Detail,
) -> impl Iterator<Item = Result<(u64, Item<'a>), TraceError>> + 't {
    t.records().filter_map(move |r| {
        let (offset, rec) = match r {
            Ok(x) => x,
            Err(e) => return Some(Err(e)),
        };
        let item = match rec {
            Record::Event { at, event, time } => {
                let keep = match detail {
                    Detail::Hashes => false,
                    Detail::Collisions => matches!(event, Event::Collision { .. }),
                    Detail::Events => true,
                };
                keep.then_some((at, Item::Event { event, time }))
            }
            Record::Hash { at, value } => Some((at, Item::Hash(value))),
            Record::Checkpoint {
                at,
                state_hash,
                chain,
                bytes,
            } => Some((
                at,
                Item::State {
                    state_hash,
                    chain: Chain(chain),
                    bytes,
                    offset,
                },
            )),
            Record::End {
                at,
                collisions,
                time,
                state_hash,
            } => Some((
                at,
                Item::End {
                    collisions,
                    time,
                    state_hash,
                },
            )),
            Record::Law { .. } | Record::Nudge { .. } => None,
        };
        item.map(Ok)
    })
}

/// Whether a regenerated run reproduces a recorded item.
fn reproduces(s: &Side<'_>, item: &Item<'_>) -> bool {
    if s.ended && !matches!(item, Item::End { .. }) {
        return false;
    }
    match *item {
        Item::Event { event, time } => s.last == Some(event) && s.time.to_bits() == time.to_bits(),
        Item::Hash(v) => s.chain.value() == v,
        Item::State {
            state_hash, chain, ..
        } => s.chain == chain && s.sim.state_hash() == state_hash,
        Item::End {
            collisions,
            time,
            state_hash,
        } => {
            s.sim.collisions() == collisions
                && s.sim.time().to_bits() == time.to_bits()
                && s.sim.state_hash() == state_hash
        }
    }
}

/// Where both runs last agreed in full state: a checkpoint (or the initial state)
/// each can restart from.
#[derive(Clone, Copy)]
struct Anchor<'a> {
    at: u64,
    bytes: &'a [u8],
    offset: usize,
    chain: Chain,
}

/// Narrows a divergence seen at `p` to the first event after which the states of
/// the two runs differ: both restart from their anchors (at one position, with
/// equal state hashes) and are bisected over state hashes. Each run must reproduce
/// its own record at `p` (`check_a`, `check_b`), so the runs bisected are the ones
/// compared; otherwise (a run this build cannot regenerate) there is no answer.
#[allow(clippy::too_many_arguments)]
fn bisect(
    a: Side<'_>,
    b: Side<'_>,
    p: u64,
    mut drv_b: Drv<'_>,
    check_a: &dyn Fn(&Side<'_>) -> bool,
    check_b: &dyn Fn(&Side<'_>) -> bool,
) -> Result<Option<Divergence>, TraceError> {
    if a.events != b.events || a.events >= p || a.sim.state_hash() != b.sim.state_hash() {
        return Ok(None);
    }
    // Event p stepped on its own, so that its event is at hand to check.
    let (mut a_hi, mut b_hi) = (a.clone(), b.clone());
    a_hi.advance_to(p - 1, None)?;
    a_hi.step(None)?;
    b_hi.advance_to(p - 1, reborrow(&mut drv_b))?;
    b_hi.step(reborrow(&mut drv_b))?;
    let same = |x: &Side<'_>, y: &Side<'_>| {
        !x.ended && !y.ended && x.sim.state_hash() == y.sim.state_hash()
    };
    if !check_a(&a_hi) || !check_b(&b_hi) || same(&a_hi, &b_hi) {
        return Ok(None);
    }
    // Invariant: the states agree at lo (the sides held) and differ at hi.
    let (mut lo_a, mut lo_b, mut hi) = (a, b, p);
    while hi - lo_a.events > 1 {
        let mid = lo_a.events + (hi - lo_a.events) / 2;
        let (mut ma, mut mb) = (lo_a.clone(), lo_b.clone());
        ma.advance_to(mid, None)?;
        mb.advance_to(mid, reborrow(&mut drv_b))?;
        if same(&ma, &mb) {
            (lo_a, lo_b) = (ma, mb);
        } else {
            hi = mid;
        }
    }
    let last = lo_a.events;
    lo_a.step(None)?;
    lo_b.step(reborrow(&mut drv_b))?;
    let found = compare(lo_a.view(), lo_b.view());
    Ok(found.map(|f| {
        let mut d = divergence(hi, last, f);
        d.exact = true;
        d
    }))
}

/// One run's collisions in order, with the event number of each: recorded, or
/// regenerated by this build.
enum Collisions<'t, 'a, 'c> {
    Recorded(Box<dyn Iterator<Item = Result<(u64, Item<'a>), TraceError>> + 't>),
    Replayed(Box<Side<'c>>),
}

impl Collisions<'_, '_, '_> {
    fn next(&mut self) -> Result<Option<(u64, Event, f64)>, TraceError> {
        match self {
            Collisions::Recorded(it) => {
                for r in it.by_ref() {
                    if let (at, Item::Event { event, time }) = r? {
                        return Ok(Some((at, event, time)));
                    }
                }
                Ok(None)
            }
            Collisions::Replayed(s) => loop {
                if !s.step(None)? {
                    return Ok(None);
                }
                if let Some(ev @ Event::Collision { .. }) = s.last {
                    return Ok(Some((s.events, ev, s.time)));
                }
            },
        }
    }
}

/// A trace's collisions: the recorded ones, or (a trace of hashes only) its run
/// regenerated by this build after verifying it against the trace (`which` names
/// it in errors).
fn collisions_of<'t, 'a, 'c>(
    t: &'t Trace<'a>,
    controls: &'c [(u64, Control)],
    which: &str,
    options: &VerifyOptions,
) -> Result<Collisions<'t, 'a, 'c>, TraceError> {
    if t.header().detail != Detail::Hashes {
        return Ok(Collisions::Recorded(Box::new(items(t, Detail::Collisions))));
    }
    replay_checked(t, which, options)?;
    Ok(Collisions::Replayed(Box::new(Side::start(
        t.initial_checkpoint(),
        0,
        0,
        Chain::START,
        controls,
        t.header().hash_every,
    )?)))
}

fn unordered(e: &Event) -> (usize, usize) {
    match *e {
        Event::Collision { a, b } => (a.min(b), a.max(b)),
        _ => (usize::MAX, usize::MAX),
    }
}

/// Compares runs of different precisions collision by collision (their cell
/// crossings and renewed predictions need not match, nor do their states): the
/// recorded collisions if both traces have them, else both runs regenerated by
/// this build, each first verified against its own trace.
fn diff_by_collisions(
    a: &Trace<'_>,
    b: &Trace<'_>,
    ca: &[(u64, Control)],
    cb: &[(u64, Control)],
    mut report: Report,
    options: &VerifyOptions,
) -> Result<Report, TraceError> {
    let mut sa = collisions_of(a, ca, "first", options)?;
    let mut sb = collisions_of(b, cb, "second", options)?;
    let (na, nb) = (end_collisions(a)?, end_collisions(b)?);
    if let Some(tol) = options.tolerance {
        let n = a.initial()?.n();
        return within_tolerance(&mut sa, &mut sb, na.min(nb), na != nb, n, tol, report);
    }
    let mut last = 0u64;
    let mut c = 0u64;
    while c < na.min(nb) {
        let (x, y) = (sa.next()?, sb.next()?);
        c += 1;
        let found = match (x, y) {
            (Some((ea, e, t)), Some((_, f, u)))
                if unordered(&e) == unordered(&f) && t.to_bits() == u.to_bits() =>
            {
                last = ea;
                report.event_records += 1;
                report.events = ea;
                continue;
            }
            (Some((ea, e, t)), Some((_, f, u))) => {
                let v = |ev: Event, time: f64| View {
                    sim: None,
                    event: Some(ev),
                    time,
                    known: true,
                    ended: false,
                };
                let sorted = |ev: Event| {
                    let (p, q) = unordered(&ev);
                    Event::Collision { a: p, b: q }
                };
                (ea, compare(v(sorted(e), t), v(sorted(f), u)))
            }
            (Some((ea, e, t)), None) => (ea, Some(ended(Seen::of(Some(&e), t), Seen::UNKNOWN))),
            (None, Some((_, f, u))) => {
                (last + 1, Some(ended(Seen::UNKNOWN, Seen::of(Some(&f), u))))
            }
            (None, None) => break,
        };
        if let (at, Some(f)) = found {
            let mut d = divergence(at, last, f);
            d.exact = true;
            d.collision = Some(c);
            report.divergence = Some(d);
            return Ok(report);
        }
    }
    if na != nb {
        let f = ended(Seen::UNKNOWN, Seen::UNKNOWN);
        let mut d = divergence(last + 1, last, f);
        d.exact = true;
        d.collision = Some(na.min(nb) + 1);
        report.divergence = Some(d);
    }
    Ok(report)
}

/// [`diff_by_collisions`] with a tolerance: collisions with the same pair count as
/// the same while their relative time difference is at most `tol` (relative to
/// the later of the time and the time of the first N/2 collisions, as
/// `foreign::compare_log` measures it). The report says how far the pairs agree
/// and how the time difference grew over them; the divergence is the first
/// collision whose pair differs or whose time is beyond the tolerance.
#[allow(clippy::too_many_arguments)]
fn within_tolerance(
    sa: &mut Collisions<'_, '_, '_>,
    sb: &mut Collisions<'_, '_, '_>,
    both: u64,
    lengths_differ: bool,
    n: usize,
    tol: f64,
    mut report: Report,
) -> Result<Report, TraceError> {
    let (mut xa, mut xb) = (Vec::new(), Vec::new());
    for _ in 0..both {
        match (sa.next()?, sb.next()?) {
            (Some(x), Some(y)) => {
                xa.push(x);
                xb.push(y);
            }
            _ => break,
        }
    }
    let unit = xb
        .get(n / 2)
        .or(xb.last())
        .map_or(1.0, |r| libm::fabs(r.2))
        .max(f64::MIN_POSITIVE);
    let floor = super::foreign::FLOOR;
    let (mut m, mut largest_step) = (0.0f64, 0.0f64);
    let mut growth = Vec::new();
    let mut pairs = 0u64;
    let mut first: Option<(u64, Found, u64)> = None;
    let mut last = 0u64;
    for (k, (x, y)) in xa.iter().zip(&xb).enumerate() {
        let c = k as u64 + 1;
        let sorted = |ev: Event| {
            let (p, q) = unordered(&ev);
            Event::Collision { a: p, b: q }
        };
        let v = |ev: Event, time: f64| View {
            sim: None,
            event: Some(sorted(ev)),
            time,
            known: true,
            ended: false,
        };
        if unordered(&x.1) != unordered(&y.1) {
            if first.is_none() {
                first = compare(v(x.1, x.2), v(y.1, y.2)).map(|f| (x.0, f, c));
            }
            break;
        }
        pairs = c;
        let rel = libm::fabs(y.2 - x.2) / libm::fabs(y.2).max(unit);
        largest_step = largest_step.max(rel / m.max(floor));
        m = m.max(rel);
        if c.is_power_of_two() {
            growth.push((c, m));
        }
        if first.is_none() {
            if rel > tol {
                let mut f = compare(v(x.1, x.2), v(y.1, y.2))
                    .unwrap_or_else(|| Found::only(Field::Time, Seen::UNKNOWN, Seen::UNKNOWN));
                f.field = Field::Time;
                first = Some((x.0, f, c));
            } else {
                last = x.0;
                report.event_records += 1;
                report.events = x.0;
            }
        }
    }
    if growth.last().map(|g| g.0) != Some(pairs) && pairs > 0 {
        growth.push((pairs, m));
    }
    report.tolerance = Some(super::ToleranceReport {
        tolerance: tol,
        pairs_agreeing: pairs,
        growth,
        largest_step,
    });
    if let Some((at, f, c)) = first {
        let mut d = divergence(at, last, f);
        d.exact = true;
        d.collision = Some(c);
        report.divergence = Some(d);
    } else if lengths_differ || (xa.len() as u64) < both {
        let mut d = divergence(last + 1, last, ended(Seen::UNKNOWN, Seen::UNKNOWN));
        d.exact = true;
        d.collision = Some(xa.len() as u64 + 1);
        report.divergence = Some(d);
    }
    Ok(report)
}

fn ended(expected: Seen, actual: Seen) -> Found {
    Found::only(Field::Ended, expected, actual)
}

fn end_collisions(t: &Trace<'_>) -> Result<u64, TraceError> {
    for r in t.records() {
        if let (_, Record::End { collisions, .. }) = r? {
            // Collisions since time zero, less those before the trace started.
            let before = t.initial()?.collisions();
            return Ok(collisions - before.min(collisions));
        }
    }
    Ok(0)
}

/// A trace this build must replay before its run can stand for the recorded one.
fn replay_checked(t: &Trace<'_>, which: &str, options: &VerifyOptions) -> Result<(), TraceError> {
    match run_verify(t, None, options)?.divergence {
        None => Ok(()),
        Some(d) => Err(TraceError::Unsupported(format!(
            "the {which} trace records only hashes and does not replay with this build ({d}); \
             record both with --every-collision to compare them across precisions"
        ))),
    }
}

/// The checks [`verify`] and [`diff`] both make before they replay anything (one
/// routine for both): the trace's length within the budget of `options` (by
/// default what its records account for, [`Trace::provable_events`]); every law
/// change and nudge accepted as a replay would make it, in order, on a copy of the
/// initial state; every checkpoint restored ([`Simulation::restore`], which checks
/// its checksum and the state) and found to be the state its record claims (its
/// precision, state hash and event count); and, in a trace of collisions or
/// events, as many collision records as the end record counts. A refusal names
/// the record's byte offset.
pub fn validate(trace: &Trace<'_>, options: &VerifyOptions) -> Result<(), TraceError> {
    validated(trace, options).map(|_| ())
}

/// [`validate`], returning the trace's law changes and nudges.
fn validated(t: &Trace<'_>, options: &VerifyOptions) -> Result<Vec<(u64, Control)>, TraceError> {
    let (budget, why) = match options.max_events {
        Some(n) => (n, format!("the limit given is {n} events")),
        None => (t.provable_events(), t.proof()),
    };
    if t.events() > budget {
        return Err(TraceError::Unproven {
            offset: t.end_offset() as u64,
            claimed: t.events(),
            budget,
            why,
        });
    }
    let header = t.header();
    let initial = t.initial()?;
    let (events0, collisions0) = (super::recorder::events_of(&initial), initial.collisions());
    let ctl = controls(t)?;
    // Every change, made as a replay makes it (the same code refuses it).
    let mut scratch = Side::start(t.initial_checkpoint(), 0, 0, Chain::START, &ctl, 0)?;
    scratch.events = u64::MAX;
    scratch.apply_pending()?;
    drop(scratch);
    for r in t.records() {
        let (offset, rec) = r?;
        match rec {
            Record::Checkpoint {
                at,
                state_hash,
                bytes,
                ..
            } => {
                let bad = |m: alloc::string::String| {
                    TraceError::corrupt(offset, format!("the checkpoint after event {at} {m}"))
                };
                let sim = Simulation::restore(bytes).map_err(|error| TraceError::Checkpoint {
                    offset: offset as u64,
                    error,
                })?;
                if sim.precision() != header.precision {
                    return Err(bad(format!(
                        "holds a state of {} significand bits in a trace of {}",
                        sim.precision().significand_bits(),
                        header.precision.significand_bits()
                    )));
                }
                let h = sim.state_hash();
                if h != state_hash {
                    return Err(bad(format!(
                        "holds a state of hash {h:#018x}, its record claims {state_hash:#018x}"
                    )));
                }
                let e = super::recorder::events_of(&sim).checked_sub(events0);
                if e != Some(at) {
                    return Err(bad(match e {
                        Some(e) => format!("holds the state after event {e}"),
                        None => "holds a state from before the trace's start".into(),
                    }));
                }
            }
            Record::End { collisions, .. } => {
                let since = collisions.checked_sub(collisions0).ok_or_else(|| {
                    TraceError::corrupt(
                        offset,
                        format!(
                            "the end record counts {collisions} collisions since time zero, fewer \
                             than the initial state's {collisions0}"
                        ),
                    )
                })?;
                if header.detail != Detail::Hashes && since != t.collision_records() {
                    return Err(TraceError::corrupt(
                        offset,
                        format!(
                            "the end record counts {since} collisions since the start, but this \
                             trace of every {} records {}",
                            if header.detail == Detail::Events {
                                "event"
                            } else {
                                "collision"
                            },
                            t.collision_records()
                        ),
                    ));
                }
            }
            _ => {}
        }
    }
    Ok(ctl)
}

/// Replays `trace` with this build and compares everything it recorded, after
/// [`validate`] with the default options.
pub fn verify(trace: &Trace<'_>) -> Result<Report, TraceError> {
    verify_with_options(trace, &VerifyOptions::default())
}

/// As [`verify`], within the limits of `options`.
pub fn verify_with_options(
    trace: &Trace<'_>,
    options: &VerifyOptions,
) -> Result<Report, TraceError> {
    let mut r = run_verify(trace, None, options)?;
    explain(
        &mut r,
        &trace.header().library,
        super::library_version(),
        options,
    );
    Ok(r)
}

/// As [`verify`], with `driver` acting on the replay after every event (the host's
/// changed code, or a planted perturbation). A divergence is narrowed by bisection
/// against a replay without the driver, so it is found at its exact event even
/// when only hashes were recorded.
pub fn verify_with(trace: &Trace<'_>, driver: &mut dyn Driver) -> Result<Report, TraceError> {
    let options = VerifyOptions::default();
    let mut r = run_verify(trace, Some(driver), &options)?;
    explain(
        &mut r,
        &trace.header().library,
        super::library_version(),
        &options,
    );
    Ok(r)
}

fn new_report() -> Report {
    Report {
        events: 0,
        event_records: 0,
        hashes: 0,
        state_hashes: 0,
        divergence: None,
        notes: Vec::new(),
        explained: Vec::new(),
        last_agreeing_checkpoint: None,
        tolerance: None,
    }
}

/// Names the deliberate trajectory changes between the libraries of two runs that
/// diverged.
fn explain(report: &mut Report, older: &str, newer: &str, options: &VerifyOptions) {
    if report.divergence.is_some() {
        report.explained = super::changes::between(older, newer, options.changes)
            .into_iter()
            .copied()
            .collect();
    }
}

fn run_verify(
    trace: &Trace<'_>,
    mut driver: Drv<'_>,
    options: &VerifyOptions,
) -> Result<Report, TraceError> {
    let ctl = validated(trace, options)?;
    let k = trace.header().hash_every;
    let mut anchor = match options.from {
        None | Some(0) => Anchor {
            at: 0,
            bytes: trace.initial_checkpoint(),
            offset: 0,
            chain: Chain::START,
        },
        Some(e) => checkpoint_after(trace, e)?,
    };
    let mut side = Side::start(
        anchor.bytes,
        anchor.offset,
        anchor.at,
        anchor.chain,
        &ctl,
        k,
    )?;
    let mut report = new_report();
    let mut agree = anchor.at;
    let from = anchor.at;
    report.events = from;
    let detail = trace.header().detail;
    for r in items(trace, detail) {
        let (at, item) = r?;
        // Everything up to the starting checkpoint is where the replay starts.
        if (at, item.rank()) <= (from, 2) && from > 0 {
            continue;
        }
        let mut seen: Option<Divergence> = None;
        if detail == Detail::Hashes
            && side.events < at
            && !side.advance_to(at, reborrow(&mut driver))?
        {
            let mut d = divergence(side.events + 1, agree, compare_found(&side, &item));
            d.field = Field::Ended;
            seen = Some(d);
        }
        while side.events < at && seen.is_none() {
            if !side.step(reborrow(&mut driver))? {
                let mut d = divergence(side.events + 1, agree, compare_found(&side, &item));
                d.field = Field::Ended;
                seen = Some(d);
            } else if detail != Detail::Hashes
                && matches!(side.last, Some(Event::Collision { .. }))
                && !(side.events == at && matches!(item, Item::Event { .. }))
            {
                // A collision where the trace recorded none.
                let found = Found::only(
                    Field::Kind,
                    Seen::UNKNOWN,
                    Seen::of(side.last.as_ref(), side.time),
                );
                seen = Some(divergence(side.events, agree, found));
            } else if detail == Detail::Collisions && side.events < at {
                agree = side.events;
            }
        }
        if seen.is_none() {
            if let Item::End { .. } = item {
                side.apply_pending()?;
            }
            if reproduces(&side, &item) {
                agree = at;
                report.events = at;
                match item {
                    Item::Event { .. } => report.event_records += 1,
                    Item::Hash(_) => report.hashes += 1,
                    Item::State {
                        bytes,
                        offset,
                        chain,
                        ..
                    } => {
                        report.state_hashes += 1;
                        anchor = Anchor {
                            at,
                            bytes,
                            offset,
                            chain,
                        };
                    }
                    Item::End { .. } => report.state_hashes += 1,
                }
                continue;
            }
            seen = Some(divergence(at, agree, compare_found(&side, &item)));
        }
        let mut d = seen.unwrap_or_else(|| hash_divergence(at, agree, Field::TraceHash));
        report.events = agree;
        report.last_agreeing_checkpoint = Some(anchor.at);
        // With a driver, the recorded run can be told from the checked one: a
        // replay without the driver must reproduce the record at the divergence.
        if driver.is_some() {
            let p = d.event;
            let start = || {
                Side::start(
                    anchor.bytes,
                    anchor.offset,
                    anchor.at,
                    anchor.chain,
                    &ctl,
                    k,
                )
            };
            let rec = item.clone();
            let check_ref = move |s: &Side<'_>| s.events < at || reproduces(s, &rec);
            if let Some(exact) = bisect(
                start()?,
                start()?,
                p,
                reborrow(&mut driver),
                &check_ref,
                &|_| true,
            )? {
                d = exact;
            } else {
                report.notes.push(format!(
                    "this build without the driver does not reproduce the recording by event {p}: \
                     the build itself differs from the one that recorded"
                ));
            }
        }
        report.divergence = Some(d);
        return Ok(report);
    }
    Ok(report)
}

/// The checkpoint a trace recorded after event `at`, to replay from.
fn checkpoint_after<'a>(t: &Trace<'a>, at: u64) -> Result<Anchor<'a>, TraceError> {
    let mut have = Vec::new();
    for r in t.records() {
        if let (
            offset,
            Record::Checkpoint {
                at: e,
                chain,
                bytes,
                ..
            },
        ) = r?
        {
            if e == at {
                return Ok(Anchor {
                    at,
                    bytes,
                    offset,
                    chain: Chain(chain),
                });
            }
            have.push(e);
        }
    }
    let list = match have.len() {
        0 => "it holds none (only the initial state, event 0)".to_string(),
        n if n <= 8 => format!(
            "its checkpoints are after events {}",
            have.iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
        n => format!(
            "its {n} checkpoints are after events {}, {}, … {}",
            have[0],
            have[1],
            have[n - 1]
        ),
    };
    Err(TraceError::Unsupported(format!(
        "the trace has no checkpoint after event {at} to replay from: {list}"
    )))
}

/// The difference between a replay and a recorded item.
fn compare_found(side: &Side<'_>, item: &Item<'_>) -> Found {
    let replay = side.view();
    let mut replay_no_event = replay;
    replay_no_event.known = false;
    let hash_only = |field| {
        Found::only(
            field,
            Seen::UNKNOWN,
            Seen::of(replay.event.as_ref(), replay.time),
        )
    };
    match *item {
        Item::Event { event, time } => {
            let rec = View {
                sim: None,
                event: Some(event),
                time,
                known: true,
                ended: false,
            };
            compare(
                rec,
                View {
                    sim: None,
                    ..replay
                },
            )
            .unwrap_or_else(|| hash_only(Field::StateHash))
        }
        Item::Hash(_) => hash_only(Field::TraceHash),
        Item::State { bytes, .. } => match Simulation::restore(bytes) {
            Ok(sim) => {
                let rec = View {
                    sim: Some(&sim),
                    event: None,
                    time: f64::NAN,
                    known: false,
                    ended: false,
                };
                let mut f =
                    compare(rec, replay_no_event).unwrap_or_else(|| hash_only(Field::TraceHash));
                f.actual.kind = EventKind::of(replay.event.as_ref());
                f
            }
            Err(_) => hash_only(Field::StateHash),
        },
        Item::End {
            collisions, time, ..
        } => {
            if side.ended {
                hash_only(Field::Ended)
            } else if side.sim.collisions() != collisions {
                let mut f = hash_only(Field::Collisions);
                f.expected.value = collisions as f64;
                f.actual.value = side.sim.collisions() as f64;
                f.difference = f.actual.value - f.expected.value;
                f
            } else if side.sim.time().to_bits() != time.to_bits() {
                let mut f = hash_only(Field::Time);
                f.expected.value = time;
                f.actual.value = side.sim.time();
                f.difference = f.actual.value - time;
                f.ulps = ulps(time, f.actual.value);
                f
            } else {
                hash_only(Field::StateHash)
            }
        }
    }
}

/// The difference between two recorded items at one position.
fn item_found(a: &Item<'_>, b: &Item<'_>) -> Found {
    let none = |field| Found::only(field, Seen::UNKNOWN, Seen::UNKNOWN);
    let ev = |e: Option<Event>, t: f64| View {
        sim: None,
        event: e,
        time: t,
        known: true,
        ended: false,
    };
    match (a, b) {
        (Item::Event { event: e, time: t }, Item::Event { event: f, time: u }) => {
            compare(ev(Some(*e), *t), ev(Some(*f), *u)).unwrap_or_else(|| none(Field::StateHash))
        }
        (Item::State { bytes: x, .. }, Item::State { bytes: y, .. }) => {
            match (Simulation::restore(x), Simulation::restore(y)) {
                (Ok(x), Ok(y)) => {
                    let v = |s| View {
                        sim: Some(s),
                        event: None,
                        time: f64::NAN,
                        known: false,
                        ended: false,
                    };
                    compare(v(&x), v(&y)).unwrap_or_else(|| none(Field::TraceHash))
                }
                _ => none(Field::StateHash),
            }
        }
        (
            Item::End {
                collisions: c,
                time: t,
                ..
            },
            Item::End {
                collisions: d,
                time: u,
                ..
            },
        ) => {
            let mut f = none(Field::StateHash);
            if c != d {
                f.field = Field::Collisions;
                (f.expected.value, f.actual.value) = (*c as f64, *d as f64);
                f.difference = f.actual.value - f.expected.value;
            } else if t.to_bits() != u.to_bits() {
                f.field = Field::Time;
                (f.expected.value, f.actual.value) = (*t, *u);
                f.difference = u - t;
                f.ulps = ulps(*t, *u);
            }
            f
        }
        (Item::Event { event, time }, _) => Found {
            expected: Seen::of(Some(event), *time),
            ..none(Field::Kind)
        },
        (_, Item::Event { event, time }) => Found {
            actual: Seen::of(Some(event), *time),
            ..none(Field::Kind)
        },
        (Item::End { .. }, _) | (_, Item::End { .. }) => none(Field::Ended),
        _ => none(Field::TraceHash),
    }
}

/// Whether two recorded items (of runs of one precision) agree.
fn items_agree(a: &Item<'_>, b: &Item<'_>) -> bool {
    match (a, b) {
        (Item::Event { event: e, time: t }, Item::Event { event: f, time: u }) => {
            e == f && t.to_bits() == u.to_bits()
        }
        (Item::Hash(x), Item::Hash(y)) => x == y,
        (
            Item::State {
                state_hash: x,
                chain: c,
                ..
            },
            Item::State {
                state_hash: y,
                chain: d,
                ..
            },
        ) => c == d && x == y,
        (
            Item::End {
                collisions: c,
                time: t,
                state_hash: x,
            },
            Item::End {
                collisions: d,
                time: u,
                state_hash: y,
            },
        ) => c == d && t.to_bits() == u.to_bits() && x == y,
        _ => false,
    }
}

/// Compares two traces: everything both recorded at the same points, then, at a
/// difference, narrows it down by regenerating both runs (each with its own law
/// changes) with this build.
pub fn diff(a: &Trace<'_>, b: &Trace<'_>) -> Result<Report, TraceError> {
    diff_with_options(a, b, &VerifyOptions::default())
}

/// As [`diff`], within the limits of `options`. Both traces are first checked as
/// [`verify`] checks them ([`validate`], `a` first).
pub fn diff_with_options(
    a: &Trace<'_>,
    b: &Trace<'_>,
    options: &VerifyOptions,
) -> Result<Report, TraceError> {
    let (ca, cb) = (validated(a, options)?, validated(b, options)?);
    let mut report = diff_traces(a, b, &ca, &cb, options)?;
    law_difference(a, b, &ca, &cb, &mut report);
    if let (Some(c), Some(d)) = (report.last_agreeing_checkpoint, &report.divergence) {
        // A law difference may place the divergence before the checkpoint found.
        if d.last_agreeing < c {
            report.last_agreeing_checkpoint = Some(0);
        }
    }
    explain(
        &mut report,
        &a.header().library,
        &b.header().library,
        options,
    );
    Ok(report)
}

/// The first law change (or nudge) one trace makes and the other does not, at
/// `event` (the change made after event `event − 1`).
fn first_control_difference(
    ca: &[(u64, Control)],
    cb: &[(u64, Control)],
) -> Option<(u64, Option<Control>, Option<Control>)> {
    let n = ca.len().max(cb.len());
    (0..n).find_map(|i| match (ca.get(i), cb.get(i)) {
        (Some(x), Some(y)) if x.0 == y.0 && x.1.same(&y.1) => None,
        (Some(x), Some(y)) if x.0 == y.0 => Some((x.0 + 1, Some(x.1), Some(y.1))),
        (Some(x), Some(y)) if x.0 < y.0 => Some((x.0 + 1, Some(x.1), None)),
        (Some(_), Some(y)) => Some((y.0 + 1, None, Some(y.1))),
        (Some(x), None) => Some((x.0 + 1, Some(x.1), None)),
        (None, Some(y)) => Some((y.0 + 1, None, Some(y.1))),
        (None, None) => None,
    })
}

/// A run's collision law in force just before `event`.
fn law_before(t: &Trace<'_>, ctl: &[(u64, Control)], event: u64) -> Option<(Restitution, f64)> {
    let mut law = t.initial().ok().map(|s| (s.restitution(), s.tc()))?;
    for &(at, c) in ctl {
        if at >= event {
            break;
        }
        if let Control::Law {
            restitution, tc, ..
        } = c
        {
            law = (restitution, tc);
        }
    }
    Some(law)
}

/// The runs were asked to change their law (or velocities) differently: where
/// that comes before every divergence found in what was recorded, it is the
/// divergence (the records can agree past it only if they do not show it).
fn law_difference(
    a: &Trace<'_>,
    b: &Trace<'_>,
    ca: &[(u64, Control)],
    cb: &[(u64, Control)],
    report: &mut Report,
) {
    let Some((event, x, y)) = first_control_difference(ca, cb) else {
        return;
    };
    if a.header().precision != b.header().precision {
        return;
    }
    let last_agreeing = match &report.divergence {
        Some(d) if d.event <= event => return,
        Some(d) => d.last_agreeing.min(event - 1),
        None => event - 1,
    };
    let nudge = |c: Option<Control>| match c {
        Some(Control::Nudge {
            disk, component, ..
        }) => Some((disk, component)),
        _ => None,
    };
    let mut f = Found::only(Field::Law, Seen::UNKNOWN, Seen::UNKNOWN);
    if let Some((disk, component)) = nudge(x).or(nudge(y)) {
        f.field = Field::Velocity;
        f.disk = usize::try_from(disk).ok();
        f.component = Some(component);
    } else if let (Some(la), Some(lb)) = (law_before(a, ca, event), law_before(b, cb, event)) {
        // The laws in force for the event, compared as the state views compare them.
        let ((ka, pa, qa), (kb, pb, qb)) =
            (super::format::law_code(la.0), super::format::law_code(lb.0));
        let (x, y) = if ka != kb {
            (f64::NAN, f64::NAN)
        } else if pa.to_bits() != pb.to_bits() {
            (pa, pb)
        } else if qa.map(f64::to_bits) != qb.map(f64::to_bits) {
            (qa.unwrap_or(f64::NAN), qb.unwrap_or(f64::NAN))
        } else {
            (la.1, lb.1)
        };
        if !x.is_nan() && !y.is_nan() {
            (f.expected.value, f.actual.value) = (x, y);
            f.difference = y - x;
        }
    }
    let mut d = divergence(event, last_agreeing, f);
    report.events = report.events.min(last_agreeing);
    d.exact = last_agreeing + 1 == event;
    report.notes.push(format!(
        "the traces record different law changes (or nudges) after event {}",
        event - 1
    ));
    report.divergence = Some(d);
}

fn diff_traces(
    a: &Trace<'_>,
    b: &Trace<'_>,
    ca: &[(u64, Control)],
    cb: &[(u64, Control)],
    options: &VerifyOptions,
) -> Result<Report, TraceError> {
    let mut report = new_report();
    let (ha, hb) = (a.header(), b.header());
    let same_precision = ha.precision == hb.precision;
    if !same_precision {
        report.notes.push(format!(
            "the traces differ in precision ({} and {} significand bits): their states are never \
             equal bit for bit, so the runs are compared collision by collision ({})",
            ha.precision.significand_bits(),
            hb.precision.significand_bits(),
            match options.tolerance {
                Some(t) => format!("pairs, and times to a relative difference of {t:e}"),
                None => "pairs and time bits".into(),
            }
        ));
    }
    if ha.library != hb.library {
        report.notes.push(format!(
            "recorded by libgranular {} and {}",
            ha.library, hb.library
        ));
    }
    // What the runs were asked to do, field by field, before their trajectories.
    let asked = |name: &str, x: alloc::string::String, y: alloc::string::String| {
        (x != y).then(|| format!("{name}: {x} -> {y}"))
    };
    let d = |d: Detail| format!("{d:?}").to_lowercase();
    report.notes.extend(
        [
            asked("detail", d(ha.detail), d(hb.detail)),
            asked(
                "hash_every",
                ha.hash_every.to_string(),
                hb.hash_every.to_string(),
            ),
            asked(
                "checkpoint_every",
                ha.checkpoint_every.to_string(),
                hb.checkpoint_every.to_string(),
            ),
        ]
        .into_iter()
        .flatten(),
    );
    report.notes.extend(scene_differences(&ha.scene, &hb.scene));
    if same_precision && options.tolerance.is_some() {
        report.notes.push(
            "the tolerance applies to runs of different precisions: runs of one precision \
             are compared bit for bit"
                .into(),
        );
    }
    if !same_precision {
        return diff_by_collisions(a, b, ca, cb, report, options);
    }
    // The initial states.
    if ha.initial_hash != hb.initial_hash {
        let (sa, sb) = (a.initial()?, b.initial()?);
        let v = |s| View {
            sim: Some(s),
            event: None,
            time: f64::NAN,
            known: false,
            ended: false,
        };
        let f = compare(v(&sa), v(&sb)).unwrap_or(state_hash_found());
        let mut d = divergence(0, 0, f);
        d.exact = true;
        report.divergence = Some(d);
        return Ok(report);
    }
    let detail = if level(ha.detail) <= level(hb.detail) {
        ha.detail
    } else {
        hb.detail
    };
    let mut ia = items(a, detail).peekable();
    let mut ib = items(b, detail).peekable();
    let mut anchors = (
        Anchor {
            at: 0,
            bytes: a.initial_checkpoint(),
            offset: 0,
            chain: Chain::START,
        },
        Anchor {
            at: 0,
            bytes: b.initial_checkpoint(),
            offset: 0,
            chain: Chain::START,
        },
    );
    let mut agree = 0u64;
    loop {
        let na = ia.peek().cloned().transpose()?;
        let nb = ib.peek().cloned().transpose()?;
        let key = |x: &Option<(u64, Item<'_>)>| x.as_ref().map(|(at, i)| (*at, i.rank()));
        let (ka, kb) = (key(&na), key(&nb));
        let (p, ia_item, ib_item) = match (na, nb) {
            (None, None) => break,
            (Some((at, x)), Some((_, y))) if ka == kb => {
                ia.next();
                ib.next();
                if items_agree(&x, &y) {
                    agree = at;
                    report.events = at;
                    match (&x, &y) {
                        (Item::Event { .. }, _) => report.event_records += 1,
                        (Item::Hash(_), _) => report.hashes += 1,
                        (
                            Item::State {
                                bytes,
                                offset,
                                chain,
                                ..
                            },
                            Item::State {
                                bytes: yb,
                                offset: yo,
                                ..
                            },
                        ) => {
                            report.state_hashes += 1;
                            anchors = (
                                Anchor {
                                    at,
                                    bytes,
                                    offset: *offset,
                                    chain: *chain,
                                },
                                Anchor {
                                    at,
                                    bytes: yb,
                                    offset: *yo,
                                    chain: *chain,
                                },
                            );
                        }
                        _ => report.state_hashes += 1,
                    }
                    continue;
                }
                (at, Some(x), Some(y))
            }
            (x, y) => {
                // The item first in order has no counterpart in the other trace.
                let a_first = match (ka, kb) {
                    (Some(p), Some(q)) => p < q,
                    (Some(_), None) => true,
                    _ => false,
                };
                // (The item taken is the one that exists: a_first only with x.)
                let Some((at, lone)) = (if a_first { x } else { y }) else {
                    break;
                };
                if a_first {
                    ia.next();
                } else {
                    ib.next();
                }
                match lone {
                    // Hashes and checkpoints at different intervals are not compared.
                    Item::Hash(_) | Item::State { .. } => continue,
                    _ => {}
                }
                if a_first {
                    (at, Some(lone), None)
                } else {
                    (at, None, Some(lone))
                }
            }
        };
        let found = match (&ia_item, &ib_item) {
            (Some(x), Some(y)) => item_found(x, y),
            (Some(x), None) => item_found(x, &Item::Hash(0)),
            (None, Some(y)) => item_found(&Item::Hash(0), y),
            (None, None) => state_hash_found(),
        };
        let mut d = divergence(p, agree, found);
        if matches!(d.field, Field::Ended)
            || matches!(
                (&ia_item, &ib_item),
                (Some(Item::End { .. }), None) | (None, Some(Item::End { .. }))
            )
        {
            // One run ended: its last event is the last agreeing one.
            d.field = Field::Ended;
        }
        report.events = agree;
        report.last_agreeing_checkpoint = Some(anchors.0.at);
        let check_a = |s: &Side<'_>| ia_item.as_ref().is_none_or(|i| reproduces(s, i));
        let check_b = |s: &Side<'_>| ib_item.as_ref().is_none_or(|i| reproduces(s, i));
        let (xa, xb) = anchors;
        let sa = Side::start(xa.bytes, xa.offset, xa.at, xa.chain, ca, ha.hash_every)?;
        let sb = Side::start(xb.bytes, xb.offset, xb.at, xb.chain, cb, hb.hash_every)?;
        let exact = bisect(sa, sb, p, None, &check_a, &check_b)?;
        match exact {
            Some(x) => d = x,
            None if !d.exact => report.notes.push(format!(
                "the divergence lies after event {agree} and by event {p}; this build cannot \
                 regenerate both runs there to find the event"
            )),
            None => {}
        }
        report.divergence = Some(d);
        return Ok(report);
    }
    Ok(report)
}

/// Only the state hashes differ (nothing else compared tells the runs apart).
fn state_hash_found() -> Found {
    Found {
        field: Field::StateHash,
        disk: None,
        component: None,
        expected: Seen::UNKNOWN,
        actual: Seen::UNKNOWN,
        difference: f64::NAN,
        ulps: 0,
    }
}

/// The scene texts' `key = value` lines (under their `[section]`), by name.
fn scene_fields(text: &str) -> Vec<(alloc::string::String, alloc::string::String)> {
    let mut section = alloc::string::String::new();
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let l = line.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        if let Some(name) = l.strip_prefix('[').and_then(|x| x.strip_suffix(']')) {
            section = name.trim().into();
        } else if let Some((key, value)) = l.split_once('=') {
            let key = key.trim();
            let name = if section.is_empty() {
                key.into()
            } else {
                format!("{section}.{key}")
            };
            out.push((name, value.trim().into()));
        } else {
            out.push((format!("line {}", k + 1), l.into()));
        }
    }
    out
}

/// Every field in which two stored scenes differ, as `scene name: a -> b`.
fn scene_differences(a: &str, b: &str) -> Vec<alloc::string::String> {
    let (fa, fb) = (scene_fields(a), scene_fields(b));
    let get = |f: &[(alloc::string::String, alloc::string::String)], k: &str| {
        f.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone())
    };
    let mut names: Vec<&alloc::string::String> = fa.iter().chain(&fb).map(|(n, _)| n).collect();
    names.dedup();
    let mut seen = Vec::new();
    let mut out = Vec::new();
    for n in names {
        if seen.contains(&n) {
            continue;
        }
        seen.push(n);
        let (x, y) = (get(&fa, n), get(&fb, n));
        if x != y {
            let show = |v: Option<alloc::string::String>| v.unwrap_or_else(|| "(absent)".into());
            out.push(format!("scene {n}: {} -> {}", show(x), show(y)));
        }
    }
    out
}
