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
//! triangle's usual point (its circumcenter or off-center) and nine points of the petal's
//! arc (at the off-center's 0.99 of it), across the middle two thirds of the petal.
//!
//! Each candidate is judged by its cavity: the triangles whose circumdisk holds it,
//! flooded from the bad triangle across non-segment edges, whose border edges with the
//! point make the new triangles (on a copy of the triangles around, `region.rs`). A
//! candidate must lie in the bad triangle's circumdisk (so that inserting it retires the
//! triangle), see every border edge, and encroach no segment of the border; then
//! [`choose`] takes, in this order:
//! - the fewest new triangles below the bound;
//! - the farthest from every border vertex (the shortest new edge longest: the coarsest
//!   mesh).
//!
//! A candidate nearer than `|p q|` to a vertex is refused (its insertion radius is at least
//! the triangle's shortest edge: Ruppert's bound for a circumcenter at 30 degrees), and
//! one that leaves a triangle below the bound needs `sqrt 2 |p q|` (a point near others
//! that fails anyway starts a cascade). With no candidate left, the usual point is taken.
//! On the GSHHG coastlines and the lake district this adds 0.66 to 0.98 of the points the
//! usual point alone adds (docs/refinement.md). More candidates buy little: 40,
//! on three arcs across the whole petal, added 1 to 4% fewer points for 1.4 times the
//! instructions (australia_l 2,139 points against 2,178, 84.9 million instructions
//! against 60.0 million; lakes_n20000_k300 29,671 points against 30,897).

use crate::geom::intersect::dist2;
use crate::geom::predicates::{coordinate_ok, in_circle};
use crate::refine::region::{Around, Outcome, Region};
use crate::topo::mesh::{tri, Mesh};

mod farthest;
pub(crate) use farthest::farthest;

/// The arc's positions on each side of the bisector.
const SIDE: u32 = 4;
/// The part of the petal's arc the positions span (1: out to where the angle at `p` or
/// `q` is the bound).
const SPAN: f64 = 2.0 / 3.0;
/// The arc the candidates lie on, as a part of the petal's (the usual off-center's).
const SCALE: f64 = 0.99;
/// Positions on the arc.
const ARC: usize = 2 * SIDE as usize + 1;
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
    /// The arc's positions, in the frame of an edge `p -> q`: along its left normal and
    /// along it, in half-lengths from its midpoint.
    arc: [[f64; 2]; ARC],
}

impl Bound {
    /// The bound `α` with `cos^2 α = cos2` (no arc unless `0 < cos2 < 1`).
    pub(crate) fn new(cos2: f64, lens: f64) -> Bound {
        let mut arc = [[0.0; 2]; ARC];
        if cos2 > 0.0 && cos2 < 1.0 {
            let (c, s) = (libm::sqrt(cos2), libm::sqrt(1.0 - cos2));
            // Seen from the arc's centre (cot α half-lengths above the midpoint, radius
            // 1 / sin α), `p` and `q` are at ±(π - α) from the top, and the angle at `q`
            // is α at -(π - 3α) (at `p`, at +(π - 3α)).
            let range = SPAN * (core::f64::consts::PI - 3.0 * libm::atan2(s, c)).max(0.0);
            for (i, a) in arc.iter_mut().enumerate() {
                let psi = range * (i as f64 - f64::from(SIDE)) / f64::from(SIDE);
                let (sp, cp) = (libm::sin(psi), libm::cos(psi));
                *a = [SCALE * (c + cp) / s, SCALE * sp / s];
            }
        }
        Bound { cos2, lens, arc }
    }
}

/// The candidates for a triangle whose shortest edge is `p -> q` (the triangle on its
/// left) beside its usual point `usual`: `usual` first, then the arc's positions
/// ([`Bound::new`]).
pub(crate) fn candidates(
    p: [f64; 2],
    q: [f64; 2],
    bound: &Bound,
    usual: [f64; 2],
) -> impl Iterator<Item = [f64; 2]> + '_ {
    let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
    let u = [0.5 * (q[0] - p[0]), 0.5 * (q[1] - p[1])]; // half the edge
    let n = [-u[1], u[0]]; // its left normal, as long
    let arc = bound
        .arc
        .iter()
        .map(move |&[a, b]| [m[0] + a * n[0] + b * u[0], m[1] + a * n[1] + b * u[1]]);
    core::iter::once(usual).chain(arc)
}

/// The point for the triangle of half-edge `e`, below the angle bound, whose shortest
/// edge is `e` and whose usual point is `usual` (see the module docs); `region` is
/// scratch.
pub(crate) fn choose(
    mesh: &Mesh,
    at: &impl Fn(u32) -> [f64; 2],
    is_segment: &impl Fn(u32) -> bool,
    e: u32,
    usual: [f64; 2],
    bound: &Bound,
    region: &mut Region,
) -> [f64; 2] {
    let t = tri(e);
    let b = 3 * t;
    let [pa, pb, pc] = [b, b + 1, b + 2].map(|h| at(mesh.org(h)));
    let (p, q) = (at(mesh.org(e)), at(mesh.dst(e)));
    let pq2 = dist2(p, q);
    let around = Around {
        mesh,
        at,
        is_segment,
    };
    region.start(&around, t);
    let first = First::new([pa, pb, pc], region.first_disk());
    // (bad, near2) of the best so far: fewer bad, then farther.
    let mut best: Option<([f64; 2], Outcome)> = None;
    for x in candidates(p, q, bound, usual) {
        if !x.iter().all(|&c| coordinate_ok(c))
            || !region.clear_of(x, GOOD_RADIUS2 * pq2)
            || !first.holds(x)
        {
            continue;
        }
        // Hopeless: too near a vertex, or no better than the best so far.
        let hopeless = |o: &Outcome| {
            o.near2 < GOOD_RADIUS2 * pq2
                || (o.bad > 0 && o.near2 < FAIR_RADIUS2 * pq2)
                || best
                    .is_some_and(|(_, k)| o.bad > k.bad || (o.bad == k.bad && o.near2 <= k.near2))
        };
        let Some(o) = region.evaluate(&around, x, bound.cos2, bound.lens, &hopeless) else {
            continue;
        };
        if best.is_none_or(|(_, k)| o.bad < k.bad || (o.bad == k.bad && o.near2 > k.near2)) {
            best = Some((x, o));
        }
    }
    best.map_or(usual, |(x, _)| x)
}

/// Whether a point lies in the bad triangle's circumdisk, exactly (a point outside would
/// not retire it): by the floating-point disk where its rounding cannot matter, else by
/// [`in_circle`].
struct First {
    corners: [[f64; 2]; 3],
    disk: ([f64; 2], f64),
    /// The relative error the squared distance to the centre may carry (`INFINITY`:
    /// ask [`in_circle`] always).
    slack: f64,
}

impl First {
    fn new(corners: [[f64; 2]; 3], disk: ([f64; 2], f64)) -> First {
        // The centre is `a` plus an offset whose relative error is a few units of
        // roundoff times the condition of its denominator (the cross product of
        // `b - a` and `c - a`) plus `(|b - a| + |c - a|) / |b - c|` (of its numerators,
        // against the radius); a margin of 45 units on both.
        let [a, b, c] = corners;
        let (bx, by) = (b[0] - a[0], b[1] - a[1]);
        let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
        let cond = ((bx * cy).abs() + (by * cx).abs()) / (bx * cy - by * cx).abs();
        let spread = (libm::sqrt(bx * bx + by * by) + libm::sqrt(cx * cx + cy * cy))
            / libm::sqrt(dist2(b, c));
        let slack = 1e-14 * (cond + spread);
        First {
            corners,
            disk,
            slack: if slack.is_finite() && slack < 1e-3 {
                slack
            } else {
                f64::INFINITY
            },
        }
    }

    fn holds(&self, x: [f64; 2]) -> bool {
        let (centre, r2) = self.disk;
        let d2 = dist2(centre, x);
        if self.slack.is_finite() {
            if d2 < r2 * (1.0 - self.slack) {
                return true;
            }
            if d2 > r2 * (1.0 + self.slack) {
                return false;
            }
        }
        let [a, b, c] = self.corners;
        in_circle(a, b, c, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::predicates::{orient, Orientation};
    use crate::refine::region::tests::{
        find, hull, sin2_min, with_mesh, COS2_30, LENS_30, SKINNY_IN_RING,
    };

    /// The disk holding every candidate of edge `p -> q` (the usual point lies on the
    /// bisector below the arc's top): the petal's circle, `cot α` half-lengths left of the
    /// midpoint, of radius `1 / sin α` half-lengths.
    fn petal_disk(p: [f64; 2], q: [f64; 2], cos2: f64) -> ([f64; 2], f64) {
        let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
        let n = [-0.5 * (q[1] - p[1]), 0.5 * (q[0] - p[0])];
        let (c, s) = (libm::sqrt(cos2), libm::sqrt(1.0 - cos2));
        let half = libm::sqrt(n[0] * n[0] + n[1] * n[1]);
        ([m[0] + c / s * n[0], m[1] + c / s * n[1]], half / s)
    }

    fn bound() -> Bound {
        Bound::new(COS2_30, LENS_30)
    }

    #[test]
    fn candidates_lie_in_the_petal_and_the_arc_sees_the_edge_under_the_bound() {
        let (p, q) = ([0.0, 0.0], [2.0, 0.0]);
        let usual = [1.0, 3.0];
        let b = bound();
        let all: heapless::Vec<[f64; 2], 16> = candidates(p, q, &b, usual).collect();
        assert_eq!(all.len(), 1 + ARC);
        assert_eq!(all[0], usual);
        let (centre, radius) = petal_disk(p, q, COS2_30);
        for (i, &x) in all[1..].iter().enumerate() {
            // Left of p -> q, every angle of p q x at least 30 degrees within the 0.99,
            // and in the petal's disk.
            assert_eq!(orient(p, q, x), Orientation::Ccw);
            let s = sin2_min(p, q, x);
            assert!(s >= 0.24, "candidate {i} at {x:?}: sin^2 {s}");
            assert!(dist2(x, centre) < radius * radius, "{i}: {x:?}");
        }
        // The arc's top is the off-center at 0.99: cot 15 = 3.732 half-lengths up.
        let top = all[1 + SIDE as usize];
        assert!((top[0] - 1.0).abs() < 1e-12);
        assert!(
            (top[1] - 0.99 * (2.0 + 3f64.sqrt())).abs() < 1e-12,
            "{top:?}"
        );
        // The arc's ends: two thirds of the way from the top to where the angle at q
        // (first) and at p (last) is 30 degrees, the positions being symmetric.
        let ang = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
            let (u, w) = ([b[0] - a[0], b[1] - a[1]], [c[0] - a[0], c[1] - a[1]]);
            libm::atan2(u[0] * w[1] - u[1] * w[0], u[0] * w[0] + u[1] * w[1]).to_degrees()
        };
        let (first, last) = (all[1], all[ARC]);
        assert!(ang(q, first, p) > 31.0 && ang(q, first, p) < 60.0);
        assert!((ang(q, first, p) - ang(p, q, last)).abs() < 1e-9);
        assert!((first[0] + last[0] - 2.0).abs() < 1e-12 && (first[1] - last[1]).abs() < 1e-12);
        // With no angle bound there is no arc to stand on.
        assert!(Bound::new(2.0, -1.0).arc.iter().all(|a| *a == [0.0; 2]));
    }

    #[test]
    fn the_first_disk_test_is_exact_near_the_circle() {
        // Points within rounding of the circle through a skinny triangle's corners, and
        // far from it: the float shortcut agrees with in_circle everywhere.
        for corners in [
            [[0.0, 0.0], [1.0, 0.0], [0.5, 4.0]],
            [[0.0, 0.0], [1.0, 0.0], [1.0, 1e-3]],
            [[0.1, 0.3], [1.3, 0.7], [1.3 - 3e-8, 0.7 + 1e-7]],
            [[0.0, 0.0], [1.0, 0.3], [1.0 + 1e-9, 0.3 + 3e-9]],
            [[3.0, 7.0], [3.0 + 1e-6, 7.0], [3.0, 7.0 + 1e-9]],
        ] {
            let [a, b, c] = corners;
            let disk = crate::refine::region::circumdisk(a, b, c);
            let first = First::new(corners, disk);
            let (centre, r2) = disk;
            let r = libm::sqrt(r2);
            for k in 0..400 {
                let phi = f64::from(k) * 0.0157;
                for f in [
                    1.0 - 1e-9,
                    1.0 - 1e-12,
                    1.0 - 1e-15,
                    1.0,
                    1.0 + 1e-15,
                    1.0 + 1e-12,
                    1.0 + 1e-9,
                    0.5,
                    2.0,
                ] {
                    let x = [
                        centre[0] + f * r * libm::cos(phi),
                        centre[1] + f * r * libm::sin(phi),
                    ];
                    assert_eq!(first.holds(x), in_circle(a, b, c, x), "{corners:?} {x:?}");
                }
            }
        }
    }

    #[test]
    fn choose_prefers_a_point_making_no_bad_triangle() {
        // A thin triangle 0 1 2 with its short edge 0 - 1, beside two points that leave
        // one of the off-center's new triangles below 30 degrees (found by a search);
        // a point of the petal's arc beside the bisector makes none.
        let mut pts = [[0.0; 2]; 9];
        pts[..7].copy_from_slice(&SKINNY_IN_RING);
        pts[7..].copy_from_slice(&[[-1.25, 0.5], [2.5, 2.5]]);
        with_mesh(&pts, |mesh| {
            let at = |v: u32| pts[v as usize];
            let is_segment = hull(mesh);
            let t = find(mesh, [0, 1, 2]);
            let e = (3 * t..3 * t + 3).find(|&h| mesh.org(h) == 0).unwrap();
            let usual = [0.5, 0.99 * 0.5 * (2.0 + 3f64.sqrt())];
            let b = bound();
            let mut region = Region::new();
            let x = choose(mesh, &at, &is_segment, e, usual, &b, &mut region);
            let is_segment = hull(mesh);
            // Judged on a region holding every candidate's cavity.
            let around = Around {
                mesh,
                at,
                is_segment,
            };
            region.start(&around, t);
            let mut judge = |x, hopeless: &dyn Fn(&Outcome) -> bool| {
                region.evaluate(&around, x, COS2_30, LENS_30, &|o: &Outcome| hopeless(o))
            };
            let chosen = judge(x, &|_| false).unwrap();
            let was = judge(usual, &|_| false).unwrap();
            assert!(chosen.bad <= was.bad, "{chosen:?} against {was:?}");
            assert_ne!(x, usual, "the off-center makes {was:?}");
            assert!(chosen.near2 >= GOOD_RADIUS2);
            assert!(in_circle(pts[0], pts[1], pts[2], x));
            // Among the candidates none is better by the order.
            for y in candidates(pts[0], pts[1], &b, usual) {
                if !in_circle(pts[0], pts[1], pts[2], y) {
                    continue;
                }
                if let Some(o) = judge(y, &|o| o.near2 < GOOD_RADIUS2) {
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
