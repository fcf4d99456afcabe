//! The library versions whose trajectories changed deliberately, each with its
//! reason as CHANGELOG.md gives it. A trace recorded by an older version than an
//! entry diverges from this build by design: [`verify`](super::verify) and
//! [`diff`](super::diff) then name the entry instead of reporting an unexplained
//! divergence.
//!
//! This is the one table of such changes; a release that moves bits on purpose adds
//! its entry here in the commit that re-accepts the goldens.

use alloc::vec::Vec;

/// A deliberate change of trajectories.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Change {
    /// The first library version with the new trajectories (`major.minor.patch`).
    pub version: &'static str,
    /// The runs it moves, in words (`"every scene"`, `"scenes with the TC model"`).
    pub affects: &'static str,
    /// Why, as CHANGELOG.md says.
    pub reason: &'static str,
}

/// Every deliberate change since traces were first written. Empty: 0.2.0, this
/// version, is the first that writes traces, and no version has moved the bits of
/// a trace's run since.
pub const CHANGES: &[Change] = &[];

/// `major.minor.patch` as numbers (a pre-release or build suffix is ignored);
/// `None` for anything else.
pub fn parse_version(v: &str) -> Option<(u64, u64, u64)> {
    let core = v.trim().split(['-', '+']).next()?;
    let mut it = core.split('.');
    let mut num = || it.next()?.parse::<u64>().ok();
    let parsed = (num()?, num()?, num()?);
    it.next().is_none().then_some(parsed)
}

/// The entries of `table` that lie after `older` and at or before `newer`: the
/// deliberate changes a run of `older` and one of `newer` straddle. Nothing when
/// either version cannot be read.
pub fn between<'t>(older: &str, newer: &str, table: &'t [Change]) -> Vec<&'t Change> {
    let (Some(a), Some(b)) = (parse_version(older), parse_version(newer)) else {
        return Vec::new();
    };
    let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
    table
        .iter()
        .filter(|c| parse_version(c.version).is_some_and(|v| lo < v && v <= hi))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: &[Change] = &[
        Change {
            version: "0.2.1",
            affects: "a",
            reason: "x",
        },
        Change {
            version: "0.3.0",
            affects: "b",
            reason: "y",
        },
    ];

    #[test]
    fn versions_between_two_libraries() {
        assert_eq!(parse_version("0.2.0"), Some((0, 2, 0)));
        assert_eq!(parse_version("1.10.3-rc.1"), Some((1, 10, 3)));
        assert_eq!(parse_version("1.2"), None);
        assert_eq!(parse_version("1.2.3.4"), None);
        let v = |a, b| {
            between(a, b, T)
                .iter()
                .map(|c| c.version)
                .collect::<Vec<_>>()
        };
        assert_eq!(v("0.2.0", "0.2.0"), Vec::<&str>::new());
        assert_eq!(v("0.2.0", "0.2.1"), ["0.2.1"]);
        assert_eq!(v("0.2.1", "0.2.0"), ["0.2.1"]);
        assert_eq!(v("0.2.1", "0.3.0"), ["0.3.0"]);
        assert_eq!(v("0.1.0", "0.4.0"), ["0.2.1", "0.3.0"]);
        assert_eq!(v("garbage", "0.4.0"), Vec::<&str>::new());
    }
}
