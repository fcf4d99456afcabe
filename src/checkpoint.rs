//! Checkpoint bytes: a versioned, little-endian, checksummed image of the state.
//!
//! Layout: magic `GRANULAR`, format version (u32), total length (u64) and a checksum
//! of those three (so a truncated checkpoint is told from a corrupt one), species
//! kind, the state's precision (significand bits), the world kind (0 periodic, 1
//! walls and driving, 2 the same with a field; absent in version 3), N, the box and grid,
//! the law, the clock (with the local time limit of the last rebase) and counters,
//! the species data, then per disk the lazy state,
//! its prediction and stamps, the TC times if the model is on, rough disks'
//! roughness and angular velocities (from version 5), a general world's
//! surroundings and their state (walls, field, thermostat, random stream, next kick,
//! wall impulses, energy input, wall and kick counts), and last a 64-bit
//! checksum of everything before it. Values of the state take one 64-bit word
//! (f64, and f32 widened exactly) or two (double-double: high, low). Derivable structures (cell lists, calendar)
//! are rebuilt on restore. Restore validates every field, so no byte string can
//! make it panic or produce an engine that breaks its invariants.

use crate::engine::{CollapseRule, Counters, Disk, Engine, Parts, Prediction};
use crate::error::CheckpointError;
use crate::grid::{rounding_margin, Grid, MAX_CELLS_PER_SIDE};
use crate::hash::StateHasher;
use crate::law::{Law, Restitution};
use crate::real::{Dd, Precision, Real};
use crate::rough::{Rough, Roughness};
use crate::simulation::{with_body, Body, Simulation};
use crate::species::{Mono, Poly, Species};
use crate::world::{General, Periodic, Surroundings, Thermostat, Wall, WallPair, Walls, World};
use alloc::string::String;
use alloc::vec::Vec;

const MAGIC: &[u8; 8] = b"GRANULAR";
/// Bump on any layout change, and on any change of the dynamics (a checkpoint must
/// continue bit-identically): versions 1 and 2 were written by libgranular 0.1,
/// whose cells had no skin, and are refused; version 3 (libgranular 0.2, periodic
/// boxes only) is read as a periodic world; version 4 adds the world; version 5
/// adds rough disks (their roughness and angular velocities) and the velocity-dependent
/// laws (kinds 3 and 4, with a second parameter); versions 3 and 4 are read as before
/// (their laws are the constant ones); version 6 adds sliding thermal walls (kind 2,
/// with their speed) and the walls' traction; version 7 adds vibrating walls (kind 3,
/// with their amplitude and frequency). A checkpoint is written in the oldest
/// version that holds its state (each wall kind names its first version), so scenes
/// without a sliding or vibrating wall keep writing version 5, byte for byte as
/// before, and older readers refuse a newer file by its version rather than by an
/// unknown wall kind.
pub const FORMAT_VERSION: u32 = 7;
/// The oldest version read.
const OLDEST_READ: u32 = 3;
const HEADER_BYTES: usize = 8 + 4 + 8 + 8;

/// Bytes per disk: six values of the state and six 32-bit words.
fn per_disk_bytes<R: Real>() -> usize {
    6 * 8 * R::WORDS + 4 * 6
}

/// How each species writes its own data.
trait Persist: Species {
    const KIND: u32;
    fn write(&self, w: &mut W);
}

impl Persist for Mono {
    const KIND: u32 = 0;
    fn write(&self, w: &mut W) {
        w.f64(self.sigma);
        w.f64(self.mass);
    }
}

impl Persist for Poly {
    const KIND: u32 = 1;
    fn write(&self, w: &mut W) {
        for &r in &self.radius {
            w.f64(2.0 * r);
        }
        for &m in &self.mass {
            w.f64(m);
        }
    }
}

fn checksum(bytes: &[u8]) -> u64 {
    let mut h = StateHasher::new();
    h.u64(bytes.len() as u64);
    let mut chunks = bytes.chunks_exact(8);
    for c in &mut chunks {
        h.u64(u64::from_le_bytes(c.try_into().unwrap_or([0; 8])));
    }
    let mut tail = [0u8; 8];
    tail[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
    h.u64(u64::from_le_bytes(tail));
    h.finish()
}

/// A running checksum with [`checksum`]'s result over bytes fed in pieces: the
/// length first, then each 8-byte little-endian word, then the tail word padded.
struct Running {
    h: StateHasher,
    word: [u8; 8],
    fill: usize,
}

impl Running {
    fn new(len: usize) -> Running {
        let mut h = StateHasher::new();
        h.u64(len as u64);
        Running {
            h,
            word: [0; 8],
            fill: 0,
        }
    }
    fn feed(&mut self, mut b: &[u8]) {
        while !b.is_empty() {
            let k = (8 - self.fill).min(b.len());
            self.word[self.fill..self.fill + k].copy_from_slice(&b[..k]);
            self.fill += k;
            b = &b[k..];
            if self.fill == 8 {
                self.h.u64(u64::from_le_bytes(self.word));
                self.fill = 0;
            }
        }
    }
    fn finish(mut self) -> u64 {
        self.word[self.fill..].fill(0);
        self.h.u64(u64::from_le_bytes(self.word));
        self.h.finish()
    }
}

/// Where the writer's bytes go.
enum Sink<'a> {
    /// Nowhere: the size query counts them.
    Count,
    Buf(Vec<u8>),
    /// A stream, through a buffer, with the running checksum; `out` returns false
    /// when it failed, and nothing more is sent.
    Stream {
        out: &'a mut dyn FnMut(&[u8]) -> bool,
        buf: Vec<u8>,
        sum: Running,
        failed: bool,
    },
}

/// The writer. Counting, into memory or to a stream: the size of a checkpoint comes
/// from the same code that writes one, without the bytes.
struct W<'a> {
    len: usize,
    sink: Sink<'a>,
}
impl W<'_> {
    fn put(&mut self, b: &[u8]) {
        self.len += b.len();
        match &mut self.sink {
            Sink::Count => {}
            Sink::Buf(v) => v.extend_from_slice(b),
            Sink::Stream {
                out,
                buf,
                sum,
                failed,
            } => {
                sum.feed(b);
                buf.extend_from_slice(b);
                if buf.len() >= 1 << 16 {
                    *failed = *failed || !out(buf);
                    buf.clear();
                }
            }
        }
    }
    fn u32(&mut self, x: u32) {
        self.put(&x.to_le_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.put(&x.to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    fn real<R: Real>(&mut self, x: R) {
        let words = x.to_words();
        for &word in &words[..R::WORDS] {
            self.u64(word);
        }
    }
}

/// The size in bytes of [`write`]'s result, counted without producing it.
pub(crate) fn size(sim: &Simulation) -> usize {
    let mut w = W {
        len: 0,
        sink: Sink::Count,
    };
    write_body(&mut w, sim, 0);
    w.len + 8
}

/// The oldest format version that holds the state: 5, or the first version that
/// knows each of its wall kinds.
fn version_of(sim: &Simulation) -> u32 {
    with_body!(&sim.body, e => e.world.get().map_or(5, |w| {
        [w.walls.x, w.walls.y]
            .into_iter()
            .flatten()
            .flat_map(|p| [p.lower, p.upper])
            .fold(5, |v, wall| v.max(wall.registration().since_format))
    }))
}

/// The header's total length and its own checksum, for a checkpoint of `total`
/// bytes in format `version`.
fn header_words(total: usize, version: u32) -> (u64, u64) {
    let mut head = [0u8; 20];
    head[..8].copy_from_slice(MAGIC);
    head[8..12].copy_from_slice(&version.to_le_bytes());
    head[12..20].copy_from_slice(&(total as u64).to_le_bytes());
    (total as u64, checksum(&head))
}

pub(crate) fn write(sim: &Simulation) -> Vec<u8> {
    let total = size(sim);
    let mut w = W {
        len: 0,
        sink: Sink::Buf(Vec::with_capacity(total)),
    };
    write_body(&mut w, sim, total);
    let Sink::Buf(mut buf) = w.sink else {
        unreachable!("written into memory")
    };
    let c = checksum(&buf);
    buf.extend_from_slice(&c.to_le_bytes());
    buf
}

/// [`write`]'s bytes, streamed to `out` in pieces of about 64 KiB: no copy of the
/// state is made (its size is counted first, for the header). `out` returns false
/// when it fails; then so does this.
pub(crate) fn write_to(sim: &Simulation, out: &mut dyn FnMut(&[u8]) -> bool) -> bool {
    let total = size(sim);
    let mut w = W {
        len: 0,
        sink: Sink::Stream {
            out,
            buf: Vec::with_capacity(1 << 16),
            sum: Running::new(total - 8),
            failed: false,
        },
    };
    write_body(&mut w, sim, total);
    let Sink::Stream {
        out,
        mut buf,
        sum,
        failed,
    } = w.sink
    else {
        unreachable!("written to a stream")
    };
    buf.extend_from_slice(&sum.finish().to_le_bytes());
    !failed && out(&buf)
}

/// Everything but the final checksum; the header's length and checksum for a
/// checkpoint of `total` bytes (zeros when only counting).
fn write_body(w: &mut W, sim: &Simulation, total: usize) {
    let version = version_of(sim);
    let (len, sum) = if total == 0 {
        (0, 0)
    } else {
        header_words(total, version)
    };
    w.put(MAGIC);
    w.u32(version);
    w.u64(len);
    w.u64(sum);
    with_body!(&sim.body, e => write_engine(w, e, sim.e0));
}

fn write_engine<S: Persist, R: Real, Wo: World>(w: &mut W, e: &Engine<S, R, Wo>, e0: f64) {
    w.u32(S::KIND);
    w.u32(R::PRECISION.significand_bits());
    w.u32(Wo::KIND);
    write_common(w, e, e0);
    e.species.write(w);
    if let Some(s) = e.world.get() {
        write_world(w, s, &e.counters);
    }
    write_disks(w, e);
}

fn write_world(w: &mut W, s: &Surroundings, c: &Counters) {
    for p in [s.walls.x, s.walls.y] {
        match p {
            None => w.u32(0),
            Some(p) => {
                w.u32(1);
                for wall in [p.lower, p.upper] {
                    w.u32(wall.code());
                    for &v in wall.parameters().values() {
                        w.f64(v);
                    }
                }
            }
        }
    }
    w.f64(s.gravity[0]);
    w.f64(s.gravity[1]);
    match s.thermostat {
        None => w.u32(0),
        Some(t) => {
            w.u32(1);
            w.f64(t.rate);
            w.f64(t.strength);
        }
    }
    let (seed, word) = s.random.position();
    w.put(&seed);
    w.u64(word as u64);
    w.u64((word >> 64) as u64);
    w.f64(s.next_kick);
    for x in s.impulse.iter().flatten() {
        w.f64(*x);
    }
    w.f64(s.injected);
    for x in s.heat.iter().flatten() {
        w.f64(*x);
    }
    w.u64(c.walls);
    w.u64(c.kicks);
    w.u64(c.shear_windows);
    match s.shear {
        None => w.u32(0),
        Some(le) => {
            w.u32(1);
            w.f64(le.rate);
            w.f64(le.offset0);
            w.u64(le.window as u64);
        }
    }
    for x in s.stress {
        w.f64(x);
    }
    for x in s.traction.iter().flatten().flatten() {
        w.f64(*x);
    }
}

fn write_common<S: Species, R: Real, Wo: World>(w: &mut W, e: &Engine<S, R, Wo>, e0: f64) {
    w.u64(e.n() as u64);
    w.f64(e.grid.lx);
    w.f64(e.grid.ly);
    w.u32(e.grid.mx);
    w.u32(e.grid.my);
    match e.law.dependent_words() {
        // Threshold (3: r, v0) and viscoelastic (4: delta, 0), from version 5.
        Some((kind, a, b)) => {
            w.u32(kind);
            w.f64(a);
            w.f64(b);
        }
        None => {
            let (kind, value) = match e.law.restitution {
                Restitution::ContactVelocity(r) => (1, r),
                Restitution::MomentumExchange(r) => (2, r),
                _ => (0, 1.0),
            };
            w.u32(kind);
            w.f64(value);
        }
    }
    w.f64(e.law.tc);
    w.f64(e.collapse.rel);
    w.u32(e.collapse.limit as u32);
    w.real(e.now);
    w.real(e.obs);
    w.real(e.rebase_before);
    for x in [e.base.0, e.base.1, e.t_scale, e0, e.obs_abs, e.virial] {
        w.f64(x);
    }
    let c = e.counters;
    for x in [
        e.events_since_rebase,
        c.collisions,
        c.crossings,
        c.invalidated,
        c.rebases,
        e.window_start,
        e.same_time_events,
    ] {
        w.u64(x);
    }
}

fn write_disks<S: Species, R: Real, Wo: World>(w: &mut W, e: &Engine<S, R, Wo>) {
    for i in 0..e.n() {
        let d = e.disks[i];
        for x in [d.x, d.y, d.vx, d.vy, d.t, d.pred.time] {
            w.real(x);
        }
        w.u32(d.pred.partner);
        w.u32(d.pred.stamp);
        w.u32(d.stamp);
        w.u32(e.burst[i] as u32);
        w.u32(e.cell[i]);
        w.u32(e.ids[i]);
    }
    w.u32(!e.last_collision.is_empty() as u32);
    for &t in &e.last_collision {
        w.real(t);
    }
    match e.rough {
        None => w.u32(0),
        Some(rough) => {
            w.u32(1);
            w.f64(rough.beta);
            w.f64(rough.q);
            for &x in &e.spin {
                w.real(x);
            }
        }
    }
}

/// Where the reader's bytes come from: the body of an in-memory checkpoint (its
/// checksum already verified), or a stream, checksummed as it is read.
enum Src<'a> {
    Slice(&'a [u8]),
    Stream {
        inp: &'a mut dyn FnMut(&mut [u8]) -> Result<usize, String>,
        sum: Running,
        /// Why the stream failed (other than by ending).
        err: Option<String>,
    },
}

/// Fills `buf` from a reader that returns how many bytes it gave (0 at the end):
/// `Ok(false)` when the stream ended first.
fn fill(
    inp: &mut dyn FnMut(&mut [u8]) -> Result<usize, String>,
    buf: &mut [u8],
) -> Result<bool, String> {
    let mut got = 0;
    while got < buf.len() {
        match inp(&mut buf[got..])? {
            0 => return Ok(false),
            k => got += k.min(buf.len() - got),
        }
    }
    Ok(true)
}

struct Rd<'a> {
    src: Src<'a>,
    /// Bytes of the body consumed (the header included).
    at: usize,
    /// The body's length: the checkpoint's minus its final checksum.
    end: usize,
    /// The checkpoint's format version.
    version: u32,
}
impl Rd<'_> {
    fn bytes<const K: usize>(&mut self) -> Result<[u8; K], CheckpointError> {
        let end = self.at.checked_add(K).ok_or(CheckpointError::Truncated)?;
        if end > self.end {
            return Err(CheckpointError::Truncated);
        }
        let mut out = [0u8; K];
        match &mut self.src {
            Src::Slice(b) => out.copy_from_slice(&b[self.at..end]),
            Src::Stream { inp, sum, err } => match fill(*inp, &mut out) {
                Ok(true) => sum.feed(&out),
                Ok(false) => return Err(CheckpointError::Truncated),
                Err(e) => {
                    *err = Some(e.clone());
                    return Err(CheckpointError::Read(e));
                }
            },
        }
        self.at = end;
        Ok(out)
    }
    fn u32(&mut self) -> Result<u32, CheckpointError> {
        Ok(u32::from_le_bytes(self.bytes::<4>()?))
    }
    fn u64(&mut self) -> Result<u64, CheckpointError> {
        Ok(u64::from_le_bytes(self.bytes::<8>()?))
    }
    fn f64(&mut self) -> Result<f64, CheckpointError> {
        Ok(f64::from_bits(self.u64()?))
    }
    /// A value of the state: any bits the type can hold (infinities included).
    fn real<X: Real>(&mut self, what: &'static str) -> Result<X, CheckpointError> {
        let mut w = [0u64; 2];
        for word in w.iter_mut().take(X::WORDS) {
            *word = self.u64()?;
        }
        X::from_words(w).ok_or(CheckpointError::Invalid(what))
    }
    /// A finite value of the state.
    fn finite_real<X: Real>(&mut self, what: &'static str) -> Result<X, CheckpointError> {
        let x: X = self.real(what)?;
        if x.to_f64().is_finite() {
            Ok(x)
        } else {
            Err(CheckpointError::Invalid(what))
        }
    }
    fn finite(&mut self, what: &'static str) -> Result<f64, CheckpointError> {
        let x = self.f64()?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(CheckpointError::Invalid(what))
        }
    }
    fn left(&self) -> usize {
        self.end - self.at
    }
}

/// Room for one value per disk, reserved once (no doubling as it fills) and fallibly:
/// a stream's N is checked against the length its header claims, not against bytes
/// in hand, so a forged header is refused here rather than aborting the process.
fn per_disk_vec<T>(n: usize) -> Result<Vec<T>, CheckpointError> {
    Ok(crate::pages::huge_room(n)?)
}

fn invalid(ok: bool, what: &'static str) -> Result<(), CheckpointError> {
    if ok {
        Ok(())
    } else {
        Err(CheckpointError::Invalid(what))
    }
}

pub(crate) fn read(bytes: &[u8]) -> Result<Simulation, CheckpointError> {
    // The header (magic, version, total length, header checksum) tells a truncated
    // checkpoint from a corrupt one.
    let magic_len = bytes.len().min(MAGIC.len());
    if bytes[..magic_len] != MAGIC[..magic_len] {
        return Err(CheckpointError::BadMagic);
    }
    if bytes.len() < 12 {
        return Err(CheckpointError::Truncated);
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if !(OLDEST_READ..=FORMAT_VERSION).contains(&version) {
        return Err(CheckpointError::UnsupportedVersion(version));
    }
    if bytes.len() < HEADER_BYTES {
        return Err(CheckpointError::Truncated);
    }
    let word = |at: usize| {
        let mut a = [0u8; 8];
        a.copy_from_slice(&bytes[at..at + 8]);
        u64::from_le_bytes(a)
    };
    if checksum(&bytes[..20]) != word(20) {
        return Err(CheckpointError::ChecksumMismatch);
    }
    let total = word(12);
    if (bytes.len() as u64) < total {
        return Err(CheckpointError::Truncated);
    }
    if bytes.len() as u64 != total {
        return Err(CheckpointError::Invalid(
            "trailing bytes after the checkpoint",
        ));
    }
    let (body, stored) = bytes.split_at(bytes.len() - 8);
    let mut s = [0u8; 8];
    s.copy_from_slice(stored);
    if checksum(body) != u64::from_le_bytes(s) {
        return Err(CheckpointError::ChecksumMismatch);
    }
    let mut r = Rd {
        src: Src::Slice(body),
        at: HEADER_BYTES,
        end: body.len(),
        version,
    };
    read_state(&mut r, version)
}

/// [`read`] from a stream, reading exactly the checkpoint's bytes: no copy of them is
/// kept, the checksum is computed as they pass, and the state is built as they are
/// read. A state that fails its checks is told from corrupt bytes by reading on to
/// the checksum. `inp` fills a buffer and says how many bytes it gave (0 at the end).
pub(crate) fn read_from(
    inp: &mut dyn FnMut(&mut [u8]) -> Result<usize, String>,
) -> Result<Simulation, CheckpointError> {
    let mut head = [0u8; HEADER_BYTES];
    let mut got = 0;
    while got < HEADER_BYTES {
        match inp(&mut head[got..]).map_err(CheckpointError::Read)? {
            0 => break,
            k => got += k.min(HEADER_BYTES - got),
        }
    }
    let magic_len = got.min(MAGIC.len());
    if head[..magic_len] != MAGIC[..magic_len] {
        return Err(CheckpointError::BadMagic);
    }
    if got < 12 {
        return Err(CheckpointError::Truncated);
    }
    let version = u32::from_le_bytes([head[8], head[9], head[10], head[11]]);
    if !(OLDEST_READ..=FORMAT_VERSION).contains(&version) {
        return Err(CheckpointError::UnsupportedVersion(version));
    }
    if got < HEADER_BYTES {
        return Err(CheckpointError::Truncated);
    }
    let word = |at: usize| {
        let mut a = [0u8; 8];
        a.copy_from_slice(&head[at..at + 8]);
        u64::from_le_bytes(a)
    };
    if checksum(&head[..20]) != word(20) {
        return Err(CheckpointError::ChecksumMismatch);
    }
    let total = word(12);
    if total < HEADER_BYTES as u64 + 8 || total > usize::MAX as u64 {
        return Err(CheckpointError::Invalid("checkpoint length"));
    }
    let end = total as usize - 8;
    let mut sum = Running::new(end);
    sum.feed(&head);
    let mut r = Rd {
        src: Src::Stream {
            inp,
            sum,
            err: None,
        },
        at: HEADER_BYTES,
        end,
        version,
    };
    let state = read_state(&mut r, version);
    if let Src::Stream { err: Some(e), .. } = &r.src {
        return Err(CheckpointError::Read(e.clone()));
    }
    if matches!(state, Err(CheckpointError::Truncated)) {
        return Err(CheckpointError::Truncated);
    }
    // On to the checksum (past whatever a failed check left unread).
    while r.left() >= 8 {
        r.u64()?;
    }
    while r.left() > 0 {
        r.bytes::<1>()?;
    }
    let Src::Stream { inp, sum, .. } = r.src else {
        unreachable!("a stream")
    };
    let mut stored = [0u8; 8];
    if !fill(inp, &mut stored).map_err(CheckpointError::Read)? {
        return Err(CheckpointError::Truncated);
    }
    if sum.finish() != u64::from_le_bytes(stored) {
        return Err(CheckpointError::ChecksumMismatch);
    }
    state
}

/// The state after the header: the species kind, the precision, the world, and on.
fn read_state(r: &mut Rd, version: u32) -> Result<Simulation, CheckpointError> {
    let kind = r.u32()?;
    let precision = match r.u32()? {
        24 => Precision::F32,
        53 => Precision::F64,
        106 => Precision::DoubleDouble,
        _ => return Err(CheckpointError::Invalid("unknown precision")),
    };
    let world = if version >= 4 {
        r.u32()?
    } else {
        Periodic::KIND
    };
    let (body, e0) = match (precision, world) {
        (Precision::F64, Periodic::KIND) => read_engine::<f64, Periodic>(r, kind, version)?,
        (Precision::F32, Periodic::KIND) => read_engine::<f32, Periodic>(r, kind, version)?,
        (Precision::DoubleDouble, Periodic::KIND) => read_engine::<Dd, Periodic>(r, kind, version)?,
        (Precision::F64, General::<false>::KIND) => {
            read_engine::<f64, General<false>>(r, kind, version)?
        }
        (Precision::F64, General::<true>::KIND) => {
            read_engine::<f64, General<true>>(r, kind, version)?
        }
        (Precision::F64, General::<true, true>::KIND) if version >= 7 => {
            read_engine::<f64, General<true, true>>(r, kind, version)?
        }
        (_, 1..=3) => {
            return Err(CheckpointError::Invalid(
                "walls, fields and driving run f64 states only",
            ))
        }
        _ => return Err(CheckpointError::Invalid("unknown world kind")),
    };
    invalid(r.left() == 0, "trailing bytes")?;
    Ok(Simulation { body, e0 })
}

/// Everything after the precision word, for a state of precision R.
fn read_engine<R: Real, Wo: World>(
    r: &mut Rd,
    kind: u32,
    version: u32,
) -> Result<(Body, f64), CheckpointError>
where
    Body: From<Engine<Mono, R, Wo>> + From<Engine<Poly, R, Wo>>,
{
    let c = read_common::<R>(r)?;
    let n = c.n;
    let body = match kind {
        0 => {
            let sigma = r.finite("diameter")?;
            let mass = r.finite("mass")?;
            invalid(sigma > 0.0 && mass > 0.0, "diameter and mass must be > 0")?;
            let world = if Wo::PLAIN {
                None
            } else {
                Some(read_world_of::<Wo>(r)?)
            };
            read_disks::<_, R, Wo>(r, Mono::new(sigma, mass), c, world, version)?.into()
        }
        1 => {
            invalid(r.left() / 16 >= n, "disk count exceeds the data")?;
            let mut d = per_disk_vec(n)?;
            for _ in 0..n {
                d.push(r.finite("diameter")?);
            }
            let mut m = per_disk_vec(n)?;
            for _ in 0..n {
                m.push(r.finite("mass")?);
            }
            invalid(
                d.iter().chain(&m).all(|&x| x > 0.0),
                "diameters and masses must be > 0",
            )?;
            let world = if Wo::PLAIN {
                None
            } else {
                Some(read_world_of::<Wo>(r)?)
            };
            read_disks::<_, R, Wo>(r, Poly::new(d, m), c, world, version)?.into()
        }
        _ => return Err(CheckpointError::Invalid("unknown species kind")),
    };
    Ok((body, c.e0))
}

#[derive(Clone, Copy)]
struct Common<R> {
    n: usize,
    grid_l: (f64, f64),
    grid_m: (u32, u32),
    law: Law,
    collapse: CollapseRule,
    now: R,
    obs: R,
    rebase_before: R,
    /// base (two words), t_scale, e0, obs_abs, virial.
    clock: [f64; 6],
    e0: f64,
    counts: [u64; 7],
}

fn read_common<R: Real>(r: &mut Rd) -> Result<Common<R>, CheckpointError> {
    let n = r.u64()?;
    invalid(
        n >= 1 && n <= crate::engine::MAX_DISKS as u64,
        "disk count out of range",
    )?;
    let n = n as usize;
    let lx = r.finite("box side")?;
    let ly = r.finite("box side")?;
    invalid(lx > 0.0 && ly > 0.0, "box sides must be > 0")?;
    let (mx, my) = (r.u32()?, r.u32()?);
    invalid(
        (1..=MAX_CELLS_PER_SIDE).contains(&mx) && (1..=MAX_CELLS_PER_SIDE).contains(&my),
        "cell grid out of range",
    )?;
    invalid(
        (mx as u64) * (my as u64) <= 16 * n as u64 + 64,
        "more cells than the scene can have",
    )?;
    let kind = r.u32()?;
    let value = r.f64()?;
    let restitution = match kind {
        0 => Restitution::Elastic,
        1 => Restitution::ContactVelocity(value),
        2 => Restitution::MomentumExchange(value),
        3 if r.version >= 5 => Restitution::Threshold {
            r: value,
            v0: r.f64()?,
        },
        4 if r.version >= 5 => {
            let unused = r.f64()?;
            invalid(unused == 0.0, "the viscoelastic law has one parameter")?;
            Restitution::Viscoelastic { delta: value }
        }
        _ => return Err(CheckpointError::Invalid("unknown restitution model")),
    };
    let tc = r.f64()?;
    let law = Law::new(restitution, tc).map_err(CheckpointError::Scene)?;
    let rel = r.finite("collapse rule")?;
    let limit = r.u32()?;
    invalid(
        rel >= 0.0 && (1..=u16::MAX as u32).contains(&limit),
        "collapse rule out of range",
    )?;
    let now: R = r.finite_real("clock")?;
    let obs: R = r.finite_real("clock")?;
    let rebase_before: R = r.real("clock limit")?;
    invalid(
        !rebase_before.to_f64().is_nan() && rebase_before >= R::ZERO,
        "clock limit out of range",
    )?;
    let mut clock = [0.0; 6];
    for x in clock.iter_mut() {
        *x = r.finite("clock")?;
    }
    invalid(obs >= now && clock[2] >= 0.0, "clock out of order")?;
    let e0 = clock[3];
    let mut counts = [0u64; 7];
    for x in counts.iter_mut() {
        *x = r.u64()?;
    }
    invalid(counts[5] <= counts[1], "counter window out of order")?;
    Ok(Common {
        n,
        grid_l: (lx, ly),
        grid_m: (mx, my),
        law,
        collapse: CollapseRule {
            rel,
            limit: limit as u16,
        },
        now,
        obs,
        rebase_before,
        clock,
        e0,
        counts,
    })
}

/// [`read_world`] for the engine of world `Wo`: its moving walls, and only they,
/// make it the moving-wall engine.
fn read_world_of<Wo: World>(r: &mut Rd) -> Result<(Surroundings, [u64; 3]), CheckpointError> {
    let w = read_world(r)?;
    invalid(
        w.0.moving_walls() == Wo::MOVING,
        "the world kind does not match its walls",
    )?;
    Ok(w)
}

/// A general world's surroundings and their counters (walls, kicks, shear windows).
fn read_world(r: &mut Rd) -> Result<(Surroundings, [u64; 3]), CheckpointError> {
    let mut sides = [None, None];
    for side in sides.iter_mut() {
        match r.u32()? {
            0 => {}
            1 => {
                let mut wall = || -> Result<Wall, CheckpointError> {
                    let code = r.u32()?;
                    let kind = crate::world::wall::KINDS
                        .get(code as usize)
                        .filter(|k| r.version >= k.since_format)
                        .ok_or(CheckpointError::Invalid("unknown wall kind"))?;
                    let mut values = [0.0; 3];
                    let values = &mut values[..kind.parameters.len()];
                    for v in values.iter_mut() {
                        *v = r.finite("wall")?;
                    }
                    let w = Wall::from_code(code, values)
                        .ok_or(CheckpointError::Invalid("unknown wall kind"))?;
                    w.check("wall").map_err(CheckpointError::Scene)?;
                    Ok(w)
                };
                let lower = wall()?;
                let upper = wall()?;
                *side = Some(WallPair { lower, upper });
            }
            _ => return Err(CheckpointError::Invalid("unknown axis kind")),
        }
    }
    let walls = Walls {
        x: sides[0],
        y: sides[1],
    };
    let gravity = [r.finite("gravity")?, r.finite("gravity")?];
    crate::world::check_gravity(gravity, &walls).map_err(CheckpointError::Scene)?;
    let thermostat = match r.u32()? {
        0 => None,
        1 => {
            let t = Thermostat {
                rate: r.finite("thermostat")?,
                strength: r.finite("thermostat")?,
            };
            crate::world::check_thermostat(&t).map_err(CheckpointError::Scene)?;
            Some(t)
        }
        _ => return Err(CheckpointError::Invalid("unknown thermostat kind")),
    };
    let mut seed = [0u8; 32];
    seed.copy_from_slice(&r.bytes::<32>()?);
    let word = r.u64()? as u128 | (r.u64()? as u128) << 64;
    let next_kick = r.f64()?;
    invalid(
        !next_kick.is_nan() && (next_kick == f64::INFINITY) == thermostat.is_none(),
        "next kick does not match the thermostat",
    )?;
    let mut impulse = [[0.0; 2]; 2];
    for x in impulse.iter_mut().flatten() {
        *x = r.finite("wall impulse")?;
    }
    let injected = r.finite("energy injected")?;
    let mut heat = [[0.0; 2]; 2];
    for x in heat.iter_mut().flatten() {
        *x = r.finite("wall heat")?;
    }
    let counts = [r.u64()?, r.u64()?, r.u64()?];
    let shear = match r.u32()? {
        0 => None,
        1 => {
            let rate = r.finite("shear rate")?;
            crate::world::check_shear(rate, &walls).map_err(CheckpointError::Scene)?;
            let offset0 = r.finite("shear offset")?;
            let window = r.u64()? as i64;
            invalid(rate != 0.0, "a shear flow of rate 0")?;
            Some((rate, offset0, window))
        }
        _ => return Err(CheckpointError::Invalid("unknown shear kind")),
    };
    let mut stress = [0.0; 3];
    for x in stress.iter_mut() {
        *x = r.finite("collision stress")?;
    }
    let mut s = Surroundings::new(walls, gravity, thermostat, 0);
    s.stress = stress;
    if let Some(t) = s.traction.as_mut() {
        for x in t.iter_mut().flatten() {
            *x = r.finite("wall traction")?;
        }
    }
    s.heat = heat;
    if let Some((rate, offset0, window)) = shear {
        // The box side is checked against the offset by the caller, which knows it.
        s.shear = Some(crate::world::LeesEdwards {
            rate,
            u: 0.0,
            offset0,
            window,
        });
    }
    s.random = crate::random::Random::at_position(seed, word);
    s.next_kick = next_kick;
    s.impulse = impulse;
    s.injected = injected;
    Ok((s, counts))
}

fn read_disks<S: Species, R: Real, Wo: World>(
    r: &mut Rd,
    species: S,
    c: Common<R>,
    world: Option<(Surroundings, [u64; 3])>,
    version: u32,
) -> Result<Engine<S, R, Wo>, CheckpointError> {
    invalid(
        world.is_some() != Wo::PLAIN,
        "world data does not match the world kind",
    )?;
    if let Some((w, _)) = &world {
        invalid(
            Wo::FIELD == (w.gravity != [0.0; 2]),
            "field does not match the world kind",
        )?;
    }
    let (mut pending_world, world_counts) = match world {
        Some((w, k)) => (Some(w), k),
        None => (None, [0, 0, 0]),
    };
    if let Some(le) = pending_world.as_mut().and_then(|w| w.shear.as_mut()) {
        let (lx, ly) = c.grid_l;
        let (mx, my) = c.grid_m;
        le.u = le.rate * ly;
        // The offset within its window's cells, on the branch the windows keep.
        let wx = lx / mx as f64;
        let k = le.window as f64;
        let slack = 1e-9 * lx;
        invalid(
            mx >= 5 && my >= 3 && le.window.unsigned_abs() <= mx as u64,
            "shear window out of range",
        )?;
        let at = le.offset0 + le.u * c.now.to_f64();
        invalid(
            at >= k * wx - slack && at <= (k + 1.0) * wx + slack,
            "shear offset outside its window",
        )?;
    }
    let n = c.n;
    invalid(
        r.left() / per_disk_bytes::<R>() >= n,
        "disk count exceeds the data",
    )?;
    let (lx, ly) = c.grid_l;
    let (mx, my) = c.grid_m;
    let dmax = species.max_diameter();
    let grid = Grid::with_counts(lx, ly, mx, my, dmax);
    invalid(lx.min(ly) > dmax, "box smaller than a disk")?;
    // As `Grid::new` makes them: along a side of two or more cells, at least a
    // diameter and the rounding margin wide (a single cell spans the box).
    let gap = (dmax + rounding_margin(lx, ly, dmax)) * (1.0 - 1e-12);
    invalid(
        (mx == 1 || grid.wx >= gap) && (my == 1 || grid.wy >= gap),
        "cells narrower than a disk and the rounding margin",
    )?;
    let mut disks = per_disk_vec(n)?;
    let mut burst = per_disk_vec(n)?;
    let mut cell = per_disk_vec(n)?;
    let mut ids = per_disk_vec(n)?;
    let mut seen = alloc::vec![false; n];
    for _ in 0..n {
        let mut d = Disk::<R>::at_rest(
            r.finite_real("position")?,
            r.finite_real("position")?,
            r.finite_real("velocity")?,
            r.finite_real("velocity")?,
        );
        d.t = r.finite_real("disk time")?;
        // Predictions, clocks and cells are checked with the whole state below.
        let time: R = r.real("prediction time")?;
        let partner = r.u32()?;
        let pstamp = r.u32()?;
        let s = r.u32()?;
        let b = r.u32()?;
        invalid(b <= u16::MAX as u32, "burst counter out of range")?;
        let k = r.u32()?;
        // The cell lists are linked from it before the state check runs.
        let (cx, cy) = crate::grid::unpack_cell(k);
        invalid(cx < mx && cy < my, "cell out of range")?;
        let id = r.u32()? as usize;
        invalid(id < n && !seen[id], "disk numbers are not a permutation")?;
        seen[id] = true;
        ids.push(id as u32);
        d.pred = Prediction {
            time,
            partner,
            stamp: pstamp,
        };
        d.stamp = s;
        disks.push(d);
        burst.push(b as u16);
        cell.push(k);
    }
    let has_tc = r.u32()?;
    invalid(
        has_tc <= 1 && (has_tc == 1) == (c.law.tc > 0.0),
        "TC data does not match the law",
    )?;
    let mut last_collision = Vec::new();
    if has_tc == 1 {
        invalid(r.left() / (8 * R::WORDS) >= n, "TC data truncated")?;
        for _ in 0..n {
            let t: R = r.real("TC time")?;
            invalid(!t.to_f64().is_nan() && t != R::INFINITY, "TC time")?;
            last_collision.push(t);
        }
    }
    let (mut rough, mut spin) = (None, Vec::new());
    if version >= 5 {
        match r.u32()? {
            0 => {}
            1 => {
                let roughness = Roughness {
                    beta: r.finite("roughness")?,
                    q: r.finite("roughness")?,
                };
                rough = Rough::of(Some(roughness)).map_err(CheckpointError::Scene)?;
                invalid(rough.is_some(), "smooth disks stored as rough")?;
                invalid(
                    r.left() / (8 * R::WORDS) >= n,
                    "angular velocities truncated",
                )?;
                for _ in 0..n {
                    spin.push(r.finite_real("angular velocity")?);
                }
            }
            _ => return Err(CheckpointError::Invalid("unknown roughness kind")),
        }
    }
    let (now, obs) = (c.now, c.obs);
    let [b0, b1, t_scale, _, obs_abs, virial] = c.clock;
    let [since, collisions, crossings, invalidated, rebases, window_start, same] = c.counts;
    // Every invariant of the state, in the one check that every state entering the
    // engine passes (`invariants.rs`), before any key is computed from it.
    let e = Engine::assemble_checked(
        Parts {
            species,
            world: Wo::from_surroundings(pending_world),
            law: c.law,
            grid,
            disks,
            fresh: false,
            burst,
            last_collision,
            rough,
            spin,
            cell: Some(cell),
            ids,
            now,
            obs,
            obs_abs,
            base: (b0, b1),
            events_since_rebase: since,
            rebase_before: Some(c.rebase_before),
            counters: Counters {
                collisions,
                crossings,
                invalidated,
                rebases,
                walls: world_counts[0],
                kicks: world_counts[1],
                shear_windows: world_counts[2],
            },
            virial,
            collapse: c.collapse,
            t_scale,
            window_start,
            same_time_events: same,
        },
        |e| e.check_state(true).map_err(CheckpointError::Scene),
    )?;
    // The clock limit was set at the last rebase from the energy then; the energy
    // never grows, so the limit the present state gives is no smaller (1 % slack for
    // the rounding of the energy in long runs). A larger one is a forged limit.
    // Driving and fields may add energy: their bound includes what they can add,
    // and a general world's limit (f64 only) is some 10⁹ box crossings anyway.
    invalid(
        !Wo::PLAIN || e.rebase_before.to_f64() <= 1.01 * e.clock_limit().to_f64(),
        "clock limit beyond what the state allows",
    )?;
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    /// The counted size is the written size, in every precision, for one species
    /// and per-disk species, with the TC model on and off, and it does not change as
    /// the run goes on.
    #[test]
    fn the_counted_size_is_the_written_size() {
        let d: Vec<f64> = (0..100).map(|i| 0.02 + 0.002 * (i % 3) as f64).collect();
        let poly = crate::Sizes::PerDisk {
            diameters: d.clone(),
            masses: d.iter().map(|x| x * x).collect(),
        };
        for p in [Precision::F32, Precision::F64, Precision::DoubleDouble] {
            for per_disk in [false, true] {
                for tc in [0.0, 1e-4] {
                    let mut scene = Scene::lattice(100, 0.2).seed(5).precision(p).tc(tc);
                    if per_disk {
                        scene = scene.sizes(poly.clone());
                    }
                    let mut sim = Simulation::new(&scene).unwrap();
                    let before = size(&sim);
                    assert_eq!(before, write(&sim).len(), "{p:?} {per_disk} {tc}");
                    assert_eq!(sim.advance_collisions(300), crate::Outcome::Reached);
                    assert_eq!(size(&sim), before);
                    assert_eq!(size(&sim), write(&sim).len());
                }
            }
        }
    }

    /// A restored checkpoint must describe a state the engine could have reached:
    /// each forged change below breaks the 3×3 guarantee or the clock, and is refused.
    /// (Only the written bytes matter: the forged engine is never run.)
    #[test]
    fn forged_states_are_refused() {
        let mut sim = Simulation::new(&Scene::lattice(200, 0.3).seed(4)).unwrap();
        assert_eq!(sim.advance_collisions(1000), crate::Outcome::Reached);
        read(&write(&sim)).expect("the untouched state restores");
        fn own_time_far_back<S: Species, R: Real, Wo: World>(e: &mut Engine<S, R, Wo>) {
            // Same stored position, but 50 time units older: at the present the
            // disk is far outside its cell.
            e.disks[0].t = e.now - R::from_f64(50.0);
        }
        fn prediction_in_the_past<S: Species, R: Real, Wo: World>(e: &mut Engine<S, R, Wo>) {
            e.disks[1].pred.time = e.now - R::from_f64(1.0);
        }
        fn no_clock_limit<S: Species, R: Real, Wo: World>(e: &mut Engine<S, R, Wo>) {
            e.rebase_before = R::INFINITY;
        }
        fn cells_narrower_than_a_disk<S: Species, R: Real, Wo: World>(e: &mut Engine<S, R, Wo>) {
            let (l, dmax) = (e.grid.lx, e.species.max_diameter());
            let mx = (l / dmax).ceil() as u32;
            e.grid = Grid::with_counts(l, e.grid.ly, mx, e.grid.my, dmax);
        }
        fn overlapping<S: Species, R: Real, Wo: World>(e: &mut Engine<S, R, Wo>) {
            // Disk 1 put where disk 0 is, in disk 0's cell.
            let d = e.disks[0];
            let (next, pred) = (e.disks[1].next, e.disks[1].pred);
            e.disks[1] = d;
            e.disks[1].x += R::from_f64(1e-3 * e.species.max_diameter());
            (e.disks[1].next, e.disks[1].pred) = (next, pred);
            e.cell[1] = e.cell[0];
        }
        fn too_fast<S: Species, R: Real, Wo: World>(e: &mut Engine<S, R, Wo>) {
            e.disks[2].vx = R::from_f64(1e200);
        }
        type Forge = fn(&mut Body);
        let cases: [(&str, Forge); 6] = [
            (
                "lies outside its cell",
                |b| with_body!(b, e => own_time_far_back(e)),
            ),
            (
                "predicted before the present",
                |b| with_body!(b, e => prediction_in_the_past(e)),
            ),
            ("overlap", |b| with_body!(b, e => overlapping(e))),
            ("speed", |b| with_body!(b, e => too_fast(e))),
            (
                "clock limit beyond what the state allows",
                |b| with_body!(b, e => no_clock_limit(e)),
            ),
            (
                "cells narrower than a disk and the rounding margin",
                |b| with_body!(b, e => cells_narrower_than_a_disk(e)),
            ),
        ];
        for (why, forge) in cases {
            let mut bad = sim.clone();
            forge(&mut bad.body);
            let err = read(&write(&bad)).map(|_| ()).unwrap_err();
            assert!(err.to_string().contains(why), "{why}: {err}");
        }
    }

    /// f32 states of a few fast disks travel far between event-count rebases; the
    /// clock limit keeps the rounding of their event times inside the margin, so every
    /// checkpoint they write restores and continues bit-identically, and no disk ever
    /// leaves its widened cell (at N = 2 the local clock used to reach hundreds of
    /// time units, and about one checkpoint in two thousand was refused).
    #[test]
    fn dilute_f32_states_restore_at_every_event() {
        use crate::real::Precision;
        for (n, seed) in [(2, 3), (2, 4), (3, 5), (8, 1), (12, 2)] {
            let scene = Scene::lattice(n, 0.001)
                .seed(seed)
                .precision(Precision::F32);
            let mut sim = Simulation::new(&scene).unwrap();
            for step in 0..40_000 {
                sim.step();
                let outside = with_body!(&sim.body, e => e.disk_outside_its_cell());
                assert_eq!(outside, None, "n {n} seed {seed} step {step}");
                if step % 97 == 0 {
                    let mut back = read(&write(&sim))
                        .unwrap_or_else(|e| panic!("n {n} seed {seed} step {step}: {e}"));
                    let mut ahead = sim.clone();
                    assert_eq!(back.advance_collisions(50), crate::Outcome::Reached);
                    assert_eq!(ahead.advance_collisions(50), crate::Outcome::Reached);
                    assert_eq!(back.state_hash(), ahead.state_hash());
                }
            }
        }
    }
}
