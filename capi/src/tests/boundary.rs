//! The boundary machinery: panics caught and turned into statuses, poisoned handles.

use super::support::message;
use crate::error::Report;
use crate::guard::{guard, with_sim_mut};
use crate::simulation::{into_handle, GrSimulation};
use crate::*;
use granular_core::{Scene, Simulation};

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
