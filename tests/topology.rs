//! Topology (#10): crossing, overlapping, pinched, self-crossing and inverted constraints.
//! Property tests on messy lattice inputs against an oracle that sums the input rings'
//! winding numbers at each triangle's centroid (README, "Islet semantics"), against the
//! areas of the domain, and the invariant checker with the added points; then the named
//! examples one by one.

mod common;
use common::*;
use islets::check::check_mesh;
use islets::predicates::{lex_less, orient, Orientation};
use islets::{
    triangulate, Crossings, Domain, Error, Fill, Input, Mesh, Options, PolylineSet, Steiner,
};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------
// The oracle.

/// A ring's effective vertices (consecutive repeats and closing repeats dropped) and its
/// sign: +1 when it turns counter-clockwise at its lexicographically smallest vertex (by
/// its area's sign when that vertex is a spike).
struct Ring {
    pts: Vec<[f64; 2]>,
    sign: i64,
}

/// Does the ring pass no point twice and no two of its edges meet but neighbours at
/// their shared end?
fn simple(r: &Ring) -> bool {
    let p = &r.pts;
    let k = p.len();
    let mut seen = p.clone();
    seen.sort_by(|a, b| a.partial_cmp(b).unwrap());
    seen.dedup();
    if seen.len() != k {
        return false;
    }
    let on = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        orient(a, b, c) == Orientation::Collinear
            && c[0] >= a[0].min(b[0])
            && c[0] <= a[0].max(b[0])
            && c[1] >= a[1].min(b[1])
            && c[1] <= a[1].max(b[1])
    };
    for i in 0..k {
        for j in i + 1..k {
            let (a, b) = (p[i], p[(i + 1) % k]);
            let (c, d) = (p[j], p[(j + 1) % k]);
            let neighbours = j == i + 1 || (i == 0 && j == k - 1);
            let (o1, o2) = (orient(a, b, c), orient(a, b, d));
            let (o3, o4) = (orient(c, d, a), orient(c, d, b));
            let z = Orientation::Collinear;
            let proper = o1 != z && o2 != z && o3 != z && o4 != z && o1 != o2 && o3 != o4;
            let touch = if neighbours {
                // Neighbours share one end; they may not overlap.
                let shared = if j == i + 1 { b } else { a };
                let (x, y) = if j == i + 1 { (a, d) } else { (b, c) };
                (on(shared, x, y) && y != shared) || (on(shared, y, x) && x != shared)
            } else {
                on(a, b, c) || on(a, b, d) || on(c, d, a) || on(c, d, b)
            };
            if proper || touch {
                return false;
            }
        }
    }
    true
}

fn rings_of(c: &Case) -> Vec<Ring> {
    c.rings
        .iter()
        .map(|r| {
            let mut pts: Vec<[f64; 2]> = Vec::new();
            for &i in r {
                let p = c.points[i as usize];
                if pts.last() != Some(&p) {
                    pts.push(p);
                }
            }
            while pts.len() > 1 && pts.last() == pts.first() {
                pts.pop();
            }
            let k = pts.len();
            let m = (0..k).fold(0, |m, i| if lex_less(pts[i], pts[m]) { i } else { m });
            let sign = match orient(pts[(m + k - 1) % k], pts[m], pts[(m + 1) % k]) {
                Orientation::Ccw => 1,
                Orientation::Cw => -1,
                // A spike at the extreme vertex: the sign of the area (the core's rule).
                Orientation::Collinear => {
                    let a: f64 = (0..k)
                        .map(|i| {
                            let (p, q) = (pts[i], pts[(i + 1) % k]);
                            (p[0] - pts[0][0]) * (q[1] - pts[0][1])
                                - (p[1] - pts[0][1]) * (q[0] - pts[0][0])
                        })
                        .sum();
                    if a >= 0.0 {
                        1
                    } else {
                        -1
                    }
                }
            };
            Ring { pts, sign }
        })
        .collect()
}

/// Winding number of the closed polygon `r` around `q` (exact; `q` not on it).
fn winding(r: &[[f64; 2]], q: [f64; 2]) -> i64 {
    let k = r.len();
    let mut w = 0;
    for i in 0..k {
        let (a, b) = (r[i], r[(i + 1) % k]);
        if a[1] <= q[1] {
            if b[1] > q[1] && orient(a, b, q) == Orientation::Ccw {
                w += 1;
            }
        } else if b[1] <= q[1] && orient(a, b, q) == Orientation::Cw {
            w -= 1;
        }
    }
    w
}

/// The winding numbers at a point: normalised (`norm`), as given (`given`), both with the
/// hull's 1 when it is the domain, and the rings winding around it.
#[derive(Debug)]
struct Winding {
    norm: i64,
    given: i64,
    rings: Vec<usize>,
}

fn winding_at(rings: &[Ring], hull: bool, q: [f64; 2]) -> Winding {
    let mut w = Winding {
        norm: i64::from(hull),
        given: i64::from(hull),
        rings: Vec::new(),
    };
    for (k, r) in rings.iter().enumerate() {
        let n = winding(&r.pts, q);
        if n != 0 {
            w.norm += r.sign * n;
            w.given += n;
            w.rings.push(k);
        }
    }
    w
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Class {
    Outside,
    Land,
    Islet,
}

/// With the hull as the boundary (`hull`), nothing inside it is outside.
fn class(w: &Winding, fill: Fill, hull: bool) -> Class {
    let land = match fill {
        Fill::EvenOdd => w.norm % 2 != 0,
        Fill::Winding => w.given > 0,
    };
    if w.norm == 0 && !hull {
        Class::Outside
    } else if land {
        Class::Land
    } else {
        Class::Islet
    }
}

/// Is `q` so close to a ring edge that its side is in doubt (a sliver along a piece
/// through a rounded added point)?
fn doubtful(rings: &[Ring], q: [f64; 2]) -> bool {
    rings.iter().any(|r| {
        (0..r.pts.len()).any(|i| {
            let (a, b) = (r.pts[i], r.pts[(i + 1) % r.pts.len()]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let t = (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0);
            let f = [a[0] + t * d[0] - q[0], a[1] + t * d[1] - q[1]];
            f[0].hypot(f[1]) <= 1e-9 * l2.sqrt()
        })
    })
}

/// The mesh's vertex coordinates: the input points, then the added points.
fn positions(points: &[[f64; 2]], m: &Mesh) -> Vec<[f64; 2]> {
    let mut p = points.to_vec();
    p.extend(m.steiner.iter().map(|s| s.point));
    p
}

/// Area of the convex hull of the points.
fn hull_area(points: &[[f64; 2]]) -> f64 {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    let chain = |it: &mut dyn Iterator<Item = [f64; 2]>| {
        let mut h: Vec<[f64; 2]> = Vec::new();
        for q in it {
            while h.len() >= 2 && orient(h[h.len() - 2], h[h.len() - 1], q) != Orientation::Ccw {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
        h
    };
    let mut h = chain(&mut p.iter().copied());
    h.extend(chain(&mut p.iter().rev().copied()));
    let k = h.len();
    0.5 * (0..k)
        .map(|i| h[i][0] * h[(i + 1) % k][1] - h[i][1] * h[(i + 1) % k][0])
        .sum::<f64>()
}

/// `o` with region ids and depths in delete mode too.
fn with_regions<'a>(o: &Options<'a>) -> Options<'a> {
    Options {
        regions: true,
        ..*o
    }
}

fn fail<E: std::fmt::Debug>(what: &str, c: &Case, o: &Options, e: E) -> TestCaseError {
    TestCaseError::fail(format!("{what}: {e:?}\noptions: {o:?}\ncase: {c:?}"))
}

/// Triangulates `c` with regions (delete mode too), checks it with the added points, and
/// checks that plain `triangulate` gives the same triangles.
fn run(c: &Case, o: &Options) -> Result<Mesh, TestCaseError> {
    let sets = c.sets();
    let inp = input(c, &sets);
    let m = triangulate(&inp, &with_regions(o)).map_err(|e| fail("error", c, o, e))?;
    check_mesh(&inp, o, &m.triangles, &m.steiner).map_err(|v| fail("checker", c, o, v))?;
    let plain = triangulate(&inp, o).map_err(|e| fail("plain error", c, o, e))?;
    prop_assert_eq!(canonical(&plain.triangles), canonical(&m.triangles));
    prop_assert_eq!(bits(&plain.steiner), bits(&m.steiner));
    // On the lattice distinct crossings are far apart (rationals of small denominators):
    // an added point next to another vertex should have been that vertex.
    let pos = positions(&c.points, &m);
    for (k, s) in m.steiner.iter().enumerate() {
        for (i, q) in pos.iter().enumerate() {
            let d = (q[0] - s.point[0]).hypot(q[1] - s.point[1]);
            prop_assert!(
                i == c.points.len() + k || d > 1e-9,
                "added point {} {:?} is {:e} from vertex {} {:?}\noptions: {:?}\ncase: {:?}",
                c.points.len() + k,
                s.point,
                d,
                i,
                q,
                o,
                c
            );
        }
    }
    let s = &m.summary;
    prop_assert_eq!(s.steiner, m.steiner.len());
    prop_assert_eq!(s.triangles, m.triangles.len());
    Ok(m)
}

/// Added points bit for bit (a NaN height equals itself).
fn bits(s: &[Steiner]) -> Vec<([u64; 3], [u32; 2])> {
    s.iter()
        .map(|s| {
            let b = [s.point[0].to_bits(), s.point[1].to_bits(), s.z.to_bits()];
            (b, s.segments)
        })
        .collect()
}

/// What one domain and fill rule gave, for the area checks across domains.
struct Areas {
    /// Keep mode: all triangles.
    keep: f64,
    /// Keep mode: the triangles where the rings' normalised winding number is -1.
    minus_one: f64,
}

/// Runs `c` in keep and delete mode and checks every triangle against the oracle, and the
/// land area of both.
fn verify(c: &Case, domain: Domain, fill: Fill) -> Result<Areas, TestCaseError> {
    let rings = rings_of(c);
    // With no rings at all, nesting's domain is the hull too.
    let hull = domain == Domain::ConvexHull || c.rings.is_empty();
    let mut land = [0.0; 2];
    let mut unsure = 0.0;
    let mut areas = Areas {
        keep: 0.0,
        minus_one: 0.0,
    };
    for keep_islets in [true, false] {
        let o = Options {
            domain,
            fill,
            keep_islets,
            ..Options::DEFAULT
        };
        let m = run(c, &o)?;
        let pos = positions(&c.points, &m);
        for (i, t) in m.triangles.iter().enumerate() {
            let a = area(&pos, t);
            let q = centroid(&pos, t);
            if keep_islets {
                areas.keep += a;
            }
            if doubtful(&rings, q) {
                unsure += a;
                continue;
            }
            let w = winding_at(&rings, hull, q);
            let k = class(&w, fill, hull);
            let why = || format!("triangle {t:?} at {q:?}: {w:?}\noptions: {o:?}\ncase: {c:?}");
            prop_assert!(k != Class::Outside, "kept outside: {}", why());
            prop_assert!(keep_islets || k == Class::Land, "kept islet: {}", why());
            prop_assert_eq!(
                m.depths[i] as i64,
                (w.norm.abs() - 1).max(0),
                "depth: {}",
                why()
            );
            if k == Class::Land {
                prop_assert_eq!(m.regions[i], 0, "land region: {}", why());
                land[usize::from(keep_islets)] += a;
            } else {
                let r = m.regions[i] as usize;
                // The ring around it where rings neither cross, overlap nor pass a point
                // twice; elsewhere a ring of the input (README, "Fill rules": a best
                // effort where rings cross or overlap).
                let exact = rings.iter().all(simple)
                    && m.summary.steiner == 0
                    && m.summary.overlaps == 0
                    && m.summary.crossings == 0;
                prop_assert!(
                    r >= 1 && r <= rings.len() && (w.rings.contains(&(r - 1)) || !exact),
                    "islet region {}: {}",
                    r,
                    why()
                );
            }
            if keep_islets && w.norm - i64::from(hull) == -1 {
                areas.minus_one += a;
            }
        }
    }
    let scale = areas.keep.max(1.0);
    prop_assert!(
        (land[0] - land[1]).abs() <= 1e-9 * scale + unsure,
        "land area: delete mode {} vs keep mode {} ({domain:?}, {fill:?})\ncase: {c:?}",
        land[0],
        land[1]
    );
    Ok(areas)
}

/// Every check for one case: both fill rules, both domains (with the hull's area), and the
/// hole-seed domain through the checker.
fn verify_all(c: &Case) -> Result<(), TestCaseError> {
    let hull = hull_area(&c.points);
    for fill in [Fill::EvenOdd, Fill::Winding] {
        let nesting = verify(c, Domain::Nesting, fill)?;
        let convex = verify(c, Domain::ConvexHull, fill)?;
        // Keep mode with the hull keeps the whole hull (where the rings' own winding
        // number is -1 too).
        let _ = nesting.minus_one;
        prop_assert!(
            (convex.keep - hull).abs() <= 1e-9 * hull,
            "hull area {hull}: kept {} ({fill:?})\ncase: {c:?}",
            convex.keep
        );
    }
    for keep_islets in [false, true] {
        let o = Options {
            domain: Domain::HoleSeeds,
            keep_islets,
            ..Options::DEFAULT
        };
        run(c, &o)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Messy inputs, on a lattice so that shared edges and many crossings are exact.

/// Adds the ring through `pts`, reversed half the time.
fn ring(c: &mut Case, rng: &mut common::Rng, pts: &[[f64; 2]]) -> Vec<u32> {
    let mut idx: Vec<u32> = pts.iter().map(|&p| c.add(p)).collect();
    if rng.below(2) == 0 {
        idx.reverse();
    }
    c.rings.push(idx.clone());
    idx
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> [[f64; 2]; 4] {
    [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

/// Which kinds of rings a messy case holds, to check the generator reaches them.
#[derive(Default, Debug)]
struct Kinds {
    shared: usize,
    pinched: usize,
    bowtie: usize,
    twice: usize,
    on_hull: usize,
}

/// Overlapping rectangles and polygons, lakes sharing part of an edge with a rectangle,
/// pinched rings (one point twice, lobes either way round), bowties, rings given twice,
/// a shore along the convex hull, breaklines crossing all of it and running along ring
/// edges, and scattered points (some on ring edges); every ring in a random orientation.
fn messy_case(seed: u64) -> (Case, Kinds) {
    let mut rng = Rng(seed);
    let mut c = Case::default();
    let mut kinds = Kinds::default();
    let l = [8.0, 16.0, 24.0, 40.0][rng.below(4) as usize];
    // Half the coordinates on a coarse grid, so that edges line up often.
    let coord = |rng: &mut common::Rng| {
        if rng.below(2) == 0 {
            (rng.below(5) as f64) * l / 4.0
        } else {
            rng.below(l as u64 + 1) as f64
        }
    };
    let mut rects: Vec<[f64; 4]> = Vec::new();
    if rng.below(2) == 0 {
        ring(&mut c, &mut rng, &rect(0.0, 0.0, l, l));
        rects.push([0.0, 0.0, l, l]);
        kinds.on_hull += 1;
    }
    let parts = 1 + rng.below(6);
    for _ in 0..parts {
        match rng.below(8) {
            0 | 1 => {
                let (a, b, d, e) = (
                    coord(&mut rng),
                    coord(&mut rng),
                    coord(&mut rng),
                    coord(&mut rng),
                );
                if a != b && d != e {
                    let r = [a.min(b), d.min(e), a.max(b), d.max(e)];
                    ring(&mut c, &mut rng, &rect(r[0], r[1], r[2], r[3]));
                    rects.push(r);
                }
            }
            2 => {
                let center = [l / 4.0 + rng.f() * l / 2.0, l / 4.0 + rng.f() * l / 2.0];
                let k = 3 + rng.below(6) as usize;
                let ccw = rng.below(2) == 0;
                let s = star(&mut rng, center, k, (l / 8.0).max(3.0), l / 2.5, ccw);
                if s.len() >= 3 {
                    c.ring(&s);
                }
            }
            3 => {
                // Pinched at v: a lobe on each side, each either way round; the extreme
                // vertex is in the left lobe, visited once.
                let vx = 1 + rng.below(l as u64 - 1);
                let v = [vx as f64, coord(&mut rng)];
                let dl = (1 + rng.below(vx)) as f64;
                let dr = (1 + rng.below(l as u64 - vx)) as f64;
                let h = |rng: &mut common::Rng| 1.0 + rng.below(l as u64 / 2) as f64;
                let mut left = [
                    [v[0] - dl, v[1] - h(&mut rng)],
                    [v[0] - dl, v[1] + h(&mut rng)],
                ];
                let mut right = [
                    [v[0] + dr, v[1] - h(&mut rng)],
                    [v[0] + dr, v[1] + h(&mut rng)],
                ];
                if rng.below(2) == 0 {
                    left.reverse();
                }
                if rng.below(2) == 0 {
                    right.reverse();
                }
                let p: Vec<u32> = [v, left[0], left[1], v, right[0], right[1]]
                    .iter()
                    .map(|&p| c.add(p))
                    .collect();
                // The pinch: the same index twice, or an equal point.
                let mut r = p.clone();
                if rng.below(2) == 0 {
                    r[3] = r[0];
                }
                c.rings.push(r);
                kinds.pinched += 1;
            }
            4 => {
                let (a, b, d, e) = (
                    coord(&mut rng),
                    coord(&mut rng),
                    coord(&mut rng),
                    coord(&mut rng),
                );
                if a != b && d != e {
                    // Two crossing diagonals and two sides.
                    ring(&mut c, &mut rng, &[[a, d], [b, e], [b, d], [a, e]]);
                    kinds.bowtie += 1;
                }
            }
            5 if !c.rings.is_empty() => {
                let k = rng.below(c.rings.len() as u64) as usize;
                let mut r = c.rings[k].clone();
                if rng.below(2) == 0 {
                    // Equal points, not the same indices.
                    let pts: Vec<[f64; 2]> = r.iter().map(|&i| c.points[i as usize]).collect();
                    r = pts.iter().map(|&p| c.add(p)).collect();
                }
                if rng.below(2) == 0 {
                    r.reverse();
                }
                c.rings.push(r);
                kinds.twice += 1;
            }
            _ if !rects.is_empty() => {
                // A lake sharing part of a side of a rectangle, inside or outside it.
                let r = rects[rng.below(rects.len() as u64) as usize];
                let vertical = rng.below(2) == 0;
                let (lo, hi) = if vertical { (r[1], r[3]) } else { (r[0], r[2]) };
                let s0 = lo + (rng.below((hi - lo) as u64) as f64);
                let s1 = s0 + 1.0 + rng.below((hi - s0) as u64) as f64;
                let s1 = s1.min(hi);
                let depth = 1.0 + rng.below(l as u64 / 2) as f64;
                let side = rng.below(2) == 0;
                let at = if vertical {
                    if side {
                        r[0]
                    } else {
                        r[2]
                    }
                } else if side {
                    r[1]
                } else {
                    r[3]
                };
                let out = if rng.below(2) == 0 { depth } else { -depth };
                let lake = if vertical {
                    rect(at.min(at + out), s0, at.max(at + out), s1)
                } else {
                    rect(s0, at.min(at + out), s1, at.max(at + out))
                };
                ring(&mut c, &mut rng, &lake);
                kinds.shared += 1;
            }
            _ => {}
        }
    }
    // Breaklines: random lattice polylines, and now and then one along a rectangle side.
    for _ in 0..rng.below(5) {
        let mut b: Vec<u32> = Vec::new();
        if !rects.is_empty() && rng.below(3) == 0 {
            let r = rects[rng.below(rects.len() as u64) as usize];
            b.push(c.add([r[0] - 1.0, r[1]]));
            b.push(c.add([r[2] + rng.below(2) as f64, r[1]]));
        } else {
            for _ in 0..2 + rng.below(3) {
                let p = [coord(&mut rng), coord(&mut rng)];
                if b.last().map(|&i| c.points[i as usize]) != Some(p) {
                    b.push(c.add(p));
                }
            }
        }
        if b.len() >= 2 {
            c.breaklines.push(b);
        }
    }
    // Points: on the lattice, and at integer midpoints of ring edges.
    for _ in 0..5 + rng.below(40) {
        c.add([coord(&mut rng), coord(&mut rng)]);
    }
    for r in c.rings.clone() {
        for i in 0..r.len() {
            let (a, b) = (
                c.points[r[i] as usize],
                c.points[r[(i + 1) % r.len()] as usize],
            );
            let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            if mid[0].fract() == 0.0 && mid[1].fract() == 0.0 && rng.below(4) == 0 {
                c.add(mid);
            }
        }
    }
    // Never all on one line.
    c.add([-1.0, -1.0]);
    c.add([l + 1.0, -1.0]);
    c.add([l / 2.0, l + 1.0]);
    (c, kinds)
}

/// The generator reaches every kind of messy ring, and the core adds points and merges
/// overlaps on them.
#[test]
fn messy_cases_have_every_kind_and_need_added_points() {
    let mut total = Kinds::default();
    let (mut steiner, mut overlaps) = (0, 0);
    for seed in 0..60 {
        let (c, k) = messy_case(seed);
        total.shared += k.shared;
        total.pinched += k.pinched;
        total.bowtie += k.bowtie;
        total.twice += k.twice;
        total.on_hull += k.on_hull;
        let sets = c.sets();
        let m = triangulate(&input(&c, &sets), &Options::default())
            .unwrap_or_else(|e| panic!("{e}: {c:?}"));
        steiner += m.summary.steiner;
        overlaps += m.summary.overlaps;
    }
    assert!(
        total.shared > 5
            && total.pinched > 5
            && total.bowtie > 5
            && total.twice > 5
            && total.on_hull > 5,
        "{total:?}"
    );
    assert!(steiner > 100 && overlaps > 20, "{steiner} {overlaps}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn messy_rings_match_the_winding_oracle(seed in any::<u64>()) {
        let (c, _) = messy_case(seed);
        verify_all(&c)?;
    }

    /// Where rings nest cleanly nothing crosses: resolving and refusing give one result.
    #[test]
    fn clean_inputs_are_the_same_with_crossings_resolved_or_refused(seed in any::<u64>()) {
        for c in [nested_case(seed), touching_case(seed)] {
            let sets = c.sets();
            let inp = input(&c, &sets);
            for (domain, keep_islets) in [
                (Domain::Nesting, false),
                (Domain::Nesting, true),
                (Domain::ConvexHull, true),
                (Domain::HoleSeeds, false),
            ] {
                let o = Options { domain, keep_islets, ..Options::DEFAULT };
                let refuse = Options { crossings: Crossings::Refuse, ..o };
                let a = triangulate(&inp, &with_regions(&o)).map_err(|e| fail("resolve", &c, &o, e))?;
                let b = triangulate(&inp, &with_regions(&refuse)).map_err(|e| fail("refuse", &c, &refuse, e))?;
                prop_assert_eq!(&a.triangles, &b.triangles);
                prop_assert_eq!(&a.regions, &b.regions);
                prop_assert_eq!(&a.depths, &b.depths);
                prop_assert!(a.steiner.is_empty() && b.steiner.is_empty());
                let (mut sa, mut sb) = (a.summary, b.summary);
                (sa.workspace_bytes, sb.workspace_bytes) = (0, 0);
                prop_assert_eq!(sa, sb);
            }
        }
    }

    /// With heights on a plane every constraint agrees on an added point's height.
    #[test]
    fn added_points_get_the_height_of_the_plane(seed in any::<u64>()) {
        let (c, _) = messy_case(seed);
        let plane = |p: [f64; 2]| 0.5 * p[0] - 0.25 * p[1] + 3.0;
        let z: Vec<f64> = c.points.iter().map(|&p| plane(p)).collect();
        let sets = c.sets();
        let inp = Input { z: &z, ..input(&c, &sets) };
        let o = Options::default();
        let m = triangulate(&inp, &o).map_err(|e| fail("error", &c, &o, e))?;
        check_mesh(&inp, &o, &m.triangles, &m.steiner).map_err(|v| fail("checker", &c, &o, v))?;
        prop_assert_eq!(m.summary.z_conflicts, 0);
        for s in &m.steiner {
            let want = plane(s.point);
            prop_assert!((s.z - want).abs() <= 1e-9 * want.abs().max(1.0), "{:?}: {}", s, want);
        }
        // Without heights an added point's height is NaN.
        let m = triangulate(&input(&c, &sets), &o).map_err(|e| fail("error", &c, &o, e))?;
        prop_assert!(m.steiner.iter().all(|s| s.z.is_nan()));
    }
}

// ---------------------------------------------------------------------------------------
// The named examples.

/// Triangulates and checks; panics with the input on an error or a violation.
fn mesh(points: &[[f64; 2]], rings: &[&[u32]], lines: &[&[u32]], o: &Options) -> Mesh {
    let (r, b) = (
        PolylineSet::from_slices(rings),
        PolylineSet::from_slices(lines),
    );
    let inp = Input {
        rings: r.as_polylines(),
        breaklines: b.as_polylines(),
        ..Input::points(points)
    };
    let m = triangulate(&inp, &with_regions(o))
        .unwrap_or_else(|e| panic!("{e} for {points:?} {rings:?} {lines:?} {o:?}"));
    if let Err(v) = check_mesh(&inp, o, &m.triangles, &m.steiner) {
        panic!("checker: {v:?} for {points:?} {rings:?} {lines:?} {o:?}");
    }
    m
}

fn total_area(points: &[[f64; 2]], m: &Mesh) -> f64 {
    let pos = positions(points, m);
    m.triangles.iter().map(|t| area(&pos, t)).sum()
}

const DELETE: Options = Options::DEFAULT;
const KEEP: Options = Options {
    keep_islets: true,
    ..Options::DEFAULT
};
const WINDING: Options = Options {
    fill: Fill::Winding,
    ..Options::DEFAULT
};
const WINDING_KEEP: Options = Options {
    fill: Fill::Winding,
    keep_islets: true,
    ..Options::DEFAULT
};

/// Does the mesh have the undirected edge `a - b`?
fn has_edge(m: &Mesh, a: u32, b: u32) -> bool {
    m.triangles.iter().any(|t| {
        (0..3).any(|i| (t[i], t[(i + 1) % 3]) == (a, b) || (t[i], t[(i + 1) % 3]) == (b, a))
    })
}

const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];

#[test]
fn two_crossing_breaklines_get_one_point_at_the_exact_intersection() {
    let mut p = SQUARE.to_vec();
    p.extend([[1.0, 1.0], [3.0, 3.0], [3.0, 1.0], [1.0, 3.0]]);
    let lines: [&[u32]; 2] = [&[4, 5], &[6, 7]];
    let m = mesh(&p, &[&[0, 1, 2, 3]], &lines, &DELETE);
    assert_eq!(m.steiner.len(), 1);
    let s = m.steiner[0];
    assert_eq!(s.point, [2.0, 2.0]);
    // Breakline entries 0 and 2, after the ring's 4 entries; the first embedded first.
    assert_eq!(s.segments, [4, 6]);
    assert_eq!((m.summary.steiner, m.summary.crossings), (1, 1));
    for v in 4..8 {
        assert!(has_edge(&m, v, 8), "piece {v} - 8");
    }
    assert_eq!(total_area(&p, &m), 16.0);
    // Heights: the earlier breakline's wins (1 from 0 to 2), the other's (10) conflicts.
    let z = [0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 10.0, 10.0];
    let (r, b) = (
        PolylineSet::from_slices(&[&[0u32, 1, 2, 3][..]]),
        PolylineSet::from_slices(&lines),
    );
    let inp = Input {
        rings: r.as_polylines(),
        breaklines: b.as_polylines(),
        z: &z,
        ..Input::points(&p)
    };
    let mz = triangulate(&inp, &DELETE).unwrap();
    assert_eq!(mz.steiner[0].z, 1.0);
    assert_eq!(mz.summary.z_conflicts, 1);
    // Refused: today's error, naming both segments.
    let refuse = Options {
        crossings: Crossings::Refuse,
        ..DELETE
    };
    assert!(matches!(
        triangulate(&inp, &refuse),
        Err(Error::ConstraintsCross { .. })
    ));
}

#[test]
fn three_segments_through_one_point_share_one_added_point() {
    let mut p = SQUARE.to_vec();
    p.extend([
        [1.0, 1.0],
        [3.0, 3.0],
        [3.0, 1.0],
        [1.0, 3.0],
        [2.0, 0.5],
        [2.0, 3.5],
    ]);
    let m = mesh(&p, &[&[0, 1, 2, 3]], &[&[4, 5], &[6, 7], &[8, 9]], &DELETE);
    assert_eq!(m.steiner.len(), 1, "{:?}", m.steiner);
    assert_eq!(m.steiner[0].point, [2.0, 2.0]);
    for v in 4..10 {
        assert!(has_edge(&m, v, 10), "piece {v} - 10");
    }
}

#[test]
fn a_lake_sharing_an_edge_with_the_shore() {
    // The lake's left side lies on the shore's left side, from y = 1 to 3.
    let mut p = SQUARE.to_vec();
    p.extend([[0.0, 1.0], [2.0, 1.0], [2.0, 3.0], [0.0, 3.0]]);
    let rings: [&[u32]; 2] = [&[0, 1, 2, 3], &[4, 5, 6, 7]];
    // Even-odd: removed right up to the shared edge.
    let m = mesh(&p, &rings, &[], &DELETE);
    assert_eq!(total_area(&p, &m), 12.0);
    assert!(m.summary.overlaps >= 1, "{:?}", m.summary);
    let pos = positions(&p, &m);
    for t in &m.triangles {
        let q = centroid(&pos, t);
        assert!(
            !(q[0] < 2.0 && q[1] > 1.0 && q[1] < 3.0),
            "{t:?} in the lake"
        );
    }
    let k = mesh(&p, &rings, &[], &KEEP);
    assert_eq!(total_area(&p, &k), 16.0);
    let lake: f64 = k
        .triangles
        .iter()
        .zip(&k.regions)
        .filter(|(_, &r)| r == 2)
        .map(|(t, _)| area(&positions(&p, &k), t))
        .sum();
    assert_eq!(lake, 4.0);
    assert!(k
        .depths
        .iter()
        .zip(&k.regions)
        .all(|(&d, &r)| d == u32::from(r == 2)));
    // Winding, both counter-clockwise: the lake is inside twice, land.
    let w = mesh(&p, &rings, &[], &WINDING);
    assert_eq!(total_area(&p, &w), 16.0);
    // Winding with the lake clockwise (a hole, as OGC): removed again.
    let w = mesh(&p, &[&[0, 1, 2, 3], &[7, 6, 5, 4]], &[], &WINDING);
    assert_eq!(total_area(&p, &w), 12.0);
}

#[test]
fn two_overlapping_squares() {
    // [0, 4]^2 and [2, 6]^2: their sides cross at (4, 2) and (2, 4).
    let mut p = SQUARE.to_vec();
    p.extend([[2.0, 2.0], [6.0, 2.0], [6.0, 6.0], [2.0, 6.0]]);
    let rings: [&[u32]; 2] = [&[0, 1, 2, 3], &[4, 5, 6, 7]];
    // Winding: the union.
    let w = mesh(&p, &rings, &[], &WINDING);
    assert_eq!(total_area(&p, &w), 28.0);
    assert!(w.regions.iter().all(|&r| r == 0));
    let mut added: Vec<[f64; 2]> = w.steiner.iter().map(|s| s.point).collect();
    added.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(added, [[2.0, 4.0], [4.0, 2.0]]);
    // Even-odd: the overlap is a hole.
    let e = mesh(&p, &rings, &[], &DELETE);
    assert_eq!(total_area(&p, &e), 24.0);
    let k = mesh(&p, &rings, &[], &KEEP);
    assert_eq!(total_area(&p, &k), 28.0);
    let pos = positions(&p, &k);
    for (i, t) in k.triangles.iter().enumerate() {
        let q = centroid(&pos, t);
        let overlap = q[0] > 2.0 && q[0] < 4.0 && q[1] > 2.0 && q[1] < 4.0;
        assert_eq!(k.regions[i] != 0, overlap, "{t:?}");
        assert_eq!(k.depths[i], u32::from(overlap), "{t:?}");
    }
}

#[test]
fn the_same_ring_given_twice() {
    // By the same indices, and by equal points.
    let mut p = SQUARE.to_vec();
    p.extend(SQUARE);
    for second in [&[0u32, 1, 2, 3][..], &[4, 5, 6, 7][..], &[3, 2, 1, 0][..]] {
        let rings = [&[0u32, 1, 2, 3][..], second];
        // Even-odd: the two cancel, nothing is land.
        let e = mesh(&p, &rings, &[], &DELETE);
        assert!(e.triangles.is_empty(), "{second:?}");
        let k = mesh(&p, &rings, &[], &KEEP);
        assert_eq!(total_area(&p, &k), 16.0);
        assert!(k.depths.iter().all(|&d| d == 1) && k.regions.iter().all(|&r| r != 0));
        // Winding: W = 2 as given, land; reversed, W = 0, nothing.
        let w = mesh(&p, &rings, &[], &WINDING);
        let want = if second[0] == 3 { 0.0 } else { 16.0 };
        assert_eq!(total_area(&p, &w), want, "{second:?}");
    }
}

#[test]
fn an_inverted_ring_under_winding_is_not_land() {
    let cw: [&[u32]; 1] = [&[3, 2, 1, 0]];
    let w = mesh(&SQUARE, &cw, &[], &WINDING);
    assert!(w.triangles.is_empty());
    // Kept, it is an islet at depth 0 (W = -1 as given, 1 normalised).
    let k = mesh(&SQUARE, &cw, &[], &WINDING_KEEP);
    assert_eq!(total_area(&SQUARE, &k), 16.0);
    assert!(k.regions.iter().all(|&r| r == 1) && k.depths.iter().all(|&d| d == 0));
    // Even-odd ignores orientation.
    let e = mesh(&SQUARE, &cw, &[], &DELETE);
    assert_eq!(total_area(&SQUARE, &e), 16.0);
}

// ---------------------------------------------------------------------------------------
// Core bugs found by the property tests, minimised.

/// Three triangles sharing the line y = 10: the face above it inside rings 1 and 2
/// (W = 2, an islet under even-odd) must take the id of a ring winding around it, not of
/// ring 0 below the line.
#[test]
fn regression_an_islet_takes_the_id_of_a_ring_around_it() {
    let p = [
        [0.0, 10.0],
        [7.0, 10.0],
        [7.0, 6.0],
        [8.0, 10.0],
        [8.0, 12.0],
        [13.0, 10.0],
        [0.0, 12.0],
    ];
    let rings: [&[u32]; 3] = [&[0, 1, 2], &[0, 3, 4], &[6, 5, 0]];
    let m = mesh(&p, &rings, &[], &KEEP);
    let c = Case {
        points: p.to_vec(),
        rings: rings.iter().map(|r| r.to_vec()).collect(),
        breaklines: vec![],
    };
    let oracle = rings_of(&c);
    let pos = positions(&p, &m);
    for (i, t) in m.triangles.iter().enumerate() {
        let w = winding_at(&oracle, false, centroid(&pos, t));
        if m.regions[i] != 0 {
            let r = m.regions[i] as usize - 1;
            assert!(w.rings.contains(&r), "{t:?}: region {} for {w:?}", r + 1);
        }
    }
}

/// Three breaklines crossing pairwise, one split at a point on it: edge 4 - 7 lies on no
/// constraint and is not locally Delaunay (point 8 is inside the circle of 7, 4, 0, and
/// the quad is convex).
#[test]
fn regression_crossing_breaklines_stay_constrained_delaunay() {
    let p = [
        [10.0, 13.0],
        [20.0, 40.0],
        [12.0, 10.0],
        [0.0, 30.0],
        [0.0, 10.0],
        [30.0, 40.0],
        [6.0, 20.0],
    ];
    mesh(&p, &[], &[&[0, 1], &[2, 3], &[4, 5]], &DELETE);
}

/// The diagonals of ring 1 cross exactly at input point 7 = (10, 11), after ring 0 has
/// split both: the crossing must be that point, not an added one an ulp away (10,
/// 11.000000000000002), which leaves two vertices where the spec promises one.
#[test]
fn regression_a_crossing_at_an_input_point_is_that_point() {
    let p = [
        [8.0, 11.0],
        [12.0, 14.0],
        [12.0, 10.0],
        [16.0, 16.0],
        [4.0, 6.0],
        [4.0, 16.0],
        [16.0, 6.0],
        [10.0, 11.0],
    ];
    let m = mesh(&p, &[&[0, 1, 2], &[3, 4, 5, 6]], &[], &DELETE);
    for s in &m.steiner {
        let d = (s.point[0] - 10.0).hypot(s.point[1] - 11.0);
        assert!(d > 1e-9, "{s:?} is {d:e} from point 7");
    }
}

/// Ring 1's diagonals cross exactly at (-1, 0), after ring 0 has split both: the added
/// point must be that exact intersection, not (-1, -2.8e-17). Scaled by 2^-137 the error
/// puts its y below `MIN_COORDINATE`, out of the predicates' exact range.
#[test]
fn regression_an_exactly_representable_crossing_is_exact() {
    let p = [
        [8.0, 4.0],
        [-7.0, -2.0],
        [3.0, 2.0],
        [-5.0, -2.0],
        [-5.0, 2.0],
        [3.0, -2.0],
        [-3.0, -1.0],
    ];
    let rings: [&[u32]; 2] = [&[1, 3, 0], &[2, 3, 4, 5]];
    let m = mesh(&p, &rings, &[], &DELETE);
    let added: Vec<[f64; 2]> = m.steiner.iter().map(|s| s.point).collect();
    assert!(added.contains(&[-1.0, 0.0]), "{added:?}");
    let tiny: Vec<[f64; 2]> = p
        .iter()
        .map(|q| [q[0] * 2f64.powi(-137), q[1] * 2f64.powi(-137)])
        .collect();
    mesh(&tiny, &rings, &[], &DELETE);
}

/// `triangulate` adds 2 points here, yet `triangulate_into` with a capacity of 2 fails
/// with `SteinerCapacity { capacity: 2, needed_at_least: 3 }`: the capacity a caller can
/// read off a result must suffice to get that result on the firmware path.
#[test]
fn regression_the_points_added_are_the_capacity_needed() {
    let p = [
        [1.0, 2.0],
        [1.0, 3.0],
        [0.0, 2.0],
        [1.0, 4.0],
        [0.0, 3.0],
        [3.0, 0.0],
        [1.0, 3.0],
        [1.0, 1.0],
    ];
    let lines = PolylineSet::from_slices(&[&[1u32, 2, 3, 4, 5][..], &[7, 6][..]]);
    let inp = Input {
        breaklines: lines.as_polylines(),
        ..Input::points(&p)
    };
    let m = triangulate(&inp, &DELETE).unwrap();
    let o = Options {
        steiner_capacity: m.steiner.len(),
        threads: Some(std::num::NonZeroUsize::MIN),
        ..DELETE
    };
    let mut ws = vec![0u32; islets::sizing::workspace_words(&inp, &o).unwrap()];
    let mut tri = vec![[0u32; 3]; islets::sizing::max_triangles(p.len() + m.steiner.len())];
    let mut added = vec![Steiner::default(); m.steiner.len()];
    let out = islets::Output {
        triangles: &mut tri,
        regions: None,
        depths: None,
        steiner: Some(&mut added[..]),
    };
    let s = islets::triangulate_into(&inp, &o, &mut ws, out).unwrap();
    assert_eq!(s.steiner, m.steiner.len());
    assert_eq!(bits(&added), bits(&m.steiner));
}

/// Ring 1 runs along (0, 4) - (4, 0) both ways; input point 0 = (1, 3) is on that line and
/// added point 7 (ring 0's crossing, (4/3, 8/3) rounded) an ulp off it. Keep mode with the
/// hull leaves a sliver hole 4, 0, 7 where the winding number is 1 (the two traversals
/// got different chains): the output must cover the hull.
#[test]
fn regression_a_segment_given_both_ways_leaves_no_hole() {
    let p = [
        [1.0, 3.0],
        [2.0, 4.0],
        [1.0, 2.0],
        [2.0, 4.0],
        [0.0, 4.0],
        [4.0, 0.0],
        [1.0, 0.0],
    ];
    let hull_keep = Options {
        domain: Domain::ConvexHull,
        keep_islets: true,
        ..Options::DEFAULT
    };
    mesh(&p, &[&[6, 1, 2], &[3, 4, 5, 4]], &[], &hull_keep);
}

/// The ring's edges 0 (length 3.6) and 2 (length 3.2e36) cross at (1, 5/3); the core adds
/// no point and runs edge 0 through vertex 3 = (1, 1), 0.55 off its line: a snap within
/// 2^-48 of the longer segment bends the shorter one. Each segment must stay within the
/// bound relative to its own length.
#[test]
fn regression_a_crossing_snaps_within_the_bound_of_each_segment() {
    let p = [
        [0.0, 1.0],
        [3.0, 3.0],
        [1.0, 3.222222222222222e36],
        [1.0, 1.0],
    ];
    mesh(&p, &[&[0, 1, 2, 3]], &[], &DELETE);
}

/// A ring edge 1.1e36 long crosses another next to vertex (1, 3); (3, 3) is 2 units off
/// the long edge, which is relatively near it (fuzz/regressions/wkt): the crossing snaps
/// to (1, 3) and the checker must find the long edge's chain through it.
#[test]
fn regression_a_snap_near_a_very_long_edge() {
    let p = [
        [0.0, 0.0],
        [4.0, 0.0],
        [4.0, 4.0],
        [1.0, 1.0],
        [3.0, 1.1111111111111112e36],
        [3.0, 3.0],
        [1.0, 3.0],
        [0.5, 0.5],
        [2.0, 1.0],
    ];
    let m = mesh(&p, &[&[0, 1, 2, 0], &[3, 6, 5, 4]], &[&[7, 8]], &DELETE);
    assert_eq!(m.summary.steiner, 0, "{:?}", m.steiner);
}
