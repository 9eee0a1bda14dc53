//! LandXML 1.2 output: one TIN surface, streamed element by element (nothing of the
//! document is held in memory, so a surface of any size writes in constant memory beyond
//! the mesh itself).
//!
//! The document, in the schema's order (docs/formats.md, "LandXML in and out"):
//! `Units` (metric metres, or feet when the CRS says so), `CoordinateSystem` (when the
//! input has a CRS), `Application`, then `Surfaces/Surface` with `SourceData` (the rings
//! as `Boundaries/Boundary`, the breaklines as `Breaklines/Breakline`, each a
//! `PntList3D`) and `Definition surfType="TIN"`: `Pnts/P` (every vertex, id = index + 1,
//! the added points after the input's) and `Faces/F` (three ids, counter-clockwise seen
//! from above; `i="1"` on an islet face kept by --keep-islets).
//!
//! Coordinates are written "northing easting elevation", that is `y x z`, each as the
//! shortest decimal that reads back to the same double (Rust's `Display`, which never
//! uses an exponent), so reading the file back gives the same points bit for bit.

mod boundary;
mod header;

use std::io::{self, Write};
use std::path::Path;

use quick_xml::escape::escape;

use super::{filled_z, Settings};
use crate::run::Tin;
use crate::terrain::Terrain;

pub use boundary::{boundary_types, BndType};
pub use header::{civil_date_time, linear_unit, LinearUnit};

/// The namespace of LandXML 1.2.
pub const NAMESPACE: &str = "http://www.landxml.org/schema/LandXML-1.2";

/// Writes the mesh as a LandXML 1.2 document with one TIN surface.
pub fn write(w: &mut dyn Write, t: &Terrain, tin: &Tin, s: &Settings) -> io::Result<()> {
    let z = Heights::of(t, tin);
    writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
    header::root(w)?;
    header::units(w, t)?;
    header::coordinate_system(w, t)?;
    header::application(w)?;
    writeln!(w, "  <Surfaces>")?;
    writeln!(w, r#"    <Surface name="{}">"#, escape(surface_name(t)))?;
    source_data(w, t, tin, &z)?;
    definition(w, t, tin, &z, s)?;
    writeln!(w, "    </Surface>")?;
    writeln!(w, "  </Surfaces>")?;
    writeln!(w, "</LandXML>")
}

/// The surface's name: the input file's name without its extension.
fn surface_name(t: &Terrain) -> String {
    Path::new(&t.name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "islets".to_string())
}

/// z of every vertex, without a copy when the file gives every one (the common case):
/// only when some are missing does [`filled_z`] fill them in from the mesh.
enum Heights<'a> {
    /// No z in the input: elevation 0 everywhere.
    Zero,
    /// The input's z, then the added points' (none missing).
    Given(&'a Terrain, &'a Tin),
    /// Filled in by [`filled_z`].
    Filled(Vec<f64>),
}

impl<'a> Heights<'a> {
    fn of(t: &'a Terrain, tin: &'a Tin) -> Self {
        if !t.has_z {
            Heights::Zero
        } else if t.z.iter().any(|z| z.is_nan()) || tin.steiner.iter().any(|s| s.z.is_nan()) {
            Heights::Filled(filled_z(t, tin))
        } else {
            Heights::Given(t, tin)
        }
    }

    /// z of vertex `i` (input points first, then the added points).
    fn get(&self, i: usize) -> f64 {
        match self {
            Heights::Zero => 0.0,
            Heights::Given(t, tin) => match t.z.get(i) {
                Some(&z) => z,
                None => tin.steiner.get(i - t.z.len()).map_or(0.0, |s| s.z),
            },
            Heights::Filled(z) => z.get(i).copied().unwrap_or(0.0),
        }
    }
}

/// `(x, y)` of vertex `i` (input points first, then the added points).
fn xy(t: &Terrain, tin: &Tin, i: usize) -> [f64; 2] {
    match t.points.get(i) {
        Some(&p) => p,
        None => tin
            .steiner
            .get(i - t.points.len())
            .map_or([0.0; 2], |s| s.point),
    }
}

/// Writes vertex `i` as `northing easting elevation`.
fn neh(w: &mut dyn Write, t: &Terrain, tin: &Tin, z: &Heights, i: usize) -> io::Result<()> {
    let [x, y] = xy(t, tin, i);
    write!(w, "{y} {x} {}", z.get(i))
}

/// `SourceData`: the rings as boundaries and the breaklines, each a `PntList3D` (a ring
/// repeats its first point at the end, closing it). Left out when there are neither.
fn source_data(w: &mut dyn Write, t: &Terrain, tin: &Tin, z: &Heights) -> io::Result<()> {
    if t.rings.is_empty() && t.breaklines.is_empty() {
        return Ok(());
    }
    writeln!(w, "      <SourceData>")?;
    if !t.rings.is_empty() {
        writeln!(w, "        <Boundaries>")?;
        for (k, (ring, ty)) in t.rings.iter().zip(boundary_types(t, tin)).enumerate() {
            writeln!(
                w,
                r#"          <Boundary name="ring {}" bndType="{}" edgeTrim="true">"#,
                k + 1,
                ty.name()
            )?;
            point_list(w, t, tin, z, ring.iter().chain(ring.first()))?;
            writeln!(w, "          </Boundary>")?;
        }
        writeln!(w, "        </Boundaries>")?;
    }
    if !t.breaklines.is_empty() {
        writeln!(w, "        <Breaklines>")?;
        for (k, line) in t.breaklines.iter().enumerate() {
            writeln!(
                w,
                r#"          <Breakline name="breakline {}" brkType="standard">"#,
                k + 1
            )?;
            point_list(w, t, tin, z, line.iter())?;
            writeln!(w, "          </Breakline>")?;
        }
        writeln!(w, "        </Breaklines>")?;
    }
    writeln!(w, "      </SourceData>")
}

/// One `PntList3D` of the vertices `v`.
fn point_list<'v>(
    w: &mut dyn Write,
    t: &Terrain,
    tin: &Tin,
    z: &Heights,
    v: impl Iterator<Item = &'v u32>,
) -> io::Result<()> {
    write!(w, "            <PntList3D>")?;
    for (k, &i) in v.enumerate() {
        if k > 0 {
            w.write_all(b" ")?;
        }
        neh(w, t, tin, z, i as usize)?;
    }
    writeln!(w, "</PntList3D>")
}

/// `Definition`: every vertex as a `P` (id = index + 1), then every triangle as an `F`.
fn definition(
    w: &mut dyn Write,
    t: &Terrain,
    tin: &Tin,
    z: &Heights,
    s: &Settings,
) -> io::Result<()> {
    writeln!(w, r#"      <Definition surfType="TIN">"#)?;
    writeln!(w, "        <Pnts>")?;
    for i in 0..t.points.len() + tin.steiner.len() {
        write!(w, r#"          <P id="{}">"#, i + 1)?;
        neh(w, t, tin, z, i)?;
        writeln!(w, "</P>")?;
    }
    writeln!(w, "        </Pnts>")?;
    writeln!(w, "        <Faces>")?;
    for (i, [a, b, c]) in tin.triangles.iter().enumerate() {
        let invisible = s.keep_islets && tin.is_islet(i);
        let attr = if invisible { r#" i="1""# } else { "" };
        writeln!(w, "          <F{attr}>{} {} {}</F>", a + 1, b + 1, c + 1)?;
    }
    writeln!(w, "        </Faces>")?;
    writeln!(w, "      </Definition>")
}
