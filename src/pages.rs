//! Large arrays on 2 MB pages (Linux transparent huge pages).
//!
//! From about 10⁶ disks on, the event loop's accesses scatter over hundreds of MB: on
//! 4 KB pages nearly every one also misses the TLB, and the page walk is itself a
//! cache miss. Linux backs a region with 2 MB pages when asked: `MADV_HUGEPAGE`
//! marks it (many machines' default policy is "madvise": huge pages only where
//! asked), and `MADV_COLLAPSE` (Linux 6.1) converts the pages already touched at
//! once, instead of waiting for the kernel's background scan. This is advice only:
//! no content changes, so the trajectory's bits never depend on it, and where the
//! kernel refuses or the system is not Linux nothing happens. An engine's arrays are
//! advised as they are made (`huge_vec`), before their pages are first touched;
//! `advise_huge` catches arrays made elsewhere (a clone) at the first advance.

use alloc::vec::Vec;

/// Arrays smaller than this stay as they are: a few 2 MB pages change nothing, and
/// collapsing costs a copy.
const MIN_BYTES: usize = 8 << 20;
const HUGE_PAGE: usize = 2 << 20;

/// Advises that the whole 2 MB pages inside `items` be huge pages, converting those
/// already touched (a copy of each: 2.4 s for the 0.9 GB of a 10⁷-disk engine).
pub(crate) fn advise_huge<T>(items: &[T]) {
    advise(items.as_ptr(), core::mem::size_of_val(items), true);
}

/// Room for `n` items whose pages are advised huge before anything touches them, so
/// that the first write of each 2 MB faults in one huge page (no copy later, and
/// 512 times fewer page faults while an engine is built).
pub(crate) fn huge_room<T>(n: usize) -> Vec<T> {
    let v = Vec::with_capacity(n);
    advise_room(&v);
    v
}

/// Advises the reserved room of an empty vector (see [`huge_room`]).
pub(crate) fn advise_room<T>(v: &Vec<T>) {
    advise(v.as_ptr(), v.capacity() * core::mem::size_of::<T>(), false);
}

/// `n` items `f(0), f(1), …` in a [`huge_room`].
pub(crate) fn huge_vec<T>(n: usize, f: impl FnMut(usize) -> T) -> Vec<T> {
    let mut v = huge_room(n);
    v.extend((0..n).map(f));
    v
}

/// `n` copies of `x` in a [`huge_room`].
pub(crate) fn huge_filled<T: Copy>(n: usize, x: T) -> Vec<T> {
    huge_vec(n, |_| x)
}

/// `n` zeros, left untouched until written (a fresh zeroed mapping), advised
/// huge: an array that an elastic run never writes (the collapse counters) then
/// costs no resident memory.
pub(crate) fn huge_zeroed(n: usize) -> Vec<u16> {
    let v = alloc::vec![0; n];
    advise(v.as_ptr(), n * 2, false);
    v
}

/// Items collected from an iterator of known length `n` into a [`huge_room`].
pub(crate) fn huge_collect<T>(n: usize, items: impl Iterator<Item = T>) -> Vec<T> {
    let mut v = huge_room(n);
    v.extend(items);
    v
}

/// `f` of each item of `v`, in order, into a [`huge_room`], handing the pages of `v`
/// already read back to the system as it goes (`MADV_DONTNEED` on Linux, whole 2 MB
/// pages only), so that a conversion of a big array holds little more than the larger
/// of the two arrays at any time instead of both. `T: Copy`: no drop code ever reads
/// the items handed back.
pub(crate) fn map_releasing<T: Copy, U>(mut v: Vec<T>, mut f: impl FnMut(&T) -> U) -> Vec<U> {
    const CHUNK: usize = 8 << 20;
    let n = v.len();
    let mut out = huge_room(n);
    let per_chunk = (CHUNK / core::mem::size_of::<T>().max(1)).max(1);
    let release = core::mem::size_of_val(v.as_slice()) >= MIN_BYTES;
    let (begin, size) = (v.as_mut_ptr() as usize, core::mem::size_of::<T>());
    // The start of the pages not yet handed back (each range is handed back once).
    let mut released = begin;
    let mut done = 0;
    while done < n {
        let end = (done + per_chunk).min(n);
        out.extend(v[done..end].iter().map(&mut f));
        done = end;
        if release {
            if let Some((start, len)) = whole_pages(released, begin + done * size - released) {
                // SAFETY: the range lies inside `v`, page-aligned, and holds items
                // already read. The kernel replaces those pages by zero pages; no one
                // reads them again as T: this loop does not, and T (Copy) has no drop
                // code, so freeing `v` does not.
                #[cfg(target_os = "linux")]
                unsafe {
                    libc::madvise(start as *mut libc::c_void, len, libc::MADV_DONTNEED);
                }
                released = start + len;
            }
        }
    }
    out
}

/// The whole 2 MB pages inside `bytes` bytes from address `begin`: (start, length).
fn whole_pages(begin: usize, bytes: usize) -> Option<(usize, usize)> {
    let start = (begin + HUGE_PAGE - 1) & !(HUGE_PAGE - 1);
    let end = (begin + bytes) & !(HUGE_PAGE - 1);
    (end > start).then_some((start, end - start))
}

fn advise<T>(begin: *const T, bytes: usize, collapse: bool) {
    if bytes < MIN_BYTES {
        return;
    }
    #[cfg(target_os = "linux")]
    {
        if let Some((start, len)) = whole_pages(begin as usize, bytes) {
            let addr = start as *mut libc::c_void;
            // SAFETY: the range lies inside the live allocation at `begin` (its
            // items or its reserved room), page-aligned; both calls only change how
            // the kernel backs those pages (their contents are kept), and a refusal
            // is an error code, ignored.
            unsafe {
                libc::madvise(addr, len, libc::MADV_HUGEPAGE);
                if collapse {
                    libc::madvise(addr, len, libc::MADV_COLLAPSE);
                }
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (begin, collapse);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Advice keeps every byte: a patterned array of 24 MB (past the threshold, with
    /// whole 2 MB pages inside and ragged ends) reads back the same after it.
    #[test]
    fn advice_keeps_the_contents() {
        let v: Vec<u64> = (0..3u64 << 20)
            .map(|i| i.wrapping_mul(0x9e37_79b9_7f4a_7c15))
            .collect();
        advise_huge(&v[1..]);
        assert!(v
            .iter()
            .enumerate()
            .all(|(i, &x)| x == (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)));
        // Small arrays are left alone, empty ones too.
        advise_huge::<u8>(&[]);
        advise_huge(&v[..10]);
    }

    /// Rooms advised before their first touch hold what was put in them.
    #[test]
    fn huge_vectors_hold_their_items() {
        let n = 3 << 20;
        let v = huge_vec(n, |i| i as u32 ^ 0x5a5a);
        assert_eq!(v.len(), n);
        assert!(v.iter().enumerate().all(|(i, &x)| x == i as u32 ^ 0x5a5a));
        let f = huge_filled(n, u32::MAX);
        assert!(f.len() == n && f.iter().all(|&x| x == u32::MAX));
        let c = huge_collect(5, [1u8, 2, 3, 4, 5].into_iter());
        assert_eq!(c, [1, 2, 3, 4, 5]);
        assert!(huge_room::<u64>(0).is_empty());
        let z = huge_zeroed(n);
        assert!(z.len() == n && z.iter().all(|&x| x == 0));
    }

    /// A releasing map gives what a plain map gives, past the threshold (where
    /// pages are handed back) and below it.
    #[test]
    fn a_releasing_map_is_a_map() {
        for n in [0, 7, 5 << 20] {
            let v: Vec<u64> = (0..n as u64).map(|i| i.wrapping_mul(0x9e37_79b9)).collect();
            let want: Vec<u32> = v.iter().map(|&x| (x >> 7) as u32).collect();
            assert_eq!(map_releasing(v, |&x| (x >> 7) as u32), want);
        }
    }
}
