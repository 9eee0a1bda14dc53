//! The no-alloc entry point allocates nothing: a counting global allocator sees zero
//! allocations on this thread while `triangulate_into` runs on one thread (every phase,
//! including the islet search and an error path).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call forwards to the system allocator unchanged; the counter is a
// const-initialised thread-local `Cell`, which needs no allocation itself.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new: usize) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    COUNT.with(|c| c.get())
}

/// The firmware path: the defaults on one thread.
const FIRMWARE: islets::Options<'static> = islets::Options {
    threads: Some(std::num::NonZeroUsize::MIN),
    ..islets::Options::DEFAULT
};

#[test]
fn triangulate_into_allocates_nothing() {
    use islets::*;
    // Land with a lake and an island, points on a jittered grid, a breakline.
    let mut pts = Vec::new();
    for i in 0..60 {
        for j in 0..60 {
            pts.push([
                i as f64 + 0.3 * ((i * 7 + j * 3) % 5) as f64 / 5.0,
                j as f64 + 0.2 * ((i + j) % 3) as f64,
            ]);
        }
    }
    let base = pts.len() as u32;
    for p in [
        [-5.0, -5.0],
        [70.0, -5.0],
        [70.0, 70.0],
        [-5.0, 70.0],
        [10.5, 10.5],
        [40.5, 10.5],
        [40.5, 40.5],
        [10.5, 40.5],
        [20.5, 20.5],
        [30.5, 20.5],
        [25.5, 30.5],
        [50.5, 50.5],
        [55.5, 52.5],
    ] {
        pts.push(p);
    }
    let rings = [
        base,
        base + 1,
        base + 2,
        base + 3,
        base + 4,
        base + 5,
        base + 6,
        base + 7,
        base + 8,
        base + 9,
        base + 10,
    ];
    let starts = [0u32, 4, 8, 11];
    let lines = [base + 11, base + 12];
    let line_starts = [0u32, 2];
    let input = Input {
        points: &pts,
        rings: Polylines::new(&rings, &starts),
        breaklines: Polylines::new(&lines, &line_starts),
        hole_seeds: &[],
        z: &[],
    };
    let words = sizing::workspace_words_bound(pts.len(), input.segment_entries()).unwrap();
    let mut workspace = vec![0u32; words];
    let cap = sizing::max_triangles(pts.len());
    let mut tris = vec![[0u32; 3]; cap];
    let mut regions = vec![0u32; cap];
    let mut depths = vec![0u32; cap];
    for keep_islets in [false, true] {
        let options = Options {
            domain: Domain::Nesting,
            keep_islets,
            ..FIRMWARE
        };
        let before = allocations();
        let out = Output {
            triangles: &mut tris,
            regions: Some(&mut regions),
            depths: Some(&mut depths),
            steiner: None,
        };
        let summary = triangulate_into(&input, &options, &mut workspace, out).unwrap();
        let after = allocations();
        assert_eq!(after - before, 0, "allocations during triangulate_into");
        assert!(summary.islet_triangles > 0);
        assert_eq!(summary.workspace_bytes, workspace.len() * 4);
        let options = Options {
            domain: Domain::Nesting,
            keep_islets,
            ..Options::DEFAULT
        };
        check::check(&input, &options, &tris[..summary.triangles]).unwrap();
    }
    // An error path allocates nothing either.
    let small = &mut workspace[..words - 1];
    let before = allocations();
    let out = Output {
        triangles: &mut tris,
        regions: None,
        depths: None,
        steiner: None,
    };
    let err = triangulate_into(&input, &FIRMWARE, small, out).unwrap_err();
    assert_eq!(allocations() - before, 0);
    assert_eq!(
        err,
        Error::WorkspaceTooSmall {
            needed: words * 4,
            got: (words - 1) * 4
        }
    );
}

/// Crossings resolved inside the caller's memory: a ring crossed by another ring and by
/// breaklines, both fill rules, delete and keep mode, and the capacity error.
#[test]
#[cfg(feature = "resolve")]
fn resolving_crossings_allocates_nothing() {
    use islets::*;
    let pts = [
        [0.0, 0.0],
        [10.0, 0.0],
        [10.0, 10.0],
        [0.0, 10.0],
        [5.0, -2.0],
        [12.0, 5.0],
        [5.0, 12.0],
        [-2.0, 5.0],
        [1.0, 3.0],
        [9.0, 7.0],
        [1.0, 7.0],
        [9.0, 3.0],
    ];
    let rings = [0u32, 1, 2, 3, 4, 5, 6, 7];
    let starts = [0u32, 4, 8];
    let lines = [8u32, 9, 10, 11];
    let line_starts = [0u32, 2, 4];
    let input = Input {
        points: &pts,
        rings: Polylines::new(&rings, &starts),
        breaklines: Polylines::new(&lines, &line_starts),
        hole_seeds: &[],
        z: &[],
    };
    let m = 64;
    let cap = sizing::max_triangles(pts.len() + m);
    let mut tris = vec![[0u32; 3]; cap];
    let mut regions = vec![0u32; cap];
    let mut depths = vec![0u32; cap];
    let mut steiner = vec![islets::Steiner::default(); m];
    for fill in [islets::Fill::EvenOdd, islets::Fill::Winding] {
        for keep_islets in [false, true] {
            let options = Options {
                keep_islets,
                fill,
                steiner_capacity: m,
                ..FIRMWARE
            };
            let words = sizing::workspace_words(&input, &options).unwrap();
            let mut workspace = vec![0u32; words];
            let before = allocations();
            let out = Output {
                triangles: &mut tris,
                regions: Some(&mut regions),
                depths: Some(&mut depths),
                steiner: Some(&mut steiner),
            };
            let summary = triangulate_into(&input, &options, &mut workspace, out).unwrap();
            assert_eq!(
                allocations() - before,
                0,
                "allocations during triangulate_into"
            );
            // The square and the diamond cross 8 times; the breaklines, inside both,
            // cross each other once.
            assert_eq!(summary.steiner, 8 + 1, "{summary:?}");
            assert_eq!(summary.workspace_bytes, words * 4);
            assert!(summary.triangles > 0);
        }
    }
    // Too little room for added points is a named error, and allocates nothing.
    let options = Options {
        steiner_capacity: 4,
        ..FIRMWARE
    };
    let mut workspace = vec![0u32; sizing::workspace_words(&input, &options).unwrap()];
    let before = allocations();
    let out = Output {
        triangles: &mut tris,
        regions: None,
        depths: None,
        steiner: Some(&mut steiner[..4]),
    };
    let err = triangulate_into(&input, &options, &mut workspace, out).unwrap_err();
    assert_eq!(allocations() - before, 0);
    assert_eq!(
        err,
        Error::SteinerCapacity {
            capacity: 4,
            needed_at_least: 5
        }
    );
}

/// Quality refinement inside the caller's memory: a lake with an island and a breakline,
/// refined to 25 degrees with an area bound, heights given, delete and keep mode, sized
/// by `sizing::steiner_capacity_for` and `sizing::workspace_words` (grown with
/// `next_steiner_capacity` outside the count when the estimate is short).
#[test]
#[cfg(feature = "refine")]
fn refinement_allocates_nothing() {
    use islets::*;
    let pts = [
        [0.0, 0.0],
        [20.0, 0.0],
        [20.0, 14.0],
        [0.0, 14.0],
        [4.0, 3.0],
        [15.0, 4.0],
        [14.0, 11.0],
        [5.0, 10.0],
        [8.0, 6.0],
        [11.0, 6.5],
        [9.5, 8.0],
        [1.0, 1.0],
        [19.0, 2.5],
        [2.0, 13.0],
    ];
    let z: Vec<f64> = pts.iter().map(|p| 0.1 * p[0] + 0.05 * p[1]).collect();
    let rings = [0u32, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10];
    let starts = [0u32, 4, 8, 11];
    let lines = [11u32, 12];
    let line_starts = [0u32, 2];
    let input = Input {
        points: &pts,
        rings: Polylines::new(&rings, &starts),
        breaklines: Polylines::new(&lines, &line_starts),
        hole_seeds: &[],
        z: &z,
    };
    for keep_islets in [false, true] {
        let mut options = Options {
            keep_islets,
            quality: Quality {
                max_area: Some(4.0),
                ..Quality::angle(25.0)
            },
            ..FIRMWARE
        };
        options.steiner_capacity = sizing::steiner_capacity_for(&input, &options);
        loop {
            let m = options.steiner_capacity;
            let words = sizing::workspace_words(&input, &options).unwrap();
            let mut workspace = vec![0u32; words];
            let cap = sizing::max_triangles(pts.len() + m);
            let mut tris = vec![[0u32; 3]; cap];
            let mut regions = vec![0u32; cap];
            let mut depths = vec![0u32; cap];
            let mut steiner = vec![Steiner::default(); m];
            let before = allocations();
            let out = Output {
                triangles: &mut tris,
                regions: Some(&mut regions),
                depths: Some(&mut depths),
                steiner: Some(&mut steiner),
            };
            let result = triangulate_into(&input, &options, &mut workspace, out);
            assert_eq!(
                allocations() - before,
                0,
                "allocations during triangulate_into"
            );
            match result {
                Err(Error::SteinerCapacity { capacity, .. }) => {
                    options.steiner_capacity =
                        sizing::next_steiner_capacity(capacity, pts.len()).unwrap();
                }
                Err(e) => panic!("{e}"),
                Ok(summary) => {
                    assert!(summary.refined > 0, "{summary:?}");
                    assert_eq!(summary.workspace_bytes, words * 4);
                    let added = &steiner[..summary.steiner];
                    check::check_mesh(&input, &options, &tris[..summary.triangles], added).unwrap();
                    // The same as `triangulate`.
                    let mesh = triangulate(&input, &options).unwrap();
                    assert_eq!(mesh.triangles.len(), summary.triangles);
                    assert_eq!(mesh.steiner, added);
                    break;
                }
            }
        }
    }
}
