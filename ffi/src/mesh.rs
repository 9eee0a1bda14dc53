//! The desktop path: an opaque `islets_mesh` handle owning its arrays.
//!
//! Memory is reserved with `try_reserve_exact`, so running out of memory is
//! `ISLETS_OUT_OF_MEMORY`, never an abort; every error path drops what it reserved.
//! For that reason the handle path runs the core's `triangulate_into` on `Vec`s of its
//! own rather than the core's `triangulate` (whose `Vec`s abort when memory runs out).
//! The room for added points is the core's, with its one retry loop
//! (`islets::sizing::with_room`: a first guess, then more room whenever the run reports
//! `Error::SteinerCapacity`); the Delaunay phase runs on `Options::threads` threads.

use islets::{Error, Input, Options, Output, Steiner};

use crate::detail::{islets_error_detail, Failure};
use crate::firmware::islets_summary;
use crate::input::{self, islets_input, islets_options, out_ptr};
use crate::sized::Out;
use crate::status::islets_status::{self, *};
use crate::steiner::{self, islets_steiner};

/// A triangulation owned by the library: triangles, region ids and depths (in keep mode,
/// or with `islets_options.regions`), added points and counts. Opaque: created by
/// `islets_triangulate`, read through the `islets_mesh_*` accessors, released by
/// `islets_mesh_free`. It keeps no pointer into the caller's input.
#[allow(non_camel_case_types)]
pub struct islets_mesh {
    triangles: Vec<[u32; 3]>,
    regions: Vec<u32>,
    depths: Vec<u32>,
    steiner: Vec<Steiner>,
    summary: islets_summary,
}

/// A zeroed `Vec` of `len` elements, or `ISLETS_OUT_OF_MEMORY`.
fn zeroed<T: Copy + Default>(len: usize) -> Result<Vec<T>, Failure> {
    let mut v = Vec::new();
    if v.try_reserve_exact(len).is_err() {
        let mut f = Failure::new(ISLETS_OUT_OF_MEMORY);
        let bytes = len.saturating_mul(core::mem::size_of::<T>());
        f.detail.needed = bytes;
        f.message(format_args!("could not allocate {bytes} bytes"));
        return Err(f);
    }
    v.resize(len, T::default());
    Ok(v)
}

/// The first `len` entries of `v`, in memory of their own size.
fn cut<T>(mut v: Vec<T>, len: usize) -> Vec<T> {
    v.truncate(len);
    v.shrink_to_fit();
    v
}

/// One run of the core with room for `options.steiner_capacity` added points (what
/// `with_room` gives it): the core's error to `with_room` (which tries again with more
/// room when it is `Error::SteinerCapacity`), or the mesh, or running out of memory.
fn attempt(
    input: &Input<'_>,
    options: &Options,
    with_regions: bool,
) -> Result<Result<islets_mesh, Failure>, Error> {
    let n = input.points.len();
    let words = islets::sizing::workspace_words(input, options)?;
    let cap = islets::sizing::max_triangles(n.saturating_add(options.steiner_capacity));
    let per_triangle = if with_regions { cap } else { 0 };
    let arrays = (|| {
        Ok((
            zeroed::<u32>(words)?,
            zeroed::<[u32; 3]>(cap)?,
            zeroed::<u32>(per_triangle)?,
            zeroed::<u32>(per_triangle)?,
            zeroed::<Steiner>(options.steiner_capacity)?,
        ))
    })();
    let (mut workspace, mut triangles, mut regions, mut depths, mut added) = match arrays {
        Ok(arrays) => arrays,
        Err(f) => return Ok(Err(f)),
    };
    let out = Output {
        triangles: &mut triangles,
        regions: with_regions.then_some(&mut regions[..]),
        depths: with_regions.then_some(&mut depths[..]),
        steiner: Some(&mut added),
    };
    let summary = islets::triangulate_into(input, options, &mut workspace, out)?;
    drop(workspace);
    let t = summary.triangles;
    Ok(Ok(islets_mesh {
        triangles: cut(triangles, t),
        regions: cut(regions, if with_regions { t } else { 0 }),
        depths: cut(depths, if with_regions { t } else { 0 }),
        steiner: cut(added, summary.steiner),
        summary: summary.into(),
    }))
}

/// Triangulates `input` into a new mesh owned by the library (the desktop path: it
/// allocates the workspace and the arrays itself and frees the workspace before
/// returning). Region ids and depths come with `options->keep_islets` or
/// `options->regions` (see `islets_mesh_regions`). The room for added points is sized
/// here (`options->steiner_capacity` and `crossing_capacity` are ignored): a first guess
/// (the crossings, counted or guessed, plus `options->max_steiner` or an estimate for
/// quality refinement), and another run with more room when the crossings or the
/// refinement need it. The Delaunay phase runs on up to `options->threads` threads
/// (0, the default: every core); `islets_summary.threads` says how many ran.
///
/// * `input`: required; `options`: NULL for the defaults;
/// * `out_mesh`: required; on success `*out_mesh` receives the new mesh, which the
///   caller owns and must release with `islets_mesh_free`; on failure it is untouched
///   and nothing stays allocated;
/// * `out_detail`: optional, filled on failure.
///
/// # Returns
/// `ISLETS_OK`, or the status of the failure (as `islets_triangulate_into`, plus
/// `ISLETS_OUT_OF_MEMORY`).
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` readable for its `struct_size`
/// whose arrays are valid for their lengths (and not modified by another thread during
/// the call); `options` NULL or readable for its `struct_size`; `out_mesh` and
/// `out_detail` NULL or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn islets_triangulate(
    input: *const islets_input,
    options: *const islets_options,
    out_mesh: *mut *mut islets_mesh,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    let result = crate::run(|| {
        // SAFETY: `input` and `options` are NULL or valid (caller contract).
        let (borrowed, opts) = unsafe { input::arguments(input, options)? };
        out_ptr(out_mesh, c"out_mesh")?;
        let input = &borrowed.input;
        let with_regions = opts.keep_islets || opts.regions;
        let mesh =
            islets::sizing::with_room(input, &opts, |sized| attempt(input, sized, with_regions))
                .map_err(|e| Failure::from_error(&e))??;
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_mesh.write(Box::into_raw(Box::new(mesh))) };
        Ok(())
    });
    // SAFETY: `out_detail` is NULL or writable (caller contract).
    unsafe { crate::finish(out_detail, result) }
}

/// Borrows a mesh handle.
///
/// # Safety
/// `mesh` must be NULL or a live pointer returned by `islets_triangulate`.
unsafe fn borrow<'a>(mesh: *const islets_mesh) -> Option<&'a islets_mesh> {
    if mesh.is_null() || !mesh.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL; the caller guarantees it came from `islets_triangulate` and has
    // not been freed, so it points to a live `islets_mesh`.
    Some(unsafe { &*mesh })
}

/// Returns the number of triangles of `mesh`.
///
/// # Returns
/// The count, or 0 when `mesh` is NULL.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate`.
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_triangle_count(mesh: *const islets_mesh) -> usize {
    crate::quiet(0, || {
        // SAFETY: caller contract.
        let m = unsafe { borrow(mesh) };
        m.map_or(0, |m| m.triangles.len())
    })
}

/// Returns the triangles of `mesh`: `3 * islets_mesh_triangle_count(mesh)` vertex
/// indices, three per triangle, counter-clockwise: an input point index, or
/// `n_points + k` for added point `k` (`islets_mesh_steiner`).
///
/// # Returns
/// A pointer owned by the mesh, valid until `islets_mesh_free(mesh)`; NULL when `mesh`
/// is NULL or has no triangle.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate`.
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_triangles(mesh: *const islets_mesh) -> *const u32 {
    crate::quiet(core::ptr::null(), || {
        // SAFETY: caller contract.
        let m = unsafe { borrow(mesh) };
        m.filter(|m| !m.triangles.is_empty())
            .map_or(core::ptr::null(), |m| m.triangles.as_ptr().cast::<u32>())
    })
}

/// Returns the region id of each triangle of `mesh`: 0 for land, `k + 1` for a
/// triangle inside islet ring `k` (hole seed `k` with `ISLETS_DOMAIN_HOLE_SEEDS`); only
/// islet triangles kept with `keep_islets = 1` have a non-zero id.
///
/// # Returns
/// `islets_mesh_triangle_count(mesh)` values owned by the mesh, valid until
/// `islets_mesh_free(mesh)`; NULL when `mesh` is NULL or has no triangle, and for a mesh
/// in delete mode without `islets_options.regions`.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate`.
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_regions(mesh: *const islets_mesh) -> *const u32 {
    crate::quiet(core::ptr::null(), || {
        // SAFETY: caller contract.
        let m = unsafe { borrow(mesh) };
        m.filter(|m| !m.regions.is_empty())
            .map_or(core::ptr::null(), |m| m.regions.as_ptr())
    })
}

/// Returns the nesting depth of each triangle's region: 0 for the outermost land, 1 for
/// an islet, 2 for an island inside an islet, and so on.
///
/// # Returns
/// `islets_mesh_triangle_count(mesh)` values owned by the mesh, valid until
/// `islets_mesh_free(mesh)`; NULL when `mesh` is NULL or has no triangle, and for a mesh
/// in delete mode without `islets_options.regions`.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate`.
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_depths(mesh: *const islets_mesh) -> *const u32 {
    crate::quiet(core::ptr::null(), || {
        // SAFETY: caller contract.
        let m = unsafe { borrow(mesh) };
        m.filter(|m| !m.depths.is_empty())
            .map_or(core::ptr::null(), |m| m.depths.as_ptr())
    })
}

/// Returns the number of points the library added to `mesh`, where constraints cross
/// and by quality refinement (`islets_summary.steiner`).
///
/// # Returns
/// The count, or 0 when `mesh` is NULL.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate`.
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_steiner_count(mesh: *const islets_mesh) -> usize {
    crate::quiet(0, || {
        // SAFETY: caller contract.
        let m = unsafe { borrow(mesh) };
        m.map_or(0, |m| m.steiner.len())
    })
}

/// Returns the points the library added to `mesh`, the crossings' first, then the
/// refinement's: added point `k` is vertex `n_points + k` of `islets_mesh_triangles`.
///
/// # Returns
/// `islets_mesh_steiner_count(mesh)` points owned by the mesh, valid until
/// `islets_mesh_free(mesh)`; NULL when `mesh` is NULL or has no added point.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate`.
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_steiner(mesh: *const islets_mesh) -> *const islets_steiner {
    crate::quiet(core::ptr::null(), || {
        // SAFETY: caller contract.
        let m = unsafe { borrow(mesh) };
        m.filter(|m| !m.steiner.is_empty())
            .map_or(core::ptr::null(), |m| {
                steiner::from_core(&m.steiner).as_ptr()
            })
    })
}

/// Copies the counts of `mesh` into `*out_summary`, whose `struct_size` the caller has
/// set (`islets_summary_init`): the fields below it.
///
/// # Returns
/// `ISLETS_OK`; `ISLETS_NULL_ARGUMENT` when `mesh` or `out_summary` is NULL;
/// `ISLETS_MISALIGNED` for a misaligned pointer; `ISLETS_STRUCT_SIZE` for a bad
/// `out_summary->struct_size`. `*out_summary` is written only on success.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate`; `out_summary` NULL or
/// valid for reading and writing its `struct_size` bytes.
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_summary(
    mesh: *const islets_mesh,
    out_summary: *mut islets_summary,
) -> islets_status {
    crate::status_of(crate::run(|| {
        // SAFETY: caller contract.
        let Some(m) = (unsafe { borrow(mesh) }) else {
            return Err(Failure::argument(ISLETS_NULL_ARGUMENT, c"mesh", "is NULL"));
        };
        // SAFETY: `out_summary` is NULL or valid for its struct_size (caller contract).
        let out = unsafe { Out::new(out_summary, c"out_summary", c"out_summary->struct_size")? };
        out.write(&m.summary);
        Ok(())
    }))
}

/// Releases `mesh` and every array it owns. `islets_mesh_free(NULL)` does nothing.
///
/// # Returns
/// Nothing: releasing cannot fail.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate`, not used again after this call (pointers from the
/// accessors become dangling).
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_free(mesh: *mut islets_mesh) {
    if mesh.is_null() {
        return;
    }
    // Dropping Vecs of integers cannot panic; the guard is there for the rule.
    crate::quiet((), || {
        // SAFETY: the caller guarantees `mesh` came from `Box::into_raw` in
        // `islets_triangulate` and is freed only once.
        drop(unsafe { Box::from_raw(mesh) });
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::ptr::null_mut;
    use islets::{Placement, PolylineSet, Quality};

    /// A C input over `points` and `rings`.
    fn c_input(points: &[[f64; 2]], rings: &PolylineSet) -> islets_input {
        islets_input {
            points_xy: points.as_ptr().cast::<f64>(),
            n_points: points.len(),
            ring_indices: rings.indices.as_ptr(),
            n_ring_indices: rings.indices.len(),
            ring_starts: rings.starts.as_ptr(),
            n_ring_starts: rings.starts.len(),
            ..islets_input::default()
        }
    }

    /// `islets_triangulate`'s mesh (which the caller frees), or its status.
    fn c_mesh(input: &islets_input, options: Option<&islets_options>) -> *mut islets_mesh {
        let mut mesh = null_mut();
        let opts = options.map_or(core::ptr::null(), |o| o as *const islets_options);
        // SAFETY: `input` and its arrays are live; `opts` NULL or live; `mesh` writable.
        let s = unsafe { islets_triangulate(input, opts, &mut mesh, null_mut()) };
        assert_eq!(s, ISLETS_OK);
        mesh
    }

    fn summary(mesh: *mut islets_mesh) -> islets_summary {
        let mut sum = islets_summary::default();
        // SAFETY: a live mesh and a summary with its struct_size.
        assert_eq!(unsafe { islets_mesh_summary(mesh, &mut sum) }, ISLETS_OK);
        sum
    }

    /// A square with a lake and a narrow spike, which refinement to 30 degrees must
    /// work on.
    fn lake() -> (Vec<[f64; 2]>, PolylineSet) {
        let mut points = vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [30.0, 2.0],
            [10.0, 4.0],
            [0.0, 4.0],
            [2.0, 1.0],
            [6.0, 1.0],
            [6.0, 3.0],
            [2.0, 3.0],
        ];
        let mut state = 7u32;
        while points.len() < 60 {
            state = state.wrapping_mul(1664525).wrapping_add(1013904223);
            let x = (state >> 8) as f64 / 16777216.0 * 9.0 + 0.5;
            state = state.wrapping_mul(1664525).wrapping_add(1013904223);
            let y = (state >> 8) as f64 / 16777216.0 * 3.0 + 0.5;
            if !(1.5..6.5).contains(&x) || !(0.5..3.5).contains(&y) {
                points.push([x, y]);
            }
        }
        let rings = PolylineSet::from_slices(&[&[0, 1, 2, 3, 4][..], &[5, 6, 7, 8]]);
        (points, rings)
    }

    #[test]
    fn the_default_placement_is_the_farthest_point_as_in_rust() {
        let (points, rings) = lake();
        let input = c_input(&points, &rings);
        let rust_input = islets::Input {
            rings: rings.as_polylines(),
            ..islets::Input::points(&points)
        };
        let refined = islets_options {
            min_angle: 30.0,
            ..islets_options::default()
        };
        let m = c_mesh(&input, Some(&refined));
        let sum = summary(m);
        let rust = |placement| {
            let options = Options {
                quality: Quality {
                    placement,
                    ..Quality::angle(30.0)
                },
                ..Options::DEFAULT
            };
            islets::triangulate(&rust_input, &options).unwrap()
        };
        let farthest = rust(Placement::Farthest);
        let off_center = rust(Placement::OffCenter);
        assert_eq!(Options::DEFAULT.quality.placement, Placement::Farthest);
        assert_eq!(sum.steiner, farthest.summary.steiner);
        assert_ne!(
            farthest.steiner, off_center.steiner,
            "the placements differ here"
        );
        // SAFETY: a live mesh.
        let c_steiner = unsafe {
            core::slice::from_raw_parts(islets_mesh_steiner(m), islets_mesh_steiner_count(m))
        };
        let key = |p: &islets_steiner| (p.x.to_bits(), p.y.to_bits(), p.segment0, p.segment1);
        let want: Vec<_> = steiner::from_core(&farthest.steiner)
            .iter()
            .map(key)
            .collect();
        assert!(
            want == c_steiner.iter().map(key).collect::<Vec<_>>(),
            "the farthest point's"
        );
        // SAFETY: a live mesh, freed once.
        unsafe { islets_mesh_free(m) };
    }

    #[test]
    fn regions_come_in_delete_mode_only_when_asked() {
        let (points, rings) = lake();
        let input = c_input(&points, &rings);
        let plain = c_mesh(&input, None);
        let with = c_mesh(
            &input,
            Some(&islets_options {
                regions: 1,
                ..islets_options::default()
            }),
        );
        // SAFETY: live meshes, each freed once.
        unsafe {
            assert!(islets_mesh_regions(plain).is_null() && islets_mesh_depths(plain).is_null());
            let n = islets_mesh_triangle_count(with);
            assert_eq!(n, islets_mesh_triangle_count(plain));
            let regions = core::slice::from_raw_parts(islets_mesh_regions(with), n);
            let depths = core::slice::from_raw_parts(islets_mesh_depths(with), n);
            assert!(regions.iter().all(|&r| r == 0) && depths.iter().all(|&d| d == 0));
            islets_mesh_free(plain);
            islets_mesh_free(with);
        }
    }

    #[test]
    fn the_threads_asked_for_are_the_threads_that_run() {
        let mut state = 1u64;
        let points: Vec<[f64; 2]> = (0..5000)
            .map(|_| {
                let mut next = || {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (state >> 11) as f64 / (1u64 << 53) as f64
                };
                [next(), next()]
            })
            .collect();
        let input = c_input(&points, &PolylineSet::default());
        for (threads, ran) in [(1, 1), (2, 2), (usize::MAX, 4)] {
            let m = c_mesh(
                &input,
                Some(&islets_options {
                    threads,
                    ..islets_options::default()
                }),
            );
            let sum = summary(m);
            assert_eq!(sum.threads, ran, "{threads} threads");
            assert_eq!(
                sum.triangles,
                islets::triangulate(&islets::Input::points(&points), &Options::DEFAULT)
                    .unwrap()
                    .triangles
                    .len()
            );
            // SAFETY: a live mesh, freed once.
            unsafe { islets_mesh_free(m) };
        }
    }
}
