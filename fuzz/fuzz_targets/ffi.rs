//! The C ABI through its Rust entry points, with valid pointers built from fuzz data
//! (some NULL with a non-zero length, some misaligned, some overlapping, bad option
//! values): no panic, the documented status for each misuse, the desktop and firmware
//! paths agree with each other and with the core (the firmware path with a small room
//! for added points may run out of it: `ISLETS_STEINER_CAPACITY`), and every mesh
//! without added points passes `islets_validate`. Both paths run through
//! `islets_triangulate` and `islets_triangulate_into`, or through their `_refined` forms
//! with a NULL or zeroed `islets_refinement` (the same answers).
#![no_main]

use std::ptr;

use arbitrary::{Result, Unstructured};
use islets_ffi::islets_status::{self, *};
use islets_ffi::{
    islets_error_detail, islets_input, islets_max_triangles, islets_mesh, islets_mesh_depths,
    islets_mesh_free, islets_mesh_regions, islets_mesh_steiner, islets_mesh_steiner_count,
    islets_mesh_summary, islets_mesh_triangle_count, islets_mesh_triangles, islets_options,
    islets_refinement, islets_status_str, islets_steiner, islets_summary, islets_triangulate,
    islets_triangulate_into, islets_triangulate_into_refined, islets_triangulate_refined,
    islets_validate, islets_workspace_size_for,
};
use libfuzzer_sys::fuzz_target;

/// A misuse to apply to one call.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Misuse {
    None,
    /// `points_xy` NULL with `n_points > 0`.
    NullPoints,
    /// `points_xy` one byte off (a copy of the points in a byte buffer).
    MisalignedPoints,
    /// The triangles array inside the workspace (firmware path).
    Overlap,
}

struct Ffi {
    xy: Vec<f64>,
    rings: (Vec<u32>, Vec<u32>),
    breaklines: (Vec<u32>, Vec<u32>),
    seeds: Vec<f64>,
    /// Heights, one per point, or empty (NULL).
    z: Vec<f64>,
    options: islets_options,
    null_options: bool,
    misuse: Misuse,
    /// Which entry points: the plain ones (`None`), or the `_refined` ones with a NULL
    /// (`Some(None)`) or zeroed (`Some(Some(_))`) refinement.
    refined: Option<Option<islets_refinement>>,
}

fn flat(p: &[[f64; 2]]) -> Vec<f64> {
    p.iter().flat_map(|q| q.iter().copied()).collect()
}

fn decode(u: &mut Unstructured) -> Result<Ffi> {
    let case = islets_fuzz::decode(u)?;
    let domain = match u.int_in_range(0u8..=15)? {
        0 => u.arbitrary()?,
        _ => case.options.domain as u32,
    };
    let keep_islets = match u.int_in_range(0u8..=15)? {
        0 => u.arbitrary()?,
        _ => u32::from(case.options.keep_islets),
    };
    // Mostly valid values of the new options, sometimes any value.
    let fill = match u.int_in_range(0u8..=15)? {
        0 => u.arbitrary()?,
        k => u32::from(k % 2),
    };
    let crossings = match u.int_in_range(0u8..=15)? {
        0 => u.arbitrary()?,
        k => u32::from(k % 2),
    };
    let steiner_capacity = usize::from(u.int_in_range(0u8..=8)?);
    let z = if u.arbitrary()? {
        (0..case.points.len()).map(|i| i as f64 * 0.5).collect()
    } else {
        Vec::new()
    };
    let misuse = match u.int_in_range(0u8..=15)? {
        0 => Misuse::NullPoints,
        1 => Misuse::MisalignedPoints,
        2 => Misuse::Overlap,
        _ => Misuse::None,
    };
    Ok(Ffi {
        xy: flat(&case.points),
        rings: case.rings,
        breaklines: case.breaklines,
        seeds: flat(&case.seeds),
        z,
        options: islets_options {
            domain,
            keep_islets,
            fill,
            crossings,
            steiner_capacity,
            // Quality refinement off: this target fuzzes the arguments and the topology.
            ..islets_options::default()
        },
        null_options: u.int_in_range(0u8..=15)? == 0,
        misuse,
        // Last, so that older inputs decode as before (0 when the data ran out).
        refined: match u.int_in_range(0u8..=2)? {
            0 => None,
            1 => Some(None),
            _ => Some(Some(islets_refinement::default())),
        },
    })
}

fn empty_detail() -> islets_error_detail {
    // SAFETY: `islets_error_detail` is plain C data (integers, a pointer, a char array):
    // all-zero bytes are a valid value.
    unsafe { std::mem::zeroed() }
}

fn ptr_or_null<T>(v: &[T]) -> *const T {
    if v.is_empty() {
        ptr::null()
    } else {
        v.as_ptr()
    }
}

fn status_ok(s: islets_status, what: &str) {
    assert_ne!(s, ISLETS_PANIC, "{what}: a panic crossed into a status");
    assert_ne!(s, ISLETS_UNKNOWN_ERROR, "{what}: unknown error");
    // SAFETY: `islets_status_str` takes any `u32` and returns a static string.
    let text = islets_status_str(s as u32);
    assert!(!text.is_null(), "{what}: no status string");
}

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok(f) = decode(&mut u) else {
        return;
    };
    let n = f.xy.len() / 2;
    // A misaligned copy of the points: one byte into a byte buffer.
    let mut bytes = vec![0u8; f.xy.len() * 8 + 8];
    let base = bytes.as_mut_ptr();
    let off = if (base as usize).is_multiple_of(8) {
        1
    } else {
        0
    };
    for (i, x) in f.xy.iter().enumerate() {
        bytes[off + 8 * i..off + 8 * i + 8].copy_from_slice(&x.to_ne_bytes());
    }
    let points_xy = match f.misuse {
        Misuse::NullPoints => ptr::null(),
        // SAFETY: `off` is within the buffer; the pointer is only handed to the ABI,
        // which must refuse it as misaligned (when n > 0) before reading.
        Misuse::MisalignedPoints => unsafe { bytes.as_ptr().add(off) }.cast::<f64>(),
        _ => ptr_or_null(&f.xy),
    };
    let input = islets_input {
        points_xy,
        n_points: n,
        ring_indices: ptr_or_null(&f.rings.0),
        n_ring_indices: f.rings.0.len(),
        ring_starts: ptr_or_null(&f.rings.1),
        n_ring_starts: f.rings.1.len(),
        breakline_indices: ptr_or_null(&f.breaklines.0),
        n_breakline_indices: f.breaklines.0.len(),
        breakline_starts: ptr_or_null(&f.breaklines.1),
        n_breakline_starts: f.breaklines.1.len(),
        hole_seeds_xy: ptr_or_null(&f.seeds),
        n_hole_seeds: f.seeds.len() / 2,
        z: ptr_or_null(&f.z),
    };
    let opts: *const islets_options = if f.null_options {
        ptr::null()
    } else {
        &f.options
    };
    let o = &f.options;
    let bad_option =
        !f.null_options && (o.domain > 2 || o.keep_islets > 1 || o.fill > 1 || o.crossings > 1);

    // The desktop path.
    let mut mesh: *mut islets_mesh = ptr::null_mut();
    let mut detail = empty_detail();
    let refinement: *const islets_refinement = match &f.refined {
        Some(Some(r)) => r,
        _ => ptr::null(),
    };
    // SAFETY: every array of `input` is valid for its length (or NULL / misaligned with
    // a length the ABI must refuse), `opts` and `refinement` are NULL or valid, the
    // out-pointers are valid.
    let desktop = unsafe {
        if f.refined.is_some() {
            islets_triangulate_refined(&input, opts, refinement, 1, &mut mesh, &mut detail)
        } else {
            islets_triangulate(&input, opts, &mut mesh, &mut detail)
        }
    };
    status_ok(desktop, "islets_triangulate");
    let misused_points = n > 0 && f.misuse != Misuse::None && f.misuse != Misuse::Overlap;
    if misused_points {
        let want = if f.misuse == Misuse::NullPoints {
            ISLETS_NULL_ARGUMENT
        } else {
            ISLETS_MISALIGNED
        };
        // Options are checked first.
        if !bad_option {
            assert_eq!(desktop, want, "misused points_xy");
        }
    }
    if bad_option {
        assert_eq!(desktop, ISLETS_INVALID_OPTION, "bad option value accepted");
    }
    if desktop != ISLETS_OK {
        assert_eq!(detail.status, desktop as u32, "detail.status");
        assert!(mesh.is_null(), "*out_mesh written on failure");
    }
    // The core's answer for the same input (points as given).
    let core_pts: Vec<[f64; 2]> = f.xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let core_seeds: Vec<[f64; 2]> = f.seeds.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let core_input = islets::Input {
        points: &core_pts,
        rings: islets::Polylines::new(&f.rings.0, &f.rings.1),
        breaklines: islets::Polylines::new(&f.breaklines.0, &f.breaklines.1),
        hole_seeds: &core_seeds,
        z: &f.z,
    };
    let core_options = if f.null_options || bad_option {
        islets::Options {
            threads: Some(std::num::NonZeroUsize::MIN),
            ..islets::Options::default()
        }
    } else {
        islets::Options {
            domain: match f.options.domain {
                0 => islets::Domain::Nesting,
                1 => islets::Domain::ConvexHull,
                _ => islets::Domain::HoleSeeds,
            },
            keep_islets: f.options.keep_islets == 1,
            fill: if f.options.fill == 1 {
                islets::Fill::Winding
            } else {
                islets::Fill::EvenOdd
            },
            crossings: if f.options.crossings == 1 {
                islets::Crossings::Refuse
            } else {
                islets::Crossings::Resolve
            },
            regions: false,
            steiner_capacity: f.options.steiner_capacity,
            crossing_capacity: None,
            quality: islets::Quality::OFF,
            // `islets_triangulate` builds on one thread.
            threads: Some(std::num::NonZeroUsize::MIN),
            search_stack: islets::Options::DEFAULT.search_stack,
            observer: None,
        }
    };
    let core = islets::triangulate(&core_input, &core_options);
    let args_ok = !bad_option && !misused_points;
    if args_ok {
        assert_eq!(
            desktop == ISLETS_OK,
            core.is_ok(),
            "desktop {desktop:?}, core {core:?}"
        );
    }
    let mut desktop_tris: Vec<[u32; 3]> = Vec::new();
    let mut desktop_steiner: Vec<islets_steiner> = Vec::new();
    if desktop == ISLETS_OK {
        // SAFETY: `mesh` is a live mesh from `islets_triangulate`.
        let count = unsafe { islets_mesh_triangle_count(mesh) };
        // SAFETY: as above; the accessors return arrays of `count` (x3) entries or NULL
        // when the count is 0.
        let (tris, regions, depths) = unsafe {
            (
                islets_mesh_triangles(mesh),
                islets_mesh_regions(mesh),
                islets_mesh_depths(mesh),
            )
        };
        if count > 0 {
            assert!(!tris.is_null() && !regions.is_null() && !depths.is_null());
            // SAFETY: the mesh owns `3 * count` vertex indices at `tris`.
            let flat = unsafe { std::slice::from_raw_parts(tris, 3 * count) };
            desktop_tris = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        }
        // SAFETY: `mesh` is live; the accessor returns `added` points or NULL when 0.
        let (added, points) =
            unsafe { (islets_mesh_steiner_count(mesh), islets_mesh_steiner(mesh)) };
        assert_eq!(
            added == 0,
            points.is_null(),
            "steiner pointer and count disagree"
        );
        if added > 0 {
            // SAFETY: the mesh owns `added` points at `points`.
            desktop_steiner = unsafe { std::slice::from_raw_parts(points, added) }.to_vec();
        }
        let mut summary = islets_summary::default();
        // SAFETY: `mesh` is live, `summary` writable.
        let s = unsafe { islets_mesh_summary(mesh, &mut summary) };
        assert_eq!(s, ISLETS_OK);
        assert_eq!(summary.triangles, count);
        assert_eq!(summary.steiner, added);
        assert!(
            desktop_tris
                .iter()
                .flatten()
                .all(|&v| (v as usize) < n + added),
            "a triangle refers to a vertex that does not exist"
        );
        if let Ok(m) = &core {
            // Same triangles; the order may differ (regions and depths are asked for).
            assert_eq!(
                islets_fuzz::sorted(m.triangles.iter().copied()),
                islets_fuzz::sorted(desktop_tris.iter().copied()),
                "desktop triangles differ from core"
            );
            assert_eq!(
                m.steiner.len(),
                added,
                "desktop and core add different points"
            );
        }
        // The checker knows only the input points, and (on main today) neither the
        // constraint pieces merged where segments overlap nor the winding rule (which may
        // drop a ring's edges with the faces on both sides): it checks the meshes that
        // even-odd fill with crossings refused would also give.
        let even_odd = f.null_options || f.options.fill == 0;
        if even_odd && added == 0 && summary.overlaps == 0 && summary.crossings == 0 {
            let mut vd = empty_detail();
            // SAFETY: `input` as above; `desktop_tris` holds `count` triangles.
            let v = unsafe {
                islets_validate(
                    &input,
                    opts,
                    ptr_or_null(&desktop_tris),
                    desktop_tris.len(),
                    &mut vd,
                )
            };
            assert_eq!(
                v,
                ISLETS_OK,
                "islets_validate refused the library's own mesh\ninput: {core_input:?}\noptions: {core_options:?}"
            );
        }
        // SAFETY: `mesh` is live and freed once.
        unsafe { islets_mesh_free(mesh) };
    }
    // SAFETY: freeing NULL is a no-op.
    unsafe { islets_mesh_free(ptr::null_mut()) };

    // The firmware path, with room for `steiner_capacity` added points.
    let room = if f.null_options {
        0
    } else {
        f.options.steiner_capacity
    };
    let mut ws_bytes = 0usize;
    // SAFETY: `input` as above, `opts` NULL or valid, `ws_bytes` writable.
    let s = unsafe { islets_workspace_size_for(&input, opts, &mut ws_bytes) };
    status_ok(s, "islets_workspace_size_for");
    if s != ISLETS_OK {
        // Only a misused argument or option fails here, and the desktop path saw it too.
        assert_eq!(s, desktop, "workspace size and desktop statuses differ");
        return;
    }
    let mut cap = 0usize;
    // SAFETY: `cap` is writable.
    let s = unsafe { islets_max_triangles(n + room, &mut cap) };
    assert_eq!(s, ISLETS_OK);
    for short in [0usize, 1] {
        let words = (ws_bytes / 4).saturating_sub(short);
        let mut ws = vec![0u32; words.max(1)];
        let mut tris = vec![[0u32; 3]; cap];
        let mut regions = vec![0u32; cap];
        let mut depths = vec![0u32; cap];
        let mut added = vec![islets_steiner::default(); room];
        let overlap = f.misuse == Misuse::Overlap && words >= 3 && cap > 0;
        let (tri_ptr, tri_cap) = if overlap {
            (ws.as_mut_ptr().cast::<[u32; 3]>(), 1)
        } else {
            (tris.as_mut_ptr(), cap)
        };
        let mut summary = islets_summary::default();
        let mut detail = empty_detail();
        // SAFETY: the workspace is valid for `4 * words` bytes, each output array for its
        // capacity (the overlapping one lies inside the workspace, which the ABI must
        // refuse before writing), the input as above, the out-pointers writable.
        let fw = unsafe {
            if f.refined.is_some() {
                islets_triangulate_into_refined(
                    &input,
                    opts,
                    refinement,
                    ws.as_mut_ptr().cast(),
                    words * 4,
                    tri_ptr,
                    tri_cap,
                    regions.as_mut_ptr(),
                    cap,
                    depths.as_mut_ptr(),
                    cap,
                    added.as_mut_ptr(),
                    room,
                    &mut summary,
                    &mut detail,
                )
            } else {
                islets_triangulate_into(
                    &input,
                    opts,
                    ws.as_mut_ptr().cast(),
                    words * 4,
                    tri_ptr,
                    tri_cap,
                    regions.as_mut_ptr(),
                    cap,
                    depths.as_mut_ptr(),
                    cap,
                    added.as_mut_ptr(),
                    room,
                    &mut summary,
                    &mut detail,
                )
            }
        };
        status_ok(fw, "islets_triangulate_into");
        if overlap && !bad_option && !misused_points {
            assert_eq!(fw, ISLETS_BAD_ARGUMENT, "overlapping buffers accepted");
            continue;
        }
        if short == 0 && fw == ISLETS_STEINER_CAPACITY {
            // The desktop path makes room as it needs; the firmware path had `room` and
            // stopped at the first point that did not fit. With more room the run goes on,
            // to the end or to an input error found later in the embedding.
            assert!(
                desktop == ISLETS_OK || (200..300).contains(&(desktop as u32)),
                "out of added points, but the desktop path failed with {desktop:?}"
            );
            assert!(
                detail.needed > room && detail.got == room,
                "steiner capacity detail"
            );
            assert!(
                desktop != ISLETS_OK || desktop_steiner.len() > room,
                "out of room the desktop path did not need"
            );
        } else if short == 0 {
            assert_eq!(fw, desktop, "firmware and desktop statuses differ");
            if fw == ISLETS_OK {
                tris.truncate(summary.triangles);
                assert_eq!(tris, desktop_tris, "firmware and desktop triangles differ");
                added.truncate(summary.steiner);
                let bits = |s: &[islets_steiner]| -> Vec<[u64; 3]> {
                    s.iter()
                        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                        .collect()
                };
                assert_eq!(bits(&added), bits(&desktop_steiner), "added points differ");
            }
        } else if desktop == ISLETS_OK && ws_bytes >= 4 {
            assert_eq!(fw, ISLETS_WORKSPACE_TOO_SMALL, "one word short");
            assert_eq!((detail.needed, detail.got), (ws_bytes, ws_bytes - 4));
        }
    }
});
