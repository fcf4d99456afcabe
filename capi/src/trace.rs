//! Golden trajectories over the ABI: record a run into a trace file, verify a trace
//! with this library, diff two traces; the first divergence as a plain struct.

use super::error::{outcome, scene_error, Report};
use super::guard::{alone, guard, put, release, require, shared, sim_ref, Guarded, Handle};
use super::scene::{clear_out, law, law2};
use super::simulation::{into_handle, GrSimulation};
use super::status::*;
use granular_core::trace::{
    self, Detail, Divergence, EventKind, Field, Options, Recorder, Sink, Trace, TraceError,
    VerifyOptions,
};
use granular_core::Event;
use std::ffi::{c_char, CStr};
use std::fs::File;
use std::io::{BufWriter, Read, Write};

/// The trace's bytes go to a buffered file.
pub(crate) struct FileSink(BufWriter<File>);

impl Sink for FileSink {
    fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.0.write_all(bytes).map_err(|e| e.to_string())
    }
}

/// A run being recorded into a trace file (opaque). Create it with
/// `gr_trace_record_start`, move it with `gr_trace_record_step` and
/// `gr_trace_record_advance_collisions`, end it with `gr_trace_record_finish`, and
/// release it with `gr_trace_recorder_destroy`.
pub struct GrTraceRecorder(Handle<RecorderState>);

impl Guarded for GrTraceRecorder {
    type Value = RecorderState;
    const KIND: &'static str = "trace recorder";
    fn handle(&self) -> &Handle<RecorderState> {
        &self.0
    }
}

/// What a recorder handle holds.
pub(crate) struct RecorderState {
    rec: Option<Recorder<FileSink>>,
    path: String,
}

/// The first divergence of two runs, as `gr_trace_verify_file` and
/// `gr_trace_diff_files` report it. Unknown numbers are NaN, unknown disks
/// `GR_NO_DISK`, an unknown component -1, an unknown event kind `GR_EVENT_NONE`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct GrDivergence {
    /// The number (from 1) of the first event after which the runs differ (0: the
    /// initial states differ).
    pub event: u64,
    /// 1 when `event` is known to be the first; 0 when only hashes show that the
    /// runs parted after `last_agreeing` and by `event`.
    pub exact: i32,
    /// The last event after which everything compared agreed.
    pub last_agreeing: u64,
    /// Between runs of different precisions: the number (from 1) of the first
    /// differing collision; 0 otherwise.
    pub collision: u64,
    /// What differs: a `GR_FIELD_*` constant.
    pub field: i32,
    /// The disk of a differing position or velocity, or `GR_NO_DISK`.
    pub disk: usize,
    /// Its component (0 = x, 1 = y), or -1.
    pub component: i32,
    /// The recorded (or first) run's event there: a `GR_EVENT_*` kind.
    pub expected_kind: i32,
    /// Its disks (`GR_NO_DISK` where none).
    pub expected_disks: [usize; 2],
    /// The time after it.
    pub expected_time: f64,
    /// The differing field's value there.
    pub expected_value: f64,
    /// The replayed (or second) run's event there: a `GR_EVENT_*` kind.
    pub actual_kind: i32,
    /// Its disks.
    pub actual_disks: [usize; 2],
    /// The time after it.
    pub actual_time: f64,
    /// The differing field's value there.
    pub actual_value: f64,
    /// `actual_value - expected_value`.
    pub difference: f64,
    /// The difference in f64 units in the last place.
    pub ulps: u64,
}

fn kind(k: EventKind) -> i32 {
    match k {
        EventKind::Collision => GR_EVENT_COLLISION,
        EventKind::CellCrossing => GR_EVENT_CELL_CROSSING,
        EventKind::Invalidated => GR_EVENT_INVALIDATED,
        EventKind::Wall => GR_EVENT_WALL,
        EventKind::Kick => GR_EVENT_KICK,
        EventKind::ShearWindow => GR_EVENT_SHEAR_WINDOW,
        EventKind::Unknown => GR_EVENT_NONE,
    }
}

fn field(f: Field) -> i32 {
    match f {
        Field::Kind => GR_FIELD_KIND,
        Field::Disks => GR_FIELD_DISKS,
        Field::Time => GR_FIELD_TIME,
        Field::Velocity => GR_FIELD_VELOCITY,
        Field::Position => GR_FIELD_POSITION,
        Field::Law => GR_FIELD_LAW,
        Field::Precision => GR_FIELD_PRECISION,
        Field::TraceHash => GR_FIELD_TRACE_HASH,
        Field::StateHash => GR_FIELD_STATE_HASH,
        Field::Collisions => GR_FIELD_COLLISIONS,
        Field::Ended => GR_FIELD_ENDED,
    }
}

impl GrDivergence {
    fn none() -> GrDivergence {
        GrDivergence {
            event: 0,
            exact: 0,
            last_agreeing: 0,
            collision: 0,
            field: GR_FIELD_NONE,
            disk: GR_NO_DISK,
            component: -1,
            expected_kind: GR_EVENT_NONE,
            expected_disks: [GR_NO_DISK; 2],
            expected_time: f64::NAN,
            expected_value: f64::NAN,
            actual_kind: GR_EVENT_NONE,
            actual_disks: [GR_NO_DISK; 2],
            actual_time: f64::NAN,
            actual_value: f64::NAN,
            difference: f64::NAN,
            ulps: 0,
        }
    }
    fn of(d: &Divergence) -> GrDivergence {
        let disks = |s: [Option<usize>; 2]| s.map(|x| x.unwrap_or(GR_NO_DISK));
        GrDivergence {
            event: d.event,
            exact: d.exact as i32,
            last_agreeing: d.last_agreeing,
            collision: d.collision.unwrap_or(0),
            field: field(d.field),
            disk: d.disk.unwrap_or(GR_NO_DISK),
            component: d.component.map_or(-1, i32::from),
            expected_kind: kind(d.expected.kind),
            expected_disks: disks(d.expected.disks),
            expected_time: d.expected.time,
            expected_value: d.expected.value,
            actual_kind: kind(d.actual.kind),
            actual_disks: disks(d.actual.disks),
            actual_time: d.actual.time,
            actual_value: d.actual.value,
            difference: d.difference,
            ulps: d.ulps,
        }
    }
}

/// A required NUL-terminated UTF-8 string argument.
///
/// # Safety
/// `p` must be NULL or point to a NUL-terminated string.
pub(crate) unsafe fn text<'a>(p: *const c_char, name: &str) -> Result<&'a str, Report> {
    if p.is_null() {
        return Err(Report::null(name));
    }
    // SAFETY: non-NULL and NUL-terminated per the contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| Report::invalid(format!("argument `{name}` is not UTF-8")))
}

fn trace_error(file: &str, e: &TraceError) -> Report {
    let status = match e {
        TraceError::Truncated { .. } => GR_ERR_TRACE_TRUNCATED,
        TraceError::Version { .. } => GR_ERR_TRACE_VERSION,
        TraceError::Write(_) => GR_ERR_IO,
        // The scene error's status, with the file and the record's offset.
        TraceError::Law { error, .. } => scene_error(error).status,
        TraceError::Unsupported(_) => GR_ERR_INVALID_ARGUMENT,
        // A claim the records do not account for (or beyond the limit given).
        TraceError::Unproven { .. } => GR_ERR_TRACE_CORRUPT,
        _ => GR_ERR_TRACE_CORRUPT,
    };
    Report::new(status, format!("{file}: {e}"))
}

fn not_regular(path: &str, t: std::fs::FileType) -> Report {
    let what = if t.is_dir() {
        "a directory"
    } else if t.is_symlink() {
        "a symbolic link"
    } else {
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            if t.is_fifo() {
                "a FIFO"
            } else if t.is_char_device() {
                "a character device"
            } else if t.is_block_device() {
                "a block device"
            } else if t.is_socket() {
                "a socket"
            } else {
                "not a regular file"
            }
        }
        #[cfg(not(unix))]
        "not a regular file"
    };
    Report::new(
        GR_ERR_IO,
        format!("{path}: cannot read: {what}, not a regular file (a file's bytes are read only from a regular file, whose size is known)"),
    )
}

/// Opens `path` for reading if it is a regular file, and returns it with its size:
/// a FIFO, a device or a directory is refused before anything is read from it (a
/// FIFO without a writer would block, `/dev/zero` never ends). Its type is checked
/// before the open, and again on the open file.
pub(crate) fn open_regular(path: &str) -> Result<(File, u64), Report> {
    let io = |e: std::io::Error| Report::new(GR_ERR_IO, format!("{path}: cannot read: {e}"));
    let m = std::fs::metadata(path).map_err(io)?;
    if !m.file_type().is_file() {
        return Err(not_regular(path, m.file_type()));
    }
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    // Non-blocking, so that opening a FIFO without a writer returns at once (its
    // type is then refused); no effect on a regular file's reads.
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NONBLOCK);
    }
    let file = o.open(path).map_err(io)?;
    let m = file.metadata().map_err(io)?;
    if !m.file_type().is_file() {
        return Err(not_regular(path, m.file_type()));
    }
    Ok((file, m.len()))
}

/// A regular file's bytes, read in blocks up to the size it had when opened
/// (memory is reserved for that size only, and refused if not available).
pub(crate) fn read_regular(path: &str) -> Result<Vec<u8>, Report> {
    let io = |e: std::io::Error| Report::new(GR_ERR_IO, format!("{path}: cannot read: {e}"));
    let (file, size) = open_regular(path)?;
    let mut out = Vec::new();
    usize::try_from(size)
        .ok()
        .and_then(|n| out.try_reserve_exact(n).ok())
        .ok_or_else(|| {
            Report::new(
                GR_ERR_IO,
                format!("{path}: cannot read: {size} bytes do not fit in memory"),
            )
        })?;
    let mut r = file.take(size);
    let mut block = vec![0u8; 1 << 16];
    loop {
        match r.read(&mut block) {
            Ok(0) => break,
            Ok(k) => out.extend_from_slice(&block[..k]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(io(e)),
        }
    }
    if out.len() as u64 != size {
        return Err(Report::new(
            GR_ERR_IO,
            format!(
                "{path}: cannot read: the file shrank from {size} to {} bytes while read",
                out.len()
            ),
        ));
    }
    Ok(out)
}

fn read(path: &str) -> Result<Vec<u8>, Report> {
    read_regular(path)
}

/// Starts recording a copy of `sim` (from its present state) into the file `path`
/// (created or truncated): `detail` is `GR_TRACE_HASHES`, `GR_TRACE_COLLISIONS` or
/// `GR_TRACE_EVENTS`; the trace hash is written every `hash_every` events and a
/// checkpoint every `checkpoint_every` events (0: never); `scene` (may be NULL) is
/// any text describing the run, kept in the header. `sim` is not changed: the
/// recorder runs its own copy, which `gr_trace_record_finish` hands back.
///
/// Returns `GR_ERR_IO` (the file cannot be created), `GR_ERR_INVALID_ARGUMENT`
/// (an unknown detail, a string that is not UTF-8) or `GR_ERR_NULL_POINTER`; `*out`
/// is then NULL.
///
/// # Safety
/// `sim` must be NULL or a live simulation handle; `path` a NUL-terminated string;
/// `scene` NULL or a NUL-terminated string; `out` a writable `GrTraceRecorder *`.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_record_start(
    sim: *const GrSimulation,
    path: *const c_char,
    detail: i32,
    hash_every: u64,
    checkpoint_every: u64,
    scene: *const c_char,
    out: *mut *mut GrTraceRecorder,
) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        unsafe { clear_out(out) }?;
        // SAFETY: per the contract.
        let s = unsafe { sim_ref(sim) }?;
        // SAFETY: per the contract.
        let path = unsafe { text(path, "path") }?.to_string();
        let scene = if scene.is_null() {
            ""
        } else {
            // SAFETY: per the contract.
            unsafe { text(scene, "scene") }?
        };
        let detail = match detail {
            GR_TRACE_HASHES => Detail::Hashes,
            GR_TRACE_COLLISIONS => Detail::Collisions,
            GR_TRACE_EVENTS => Detail::Events,
            d => {
                return Err(Report::invalid(format!(
                    "trace detail {d} is unknown: use GR_TRACE_HASHES, GR_TRACE_COLLISIONS or GR_TRACE_EVENTS"
                )))
            }
        };
        let file = File::create(&path)
            .map_err(|e| Report::new(GR_ERR_IO, format!("{path}: cannot create: {e}")))?;
        let options = Options {
            detail,
            hash_every,
            checkpoint_every,
        };
        let rec = Recorder::new(
            s.sim.clone(),
            options,
            scene,
            FileSink(BufWriter::with_capacity(1 << 16, file)),
        )
        .map_err(|e| trace_error(&path, &e))?;
        let h = GrTraceRecorder(Handle::new(RecorderState {
            rec: Some(rec),
            path,
        }));
        // SAFETY: `out` is non-NULL.
        unsafe { *out = Box::into_raw(Box::new(h)) };
        Ok(())
    })
}

/// Runs `f` on a live, unfinished, unpoisoned recorder; a panic poisons it.
///
/// # Safety
/// `p` must be NULL or a live recorder handle, used by no other thread at once.
unsafe fn with_rec<F>(p: *mut GrTraceRecorder, f: F) -> i32
where
    F: FnOnce(&mut Recorder<FileSink>, &str) -> Result<(), Report>,
{
    guard(|| {
        // SAFETY: per the contract.
        // A panic inside poisons the handle (see `alone`).
        let mut h = unsafe { alone(p.cast_const(), "rec") }?;
        let path = h.path.clone();
        let rec = h.rec.as_mut().ok_or_else(|| {
            Report::invalid(format!(
                "the trace {path} is finished: nothing more can be recorded"
            ))
        })?;
        f(rec, &path)
    })
}

/// Processes one event and records it, as `gr_step` (the same outcome statuses);
/// `*kind` (may be NULL) receives its `GR_EVENT_*` kind.
///
/// # Safety
/// `rec` must be NULL or a live recorder handle; `kind` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_record_step(rec: *mut GrTraceRecorder, kind: *mut i32) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_rec(rec, |r, path| {
            let s = r.step().map_err(|e| trace_error(path, &e))?;
            let k = match s.event {
                None => GR_EVENT_NONE,
                Some(Event::Collision { .. }) => GR_EVENT_COLLISION,
                Some(Event::CellCrossing { .. }) => GR_EVENT_CELL_CROSSING,
                Some(_) => GR_EVENT_INVALIDATED,
            };
            if !kind.is_null() {
                // SAFETY: writable per the contract.
                *kind = k;
            }
            outcome(s.outcome)
        })
    }
}

/// Processes events until `n` more collisions have happened, recording each, as
/// `gr_advance_collisions` (the same trajectory and outcome statuses).
///
/// # Safety
/// `rec` must be NULL or a live recorder handle.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_record_advance_collisions(
    rec: *mut GrTraceRecorder,
    n: u64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_rec(rec, |r, path| {
            let o = r.advance_collisions(n).map_err(|e| trace_error(path, &e))?;
            outcome(o)
        })
    }
}

/// Changes the collision law (a `GR_LAW_*` model, its value, and the TC duration)
/// from now on and records the change, so that a replay makes it at the same event.
///
/// # Safety
/// `rec` must be NULL or a live recorder handle.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_record_set_restitution(
    rec: *mut GrTraceRecorder,
    model: i32,
    value: f64,
    tc: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_rec(rec, |r, path| {
            let l = law(model, value, tc)?;
            r.set_restitution(l, tc).map_err(|e| trace_error(path, &e))
        })
    }
}

/// As `gr_trace_record_set_restitution` with up to two parameters (`p1`, `p2` as
/// in `gr_scene_set_restitution_law`; the threshold law needs it).
///
/// # Safety
/// `rec` must be NULL or a live recorder handle.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_record_set_restitution_law(
    rec: *mut GrTraceRecorder,
    model: i32,
    p1: f64,
    p2: f64,
    tc: f64,
) -> i32 {
    // SAFETY: per the contract.
    unsafe {
        with_rec(rec, |r, path| {
            let l = law2(model, p1, p2, tc)?;
            r.set_restitution(l, tc).map_err(|e| trace_error(path, &e))
        })
    }
}

/// Writes the end record (the final state hash), flushes and closes the file.
/// `*sim` (if `sim` is not NULL) receives a new handle to the recorded run's final
/// state. The recorder records nothing more; release it with
/// `gr_trace_recorder_destroy`. A recorder destroyed unfinished leaves a trace
/// without its end, which readers report as truncated.
///
/// # Safety
/// `rec` must be NULL or a live recorder handle; `sim` NULL or a writable
/// `GrSimulation *`.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_record_finish(
    rec: *mut GrTraceRecorder,
    sim: *mut *mut GrSimulation,
) -> i32 {
    guard(|| {
        if !sim.is_null() {
            // SAFETY: per the contract.
            unsafe { clear_out(sim) }?;
        }
        // SAFETY: per the contract.
        let mut h = unsafe { alone(rec.cast_const(), "rec") }?;
        let r = h
            .rec
            .take()
            .ok_or_else(|| Report::invalid(format!("the trace {} is already finished", h.path)))?;
        let (final_sim, FileSink(w)) = r.finish().map_err(|e| trace_error(&h.path, &e))?;
        let file = w
            .into_inner()
            .map_err(|e| Report::new(GR_ERR_IO, format!("{}: {}", h.path, e.error())))?;
        file.sync_all()
            .map_err(|e| Report::new(GR_ERR_IO, format!("{}: {e}", h.path)))?;
        if !sim.is_null() {
            // SAFETY: non-NULL and writable per the contract.
            unsafe { *sim = into_handle(GrSimulation::new(final_sim)) };
        }
        Ok(())
    })
}

/// Events recorded so far.
///
/// # Safety
/// `rec` must be NULL or a live recorder handle; `out` writable.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_record_events(rec: *const GrTraceRecorder, out: *mut u64) -> i32 {
    guard(|| {
        require(out, "out")?;
        // SAFETY: per the contract.
        let h = unsafe { shared(rec, "rec") }?;
        let n = h.rec.as_ref().map_or(0, |r| r.events());
        // SAFETY: non-NULL and writable.
        unsafe { put(out, "out", n) }
    })
}

/// Releases a recorder (NULL is a no-op). Returns `GR_OK`, or `GR_ERR_BUSY`
/// (nothing released) while another thread is inside a call on it.
///
/// # Safety
/// `rec` must be NULL or a live recorder handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_recorder_destroy(rec: *mut GrTraceRecorder) -> i32 {
    // SAFETY: per the contract.
    unsafe { release(rec) }
}

fn report(r: Result<trace::Report, Report>, out: *mut GrDivergence) -> Result<(), Report> {
    let r = r?;
    let (d, status) = match &r.divergence {
        None => (GrDivergence::none(), None),
        Some(d) => {
            let mut m = d.to_string();
            match r.last_agreeing_checkpoint {
                Some(0) if d.event > 0 => m += "\n  last agreeing checkpoint: the initial state",
                Some(c) if c > 0 => m += &format!("\n  last agreeing checkpoint: after event {c}"),
                _ => {}
            }
            if let Some(t) = &r.tolerance {
                let largest = t.growth.last().map_or(0.0, |g| g.1);
                m += &format!(
                    "\n  with tolerance {:e}: {} leading collisions have the same pairs, their \
                     largest relative time difference {largest:.3e}, its largest one-collision \
                     growth {:.3e}",
                    t.tolerance, t.pairs_agreeing, t.largest_step
                );
            }
            if let Some(e) = r.explanation() {
                m += "\n";
                m += &e;
            }
            (GrDivergence::of(d), Some(m))
        }
    };
    // SAFETY: checked non-NULL by the caller; writable per its contract.
    unsafe { out.write(d) };
    match status {
        None => Ok(()),
        Some(message) => Err(Report::new(GR_DIVERGED, message)),
    }
}

/// Replays the trace file `path` with this library and compares everything it
/// recorded. Returns `GR_OK` when the runs agree (`*out` then has `field ==
/// GR_FIELD_NONE`), the outcome `GR_DIVERGED` with the first divergence in `*out`
/// (and a description in `gr_last_error_message`), or an error: `GR_ERR_IO` (also
/// for a path that is not a regular file: a FIFO, a device, a directory),
/// `GR_ERR_TRACE_CORRUPT`, `GR_ERR_TRACE_TRUNCATED`, `GR_ERR_TRACE_VERSION`, each
/// with a message naming the file and the byte offset. Before replaying, every
/// checkpoint in the trace is restored and checked against its record, and the
/// trace's length against what its records account for (its trace hashes every K
/// events, its checkpoints every M): a longer claim is refused with
/// `GR_ERR_TRACE_CORRUPT` (see `gr_trace_verify_file_limited`).
///
/// # Safety
/// `path` must be a NUL-terminated string; `out` a writable `GrDivergence`.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_verify_file(path: *const c_char, out: *mut GrDivergence) -> i32 {
    // SAFETY: per the contract.
    unsafe { gr_trace_verify_file_limited(path, 0, out) }
}

fn limit(max_events: u64) -> VerifyOptions {
    VerifyOptions {
        max_events: (max_events > 0).then_some(max_events),
        ..VerifyOptions::default()
    }
}

/// As `gr_trace_verify_file`, replaying at most `max_events` events: a trace
/// longer than that is refused (`GR_ERR_TRACE_CORRUPT`), and one whose records do
/// not account for its length (recorded without hashes and checkpoints) is
/// replayed up to it. `max_events` 0: what the records account for, as
/// `gr_trace_verify_file`.
///
/// # Safety
/// `path` must be a NUL-terminated string; `out` a writable `GrDivergence`.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_verify_file_limited(
    path: *const c_char,
    max_events: u64,
    out: *mut GrDivergence,
) -> i32 {
    guard(|| {
        require(out, "out")?;
        // SAFETY: per the contract.
        let path = unsafe { text(path, "path") }?;
        let bytes = read(path)?;
        let r = Trace::parse(&bytes)
            .and_then(|t| trace::verify_with_options(&t, &limit(max_events)))
            .map_err(|e| trace_error(path, &e));
        report(r, out)
    })
}

/// Compares the trace files `a` and `b` and finds their first divergence; statuses
/// as `gr_trace_verify_file` (`expected` is `a`'s run, `actual` is `b`'s).
///
/// # Safety
/// `a` and `b` must be NUL-terminated strings; `out` a writable `GrDivergence`.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_diff_files(
    a: *const c_char,
    b: *const c_char,
    out: *mut GrDivergence,
) -> i32 {
    // SAFETY: per the contract.
    unsafe { gr_trace_diff_files_limited(a, b, 0, out) }
}

/// As `gr_trace_diff_files`, each trace checked and replayed within `max_events`
/// as in `gr_trace_verify_file_limited` (0: what its records account for).
///
/// # Safety
/// `a` and `b` must be NUL-terminated strings; `out` a writable `GrDivergence`.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_diff_files_limited(
    a: *const c_char,
    b: *const c_char,
    max_events: u64,
    out: *mut GrDivergence,
) -> i32 {
    // SAFETY: per the contract.
    unsafe { diff(a, b, limit(max_events), out) }
}

/// As `gr_trace_diff_files_limited`, runs of different precisions compared
/// collision by collision with their times equal up to the relative difference
/// `tolerance` (relative to the later of the time and the time of the first N/2
/// collisions); `tolerance` 0: time bits must be equal. The divergence is the
/// first collision whose pair differs or whose time is beyond the tolerance; the
/// message (`gr_last_error_message`) says how many leading collisions have the
/// same pairs and the largest relative time difference over them. A negative or
/// non-finite `tolerance` is `GR_ERR_INVALID_ARGUMENT`.
///
/// # Safety
/// `a` and `b` must be NUL-terminated strings; `out` a writable `GrDivergence`.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_diff_files_tolerance(
    a: *const c_char,
    b: *const c_char,
    max_events: u64,
    tolerance: f64,
    out: *mut GrDivergence,
) -> i32 {
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return guard(|| {
            Err(Report::invalid(format!(
                "tolerance {tolerance}: must be a relative time difference >= 0"
            )))
        });
    }
    let o = VerifyOptions {
        tolerance: (tolerance > 0.0).then_some(tolerance),
        ..limit(max_events)
    };
    // SAFETY: per the contract.
    unsafe { diff(a, b, o, out) }
}

/// The diff behind the `gr_trace_diff_files*` calls.
///
/// # Safety
/// As `gr_trace_diff_files`.
unsafe fn diff(
    a: *const c_char,
    b: *const c_char,
    o: VerifyOptions,
    out: *mut GrDivergence,
) -> i32 {
    guard(|| {
        require(out, "out")?;
        // SAFETY: per the contract.
        let (a, b) = unsafe { (text(a, "a")?, text(b, "b")?) };
        let (ba, bb) = (read(a)?, read(b)?);
        let ta = Trace::parse(&ba).map_err(|e| trace_error(a, &e))?;
        let tb = Trace::parse(&bb).map_err(|e| trace_error(b, &e))?;
        // Each checked first on its own, so that a refusal names its file (the
        // diff checks both again, as verify does).
        trace::validate(&ta, &o).map_err(|e| trace_error(a, &e))?;
        trace::validate(&tb, &o).map_err(|e| trace_error(b, &e))?;
        report(
            trace::diff_with_options(&ta, &tb, &o)
                .map_err(|e| trace_error(&format!("{a} and {b}"), &e)),
            out,
        )
    })
}

/// Rewrites the trace file `input` (any trace format this library reads) in the
/// format it writes, into `output`: the rewrite must hold the same records and
/// verify with this library with the same verdict as the original, else nothing is
/// written. A trace already in the current format is copied byte for byte.
/// `output` is written whole or not at all (a temporary file beside it, renamed
/// over it); it may not name anything but a regular file or nothing. Returns
/// `GR_OK`, or an error as `gr_trace_verify_file` (`GR_ERR_IO` also when `output`
/// cannot be written); a trace that diverges is upgraded too (`GR_OK`: its verdict
/// is kept).
///
/// # Safety
/// `input` and `output` must be NUL-terminated strings.
#[no_mangle]
pub unsafe extern "C" fn gr_trace_upgrade_file(input: *const c_char, output: *const c_char) -> i32 {
    guard(|| {
        // SAFETY: per the contract.
        let (inp, outp) = unsafe { (text(input, "input")?, text(output, "output")?) };
        let bytes = read(inp)?;
        let t = Trace::parse(&bytes).map_err(|e| trace_error(inp, &e))?;
        let u = trace::upgrade(&t, &VerifyOptions::default()).map_err(|e| trace_error(inp, &e))?;
        write_whole(outp, &u.bytes)
    })
}

/// Writes `bytes` to `path` through a temporary beside it, renamed over it; only a
/// regular file (or nothing) is replaced.
fn write_whole(path: &str, bytes: &[u8]) -> Result<(), Report> {
    let io = |e: std::io::Error| Report::new(GR_ERR_IO, format!("{path}: cannot write: {e}"));
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.file_type().is_file() => {
            return Err(Report::new(
                GR_ERR_IO,
                format!(
                    "{path}: cannot write: not a regular file (only a regular file is replaced)"
                ),
            ))
        }
        Ok(_) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(io(e)),
    }
    let dest = std::path::Path::new(path);
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| Report::new(GR_ERR_IO, format!("{path}: cannot write: not a file name")))?;
    let tmp = dest.with_file_name(format!(".{name}.{}.partial", std::process::id()));
    let written = (|| {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, dest)
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}
