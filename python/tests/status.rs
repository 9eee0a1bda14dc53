//! `src/status.rs` (the C status name of each core error, raised as
//! `IsletsError.status`) against the C ABI's own mapping: every error is provoked by a
//! real input, through the core and through `islets-ffi`, and the names must agree.
//! Run by `python/ci.sh` (`cargo test --manifest-path python/Cargo.toml`).

#[path = "../src/status.rs"]
mod status;

use std::ffi::CStr;
use std::mem::MaybeUninit;

use islets::{Crossings, Domain, Error, Input, Options, Output, PolylineSet, Quiet};
use islets_ffi::{
    islets_error_detail, islets_input, islets_mesh, islets_mesh_free, islets_options,
    islets_status, islets_status_str, islets_summary,
};

#[derive(Default)]
struct Case {
    points: Vec<[f64; 2]>,
    rings: Vec<Vec<u32>>,
    breaklines: Vec<Vec<u32>>,
    seeds: Vec<[f64; 2]>,
    hole_seeds: bool,
    /// Replaces the ring starts (a malformed array).
    ring_starts: Option<Vec<u32>>,
}

impl Case {
    fn add(&mut self, p: [f64; 2]) -> u32 {
        self.points.push(p);
        self.points.len() as u32 - 1
    }

    fn square(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<u32> {
        vec![
            self.add([x0, y0]),
            self.add([x1, y0]),
            self.add([x1, y1]),
            self.add([x0, y1]),
        ]
    }

    fn options(&self) -> Options {
        Options {
            domain: if self.hole_seeds {
                Domain::HoleSeeds
            } else {
                Domain::Nesting
            },
            keep_islets: false,
            // The C ABI refuses crossings: the same errors from the core.
            crossings: Crossings::Refuse,
            ..Options::DEFAULT
        }
    }

    /// The core's error and the C ABI's status for this input.
    fn both(&self) -> (Error, islets_status) {
        let rings = PolylineSet::from_slices(&self.rings);
        let lines = PolylineSet::from_slices(&self.breaklines);
        let ring_starts = self.ring_starts.clone().unwrap_or(rings.starts.clone());
        let input = Input {
            points: &self.points,
            rings: islets::Polylines::new(&rings.indices, &ring_starts),
            breaklines: lines.as_polylines(),
            hole_seeds: &self.seeds,
            z: &[],
        };
        let core = islets::triangulate(&input, &self.options()).unwrap_err();
        let c_in = islets_input {
            points_xy: self.points.as_ptr().cast(),
            n_points: self.points.len(),
            ring_indices: rings.indices.as_ptr(),
            n_ring_indices: rings.indices.len(),
            ring_starts: ring_starts.as_ptr(),
            n_ring_starts: ring_starts.len(),
            breakline_indices: lines.indices.as_ptr(),
            n_breakline_indices: lines.indices.len(),
            breakline_starts: lines.starts.as_ptr(),
            n_breakline_starts: lines.starts.len(),
            hole_seeds_xy: self.seeds.as_ptr().cast(),
            n_hole_seeds: self.seeds.len(),
            z: std::ptr::null(),
        };
        let c_opts = islets_options {
            domain: u32::from(self.hole_seeds) * islets_ffi::ISLETS_DOMAIN_HOLE_SEEDS,
            keep_islets: 0,
            fill: islets_ffi::ISLETS_FILL_EVEN_ODD,
            crossings: islets_ffi::ISLETS_CROSSINGS_REFUSE,
            ..islets_options::default()
        };
        let mut mesh: *mut islets_mesh = std::ptr::null_mut();
        let mut detail = MaybeUninit::<islets_error_detail>::uninit();
        // SAFETY: every array pointer is valid for its length (they borrow live `Vec`s),
        // and the out-pointers are valid for one write.
        let s = unsafe {
            islets_ffi::islets_triangulate(&c_in, &c_opts, &mut mesh, detail.as_mut_ptr())
        };
        // SAFETY: NULL (on failure) or the mesh just returned.
        unsafe { islets_mesh_free(mesh) };
        (core, s)
    }
}

/// The core's error and the C ABI's status for two crossing breaklines on the firmware
/// path with a Steiner capacity of 0.
fn steiner_capacity_both() -> (Error, islets_status) {
    let pts = [[0.0, 0.0], [2.0, 2.0], [0.0, 2.0], [2.0, 0.0]];
    let lines = [0u32, 1, 2, 3];
    let starts = [0u32, 2, 4];
    let input = Input {
        breaklines: islets::Polylines::new(&lines, &starts),
        ..Input::points(&pts)
    };
    let opts = Options::default();
    let words = islets::workspace_words_for(&input, &opts).unwrap();
    let mut ws = vec![0u32; words];
    let mut tris = vec![[0u32; 3]; 8];
    let core = islets::triangulate_into(
        &input,
        &opts,
        &mut ws,
        Output::triangles(&mut tris),
        &mut Quiet,
    )
    .unwrap_err();
    let c_in = islets_input {
        points_xy: pts.as_ptr().cast(),
        n_points: pts.len(),
        ring_indices: std::ptr::null(),
        n_ring_indices: 0,
        ring_starts: std::ptr::null(),
        n_ring_starts: 0,
        breakline_indices: lines.as_ptr(),
        n_breakline_indices: lines.len(),
        breakline_starts: starts.as_ptr(),
        n_breakline_starts: starts.len(),
        hole_seeds_xy: std::ptr::null(),
        n_hole_seeds: 0,
        z: std::ptr::null(),
    };
    let mut summary = MaybeUninit::<islets_summary>::uninit();
    let mut detail = MaybeUninit::<islets_error_detail>::uninit();
    // SAFETY: the input borrows `pts`, `lines` and `starts`; `ws` and `tris` are valid for
    // writes of their lengths and do not overlap; the out-pointers are valid for one write.
    let s = unsafe {
        islets_ffi::islets_triangulate_into(
            &c_in,
            std::ptr::null(),
            ws.as_mut_ptr().cast(),
            ws.len() * 4,
            tris.as_mut_ptr(),
            tris.len(),
            std::ptr::null_mut(),
            0,
            std::ptr::null_mut(),
            0,
            std::ptr::null_mut(),
            0,
            summary.as_mut_ptr(),
            detail.as_mut_ptr(),
        )
    };
    (core, s)
}

fn name(s: islets_status) -> String {
    format!("{s:?}")
}

/// Every status of the C ABI whose number says "invalid input" (2xx) or "too small"
/// (3xx): the statuses a core error can map to.
fn ffi_error_statuses() -> usize {
    (200..400u32)
        .filter(|&s| {
            // SAFETY: `islets_status_str` returns a static NUL-terminated string.
            let text = unsafe { CStr::from_ptr(islets_status_str(s)) };
            text != c"unknown status value"
        })
        .count()
}

#[test]
fn every_core_error_has_the_c_abi_status_name() {
    let mut checked: Vec<String> = Vec::new();
    let mut check = |core: Error, ffi: islets_status| {
        assert_eq!(status::name(&core), name(ffi), "{core:?}");
        checked.push(name(ffi));
    };
    let base = |pts: &[[f64; 2]]| Case {
        points: pts.to_vec(),
        ..Case::default()
    };
    let tri = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0]];

    let (e, s) = base(&tri[..2]).both();
    assert!(matches!(e, Error::TooFewPoints { .. }));
    check(e, s);
    let (e, s) = base(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).both();
    assert_eq!(e, Error::AllCollinear);
    check(e, s);
    let (e, s) = base(&[[0.0, 0.0], [1.0, 0.0], [f64::NAN, 1.0]]).both();
    assert!(matches!(e, Error::NonFiniteCoordinate { point: 2 }));
    check(e, s);
    let (e, s) = base(&[[0.0, 0.0], [1.0, 0.0], [1e300, 1.0]]).both();
    assert!(matches!(e, Error::CoordinateOutOfRange { point: 2, .. }));
    check(e, s);

    let mut c = base(&tri);
    c.rings = vec![vec![0, 1, 3, 2]];
    c.seeds = vec![[f64::NAN, 1.0]];
    c.hole_seeds = true;
    let (e, s) = c.both();
    assert!(matches!(e, Error::BadHoleSeed { seed: 0 }));
    check(e, s);

    let mut c = base(&tri);
    c.rings = vec![vec![0, 1, 3, 2]];
    c.ring_starts = Some(vec![0, 9]);
    let (e, s) = c.both();
    assert!(matches!(e, Error::BadPolylineStarts { .. }));
    check(e, s);

    let mut c = base(&tri);
    c.rings = vec![vec![0, 1, 9]];
    let (e, s) = c.both();
    assert!(matches!(e, Error::PointIndexOutOfRange { index: 9, .. }));
    check(e, s);

    let mut c = base(&tri);
    c.rings = vec![vec![0, 1, 0]];
    let (e, s) = c.both();
    assert!(matches!(e, Error::RingTooShort { ring: 0, .. }));
    check(e, s);

    let mut c = base(&tri);
    c.breaklines = vec![vec![2, 2]];
    let (e, s) = c.both();
    assert!(matches!(e, Error::BreaklineTooShort { breakline: 0 }));
    check(e, s);

    // A figure eight through one point.
    let mut c = Case::default();
    let a = c.square(0.0, 0.0, 10.0, 10.0);
    c.add([20.0, 20.0]);
    let m = c.add([20.0, 5.0]);
    let n = c.add([20.0, 0.0]);
    c.rings = vec![vec![a[0], a[1], a[2], m, n, a[1], a[3]]];
    let (e, s) = c.both();
    assert!(
        matches!(e, Error::RingSelfTouching { ring: 0, .. }),
        "{e:?}"
    );
    check(e, s);

    let mut c = Case::default();
    let a = c.square(0.0, 0.0, 10.0, 10.0);
    let b = c.square(5.0, 5.0, 15.0, 15.0);
    c.rings = vec![a.clone(), b];
    let (e, s) = c.both();
    assert!(matches!(e, Error::ConstraintsCross { .. }), "{e:?}");
    check(e, s);
    c.rings = vec![a.clone(), a];
    let (e, s) = c.both();
    assert!(matches!(e, Error::ConstraintsOverlap { .. }), "{e:?}");
    check(e, s);

    // Two squares whose edges cross exactly at two scattered points.
    let mut c = Case::default();
    let outer = c.square(-20.0, -20.0, 30.0, 30.0);
    c.add([10.0, 5.0]);
    c.add([5.0, 0.0]);
    let a = c.square(0.0, 0.0, 10.0, 10.0);
    let b = c.square(5.0, -5.0, 15.0, 5.0);
    c.rings = vec![outer, a, b];
    let (e, s) = c.both();
    assert!(matches!(e, Error::RingsCross { .. }), "{e:?}");
    check(e, s);

    // Sizes: the workspace and the output arrays of the firmware path.
    let pts = tri.to_vec();
    let input = Input::points(&pts);
    let opts = Options::default();
    let words = islets::workspace_words(pts.len(), 0).unwrap();
    let c_in = islets_input {
        points_xy: pts.as_ptr().cast(),
        n_points: pts.len(),
        ring_indices: std::ptr::null(),
        n_ring_indices: 0,
        ring_starts: std::ptr::null(),
        n_ring_starts: 0,
        breakline_indices: std::ptr::null(),
        n_breakline_indices: 0,
        breakline_starts: std::ptr::null(),
        n_breakline_starts: 0,
        hole_seeds_xy: std::ptr::null(),
        n_hole_seeds: 0,
        z: std::ptr::null(),
    };
    let into = |ws_words: usize, cap: usize| {
        let mut ws = vec![0u32; ws_words];
        let mut tris = vec![[0u32; 3]; cap];
        let out = Output {
            triangles: &mut tris,
            regions: None,
            depths: None,
            steiner: None,
        };
        let core = islets::triangulate_into(&input, &opts, &mut ws, out, &mut Quiet).unwrap_err();
        let mut summary = MaybeUninit::<islets_summary>::uninit();
        let mut detail = MaybeUninit::<islets_error_detail>::uninit();
        // SAFETY: the input borrows `pts`; `ws` and `tris` are valid for writes of their
        // lengths and do not overlap; the out-pointers are valid for one write.
        let s = unsafe {
            islets_ffi::islets_triangulate_into(
                &c_in,
                std::ptr::null(),
                ws.as_mut_ptr().cast(),
                ws.len() * 4,
                tris.as_mut_ptr(),
                tris.len(),
                std::ptr::null_mut(),
                0,
                std::ptr::null_mut(),
                0,
                std::ptr::null_mut(),
                0,
                summary.as_mut_ptr(),
                detail.as_mut_ptr(),
            )
        };
        (core, s)
    };
    let (e, s) = into(words - 1, 8);
    assert!(matches!(e, Error::WorkspaceTooSmall { .. }), "{e:?}");
    check(e, s);
    let (e, s) = into(words, 1);
    assert!(matches!(e, Error::OutputTooSmall { .. }), "{e:?}");
    check(e, s);

    // Two crossing breaklines with no room for the added point.
    let (e, s) = steiner_capacity_both();
    assert!(matches!(e, Error::SteinerCapacity { .. }), "{e:?}");
    check(e, s);

    let mut bytes = 0usize;
    let e = islets::workspace_size(10, usize::MAX).unwrap_err();
    assert!(matches!(e, Error::CapacityExceeded { .. }), "{e:?}");
    // SAFETY: `bytes` is valid for one write.
    let s = unsafe { islets_ffi::islets_workspace_size(10, usize::MAX, &mut bytes) };
    check(e, s);
    let e = islets::workspace_size(islets::MAX_POINTS + 1, 0).unwrap_err();
    assert!(matches!(e, Error::TooManyPoints { .. }), "{e:?}");
    // SAFETY: as above.
    let s = unsafe { islets_ffi::islets_workspace_size(islets::MAX_POINTS + 1, 0, &mut bytes) };
    check(e, s);

    // A refinement criterion out of range: the core's error and the C ABI's status.
    for (min_angle, max_area) in [(75.0, 0.0), (f64::NAN, 0.0), (30.0, -1.0)] {
        let pts = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0]];
        let quality = islets::Quality {
            min_angle,
            max_area,
            ..islets::Quality::OFF
        };
        let opts = Options {
            quality,
            ..Options::DEFAULT
        };
        let e = islets::triangulate(&Input::points(&pts), &opts).unwrap_err();
        assert!(matches!(e, Error::InvalidQuality { .. }), "{e:?}");
        let c_in = islets_input {
            points_xy: pts.as_ptr().cast(),
            n_points: pts.len(),
            ring_indices: std::ptr::null(),
            n_ring_indices: 0,
            ring_starts: std::ptr::null(),
            n_ring_starts: 0,
            breakline_indices: std::ptr::null(),
            n_breakline_indices: 0,
            breakline_starts: std::ptr::null(),
            n_breakline_starts: 0,
            hole_seeds_xy: std::ptr::null(),
            n_hole_seeds: 0,
            z: std::ptr::null(),
        };
        let c_opts = islets_options {
            min_angle,
            max_area,
            ..islets_options::default()
        };
        let mut mesh: *mut islets_mesh = std::ptr::null_mut();
        // SAFETY: the input borrows `pts`; `mesh` is valid for one write; no detail.
        let s = unsafe {
            islets_ffi::islets_triangulate(&c_in, &c_opts, &mut mesh, std::ptr::null_mut())
        };
        // SAFETY: NULL (on failure) or the mesh just returned.
        unsafe { islets_mesh_free(mesh) };
        assert_eq!(status::name(&e), name(s), "{e:?}");
        assert_eq!(name(s), status::INVALID_QUALITY);
    }

    // No known input reaches it (a zero-area ring overlaps itself first): by name.
    check(
        Error::RingDegenerate { ring: 0 },
        islets_status::ISLETS_RING_DEGENERATE,
    );

    checked.sort();
    checked.dedup();
    assert_eq!(
        checked.len(),
        ffi_error_statuses(),
        "a 2xx/3xx status of the C ABI is not covered here: {checked:?}"
    );
}

#[test]
fn the_binding_statuses_are_c_abi_names() {
    use islets_status::*;
    assert_eq!(status::BAD_ARGUMENT, name(ISLETS_BAD_ARGUMENT));
    assert_eq!(status::INVALID_OPTION, name(ISLETS_INVALID_OPTION));
    assert_eq!(status::INVALID_QUALITY, name(ISLETS_INVALID_QUALITY));
    assert_eq!(
        status::POINT_INDEX_OUT_OF_RANGE,
        name(ISLETS_POINT_INDEX_OUT_OF_RANGE)
    );
    assert_eq!(
        status::BAD_POLYLINE_STARTS,
        name(ISLETS_BAD_POLYLINE_STARTS)
    );
    assert_eq!(status::PANIC, name(ISLETS_PANIC));
    assert_eq!(status::OUT_OF_MEMORY, name(ISLETS_OUT_OF_MEMORY));
    assert_eq!(status::UNKNOWN_ERROR, name(ISLETS_UNKNOWN_ERROR));
}
