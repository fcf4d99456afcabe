//! The event calendar: an O(1) calendar queue (Paul, J. Comput. Phys. 221, 615
//! (2007)) whose current bucket is a small sorted array.
//!
//! Each disk owns exactly one scheduled event, so the calendar stores one key per
//! disk. Time is cut into buckets of equal width; events of the current bucket sit in
//! a sorted array of (time, disk) pairs (a few entries, compared without touching
//! the per-disk records), events of the next `nb − 1` buckets in unsorted intrusive
//! lists, and events beyond that horizon in an overflow list that is redistributed
//! once per turn of the bucket ring. Bucket numbers are a monotone function of time,
//! so the current array's front is always the global minimum: the order is exact.
//!
//! Order: smaller time first; equal times go to the lower disk index. This is the
//! engine's documented tie-break rule for simultaneous events. The order depends on
//! the keys only, never on the calendar's internal layout (bucket width, origin),
//! which is retuned at every rebuild.

use crate::pages::OutOfMemory;
use crate::real::Real;
use alloc::vec::Vec;
use core::cmp::Ordering;
use core::sync::atomic::{AtomicU32, Ordering::Relaxed};

/// The total order of events: time, then disk index.
#[inline(always)]
fn order<K: Real>(a: (K, u32), b: (K, u32)) -> Ordering {
    if a.0 < b.0 {
        Ordering::Less
    } else if a.0 > b.0 {
        Ordering::Greater
    } else {
        a.1.cmp(&b.1)
    }
}

const NIL: u32 = u32::MAX;
/// Above this many bytes of entries (N ≈ 5·10⁵) a rebuild hints its filing; below,
/// everything is cached and the hints were 33 M instructions more over 2·10⁶
/// collisions at N = 10⁴ (`ir_probe`).
const HINTED_BYTES: usize = 8 << 20;
/// Tags in `prev`: a disk's location when it has no predecessor in a list.
const TAG: u32 = 0b11 << 30;
const IN_CURRENT: u32 = 0b01 << 30;
const LIST_HEAD: u32 = 0b10 << 30;
const UNSCHEDULED: u32 = TAG;
/// Marks, in `prev`, a disk whose predecessor is in the overflow list (indices < 2^28).
const OVERFLOW_BIT: u32 = 1 << 29;

/// One disk's entry: its key and its links, in one 16-byte record.
#[derive(Clone, Copy, Debug)]
struct Entry<K> {
    key: K,
    /// Next disk in the same bucket list.
    next: u32,
    /// Previous disk in the list, or a tagged location (current bucket, list head
    /// slot, unscheduled).
    prev: u32,
}

/// A position kept for prefetch hints, writable through `&self`: an `&mut` call in
/// the event loop costs 4 % more instructions (the loop reloads its fields after it).
/// Atomic only so that the engine stays `Sync`; relaxed loads and stores are plain
/// moves.
#[derive(Debug)]
struct Hint(AtomicU32);

impl Hint {
    #[inline(always)]
    fn get(&self) -> u32 {
        self.0.load(Relaxed)
    }
    #[inline(always)]
    fn set(&self, v: u32) {
        self.0.store(v, Relaxed)
    }
}

impl Clone for Hint {
    fn clone(&self) -> Hint {
        Hint(AtomicU32::new(self.get()))
    }
}

#[derive(Clone, Debug)]
pub(crate) struct Calendar<K> {
    e: Vec<Entry<K>>,
    /// Bucket list heads; slot `nb` is the overflow list.
    heads: Vec<u32>,
    /// The current bucket's events, sorted by (time, disk) from `front` on.
    current: Vec<(K, u32)>,
    front: usize,
    /// Number of bucket slots, a power of two.
    nb: usize,
    origin: f64,
    inv_width: f64,
    /// Bucket number feeding the current array.
    cursor: i64,
    /// Events in bucket lists (current bucket and overflow excluded).
    listed: usize,
    /// Events in the overflow list.
    overflowed: usize,
    /// Where the walk ahead through the next bucket's list has got to (a prefetch
    /// hint only: any value is harmless, and a disk moved to another list since
    /// merely makes the hints useless).
    ahead: Hint,
}

impl<K: Real> Calendar<K> {
    pub fn new(n: usize) -> Result<Calendar<K>, OutOfMemory> {
        let nb = (n / 8).max(2).next_power_of_two();
        Ok(Calendar {
            e: crate::pages::huge_filled(
                n,
                Entry {
                    key: K::INFINITY,
                    next: NIL,
                    prev: UNSCHEDULED,
                },
            )?,
            heads: crate::pages::huge_filled(nb + 1, NIL)?,
            current: Vec::new(),
            front: 0,
            nb,
            origin: 0.0,
            inv_width: 1.0,
            cursor: 0,
            listed: 0,
            overflowed: 0,
            ahead: Hint(AtomicU32::new(NIL)),
        })
    }

    /// Puts the per-disk entries on huge pages (`pages.rs`).
    pub fn advise_pages(&self) {
        crate::pages::advise_huge(&self.e);
    }

    #[inline(always)]
    pub fn key(&self, i: usize) -> K {
        self.e[i].key
    }

    /// Sets a key without filing it (call `rebuild` afterwards).
    #[inline(always)]
    pub fn set_key_only(&mut self, i: usize, t: K) {
        self.e[i].key = t;
    }

    /// Refiles every event with the ring starting at `origin` (no key may be earlier)
    /// and a bucket width tuned to the keys: about eight events per bucket, so the
    /// ring of N/8 buckets spans one mean time to a disk's next event. O(N).
    pub fn rebuild(&mut self, origin: f64) {
        let n = self.e.len();
        let (mut sum, mut count) = (0.0, 0usize);
        for k in self.e.iter().map(|e| e.key) {
            if k < K::INFINITY {
                sum += k.to_f64() - origin;
                count += 1;
            }
        }
        // Eight events per bucket: the mean time to a disk's next event over N/8.
        let width = if count > 0 {
            8.0 * sum / (count as f64 * count as f64)
        } else {
            1.0
        };
        self.inv_width = if width > 0.0 && (1.0 / width).is_finite() {
            1.0 / width
        } else {
            1.0
        };
        self.origin = origin;
        self.cursor = 0;
        self.current.clear();
        self.front = 0;
        for h in self.heads.iter_mut() {
            *h = NIL;
        }
        self.listed = 0;
        self.overflowed = 0;
        if n * core::mem::size_of::<Entry<K>>() < HINTED_BYTES {
            for i in 0..n {
                self.file(i);
            }
            return;
        }
        // Filing touches a random bucket head and the random entry it points to (the
        // back link): at 10⁸ disks both miss the cache, so each is hinted some disks
        // ahead (hints only: the filing order, and so every list, is the same).
        const AHEAD: usize = 16;
        for i in 0..n {
            if i + AHEAD < n {
                if let Some(s) = self.slot_of(self.e[i + AHEAD].key) {
                    crate::engine::prefetch(&self.heads[s]);
                }
            }
            if i + AHEAD / 2 < n {
                if let Some(s) = self.slot_of(self.e[i + AHEAD / 2].key) {
                    let h = self.heads[s];
                    if h != NIL {
                        crate::engine::prefetch(&self.e[h as usize]);
                    }
                }
            }
            self.file(i);
        }
    }

    /// The list slot a key is filed in by `file` during a rebuild (`None`: the current
    /// bucket, or never), for the rebuild's hints. `file` keeps its own branches: on
    /// the event loop's path, filing through this costs 0.2 % more instructions
    /// (`ir_probe` at 9·10⁴), and a hint from a slot that disagreed would only be
    /// wasted.
    #[inline(always)]
    fn slot_of(&self, t: K) -> Option<usize> {
        if t == K::INFINITY {
            return None;
        }
        let b = self.bucket(t);
        if b <= self.cursor {
            None
        } else if b - self.cursor < self.nb as i64 {
            Some((b as usize) & (self.nb - 1))
        } else {
            Some(self.nb)
        }
    }

    #[inline(always)]
    fn bucket(&self, t: K) -> i64 {
        // Only the leading f64 of the key: monotone in the key, which is all the
        // exactness of the order needs (ties within a bucket are sorted exactly).
        // The conversion saturates: a key before the origin lands in a bucket ≤ 0 (the
        // cursor is never negative, so it is filed as current), one beyond 9.2e18
        // buckets in the last (the overflow), +∞ there too.
        ((t.to_f64() - self.origin) * self.inv_width) as i64
    }

    /// Files disk i by its key.
    #[inline(always)]
    fn file(&mut self, i: usize) {
        let t = self.e[i].key;
        if t == K::INFINITY {
            self.e[i].prev = UNSCHEDULED;
            return;
        }
        let b = self.bucket(t);
        if b <= self.cursor {
            self.current_insert(i as u32, t);
        } else if b - self.cursor < self.nb as i64 {
            self.list_push(i, (b as usize) & (self.nb - 1));
            self.listed += 1;
        } else {
            self.list_push(i, self.nb);
            self.overflowed += 1;
        }
    }

    /// Takes disk i out of wherever it is filed.
    #[inline(always)]
    fn unfile(&mut self, i: usize) {
        let p = self.e[i].prev;
        if p == UNSCHEDULED {
            return;
        }
        if p == IN_CURRENT {
            self.current_remove(i as u32);
            return;
        }
        if self.list_unlink(i) {
            self.overflowed -= 1;
        } else {
            self.listed -= 1;
        }
    }

    // Always inlined: the engine's two copies of its event loop both call it, and
    // LLVM's own choice then leaves it out of line (docs/performance.md).
    #[inline(always)]
    fn list_push(&mut self, i: usize, slot: usize) {
        let h = self.heads[slot];
        self.e[i].next = h;
        self.e[i].prev = LIST_HEAD | slot as u32;
        if h != NIL {
            let flag = if slot == self.nb { OVERFLOW_BIT } else { 0 };
            self.e[h as usize].prev = i as u32 | flag;
        }
        self.heads[slot] = i as u32;
    }

    /// Unlinks disk i from its list; returns whether that was the overflow list.
    #[inline]
    fn list_unlink(&mut self, i: usize) -> bool {
        let (p, nx) = (self.e[i].prev, self.e[i].next);
        if nx != NIL {
            // The successor inherits i's predecessor (or i's place as head).
            self.e[nx as usize].prev = p;
        }
        self.e[i].prev = UNSCHEDULED;
        if p & TAG == LIST_HEAD {
            let slot = (p & !TAG) as usize;
            self.heads[slot] = nx;
            slot == self.nb
        } else {
            self.e[(p & !OVERFLOW_BIT) as usize].next = nx;
            p & OVERFLOW_BIT != 0
        }
    }

    /// Reschedules disk `i` at time `t` (+∞ for never).
    #[inline(always)]
    pub fn schedule(&mut self, i: usize, t: K) {
        self.unfile(i);
        self.e[i].key = t;
        self.file(i);
    }

    /// Reschedules the disk that [`first`](Self::first) returned, before anything
    /// else was scheduled: it is the current array's front, so it leaves without the
    /// search for where it is filed.
    #[inline(always)]
    pub fn reschedule_first(&mut self, i: usize, t: K) {
        debug_assert!(self.front < self.current.len() && self.current[self.front].1 == i as u32);
        self.front += 1;
        self.e[i].key = t;
        self.file(i);
    }

    /// The disk with the earliest event, or `None` if nothing is scheduled.
    #[inline]
    pub fn first(&mut self) -> Option<usize> {
        while self.front == self.current.len() {
            // Everything in the array has been consumed; refill it from the next bucket
            // (redistributing the overflow may already put events into it).
            self.current.clear();
            self.front = 0;
            if self.listed == 0 {
                if self.overflowed == 0 {
                    return None;
                }
                // Jump the ring to just before the earliest overflow bucket.
                let mut b = i64::MAX;
                let mut k = self.heads[self.nb];
                while k != NIL {
                    b = b.min(self.bucket(self.e[k as usize].key));
                    k = self.e[k as usize].next;
                }
                self.cursor = b - 1;
                self.redistribute();
                continue;
            }
            self.cursor += 1;
            if self.cursor & (self.nb as i64 - 1) == 0 {
                self.redistribute();
            }
            // Drain the bucket into the current array and sort it.
            let slot = (self.cursor as usize) & (self.nb - 1);
            let mut k = self.heads[slot];
            self.heads[slot] = NIL;
            while k != NIL {
                let e = &mut self.e[k as usize];
                let nk = e.next;
                e.prev = IN_CURRENT;
                self.current.push((e.key, k));
                self.listed -= 1;
                k = nk;
            }
            self.current.sort_unstable_by(|a, b| order(*a, *b));
            // Start walking the next bucket's list ahead of its drain.
            self.ahead.set(self.heads[(slot + 1) & (self.nb - 1)]);
        }
        Some(self.current[self.front].1 as usize)
    }

    /// The disk `k` events after the first in the current bucket, for prefetching;
    /// `u32::MAX` if there is none.
    #[inline(always)]
    pub fn upcoming(&self, k: usize) -> u32 {
        self.current.get(self.front + k).map_or(NIL, |e| e.1)
    }

    /// One step of the walk ahead through the next bucket's list: its entries are
    /// scattered over the calendar, and draining the bucket follows their links one
    /// dependent load after another. Walking one link per event, with a hint for the
    /// next, brings them in while the current bucket's events are processed.
    #[inline(always)]
    pub fn walk_ahead(&self) {
        if let Some(e) = self.e.get(self.ahead.get() as usize) {
            self.ahead.set(e.next);
            if let Some(n) = self.e.get(e.next as usize) {
                crate::engine::prefetch(n);
            }
        }
    }

    /// A cache hint for disk i's entry (read when the disk is rescheduled).
    #[inline(always)]
    pub fn prefetch_entry(&self, i: usize) {
        if let Some(e) = self.e.get(i) {
            crate::engine::prefetch(e);
        }
    }

    /// Moves overflow events that now fall within the ring into it.
    fn redistribute(&mut self) {
        let mut k = self.heads[self.nb];
        self.heads[self.nb] = NIL;
        self.overflowed = 0;
        while k != NIL {
            let nk = self.e[k as usize].next;
            self.file(k as usize);
            k = nk;
        }
    }

    // ---- the current bucket -------------------------------------------------------

    /// Inserts disk i at time t into the sorted current array (new events are mostly
    /// late in the bucket, so the search runs from the back).
    #[inline]
    fn current_insert(&mut self, i: u32, t: K) {
        let mut pos = self.current.len();
        while pos > self.front && order((t, i), self.current[pos - 1]) == Ordering::Less {
            pos -= 1;
        }
        self.current.insert(pos, (t, i));
        self.e[i as usize].prev = IN_CURRENT;
    }

    #[inline]
    fn current_remove(&mut self, i: u32) {
        self.e[i as usize].prev = UNSCHEDULED;
        if self.current[self.front].1 == i {
            self.front += 1;
            return;
        }
        let k = self.front
            + self.current[self.front..]
                .iter()
                .position(|e| e.1 == i)
                .unwrap_or(0);
        self.current.remove(k);
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        use core::mem::size_of;
        self.e.len() * size_of::<Entry<K>>()
            + self.heads.len() * 4
            + self.current.capacity() * size_of::<(K, u32)>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn before(c: &Calendar<f64>, a: u32, b: u32) -> bool {
        order((c.e[a as usize].key, a), (c.e[b as usize].key, b)) == Ordering::Less
    }

    fn brute_first(c: &Calendar<f64>) -> Option<usize> {
        let mut best: Option<usize> = None;
        for i in 0..c.e.len() {
            if c.e[i].key < f64::INFINITY {
                best = match best {
                    Some(b) if !before(c, i as u32, b as u32) => Some(b),
                    _ => Some(i),
                };
            }
        }
        best
    }

    #[test]
    fn finds_minimum_with_index_tie_break() {
        let mut c = Calendar::<f64>::new(5).unwrap();
        for (i, t) in [3.0, 1.0, 2.0, 1.0, 5.0].iter().enumerate() {
            c.set_key_only(i, *t);
        }
        c.rebuild(0.0);
        assert_eq!(c.first(), Some(1));
        c.schedule(1, 4.0);
        assert_eq!(c.first(), Some(3));
        c.schedule(3, 9.0);
        assert_eq!(c.first(), Some(2));
        c.schedule(2, f64::INFINITY);
        assert_eq!(c.first(), Some(0));
    }

    /// A simulated event loop: pop the first, reschedule it (as any disk, or as the
    /// first) and a random other disk later (some far beyond the ring, some never);
    /// the order always matches a scan.
    #[test]
    fn matches_brute_force_under_an_event_loop() {
        for &n in &[1usize, 2, 3, 37, 500] {
            let mut c = Calendar::<f64>::new(n).unwrap();
            let mut x: u64 = 12345 + n as u64;
            let mut rnd = move || {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                x >> 11
            };
            for i in 0..n {
                c.set_key_only(i, (rnd() % 1000) as f64 * 0.01);
            }
            c.rebuild(0.0);
            let mut now = 0.0;
            for step in 0..20_000 {
                let got = c.first();
                assert_eq!(got, brute_first(&c), "n {n} step {step}");
                let Some(i) = got else { break };
                let t = c.key(i);
                assert!(t >= now);
                now = t;
                let r = rnd();
                let dt = match r % 10 {
                    0 => 0.0,
                    1 => 1e3 * (r % 97) as f64,
                    2 => f64::INFINITY,
                    _ => (r % 1000) as f64 * 0.003,
                };
                // The popped disk leaves by either path.
                if step % 2 == 0 {
                    c.schedule(i, now + dt);
                } else {
                    c.reschedule_first(i, now + dt);
                }
                let j = (rnd() as usize) % n;
                if c.key(j) < f64::INFINITY || r % 3 == 0 {
                    c.schedule(j, now + (rnd() % 500) as f64 * 0.002);
                }
                if step % 5000 == 4999 {
                    c.rebuild(now);
                }
            }
        }
    }
}
