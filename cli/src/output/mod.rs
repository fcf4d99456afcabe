//! Data files: CSV tables and extended-XYZ configurations.

pub mod csv;
pub mod tables;
pub mod xyz;
