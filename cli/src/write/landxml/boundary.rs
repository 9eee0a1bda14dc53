//! The `bndType` of each ring: `outer`, `void` or `island`, read off the mesh, so that it
//! says what the core made of the ring (even-odd nesting by default, the domain and fill
//! rule of the run included).
//!
//! For ring `k`, the triangles on either side of its edges are found (one pass over the
//! triangles, looking up only the ring's own edges): a counter-clockwise triangle with
//! the directed edge `a -> b` lies left of it, and the ring's orientation tells whether
//! left is inside. Then: an islet triangle inside (kept by --keep-islets), or no triangle
//! inside but one outside (the inside was removed), makes a `void`; land inside at depth
//! 0 an `outer` boundary; land inside at a greater depth an `island`. A ring none of
//! whose edges is a mesh edge (every one split by an added point, or shared with an
//! earlier ring) falls back to its even-odd nesting among the rings: inside no other
//! ring `outer`, inside an odd number `void`, an even number `island`.

use std::collections::HashMap;

use crate::run::Tin;
use crate::terrain::Terrain;

/// A LandXML boundary type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BndType {
    /// The outer boundary of the surface (land inside, at depth 0).
    Outer,
    /// A hole: an islet (lake), removed or kept invisible.
    Void,
    /// Land inside a void.
    Island,
}

impl BndType {
    /// The schema's name for it.
    pub fn name(self) -> &'static str {
        match self {
            BndType::Outer => "outer",
            BndType::Void => "void",
            BndType::Island => "island",
        }
    }
}

/// The triangles found on each side of a ring.
#[derive(Clone, Copy, Default)]
struct Sides {
    left: Option<usize>,
    right: Option<usize>,
}

/// The type of every ring of `t`, by the mesh `tin` (see the module's documentation).
pub fn boundary_types(t: &Terrain, tin: &Tin) -> Vec<BndType> {
    let mut edge_ring: HashMap<(u32, u32), usize> = HashMap::new();
    for (k, ring) in t.rings.iter().enumerate() {
        for (a, b) in ring_edges(ring) {
            if !edge_ring.contains_key(&(b, a)) {
                edge_ring.entry((a, b)).or_insert(k);
            }
        }
    }
    let mut sides = vec![Sides::default(); t.rings.len()];
    for (i, tri) in tin.triangles.iter().enumerate() {
        for e in 0..3 {
            let (p, q) = (tri[e], tri[(e + 1) % 3]);
            if let Some(&k) = edge_ring.get(&(p, q)) {
                sides[k].left.get_or_insert(i);
            }
            if let Some(&k) = edge_ring.get(&(q, p)) {
                sides[k].right.get_or_insert(i);
            }
        }
    }
    t.rings
        .iter()
        .zip(&sides)
        .enumerate()
        .map(|(k, (ring, s))| {
            let ccw = signed_area(&t.points, ring) > 0.0;
            let (inside, outside) = if ccw {
                (s.left, s.right)
            } else {
                (s.right, s.left)
            };
            match (inside, outside) {
                (Some(i), _) if tin.is_islet(i) => BndType::Void,
                (Some(i), _) => match tin.depths.get(i) {
                    Some(0) | None => BndType::Outer,
                    Some(_) => BndType::Island,
                },
                (None, Some(_)) => BndType::Void,
                (None, None) => by_nesting(t, k),
            }
        })
        .collect()
}

/// The edges of a closed ring, the last closing it.
fn ring_edges(ring: &[u32]) -> impl Iterator<Item = (u32, u32)> + '_ {
    ring.iter()
        .copied()
        .zip(ring.iter().copied().cycle().skip(1))
}

/// Twice the signed area of a ring (positive when counter-clockwise).
fn signed_area(points: &[[f64; 2]], ring: &[u32]) -> f64 {
    let at = |v: u32| points.get(v as usize).copied().unwrap_or([0.0; 2]);
    let Some(&first) = ring.first() else {
        return 0.0;
    };
    let o = at(first);
    ring_edges(ring)
        .map(|(a, b)| {
            let (p, q) = (at(a), at(b));
            (p[0] - o[0]) * (q[1] - o[1]) - (q[0] - o[0]) * (p[1] - o[1])
        })
        .sum()
}

/// The type of ring `k` by even-odd nesting: how many other rings hold one of its
/// vertices that is not on them.
fn by_nesting(t: &Terrain, k: usize) -> BndType {
    let Some(ring) = t.rings.get(k) else {
        return BndType::Outer;
    };
    let mut depth = 0;
    for (j, other) in t.rings.iter().enumerate() {
        if j == k {
            continue;
        }
        let probe = ring.iter().find(|v| !other.contains(v));
        if let Some(&v) = probe {
            if let Some(&p) = t.points.get(v as usize) {
                if inside(&t.points, other, p) {
                    depth += 1;
                }
            }
        }
    }
    match depth {
        0 => BndType::Outer,
        d if d % 2 == 1 => BndType::Void,
        _ => BndType::Island,
    }
}

/// Whether `p` is inside the ring (crossing number).
fn inside(points: &[[f64; 2]], ring: &[u32], p: [f64; 2]) -> bool {
    let at = |v: u32| points.get(v as usize).copied().unwrap_or([0.0; 2]);
    let mut odd = false;
    for (a, b) in ring_edges(ring) {
        let (u, v) = (at(a), at(b));
        if (u[1] > p[1]) != (v[1] > p[1]) {
            let x = u[0] + (p[1] - u[1]) / (v[1] - u[1]) * (v[0] - u[0]);
            if p[0] < x {
                odd = !odd;
            }
        }
    }
    odd
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of land, a lake in it and an island in the lake, nested squares.
    fn nested() -> Terrain {
        let mut t = Terrain::new("t", 1);
        for (i, s) in [0.0, 1.0, 2.0].into_iter().enumerate() {
            let (lo, hi) = (s, 6.0 - s);
            let base = t.points.len() as u32;
            for p in [[lo, lo], [hi, lo], [hi, hi], [lo, hi]] {
                t.push_point(p, None, 0);
            }
            let mut ring: Vec<u32> = (base..base + 4).collect();
            if i == 1 {
                ring.reverse();
            }
            t.rings.push(ring);
        }
        t
    }

    #[test]
    fn types_from_the_mesh_and_from_nesting() {
        let t = nested();
        let want = [BndType::Outer, BndType::Void, BndType::Island];
        for keep in [false, true] {
            let options = crate::run::options(false, false, keep);
            let watch = crate::run::Watch::new(false);
            let tin = crate::run::triangulate(&t, &options, &watch).expect("triangulates");
            assert_eq!(boundary_types(&t, &tin), want, "keep {keep}");
        }
        let none = Tin::default();
        assert_eq!(boundary_types(&t, &none), want);
    }
}
