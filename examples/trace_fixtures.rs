//! Writes the trace fixtures of `tests/fixtures/traces/` (see
//! `tests/common/trace_fixtures.rs`): `cargo run --release --example trace_fixtures
//! [DIR]`. The fixtures committed were written by libgranular 0.2.0; this build must
//! write the same bytes, which `tests/trace_fixtures.rs` checks.

#[path = "../tests/common/trace_fixtures.rs"]
mod trace_fixtures;

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "tests/fixtures/traces".to_string());
    let dir = std::path::Path::new(&dir);
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("{}: {e}", dir.display());
        std::process::exit(2);
    }
    let mut total = 0;
    for f in trace_fixtures::fixtures() {
        let bytes = trace_fixtures::record(&f);
        let path = dir.join(f.name);
        if let Err(e) = std::fs::write(&path, &bytes) {
            eprintln!("{}: {e}", path.display());
            std::process::exit(2);
        }
        total += bytes.len();
        println!("{:>8} bytes  {}", bytes.len(), path.display());
    }
    println!("{total:>8} bytes in all");
}
