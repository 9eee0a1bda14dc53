//! Degenerate inputs: lattices, collinear runs, points on ring edges, deep nesting,
//! touching rings, duplicates, and every error the core can name.

mod common;
use common::*;
use islets::{
    check::check, triangulate, Domain, Error, Input, Options, Polyline, PolylineSet, Segment,
};

fn run(c: &Case, o: Options) -> Result<islets::Mesh, Error> {
    let sets = c.sets();
    let inp = input(c, &sets);
    let m = triangulate(&inp, &o)?;
    check(&inp, &o, &m.triangles).unwrap_or_else(|v| panic!("checker: {v:?}"));
    Ok(m)
}

fn keep() -> Options<'static> {
    Options {
        domain: Domain::Nesting,
        keep_islets: true,
        ..Options::DEFAULT
    }
}

fn square(c: &mut Case, x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<u32> {
    vec![
        c.add([x0, y0]),
        c.add([x1, y0]),
        c.add([x1, y1]),
        c.add([x0, y1]),
    ]
}

#[test]
fn lattice_every_cell_cocircular() {
    let mut c = Case::default();
    let k = 40;
    for i in 0..k {
        for j in 0..k {
            c.add([i as f64, j as f64]);
        }
    }
    let m = run(&c, Options::default()).unwrap();
    // A lattice of k x k points has 2 (k-1)^2 triangles.
    assert_eq!(m.triangles.len(), 2 * (k - 1) * (k - 1));
    // With a lake on the lattice: a ring through lattice points 10..20 along the rows.
    let id = |i: usize, j: usize| (i * k + j) as u32;
    let mut ring = Vec::new();
    for i in 10..20 {
        ring.push(id(i, 10));
    }
    for j in 10..20 {
        ring.push(id(20, j));
    }
    for i in (11..=20).rev() {
        ring.push(id(i, 20));
    }
    for j in (11..=20).rev() {
        ring.push(id(10, j));
    }
    let outer = vec![id(0, 0), id(k - 1, 0), id(k - 1, k - 1), id(0, k - 1)];
    c.rings = vec![outer, ring];
    let m = run(&c, Options::default()).unwrap();
    assert_eq!(m.triangles.len(), 2 * (k - 1) * (k - 1) - 2 * 10 * 10);
    assert_eq!(m.summary.islet_triangles, 200);
    // The lake's unit steps split nothing; each side of the outer square is split at
    // the k - 2 lattice points lying on it.
    assert_eq!(m.summary.splits, 4 * (k - 2));
}

#[test]
fn collinear_run_along_a_ring_and_points_on_edges_split_it() {
    let mut c = Case::default();
    let outer = square(&mut c, 0.0, 0.0, 10.0, 10.0);
    c.rings.push(outer);
    // Points exactly on the bottom and left edges, and one inside.
    for x in 1..10 {
        c.add([x as f64, 0.0]);
    }
    c.add([0.0, 5.0]);
    c.add([5.0, 5.0]);
    let m = run(&c, Options::default()).unwrap();
    assert_eq!(m.summary.splits, 10);
    // 14 boundary vertices and one interior point: 14 - 2 + 2 triangles.
    assert_eq!(m.triangles.len(), 14);
}

#[test]
fn islands_in_lakes_in_islands_any_depth() {
    let mut c = Case::default();
    let mut rings = Vec::new();
    for d in 0..6 {
        let lo = d as f64 * 10.0;
        let hi = 120.0 - d as f64 * 10.0;
        rings.push(square(&mut c, lo, lo, hi, hi));
    }
    c.rings = rings;
    let m = run(&c, keep()).unwrap();
    for (i, t) in m.triangles.iter().enumerate() {
        let (count, inner) = containment(&c, centroid(&c.points, t));
        assert_eq!(m.depths[i] as usize, count - 1);
        let expect = if (count - 1) % 2 == 1 {
            inner.unwrap() as u32 + 1
        } else {
            0
        };
        assert_eq!(m.regions[i], expect);
    }
    let depths: std::collections::BTreeSet<u32> = m.depths.iter().copied().collect();
    assert_eq!(
        depths.into_iter().collect::<Vec<_>>(),
        vec![0, 1, 2, 3, 4, 5]
    );
    let d = run(&c, Options::default()).unwrap();
    let area: f64 = d.triangles.iter().map(|t| area(&c.points, t)).sum();
    // Land: depths 0, 2, 4 (rings 0, 2, 4 minus rings 1, 3, 5).
    let sq = |s: f64| s * s;
    let expect = sq(120.0) - sq(100.0) + sq(80.0) - sq(60.0) + sq(40.0) - sq(20.0);
    assert!((area - expect).abs() < 1e-9, "{area} vs {expect}");
}

/// Every triangle's depth and region in keep mode agree with the containment oracle.
fn assert_regions_match_the_oracle(c: &Case, m: &islets::Mesh) {
    for (i, t) in m.triangles.iter().enumerate() {
        let (count, inner) = containment(c, centroid(&c.points, t));
        assert_eq!(m.depths[i] as usize, count - 1, "{t:?}");
        let expect = if (count - 1) % 2 == 1 {
            inner.unwrap() as u32 + 1
        } else {
            0
        };
        assert_eq!(m.regions[i], expect, "{t:?}");
    }
}

#[test]
fn pinwheel_pocket_bounded_only_by_split_pieces() {
    // Three lakes around a triangular pocket P1 P2 P3 of land. Each side of the pocket is
    // the end of a lake's segment that passes through the next lake's corner (a
    // T-junction, so the segment is split there): the pocket touches its rings only at
    // pieces between a split point and a corner. In the mirror image every ring's inner
    // halves run the other way along the pocket, from the split point to the corner.
    for mirror in [false, true] {
        let f = |p: [f64; 2]| if mirror { [30.0 - p[0], p[1]] } else { p };
        let mut c = Case::default();
        let outer = square(&mut c, -5.0, -5.0, 35.0, 35.0);
        let p1 = c.add(f([10.0, 10.0]));
        let p2 = c.add(f([20.0, 10.0]));
        let p3 = c.add(f([15.0, 18.0]));
        let ring = |c: &mut Case, from: [f64; 2], to: u32, rest: &[[f64; 2]]| {
            let mut r = vec![c.add(f(from)), to];
            r.extend(rest.iter().map(|&q| c.add(f(q))));
            r
        };
        // Lake B: its segment (0,10) -> P2 passes through P1, a corner of lake A.
        let b = ring(&mut c, [0.0, 10.0], p2, &[[18.0, 4.0], [0.0, 4.0]]);
        // Lake C: (25,2) -> P3 passes through P2.
        let cc = ring(&mut c, [25.0, 2.0], p3, &[[22.0, 20.0], [30.0, 6.0]]);
        // Lake A: (20,26) -> P1 passes through P3.
        let a = ring(&mut c, [20.0, 26.0], p1, &[[4.0, 14.0], [12.0, 28.0]]);
        let pocket = c.add(f([15.0, 13.0]));
        c.rings = vec![outer, a, b, cc];
        let m = run(&c, keep()).unwrap();
        assert_eq!(m.summary.splits, 3);
        assert_regions_match_the_oracle(&c, &m);
        let d = run(&c, Options::default()).unwrap();
        let in_pocket = d.triangles.iter().filter(|t| t.contains(&pocket)).count();
        assert_eq!(in_pocket, 3, "the pocket stays land (mirror: {mirror})");
    }
}

#[test]
fn nesting_resolves_rings_listed_in_any_order() {
    // A row of 300 sibling lakes listed right to left (each ring's leftward walk meets
    // the next one in the list), and 40 nested squares listed innermost first.
    let mut c = Case::default();
    let mut rings = vec![square(&mut c, -10.0, -10.0, 3010.0, 100.0)];
    for i in (0..300).rev() {
        let x = 10.0 * i as f64;
        rings.push(vec![
            c.add([x, 40.0]),
            c.add([x + 5.0, 38.0]),
            c.add([x + 6.0, 44.0]),
            c.add([x + 1.0, 46.0]),
        ]);
    }
    let mut nest = Vec::new();
    for d in 0..40 {
        let lo = 1000.0 + d as f64 * 1.0;
        let hi = 1090.0 - d as f64 * 1.0;
        nest.push(square(
            &mut c,
            lo,
            50.0 + d as f64,
            hi,
            99.0 - d as f64 * 0.2,
        ));
    }
    nest.reverse();
    rings.extend(nest);
    c.rings = rings;
    let m = run(&c, keep()).unwrap();
    assert_regions_match_the_oracle(&c, &m);
    assert_eq!(m.depths.iter().max(), Some(&40));
}

#[test]
fn islet_touching_the_boundary_at_a_vertex() {
    let mut c = Case::default();
    let outer = square(&mut c, 0.0, 0.0, 10.0, 10.0);
    // A triangular lake whose corner is the boundary's corner 0 (same point index)...
    let a = c.add([3.0, 1.0]);
    let b = c.add([1.0, 3.0]);
    let lake1 = vec![outer[0], a, b];
    // ...and one touching the top edge at a point of its own lying on that edge.
    let t = c.add([5.0, 10.0]);
    let d = c.add([4.0, 8.0]);
    let e = c.add([6.0, 8.0]);
    let lake2 = vec![t, d, e];
    c.rings = vec![outer, lake1, lake2];
    let m = run(&c, keep()).unwrap();
    let islet: Vec<u32> = m.regions.iter().copied().filter(|&r| r > 0).collect();
    assert_eq!(islet.len(), 2);
    assert!(islet.contains(&2) && islet.contains(&3));
    let d = run(&c, Options::default()).unwrap();
    assert_eq!(d.summary.islet_triangles, 2);
    assert_eq!(d.summary.splits, 1);
}

#[test]
fn touching_islets_and_a_pocket_between_them() {
    // Four lakes touching in a cycle enclose a pocket of land that no ring bounds from
    // inside.
    let mut c = Case::default();
    let outer = square(&mut c, 0.0, 0.0, 30.0, 30.0);
    let p = |c: &mut Case, x: f64, y: f64| c.add([x, y]);
    let (a, b, cc, d) = (
        p(&mut c, 10.0, 15.0),
        p(&mut c, 15.0, 10.0),
        p(&mut c, 20.0, 15.0),
        p(&mut c, 15.0, 20.0),
    );
    let l1 = vec![a, p(&mut c, 5.0, 5.0), b];
    let l2 = vec![b, p(&mut c, 25.0, 5.0), cc];
    let l3 = vec![cc, p(&mut c, 25.0, 25.0), d];
    let l4 = vec![d, p(&mut c, 5.0, 25.0), a];
    let inner = p(&mut c, 15.0, 15.0); // a point in the pocket
    c.rings = vec![outer, l1, l2, l3, l4];
    let m = run(&c, keep()).unwrap();
    for (i, t) in m.triangles.iter().enumerate() {
        let (count, inner) = containment(&c, centroid(&c.points, t));
        assert_eq!(m.depths[i] as usize, count - 1, "{t:?}");
        let expect = if (count - 1) % 2 == 1 {
            inner.unwrap() as u32 + 1
        } else {
            0
        };
        assert_eq!(m.regions[i], expect, "{t:?}");
    }
    // The pocket (4 triangles around the point) stays land.
    let pocket = m.triangles.iter().filter(|t| t.contains(&inner)).count();
    assert_eq!(pocket, 4);
}

#[test]
fn duplicates_are_merged_and_counted() {
    let mut c = Case::default();
    let r = square(&mut c, 0.0, 0.0, 4.0, 4.0);
    c.add([0.0, 0.0]);
    c.add([4.0, 4.0]);
    c.add([2.0, 2.0]);
    c.add([2.0, 2.0]);
    // A ring given through the duplicate of its first point, with a repeated closing point.
    c.rings.push(vec![4, r[1], r[2], r[3], r[0]]);
    let m = run(&c, Options::default()).unwrap();
    assert_eq!(m.summary.points, 8);
    assert_eq!(m.summary.duplicates, 3);
    assert_eq!(m.summary.vertices, 5);
    assert_eq!(m.triangles.len(), 4);
    // Output refers to first occurrences only.
    let used: std::collections::BTreeSet<u32> = m.triangles.iter().flatten().copied().collect();
    assert_eq!(used.into_iter().collect::<Vec<_>>(), vec![0, 1, 2, 3, 6]);
}

#[test]
fn convex_hull_mode_and_hole_seeds() {
    let mut c = Case::default();
    for (x, y) in [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)] {
        c.add([x, y]);
    }
    let lake = square(&mut c, 4.0, 4.0, 6.0, 6.0);
    c.rings = vec![lake];
    let hull = Options {
        domain: Domain::ConvexHull,
        keep_islets: false,
        ..Options::DEFAULT
    };
    let m = run(&c, hull).unwrap();
    assert_eq!(m.triangles.len(), 8);
    // Nesting with the lake as the only ring: only the lake is land.
    let m = run(&c, Options::default()).unwrap();
    assert_eq!(m.triangles.len(), 2);
    // Hole seeds: one seed in the lake; the hull must be a constraint too, or the
    // exterior flood (Triangle's concavity eating) takes the land.
    let sets = c.sets();
    let inp = Input {
        hole_seeds: &[[5.0, 5.0]],
        ..input(&c, &sets)
    };
    let seeded = Options {
        domain: Domain::HoleSeeds,
        keep_islets: false,
        ..Options::DEFAULT
    };
    let m = triangulate(&inp, &seeded).unwrap();
    check(&inp, &seeded, &m.triangles).unwrap();
    assert_eq!(m.triangles.len(), 0);
    c.rings.push(vec![0, 1, 2, 3]);
    let sets = c.sets();
    let seeds = [[5.0, 5.0]];
    let inp = Input {
        hole_seeds: &seeds,
        ..input(&c, &sets)
    };
    let o = Options {
        domain: Domain::HoleSeeds,
        keep_islets: false,
        ..Options::DEFAULT
    };
    let m = triangulate(&inp, &o).unwrap();
    check(&inp, &o, &m.triangles).unwrap();
    assert_eq!(m.triangles.len(), 8);
    assert_eq!(m.summary.islet_triangles, 2);
}

/// The named error with crossings refused (islets 0.1's behaviour); the default must
/// triangulate every input whose only fault is its topology.
fn err(c: &Case) -> Error {
    let sets = c.sets();
    let refuse = Options {
        crossings: islets::Crossings::Refuse,
        ..Options::default()
    };
    let e = triangulate(&input(c, &sets), &refuse).unwrap_err();
    let topology = matches!(
        e,
        Error::ConstraintsCross { .. }
            | Error::ConstraintsOverlap { .. }
            | Error::RingSelfTouching { .. }
            | Error::RingsCross { .. }
    );
    let resolved = triangulate(&input(c, &sets), &Options::default());
    assert_eq!(resolved.is_ok(), topology, "{e:?} -> {resolved:?}");
    e
}

#[test]
fn named_errors() {
    let mut c = Case::default();
    assert_eq!(err(&c), Error::TooFewPoints { distinct: 0 });
    c.add([0.0, 0.0]);
    c.add([0.0, 0.0]);
    assert_eq!(err(&c), Error::TooFewPoints { distinct: 1 });
    c.add([1.0, 1.0]);
    assert_eq!(err(&c), Error::TooFewPoints { distinct: 2 });
    c.add([2.0, 2.0]);
    assert_eq!(err(&c), Error::AllCollinear);
    c.add([f64::NAN, 0.0]);
    assert_eq!(err(&c), Error::NonFiniteCoordinate { point: 4 });
    c.points[4] = [1e300, 0.0];
    assert!(matches!(
        err(&c),
        Error::CoordinateOutOfRange { point: 4, .. }
    ));
    c.points[4] = [0.0, 1e-300];
    assert!(matches!(
        err(&c),
        Error::CoordinateOutOfRange { point: 4, .. }
    ));
    c.points[4] = [5.0, 0.0];
    c.rings = vec![vec![0, 1, 9]];
    assert_eq!(
        err(&c),
        Error::PointIndexOutOfRange {
            polyline: Polyline::Ring(0),
            position: 2,
            index: 9
        }
    );
    c.rings = vec![vec![0, 3, 0]];
    assert_eq!(
        err(&c),
        Error::RingTooShort {
            ring: 0,
            distinct: 2
        }
    );
    // Duplicates reduce a ring below 3 distinct vertices after merging.
    c.rings = vec![vec![0, 1, 3]];
    assert_eq!(
        err(&c),
        Error::RingTooShort {
            ring: 0,
            distinct: 2
        }
    );
    // A flat ring doubles back over its own edge.
    c.rings = vec![vec![0, 2, 3]];
    assert_eq!(
        err(&c),
        Error::ConstraintsOverlap {
            first: Segment {
                polyline: Polyline::Ring(0),
                edge: 2
            },
            second: Segment {
                polyline: Polyline::Ring(0),
                edge: 1
            }
        }
    );
    c.rings.clear();
    c.breaklines = vec![vec![2, 2]];
    assert_eq!(err(&c), Error::BreaklineTooShort { breakline: 0 });
}

#[test]
fn crossing_overlapping_and_self_touching_rings_are_named() {
    let mut c = Case::default();
    let a = square(&mut c, 0.0, 0.0, 10.0, 10.0);
    let b = square(&mut c, 5.0, 5.0, 15.0, 15.0);
    c.rings = vec![a.clone(), b];
    match err(&c) {
        Error::ConstraintsCross { first, second } => {
            assert_eq!(first.polyline, Polyline::Ring(1));
            assert_eq!(second.polyline, Polyline::Ring(0));
        }
        e => panic!("{e:?}"),
    }
    // The same ring twice.
    c.rings = vec![a.clone(), a.clone()];
    assert_eq!(
        err(&c),
        Error::ConstraintsOverlap {
            first: Segment {
                polyline: Polyline::Ring(1),
                edge: 0
            },
            second: Segment {
                polyline: Polyline::Ring(0),
                edge: 0
            }
        }
    );
    // A bow tie crosses itself (and the diagonals pass through point 4 of the second
    // square, so drop it).
    let mut c = Case::default();
    let a = square(&mut c, 0.0, 0.0, 10.0, 10.0);
    c.add([20.0, 20.0]);
    c.rings = vec![vec![a[0], a[2], a[1], a[3]]];
    match err(&c) {
        Error::ConstraintsCross { first, second } => {
            assert_eq!(first.polyline, Polyline::Ring(0));
            assert_eq!(second.polyline, Polyline::Ring(0));
        }
        e => panic!("{e:?}"),
    }
    // A figure eight through one point.
    let m = c.add([20.0, 5.0]);
    let n = c.add([20.0, 0.0]);
    c.rings = vec![vec![a[0], a[1], a[2], m, n, a[1], a[3]]];
    assert!(
        matches!(err(&c), Error::RingSelfTouching { ring: 0, .. }),
        "{:?}",
        err(&c)
    );
    // Two rings sharing an edge.
    let mut c = Case::default();
    let s = square(&mut c, 0.0, 0.0, 10.0, 10.0);
    let e = c.add([20.0, 0.0]);
    let f = c.add([20.0, 10.0]);
    c.rings = vec![s.clone(), vec![s[1], e, f, s[2]]];
    assert!(matches!(err(&c), Error::ConstraintsOverlap { .. }));
}

#[test]
fn rings_crossing_at_shared_vertices_are_refused() {
    // Two diamonds sharing two vertices and crossing at both.
    let mut c = Case::default();
    let p = |c: &mut Case, x: f64, y: f64| c.add([x, y]);
    let (l, r) = (p(&mut c, 0.0, 0.0), p(&mut c, 10.0, 0.0));
    let (t1, b1) = (p(&mut c, 3.0, 5.0), p(&mut c, 7.0, -5.0));
    let (t2, b2) = (p(&mut c, 7.0, 5.0), p(&mut c, 3.0, -5.0));
    // ring 0: l t1 r b1 ; ring 1: l b2 r t2 — they cross at l and r? They share l and r and
    // their edges interleave around both.
    c.rings = vec![vec![l, b1, r, t1], vec![l, b2, r, t2]];
    let e = err(&c);
    assert!(
        matches!(e, Error::RingsCross { .. } | Error::ConstraintsCross { .. }),
        "{e:?}"
    );
}

#[test]
fn rings_crossing_at_points_on_both_segments_are_refused() {
    // Two overlapping squares whose edges cross exactly at two scattered points, vertices
    // of neither ring: both segments are split there, and no edge crosses another.
    let mut c = Case::default();
    let outer = square(&mut c, -20.0, -20.0, 30.0, 30.0);
    let p = c.add([10.0, 5.0]);
    let q = c.add([5.0, 0.0]);
    let a = square(&mut c, 0.0, 0.0, 10.0, 10.0);
    let b = square(&mut c, 5.0, -5.0, 15.0, 5.0);
    c.rings = vec![outer, a, b];
    let e = err(&c);
    assert!(
        matches!(e, Error::RingsCross { point, .. } if point == p || point == q),
        "{e:?}"
    );
}

#[test]
fn polyline_arrays_are_checked() {
    let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
    let idx = [0u32, 1, 2];
    let bad = [0u32, 5];
    let inp = Input {
        rings: islets::Polylines::new(&idx, &bad),
        ..Input::points(&pts)
    };
    assert!(matches!(
        triangulate(&inp, &Options::default()),
        Err(Error::BadPolylineStarts { .. })
    ));
    let set = PolylineSet::from_slices(&[&idx[..]]);
    let inp = Input {
        rings: set.as_polylines(),
        ..Input::points(&pts)
    };
    assert_eq!(
        triangulate(&inp, &Options::default())
            .unwrap()
            .triangles
            .len(),
        1
    );
}

#[test]
fn utm_coordinates_keep_millimetres() {
    let mut c = Case::default();
    let (x0, y0) = (500_000.0, 6_000_000.0);
    let mut rng = Rng(3);
    for _ in 0..500 {
        c.add([
            x0 + (rng.f() * 1000.0 * 1000.0).round() / 1000.0,
            y0 + (rng.f() * 1000.0 * 1000.0).round() / 1000.0,
        ]);
    }
    // A ring whose vertices differ by one millimetre.
    let r = vec![
        c.add([x0 + 100.0, y0 + 100.0]),
        c.add([x0 + 100.001, y0 + 100.0]),
        c.add([x0 + 100.001, y0 + 100.001]),
    ];
    c.rings = vec![r];
    let m = run(&c, keep()).unwrap();
    assert!(m.regions.iter().all(|&r| r == 0));
    // Inside the tiny ring is the only land in nesting mode: one triangle, unless points fell in.
    let d = run(&c, Options::default()).unwrap();
    assert!(!d.triangles.is_empty());
}

/// artem-ogre/CDT's `hanging3` input: the segment's cavity surrounds vertex 2 and has a
/// dangling edge (2, 5), so the cavity method falls back to flips.
#[test]
fn regression_cavity_with_a_dangling_edge() {
    let mut c = Case::default();
    for p in [
        [1534.79, 789.063],
        [-785.078, 788.629],
        [789.094, 533.067],
        [1034.16, 789.067],
        [785.067, 513.067],
        [784.0, 664.004],
        [513.064, 789.067],
    ] {
        c.add(p);
    }
    c.breaklines = vec![vec![0, 1]];
    let m = run(&c, Options::default()).unwrap();
    assert_eq!(m.triangles.len(), 7);
    assert_eq!(m.summary.constraint_edges, 1);
}

/// artem-ogre/CDT's `triple-hanging` input: a segment under a column of points whose
/// cavity passes the column twice, in a workspace sized for only 8 points.
#[test]
fn regression_cavity_passing_a_vertex_twice_in_a_tiny_workspace() {
    let mut c = Case::default();
    for p in [
        [0.0, 40.0],
        [20.0, 37.0],
        [30.0, 43.0],
        [40.0, 37.0],
        [60.0, 40.0],
        [30.0, 45.0],
        [30.0, 48.0],
        [30.0, 55.0],
    ] {
        c.add(p);
    }
    c.breaklines = vec![vec![0, 4]];
    let m = run(&c, Options::default()).unwrap();
    assert_eq!(m.summary.constraint_edges, 1);
    assert_eq!(m.triangles.len(), 2 * 8 - 2 - 5);
}
