//! Unit tests of the boundary machinery (the ABI itself is tested from outside in
//! tests/abi_*.rs).

use super::error::Report;
use super::guard::{guard, with_sim_mut};
use super::simulation::{into_handle, GrSimulation};
use super::*;
use crate::{Scene, Simulation};

fn message() -> String {
    let mut buf = vec![0 as std::ffi::c_char; 1024];
    let mut w = 0usize;
    // SAFETY: a 1024-byte buffer and a valid `written`.
    let st = unsafe { gr_last_error_message(buf.as_mut_ptr(), buf.len(), &mut w) };
    assert_eq!(st, GR_OK);
    // SAFETY: the call wrote a NUL-terminated string.
    unsafe { std::ffi::CStr::from_ptr(buf.as_ptr()) }
        .to_string_lossy()
        .into_owned()
}

#[test]
fn a_panic_becomes_an_internal_error_with_a_message() {
    let st = guard(|| -> Result<(), Report> { panic!("boom {}", 42) });
    assert_eq!(st, GR_ERR_INTERNAL);
    assert!(message().contains("boom 42"), "{}", message());
    assert_eq!(guard(|| Ok(())), GR_OK);
    assert_eq!(message(), "");
}

#[test]
fn a_panic_on_a_handle_poisons_it() {
    let sim = Simulation::new(&Scene::lattice(16, 0.2).seed(1)).unwrap();
    let h = into_handle(GrSimulation::new(sim));
    // SAFETY: `h` is a live handle.
    let st = unsafe { with_sim_mut(h, |_| panic!("inside")) };
    assert_eq!(st, GR_ERR_INTERNAL);
    let mut n = 0usize;
    // SAFETY: `h` is live (poisoned); `n` is writable.
    assert_eq!(unsafe { gr_n(h, &mut n) }, GR_ERR_INTERNAL);
    assert!(message().contains("poisoned"));
    // SAFETY: `h` is live and released once.
    assert_eq!(unsafe { gr_simulation_destroy(h) }, GR_OK);
}
