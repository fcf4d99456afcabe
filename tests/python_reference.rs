//! The Python package's pinned reference values (bindings/python/tests/
//! reference.json, which its tests compare with bit for bit) are what the Rust API
//! gives now: a change of the trajectories or of an observable shows here, in the
//! root test suite, not only in the Python one.

#[path = "../examples/python_reference.rs"]
mod python_reference;

#[test]
fn pinned_python_reference_is_the_rust_api_output() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/bindings/python/tests/reference.json"
    );
    let pinned: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("reference.json")).unwrap();
    assert!(
        pinned == python_reference::reference(),
        "{path} differs from `cargo run --release --example python_reference`'s output"
    );
}
