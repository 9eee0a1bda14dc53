//! Shared helpers for the integration tests: input generators and naive oracles.
#![allow(dead_code)]

use islets::predicates::{orient, Orientation};
use islets::{Input, PolylineSet};

/// Proptest cases: `PROPTEST_CASES` when set, else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// A ring of `k` points on the circle of radius `r` about `c`, counter-clockwise: its
/// points pushed onto `pts`, its indices onto `rings`.
pub fn push_circle(
    pts: &mut Vec<[f64; 2]>,
    rings: &mut Vec<Vec<u32>>,
    c: [f64; 2],
    r: f64,
    k: usize,
) {
    let first = pts.len() as u32;
    for i in 0..k {
        let a = i as f64 / k as f64 * std::f64::consts::TAU;
        pts.push([c[0] + r * a.cos(), c[1] + r * a.sin()]);
    }
    rings.push((first..first + k as u32).collect());
}

/// A deterministic generator (SplitMix64).
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n
    }
}

/// An owned input.
#[derive(Clone, Debug, Default)]
pub struct Case {
    pub points: Vec<[f64; 2]>,
    pub rings: Vec<Vec<u32>>,
    pub breaklines: Vec<Vec<u32>>,
}

impl Case {
    pub fn add(&mut self, p: [f64; 2]) -> u32 {
        self.points.push(p);
        (self.points.len() - 1) as u32
    }
    pub fn ring(&mut self, pts: &[[f64; 2]]) {
        let idx = pts.iter().map(|&p| self.add(p)).collect();
        self.rings.push(idx);
    }
    pub fn sets(&self) -> (PolylineSet, PolylineSet) {
        (
            PolylineSet::from_slices(&self.rings),
            PolylineSet::from_slices(&self.breaklines),
        )
    }
}

pub fn input<'a>(c: &'a Case, sets: &'a (PolylineSet, PolylineSet)) -> Input<'a> {
    Input {
        points: &c.points,
        rings: sets.0.as_polylines(),
        breaklines: sets.1.as_polylines(),
        hole_seeds: &[],
        z: &[],
    }
}

/// A star-shaped polygon around `c` with `k` vertices at radii in `[r0, r1]`, on an
/// integer grid (so midpoints of even edges are exact).
pub fn star(rng: &mut Rng, c: [f64; 2], k: usize, r0: f64, r1: f64, ccw: bool) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = (0..k)
        .map(|i| {
            let a = (i as f64 + 0.25 + 0.5 * rng.f()) / k as f64 * std::f64::consts::TAU;
            let r = r0 + (r1 - r0) * rng.f();
            [(c[0] + r * a.cos()).round(), (c[1] + r * a.sin()).round()]
        })
        .collect();
    v.dedup();
    if v.len() > 1 && v[0] == v[v.len() - 1] {
        v.pop();
    }
    if !ccw {
        v.reverse();
    }
    v
}

/// Exact point-in-polygon by crossing number (half-open rule): true when `p` is strictly
/// inside or on the "lower-left" boundary; callers use centroids that avoid the boundary.
pub fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut c = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            // Is p left of the upward edge?
            let (lo, hi) = if a[1] < b[1] { (a, b) } else { (b, a) };
            if orient(lo, hi, p) == Orientation::Ccw {
                c = !c;
            }
        }
    }
    c
}

pub fn centroid(pts: &[[f64; 2]], t: &[u32; 3]) -> [f64; 2] {
    let (a, b, c) = (pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize]);
    [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0]
}

pub fn area(pts: &[[f64; 2]], t: &[u32; 3]) -> f64 {
    let (a, b, c) = (pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

pub fn ring_area(pts: &[[f64; 2]], ring: &[u32]) -> f64 {
    let n = ring.len();
    let mut s = 0.0;
    for i in 0..n {
        let (a, b) = (pts[ring[i] as usize], pts[ring[(i + 1) % n] as usize]);
        s += a[0] * b[1] - a[1] * b[0];
    }
    0.5 * s.abs()
}

/// Canonical text of a triangle set: each rotated to start at its smallest vertex, sorted.
pub fn canonical(tris: &[[u32; 3]]) -> Vec<[u32; 3]> {
    let mut v: Vec<[u32; 3]> = tris
        .iter()
        .map(|t| {
            let i = (0..3).min_by_key(|&i| t[i]).unwrap();
            [t[i], t[(i + 1) % 3], t[(i + 2) % 3]]
        })
        .collect();
    v.sort();
    v
}

/// The centroid oracle (the paper's baseline): for a triangle, the rings containing its
/// centroid, as (count, innermost ring).
pub fn containment(c: &Case, p: [f64; 2]) -> (usize, Option<usize>) {
    let polys: Vec<Vec<[f64; 2]>> = c
        .rings
        .iter()
        .map(|r| r.iter().map(|&i| c.points[i as usize]).collect())
        .collect();
    let containing: Vec<usize> = (0..polys.len()).filter(|&k| inside(&polys[k], p)).collect();
    // Innermost: the containing ring inside the most other containing rings (largest
    // count of rings containing its first vertex is unreliable with touching; use area).
    let innermost = containing.iter().copied().min_by(|&a, &b| {
        ring_area(&c.points, &c.rings[a])
            .partial_cmp(&ring_area(&c.points, &c.rings[b]))
            .unwrap()
    });
    (containing.len(), innermost)
}

/// Land with lakes, islands in lakes, lakes in those islands, scattered points (some on a
/// lattice, some exactly on ring edges) and a few breaklines in empty cells.
pub fn nested_case(seed: u64) -> Case {
    let mut rng = Rng(seed);
    let mut c = Case::default();
    let s = 1000.0;
    let concave = rng.below(2) == 0;
    let outer = if concave {
        {
            let ccw = rng.below(2) == 0;
            // Its edges stay beyond 0.85 cos(7.5 deg) s / 2 = 421 of the centre; the
            // farthest lake reaches 399 (6 cells: a corner cell's centre at 354, radius
            // 45). With 0.8 (a chord at 397) a corner lake could cross it.
            star(
                &mut rng,
                [s / 2.0, s / 2.0],
                24,
                0.85 * s / 2.0,
                0.98 * s / 2.0,
                ccw,
            )
        }
    } else {
        vec![[0.0, 0.0], [s, 0.0], [s, s], [0.0, s]]
    };
    c.ring(&outer);
    let cells = 2 + rng.below(5) as usize; // cells per side
    let cell = 0.6 * s / cells as f64;
    let base = 0.2 * s;
    for i in 0..cells {
        for j in 0..cells {
            let center = [
                base + (i as f64 + 0.5) * cell,
                base + (j as f64 + 0.5) * cell,
            ];
            match rng.below(4) {
                0 => {
                    // A breakline in an empty cell.
                    let a = c.add([center[0] - cell * 0.3, center[1]]);
                    let b = c.add([center[0], center[1] + cell * 0.2]);
                    let d = c.add([center[0] + cell * 0.3, center[1] - cell * 0.1]);
                    c.breaklines.push(vec![a, b, d]);
                }
                _ => {
                    let r1 = 0.45 * cell;
                    let r0 = 0.3 * cell;
                    let k = 6 + rng.below(6) as usize;
                    let ccw = rng.below(2) == 0;
                    let lake = star(&mut rng, center, k, r0, r1, ccw);
                    if lake.len() >= 3 {
                        c.ring(&lake);
                    }
                    if rng.below(2) == 0 {
                        let ccw = rng.below(2) == 0;
                        let island = star(&mut rng, center, 6, 0.25 * r0, 0.38 * r0, ccw);
                        if island.len() >= 3 {
                            c.ring(&island);
                            if rng.below(2) == 0 {
                                let pond = {
                                    let ccw = rng.below(2) == 0;
                                    star(&mut rng, center, 6, 0.06 * r0, 0.12 * r0, ccw)
                                };
                                if pond.len() >= 3 {
                                    c.ring(&pond);
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    // Points exactly on ring edges (integer midpoints).
    let rings = c.rings.clone();
    for r in &rings {
        for w in 0..r.len() {
            let (a, b) = (
                c.points[r[w] as usize],
                c.points[r[(w + 1) % r.len()] as usize],
            );
            if ((a[0] - b[0]) as i64) % 2 == 0
                && ((a[1] - b[1]) as i64) % 2 == 0
                && rng.below(3) == 0
            {
                c.add([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]);
            }
        }
    }
    // Scattered points, half on a lattice (cocircular cells, duplicates of ring vertices).
    let m = 50 + rng.below(400) as usize;
    for _ in 0..m {
        let p = if rng.below(2) == 0 {
            [(rng.f() * s).round(), (rng.f() * s).round()]
        } else {
            [rng.f() * s * 1.1 - 0.05 * s, rng.f() * s * 1.1 - 0.05 * s]
        };
        c.add(p);
    }
    c
}

/// Lakes touching one another: squares on a checkerboard sharing corners (by index or by
/// equal coordinates), triangles whose apex touches a lake's edge from outside and islands
/// whose apex touches it from inside (T-junctions: the lake's segment is split there),
/// random orientations, and scattered points, some exactly on the lakes' edges.
pub fn touching_case(seed: u64) -> Case {
    let mut rng = Rng(seed);
    let mut c = Case::default();
    let cells = 3 + rng.below(4) as usize;
    let (cell, margin) = (100.0, 50.0);
    let side = cells as f64 * cell + 2.0 * margin;
    c.ring(&[[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]]);
    let mut corner = std::collections::HashMap::new();
    let mut lakes = std::collections::HashSet::new();
    let ring = |c: &mut Case, rng: &mut Rng, mut r: Vec<u32>| {
        if rng.below(2) == 0 {
            r.reverse();
        }
        c.rings.push(r);
    };
    for i in 0..cells {
        for j in 0..cells {
            let (x0, y0) = (margin + i as f64 * cell, margin + j as f64 * cell);
            if (i + j) % 2 == 0 && rng.below(4) != 0 {
                lakes.insert((i, j));
                let mut r = Vec::new();
                for (di, dj) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
                    let key = (i + di, j + dj);
                    let p = [x0 + di as f64 * cell, y0 + dj as f64 * cell];
                    let v = match corner.get(&key) {
                        Some(&v) if rng.below(2) == 0 => v,
                        _ => {
                            let v = c.add(p);
                            corner.insert(key, v);
                            v
                        }
                    };
                    r.push(v);
                }
                ring(&mut c, &mut rng, r);
                if rng.below(2) == 0 {
                    // An island touching the lake's bottom edge from inside.
                    let r = vec![
                        c.add([x0 + 50.0, y0]),
                        c.add([x0 + 70.0, y0 + 60.0]),
                        c.add([x0 + 30.0, y0 + 60.0]),
                    ];
                    ring(&mut c, &mut rng, r);
                }
            } else if (i + j) % 2 == 1 && i > 0 && lakes.contains(&(i - 1, j)) && rng.below(2) == 0
            {
                // A lake touching its left neighbour's right edge from outside.
                let r = vec![
                    c.add([x0, y0 + 50.0]),
                    c.add([x0 + 60.0, y0 + 20.0]),
                    c.add([x0 + 60.0, y0 + 80.0]),
                ];
                ring(&mut c, &mut rng, r);
            }
        }
    }
    let m = 20 + rng.below(300) as usize;
    for _ in 0..m {
        let p = match rng.below(3) {
            0 => [(rng.f() * side).round(), (rng.f() * side).round()],
            1 => {
                // On a lake's vertical edge.
                let i = rng.below(cells as u64 + 1) as f64;
                [
                    margin + i * cell,
                    (margin + rng.f() * cells as f64 * cell).round(),
                ]
            }
            _ => [rng.f() * side, rng.f() * side],
        };
        c.add(p);
    }
    c
}
