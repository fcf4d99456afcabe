//! Reading the committed C header in tests (tests/abi_header.rs and the C ABI crate's
//! own tests).

/// The value of `#define NAME value` in a header, if it is defined.
pub fn define(header: &str, name: &str) -> Option<String> {
    header.lines().find_map(|l| {
        let mut w = l.split_whitespace();
        (w.next() == Some("#define") && w.next() == Some(name))
            .then(|| w.next().unwrap_or("").to_string())
    })
}
