//! The firmware path: sizes up front, then one triangulation entirely in caller memory.
//! Nothing here calls the allocator (`c_tests/test_no_malloc.c` proves it).

use core::ffi::c_void;
use core::mem::{offset_of, size_of};

use islets::{Crossings, Output, Summary};

use crate::detail::{islets_error_detail, Failure};
use crate::input::{self, islets_input, islets_options, no_overlap, out_ptr, Span};
use crate::sized::{self, no_padding, Extensible, Out};
use crate::status::islets_status::{self, *};
use crate::steiner::{self, islets_steiner};

/// Most points one triangulation accepts (`islets_workspace_bound` and the triangulate
/// calls fail with `ISLETS_TOO_MANY_POINTS` above it).
pub const ISLETS_MAX_POINTS: usize = (1 << 30) / 6 - 1;
// A literal, so that cbindgen can print it; it must follow the core.
const _: () = assert!(ISLETS_MAX_POINTS == islets::sizing::MAX_POINTS);

/// The smallest `islets_output.struct_size` accepted: the whole struct of ABI 3.0.
pub const ISLETS_OUTPUT_MIN_SIZE: usize = 72;
/// The smallest `islets_summary.struct_size` accepted: the struct up to and including
/// `left_unsplit`, the counts of `libislets.so.2`'s `islets_summary`; `threads`, new in
/// ABI 3, is written only when `struct_size` covers it, as every field appended later.
pub const ISLETS_SUMMARY_MIN_SIZE: usize = 160;

/// Where `islets_triangulate_into` writes its result: arrays owned by the caller, each
/// with its capacity in elements. Input only (the library writes the arrays, never the
/// struct). Set it up with `islets_output_init` (`struct_size` and every other field 0:
/// no array), then set the arrays. An array pointer may be NULL exactly when its
/// capacity is 0. No array may overlap another, the workspace or the input (checked:
/// `ISLETS_BAD_ARGUMENT`), or be used by another thread during the call.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct islets_output {
    /// Input: `sizeof(islets_output)` as the caller's header declares it (set by
    /// `islets_output_init`), at least `ISLETS_OUTPUT_MIN_SIZE`; non-zero bytes past the
    /// library's own struct are refused (`ISLETS_STRUCT_SIZE`).
    pub struct_size: usize,
    /// Output: the triangles, counter-clockwise, by vertex: input point index (a
    /// duplicate point is replaced by its first occurrence), or `n_points + k` for added
    /// point `k`. An array of `islets_max_triangles(n_points +
    /// options->steiner_capacity)` always suffices; with NULL/0 the call fails with
    /// `ISLETS_OUTPUT_TOO_SMALL` and `detail->needed` is the exact count.
    pub triangles: *mut [u32; 3],
    /// Input: the capacity of `triangles`, in triangles (`3 * triangles_cap` `uint32_t`).
    pub triangles_cap: usize,
    /// Output (optional, NULL/0 for none): per triangle, its region id: 0 for land and
    /// `k + 1` inside islet ring `k` (hole seed `k` with `ISLETS_DOMAIN_HOLE_SEEDS`).
    pub regions: *mut u32,
    /// Input: the capacity of `regions`, at least the triangle count when given.
    pub regions_cap: usize,
    /// Output (optional, NULL/0 for none): per triangle, the nesting depth of its region
    /// (0 for the outermost land, 1 for an islet, 2 for an island in it...).
    pub depths: *mut u32,
    /// Input: the capacity of `depths`, at least the triangle count when given.
    pub depths_cap: usize,
    /// Output: the added points (`summary->steiner` of them are written, the crossings'
    /// first, then the refinement's), at least `options->steiner_capacity` entries when
    /// the run may add points (crossings resolved, or quality refinement; else
    /// `ISLETS_OUTPUT_TOO_SMALL`, `detail->needed` that capacity); NULL/0 when it is 0.
    pub steiner: *mut islets_steiner,
    /// Input: the capacity of `steiner`, in added points.
    pub steiner_cap: usize,
}

no_padding!(islets_output {
    struct_size,
    triangles,
    triangles_cap,
    regions,
    regions_cap,
    depths,
    depths_cap,
    steiner,
    steiner_cap,
});
const _: () = assert!(ISLETS_OUTPUT_MIN_SIZE == size_of::<islets_output>());

// SAFETY: `repr(C)`, begins with `struct_size: usize`, no padding (asserted above), and
// made of integers and raw pointers.
unsafe impl Extensible for islets_output {
    const MIN_SIZE: usize = ISLETS_OUTPUT_MIN_SIZE;
    const TYPE: &'static str = "islets_output";
}

/// Counts from one triangulation. Owned by the caller, who sets `struct_size` (with
/// `islets_summary_init`); the library writes the counts below it on success.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct islets_summary {
    /// Input: `sizeof(islets_summary)` as the caller's header declares it (set by
    /// `islets_summary_init`), at least `ISLETS_SUMMARY_MIN_SIZE`. The library writes the
    /// fields below it (never `struct_size` itself), and zeros past its own struct.
    pub struct_size: usize,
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
    /// Threads the Delaunay phase ran on (see `islets_options.threads`): at most the
    /// threads asked, fewer for a small input, with refinement, or for points that do not
    /// split into strips. New in ABI 3 (written only when `struct_size` covers it).
    pub threads: usize,
}

no_padding!(islets_summary {
    struct_size,
    points,
    vertices,
    duplicates,
    triangles,
    removed,
    islet_triangles,
    constraint_edges,
    splits,
    rings,
    workspace_bytes,
    steiner,
    crossings,
    overlaps,
    z_conflicts,
    refined,
    min_angle_deg,
    left_input_angle,
    left_budget,
    left_unsplit,
    threads,
});
const _: () = assert!(
    ISLETS_SUMMARY_MIN_SIZE == offset_of!(islets_summary, left_unsplit) + size_of::<usize>()
);

// SAFETY: `repr(C)`, begins with `struct_size: usize`, no padding (asserted above), and
// made of integers and a double.
unsafe impl Extensible for islets_summary {
    const MIN_SIZE: usize = ISLETS_SUMMARY_MIN_SIZE;
    const TYPE: &'static str = "islets_summary";
}

impl Default for islets_summary {
    /// `islets_summary_init`'s struct.
    fn default() -> Self {
        islets_summary {
            struct_size: size_of::<islets_summary>(),
            ..sized::zeroed()
        }
    }
}

impl From<Summary> for islets_summary {
    fn from(s: Summary) -> Self {
        islets_summary {
            struct_size: size_of::<islets_summary>(),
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
            threads: s.threads,
        }
    }
}

/// Computes the workspace size in bytes for `n_points` points and `n_segment_entries`
/// polyline vertex entries (`n_ring_indices + n_breakline_indices` of the input) with the
/// default options (crossings resolved, `steiner_capacity` 0), before the input is known:
/// exact for those options, enough for `ISLETS_CROSSINGS_REFUSE` too. With room for added
/// points or quality refinement, use `islets_workspace_size`.
///
/// * `out_bytes`: required, receives the size;
/// * `out_detail`: optional, filled on failure.
///
/// # Returns
/// `ISLETS_OK` and `*out_bytes` set; `ISLETS_NULL_ARGUMENT` or `ISLETS_MISALIGNED` for a
/// bad `out_bytes`; `ISLETS_TOO_MANY_POINTS` above `ISLETS_MAX_POINTS`;
/// `ISLETS_CAPACITY_EXCEEDED` when the size overflows. `*out_bytes` is written only on
/// success.
///
/// # Safety
/// `out_bytes` must be NULL or valid for writing one `size_t`; `out_detail` NULL or valid
/// for one write.
#[no_mangle]
pub unsafe extern "C" fn islets_workspace_bound(
    n_points: usize,
    n_segment_entries: usize,
    out_bytes: *mut usize,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    let result = crate::run(|| {
        out_ptr(out_bytes, c"out_bytes")?;
        let bytes = islets::sizing::workspace_bytes_bound(n_points, n_segment_entries)
            .map_err(|e| Failure::from_error(&e))?;
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_bytes.write(bytes) };
        Ok(())
    });
    // SAFETY: `out_detail` is NULL or writable (caller contract).
    unsafe { crate::finish(out_detail, result) }
}

/// Computes the exact workspace size in bytes that `islets_triangulate_into` needs for
/// `input` with `options` (its `crossings`, `steiner_capacity`, `crossing_capacity` and
/// quality refinement included: refinement needs room of its own; the same for every
/// placement and thread count). Only the sizes of `input` matter (`n_points`,
/// `n_ring_indices + n_breakline_indices`, the rings); its arrays are checked as by
/// `islets_triangulate_into` but their contents are not read.
///
/// * `input`: required; `options`: NULL for the defaults;
/// * `out_bytes`: required, receives the size;
/// * `out_detail`: optional, filled on failure.
///
/// # Returns
/// `ISLETS_OK` and `*out_bytes` set; `ISLETS_NULL_ARGUMENT`, `ISLETS_MISALIGNED` or
/// `ISLETS_BAD_ARGUMENT` for a bad pointer or length; `ISLETS_STRUCT_SIZE` for a bad
/// `struct_size`; `ISLETS_INVALID_OPTION` for a bad option value;
/// `ISLETS_TOO_MANY_POINTS` above `ISLETS_MAX_POINTS`; `ISLETS_CAPACITY_EXCEEDED` when
/// the size overflows. `*out_bytes` is written only on success.
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` readable for its `struct_size`
/// whose arrays are valid for their lengths; `options` NULL or readable for its
/// `struct_size`; `out_bytes` NULL or valid for writing one `size_t`; `out_detail` NULL
/// or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn islets_workspace_size(
    input: *const islets_input,
    options: *const islets_options,
    out_bytes: *mut usize,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    let result = crate::run(|| {
        // SAFETY: `input` and `options` are NULL or valid (caller contract).
        let (borrowed, opts) = unsafe { input::arguments(input, options)? };
        out_ptr(out_bytes, c"out_bytes")?;
        let bytes = islets::sizing::workspace_bytes(&borrowed.input, &opts)
            .map_err(|e| Failure::from_error(&e))?;
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_bytes.write(bytes) };
        Ok(())
    });
    // SAFETY: `out_detail` is NULL or writable (caller contract).
    unsafe { crate::finish(out_detail, result) }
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
        if n_points > islets::sizing::MAX_POINTS {
            return Err(Failure::from_error(&islets::Error::TooManyPoints {
                count: n_points,
                max: islets::sizing::MAX_POINTS,
            }));
        }
        // SAFETY: checked non-NULL and aligned; the caller guarantees it is writable.
        unsafe { out_triangles.write(islets::sizing::max_triangles(n_points)) };
        Ok(())
    }))
}

/// Triangulates `input` entirely in caller memory: the firmware path. With
/// `options->threads` 1 (or a library built without threads) it never calls the
/// allocator; other thread counts may (see `islets_options.threads`).
///
/// Phases: check every argument (NULL, alignment, `struct_size`, overlap, options); zero
/// the workspace and the output arrays; triangulate; write `*out_summary`.
///
/// * `input`: required; `options`: NULL for the defaults;
/// * `workspace`, `workspace_bytes`: scratch memory of at least
///   `islets_workspace_size(input, options)` bytes, 4-byte aligned, owned by the
///   caller; its content after the call is meaningless. NULL/0 is allowed and fails with
///   `ISLETS_WORKSPACE_TOO_SMALL`, `detail->needed` giving the size.
/// * `output`: required, the arrays to write (`islets_output`). With crossings resolved
///   and more crossings than `options->steiner_capacity` (or `crossing_capacity`)
///   allows, or quality refinement that needs more points than the capacity leaves (and
///   `options->max_steiner` allows), the call fails with `ISLETS_STEINER_CAPACITY`
///   (`detail->needed`: at least that many); a run stopped by `options->max_steiner`
///   succeeds and counts what is left in `out_summary->left_budget`.
/// * `out_summary`: required, with its `struct_size` set; receives the counts
///   (`out_summary->triangles` is the number of triangles written).
/// * `out_detail`: optional, filled on failure.
///
/// # Returns
/// `ISLETS_OK`, or a 1xx status for a bad argument, a 2xx status for an invalid input,
/// `ISLETS_WORKSPACE_TOO_SMALL` / `ISLETS_OUTPUT_TOO_SMALL` / `ISLETS_CAPACITY_EXCEEDED`
/// / `ISLETS_STEINER_CAPACITY`, or a 9xx status. On failure `*out_summary` is untouched
/// but the output arrays and the workspace may have been written (their content is then
/// unspecified).
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` readable for its `struct_size`
/// whose arrays are valid for their lengths; `options` NULL or readable for its
/// `struct_size`; `output` NULL or readable for its `struct_size`, each of its arrays NULL
/// or valid for writes of its capacity in elements (`3 * triangles_cap` `uint32_t` for
/// `triangles`); `workspace` NULL or valid for writes of `workspace_bytes` bytes; no
/// output array or the workspace may overlap another buffer (this is checked) or be used
/// by another thread during the call; `out_summary` NULL or valid for reading and
/// writing its `struct_size` bytes; `out_detail` NULL or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn islets_triangulate_into(
    input: *const islets_input,
    options: *const islets_options,
    workspace: *mut c_void,
    workspace_bytes: usize,
    output: *const islets_output,
    out_summary: *mut islets_summary,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    let result = crate::run(|| {
        // SAFETY: `input` and `options` are NULL or valid (caller contract).
        let (borrowed, opts) = unsafe { input::arguments(input, options)? };
        // SAFETY: `output` is NULL or readable for its struct_size (caller contract).
        let Some(o) = (unsafe { sized::read_in(output, c"output", c"output->struct_size")? })
        else {
            return Err(Failure::argument(
                ISLETS_NULL_ARGUMENT,
                c"output",
                "is NULL",
            ));
        };
        // SAFETY: `out_summary` is NULL or valid for its struct_size (caller contract).
        let summary_out =
            unsafe { Out::new(out_summary, c"out_summary", c"out_summary->struct_size")? };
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
            span_of(o.triangles, o.triangles_cap, c"output->triangles"),
            span_of(o.regions, o.regions_cap, c"output->regions"),
            span_of(o.depths, o.depths_cap, c"output->depths"),
            span_of(o.steiner, o.steiner_cap, c"output->steiner"),
        ];
        no_overlap(&plan, &borrowed.spans)?;
        // The core uses the room when it may add points: crossings resolved, or
        // quality refinement.
        let adds = opts.crossings == Crossings::Resolve || opts.quality.is_on();
        if adds && o.steiner_cap < opts.steiner_capacity {
            let mut f = Failure::new(ISLETS_OUTPUT_TOO_SMALL);
            f.detail.needed = opts.steiner_capacity;
            f.detail.got = o.steiner_cap;
            f.message(format_args!(
                "output->steiner has room for {} added points, options->steiner_capacity \
                 is {}",
                o.steiner_cap, opts.steiner_capacity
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
                input::slice_out(o.triangles, o.triangles_cap, c"output->triangles")?,
                input::slice_out(o.regions, o.regions_cap, c"output->regions")?,
                input::slice_out(o.depths, o.depths_cap, c"output->depths")?,
                input::slice_out(o.steiner, o.steiner_cap, c"output->steiner")?,
            )
        };
        let out = Output {
            triangles: tri,
            regions: (!o.regions.is_null() || o.regions_cap > 0).then_some(reg),
            depths: (!o.depths.is_null() || o.depths_cap > 0).then_some(dep),
            steiner: (!o.steiner.is_null() || o.steiner_cap > 0).then(|| steiner::as_core(stn)),
        };
        let summary = islets::triangulate_into(&borrowed.input, &opts, ws, out)
            .map_err(|e| Failure::from_error(&e))?;
        summary_out.write(&summary.into());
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
