//! Deterministic input generators (SplitMix64, seeded) and the `.poly` converter.

use crate::format::{BenchInput, UNKNOWN_DEPTH};
use std::f64::consts::TAU;

/// SplitMix64: small, fast, and the same sequence on every machine.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x5EED_1513_7E75_0000)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
}

/// The square's boundary ring (depth 0), `sqrt(n) / 2` points a side (8..1024).
fn boundary(inp: &mut BenchInput, n: usize) {
    let per_side = ((n as f64).sqrt() / 2.0).clamp(8.0, 1024.0) as usize;
    inp.begin_ring(0);
    for side in 0..4 {
        for i in 0..per_side {
            let t = SIDE * i as f64 / per_side as f64;
            inp.push_ring_point(match side {
                0 => [t, 0.0],
                1 => [SIDE, t],
                2 => [SIDE - t, SIDE],
                _ => [0.0, SIDE - t],
            });
        }
    }
}

/// `n` scattered points in the square of [`random`], with one big lake (depth 1: a wobbly
/// circle of radius 0.35 side around the centre, 1,024 vertices) and an island in it
/// (depth 2: radius 0.12 side, 256 vertices). The lake's face holds about a third of
/// all triangles: the islet search floods one face far larger than any stack.
pub fn lake(n: usize, seed: u64) -> BenchInput {
    let mut rng = Rng::new(seed);
    let mut inp = BenchInput::default();
    boundary(&mut inp, n);
    let c = SIDE / 2.0;
    for (depth, radius, k) in [(1, 0.35 * SIDE, 1024), (2, 0.12 * SIDE, 256)] {
        inp.begin_ring(depth);
        for v in 0..k {
            let a = TAU * v as f64 / k as f64;
            let r = radius * (1.0 + 0.03 * (7.0 * a).sin() + rng.range(-0.005, 0.005));
            inp.push_ring_point([c + r * a.cos(), c + r * a.sin()]);
        }
    }
    // Triangle's hole seed: in the lake, outside the island.
    inp.seeds.push([c + 0.24 * SIDE, c]);
    scatter(&mut inp, &mut rng, n);
    inp
}

/// A lake district for the refinement rows (issue #13): a wobbly coastline ring (depth 0,
/// 4,096 vertices, radius about 0.46 side around the centre of the square), `lakes` lakes
/// (depth 1: star-shaped 12- to 31-gons, one per cell of a jittered grid, never touching,
/// only in cells whose lake lies well inside the coast), an island (depth 2: a 6- to 9-gon around the lake's
/// centre) in about one lake in four, and `n` survey points scattered uniformly in the disc
/// of radius 0.43 side (inside the coast; in lakes and islands too). One hole seed per
/// lake, between its island and its shore, for Triangle and `Domain::HoleSeeds`; outside
/// the coast is eaten from the convex hull.
pub fn lakes(n: usize, lakes: usize, seed: u64) -> BenchInput {
    let mut rng = Rng::new(seed);
    let mut inp = BenchInput::default();
    let c = SIDE / 2.0;
    let coast = 4096;
    inp.begin_ring(0);
    for v in 0..coast {
        let a = TAU * v as f64 / coast as f64;
        let w = 0.04 * (5.0 * a).sin() + 0.02 * (13.0 * a + 1.0).sin() + rng.range(-0.003, 0.003);
        let r = 0.46 * SIDE * (1.0 + w);
        inp.push_ring_point([c + r * a.cos(), c + r * a.sin()]);
    }
    // The coast never comes nearer the centre than 0.46 x (1 - 0.063) > 0.43 side.
    let inner = 0.43 * SIDE;
    if lakes > 0 {
        // About half the grid's cells fit inside the coast.
        let m = ((2 * lakes) as f64).sqrt().ceil() as usize + 1;
        let cell = SIDE / m as f64;
        let lake_r = 0.3 * cell; // with the jitter, within 0.45 cell of the cell's centre
        let mut cells: Vec<(f64, f64)> = Vec::new();
        for j in 0..m {
            for i in 0..m {
                let (x, y) = ((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
                if (x - c).hypot(y - c) + 0.22 * cell + lake_r < inner {
                    cells.push((x, y));
                }
            }
        }
        let take = lakes.min(cells.len());
        for i in 0..take {
            let j = i + rng.below((cells.len() - i) as u64) as usize;
            cells.swap(i, j);
        }
        let mut chosen = cells[..take].to_vec();
        chosen.sort_by(|a, b| (a.1, a.0).partial_cmp(&(b.1, b.0)).unwrap());
        for (x, y) in chosen {
            let centre = [
                x + rng.range(-0.15, 0.15) * cell,
                y + rng.range(-0.15, 0.15) * cell,
            ];
            let radius = lake_r * rng.range(0.6, 1.0);
            let k = 12 + rng.below(20) as usize;
            inp.begin_ring(1);
            for v in 0..k {
                let a = TAU * (v as f64 + rng.range(-0.3, 0.3)) / k as f64;
                let r = radius * rng.range(0.75, 1.0);
                inp.push_ring_point([centre[0] + r * a.cos(), centre[1] + r * a.sin()]);
            }
            if rng.unit() < 0.25 {
                let k = 6 + rng.below(4) as usize;
                let ri = 0.25 * radius * rng.range(0.7, 1.0);
                inp.begin_ring(2);
                for v in 0..k {
                    let a = TAU * (v as f64 + rng.range(-0.2, 0.2)) / k as f64;
                    let r = ri * rng.range(0.8, 1.0);
                    inp.push_ring_point([centre[0] + r * a.cos(), centre[1] + r * a.sin()]);
                }
            }
            // Lake vertices are at least 0.75 radius out and at most 48 degrees apart, so
            // the shore stays beyond 0.68 radius; the island within 0.25 radius.
            let b = rng.range(0.0, TAU);
            inp.seeds.push([
                centre[0] + 0.5 * radius * b.cos(),
                centre[1] + 0.5 * radius * b.sin(),
            ]);
        }
    }
    let mut left = n;
    while left > 0 {
        let x = rng.range(-1.0, 1.0) * inner;
        let y = rng.range(-1.0, 1.0) * inner;
        if x.hypot(y) < inner {
            inp.points.push([c + x, c + y]);
            left -= 1;
        }
    }
    inp
}

/// `n` points uniformly strictly inside the square: never on the boundary ring.
fn scatter(inp: &mut BenchInput, rng: &mut Rng, n: usize) {
    for _ in 0..n {
        let x = rng.range(1e-6, 1.0 - 1e-6) * SIDE;
        let y = rng.range(1e-6, 1.0 - 1e-6) * SIDE;
        inp.points.push([x, y]);
    }
}

/// Side of the square domain.
pub const SIDE: f64 = 10_000.0;

/// `n` scattered points in a square whose boundary ring (depth 0) has `per_side` points on
/// each side, and `islets` islet rings (depth 1): 8- to 16-gons, star-shaped around their
/// centre, one per cell of a jittered `m x m` grid (`m = ceil(sqrt(islets))`, cells drawn
/// at random when `islets < m*m`). Each islet stays inside 0.45 of its cell, so islets
/// never overlap and never touch the boundary. Scattered points fall anywhere inside the
/// square, in islets too (they are triangulated and then removed with the islet).
/// The islet vertices come on top of the `n` scattered points.
pub fn random(n: usize, islets: usize, seed: u64) -> BenchInput {
    let mut rng = Rng::new(seed);
    let mut inp = BenchInput::default();
    boundary(&mut inp, n);
    if islets > 0 {
        let m = (islets as f64).sqrt().ceil() as usize;
        // A margin of one cell's tenth keeps islets off the boundary.
        let margin = SIDE * 0.02;
        let cell = (SIDE - 2.0 * margin) / m as f64;
        let mut cells: Vec<u32> = (0..(m * m) as u32).collect();
        for i in 0..islets {
            let j = i + rng.below((cells.len() - i) as u64) as usize;
            cells.swap(i, j);
        }
        let mut chosen = cells[..islets].to_vec();
        chosen.sort_unstable(); // islets in grid order, as a survey would list them
        for c in chosen {
            let (cx, cy) = ((c as usize % m) as f64, (c as usize / m) as f64);
            let centre = [
                margin + (cx + 0.5 + rng.range(-0.15, 0.15)) * cell,
                margin + (cy + 0.5 + rng.range(-0.15, 0.15)) * cell,
            ];
            let radius = 0.3 * cell * rng.range(0.6, 1.0);
            let k = 8 + rng.below(9) as usize;
            inp.begin_ring(1);
            for v in 0..k {
                let a = TAU * (v as f64 + rng.range(-0.3, 0.3)) / k as f64;
                let r = radius * rng.range(0.7, 1.0);
                inp.push_ring_point([centre[0] + r * a.cos(), centre[1] + r * a.sin()]);
            }
            inp.seeds.push(centre);
        }
    }
    scatter(&mut inp, &mut rng, n);
    inp
}

/// `n` scattered points in the square of [`random`] (same boundary ring, no islets) and
/// `k` breaklines: straight segments through two new points, of random direction and of
/// length uniform in [0.5, 1.5] x `L`, `L = SIDE * sqrt(2 pi / k)` (at most `SIDE / 4`), each strictly inside
/// the square. Two random segments of length `L` in an area `A` cross with probability
/// about `2 L^2 / (pi A)`, so each breakline crosses about 4 others whatever `k` (a little
/// more: the lengths vary), some 2 `k` crossings in all: roads and ditches over a
/// survey, as issue #10's benchmark asks. The breakline points come after the boundary
/// ring and before the scattered points.
pub fn crossings(n: usize, k: usize, seed: u64) -> BenchInput {
    let mut rng = Rng::new(seed);
    let mut inp = BenchInput::default();
    boundary(&mut inp, n);
    let l = (SIDE * (TAU / k.max(1) as f64).sqrt()).min(SIDE / 4.0);
    let margin = 0.76 * l; // more than half the longest segment
    for _ in 0..k {
        let c = [
            rng.range(margin, SIDE - margin),
            rng.range(margin, SIDE - margin),
        ];
        let half = 0.5 * l * rng.range(0.5, 1.5);
        let a = rng.range(0.0, TAU);
        let (dx, dy) = (half * a.cos(), half * a.sin());
        inp.push_breakline(&[[c[0] - dx, c[1] - dy], [c[0] + dx, c[1] + dy]]);
    }
    scatter(&mut inp, &mut rng, n);
    inp
}

/// An `m x m` lattice of integer points and no rings: every cell is four cocircular
/// points, rows and columns are collinear runs.
pub fn lattice(m: usize) -> BenchInput {
    let mut inp = BenchInput::default();
    for j in 0..m {
        for i in 0..m {
            inp.points.push([i as f64, j as f64]);
        }
    }
    inp
}

/// Reads a Triangle `.poly` file whose segments are listed ring by ring (marker = ring
/// id), as in `tests/data/*/poly`. Each ring is rebuilt from its chain of segments.
pub fn from_poly(text: &str) -> Result<BenchInput, String> {
    let mut lines = text
        .lines()
        .map(|l| l.split('#').next().unwrap().trim())
        .filter(|l| !l.is_empty());
    let mut next = |what: &str| lines.next().ok_or_else(|| format!("missing {what}"));
    let nums = |l: &str| -> Vec<f64> {
        l.split_whitespace()
            .map(|t| t.parse().unwrap_or(f64::NAN))
            .collect()
    };
    let head = nums(next("vertex header")?);
    let nv = head[0] as usize;
    let mut inp = BenchInput::default();
    let mut first_id = None;
    for _ in 0..nv {
        let v = nums(next("vertex")?);
        first_id.get_or_insert(v[0] as i64);
        inp.points.push([v[1], v[2]]);
    }
    let base = first_id.unwrap_or(1);
    let sh = nums(next("segment header")?);
    let ns = sh[0] as usize;
    let mut ring: Vec<u32> = Vec::new();
    let mut ring_id = f64::NAN;
    let flush = |inp: &mut BenchInput, ring: &mut Vec<u32>| {
        if !ring.is_empty() {
            inp.begin_ring(UNKNOWN_DEPTH);
            inp.ring_indices.extend_from_slice(ring);
            *inp.ring_starts.last_mut().unwrap() = inp.ring_indices.len() as u32;
            ring.clear();
        }
    };
    let mut last_b = None;
    for _ in 0..ns {
        let s = nums(next("segment")?);
        let (a, b) = ((s[1] as i64 - base) as u32, (s[2] as i64 - base) as u32);
        let id = s.get(3).copied().unwrap_or(0.0);
        let continues = id == ring_id && last_b == Some(a);
        if !continues {
            flush(&mut inp, &mut ring);
            ring_id = id;
        }
        ring.push(a);
        last_b = Some(b);
        // A ring closes when its chain comes back to its first point.
        if Some(&b) == ring.first() {
            flush(&mut inp, &mut ring);
            last_b = None;
        }
    }
    if !ring.is_empty() {
        return Err(format!("ring {ring_id} does not close"));
    }
    let nh = next("hole header")
        .map(|l| nums(l)[0] as usize)
        .unwrap_or(0);
    for _ in 0..nh {
        let h = nums(next("hole")?);
        inp.seeds.push([h[1], h[2]]);
    }
    Ok(inp)
}

/// Side of the [`shore`] district's square (the size of issue #27's lake district).
pub const SHORE_SIDE: f64 = 1_000.0;

/// A lake district whose lakes crowd a concave shore and each other (issue #27), in a
/// square of side [`SHORE_SIDE`]:
/// - the shore (depth 0): a ring star-shaped around the centre, of radius about 0.38
///   side with three bays (`1 + 0.14 sin 3θ + 0.05 sin(7θ + 1)`), 768 vertices before
///   its features; about one feature in 24 base vertices: a sharp peninsula (a tip of
///   33 to 60 degrees, the domain's angle there) or a narrow inlet (3 to 8 times as deep
///   as it is wide), each spanning 2 to 5 base vertices, never two side by side (so
///   that no angle of the input is below 30 degrees);
/// - `lakes` lakes (depth 1), placed one by one at a random centre inside the shore and
///   outside every lake so far, with the radius that leaves a gap of 0.2 to 3 units to the
///   nearest segment so far (at most 6 to 25 units, at least 2; a centre that leaves less
///   is drawn again, up to 60 times a lake): star-shaped 10- to 23-gons within that
///   radius, so the gap is kept whatever the shape, and the lakes hug the shore, its
///   inlets and each other; an island (depth 2, a 5- to 8-gon within 0.3 to 0.55 of the
///   lake's radius) in about one lake in three, and one hole seed per lake at 0.62 of its
///   radius (lake vertices are at least 0.75 out and at most 48 degrees apart, so the
///   shore stays beyond 0.68);
/// - `n` survey points scattered uniformly inside the shore (in lakes and islands too).
///
/// Outside the shore is eaten from the convex hull.
pub fn shore(n: usize, lakes: usize, seed: u64) -> BenchInput {
    let mut rng = Rng::new(seed);
    let mut inp = BenchInput::default();
    let c = [0.5 * SHORE_SIDE, 0.5 * SHORE_SIDE];
    let ring = shore_ring(&mut rng, c);
    inp.begin_ring(0);
    for &p in &ring {
        inp.push_ring_point(p);
    }
    // Every segment so far, for the gaps, and each lake's disc, for "outside every lake".
    let mut segs: Vec<[[f64; 2]; 2]> = (0..ring.len())
        .map(|i| [ring[i], ring[(i + 1) % ring.len()]])
        .collect();
    let mut discs: Vec<([f64; 2], f64)> = Vec::new();
    for _ in 0..lakes {
        let Some((centre, radius)) = place_lake(&mut rng, &ring, &segs, &discs) else {
            break;
        };
        let k = 10 + rng.below(14) as usize;
        let lake = star(&mut rng, centre, radius, k, 0.3, 0.75);
        inp.begin_ring(1);
        for &p in &lake {
            inp.push_ring_point(p);
        }
        segs.extend((0..k).map(|i| [lake[i], lake[(i + 1) % k]]));
        discs.push((centre, radius));
        if rng.unit() < 1.0 / 3.0 {
            let ri = radius * rng.range(0.3, 0.55);
            let k = 5 + rng.below(4) as usize;
            inp.begin_ring(2);
            for p in star(&mut rng, centre, ri, k, 0.2, 0.8) {
                inp.push_ring_point(p);
            }
        }
        let b = rng.range(0.0, TAU);
        inp.seeds.push([
            centre[0] + 0.62 * radius * b.cos(),
            centre[1] + 0.62 * radius * b.sin(),
        ]);
    }
    let (lo, hi) = bounds(&ring);
    let mut left = n;
    while left > 0 {
        let p = [rng.range(lo[0], hi[0]), rng.range(lo[1], hi[1])];
        if inside(&ring, p) {
            inp.points.push(p);
            left -= 1;
        }
    }
    inp
}

/// The shore ring of [`shore`] around `c`, counter-clockwise.
fn shore_ring(rng: &mut Rng, c: [f64; 2]) -> Vec<[f64; 2]> {
    const BASE: usize = 768;
    let radius =
        |a: f64| 0.38 * SHORE_SIDE * (1.0 + 0.14 * (3.0 * a).sin() + 0.05 * (7.0 * a + 1.0).sin());
    let at = |a: f64, r: f64| [c[0] + r * a.cos(), c[1] + r * a.sin()];
    let step = TAU / BASE as f64;
    let mut out = Vec::new();
    let mut i = 0;
    // No feature right after another: two side by side would meet at a corner the bound
    // cannot be kept at (an angle the input forces).
    let mut after_feature = false;
    while i < BASE {
        let a = step * i as f64;
        let span = 2 + rng.below(4) as usize;
        if !after_feature && rng.unit() < 1.0 / 24.0 && i + span < BASE {
            after_feature = true;
            // A feature from base vertex i to i + span: its tip on the perpendicular
            // bisector of their chord (outwards for a peninsula, inwards for an inlet).
            let (a0, a1) = (a, step * (i + span) as f64);
            let (p0, p1) = (at(a0, radius(a0)), at(a1, radius(a1)));
            let m = [0.5 * (p0[0] + p1[0]), 0.5 * (p0[1] + p1[1])];
            let half = 0.5 * dist(p0, p1);
            // The outward normal of a counter-clockwise ring's edge p0 -> p1.
            let out_n = [
                (p1[1] - p0[1]) / (2.0 * half),
                -(p1[0] - p0[0]) / (2.0 * half),
            ];
            let len = if rng.unit() < 0.5 {
                // A peninsula whose tip angle is 33 to 60 degrees.
                let tip = rng.range(33.0f64, 60.0).to_radians();
                half / (0.5 * tip).tan()
            } else {
                // An inlet 3 to 8 times as deep as it is wide (its bottom is reflex for
                // the land).
                -half * rng.range(3.0, 8.0)
            };
            out.push(p0);
            out.push([m[0] + len * out_n[0], m[1] + len * out_n[1]]);
            i += span;
            continue;
        }
        out.push(at(a, radius(a)));
        after_feature = false;
        i += 1;
    }
    out
}

/// A lake's centre and radius for [`shore`], or `None` when 60 draws found none.
fn place_lake(
    rng: &mut Rng,
    ring: &[[f64; 2]],
    segs: &[[[f64; 2]; 2]],
    discs: &[([f64; 2], f64)],
) -> Option<([f64; 2], f64)> {
    let (lo, hi) = bounds(ring);
    for _ in 0..60 {
        let p = [rng.range(lo[0], hi[0]), rng.range(lo[1], hi[1])];
        let largest = rng.range(6.0, 25.0);
        let gap = rng.range(0.2, 3.0);
        if !inside(ring, p) || discs.iter().any(|&(q, r)| dist(p, q) < r + gap) {
            continue;
        }
        let clear = segs
            .iter()
            .map(|&[a, b]| seg_dist(p, a, b))
            .fold(f64::INFINITY, f64::min);
        let r = largest.min(clear - gap);
        if r >= 2.0 {
            return Some((p, r));
        }
    }
    None
}

/// A star-shaped `k`-gon around `c` within radius `r`: angles jittered by `jitter` of
/// their spacing, radii in `[least, 1] r`.
fn star(rng: &mut Rng, c: [f64; 2], r: f64, k: usize, jitter: f64, least: f64) -> Vec<[f64; 2]> {
    (0..k)
        .map(|v| {
            let a = TAU * (v as f64 + rng.range(-jitter, jitter)) / k as f64;
            let rr = r * rng.range(least, 1.0);
            [c[0] + rr * a.cos(), c[1] + rr * a.sin()]
        })
        .collect()
}

fn dist(p: [f64; 2], q: [f64; 2]) -> f64 {
    (p[0] - q[0]).hypot(p[1] - q[1])
}

/// The distance from `p` to segment `a b`.
fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    dist(p, [a[0] + t * d[0], a[1] + t * d[1]])
}

/// The bounding box of `ring`.
fn bounds(ring: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    ring.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    )
}

/// Is `p` inside polygon `ring` (even-odd)?
fn inside(ring: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut odd = false;
    let mut j = ring.len() - 1;
    for i in 0..ring.len() {
        let (a, b) = (ring[i], ring[j]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            odd = !odd;
        }
        j = i;
    }
    odd
}
