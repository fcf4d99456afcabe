//! Reserved for the observables and cluster metrics of `crate::observe` (being
//! written alongside the ABI).
//!
//! When they land, expose each metric here with the conventions of this ABI:
//! `gr_observe_<metric>(const GrSimulation *sim, <parameters by value>, double *out)`
//! for scalars, and the `(double *buf, size_t len, size_t *written)` size-query
//! convention of `gr_positions` (see `guard::output`) for histograms and
//! per-disk or per-cluster arrays; wrap each body in `guard::with_sim`, map their
//! errors to `GR_ERR_INVALID_ARGUMENT` (or a new status appended to `status.rs`),
//! regenerate `include/granular.h`, and add the wrappers to `bindings/`.
