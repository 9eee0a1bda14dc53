//! The exact predicates: float filters, then exact stages of their own
//! (`geom/exact.rs`); `robust` (Shewchuk's adaptive predicates) only for
//! [`orient_value`]'s accurate value.
//!
//! Sign convention: [`orient`]`(a, b, c)` is [`Orientation::Ccw`] when `c` lies to the
//! left of the directed line `a -> b` (the triangle `a, b, c` is counter-clockwise in a
//! y-up frame); [`in_circle`]`(a, b, c, d)` is true when `d` lies strictly inside the
//! circle through the counter-clockwise triangle `a, b, c`. Both are exact for every
//! input whose coordinates are 0 or between [`crate::MIN_COORDINATE`] and
//! [`crate::MAX_COORDINATE`] in magnitude: there no intermediate product of the
//! expansions can overflow or underflow. No other module compares raw determinants.
//!
//! `orient` and `in_circle` inline the first stage of Shewchuk's adaptive tests (the
//! float determinant against its forward error bound, with his constants). When that
//! stage cannot decide, `orient` first tries its differences: when all four are exact in
//! doubles (nearby points, the usual near-degenerate case), Dekker's product decides the
//! sign in some 40 float operations. Then, when every coordinate is an integer below 2^29
//! in magnitude, the determinant is evaluated exactly in `i128`; otherwise in fixed-point
//! integers as wide as the coordinates need (`geom/exact.rs`). Under feature `compact` (firmware's) the two
//! are called instead of inlined: the same answers from less code.

use crate::geom::exact;
use robust::Coord;

/// Smallest non-zero coordinate magnitude accepted: below it the exact predicates could
/// underflow (2^-190).
pub const MIN_COORDINATE: f64 = f64::from_bits((1023 - 190) << 52);
/// Largest coordinate magnitude accepted: above it the exact predicates could overflow
/// (2^250).
pub const MAX_COORDINATE: f64 = f64::from_bits((1023 + 250) << 52);

/// Side of a directed line a point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// Left of the line: counter-clockwise turn.
    Ccw,
    /// Right of the line: clockwise turn.
    Cw,
    /// On the line.
    Collinear,
}

#[inline(always)]
fn c(p: [f64; 2]) -> Coord<f64> {
    Coord { x: p[0], y: p[1] }
}

/// Shewchuk's epsilon: half an ulp of 1 (2^-53).
const EPSILON: f64 = f64::EPSILON / 2.0;
/// Forward error bound of the float orientation determinant, relative to the sum of the
/// magnitudes of its two products (Shewchuk 1997, `ccwerrboundA`).
const CCW_BOUND: f64 = (3.0 + 16.0 * EPSILON) * EPSILON;
/// Forward error bound of the float in-circle determinant, relative to its permanent
/// (Shewchuk 1997, `iccerrboundA`).
const ICC_BOUND: f64 = (10.0 + 96.0 * EPSILON) * EPSILON;

/// Exact orientation of `c` relative to the directed line `a -> b`.
///
/// The float determinant decides when it is farther from zero than its error bound (the
/// first, inlined stage of Shewchuk's adaptive test); otherwise `robust` decides exactly.
#[cfg_attr(not(feature = "compact"), inline(always))]
#[cfg_attr(feature = "compact", inline(never))]
pub fn orient(a: [f64; 2], b: [f64; 2], cc: [f64; 2]) -> Orientation {
    let left = (a[0] - cc[0]) * (b[1] - cc[1]);
    let right = (a[1] - cc[1]) * (b[0] - cc[0]);
    let det = left - right;
    let sum = (left + right).abs();
    let d = if det.abs() > CCW_BOUND * sum {
        det
    } else {
        orient_slow(a, b, cc, det, sum)
    };
    if d > 0.0 {
        Orientation::Ccw
    } else if d < 0.0 {
        Orientation::Cw
    } else {
        Orientation::Collinear
    }
}

/// Do segments `p q` and `r s` cross at a point inside both (exact)?
pub fn segments_cross(p: [f64; 2], q: [f64; 2], r: [f64; 2], s: [f64; 2]) -> bool {
    let (o1, o2) = (orient(r, s, p), orient(r, s, q));
    if o1 == Orientation::Collinear || o2 == Orientation::Collinear || o1 == o2 {
        return false;
    }
    let (o3, o4) = (orient(p, q, r), orient(p, q, s));
    o3 != Orientation::Collinear && o4 != Orientation::Collinear && o3 != o4
}

/// Twice the signed area of `a, b, c` (positive counter-clockwise), from `robust`'s
/// adaptive evaluation: the sign is exact, and the magnitude is accurate to a few units in
/// the last place except when the float evaluation nearly cancels (the adaptive stages
/// then return a closer value). For intersection points, not for decisions.
pub fn orient_value(a: [f64; 2], b: [f64; 2], cc: [f64; 2]) -> f64 {
    robust::orient2d(c(a), c(b), c(cc))
}

/// [`orient`] when the float filter cannot decide: exact in floats for small integers
/// with a small permanent, else by exact differences (not under `compact`), else in
/// `i128` for small integers, else in [`exact`]'s integers.
#[inline(never)]
fn orient_slow(a: [f64; 2], b: [f64; 2], cc: [f64; 2], det: f64, sum: f64) -> f64 {
    if sum < EXACT && small_integers(&[a, b, cc]) {
        return det;
    }
    // A shortcut to the same signs as the stages after it: firmware's `compact` builds
    // leave it out.
    #[cfg(not(feature = "compact"))]
    if let Some(sign) = orient_exact_differences(a, b, cc) {
        return sign;
    }
    // (Outside the range, where nothing is exact, the float determinant.)
    orient_small_integers(a, b, cc).unwrap_or_else(|| exact::orient_sign(a, b, cc).unwrap_or(det))
}

/// The exact sign of the orientation determinant `acx * bcy - acy * bcx` when its four
/// differences are exact in doubles (as they are between nearby points, by Sterbenz's
/// lemma, and where the filter fails most: points on or next to a line through their
/// neighbours), else `None`. Each product is split into its rounded value and its exact
/// error (Dekker's product); rounding is monotonic, so unequal rounded products order the
/// exact ones, and equal ones leave the difference of the errors, whose float sign is
/// exact. Some 40 float operations, against the full exact stage's hundreds.
#[cfg(not(feature = "compact"))]
#[inline(never)]
fn orient_exact_differences(a: [f64; 2], b: [f64; 2], cc: [f64; 2]) -> Option<f64> {
    let ds = [
        exact_diff(a[0], cc[0])?,
        exact_diff(b[1], cc[1])?,
        exact_diff(a[1], cc[1])?,
        exact_diff(b[0], cc[0])?,
    ];
    // Where Dekker's split and product neither overflow nor lose their error below the
    // normal range.
    const LIMIT: f64 = f64::from_bits((1023 + 400) << 52);
    if ds
        .iter()
        .any(|&d| d != 0.0 && !(1.0 / LIMIT..=LIMIT).contains(&d.abs()))
    {
        return None;
    }
    let (p, ep) = two_product(ds[0], ds[1]);
    let (q, eq) = two_product(ds[2], ds[3]);
    Some(if p != q { p - q } else { ep - eq })
}

/// `x - y` when it is exact in doubles (its rounding error, Knuth's two-difference tail,
/// is zero), else `None`.
#[cfg(not(feature = "compact"))]
#[inline(always)]
fn exact_diff(x: f64, y: f64) -> Option<f64> {
    let d = x - y;
    let bv = x - d;
    let av = d + bv;
    ((x - av) + (bv - y) == 0.0).then_some(d)
}

/// `x * y` as its rounded value and the exact error (`x * y = p + e` exactly), by
/// Veltkamp's split of each factor into 26-bit halves (Dekker, 1971).
#[cfg(not(feature = "compact"))]
#[inline(always)]
fn two_product(x: f64, y: f64) -> (f64, f64) {
    let split = |v: f64| {
        let c = 134_217_729.0 * v; // 2^27 + 1
        let hi = c - (c - v);
        (hi, v - hi)
    };
    let p = x * y;
    let ((xh, xl), (yh, yl)) = (split(x), split(y));
    let e = ((xh * yh - p) + xh * yl + xl * yh) + xl * yl;
    (p, e)
}

/// True when `d` is inside the circumcircle of the counter-clockwise triangle `a, b, c`:
/// exact, and when the four points are cocircular decided by the symbolic perturbation of
/// [`cocircular_inside`], so that no four points are ever cocircular and the (constrained)
/// Delaunay triangulation is unique, whatever the insertion order or partition.
#[cfg_attr(not(feature = "compact"), inline(always))]
#[cfg_attr(feature = "compact", inline(never))]
pub fn in_circle(a: [f64; 2], b: [f64; 2], cc: [f64; 2], d: [f64; 2]) -> bool {
    let (adx, ady) = (a[0] - d[0], a[1] - d[1]);
    let (bdx, bdy) = (b[0] - d[0], b[1] - d[1]);
    let (cdx, cdy) = (cc[0] - d[0], cc[1] - d[1]);
    let (bc, cb) = (bdx * cdy, cdx * bdy);
    let (ca, ac) = (cdx * ady, adx * cdy);
    let (ab, ba) = (adx * bdy, bdx * ady);
    let alift = adx * adx + ady * ady;
    let blift = bdx * bdx + bdy * bdy;
    let clift = cdx * cdx + cdy * cdy;
    let det = alift * (bc - cb) + blift * (ca - ac) + clift * (ab - ba);
    let permanent = (bc.abs() + cb.abs()) * alift
        + (ca.abs() + ac.abs()) * blift
        + (ab.abs() + ba.abs()) * clift;
    if det.abs() > ICC_BOUND * permanent {
        return det > 0.0;
    }
    in_circle_slow(a, b, cc, d, det, permanent)
}

/// [`in_circle`] when the float filter cannot decide (see [`orient_slow`]).
#[inline(never)]
fn in_circle_slow(
    a: [f64; 2],
    b: [f64; 2],
    cc: [f64; 2],
    d: [f64; 2],
    det: f64,
    permanent: f64,
) -> bool {
    let exact = if permanent < EXACT && small_integers(&[a, b, cc, d]) {
        det
    } else if let Some(sign) = in_circle_small_integers(a, b, cc, d) {
        sign
    } else {
        exact::in_circle_sign(a, b, cc, d).unwrap_or(det)
    };
    if exact != 0.0 {
        return exact > 0.0;
    }
    cocircular_inside(a, b, cc, d)
}

/// The tie rule: is `d`, exactly on the circle through the counter-clockwise triangle
/// `a, b, c`, inside it once the points are perturbed symbolically?
///
/// This is the perturbation of Devillers and Teillaud (*Perturbations and vertex removal
/// in a 3D Delaunay triangulation*, SODA 2003) that CGAL's `Triangulation_2` applies
/// (`side_of_oriented_circle` with `perturb`): each point's lifted height is raised by an
/// infinitesimal that grows with its rank in lexicographic `(x, y)` order. The largest
/// point's term dominates; its cofactor is the orientation of the other three, and when
/// that is zero the next point's decides. It depends on the four coordinates alone, never
/// on indices or insertion order, so every triangulation built with it is the same one.
#[inline(never)]
pub fn cocircular_inside(a: [f64; 2], b: [f64; 2], cc: [f64; 2], d: [f64; 2]) -> bool {
    // Which point is largest, then second largest: an insertion sort of four indices.
    let pts = [a, b, cc, d];
    let mut rank = [0usize, 1, 2, 3];
    for i in 1..4 {
        let mut j = i;
        while j > 0 && lex_less(pts[rank[j]], pts[rank[j - 1]]) {
            rank.swap(j, j - 1);
            j -= 1;
        }
    }
    for &top in rank[1..].iter().rev() {
        // The cofactor of the perturbation of `pts[top]`: the triangle with `d` in its
        // place (for `d` itself, the triangle `a b c`, counter-clockwise: outside).
        let o = match top {
            3 => return false,
            2 => orient(a, b, d),
            1 => orient(a, d, cc),
            _ => orient(d, b, cc),
        };
        if o != Orientation::Collinear {
            return o == Orientation::Ccw;
        }
    }
    false
}

/// Integers below this are exact in `f64`. With [`small_integers`] every difference,
/// product and sum of a determinant is an integer no larger than its permanent, so a
/// permanent below this makes the float determinant exact: the lattice's cocircular cells
/// are decided without the `i128` path.
const EXACT: f64 = (1u64 << 53) as f64;

/// Below this magnitude an integral coordinate's differences are exact integers under
/// 2^30, so the determinants below fit in `i128` without overflow.
const SMALL: f64 = (1u64 << 29) as f64;

/// Every coordinate an integer below [`SMALL`] in magnitude: then the float differences
/// are exact and the determinants can be evaluated exactly in integers. This is the
/// common case where the float filter fails: lattices, and survey data in integer units.
#[inline]
fn small_integers(ps: &[[f64; 2]]) -> bool {
    ps.iter()
        .flatten()
        .all(|&v| v.abs() < SMALL && v == libm::trunc(v))
}

/// Exact orientation determinant's sign for small integer coordinates, else `None`.
#[inline(never)]
fn orient_small_integers(a: [f64; 2], b: [f64; 2], cc: [f64; 2]) -> Option<f64> {
    if !small_integers(&[a, b, cc]) {
        return None;
    }
    let i = |v: f64| v as i64 as i128;
    let det = i(a[0] - cc[0]) * i(b[1] - cc[1]) - i(a[1] - cc[1]) * i(b[0] - cc[0]);
    Some(det.signum() as f64)
}

/// Exact in-circle determinant's sign for small integer coordinates, else `None`.
#[inline(never)]
fn in_circle_small_integers(a: [f64; 2], b: [f64; 2], cc: [f64; 2], d: [f64; 2]) -> Option<f64> {
    if !small_integers(&[a, b, cc, d]) {
        return None;
    }
    let i = |v: f64| v as i64 as i128;
    let (adx, ady) = (i(a[0] - d[0]), i(a[1] - d[1]));
    let (bdx, bdy) = (i(b[0] - d[0]), i(b[1] - d[1]));
    let (cdx, cdy) = (i(cc[0] - d[0]), i(cc[1] - d[1]));
    let det = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy)
        + (bdx * bdx + bdy * bdy) * (cdx * ady - adx * cdy)
        + (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
    Some(det.signum() as f64)
}

/// Exact sign of the circle test: `> 0` inside, `0` cocircular, `< 0` outside (for
/// coordinates in the range; outside it, where nothing is exact, 0).
#[inline]
pub fn circle_sign(a: [f64; 2], b: [f64; 2], cc: [f64; 2], d: [f64; 2]) -> i8 {
    let v = in_circle_small_integers(a, b, cc, d)
        .or_else(|| exact::in_circle_sign(a, b, cc, d))
        .unwrap_or(0.0);
    if v > 0.0 {
        1
    } else if v < 0.0 {
        -1
    } else {
        0
    }
}

/// Lexicographic order on `(x, y)`: exact, used for extreme vertices and for ordering
/// collinear points along a line.
#[inline]
pub fn lex_less(a: [f64; 2], b: [f64; 2]) -> bool {
    a[0] < b[0] || (a[0] == b[0] && a[1] < b[1])
}

/// For `c` collinear with `a` and `b`: true when `c` lies strictly between them.
#[inline]
pub fn strictly_between(a: [f64; 2], b: [f64; 2], cc: [f64; 2]) -> bool {
    if a[0] != b[0] {
        (a[0] < cc[0] && cc[0] < b[0]) || (b[0] < cc[0] && cc[0] < a[0])
    } else {
        (a[1] < cc[1] && cc[1] < b[1]) || (b[1] < cc[1] && cc[1] < a[1])
    }
}

/// True when a coordinate is in the exact range of the predicates.
#[inline]
pub fn coordinate_ok(v: f64) -> bool {
    let m = v.abs();
    m == 0.0 || (MIN_COORDINATE..=MAX_COORDINATE).contains(&m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_signs() {
        assert_eq!(orient([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]), Orientation::Ccw);
        assert_eq!(orient([0.0, 0.0], [1.0, 0.0], [0.0, -1.0]), Orientation::Cw);
        assert_eq!(
            orient([0.0, 0.0], [1.0, 1.0], [3.0, 3.0]),
            Orientation::Collinear
        );
    }

    #[test]
    fn orientation_is_exact_near_degeneracy() {
        // 0.1 + 0.2 style rounding: the naive determinant is wrong here.
        let a = [0.5, 0.5];
        let b = [12.0, 12.0];
        let c = [24.0, 24.0 + f64::EPSILON * 32.0];
        assert_eq!(orient(a, b, c), Orientation::Ccw);
        assert_eq!(orient(a, b, [24.0, 24.0]), Orientation::Collinear);
    }

    #[test]
    fn circle() {
        let (a, b, c) = ([0.0, 0.0], [2.0, 0.0], [0.0, 2.0]);
        assert!(in_circle(a, b, c, [1.0, 1.0]));
        assert!(!in_circle(a, b, c, [2.0, 2.0])); // cocircular
        assert_eq!(circle_sign(a, b, c, [2.0, 2.0]), 0);
        assert!(!in_circle(a, b, c, [3.0, 3.0]));
    }

    /// Of the two diagonals of a cocircular quadrilateral, the tie rule makes exactly one
    /// legal: both triangles on the other one see the fourth point inside.
    #[test]
    fn ties_pick_one_diagonal() {
        let mut s = 99u64;
        let mut r = |m: u64| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % m) as f64
        };
        let mut checked = 0;
        for _ in 0..4000 {
            // Four corners of an axis-parallel rectangle, or a rotated square: cocircular.
            let (x, y, w, h) = (r(7) - 3.0, r(7) - 3.0, r(4) + 1.0, r(4) + 1.0);
            let q = if r(2) == 0.0 {
                [[x, y], [x + w, y], [x + w, y + h], [x, y + h]]
            } else {
                [[x, y], [x + w, y + w], [x, y + 2.0 * w], [x - w, y + w]]
            };
            assert_eq!(circle_sign(q[0], q[1], q[2], q[3]), 0);
            // Diagonal q0-q2: triangles (q0 q1 q2) + q3 and (q0 q2 q3) + q1.
            let flip02 = in_circle(q[0], q[1], q[2], q[3]);
            assert_eq!(flip02, in_circle(q[0], q[2], q[3], q[1]), "{q:?}");
            // Diagonal q1-q3: triangles (q1 q2 q3) + q0 and (q1 q3 q0) + q2.
            let flip13 = in_circle(q[1], q[2], q[3], q[0]);
            assert_eq!(flip13, in_circle(q[1], q[3], q[0], q[2]), "{q:?}");
            assert_ne!(flip02, flip13, "{q:?}");
            // Rotating a triangle's vertices does not change the answer.
            assert_eq!(flip02, in_circle(q[1], q[2], q[0], q[3]), "{q:?}");
            checked += 1;
        }
        assert_eq!(checked, 4000);
    }

    #[test]
    fn between() {
        assert!(strictly_between([0.0, 0.0], [2.0, 2.0], [1.0, 1.0]));
        assert!(!strictly_between([0.0, 0.0], [2.0, 2.0], [2.0, 2.0]));
        assert!(strictly_between([0.0, 3.0], [0.0, 1.0], [0.0, 2.0]));
    }

    #[test]
    fn integer_path_agrees_with_robust() {
        let mut s = 12345u64;
        let mut r = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            ((s % 9) as f64 - 4.0) * if s.is_multiple_of(5) { 1e8 } else { 1.0 }
        };
        for _ in 0..20000 {
            let p: [[f64; 2]; 4] = core::array::from_fn(|_| [r(), r()]);
            let o = robust::orient2d(c(p[0]), c(p[1]), c(p[2]));
            if let Some(x) = orient_small_integers(p[0], p[1], p[2]) {
                assert_eq!(x, o.signum() * f64::from(o != 0.0), "{p:?}");
            }
            let ic = robust::incircle(c(p[0]), c(p[1]), c(p[2]), c(p[3]));
            if let Some(x) = in_circle_small_integers(p[0], p[1], p[2], p[3]) {
                assert_eq!(x, ic.signum() * f64::from(ic != 0.0), "{p:?}");
            }
            // The public tests, whichever path decides (float, exact float, i128, robust).
            let want = if o > 0.0 {
                Orientation::Ccw
            } else if o < 0.0 {
                Orientation::Cw
            } else {
                Orientation::Collinear
            };
            assert_eq!(orient(p[0], p[1], p[2]), want, "{p:?}");
            if want == Orientation::Ccw {
                let tie = ic == 0.0 && cocircular_inside(p[0], p[1], p[2], p[3]);
                assert_eq!(in_circle(p[0], p[1], p[2], p[3]), ic > 0.0 || tie, "{p:?}");
            }
        }
        assert!(orient_small_integers([0.5, 0.0], [1.0, 1.0], [2.0, 2.0]).is_none());
        assert!(orient_small_integers([1e12, 0.0], [1.0, 1.0], [2.0, 2.0]).is_none());
    }

    #[test]
    fn ranges() {
        assert!(coordinate_ok(0.0));
        assert!(coordinate_ok(6.0e6));
        assert!(!coordinate_ok(1e300));
        assert!(!coordinate_ok(1e-300));
    }

    #[cfg(not(feature = "compact"))]
    /// Points on or within a few ulps of the line through two others, at scales from
    /// 2^-60 to 2^60 and offsets from the origin: the exact-difference stage gives the
    /// sign `robust` gives whenever it answers, and it answers for most of them.
    #[test]
    fn exact_differences_agree_with_robust_near_a_line() {
        let sign = |v: f64| v.signum() * f64::from(v != 0.0);
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let nudge = |v: f64, k: i64| f64::from_bits((v.to_bits() as i64 + k) as u64);
        let (mut answered, mut zero, cases) = (0, 0, 40_000);
        for i in 0..cases {
            let scale = libm::exp2(f64::from(i % 121) - 60.0);
            let off = (next() - 0.5) * 1e3 * scale;
            let a = [off + next() * scale, off + next() * scale];
            let b = [off + next() * scale, off + next() * scale];
            let t = next() * 2.0 - 0.5;
            let on = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let k = (i as i64 % 5) - 2;
            let mut c = [nudge(on[0], k), nudge(on[1], (i as i64 / 5) % 3 - 1)];
            let (mut a, mut b) = (a, b);
            if i % 7 == 0 {
                // Exactly on a line: a horizontal one, or one through points of a grid
                // of step `scale / 8` (exact in doubles).
                if i % 2 == 0 {
                    (b[1], c[1]) = (a[1], a[1]);
                } else {
                    let g = |v: f64| libm::round(v / scale * 8.0) * scale / 8.0;
                    let (x, y) = (g(a[0]), g(a[1]));
                    let (dx, dy) = (f64::from(i % 9 + 1), f64::from(i % 4) - 1.5);
                    let h = scale / 8.0;
                    a = [x, y];
                    b = [x + 3.0 * dx * h, y + 3.0 * dy * h];
                    c = [x + dx * h, y + dy * h];
                }
            }
            let want = sign(robust::orient2d(
                Coord { x: a[0], y: a[1] },
                Coord { x: b[0], y: b[1] },
                Coord { x: c[0], y: c[1] },
            ));
            if let Some(v) = orient_exact_differences(a, b, c) {
                assert_eq!(sign(v), want, "{a:?} {b:?} {c:?}");
                answered += 1;
                zero += usize::from(want == 0.0);
            }
            let got = match orient(a, b, c) {
                Orientation::Ccw => 1.0,
                Orientation::Cw => -1.0,
                Orientation::Collinear => 0.0,
            };
            assert_eq!(got, want, "{a:?} {b:?} {c:?}");
        }
        assert!(answered > cases / 2, "answered {answered} of {cases}");
        assert!(zero > 100, "exactly collinear: {zero}");
    }
}
