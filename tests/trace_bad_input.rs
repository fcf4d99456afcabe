//! Corrupt, truncated and version-mismatched traces are refused with an error that
//! names the byte offset, never a panic; a trace whose recorded hash was changed
//! (checksums made good again) is read, and verify reports the divergence at that
//! hash. The reader is fuzzed as the checkpoints are (capi/src/tests/fuzz.rs).

use granular::trace::{self, format, Detail, Field, Options, Recorder, Trace, TraceError};
use granular::{Restitution, Scene, Simulation};

fn golden(detail: Detail) -> Vec<u8> {
    let scene = Scene::lattice(100, 0.25)
        .seed(4)
        .thermalise(1.0)
        .restitution(Restitution::MomentumExchange(0.9));
    let sim = Simulation::new(&scene).unwrap();
    let o = Options {
        detail,
        hash_every: 100,
        checkpoint_every: 1000,
    };
    let mut rec = Recorder::new(sim, o, "fuzzed", Vec::new()).unwrap();
    let _ = rec.advance_collisions(1500).unwrap();
    rec.set_restitution(Restitution::ContactVelocity(0.7), 0.0)
        .unwrap();
    let _ = rec.advance_collisions(500).unwrap();
    rec.finish().unwrap().1
}

fn offset(e: &TraceError) -> u64 {
    match e {
        TraceError::Truncated { offset, .. }
        | TraceError::Corrupt { offset, .. }
        | TraceError::Version { offset, .. } => *offset,
        TraceError::Checkpoint { offset, .. } => *offset,
        other => panic!("unexpected error {other:?}"),
    }
}

#[test]
fn every_proper_prefix_is_truncated() {
    let b = golden(Detail::Collisions);
    assert!(Trace::parse(&b).is_ok());
    for len in (0..b.len()).step_by(7).chain(b.len() - 9..b.len()) {
        match Trace::parse(&b[..len]) {
            Err(e @ TraceError::Truncated { .. }) => {
                assert!(offset(&e) <= len as u64, "prefix {len}: {e}");
                assert!(
                    e.to_string().contains(&format!("byte {}", offset(&e))),
                    "{e}"
                );
            }
            // A prefix ending inside the initial checkpoint fails its restore.
            Err(TraceError::Checkpoint { .. }) => {}
            other => panic!("prefix of {len} bytes: {other:?}"),
        }
    }
}

#[test]
fn a_changed_version_or_magic_is_named() {
    let b = golden(Detail::Hashes);
    let mut v = b.clone();
    v[8] = 9;
    assert_eq!(
        Trace::parse(&v).unwrap_err(),
        TraceError::Version {
            offset: 8,
            found: 9,
            supported: trace::FORMAT_VERSION
        }
    );
    let mut m = b.clone();
    m[0] = b'X';
    let e = Trace::parse(&m).unwrap_err();
    assert!(matches!(e, TraceError::Corrupt { offset: 0, .. }), "{e}");
    assert!(e.to_string().contains("not a libgranular trace"), "{e}");
    let mut t = b.clone();
    t.push(0);
    let e = Trace::parse(&t).unwrap_err();
    assert!(
        matches!(e, TraceError::Corrupt { offset, .. } if offset == b.len() as u64),
        "{e}"
    );
}

#[test]
fn every_flipped_bit_is_refused() {
    let b = golden(Detail::Collisions);
    for i in 0..b.len() {
        let mut c = b.clone();
        c[i] ^= 1 << (i % 8);
        let e = Trace::parse(&c).expect_err("a flipped bit is caught");
        assert!(offset(&e) <= b.len() as u64, "{e}");
    }
}

/// Rewrites a block's checksum after an edit.
fn reseal(bytes: &mut [u8], block: usize) {
    let len = u32::from_le_bytes(bytes[block + 1..block + 5].try_into().unwrap()) as usize;
    let end = block + 5 + len;
    let sum = format::checksum(&bytes[block..end]);
    bytes[end..end + 8].copy_from_slice(&sum.to_le_bytes());
}

#[test]
fn a_tampered_hash_with_good_checksums_is_a_divergence_at_that_hash() {
    let b = golden(Detail::Hashes);
    let t = Trace::parse(&b).unwrap();
    // The third trace hash: its 8 bytes follow the record's head.
    let (off, at) = t
        .records()
        .map(|r| r.unwrap())
        .filter_map(|(o, r)| matches!(r, trace::Record::Hash { .. }).then_some((o, r.at())))
        .nth(2)
        .unwrap();
    let mut c = b.clone();
    // The record's head is a varint; the hash's 8 bytes follow it.
    let head = c[off..].iter().position(|&x| x & 0x80 == 0).unwrap() + 1;
    c[off + head] ^= 0x10;
    // The block that holds the record: walk the framing from the header's end.
    let hlen = u32::from_le_bytes(c[12..16].try_into().unwrap()) as usize;
    let mut blk = 16 + hlen + 8;
    loop {
        let len = u32::from_le_bytes(c[blk + 1..blk + 5].try_into().unwrap()) as usize;
        if off < blk + 5 + len {
            break;
        }
        blk += 5 + len + 8;
    }
    assert!(Trace::parse(&c).is_err(), "the checksum catches the edit");
    reseal(&mut c, blk);
    let tampered = Trace::parse(&c).unwrap();
    let d = trace::verify(&tampered)
        .unwrap()
        .divergence
        .expect("the tampered hash differs");
    assert_eq!(
        (d.event, d.last_agreeing, d.exact, d.field),
        (at, at - 100, false, Field::TraceHash),
        "{d}"
    );
    assert!(d.to_string().contains("last agreeing: after event"), "{d}");
}

/// A small deterministic generator (xorshift64*), as in the checkpoint fuzzer.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Truncations, byte changes, splices of two traces, trailing bytes and random
/// strings: the reader never panics and accepts nothing but an intact trace.
#[test]
fn the_reader_is_fuzzed() {
    let traces = [
        golden(Detail::Hashes),
        golden(Detail::Collisions),
        golden(Detail::Events),
    ];
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for round in 0..3000 {
        let a = &traces[rng.below(3)];
        let mut c = a.clone();
        match round % 5 {
            0 => c.truncate(rng.below(a.len())),
            1 => {
                for _ in 0..1 + rng.below(4) {
                    let i = rng.below(c.len());
                    c[i] = rng.next() as u8;
                }
            }
            2 => {
                let b = &traces[rng.below(3)];
                let (i, j) = (rng.below(a.len()), rng.below(b.len()));
                c.truncate(i);
                c.extend_from_slice(&b[j..]);
            }
            3 => c.extend((0..1 + rng.below(16)).map(|_| rng.next() as u8)),
            _ => c = (0..rng.below(400)).map(|_| rng.next() as u8).collect(),
        }
        match Trace::parse(&c) {
            Ok(t) => {
                // Only an unchanged trace (or a splice that rebuilt one) is accepted.
                assert!(
                    traces.contains(&c),
                    "round {round}: accepted a changed trace"
                );
                assert_eq!(trace::verify(&t).unwrap().divergence, None);
            }
            Err(e) => assert!(offset(&e) <= c.len() as u64, "round {round}: {e}"),
        }
    }
}
