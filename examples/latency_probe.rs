//! What one cache miss costs on this machine (a benchmark, not a test): the time of
//! a dependent load into a working set of a given size, alone and with several
//! independent chains in flight, on 2 MB pages as the engine's arrays are. The event
//! loop at large N is a few such misses per event, most of them dependent on the
//! one before (the popped disk, then its cell, then its neighbours), so these
//! figures bound its rate.
//!
//! ```text
//! cargo run --release --example latency_probe            # 1 MB to 4 GB
//! cargo run --release --example latency_probe -- 1e9     # up to 1 GB
//! ```
//! Each working set is an array of 64-byte lines linked in one random cycle
//! (Sattolo's shuffle), walked by `chains` cursors started evenly along the cycle.

use std::time::Instant;

const LINE: usize = 64;

#[repr(C, align(64))]
#[derive(Clone, Copy)]
struct Line {
    next: u64,
    _pad: [u64; 7],
}

/// Advises the vector's reserved room onto 2 MB pages before anything touches it.
fn advise_huge(v: &mut Vec<Line>) {
    #[cfg(target_os = "linux")]
    // SAFETY: the range is the vector's own reserved room; advice changes no contents.
    unsafe {
        libc::madvise(
            v.as_mut_ptr().cast(),
            v.capacity() * LINE,
            libc::MADV_HUGEPAGE,
        );
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}

/// Nanoseconds per load with `chains` independent walks in flight.
fn walk(lines: &[Line], chains: usize, loads: usize) -> f64 {
    let n = lines.len();
    let mut at: Vec<u64> = (0..chains).map(|c| (c * n / chains) as u64).collect();
    let steps = loads / chains;
    let t = Instant::now();
    for _ in 0..steps {
        for a in at.iter_mut() {
            *a = lines[*a as usize].next;
        }
    }
    let ns = t.elapsed().as_secs_f64() * 1e9 / (steps * chains) as f64;
    std::hint::black_box(&at);
    ns
}

fn main() {
    let max = std::env::args().nth(1).map_or(8e9, |a| {
        a.parse::<f64>().expect("a size in bytes, e.g. 1e9")
    }) as usize;
    let chain_counts = [1usize, 2, 4, 8, 16];
    print!("{:>10}", "bytes");
    for c in chain_counts {
        print!(" {:>11}", format!("{c} chain ns"));
    }
    println!();
    let mut size = 1usize << 20;
    while size <= max {
        let n = size / LINE;
        let mut lines = Vec::with_capacity(n);
        advise_huge(&mut lines);
        lines.resize(
            n,
            Line {
                next: 0,
                _pad: [0; 7],
            },
        );
        // Sattolo: one cycle through every line, in random order.
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for i in (1..n).rev() {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            order.swap(i, (x % i as u64) as usize);
        }
        for k in 0..n {
            lines[order[k] as usize].next = order[(k + 1) % n] as u64;
        }
        drop(order);
        let loads = (4 * n).clamp(1 << 22, 1 << 25);
        walk(&lines, 1, loads / 8);
        print!("{size:>10.1e}");
        for c in chain_counts {
            print!(" {:>11.1}", walk(&lines, c, loads));
        }
        println!();
        size *= 4;
    }
}
