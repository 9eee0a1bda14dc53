//! Mesh quality metrics, computed with `libm` (constructions, never predicates).

/// Smallest interior angle, in degrees, over `triangles` (by index into `points`).
/// Returns 180 for an empty list.
pub fn min_angle_deg(points: &[[f64; 2]], triangles: &[[u32; 3]]) -> f64 {
    let mut best = core::f64::consts::PI;
    for t in triangles {
        let p = [
            points[t[0] as usize],
            points[t[1] as usize],
            points[t[2] as usize],
        ];
        for i in 0..3 {
            let (a, b, c) = (p[i], p[(i + 1) % 3], p[(i + 2) % 3]);
            let (ux, uy) = (b[0] - a[0], b[1] - a[1]);
            let (vx, vy) = (c[0] - a[0], c[1] - a[1]);
            let cross = ux * vy - uy * vx;
            let dot = ux * vx + uy * vy;
            let angle = libm::atan2(libm::fabs(cross), dot);
            if angle < best {
                best = angle;
            }
        }
    }
    best.to_degrees()
}

#[cfg(test)]
mod tests {
    #[test]
    fn right_isoceles_has_45() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let a = super::min_angle_deg(&pts, &[[0, 1, 2]]);
        assert!((a - 45.0).abs() < 1e-9, "{a}");
    }
}
