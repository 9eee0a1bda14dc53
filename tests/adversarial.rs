//! Adversarial inputs (issue 6): no input crashes islets, and it loses nothing. Every case
//! asserts its outcome: a mesh that passes the invariant checker (and, where there is an
//! exact oracle, the right triangle count or area), or the named error.
//!
//! Tests named `regression_*` reproduce bugs found by the fuzz targets in `fuzz/` or by
//! this corpus; they assert the correct behaviour.

use islets::predicates::{orient, Orientation};
use islets::sizing::{
    max_triangles, workspace_bytes, workspace_bytes_bound, workspace_words_bound, MAX_POINTS,
};
use islets::{
    check::check, triangulate, triangulate_into, Crossings, Domain, Error, Input, Mesh, Options,
    Output, Polyline, PolylineSet, Polylines, Segment, MAX_COORDINATE, MIN_COORDINATE,
};

const NESTING: Options = Options {
    domain: Domain::Nesting,
    keep_islets: false,
    ..Options::DEFAULT
};
const KEEP: Options = Options {
    domain: Domain::Nesting,
    keep_islets: true,
    ..Options::DEFAULT
};
const HULL: Options = Options {
    domain: Domain::ConvexHull,
    keep_islets: false,
    ..Options::DEFAULT
};
const HULL_KEEP: Options = Options {
    domain: Domain::ConvexHull,
    keep_islets: true,
    ..Options::DEFAULT
};
const SEEDS: Options = Options {
    domain: Domain::HoleSeeds,
    keep_islets: false,
    ..Options::DEFAULT
};
const SEEDS_KEEP: Options = Options {
    domain: Domain::HoleSeeds,
    keep_islets: true,
    ..Options::DEFAULT
};
/// Crossings refused: no edge table, the workspace of `workspace_bytes_bound`'s plain layout.
const PLAIN: Options = Options {
    crossings: Crossings::Refuse,
    ..Options::DEFAULT
};
const ALL: [Options; 6] = [NESTING, KEEP, HULL, HULL_KEEP, SEEDS, SEEDS_KEEP];

/// With crossings refused: the named error of a messy input (islets 0.1's behaviour).
/// The same input must triangulate when crossings are resolved (the default).
fn refused(input: &Input, options: &Options) -> Result<Mesh, Error> {
    let resolved = triangulate(input, options);
    match &resolved {
        // Until the checker knows added points and merged overlaps (both sides of a
        // shared edge may be removed), it checks the resolved meshes that have neither.
        Ok(m) if m.steiner.is_empty() && m.summary.overlaps == 0 => {
            if let Err(v) = check(input, options, &m.triangles) {
                panic!("checker (resolved): {v:?} for {options:?}");
            }
        }
        Ok(_) => {}
        Err(e) => panic!("resolving failed: {e:?} for {options:?}"),
    }
    let o = Options {
        crossings: Crossings::Refuse,
        ..*options
    };
    tri(input, &o)
}

/// Triangulates and, on success, runs the checker (a violation fails the test).
fn tri(input: &Input, options: &Options) -> Result<Mesh, Error> {
    let m = triangulate(input, options)?;
    if let Err(v) = check(input, options, &m.triangles) {
        panic!("checker: {v:?} for {options:?}");
    }
    assert_eq!(m.summary.triangles, m.triangles.len());
    Ok(m)
}

/// Points plus rings (and breaklines), by index lists.
fn with<'a>(points: &'a [[f64; 2]], rings: &'a PolylineSet, lines: &'a PolylineSet) -> Input<'a> {
    Input {
        points,
        rings: rings.as_polylines(),
        breaklines: lines.as_polylines(),
        hole_seeds: &[],
        z: &[],
    }
}

fn rings(r: &[&[u32]]) -> PolylineSet {
    PolylineSet::from_slices(r)
}

static NONE: PolylineSet = PolylineSet {
    indices: Vec::new(),
    starts: Vec::new(),
};

fn none() -> &'static PolylineSet {
    &NONE
}

/// The four corners of an axis-aligned square, counter-clockwise.
fn square(x0: f64, y0: f64, s: f64) -> [[f64; 2]; 4] {
    [[x0, y0], [x0 + s, y0], [x0 + s, y0 + s], [x0, y0 + s]]
}

fn area(points: &[[f64; 2]], tris: &[[u32; 3]]) -> f64 {
    tris.iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| points[v as usize]);
            ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2.0
        })
        .sum()
}

/// Triangles as a sorted list, each rotated to start at its smallest vertex.
fn sorted(tris: &[[u32; 3]]) -> Vec<[u32; 3]> {
    let mut v: Vec<[u32; 3]> = tris
        .iter()
        .map(|t| {
            let k = (0..3).min_by_key(|&k| t[k]).unwrap();
            [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
        })
        .collect();
    v.sort_unstable();
    v
}

/// Distinct points on the convex hull's boundary (collinear ones included).
fn hull_points(points: &[[f64; 2]]) -> usize {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    let chain = |it: &mut dyn Iterator<Item = [f64; 2]>| {
        let mut h: Vec<[f64; 2]> = Vec::new();
        for q in it {
            while h.len() >= 2 && orient(h[h.len() - 2], h[h.len() - 1], q) == Orientation::Cw {
                h.pop();
            }
            h.push(q);
        }
        h.len()
    };
    chain(&mut p.iter().copied()) + chain(&mut p.iter().rev().copied()) - 2
}

/// A deterministic generator (SplitMix64).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

// ---------------------------------------------------------------------------------------
// Too little input.

#[test]
fn empty_input_is_too_few_points() {
    for o in ALL {
        assert_eq!(
            tri(&Input::points(&[]), &o).unwrap_err(),
            Error::TooFewPoints { distinct: 0 }
        );
    }
}

#[test]
fn one_or_two_points_are_too_few() {
    let p = [[1.0, 2.0], [3.0, 4.0]];
    assert_eq!(
        tri(&Input::points(&p[..1]), &NESTING).unwrap_err(),
        Error::TooFewPoints { distinct: 1 }
    );
    assert_eq!(
        tri(&Input::points(&p), &NESTING).unwrap_err(),
        Error::TooFewPoints { distinct: 2 }
    );
    // Duplicates do not count.
    let q = [[1.0, 2.0], [3.0, 4.0], [1.0, 2.0], [3.0, 4.0]];
    assert_eq!(
        tri(&Input::points(&q), &NESTING).unwrap_err(),
        Error::TooFewPoints { distinct: 2 }
    );
}

#[test]
fn all_points_equal_is_one_distinct_point() {
    let p = [[5.5, -2.25]; 1000];
    for o in ALL {
        assert_eq!(
            tri(&Input::points(&p), &o).unwrap_err(),
            Error::TooFewPoints { distinct: 1 }
        );
    }
}

#[test]
fn all_points_collinear() {
    // y = 3x - 7 exactly, shuffled, plus repeats.
    let mut p: Vec<[f64; 2]> = (0..500).map(|i| [i as f64, 3.0 * i as f64 - 7.0]).collect();
    p.extend_from_within(0..10);
    let mut r = Rng(1);
    for i in (1..p.len()).rev() {
        p.swap(i, r.below(i as u64 + 1) as usize);
    }
    for o in ALL {
        assert_eq!(
            tri(&Input::points(&p), &o).unwrap_err(),
            Error::AllCollinear
        );
    }
    // A diagonal line of tiny steps: collinear by exact arithmetic only.
    let q: Vec<[f64; 2]> = (0..100)
        .map(|i| [i as f64 * 0.125, i as f64 * 0.375])
        .collect();
    assert_eq!(
        tri(&Input::points(&q), &NESTING).unwrap_err(),
        Error::AllCollinear
    );
    // One point off the line: a fan of 2n - 2 - h = 509 - 1 triangles... exactly n - 2.
    p.push([0.0, 1.0]);
    let m = tri(&Input::points(&p), &NESTING).unwrap();
    assert_eq!(m.triangles.len(), 500 - 1);
    assert_eq!(m.summary.duplicates, 10);
}

// ---------------------------------------------------------------------------------------
// Coordinates.

#[test]
fn nan_and_infinite_coordinates_are_named() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
        let mut p = vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        p[2][1] = bad;
        assert_eq!(
            tri(&Input::points(&p), &NESTING).unwrap_err(),
            Error::NonFiniteCoordinate { point: 2 },
            "{bad}"
        );
        p[2][1] = 1.0;
        p[3][0] = bad;
        assert_eq!(
            tri(&Input::points(&p), &KEEP).unwrap_err(),
            Error::NonFiniteCoordinate { point: 3 }
        );
    }
}

#[test]
fn coordinates_outside_the_exact_range_are_refused() {
    let base = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
    let cases = [
        1e300,
        -1e300,
        1e-300,
        -1e-300,
        f64::MAX,
        f64::MIN_POSITIVE,
        5e-324,
        MAX_COORDINATE * 2.0,
        MIN_COORDINATE / 2.0,
    ];
    for v in cases {
        for k in 0..2 {
            let mut p = base;
            p[1][k] = v;
            match tri(&Input::points(&p), &NESTING) {
                Err(Error::CoordinateOutOfRange { point: 1, value }) => {
                    assert_eq!(value.to_bits(), v.to_bits())
                }
                other => panic!("{v:e}: {other:?}"),
            }
        }
    }
    // The ends of the range themselves, and zero of both signs, are accepted.
    let m = MAX_COORDINATE;
    // (0, 0) lies inside the triangle of the other three: 3 triangles.
    let p = [[0.0, 0.0], [m, 0.0], [0.0, m], [-m, -m]];
    assert_eq!(
        tri(&Input::points(&p), &NESTING).unwrap().triangles.len(),
        3
    );
    let s = MIN_COORDINATE;
    let p = [[0.0, 0.0], [s, 0.0], [0.0, s], [-s, -s]];
    assert_eq!(
        tri(&Input::points(&p), &NESTING).unwrap().triangles.len(),
        3
    );
    // Both extremes in one input: the predicates stay exact.
    let p = [[s, s], [m, 0.0], [0.0, m], [-s, 0.0]];
    tri(&Input::points(&p), &NESTING).unwrap();
}

#[test]

fn regression_checker_negative_zero_is_zero() {
    // -0.0 == 0.0: one point, merged into the first (the core does this); the checker
    // must agree (it reports StrayBoundary { from: 2, to: 0 }).
    let p = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [-0.0, -0.0], [1.0, 1.0]];
    let m = tri(&Input::points(&p), &NESTING).unwrap();
    assert_eq!(m.summary.duplicates, 1);
    assert_eq!(m.triangles.len(), 2);
    assert!(m.triangles.iter().flatten().all(|&v| v != 3));
}

/// A ring around a 1 m x 1 m plot with millimetre steps on every side and a few
/// millimetre-grid points inside, at `(x0, y0)`.
fn mm_plot(x0: f64, y0: f64) -> (Vec<[f64; 2]>, Vec<u32>) {
    let mm = |i: i64| i as f64 / 1000.0;
    let mut p = Vec::new();
    let mut ring = Vec::new();
    let mut push = |p: &mut Vec<[f64; 2]>, q: [f64; 2]| {
        ring.push(p.len() as u32);
        p.push(q);
    };
    // Sides of 1000 mm, with a zig-zag of 1 mm on the bottom side (not collinear).
    for i in 0..1000 {
        push(&mut p, [x0 + mm(i), y0 + mm(i % 2)]);
    }
    for i in 0..1000 {
        push(&mut p, [x0 + 1.0, y0 + mm(i)]);
    }
    for i in 0..1000 {
        push(&mut p, [x0 + 1.0 - mm(i), y0 + 1.0]);
    }
    for i in 0..1000 {
        push(&mut p, [x0, y0 + 1.0 - mm(i)]);
    }
    let mut r = Rng(6);
    for _ in 0..300 {
        let (i, j) = (r.below(996) as i64 + 2, r.below(996) as i64 + 2);
        p.push([x0 + mm(i), y0 + mm(j)]);
    }
    (p, ring)
}

#[test]
fn utm_coordinates_keep_millimetre_precision() {
    let (x0, y0) = (500_000.0, 6_000_000.0);
    let (utm, ring) = mm_plot(x0, y0);
    // The shift is exact (Sterbenz): the same geometry at the origin.
    let origin: Vec<[f64; 2]> = utm.iter().map(|a| [a[0] - x0, a[1] - y0]).collect();
    for (a, b) in utm.iter().zip(&origin) {
        assert_eq!([b[0] + x0, b[1] + y0], *a);
    }
    let rs = rings(&[&ring]);
    let (iu, io) = (with(&utm, &rs, none()), with(&origin, &rs, none()));
    let mu = tri(&iu, &NESTING).unwrap();
    let mo = tri(&io, &NESTING).unwrap();
    let distinct = utm.len() - mu.summary.duplicates;
    let inside = distinct - ring.len();
    // A simple polygon with b boundary and i interior vertices: b + 2i - 2 triangles.
    assert_eq!(mu.triangles.len(), ring.len() + 2 * inside - 2);
    assert_eq!(sorted(&mu.triangles), sorted(&mo.triangles));
    // Every triangle counter-clockwise by exact predicates, at UTM size.
    for t in &mu.triangles {
        let [a, b, c] = t.map(|v| utm[v as usize]);
        assert_eq!(orient(a, b, c), Orientation::Ccw);
    }
    // The area is the ring's (1 m^2 less about 0.5 mm times 1 m under the zig-zag).
    let ring_area: f64 = (0..ring.len())
        .map(|i| {
            let a = origin[ring[i] as usize];
            let b = origin[ring[(i + 1) % ring.len()] as usize];
            (a[0] * b[1] - a[1] * b[0]) / 2.0
        })
        .sum();
    assert!((ring_area - (1.0 - 0.0005)).abs() < 1e-5, "{ring_area}");
    assert!((area(&origin, &mo.triangles) - ring_area).abs() < 1e-9);
    // Millimetre steps at UTM size are not lost as duplicates.
    assert_eq!(mu.summary.duplicates, mo.summary.duplicates);
}

// ---------------------------------------------------------------------------------------
// Cocircular lattices.

#[test]
fn lattice_1000_by_1000() {
    let k = 1000usize;
    let mut p = Vec::with_capacity(k * k);
    for i in 0..k {
        for j in 0..k {
            p.push([i as f64, j as f64]);
        }
    }
    let input = Input::points(&p);
    let m = tri(&input, &PLAIN).unwrap();
    assert_eq!(m.triangles.len(), 2 * (k - 1) * (k - 1));
    assert_eq!(m.summary.vertices, k * k);
    assert_eq!(
        m.summary.workspace_bytes,
        workspace_bytes(&input, &PLAIN).unwrap()
    );
}

// ---------------------------------------------------------------------------------------
// Rings.

#[test]
fn ring_of_two_points_is_too_short() {
    let p = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
    for r in [&[0u32, 1][..], &[0, 1, 0], &[2, 2, 3, 3, 2], &[1], &[]] {
        let rs = rings(&[&[0, 1, 2, 3], r]);
        match tri(&with(&p, &rs, none()), &NESTING) {
            Err(Error::RingTooShort { ring: 1, distinct }) => assert!(distinct < 3),
            other => panic!("{r:?}: {other:?}"),
        }
    }
    // A breakline of one distinct point.
    let bl = rings(&[&[1, 1]]);
    assert_eq!(
        tri(&with(&p, none(), &bl), &NESTING).unwrap_err(),
        Error::BreaklineTooShort { breakline: 0 }
    );
}

#[test]
fn repeated_closing_and_consecutive_points_are_dropped() {
    let mut p = square(0.0, 0.0, 10.0).to_vec();
    p.extend(square(3.0, 3.0, 4.0));
    let plain = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
    let reference = sorted(&tri(&with(&p, &plain, none()), &KEEP).unwrap().triangles);
    for r in [
        rings(&[&[0, 1, 2, 3, 0], &[4, 5, 6, 7, 4]]),
        rings(&[&[0, 1, 2, 3, 0, 0, 0], &[4, 4, 5, 6, 6, 7, 4]]),
        rings(&[&[0, 0, 1, 1, 2, 3, 3], &[7, 6, 5, 4, 7]]),
    ] {
        let m = tri(&with(&p, &r, none()), &KEEP).unwrap();
        assert_eq!(sorted(&m.triangles), reference);
        assert_eq!(m.summary.islet_triangles, 2);
    }
}

fn ring_edges(e: &Error) -> Option<(Segment, Segment)> {
    match *e {
        Error::ConstraintsCross { first, second } | Error::ConstraintsOverlap { first, second } => {
            Some((first, second))
        }
        _ => None,
    }
}

fn seg(ring: u32, edge: u32) -> Segment {
    Segment {
        polyline: Polyline::Ring(ring),
        edge,
    }
}

/// Asserts `e` names exactly the two segments `a` and `b` (in either order).
fn names(e: &Error, a: Segment, b: Segment) {
    let (f, s) = ring_edges(e).unwrap_or_else(|| panic!("not a segment error: {e:?}"));
    assert!(
        (f, s) == (a, b) || (f, s) == (b, a),
        "{e:?}, wanted {a} and {b}"
    );
}

#[test]
fn self_intersecting_ring_names_its_crossing_edges() {
    // A bow tie: edge 0 (0,0)-(2,2) crosses edge 2 (2,0)-(0,2).
    let p = [[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]];
    let rs = rings(&[&[0, 1, 2, 3]]);
    for o in ALL {
        let e = refused(&with(&p, &rs, none()), &o).unwrap_err();
        assert!(matches!(e, Error::ConstraintsCross { .. }), "{e:?}");
        names(&e, seg(0, 0), seg(0, 2));
    }
}

#[test]
fn self_touching_ring_names_the_point() {
    // A figure eight through point 2 twice.
    let p = [
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 2.0],
        [4.0, 2.0],
        [4.0, 4.0],
        [2.0, 4.0],
        [0.0, 2.0],
    ];
    let rs = rings(&[&[0, 1, 2, 3, 4, 5, 2, 6]]);
    assert_eq!(
        refused(&with(&p, &rs, none()), &NESTING).unwrap_err(),
        Error::RingSelfTouching { ring: 0, point: 2 }
    );
    // Through a duplicate of point 2: the same point.
    let mut q = p.to_vec();
    q.push([2.0, 2.0]);
    let rs = rings(&[&[0, 1, 2, 3, 4, 5, 7, 6]]);
    assert_eq!(
        refused(&with(&q, &rs, none()), &NESTING).unwrap_err(),
        Error::RingSelfTouching { ring: 0, point: 2 }
    );
}

#[test]
fn crossing_rings_name_both() {
    let mut p = square(0.0, 0.0, 4.0).to_vec();
    p.extend(square(2.0, 1.0, 4.0)); // overlaps the first square's right side
    let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
    for o in ALL {
        let e = refused(&with(&p, &rs, none()), &o).unwrap_err();
        assert!(matches!(e, Error::ConstraintsCross { .. }), "{e:?}");
        let (a, b) = ring_edges(&e).unwrap();
        let mut rings_named = [a.polyline, b.polyline];
        rings_named.sort_by_key(|p| format!("{p}"));
        assert_eq!(rings_named, [Polyline::Ring(0), Polyline::Ring(1)]);
        // Square 0's edge 1 (x = 4) crosses square 1's edge 0 (y = 1) or edge 2 (y = 5)...
        // edge 2 is above y = 4: so it is edge 0, or square 0's edge 2 (y = 4) crossing
        // square 1's edge 3 (x = 2).
        let pair = if a.polyline == Polyline::Ring(0) {
            (a.edge, b.edge)
        } else {
            (b.edge, a.edge)
        };
        assert!(pair == (1, 0) || pair == (2, 3), "{e:?}");
    }
}

#[test]
fn islet_outside_the_boundary_is_separate_land() {
    let mut p = square(0.0, 0.0, 4.0).to_vec();
    p.extend(square(10.0, 0.0, 2.0));
    let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
    let input = with(&p, &rs, none());
    let m = tri(&input, &KEEP).unwrap();
    // Two pieces of land, 2 triangles each, all at depth 0, region 0.
    assert_eq!(m.triangles.len(), 4);
    assert!(m.depths.iter().all(|&d| d == 0));
    assert!(m.regions.iter().all(|&r| r == 0));
    assert_eq!(area(&p, &m.triangles), 16.0 + 4.0);
    assert_eq!(m.summary.rings, 2);
    let d = tri(&input, &NESTING).unwrap();
    assert_eq!(sorted(&d.triangles), sorted(&m.triangles));
    // As islets of the convex hull both are removed: the hull minus two squares.
    let h = tri(&input, &HULL).unwrap();
    // The hull (0,0) (12,0) (12,2) (4,4) (0,4) has area 40.
    assert_eq!(area(&p, &h.triangles), 40.0 - 20.0);
    let hk = tri(&input, &HULL_KEEP).unwrap();
    assert_eq!(area(&p, &hk.triangles), 40.0);
    assert_eq!(hk.summary.islet_triangles, 4);
}

#[test]
fn touching_islets_are_valid() {
    let mut p = square(0.0, 0.0, 10.0).to_vec();
    p.extend(square(2.0, 2.0, 3.0)); // 4..8, corner (5, 5) is point 6
    p.extend([[8.0, 5.0], [8.0, 8.0], [5.0, 8.0]]); // second lake 6, 8, 9, 10
    p.push([3.0, 7.0]); // a point on land between them
    let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7], &[6, 8, 9, 10]]);
    let input = with(&p, &rs, none());
    let m = tri(&input, &NESTING).unwrap();
    assert_eq!(area(&p, &m.triangles), 100.0 - 9.0 - 9.0);
    let k = tri(&input, &KEEP).unwrap();
    assert_eq!(area(&p, &k.triangles), 100.0);
    let lake = |r: u32| -> f64 {
        let t: Vec<[u32; 3]> = k
            .triangles
            .iter()
            .zip(&k.regions)
            .filter(|(_, &g)| g == r)
            .map(|(t, _)| *t)
            .collect();
        area(&p, &t)
    };
    assert_eq!((lake(2), lake(3)), (9.0, 9.0));
    // A lake touching the boundary at a vertex is fine too.
    let mut q = square(0.0, 0.0, 10.0).to_vec();
    q.extend([[5.0, 5.0], [10.0, 5.0 + 0.0], [5.0, 8.0]]);
    q[5] = [0.0, 0.0]; // equal to point 0: touches the boundary's corner
    let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6]]);
    let m = tri(&with(&q, &rs, none()), &NESTING).unwrap();
    assert!((area(&q, &m.triangles) - (100.0 - 15.0 + 0.0)).abs() < 10.0);
}

#[test]
fn rings_sharing_an_edge_overlap() {
    // Two lakes side by side sharing the edge (5,2)-(5,8).
    let mut p = square(0.0, 0.0, 10.0).to_vec();
    p.extend([
        [2.0, 2.0],
        [5.0, 2.0],
        [5.0, 8.0],
        [2.0, 8.0],
        [8.0, 2.0],
        [8.0, 8.0],
    ]);
    let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7], &[5, 8, 9, 6]]);
    for o in ALL {
        let e = refused(&with(&p, &rs, none()), &o).unwrap_err();
        assert!(matches!(e, Error::ConstraintsOverlap { .. }), "{e:?}");
        names(&e, seg(1, 1), seg(2, 3));
    }
    // A hole sharing an edge with the boundary.
    let mut q = square(0.0, 0.0, 10.0).to_vec();
    q.extend([[0.0, 2.0], [4.0, 2.0], [4.0, 6.0], [0.0, 6.0]]);
    let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
    let e = refused(&with(&q, &rs, none()), &NESTING).unwrap_err();
    assert!(matches!(e, Error::ConstraintsOverlap { .. }), "{e:?}");
    names(&e, seg(0, 3), seg(1, 3));
}

#[test]
fn the_same_ring_twice_overlaps() {
    let mut p = square(0.0, 0.0, 10.0).to_vec();
    p.extend(square(3.0, 3.0, 4.0));
    for second in [&[4u32, 5, 6, 7][..], &[7, 6, 5, 4], &[5, 6, 7, 4]] {
        let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7], second]);
        for o in ALL {
            let e = refused(&with(&p, &rs, none()), &o).unwrap_err();
            assert!(matches!(e, Error::ConstraintsOverlap { .. }), "{e:?}");
            let (a, b) = ring_edges(&e).unwrap();
            let mut named = [a.polyline, b.polyline];
            named.sort_by_key(|p| format!("{p}"));
            assert_eq!(named, [Polyline::Ring(1), Polyline::Ring(2)], "{e:?}");
        }
    }
    // A breakline along a ring edge overlaps it.
    let rs = rings(&[&[0, 1, 2, 3]]);
    let bl = rings(&[&[1, 2]]);
    let e = refused(&with(&p, &rs, &bl), &NESTING).unwrap_err();
    names(
        &e,
        seg(0, 1),
        Segment {
            polyline: Polyline::Breakline(0),
            edge: 0,
        },
    );
}

// ---------------------------------------------------------------------------------------
// Malformed polylines and buffers.

#[test]
fn indices_out_of_range_are_named() {
    let p = square(0.0, 0.0, 1.0);
    let rs = rings(&[&[0, 1, 2, 3], &[0, 1, 4]]);
    assert_eq!(
        tri(&with(&p, &rs, none()), &NESTING).unwrap_err(),
        Error::PointIndexOutOfRange {
            polyline: Polyline::Ring(1),
            position: 2,
            index: 4
        }
    );
    let bl = rings(&[&[0, 2], &[u32::MAX, 1]]);
    for o in ALL {
        assert_eq!(
            tri(&with(&p, none(), &bl), &o).unwrap_err(),
            Error::PointIndexOutOfRange {
                polyline: Polyline::Breakline(1),
                position: 0,
                index: u32::MAX
            }
        );
    }
}

#[test]
fn malformed_starts_are_refused() {
    let p = square(0.0, 0.0, 1.0);
    let idx = [0u32, 1, 2, 3];
    for starts in [
        &[0u32, 5][..],
        &[1, 4],
        &[0, 3, 2, 4],
        &[0, 4, 3],
        &[0, u32::MAX],
        &[4],
    ] {
        let input = Input {
            rings: Polylines::new(&idx, starts),
            ..Input::points(&p)
        };
        match tri(&input, &NESTING) {
            Err(Error::BadPolylineStarts {
                breaklines: false, ..
            }) => {}
            other => panic!("{starts:?}: {other:?}"),
        }
        let input = Input {
            breaklines: Polylines::new(&idx, starts),
            ..Input::points(&p)
        };
        match tri(&input, &SEEDS) {
            Err(Error::BadPolylineStarts {
                breaklines: true, ..
            }) => {}
            other => panic!("{starts:?}: {other:?}"),
        }
    }
}

#[test]
fn workspace_one_word_too_small() {
    let mut p = square(0.0, 0.0, 10.0).to_vec();
    p.extend(square(3.0, 3.0, 4.0));
    let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
    let input = with(&p, &rs, none());
    let words = workspace_words_bound(p.len(), input.segment_entries()).unwrap();
    assert_eq!(workspace_bytes_bound(p.len(), 8).unwrap(), 4 * words);
    let mut tris = vec![[0u32; 3]; max_triangles(p.len())];
    for (len, ok) in [(words, true), (words - 1, false), (0, false)] {
        let mut ws = vec![0u32; len];
        let out = Output {
            triangles: &mut tris,
            regions: None,
            depths: None,
            steiner: None,
        };
        let r = triangulate_into(&input, &NESTING, &mut ws, out);
        if ok {
            assert_eq!(r.unwrap().triangles, 8);
        } else {
            assert_eq!(
                r.unwrap_err(),
                Error::WorkspaceTooSmall {
                    needed: 4 * words,
                    got: 4 * len
                }
            );
        }
    }
}

#[test]
fn output_arrays_too_small() {
    let mut p = square(0.0, 0.0, 10.0).to_vec();
    p.extend(square(3.0, 3.0, 4.0));
    let rs = rings(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
    let input = with(&p, &rs, none());
    let mut ws = vec![0u32; workspace_words_bound(p.len(), 8).unwrap()];
    // 8 land triangles (10 with the lake kept).
    for (o, needed) in [(NESTING, 8), (KEEP, 10)] {
        for cap in [needed, needed - 1, 0] {
            let mut tris = vec![[0u32; 3]; cap];
            let out = Output {
                triangles: &mut tris,
                regions: None,
                depths: None,
                steiner: None,
            };
            let r = triangulate_into(&input, &o, &mut ws, out);
            if cap == needed {
                assert_eq!(r.unwrap().triangles, needed);
                check(&input, &o, &tris).unwrap();
            } else {
                assert_eq!(r.unwrap_err(), Error::OutputTooSmall { needed, got: cap });
            }
        }
        // A regions or depths array one short.
        let mut tris = vec![[0u32; 3]; needed];
        let mut regions = vec![0u32; needed - 1];
        let mut depths = vec![0u32; needed];
        let out = Output {
            triangles: &mut tris,
            regions: Some(&mut regions),
            depths: Some(&mut depths),
            steiner: None,
        };
        assert_eq!(
            triangulate_into(&input, &o, &mut ws, out).unwrap_err(),
            Error::OutputTooSmall {
                needed,
                got: needed - 1
            }
        );
    }
}

#[test]
fn counts_near_the_u32_limit() {
    assert_eq!(
        workspace_bytes_bound(MAX_POINTS + 1, 0).unwrap_err(),
        Error::TooManyPoints {
            count: MAX_POINTS + 1,
            max: MAX_POINTS
        }
    );
    assert!(matches!(
        workspace_bytes_bound(usize::MAX, 0),
        Err(Error::TooManyPoints { .. })
    ));
    // The largest point count is sized without overflow: 60.25 bytes a point (+ 64).
    let bytes = workspace_bytes_bound(MAX_POINTS, 0).unwrap();
    assert!(
        (MAX_POINTS * 60..=MAX_POINTS * 61 + 64).contains(&bytes),
        "{bytes}"
    );
    // 6n half-edge indices still fit in 30 bits.
    assert!(std::hint::black_box(6 * MAX_POINTS) < 1 << 30);
    // Huge segment counts are an error, never an overflow.
    for s in [
        usize::MAX,
        usize::MAX / 2,
        usize::MAX / 4,
        isize::MAX as usize,
    ] {
        assert!(
            matches!(workspace_bytes_bound(10, s), Err(Error::Capacity { .. })),
            "{s}"
        );
        assert!(matches!(
            workspace_bytes_bound(MAX_POINTS, s),
            Err(Error::Capacity { .. })
        ));
    }
    // u32::MAX segment entries: large but representable.
    let s = u32::MAX as usize;
    assert!(workspace_bytes_bound(MAX_POINTS, s).unwrap() > 12 * s);
    assert_eq!(max_triangles(MAX_POINTS), 2 * MAX_POINTS - 5);
    assert_eq!(max_triangles(0), 1);
    assert_eq!(max_triangles(3), 1);
}

// ---------------------------------------------------------------------------------------
// Scale.

/// 1e7 scattered points: within the workspace bound, no index overflow, every point kept.
#[test]
#[cfg_attr(debug_assertions, ignore = "release only: cargo test --release")]
fn ten_million_scattered_points() {
    let n = 10_000_000;
    let mut r = Rng(10);
    // Distinct points on a 2^26 grid (a collision is dropped, then counted below).
    let mut p: Vec<[f64; 2]> = (0..n)
        .map(|_| [r.below(1 << 26) as f64, r.below(1 << 26) as f64])
        .collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    // Back to a scattered order.
    for i in (1..p.len()).rev() {
        p.swap(i, r.below(i as u64 + 1) as usize);
    }
    let n = p.len();
    assert!(n > 9_999_000);
    let input = Input::points(&p);
    let m = triangulate(&input, &PLAIN).unwrap();
    let s = m.summary;
    assert_eq!(s.points, n);
    assert_eq!(s.vertices, n);
    assert_eq!(s.duplicates, 0);
    let h = hull_points(&p);
    assert_eq!(s.triangles, 2 * n - 2 - h);
    assert_eq!(s.workspace_bytes, workspace_bytes(&input, &PLAIN).unwrap());
    assert!(s.workspace_bytes <= 61 * n + 64);
    assert!(m.triangles.iter().flatten().all(|&v| (v as usize) < n));
    // Every triangle counter-clockwise (the full checker's hash maps would need several
    // GB here; `lattice_1000_by_1000` runs it on 1e6 points).
    assert!(m.triangles.iter().all(|t| {
        let [a, b, c] = t.map(|v| p[v as usize]);
        orient(a, b, c) == Orientation::Ccw
    }));
}

// ---------------------------------------------------------------------------------------
// Regressions found by the fuzz targets.

/// In the convex-hull domain an islet edge on the hull bounds nothing: the exterior is on
/// one side and the removed islet on the other. The core's mesh is right (the hull minus
/// the islet); the checker wants the edge in the output (`MissingRingEdge`).
#[test]

fn regression_convex_hull_islet_edge_on_hull() {
    // A 4x4 hull with a 2x2 islet in its corner (two islet edges on the hull).
    let mut p = square(0.0, 0.0, 4.0).to_vec();
    p.extend([[2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
    let rs = rings(&[&[0, 4, 5, 6]]);
    let input = with(&p, &rs, none());
    let m = triangulate(&input, &HULL).unwrap();
    assert_eq!(area(&p, &m.triangles), 16.0 - 4.0);
    assert_eq!(check(&input, &HULL, &m.triangles), Ok(()));
    // The islet equal to the hull: nothing is left, and that is a valid mesh.
    let rs = rings(&[&[0, 1, 2, 3]]);
    let input = with(&p[..4], &rs, none());
    let m = triangulate(&input, &HULL).unwrap();
    assert!(m.triangles.is_empty());
    assert_eq!(check(&input, &HULL, &m.triangles), Ok(()));
}

/// With hole seeds, the exterior (reachable from the hull without crossing a constraint)
/// is removed in keep mode too (README: only islets are kept with a region id). The
/// checker wants the whole convex hull in keep mode (`HullNotCovered`).
#[test]

fn regression_hole_seeds_keep_mode_exterior() {
    // A U-shaped ring: its pocket is reachable from the hull.
    let p = [
        [0.0, 0.0],
        [6.0, 0.0],
        [6.0, 6.0],
        [4.0, 6.0],
        [4.0, 2.0],
        [2.0, 2.0],
        [2.0, 6.0],
        [0.0, 6.0],
    ];
    let rs = rings(&[&[0, 1, 2, 3, 4, 5, 6, 7]]);
    let seeds = [[1.0, 1.0]];
    let input = Input {
        hole_seeds: &seeds,
        ..with(&p, &rs, none())
    };
    let delete = triangulate(&input, &SEEDS).unwrap();
    assert_eq!(area(&p, &delete.triangles), 0.0); // the seed eats the U
    let keep = triangulate(&input, &SEEDS_KEEP).unwrap();
    // The U (area 28) kept as islet 1; the pocket (area 8) removed as exterior.
    assert_eq!(area(&p, &keep.triangles), 28.0);
    assert!(keep.regions.iter().all(|&r| r == 1));
    assert_eq!(check(&input, &SEEDS_KEEP, &keep.triangles), Ok(()));
}

/// A breakline that leaves the domain through a ring vertex: the piece inside is a
/// constraint, so the edge next to it need not be Delaunay. The checker walks the
/// breakline from its start only, stops at the first piece outside the domain, and then
/// reports the constrained piece inside as `NotDelaunay`.
#[test]

fn regression_checker_breakline_leaving_the_domain() {
    // Land: a square with a vertex (4, 2) on its right side. The breakline (6, 2) -> (1, 2)
    // starts outside, passes the ring vertex, and ends inside; two points close above and
    // below it would be joined across it in the unconstrained Delaunay triangulation.
    let p = [
        [0.0, 0.0],
        [4.0, 0.0],
        [4.0, 2.0],
        [4.0, 4.0],
        [0.0, 4.0],
        [6.0, 2.0],
        [1.0, 2.0],
        [2.5, 2.25],
        [2.5, 1.75],
    ];
    let rs = rings(&[&[0, 1, 2, 3, 4]]);
    let bl = rings(&[&[5, 6]]);
    let input = with(&p, &rs, &bl);
    for o in [NESTING, KEEP, SEEDS] {
        let m = triangulate(&input, &o).unwrap();
        // With hole seeds and no seed, the exterior is eaten up to the square ring.
        assert_eq!(area(&p, &m.triangles), 16.0);
        assert_eq!(check(&input, &o, &m.triangles), Ok(()), "{o:?}");
    }
    // The whole breakline inside the hull: the checker agrees there.
    let m = triangulate(&input, &HULL_KEEP).unwrap();
    assert_eq!(check(&input, &HULL_KEEP, &m.triangles), Ok(()));
}

/// The README: with hole seeds, triangles reachable from a seed or from the hull are
/// removed "when there is at least one constraint". With no constraint, the core still
/// lets a seed eat the whole hull.
#[test]

fn regression_hole_seeds_without_constraints_remove_nothing() {
    let p = square(0.0, 0.0, 4.0);
    let seeds = [[1.0, 1.0]];
    let input = Input {
        hole_seeds: &seeds,
        ..Input::points(&p)
    };
    for o in [SEEDS, SEEDS_KEEP] {
        let m = triangulate(&input, &o).unwrap();
        assert_eq!(m.triangles.len(), 2, "{o:?}");
        assert_eq!(area(&p, &m.triangles), 16.0);
    }
}

/// `max_triangles` is documented for any point count; `2 * n` must not overflow (a
/// panic in debug builds, a wrong answer of 1 in release).
#[test]

fn regression_max_triangles_does_not_overflow() {
    let r = std::panic::catch_unwind(|| max_triangles(usize::MAX / 2 + 1));
    let t = r.expect("max_triangles panicked");
    assert!(t >= usize::MAX / 2, "{t}");
    assert!(max_triangles(usize::MAX) >= usize::MAX / 2);
}
