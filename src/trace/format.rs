//! The trace file's bytes: header, checksummed blocks of records, end block.
//!
//! Layout (little-endian throughout):
//!
//! - header: magic `GRTRACE\0`, format version (u32), payload length (u32), the
//!   payload, and a checksum (u64) of everything before it. The payload holds the
//!   library version, the precision (significand bits), the detail, K and M, the
//!   scene as text, the initial checkpoint and its state hash.
//! - blocks: tag `B`, payload length (u32), records, checksum (u64) of the block.
//! - the end block: tag `E`, the same framing, one end record. Nothing may follow.
//!
//! A record starts with a varint `(advance << 4) | kind`, `advance` being the number
//! of events processed since the previous record's position. Event records take the
//! time as the zigzag varint of the difference of its bit pattern from the previous
//! event's, then the disks as varints (12.1 bytes a collision measured at N = 9·10⁴,
//! docs/golden-trajectories.md).

use super::{Detail, TraceError};
use crate::hash::StateHasher;
use crate::law::Restitution;
use crate::{Event, Precision};
use alloc::string::{String, ToString};
use alloc::vec::Vec;

pub(crate) const MAGIC: &[u8; 8] = b"GRTRACE\0";
/// The format this library writes. Bump on any change of the layout or of what a
/// record means, and only with a reader for the old version kept in
/// [`READ_VERSIONS`] (every trace a released version wrote stays readable;
/// `trace::upgrade` rewrites one in this format).
pub const FORMAT_VERSION: u32 = 1;
/// Every format version ever written, each with its own reader ([`Layout::of`]):
/// 1, written by libgranular 0.2.0, the first version that writes traces.
pub const READ_VERSIONS: &[u32] = &[1];

/// How one format version lays out its header payload and records: the reader
/// dispatches on the version field to the layout's own decoders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Layout {
    /// Format 1 (libgranular 0.2.0): the header payload and records described at
    /// the top of this file.
    V1,
}

impl Layout {
    /// The reader of a format version, if this library has one.
    pub(crate) fn of(version: u32) -> Option<Layout> {
        match version {
            1 => Some(Layout::V1),
            _ => None,
        }
    }
    /// Its version number.
    pub(crate) fn version(self) -> u32 {
        match self {
            Layout::V1 => 1,
        }
    }
}
/// Records are flushed in blocks of about this many bytes (bounded writer memory).
pub(crate) const BLOCK_BYTES: usize = 1 << 16;
/// The largest header or block payload: lengths are 32-bit, so a trace holds
/// checkpoints of up to 4 GiB (3·10⁷ disks in double-double, 5·10⁷ in f64).
pub(crate) const MAX_BLOCK: usize = u32::MAX as usize;

pub(crate) const K_COLLISION: u64 = 0;
pub(crate) const K_CROSSING: u64 = 1;
pub(crate) const K_INVALIDATED: u64 = 2;
pub(crate) const K_HASH: u64 = 3;
pub(crate) const K_CHECKPOINT: u64 = 4;
pub(crate) const K_LAW: u64 = 5;
pub(crate) const K_NUDGE: u64 = 6;
pub(crate) const K_END: u64 = 7;
pub(crate) const K_WALL: u64 = 8;
pub(crate) const K_KICK: u64 = 9;
pub(crate) const K_SHEAR_WINDOW: u64 = 10;

/// Whether a record kind is an event.
pub(crate) fn is_event_kind(kind: u64) -> bool {
    kind <= K_INVALIDATED || (K_WALL..=K_SHEAR_WINDOW).contains(&kind)
}

/// The checksum the header and every block carry: the length, then the bytes as
/// little-endian 64-bit words (the last one zero-padded), through the state hash's
/// word mix. Public for tools that rewrite traces.
pub fn checksum(bytes: &[u8]) -> u64 {
    checksum_parts(bytes, &[])
}

/// The checksum of `a` followed by `b`, without joining them.
pub(crate) fn checksum_parts(a: &[u8], b: &[u8]) -> u64 {
    let mut h = StateHasher::new();
    h.u64((a.len() + b.len()) as u64);
    let mut word = [0u8; 8];
    let mut fill = 0;
    for &x in a.iter() {
        word[fill] = x;
        fill += 1;
        if fill == 8 {
            h.u64(u64::from_le_bytes(word));
            fill = 0;
        }
    }
    // The rest of `b` in whole words once `a`'s tail is topped up.
    let mut rest = b;
    if fill > 0 {
        let k = (8 - fill).min(rest.len());
        word[fill..fill + k].copy_from_slice(&rest[..k]);
        fill += k;
        rest = &rest[k..];
        if fill == 8 {
            h.u64(u64::from_le_bytes(word));
            fill = 0;
        }
    }
    let mut chunks = rest.chunks_exact(8);
    for c in &mut chunks {
        let mut w = [0u8; 8];
        w.copy_from_slice(c);
        h.u64(u64::from_le_bytes(w));
    }
    let tail = chunks.remainder();
    word[fill..fill + tail.len()].copy_from_slice(tail);
    fill += tail.len();
    for x in &mut word[fill..] {
        *x = 0;
    }
    h.u64(u64::from_le_bytes(word));
    h.finish()
}

pub(crate) fn put_varint(out: &mut Vec<u8>, mut x: u64) {
    while x >= 0x80 {
        out.push((x as u8) | 0x80);
        x >>= 7;
    }
    out.push(x as u8);
}

pub(crate) fn zigzag(x: i64) -> u64 {
    ((x << 1) ^ (x >> 63)) as u64
}

fn unzigzag(x: u64) -> i64 {
    ((x >> 1) as i64) ^ -((x & 1) as i64)
}

pub(crate) fn put_u64(out: &mut Vec<u8>, x: u64) {
    out.extend_from_slice(&x.to_le_bytes());
}

pub(crate) fn put_bytes(out: &mut Vec<u8>, b: &[u8]) {
    put_varint(out, b.len() as u64);
    out.extend_from_slice(b);
}

/// What the header says.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// The library version that wrote the trace.
    pub library: String,
    /// The precision of the recorded state.
    pub precision: Precision,
    /// What was recorded per event.
    pub detail: Detail,
    /// The trace hash was recorded every this many events (0: never).
    pub hash_every: u64,
    /// A checkpoint was recorded every this many events (0: never).
    pub checkpoint_every: u64,
    /// The scene, as text for people (the replay starts from the initial checkpoint).
    pub scene: String,
    /// The state hash of the initial state.
    pub initial_hash: u64,
}

pub(crate) fn precision_code(p: Precision) -> u32 {
    p.significand_bits()
}

fn precision_of(bits: u32) -> Option<Precision> {
    [Precision::F32, Precision::F64, Precision::DoubleDouble]
        .into_iter()
        .find(|p| p.significand_bits() == bits)
}

pub(crate) fn detail_code(d: Detail) -> u8 {
    match d {
        Detail::Hashes => 0,
        Detail::Collisions => 1,
        Detail::Events => 2,
    }
}

fn detail_of(c: u8) -> Option<Detail> {
    match c {
        0 => Some(Detail::Hashes),
        1 => Some(Detail::Collisions),
        2 => Some(Detail::Events),
        _ => None,
    }
}

/// A law's record: its code, its first value, and the second value of the
/// two-parameter codes (3, threshold: r then v0; 4, viscoelastic: δ then 0),
/// which only those codes carry. Readers that predate codes 3 and 4 refuse such a
/// record as an unknown law.
pub(crate) fn law_code(r: Restitution) -> (u8, f64, Option<f64>) {
    match r {
        Restitution::Elastic => (0, 1.0, None),
        Restitution::ContactVelocity(x) => (1, x, None),
        Restitution::MomentumExchange(x) => (2, x, None),
        Restitution::Threshold { r, v0 } => (3, r, Some(v0)),
        Restitution::Viscoelastic { delta } => (4, delta, Some(0.0)),
    }
}

/// The header block's bytes (`None`: the initial state is too large for a header).
pub(crate) fn header_bytes(h: &Header, initial: &[u8]) -> Option<Vec<u8>> {
    let mut p = Vec::new();
    put_bytes(&mut p, h.library.as_bytes());
    p.extend_from_slice(&precision_code(h.precision).to_le_bytes());
    p.push(detail_code(h.detail));
    put_varint(&mut p, h.hash_every);
    put_varint(&mut p, h.checkpoint_every);
    put_bytes(&mut p, h.scene.as_bytes());
    put_bytes(&mut p, initial);
    put_u64(&mut p, h.initial_hash);
    if p.len() > MAX_BLOCK {
        return None;
    }
    let mut out = Vec::with_capacity(p.len() + 24);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(p.len() as u32).to_le_bytes());
    out.extend_from_slice(&p);
    let c = checksum(&out);
    put_u64(&mut out, c);
    Some(out)
}

/// One record, as read. `at` is the number of events processed before it applies:
/// an event record is event number `at` (counting from 1); any other record
/// describes the state after event `at`.
#[derive(Clone, Debug, PartialEq)]
pub enum Record<'a> {
    /// An event.
    Event {
        /// Its number.
        at: u64,
        /// What it was.
        event: Event,
        /// The time after it.
        time: f64,
    },
    /// The trace hash (every event since the start, chained).
    Hash {
        /// After this many events.
        at: u64,
        /// The hash.
        value: u64,
    },
    /// A full checkpoint.
    Checkpoint {
        /// After this many events.
        at: u64,
        /// `Simulation::state_hash` of the state.
        state_hash: u64,
        /// The trace hash's running state there.
        chain: u64,
        /// The checkpoint bytes.
        bytes: &'a [u8],
    },
    /// The collision law was changed.
    Law {
        /// After this many events.
        at: u64,
        /// The new law.
        restitution: Restitution,
        /// The new TC duration.
        tc: f64,
    },
    /// A test-only change of one velocity component by a number of f64 ulps.
    Nudge {
        /// After this many events.
        at: u64,
        /// The disk.
        disk: u64,
        /// 0 for x, 1 for y.
        component: u8,
        /// Ulps added.
        ulps: i64,
    },
    /// The end of the run.
    End {
        /// Events processed.
        at: u64,
        /// Collisions since time zero.
        collisions: u64,
        /// The time.
        time: f64,
        /// `Simulation::state_hash` of the final state.
        state_hash: u64,
    },
}

impl Record<'_> {
    /// The record's position: the number of events processed before it.
    pub fn at(&self) -> u64 {
        match *self {
            Record::Event { at, .. }
            | Record::Hash { at, .. }
            | Record::Checkpoint { at, .. }
            | Record::Law { at, .. }
            | Record::Nudge { at, .. }
            | Record::End { at, .. } => at,
        }
    }
}

/// A cursor over the file's bytes that names the offset of whatever fails.
struct Cur<'a> {
    b: &'a [u8],
    at: usize,
    end: usize,
}

impl<'a> Cur<'a> {
    /// The bytes end at `self.end` inside `what`, which starts at `self.at`: the
    /// offset named is where the bytes end, not where the item started.
    fn truncated(&self, what: &str) -> TraceError {
        TraceError::Truncated {
            offset: self.end as u64,
            what: alloc::format!("{what}, which starts at byte {}", self.at),
        }
    }
    fn take(&mut self, k: usize, what: &str) -> Result<&'a [u8], TraceError> {
        match self.at.checked_add(k) {
            Some(e) if e <= self.end => {
                let s = &self.b[self.at..e];
                self.at = e;
                Ok(s)
            }
            Some(e) => Err(TraceError::Truncated {
                offset: self.end as u64,
                what: alloc::format!(
                    "{what}, which starts at byte {} and needs {k} bytes (to byte {e})",
                    self.at
                ),
            }),
            None => Err(self.truncated(what)),
        }
    }
    fn u8(&mut self, what: &str) -> Result<u8, TraceError> {
        Ok(self.take(1, what)?[0])
    }
    fn u32(&mut self, what: &str) -> Result<u32, TraceError> {
        let s = self.take(4, what)?;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    fn u64(&mut self, what: &str) -> Result<u64, TraceError> {
        let s = self.take(8, what)?;
        let mut w = [0u8; 8];
        w.copy_from_slice(s);
        Ok(u64::from_le_bytes(w))
    }
    fn varint(&mut self, what: &str) -> Result<u64, TraceError> {
        let start = self.at;
        let mut x = 0u64;
        for shift in (0..64).step_by(7) {
            let byte = self.u8(what)?;
            let bits = (byte & 0x7f) as u64;
            if shift == 63 && bits > 1 {
                break;
            }
            x |= bits << shift;
            if byte & 0x80 == 0 {
                return Ok(x);
            }
        }
        Err(TraceError::corrupt(
            start,
            alloc::format!("{what}: varint longer than 64 bits"),
        ))
    }
    fn bytes(&mut self, what: &str) -> Result<&'a [u8], TraceError> {
        let at = self.at;
        let n = self.varint(what)?;
        let n = usize::try_from(n).map_err(|_| {
            TraceError::corrupt(at, alloc::format!("{what}: impossible length {n}"))
        })?;
        self.take(n, what)
    }
    fn text(&mut self, what: &str) -> Result<String, TraceError> {
        let at = self.at;
        let b = self.bytes(what)?;
        core::str::from_utf8(b)
            .map(|s| s.to_string())
            .map_err(|_| TraceError::corrupt(at, alloc::format!("{what} is not UTF-8")))
    }
}

/// Reads and checks the header: returns it, the initial checkpoint, where the
/// blocks start, and the layout of the file's format version.
pub(crate) fn read_header(b: &[u8]) -> Result<(Header, &[u8], usize, Layout), TraceError> {
    let mut c = Cur {
        b,
        at: 0,
        end: b.len(),
    };
    let magic = c.take(8, "the magic bytes")?;
    if magic != MAGIC {
        return Err(TraceError::corrupt(
            0,
            "not a libgranular trace (bad magic bytes)".to_string(),
        ));
    }
    let version = c.u32("the format version")?;
    let layout = Layout::of(version).ok_or(TraceError::Version {
        offset: 8,
        found: version,
        supported: FORMAT_VERSION,
    })?;
    let len = c.u32("the header length")? as usize;
    let payload_start = c.at;
    c.take(len, "the header")?;
    let sum = c.u64("the header checksum")?;
    if checksum(&b[..payload_start + len]) != sum {
        return Err(TraceError::corrupt(
            payload_start + len,
            "header checksum mismatch".to_string(),
        ));
    }
    let blocks = c.at;
    let header_end = payload_start + len;
    let inside = |e: TraceError| match e {
        // The payload is whole (its checksum held): a field past its end was
        // written so.
        TraceError::Truncated { what, .. } => TraceError::corrupt(
            payload_start,
            alloc::format!(
                "{what}: the field runs past the end of the header at byte {header_end}"
            ),
        ),
        e => e,
    };
    let (h, initial) = match layout {
        Layout::V1 => read_payload_v1(b, payload_start, header_end),
    }
    .map_err(inside)?;
    Ok((h, initial, blocks, layout))
}

/// Format 1's header payload.
fn read_payload_v1(
    b: &[u8],
    payload_start: usize,
    header_end: usize,
) -> Result<(Header, &[u8]), TraceError> {
    let mut p = Cur {
        b,
        at: payload_start,
        end: header_end,
    };
    let library = p.text("the library version")?;
    let at = p.at;
    let bits = p.u32("the precision")?;
    let precision = precision_of(bits).ok_or_else(|| {
        TraceError::corrupt(at, alloc::format!("unknown precision of {bits} bits"))
    })?;
    let at = p.at;
    let d = p.u8("the detail")?;
    let detail = detail_of(d)
        .ok_or_else(|| TraceError::corrupt(at, alloc::format!("unknown detail {d}")))?;
    let hash_every = p.varint("the hash interval")?;
    let checkpoint_every = p.varint("the checkpoint interval")?;
    let scene = p.text("the scene")?;
    let initial = p.bytes("the initial checkpoint")?;
    let initial_hash = p.u64("the initial state hash")?;
    if p.at != p.end {
        return Err(TraceError::corrupt(
            p.at,
            "unexpected bytes at the end of the header".to_string(),
        ));
    }
    let h = Header {
        library,
        precision,
        detail,
        hash_every,
        checkpoint_every,
        scene,
        initial_hash,
    };
    Ok((h, initial))
}

/// Decodes the records after the header, in order, checking every block's framing
/// and checksum and every record's structure as it goes.
pub(crate) struct Records<'a> {
    b: &'a [u8],
    /// Next block's offset.
    next_block: usize,
    /// The current block's records: offset and end.
    cur: usize,
    cur_end: usize,
    in_end_block: bool,
    done: bool,
    pos: u64,
    time_bits: u64,
    detail: Detail,
    hash_every: u64,
    layout: Layout,
}

impl<'a> Records<'a> {
    pub(crate) fn new(b: &'a [u8], start: usize, header: &Header, layout: Layout) -> Records<'a> {
        Records {
            b,
            next_block: start,
            cur: start,
            cur_end: start,
            in_end_block: false,
            done: false,
            pos: 0,
            time_bits: 0,
            detail: header.detail,
            hash_every: header.hash_every,
            layout,
        }
    }

    fn open_block(&mut self) -> Result<(), TraceError> {
        let mut c = Cur {
            b: self.b,
            at: self.next_block,
            end: self.b.len(),
        };
        if c.at == c.end {
            return Err(TraceError::Truncated {
                offset: c.end as u64,
                what: alloc::format!(
                    "the records, before their end block (the last complete block ends after \
                     event {})",
                    self.pos
                ),
            });
        }
        let start = c.at;
        let block = alloc::format!("the block at byte {start} (after event {})", self.pos);
        let tag = c.u8(&block)?;
        if tag != b'B' && tag != b'E' {
            return Err(TraceError::corrupt(
                start,
                alloc::format!("bad block tag {tag:#04x}"),
            ));
        }
        let len = c.u32(&alloc::format!("{block}'s length"))? as u64;
        let body = c.at;
        c.take(len as usize, &alloc::format!("{block}'s records"))?;
        let sum_at = c.at;
        let sum = c.u64(&alloc::format!("{block}'s checksum"))?;
        if checksum(&self.b[start..sum_at]) != sum {
            return Err(TraceError::corrupt(
                start,
                "block checksum mismatch".to_string(),
            ));
        }
        self.cur = body;
        self.cur_end = sum_at;
        self.next_block = c.at;
        self.in_end_block = tag == b'E';
        Ok(())
    }

    fn record(&mut self) -> Result<(usize, Record<'a>), TraceError> {
        let start = self.cur;
        let block_end = self.cur_end;
        // The block is whole (its checksum held): a record that runs past its end
        // was written so, not cut off.
        let decoded = match self.layout {
            Layout::V1 => self.record_in_block_v1(),
        };
        decoded.map_err(|e| match e {
            TraceError::Truncated { what, .. } => TraceError::corrupt(
                start,
                alloc::format!(
                    "{what}: the record runs past the end of its block at byte {block_end}"
                ),
            ),
            e => e,
        })
    }

    /// Format 1's records.
    fn record_in_block_v1(&mut self) -> Result<(usize, Record<'a>), TraceError> {
        let mut c = Cur {
            b: self.b,
            at: self.cur,
            end: self.cur_end,
        };
        let start = c.at;
        let head = c.varint("a record")?;
        let kind = head & 15;
        let advance = head >> 4;
        let bad = |m: String| TraceError::corrupt(start, m);
        let at = self
            .pos
            .checked_add(advance)
            .ok_or_else(|| bad("event count overflows".to_string()))?;
        let is_event = is_event_kind(kind);
        if is_event && advance == 0 {
            return Err(bad("an event record that does not advance".to_string()));
        }
        // Every event recorded: events follow one another, the rest sits between.
        if self.detail == Detail::Events && advance != is_event as u64 {
            return Err(bad(alloc::format!(
                "a gap of {advance} events in a trace of every event"
            )));
        }
        if (kind == K_END) != self.in_end_block {
            return Err(bad(if kind == K_END {
                "an end record outside the end block".to_string()
            } else {
                "a record other than the end record in the end block".to_string()
            }));
        }
        let rec = match kind {
            K_COLLISION | K_CROSSING | K_INVALIDATED | K_WALL | K_KICK | K_SHEAR_WINDOW => {
                match self.detail {
                    Detail::Hashes => {
                        return Err(bad("an event record in a trace of hashes only".to_string()))
                    }
                    Detail::Collisions if kind != K_COLLISION => {
                        return Err(bad(
                            "a non-collision event in a trace of collisions".to_string()
                        ))
                    }
                    _ => {}
                }
                let d = unzigzag(c.varint("an event time")?);
                let bits = self.time_bits.wrapping_add(d as u64);
                let time = f64::from_bits(bits);
                if !time.is_finite() {
                    return Err(bad(alloc::format!("event time {time} is not finite")));
                }
                let first = if kind == K_SHEAR_WINDOW {
                    0
                } else {
                    c.varint("a disk")?
                };
                let event = if kind == K_SHEAR_WINDOW {
                    Event::ShearWindow
                } else if kind == K_WALL {
                    Event::Wall {
                        disk: disk(first, start)?,
                    }
                } else if kind == K_KICK {
                    Event::Kick {
                        disk: disk(first, start)?,
                    }
                } else if kind == K_COLLISION {
                    let second = c.varint("a disk")?;
                    Event::Collision {
                        a: disk(first, start)?,
                        b: disk(second, start)?,
                    }
                } else if kind == K_CROSSING {
                    Event::CellCrossing {
                        disk: disk(first, start)?,
                    }
                } else {
                    Event::Invalidated {
                        disk: disk(first, start)?,
                    }
                };
                self.time_bits = bits;
                Record::Event { at, event, time }
            }
            K_HASH => {
                let k = self.hash_every;
                if k == 0 || at % k != 0 {
                    return Err(bad(alloc::format!(
                        "a hash record after event {at}, not a multiple of {k}"
                    )));
                }
                Record::Hash {
                    at,
                    value: c.u64("a hash")?,
                }
            }
            K_CHECKPOINT => {
                let state_hash = c.u64("a state hash")?;
                let chain = c.u64("a trace hash state")?;
                let bytes = c.bytes("a checkpoint")?;
                Record::Checkpoint {
                    at,
                    state_hash,
                    chain,
                    bytes,
                }
            }
            K_LAW => {
                let kind_at = c.at;
                let code = c.u8("a law")?;
                let value = f64::from_bits(c.u64("a restitution")?);
                let second = if code >= 3 {
                    f64::from_bits(c.u64("a law's second parameter")?)
                } else {
                    0.0
                };
                let tc = f64::from_bits(c.u64("a TC duration")?);
                let restitution = match code {
                    0 => Restitution::Elastic,
                    1 => Restitution::ContactVelocity(value),
                    2 => Restitution::MomentumExchange(value),
                    3 => Restitution::Threshold {
                        r: value,
                        v0: second,
                    },
                    4 => Restitution::Viscoelastic { delta: value },
                    _ => {
                        return Err(TraceError::corrupt(
                            kind_at,
                            alloc::format!("unknown law {code}"),
                        ))
                    }
                };
                Record::Law {
                    at,
                    restitution,
                    tc,
                }
            }
            K_NUDGE => {
                let disk = c.varint("a disk")?;
                let component = c.u8("a component")?;
                if component > 1 {
                    return Err(bad(alloc::format!("velocity component {component}")));
                }
                let ulps = unzigzag(c.varint("ulps")?);
                Record::Nudge {
                    at,
                    disk,
                    component,
                    ulps,
                }
            }
            _ => {
                let collisions = c.varint("the collision count")?;
                let time = f64::from_bits(c.u64("the final time")?);
                let state_hash = c.u64("the final state hash")?;
                Record::End {
                    at,
                    collisions,
                    time,
                    state_hash,
                }
            }
        };
        self.pos = at;
        self.cur = c.at;
        Ok((start, rec))
    }
}

fn disk(x: u64, offset: usize) -> Result<usize, TraceError> {
    if x >= crate::MAX_DISKS as u64 {
        return Err(TraceError::corrupt(
            offset,
            alloc::format!("disk {x} beyond the largest N"),
        ));
    }
    Ok(x as usize)
}

impl<'a> Iterator for Records<'a> {
    /// The record's offset in the file, and the record.
    type Item = Result<(usize, Record<'a>), TraceError>;
    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let r = (|| {
            while self.cur == self.cur_end {
                if self.in_end_block {
                    return Ok(None);
                }
                self.open_block()?;
            }
            self.record().map(Some)
        })();
        match r {
            Ok(Some(x)) => {
                if matches!(x.1, Record::End { .. }) {
                    // The end block holds exactly this record, and nothing follows it.
                    if self.cur != self.cur_end {
                        self.done = true;
                        return Some(Err(TraceError::corrupt(
                            self.cur,
                            "bytes after the end record".to_string(),
                        )));
                    }
                    if self.next_block != self.b.len() {
                        self.done = true;
                        return Some(Err(TraceError::corrupt(
                            self.next_block,
                            "bytes after the end block".to_string(),
                        )));
                    }
                }
                Some(Ok(x))
            }
            Ok(None) => {
                self.done = true;
                None
            }
            Err(e) => {
                self.done = true;
                Some(Err(e))
            }
        }
    }
}

/// The bytes of one record after the previous one's position `pos` and event time
/// bits `time_bits` (both updated), as the recorder writes it.
fn encode_record(
    out: &mut Vec<u8>,
    rec: &Record<'_>,
    pos: &mut u64,
    time_bits: &mut u64,
) -> Result<(), TraceError> {
    let at = rec.at();
    let advance = at.checked_sub(*pos).ok_or_else(|| {
        TraceError::Write(alloc::format!(
            "a record after event {at} follows one after event {pos}"
        ))
    })?;
    let kind = match rec {
        Record::Event { event, .. } => super::event_parts(event).0,
        Record::Hash { .. } => K_HASH,
        Record::Checkpoint { .. } => K_CHECKPOINT,
        Record::Law { .. } => K_LAW,
        Record::Nudge { .. } => K_NUDGE,
        Record::End { .. } => K_END,
    };
    if advance >= 1 << 60 {
        return Err(TraceError::Write(alloc::format!(
            "a gap of {advance} events does not fit a record's head"
        )));
    }
    put_varint(out, (advance << 4) | kind);
    *pos = at;
    match *rec {
        Record::Event { event, time, .. } => {
            let (_, a, b) = super::event_parts(&event);
            let bits = time.to_bits();
            put_varint(out, zigzag(bits.wrapping_sub(*time_bits) as i64));
            *time_bits = bits;
            if kind != K_SHEAR_WINDOW {
                put_varint(out, a);
            }
            if kind == K_COLLISION {
                put_varint(out, b);
            }
        }
        Record::Hash { value, .. } => put_u64(out, value),
        Record::Checkpoint {
            state_hash,
            chain,
            bytes,
            ..
        } => {
            put_u64(out, state_hash);
            put_u64(out, chain);
            put_bytes(out, bytes);
        }
        Record::Law {
            restitution, tc, ..
        } => {
            let (code, value, second) = law_code(restitution);
            out.push(code);
            put_u64(out, value.to_bits());
            if let Some(x) = second {
                put_u64(out, x.to_bits());
            }
            put_u64(out, tc.to_bits());
        }
        Record::Nudge {
            disk,
            component,
            ulps,
            ..
        } => {
            put_varint(out, disk);
            out.push(component);
            put_varint(out, zigzag(ulps));
        }
        Record::End {
            collisions,
            time,
            state_hash,
            ..
        } => {
            put_varint(out, collisions);
            put_u64(out, time.to_bits());
            put_u64(out, state_hash);
        }
    }
    Ok(())
}

fn put_block(out: &mut Vec<u8>, tag: u8, block: &mut Vec<u8>) -> Result<(), TraceError> {
    if block.len() > MAX_BLOCK {
        return Err(TraceError::Write(alloc::format!(
            "a block of {} bytes exceeds a trace's 4 GiB block limit",
            block.len()
        )));
    }
    let start = out.len();
    out.push(tag);
    out.extend_from_slice(&(block.len() as u32).to_le_bytes());
    out.extend_from_slice(block);
    let sum = checksum(&out[start..]);
    put_u64(out, sum);
    block.clear();
    Ok(())
}

/// Writes a trace from its parts, framed as the recorder frames them (a block
/// closes after each checkpoint and when it reaches 64 KiB; the end record, which
/// must come last, in the end block): a recorded trace's header, initial
/// checkpoint and records give back its bytes. For tools that rewrite traces;
/// whatever a rewritten trace claims, a reader checks again.
pub fn write_trace(
    header: &Header,
    initial: &[u8],
    records: &[Record<'_>],
) -> Result<Vec<u8>, TraceError> {
    let mut out = header_bytes(header, initial).ok_or_else(|| {
        TraceError::Write("the initial checkpoint exceeds a trace's 4 GiB limit".to_string())
    })?;
    let (mut pos, mut time_bits) = (0u64, 0u64);
    let mut block = Vec::new();
    for (i, rec) in records.iter().enumerate() {
        if let Record::End { .. } = rec {
            if i + 1 != records.len() {
                return Err(TraceError::Write(
                    "records follow the end record".to_string(),
                ));
            }
            if !block.is_empty() {
                put_block(&mut out, b'B', &mut block)?;
            }
            encode_record(&mut block, rec, &mut pos, &mut time_bits)?;
            put_block(&mut out, b'E', &mut block)?;
            return Ok(out);
        }
        encode_record(&mut block, rec, &mut pos, &mut time_bits)?;
        // The recorder checks the block's size once per event, after the event's
        // record and the hash and checkpoint that fall due with it.
        let same_step = matches!(
            (rec, records.get(i + 1)),
            (
                Record::Event { .. } | Record::Hash { .. },
                Some(Record::Hash { at, .. } | Record::Checkpoint { at, .. })
            ) if *at == rec.at()
        );
        if matches!(rec, Record::Checkpoint { .. }) || (!same_step && block.len() >= BLOCK_BYTES) {
            put_block(&mut out, b'B', &mut block)?;
        }
    }
    Err(TraceError::Write(
        "the records have no end record".to_string(),
    ))
}
