//! The insertion order: rounds of a biased randomized insertion order ([`round`]), each
//! along a Hilbert curve over the points' bounding box (up to 14 bits per axis).
//! Consecutive points are close, so the walking locate of `delaunay` takes a few steps
//! per point, and each round's points spread over the whole extent, so that an insertion
//! seldom lands outside the hull built so far and flips fewer edges.
//!
//! Method: the curve index comes from a state machine over the four orientations of the
//! curve's base pattern, four levels (a nibble of each coordinate) per table lookup, and
//! the round goes above it in the key; the `[key, index]` pairs are then sorted by an LSD
//! radix sort on the key, using the still-empty half-edge arena as the second buffer. The
//! radix sort is stable and the pairs start in index order, so of equal keys the lower
//! index comes first. Cost: `O(n)` for the keys and two or three passes over the pairs
//! (below [`RADIX_MIN`] points, a comparison sort).

/// The Hilbert curve of `2^16 x 2^16` cells as a state machine. A state is the transform
/// (swap the axes, complement both) that the current level applies to the coordinates;
/// a level's transformed bits `(rx, ry)` give the digit `(3 rx) ^ ry`, and a quadrant
/// with `ry == 0` composes a swap (and a complement when `rx == 1`) into the state.
/// `NIBBLE[state << 8 | xnibble << 4 | ynibble]` = the four levels' 8 digit bits, and the
/// state after them in bits 8..10.
const NIBBLE: [u16; 1024] = nibble_table();

const fn nibble_table() -> [u16; 1024] {
    let mut table = [0u16; 1024];
    let mut i = 0;
    while i < 1024 {
        let mut state = (i >> 8) as u32;
        let (x, y) = ((i >> 4) as u32 & 15, i as u32 & 15);
        let mut digits = 0u32;
        let mut level = 4;
        while level > 0 {
            level -= 1;
            let (swap, flip) = (state & 1, state >> 1);
            let (bx, by) = ((x >> level) & 1, (y >> level) & 1);
            let rx = (if swap == 1 { by } else { bx }) ^ flip;
            let ry = (if swap == 1 { bx } else { by }) ^ flip;
            digits = digits << 2 | ((3 * rx) ^ ry);
            if ry == 0 {
                state ^= 1 | (rx << 1);
            }
        }
        table[i] = (digits | state << 8) as u16;
        i += 1;
    }
    table
}

/// Hilbert curve index of `(x, y)` on the `2^16 x 2^16` grid.
#[inline]
fn hilbert16(x: u32, y: u32) -> u32 {
    let mut state = 0usize;
    let mut d = 0u32;
    let mut shift = 16;
    while shift > 0 {
        shift -= 4;
        let nx = (x >> shift) as usize & 15;
        let ny = (y >> shift) as usize & 15;
        let e = NIBBLE[state << 8 | nx << 4 | ny];
        d = d << 8 | u32::from(e & 0xFF);
        state = usize::from(e >> 8);
    }
    d
}

/// Bits of a key that give the insertion round (see [`round`]).
const ROUND_BITS: u32 = 3;

/// Finest curve grid, in bits a side: with the round, a key fits in 32 bits.
const CURVE_BITS_MAX: u32 = (32 - ROUND_BITS) / 2;

/// The insertion round of a point, `0` first: a biased randomized insertion order (Amenta,
/// Choi and Rote, *Incremental constructions con BRIO*, SoCG 2003), each round along the
/// curve. Round 7 holds about three quarters of the points and each earlier round a
/// quarter of the next, so every round's points are spread over the whole extent before the next
/// fills in between: a new point seldom lands outside the hull built so far, and each
/// insertion flips fewer edges than in one pass along the curve (in CGAL's `spatial_sort`
/// the rounds are random prefixes). The round is drawn from a hash of the coordinates,
/// not of the index, so that equal points share a round and keep index order, and the
/// order is the same on every run.
#[inline]
fn round(p: [f64; 2]) -> u32 {
    // `+ 0.0` makes -0.0 equal to 0.0 (they are one point).
    let (x, y) = ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits());
    // SplitMix64's finaliser (Steele, Lea and Flood, OOPSLA 2014) of both coordinates.
    let mut h = x ^ y.rotate_left(32).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    h = (h ^ (h >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h = (h ^ (h >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    h ^= h >> 31;
    let last = (1 << ROUND_BITS) - 1;
    // Two more trailing zero bits make a point four times as rare.
    last - (h.trailing_zeros() / 2).min(last)
}

/// The points a sort orders, by their index `0 .. count()`.
pub trait Points {
    fn count(&self) -> usize;
    fn point(&self, i: usize) -> [f64; 2];
}

impl Points for [[f64; 2]] {
    #[inline(always)]
    fn count(&self) -> usize {
        self.len()
    }
    #[inline(always)]
    fn point(&self, i: usize) -> [f64; 2] {
        self[i]
    }
}

/// The points of `ids` in `points`, as a strip of them without a copy: point `i` is
/// `points[ids[i]]` (the parallel build's strips).
#[cfg(feature = "parallel")]
pub struct Picked<'a> {
    pub points: &'a [[f64; 2]],
    pub ids: &'a [u32],
}

#[cfg(feature = "parallel")]
impl Points for Picked<'_> {
    #[inline(always)]
    fn count(&self) -> usize {
        self.ids.len()
    }
    #[inline(always)]
    fn point(&self, i: usize) -> [f64; 2] {
        self.points[self.ids[i] as usize]
    }
}

/// Fewer points than this are sorted by comparison: the radix passes' fixed costs (and
/// their counters, which live in the second buffer) do not pay off.
pub const RADIX_MIN: usize = 1024;

/// Largest radix digit, in bits: its counters (`2^12` words a pass) stay in L1/L2.
const DIGIT_MAX: u32 = 12;

/// Sorts pairs of words by the first, then the second, as one `u64` comparison: the
/// one instance of the slice sort in the core (the ring table sorts with it too), since
/// each instance costs about 6 KiB of code. Under feature `compact`, [`heapsort_pairs`]
/// instead: the key is the whole pair, so every correct sort leaves the same slice.
pub(crate) fn sort_pairs(pairs: &mut [[u32; 2]]) {
    #[cfg(not(feature = "compact"))]
    pairs.sort_unstable_by_key(|p| u64::from(p[0]) << 32 | u64::from(p[1]));
    #[cfg(feature = "compact")]
    heapsort_pairs(pairs);
}

/// A pair as one `u64`: the first word, then the second (the key of [`sort_pairs`]).
#[cfg_attr(not(feature = "compact"), allow(dead_code))]
#[inline(always)]
fn pair_key(p: [u32; 2]) -> u64 {
    u64::from(p[0]) << 32 | u64::from(p[1])
}

/// [`sort_pairs`] by a heapsort: in place, `O(n log n)` at worst, no recursion, and a few
/// hundred bytes of code where the slice sort takes kilobytes (feature `compact`).
#[cfg_attr(not(feature = "compact"), allow(dead_code))]
fn heapsort_pairs(pairs: &mut [[u32; 2]]) {
    let n = pairs.len();
    for root in (0..n / 2).rev() {
        sift_down(pairs, root);
    }
    for end in (1..n).rev() {
        pairs.swap(0, end);
        sift_down(&mut pairs[..end], 0);
    }
}

/// Moves `heap[root]` down the max-heap below it until neither child is larger.
#[cfg_attr(not(feature = "compact"), allow(dead_code))]
fn sift_down(heap: &mut [[u32; 2]], mut root: usize) {
    loop {
        let mut child = 2 * root + 1;
        let Some(&c) = heap.get(child) else {
            return;
        };
        let mut larger = pair_key(c);
        if let Some(&d) = heap.get(child + 1) {
            if pair_key(d) > larger {
                child += 1;
                larger = pair_key(d);
            }
        }
        if pair_key(heap[root]) >= larger {
            return;
        }
        heap.swap(root, child);
        root = child;
    }
}

/// Fills `pairs[i] = [key, i]` for every point (its [`round`], then its Hilbert index) and
/// sorts them by key, then index.
/// `temp` is the radix sort's second buffer and counters (the half-edge arena, not yet in
/// use; its contents are left undefined): with [`RADIX_MIN`] points or more and at least
/// `2n + 3 * 2^12` words, the pairs are radix sorted, otherwise sorted by comparison, to
/// the same order. The grid has about 16 cells per point (`2^bits` a side): a finer grid
/// buys no locality and costs radix passes.
pub fn hilbert_sort<P: Points + ?Sized>(points: &P, pairs: &mut [[u32; 2]], temp: &mut [u32]) {
    let n = points.count();
    let log2n = usize::BITS - n.max(1).leading_zeros();
    let bits = (log2n.div_ceil(2) + 2).clamp(1, CURVE_BITS_MAX);
    let cells = ((1u32 << bits) - 1) as f64;
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for i in 0..n {
        let p = points.point(i);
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
    let curve_bits = 2 * bits;
    let key_bits = curve_bits + ROUND_BITS;
    let passes = key_bits.div_ceil(DIGIT_MAX);
    let digit = key_bits.div_ceil(passes);
    let radix = 1usize << digit;
    let (temp_pairs, counters) = temp.split_at_mut(temp.len().min(2 * n));
    let (temp_pairs, _) = temp_pairs.as_chunks_mut::<2>();
    let radix_ok = n >= RADIX_MIN && temp_pairs.len() == n && counters.len() >= 3 * radix;
    // The keys go into the buffer the last radix pass does not write into.
    let (first, second) = if radix_ok && passes % 2 == 1 {
        (&mut temp_pairs[..], &mut pairs[..n])
    } else {
        (&mut pairs[..n], &mut temp_pairs[..])
    };
    for (i, pair) in first.iter_mut().enumerate().take(n) {
        let p = points.point(i);
        let qx = ((p[0] - x0) * sx).clamp(0.0, cells) as u32;
        let qy = ((p[1] - y0) * sy).clamp(0.0, cells) as u32;
        let curve = hilbert16(qx << (16 - bits), qy << (16 - bits)) >> (32 - curve_bits);
        let key = round(p) << curve_bits | curve;
        *pair = [key, i as u32];
    }
    if !radix_ok {
        sort_pairs(&mut pairs[..n]);
        return;
    }
    // All passes' counts in one read of the keys, then one scatter per pass.
    let counters = &mut counters[..passes as usize * radix];
    counters.fill(0);
    let mask = radix as u32 - 1;
    for pair in first.iter() {
        for pass in 0..passes {
            let d = ((pair[0] >> (pass * digit)) & mask) as usize;
            counters[pass as usize * radix + d] += 1;
        }
    }
    let (mut src, mut dst) = (first, second);
    for pass in 0..passes {
        let count = &mut counters[pass as usize * radix..][..radix];
        let mut sum = 0;
        for c in count.iter_mut() {
            let k = *c;
            *c = sum;
            sum += k;
        }
        for pair in src.iter() {
            let d = ((pair[0] >> (pass * digit)) & mask) as usize;
            dst[count[d] as usize] = *pair;
            count[d] += 1;
        }
        core::mem::swap(&mut src, &mut dst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    extern crate std;
    use std::vec;
    use std::vec::Vec;

    /// The textbook form: one level at a time, transforming the coordinates.
    fn hilbert_reference(mut x: u32, mut y: u32, bits: u32) -> u32 {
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

    #[test]
    fn table_curve_is_the_reference_curve() {
        let mut s = 7u64;
        for _ in 0..20_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let (x, y) = ((s >> 16) as u32 & 0xFFFF, (s >> 40) as u32 & 0xFFFF);
            assert_eq!(hilbert16(x, y), hilbert_reference(x, y, 16), "{x} {y}");
            // A coarser grid is the top levels of the fine one.
            let b = 1 + (s % 16) as u32;
            let (cx, cy) = (x >> (16 - b), y >> (16 - b));
            assert_eq!(
                hilbert16(cx << (16 - b), cy << (16 - b)) >> (32 - 2 * b),
                hilbert_reference(cx, cy, b)
            );
        }
    }

    #[test]
    fn hilbert_is_a_bijection_on_a_small_grid() {
        // Every cell of an 8x8 grid gets its own index, and consecutive indices are
        // neighbouring cells.
        let mut at = [[0u32; 2]; 64];
        let mut seen = [false; 64];
        for x in 0..8 {
            for y in 0..8 {
                let d = (hilbert16(x << 13, y << 13) >> 26) as usize;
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
        hilbert_sort(&pts[..], &mut pairs, &mut []);
        let mut idx: [u32; 5] = core::array::from_fn(|i| pairs[i][1]);
        idx.sort();
        assert_eq!(idx, [0, 1, 2, 3, 4]);
    }

    #[test]
    fn radix_sort_equals_the_comparison_sort() {
        // Keys of 19 and 21 bits (two passes), then 27 and 29 (three passes; 2^20 points:
        // 13 bits a side and the round), with repeated points (equal keys keep index
        // order) and a flat extent.
        for (n, flat) in [
            (1024, false),
            (5000, true),
            (300_000, false),
            (1 << 20, false),
        ] {
            let mut s = n as u64;
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
                    let x = (s >> 11) as f64 / (1u64 << 53) as f64;
                    let y = if flat { 3.0 } else { (s >> 20) as f64 };
                    if i % 7 == 3 {
                        [0.5, y]
                    } else {
                        [x, y]
                    }
                })
                .collect();
            let mut pairs = vec![[0u32; 2]; n];
            let mut temp = vec![0u32; 12 * n];
            hilbert_sort(&pts[..], &mut pairs, &mut temp);
            let mut expected = vec![[0u32; 2]; n];
            hilbert_sort(&pts[..], &mut expected, &mut []);
            assert_eq!(pairs, expected, "n = {n}");
            assert!(expected.windows(2).all(|w| w[0] < w[1]));
        }
    }

    #[test]
    fn the_heapsort_sorts_as_the_slice_sort() {
        // Empty, one, small and large slices, with many equal pairs and equal first words.
        let mut s = 7u64;
        for n in [0usize, 1, 2, 3, 5, 16, 17, 100, 1000, 4097] {
            let pairs: Vec<[u32; 2]> = (0..n)
                .map(|_| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
                    [(s >> 60) as u32, (s >> 33) as u32 % 5]
                })
                .collect();
            let mut expected = pairs.clone();
            expected.sort_unstable();
            let mut got = pairs.clone();
            heapsort_pairs(&mut got);
            assert_eq!(got, expected, "n = {n}");
        }
    }

    #[test]
    fn equal_points_share_a_round() {
        // -0.0 and 0.0 differ in their bits, not as coordinates.
        for k in 0..1000 {
            let y = k as f64 * 0.1;
            assert_eq!(round([0.0, y]), round([-0.0, y]), "x = -0.0, y = {y}");
            assert_eq!(round([y, 0.0]), round([y, -0.0]), "x = {y}, y = -0.0");
        }
    }

    #[test]
    fn each_round_is_a_quarter_of_the_next() {
        // 2^18 points of a lattice: round 7 holds three quarters, round 6 three
        // sixteenths, and so on, each within a few standard deviations.
        let mut count = [0usize; 8];
        for i in 0..512 {
            for j in 0..512 {
                count[round([i as f64 * 0.37, j as f64 * 1.3]) as usize] += 1;
            }
        }
        let n: f64 = 512.0 * 512.0;
        let mut share: f64 = 0.75;
        for r in (1..8).rev() {
            let expected = share * n;
            let sd = (n * share * (1.0 - share)).sqrt();
            let got = count[r] as f64;
            assert!(
                (got - expected).abs() < 5.0 * sd + 1.0,
                "round {r}: {got} of {n}"
            );
            share /= 4.0;
        }
        assert!(count[0] < 64, "round 0: {}", count[0]);
    }
}
