//! Exact signs of the orientation and in-circle determinants for any coordinates in the
//! predicates' range, in fixed-point integers: the short exact stage behind the float
//! filters of [`predicates`](crate::geom::predicates), for the rare inputs that neither
//! the filter nor the small-integer path decides.
//!
//! Every coordinate of the test is `m * 2^e` with an integer `m` below 2^53; scaled by
//! the smallest `2^e` among them, all are integers, and so are their differences and the
//! determinant. Those are computed in two's complement over `w` 64-bit limbs, wrapping:
//! with `w` large enough for the determinant's magnitude (from the largest coordinate),
//! the wrapped result is the true one and its top bit is its sign. In the range
//! ([`MIN_COORDINATE`](crate::MIN_COORDINATE) to [`MAX_COORDINATE`](crate::MAX_COORDINATE),
//! or 0) the integers have at most 493 bits and the in-circle determinant at most 1981,
//! within [`LIMBS`]. This replaces Shewchuk's adaptive stages (22 KiB of code for the
//! in-circle test in `robust`) with a few hundred bytes of loops; it is slower, which
//! only the rare undecided tests see.

/// Limbs of the widest number: 31 * 64 = 1984 bits, for the in-circle determinant of
/// coordinates in the range (the module docs).
const LIMBS: usize = 31;

/// A two's complement integer of `LIMBS` limbs, least significant first; only the
/// first `w` of a computation's width are used.
type Num = [u64; LIMBS];

/// The exponent of the last bit of `v`'s significand (`v = m * 2^e`, `m < 2^53`), and
/// one past its highest bit, for a non-zero finite `v`.
fn exponents(v: f64) -> (i32, i32) {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    // Subnormals have the exponent of the smallest normal.
    let e = biased.max(1) - 1075;
    (e, e + 53)
}

/// The significand of a finite `v` as an integer (`|v| = m * 2^e` with
/// [`exponents`]'s `e`).
fn significand(v: f64) -> u64 {
    let bits = v.to_bits();
    let frac = bits & ((1 << 52) - 1);
    if (bits >> 52) & 0x7ff == 0 {
        frac
    } else {
        frac | 1 << 52
    }
}

/// The scale and width for `coords` and a determinant of `degree`: the smallest
/// significand exponent, and the limbs that hold `2^(degree * bits + slack)`, where
/// `bits` is one more than the integers' bits (for the differences). `None` when a
/// coordinate is not finite or the width exceeds [`LIMBS`] (outside the range).
fn scale(coords: &[f64], degree: i32, slack: i32) -> Option<(i32, usize)> {
    let (mut low, mut high) = (i32::MAX, i32::MIN);
    for &v in coords {
        if !v.is_finite() {
            return None;
        }
        if v != 0.0 {
            let (e, top) = exponents(v);
            low = low.min(e);
            high = high.max(top);
        }
    }
    if low > high {
        // All zero.
        return Some((0, 1));
    }
    let bits = degree * (high - low + 1) + slack + 1;
    let w = (bits as usize).div_ceil(64);
    (w <= LIMBS).then_some((low, w))
}

/// `v` scaled by `2^-low`, as `w` limbs (exact: `low` is at most `v`'s exponent).
fn fixed(v: f64, low: i32, w: usize) -> Num {
    let mut n = [0u64; LIMBS];
    if v == 0.0 {
        return n;
    }
    let shift = (exponents(v).0 - low) as usize;
    let m = u128::from(significand(v)) << (shift % 64);
    let at = shift / 64;
    n[at] = m as u64;
    if at + 1 < w {
        n[at + 1] = (m >> 64) as u64;
    }
    if v < 0.0 {
        negate(&mut n, w);
    }
    n
}

/// `n = -n` over `w` limbs.
fn negate(n: &mut Num, w: usize) {
    let mut carry = 1u64;
    for x in &mut n[..w] {
        let (s, c) = (!*x).overflowing_add(carry);
        *x = s;
        carry = u64::from(c);
    }
}

/// `a + b` over `w` limbs (wrapping).
fn add(a: &Num, b: &Num, w: usize) -> Num {
    let mut r = [0u64; LIMBS];
    let mut carry = false;
    for i in 0..w {
        let (s1, c1) = a[i].overflowing_add(b[i]);
        let (s2, c2) = s1.overflowing_add(u64::from(carry));
        r[i] = s2;
        carry = c1 || c2;
    }
    r
}

/// `a - b` over `w` limbs (wrapping).
fn sub(a: &Num, b: &Num, w: usize) -> Num {
    let mut nb = *b;
    negate(&mut nb, w);
    add(a, &nb, w)
}

/// `a * b` over `w` limbs (wrapping: two's complement products are the unsigned ones
/// modulo `2^(64 w)`).
fn mul(a: &Num, b: &Num, w: usize) -> Num {
    let mut r = [0u64; LIMBS];
    for i in 0..w {
        let mut carry = 0u128;
        for j in 0..w - i {
            let t = u128::from(a[i]) * u128::from(b[j]) + u128::from(r[i + j]) + carry;
            r[i + j] = t as u64;
            carry = t >> 64;
        }
    }
    r
}

/// The sign of `n` over `w` limbs: -1, 0 or 1, as a float like `robust`'s values.
fn sign(n: &Num, w: usize) -> f64 {
    if n[w - 1] >> 63 == 1 {
        -1.0
    } else if n[..w].iter().any(|&x| x != 0) {
        1.0
    } else {
        0.0
    }
}

/// The differences `p - d` of `p`'s coordinates, scaled.
fn diff(p: [f64; 2], d: [f64; 2], low: i32, w: usize) -> (Num, Num) {
    let (dx, dy) = (fixed(d[0], low, w), fixed(d[1], low, w));
    (
        sub(&fixed(p[0], low, w), &dx, w),
        sub(&fixed(p[1], low, w), &dy, w),
    )
}

/// `x1 * y2 - x2 * y1`.
fn cross(p: &(Num, Num), q: &(Num, Num), w: usize) -> Num {
    sub(&mul(&p.0, &q.1, w), &mul(&q.0, &p.1, w), w)
}

/// The exact sign of the orientation determinant of `a, b, c` (positive when
/// counter-clockwise), or `None` outside the range (see the module docs).
pub(crate) fn orient_sign(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<f64> {
    // |det| < 2 * 2^(2 bits).
    let (low, w) = scale(&[a[0], a[1], b[0], b[1], c[0], c[1]], 2, 1)?;
    let (p, q) = (diff(a, c, low, w), diff(b, c, low, w));
    Some(sign(&cross(&p, &q, w), w))
}

/// The exact sign of the in-circle determinant of `a, b, c, d` (positive when `d` is
/// inside the circle through the counter-clockwise `a, b, c`), or `None` outside the
/// range (see the module docs).
pub(crate) fn in_circle_sign(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<f64> {
    // Each lift < 2 * 2^(2 bits), each cross product too, their three products summed:
    // |det| < 12 * 2^(4 bits) < 2^(4 bits + 4).
    let coords = [a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]];
    let (low, w) = scale(&coords, 4, 4)?;
    let ps = [diff(a, d, low, w), diff(b, d, low, w), diff(c, d, low, w)];
    let mut det = [0u64; LIMBS];
    for i in 0..3 {
        let p = &ps[i];
        let lift = add(&mul(&p.0, &p.0, w), &mul(&p.1, &p.1, w), w);
        let term = mul(&lift, &cross(&ps[(i + 1) % 3], &ps[(i + 2) % 3], w), w);
        det = add(&det, &term, w);
    }
    Some(sign(&det, w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use robust::Coord;

    fn c(p: [f64; 2]) -> Coord<f64> {
        Coord { x: p[0], y: p[1] }
    }

    fn robust_orient(a: [f64; 2], b: [f64; 2], cc: [f64; 2]) -> f64 {
        robust::orient2d(c(a), c(b), c(cc)).signum()
            * f64::from(robust::orient2d(c(a), c(b), c(cc)) != 0.0)
    }

    fn robust_circle(p: [[f64; 2]; 4]) -> f64 {
        let v = robust::incircle(c(p[0]), c(p[1]), c(p[2]), c(p[3]));
        v.signum() * f64::from(v != 0.0)
    }

    /// Both signs against `robust`'s (exact in the range).
    fn agree(p: [[f64; 2]; 4]) {
        assert_eq!(
            in_circle_sign(p[0], p[1], p[2], p[3]),
            Some(robust_circle(p)),
            "{p:?}"
        );
        assert_eq!(
            orient_sign(p[0], p[1], p[2]),
            Some(robust_orient(p[0], p[1], p[2])),
            "{p:?}"
        );
    }

    /// A coordinate anywhere in the range: a random significand at a random exponent
    /// from 2^-190 to 2^249, or 0.
    fn coordinate() -> impl Strategy<Value = f64> {
        prop_oneof![
            1 => Just(0.0),
            8 => (1.0f64..2.0, -190i32..250, any::<bool>())
                .prop_map(|(m, e, neg)| if neg { -m } else { m } * libm::exp2(f64::from(e))),
        ]
    }

    /// Points near a circle: centre and radius at a random scale and offset, three on the
    /// circle (rounded to floats), the fourth on it moved by a few ulps.
    fn near_cocircular() -> impl Strategy<Value = [[f64; 2]; 4]> {
        (
            -60i32..60,
            -1.0e3f64..1.0e3,
            -1.0e3f64..1.0e3,
            prop::array::uniform4(0.0f64..core::f64::consts::TAU),
            -4i64..=4,
            -4i64..=4,
        )
            .prop_map(|(e, cx, cy, t, ux, uy)| {
                let s = libm::exp2(f64::from(e));
                let r = 1.0 + cx.abs() / 1e3;
                let mut p = t.map(|t| [(cx + r * libm::cos(t)) * s, (cy + r * libm::sin(t)) * s]);
                let nudge = |v: f64, k: i64| f64::from_bits((v.to_bits() as i64 + k) as u64);
                p[3] = [nudge(p[3][0], ux), nudge(p[3][1], uy)];
                p
            })
    }

    /// Four corners of a rectangle or a rotated square: exactly cocircular, away from the
    /// origin where the coordinates have fractional bits.
    fn cocircular() -> impl Strategy<Value = [[f64; 2]; 4]> {
        (
            -(1i64 << 40)..1 << 40,
            -(1i64 << 40)..1 << 40,
            1u32..1000,
            1u32..1000,
            -30i32..10,
            any::<bool>(),
        )
            .prop_map(|(x, y, w, h, e, square)| {
                // Multiples of `s` below 2^42 of it: every sum below is exact.
                let s = libm::exp2(f64::from(e));
                let (w, h) = (f64::from(w) * s, f64::from(h) * s);
                let (x, y) = (x as f64 * s, y as f64 * s);
                if square {
                    [[x, y], [x + w, y + w], [x, y + 2.0 * w], [x - w, y + w]]
                } else {
                    [[x, y], [x + w, y], [x + w, y + h], [x, y + h]]
                }
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        #[test]
        fn random_coordinates_agree(p in prop::array::uniform4(prop::array::uniform2(coordinate()))) {
            agree(p);
        }

        #[test]
        fn near_cocircular_points_agree(p in near_cocircular()) {
            agree(p);
        }

        #[test]
        fn cocircular_points_are_zero(p in cocircular()) {
            prop_assert_eq!(robust_circle(p), 0.0);
            agree(p);
        }
    }

    #[test]
    fn the_ends_of_the_range_agree() {
        let (lo, hi) = (crate::MIN_COORDINATE, crate::MAX_COORDINATE);
        let values = [
            0.0,
            lo,
            -lo,
            hi,
            -hi,
            1.0,
            -3.5,
            lo * 3.0,
            hi / 3.0,
            1.0 + f64::EPSILON,
        ];
        let mut checked = 0;
        let mut s = 7u64;
        for _ in 0..20_000 {
            let p: [[f64; 2]; 4] = core::array::from_fn(|_| {
                core::array::from_fn(|_| {
                    s ^= s << 13;
                    s ^= s >> 7;
                    s ^= s << 17;
                    values[(s % values.len() as u64) as usize]
                })
            });
            agree(p);
            checked += 1;
        }
        assert_eq!(checked, 20_000);
        // The widest case needs every limb.
        assert_eq!(scale(&[hi, lo, -hi, 0.0], 4, 4), Some((-242, LIMBS)));
        // Beyond the range there is no exact answer.
        assert_eq!(
            in_circle_sign([1e300, 0.0], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]),
            None
        );
        assert_eq!(orient_sign([f64::NAN, 0.0], [0.0, 1.0], [1.0, 0.0]), None);
    }
}
