//! The water of a TIN whose islet triangles were removed: the bounded holes of the mesh,
//! triangulated again by the core.
//!
//! The mesh's boundary edges (edges of one triangle only) are the outer boundary and the
//! rings around every removed islet. The core triangulates the convex hull of their
//! vertices with those edges as breaklines; a face of that triangulation lies on the
//! mesh's side of the boundary edges it touches or on the other side. The faces on the
//! other side form pieces, separated by boundary edges; a piece is water when it is
//! closed, and outside the domain when it reaches an edge of the convex hull that is
//! no mesh edge. (With `--convex-hull`, a lake that reaches the hull is such a piece and
//! is not shown as water; `--keep-islets` gives the core's own regions.)

use std::collections::{HashMap, HashSet};

use islets::{Domain, Input, Options, PolylineSet};

/// The mesh's boundary edges, oriented with the mesh on their left (triangles are
/// counter-clockwise).
pub fn boundary_edges(triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let mut edges: Vec<(u64, [u32; 2])> = Vec::with_capacity(triangles.len() * 3);
    for tri in triangles {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let key = (u64::from(a.min(b)) << 32) | u64::from(a.max(b));
            edges.push((key, [a, b]));
        }
    }
    edges.sort_unstable_by_key(|e| e.0);
    let mut out = Vec::new();
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && edges[j].0 == edges[i].0 {
            j += 1;
        }
        if j - i == 1 {
            out.push(edges[i].1);
        }
        i = j;
    }
    out
}

/// The triangles (by the mesh's vertex numbers, counter-clockwise) filling the closed
/// holes of the mesh `triangles` over `points`; an error when the core refuses the
/// boundary (it should not: the boundary edges of a triangulation never cross).
pub fn fill_holes(points: &[[f64; 2]], triangles: &[[u32; 3]]) -> Result<Vec<[u32; 3]>, String> {
    let boundary = boundary_edges(triangles);
    if boundary.is_empty() {
        return Ok(Vec::new());
    }
    // The boundary's vertices, numbered from 0.
    let mut local: HashMap<u32, u32> = HashMap::new();
    let mut global: Vec<u32> = Vec::new();
    let mut number = |v: u32| {
        *local.entry(v).or_insert_with(|| {
            global.push(v);
            (global.len() - 1) as u32
        })
    };
    let edges: Vec<[u32; 2]> = boundary
        .iter()
        .map(|e| [number(e[0]), number(e[1])])
        .collect();
    let mut pts = Vec::with_capacity(global.len());
    for &v in &global {
        let p = points
            .get(v as usize)
            .ok_or_else(|| format!("vertex {v} of the mesh has no point"))?;
        pts.push(*p);
    }
    let lines = PolylineSet::from_slices(&edges);
    let input = Input {
        breaklines: lines.as_polylines(),
        ..Input::points(&pts)
    };
    let options = Options {
        domain: Domain::ConvexHull,
        ..Options::DEFAULT
    };
    let mesh = islets::triangulate(&input, &options).map_err(|e| e.to_string())?;
    if !mesh.steiner.is_empty() {
        return Err("the mesh's boundary edges cross".into());
    }
    let water = closed_pieces(&mesh.triangles, &edges);
    water
        .into_iter()
        .map(|t| {
            let g = |v: u32| global.get(v as usize).copied();
            match (g(t[0]), g(t[1]), g(t[2])) {
                (Some(a), Some(b), Some(c)) => Ok([a, b, c]),
                _ => Err("the core returned an unknown vertex".to_string()),
            }
        })
        .collect()
}

/// The triangles of `tris` that lie in closed pieces on the right of the directed
/// `boundary` edges (pieces are bounded by those edges, in either direction).
fn closed_pieces(tris: &[[u32; 3]], boundary: &[[u32; 2]]) -> Vec<[u32; 3]> {
    let left: HashSet<(u32, u32)> = boundary.iter().map(|e| (e[0], e[1])).collect();
    let wall = |a: u32, b: u32| left.contains(&(a, b)) || left.contains(&(b, a));
    let mut by_edge: HashMap<(u32, u32), usize> = HashMap::with_capacity(tris.len() * 3);
    for (i, t) in tris.iter().enumerate() {
        for k in 0..3 {
            by_edge.insert((t[k], t[(k + 1) % 3]), i);
        }
    }
    let mut piece = vec![usize::MAX; tris.len()];
    let mut water = Vec::new();
    for start in 0..tris.len() {
        if piece[start] != usize::MAX {
            continue;
        }
        piece[start] = start;
        let mut members = vec![start];
        let (mut mesh_side, mut other_side, mut open) = (false, false, false);
        let mut next = 0;
        while let Some(&i) = members.get(next) {
            next += 1;
            let t = tris[i];
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                if left.contains(&(a, b)) {
                    mesh_side = true;
                } else if left.contains(&(b, a)) {
                    other_side = true;
                }
                if wall(a, b) {
                    continue;
                }
                match by_edge.get(&(b, a)) {
                    Some(&j) if piece[j] == usize::MAX => {
                        piece[j] = start;
                        members.push(j);
                    }
                    Some(_) => {}
                    None => open = true,
                }
            }
        }
        if other_side && !mesh_side && !open {
            water.extend(members.iter().map(|&i| tris[i]));
        }
    }
    water
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4x4 square with a 2x2 lake in the middle, the lake's two triangles removed.
    fn square_with_lake() -> (Vec<[f64; 2]>, Vec<[u32; 3]>) {
        let points = vec![
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 4.0],
            [0.0, 4.0],
            [1.0, 1.0],
            [3.0, 1.0],
            [3.0, 3.0],
            [1.0, 3.0],
        ];
        let rings = PolylineSet::from_slices(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
        let input = Input {
            rings: rings.as_polylines(),
            ..Input::points(&points)
        };
        let mesh = islets::triangulate(&input, &Options::DEFAULT).unwrap();
        (points, mesh.triangles)
    }

    fn area(p: &[[f64; 2]], tris: &[[u32; 3]]) -> f64 {
        tris.iter()
            .map(|t| {
                let [a, b, c] = t.map(|v| p[v as usize]);
                ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2.0
            })
            .sum()
    }

    #[test]
    fn the_lake_is_filled_and_nothing_else() {
        let (p, tris) = square_with_lake();
        assert_eq!(area(&p, &tris), 12.0);
        assert_eq!(boundary_edges(&tris).len(), 8);
        let water = fill_holes(&p, &tris).unwrap();
        assert_eq!(water.len(), 2);
        assert_eq!(area(&p, &water), 4.0);
        assert!(water.iter().flatten().all(|&v| (4..8).contains(&v)));
    }

    #[test]
    fn a_mesh_without_holes_has_no_water() {
        let p = [[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]];
        // A concave mesh: the notch at point 2 is outside, not water.
        let tris = vec![[0, 2, 4], [2, 3, 4], [2, 1, 3]];
        assert!(area(&p, &tris) > 0.0);
        assert!(fill_holes(&p, &tris).unwrap().is_empty());
        assert!(fill_holes(&p, &[]).unwrap().is_empty());
    }
}
