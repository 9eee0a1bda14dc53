//! Terrain tools on a TIN: linear interpolation of z at query points, and contour lines.

use std::collections::HashMap;

use crate::run::Tin;

/// A uniform grid over the triangles' bounding boxes, for point location.
pub struct Locator<'a> {
    pts: &'a [[f64; 2]],
    tris: &'a [[u32; 3]],
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<u32>>,
}

impl<'a> Locator<'a> {
    /// Indexes `tris` (by index into `pts`).
    pub fn new(pts: &'a [[f64; 2]], tris: &'a [[u32; 3]]) -> Self {
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for t in tris {
            for &v in t {
                let p = pts[v as usize];
                x0 = x0.min(p[0]);
                y0 = y0.min(p[1]);
                x1 = x1.max(p[0]);
                y1 = y1.max(p[1]);
            }
        }
        if tris.is_empty() {
            (x0, y0, x1, y1) = (0.0, 0.0, 1.0, 1.0);
        }
        let n = (tris.len().max(1) as f64).sqrt().ceil();
        let cell = ((x1 - x0).max(y1 - y0) / n).max(f64::MIN_POSITIVE);
        let nx = (((x1 - x0) / cell) as usize + 1).min(1 << 12);
        let ny = (((y1 - y0) / cell) as usize + 1).min(1 << 12);
        let mut l = Locator {
            pts,
            tris,
            x0,
            y0,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        };
        for (i, t) in tris.iter().enumerate() {
            let xs = t.map(|v| pts[v as usize][0]);
            let ys = t.map(|v| pts[v as usize][1]);
            let (cx0, cy0) = l.cell_of(
                xs.iter().cloned().fold(f64::MAX, f64::min),
                ys.iter().cloned().fold(f64::MAX, f64::min),
            );
            let (cx1, cy1) = l.cell_of(
                xs.iter().cloned().fold(f64::MIN, f64::max),
                ys.iter().cloned().fold(f64::MIN, f64::max),
            );
            for cy in cy0..=cy1 {
                for cx in cx0..=cx1 {
                    l.cells[cy * nx + cx].push(i as u32);
                }
            }
        }
        l
    }

    fn cell_of(&self, x: f64, y: f64) -> (usize, usize) {
        let cx = ((x - self.x0) / self.cell)
            .floor()
            .clamp(0.0, (self.nx - 1) as f64) as usize;
        let cy = ((y - self.y0) / self.cell)
            .floor()
            .clamp(0.0, (self.ny - 1) as f64) as usize;
        (cx, cy)
    }

    /// The triangle containing `q` (boundary included) and its barycentric weights.
    pub fn locate(&self, q: [f64; 2]) -> Option<(usize, [f64; 3])> {
        if !(q[0].is_finite() && q[1].is_finite()) {
            return None;
        }
        let (cx, cy) = self.cell_of(q[0], q[1]);
        let mut best: Option<(usize, [f64; 3], f64)> = None;
        for &i in &self.cells[cy * self.nx + cx] {
            let t = self.tris[i as usize];
            let [a, b, c] = t.map(|v| self.pts[v as usize]);
            let det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            if det == 0.0 {
                continue;
            }
            let l1 = ((b[0] - q[0]) * (c[1] - q[1]) - (b[1] - q[1]) * (c[0] - q[0])) / det;
            let l2 = ((c[0] - q[0]) * (a[1] - q[1]) - (c[1] - q[1]) * (a[0] - q[0])) / det;
            let l3 = 1.0 - l1 - l2;
            let worst = l1.min(l2).min(l3);
            if worst >= 0.0 {
                return Some((i as usize, [l1, l2, l3]));
            }
            // Rounding can put a point on an edge just outside both triangles.
            if worst > -1e-12 && best.as_ref().is_none_or(|b| worst > b.2) {
                best = Some((i as usize, [l1, l2, l3], worst));
            }
        }
        best.map(|(i, l, _)| (i, l))
    }
}

/// What interpolation found at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sample {
    /// Inside the domain: the interpolated z.
    Z(f64),
    /// Inside an islet (a kept islet triangle).
    Islet,
    /// Outside every triangle.
    Outside,
}

/// z at each query point by linear interpolation on `tin` (whose islet triangles, if
/// kept, have a region other than 0, see [`Tin::is_islet`]), with `z` per point.
pub fn interpolate(pts: &[[f64; 2]], z: &[f64], tin: &Tin, queries: &[[f64; 2]]) -> Vec<Sample> {
    let loc = Locator::new(pts, &tin.triangles);
    queries
        .iter()
        .map(|&q| match loc.locate(q) {
            None => Sample::Outside,
            Some((i, _)) if tin.is_islet(i) => Sample::Islet,
            Some((i, l)) => {
                let t = tin.triangles[i];
                Sample::Z(
                    l[0] * z[t[0] as usize] + l[1] * z[t[1] as usize] + l[2] * z[t[2] as usize],
                )
            }
        })
        .collect()
}

/// One contour line: its level and points.
#[derive(Clone, Debug, PartialEq)]
pub struct Contour {
    /// The height.
    pub z: f64,
    /// The points, in order; closed lines repeat the first point at the end.
    pub points: Vec<[f64; 2]>,
}

/// Contour lines of the TIN at `base + k * interval`, joined across triangles. A vertex
/// exactly at a level counts as above it, so each crossed triangle gives one segment, and
/// segments are joined through the edge they end on (exactly: by the edge's vertices).
pub fn contours(
    pts: &[[f64; 2]],
    z: &[f64],
    tris: &[[u32; 3]],
    interval: f64,
    base: f64,
) -> Result<Vec<Contour>, String> {
    if !(interval.is_finite() && interval > 0.0) {
        return Err(format!(
            "contour interval {interval} must be a positive number"
        ));
    }
    let (zmin, zmax) = tris
        .iter()
        .flat_map(|t| t.iter())
        .map(|&v| z[v as usize])
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    if tris.is_empty() {
        return Ok(Vec::new());
    }
    let (k0, k1) = (
        ((zmin - base) / interval).ceil(),
        ((zmax - base) / interval).floor(),
    );
    // Counted in f64: a tiny interval gives level numbers no integer type holds.
    let levels = k1 - k0 + 1.0;
    if levels > 100_000.0 {
        return Err(format!(
            "interval {interval} gives {levels:e} levels (at most 100000)"
        ));
    }
    let (k0, k1) = (k0 as i64, k1 as i64);
    let mut out = Vec::new();
    for k in k0..=k1 {
        let level = base + k as f64 * interval;
        out.extend(level_lines(pts, z, tris, level));
    }
    Ok(out)
}

fn level_lines(pts: &[[f64; 2]], z: &[f64], tris: &[[u32; 3]], level: f64) -> Vec<Contour> {
    type Key = (u32, u32);
    let ekey = |a: u32, b: u32| if a < b { (a, b) } else { (b, a) };
    let cross = |a: u32, b: u32| -> [f64; 2] {
        let (za, zb) = (z[a as usize], z[b as usize]);
        let (pa, pb) = (pts[a as usize], pts[b as usize]);
        let t = (level - za) / (zb - za);
        [pa[0] + t * (pb[0] - pa[0]), pa[1] + t * (pb[1] - pa[1])]
    };
    // Segments as pairs of edge keys.
    let mut segs: Vec<[Key; 2]> = Vec::new();
    let mut at: HashMap<Key, [f64; 2]> = HashMap::new();
    for t in tris {
        let above = t.map(|v| z[v as usize] >= level);
        let mut ends = Vec::with_capacity(2);
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            if above[i] != above[(i + 1) % 3] {
                let (lo, hi) = if above[i] { (b, a) } else { (a, b) };
                let k = ekey(a, b);
                at.entry(k).or_insert_with(|| cross(lo, hi));
                ends.push(k);
            }
        }
        if ends.len() == 2 {
            segs.push([ends[0], ends[1]]);
        }
    }
    // Join segments through shared edge keys.
    let mut by_key: HashMap<Key, Vec<usize>> = HashMap::new();
    for (i, s) in segs.iter().enumerate() {
        for k in s {
            by_key.entry(*k).or_default().push(i);
        }
    }
    let mut used = vec![false; segs.len()];
    let mut out = Vec::new();
    let extend = |start: Key, first: usize, used: &mut Vec<bool>| -> Vec<Key> {
        let mut keys = vec![start];
        let mut cur = first;
        let mut here = start;
        loop {
            used[cur] = true;
            let s = segs[cur];
            let next = if s[0] == here { s[1] } else { s[0] };
            keys.push(next);
            here = next;
            match by_key[&here].iter().copied().find(|&j| !used[j]) {
                Some(j) => cur = j,
                None => break,
            }
        }
        keys
    };
    // Open lines start at an edge used once (the mesh boundary), closed ones anywhere.
    let mut order: Vec<usize> = (0..segs.len())
        .filter(|&i| segs[i].iter().any(|k| by_key[k].len() == 1))
        .collect();
    order.extend(0..segs.len());
    for i in order {
        if used[i] {
            continue;
        }
        let s = segs[i];
        let start = if by_key[&s[0]].len() == 1 || by_key[&s[1]].len() != 1 {
            s[0]
        } else {
            s[1]
        };
        let keys = extend(start, i, &mut used);
        let mut points: Vec<[f64; 2]> = Vec::with_capacity(keys.len());
        for k in keys {
            let p = at[&k];
            if points.last() != Some(&p) {
                points.push(p);
            }
        }
        if points.len() >= 2 {
            out.push(Contour { z: level, points });
        }
    }
    out
}

/// Contours as a GeoJSON FeatureCollection of LineStrings with property `z`.
pub fn contours_geojson(lines: &[Contour]) -> String {
    let features: Vec<serde_json::Value> = lines
        .iter()
        .map(|c| {
            serde_json::json!({
                "type": "Feature",
                "properties": { "z": c.z },
                "geometry": {
                    "type": "LineString",
                    "coordinates": c.points.iter().map(|p| vec![p[0], p[1]]).collect::<Vec<_>>(),
                },
            })
        })
        .collect();
    serde_json::json!({ "type": "FeatureCollection", "features": features }).to_string()
}
