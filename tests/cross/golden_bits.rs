//! The golden bits of one build, printed: the four state hashes of
//! examples/golden_hash.rs (`hash NAME HASH`), then the fingerprint of each scene of
//! tests/golden.rs (`== NAME`, then the snapshot's lines). tests/cross_arch.rs builds
//! this program with other compilers and for other architectures, runs it (under
//! qemu for AArch64) and compares every line with tests/snapshots and with its own
//! x86-64 build.
//!
//! The scenes and the fingerprint are tests/golden.rs's own
//! (tests/common/golden_scenes.rs).

use granular::Simulation;
use std::fmt::Write;

#[path = "../common/golden_scenes.rs"]
mod golden_scenes;
pub use golden_scenes::{fingerprint, golden_scenes};

#[path = "../../examples/golden_hash.rs"]
mod golden_hash;

/// examples/golden_hash.rs's lines, each prefixed `hash`.
pub fn golden_hash_lines() -> Vec<String> {
    golden_hash::golden_scenes()
        .into_iter()
        .map(|(name, scene, k)| {
            let mut s = Simulation::new(&scene).expect("valid scene");
            assert_eq!(s.advance_collisions(k), granular::Outcome::Reached);
            format!("hash {name} {:016x}", s.state_hash())
        })
        .collect()
}

/// Everything, as the program prints it.
pub fn report() -> String {
    let mut out = String::new();
    for line in golden_hash_lines() {
        writeln!(out, "{line}").unwrap();
    }
    for (name, scene) in golden_scenes() {
        writeln!(out, "== {name}").unwrap();
        out.push_str(&fingerprint(&scene));
    }
    out
}

#[allow(dead_code)]
fn main() {
    print!("{}", report());
}
