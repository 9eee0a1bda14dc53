//! Where two crossing segments meet, as one rounded point.
//!
//! For segments `p q` and `r s` whose interiors cross, the intersection is
//! `p + t (q - p)` with `t = A(r, s, p) / (A(r, s, p) - A(r, s, q))`, `A` the signed area
//! ([`orient_value`]: exact sign, accurate magnitude). It is evaluated from the nearer end
//! (`t <= 1/2` from `p`, else from `q`) and clamped, coordinate by coordinate, into the
//! box both segments share, so the point never leaves either segment's box.
//!
//! Error: with the areas accurate to a relative `k eps`, the point is within about
//! `(k + 2) eps |q - p|` of the exact intersection, plus the final rounding of each
//! coordinate (`eps = 2^-52`). The test below measures under `4 eps (|q - p| + |x|)`
//! against exact rational arithmetic on 20,000 random integer crossings.

use crate::predicates::orient_value;

/// The intersection of `p q` and `r s`, which cross at a point inside both.
pub(crate) fn crossing(p: [f64; 2], q: [f64; 2], r: [f64; 2], s: [f64; 2]) -> [f64; 2] {
    let a = orient_value(r, s, p);
    let b = orient_value(r, s, q);
    let t = a / (a - b);
    let at = |from: [f64; 2], to: [f64; 2], t: f64| {
        [
            from[0] + t * (to[0] - from[0]),
            from[1] + t * (to[1] - from[1]),
        ]
    };
    let x = if t.is_finite() && t <= 0.5 {
        at(p, q, t.max(0.0))
    } else if t.is_finite() {
        at(q, p, (1.0 - t).max(0.0))
    } else {
        // The areas cannot both vanish for a proper crossing; keep a point on `p q`.
        at(p, q, 0.5)
    };
    let mut out = [0.0; 2];
    for i in 0..2 {
        let lo = p[i].min(q[i]).max(r[i].min(s[i]));
        let hi = p[i].max(q[i]).min(r[i].max(s[i]));
        out[i] = if lo <= hi { x[i].clamp(lo, hi) } else { x[i] };
    }
    out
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
            use crate::predicates::{orient, Orientation};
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
    fn the_point_stays_in_both_boxes() {
        let x = crossing([0.0, 0.0], [1.0, 1e-300], [0.5, -1.0], [0.5, 1.0]);
        assert!(x[0] == 0.5 && x[1] >= 0.0 && x[1] <= 1e-300);
    }
}
