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

/// z of every vertex for the 3-D outputs, the added points after the input's: the
/// file's z where given, and for an added point the core's ([`islets::Steiner::z`],
/// interpolated along the constraint it lies on); a vertex without z takes the mean z of
/// its mesh neighbours that have one (repeated until nothing changes, so unknown z
/// spread inwards from known ones); 0 where nothing is known (or when the input has no
/// z at all).
pub fn filled_z(t: &Terrain, tin: &Tin) -> Vec<f64> {
    if !t.has_z {
        return vec![0.0; t.points.len() + tin.steiner.len()];
    }
    let mut z = t.z.clone();
    z.extend(tin.steiner.iter().map(|s| s.z));
    let unknown: Vec<usize> = (0..z.len()).filter(|&i| z[i].is_nan()).collect();
    if !unknown.is_empty() {
        let mut nbrs: Vec<Vec<u32>> = vec![Vec::new(); z.len()];
        for tri in &tin.triangles {
            for k in 0..3 {
                let (a, b) = (tri[k] as usize, tri[(k + 1) % 3]);
                nbrs[a].push(b);
                nbrs[b as usize].push(a as u32);
            }
        }
        let mut todo = unknown.clone();
        while !todo.is_empty() {
            let mut next = Vec::new();
            let mut fixed = Vec::new();
            for &i in &todo {
                let known: Vec<f64> = nbrs[i]
                    .iter()
                    .map(|&j| z[j as usize])
                    .filter(|v| !v.is_nan())
                    .collect();
                if known.is_empty() {
                    next.push(i);
                } else {
                    fixed.push((i, known.iter().sum::<f64>() / known.len() as f64));
                }
            }
            if fixed.is_empty() {
                break;
            }
            for (i, v) in fixed {
                z[i] = v;
            }
            todo = next;
        }
    }
    z.iter()
        .map(|v| if v.is_nan() { 0.0 } else { *v })
        .collect()
}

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

/// A JSON number (non-finite values become `null`).
fn jnum(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        "null".into()
    }
}

/// GeoJSON: one Polygon feature per triangle (3-D positions when the input has z), with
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
    writeln!(w, "{{\"type\":\"FeatureCollection\",\"features\":[")?;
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

/// An SVG picture: the domain's rings filled as water below, the triangles (land by
/// height when there is z, islets shaded blue), the constraint edges, the points (the
/// points added where constraints cross as `class="steiner"` circles, in red).
pub fn svg(w: &mut dyn Write, t: &Terrain, tin: &Tin) -> io::Result<()> {
    let pts = tin.points(t);
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in pts.iter().filter(|p| p[0].is_finite() && p[1].is_finite()) {
        x0 = x0.min(p[0]);
        y0 = y0.min(p[1]);
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1]);
    }
    if x0 > x1 {
        (x0, y0, x1, y1) = (0.0, 0.0, 1.0, 1.0);
    }
    let size = 1000.0;
    let span = (x1 - x0).max(y1 - y0).max(f64::MIN_POSITIVE);
    let s = size / span;
    let (wpx, hpx) = (
        ((x1 - x0) * s).max(1.0) + 20.0,
        ((y1 - y0) * s).max(1.0) + 20.0,
    );
    let xy = |v: u32| {
        let p = pts[v as usize];
        (10.0 + (p[0] - x0) * s, 10.0 + (y1 - p[1]) * s)
    };
    let z = filled_z(t, tin);
    let (zmin, zmax) = z
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    writeln!(
        w,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{wpx:.0}\" height=\"{hpx:.0}\" viewBox=\"0 0 {wpx:.1} {hpx:.1}\">"
    )?;
    writeln!(
        w,
        "<title>islets: {} ({} triangles)</title>",
        xml(&t.name),
        tin.triangles.len()
    )?;
    writeln!(
        w,
        "<rect id=\"background\" width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>"
    )?;
    // Water: every ring's inside, below the land triangles.
    write!(
        w,
        "<path id=\"water\" fill=\"#a6cee3\" stroke=\"none\" d=\""
    )?;
    for r in &t.rings {
        for (i, &v) in r.iter().enumerate() {
            let (x, y) = xy(v);
            write!(w, "{}{x:.2} {y:.2}", if i == 0 { "M" } else { "L" })?;
        }
        write!(w, "Z")?;
    }
    writeln!(w, "\"/>")?;
    writeln!(
        w,
        "<g id=\"triangles\" stroke=\"#33691e\" stroke-width=\"0.3\" stroke-linejoin=\"round\">"
    )?;
    for (i, tri) in tin.triangles.iter().enumerate() {
        let islet = tin.is_islet(i);
        let fill = if islet {
            "#1f78b4".to_string()
        } else if t.has_z && zmax > zmin {
            let m = (z[tri[0] as usize] + z[tri[1] as usize] + z[tri[2] as usize]) / 3.0;
            ramp((m - zmin) / (zmax - zmin))
        } else {
            "#b2df8a".to_string()
        };
        let [a, b, c] = tri.map(xy);
        writeln!(
            w,
            "<polygon class=\"{}\" fill=\"{fill}\" points=\"{:.2},{:.2} {:.2},{:.2} {:.2},{:.2}\"/>",
            if islet { "islet" } else { "land" },
            a.0, a.1, b.0, b.1, c.0, c.1
        )?;
    }
    writeln!(w, "</g>")?;
    writeln!(
        w,
        "<g id=\"constraints\" fill=\"none\" stroke-width=\"1.2\">"
    )?;
    for r in &t.rings {
        write!(w, "<polygon class=\"ring\" stroke=\"#08306b\" points=\"")?;
        for &v in r {
            let (x, y) = xy(v);
            write!(w, "{x:.2},{y:.2} ")?;
        }
        writeln!(w, "\"/>")?;
    }
    for b in &t.breaklines {
        write!(
            w,
            "<polyline class=\"breakline\" stroke=\"#e31a1c\" points=\""
        )?;
        for &v in b {
            let (x, y) = xy(v);
            write!(w, "{x:.2},{y:.2} ")?;
        }
        writeln!(w, "\"/>")?;
    }
    writeln!(w, "</g>")?;
    if t.points.len() <= 20_000 {
        writeln!(w, "<g id=\"points\" fill=\"#000000\">")?;
        for v in 0..t.points.len() as u32 {
            let (x, y) = xy(v);
            if x.is_finite() && y.is_finite() {
                writeln!(w, "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"0.8\"/>")?;
            }
        }
        writeln!(w, "</g>")?;
    }
    if !tin.steiner.is_empty() && tin.steiner.len() <= 20_000 {
        writeln!(w, "<g id=\"added-points\" fill=\"#e31a1c\">")?;
        for v in t.points.len()..pts.len() {
            let (x, y) = xy(v as u32);
            writeln!(
                w,
                "<circle class=\"steiner\" cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"1.2\"/>"
            )?;
        }
        writeln!(w, "</g>")?;
    }
    writeln!(w, "</svg>")
}

/// Escapes text for XML.
fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A hypsometric colour for `f` in 0..=1 (green lowland to brown and white peaks).
fn ramp(f: f64) -> String {
    let stops = [
        (0.0, [26, 150, 65]),
        (0.4, [166, 217, 106]),
        (0.7, [253, 174, 97]),
        (0.9, [166, 97, 26]),
        (1.0, [245, 245, 245]),
    ];
    let f = f.clamp(0.0, 1.0);
    let mut c = stops[stops.len() - 1].1;
    for w in stops.windows(2) {
        let ((a, ca), (b, cb)) = (w[0], w[1]);
        if f <= b {
            let u = if b > a { (f - a) / (b - a) } else { 0.0 };
            c = [0, 1, 2]
                .map(|i| (ca[i] as f64 + u * (cb[i] as f64 - ca[i] as f64)).round() as i32);
            break;
        }
    }
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// An output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutFormat {
    /// Triangle `.ele` (triangles by the input's vertex numbers; region attribute with
    /// --keep-islets).
    Ele,
    /// Triangle `.node` (the input's points with their numbers, then the added points;
    /// z as attribute).
    Node,
    /// Wavefront OBJ, a 3-D TIN.
    Obj,
    /// ASCII PLY, a 3-D TIN with region and depth per face.
    Ply,
    /// GeoJSON, one polygon per triangle with region and depth.
    Geojson,
    /// SVG picture.
    Svg,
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
            "obj" => OutFormat::Obj,
            "ply" => OutFormat::Ply,
            "geojson" | "json" => OutFormat::Geojson,
            "svg" => OutFormat::Svg,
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
        OutFormat::Node => node(w, t, tin),
        OutFormat::Obj => obj(w, t, tin),
        OutFormat::Ply => ply(w, t, tin),
        OutFormat::Geojson => geojson(w, t, tin),
        OutFormat::Svg => svg(w, t, tin),
    }
}
