//! GeoJSON: one polygon feature per triangle.

use std::io::{self, Write};

use super::filled_z;
use crate::run::Tin;
use crate::terrain::Terrain;

/// A JSON number (non-finite values become `null`).
fn jnum(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        "null".into()
    }
}

/// GeoJSON: with the CRS as GeoJSON 2008's named `crs` member when its EPSG code is
/// known (GDAL, QGIS and geopandas read it; a CRS known only by its WKT goes to a `.prj`
/// beside the file instead); one Polygon feature per triangle (3-D positions when the input has z), with
/// properties `region`, `depth` and the three vertex numbers (an added point is numbered
/// after the input's, as in the `.node`).
pub fn geojson(w: &mut dyn Write, t: &Terrain, tin: &Tin) -> io::Result<()> {
    let z = filled_z(t, tin);
    let pts = tin.points(t);
    let pos = |v: u32| {
        let p = pts[v as usize];
        if t.has_z {
            format!("[{},{},{}]", jnum(p[0]), jnum(p[1]), jnum(z[v as usize]))
        } else {
            format!("[{},{}]", jnum(p[0]), jnum(p[1]))
        }
    };
    match t.crs.as_ref().and_then(|c| c.urn()) {
        Some(urn) => writeln!(
            w,
            "{{\"type\":\"FeatureCollection\",\"crs\":{{\"type\":\"name\",\"properties\":{{\"name\":\"{urn}\"}}}},\"features\":["
        )?,
        None => writeln!(w, "{{\"type\":\"FeatureCollection\",\"features\":[")?,
    }
    for (i, tri) in tin.triangles.iter().enumerate() {
        let r = tin.regions.get(i).copied().unwrap_or(0);
        let d = tin.depths.get(i).copied().unwrap_or(0);
        let sep = if i + 1 < tin.triangles.len() { "," } else { "" };
        writeln!(
            w,
            "{{\"type\":\"Feature\",\"properties\":{{\"triangle\":{},\"region\":{r},\"depth\":{d},\"vertices\":[{},{},{}]}},\
             \"geometry\":{{\"type\":\"Polygon\",\"coordinates\":[[{},{},{},{}]]}}}}{sep}",
            t.base + i as i64,
            t.id(tri[0]),
            t.id(tri[1]),
            t.id(tri[2]),
            pos(tri[0]),
            pos(tri[1]),
            pos(tri[2]),
            pos(tri[0]),
        )?;
    }
    writeln!(w, "]}}")
}
