//! The event calendar: a tournament tree with one leaf per disk.
//!
//! Each disk owns exactly one scheduled event (its earliest prediction), so the
//! calendar only has to find the disk with the smallest event time. A complete
//! binary tree over P = 2^k ≥ N leaves stores the winner (disk index) of every
//! subtree; changing one disk's time re-plays the matches on its path to the root,
//! O(log N), and stops early as soon as a subtree's winner is unchanged.
//!
//! Order: smaller time first; equal times go to the lower disk index. This is the
//! engine's documented tie-break rule for simultaneous events.

use alloc::vec;
use alloc::vec::Vec;

#[derive(Clone, Debug)]
pub(crate) struct Calendar {
    /// Number of leaves, a power of two ≥ 2.
    p: usize,
    /// Event time of each leaf; padding leaves hold +∞.
    keys: Vec<f64>,
    /// `tree[v]` for v in 1..p: the winning leaf of the subtree at node v.
    tree: Vec<u32>,
}

impl Calendar {
    pub fn new(n: usize) -> Calendar {
        let p = n.max(2).next_power_of_two();
        let mut c = Calendar { p, keys: vec![f64::INFINITY; p], tree: vec![0; p] };
        c.rebuild();
        c
    }

    #[inline(always)]
    fn winner(&self, v: usize) -> u32 {
        if v >= self.p {
            (v - self.p) as u32
        } else {
            self.tree[v]
        }
    }

    /// `a` goes before `b`.
    #[inline(always)]
    fn before(&self, a: u32, b: u32) -> bool {
        let (ka, kb) = (self.keys[a as usize], self.keys[b as usize]);
        ka < kb || (ka == kb && a < b)
    }

    /// Replays every match; O(P). Used after a clock rebase and on restore.
    pub fn rebuild(&mut self) {
        for v in (1..self.p).rev() {
            let (l, r) = (self.winner(2 * v), self.winner(2 * v + 1));
            self.tree[v] = if self.before(r, l) { r } else { l };
        }
    }

    /// The disk with the earliest event.
    #[inline(always)]
    pub fn first(&self) -> usize {
        self.tree[1] as usize
    }

    #[inline(always)]
    pub fn key(&self, i: usize) -> f64 {
        self.keys[i]
    }

    /// Sets the key without replaying (call `rebuild` afterwards).
    #[inline(always)]
    pub fn set_key_only(&mut self, i: usize, t: f64) {
        self.keys[i] = t;
    }

    /// Reschedules disk `i` at time `t`.
    #[inline]
    pub fn schedule(&mut self, i: usize, t: f64) {
        self.keys[i] = t;
        let me = i as u32;
        let mut v = (self.p + i) >> 1;
        loop {
            let (l, r) = (self.winner(2 * v), self.winner(2 * v + 1));
            let w = if self.before(r, l) { r } else { l };
            let old = self.tree[v];
            self.tree[v] = w;
            if (w == old && old != me) || v == 1 {
                break;
            }
            v >>= 1;
        }
    }

    /// Bytes held per leaf.
    pub fn bytes(&self) -> usize {
        self.keys.len() * 8 + self.tree.len() * 4
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_minimum_with_index_tie_break() {
        let mut c = Calendar::new(5);
        for (i, t) in [3.0, 1.0, 2.0, 1.0, 5.0].iter().enumerate() {
            c.schedule(i, *t);
        }
        assert_eq!(c.first(), 1);
        c.schedule(1, 4.0);
        assert_eq!(c.first(), 3);
        c.schedule(3, 9.0);
        assert_eq!(c.first(), 2);
        c.schedule(0, 0.5);
        assert_eq!(c.first(), 0);
    }

    #[test]
    fn incremental_matches_rebuild() {
        let n = 37;
        let mut c = Calendar::new(n);
        let mut x: u64 = 12345;
        for step in 0..5000 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let i = (x >> 33) as usize % n;
            let t = ((x >> 40) % 50) as f64;
            c.schedule(i, t);
            let mut d = c.clone();
            d.rebuild();
            assert_eq!(c.first(), d.first(), "step {step}");
        }
    }
}
