//! Configurations in extended XYZ (read by OVITO, ASE, VMD and others): the 2D box
//! as a 3D cell with a thin z side of one diameter and pbc="T T F" (F along a
//! walled axis), every disk at z = 0 with its radius and velocity. A sheared box
//! also records its Lees-Edwards rate and offset (the image one box up sits
//! `shear_offset` further along x), which XYZ readers do not know about.

use crate::boundary::Boundary;
use crate::output::atomic::AtomicFile;
use crate::output::csv::float;
use granular::observe::sim::Snapshot;
use std::io::Write;
use std::path::Path;

pub fn write(
    path: &Path,
    snap: &Snapshot,
    boundary: &Boundary,
    collisions: u64,
    tau: f64,
) -> Result<(), String> {
    let name = path.display().to_string();
    let err = |e: std::io::Error| format!("{name}: {e}");
    let mut out = AtomicFile::create(path)?;
    let [lx, ly] = snap.box_size;
    let lz = snap.diameters.iter().copied().fold(0.0, f64::max);
    let pbc = |axis| if boundary.periodic(axis) { "T" } else { "F" };
    let shear = if boundary.shear_rate != 0.0 {
        format!(
            " shear_rate={} shear_offset={}",
            float(boundary.shear_rate),
            float(boundary.shear_offset)
        )
    } else {
        String::new()
    };
    writeln!(out, "{}", snap.positions.len()).map_err(err)?;
    writeln!(
        out,
        "Lattice=\"{} 0 0 0 {} 0 0 0 {}\" Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3 pbc=\"{} {} F\" Time={} N_col={} tau={}{shear}",
        float(lx),
        float(ly),
        float(lz),
        pbc(0),
        pbc(1),
        float(snap.sample.time),
        collisions,
        float(tau)
    )
    .map_err(err)?;
    for (i, p) in snap.positions.iter().enumerate() {
        let v = snap.velocities[i];
        writeln!(
            out,
            "D {} {} 0 {} {} {} 0",
            float(p[0]),
            float(p[1]),
            float(0.5 * snap.diameters[i]),
            float(v[0]),
            float(v[1])
        )
        .map_err(err)?;
    }
    out.commit()
}
