//! The firmware path: sizes up front, then one triangulation entirely in caller memory.
//! Nothing here calls the allocator (`c_tests/test_no_malloc.c` proves it).

use core::ffi::c_void;
use core::ptr::null;

use islets::{Crossings, Output, Quiet, Summary};

use crate::detail::{islets_error_detail, Failure};
use crate::input::{self, islets_input, islets_options, no_overlap, out_ptr, Span};
use crate::refinement::{islets_refinement, refinement_in};
use crate::status::islets_status::{self, *};
use crate::steiner::{self, islets_steiner};

/// Most points one triangulation accepts (`islets_workspace_size` and the triangulate
/// calls fail with `ISLETS_TOO_MANY_POINTS` above it).
pub const ISLETS_MAX_POINTS: usize = (1 << 30) / 6 - 1;
// A literal, so that cbindgen can print it; it must follow the core.
const _: () = assert!(ISLETS_MAX_POINTS == islets::MAX_POINTS);

/// Counts from one triangulation. Output only, owned by the caller.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct islets_summary {
    /// Input points.
    pub points: usize,
    /// Distinct points in the triangulation.
    pub vertices: usize,
    /// Points merged into an equal earlier point (triangles use the first one).
    pub duplicates: usize,
    /// Triangles written.
    pub triangles: usize,
    /// Triangles of the convex hull removed (outside the rings, or in islets).
    pub removed: usize,
    /// Triangles inside islets (removed, or kept with a region id).
    pub islet_triangles: usize,
    /// Constraint edges in the mesh (after splitting at points lying on them).
    pub constraint_edges: usize,
    /// Times a constraint segment was split at a point lying on it.
    pub splits: usize,
    /// Rings.
    pub rings: usize,
    /// Workspace bytes used.
    pub workspace_bytes: usize,
    /// Points added, where constraints cross and by quality refinement (vertices
    /// `points` and up, the crossings' first).
    pub steiner: usize,
    /// Crossings resolved: pairs of constraint pieces that crossed.
    pub crossings: usize,
    /// Constraint pieces laid over an existing constraint edge (overlaps merged).
    pub overlaps: usize,
    /// Added points where two constraints of different heights cross (the height of the
    /// one embedded first is kept).
    pub z_conflicts: usize,
    /// Of `steiner`, the points added by quality refinement (the last `refined` ones).
    pub refined: usize,
    /// With quality refinement: the smallest angle of any output triangle, in degrees;
    /// 0 without refinement.
    pub min_angle_deg: f64,
    /// With quality refinement: output triangles still below `min_angle` because the
    /// input forces it (two constraints meeting at a smaller angle).
    pub left_input_angle: usize,
    /// With quality refinement: output triangles still failing a criterion because
    /// `max_steiner` ran out.
    pub left_budget: usize,
    /// With quality refinement: output triangles still failing a criterion because a
    /// segment could not be split (`no_split_segments`, or too short to split in
    /// doubles).
    pub left_unsplit: usize,
}

impl From<Summary> for islets_summary {
    fn from(s: Summary) -> Self {
        islets_summary {
            points: s.points,
            vertices: s.vertices,
            duplicates: s.duplicates,
            triangles: s.triangles,
            removed: s.removed,
            islet_triangles: s.islet_triangles,
            constraint_edges: s.constraint_edges,
            splits: s.splits,
            rings: s.rings,
            workspace_bytes: s.workspace_bytes,
            steiner: s.steiner,
            crossings: s.crossings,
            overlaps: s.overlaps,
            z_conflicts: s.z_conflicts,
            refined: s.refined,
            min_angle_deg: s.min_angle_deg,
            left_input_angle: s.left_input_angle,
            left_budget: s.left_budget,
            left_unsplit: s.left_unsplit,
        }
    }
}

/// Computes the exact workspace size in bytes for `n_points` points and
/// `n_segment_entries` polyline vertex entries (`n_ring_indices + n_breakline_indices`
/// of the input) with the default options (crossings resolved, `steiner_capacity` 0);
/// enough for `ISLETS_CROSSINGS_REFUSE` too. With a `steiner_capacity`, use
/// `islets_workspace_size_for`.
///
/// # Returns
/// `ISLETS_OK` and `*out_bytes` set; `ISLETS_NULL_ARGUMENT` or `ISLETS_MISALIGNED` for a
/// bad `out_bytes`; `ISLETS_TOO_MANY_POINTS` above `ISLETS_MAX_POINTS`;
/// `ISLETS_CAPACITY_EXCEEDED` when the size overflows. `*out_bytes` is written only on
/// success.
///
/// # Safety
/// `out_bytes` must be NULL or valid for writing one `size_t`.
#[no_mangle]
pub unsafe extern "C" fn islets_workspace_size(
    n_points: usize,
    n_segment_entries: usize,
    out_bytes: *mut usize,
) -> islets_status {
    crate::status_of(crate::run(|| {
        out_ptr(out_bytes, c"out_bytes")?;
        let bytes = islets::workspace_size(n_points, n_segment_entries)
            .map_err(|e| Failure::from_error(&e))?;
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_bytes.write(bytes) };
        Ok(())
    }))
}

/// Computes the exact workspace size in bytes that `islets_triangulate_into` needs for
/// `input` with `options` (its `crossings`, `steiner_capacity` and quality refinement
/// included: refinement needs room of its own). Only the
/// sizes of `input` matter (`n_points`, `n_ring_indices + n_breakline_indices`); its
/// arrays are checked as by `islets_triangulate_into` but their contents are not read.
///
/// # Returns
/// `ISLETS_OK` and `*out_bytes` set; `ISLETS_NULL_ARGUMENT`, `ISLETS_MISALIGNED` or
/// `ISLETS_BAD_ARGUMENT` for a bad pointer or length; `ISLETS_INVALID_OPTION` or
/// `ISLETS_INVALID_QUALITY` for a bad option value; `ISLETS_TOO_MANY_POINTS` above
/// `ISLETS_MAX_POINTS`;
/// `ISLETS_CAPACITY_EXCEEDED` when the size overflows. `*out_bytes` is written only on
/// success.
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` whose arrays are valid for their
/// lengths; `options` NULL or valid for reading; `out_bytes` NULL or valid for writing
/// one `size_t`.
#[no_mangle]
pub unsafe extern "C" fn islets_workspace_size_for(
    input: *const islets_input,
    options: *const islets_options,
    out_bytes: *mut usize,
) -> islets_status {
    crate::status_of(crate::run(|| {
        // SAFETY: `input` and `options` are NULL or valid (caller contract).
        let (borrowed, opts) = unsafe { input::arguments(input, options)? };
        out_ptr(out_bytes, c"out_bytes")?;
        let bytes = islets::workspace_size_for(&borrowed.input, &opts)
            .map_err(|e| Failure::from_error(&e))?;
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_bytes.write(bytes) };
        Ok(())
    }))
}

/// Computes a triangle capacity that always suffices for `n_points` vertices (`2n - 5`
/// for `n >= 3`, at least 1), for the output arrays of `islets_triangulate_into`: pass
/// `n_points + options->steiner_capacity`, the input points and the room for added ones.
///
/// # Returns
/// `ISLETS_OK` and `*out_triangles` set; `ISLETS_NULL_ARGUMENT` or `ISLETS_MISALIGNED`
/// for a bad `out_triangles`; `ISLETS_TOO_MANY_POINTS` above `ISLETS_MAX_POINTS`.
///
/// # Safety
/// `out_triangles` must be NULL or valid for writing one `size_t`.
#[no_mangle]
pub unsafe extern "C" fn islets_max_triangles(
    n_points: usize,
    out_triangles: *mut usize,
) -> islets_status {
    crate::status_of(crate::run(|| {
        out_ptr(out_triangles, c"out_triangles")?;
        if n_points > islets::MAX_POINTS {
            return Err(Failure::from_error(&islets::Error::TooManyPoints {
                count: n_points,
                max: islets::MAX_POINTS,
            }));
        }
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_triangles.write(islets::max_triangles(n_points)) };
        Ok(())
    }))
}

/// Triangulates `input` entirely in caller memory, without calling the allocator.
///
/// Phases: check every argument (NULL, alignment, overlap, options); zero the workspace
/// and the output arrays; run the core's `triangulate_into`; write `*out_summary`.
///
/// * `workspace`, `workspace_bytes`: scratch memory of at least
///   `islets_workspace_size_for(input, options)` bytes, 4-byte aligned, owned by the
///   caller; its content after the call is meaningless. NULL/0 is allowed and fails with
///   `ISLETS_WORKSPACE_TOO_SMALL`, `detail->needed` giving the size.
/// * `triangles`, `triangles_cap`: the output triangles, counter-clockwise, by vertex:
///   input point index (a duplicate point is replaced by its first occurrence), or
///   `n_points + k` for added point `k`. An array of
///   `islets_max_triangles(n_points + options->steiner_capacity)` always suffices; with
///   NULL/0 the call fails with `ISLETS_OUTPUT_TOO_SMALL` and `detail->needed` is the
///   exact count.
/// * `regions`, `regions_cap` (optional, NULL/0 for none): per triangle, 0 for land and
///   `k + 1` inside islet ring `k` (hole seed `k` with `ISLETS_DOMAIN_HOLE_SEEDS`).
/// * `depths`, `depths_cap` (optional, NULL/0 for none): per triangle, the nesting depth
///   of its region (0 for the outermost land, 1 for an islet, 2 for an island in it...).
/// * `steiner`, `steiner_cap`: the added points (`out_summary->steiner` of them are
///   written, the crossings' first, then the refinement's), at least
///   `options->steiner_capacity` entries (else `ISLETS_OUTPUT_TOO_SMALL`,
///   `detail->needed` that capacity); NULL/0 when it is 0. With crossings resolved and
///   more crossings than the capacity allows, or quality refinement that needs more
///   points than the capacity leaves (and `options->max_steiner` allows), the call fails
///   with `ISLETS_STEINER_CAPACITY` (`detail->needed`: at least that many); a run
///   stopped by `options->max_steiner` succeeds and counts what is left in
///   `out_summary->left_budget`.
/// * `out_summary`: required, receives the counts (`out_summary->triangles` is the number
///   of triangles written).
/// * `out_detail`: optional, filled on failure.
///
/// # Returns
/// `ISLETS_OK`, or a 1xx status for a bad argument, a 2xx status for an invalid input,
/// `ISLETS_WORKSPACE_TOO_SMALL` / `ISLETS_OUTPUT_TOO_SMALL` / `ISLETS_CAPACITY_EXCEEDED`
/// / `ISLETS_STEINER_CAPACITY`, or `ISLETS_PANIC`. On failure `*out_summary` is
/// untouched but the output arrays and the workspace may have been written (their
/// content is then unspecified).
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` whose arrays are valid for their
/// lengths; `options` NULL or valid; each output array NULL or valid for writes of its
/// capacity in elements (`3 * triangles_cap` `uint32_t` for `triangles`); `workspace`
/// NULL or valid for writes of `workspace_bytes` bytes; no output array or the
/// workspace may overlap another buffer (this is checked) or be used by another thread
/// during the call; `out_summary` and `out_detail` NULL or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn islets_triangulate_into(
    input: *const islets_input,
    options: *const islets_options,
    workspace: *mut c_void,
    workspace_bytes: usize,
    triangles: *mut [u32; 3],
    triangles_cap: usize,
    regions: *mut u32,
    regions_cap: usize,
    depths: *mut u32,
    depths_cap: usize,
    steiner: *mut islets_steiner,
    steiner_cap: usize,
    out_summary: *mut islets_summary,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    // SAFETY: the same contract as `islets_triangulate_into_refined`'s (the caller's),
    // with no refinement.
    unsafe {
        islets_triangulate_into_refined(
            input,
            options,
            null(),
            workspace,
            workspace_bytes,
            triangles,
            triangles_cap,
            regions,
            regions_cap,
            depths,
            depths_cap,
            steiner,
            steiner_cap,
            out_summary,
            out_detail,
        )
    }
}

/// As `islets_triangulate_into` (the same workspace, arrays, room for added points and
/// errors, no allocator call), with refinement's points placed as `refinement` says
/// (NULL, or a zero-initialised struct: as `islets_triangulate_into`). The workspace is
/// `islets_workspace_size_for`'s with any placement.
///
/// * `refinement`: NULL for the defaults; every other parameter as
///   `islets_triangulate_into`'s.
///
/// # Returns
/// As `islets_triangulate_into` (a bad `refinement` field is `ISLETS_INVALID_OPTION`).
///
/// # Safety
/// As `islets_triangulate_into`, and `refinement` NULL or valid.
#[no_mangle]
pub unsafe extern "C" fn islets_triangulate_into_refined(
    input: *const islets_input,
    options: *const islets_options,
    refinement: *const islets_refinement,
    workspace: *mut c_void,
    workspace_bytes: usize,
    triangles: *mut [u32; 3],
    triangles_cap: usize,
    regions: *mut u32,
    regions_cap: usize,
    depths: *mut u32,
    depths_cap: usize,
    steiner: *mut islets_steiner,
    steiner_cap: usize,
    out_summary: *mut islets_summary,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    let result = crate::run(|| {
        // SAFETY: `input` and `options` are NULL or valid (caller contract).
        let (borrowed, opts) = unsafe { input::arguments(input, options)? };
        // SAFETY: `refinement` is NULL or valid (caller contract).
        let refinement = unsafe { input::struct_in(refinement, c"refinement")? };
        let opts = refinement_in(refinement, opts)?;
        out_ptr(out_summary, c"out_summary")?;
        let ws_words = workspace_bytes / 4;
        // The workspace is typed `u32`: check alignment 4 before anything is zeroed.
        if ws_words > 0 && !(workspace as usize).is_multiple_of(4) {
            return Err(Failure::argument(
                ISLETS_MISALIGNED,
                c"workspace",
                "is not aligned to 4 bytes",
            ));
        }
        let plan = [
            span_of(workspace.cast::<u32>(), ws_words, c"workspace"),
            span_of(triangles, triangles_cap, c"triangles"),
            span_of(regions, regions_cap, c"regions"),
            span_of(depths, depths_cap, c"depths"),
            span_of(steiner, steiner_cap, c"steiner"),
        ];
        no_overlap(&plan, &borrowed.spans)?;
        // The core uses the room when it may add points: crossings resolved, or
        // quality refinement.
        let adds = opts.crossings == Crossings::Resolve || opts.quality.is_on();
        if adds && steiner_cap < opts.steiner_capacity {
            let mut f = Failure::new(ISLETS_OUTPUT_TOO_SMALL);
            f.detail.needed = opts.steiner_capacity;
            f.detail.got = steiner_cap;
            f.message(format_args!(
                "steiner has room for {steiner_cap} added points, options->steiner_capacity \
                 is {}",
                opts.steiner_capacity
            ));
            return Err(f);
        }
        // SAFETY: the caller guarantees each buffer is writable for its capacity;
        // `u32`, `[u32; 3]` and `islets_steiner` (doubles and `u32`s) are valid when
        // zeroed; the buffers do not overlap each other or the inputs (checked above),
        // so the `&mut` slices are exclusive.
        let (ws, tri, reg, dep, stn) = unsafe {
            (
                input::slice_out(workspace.cast::<u32>(), ws_words, c"workspace")?,
                input::slice_out(triangles, triangles_cap, c"triangles")?,
                input::slice_out(regions, regions_cap, c"regions")?,
                input::slice_out(depths, depths_cap, c"depths")?,
                input::slice_out(steiner, steiner_cap, c"steiner")?,
            )
        };
        let out = Output {
            triangles: tri,
            regions: (!regions.is_null() || regions_cap > 0).then_some(reg),
            depths: (!depths.is_null() || depths_cap > 0).then_some(dep),
            steiner: (!steiner.is_null() || steiner_cap > 0).then(|| steiner::as_core(stn)),
        };
        let summary = islets::triangulate_into(&borrowed.input, &opts, ws, out, &mut Quiet)
            .map_err(|e| Failure::from_error(&e))?;
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_summary.write(summary.into()) };
        Ok(())
    });
    // SAFETY: `out_detail` is NULL or writable (caller contract).
    unsafe { crate::finish(out_detail, result) }
}

/// The byte span a buffer would cover, for the overlap check (before any slice exists).
fn span_of<T>(ptr: *mut T, len: usize, name: &'static core::ffi::CStr) -> Span {
    Span {
        start: ptr as usize,
        bytes: len.saturating_mul(core::mem::size_of::<T>()),
        name,
    }
}
