//! The petal's point farthest from the triangle's surroundings ([`crate::Placement::Farthest`]):
//! among the usual point and five of the petal's arc ([`candidates`], every other one),
//! the one whose nearest vertex, of the bad triangle's three corners and the three
//! apexes across its edges, is farthest. That is Erten and Üngör's aim for a petal point
//! (the shortest new edge as long as it can be), judged on those six vertices alone
//! instead of on the point's cavity as [`super::choose`] does: one distance per vertex
//! and candidate, no copy of the triangles around.
//!
//! A candidate must lie in the bad triangle's circumdisk ([`First`]), as with the
//! cavity's judging; the best one nearer than `|p q|` to one of the six falls back to
//! the usual point (Ruppert's insertion radius, as the module docs of `placement.rs`
//! say). What the six do not show (a segment the point would encroach, a vertex farther
//! out) insertion sees, as it does for the usual point: it splits the segments instead.
//!
//! On the inputs of `benches/run.sh` this adds 0.43 to 0.77 of Triangle `pq30`'s points
//! (0.77 to 0.98 of [`crate::Placement::OffCenter`]'s) in fewer instructions than the
//! off-centers: fewer points pay for the choice. The nine arc points of the petal's
//! search give the same counts within 2% (australia_l 2,418 against 2,395 with five,
//! lakes_n20000_k300 36,208 against 36,527; three give 2 to 3% more).

use super::{candidates, Bound, First, GOOD_RADIUS2};
use crate::geom::intersect::dist2;
use crate::geom::predicates::coordinate_ok;
use crate::refine::region::circumdisk;
use crate::topo::mesh::{Mesh, GHOST};

/// Every how many of the arc's positions a candidate is taken (2: five of nine, at the
/// middle, the ends and halfway between).
const STRIDE: usize = 2;

/// The point for triangle `t`, below the angle bound, whose shortest edge is half-edge
/// `e` and whose usual point is `usual` (see the module docs).
pub(crate) fn farthest(
    mesh: &Mesh,
    at: &impl Fn(u32) -> [f64; 2],
    t: u32,
    e: u32,
    usual: [f64; 2],
    bound: &Bound,
) -> [f64; 2] {
    let b = 3 * t;
    let corners = [b, b + 1, b + 2].map(|h| at(mesh.org(h)));
    let (p, q) = (at(mesh.org(e)), at(mesh.dst(e)));
    let mut around = [corners[0]; 6];
    around[..3].copy_from_slice(&corners);
    for i in 0..3 {
        let w = mesh.apex(mesh.twin(b + i));
        if w != GHOST {
            around[3 + i as usize] = at(w);
        }
    }
    let [pa, pb, pc] = corners;
    let first = First::new(corners, circumdisk(pa, pb, pc));
    let arc = candidates(p, q, bound, usual).skip(1).step_by(STRIDE);
    let mut best = (usual, f64::NEG_INFINITY);
    for x in core::iter::once(usual).chain(arc) {
        if !x.iter().all(|&c| coordinate_ok(c)) || !first.holds(x) {
            continue;
        }
        let near2 = nearest2(&around, x);
        if near2 > best.1 {
            best = (x, near2);
        }
    }
    if best.1 < GOOD_RADIUS2 * dist2(p, q) {
        usual
    } else {
        best.0
    }
}

/// The squared distance from `x` to the nearest of `vs`.
fn nearest2(vs: &[[f64; 2]], x: [f64; 2]) -> f64 {
    vs.iter().fold(f64::INFINITY, |m, &v| m.min(dist2(v, x)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::refine::region::tests::{with_mesh, COS2_30, LENS_30, SKINNY_IN_RING};
    use crate::refine::{shortest, smallest_cos2};

    /// The candidates `farthest` looks at for edge `e` of `t`, with the six vertices.
    fn looked_at(
        mesh: &Mesh,
        pts: &[[f64; 2]],
        t: u32,
        e: u32,
        usual: [f64; 2],
        b: &Bound,
    ) -> (heapless::Vec<[f64; 2], 8>, [[f64; 2]; 6]) {
        let at = |v: u32| pts[v as usize];
        let (p, q) = (at(mesh.org(e)), at(mesh.dst(e)));
        let all: heapless::Vec<[f64; 2], 16> = candidates(p, q, b, usual).collect();
        let mut picked = heapless::Vec::new();
        for (i, &x) in all.iter().enumerate() {
            if i == 0 || (i - 1) % STRIDE == 0 {
                picked.push(x).unwrap();
            }
        }
        let mut six = [at(mesh.org(3 * t)); 6];
        for i in 0..3 {
            six[i as usize] = at(mesh.org(3 * t + i));
            let w = mesh.apex(mesh.twin(3 * t + i));
            if w != GHOST {
                six[3 + i as usize] = at(w);
            }
        }
        (picked, six)
    }

    #[test]
    fn it_takes_five_arc_points_across_the_petal_s_span() {
        let b = Bound::new(COS2_30, LENS_30);
        let (p, q, usual) = ([0.0, 0.0], [2.0, 0.0], [1.0, 3.0]);
        let all: heapless::Vec<[f64; 2], 16> = candidates(p, q, &b, usual).collect();
        let arc: heapless::Vec<[f64; 2], 16> = candidates(p, q, &b, usual)
            .skip(1)
            .step_by(STRIDE)
            .collect();
        assert_eq!(arc.len(), 5);
        // The ends, the top and halfway between: the ends of the nine are among them.
        assert_eq!(arc[0], all[1]);
        assert_eq!(arc[2], all[5]);
        assert_eq!(arc[4], all[9]);
    }

    #[test]
    fn a_vertex_near_the_off_center_pushes_the_point_aside() {
        // The thin triangle 0 1 2 (short edge 0 - 1) with a vertex just above its
        // off-center: the point goes to the side of the arc, the farthest candidate
        // from the six vertices around.
        let mut pts = [[0.0; 2]; 8];
        pts[..7].copy_from_slice(&SKINNY_IN_RING);
        let top = [0.5, 0.99 * 0.5 * (2.0 + 3f64.sqrt())];
        pts[7] = [0.45, top[1] + 0.6];
        with_mesh(&pts, |mesh| {
            let at = |v: u32| pts[v as usize];
            // The half-edge 0 -> 1, its triangle above it (the vertex 7 inside 0 1 2 of
            // the ring's mesh makes it 0 1 7).
            let e = (0..3 * mesh.triangles)
                .find(|&h| mesh.org(h) == 0 && mesh.dst(h) == 1)
                .unwrap();
            let t = e / 3;
            assert_eq!(mesh.apex(e), 7);
            let b = Bound::new(COS2_30, LENS_30);
            let x = farthest(mesh, &at, t, e, top, &b);
            let (picked, six) = looked_at(mesh, &pts, t, e, top, &b);
            assert!(picked.contains(&x), "{x:?} is a candidate");
            assert_ne!(x, top, "the vertex above pushes it aside");
            // No candidate in the circumdisk is farther from the six.
            let [pa, pb, pc] = [0, 1, 2].map(|i| at(mesh.org(3 * t + i)));
            let first = First::new([pa, pb, pc], circumdisk(pa, pb, pc));
            let d = nearest2(&six, x);
            for &y in picked.iter().filter(|&&y| first.holds(y)) {
                assert!(nearest2(&six, y) <= d, "{y:?} is farther than {x:?}");
            }
            // The vertex above is one of the six; the point keeps at least |p q| away.
            assert!(six.contains(&pts[7]));
            assert!(d >= dist2(pts[0], pts[1]));
        });
    }

    #[test]
    fn on_random_meshes_it_is_the_farthest_candidate_or_the_usual_point() {
        // Every bad triangle's shortest edge of random Delaunay meshes, with its
        // circumcenter as the usual point: the point is a candidate in the circumdisk;
        // it is the usual point, or at least |p q| from the six vertices and no candidate
        // in the circumdisk is farther from them.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let b = Bound::new(COS2_30, LENS_30);
        let (mut moved, mut kept) = (0, 0);
        for _ in 0..20 {
            let pts: std::vec::Vec<[f64; 2]> = (0..60).map(|_| [next(), next()]).collect();
            with_mesh(&pts, |mesh| {
                let at = |v: u32| pts[v as usize];
                for t in (0..mesh.triangles).filter(|&t| !mesh.is_ghost(t)) {
                    let [pa, pb, pc] = [0, 1, 2].map(|i| at(mesh.org(3 * t + i)));
                    if smallest_cos2(pa, pb, pc) <= COS2_30 {
                        continue;
                    }
                    let e = 3 * t + shortest(pa, pb, pc);
                    let (usual, _) = circumdisk(pa, pb, pc);
                    let x = farthest(mesh, &at, t, e, usual, &b);
                    let (picked, six) = looked_at(mesh, &pts, t, e, usual, &b);
                    assert!(picked.contains(&x));
                    let first = First::new([pa, pb, pc], circumdisk(pa, pb, pc));
                    if x == usual {
                        kept += 1;
                        continue;
                    }
                    moved += 1;
                    let d = nearest2(&six, x);
                    assert!(first.holds(x));
                    assert!(d >= dist2(at(mesh.org(e)), at(mesh.dst(e))));
                    for &y in picked.iter().filter(|&&y| first.holds(y)) {
                        assert!(nearest2(&six, y) <= d);
                    }
                }
            });
        }
        // Both outcomes occur.
        assert!(moved > 20 && kept > 0, "moved {moved}, kept {kept}");
    }
}
