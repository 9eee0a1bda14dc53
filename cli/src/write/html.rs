//! The 3-D HTML view: one self-contained page (no network) drawing the TIN with WebGL,
//! coloured by height, islets as water, rings and breaklines as lines.
//!
//! The page is `view/view.html` with `view/view.css` and the script put in (`view/lod.js`,
//! the coarse mesh drawn while a big view moves, then `view/view.js`), and the mesh
//! embedded as base64 in `<script type="application/octet-stream">` elements: float32
//! x, y, z per vertex relative to the middle of the bounding box, uint32
//! triangles (land, then water), uint32 segments (rings, then breaklines); little-endian.
//! A JSON element holds the name, counts, origin and ranges. Everything is streamed to
//! the writer. When the islet triangles were removed, the water is the mesh's closed
//! holes triangulated again ([`water`]).

mod base64;
mod mesh;
mod water;

use std::io::{self, Write};

use base64::Base64;
use mesh::{ViewMesh, Water};

use super::filled_z;
use crate::run::Tin;
use crate::terrain::Terrain;

const PAGE: &str = include_str!("view/view.html");
const STYLE: &str = include_str!("view/view.css");
const LOD_SCRIPT: &str = include_str!("view/lod.js");
const SCRIPT: &str = include_str!("view/view.js");

/// Writes the page for `tin` over `t`.
pub fn write(w: &mut dyn Write, t: &Terrain, tin: &Tin) -> io::Result<()> {
    let z = filled_z(t, tin);
    let mesh = ViewMesh::new(t, tin, &z);
    let mut rest = PAGE;
    while let Some((before, after)) = rest.split_once("@@") {
        w.write_all(before.as_bytes())?;
        let end = after
            .find("@@")
            .ok_or_else(|| io::Error::other("view.html: an unclosed @@ marker"))?;
        match &after[..end] {
            "TITLE" => w.write_all(html_text(&format!("islets: {}", t.name)).as_bytes())?,
            "STYLE" => w.write_all(STYLE.as_bytes())?,
            "SCRIPT" => {
                w.write_all(LOD_SCRIPT.as_bytes())?;
                w.write_all(SCRIPT.as_bytes())?
            }
            "META" => w.write_all(meta(t, tin, &mesh).as_bytes())?,
            "POSITIONS" => positions(w, &mesh)?,
            "TRIANGLES" => words(w, mesh.triangles.iter().flatten())?,
            "SEGMENTS" => words(w, mesh.segments.iter().flatten())?,
            other => {
                return Err(io::Error::other(format!(
                    "view.html: unknown marker @@{other}@@"
                )))
            }
        }
        rest = &after[end + 2..];
    }
    w.write_all(rest.as_bytes())
}

/// Text for an HTML element's content.
fn html_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The JSON the page reads first: what it shows, counts, origin and ranges. `<` is
/// escaped so that nothing in it can end the script element.
fn meta(t: &Terrain, tin: &Tin, mesh: &ViewMesh) -> String {
    let origin = mesh.origin();
    let local = |v: [f64; 3]| [0, 1, 2].map(|k| v[k] - origin[k]);
    let (water, note) = match &mesh.water {
        Water::None => ("none", String::new()),
        Water::Regions => ("regions", String::new()),
        Water::Filled => ("filled", String::new()),
        Water::Failed(e) => ("failed", format!("water not shown: {e}")),
    };
    let json = serde_json::json!({
        "name": t.name,
        "crs": t.crs.as_ref().map(|c| c.to_string()),
        "hasZ": t.has_z,
        "points": t.points.len(),
        "added": tin.steiner.len(),
        "rings": t.rings.len(),
        "breaklines": t.breaklines.len(),
        "vertices": mesh.vertices.len(),
        "landVertices": mesh.land_vertices,
        "triangles": mesh.triangles.len(),
        "landTriangles": mesh.land_triangles,
        "segments": mesh.segments.len(),
        "ringSegments": mesh.ring_segments,
        "water": water,
        "note": note,
        "origin": origin,
        "min": local(mesh.min),
        "max": local(mesh.max),
        "zMin": mesh.min[2],
        "zMax": mesh.max[2],
    });
    json.to_string().replace('<', "\\u003c")
}

/// x, y, z of every page vertex as float32, relative to the origin.
fn positions(w: &mut dyn Write, mesh: &ViewMesh) -> io::Result<()> {
    let o = mesh.origin();
    let mut b = Base64::new(w);
    for &v in &mesh.vertices {
        let p = mesh.xyz.get(v as usize).copied().unwrap_or([0.0; 3]);
        for k in 0..3 {
            let x = if p[k].is_finite() { p[k] - o[k] } else { 0.0 };
            b.write_all(&(x as f32).to_le_bytes())?;
        }
    }
    b.finish()
}

/// uint32 words, little-endian.
fn words<'a>(w: &mut dyn Write, list: impl Iterator<Item = &'a u32>) -> io::Result<()> {
    let mut b = Base64::new(w);
    for v in list {
        b.write_all(&v.to_le_bytes())?;
    }
    b.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formats::geo::read_wkt;
    use crate::run::{options, triangulate, Watch};

    /// A 4x4 square at z 0-3 with a 2x2 lake at z 1 in the middle.
    const SQUARE: &str = "POLYGON Z ((0 0 0, 4 0 1, 4 4 3, 0 4 2, 0 0 0), \
                          (1 1 1, 3 1 1, 3 3 1, 1 3 1, 1 1 1))";

    fn page(keep: bool) -> String {
        let t = read_wkt("square.wkt", SQUARE).unwrap();
        let tin = triangulate(&t, &options(false, false, keep), &Watch::new(false)).unwrap();
        let mut out = Vec::new();
        write(&mut out, &t, &tin).unwrap();
        String::from_utf8(out).unwrap()
    }

    fn element<'a>(page: &'a str, id: &str) -> &'a str {
        let open = format!("id=\"{id}\">");
        let start = page.find(&open).unwrap() + open.len();
        &page[start..start + page[start..].find("</script>").unwrap()]
    }

    fn decode(text: &str) -> Vec<u8> {
        let value = |c: u8| ALPHABET_INDEX.find(c as char).unwrap() as u32;
        let mut out = Vec::new();
        for g in text.as_bytes().chunks(4) {
            let n = g.iter().filter(|&&c| c != b'=').count();
            let v = g[..n]
                .iter()
                .enumerate()
                .fold(0, |v, (k, &c)| v | (value(c) << (18 - 6 * k)));
            out.extend((0..n - 1).map(|k| (v >> (16 - 8 * k)) as u8));
        }
        out
    }

    const ALPHABET_INDEX: &str = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

    fn check(keep: bool, water: &str) {
        let p = page(keep);
        assert!(!p.contains("@@"));
        assert!(!p.contains("http"), "the page names nothing on the network");
        let lod = p.find("const isletsLod").unwrap();
        assert!(
            lod < p.find("isletsLod.coarseMesh(").unwrap(),
            "lod.js comes first"
        );
        let meta: serde_json::Value = serde_json::from_str(element(&p, "meta")).unwrap();
        assert_eq!(meta["water"], water);
        assert_eq!(meta["landTriangles"], 8);
        assert_eq!(meta["triangles"], 10);
        // Land: the 8 points; water: the lake's 4 corners again.
        assert_eq!(meta["vertices"], 12);
        assert_eq!(meta["landVertices"], 8);
        assert_eq!(meta["ringSegments"], 8);
        assert_eq!(meta["origin"], serde_json::json!([2.0, 2.0, 1.5]));
        let pos: Vec<f32> = decode(element(&p, "positions"))
            .chunks(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        assert_eq!(pos.len(), 36);
        let tris: Vec<u32> = decode(element(&p, "triangles"))
            .chunks(4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        assert_eq!(tris.len(), 30);
        // Water triangles use water vertices only, and lie at the lake's z (1 - 1.5).
        for &v in &tris[24..] {
            assert!((8..12).contains(&v));
            assert_eq!(pos[3 * v as usize + 2], -0.5);
        }
        assert!(tris[..24].iter().all(|&v| v < 8));
        let area: f32 = tris
            .chunks(3)
            .map(|t| {
                let q = |k: usize| [pos[3 * t[k] as usize], pos[3 * t[k] as usize + 1]];
                let (a, b, c) = (q(0), q(1), q(2));
                ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2.0
            })
            .sum();
        assert_eq!(
            area, 16.0,
            "land and water cover the square once, counter-clockwise"
        );
    }

    #[test]
    fn removed_islets_come_back_as_water() {
        check(false, "filled");
    }

    #[test]
    fn kept_islets_are_the_water() {
        check(true, "regions");
    }

    #[test]
    fn the_name_cannot_end_the_script_or_the_title() {
        let t = read_wkt("</script><b>.wkt", SQUARE).unwrap();
        let tin = triangulate(&t, &options(false, false, false), &Watch::new(false)).unwrap();
        let mut out = Vec::new();
        write(&mut out, &t, &tin).unwrap();
        let p = String::from_utf8(out).unwrap();
        assert_eq!(p.matches("</script>").count(), 5);
        assert!(p.contains("<title>islets: &lt;/script&gt;&lt;b&gt;.wkt</title>"));
    }
}
