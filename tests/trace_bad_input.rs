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

/// The trace's parts, to forge from: its header, initial checkpoint and records.
fn parts(b: &[u8]) -> (trace::Header, Vec<u8>, Vec<trace::Record<'_>>) {
    let t = Trace::parse(b).unwrap();
    let recs = t.records().map(|r| r.unwrap().1).collect();
    (t.header().clone(), t.initial_checkpoint().to_vec(), recs)
}

/// The trace rebuilt from edited parts (every checksum good).
fn forge(b: &[u8], edit: impl FnOnce(&mut trace::Header, &mut Vec<trace::Record<'_>>)) -> Vec<u8> {
    let (mut h, initial, mut recs) = parts(b);
    edit(&mut h, &mut recs);
    format::write_trace(&h, &initial, &recs).unwrap()
}

/// The offset of the first record matching `f`.
fn offset_of(b: &[u8], f: impl Fn(&trace::Record<'_>) -> bool) -> u64 {
    let t = Trace::parse(b).unwrap();
    let found = t.records().map(|r| r.unwrap()).find(|(_, r)| f(r));
    found.unwrap().0 as u64
}

#[test]
fn the_writer_gives_back_a_recorded_trace() {
    for d in [Detail::Hashes, Detail::Collisions, Detail::Events] {
        let b = golden(d);
        assert_eq!(forge(&b, |_, _| {}), b, "{d:?}");
    }
}

#[test]
fn a_forged_end_claim_is_refused_before_anything_is_replayed() {
    let b = golden(Detail::Hashes);
    let t = Trace::parse(&b).unwrap();
    assert!(t.provable_events() >= t.events());
    let c = forge(&b, |_, recs| {
        if let Some(trace::Record::End { at, .. }) = recs.last_mut() {
            *at = 1 << 40;
        }
    });
    let forged = Trace::parse(&c).unwrap();
    let end = offset_of(&c, |r| matches!(r, trace::Record::End { .. }));
    let e = trace::verify(&forged).expect_err("a claim the records cannot account for");
    assert!(
        matches!(e, TraceError::Unproven { offset, claimed, .. } if offset == end && claimed == 1 << 40),
        "{e}"
    );
    assert!(
        e.to_string().contains("trace hashes every 100 events"),
        "{e}"
    );
    assert!(trace::diff(&t, &forged).is_err());
    // An explicit limit below the claim refuses too; one above the true length
    // replays the true trace.
    let limit = |n| trace::VerifyOptions {
        max_events: Some(n),
        ..Default::default()
    };
    let e = trace::verify_with_options(&forged, &limit(1_000_000)).unwrap_err();
    assert!(e.to_string().contains("limit given is 1000000"), "{e}");
    let short = limit(t.events() - 1);
    assert!(trace::verify_with_options(&t, &short).is_err());
    let r = trace::verify_with_options(&t, &limit(t.events())).unwrap();
    assert_eq!(r.divergence, None);
}

#[test]
fn a_trace_without_hashes_needs_an_explicit_limit_past_its_last_record() {
    let scene = Scene::lattice(100, 0.25).seed(4).thermalise(1.0);
    let sim = Simulation::new(&scene).unwrap();
    let o = Options {
        detail: Detail::Hashes,
        hash_every: 0,
        checkpoint_every: 0,
    };
    let mut rec = Recorder::new(sim, o, "bare", Vec::new()).unwrap();
    let _ = rec.advance_collisions(300).unwrap();
    let b = rec.finish().unwrap().1;
    let t = Trace::parse(&b).unwrap();
    assert_eq!(t.provable_events(), 0);
    let e = trace::verify(&t).unwrap_err();
    assert!(e.to_string().contains("no hashes or checkpoints"), "{e}");
    let o = trace::VerifyOptions {
        max_events: Some(t.events()),
        ..Default::default()
    };
    assert_eq!(trace::verify_with_options(&t, &o).unwrap().divergence, None);
}

/// Each refused by verify and by diff (either way round), naming the record.
fn refused_at(good: &[u8], bad: &[u8], offset: u64, what: &str) {
    let (g, t) = (Trace::parse(good).unwrap(), Trace::parse(bad).unwrap());
    let e = trace::verify(&t).expect_err(what);
    assert!(
        offset_matches(&e, offset),
        "{what}: {e} (expected byte {offset})"
    );
    assert!(
        e.to_string().contains(&format!("byte {offset}")),
        "{what}: {e}"
    );
    for r in [trace::diff(&g, &t), trace::diff(&t, &g)] {
        let e = r.expect_err(what);
        assert!(offset_matches(&e, offset), "{what}: diff: {e}");
    }
}

fn offset_matches(e: &TraceError, o: u64) -> bool {
    matches!(e, TraceError::Corrupt { offset, .. } | TraceError::Checkpoint { offset, .. }
        | TraceError::Law { offset, .. } if *offset == o)
}

#[test]
fn every_checkpoint_inside_a_trace_is_restored_and_checked() {
    let b = golden(Detail::Hashes);
    let (_, initial, _) = parts(&b);
    let is_cp = |r: &trace::Record<'_>| matches!(r, trace::Record::Checkpoint { .. });
    let at = offset_of(&b, is_cp);
    let (_, _, recs) = parts(&b);
    let cp = recs
        .iter()
        .find_map(|r| match r {
            trace::Record::Checkpoint { bytes, .. } => Some(bytes.to_vec()),
            _ => None,
        })
        .unwrap();
    let mut broken = cp.clone();
    let mid = broken.len() / 2;
    broken[mid] ^= 0x40;
    let with = |bytes: &[u8], claim: Option<u64>| {
        forge(&b, |_, recs| {
            for r in recs.iter_mut() {
                if let trace::Record::Checkpoint {
                    bytes: x,
                    state_hash,
                    ..
                } = r
                {
                    // Only the first checkpoint.
                    *x = leak(bytes);
                    if let Some(h) = claim {
                        *state_hash = h;
                    }
                    break;
                }
            }
        })
    };
    let other = Simulation::restore(&initial).unwrap().state_hash();
    refused_at(&b, &with(&broken, None), at, "its own checksum broken");
    refused_at(&b, &with(&[], None), at, "an empty checkpoint");
    refused_at(&b, &with(&initial, None), at, "another state's checkpoint");
    // Another state's checkpoint whose record claims that state's hash.
    refused_at(
        &b,
        &with(&initial, Some(other)),
        at,
        "another state, its hash",
    );
    let e = trace::verify(&Trace::parse(&with(&initial, Some(other))).unwrap()).unwrap_err();
    assert!(
        e.to_string().contains("holds the state after event 0"),
        "{e}"
    );
}

/// The forged records borrow bytes that outlive the test.
fn leak(b: &[u8]) -> &'static [u8] {
    Box::leak(b.to_vec().into_boxed_slice())
}

/// A law record inserted after the `k`th record.
fn with_law(b: &[u8], k: usize, restitution: Restitution, tc: f64) -> Vec<u8> {
    forge(b, |_, recs| {
        let at = recs[k].at();
        recs.insert(
            k + 1,
            trace::Record::Law {
                at,
                restitution,
                tc,
            },
        );
    })
}

#[test]
fn diff_refuses_the_law_changes_verify_refuses() {
    let b = golden(Detail::Hashes);
    let laws = [
        (Restitution::MomentumExchange(f64::NAN), 0.0, "r = NaN"),
        (Restitution::MomentumExchange(2.0), 0.0, "r = 2"),
        (
            Restitution::Threshold {
                r: 0.5,
                v0: f64::NEG_INFINITY,
            },
            0.0,
            "v0 = -inf",
        ),
        (Restitution::MomentumExchange(0.8), f64::NAN, "tc = NaN"),
    ];
    for (law, tc, what) in laws {
        let c = with_law(&b, 3, law, tc);
        let at = offset_of(&c, |r| matches!(r, trace::Record::Law { .. }));
        refused_at(&b, &c, at, what);
    }
}

#[test]
fn diff_finds_what_verify_finds() {
    let b = golden(Detail::Hashes);
    let g = Trace::parse(&b).unwrap();
    // An extra valid law change after the 4th record: the recorded hashes do not
    // show it, verify's replay makes it.
    let c = with_law(&b, 3, Restitution::MomentumExchange(0.5), 0.0);
    let t = Trace::parse(&c).unwrap();
    let (_, _, recs) = parts(&c);
    let law_at = recs
        .iter()
        .find(|r| matches!(r, trace::Record::Law { .. }))
        .unwrap()
        .at();
    assert!(trace::verify(&t).unwrap().divergence.is_some());
    let d = trace::diff(&g, &t)
        .unwrap()
        .divergence
        .expect("an extra law change");
    assert_eq!(
        (d.event, d.last_agreeing, d.field),
        (law_at + 1, law_at, Field::Law),
        "{d}"
    );
    assert_eq!((d.expected.value, d.actual.value), (0.9, 0.5), "{d}");
    // The header's detail made "every collision" in a trace that records none.
    let c = forge(&b, |h, _| h.detail = Detail::Collisions);
    let t = Trace::parse(&c).unwrap();
    let end = offset_of(&c, |r| matches!(r, trace::Record::End { .. }));
    refused_at(&b, &c, end, "a changed detail");
    assert!(trace::verify(&t)
        .unwrap_err()
        .to_string()
        .contains("records 0"));
    // A nudge of a disk that does not exist.
    let c = forge(&b, |_, recs| {
        let at = recs[2].at();
        recs.insert(
            3,
            trace::Record::Nudge {
                at,
                disk: 1 << 62,
                component: 0,
                ulps: 1,
            },
        );
    });
    let at = offset_of(&c, |r| matches!(r, trace::Record::Nudge { .. }));
    refused_at(&b, &c, at, "a nudge for disk 2^62");
}

#[test]
fn a_cut_names_where_the_file_ends() {
    let scene = Scene::lattice(2000, 0.25).seed(4).thermalise(1.0);
    let sim = Simulation::new(&scene).unwrap();
    let o = Options {
        detail: Detail::Collisions,
        hash_every: 100,
        checkpoint_every: 0,
    };
    let mut rec = Recorder::new(sim, o, "big", Vec::new()).unwrap();
    let _ = rec.advance_collisions(20_000).unwrap();
    let b = rec.finish().unwrap().1;
    assert!(b.len() > 300_000, "{}", b.len());
    let e = Trace::parse(&b[..100_000]).unwrap_err();
    assert!(
        matches!(
            e,
            TraceError::Truncated {
                offset: 100_000,
                ..
            }
        ),
        "{e}"
    );
    let m = e.to_string();
    assert!(
        m.starts_with(
            "truncated at byte 100000: the file ends inside the header, which starts at byte 16"
        ),
        "{m}"
    );
    // Inside the records: the block, and the last event before it.
    let cut = b.len() - 40_000;
    let e = Trace::parse(&b[..cut]).unwrap_err();
    let m = e.to_string();
    assert!(
        m.starts_with(&format!(
            "truncated at byte {cut}: the file ends inside the block at byte"
        )),
        "{m}"
    );
    assert!(m.contains("(after event "), "{m}");
}

#[test]
fn an_empty_log_is_an_error() {
    use granular::trace::foreign;
    for text in ["", "\n\n", "# t i j\n# nothing logged\n"] {
        let e = foreign::parse_log(text, 10).expect_err("an empty log");
        assert!(e.to_string().contains("no collisions"), "{text:?}: {e}");
    }
    assert_eq!(foreign::parse_log("0.5 1 2\n", 10).unwrap().len(), 1);
}

#[test]
fn diff_names_every_field_of_the_stored_scenes_that_differs() {
    let b = golden(Detail::Hashes);
    let scene = |r: &str| {
        format!("[system]\nn = 100\n\n[restitution]\nmodel = \"momentum_exchange\"\nr = {r}\n")
    };
    let a = forge(&b, |h, _| h.scene = scene("0.8"));
    let c = forge(&b, |h, _| {
        h.scene = scene("0.80000001") + "[run]\ncollisions = 5\n"
    });
    let (ta, tc) = (Trace::parse(&a).unwrap(), Trace::parse(&c).unwrap());
    let r = trace::diff(&ta, &tc).unwrap();
    assert!(
        r.notes
            .contains(&"scene restitution.r: 0.8 -> 0.80000001".to_string()),
        "{:?}",
        r.notes
    );
    assert!(
        r.notes
            .contains(&"scene run.collisions: (absent) -> 5".to_string()),
        "{:?}",
        r.notes
    );
    assert_eq!(r.notes.len(), 2, "{:?}", r.notes);
}
