//! Spatial sort for insertion locality: points ordered along a Hilbert curve over their
//! bounding box (16 bits per axis). Consecutive points are close, so the walking locate of
//! `delaunay` takes a few steps per point. Cost: `O(n log n)` for the sort; the keys live in
//! the scratch arena as `[key, index]` pairs.

/// Hilbert curve index of `(x, y)` on a `2^bits x 2^bits` grid (`1 <= bits <= 16`).
fn hilbert(mut x: u32, mut y: u32, bits: u32) -> u32 {
    let top = (1u32 << bits) - 1;
    let mut d = 0u32;
    let mut s = 1u32 << (bits - 1);
    while s > 0 {
        let rx = u32::from(x & s != 0);
        let ry = u32::from(y & s != 0);
        d += s * s * ((3 * rx) ^ ry);
        if ry == 0 {
            if rx == 1 {
                x = top - x;
                y = top - y;
            }
            core::mem::swap(&mut x, &mut y);
        }
        s >>= 1;
    }
    d
}

/// Fills `pairs[i] = [hilbert key, i]` for every point and sorts them by key. The grid has
/// about 16 cells per point (`2^bits` a side), finer buys no locality.
pub fn hilbert_sort(points: &[[f64; 2]], pairs: &mut [[u32; 2]]) {
    let log2n = usize::BITS - points.len().max(1).leading_zeros();
    let bits = (log2n.div_ceil(2) + 2).clamp(1, 16);
    let cells = ((1u32 << bits) - 1) as f64;
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in points {
        x0 = x0.min(p[0]);
        y0 = y0.min(p[1]);
        x1 = x1.max(p[0]);
        y1 = y1.max(p[1]);
    }
    // Scale in two steps so that huge extents do not overflow to infinity.
    let sx = if x1 > x0 {
        cells / (x1 * 0.5 - x0 * 0.5) * 0.5
    } else {
        0.0
    };
    let sy = if y1 > y0 {
        cells / (y1 * 0.5 - y0 * 0.5) * 0.5
    } else {
        0.0
    };
    for (i, p) in points.iter().enumerate() {
        let qx = ((p[0] - x0) * sx).clamp(0.0, cells) as u32;
        let qy = ((p[1] - y0) * sy).clamp(0.0, cells) as u32;
        pairs[i] = [hilbert(qx, qy, bits), i as u32];
    }
    // By key, then by index: of equal points the first is inserted first and represents
    // the others.
    pairs[..points.len()].sort_unstable();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hilbert_is_a_bijection_on_a_small_grid() {
        // Every cell of an 8x8 grid gets its own index, and consecutive indices are
        // neighbouring cells.
        let mut at = [[0u32; 2]; 64];
        let mut seen = [false; 64];
        for x in 0..8 {
            for y in 0..8 {
                let d = hilbert(x, y, 3) as usize;
                assert!(!seen[d]);
                seen[d] = true;
                at[d] = [x, y];
            }
        }
        for w in at.windows(2) {
            assert_eq!(w[0][0].abs_diff(w[1][0]) + w[0][1].abs_diff(w[1][1]), 1);
        }
    }

    #[test]
    fn sort_keeps_every_index() {
        let pts: [[f64; 2]; 5] = [[0.0, 0.0], [5.0, 5.0], [1.0, 0.0], [0.0, 1.0], [5.0, 4.0]];
        let mut pairs = [[0u32; 2]; 5];
        hilbert_sort(&pts, &mut pairs);
        let mut idx: [u32; 5] = core::array::from_fn(|i| pairs[i][1]);
        idx.sort();
        assert_eq!(idx, [0, 1, 2, 3, 4]);
    }
}
