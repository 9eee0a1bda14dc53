//! Double-double arithmetic (Dekker 1971; Bailey's QD): a value as an unevaluated sum
//! `hi + lo` of two doubles, about 106 bits. Used only to compute intersection points,
//! so that they are the exact value rounded once except in rare near-ties.

/// `hi + lo`, `|lo| <= ulp(hi) / 2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dd {
    pub(crate) hi: f64,
    pub(crate) lo: f64,
}

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd {
        hi: s,
        lo: (a - (s - bb)) + (b - bb),
    }
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd {
        hi: p,
        lo: libm::fma(a, b, -p),
    }
}

impl Dd {
    /// The exact difference `a - b` of two doubles.
    pub(crate) fn diff(a: f64, b: f64) -> Dd {
        two_sum(a, -b)
    }

    pub(crate) fn from(a: f64) -> Dd {
        Dd { hi: a, lo: 0.0 }
    }

    pub(crate) fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.hi, o.hi);
        let t = two_sum(self.lo, o.lo);
        let s = quick_two_sum(s.hi, s.lo + t.hi);
        quick_two_sum(s.hi, s.lo + t.lo)
    }

    pub(crate) fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    pub(crate) fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }

    pub(crate) fn mul(self, o: Dd) -> Dd {
        let p = two_prod(self.hi, o.hi);
        quick_two_sum(p.hi, p.lo + (self.hi * o.lo + self.lo * o.hi))
    }

    pub(crate) fn div(self, o: Dd) -> Dd {
        let q1 = self.hi / o.hi;
        let r = self.sub(o.mul(Dd::from(q1)));
        let q2 = r.hi / o.hi;
        let r = r.sub(o.mul(Dd::from(q2)));
        let q3 = r.hi / o.hi;
        quick_two_sum(q1, q2).add(Dd::from(q3))
    }

    /// The nearest double.
    pub(crate) fn round(self) -> f64 {
        self.hi + self.lo
    }
}

/// Twice the signed area of `a, b, c`, to about 106 bits (exact differences, exact
/// products, one double-double sum).
pub(crate) fn area(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Dd {
    let (ux, uy) = (Dd::diff(b[0], a[0]), Dd::diff(b[1], a[1]));
    let (vx, vy) = (Dd::diff(c[0], a[0]), Dd::diff(c[1], a[1]));
    ux.mul(vy).sub(uy.mul(vx))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_third_to_106_bits() {
        let t = Dd::from(1.0).div(Dd::from(3.0));
        // 3 t - 1 vanishes to well below a double's precision.
        let r = t.mul(Dd::from(3.0)).sub(Dd::from(1.0));
        assert!(r.round().abs() < 1e-31, "{r:?}");
        assert_eq!(Dd::diff(1e16, 1.0).round(), 1e16 - 1.0);
    }
}
