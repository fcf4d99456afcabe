//! The `granular` program as a library: scene files, the study, its analyses and
//! outputs, and the figure renderer (also used by `examples/knobs.rs`).

pub mod analysis;
pub mod animation;
pub mod binned;
pub mod boundary;
pub mod colour;
pub mod folder;
pub mod memory;
pub mod output;
pub mod paper;
pub mod picture;
pub mod plan;
pub mod plot;
pub mod profiles;
pub mod progress;
pub mod results;
pub mod sampling;
pub mod scene_file;
pub mod signal;
pub mod study;
pub mod table;
pub mod trace_cmd;
