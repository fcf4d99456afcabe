//! A soak at large N (a benchmark, not a test): build, run, check, observe, and
//! report time and peak resident memory for each phase.
//!
//! ```text
//! cargo run --release --example scale_soak -- N COLLISIONS [LAW] [thermalise=F] [checkpoint=PATH] [observe] [pages=1g] [f32]
//! cargo run --release --example scale_soak -- 1e7 1e7            # elastic, 10⁷ collisions
//! cargo run --release --example scale_soak -- 1e8 1e8 rM=0.9 thermalise=0
//! ```
//! The scene is the benchmark's: N disks at ρ* = 0.25 in the unit box, lattice start,
//! seed 2007, thermalised elastically for `thermalise` collisions per particle (2 by
//! default). After the run: the closest pair over all pairs in contact range, by
//! an O(N) cell scan (independent of the engine's grid), which must be at least a
//! diameter; the energy drift for an elastic run; and with `observe`, the time of
//! clusters (gap 0.1σ), the neighbourhood counts (α = 4), the exact P(σ_B) at
//! σ_B = σ and g(r) (100 bins to 5σ). With `checkpoint=PATH`, the state streams to a
//! file, the simulation is dropped and restored from the file, and its hash must be
//! the one before (the observables then run on the restored state), and the state
//! check that the restore ran is timed again on its own. Peak RSS is
//! VmHWM, reset per phase.
//!
//! `f32` runs the state in single precision: 40-byte records instead of 64, the
//! measure of what smaller records buy at large N.
//!
//! `pages=1g` (Linux, an experiment on the TLB's share of the cost) puts every
//! allocation of 256 MB or more on 1 GB pages from the hugetlbfs pool, which the
//! administrator reserves first (`echo 16 > /sys/kernel/mm/hugepages/hugepages-1048576kB/nr_hugepages`);
//! an allocation the pool cannot hold falls back to the usual one. The library itself
//! asks only for 2 MB pages. Such pages are not counted in VmHWM, so the memory
//! columns leave them out.

use granular::observe::sim as measure;
use granular::observe::CentralDisk;
use granular::{Outcome, Precision, Restitution, Scene, Simulation};
use std::time::Instant;

/// The allocator behind `pages=1g`: big allocations from 1 GB pages when switched on.
#[cfg(target_os = "linux")]
mod gigantic {
    use std::alloc::{GlobalAlloc, Layout, System};
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

    pub static ON: AtomicBool = AtomicBool::new(false);
    const MIN: usize = 256 << 20;
    const PAGE: usize = 1 << 30;
    /// The live mappings (start, length): few and large, so a small table.
    static MAPS: [(AtomicUsize, AtomicUsize); 64] =
        [const { (AtomicUsize::new(0), AtomicUsize::new(0)) }; 64];

    pub struct Gigantic;

    fn wanted(layout: Layout) -> bool {
        ON.load(Ordering::Relaxed) && layout.size() >= MIN && layout.align() <= PAGE
    }

    fn ours(ptr: *mut u8) -> bool {
        MAPS.iter()
            .any(|(start, _)| start.load(Ordering::Acquire) == ptr as usize)
    }

    unsafe impl GlobalAlloc for Gigantic {
        unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
            if wanted(layout) {
                // SAFETY: as `alloc`; fresh pages are zero.
                unsafe { self.alloc(layout) }
            } else {
                // SAFETY: the caller's layout, passed on (no touching of the pages).
                unsafe { System.alloc_zeroed(layout) }
            }
        }

        unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
            // SAFETY: the caller's contract, passed on.
            let grown = unsafe { Layout::from_size_align_unchecked(size, layout.align()) };
            if !ours(ptr) && !wanted(grown) {
                // SAFETY: the system allocator's block, resized by it.
                return unsafe { System.realloc(ptr, layout, size) };
            }
            // SAFETY: a new block, the old one's bytes copied, then the old one freed.
            unsafe {
                let new = self.alloc(grown);
                if !new.is_null() {
                    core::ptr::copy_nonoverlapping(ptr, new, layout.size().min(size));
                    self.dealloc(ptr, layout);
                }
                new
            }
        }

        unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
            if wanted(layout) {
                let len = layout.size().div_ceil(PAGE) * PAGE;
                // SAFETY: an anonymous private mapping; no existing memory is touched.
                let p = unsafe {
                    libc::mmap(
                        core::ptr::null_mut(),
                        len,
                        libc::PROT_READ | libc::PROT_WRITE,
                        libc::MAP_PRIVATE
                            | libc::MAP_ANONYMOUS
                            | libc::MAP_HUGETLB
                            | (30 << libc::MAP_HUGE_SHIFT),
                        -1,
                        0,
                    )
                };
                if p != libc::MAP_FAILED {
                    for (start, length) in &MAPS {
                        if start
                            .compare_exchange(0, p as usize, Ordering::AcqRel, Ordering::Relaxed)
                            .is_ok()
                        {
                            length.store(len, Ordering::Release);
                            return p.cast();
                        }
                    }
                    // SAFETY: the mapping just made, unused.
                    unsafe { libc::munmap(p, len) };
                }
            }
            // SAFETY: the caller's layout, passed on.
            unsafe { System.alloc(layout) }
        }

        unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
            for (start, length) in &MAPS {
                if start.load(Ordering::Acquire) == ptr as usize {
                    let len = length.load(Ordering::Acquire);
                    start.store(0, Ordering::Release);
                    // SAFETY: a mapping made by `alloc` above, now freed by its owner.
                    unsafe { libc::munmap(ptr.cast(), len) };
                    return;
                }
            }
            // SAFETY: not one of ours, so the system allocator's.
            unsafe { System.dealloc(ptr, layout) }
        }
    }
}

#[cfg(target_os = "linux")]
#[global_allocator]
static ALLOCATOR: gigantic::Gigantic = gigantic::Gigantic;

fn peak_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|kb| kb.parse::<f64>().ok())
        .map_or(0.0, |kb| kb / 1024.0)
}

/// Seconds this thread has run on a CPU (Linux schedstat; 0 elsewhere): waits for a
/// core on a shared machine left out, the kernel's work for the thread (page
/// faults) included.
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The smallest centre distance over contact diameter among pairs in neighbouring
/// cells of side ≥ σ (periodic unit box, one diameter), in O(N).
fn closest_pair_ratio(pos: &[[f64; 2]], sigma: f64, l: f64) -> f64 {
    let m = ((l / sigma) as usize).max(3);
    let w = l / m as f64;
    let cell = |p: &[f64; 2]| {
        let cx = ((p[0] / w) as usize).min(m - 1);
        let cy = ((p[1] / w) as usize).min(m - 1);
        cy * m + cx
    };
    let mut start = vec![0u32; m * m + 1];
    for p in pos {
        start[cell(p) + 1] += 1;
    }
    for c in 0..m * m {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut order = vec![0u32; pos.len()];
    for (i, p) in pos.iter().enumerate() {
        let c = cell(p);
        order[fill[c] as usize] = i as u32;
        fill[c] += 1;
    }
    drop(fill);
    let mut best = f64::INFINITY;
    for cy in 0..m {
        for cx in 0..m {
            let c = cy * m + cx;
            for &i in &order[start[c] as usize..start[c + 1] as usize] {
                let a = pos[i as usize];
                for (dx, dy) in [(0i64, 0i64), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                    let nx = (cx as i64 + dx).rem_euclid(m as i64) as usize;
                    let ny = (cy as i64 + dy).rem_euclid(m as i64) as usize;
                    let d = ny * m + nx;
                    for &j in &order[start[d] as usize..start[d + 1] as usize] {
                        if d == c && j <= i {
                            continue;
                        }
                        let b = pos[j as usize];
                        let mut rx = b[0] - a[0];
                        let mut ry = b[1] - a[1];
                        rx -= l * (rx / l).round();
                        ry -= l * (ry / l).round();
                        best = best.min((rx * rx + ry * ry).sqrt() / sigma);
                    }
                }
            }
        }
    }
    best
}

fn number(s: &str) -> u64 {
    s.parse::<f64>()
        .map(|x| x as u64)
        .expect("a number, e.g. 1e7")
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n = args.first().map_or(1_000_000, |a| number(a)) as usize;
    let collisions = args.get(1).map_or(10 * n as u64, |a| number(a));
    let law = if args.iter().any(|a| a == "rM=0.9") {
        Restitution::MomentumExchange(0.9)
    } else {
        Restitution::Elastic
    };
    let thermalise = args
        .iter()
        .find_map(|a| a.strip_prefix("thermalise="))
        .map_or(2.0, |v| v.parse().expect("thermalise=F"));
    let observe = args.iter().any(|a| a == "observe");
    let single = args.iter().any(|a| a == "f32");
    let checkpoint = args.iter().find_map(|a| a.strip_prefix("checkpoint="));
    if args.iter().any(|a| a == "pages=1g") {
        #[cfg(target_os = "linux")]
        gigantic::ON.store(true, std::sync::atomic::Ordering::Relaxed);
        #[cfg(not(target_os = "linux"))]
        panic!("pages=1g needs Linux");
    }
    println!("N = {n}, {collisions} collisions, {law:?}, thermalised {thermalise} per particle");
    println!(
        "{:<28} {:>10} {:>8} {:>10} {:>12}",
        "phase", "seconds", "cpu s", "peak MB", "peak B/disk"
    );
    let cpu_start = std::cell::Cell::new(cpu_seconds());
    let row = |what: &str, t: f64| {
        let peak = peak_mb();
        let cpu = cpu_seconds();
        println!(
            "{what:<28} {t:>10.1} {:>8.1} {peak:>10.0} {:>12.1}",
            cpu - cpu_start.replace(cpu),
            peak * 1024.0 * 1024.0 / n as f64
        );
    };
    reset_peak();
    cpu_start.set(cpu_seconds());
    let t = Instant::now();
    let scene = Scene::lattice(n, 0.25)
        .seed(2007)
        .thermalise(thermalise)
        .restitution(law)
        .precision(if single {
            Precision::F32
        } else {
            Precision::F64
        });
    let mut sim = Simulation::new(&scene).expect("valid scene");
    row("build", t.elapsed().as_secs_f64());
    let e0 = sim.kinetic_energy();
    reset_peak();
    cpu_start.set(cpu_seconds());
    let t = Instant::now();
    let outcome = sim.advance_collisions(collisions);
    let dt = t.elapsed().as_secs_f64();
    row("run", dt);
    let c = sim.counters();
    println!(
        "  {outcome:?}: {:.3} M collisions/s, {:.3} M events/s, {} B/disk in the engine",
        c.collisions as f64 / dt / 1e6,
        (c.collisions + c.crossings + c.invalidated) as f64 / dt / 1e6,
        sim.heap_bytes() / n
    );
    assert!(matches!(outcome, Outcome::Reached), "{outcome:?}");
    reset_peak();
    cpu_start.set(cpu_seconds());
    let t = Instant::now();
    let sigma = sim.diameters()[0];
    let ratio = closest_pair_ratio(&sim.positions(), sigma, sim.box_size()[0]);
    row("overlap check", t.elapsed().as_secs_f64());
    println!("  closest pair at {ratio:.12} diameters");
    // f32 positions are rounded to ulp(box) ≈ ε·L: relative to σ, a few ε·L/σ.
    let slack = if single {
        8.0 * f64::from(f32::EPSILON) * sim.box_size()[0] / sigma
    } else {
        1e-9
    };
    assert!(ratio >= 1.0 - slack, "overlap: {ratio}");
    if law == Restitution::Elastic {
        println!(
            "  energy drift {:.3e} (relative)",
            sim.kinetic_energy() / e0 - 1.0
        );
    }
    if let Some(path) = checkpoint {
        let hash = sim.state_hash();
        reset_peak();
        cpu_start.set(cpu_seconds());
        let t = Instant::now();
        let mut file = std::io::BufWriter::new(std::fs::File::create(path).expect("create"));
        sim.checkpoint_to(&mut file).expect("checkpoint written");
        drop(file);
        row("checkpoint to a file", t.elapsed().as_secs_f64());
        let bytes = std::fs::metadata(path).map_or(0, |m| m.len());
        println!(
            "  {:.1} MB, {:.1} B/disk",
            bytes as f64 / 1e6,
            bytes as f64 / n as f64
        );
        drop(sim);
        reset_peak();
        cpu_start.set(cpu_seconds());
        let t = Instant::now();
        let mut file = std::io::BufReader::new(std::fs::File::open(path).expect("open"));
        sim = Simulation::restore_from(&mut file).expect("restored");
        row("restore from the file", t.elapsed().as_secs_f64());
        assert_eq!(sim.state_hash(), hash, "the restored state differs");
        println!("  the same state hash {hash:016x}");
        let _ = std::fs::remove_file(path);
        // The state check alone (the restore above ran it once).
        reset_peak();
        cpu_start.set(cpu_seconds());
        let t = Instant::now();
        sim.check_state()
            .expect("a restored state passes the state check");
        row("state check", t.elapsed().as_secs_f64());
    }
    if observe {
        reset_peak();
        cpu_start.set(cpu_seconds());
        let t = Instant::now();
        let cl = measure::clusters(&sim, 0.1).expect("clusters");
        row("clusters", t.elapsed().as_secs_f64());
        println!(
            "  {} clusters, largest {}",
            cl.sizes.len(),
            cl.sizes.iter().max().unwrap_or(&0)
        );
        drop(cl);
        reset_peak();
        cpu_start.set(cpu_seconds());
        let t = Instant::now();
        let nb = measure::neighbourhood(&sim, 4.0, CentralDisk::Counted).expect("neighbourhood");
        row("neighbourhood (alpha 4)", t.elapsed().as_secs_f64());
        drop(nb);
        reset_peak();
        cpu_start.set(cpu_seconds());
        let t = Instant::now();
        let p = measure::anti_percolation(&sim, sigma).expect("P(sigma_B)");
        row("exact P(sigma_B = sigma)", t.elapsed().as_secs_f64());
        println!("  P = {p:.6}");
        reset_peak();
        cpu_start.set(cpu_seconds());
        let t = Instant::now();
        let g = measure::radial_distribution(&sim, 0.0, 5.0 * sigma, 100).expect("g(r)");
        row("g(r), 100 bins to 5 sigma", t.elapsed().as_secs_f64());
        drop(g);
    }
}
