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
//!
//! Every helper that makes an array is fallible: the room is reserved with
//! `try_reserve_exact` (or a zeroed allocation checked for NULL), so that a host
//! short of memory gets [`OutOfMemory`] (a typed error up the build) instead of an
//! abort of its process.

use crate::error::{CheckpointError, SceneError};
use alloc::vec::Vec;

/// An array of `bytes` bytes could not be allocated (an `OutOfMemory` of the errors
/// that reach hosts).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct OutOfMemory {
    /// The bytes asked for.
    pub bytes: u64,
}

impl From<OutOfMemory> for CheckpointError {
    fn from(e: OutOfMemory) -> CheckpointError {
        CheckpointError::OutOfMemory { bytes: e.bytes }
    }
}

impl From<OutOfMemory> for SceneError {
    fn from(e: OutOfMemory) -> SceneError {
        SceneError::OutOfMemory { bytes: e.bytes }
    }
}

fn bytes_of<T>(n: usize) -> u64 {
    (n as u64).saturating_mul(core::mem::size_of::<T>() as u64)
}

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
pub(crate) fn huge_room<T>(n: usize) -> Result<Vec<T>, OutOfMemory> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).map_err(|_| OutOfMemory {
        bytes: bytes_of::<T>(n),
    })?;
    advise_room(&v);
    Ok(v)
}

/// Advises the reserved room of an empty vector (see [`huge_room`]).
pub(crate) fn advise_room<T>(v: &Vec<T>) {
    advise(v.as_ptr(), v.capacity() * core::mem::size_of::<T>(), false);
}

/// `n` items `f(0), f(1), …` in a [`huge_room`].
pub(crate) fn huge_vec<T>(n: usize, f: impl FnMut(usize) -> T) -> Result<Vec<T>, OutOfMemory> {
    let mut v = huge_room(n)?;
    v.extend((0..n).map(f));
    Ok(v)
}

/// `n` copies of `x` in a [`huge_room`].
pub(crate) fn huge_filled<T: Copy>(n: usize, x: T) -> Result<Vec<T>, OutOfMemory> {
    huge_vec(n, |_| x)
}

/// `n` zeros, left untouched until written (a fresh zeroed mapping), advised
/// huge: an array that an elastic run never writes (the collapse counters) then
/// costs no resident memory.
pub(crate) fn huge_zeroed(n: usize) -> Result<Vec<u16>, OutOfMemory> {
    let no_room = OutOfMemory {
        bytes: bytes_of::<u16>(n),
    };
    if n == 0 {
        return Ok(Vec::new());
    }
    let layout = core::alloc::Layout::array::<u16>(n).map_err(|_| no_room)?;
    // A zeroed allocation (not a reserve and a fill) keeps the pages untouched.
    // SAFETY: `layout` has a nonzero size.
    let p = unsafe { alloc::alloc::alloc_zeroed(layout) }.cast::<u16>();
    if p.is_null() {
        return Err(no_room);
    }
    // SAFETY: `p` was allocated by the global allocator with the layout of `n`
    // u16s, all initialised (zero is a u16).
    let v = unsafe { Vec::from_raw_parts(p, n, n) };
    advise(v.as_ptr(), n * 2, false);
    Ok(v)
}

/// Integers whose all-zero bit pattern is 0: what [`try_zeroed`] may hand out.
pub(crate) trait Zero: Copy {}
impl Zero for u32 {}
impl Zero for u64 {}

/// `n` zeros from a zeroed allocation, as `vec![0; n]` takes them (fresh pages are
/// not written), but an error instead of an abort when there is no room.
pub(crate) fn try_zeroed<T: Zero>(n: usize) -> Result<Vec<T>, OutOfMemory> {
    let no_room = OutOfMemory {
        bytes: bytes_of::<T>(n),
    };
    if n == 0 {
        return Ok(Vec::new());
    }
    let layout = core::alloc::Layout::array::<T>(n).map_err(|_| no_room)?;
    // SAFETY: `layout` has a nonzero size (T is a nonzero-sized integer).
    let p = unsafe { alloc::alloc::alloc_zeroed(layout) }.cast::<T>();
    if p.is_null() {
        return Err(no_room);
    }
    // SAFETY: `p` was allocated by the global allocator with the layout of `n`
    // T, all initialised (zero is a value of every `Zero` type).
    Ok(unsafe { Vec::from_raw_parts(p, n, n) })
}

/// Items collected from an iterator of known length `n` into a [`huge_room`].
pub(crate) fn huge_collect<T>(
    n: usize,
    items: impl Iterator<Item = T>,
) -> Result<Vec<T>, OutOfMemory> {
    let mut v = huge_room(n)?;
    v.extend(items);
    Ok(v)
}

/// `f` of each item of `v`, in order, into a [`huge_room`], handing the pages of `v`
/// already read back to the system as it goes (`MADV_DONTNEED` on Linux, whole 2 MB
/// pages only), so that a conversion of a big array holds little more than the larger
/// of the two arrays at any time instead of both. `T: Copy`: no drop code ever reads
/// the items handed back.
pub(crate) fn map_releasing<T: Copy, U>(
    mut v: Vec<T>,
    mut f: impl FnMut(&T) -> U,
) -> Result<Vec<U>, OutOfMemory> {
    const CHUNK: usize = 8 << 20;
    let n = v.len();
    let mut out = huge_room(n)?;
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
    Ok(out)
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
        let v = huge_vec(n, |i| i as u32 ^ 0x5a5a).unwrap();
        assert_eq!(v.len(), n);
        assert!(v.iter().enumerate().all(|(i, &x)| x == i as u32 ^ 0x5a5a));
        let f = huge_filled(n, u32::MAX).unwrap();
        assert!(f.len() == n && f.iter().all(|&x| x == u32::MAX));
        let c = huge_collect(5, [1u8, 2, 3, 4, 5].into_iter()).unwrap();
        assert_eq!(c, [1, 2, 3, 4, 5]);
        assert!(huge_room::<u64>(0).unwrap().is_empty());
        let z = huge_zeroed(n).unwrap();
        assert!(z.len() == n && z.iter().all(|&x| x == 0));
        assert!(huge_zeroed(0).unwrap().is_empty());
    }

    /// Rooms beyond any memory are refused with their size, not an abort.
    #[test]
    fn impossible_rooms_are_errors() {
        let n = usize::MAX / 64;
        let want = OutOfMemory {
            bytes: bytes_of::<[u8; 16]>(n),
        };
        assert_eq!(huge_room::<[u8; 16]>(n).unwrap_err(), want);
        assert_eq!(huge_filled(n, [0u8; 16]).unwrap_err(), want);
        let z = huge_zeroed(usize::MAX / 4).unwrap_err();
        assert_eq!(z.bytes, bytes_of::<u16>(usize::MAX / 4));
        assert!(matches!(
            SceneError::from(want),
            SceneError::OutOfMemory { bytes } if bytes == want.bytes
        ));
    }

    /// A releasing map gives what a plain map gives, past the threshold (where
    /// pages are handed back) and below it.
    #[test]
    fn a_releasing_map_is_a_map() {
        for n in [0, 7, 5 << 20] {
            let v: Vec<u64> = (0..n as u64).map(|i| i.wrapping_mul(0x9e37_79b9)).collect();
            let want: Vec<u32> = v.iter().map(|&x| (x >> 7) as u32).collect();
            assert_eq!(map_releasing(v, |&x| (x >> 7) as u32).unwrap(), want);
        }
    }
}
