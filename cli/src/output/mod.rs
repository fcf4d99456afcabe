//! Data files: CSV tables and extended-XYZ configurations, and the atomic writer
//! every output file goes through.

pub mod atomic;
pub mod csv;
pub mod tables;
pub mod xyz;
