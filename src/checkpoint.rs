//! Checkpoint bytes: a versioned, little-endian, checksummed image of the state.
//!
//! Layout: magic `GRANULAR`, format version (u32), total length (u64) and a checksum
//! of those three (so a truncated checkpoint is told from a corrupt one), species
//! kind, N, the box and grid,
//! the law, the clock and counters, the species data, then per disk the lazy state,
//! its prediction and stamps, the TC times if the model is on, and last a 64-bit
//! checksum of everything before it. Derivable structures (cell lists, calendar)
//! are rebuilt on restore. Restore validates every field, so no byte string can
//! make it panic or produce an engine that breaks its invariants.

use crate::engine::{CollapseRule, Counters, Disk, Engine, Parts, Prediction, NONE};
use crate::error::CheckpointError;
use crate::grid::{unpack_cell, Grid, MAX_CELLS_PER_SIDE};
use crate::hash::StateHasher;
use crate::law::{Law, Restitution};
use crate::simulation::{Body, Simulation};
use crate::species::{Mono, Poly, Species};
use alloc::vec::Vec;

const MAGIC: &[u8; 8] = b"GRANULAR";
/// Bump on any layout change.
pub const FORMAT_VERSION: u32 = 1;
const HEADER_BYTES: usize = 8 + 4 + 8 + 8;
const PER_DISK_BYTES: usize = 5 * 8 + 8 + 4 * 6;

fn checksum(bytes: &[u8]) -> u64 {
    let mut h = StateHasher::new();
    h.u64(bytes.len() as u64);
    let mut chunks = bytes.chunks_exact(8);
    for c in &mut chunks {
        h.u64(u64::from_le_bytes(c.try_into().unwrap_or([0; 8])));
    }
    let mut tail = [0u8; 8];
    tail[..chunks.remainder().len()].copy_from_slice(chunks.remainder());
    h.u64(u64::from_le_bytes(tail));
    h.finish()
}

struct W(Vec<u8>);
impl W {
    fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
}

pub(crate) fn write(sim: &Simulation) -> Vec<u8> {
    let mut w = W(Vec::new());
    w.0.extend_from_slice(MAGIC);
    w.u32(FORMAT_VERSION);
    w.u64(0); // total length, filled in below
    w.u64(0); // header checksum, filled in below
    match &sim.body {
        Body::Mono(e) => {
            w.u32(0);
            write_common(&mut w, e, sim.e0);
            w.f64(e.species.sigma);
            w.f64(e.species.mass);
            write_disks(&mut w, e);
        }
        Body::Poly(e) => {
            w.u32(1);
            write_common(&mut w, e, sim.e0);
            for &r in &e.species.radius {
                w.f64(2.0 * r);
            }
            for &m in &e.species.mass {
                w.f64(m);
            }
            write_disks(&mut w, e);
        }
    }
    // Fill in the total length and the header's own checksum, then seal the body.
    let total = (w.0.len() + 8) as u64;
    w.0[12..20].copy_from_slice(&total.to_le_bytes());
    let hs = checksum(&w.0[..20]);
    w.0[20..28].copy_from_slice(&hs.to_le_bytes());
    let c = checksum(&w.0);
    w.u64(c);
    w.0
}

fn write_common<S: Species>(w: &mut W, e: &Engine<S>, e0: f64) {
    w.u64(e.n() as u64);
    w.f64(e.grid.lx);
    w.f64(e.grid.ly);
    w.u32(e.grid.mx);
    w.u32(e.grid.my);
    let (kind, value) = match e.law.restitution {
        Restitution::Elastic => (0, 1.0),
        Restitution::ContactVelocity(r) => (1, r),
        Restitution::MomentumExchange(r) => (2, r),
    };
    w.u32(kind);
    w.f64(value);
    w.f64(e.law.tc);
    w.f64(e.collapse.rel);
    w.u32(e.collapse.limit as u32);
    for x in [
        e.now, e.obs, e.base.0, e.base.1, e.t_scale, e0, e.obs_abs, e.virial,
    ] {
        w.f64(x);
    }
    let c = e.counters;
    for x in [
        e.events_since_rebase,
        c.collisions,
        c.crossings,
        c.invalidated,
        c.rebases,
        e.window_start,
        e.same_time_events,
    ] {
        w.u64(x);
    }
}

fn write_disks<S: Species>(w: &mut W, e: &Engine<S>) {
    for i in 0..e.n() {
        let d = e.disks[i];
        for x in [d.x, d.y, d.vx, d.vy, d.t, d.pred.time] {
            w.f64(x);
        }
        w.u32(d.pred.partner);
        w.u32(d.pred.stamp);
        w.u32(d.stamp);
        w.u32(e.burst[i] as u32);
        w.u32(e.cell[i]);
        w.u32(e.ids[i]);
    }
    w.u32(!e.last_collision.is_empty() as u32);
    for &t in &e.last_collision {
        w.f64(t);
    }
}

struct R<'a> {
    b: &'a [u8],
    at: usize,
}
impl<'a> R<'a> {
    fn take(&mut self, k: usize) -> Result<&'a [u8], CheckpointError> {
        let end = self.at.checked_add(k).ok_or(CheckpointError::Truncated)?;
        let s = self.b.get(self.at..end).ok_or(CheckpointError::Truncated)?;
        self.at = end;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, CheckpointError> {
        let s = self.take(4)?;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    fn u64(&mut self) -> Result<u64, CheckpointError> {
        let s = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(s);
        Ok(u64::from_le_bytes(a))
    }
    fn f64(&mut self) -> Result<f64, CheckpointError> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn finite(&mut self, what: &'static str) -> Result<f64, CheckpointError> {
        let x = self.f64()?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(CheckpointError::Invalid(what))
        }
    }
    fn left(&self) -> usize {
        self.b.len() - self.at
    }
}

fn invalid(ok: bool, what: &'static str) -> Result<(), CheckpointError> {
    if ok {
        Ok(())
    } else {
        Err(CheckpointError::Invalid(what))
    }
}

pub(crate) fn read(bytes: &[u8]) -> Result<Simulation, CheckpointError> {
    // The header (magic, version, total length, header checksum) tells a truncated
    // checkpoint from a corrupt one.
    let magic_len = bytes.len().min(MAGIC.len());
    if bytes[..magic_len] != MAGIC[..magic_len] {
        return Err(CheckpointError::BadMagic);
    }
    if bytes.len() < 12 {
        return Err(CheckpointError::Truncated);
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version != FORMAT_VERSION {
        return Err(CheckpointError::UnsupportedVersion(version));
    }
    if bytes.len() < HEADER_BYTES {
        return Err(CheckpointError::Truncated);
    }
    let word = |at: usize| {
        let mut a = [0u8; 8];
        a.copy_from_slice(&bytes[at..at + 8]);
        u64::from_le_bytes(a)
    };
    if checksum(&bytes[..20]) != word(20) {
        return Err(CheckpointError::ChecksumMismatch);
    }
    let total = word(12);
    if (bytes.len() as u64) < total {
        return Err(CheckpointError::Truncated);
    }
    if bytes.len() as u64 != total {
        return Err(CheckpointError::Invalid(
            "trailing bytes after the checkpoint",
        ));
    }
    let (body, stored) = bytes.split_at(bytes.len() - 8);
    let mut s = [0u8; 8];
    s.copy_from_slice(stored);
    if checksum(body) != u64::from_le_bytes(s) {
        return Err(CheckpointError::ChecksumMismatch);
    }
    let mut r = R {
        b: body,
        at: HEADER_BYTES,
    };
    let kind = r.u32()?;
    let c = read_common(&mut r)?;
    let n = c.n;
    let simulation = match kind {
        0 => {
            let sigma = r.finite("diameter")?;
            let mass = r.finite("mass")?;
            invalid(sigma > 0.0 && mass > 0.0, "diameter and mass must be > 0")?;
            let e = read_disks(&mut r, Mono::new(sigma, mass), c)?;
            Simulation {
                body: Body::Mono(e),
                e0: c.e0,
            }
        }
        1 => {
            invalid(r.left() / 16 >= n, "disk count exceeds the data")?;
            let mut d = Vec::with_capacity(n);
            for _ in 0..n {
                d.push(r.finite("diameter")?);
            }
            let mut m = Vec::with_capacity(n);
            for _ in 0..n {
                m.push(r.finite("mass")?);
            }
            invalid(
                d.iter().chain(&m).all(|&x| x > 0.0),
                "diameters and masses must be > 0",
            )?;
            let e = read_disks(&mut r, Poly::new(d, m), c)?;
            Simulation {
                body: Body::Poly(e),
                e0: c.e0,
            }
        }
        _ => return Err(CheckpointError::Invalid("unknown species kind")),
    };
    invalid(r.left() == 0, "trailing bytes")?;
    Ok(simulation)
}

#[derive(Clone, Copy)]
struct Common {
    n: usize,
    grid_l: (f64, f64),
    grid_m: (u32, u32),
    law: Law,
    collapse: CollapseRule,
    clock: [f64; 8],
    e0: f64,
    counts: [u64; 7],
}

fn read_common(r: &mut R) -> Result<Common, CheckpointError> {
    let n = r.u64()?;
    invalid(
        n >= 1 && n <= crate::engine::MAX_DISKS as u64,
        "disk count out of range",
    )?;
    let n = n as usize;
    let lx = r.finite("box side")?;
    let ly = r.finite("box side")?;
    invalid(lx > 0.0 && ly > 0.0, "box sides must be > 0")?;
    let (mx, my) = (r.u32()?, r.u32()?);
    invalid(
        (1..=MAX_CELLS_PER_SIDE).contains(&mx) && (1..=MAX_CELLS_PER_SIDE).contains(&my),
        "cell grid out of range",
    )?;
    invalid(
        (mx as u64) * (my as u64) <= 16 * n as u64 + 64,
        "more cells than the scene can have",
    )?;
    let kind = r.u32()?;
    let value = r.f64()?;
    let restitution = match kind {
        0 => Restitution::Elastic,
        1 => Restitution::ContactVelocity(value),
        2 => Restitution::MomentumExchange(value),
        _ => return Err(CheckpointError::Invalid("unknown restitution model")),
    };
    let tc = r.f64()?;
    let law = Law::new(restitution, tc).map_err(CheckpointError::Scene)?;
    let rel = r.finite("collapse rule")?;
    let limit = r.u32()?;
    invalid(
        rel >= 0.0 && (1..=u16::MAX as u32).contains(&limit),
        "collapse rule out of range",
    )?;
    let mut clock = [0.0; 8];
    for x in clock.iter_mut() {
        *x = r.finite("clock")?;
    }
    invalid(
        clock[1] >= clock[0] && clock[4] >= 0.0,
        "clock out of order",
    )?;
    let e0 = clock[5];
    let mut counts = [0u64; 7];
    for x in counts.iter_mut() {
        *x = r.u64()?;
    }
    invalid(counts[5] <= counts[1], "counter window out of order")?;
    Ok(Common {
        n,
        grid_l: (lx, ly),
        grid_m: (mx, my),
        law,
        collapse: CollapseRule {
            rel,
            limit: limit as u16,
        },
        clock,
        e0,
        counts,
    })
}

fn read_disks<S: Species>(r: &mut R, species: S, c: Common) -> Result<Engine<S>, CheckpointError> {
    let n = c.n;
    invalid(
        r.left() / PER_DISK_BYTES >= n,
        "disk count exceeds the data",
    )?;
    let (lx, ly) = c.grid_l;
    let (mx, my) = c.grid_m;
    let grid = Grid {
        lx,
        ly,
        mx,
        my,
        wx: lx / mx as f64,
        wy: ly / my as f64,
    };
    let dmax = species.max_diameter();
    invalid(lx.min(ly) > dmax, "box smaller than a disk")?;
    invalid(
        grid.wx >= dmax && grid.wy >= dmax,
        "cells narrower than a disk",
    )?;
    let mut disks = Vec::with_capacity(n);
    let mut burst = Vec::with_capacity(n);
    let mut cell = Vec::with_capacity(n);
    let mut ids = Vec::with_capacity(n);
    let mut seen = alloc::vec![false; n];
    for _ in 0..n {
        let mut d = Disk::at_rest(
            r.finite("position")?,
            r.finite("position")?,
            r.finite("velocity")?,
            r.finite("velocity")?,
        );
        d.t = r.finite("disk time")?;
        let time = r.f64()?;
        let partner = r.u32()?;
        let pstamp = r.u32()?;
        invalid(
            !time.is_nan() && time != f64::NEG_INFINITY,
            "prediction time",
        )?;
        invalid(
            partner == NONE || ((partner >> 4) as usize) < n && (partner & 15) <= 8,
            "prediction partner out of range",
        )?;
        invalid(d.t <= c.clock[0], "disk time after the present")?;
        let s = r.u32()?;
        let b = r.u32()?;
        invalid(b <= u16::MAX as u32, "burst counter out of range")?;
        let k = r.u32()?;
        let (cx, cy) = unpack_cell(k);
        invalid(cx < mx && cy < my, "cell out of range")?;
        // The disk must lie in (or a rounding error beside) its cell.
        let slack_x = 0.5 * grid.wx;
        let slack_y = 0.5 * grid.wy;
        invalid(
            d.x >= grid.lo_x(cx) - slack_x
                && d.x <= grid.hi_x(cx) + slack_x
                && d.y >= grid.lo_y(cy) - slack_y
                && d.y <= grid.hi_y(cy) + slack_y,
            "disk outside its cell",
        )?;
        let id = r.u32()? as usize;
        invalid(id < n && !seen[id], "disk numbers are not a permutation")?;
        seen[id] = true;
        ids.push(id as u32);
        d.pred = Prediction {
            time,
            partner,
            stamp: pstamp,
        };
        d.stamp = s;
        disks.push(d);
        burst.push(b as u16);
        cell.push(k);
    }
    let has_tc = r.u32()?;
    invalid(
        has_tc <= 1 && (has_tc == 1) == (c.law.tc > 0.0),
        "TC data does not match the law",
    )?;
    let mut last_collision = Vec::new();
    if has_tc == 1 {
        invalid(r.left() / 8 >= n, "TC data truncated")?;
        for _ in 0..n {
            let t = r.f64()?;
            invalid(!t.is_nan() && t != f64::INFINITY, "TC time")?;
            last_collision.push(t);
        }
    }
    let [now, obs, b0, b1, t_scale, _, obs_abs, virial] = c.clock;
    let [since, collisions, crossings, invalidated, rebases, window_start, same] = c.counts;
    Ok(Engine::assemble(Parts {
        species,
        law: c.law,
        grid,
        disks,
        fresh: false,
        burst,
        last_collision,
        cell: Some(cell),
        ids,
        now,
        obs,
        obs_abs,
        base: (b0, b1),
        events_since_rebase: since,
        counters: Counters {
            collisions,
            crossings,
            invalidated,
            rebases,
        },
        virial,
        collapse: c.collapse,
        t_scale,
        window_start,
        same_time_events: same,
    }))
}
