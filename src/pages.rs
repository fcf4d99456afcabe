//! Large arrays on 2 MB pages (Linux transparent huge pages).
//!
//! From about 10⁶ disks on, the event loop's accesses scatter over hundreds of MB: on
//! 4 KB pages nearly every one also misses the TLB, and the page walk is itself a
//! cache miss. Linux backs a region with 2 MB pages when asked: `MADV_HUGEPAGE`
//! marks it (many machines' default policy is "madvise": huge pages only where
//! asked), and `MADV_COLLAPSE` (Linux 6.1) converts the pages already touched at
//! once, instead of waiting for the kernel's background scan. This is advice only:
//! no content changes, so the trajectory's bits never depend on it, and where the
//! kernel refuses or the system is not Linux nothing happens.

/// Arrays smaller than this stay as they are: a few 2 MB pages change nothing, and
/// collapsing costs a copy.
const MIN_BYTES: usize = 8 << 20;
#[cfg(target_os = "linux")]
const HUGE_PAGE: usize = 2 << 20;

/// Advises that the whole 2 MB pages inside `items` be huge pages.
pub(crate) fn advise_huge<T>(items: &[T]) {
    let bytes = core::mem::size_of_val(items);
    if bytes < MIN_BYTES {
        return;
    }
    #[cfg(target_os = "linux")]
    {
        let begin = items.as_ptr() as usize;
        let start = (begin + HUGE_PAGE - 1) & !(HUGE_PAGE - 1);
        let end = (begin + bytes) & !(HUGE_PAGE - 1);
        if end > start {
            let (addr, len) = (start as *mut libc::c_void, end - start);
            // SAFETY: [start, end) lies inside the live allocation behind `items`,
            // page-aligned; both calls only change how the kernel backs those pages
            // (their contents are kept), and a refusal is an error code, ignored.
            unsafe {
                libc::madvise(addr, len, libc::MADV_HUGEPAGE);
                libc::madvise(addr, len, libc::MADV_COLLAPSE);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;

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
}
