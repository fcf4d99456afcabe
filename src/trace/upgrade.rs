//! Rewriting a trace of any format version this library reads in the format it
//! writes, keeping its records, and therefore its verdict, unchanged.

use super::format::{self, Record};
use super::{Report, Trace, TraceError, VerifyOptions, FORMAT_VERSION};
use alloc::format;
use alloc::vec::Vec;

/// A trace rewritten by [`upgrade`].
#[derive(Clone, Debug)]
pub struct Upgrade {
    /// The trace in format [`FORMAT_VERSION`].
    pub bytes: Vec<u8>,
    /// The format version it was read in.
    pub from: u32,
    /// Its verdict with this build, the same for the old bytes and the new.
    pub verdict: Report,
}

/// Rewrites `trace` in the current format ([`FORMAT_VERSION`]): its header, its
/// initial state and checkpoints (checkpoints keep their own bytes: the checkpoint
/// reader reads every checkpoint version a trace ever held) and every record, in
/// order. The rewrite is read back and must hold the same header, initial state
/// and records; a trace already in the current format must come back byte for
/// byte. Both are then verified with this build within `options`, and must give
/// the same verdict (agreement, or the same divergence), which is returned.
pub fn upgrade(trace: &Trace<'_>, options: &VerifyOptions) -> Result<Upgrade, TraceError> {
    let old: Vec<Record<'_>> = trace
        .records()
        .map(|r| r.map(|(_, rec)| rec))
        .collect::<Result<_, _>>()?;
    let bytes = format::write_trace(trace.header(), trace.initial_checkpoint(), &old)?;
    let from = trace.format_version();
    let mismatch = |what: &str| {
        TraceError::Unsupported(format!(
            "the upgrade of this format {from} trace to format {FORMAT_VERSION} would change \
             {what}: refused (the trace is left as it is)"
        ))
    };
    if from == FORMAT_VERSION && bytes != trace.bytes() {
        return Err(mismatch(
            "its bytes, although it is in the current format (the writer no longer frames its \
             records as the recorder did)",
        ));
    }
    let verdict = check(trace, &bytes, &old, options, &mismatch)?;
    Ok(Upgrade {
        bytes,
        from,
        verdict,
    })
}

/// Reads the rewrite back and compares it with the original, then both verdicts.
fn check(
    trace: &Trace<'_>,
    bytes: &[u8],
    old: &[Record<'_>],
    options: &VerifyOptions,
    mismatch: &dyn Fn(&str) -> TraceError,
) -> Result<Report, TraceError> {
    let new = Trace::parse(bytes)?;
    if new.header() != trace.header() {
        return Err(mismatch("its header"));
    }
    if new.initial_checkpoint() != trace.initial_checkpoint() {
        return Err(mismatch("its initial state"));
    }
    let mut records = new.records();
    for (k, r) in old.iter().enumerate() {
        match records.next() {
            Some(Ok((_, x))) if x == *r => {}
            Some(Err(e)) => return Err(e),
            _ => return Err(mismatch(&format!("its record {}", k + 1))),
        }
    }
    if records.next().is_some() {
        return Err(mismatch("its number of records"));
    }
    let options = VerifyOptions {
        from: None,
        ..*options
    };
    let before = super::verify_with_options(trace, &options)?;
    let after = super::verify_with_options(&new, &options)?;
    // Compared as written out: unknown values are NaN, which `==` never equals.
    if alloc::format!("{before:?}") != alloc::format!("{after:?}") {
        return Err(mismatch("its verdict"));
    }
    Ok(after)
}
