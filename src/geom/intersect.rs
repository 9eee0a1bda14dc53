//! Where two crossing segments meet, as one rounded point.
//!
//! For segments `p q` and `r s` whose interiors cross, the intersection is
//! `p + t (q - p)` with `t = A(r, s, p) / (A(r, s, p) - A(r, s, q))`, `A` the signed area.
//! Everything is evaluated in double-double arithmetic ([`dd`](crate::geom::dd), about 106
//! bits), from the nearer end (`t <= 1/2` from `p`, else from `q` with its own fraction),
//! and rounded once to doubles; then clamped, coordinate by coordinate, into the box both
//! segments share, so the point never leaves either segment's box. When a double within
//! two ulps lies exactly on both lines (exact `orient`), that double is the exact
//! intersection and is taken: crossings that are representable come out exact.
//!
//! Error: the double-double value is within about `2^-100 |q - p|` of the exact
//! intersection (less where the lines are nearly parallel and the areas cancel), so the
//! result is the correctly rounded intersection except in near-ties. The tests measure it
//! against exact rational arithmetic.

use crate::geom::dd::{area, Dd};
use crate::geom::predicates::{orient, strictly_between, Orientation};

/// Where segments `a b` and `e f` touch: the end of one that lies on the other (exact),
/// when they do not lie on one line. `None` when no end lies on the other segment.
///
/// Pieces of the segments run from rounded added points, so two pieces may cross beside a
/// vertex where one segment ends on the other; that vertex is where they meet.
pub(crate) fn touching(a: [f64; 2], b: [f64; 2], e: [f64; 2], f: [f64; 2]) -> Option<[f64; 2]> {
    let on = |p: [f64; 2], q: [f64; 2], x: [f64; 2]| {
        orient(p, q, x) == Orientation::Collinear && (x == p || x == q || strictly_between(p, q, x))
    };
    if orient(a, b, e) == Orientation::Collinear && orient(a, b, f) == Orientation::Collinear {
        return None;
    }
    [(a, b, e), (a, b, f), (e, f, a), (e, f, b)]
        .into_iter()
        .find(|&(p, q, x)| on(p, q, x))
        .map(|(_, _, x)| x)
}

/// Is `x` in the box of `p` and `q` (closed)?
pub(crate) fn in_box(x: [f64; 2], p: [f64; 2], q: [f64; 2]) -> bool {
    (0..2).all(|i| p[i].min(q[i]) <= x[i] && x[i] <= p[i].max(q[i]))
}

/// The intersection of `p q` and `r s`, which cross at a point inside both.
pub(crate) fn crossing(p: [f64; 2], q: [f64; 2], r: [f64; 2], s: [f64; 2]) -> [f64; 2] {
    let a = area(r, s, p);
    let b = area(r, s, q);
    let at = |from: [f64; 2], to: [f64; 2], t: Dd| {
        let c = |i: usize| {
            Dd::from(from[i])
                .add(t.mul(Dd::diff(to[i], from[i])))
                .round()
        };
        [c(0), c(1)]
    };
    // From the nearer end, each fraction computed from the areas directly.
    let t = a.div(a.sub(b));
    let x = if t.hi.is_finite() && t.hi <= 0.5 {
        at(p, q, t)
    } else {
        let u = b.div(b.sub(a));
        if u.hi.is_finite() {
            at(q, p, u)
        } else {
            // The areas cannot both vanish for a proper crossing; keep a point on `p q`.
            at(p, q, Dd::from(0.5))
        }
    };
    let mut out = [0.0; 2];
    for i in 0..2 {
        let lo = p[i].min(q[i]).max(r[i].min(s[i]));
        let hi = p[i].max(q[i]).min(r[i].max(s[i]));
        out[i] = if lo <= hi { x[i].clamp(lo, hi) } else { x[i] };
    }
    exact_nearby(p, q, r, s, out)
}

/// When a double within two ulps of `x` (in each coordinate) lies exactly on both lines,
/// it is the exact intersection: return it. Two crossing lines meet in one point, so
/// crossings that are exactly representable come out exact.
fn exact_nearby(p: [f64; 2], q: [f64; 2], r: [f64; 2], s: [f64; 2], x: [f64; 2]) -> [f64; 2] {
    let on = |c: [f64; 2]| {
        orient(p, q, c) == Orientation::Collinear && orient(r, s, c) == Orientation::Collinear
    };
    if on(x) {
        return x;
    }
    let steps = |v: f64| {
        let (d, u) = (next_down(v), next_up(v));
        [v, d, u, next_down(d), next_up(u)]
    };
    for cx in steps(x[0]) {
        for cy in steps(x[1]) {
            if on([cx, cy]) {
                return [cx, cy];
            }
        }
    }
    x
}

pub(crate) fn next_up(v: f64) -> f64 {
    if v.is_nan() || v == f64::INFINITY {
        return v;
    }
    if v == 0.0 {
        return f64::from_bits(1);
    }
    let b = v.to_bits();
    f64::from_bits(if v > 0.0 { b + 1 } else { b - 1 })
}

pub(crate) fn next_down(v: f64) -> f64 {
    -next_up(-v)
}

/// Where `x` lies along `p -> q`, as a fraction in `[0, 1]` (by the longer coordinate).
pub(crate) fn fraction(p: [f64; 2], q: [f64; 2], x: [f64; 2]) -> f64 {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let t = if dx.abs() >= dy.abs() {
        (x[0] - p[0]) / dx
    } else {
        (x[1] - p[1]) / dy
    };
    if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Squared distance.
pub(crate) fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    dx * dx + dy * dy
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact intersection of integer segments as a rational `(nx / d, ny / d)`.
    fn exact(p: [i64; 2], q: [i64; 2], r: [i64; 2], s: [i64; 2]) -> (i128, i128, i128) {
        let area = |a: [i64; 2], b: [i64; 2], c: [i64; 2]| -> i128 {
            (a[0] - c[0]) as i128 * (b[1] - c[1]) as i128
                - (a[1] - c[1]) as i128 * (b[0] - c[0]) as i128
        };
        let (a, b) = (area(r, s, p), area(r, s, q));
        let d = a - b;
        let nx = p[0] as i128 * d + a * (q[0] - p[0]) as i128;
        let ny = p[1] as i128 * d + a * (q[1] - p[1]) as i128;
        (nx, ny, d)
    }

    #[test]
    fn crossings_are_within_a_few_ulps_of_exact() {
        let mut seed = 0x1234_5678_9abc_def0u64;
        let mut next = |m: i64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % (2 * m as u64)) as i64 - m
        };
        let m = 1 << 26;
        let mut worst = 0.0f64;
        let mut tested = 0;
        while tested < 20_000 {
            let pts: [[i64; 2]; 4] = core::array::from_fn(|_| [next(m), next(m)]);
            let f = |a: [i64; 2]| [a[0] as f64, a[1] as f64];
            let [p, q, r, s] = pts.map(f);
            use crate::geom::predicates::{orient, Orientation};
            let o = [
                orient(r, s, p),
                orient(r, s, q),
                orient(p, q, r),
                orient(p, q, s),
            ];
            if o.contains(&Orientation::Collinear) || o[0] == o[1] || o[2] == o[3] {
                continue;
            }
            tested += 1;
            let x = crossing(p, q, r, s);
            let (nx, ny, d) = exact(pts[0], pts[1], pts[2], pts[3]);
            // |x - n / d| in units of |q - p| eps, computed in f64 from exact residues.
            let ex = (x[0] * d as f64 - nx as f64) / d as f64;
            let ey = (x[1] * d as f64 - ny as f64) / d as f64;
            // In units of eps (|q - p| + |x|): the bound's two terms (and the residue's own
            // rounding, an ulp of |x|).
            let len = dist2(p, q).sqrt();
            let size = x[0].abs().max(x[1].abs());
            let err = (ex * ex + ey * ey).sqrt() / (f64::EPSILON * (len + size));
            worst = worst.max(err);
        }
        assert!(worst < 4.0, "worst error {worst} eps (|q - p| + |x|)");
    }

    #[test]
    fn representable_crossings_are_exact_in_either_order() {
        // (1, 9)-(1, 1) and (5, 6)-(0, 1) meet at (1, 2).
        let (p, q, r, s) = ([1.0, 9.0], [1.0, 1.0], [5.0, 6.0], [0.0, 1.0]);
        assert_eq!(crossing(p, q, r, s), [1.0, 2.0]);
        assert_eq!(crossing(r, s, p, q), [1.0, 2.0]);
        assert_eq!(crossing(q, p, s, r), [1.0, 2.0]);
        // Lattice crossings of slopes 0, 1 and -1 at half-integers.
        let mut seed = 7u64;
        for _ in 0..10_000 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let k = |sh: u32| ((seed >> sh) % 64) as f64;
            let (cx, cy, a, b) = (k(1), k(9), k(17) + 1.0, k(25) + 1.0);
            let (c, d) = (k(33) + 1.0, k(41) + 1.0);
            // Through (cx + 0.5, cy + 0.5): a slope-1 segment and a slope -1 one.
            let m = [cx + 0.5, cy + 0.5];
            let p = [m[0] - a, m[1] - a];
            let q = [m[0] + b, m[1] + b];
            let r = [m[0] - c, m[1] + c];
            let s = [m[0] + d, m[1] - d];
            assert_eq!(crossing(p, q, r, s), m);
            assert_eq!(crossing(s, r, q, p), m);
        }
    }

    #[test]
    fn the_point_stays_in_both_boxes() {
        let x = crossing([0.0, 0.0], [1.0, 1e-300], [0.5, -1.0], [0.5, 1.0]);
        assert!(x[0] == 0.5 && x[1] >= 0.0 && x[1] <= 1e-300);
    }

    #[test]
    fn segments_touch_where_one_ends_on_the_other() {
        let (a, b) = ([-3e39, 2e39], [3e39, -2e39]);
        // (0, 0) lies exactly on a b: a segment ending there touches it there, either way.
        for (e, f) in [([0.0, 0.0], [2e39, 1e38]), ([2e39, 1e38], [0.0, 0.0])] {
            assert_eq!(touching(a, b, e, f), Some([0.0, 0.0]));
            assert_eq!(touching(e, f, a, b), Some([0.0, 0.0]));
        }
        // A shared end.
        assert_eq!(touching(a, b, b, [0.0, 5.0]), Some(b));
        // Crossing interiors, apart, or on one line (overlapping or not): no end on the other.
        let (p, q) = ([1.0, 9.0], [1.0, 1.0]);
        assert_eq!(touching(p, q, [5.0, 6.0], [0.0, 1.0]), None);
        assert_eq!(touching(p, q, [2.0, 0.0], [3.0, 5.0]), None);
        assert_eq!(touching(p, q, [1.0, 5.0], [1.0, 12.0]), None);
        assert_eq!(touching(p, q, [1.0, 9.0], [1.0, 12.0]), None);
        // An end on the other's line but beyond it.
        assert_eq!(touching(p, q, [1.0, 10.0], [4.0, 10.0]), None);
        // Boxes are closed.
        assert!(in_box([1.0, 2.0], p, q) && in_box(q, p, q) && !in_box([1.5, 2.0], p, q));
    }
}
