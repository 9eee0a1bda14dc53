//! The desktop path: an opaque `islets_mesh` handle owning its arrays.
//!
//! Memory is reserved with `try_reserve_exact`, so running out of memory is
//! `ISLETS_OUT_OF_MEMORY`, never an abort; every error path drops what it reserved.
//! For that reason the handle path runs the core's `triangulate_into` on `Vec`s of its
//! own rather than the core's `triangulate` (whose `Vec`s abort when memory runs out),
//! and sizes the room for added points as the core does there: a first guess
//! (`islets::sized`: crossings and refinement, and of that the crossings' part), then a
//! retry with `islets::next_room_for` (the counted crossings, or four times more)
//! whenever the core reports `ISLETS_STEINER_CAPACITY`. It calls the core's
//! `triangulate_into_threads` (feature `parallel`), which runs the Delaunay phase on up to
//! `Options::threads` threads: `islets_triangulate` asks for one,
//! `islets_triangulate_threads` for the caller's count.

use core::ptr::null;

use islets::{Input, Options, Output, Quiet, Steiner};

use crate::detail::{islets_error_detail, Failure};
use crate::firmware::islets_summary;
use crate::input::{self, islets_input, islets_options, out_ptr};
use crate::refinement::{islets_refinement, refinement_in};
use crate::status::islets_status::{self, *};
use crate::steiner::{self, islets_steiner};

/// A triangulation owned by the library: triangles, region ids, depths, added points
/// and counts. Opaque: created by `islets_triangulate` or `islets_triangulate_threads`,
/// read through the `islets_mesh_*` accessors, released by `islets_mesh_free`. It keeps
/// no pointer into the caller's input.
#[allow(non_camel_case_types)]
pub struct islets_mesh {
    triangles: Vec<[u32; 3]>,
    regions: Vec<u32>,
    depths: Vec<u32>,
    steiner: Vec<Steiner>,
    summary: islets_summary,
    /// The threads the Delaunay phase ran on (`islets::Summary::threads`; `islets_summary`
    /// has no room for it under `libislets.so.2`).
    threads: usize,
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

/// One run of the core with room for `options.steiner_capacity` added points, the
/// Delaunay phase on up to `options.threads` threads.
fn attempt(input: &Input<'_>, options: &Options) -> Result<islets_mesh, Failure> {
    let n = input.points.len();
    let words = islets::workspace_words_for(input, options).map_err(|e| Failure::from_error(&e))?;
    let cap = islets::max_triangles(n.saturating_add(options.steiner_capacity));
    let mut workspace = zeroed::<u32>(words)?;
    let mut triangles = zeroed::<[u32; 3]>(cap)?;
    let mut regions = zeroed::<u32>(cap)?;
    let mut depths = zeroed::<u32>(cap)?;
    let mut added = zeroed::<Steiner>(options.steiner_capacity)?;
    let out = Output {
        triangles: &mut triangles,
        regions: Some(&mut regions),
        depths: Some(&mut depths),
        steiner: Some(&mut added),
    };
    let summary = islets::triangulate_into_threads(input, options, &mut workspace, out, &mut Quiet)
        .map_err(|e| Failure::from_error(&e))?;
    drop(workspace);
    let t = summary.triangles;
    triangles.truncate(t);
    regions.truncate(t);
    depths.truncate(t);
    added.truncate(summary.steiner);
    triangles.shrink_to_fit();
    regions.shrink_to_fit();
    depths.shrink_to_fit();
    added.shrink_to_fit();
    Ok(islets_mesh {
        triangles,
        regions,
        depths,
        steiner: added,
        threads: summary.threads,
        summary: summary.into(),
    })
}

/// Triangulates `input` into a new mesh owned by the library (the desktop path: it
/// allocates the workspace and the arrays itself and frees the workspace before
/// returning). Region ids and depths are always computed: see `islets_mesh_regions`.
/// The room for added points is sized here (`options->steiner_capacity` is ignored): a
/// first guess (the crossings counted up front, plus `options->max_steiner` or an
/// estimate for quality refinement), and another run with four times more room when the
/// crossings or the refinement need it. The Delaunay phase runs on one thread
/// (`islets_triangulate_threads` runs it on several).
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
/// `input` must be NULL or point to an `islets_input` whose arrays are valid for their
/// lengths; `options` NULL or valid; `out_mesh` and `out_detail` NULL or valid for one
/// write.
#[no_mangle]
pub unsafe extern "C" fn islets_triangulate(
    input: *const islets_input,
    options: *const islets_options,
    out_mesh: *mut *mut islets_mesh,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    // SAFETY: the same contract as `triangulate_handle`'s (the caller's).
    unsafe { triangulate_handle(input, options, null(), 1, out_mesh, out_detail) }
}

/// As `islets_triangulate` (the same room for added points, the same errors, the same
/// ownership of the new mesh), with the Delaunay phase on up to `threads` threads: 0 for
/// every core the machine reports, 1 for one (`islets_triangulate`). Several threads are
/// used only for inputs of at least `2 * 1024` points (each thread triangulates a strip
/// of at least 1024; at most 64 run) and without quality refinement;
/// `islets_mesh_threads` says how many ran. The mesh has the same triangles, regions and depths for any `threads`, in
/// another order. Besides the workspace it allocates about 24 bytes per point and a byte
/// per triangle; should that fail, it builds on one thread.
///
/// * `input`: required; `options`: NULL for the defaults;
/// * `threads`: the most threads for the Delaunay phase; 0: every core;
/// * `out_mesh`: required; on success `*out_mesh` receives the new mesh, which the
///   caller owns and must release with `islets_mesh_free`; on failure it is untouched
///   and nothing stays allocated;
/// * `out_detail`: optional, filled on failure.
///
/// # Returns
/// `ISLETS_OK`, or the status of the failure (as `islets_triangulate`).
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` whose arrays are valid for their
/// lengths (and not modified by another thread during the call); `options` NULL or
/// valid; `out_mesh` and `out_detail` NULL or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn islets_triangulate_threads(
    input: *const islets_input,
    options: *const islets_options,
    threads: usize,
    out_mesh: *mut *mut islets_mesh,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    // SAFETY: the same contract as `triangulate_handle`'s (the caller's).
    unsafe { triangulate_handle(input, options, null(), threads, out_mesh, out_detail) }
}

/// As `islets_triangulate_threads` (the same room for added points, the same errors, the
/// same ownership of the new mesh), with refinement's points placed as `refinement`
/// says (NULL, or a zero-initialised struct: as `islets_triangulate_threads`).
///
/// * `input`: required; `options`: NULL for the defaults; `refinement`: NULL for the
///   defaults;
/// * `threads`: the most threads for the Delaunay phase; 0: every core;
/// * `out_mesh`: required; on success `*out_mesh` receives the new mesh, which the
///   caller owns and must release with `islets_mesh_free`; on failure it is untouched
///   and nothing stays allocated;
/// * `out_detail`: optional, filled on failure.
///
/// # Returns
/// `ISLETS_OK`, or the status of the failure (as `islets_triangulate`; a bad
/// `refinement` field is `ISLETS_INVALID_OPTION`).
///
/// # Safety
/// As `islets_triangulate_threads`, and `refinement` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn islets_triangulate_refined(
    input: *const islets_input,
    options: *const islets_options,
    refinement: *const islets_refinement,
    threads: usize,
    out_mesh: *mut *mut islets_mesh,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    // SAFETY: the same contract as `triangulate_handle`'s (the caller's).
    unsafe { triangulate_handle(input, options, refinement, threads, out_mesh, out_detail) }
}

/// The body of `islets_triangulate`, `islets_triangulate_threads` and
/// `islets_triangulate_refined`: the room for added points sized and grown, the Delaunay
/// phase on up to `threads` threads (0: every core).
///
/// # Safety
/// As `islets_triangulate`: `input` NULL or valid for its lengths, `options` and
/// `refinement` NULL or valid, `out_mesh` and `out_detail` NULL or valid for one write.
unsafe fn triangulate_handle(
    input: *const islets_input,
    options: *const islets_options,
    refinement: *const islets_refinement,
    threads: usize,
    out_mesh: *mut *mut islets_mesh,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    let result = crate::run(|| {
        // SAFETY: `input` and `options` are NULL or valid (caller contract).
        let (borrowed, opts) = unsafe { input::arguments(input, options)? };
        // SAFETY: `refinement` is NULL or valid (caller contract).
        let refinement = unsafe { input::struct_in(refinement, c"refinement")? };
        let opts = refinement_in(refinement, opts)?;
        out_ptr(out_mesh, c"out_mesh")?;
        let input = &borrowed.input;
        let mut opts = islets::sized(input, &Options { threads, ..opts });
        let mesh = loop {
            match attempt(input, &opts) {
                Err(f) if f.status == ISLETS_STEINER_CAPACITY => {
                    let Some(next) = islets::next_room_for(input, &opts) else {
                        return Err(f);
                    };
                    opts = next;
                }
                other => break other?,
            }
        };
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
/// `mesh` must be NULL or a live pointer returned by `islets_triangulate` or
/// `islets_triangulate_threads`.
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
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`.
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
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`.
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
/// `islets_mesh_free(mesh)`; NULL when `mesh` is NULL or has no triangle.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`.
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
/// `islets_mesh_free(mesh)`; NULL when `mesh` is NULL or has no triangle.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`.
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
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`.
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
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`.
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

/// Copies the counts of `mesh` into `*out_summary`.
///
/// # Returns
/// `ISLETS_OK`; `ISLETS_NULL_ARGUMENT` when `mesh` or `out_summary` is NULL;
/// `ISLETS_MISALIGNED` for a misaligned pointer. `*out_summary` is written only on
/// success.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`; `out_summary` NULL or valid for one write.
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
        out_ptr(out_summary, c"out_summary")?;
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_summary.write(m.summary) };
        Ok(())
    }))
}

/// Returns the number of threads the Delaunay phase of `mesh` ran on: 1 for a mesh from
/// `islets_triangulate`, at most the `threads` asked of `islets_triangulate_threads`
/// (fewer for a small input, with refinement, for points that do not split into strips,
/// or when the strips' memory ran out).
///
/// # Returns
/// The count (at least 1), or 0 when `mesh` is NULL.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`.
#[no_mangle]
pub unsafe extern "C" fn islets_mesh_threads(mesh: *const islets_mesh) -> usize {
    crate::quiet(0, || {
        // SAFETY: caller contract.
        let m = unsafe { borrow(mesh) };
        m.map_or(0, |m| m.threads)
    })
}

/// Releases `mesh` and every array it owns. `islets_mesh_free(NULL)` does nothing.
///
/// # Returns
/// Nothing: releasing cannot fail.
///
/// # Safety
/// `mesh` must be NULL or a live mesh from `islets_triangulate` or
/// `islets_triangulate_threads`, not used again after this call (pointers from the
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
    use islets::Crossings;

    #[test]
    fn the_room_for_added_points_grows_fast_and_stops_at_the_point_limit() {
        let most = islets::MAX_POINTS - 100;
        assert_eq!(islets::next_steiner_capacity(0, 100), Some(1));
        assert_eq!(islets::next_steiner_capacity(256, 100), Some(1024));
        assert_eq!(islets::next_steiner_capacity(most - 1, 100), Some(most));
        assert_eq!(islets::next_steiner_capacity(most, 100), None);
    }

    #[test]
    fn no_room_when_crossings_are_refused() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]];
        let idx = [0, 3, 1, 2];
        let starts = [0, 2, 4];
        let crossing = Input {
            breaklines: islets::Polylines::new(&idx, &starts),
            ..Input::points(&pts)
        };
        assert_eq!(
            islets::steiner_capacity_for(&crossing, &Options::DEFAULT),
            65
        );
        let refuse = Options {
            crossings: Crossings::Refuse,
            ..Options::DEFAULT
        };
        assert_eq!(islets::steiner_capacity_for(&crossing, &refuse), 0);
    }
}
