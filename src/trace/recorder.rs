//! The recorder: a simulation stepped event by event, each event encoded as it
//! happens and flushed to the sink in blocks (bounded memory).

use super::format::{self, put_bytes, put_u64, put_varint, zigzag, Header, BLOCK_BYTES};
use super::{event_parts, Chain, Detail, Options, TraceError};
use crate::{Event, Outcome, Restitution, Simulation, Step};
use alloc::string::{String, ToString};
use alloc::vec::Vec;

/// Where a recorder's bytes go.
pub trait Sink {
    /// Takes all of `bytes`, or says why not.
    fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), String>;
}

/// A `std::io::Write` as a sink (a file, a `BufWriter`).
#[cfg(feature = "std")]
pub struct IoSink<W: std::io::Write>(pub W);

#[cfg(feature = "std")]
impl<W: std::io::Write> Sink for IoSink<W> {
    fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.0.write_all(bytes).map_err(|e| e.to_string())
    }
}

impl Sink for Vec<u8> {
    fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), String> {
        self.extend_from_slice(bytes);
        Ok(())
    }
}

/// Records a simulation's run. It only steps the simulation ([`Simulation::step`])
/// and reads it, so the run is the one it would be without recording.
pub struct Recorder<S: Sink> {
    sim: Simulation,
    sink: S,
    options: Options,
    block: Vec<u8>,
    /// Events processed since recording started.
    events: u64,
    /// Position of the last record written.
    pos: u64,
    chain: Chain,
    time_bits: u64,
    failed: Option<TraceError>,
}

impl<S: Sink> Recorder<S> {
    /// Starts a trace of `sim` from its present state: writes the header (with
    /// `scene`, any text describing the run, and the state as a checkpoint).
    pub fn new(sim: Simulation, options: Options, scene: &str, mut sink: S) -> Result<Recorder<S>, TraceError> {
        let initial = sim.checkpoint();
        let header = Header {
            library: crate::trace::library_version().to_string(),
            precision: sim.precision(),
            detail: options.detail,
            hash_every: options.hash_every,
            checkpoint_every: options.checkpoint_every,
            scene: scene.to_string(),
            initial_hash: sim.state_hash(),
        };
        sink.write_bytes(&format::header_bytes(&header, &initial))
            .map_err(TraceError::Write)?;
        Ok(Recorder {
            sim,
            sink,
            options,
            block: Vec::with_capacity(BLOCK_BYTES + 64),
            events: 0,
            pos: 0,
            chain: Chain::START,
            time_bits: 0,
            failed: None,
        })
    }

    /// The simulation, to observe.
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// Events processed since recording started.
    pub fn events(&self) -> u64 {
        self.events
    }

    fn check(&self) -> Result<(), TraceError> {
        match &self.failed {
            Some(e) => Err(e.clone()),
            None => Ok(()),
        }
    }

    fn head(&mut self, kind: u64) {
        put_varint(&mut self.block, ((self.events - self.pos) << 3) | kind);
        self.pos = self.events;
    }

    fn flush(&mut self, tag: u8) -> Result<(), TraceError> {
        let mut out = Vec::with_capacity(self.block.len() + 13);
        format::block_bytes(tag, &self.block, &mut out);
        self.block.clear();
        if let Err(m) = self.sink.write_bytes(&out) {
            let e = TraceError::Write(m);
            self.failed = Some(e.clone());
            return Err(e);
        }
        Ok(())
    }

    fn flush_if_full(&mut self) -> Result<(), TraceError> {
        if self.block.len() >= BLOCK_BYTES {
            self.flush(b'B')?;
        }
        Ok(())
    }

    /// Processes one event, as [`Simulation::step`], and records it.
    pub fn step(&mut self) -> Result<Step, TraceError> {
        self.check()?;
        let step = self.sim.step();
        if let Some(ev) = step.event {
            self.events += 1;
            let time = self.sim.time();
            self.chain = self.chain.event(&ev, time);
            let keep = match self.options.detail {
                Detail::Hashes => false,
                Detail::Collisions => matches!(ev, Event::Collision { .. }),
                Detail::Events => true,
            };
            if keep {
                let (kind, a, b) = event_parts(&ev);
                self.head(kind);
                let bits = time.to_bits();
                put_varint(&mut self.block, zigzag(bits.wrapping_sub(self.time_bits) as i64));
                self.time_bits = bits;
                put_varint(&mut self.block, a);
                if kind == 0 {
                    put_varint(&mut self.block, b);
                }
            }
            let k = self.options.hash_every;
            if k > 0 && self.events % k == 0 {
                self.head(format::K_HASH);
                put_u64(&mut self.block, self.chain.value());
            }
            let m = self.options.checkpoint_every;
            if m > 0 && self.events % m == 0 {
                self.head(format::K_CHECKPOINT);
                put_u64(&mut self.block, self.sim.state_hash());
                put_u64(&mut self.block, self.chain.0);
                put_bytes(&mut self.block, &self.sim.checkpoint());
                self.flush(b'B')?;
            }
            self.flush_if_full()?;
        }
        Ok(step)
    }

    /// Processes events until `n` more collisions have happened, as
    /// [`Simulation::advance_collisions`] (the same trajectory and outcomes),
    /// recording each.
    pub fn advance_collisions(&mut self, n: u64) -> Result<Outcome, TraceError> {
        let target = self.sim.collisions().saturating_add(n);
        // As the engine's own loop: this many events without a collision end a
        // call that waits for collisions.
        let quiet_limit = 1_000_000u64.max(1000 * self.sim.n() as u64);
        let mut quiet = 0u64;
        while self.sim.collisions() < target {
            let s = self.step()?;
            match (s.event, s.outcome) {
                (_, Outcome::Collapse(c)) => return Ok(Outcome::Collapse(c)),
                (None, o) => return Ok(o),
                (Some(Event::Collision { .. }), _) => quiet = 0,
                (Some(_), _) => {
                    quiet += 1;
                    if quiet > quiet_limit {
                        return Ok(Outcome::NoCollisions { events: quiet });
                    }
                }
            }
        }
        Ok(Outcome::Reached)
    }

    /// Changes the collision law, as [`Simulation::set_restitution`], and records
    /// the change: a replay makes it at the same point.
    pub fn set_restitution(&mut self, restitution: Restitution, tc: f64) -> Result<(), TraceError> {
        self.check()?;
        self.sim
            .set_restitution(restitution, tc)
            .map_err(|error| TraceError::Law { offset: 0, error })?;
        let (code, value) = format::law_code(restitution);
        self.chain = self.chain.law(code, value, tc);
        self.head(format::K_LAW);
        self.block.push(code);
        put_u64(&mut self.block, value.to_bits());
        put_u64(&mut self.block, tc.to_bits());
        self.flush_if_full()
    }

    /// Test-only: changes one velocity component of `disk` by `ulps` f64 units in
    /// the last place, and records the change (a planted divergence).
    #[cfg(feature = "test-hooks")]
    #[doc(hidden)]
    pub fn nudge_velocity(&mut self, disk: usize, component: u8, ulps: i64) -> Result<(), TraceError> {
        self.check()?;
        if !self.sim.nudge_velocity(disk, component as usize, ulps) {
            return Err(TraceError::Unsupported(alloc::format!("no disk {disk} to nudge")));
        }
        self.chain = self.chain.nudge(disk as u64, component, ulps);
        self.head(format::K_NUDGE);
        put_varint(&mut self.block, disk as u64);
        self.block.push(component);
        put_varint(&mut self.block, zigzag(ulps));
        self.flush_if_full()
    }

    /// Writes the end record (the final state hash) and returns the simulation and
    /// the sink.
    pub fn finish(mut self) -> Result<(Simulation, S), TraceError> {
        self.check()?;
        if !self.block.is_empty() {
            self.flush(b'B')?;
        }
        self.head(format::K_END);
        put_varint(&mut self.block, self.sim.collisions());
        put_u64(&mut self.block, self.sim.time().to_bits());
        put_u64(&mut self.block, self.sim.state_hash());
        self.flush(b'E')?;
        Ok((self.sim, self.sink))
    }
}
