//! Quality refinement on small lake districts whose lakes crowd a concave shore and each
//! other (issue #27): a shore ring with bays, sharp peninsulas (some below the bound: angles
//! the input forces) and narrow inlets, lakes at a small gap from the shore and from each
//! other, islands in some, one hole seed per lake, scattered points, coordinates off any
//! grid (so that hull edges are oblique). Refined to 30 degrees with hole seeds, each
//! placement: every triangle left below the bound is one the input forces (its smallest
//! angle at a shore corner sharper than the bound, or its shortest edge's ends on that
//! corner's concentric shells), nothing is left unsplit or for a budget, and the mesh
//! passes `check::check_mesh` and `check::check_quality`.

mod common;
use common::{cases, Case, Rng};
use islets::check::{check_mesh, check_quality};
use islets::{triangulate, Domain, Input, Options, Placement, Quality};
use proptest::prelude::*;
use std::f64::consts::TAU;

/// The bound of every run.
const BOUND: f64 = 30.0;

/// A lake district and its hole seeds.
#[derive(Clone, Debug, Default)]
struct District {
    case: Case,
    seeds: Vec<[f64; 2]>,
}

fn dist(p: [f64; 2], q: [f64; 2]) -> f64 {
    (p[0] - q[0]).hypot(p[1] - q[1])
}

/// The distance from `p` to segment `a b`.
fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0);
    dist(p, [a[0] + t * d[0], a[1] + t * d[1]])
}

/// Even-odd point in polygon (the points tested are never on it).
fn inside(ring: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut odd = false;
    for i in 0..ring.len() {
        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0])
        {
            odd = !odd;
        }
    }
    odd
}

/// Do the ring's edges that share no vertex stay at least `gap` apart (a long peninsula
/// out of a bay may cross a lobe)?
fn clear(ring: &[[f64; 2]], gap: f64) -> bool {
    let n = ring.len();
    let edge = |i: usize| (ring[i], ring[(i + 1) % n]);
    let cross = |(a, b): ([f64; 2], [f64; 2]), (c, d): ([f64; 2], [f64; 2])| {
        let o = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
            (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
        };
        (o(a, b, c) > 0.0) != (o(a, b, d) > 0.0) && (o(c, d, a) > 0.0) != (o(c, d, b) > 0.0)
    };
    (0..n).all(|i| {
        (i + 2..n).all(|j| {
            if (j + 1) % n == i {
                return true;
            }
            let (e, f) = (edge(i), edge(j));
            !cross(e, f)
                && [seg_dist(e.0, f.0, f.1), seg_dist(e.1, f.0, f.1)]
                    .iter()
                    .chain(&[seg_dist(f.0, e.0, e.1), seg_dist(f.1, e.0, e.1)])
                    .all(|&x| x >= gap)
        })
    })
}

/// A star-shaped `k`-gon around `c` within radius `r`, radii in `[least, 1] r`.
fn star(rng: &mut Rng, c: [f64; 2], r: f64, k: usize, least: f64) -> Vec<[f64; 2]> {
    (0..k)
        .map(|v| {
            let a = TAU * (v as f64 + 0.6 * rng.f() - 0.3) / k as f64;
            let rr = r * (least + (1.0 - least) * rng.f());
            [c[0] + rr * a.cos(), c[1] + rr * a.sin()]
        })
        .collect()
}

/// The shore: a ring star-shaped around (50, 50) with three bays, 96 base vertices, and
/// about one feature in six: a peninsula (tip angle 20 to 60 degrees, its tip on the
/// perpendicular bisector of the chord it replaces) or an inlet (1.5 to 4 times as deep
/// as wide).
fn shore(rng: &mut Rng) -> Vec<[f64; 2]> {
    const BASE: usize = 96;
    let phase = TAU * rng.f();
    let radius = |a: f64| 38.0 * (1.0 + 0.15 * (3.0 * a + phase).sin());
    let at = |a: f64| [50.0 + radius(a) * a.cos(), 50.0 + radius(a) * a.sin()];
    let step = TAU / BASE as f64;
    let mut out = Vec::new();
    let mut i = 0;
    while i < BASE {
        let span = 2 + rng.below(3) as usize;
        if rng.below(6) == 0 && i + span < BASE {
            let (p0, p1) = (at(step * i as f64), at(step * (i + span) as f64));
            let m = [0.5 * (p0[0] + p1[0]), 0.5 * (p0[1] + p1[1])];
            let half = 0.5 * dist(p0, p1);
            let n = [
                (p1[1] - p0[1]) / (2.0 * half),
                -(p1[0] - p0[0]) / (2.0 * half),
            ];
            let len = if rng.below(2) == 0 {
                let tip = (20.0 + 40.0 * rng.f()).to_radians();
                half / (0.5 * tip).tan()
            } else {
                -half * (1.5 + 2.5 * rng.f())
            };
            out.push(p0);
            out.push([m[0] + len * n[0], m[1] + len * n[1]]);
            i += span;
            continue;
        }
        out.push(at(step * i as f64));
        i += 1;
    }
    out
}

/// A lake district: the shore, up to `lakes` lakes (each at a random centre inside the
/// shore and outside the lakes so far, with the radius leaving a gap of 0.1 to 1 to the
/// nearest segment, at most 2 to 6 and at least 0.8), an island in about one lake in
/// three, a seed per lake, and `points` points inside the shore.
fn district(seed: u64, lakes: usize, points: usize) -> District {
    let mut rng = Rng(seed);
    let mut d = District::default();
    let mut ring = shore(&mut rng);
    while !clear(&ring, 0.5) {
        ring = shore(&mut rng);
    }
    d.case.ring(&ring);
    let mut segs: Vec<[[f64; 2]; 2]> = (0..ring.len())
        .map(|i| [ring[i], ring[(i + 1) % ring.len()]])
        .collect();
    let mut discs: Vec<([f64; 2], f64)> = Vec::new();
    let mut draws = 0;
    while discs.len() < lakes && draws < 40 * lakes {
        draws += 1;
        let p = [100.0 * rng.f(), 100.0 * rng.f()];
        let gap = 0.1 + 0.9 * rng.f();
        let largest = 2.0 + 4.0 * rng.f();
        if !inside(&ring, p) || discs.iter().any(|&(q, r)| dist(p, q) < r + gap) {
            continue;
        }
        let clear = segs
            .iter()
            .map(|&[a, b]| seg_dist(p, a, b))
            .fold(f64::INFINITY, f64::min);
        let r = largest.min(clear - gap);
        if r < 0.8 {
            continue;
        }
        let k = 8 + rng.below(8) as usize;
        let lake = star(&mut rng, p, r, k, 0.75);
        segs.extend((0..k).map(|i| [lake[i], lake[(i + 1) % k]]));
        d.case.ring(&lake);
        discs.push((p, r));
        if rng.below(3) == 0 {
            let ri = r * (0.3 + 0.25 * rng.f());
            let island = star(&mut rng, p, ri, 5, 0.8);
            d.case.ring(&island);
        }
        let b = TAU * rng.f();
        d.seeds
            .push([p[0] + 0.62 * r * b.cos(), p[1] + 0.62 * r * b.sin()]);
    }
    let mut left = points;
    while left > 0 {
        let p = [100.0 * rng.f(), 100.0 * rng.f()];
        if inside(&ring, p) {
            d.case.add(p);
            left -= 1;
        }
    }
    d
}

/// The angle at `r` of the corner `p r q`, in degrees.
fn angle(p: [f64; 2], r: [f64; 2], q: [f64; 2]) -> f64 {
    let (u, w) = ([p[0] - r[0], p[1] - r[1]], [q[0] - r[0], q[1] - r[1]]);
    (u[0] * w[1] - u[1] * w[0])
        .abs()
        .atan2(u[0] * w[0] + u[1] * w[1])
        .to_degrees()
}

/// The input's corners sharper than the bound: ring vertices whose two segments meet at
/// an angle below it.
fn sharp_corners(c: &Case) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for ring in &c.rings {
        let n = ring.len();
        for i in 0..n {
            let p = |k: usize| c.points[ring[k % n] as usize];
            if angle(p(i + n - 1), p(i), p(i + 1)) < BOUND {
                out.push(p(i));
            }
        }
    }
    out
}

/// Is the smallest angle of triangle `t` (below the bound) one the input forces: at a
/// corner sharper than the bound, or opposite an edge whose ends are at one distance
/// (within 0.2%) from such a corner (its concentric shells)?
fn forced(pts: &[[f64; 2]], t: [u32; 3], corners: &[[f64; 2]]) -> bool {
    let v = t.map(|i| pts[i as usize]);
    let angles = [
        angle(v[2], v[0], v[1]),
        angle(v[0], v[1], v[2]),
        angle(v[1], v[2], v[0]),
    ];
    let least = angles[0].min(angles[1]).min(angles[2]);
    // The smallest angle (either of two tied in a flat triangle).
    (0..3)
        .filter(|&k| angles[k] <= least * (1.0 + 1e-6))
        .any(|k| {
            let (p, q) = (v[(k + 1) % 3], v[(k + 2) % 3]);
            corners.iter().any(|&c| {
                c == v[k] || {
                    let (dp, dq) = (dist(c, p), dist(c, q));
                    (dp - dq).abs() <= 0.002 * dp.max(dq)
                }
            })
        })
}

fn run(d: &District, placement: Placement) -> Result<(), TestCaseError> {
    let sets = d.case.sets();
    let inp = Input {
        hole_seeds: &d.seeds,
        ..common::input(&d.case, &sets)
    };
    let o = Options {
        domain: Domain::HoleSeeds,
        quality: Quality {
            placement,
            ..Quality::angle(BOUND)
        },
        ..Options::DEFAULT
    };
    let m = triangulate(&inp, &o).map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    check_mesh(&inp, &o, &m.triangles, &m.steiner)
        .map_err(|v| TestCaseError::fail(format!("checker: {v:?}")))?;
    let report = check_quality(&inp, &o, &m)
        .map_err(|v| TestCaseError::fail(format!("check_quality: {v:?}")))?;
    report
        .agrees_with(&m.summary, &o.quality)
        .map_err(|v| TestCaseError::fail(format!("counts: {v:?}")))?;
    let s = &m.summary;
    prop_assert_eq!(s.crossings, 0, "rings that cross: a bad district");
    // Every piece here is far longer than rounding: all can be split in doubles.
    prop_assert_eq!(s.left_unsplit, 0, "{:?}", s);
    prop_assert_eq!(s.left_budget, 0, "{:?}", s);
    let mut pts = d.case.points.clone();
    pts.extend(m.steiner.iter().map(|s| s.point));
    let corners = sharp_corners(&d.case);
    let mut below = 0;
    for &t in &m.triangles {
        let v = t.map(|i| pts[i as usize]);
        let least = angle(v[2], v[0], v[1])
            .min(angle(v[0], v[1], v[2]))
            .min(angle(v[1], v[2], v[0]));
        if least < BOUND - 1e-6 {
            below += 1;
            prop_assert!(
                forced(&pts, t, &corners),
                "{placement:?}: triangle {v:?} ({least} degrees) is not forced by the input"
            );
        }
    }
    prop_assert!(below <= s.left_input_angle, "{below} below, {s:?}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(48)))]

    /// Every placement on a small lake district: only the input's angles are left.
    #[test]
    fn lakes_crowding_a_shore_leave_only_forced_angles(
        seed in any::<u64>(),
        lakes in 4usize..24,
        points in 0usize..80,
    ) {
        let d = district(seed, lakes, points);
        for p in [Placement::Farthest, Placement::OffCenter, Placement::Petal] {
            run(&d, p)?;
        }
    }
}

/// The generator makes what the property needs: lakes near the shore and each other, and
/// corners sharper than the bound on some shores.
#[test]
fn the_districts_crowd_the_shore() {
    let mut sharp = 0;
    let mut close = 0;
    for seed in 0..20 {
        let d = district(seed, 16, 20);
        assert!(
            d.case.rings.len() > 8,
            "seed {seed}: {} rings",
            d.case.rings.len()
        );
        assert!(d.seeds.len() >= 8);
        sharp += usize::from(!sharp_corners(&d.case).is_empty());
        // A lake vertex within 1.5 of the shore.
        let shore = &d.case.rings[0];
        let s = |k: usize| d.case.points[shore[k % shore.len()] as usize];
        let near = d.case.rings[1..].iter().flatten().any(|&v| {
            let p = d.case.points[v as usize];
            (0..shore.len()).any(|k| seg_dist(p, s(k), s(k + 1)) < 1.5)
        });
        close += usize::from(near);
    }
    assert!(
        sharp >= 5,
        "{sharp} of 20 shores have a corner below the bound"
    );
    assert!(
        close >= 15,
        "{close} of 20 districts have a lake near the shore"
    );
}
