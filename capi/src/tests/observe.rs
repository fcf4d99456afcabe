//! The observables over the C ABI: every `gr_observe_*` / `gr_clusters_*` entry
//! point gives exactly the numbers of `granular_core::observe` (bitwise for doubles), on a
//! thermalised simulation and on host arrays; bad input gives the documented status
//! with a message and leaves the handle usable.

use super::support::{message, ok};
use crate::*;
use granular_core::observe::{self, sim::Snapshot, CentralDisk, MonteCarlo, TauConvention};
use granular_core::{Outcome, Restitution, Scene, Simulation};

use std::ptr::{null, null_mut};

/// Asserts `st` is `want` and that a message explains it; returns the message.
fn err(st: i32, want: i32) -> String {
    assert_eq!(st, want, "status {st} (wanted {want}): {}", message());
    let m = message();
    assert!(!m.is_empty(), "status {st} without a message");
    m
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn flat(v: &[[f64; 2]]) -> Vec<f64> {
    v.iter().flatten().copied().collect()
}

/// Owns a simulation handle.
struct Sim(*mut GrSimulation);
impl Drop for Sim {
    fn drop(&mut self) {
        unsafe { gr_simulation_destroy(self.0) };
    }
}

/// Owns a clusters handle.
struct Cl(*mut GrClusters);
impl Drop for Cl {
    fn drop(&mut self) {
        ok(unsafe { gr_clusters_destroy(self.0) });
    }
}

const N: usize = 400;
const RHO: f64 = 0.25;

/// The same thermalised, slightly inelastic scene through the ABI and in Rust,
/// advanced to the same time.
fn scene() -> (Sim, Simulation) {
    let rust = Scene::lattice(N, RHO)
        .seed(7)
        .thermalise(3.0)
        .restitution(Restitution::MomentumExchange(0.95));
    let mut s = null_mut();
    let mut p = null_mut();
    unsafe {
        ok(gr_scene_new_lattice(N, RHO, &mut s));
        ok(gr_scene_set_seed(s, 7));
        ok(gr_scene_set_thermalise(s, 3.0));
        ok(gr_scene_set_restitution(s, GR_LAW_MOMENTUM_EXCHANGE, 0.95));
        ok(gr_simulation_new(s, &mut p));
        gr_scene_destroy(s);
    }
    let sim = Sim(p);
    let mut r = Simulation::new(&rust).unwrap();
    ok(unsafe { gr_advance_to(sim.0, 0.7) });
    assert!(matches!(r.advance_to(0.7), Ok(Outcome::Reached)));
    let (mut h, hr) = (0u64, r.state_hash());
    ok(unsafe { gr_state_hash(sim.0, &mut h) });
    assert_eq!(h, hr, "the ABI and Rust scenes differ");
    (sim, r)
}

fn hash(sim: &Sim) -> u64 {
    let mut h = 0;
    ok(unsafe { gr_state_hash(sim.0, &mut h) });
    h
}

/// Reads a `(buf, len, written)` array: size query, then the exact length.
fn read<T: Copy + Default>(mut f: impl FnMut(*mut T, usize, *mut usize) -> i32) -> Vec<T> {
    let mut n = usize::MAX;
    ok(f(null_mut(), 0, &mut n));
    let mut v = vec![T::default(); n];
    let mut w = 0;
    ok(f(v.as_mut_ptr(), n, &mut w));
    assert_eq!(w, n);
    v
}

/// A buffer one element too small gets nothing and GR_ERR_BUFFER_TOO_SMALL.
fn short<T: Copy + Default + PartialEq + std::fmt::Debug>(
    needed: usize,
    marker: T,
    mut f: impl FnMut(*mut T, usize, *mut usize) -> i32,
) {
    assert!(needed > 0);
    let mut v = vec![marker; needed - 1];
    let mut w = 0;
    let m = err(
        f(v.as_mut_ptr(), needed - 1, &mut w),
        GR_ERR_BUFFER_TOO_SMALL,
    );
    assert!(m.contains("buffer"), "{m}");
    assert_eq!(w, needed);
    assert!(v.iter().all(|&x| x == marker), "a short buffer was written");
}

fn summary(c: &observe::Clusters) -> GrClusterSummary {
    let (label, size) = c.largest();
    let w = c.largest_wrapping();
    GrClusterSummary {
        disks: c.labels.len(),
        count: c.count(),
        largest: size as usize,
        largest_label: label as usize,
        bonds: c.bonds,
        largest_wraps_x: w.x as i32,
        largest_wraps_y: w.y as i32,
        largest_wrap_rank: w.rank as i32,
        percolates: c.percolates() as i32,
    }
}

fn check_clusters(h: &Cl, c: &observe::Clusters) {
    let mut s = GrClusterSummary::default();
    ok(unsafe { gr_clusters_summary(h.0, &mut s) });
    assert_eq!(s, summary(c));
    let m = read(|b, l, w| unsafe { gr_clusters_moments(h.0, 5, b, l, w) });
    assert_eq!(bits(&m), bits(&c.moments(5)));
    assert_eq!(
        read(|b, l, w| unsafe { gr_clusters_size_distribution(h.0, b, l, w) }),
        c.size_distribution()
    );
    assert_eq!(
        read(|b, l, w| unsafe { gr_clusters_sizes(h.0, b, l, w) }),
        c.sizes
    );
    assert_eq!(
        read(|b, l, w| unsafe { gr_clusters_labels(h.0, b, l, w) }),
        c.labels
    );
    short(5, -1.0, |b, l, w| unsafe {
        gr_clusters_moments(h.0, 5, b, l, w)
    });
    short(c.labels.len(), u32::MAX, |b, l, w| unsafe {
        gr_clusters_labels(h.0, b, l, w)
    });
    short(c.size_distribution().len(), u64::MAX, |b, l, w| unsafe {
        gr_clusters_size_distribution(h.0, b, l, w)
    });
}

#[test]
fn every_metric_on_a_simulation_gives_the_rust_apis_numbers() {
    let (sim, r) = scene();
    let h0 = hash(&sim);
    let snap = Snapshot::of(&r);
    let disks = snap.disks().unwrap();
    let sigma = snap.diameters[0];

    // Clusters, for the default and a wider gap.
    for gap in [GR_DEFAULT_GAP, 0.5] {
        let c = observe::sim::clusters(&r, gap).unwrap();
        let mut p = null_mut();
        ok(unsafe { gr_clusters_new(sim.0, gap, &mut p) });
        let h = Cl(p);
        check_clusters(&h, &c);
    }

    // Neighbourhood counts and histogram, both conventions, α = 4, 7, 10.
    for alpha in [4.0, 7.0, 10.0] {
        for (flag, conv) in [
            (GR_CENTRAL_DISK_COUNTED, CentralDisk::Counted),
            (GR_CENTRAL_DISK_NOT_COUNTED, CentralDisk::NotCounted),
        ] {
            let nb = observe::sim::neighbourhood(&r, alpha, conv).unwrap();
            let counts: Vec<u64> = nb.counts.iter().map(|&c| c as u64).collect();
            assert_eq!(
                read(|b, l, w| unsafe {
                    gr_observe_neighbourhood_counts(sim.0, alpha, flag, b, l, w)
                }),
                counts
            );
            let hist = read(|b, l, w| unsafe {
                gr_observe_neighbourhood_histogram(sim.0, alpha, flag, b, l, w)
            });
            assert_eq!(hist, nb.histogram());
            short(hist.len(), u64::MAX, |b, l, w| unsafe {
                gr_observe_neighbourhood_histogram(sim.0, alpha, flag, b, l, w)
            });
        }
    }

    // Exact anti-percolation for several bullets, and the Monte Carlo estimate.
    let sb: Vec<f64> = [0.0, 0.2, 1.0, 2.0, 4.0]
        .iter()
        .map(|f| f * sigma)
        .collect();
    let mut p = vec![0.0; sb.len()];
    ok(unsafe { gr_observe_anti_percolation(sim.0, sb.as_ptr(), sb.len(), p.as_mut_ptr()) });
    let want: Vec<f64> = sb
        .iter()
        .map(|&s| observe::sim::anti_percolation(&r, s).unwrap())
        .collect();
    assert_eq!(bits(&p), bits(&want));
    let (mut pm, mut se) = (vec![0.0; sb.len()], vec![0.0; sb.len()]);
    ok(unsafe {
        gr_observe_anti_percolation_mc(
            sim.0,
            sb.as_ptr(),
            sb.len(),
            2000,
            11,
            pm.as_mut_ptr(),
            se.as_mut_ptr(),
        )
    });
    let est = observe::sim::anti_percolation_mc(
        &r,
        &sb,
        MonteCarlo {
            bullets: 2000,
            seed: 11,
        },
    )
    .unwrap();
    assert_eq!(
        bits(&pm),
        bits(&est.iter().map(|e| e.p).collect::<Vec<_>>())
    );
    assert_eq!(
        bits(&se),
        bits(&est.iter().map(|e| e.std_error).collect::<Vec<_>>())
    );
    // An empty bullet list is fine (nothing to write).
    ok(unsafe { gr_observe_anti_percolation(sim.0, null(), 0, null_mut()) });

    // g(r).
    let g = read(|b, l, w| unsafe {
        gr_observe_radial_distribution(sim.0, sigma, 5.0 * sigma, 40, b, l, w)
    });
    let gr = observe::sim::radial_distribution(&r, sigma, 5.0 * sigma, 40)
        .unwrap()
        .g();
    assert_eq!(bits(&g), bits(&gr));
    short(40, -1.0, |b, l, w| unsafe {
        gr_observe_radial_distribution(sim.0, sigma, 5.0 * sigma, 40, b, l, w)
    });

    // S(k): kx, ky, |k|, S per wave vector.
    let k_max = 2.0 * std::f64::consts::PI * 6.0;
    let sk = read(|b, l, w| unsafe { gr_observe_structure_factor(sim.0, k_max, b, l, w) });
    let skr = observe::sim::structure_factor(&r, k_max).unwrap();
    let want: Vec<f64> = skr
        .iter()
        .flat_map(|p| [p.k[0], p.k[1], p.k_abs, p.s])
        .collect();
    assert!(!want.is_empty());
    assert_eq!(bits(&sk), bits(&want));

    // a₂, the speed histogram, kT, τ_c, τ in both conventions.
    let mut x = f64::NAN;
    ok(unsafe { gr_observe_a2(sim.0, &mut x) });
    assert_eq!(
        x.to_bits(),
        observe::sim::velocity_stats(&r).unwrap().a2().to_bits()
    );
    let mut outside = u64::MAX;
    let hs = read(|b, l, w| unsafe {
        gr_observe_speed_histogram(sim.0, 2.0, 25, b, l, w, &mut outside)
    });
    let hr = observe::speed_distribution(&r.velocities(), 2.0, 25).unwrap();
    assert_eq!(hs, hr.counts);
    assert_eq!(outside, hr.below + hr.above);
    ok(unsafe { gr_observe_temperature(sim.0, &mut x) });
    assert_eq!(
        x.to_bits(),
        observe::sim::temperature(&r).unwrap().to_bits()
    );
    ok(unsafe { gr_observe_collisions_per_particle(sim.0, &mut x) });
    assert_eq!(
        x.to_bits(),
        observe::sim::collisions_per_particle(&r).to_bits()
    );
    for (flag, conv) in [
        (GR_TAU_INITIAL_ENERGY, TauConvention::InitialEnergy),
        (GR_TAU_CURRENT_ENERGY, TauConvention::CurrentEnergy),
    ] {
        ok(unsafe { gr_observe_tau(sim.0, flag, &mut x) });
        assert_eq!(x.to_bits(), observe::sim::tau(&r, conv).unwrap().to_bits());
    }

    // Nothing of the above moved the simulation.
    assert_eq!(hash(&sim), h0);
    let _ = disks;
}

#[test]
fn samples_give_the_rust_virial_pressure_and_rate() {
    let (sim, mut r) = scene();
    let mut a = GrSample::default();
    ok(unsafe { gr_observe_sample(sim.0, &mut a) });
    let ra = observe::Sample::of(&r);
    assert_eq!(a.time.to_bits(), ra.time.to_bits());
    assert_eq!(a.collisions, ra.collisions);
    assert_eq!(a.virial.to_bits(), ra.virial.to_bits());
    assert_eq!(a.n, N);
    ok(unsafe { gr_advance_to(sim.0, 1.2) });
    assert!(matches!(r.advance_to(1.2), Ok(Outcome::Reached)));
    let mut b = GrSample::default();
    ok(unsafe { gr_observe_sample(sim.0, &mut b) });
    let rb = observe::Sample::of(&r);
    let pr = observe::virial_pressure(&ra, &rb).unwrap();
    let (mut p, mut kt, mut z) = (0.0, 0.0, 0.0);
    ok(unsafe { gr_observe_virial_pressure(&a, &b, &mut p, &mut kt, &mut z) });
    assert_eq!(
        [p.to_bits(), kt.to_bits(), z.to_bits()],
        [pr.pressure.to_bits(), pr.kt.to_bits(), pr.z.to_bits()]
    );
    let (mut rate, mut w) = (0.0, 0.0);
    ok(unsafe { gr_observe_collision_rate(&a, &b, &mut rate, &mut w) });
    assert_eq!(
        rate.to_bits(),
        observe::collision_rate(&ra, &rb).unwrap().to_bits()
    );
    assert_eq!(
        w.to_bits(),
        observe::collision_frequency(&ra, &rb).unwrap().to_bits()
    );
    // Swapped samples do not bound a window.
    let m = err(
        unsafe { gr_observe_virial_pressure(&b, &a, &mut p, &mut kt, &mut z) },
        GR_ERR_INVALID_ARGUMENT,
    );
    assert!(m.contains("window"), "{m}");
    err(
        unsafe { gr_observe_collision_rate(&b, &a, &mut rate, &mut w) },
        GR_ERR_INVALID_ARGUMENT,
    );
    err(
        unsafe { gr_observe_virial_pressure(null(), &b, &mut p, &mut kt, &mut z) },
        GR_ERR_NULL_POINTER,
    );
    err(
        unsafe { gr_observe_collision_rate(&a, &b, null_mut(), &mut w) },
        GR_ERR_NULL_POINTER,
    );
}

#[test]
fn host_arrays_give_the_rust_apis_numbers() {
    // A configuration "from another code": a Poisson set (overlaps allowed) in a
    // rectangular box, with one diameter and with per-disk diameters.
    let bx = [1.5, 1.0];
    let pts = observe::uniform_points(bx, 300, 5).unwrap();
    let pos = flat(&pts);
    let n = pts.len();
    let dia: Vec<f64> = (0..n).map(|i| 0.02 + 0.005 * (i % 3) as f64).collect();
    let sb = [0.0, 0.01, 0.03];
    for per_disk in [false, true] {
        let (dp, d0) = if per_disk {
            (dia.as_ptr(), 0.0)
        } else {
            (null(), 0.025)
        };
        let disks = if per_disk {
            observe::Disks::new(&pts, bx, &dia[..]).unwrap()
        } else {
            observe::Disks::new(&pts, bx, 0.025).unwrap()
        };
        // Clusters.
        let c = observe::clusters(&disks, GR_DEFAULT_GAP).unwrap();
        let mut p = null_mut();
        ok(unsafe {
            gr_clusters_new_arrays(
                pos.as_ptr(),
                n,
                bx[0],
                bx[1],
                dp,
                d0,
                GR_DEFAULT_GAP,
                &mut p,
            )
        });
        check_clusters(&Cl(p), &c);
        // Neighbourhood.
        let nb = observe::neighbourhood(&disks, 5.0, CentralDisk::Counted).unwrap();
        let counts = read(|b, l, w| unsafe {
            gr_observe_neighbourhood_counts_arrays(
                pos.as_ptr(),
                n,
                bx[0],
                bx[1],
                dp,
                d0,
                5.0,
                GR_CENTRAL_DISK_COUNTED,
                b,
                l,
                w,
            )
        });
        assert_eq!(
            counts,
            nb.counts.iter().map(|&c| c as u64).collect::<Vec<_>>()
        );
        let hist = read(|b, l, w| unsafe {
            gr_observe_neighbourhood_histogram_arrays(
                pos.as_ptr(),
                n,
                bx[0],
                bx[1],
                dp,
                d0,
                5.0,
                GR_CENTRAL_DISK_COUNTED,
                b,
                l,
                w,
            )
        });
        assert_eq!(hist, nb.histogram());
        // Anti-percolation, exact and Monte Carlo.
        let mut out = [0.0; 3];
        ok(unsafe {
            gr_observe_anti_percolation_arrays(
                pos.as_ptr(),
                n,
                bx[0],
                bx[1],
                dp,
                d0,
                sb.as_ptr(),
                3,
                out.as_mut_ptr(),
            )
        });
        assert_eq!(
            bits(&out),
            bits(&observe::anti_percolation_curve(&disks, &sb).unwrap())
        );
        let (mut pm, mut se) = ([0.0; 3], [0.0; 3]);
        ok(unsafe {
            gr_observe_anti_percolation_mc_arrays(
                pos.as_ptr(),
                n,
                bx[0],
                bx[1],
                dp,
                d0,
                sb.as_ptr(),
                3,
                GR_PAPER_BULLETS,
                3,
                pm.as_mut_ptr(),
                se.as_mut_ptr(),
            )
        });
        let est = observe::anti_percolation_mc(
            &disks,
            &sb,
            MonteCarlo {
                bullets: 10000,
                seed: 3,
            },
        )
        .unwrap();
        for i in 0..3 {
            assert_eq!(pm[i].to_bits(), est[i].p.to_bits());
            assert_eq!(se[i].to_bits(), est[i].std_error.to_bits());
        }
        // g(r) and S(k).
        let g = read(|b, l, w| unsafe {
            gr_observe_radial_distribution_arrays(
                pos.as_ptr(),
                n,
                bx[0],
                bx[1],
                dp,
                d0,
                0.0,
                0.4,
                32,
                b,
                l,
                w,
            )
        });
        let gr = observe::radial_distribution(&disks, 0.0, 0.4, 32)
            .unwrap()
            .g();
        assert_eq!(bits(&g), bits(&gr));
        let sk = read(|b, l, w| unsafe {
            gr_observe_structure_factor_arrays(pos.as_ptr(), n, bx[0], bx[1], dp, d0, 30.0, b, l, w)
        });
        let want: Vec<f64> = observe::structure_factor(&disks, 30.0)
            .unwrap()
            .iter()
            .flat_map(|p| [p.k[0], p.k[1], p.k_abs, p.s])
            .collect();
        assert_eq!(bits(&sk), bits(&want));
    }
}

#[test]
fn bad_input_gives_documented_statuses_and_leaves_the_handle_usable() {
    let (sim, _r) = scene();
    let h0 = hash(&sim);
    let mut w = 0usize;
    let mut x = 0.0;
    let mut buf = vec![0u64; 4096];
    let mut fbuf = vec![0.0f64; 4096];
    unsafe {
        // NULL handles.
        let mut p = null_mut();
        err(gr_clusters_new(null(), 0.1, &mut p), GR_ERR_NULL_POINTER);
        assert!(p.is_null());
        err(gr_clusters_new(sim.0, 0.1, null_mut()), GR_ERR_NULL_POINTER);
        let mut s = GrClusterSummary::default();
        err(gr_clusters_summary(null(), &mut s), GR_ERR_NULL_POINTER);
        err(
            gr_clusters_moments(null(), 2, null_mut(), 0, &mut w),
            GR_ERR_NULL_POINTER,
        );
        ok(gr_clusters_destroy(null_mut()));
        err(
            gr_observe_neighbourhood_counts(null(), 4.0, 1, null_mut(), 0, &mut w),
            GR_ERR_NULL_POINTER,
        );
        err(gr_observe_a2(null(), &mut x), GR_ERR_NULL_POINTER);
        err(gr_observe_a2(sim.0, null_mut()), GR_ERR_NULL_POINTER);
        err(
            gr_observe_tau(sim.0, GR_TAU_INITIAL_ENERGY, null_mut()),
            GR_ERR_NULL_POINTER,
        );
        err(gr_observe_temperature(null(), &mut x), GR_ERR_NULL_POINTER);
        err(gr_observe_sample(sim.0, null_mut()), GR_ERR_NULL_POINTER);
        err(
            gr_observe_radial_distribution(sim.0, 0.0, 0.1, 10, fbuf.as_mut_ptr(), 10, null_mut()),
            GR_ERR_NULL_POINTER,
        );
        let sb = [0.01];
        err(
            gr_observe_anti_percolation(sim.0, sb.as_ptr(), 1, null_mut()),
            GR_ERR_NULL_POINTER,
        );
        err(
            gr_observe_anti_percolation(sim.0, null(), 1, fbuf.as_mut_ptr()),
            GR_ERR_NULL_POINTER,
        );

        // NaN, infinite and out-of-range parameters.
        for alpha in [f64::NAN, f64::INFINITY, 0.0, -1.0] {
            err(
                gr_observe_neighbourhood_histogram(sim.0, alpha, 1, buf.as_mut_ptr(), 4096, &mut w),
                GR_ERR_INVALID_ARGUMENT,
            );
        }
        // R = ασ at or beyond half the box (σ = 0.025, L = 1: α = 20 gives R = 0.5).
        let m = err(
            gr_observe_neighbourhood_counts(sim.0, 20.0, 1, buf.as_mut_ptr(), 4096, &mut w),
            GR_ERR_INVALID_ARGUMENT,
        );
        assert!(m.contains("half"), "{m}");
        err(
            gr_observe_neighbourhood_counts(sim.0, 4.0, 2, buf.as_mut_ptr(), 4096, &mut w),
            GR_ERR_INVALID_ARGUMENT,
        );
        for gap in [f64::NAN, -0.1, f64::INFINITY, 100.0] {
            let mut p = null_mut();
            err(gr_clusters_new(sim.0, gap, &mut p), GR_ERR_INVALID_ARGUMENT);
            assert!(p.is_null());
        }
        for s in [f64::NAN, -0.01, 0.5] {
            let sb = [s];
            err(
                gr_observe_anti_percolation(sim.0, sb.as_ptr(), 1, fbuf.as_mut_ptr()),
                GR_ERR_INVALID_ARGUMENT,
            );
        }
        let sb = [0.01];
        err(
            gr_observe_anti_percolation_mc(
                sim.0,
                sb.as_ptr(),
                1,
                0,
                1,
                fbuf.as_mut_ptr(),
                fbuf.as_mut_ptr().add(1),
            ),
            GR_ERR_INVALID_ARGUMENT,
        );
        for (lo, hi, bins) in [
            (0.0, 0.5, 10),
            (0.1, 0.1, 10),
            (f64::NAN, 0.1, 10),
            (0.0, 0.1, 0),
        ] {
            err(
                gr_observe_radial_distribution(
                    sim.0,
                    lo,
                    hi,
                    bins,
                    fbuf.as_mut_ptr(),
                    4096,
                    &mut w,
                ),
                GR_ERR_INVALID_ARGUMENT,
            );
        }
        err(
            gr_observe_structure_factor(sim.0, f64::NAN, fbuf.as_mut_ptr(), 4096, &mut w),
            GR_ERR_INVALID_ARGUMENT,
        );
        err(
            gr_observe_speed_histogram(
                sim.0,
                -1.0,
                10,
                buf.as_mut_ptr(),
                4096,
                &mut w,
                &mut buf[4095] as *mut u64,
            ),
            GR_ERR_INVALID_ARGUMENT,
        );
        err(gr_observe_tau(sim.0, 7, &mut x), GR_ERR_INVALID_ARGUMENT);
        let mut p = null_mut();
        ok(gr_clusters_new(sim.0, 0.1, &mut p));
        let c = Cl(p);
        err(
            gr_clusters_moments(c.0, 0, fbuf.as_mut_ptr(), 4096, &mut w),
            GR_ERR_INVALID_ARGUMENT,
        );

        // Host arrays: N = 0, NaN positions, a centre outside the box, bad box and
        // diameters, misaligned arrays.
        let pos = [0.1, 0.2, 0.6, 0.7];
        let mut p = null_mut();
        err(
            gr_clusters_new_arrays(null(), 0, 1.0, 1.0, null(), 0.05, 0.1, &mut p),
            GR_ERR_INVALID_ARGUMENT,
        );
        err(
            gr_clusters_new_arrays(null(), 2, 1.0, 1.0, null(), 0.05, 0.1, &mut p),
            GR_ERR_NULL_POINTER,
        );
        let nan = [0.1, f64::NAN, 0.6, 0.7];
        err(
            gr_clusters_new_arrays(nan.as_ptr(), 2, 1.0, 1.0, null(), 0.05, 0.1, &mut p),
            GR_ERR_INVALID_ARGUMENT,
        );
        let outside = [0.1, 0.2, 1.6, 0.7];
        let m = err(
            gr_clusters_new_arrays(outside.as_ptr(), 2, 1.0, 1.0, null(), 0.05, 0.1, &mut p),
            GR_ERR_INVALID_ARGUMENT,
        );
        assert!(m.contains("outside"), "{m}");
        for (lx, d) in [
            (f64::NAN, 0.05),
            (-1.0, 0.05),
            (1.0, 0.0),
            (1.0, f64::INFINITY),
        ] {
            err(
                gr_clusters_new_arrays(pos.as_ptr(), 2, lx, 1.0, null(), d, 0.1, &mut p),
                GR_ERR_INVALID_ARGUMENT,
            );
        }
        let bad_d = [0.05, -0.05];
        err(
            gr_clusters_new_arrays(pos.as_ptr(), 2, 1.0, 1.0, bad_d.as_ptr(), 0.0, 0.1, &mut p),
            GR_ERR_INVALID_ARGUMENT,
        );
        assert!(p.is_null());
        let mut raw = vec![0u8; 8 * 5];
        let odd = raw.as_mut_ptr().add(1).cast::<f64>();
        let m = err(
            gr_clusters_new_arrays(odd, 2, 1.0, 1.0, null(), 0.05, 0.1, &mut p),
            GR_ERR_INVALID_ARGUMENT,
        );
        assert!(m.contains("aligned"), "{m}");
        err(
            gr_observe_neighbourhood_histogram_arrays(
                pos.as_ptr(),
                2,
                1.0,
                1.0,
                null(),
                0.05,
                f64::NAN,
                1,
                buf.as_mut_ptr(),
                4096,
                &mut w,
            ),
            GR_ERR_INVALID_ARGUMENT,
        );
        let m = err(
            gr_observe_neighbourhood_histogram_arrays(
                pos.as_ptr(),
                2,
                1.0,
                1.0,
                null(),
                0.05,
                10.0,
                1,
                buf.as_mut_ptr(),
                4096,
                &mut w,
            ),
            GR_ERR_INVALID_ARGUMENT,
        );
        assert!(m.contains("half"), "{m}");
        let sb = [0.5];
        err(
            gr_observe_anti_percolation_arrays(
                pos.as_ptr(),
                2,
                1.0,
                1.0,
                null(),
                0.05,
                sb.as_ptr(),
                1,
                fbuf.as_mut_ptr(),
            ),
            GR_ERR_INVALID_ARGUMENT,
        );
        err(
            gr_observe_radial_distribution_arrays(
                pos.as_ptr(),
                2,
                1.0,
                1.0,
                null(),
                0.05,
                0.0,
                0.5,
                10,
                fbuf.as_mut_ptr(),
                4096,
                &mut w,
            ),
            GR_ERR_INVALID_ARGUMENT,
        );
    }
    // Nothing was written by refused calls with exact outputs, and the handle works.
    assert_eq!(hash(&sim), h0);
    ok(unsafe { gr_observe_a2(sim.0, &mut x) });
    assert!(x.is_finite());
    ok(unsafe { gr_advance_collisions(sim.0, 100) });
    let mut p = null_mut();
    ok(unsafe { gr_clusters_new(sim.0, GR_DEFAULT_GAP, &mut p) });
    drop(Cl(p));
}

#[test]
fn constants_are_pinned() {
    assert_eq!(
        (GR_CENTRAL_DISK_NOT_COUNTED, GR_CENTRAL_DISK_COUNTED),
        (0, 1)
    );
    assert_eq!((GR_TAU_INITIAL_ENERGY, GR_TAU_CURRENT_ENERGY), (0, 1));
    assert_eq!(GR_DEFAULT_GAP, observe::DEFAULT_GAP);
    assert_eq!(GR_PAPER_BULLETS, observe::PAPER_BULLETS as u64);
}

/// g(r)'s size query refuses a walled simulation as its filling call does (the
/// query answered `bins` and GR_OK, and the call with that buffer then refused).
#[test]
fn the_radial_distribution_size_query_refuses_walls_as_the_fill_does() {
    unsafe {
        let mut s = null_mut();
        ok(gr_scene_new_lattice(200, 0.3, &mut s));
        ok(gr_scene_set_walls(
            s,
            GR_AXIS_Y,
            GR_WALL_HARD,
            1.0,
            GR_WALL_HARD,
            1.0,
        ));
        let mut p = null_mut();
        ok(gr_simulation_new(s, &mut p));
        gr_scene_destroy(s);
        let sim = Sim(p);
        let mut w = 7usize;
        let query = err(
            gr_observe_radial_distribution(sim.0, 0.0, 0.1, 10, null_mut(), 0, &mut w),
            GR_ERR_INVALID_ARGUMENT,
        );
        let mut buf = [0.0; 10];
        let fill = err(
            gr_observe_radial_distribution(sim.0, 0.0, 0.1, 10, buf.as_mut_ptr(), 10, &mut w),
            GR_ERR_INVALID_ARGUMENT,
        );
        assert_eq!(query, fill);
        assert!(query.contains("walls"), "{query}");
        // Periodic: both answer, the query with the length the fill writes.
        let (open, _) = scene();
        ok(gr_observe_radial_distribution(
            open.0,
            0.0,
            0.1,
            10,
            null_mut(),
            0,
            &mut w,
        ));
        assert_eq!(w, 10);
        ok(gr_observe_radial_distribution(
            open.0,
            0.0,
            0.1,
            10,
            buf.as_mut_ptr(),
            10,
            &mut w,
        ));
    }
}
