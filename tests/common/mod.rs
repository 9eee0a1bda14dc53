//! Shared helpers for the integration tests: input generators and naive oracles.
#![allow(dead_code)]

use islets::predicates::{orient, Orientation};
use islets::{Input, PolylineSet};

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
