//! Library and ABI versions.

use super::error::Report;
use super::guard::guard;
use super::status::GR_ERR_ABI_MISMATCH;
use std::ffi::c_char;

/// Major version of libgranular (the crate version in Cargo.toml).
pub const GR_VERSION_MAJOR: u32 = 0;
/// Minor version of libgranular.
pub const GR_VERSION_MINOR: u32 = 2;
/// Patch version of libgranular.
pub const GR_VERSION_PATCH: u32 = 0;
/// Version of the C ABI this header describes. It changes only on an incompatible
/// change (a function's signature or meaning, a constant's value); additions do not
/// change it. A host checks it at start-up with `gr_check_abi(GR_ABI_VERSION)`.
pub const GR_ABI_VERSION: u32 = 1;

const fn parse_u32(s: &str) -> u32 {
    let b = s.as_bytes();
    let mut i = 0;
    let mut v = 0u32;
    while i < b.len() {
        v = v * 10 + (b[i] - b'0') as u32;
        i += 1;
    }
    v
}

// The header's version macros cannot drift from Cargo.toml: this fails to compile.
const _: () = assert!(
    GR_VERSION_MAJOR == parse_u32(env!("CARGO_PKG_VERSION_MAJOR"))
        && GR_VERSION_MINOR == parse_u32(env!("CARGO_PKG_VERSION_MINOR"))
        && GR_VERSION_PATCH == parse_u32(env!("CARGO_PKG_VERSION_PATCH")),
    "update GR_VERSION_* in capi/src/version.rs (and regenerate include/granular.h)"
);

static VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");

/// The library's version as a static NUL-terminated string, e.g. "0.2.0" (owned by
/// the library; never NULL). Cannot fail.
#[no_mangle]
pub extern "C" fn gr_version() -> *const c_char {
    VERSION.as_ptr().cast()
}

/// The ABI version the library provides (`GR_ABI_VERSION` of the header it was built
/// with). Cannot fail.
#[no_mangle]
pub extern "C" fn gr_abi_version() -> u32 {
    GR_ABI_VERSION
}

/// Checks that the library provides the ABI the host was compiled against; call it
/// as `gr_check_abi(GR_ABI_VERSION)`.
///
/// Returns `GR_OK`, or `GR_ERR_ABI_MISMATCH` (with a message naming both versions)
/// when the host's header and the linked library disagree.
#[no_mangle]
pub extern "C" fn gr_check_abi(expected: u32) -> i32 {
    guard(|| {
        if expected == GR_ABI_VERSION {
            Ok(())
        } else {
            Err(Report::new(
                GR_ERR_ABI_MISMATCH,
                format!(
                    "ABI mismatch: the host was compiled against libgranular ABI version \
                     {expected}, but the linked library (version {}) provides ABI version \
                     {GR_ABI_VERSION}",
                    env!("CARGO_PKG_VERSION")
                ),
            ))
        }
    })
}
