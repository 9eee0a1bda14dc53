//! GeoJSON and WKT: polygon rings (exterior and interiors) become rings, line strings
//! breaklines, points survey points; a third coordinate is z. Vertices are taken in
//! document order and equal `(x, y)` are one point. A repeated closing point is dropped.
//!
//! Each ring is oriented by its role, whatever its orientation in the file (as RFC 7946
//! and OGC want it): a polygon's exterior counter-clockwise, its interiors (holes)
//! clockwise, so that `--fill winding` unites overlapping polygons and keeps their holes.
//! A ring's orientation is its turn at its lexicographically smallest vertex (exact), the
//! rule the core uses; a reversed ring keeps its first vertex.

use std::collections::HashMap;
use std::str::FromStr;

use geojson::{GeoJson, Geometry, GeometryValue};

use islets::predicates::{lex_less, orient, Orientation};

use crate::crs::Crs;
use crate::error::{CliError, Result};
use crate::terrain::{key, Origin, Terrain};

/// Collects geometry into a [`Terrain`], sharing equal coordinates.
struct Builder {
    t: Terrain,
    at: HashMap<(u64, u64), u32>,
}

impl Builder {
    fn new(name: &str) -> Self {
        Builder {
            t: Terrain::new(name, 0),
            at: HashMap::new(),
        }
    }

    fn vertex(&mut self, c: &[f64], line: usize, what: &str) -> Result<u32> {
        if c.len() < 2 {
            return Err(self.err(
                line,
                format!("{what} has a position with {} coordinates", c.len()),
            ));
        }
        let p = [c[0], c[1]];
        let z = c.get(2).copied();
        if let Some(&i) = self.at.get(&key(p)) {
            if self.t.z[i as usize].is_nan() {
                if let Some(z) = z {
                    self.t.z[i as usize] = z;
                    self.t.has_z = true;
                }
            }
            return Ok(i);
        }
        let i = self.t.push_point(p, z, line);
        self.at.insert(key(p), i);
        Ok(i)
    }

    fn err(&self, line: usize, msg: impl std::fmt::Display) -> CliError {
        if line > 0 {
            CliError::at(&self.t.name, line, msg)
        } else {
            CliError::file(&self.t.name, msg)
        }
    }

    /// A polygon ring; `exterior` says which way it must turn (counter-clockwise for an
    /// exterior, clockwise for a hole).
    fn ring(
        &mut self,
        coords: &[Vec<f64>],
        line: usize,
        label: String,
        exterior: bool,
    ) -> Result<()> {
        let mut v = Vec::with_capacity(coords.len());
        for c in coords {
            v.push(self.vertex(c, line, &label)?);
        }
        if v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        orient_ring(&mut v, &self.t.points, exterior);
        self.t.rings.push(v);
        self.t.ring_origin.push(Origin {
            label,
            edges: Vec::new(),
            line,
        });
        Ok(())
    }

    fn line(&mut self, coords: &[Vec<f64>], line: usize, label: String) -> Result<()> {
        let mut v = Vec::with_capacity(coords.len());
        for c in coords {
            v.push(self.vertex(c, line, &label)?);
        }
        self.t.breaklines.push(v);
        self.t.breakline_origin.push(Origin {
            label,
            edges: Vec::new(),
            line,
        });
        Ok(())
    }
}

/// The turn of ring `v` at its lexicographically smallest vertex (its first occurrence,
/// with the nearest different vertices on either side); when that turn is flat (a spike),
/// the sign of the shoelace area. `None` for a ring with no turn at all.
pub fn ring_orientation(v: &[u32], points: &[[f64; 2]]) -> Option<Orientation> {
    let p = |k: usize| points[v[k % v.len()] as usize];
    let lo = (0..v.len()).min_by(|&a, &b| {
        if lex_less(p(a), p(b)) {
            std::cmp::Ordering::Less
        } else if lex_less(p(b), p(a)) {
            std::cmp::Ordering::Greater
        } else {
            a.cmp(&b)
        }
    })?;
    let m = v.len();
    let next = (1..m).map(|d| p(lo + d)).find(|&q| q != p(lo))?;
    let prev = (1..m).map(|d| p(lo + m - d)).find(|&q| q != p(lo))?;
    match orient(prev, p(lo), next) {
        Orientation::Collinear => {
            let area: f64 = (0..m)
                .map(|k| {
                    let (a, b) = (p(k), p(k + 1));
                    (a[0] - b[0]) * (a[1] + b[1])
                })
                .sum();
            if area > 0.0 {
                Some(Orientation::Ccw)
            } else if area < 0.0 {
                Some(Orientation::Cw)
            } else {
                None
            }
        }
        o => Some(o),
    }
}

/// Reverses ring `v` (keeping its first vertex) unless it already turns the way its role
/// asks: counter-clockwise for an exterior, clockwise for a hole.
pub fn orient_ring(v: &mut [u32], points: &[[f64; 2]], exterior: bool) {
    let want = if exterior {
        Orientation::Ccw
    } else {
        Orientation::Cw
    };
    match ring_orientation(v, points) {
        Some(o) if o != want && v.len() > 2 => v[1..].reverse(),
        _ => {}
    }
}

fn geojson_geometry(b: &mut Builder, g: &Geometry, what: &str) -> Result<()> {
    let s = |v: &Vec<geojson::Position>| -> Vec<Vec<f64>> {
        v.iter().map(|p| p.as_slice().to_vec()).collect()
    };
    match &g.value {
        GeometryValue::Point { coordinates } => {
            b.vertex(coordinates.as_slice(), 0, what)?;
        }
        GeometryValue::MultiPoint { coordinates } => {
            for c in coordinates {
                b.vertex(c.as_slice(), 0, what)?;
            }
        }
        GeometryValue::LineString { coordinates } => {
            b.line(&s(coordinates), 0, format!("{what} (line string)"))?
        }
        GeometryValue::MultiLineString { coordinates } => {
            for (i, l) in coordinates.iter().enumerate() {
                b.line(&s(l), 0, format!("{what} line string {i}"))?;
            }
        }
        GeometryValue::Polygon { coordinates } => {
            for (r, ring) in coordinates.iter().enumerate() {
                b.ring(&s(ring), 0, format!("{what} ring {r}"), r == 0)?;
            }
        }
        GeometryValue::MultiPolygon { coordinates } => {
            for (p, poly) in coordinates.iter().enumerate() {
                for (r, ring) in poly.iter().enumerate() {
                    b.ring(&s(ring), 0, format!("{what} polygon {p} ring {r}"), r == 0)?;
                }
            }
        }
        GeometryValue::GeometryCollection { geometries } => {
            for (i, g) in geometries.iter().enumerate() {
                geojson_geometry(b, g, &format!("{what} geometry {i}"))?;
            }
        }
    }
    Ok(())
}

/// Reads GeoJSON (a geometry, a feature or a feature collection).
pub fn read_geojson(name: &str, text: &str) -> Result<Terrain> {
    // serde_json first, for the line of a syntax error.
    let value = serde_json::from_str::<serde_json::Value>(text)
        .map_err(|e| CliError::at(name, e.line().max(1), format!("invalid JSON: {e}")))?;
    let crs = geojson_crs(name, &value)?;
    let gj = text
        .parse::<GeoJson>()
        .map_err(|e| CliError::file(name, format!("invalid GeoJSON: {e}")))?;
    let mut b = Builder::new(name);
    match &gj {
        GeoJson::Geometry(g) => geojson_geometry(&mut b, g, "geometry")?,
        GeoJson::Feature(f) => {
            if let Some(g) = &f.geometry {
                geojson_geometry(&mut b, g, "feature 0")?;
            }
        }
        GeoJson::FeatureCollection(fc) => {
            for (i, f) in fc.features.iter().enumerate() {
                if let Some(g) = &f.geometry {
                    geojson_geometry(&mut b, g, &format!("feature {i}"))?;
                }
            }
        }
    }
    b.t.crs = crs;
    Ok(b.t)
}

/// The CRS of GeoJSON's top-level `crs` member (GeoJSON 2008, which RFC 7946 dropped but
/// GDAL and QGIS still read and write): `{"type": "name", "properties": {"name":
/// "urn:ogc:def:crs:EPSG::25832"}}`. `None` when there is no member (RFC 7946 files say
/// WGS 84 by that, but many carry projected coordinates without saying so, so no CRS is
/// assumed); an error for a member that names no EPSG code.
fn geojson_crs(name: &str, value: &serde_json::Value) -> Result<Option<Crs>> {
    let Some(member) = value.get("crs") else {
        return Ok(None);
    };
    if member.is_null() {
        return Ok(None);
    }
    let named = member
        .get("properties")
        .and_then(|p| p.get("name"))
        .and_then(|n| n.as_str());
    match (member.get("type").and_then(|t| t.as_str()), named) {
        (Some("name"), Some(n)) => Crs::from_name(n).map(Some).ok_or_else(|| {
            CliError::file(
                name,
                format!(
                    "crs: {n:?} names no EPSG code (give e.g. \"urn:ogc:def:crs:EPSG::25832\")"
                ),
            )
        }),
        _ => Err(CliError::file(
            name,
            "crs: only a named CRS is read ({\"type\": \"name\", \"properties\": {\"name\": \"urn:ogc:def:crs:EPSG::25832\"}})",
        )),
    }
}

fn wkt_coord(c: &wkt::types::Coord<f64>) -> Vec<f64> {
    match c.z {
        Some(z) => vec![c.x, c.y, z],
        None => vec![c.x, c.y],
    }
}

fn wkt_geometry(b: &mut Builder, g: &wkt::Wkt<f64>, line: usize, what: &str) -> Result<()> {
    use wkt::Wkt;
    let coords = |l: &wkt::types::LineString<f64>| -> Vec<Vec<f64>> {
        l.coords().iter().map(wkt_coord).collect()
    };
    match g {
        Wkt::Point(p) => {
            if let Some(c) = p.coord() {
                b.vertex(&wkt_coord(c), line, what)?;
            }
        }
        Wkt::MultiPoint(m) => {
            for p in m.points() {
                if let Some(c) = p.coord() {
                    b.vertex(&wkt_coord(c), line, what)?;
                }
            }
        }
        Wkt::LineString(l) => b.line(&coords(l), line, format!("{what} (LINESTRING)"))?,
        Wkt::MultiLineString(m) => {
            for (i, l) in m.line_strings().iter().enumerate() {
                b.line(&coords(l), line, format!("{what} line string {i}"))?;
            }
        }
        Wkt::Polygon(p) => {
            for (r, ring) in p.rings().iter().enumerate() {
                b.ring(&coords(ring), line, format!("{what} ring {r}"), r == 0)?;
            }
        }
        Wkt::MultiPolygon(m) => {
            for (i, p) in m.polygons().iter().enumerate() {
                for (r, ring) in p.rings().iter().enumerate() {
                    b.ring(
                        &coords(ring),
                        line,
                        format!("{what} polygon {i} ring {r}"),
                        r == 0,
                    )?;
                }
            }
        }
        Wkt::GeometryCollection(c) => {
            for (i, g) in c.geometries().iter().enumerate() {
                wkt_geometry(b, g, line, &format!("{what} geometry {i}"))?;
            }
        }
    }
    Ok(())
}

/// Reads WKT: one or more geometries, each possibly over several lines.
pub fn read_wkt(name: &str, text: &str) -> Result<Terrain> {
    let mut b = Builder::new(name);
    let mut stmt = String::new();
    let (mut depth, mut start, mut opened) = (0i64, 0usize, false);
    let mut n = 0;
    for (i, line) in text.lines().enumerate() {
        let l = line.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        if stmt.is_empty() {
            start = i + 1;
        }
        stmt.push_str(l);
        stmt.push(' ');
        for ch in l.chars() {
            match ch {
                '(' => {
                    depth += 1;
                    opened = true;
                }
                ')' => depth -= 1,
                _ => {}
            }
        }
        let empty = l.to_ascii_uppercase().ends_with("EMPTY");
        if depth < 0 {
            return Err(CliError::at(name, i + 1, "unbalanced `)`"));
        }
        if depth == 0 && (opened || empty) {
            let s = stmt.trim().trim_end_matches(';');
            let g = wkt::Wkt::<f64>::from_str(s)
                .map_err(|e| CliError::at(name, start, format!("invalid WKT: {e}")))?;
            wkt_geometry(&mut b, &g, start, &format!("geometry {n} (line {start})"))?;
            n += 1;
            stmt.clear();
            opened = false;
        }
    }
    if !stmt.trim().is_empty() {
        return Err(CliError::at(
            name,
            start,
            "unfinished WKT geometry (missing `)`)",
        ));
    }
    Ok(b.t)
}
