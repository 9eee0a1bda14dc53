//! The parallel Delaunay phase (feature `parallel`): for any number of threads the mesh
//! is the same set of triangles as with one, on scattered points, lattices (every cell
//! cocircular), duplicates, clusters and coastlines with lakes; and it is the Delaunay
//! triangulation the tie rule defines.
#![cfg(feature = "parallel")]

mod common;

use common::{push_circle, Rng};
use islets::predicates::{in_circle, orient, Orientation};
use islets::{triangulate, Crossings, Domain, Input, Options, PolylineSet, MIN_STRIP_POINTS};
use std::num::NonZeroUsize;

/// `threads` for `Options::threads`.
fn on(threads: usize) -> Option<NonZeroUsize> {
    Some(NonZeroUsize::new(threads).expect("at least one thread"))
}

/// The triangles as a sorted list, each rotated to start at its smallest vertex, with
/// their region and depth.
fn canonical(m: &islets::Mesh) -> Vec<([u32; 3], u32, u32)> {
    let mut t: Vec<_> = m
        .triangles
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let k = (0..3).min_by_key(|&k| v[k]).unwrap();
            let r = m.regions.get(i).copied().unwrap_or(0);
            let d = m.depths.get(i).copied().unwrap_or(0);
            ([v[k], v[(k + 1) % 3], v[(k + 2) % 3]], r, d)
        })
        .collect();
    t.sort_unstable();
    t
}

/// Runs `input` with 1, 2, 3 and 4 threads and checks that the meshes agree and that
/// the run with several threads did use them.
fn same_for_any_threads(input: &Input<'_>, base: Options) -> islets::Mesh {
    let one = triangulate(
        input,
        &Options {
            threads: on(1),
            ..base
        },
    )
    .unwrap();
    assert_eq!(one.summary.threads, 1);
    let want = canonical(&one);
    for threads in 2..=4 {
        let m = triangulate(
            input,
            &Options {
                threads: on(threads),
                ..base
            },
        )
        .unwrap();
        let strips = threads.min(input.points.len() / MIN_STRIP_POINTS);
        assert_eq!(m.summary.threads, strips.max(1), "threads {threads}");
        assert_eq!(canonical(&m), want, "threads {threads}");
        assert_eq!(m.summary.triangles, one.summary.triangles);
        assert_eq!(m.summary.duplicates, one.summary.duplicates);
        assert_eq!(m.summary.vertices, one.summary.vertices);
    }
    one
}

/// The Delaunay triangulation of `pts` (no constraints) on up to `threads` threads.
fn points_on(pts: &[[f64; 2]], threads: usize) -> islets::Mesh {
    let o = Options {
        threads: on(threads),
        ..Options::DEFAULT
    };
    triangulate(&Input::points(pts), &o).unwrap()
}

fn scattered(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|_| [rng.f() * 1000.0, rng.f() * 1000.0])
        .collect()
}

#[test]
fn scattered_points() {
    let pts = scattered(200_000 + 17, 1);
    same_for_any_threads(&Input::points(&pts), Options::DEFAULT);
}

/// Every cell of a lattice is cocircular: only the tie rule decides its diagonals, and it
/// must decide them the same way in every strip and in the border triangulation.
#[test]
fn lattice_with_duplicates() {
    let side = 300;
    let mut pts: Vec<[f64; 2]> = (0..side * side)
        .map(|k| [(k % side) as f64, (k / side) as f64])
        .collect();
    // Copies of every 97th point, after the originals: duplicates of earlier points.
    let copies: Vec<[f64; 2]> = pts.iter().step_by(97).copied().collect();
    pts.extend(copies);
    let m = same_for_any_threads(&Input::points(&pts), Options::DEFAULT);
    assert!(m.summary.duplicates > 900);
    assert_eq!(m.summary.triangles, 2 * (side - 1) * (side - 1));
}

/// A lattice split at a column: strips whose borders run through a lattice column, where
/// points of both strips share an x.
#[test]
fn lattice_in_a_rectangle_split_inside_a_column() {
    let (w, h) = (180, 400);
    let pts: Vec<[f64; 2]> = (0..w * h)
        .map(|k| [(k / h) as f64 * 0.5, (k % h) as f64 * 0.25 - 3.0])
        .collect();
    same_for_any_threads(&Input::points(&pts), Options::DEFAULT);
}

/// Clustered points: strips of very different extents, long thin triangles near the
/// borders, and points exactly on the split keys' x.
#[test]
fn clusters_and_shared_coordinates() {
    let mut rng = Rng(7);
    let mut pts = Vec::new();
    for c in 0..12 {
        let (cx, cy) = (rng.f() * 1e6, rng.f() * 1e6);
        let spread = 10f64.powi(c % 5);
        for _ in 0..9000 {
            let x = (cx + rng.f() * spread).round();
            pts.push([x, cy + rng.f() * spread]);
        }
    }
    same_for_any_threads(&Input::points(&pts), Options::DEFAULT);
}

/// The result is the Delaunay triangulation of the tie rule: no vertex is inside any
/// triangle's circle, ties included (checked against every point near each triangle, via
/// a grid).
#[test]
fn the_parallel_mesh_is_the_perturbed_delaunay_triangulation() {
    let side = 260;
    let mut rng = Rng(3);
    // Half a lattice, half scattered points on the same square: ties and general position.
    let mut pts: Vec<[f64; 2]> = (0..side * side / 2)
        .map(|k| [(k % side) as f64, (k / side) as f64 * 2.0])
        .collect();
    pts.extend((0..side * side / 2).map(|_| [rng.f() * side as f64, rng.f() * side as f64]));
    let m = points_on(&pts, 2);
    assert_eq!(m.summary.threads, 2);
    let cell = 4.0;
    let cells = (side as f64 / cell) as usize + 2;
    let mut grid = vec![Vec::new(); cells * cells];
    let at = |p: [f64; 2]| ((p[0] / cell) as usize).min(cells - 1);
    let at_y = |p: [f64; 2]| ((p[1] / cell) as usize).min(cells - 1);
    for (i, &p) in pts.iter().enumerate() {
        grid[at_y(p) * cells + at(p)].push(i as u32);
    }
    for t in &m.triangles {
        let [a, b, c] = t.map(|v| pts[v as usize]);
        assert_eq!(orient(a, b, c), Orientation::Ccw);
        // Circumcircle's bounding cells.
        let d = 2.0 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        let (b2, c2) = (
            (b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2),
            (c[0] - a[0]).powi(2) + (c[1] - a[1]).powi(2),
        );
        let ux = ((c[1] - a[1]) * b2 - (b[1] - a[1]) * c2) / d;
        let uy = ((b[0] - a[0]) * c2 - (c[0] - a[0]) * b2) / d;
        let r = (ux * ux + uy * uy).sqrt() * 1.001 + 1e-9;
        let (x0, x1) = (a[0] + ux - r, a[0] + ux + r);
        let (y0, y1) = (a[1] + uy - r, a[1] + uy + r);
        let cx = |x: f64| ((x.max(0.0) / cell) as usize).min(cells - 1);
        for gy in cx(y0)..=cx(y1) {
            for gx in cx(x0)..=cx(x1) {
                for &v in &grid[gy * cells + gx] {
                    assert!(
                        !in_circle(a, b, c, pts[v as usize]),
                        "point {v} inside triangle {t:?}"
                    );
                }
            }
        }
    }
}

/// A square of land with lakes and islands in them, and breaklines that cross: the rest
/// of the pipeline (constraints, crossings, the islet search) gives the same mesh on the
/// parallel Delaunay phase.
#[test]
fn lakes_islands_and_crossing_breaklines() {
    let mut rng = Rng(11);
    let mut pts = scattered(100_000, 5);
    let mut rings: Vec<Vec<u32>> = Vec::new();
    push_circle(&mut pts, &mut rings, [500.0, 500.0], 499.0, 400);
    for _ in 0..60 {
        let c = [100.0 + rng.f() * 800.0, 100.0 + rng.f() * 800.0];
        // Lakes of radius 12, islands inside of radius 5: none overlaps a neighbour's
        // lake when their centres are far enough apart, which the filter keeps.
        push_circle(&mut pts, &mut rings, c, 12.0, 24);
        push_circle(&mut pts, &mut rings, c, 5.0, 12);
    }
    // Drop lakes that would overlap: keep the first of any pair closer than 30.
    let centre = |r: &Vec<u32>| {
        let p = r
            .iter()
            .map(|&v| pts[v as usize])
            .fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        [p[0] / r.len() as f64, p[1] / r.len() as f64]
    };
    let mut kept: Vec<Vec<u32>> = vec![rings[0].clone()];
    let mut centres: Vec<[f64; 2]> = Vec::new();
    for pair in rings[1..].chunks(2) {
        let c = centre(&pair[0]);
        if centres
            .iter()
            .all(|o| (o[0] - c[0]).hypot(o[1] - c[1]) > 30.0)
        {
            centres.push(c);
            kept.extend(pair.iter().cloned());
        }
    }
    let mut lines = Vec::new();
    for _ in 0..40 {
        let a = pts.len() as u32;
        pts.push([50.0 + rng.f() * 900.0, 50.0 + rng.f() * 900.0]);
        pts.push([50.0 + rng.f() * 900.0, 50.0 + rng.f() * 900.0]);
        lines.push(vec![a, a + 1]);
    }
    let ring_refs: Vec<&[u32]> = kept.iter().map(|r| r.as_slice()).collect();
    let line_refs: Vec<&[u32]> = lines.iter().map(|r| r.as_slice()).collect();
    let rs = PolylineSet::from_slices(&ring_refs);
    let ls = PolylineSet::from_slices(&line_refs);
    let input = Input {
        rings: rs.as_polylines(),
        breaklines: ls.as_polylines(),
        ..Input::points(&pts)
    };
    for keep_islets in [false, true] {
        let o = Options {
            domain: Domain::Nesting,
            keep_islets,
            crossings: Crossings::Resolve,
            ..Options::DEFAULT
        };
        let m = same_for_any_threads(&input, o);
        assert!(m.summary.crossings > 0);
        assert!(m.summary.islet_triangles > 0);
    }
}

/// Too few points for two strips, or all on one line: one thread, no error.
#[test]
fn small_and_degenerate_inputs_fall_back_to_one_thread() {
    let pts = scattered(MIN_STRIP_POINTS, 2);
    let m = points_on(&pts, 8);
    assert_eq!(m.summary.threads, 1);
    // Two strips whose second is one vertical line of points: its strip cannot be
    // triangulated alone, so the phase runs on one thread.
    let mut pts = scattered(MIN_STRIP_POINTS + 100, 4);
    pts.extend((0..MIN_STRIP_POINTS + 100).map(|k| [2000.0, k as f64]));
    let m = points_on(&pts, 2);
    assert_eq!(m.summary.threads, 1);
    let one = points_on(&pts, 1);
    assert_eq!(canonical(&m), canonical(&one));
}

/// One thread with room to allocate builds on a copy of the points in insertion order
/// (`parallel::build_copied`); the firmware path builds in place. The meshes are the same
/// slot for slot (triangles, their order, regions), with duplicates and with refinement
/// (whose order follows the slots).
#[test]
fn the_copied_build_is_the_in_place_build_slot_for_slot() {
    use islets::sizing::{max_triangles, workspace_words};
    use islets::{Output, Steiner};
    // Above the size from which one thread builds on a copy (65 536 points).
    let mut pts = scattered(70_000, 11);
    // Repeats (the first of each stays the representative) and a lattice patch.
    for i in 0..300 {
        let p = pts[i * 7];
        pts.push(p);
    }
    for i in 0..40 {
        for j in 0..40 {
            pts.push([2.0 + 0.01 * i as f64, 3.0 + 0.01 * j as f64]);
        }
    }
    for quality in [islets::Quality::OFF, islets::Quality::angle(25.0)] {
        let options = Options {
            threads: on(1),
            quality,
            ..Options::DEFAULT
        };
        let input = Input::points(&pts);
        let with_regions = Options {
            regions: true,
            ..options
        };
        let copied = islets::triangulate(&input, &with_regions).unwrap();
        let o = Options {
            steiner_capacity: copied.steiner.len(),
            ..options
        };
        let mut ws = vec![0u32; workspace_words(&input, &o).unwrap()];
        let mut tri = vec![[0u32; 3]; max_triangles(pts.len() + o.steiner_capacity)];
        let mut regions = vec![0u32; tri.len()];
        let mut st = vec![Steiner::default(); o.steiner_capacity];
        let out = Output {
            triangles: &mut tri,
            regions: Some(&mut regions[..]),
            depths: None,
            steiner: Some(&mut st[..]),
        };
        let s = islets::triangulate_into(&input, &o, &mut ws, out).unwrap();
        assert!(copied.summary.duplicates >= 300, "{:?}", copied.summary);
        assert_eq!(s.duplicates, copied.summary.duplicates);
        assert_eq!(&tri[..s.triangles], &copied.triangles[..], "{quality:?}");
        assert_eq!(&regions[..s.triangles], &copied.regions[..], "{quality:?}");
        let bits = |v: &[Steiner]| {
            v.iter()
                .map(|s| s.point.map(f64::to_bits))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&st[..s.steiner]), bits(&copied.steiner), "{quality:?}");
    }
}

/// Many lakes with islands (the clean fast path, no crossings): the phases after the
/// Delaunay one on threads (the nesting walks, the land pass) give the same mesh, its
/// regions and depths, as one thread, in delete and keep mode and with hole seeds.
#[test]
fn many_islets_on_the_fast_path() {
    let mut pts = scattered(150_000, 21);
    let mut rings: Vec<Vec<u32>> = Vec::new();
    let mut seeds = Vec::new();
    push_circle(&mut pts, &mut rings, [500.0, 500.0], 499.0, 600);
    // A 24 x 24 grid of lakes of radius 9 (cells of 28), each with an island of radius 4.
    for i in 0..24 {
        for j in 0..24 {
            let c = [
                500.0 + (i as f64 - 11.5) * 28.0,
                500.0 + (j as f64 - 11.5) * 28.0,
            ];
            push_circle(&mut pts, &mut rings, c, 9.0, 10 + (i + j) % 7);
            push_circle(&mut pts, &mut rings, c, 4.0, 8);
            seeds.push([c[0] + 6.5, c[1]]);
        }
    }
    let ring_refs: Vec<&[u32]> = rings.iter().map(|r| r.as_slice()).collect();
    let rs = PolylineSet::from_slices(&ring_refs);
    let input = Input {
        rings: rs.as_polylines(),
        hole_seeds: &seeds,
        ..Input::points(&pts)
    };
    for (domain, keep_islets, regions) in [
        (Domain::Nesting, false, false),
        (Domain::Nesting, false, true),
        (Domain::Nesting, true, true),
        (Domain::HoleSeeds, false, false),
    ] {
        let o = Options {
            domain,
            keep_islets,
            regions,
            ..Options::DEFAULT
        };
        let m = same_for_any_threads(&input, o);
        assert!(m.summary.islet_triangles > 0, "{domain:?}");
        if keep_islets {
            assert!(m.regions.iter().any(|&r| r > 1), "{domain:?}");
            assert!(m.depths.contains(&2), "{domain:?}");
        }
    }
}
