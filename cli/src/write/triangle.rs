//! Triangle's `.ele` and `.node`.

use std::io::{self, Write};

use super::filled_z;
use crate::run::Tin;
use crate::terrain::Terrain;

/// Writes Triangle's `.ele`: `ntri 3 nattr`, then `i a b c [region]`, numbered in the
/// input's own base with the input's vertex numbers.
pub fn ele(w: &mut dyn Write, t: &Terrain, tin: &Tin, regions: bool) -> io::Result<()> {
    writeln!(w, "{} 3 {}", tin.triangles.len(), u8::from(regions))?;
    for (i, tri) in tin.triangles.iter().enumerate() {
        let n = t.base + i as i64;
        let [a, b, c] = tri.map(|v| t.id(v));
        if regions {
            writeln!(
                w,
                "{n} {a} {b} {c} {}",
                tin.regions.get(i).copied().unwrap_or(0)
            )?;
        } else {
            writeln!(w, "{n} {a} {b} {c}")?;
        }
    }
    Ok(())
}

/// Writes Triangle's `.node`: every input point with its own number, then the points
/// the core added where constraints cross, numbered on after the input's (as Triangle
/// numbers the vertices it inserts); z as the attribute when the input has z (an added
/// point's z is interpolated along the constraint it lies on, see [`filled_z`]).
pub fn node(w: &mut dyn Write, t: &Terrain, tin: &Tin) -> io::Result<()> {
    let z = filled_z(t, tin);
    let pts = tin.points(t);
    writeln!(w, "{} 2 {} 0", pts.len(), u8::from(t.has_z))?;
    for (i, p) in pts.iter().enumerate() {
        let id = t.id(i as u32);
        if t.has_z {
            writeln!(w, "{id} {} {} {}", p[0], p[1], z[i])?;
        } else {
            writeln!(w, "{id} {} {}", p[0], p[1])?;
        }
    }
    Ok(())
}
