//! Crossings, overlaps and pinched rings resolved by the core (issue #10): small cases
//! whose answer is known by hand, each checked by the invariant checker too.

use islets::{Crossings, Domain, Fill, Input, Options, PolylineSet};

fn run(
    points: &[[f64; 2]],
    rings: &[&[u32]],
    breaklines: &[&[u32]],
    options: &Options,
) -> Result<islets::Mesh, islets::Error> {
    let r = PolylineSet::from_slices(rings);
    let b = PolylineSet::from_slices(breaklines);
    let input = Input {
        rings: r.as_polylines(),
        breaklines: b.as_polylines(),
        ..Input::points(points)
    };
    islets::triangulate(
        &input,
        &Options {
            regions: true,
            ..*options
        },
    )
}

fn area(points: &[[f64; 2]], mesh: &islets::Mesh, pick: impl Fn(usize) -> bool) -> f64 {
    let p = |v: u32| -> [f64; 2] {
        let v = v as usize;
        if v < points.len() {
            points[v]
        } else {
            mesh.steiner[v - points.len()].point
        }
    };
    let mut sum = 0.0;
    for (i, t) in mesh.triangles.iter().enumerate() {
        if !pick(i) {
            continue;
        }
        let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
        sum += ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2.0;
    }
    sum
}

const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];

#[test]
fn two_crossing_breaklines_get_one_point_at_the_intersection() {
    let mut pts = SQUARE.to_vec();
    pts.extend([[1.0, 1.0], [3.0, 3.0], [1.0, 3.0], [3.0, 1.0]]);
    let m = run(&pts, &[], &[&[4, 5], &[6, 7]], &Options::default()).unwrap();
    assert_eq!(m.summary.steiner, 1);
    assert_eq!(m.steiner[0].point, [2.0, 2.0]);
    assert_eq!(m.summary.crossings, 1);
    // Four pieces through the added point 8.
    for v in [4u32, 5, 6, 7] {
        let has = m.triangles.iter().any(|t| {
            (0..3).any(|k| (t[k] == v && t[(k + 1) % 3] == 8) || (t[k] == 8 && t[(k + 1) % 3] == v))
        });
        assert!(has, "no edge {v} - 8");
    }
    assert!((area(&pts, &m, |_| true) - 16.0).abs() < 1e-12);
    let refused = Options {
        crossings: Crossings::Refuse,
        ..Options::default()
    };
    assert!(matches!(
        run(&pts, &[], &[&[4, 5], &[6, 7]], &refused),
        Err(islets::Error::ConstraintsCross { .. })
    ));
}

#[test]
fn overlapping_squares_unite_by_winding_and_cancel_by_even_odd() {
    // Two 4x4 squares overlapping in a 2x4 strip, both counter-clockwise.
    let pts = [
        [0.0, 0.0],
        [4.0, 0.0],
        [4.0, 4.0],
        [0.0, 4.0],
        [2.0, 0.5],
        [6.0, 0.5],
        [6.0, 4.5],
        [2.0, 4.5],
    ];
    let rings: [&[u32]; 2] = [&[0, 1, 2, 3], &[4, 5, 6, 7]];
    let winding = Options {
        fill: Fill::Winding,
        ..Options::default()
    };
    let w = run(&pts, &rings, &[], &winding).unwrap();
    assert_eq!(w.summary.steiner, 2);
    let union = 16.0 + 16.0 - 2.0 * 3.5;
    assert!(
        (area(&pts, &w, |_| true) - union).abs() < 1e-9,
        "{}",
        area(&pts, &w, |_| true)
    );
    let e = run(&pts, &rings, &[], &Options::default()).unwrap();
    let xor = union - 2.0 * 3.5;
    assert!(
        (area(&pts, &e, |_| true) - xor).abs() < 1e-9,
        "{}",
        area(&pts, &e, |_| true)
    );
    // In keep mode the overlap is an islet of depth 1 (inside two rings).
    let keep = Options {
        keep_islets: true,
        ..Options::default()
    };
    let k = run(&pts, &rings, &[], &keep).unwrap();
    let islet = area(&pts, &k, |i| k.regions[i] != 0);
    assert!((islet - 7.0).abs() < 1e-9, "{islet}");
    assert!(k
        .depths
        .iter()
        .zip(&k.regions)
        .all(|(&d, &r)| (r == 0) == (d == 0)));
}

#[test]
fn a_lake_sharing_an_edge_with_the_shore_is_removed_up_to_it() {
    // Shore 0..4 x 0..4; lake 0..2 x 1..3 shares x = 0 from y = 1 to 3.
    let pts = [
        [0.0, 0.0],
        [4.0, 0.0],
        [4.0, 4.0],
        [0.0, 4.0],
        [0.0, 1.0],
        [2.0, 1.0],
        [2.0, 3.0],
        [0.0, 3.0],
    ];
    let rings: [&[u32]; 2] = [&[0, 1, 2, 3], &[4, 5, 6, 7]];
    let m = run(&pts, &rings, &[], &Options::default()).unwrap();
    assert_eq!(m.summary.steiner, 0);
    assert!(m.summary.overlaps >= 1);
    assert!((area(&pts, &m, |_| true) - 12.0).abs() < 1e-12);
    let keep = Options {
        keep_islets: true,
        ..Options::default()
    };
    let k = run(&pts, &rings, &[], &keep).unwrap();
    let lake = area(&pts, &k, |i| k.regions[i] == 2);
    assert!((lake - 4.0).abs() < 1e-12, "{lake}");
}

#[test]
fn the_same_ring_twice_cancels_under_even_odd() {
    let rings: [&[u32]; 2] = [&[0, 1, 2, 3], &[3, 2, 1, 0]];
    let e = run(&SQUARE, &rings, &[], &Options::default()).unwrap();
    assert_eq!(e.triangles.len(), 0);
    let winding = Options {
        fill: Fill::Winding,
        domain: Domain::Nesting,
        ..Options::default()
    };
    // Given orientations: one counter-clockwise, one clockwise: W = 0, nothing is land.
    let w = run(&SQUARE, &rings, &[], &winding).unwrap();
    assert_eq!(w.triangles.len(), 0);
    let same: [&[u32]; 2] = [&[0, 1, 2, 3], &[0, 1, 2, 3]];
    let w2 = run(&SQUARE, &same, &[], &winding).unwrap();
    assert!((area(&SQUARE, &w2, |_| true) - 16.0).abs() < 1e-12);
}

/// Found by CI's fuzz smoke run at b8c5f6a: with no room left, `resolve::add_point` read
/// the vertex at a crossing after the flips that unconstrained the crossed edge had moved
/// the half-edge, so the segment was routed through another vertex and one crossing was
/// never made; the run with room for one point fewer than needed succeeded.
#[test]
fn regression_a_crossing_at_a_vertex_with_no_room_left_is_that_vertex() {
    use islets::sizing::{max_triangles, workspace_words};
    use islets::{Output, Polylines, Steiner};
    let input = Input {
        points: &fuzzed::POINTS,
        rings: Polylines::new(&fuzzed::RINGS, &fuzzed::RING_STARTS),
        breaklines: Polylines::new(&fuzzed::LINES, &fuzzed::LINE_STARTS),
        hole_seeds: &[],
        z: &fuzzed::Z,
    };
    let options = Options {
        domain: Domain::ConvexHull,
        keep_islets: true,
        fill: Fill::Winding,
        crossings: Crossings::Resolve,
        ..Options::default()
    };
    let mesh = islets::triangulate(&input, &options).unwrap();
    let added = mesh.steiner.len();
    assert!(added > 1, "the case adds points ({added})");
    let firmware = |capacity: usize| {
        let o = Options {
            steiner_capacity: capacity,
            threads: Some(std::num::NonZeroUsize::MIN),
            ..options
        };
        let mut ws = vec![0u32; workspace_words(&input, &o).unwrap()];
        let mut tri = vec![[0u32; 3]; max_triangles(input.points.len() + capacity)];
        let mut st = vec![Steiner::default(); capacity];
        let out = Output {
            triangles: &mut tri,
            regions: None,
            depths: None,
            steiner: Some(&mut st[..]),
        };
        islets::triangulate_into(&input, &o, &mut ws, out).map(|s| {
            tri.truncate(s.triangles);
            (tri, s.steiner)
        })
    };
    let (mut tri, n) = firmware(added).unwrap();
    assert_eq!(n, added);
    let mut expected = mesh.triangles.clone();
    tri.sort_unstable();
    expected.sort_unstable();
    assert_eq!(tri, expected);
    match firmware(added - 1) {
        Err(islets::Error::SteinerCapacity {
            capacity,
            needed_at_least,
        }) => assert_eq!((capacity, needed_at_least), (added - 1, added)),
        other => panic!("room for {} of {added} points: {other:?}", added - 1),
    }
}

/// The input of the regression above, as the fuzz target decoded it.
mod fuzzed {
    pub const POINTS: [[f64; 2]; 54] = [
        [-1.3877787807814457e-17, 4.163336342344337e-17],
        [1.1102230246251565e-16, -1.3877787807814457e-17],
        [-2.7755575615628914e-17, 4.163336342344337e-17],
        [-1.1102230246251565e-16, -6.938893903907228e-17],
        [-8.326672684688674e-17, 8.326672684688674e-17],
        [-1.1102230246251565e-16, -2.7755575615628914e-17],
        [-1.1102230246251565e-16, 4.163336342344337e-17],
        [-6.938893903907228e-17, 1.3877787807814457e-17],
        [-6.938893903907228e-17, -9.71445146547012e-17],
        [4.163336342344337e-17, 1.3877787807814457e-17],
        [2.7755575615628914e-17, -1.1102230246251565e-16],
        [8.326672684688674e-17, -8.326672684688674e-17],
        [-1.1102230246251565e-16, -8.326672684688674e-17],
        [-8.326672684688674e-17, -1.1102230246251565e-16],
        [6.938893903907228e-17, 5.551115123125783e-17],
        [1.3877787807814457e-17, -1.1102230246251565e-16],
        [-5.551115123125783e-17, 5.551115123125783e-17],
        [-9.71445146547012e-17, 0.0],
        [4.163336342344337e-17, -1.1102230246251565e-16],
        [-1.1102230246251565e-16, -1.1102230246251565e-16],
        [-9.71445146547012e-17, -1.3877787807814457e-17],
        [9.71445146547012e-17, -2.7755575615628914e-17],
        [-6.938893903907228e-17, 8.326672684688674e-17],
        [-6.938893903907228e-17, 0.0],
        [-5.551115123125783e-17, -1.3877787807814457e-17],
        [4.163336342344337e-17, -6.938893903907228e-17],
        [-8.326672684688674e-17, -4.163336342344337e-17],
        [5.551115123125783e-17, -6.938893903907228e-17],
        [2.7755575615628914e-17, -8.326672684688674e-17],
        [6.938893903907228e-17, -6.938893903907228e-17],
        [8.326672684688674e-17, 5.551115123125783e-17],
        [-1.1102230246251565e-16, -8.326672684688674e-17],
        [-1.1102230246251565e-16, -5.551115123125783e-17],
        [8.326672684688674e-17, 8.326672684688674e-17],
        [1.1102230246251565e-16, -4.163336342344337e-17],
        [1.1102230246251565e-16, 0.0],
        [9.71445146547012e-17, -5.551115123125783e-17],
        [0.0, 8.326672684688674e-17],
        [1.1102230246251565e-16, -8.326672684688674e-17],
        [-1.1102230246251565e-16, 2.7755575615628914e-17],
        [-5.551115123125783e-17, -1.1102230246251565e-16],
        [-1.1102230246251565e-16, 9.71445146547012e-17],
        [-5.551115123125783e-17, -8.326672684688674e-17],
        [-1.3877787807814457e-17, 0.0],
        [2.7755575615628914e-17, -8.326672684688674e-17],
        [-6.938893903907228e-17, -1.1102230246251565e-16],
        [6.938893903907228e-17, -1.3877787807814457e-17],
        [-1.1102230246251565e-16, 1.3877787807814457e-17],
        [-8.326672684688674e-17, -5.551115123125783e-17],
        [-6.938893903907228e-17, 0.0],
        [0.0, 0.0],
        [-5.551115123125783e-17, 8.326672684688674e-17],
        [-5.551115123125783e-17, 0.0],
        [0.0, 8.326672684688674e-17],
    ];
    pub const Z: [f64; 54] = [
        -2.0, 4.0, 1.0, 3.0, -4.0, 3.0, 3.0, 3.0, 3.0, -1.0, 1.0, 0.0, 3.0, 3.0, -1.0, 3.0, -1.0,
        -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, 0.0, 2.0, -1.0, -4.0, -3.0, -3.0, 0.0, 0.0, -3.0, -2.0,
        -1.0, -2.0, 2.0, 4.0, -4.0, 4.0, 0.0, -1.0, 3.0, 4.0, -3.0, 1.0, -4.0, -4.0, 1.0, -3.0,
        -2.0, 1.0, -2.0, -4.0, 4.0,
    ];
    pub const RINGS: [u32; 24] = [
        1, 44, 31, 3, 8, 45, 46, 47, 45, 48, 49, 10, 5, 32, 8, 22, 38, 48, 14, 13, 20, 2, 12, 15,
    ];
    pub const RING_STARTS: [u32; 5] = [0, 5, 11, 21, 24];
    pub const LINES: [u32; 4] = [50, 51, 52, 53];
    pub const LINE_STARTS: [u32; 2] = [0, 4];
}

/// Found by a 3-minute core fuzz run (kept as `fuzz/regressions/core/
/// pieces_crossing_beside_a_vertex_their_segments_meet_at`): coordinates near 1e39, and
/// ring 2's segment 15 (point 15 to 16) runs exactly through point 9 (0, 0), where ring 1's
/// segments 5 (7 to 9) and 6 (9 to 8) end. Segment 15 was split first at a rounded
/// crossing, so its piece passed point 9 at 1.5e22 (an ulp of 1e39 is 2e23) and crossed both
/// of ring 1's pieces there. The input segments do not cross, so the crossings came from
/// the pieces: two added points beside point 9, too far to snap to it (64 ulps of their own
/// coordinates), and 1.5e22 off segment 15, far more than their coordinates allow
/// (`SteinerOffSegment`). The segments meet at point 9: the pieces are routed through it.
#[test]
fn regression_pieces_crossing_beside_the_vertex_where_their_segments_meet_use_it() {
    let input = Input {
        points: &fuzzed_1e39::POINTS,
        rings: islets::Polylines::new(&fuzzed_1e39::RINGS, &fuzzed_1e39::RING_STARTS),
        breaklines: islets::Polylines::new(&fuzzed_1e39::LINES, &fuzzed_1e39::LINE_STARTS),
        hole_seeds: &[[-2.722258935367508e39, -2.722258935367508e39]],
        z: &[],
    };
    let options = Options {
        domain: Domain::ConvexHull,
        fill: Fill::Winding,
        crossings: Crossings::Resolve,
        ..Options::default()
    };
    let mesh = islets::triangulate(&input, &options).unwrap();
    islets::check::check_mesh(&input, &options, &mesh.triangles, &mesh.steiner).unwrap();
    // Ring 2's segment 15 and ring 1's segments 5 and 6 meet only at point 9.
    for s in &mesh.steiner {
        let mut named = s.segments;
        named.sort_unstable();
        assert!(
            named != [5, 15] && named != [6, 15],
            "a point added where segments 5 or 6 meet segment 15: {s:?}"
        );
    }
    // Point 9 is a vertex of the output on both sides of segment 15.
    assert!(mesh.triangles.iter().any(|t| t.contains(&9)));
}

/// The input of the regression above, as the fuzz target decoded it.
mod fuzzed_1e39 {
    pub const POINTS: [[f64; 2]; 17] = [
        [-2.0416942015256308e39, -1.7014118346046923e39],
        [1.361129467683754e39, 1.7014118346046923e39],
        [-2.0416942015256308e39, -1.7014118346046923e39],
        [1.7014118346046923e39, -1.7014118346046923e39],
        [1.7014118346046923e39, -2.722258935367508e39],
        [-2.0416942015256308e39, -2.722258935367508e39],
        [-1.7014118346046923e38, -1.7014118346046923e39],
        [2.3819765684465692e39, -1.7014118346046923e39],
        [2.3819765684465692e39, -6.80564733841877e38],
        [0.0, 0.0],
        [0.0, 2.0416942015256308e39],
        [-6.80564733841877e38, -2.0416942015256308e39],
        [2.3819765684465692e39, 1.361129467683754e39],
        [2.3819765684465692e39, -1.361129467683754e39],
        [3.402823669209385e38, -2.0416942015256308e39],
        [-1.7014118346046923e39, 1.361129467683754e39],
        [1.7014118346046923e39, -1.361129467683754e39],
    ];
    pub const RINGS: [u32; 17] = [5, 4, 3, 6, 2, 7, 9, 8, 7, 10, 11, 12, 14, 13, 12, 15, 16];
    pub const RING_STARTS: [u32; 4] = [0, 5, 11, 17];
    pub const LINES: [u32; 5] = [0, 2, 5, 13, 15];
    pub const LINE_STARTS: [u32; 2] = [0, 5];
}

/// Found by a 10-minute core fuzz run (kept as `fuzz/regressions/core/
/// crossing_below_the_exact_range`): points at small multiples of `MIN_COORDINATE`
/// (2^-190), where two segments can cross below it. The core added the crossing as it was,
/// a point with x = 0.4 * 2^-190 that the predicates are not exact for, and the checker
/// reported `BadSteiner`. Two of its segments are enough: now the run fails and names the
/// crossing that would have been added point 0 (vertex 4) and its coordinate.
#[test]
fn regression_a_crossing_below_the_exact_range_is_an_error() {
    let m = islets::MIN_COORDINATE;
    let pts = [[4.0, -6.0], [-7.0, -2.0], [3.0, -8.0], [-8.0, 6.0]].map(|p| [p[0] * m, p[1] * m]);
    match run(&pts, &[], &[&[0, 1], &[2, 3]], &Options::default()) {
        Err(islets::Error::CoordinateOutOfRange { point: 4, value }) => {
            assert!(value > 0.0 && value < m, "{value:e}");
        }
        other => panic!("a crossing at x = 0.4 * 2^-190: {other:?}"),
    }
}

/// The other side of the regression above: a crossing below `MIN_COORDINATE` in one
/// coordinate but far from it in the other is only a rounding away from an axis, and is put
/// on it.
#[test]
fn a_crossing_a_hair_off_an_axis_is_put_on_it() {
    let a = (-140f64).exp2();
    // (-a, 0) to (3a + 2^-191, 4) crosses y = 1 at x = 2^-193, below 2^-190.
    let pts = [
        [-1.0, 1.0],
        [1.0, 1.0],
        [-a, 0.0],
        [3.0 * a + (-191f64).exp2(), 4.0],
    ];
    let lines: [&[u32]; 2] = [&[0, 1], &[2, 3]];
    let mesh = run(&pts, &[], &lines, &Options::default()).unwrap();
    assert_eq!(mesh.steiner.len(), 1);
    assert_eq!(mesh.steiner[0].point, [0.0, 1.0]);
    let b = PolylineSet::from_slices(&lines);
    let input = Input {
        breaklines: b.as_polylines(),
        ..Input::points(&pts)
    };
    islets::check::check_mesh(&input, &Options::default(), &mesh.triangles, &mesh.steiner).unwrap();
}

/// A bug of the fix for the 1e39 case above, found by a random search of two segments
/// from one point at an angle of 1e-16, crossed by two verticals: routing a piece through
/// the point where its segment touches the other is right only where the pieces cross
/// beside that point. Farther along (the verticals' rounded crossings make the pieces cross
/// there) the piece turned back through it, over and over, until the crossing work stack
/// ran out (`CapacityExceeded`). The touch point is now taken only inside both pieces' boxes.
#[test]
fn regression_pieces_crossing_far_from_where_their_segments_touch_are_not_routed_back() {
    let pts = [
        [0.0, 0.0],
        [3.275257547659564, 2.252802740359708],
        [3.275257547659564, 2.2528027403597086],
        [0.34683088272499035, -1.0],
        [0.34683088272499035, 5.0],
        [0.5385335568460132, -1.0],
        [0.5385335568460132, 5.0],
        [3.275257547659564, -2.0],
        [-1.0, 6.758408221079124],
    ];
    let rings: [&[u32]; 2] = [&[0, 1, 7], &[0, 8, 2]];
    let lines: [&[u32]; 2] = [&[3, 4], &[5, 6]];
    let (r, b) = (
        PolylineSet::from_slices(&rings),
        PolylineSet::from_slices(&lines),
    );
    let input = Input {
        rings: r.as_polylines(),
        breaklines: b.as_polylines(),
        ..Input::points(&pts)
    };
    for fill in [Fill::Winding, Fill::EvenOdd] {
        let options = Options {
            domain: Domain::ConvexHull,
            keep_islets: true,
            fill,
            ..Options::default()
        };
        let mesh = run(&pts, &rings, &lines, &options).unwrap();
        islets::check::check_mesh(&input, &options, &mesh.triangles, &mesh.steiner).unwrap();
    }
}
