//! Scan conversion of a TIN onto a [`Grid`]: every cell whose centre lies in a triangle
//! takes the linear interpolation of the triangle's corner heights there.
//!
//! A centre on an edge is decided exactly (the core's exact orientation predicate) and
//! by a tie rule, so that no centre is written twice or missed between two triangles:
//! - an edge shared by two triangles belongs to the one for which it runs with
//!   `dx > 0`, or `dx == 0` and `dy < 0` (the triangle that a point moved by an
//!   infinitesimal step in the direction `(epsilon, 1)` would fall into), so a centre on
//!   a shared vertex also lands in exactly one of the triangles around it;
//! - an edge of no other triangle (the domain's outline, a removed islet's shore) is
//!   inclusive, so a centre on it gets the surface's value, as `islets interpolate`
//!   gives it;
//! - where a centre on a vertex of the outline is claimed by two triangles, the first
//!   in mesh order keeps it (both give that vertex's height).

use std::collections::HashMap;

use islets::predicates::{orient, Orientation};

use super::grid::Grid;

/// The value of a cell no triangle covers.
pub const NODATA: f32 = f32::MIN;

/// The raster of the triangles `tris` (by index into `pts`, heights `z`) on `grid`, row
/// by row from the north, [`NODATA`] where no triangle covers a cell's centre.
/// Degenerate (zero-area) triangles cover nothing.
pub fn rasterise(grid: &Grid, pts: &[[f64; 2]], z: &[f64], tris: &[[u32; 3]]) -> Vec<f32> {
    let mut out = vec![NODATA; grid.width * grid.height];
    let mut written = vec![false; out.len()];
    let shared = shared_edges(tris);
    for t in tris {
        let Some(tri) = Triangle::new(pts, z, t, &shared) else {
            continue;
        };
        let Some((j0, j1)) = grid.rows(tri.ymin, tri.ymax) else {
            continue;
        };
        for j in j0..=j1 {
            let y = grid.y(j);
            let Some((xa, xb)) = tri.span_at(y) else {
                continue;
            };
            let Some((i0, i1)) = grid.columns(xa, xb) else {
                continue;
            };
            let row = j * grid.width;
            for i in i0..=i1 {
                let k = row + i;
                let q = [grid.x(i), y];
                if !written[k] && tri.covers(q) {
                    out[k] = tri.value(q) as f32;
                    written[k] = true;
                }
            }
        }
    }
    out
}

/// Edges (by sorted vertex pair) that two or more triangles have.
fn shared_edges(tris: &[[u32; 3]]) -> HashMap<(u32, u32), bool> {
    let mut seen: HashMap<(u32, u32), bool> = HashMap::with_capacity(tris.len() * 3 / 2 + 1);
    for t in tris {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let key = (a.min(b), a.max(b));
            seen.entry(key).and_modify(|s| *s = true).or_insert(false);
        }
    }
    seen
}

/// One triangle, counter-clockwise, ready for the cell tests.
struct Triangle {
    p: [[f64; 2]; 3],
    z: [f64; 3],
    /// Per edge `k` (from corner `k` to corner `k + 1`): whether a point on it is in.
    owns: [bool; 3],
    det: f64,
    ymin: f64,
    ymax: f64,
}

impl Triangle {
    /// Triangle `t`, turned counter-clockwise if need be; `None` when it has no area.
    fn new(
        pts: &[[f64; 2]],
        z: &[f64],
        t: &[u32; 3],
        shared: &HashMap<(u32, u32), bool>,
    ) -> Option<Triangle> {
        let mut v = *t;
        let p = |i: u32| pts.get(i as usize).copied();
        match orient(p(v[0])?, p(v[1])?, p(v[2])?) {
            Orientation::Ccw => {}
            Orientation::Cw => v.swap(1, 2),
            Orientation::Collinear => return None,
        }
        let pp = [p(v[0])?, p(v[1])?, p(v[2])?];
        let zz = [
            *z.get(v[0] as usize)?,
            *z.get(v[1] as usize)?,
            *z.get(v[2] as usize)?,
        ];
        let owns = [0, 1, 2].map(|k| {
            let (a, b) = (v[k], v[(k + 1) % 3]);
            let on_shared = shared.get(&(a.min(b), a.max(b))).copied().unwrap_or(false);
            let (dx, dy) = (pp[(k + 1) % 3][0] - pp[k][0], pp[(k + 1) % 3][1] - pp[k][1]);
            !on_shared || dx > 0.0 || (dx == 0.0 && dy < 0.0)
        });
        let [a, b, c] = pp;
        Some(Triangle {
            p: pp,
            z: zz,
            owns,
            det: (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]),
            ymin: a[1].min(b[1]).min(c[1]),
            ymax: a[1].max(b[1]).max(c[1]),
        })
    }

    /// The x range where the line at height `y` meets the triangle (approximately: the
    /// exact test is [`Triangle::covers`]); `None` when it misses it.
    fn span_at(&self, y: f64) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..3 {
            let (a, b) = (self.p[k], self.p[(k + 1) % 3]);
            let (ylo, yhi) = (a[1].min(b[1]), a[1].max(b[1]));
            if y < ylo || y > yhi {
                continue;
            }
            let xs = if a[1] == b[1] {
                [a[0], b[0]]
            } else {
                let x = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                [x, x]
            };
            for x in xs {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
        (lo <= hi).then_some((lo, hi))
    }

    /// Whether centre `q` belongs to this triangle (exact, with the tie rule).
    fn covers(&self, q: [f64; 2]) -> bool {
        (0..3).all(|k| match orient(self.p[k], self.p[(k + 1) % 3], q) {
            Orientation::Ccw => true,
            Orientation::Collinear => self.owns[k],
            Orientation::Cw => false,
        })
    }

    /// The linear interpolation of the corner heights at `q` (barycentric weights, as
    /// `islets interpolate` computes them).
    fn value(&self, q: [f64; 2]) -> f64 {
        let [a, b, c] = self.p;
        let l1 = ((b[0] - q[0]) * (c[1] - q[1]) - (b[1] - q[1]) * (c[0] - q[0])) / self.det;
        let l2 = ((c[0] - q[0]) * (a[1] - q[1]) - (c[1] - q[1]) * (a[0] - q[0])) / self.det;
        let l3 = 1.0 - l1 - l2;
        l1 * self.z[0] + l2 * self.z[1] + l3 * self.z[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lattice of unit squares with corners at `(i + 0.25, j + 0.25)`, each cut in two
    /// along alternating diagonals (so both directions are tested); on a grid of 0.5
    /// cells from 0, every vertex and the midpoint of every edge is a cell centre.
    fn lattice(n: u32) -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
        let mut pts = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                pts.push([i as f64 + 0.25, j as f64 + 0.25]);
            }
        }
        let at = |i: u32, j: u32| j * (n + 1) + i;
        let mut tris = Vec::new();
        for j in 0..n {
            for i in 0..n {
                if (i + j) % 2 == 0 {
                    tris.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                    tris.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
                } else {
                    tris.push([at(i, j), at(i + 1, j), at(i, j + 1)]);
                    tris.push([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
        (pts, tris)
    }

    fn half_grid(n: u32) -> Grid {
        Grid {
            x0: 0.0,
            y0: n as f64 + 0.5,
            cell: 0.5,
            width: 2 * n as usize + 1,
            height: 2 * n as usize + 1,
        }
    }

    #[test]
    fn centres_on_shared_edges_and_vertices_are_covered_once() {
        let n = 6;
        let (pts, tris) = lattice(n);
        let shared = shared_edges(&tris);
        let z = vec![0.0; pts.len()];
        let tris: Vec<Triangle> = tris
            .iter()
            .filter_map(|t| Triangle::new(&pts, &z, t, &shared))
            .collect();
        let grid = half_grid(n);
        let (lo, hi) = (0.25, n as f64 + 0.25);
        let mut on_vertices = 0;
        for j in 0..grid.height {
            for i in 0..grid.width {
                let q = grid.centre(i, j);
                let count = tris.iter().filter(|t| t.covers(q)).count();
                let inside = (lo..=hi).contains(&q[0]) && (lo..=hi).contains(&q[1]);
                let on_outline = inside && (q[0] == lo || q[0] == hi || q[1] == lo || q[1] == hi);
                let vertex = (q[0] - 0.25).fract() == 0.0 && (q[1] - 0.25).fract() == 0.0;
                on_vertices += usize::from(inside && vertex);
                if !inside {
                    assert_eq!(count, 0, "{q:?}");
                } else if on_outline && vertex {
                    assert!(count >= 1, "{q:?}");
                } else {
                    assert_eq!(count, 1, "{q:?}");
                }
            }
        }
        assert_eq!(on_vertices, ((n + 1) * (n + 1)) as usize);
    }

    #[test]
    fn a_plane_is_reproduced_and_nodata_outside() {
        let n = 4;
        let (pts, tris) = lattice(n);
        let z: Vec<f64> = pts.iter().map(|p| 2.0 * p[0] - 3.0 * p[1] + 1.0).collect();
        let grid = half_grid(n);
        let r = rasterise(&grid, &pts, &z, &tris);
        let (lo, hi) = (0.25, n as f64 + 0.25);
        for j in 0..grid.height {
            for i in 0..grid.width {
                let q = grid.centre(i, j);
                let v = r[j * grid.width + i];
                if (lo..=hi).contains(&q[0]) && (lo..=hi).contains(&q[1]) {
                    let want = (2.0 * q[0] - 3.0 * q[1] + 1.0) as f32;
                    assert!((v - want).abs() <= 1e-5, "{q:?}: {v} vs {want}");
                } else {
                    assert_eq!(v, NODATA, "{q:?}");
                }
            }
        }
    }

    #[test]
    fn degenerate_triangles_cover_nothing() {
        let pts = vec![[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]];
        let grid = Grid::covering([0.0, 0.0, 2.0, 2.0], 0.5).unwrap();
        let r = rasterise(&grid, &pts, &[1.0; 3], &[[0, 1, 2]]);
        assert!(r.iter().all(|&v| v == NODATA));
    }
}
