//! In-place renumbering of per-disk arrays (used when disks are re-sorted by cell).

/// Moves `v[k]` to `v[slot_of[k]]` for every k, in place (cycle by cycle), with a
/// bitset of N bits (`done`, at least ⌈N/64⌉ words, cleared here) instead of a copy
/// of the array.
pub(crate) fn permute_in_place<T>(v: &mut [T], slot_of: &[u32], done: &mut [u64]) {
    if v.is_empty() {
        return;
    }
    debug_assert_eq!(v.len(), slot_of.len());
    let (done, slot_of) = (&mut done[..v.len().div_ceil(64)], &slot_of[..v.len()]);
    done.fill(0);
    for start in 0..v.len() {
        if (done[start / 64] >> (start % 64)) & 1 == 1 {
            continue;
        }
        // Walk the cycle start → slot_of[start] → …; v[start] carries the element
        // whose destination is next.
        let mut k = start;
        loop {
            done[k / 64] |= 1 << (k % 64);
            let s = slot_of[k] as usize;
            if s == start {
                break;
            }
            v.swap(start, s);
            k = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_copying_permutation() {
        let n = 1000;
        let mut x: u64 = 7;
        let mut slot_of: alloc::vec::Vec<u32> = (0..n as u32).collect();
        for i in (1..n).rev() {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            slot_of.swap(i, (x >> 33) as usize % (i + 1));
        }
        let v: alloc::vec::Vec<usize> = (0..n).map(|k| k * 10).collect();
        let mut expected = v.clone();
        for k in 0..n {
            expected[slot_of[k] as usize] = v[k];
        }
        let mut w = v.clone();
        // A dirty bitset: the permutation clears what it uses.
        let mut done = alloc::vec![u64::MAX; n.div_ceil(64) + 1];
        permute_in_place(&mut w, &slot_of, &mut done);
        assert_eq!(w, expected);
    }
}
