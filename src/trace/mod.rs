//! Golden trajectories: record a run into a trace file, replay it with this build,
//! and find the first event where two runs part.
//!
//! A trace is versioned, checksummed and self-describing (see [`format`] for the
//! bytes): the library version, the precision, the scene as text, the initial state
//! as a checkpoint, then the events at a chosen [`Detail`], the *trace hash* every K
//! events, a full checkpoint every M events, every change of the collision law, and
//! an end record with the final state hash. The trace hash chains, every K events,
//! the time, the event counts and the collision virial, with every law change: it
//! costs O(1) where a state hash costs O(N), so it can be taken often; the exact
//! state hash is taken with each checkpoint and at the end.
//!
//! [`verify`] replays a trace with this build and compares everything recorded;
//! [`diff`] compares two traces. Both return the first [`Divergence`]. When the
//! runs being compared can both be regenerated from a checkpoint where they agree
//! (two traces, each replayed with its own law changes; or a trace and a run with
//! a [`Driver`]), the divergence is then narrowed by bisection over state hashes to
//! the exact first event after which the states differ.
//!
//! ```
//! use granular::trace::{self, Detail, Options, Recorder};
//! use granular::{Restitution, Scene, Simulation};
//!
//! let scene = Scene::lattice(400, 0.25).seed(7).thermalise(1.0)
//!     .restitution(Restitution::MomentumExchange(0.9));
//! let sim = Simulation::new(&scene)?;
//! let options = Options { detail: Detail::Hashes, hash_every: 1000, checkpoint_every: 10_000 };
//! let mut rec = Recorder::new(sim, options, "400 disks", Vec::new())?;
//! let _ = rec.advance_collisions(5_000)?;
//! let (_, bytes) = rec.finish()?;
//! let golden = trace::Trace::parse(&bytes)?;
//! assert!(trace::verify(&golden)?.divergence.is_none());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod changes;
pub mod foreign;
pub mod format;
mod recorder;
mod replay;
mod upgrade;

pub use changes::{Change, CHANGES};
pub use format::{Header, Record, FORMAT_VERSION, READ_VERSIONS};
#[cfg(feature = "std")]
pub use recorder::IoSink;
pub use recorder::{Recorder, Sink};
pub use replay::{
    diff, diff_with_options, validate, verify, verify_with, verify_with_options, Driver,
};
pub use upgrade::{upgrade, Upgrade};

use crate::{CheckpointError, Event, SceneError, Simulation};
use alloc::string::String;
use core::fmt;

/// The library version written into every trace.
pub fn library_version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// What a trace records per event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detail {
    /// No events: the trace hash every K events, checkpoints and the end.
    Hashes,
    /// Every collision (number, time bits, the pair), and the hashes.
    Collisions,
    /// Every event (collisions, cell crossings, renewed predictions), and the hashes.
    Events,
}

/// What a [`Recorder`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Events recorded one by one.
    pub detail: Detail,
    /// The trace hash every this many events (0: never).
    pub hash_every: u64,
    /// A full checkpoint every this many events (0: never), so that a replay can
    /// start near any point.
    pub checkpoint_every: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            detail: Detail::Hashes,
            hash_every: 1000,
            checkpoint_every: 1_000_000,
        }
    }
}

/// How [`verify_with_options`] and [`diff_with_options`] may replay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VerifyOptions {
    /// The most events a replay may run. `None`: as many as the trace's records
    /// account for ([`Trace::provable_events`]), so that a forged end record cannot
    /// make a replay run unbounded. `Some(n)`: up to `n`, even where the records do
    /// not account for the trace's length (a trace recorded without hashes and
    /// checkpoints); a trace longer than `n` is refused.
    pub max_events: Option<u64>,
    /// The deliberate trajectory changes a divergence is checked against (default
    /// [`CHANGES`], the library's own table).
    pub changes: &'static [Change],
    /// For runs of different precisions (compared collision by collision): the
    /// relative time difference up to which two collisions with the same pair
    /// count as the same (relative to the later of the time and the time of the
    /// first N/2 collisions, as `compare-log` measures it). `None`: time bits must
    /// be equal.
    pub tolerance: Option<f64>,
    /// [`verify_with_options`] only: replay from the checkpoint the trace recorded
    /// after this event (it must hold one there), comparing what follows. `None`
    /// or 0: from the initial state.
    pub from: Option<u64>,
}

impl Default for VerifyOptions {
    fn default() -> Self {
        VerifyOptions {
            from: None,
            max_events: None,
            changes: CHANGES,
            tolerance: None,
        }
    }
}

/// Why a trace could not be written, read or replayed.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum TraceError {
    /// The bytes end before the trace does.
    Truncated {
        /// Byte offset where more was needed.
        offset: u64,
        /// What was being read.
        what: String,
    },
    /// The bytes are not a valid trace.
    Corrupt {
        /// Byte offset of the offending header, block or record.
        offset: u64,
        /// What is wrong.
        message: String,
    },
    /// Another format version.
    Version {
        /// Byte offset of the version field.
        offset: u64,
        /// The version in the file.
        found: u32,
        /// The version this library writes (it reads every one of
        /// [`format::READ_VERSIONS`]).
        supported: u32,
    },
    /// A checkpoint inside the trace is rejected by this library.
    Checkpoint {
        /// Byte offset of the checkpoint's record (or the header).
        offset: u64,
        /// Why.
        error: CheckpointError,
    },
    /// A recorded law change is refused by this library.
    Law {
        /// Byte offset of the record.
        offset: u64,
        /// Why.
        error: SceneError,
    },
    /// The end record claims more events than the records account for (without
    /// an explicit limit), or than the limit given.
    Unproven {
        /// Byte offset of the end record.
        offset: u64,
        /// The events the end record claims.
        claimed: u64,
        /// The most a replay may run.
        budget: u64,
        /// Where the budget comes from.
        why: String,
    },
    /// The sink refused bytes.
    Write(String),
    /// The trace asks for something this build cannot replay.
    Unsupported(String),
}

impl TraceError {
    pub(crate) fn corrupt(offset: usize, message: String) -> TraceError {
        TraceError::Corrupt {
            offset: offset as u64,
            message,
        }
    }
}

impl fmt::Display for TraceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TraceError::Truncated { offset, what } => {
                write!(f, "truncated at byte {offset}: the file ends inside {what}")
            }
            TraceError::Corrupt { offset, message } => {
                write!(f, "corrupt at byte {offset}: {message}")
            }
            TraceError::Version {
                offset,
                found,
                supported,
            } => {
                write!(f, "unsupported trace format version {found} at byte {offset} (this library reads version")?;
                if format::READ_VERSIONS.len() > 1 {
                    write!(f, "s")?;
                }
                for (k, v) in format::READ_VERSIONS.iter().enumerate() {
                    write!(f, "{}{v}", if k == 0 { " " } else { ", " })?;
                }
                if *found > *supported {
                    write!(
                        f,
                        "; the trace was written by a later libgranular, which reads it)"
                    )
                } else {
                    write!(f, ")")
                }
            }
            TraceError::Checkpoint { offset, error } => {
                write!(f, "the checkpoint at byte {offset} is rejected: {error}")
            }
            TraceError::Law { offset, error } => {
                write!(f, "the law change at byte {offset} is rejected: {error}")
            }
            TraceError::Unproven {
                offset,
                claimed,
                budget,
                why,
            } => write!(
                f,
                "the end record at byte {offset} claims {claimed} events, more than the {budget} \
                 a replay may run ({why}): refused"
            ),
            TraceError::Write(m) => write!(f, "cannot write the trace: {m}"),
            TraceError::Unsupported(m) => write!(f, "cannot replay: {m}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for TraceError {}

/// A parsed and checked trace over its bytes.
#[derive(Clone, Debug)]
pub struct Trace<'a> {
    bytes: &'a [u8],
    /// The reader of the file's format version.
    layout: format::Layout,
    header: Header,
    initial: &'a [u8],
    blocks: usize,
    events: u64,
    collisions: u64,
    records: u64,
    /// Records of each kind the proof of length counts, and where the end is.
    event_records: u64,
    hash_records: u64,
    checkpoint_records: u64,
    last_before_end: u64,
    end_offset: usize,
}

impl<'a> Trace<'a> {
    /// Checks every byte: the header, the initial checkpoint (restored), every
    /// block's checksum, every record, and that the trace ends with its end record.
    /// The records are decoded again, lazily, by [`records`](Self::records).
    pub fn parse(bytes: &'a [u8]) -> Result<Trace<'a>, TraceError> {
        let (header, initial, blocks, layout) = format::read_header(bytes)?;
        let sim = Simulation::restore(initial)
            .map_err(|error| TraceError::Checkpoint { offset: 0, error })?;
        if sim.precision() != header.precision {
            return Err(TraceError::corrupt(
                12,
                "the initial checkpoint's precision is not the header's".into(),
            ));
        }
        if sim.state_hash() != header.initial_hash {
            return Err(TraceError::corrupt(
                12,
                "the initial checkpoint's state hash is not the header's".into(),
            ));
        }
        let mut t = Trace {
            bytes,
            layout,
            header,
            initial,
            blocks,
            events: 0,
            collisions: 0,
            records: 0,
            event_records: 0,
            hash_records: 0,
            checkpoint_records: 0,
            last_before_end: 0,
            end_offset: 0,
        };
        let mut ended = false;
        let mut seen = 0;
        for r in format::Records::new(bytes, blocks, &t.header, layout) {
            let (offset, rec) = r?;
            seen += 1;
            match rec {
                Record::Event { event, .. } => {
                    t.event_records += 1;
                    t.collisions += matches!(event, Event::Collision { .. }) as u64;
                }
                Record::Hash { .. } => t.hash_records += 1,
                Record::Checkpoint { .. } => t.checkpoint_records += 1,
                _ => {}
            }
            if let Record::End { at, .. } = rec {
                t.events = at;
                t.end_offset = offset;
                ended = true;
            } else {
                t.last_before_end = rec.at();
            }
        }
        if !ended {
            return Err(TraceError::Truncated {
                offset: bytes.len() as u64,
                what: "the end record (the trace stops before its end)".into(),
            });
        }
        t.records = seen;
        Ok(t)
    }

    /// The file's format version (one of [`format::READ_VERSIONS`]; this library
    /// writes [`FORMAT_VERSION`]).
    pub fn format_version(&self) -> u32 {
        self.layout.version()
    }

    /// The file's bytes.
    pub fn bytes(&self) -> &'a [u8] {
        self.bytes
    }

    /// The header.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// The initial state's checkpoint bytes.
    pub fn initial_checkpoint(&self) -> &'a [u8] {
        self.initial
    }

    /// The initial state.
    pub fn initial(&self) -> Result<Simulation, TraceError> {
        Simulation::restore(self.initial)
            .map_err(|error| TraceError::Checkpoint { offset: 0, error })
    }

    /// Events recorded (the position of the end record).
    pub fn events(&self) -> u64 {
        self.events
    }

    /// The most events the records account for. A recorder writes a trace hash at
    /// every multiple of K and a checkpoint at every multiple of M, and at the
    /// chosen detail every event or every collision, so a trace of E events holds
    /// ⌊E/K⌋ hashes and ⌊E/M⌋ checkpoints: h hashes prove E < (h + 1)·K, c
    /// checkpoints E < (c + 1)·M, a trace of every event E = its event records.
    /// Without hashes or checkpoints only the last record before the end counts.
    pub fn provable_events(&self) -> u64 {
        if self.header.detail == Detail::Events {
            return self.event_records;
        }
        let by = |count: u64, every: u64| {
            (every > 0).then(|| count.saturating_add(1).saturating_mul(every) - 1)
        };
        match (
            by(self.hash_records, self.header.hash_every),
            by(self.checkpoint_records, self.header.checkpoint_every),
        ) {
            (Some(h), Some(c)) => h.min(c),
            (Some(x), None) | (None, Some(x)) => x,
            (None, None) => self.last_before_end,
        }
    }

    /// Why [`provable_events`](Self::provable_events) is what it is, for messages.
    pub(crate) fn proof(&self) -> String {
        let h = &self.header;
        if h.detail == Detail::Events {
            return alloc::format!(
                "a trace of every event holds {} event records",
                self.event_records
            );
        }
        let mut parts = alloc::vec::Vec::new();
        if h.hash_every > 0 {
            parts.push(alloc::format!(
                "{} trace hashes every {} events",
                self.hash_records,
                h.hash_every
            ));
        }
        if h.checkpoint_every > 0 {
            parts.push(alloc::format!(
                "{} checkpoints every {} events",
                self.checkpoint_records,
                h.checkpoint_every
            ));
        }
        if parts.is_empty() {
            parts.push(alloc::format!(
                "no hashes or checkpoints: the last record before the end is after event {}",
                self.last_before_end
            ));
        }
        alloc::format!(
            "what the records account for: {}; an explicit limit of events lifts this",
            parts.join(", ")
        )
    }

    /// Byte offset of the end record.
    pub(crate) fn end_offset(&self) -> usize {
        self.end_offset
    }

    /// Collision records in the trace (0 for a trace of hashes only).
    pub fn collision_records(&self) -> u64 {
        self.collisions
    }

    /// The bytes after the header (the records, in their blocks).
    pub fn record_bytes(&self) -> usize {
        self.bytes.len() - self.blocks
    }

    /// The file's size in bytes.
    pub fn len(&self) -> usize {
        self.bytes.len()
    }

    /// Whether the file is empty (never, for a parsed trace).
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    /// The records in order, each with its byte offset.
    pub fn records(&self) -> impl Iterator<Item = Result<(usize, Record<'a>), TraceError>> + '_ {
        format::Records::new(self.bytes, self.blocks, &self.header, self.layout)
    }
}

/// The trace hash's running state: a summary every K events, and every law
/// change, chained from the start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Chain(pub u64);

impl Chain {
    pub const START: Chain = Chain(0x6772_7472_6163_6531);
    /// `crate::hash`'s word mix, kept here because a checkpoint record carries the
    /// running state (a `StateHasher` does not expose it).
    pub(crate) fn mix(self, words: &[u64]) -> Chain {
        let mut s = self.0;
        for &w in words {
            s = (s ^ w).wrapping_mul(0x0000_0100_0000_01b3);
            s ^= s >> 29;
        }
        Chain(s)
    }
    /// What the trace hash takes every K events: the time and the event counts
    /// (bits that part as soon as an event time or an event differs there), and
    /// the collision virial, a sum over every collision's impulse. O(1), so the
    /// recorder can run the engine's own loop between hashes.
    pub fn summary(self, sim: &Simulation) -> Chain {
        let c = sim.counters();
        self.mix(&[
            sim.time().to_bits(),
            c.collisions,
            c.crossings,
            c.invalidated,
            c.walls ^ (c.kicks << 21) ^ (c.shear_windows << 42),
            sim.collision_virial().to_bits(),
        ])
    }
    pub fn law(self, code: u8, value: f64, second: Option<f64>, tc: f64) -> Chain {
        let c = self.mix(&[4 | ((code as u64) << 3), value.to_bits(), tc.to_bits()]);
        match second {
            Some(x) => c.mix(&[x.to_bits()]),
            None => c,
        }
    }
    #[cfg_attr(not(feature = "test-hooks"), allow(dead_code))]
    pub fn nudge(self, disk: u64, component: u8, ulps: i64) -> Chain {
        self.mix(&[5 | ((component as u64) << 3), disk, ulps as u64])
    }
    /// The hash recorded: the running state through the splitmix64 finaliser.
    pub fn value(self) -> u64 {
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// Record kind (`format::K_*`) and disks (the second is `u64::MAX` for one-disk
/// events, both for a shear window).
pub(crate) fn event_parts(ev: &Event) -> (u64, u64, u64) {
    match *ev {
        Event::Collision { a, b } => (format::K_COLLISION, a as u64, b as u64),
        Event::CellCrossing { disk } => (format::K_CROSSING, disk as u64, u64::MAX),
        Event::Invalidated { disk } => (format::K_INVALIDATED, disk as u64, u64::MAX),
        Event::Wall { disk } => (format::K_WALL, disk as u64, u64::MAX),
        Event::Kick { disk } => (format::K_KICK, disk as u64, u64::MAX),
        Event::ShearWindow => (format::K_SHEAR_WINDOW, u64::MAX, u64::MAX),
    }
}

/// The kind of an event, for reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// A collision.
    Collision,
    /// A cell crossing.
    CellCrossing,
    /// A renewed stale prediction.
    Invalidated,
    /// A wall contact.
    Wall,
    /// A thermostat kick.
    Kick,
    /// A Lees–Edwards window.
    ShearWindow,
    /// Not known (only hashes were recorded there, or no event happened).
    Unknown,
}

impl EventKind {
    pub(crate) fn of(ev: Option<&Event>) -> EventKind {
        match ev {
            Some(Event::Collision { .. }) => EventKind::Collision,
            Some(Event::CellCrossing { .. }) => EventKind::CellCrossing,
            Some(Event::Invalidated { .. }) => EventKind::Invalidated,
            Some(Event::Wall { .. }) => EventKind::Wall,
            Some(Event::Kick { .. }) => EventKind::Kick,
            Some(Event::ShearWindow) => EventKind::ShearWindow,
            _ => EventKind::Unknown,
        }
    }
    /// A lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Collision => "collision",
            EventKind::CellCrossing => "cell crossing",
            EventKind::Invalidated => "renewed prediction",
            EventKind::Wall => "wall contact",
            EventKind::Kick => "kick",
            EventKind::ShearWindow => "shear window",
            EventKind::Unknown => "unknown",
        }
    }
}

/// What differs at the first divergence.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// The kind of event.
    Kind,
    /// The disks of the event.
    Disks,
    /// The time after the event.
    Time,
    /// A velocity component of one disk (`disk`, `component` set).
    Velocity,
    /// A position component of one disk.
    Position,
    /// The collision law.
    Law,
    /// The precision of the state.
    Precision,
    /// The trace hash (the events since the last agreement are not recorded).
    TraceHash,
    /// The state hash, over fields not reported separately (predictions, stamps).
    StateHash,
    /// The collision count.
    Collisions,
    /// One run has no event here: it ended (or could not continue).
    Ended,
}

impl Field {
    /// A lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Field::Kind => "event kind",
            Field::Disks => "disks",
            Field::Time => "time",
            Field::Velocity => "velocity",
            Field::Position => "position",
            Field::Law => "collision law",
            Field::Precision => "precision",
            Field::TraceHash => "trace hash",
            Field::StateHash => "state hash",
            Field::Collisions => "collision count",
            Field::Ended => "end of run",
        }
    }
}

/// One side's view of the event at a divergence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seen {
    /// The event there, if known.
    pub kind: EventKind,
    /// Its disks (`None` where unknown or not applicable).
    pub disks: [Option<usize>; 2],
    /// The time after it (NaN where unknown).
    pub time: f64,
    /// The differing field's value on this side (a time, a velocity, a law's
    /// coefficient, a disk number; a hash's bits as `f64::from_bits`; NaN if none).
    pub value: f64,
}

impl Seen {
    pub(crate) fn of(ev: Option<&Event>, time: f64) -> Seen {
        let disks = match ev {
            Some(Event::Collision { a, b }) => [Some(*a), Some(*b)],
            Some(Event::CellCrossing { disk })
            | Some(Event::Invalidated { disk })
            | Some(Event::Wall { disk })
            | Some(Event::Kick { disk }) => [Some(*disk), None],
            _ => [None, None],
        };
        Seen {
            kind: EventKind::of(ev),
            disks,
            time,
            value: f64::NAN,
        }
    }
    pub(crate) const UNKNOWN: Seen = Seen {
        kind: EventKind::Unknown,
        disks: [None, None],
        time: f64::NAN,
        value: f64::NAN,
    };
}

/// The first divergence of two runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence {
    /// The number (from 1) of the first event after which the runs differ; with
    /// `exact` false, the first point where a difference was seen (the runs parted
    /// after `last_agreeing` and at or before this event).
    pub event: u64,
    /// Whether `event` is known to be the first: everything compared agreed after
    /// event `event − 1` and differs after `event` (between runs of different
    /// precisions: `event` holds the first differing collision, all before agreed).
    pub exact: bool,
    /// The number (from 1) of the first run's collision at `event`, where runs of
    /// different precisions are compared collision by collision.
    pub collision: Option<u64>,
    /// The last event after which everything compared agreed (0: the initial states).
    pub last_agreeing: u64,
    /// What differs.
    pub field: Field,
    /// The disk of a differing position or velocity.
    pub disk: Option<usize>,
    /// Its component (0 = x, 1 = y).
    pub component: Option<u8>,
    /// The recorded (or first) run, at `event`.
    pub expected: Seen,
    /// The replayed (or second) run, at `event`.
    pub actual: Seen,
    /// `actual.value − expected.value` (NaN where not a number).
    pub difference: f64,
    /// The difference in f64 units in the last place (0 where not a number).
    pub ulps: u64,
}

impl fmt::Display for Divergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let start = self.event == 0;
        if start {
            write!(
                f,
                "the runs differ from the start: their initial states differ in"
            )?;
        } else {
            let at = if self.exact { "at" } else { "by" };
            write!(f, "first divergence {at} event {}", self.event)?;
            if let Some(c) = self.collision {
                write!(f, " (collision {c})")?;
            }
            write!(f, ":")?;
        }
        write!(f, " {}", self.field.name())?;
        if let Some(d) = self.disk {
            write!(f, " of disk {d}")?;
            if let Some(c) = self.component {
                write!(f, " ({})", if c == 0 { "x" } else { "y" })?;
            }
        }
        let side = |f: &mut fmt::Formatter<'_>, name: &str, s: &Seen| -> fmt::Result {
            write!(f, "\n  {name}: ")?;
            match s.kind {
                EventKind::Unknown if start => write!(f, "the initial state")?,
                // Only hashes (or a checkpoint) were recorded here, or no event ran.
                EventKind::Unknown => write!(f, "event not recorded")?,
                k => write!(f, "{}", k.name())?,
            }
            match s.disks {
                [Some(a), Some(b)] => write!(f, " of disks {a} and {b}")?,
                [Some(a), None] => write!(f, " of disk {a}")?,
                _ => {}
            }
            if s.time.is_finite() {
                write!(f, " at t = {:e}", s.time)?;
            }
            // (A differing time is the event's time, shown already.)
            let shown = self.field == Field::Time && s.value.to_bits() == s.time.to_bits();
            if !s.value.is_nan() && !shown {
                write!(f, ", {} = {:e}", self.field.name(), s.value)?;
            }
            Ok(())
        };
        side(f, "expected", &self.expected)?;
        side(f, "actual  ", &self.actual)?;
        if !self.difference.is_nan() {
            write!(f, "\n  difference {:e}", self.difference)?;
            if self.ulps > 0 && self.ulps != u64::MAX {
                write!(f, " ({} ulp)", self.ulps)?;
            }
        }
        if start {
            return Ok(());
        }
        if self.last_agreeing == 0 {
            write!(f, "\n  last agreeing: the initial states")?;
        } else {
            write!(f, "\n  last agreeing: after event {}", self.last_agreeing)?;
        }
        if !self.exact {
            write!(
                f,
                " (the runs parted in between: what was recorded there does not show where, \
                 and this build cannot regenerate the recorded run to find it; record every \
                 collision, or diff two traces this build can replay)"
            )?;
        }
        Ok(())
    }
}

/// What a comparison found.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Events compared (the shorter run's, where the runs differ in length).
    pub events: u64,
    /// Event records compared one by one.
    pub event_records: u64,
    /// Trace hashes compared.
    pub hashes: u64,
    /// State hashes compared (checkpoints, and the end).
    pub state_hashes: u64,
    /// The first divergence, if any.
    pub divergence: Option<Divergence>,
    /// What else the comparison found worth saying (e.g. different precisions).
    pub notes: alloc::vec::Vec<String>,
    /// The deliberate trajectory changes ([`CHANGES`]) between the library versions
    /// of the runs compared (the recording one and this one, for `verify`), when
    /// they diverge: the divergence is then explained by them.
    pub explained: alloc::vec::Vec<Change>,
    /// At a divergence of runs of one precision: the last checkpoint (its event;
    /// 0 for the initial state) at which both runs agreed, in the first (or only)
    /// trace, where a replay can restart ([`VerifyOptions::from`]). `None`
    /// without a divergence, and across precisions (no state is shared).
    pub last_agreeing_checkpoint: Option<u64>,
    /// Runs of different precisions compared with a tolerance: how the relative
    /// time difference of equal collisions grew.
    pub tolerance: Option<ToleranceReport>,
}

/// Runs of different precisions compared collision by collision with a tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct ToleranceReport {
    /// The tolerance.
    pub tolerance: f64,
    /// Leading collisions with the same pairs (whatever their times).
    pub pairs_agreeing: u64,
    /// The largest relative time difference over the first k of them, at k = 1, 2,
    /// 4, … and at `pairs_agreeing`.
    pub growth: alloc::vec::Vec<(u64, f64)>,
    /// The largest one-collision growth factor of that difference (from a floor of
    /// 8 f64 epsilons): chaos grows smoothly, a jump is a real difference.
    pub largest_step: f64,
}

impl Report {
    /// The deliberate trajectory changes that explain the divergence, in words
    /// (`None` when there are none, or no divergence).
    pub fn explanation(&self) -> Option<String> {
        if self.divergence.is_none() || self.explained.is_empty() {
            return None;
        }
        let mut s = String::from(
            "expected: the trajectories were changed deliberately since the trace was recorded",
        );
        for c in &self.explained {
            s += &alloc::format!(
                "\n  libgranular {} changed {}: {} (CHANGELOG.md, {})",
                c.version,
                c.affects,
                c.reason,
                c.version
            );
        }
        s += "\n  re-record the golden with this version once the change is accepted";
        Some(s)
    }
}

/// Units in the last place between two f64 (0 if equal; `u64::MAX` across NaN).
pub(crate) fn ulps(a: f64, b: f64) -> u64 {
    if a.is_nan() || b.is_nan() {
        return u64::MAX;
    }
    // Order the bit patterns so that adjacent doubles differ by 1 across zero too.
    let key = |x: f64| {
        let b = x.to_bits() as i64;
        if b < 0 {
            i64::MIN - b
        } else {
            b
        }
    };
    key(a).abs_diff(key(b))
}
