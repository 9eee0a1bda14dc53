//! 3-D TINs as text: Wavefront OBJ and ASCII PLY.

use std::io::{self, Write};

use super::filled_z;
use crate::run::Tin;
use crate::terrain::Terrain;

/// Wavefront OBJ: every input point as `v x y z`, then the added points, then
/// `f a b c` (1-based).
pub fn obj(w: &mut dyn Write, t: &Terrain, tin: &Tin) -> io::Result<()> {
    let z = filled_z(t, tin);
    let pts = tin.points(t);
    writeln!(
        w,
        "# islets TIN of {}: {} vertices ({} added where constraints cross), {} triangles",
        t.name,
        pts.len(),
        tin.steiner.len(),
        tin.triangles.len()
    )?;
    for (p, z) in pts.iter().zip(&z) {
        writeln!(w, "v {} {} {}", p[0], p[1], z)?;
    }
    for tri in &tin.triangles {
        writeln!(w, "f {} {} {}", tri[0] + 1, tri[1] + 1, tri[2] + 1)?;
    }
    Ok(())
}

/// ASCII PLY: vertices `x y z` (the input points, then the added points), faces with
/// their region id and depth.
pub fn ply(w: &mut dyn Write, t: &Terrain, tin: &Tin) -> io::Result<()> {
    let z = filled_z(t, tin);
    let pts = tin.points(t);
    writeln!(w, "ply\nformat ascii 1.0\ncomment islets TIN of {}", t.name)?;
    if !tin.steiner.is_empty() {
        writeln!(
            w,
            "comment vertices {} to {} were added where constraints cross",
            t.points.len(),
            pts.len() - 1
        )?;
    }
    writeln!(
        w,
        "element vertex {}\nproperty double x\nproperty double y\nproperty double z",
        pts.len()
    )?;
    writeln!(
        w,
        "element face {}\nproperty list uchar uint vertex_indices\nproperty uint region\nproperty uint depth\nend_header",
        tin.triangles.len()
    )?;
    for (p, z) in pts.iter().zip(&z) {
        writeln!(w, "{} {} {}", p[0], p[1], z)?;
    }
    for (i, tri) in tin.triangles.iter().enumerate() {
        let r = tin.regions.get(i).copied().unwrap_or(0);
        let d = tin.depths.get(i).copied().unwrap_or(0);
        writeln!(w, "3 {} {} {} {r} {d}", tri[0], tri[1], tri[2])?;
    }
    Ok(())
}
