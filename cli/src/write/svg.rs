//! An SVG picture of the mesh.

use std::io::{self, Write};

use super::filled_z;
use crate::run::Tin;
use crate::terrain::Terrain;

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
