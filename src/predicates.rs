//! The one module that talks to `robust` (Shewchuk's adaptive exact predicates).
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
//! float determinant against its forward error bound, with his constants) and call
//! `robust` only when that stage cannot decide.

use robust::Coord;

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
#[inline]
pub fn orient(a: [f64; 2], b: [f64; 2], cc: [f64; 2]) -> Orientation {
    let left = (a[0] - cc[0]) * (b[1] - cc[1]);
    let right = (a[1] - cc[1]) * (b[0] - cc[0]);
    let det = left - right;
    let sum = (left + right).abs();
    let d = if det.abs() > CCW_BOUND * sum {
        det
    } else {
        robust::orient2d(c(a), c(b), c(cc))
    };
    if d > 0.0 {
        Orientation::Ccw
    } else if d < 0.0 {
        Orientation::Cw
    } else {
        Orientation::Collinear
    }
}

/// True when `d` is strictly inside the circumcircle of the counter-clockwise triangle
/// `a, b, c` (exact; cocircular points are not inside).
#[inline]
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
    robust::incircle(c(a), c(b), c(cc), c(d)) > 0.0
}

/// Exact sign of the circle test: `> 0` inside, `0` cocircular, `< 0` outside.
#[inline]
pub fn circle_sign(a: [f64; 2], b: [f64; 2], cc: [f64; 2], d: [f64; 2]) -> i8 {
    let v = robust::incircle(c(a), c(b), c(cc), c(d));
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
    m == 0.0 || (crate::MIN_COORDINATE..=crate::MAX_COORDINATE).contains(&m)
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

    #[test]
    fn between() {
        assert!(strictly_between([0.0, 0.0], [2.0, 2.0], [1.0, 1.0]));
        assert!(!strictly_between([0.0, 0.0], [2.0, 2.0], [2.0, 2.0]));
        assert!(strictly_between([0.0, 3.0], [0.0, 1.0], [0.0, 2.0]));
    }

    #[test]
    fn ranges() {
        assert!(coordinate_ok(0.0));
        assert!(coordinate_ok(6.0e6));
        assert!(!coordinate_ok(1e300));
        assert!(!coordinate_ok(1e-300));
    }
}
