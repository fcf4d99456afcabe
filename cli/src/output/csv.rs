//! A minimal CSV writer with one deterministic number format: integers as
//! integers, floats as Rust's shortest round-trip `{:e}` (the same bits always give
//! the same text, and reading it back gives the same bits). No timestamps.

use super::atomic::AtomicFile;
use std::io::Write;
use std::path::Path;

/// One cell.
#[derive(Clone, Copy, Debug)]
pub enum Cell<'a> {
    Int(u64),
    Float(f64),
    Text(&'a str),
    /// Not defined here (e.g. a rate without a previous row).
    Empty,
}

impl From<u64> for Cell<'_> {
    fn from(v: u64) -> Self {
        Cell::Int(v)
    }
}
impl From<f64> for Cell<'_> {
    fn from(v: f64) -> Self {
        Cell::Float(v)
    }
}
impl<'a> From<&'a str> for Cell<'a> {
    fn from(v: &'a str) -> Self {
        Cell::Text(v)
    }
}
impl From<Option<f64>> for Cell<'_> {
    fn from(v: Option<f64>) -> Self {
        v.map_or(Cell::Empty, Cell::Float)
    }
}

/// Formats a float the one way this program writes floats to data files.
pub fn float(x: f64) -> String {
    format!("{x:e}")
}

pub struct Csv {
    out: AtomicFile,
    columns: usize,
    name: String,
}

impl Csv {
    /// Starts the file (under a temporary name until [`Csv::finish`]) and writes
    /// the header.
    pub fn create(path: &Path, header: &[&str]) -> Result<Csv, String> {
        let name = path.display().to_string();
        let mut csv = Csv {
            out: AtomicFile::create(path)?,
            columns: header.len(),
            name,
        };
        let line = header.join(",");
        writeln!(csv.out, "{line}").map_err(|e| format!("{}: {e}", csv.name))?;
        Ok(csv)
    }

    pub fn row(&mut self, cells: &[Cell]) -> Result<(), String> {
        assert_eq!(cells.len(), self.columns, "{}: row width", self.name);
        let mut line = String::new();
        for (k, c) in cells.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            match *c {
                Cell::Int(v) => line.push_str(&v.to_string()),
                Cell::Float(v) => line.push_str(&float(v)),
                Cell::Text(t) => line.push_str(t),
                Cell::Empty => {}
            }
        }
        writeln!(self.out, "{line}").map_err(|e| format!("{}: {e}", self.name))
    }

    /// Completes the file: it gets its real name.
    pub fn finish(self) -> Result<(), String> {
        self.out.commit()
    }
}
