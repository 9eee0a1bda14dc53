//! Where a bad triangle's point goes: the point of its shortest edge's petal that makes
//! the fewest new triangles below the angle bound, judged on its Delaunay cavity (after
//! Erten and Üngör, "Quality triangulations with locally optimal Steiner points", SIAM J.
//! Sci. Comput. 31(3), 2009, who choose within the petal by the triangles the point would
//! make with its cavity's border).
//!
//! The petal of the shortest edge `p q` is where a point `x` makes a triangle `p q x` with
//! every angle at least `α`: the disk through `p` and `q` on whose arc `p q` is seen
//! under `α`, cut by the wedges at `p` and `q`. Üngör's off-center is its top (the
//! farthest point from `p q` on its bisector). The candidates ([`candidates`]) are the
//! triangle's usual point (its circumcenter or off-center), and points on three arcs of
//! the petal, scaled towards `p q`'s midpoint, each at 13 positions across the petal.
//!
//! Each candidate is judged ([`evaluate`]) by its cavity: the triangles whose circumdisk
//! holds it, flooded from the bad triangle across non-segment edges, whose border edges
//! with the point make the new triangles. A candidate must lie in the bad triangle's
//! circumdisk (so that inserting it retires the triangle), see every border edge, and
//! encroach no segment of the border; then [`choose`] takes, in this order:
//! - the fewest new triangles below the bound;
//! - the farthest from every border vertex (the shortest new edge longest: the coarsest
//!   mesh).
//!
//! A candidate nearer than `|p q|` to a vertex is refused (its insertion radius is at least
//! the triangle's shortest edge: Ruppert's bound for a circumcenter at 30 degrees), and
//! one that leaves a triangle below the bound needs `sqrt 2 |p q|` (a point near others
//! that fails anyway starts a cascade). With no candidate left, the usual point is taken.
//! On the GSHHG coastlines and the lake district this adds 0.6 to 0.7 of the points the
//! usual point alone adds (README, "Quality meshing").

use crate::intersect::dist2;
use crate::mesh::{Mesh, GHOST};
use crate::predicates::{coordinate_ok, in_circle};
use crate::refine::encroaches;

/// Triangles one cavity evaluation visits at most (a larger cavity refuses the
/// candidate).
const CAVITY: usize = 64;
/// The arcs the candidates lie on: the petal's own (at the off-center's 0.99 of it, as
/// the usual point), and two scaled towards the edge's midpoint.
const SCALES: [f64; 3] = [0.99, 0.8, 0.6];
/// Positions on each side of the bisector, evenly across the petal.
const SIDE: u32 = 6;
/// The least squared distance, per squared shortest edge, from a candidate making no
/// triangle below the bound to every vertex.
const GOOD_RADIUS2: f64 = 1.0;
/// The same for a candidate that leaves triangles below the bound.
const FAIR_RADIUS2: f64 = 2.0;

/// The angle bound, prepared.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bound {
    /// `cos^2 α` (in `(0, 1)`).
    pub(crate) cos2: f64,
    /// `cos(2α)^2`, for the diametral lens (negative: a diametral circle).
    pub(crate) lens: f64,
}

/// `sin^2` of the smallest angle of triangle `a b c`; 0 when it is not counter-clockwise.
pub(crate) fn sin2_min(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if area2 <= 0.0 {
        return 0.0;
    }
    let (x, y, z) = (dist2(a, b), dist2(b, c), dist2(c, a));
    // The smallest angle lies between the two longer edges: sin = 2A / (|u| |w|).
    let least = x.min(y).min(z);
    let prod = if least == x {
        y * z
    } else if least == y {
        x * z
    } else {
        x * y
    };
    area2 * area2 / prod
}

/// What inserting a candidate would make, as far as its cavity shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Outcome {
    /// New triangles below the bound.
    pub(crate) bad: u32,
    /// The squared length of the shortest new edge.
    pub(crate) near2: f64,
}

/// The cavity of `x` from triangle `t` (whose circumdisk holds it), flooded across
/// non-segment edges, and the triangles `x` makes with its border. `None` when the cavity
/// is larger than [`CAVITY`], a border edge does not see `x`, `x` encroaches a border
/// segment, or `hopeless` holds for the outcome so far (checked after each border edge:
/// `bad` only grows and `near2` only shrinks as the border is walked).
pub(crate) fn evaluate(
    mesh: &Mesh,
    at: &impl Fn(u32) -> [f64; 2],
    is_segment: &impl Fn(u32) -> bool,
    t: u32,
    x: [f64; 2],
    bound: &Bound,
    hopeless: &impl Fn(&Outcome) -> bool,
) -> Option<Outcome> {
    let sin2 = 1.0 - bound.cos2;
    let mut cavity: heapless::Vec<u32, CAVITY> = heapless::Vec::new();
    let _ = cavity.push(t);
    let mut out = Outcome {
        bad: 0,
        near2: f64::INFINITY,
    };
    let mut i = 0;
    while i < cavity.len() {
        let t = cavity[i];
        i += 1;
        for e in 3 * t..3 * t + 3 {
            let (u, v) = (mesh.org(e), mesh.dst(e));
            let segment = is_segment(e);
            if !segment {
                let f = mesh.twin(e);
                let n = f / 3;
                if cavity.contains(&n) {
                    continue;
                }
                let w = mesh.apex(f);
                if w != GHOST && in_circle(at(v), at(u), at(w), x) {
                    cavity.push(n).ok()?;
                    continue;
                }
            }
            let (pu, pv) = (at(u), at(v));
            let s = sin2_min(pu, pv, x);
            if s == 0.0 || (segment && encroaches(pu, pv, x, bound.lens)) {
                return None;
            }
            out.near2 = out.near2.min(dist2(pu, x)).min(dist2(pv, x));
            out.bad += u32::from(s < sin2);
            if hopeless(&out) {
                return None;
            }
        }
    }
    Some(out)
}

/// The candidates for a triangle whose shortest edge is `p -> q` (the triangle on its
/// left) beside its usual point `usual`: `usual` first, then for each of [`SCALES`] the
/// point on the petal's arc (where `p q` is seen under `α`, with `cos^2 α = cos2`),
/// scaled towards the midpoint, at the bisector and at [`SIDE`] positions on either side,
/// out to where the angle at `p` or `q` is `α`.
pub(crate) fn candidates(
    p: [f64; 2],
    q: [f64; 2],
    cos2: f64,
    usual: [f64; 2],
) -> impl Iterator<Item = [f64; 2]> {
    let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
    let u = [0.5 * (q[0] - p[0]), 0.5 * (q[1] - p[1])]; // half the edge
    let n = [-u[1], u[0]]; // its left normal, as long
    let (c, s) = (libm::sqrt(cos2), libm::sqrt(1.0 - cos2));
    // Seen from the arc's centre (cot α half-lengths above the midpoint, radius 1 / sin α),
    // `p` and `q` are at ±(π - α) from the top, and the angle at `q` is α at -(π - 3α)
    // (at `p`, at +(π - 3α)).
    let range = (core::f64::consts::PI - 3.0 * libm::atan2(s, c)).max(0.0);
    let side = i32::try_from(SIDE).unwrap_or(1);
    let steps = (-side..=side).map(move |k| {
        let psi = range * f64::from(k) / f64::from(side);
        (libm::sin(psi), libm::cos(psi))
    });
    let mut trig: heapless::Vec<(f64, f64), 16> = heapless::Vec::new();
    for st in steps {
        let _ = trig.push(st);
    }
    let petal = SCALES.into_iter().flat_map(move |scale| {
        trig.clone().into_iter().map(move |(sp, cp)| {
            let a = (c + cp) / s * scale;
            let b = sp / s * scale;
            [m[0] + a * n[0] + b * u[0], m[1] + a * n[1] + b * u[1]]
        })
    });
    core::iter::once(usual).chain(petal)
}

/// The point for triangle `t`, below the angle bound, whose shortest edge is half-edge
/// `e` and whose usual point is `usual` (see the module docs).
pub(crate) fn choose(
    mesh: &Mesh,
    at: &impl Fn(u32) -> [f64; 2],
    is_segment: &impl Fn(u32) -> bool,
    t: u32,
    e: u32,
    usual: [f64; 2],
    bound: &Bound,
) -> [f64; 2] {
    let b = 3 * t;
    let [pa, pb, pc] = [b, b + 1, b + 2].map(|h| at(mesh.org(h)));
    let (p, q) = (at(mesh.org(e)), at(mesh.dst(e)));
    let pq2 = dist2(p, q);
    // (bad, near2) of the best so far: fewer bad, then farther.
    let mut best: Option<([f64; 2], Outcome)> = None;
    for x in candidates(p, q, bound.cos2, usual) {
        if !x.iter().all(|&c| coordinate_ok(c)) || !in_circle(pa, pb, pc, x) {
            continue;
        }
        // Hopeless: too near a vertex, or no better than the best so far.
        let hopeless = |o: &Outcome| {
            o.near2 < GOOD_RADIUS2 * pq2
                || (o.bad > 0 && o.near2 < FAIR_RADIUS2 * pq2)
                || best
                    .is_some_and(|(_, k)| o.bad > k.bad || (o.bad == k.bad && o.near2 <= k.near2))
        };
        let Some(o) = evaluate(mesh, at, is_segment, t, x, bound, &hopeless) else {
            continue;
        };
        if best.is_none_or(|(_, k)| o.bad < k.bad || (o.bad == k.bad && o.near2 > k.near2)) {
            best = Some((x, o));
        }
    }
    best.map_or(usual, |(x, _)| x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::delaunay::{build, sort_order};
    use crate::predicates::{orient, Orientation};
    use crate::Quiet;

    const COS2_30: f64 = 0.75;

    fn bound() -> Bound {
        Bound {
            cos2: COS2_30,
            lens: 0.25,
        }
    }

    #[test]
    fn sin2_min_is_the_smallest_angle() {
        // A 30-60-90 triangle: sin^2 30 = 1/4.
        let s = sin2_min([0.0, 0.0], [3f64.sqrt(), 0.0], [0.0, 1.0]);
        assert!((s - 0.25).abs() < 1e-12, "{s}");
        // Equilateral: 3/4.
        let s = sin2_min([0.0, 0.0], [1.0, 0.0], [0.5, 0.75f64.sqrt()]);
        assert!((s - 0.75).abs() < 1e-12, "{s}");
        // Clockwise or flat: 0.
        assert_eq!(sin2_min([0.0, 0.0], [0.0, 1.0], [1.0, 0.0]), 0.0);
        assert_eq!(sin2_min([0.0, 0.0], [1.0, 0.0], [2.0, 0.0]), 0.0);
    }

    #[test]
    fn candidates_lie_in_the_petal_and_the_arc_sees_the_edge_under_the_bound() {
        let (p, q) = ([0.0, 0.0], [2.0, 0.0]);
        let usual = [1.0, 3.0];
        let all: heapless::Vec<[f64; 2], 64> = candidates(p, q, COS2_30, usual).collect();
        assert_eq!(all.len(), 1 + SCALES.len() * (2 * SIDE as usize + 1));
        assert_eq!(all[0], usual);
        for (i, &x) in all[1..].iter().enumerate() {
            // Left of p -> q; on the first arc every angle of p q x is 30 degrees or
            // more within the 0.99 (the scaling towards the midpoint takes the arcs'
            // ends a little out of the petal, the bisector's points never).
            assert_eq!(orient(p, q, x), Orientation::Ccw);
            let s = sin2_min(p, q, x);
            if i < 2 * SIDE as usize + 1 {
                assert!(s >= 0.24, "candidate {i} at {x:?}: sin^2 {s}");
            }
            if i % (2 * SIDE as usize + 1) == SIDE as usize {
                assert!((x[0] - 1.0).abs() < 1e-12 && s >= 0.25, "{i}: {x:?}");
            }
        }
        // The first arc's top is the off-center at 0.99: cot 15 = 3.732 half-lengths up.
        let top = all[1 + SIDE as usize];
        assert!((top[0] - 1.0).abs() < 1e-12);
        assert!(
            (top[1] - 0.99 * (2.0 + 3f64.sqrt())).abs() < 1e-12,
            "{top:?}"
        );
        // The arc's ends: the angle at q (first) and at p (last) is 30 within 0.99.
        let ang = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
            let (u, w) = ([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]);
            libm::atan2(u[0] * w[1] - u[1] * w[0], u[0] * w[0] + u[1] * w[1]).to_degrees()
        };
        let (first, last) = (all[1], all[2 * SIDE as usize + 1]);
        assert!(ang(q, first, p) > 29.0 && ang(q, first, p) < 31.0);
        assert!(ang(p, q, last) > 29.0 && ang(p, q, last) < 31.0);
    }

    /// The Delaunay triangulation of `pts` and the triangle with vertices `abc` (input
    /// indices, in any rotation).
    fn with_mesh(pts: &[[f64; 2]], f: impl FnOnce(&Mesh)) {
        let n = pts.len();
        let mut he = [[0u32; 2]; 6 * 32];
        let mut vinfo = [0u32; 32];
        sort_order(pts, he[..6 * n].as_flattened_mut());
        let mut mesh = Mesh::new(&mut he[..6 * n]);
        build(pts, &mut mesh, &mut vinfo[..n], &mut Quiet).unwrap();
        f(&mesh);
    }

    fn find(mesh: &Mesh, abc: [u32; 3]) -> u32 {
        (0..mesh.triangles)
            .find(|&t| {
                let v = [mesh.org(3 * t), mesh.org(3 * t + 1), mesh.org(3 * t + 2)];
                (0..3).any(|r| v == [abc[r], abc[(r + 1) % 3], abc[(r + 2) % 3]])
            })
            .expect("the triangle is in the mesh")
    }

    #[test]
    fn evaluate_counts_the_cavity_triangles_below_the_bound() {
        // A skinny triangle 0 1 2 in a ring of far points.
        let pts = [
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 4.0],
            [-6.0, -6.0],
            [7.0, -6.0],
            [7.0, 9.0],
            [-6.0, 9.0],
        ];
        with_mesh(&pts, |mesh| {
            let at = |v: u32| pts[v as usize];
            let hull = |e: u32| mesh.is_ghost(e / 3) || mesh.apex(mesh.twin(e)) == GHOST;
            let t = find(mesh, [0, 1, 2]);
            // Its circumcenter (0.5, 1.97) is in its own triangle, 1.97 from all three.
            let cc = [0.5, (16.0 - 0.25) / 8.0];
            let o = evaluate(mesh, &at, &hull, t, cc, &bound(), &|_| false).unwrap();
            assert!((o.near2 - dist2(cc, pts[0])).abs() < 1e-9, "{o:?}");
            // The new triangles with 0 - 1 (seen from 1.97 above: fine) and with the
            // long edges out to the ring; with 1 - 2 and 2 - 0 from inside their
            // lenses at least one is below 30 degrees.
            assert!(o.bad >= 1 && o.bad < 8, "{o:?}");
            // Refused: a vertex nearer than asked, or more bad triangles than allowed.
            assert!(evaluate(mesh, &at, &hull, t, cc, &bound(), &|o| o.near2 < 5.0).is_none());
            assert!(evaluate(mesh, &at, &hull, t, cc, &bound(), &|k| k.bad >= o.bad).is_none());
            // A point beyond the hull is not seen by its border.
            let far = [0.5, 100.0];
            assert!(evaluate(mesh, &at, &hull, t, far, &bound(), &|_| false).is_none());
        });
    }

    #[test]
    fn choose_prefers_a_point_making_no_bad_triangle() {
        // A thin triangle 0 1 2 with its short edge 0 - 1, beside two points that leave
        // one of the off-center's new triangles below 30 degrees (found by a search);
        // a point of the petal's arc beside the bisector makes none.
        let pts = [
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 4.0],
            [-6.0, -6.0],
            [7.0, -6.0],
            [7.0, 9.0],
            [-6.0, 9.0],
            [-1.25, 0.5],
            [2.5, 2.5],
        ];
        with_mesh(&pts, |mesh| {
            let at = |v: u32| pts[v as usize];
            let hull = |e: u32| mesh.is_ghost(e / 3) || mesh.apex(mesh.twin(e)) == GHOST;
            let t = find(mesh, [0, 1, 2]);
            let e = (3 * t..3 * t + 3).find(|&h| mesh.org(h) == 0).unwrap();
            let usual = [0.5, 0.99 * 0.5 * (2.0 + 3f64.sqrt())];
            let x = choose(mesh, &at, &hull, t, e, usual, &bound());
            let chosen = evaluate(mesh, &at, &hull, t, x, &bound(), &|_| false).unwrap();
            let was = evaluate(mesh, &at, &hull, t, usual, &bound(), &|_| false).unwrap();
            assert!(chosen.bad <= was.bad, "{chosen:?} against {was:?}");
            assert_ne!(x, usual, "the off-center makes {was:?}");
            assert!(chosen.near2 >= GOOD_RADIUS2);
            assert!(in_circle(pts[0], pts[1], pts[2], x));
            // Among the candidates none is better by the order.
            for y in candidates(pts[0], pts[1], COS2_30, usual) {
                if !in_circle(pts[0], pts[1], pts[2], y) {
                    continue;
                }
                if let Some(o) = evaluate(mesh, &at, &hull, t, y, &bound(), &|o| {
                    o.near2 < GOOD_RADIUS2
                }) {
                    if o.bad == 0 || o.near2 >= FAIR_RADIUS2 {
                        assert!(
                            o.bad > chosen.bad || (o.bad == chosen.bad && o.near2 <= chosen.near2),
                            "{y:?}: {o:?} beats {x:?}: {chosen:?}"
                        );
                    }
                }
            }
        });
    }
}
