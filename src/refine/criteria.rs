//! The criteria of refinement, prepared once from [`Quality`]: the angle bound as a
//! squared cosine, the area bound, the diametral lens of a segment, the off-center's
//! distance, and the geometric tests they are read by (the diametral lens is
//! [`encroaches`](crate::refine::region::encroaches), beside the cavities that test it).

use crate::geom::intersect::dist2;
use crate::options::{Placement, Quality};
use crate::refine::placement;

/// How far the off-center goes of the distance at which the new triangle would meet the
/// bound exactly: at 30 degrees its triangle gets 30.3 (Triangle uses 0.95). Nearer 1,
/// rounding leaves the new triangle just below the bound and refinement runs away; 0.99
/// needed 0.97 of the points 0.95 needs on the GSHHG coastlines.
const OFF_FACTOR: f64 = 0.99;

/// The criteria, prepared.
#[derive(Clone, Copy)]
pub(crate) struct Criteria {
    /// `cos^2` of the angle bound (0 when off: nothing is below it).
    pub(crate) cos2: f64,
    pub(crate) max_area: f64,
    /// `cos(2α)` squared, for the lens (negative: a diametral circle).
    pub(crate) lens: f64,
    /// Distance of the off-center from the shortest edge's midpoint, per unit of
    /// half its length: `cot(α / 2)`.
    pub(crate) off: f64,
    /// Where a triangle below the bound gets its point.
    pub(crate) placement: Placement,
    /// The bound as the petal's points need it.
    pub(crate) bound: placement::Bound,
}

impl Criteria {
    pub(crate) fn new(q: &Quality) -> Criteria {
        let min_angle = q.angle_bound();
        let a = min_angle.to_radians();
        let on = min_angle > 0.0;
        let c = libm::cos(a);
        let lens = if on && min_angle < 45.0 {
            let c2 = libm::cos(2.0 * a);
            c2 * c2
        } else {
            -1.0
        };
        Criteria {
            cos2: if on { c * c } else { 2.0 },
            max_area: q.area_bound(),
            lens,
            off: if on {
                OFF_FACTOR / libm::tan(a / 2.0)
            } else {
                0.0
            },
            placement: q.placement,
            bound: placement::Bound::new(c * c, lens),
        }
    }
}

/// `cos^2` of the smallest angle of triangle `a b c` (the angle opposite its shortest
/// edge, below 60 degrees, so its cosine is positive).
pub(crate) fn smallest_cos2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let [p, q, r] = match shortest(a, b, c) {
        0 => [a, b, c],
        1 => [b, c, a],
        _ => [c, a, b],
    };
    let (u, w) = ([p[0] - r[0], p[1] - r[1]], [q[0] - r[0], q[1] - r[1]]);
    let dot = u[0] * w[0] + u[1] * w[1];
    let l = (u[0] * u[0] + u[1] * u[1]) * (w[0] * w[0] + w[1] * w[1]);
    if dot <= 0.0 || l == 0.0 {
        return if l == 0.0 { 1.0 } else { 0.0 };
    }
    dot * dot / l
}

/// Index (0, 1, 2) of the shortest edge of triangle `a b c` (edge `k` starts at vertex
/// `k`).
pub(crate) fn shortest(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> u32 {
    let l = [dist2(a, b), dist2(b, c), dist2(c, a)];
    if l[0] <= l[1] && l[0] <= l[2] {
        0
    } else if l[1] <= l[2] {
        1
    } else {
        2
    }
}
