//! Output formats, chosen by extension or `--to`.

use std::io::{self, Write};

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

/// Writes Triangle's `.node`: every input point with its own number, z as the attribute.
pub fn node(w: &mut dyn Write, t: &Terrain) -> io::Result<()> {
    writeln!(w, "{} 2 {} 0", t.points.len(), u8::from(t.has_z))?;
    for (i, p) in t.points.iter().enumerate() {
        let id = t.id(i as u32);
        if t.has_z {
            writeln!(w, "{id} {} {} {}", p[0], p[1], t.z[i])?;
        } else {
            writeln!(w, "{id} {} {}", p[0], p[1])?;
        }
    }
    Ok(())
}

/// An output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutFormat {
    /// Triangle `.ele` (triangles by the input's vertex numbers).
    Ele,
    /// Triangle `.node` (the input's points, z as attribute).
    Node,
}

impl OutFormat {
    /// The format an extension names.
    pub fn from_path(path: &str) -> Option<OutFormat> {
        let ext = std::path::Path::new(path)
            .extension()?
            .to_str()?
            .to_ascii_lowercase();
        Some(match ext.as_str() {
            "ele" => OutFormat::Ele,
            "node" => OutFormat::Node,
            _ => return None,
        })
    }
}

/// Writes the mesh in `format`.
pub fn write(
    w: &mut dyn Write,
    format: OutFormat,
    t: &Terrain,
    tin: &Tin,
    options: &islets::Options,
) -> io::Result<()> {
    match format {
        OutFormat::Ele => ele(w, t, tin, options.keep_islets),
        OutFormat::Node => node(w, t),
    }
}
