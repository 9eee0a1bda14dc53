//! C input structs and their checked conversion to the core's borrowed types.
//!
//! Every raw pointer from C goes through [`slice_in`] or [`slice_out`]: a zero length
//! gives an empty slice whatever the pointer, a NULL pointer with a non-zero length is
//! `ISLETS_NULL_ARGUMENT`, a misaligned one `ISLETS_MISALIGNED`, and a length whose byte
//! size exceeds `isize::MAX` `ISLETS_BAD_ARGUMENT`. Points are reinterpreted in place as
//! `&[[f64; 2]]` (zero copy). Integer option values are converted here, never
//! transmuted into Rust enums or `bool`.

use core::ffi::CStr;
use core::mem::{align_of, offset_of, size_of};
use core::num::NonZeroUsize;

use islets::{Crossings, Domain, Fill, Input, Options, Placement, Polylines, Quality};

use crate::detail::Failure;
use crate::sized::{self, no_padding, Extensible};
use crate::status::islets_status::*;

/// `islets_options.domain`: regions by nesting parity (the default).
pub const ISLETS_DOMAIN_NESTING: u32 = 0;
/// `islets_options.domain`: the convex hull is the outer boundary, every outermost ring
/// an islet.
pub const ISLETS_DOMAIN_CONVEX_HULL: u32 = 1;
/// `islets_options.domain`: Triangle-style hole seeds; every ring and breakline is a
/// plain constraint.
pub const ISLETS_DOMAIN_HOLE_SEEDS: u32 = 2;
/// `islets_options.fill`: land where a point lies inside an odd number of rings (the
/// default; ring orientation does not matter).
pub const ISLETS_FILL_EVEN_ODD: u32 = 0;
/// `islets_options.fill`: land where the sum of the rings' winding numbers, orientation
/// as given, is positive (exteriors counter-clockwise, holes clockwise).
pub const ISLETS_FILL_WINDING: u32 = 1;
/// `islets_options.crossings`: crossing constraint segments are split at an added
/// (Steiner) point, overlapping pieces merged, rings passing a point twice accepted (the
/// default).
pub const ISLETS_CROSSINGS_RESOLVE: u32 = 0;
/// `islets_options.crossings`: crossings, overlaps and self-touching rings are errors
/// naming the segments (`ISLETS_CONSTRAINTS_CROSS`, ...); no point is added.
pub const ISLETS_CROSSINGS_REFUSE: u32 = 1;
/// `islets_options.placement`: a triangle below the angle bound gets, of its usual point
/// (the circumcenter or off-center, as `ISLETS_PLACEMENT_OFF_CENTER`) and five points of
/// its shortest edge's petal, the one farthest from the six vertices around it (its
/// corners and the apexes across its edges): on the GSHHG coastlines and a lake district
/// 0.77 to 0.98 of the off-center's added points (0.43 to 0.77 of Triangle `pq30`'s), in
/// fewer instructions (README, "Quality refinement"). The default, as in Rust, the CLI and
/// Python: the only placement that meets issue #13's targets against Triangle on every
/// input of `benches/run.sh`. It needs no more workspace than the off-center.
pub const ISLETS_PLACEMENT_FARTHEST: u32 = 0;
/// `islets_options.placement`: a triangle below the angle bound gets its circumcenter,
/// or its off-center when that is nearer its shortest edge, as Triangle does (the C
/// default under `libislets.so.2`, where it was 0).
pub const ISLETS_PLACEMENT_OFF_CENTER: u32 = 1;
/// `islets_options.placement`: the point of its shortest edge's petal whose cavity makes
/// the fewest new triangles below the bound, among 10 (after Erten and Üngör's locally
/// optimal Steiner points): on the GSHHG coastlines and a lake district 0.66 to 0.98 of
/// the off-center's added points, in 1.2 to 1.5 times its time (README, "Quality
/// refinement"). It needs no more workspace than the off-center.
pub const ISLETS_PLACEMENT_PETAL: u32 = 2;
/// The most entries of the islet search stack (`islets_options.search_stack`), and its
/// default.
pub const ISLETS_DEFAULT_STACK: u32 = 1024;
const _: () = assert!(ISLETS_DEFAULT_STACK as usize == islets::DEFAULT_STACK);

/// The smallest `islets_input.struct_size` accepted: the whole struct of ABI 3.0.
pub const ISLETS_INPUT_MIN_SIZE: usize = 112;
/// The smallest `islets_options.struct_size` accepted: the struct up to and including
/// `threads`, what `libislets.so.2` could be told (its `islets_options`, the placement
/// of its `islets_refinement` and the threads of `islets_triangulate_threads`). The
/// fields after it, new in ABI 3, take their defaults when `struct_size` stops before
/// them, as every field appended later will.
pub const ISLETS_OPTIONS_MIN_SIZE: usize = 72;

/// What to triangulate. Input only: the caller owns every array, which must stay valid
/// and unchanged during the call; the library reads them and keeps no pointer after the
/// call returns (not even in an `islets_mesh`). Set it up with `islets_input_init`
/// (`struct_size` and every other field 0: an empty input, which fails with
/// `ISLETS_TOO_FEW_POINTS`), then set the arrays.
///
/// An array pointer may be NULL exactly when its length is 0. Polylines (rings,
/// breaklines) are in compressed form: polyline `k` is
/// `indices[starts[k] .. starts[k + 1]]`, so `starts` has one more entry than there are
/// polylines, begins with 0 and ends with the number of indices; `n_*_starts == 0` means
/// no polylines.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct islets_input {
    /// Input: `sizeof(islets_input)` as the caller's header declares it (set by
    /// `islets_input_init`), at least `ISLETS_INPUT_MIN_SIZE`; the library reads only the
    /// bytes below it, and refuses non-zero bytes past its own struct
    /// (`ISLETS_STRUCT_SIZE`).
    pub struct_size: usize,
    /// Input: the points, interleaved `x0, y0, x1, y1, ...`: `2 * n_points` doubles,
    /// 8-byte aligned. Triangles refer to points by their index here.
    pub points_xy: *const f64,
    /// Input: the number of points (not of doubles).
    pub n_points: usize,
    /// Input: point indices of all rings (closed; a repeated closing point is allowed;
    /// any orientation).
    pub ring_indices: *const u32,
    /// Input: the number of entries of `ring_indices`.
    pub n_ring_indices: usize,
    /// Input: where each ring starts in `ring_indices`, plus the end.
    pub ring_starts: *const u32,
    /// Input: the number of entries of `ring_starts` (rings + 1, or 0 for none).
    pub n_ring_starts: usize,
    /// Input: point indices of all breaklines (open polylines, constraint edges that
    /// bound no region).
    pub breakline_indices: *const u32,
    /// Input: the number of entries of `breakline_indices`.
    pub n_breakline_indices: usize,
    /// Input: where each breakline starts in `breakline_indices`, plus the end.
    pub breakline_starts: *const u32,
    /// Input: the number of entries of `breakline_starts` (breaklines + 1, or 0).
    pub n_breakline_starts: usize,
    /// Input: hole seed points, interleaved `x, y` (`2 * n_hole_seeds` doubles), used
    /// only with `ISLETS_DOMAIN_HOLE_SEEDS`.
    pub hole_seeds_xy: *const f64,
    /// Input: the number of hole seeds (not of doubles).
    pub n_hole_seeds: usize,
    /// Input: heights, one per point (`n_points` doubles, 8-byte aligned), or NULL for
    /// none. Only used to give added (Steiner) points a height, interpolated along the
    /// constraint they lie on; without it their `z` is NaN.
    pub z: *const f64,
}

/// How to triangulate. Input only, owned by the caller. Set it up with
/// `islets_options_init`, which sets `struct_size` and every other field to 0: each
/// field's 0 is its default (nesting domain, islets removed, even-odd fill, crossings
/// resolved, no room for added points on the firmware path, no quality refinement, the
/// farthest point's placement, every core, the full search stack), so a zeroed struct
/// with `struct_size` set is the defaults; NULL options are the defaults too. Every
/// field is checked: a value out of range gives `ISLETS_INVALID_OPTION`, naming the
/// field in `islets_error_detail.argument`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct islets_options {
    /// Input: `sizeof(islets_options)` as the caller's header declares it (set by
    /// `islets_options_init`), at least `ISLETS_OPTIONS_MIN_SIZE`; the fields past it take
    /// their defaults, and non-zero bytes past the library's own struct are refused
    /// (`ISLETS_STRUCT_SIZE`).
    pub struct_size: usize,
    /// Input: which triangles make up the domain: `ISLETS_DOMAIN_NESTING` (0),
    /// `ISLETS_DOMAIN_CONVEX_HULL` (1) or `ISLETS_DOMAIN_HOLE_SEEDS` (2).
    pub domain: u32,
    /// Input: 1 keeps islet triangles (each with its region id), 0 removes them.
    pub keep_islets: u32,
    /// Input: the fill rule: `ISLETS_FILL_EVEN_ODD` (0) or `ISLETS_FILL_WINDING` (1).
    pub fill: u32,
    /// Input: what to do where constraint segments cross: `ISLETS_CROSSINGS_RESOLVE` (0)
    /// or `ISLETS_CROSSINGS_REFUSE` (1).
    pub crossings: u32,
    /// Input: the most points `islets_triangulate_into` may add, where constraints cross
    /// (with `ISLETS_CROSSINGS_RESOLVE`) and by quality refinement (`min_angle` or
    /// `max_area`, also with `ISLETS_CROSSINGS_REFUSE`) together; the workspace
    /// (`islets_workspace_size`), `islets_output.steiner` and the triangle arrays
    /// (`islets_max_triangles(n_points + steiner_capacity)`) are sized for it, and running
    /// out is `ISLETS_STEINER_CAPACITY`. At most `ISLETS_MAX_POINTS - n_points`. Ignored
    /// by `islets_triangulate`, which sizes it itself, and by `islets_validate`.
    pub steiner_capacity: usize,
    /// Input: quality refinement: the smallest angle every triangle of the domain should
    /// have, in degrees, above 0 and below 60 (else `ISLETS_INVALID_OPTION`); 0 (the
    /// default) turns the angle criterion off. Met up to 30 except where two
    /// constraints meet at a smaller angle (`islets_summary.left_input_angle`); 30 is
    /// Triangle's `-q`. Refinement adds points (after the crossings' ones, see
    /// `islets_steiner`) and needs room for them: `steiner_capacity` on the firmware path.
    pub min_angle: f64,
    /// Input: quality refinement: the largest triangle area; 0 (the default) or infinity
    /// means no limit; negative or NaN is `ISLETS_INVALID_OPTION`.
    pub max_area: f64,
    /// Input: quality refinement: the most points refinement may add; when they run out
    /// refinement stops and `islets_summary.left_budget` counts the triangles still
    /// failing a criterion. 0 (the default) or `SIZE_MAX` means no limit.
    pub max_steiner: usize,
    /// Input: quality refinement: 1 keeps every constraint segment (rings, breaklines,
    /// the hull as the domain's edge) whole (Triangle's `-Y`), at the cost of triangles
    /// left below the criteria (`islets_summary.left_unsplit`); 0 (the default) splits
    /// segments where they are encroached.
    pub no_split_segments: u32,
    /// Input: quality refinement: where a triangle below the angle bound gets its point:
    /// `ISLETS_PLACEMENT_FARTHEST` (0, the default), `ISLETS_PLACEMENT_OFF_CENTER` (1) or
    /// `ISLETS_PLACEMENT_PETAL` (2). Without a criterion (`min_angle` and `max_area` 0)
    /// nothing is refined, whatever it says.
    pub placement: u32,
    /// Input: the most threads for the Delaunay phase; 0 (the default) for every core the
    /// machine reports. Several threads are used only for inputs of at least `2 * 1024`
    /// points (each thread triangulates a strip of at least 1024; at most 64 run) and
    /// without quality refinement; `islets_summary.threads` says how many ran. The
    /// triangles, regions and depths are the same for any `threads`, in another order.
    /// Other than 1, the library may call the allocator, on the firmware path too
    /// (`islets_triangulate_into`: the strips' copies of the points, about 24 bytes per
    /// point, and a byte per triangle; asking the machine for its cores); 1 never does.
    pub threads: usize,
    /// Input: 1 gives region ids and depths in delete mode too (`keep_islets` 0): from
    /// `islets_mesh_regions` and `islets_mesh_depths` (the land is region 0; its depth
    /// tells an island, 2, from the outer land, 0). 0 (the default): only in keep mode,
    /// and in delete mode those accessors return NULL. `islets_triangulate_into` writes
    /// them into `islets_output.regions` and `depths` whenever those are given, whatever
    /// this field says. New in ABI 3 (optional: see `ISLETS_OPTIONS_MIN_SIZE`).
    pub regions: u32,
    /// Input: entries of the islet search stack, at most `ISLETS_DEFAULT_STACK`; 0 (the
    /// default) for `ISLETS_DEFAULT_STACK`. The result is the same for every size: a
    /// smaller stack only costs rescans (for tests of that path). New in ABI 3
    /// (optional).
    pub search_stack: u32,
    /// Input: of `steiner_capacity`, the most points crossings may add (with
    /// `ISLETS_CROSSINGS_RESOLVE`); 0 (the default) for all of it. Only these take room in
    /// the workspace's edge table (about 270 bytes each), so a refinement that expects
    /// few crossings needs far less workspace with a small value here. Running out is
    /// `ISLETS_STEINER_CAPACITY` with this capacity. Ignored by `islets_triangulate`,
    /// which sizes it itself. New in ABI 3 (optional).
    pub crossing_capacity: usize,
}

no_padding!(islets_input {
    struct_size,
    points_xy,
    n_points,
    ring_indices,
    n_ring_indices,
    ring_starts,
    n_ring_starts,
    breakline_indices,
    n_breakline_indices,
    breakline_starts,
    n_breakline_starts,
    hole_seeds_xy,
    n_hole_seeds,
    z,
});
no_padding!(islets_options {
    struct_size,
    domain,
    keep_islets,
    fill,
    crossings,
    steiner_capacity,
    min_angle,
    max_area,
    max_steiner,
    no_split_segments,
    placement,
    threads,
    regions,
    search_stack,
    crossing_capacity,
});
const _: () = {
    assert!(ISLETS_INPUT_MIN_SIZE == size_of::<islets_input>());
    assert!(ISLETS_OPTIONS_MIN_SIZE == offset_of!(islets_options, threads) + size_of::<usize>());
    assert!(align_of::<islets_options>() == align_of::<usize>());
};

// SAFETY: `repr(C)`, begins with `struct_size: usize`, no padding (asserted above), and
// made of integers, doubles and raw pointers.
unsafe impl Extensible for islets_input {
    const MIN_SIZE: usize = ISLETS_INPUT_MIN_SIZE;
    const TYPE: &'static str = "islets_input";
}

// SAFETY: as for `islets_input`.
unsafe impl Extensible for islets_options {
    const MIN_SIZE: usize = ISLETS_OPTIONS_MIN_SIZE;
    const TYPE: &'static str = "islets_options";
}

impl Default for islets_options {
    /// `islets_options_init`'s struct.
    fn default() -> Self {
        islets_options {
            struct_size: size_of::<islets_options>(),
            ..sized::zeroed()
        }
    }
}

impl Default for islets_input {
    /// `islets_input_init`'s struct.
    fn default() -> Self {
        islets_input {
            struct_size: size_of::<islets_input>(),
            ..sized::zeroed()
        }
    }
}

/// A byte range of a buffer, for the overlap check.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Span {
    pub start: usize,
    pub bytes: usize,
    pub name: &'static CStr,
}

impl Span {
    pub fn of<T>(s: &[T], name: &'static CStr) -> Span {
        Span {
            start: s.as_ptr() as usize,
            bytes: core::mem::size_of_val(s),
            name,
        }
    }

    fn overlaps(&self, other: &Span) -> bool {
        self.bytes > 0
            && other.bytes > 0
            && self.start < other.start.saturating_add(other.bytes)
            && other.start < self.start.saturating_add(self.bytes)
    }
}

/// Fails when a buffer of `written` overlaps any other buffer of `written` or `read`.
pub(crate) fn no_overlap(written: &[Span], read: &[Span]) -> Result<(), Failure> {
    for (i, w) in written.iter().enumerate() {
        for other in written[i + 1..].iter().chain(read) {
            if w.overlaps(other) {
                let other_name = other.name.to_str().unwrap_or("another buffer");
                let mut f = Failure::argument(ISLETS_BAD_ARGUMENT, w.name, "");
                f.message(format_args!(
                    "{}: overlaps {other_name}",
                    w.name.to_str().unwrap_or("buffer")
                ));
                return Err(f);
            }
        }
    }
    Ok(())
}

/// Checks a non-zero-length pointer for `len` elements of `T`: non-NULL, aligned, and a
/// byte size that fits in `isize`.
fn check_ptr<T>(ptr: *const T, len: usize, name: &'static CStr) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(Failure::argument(
            ISLETS_NULL_ARGUMENT,
            name,
            "is NULL but its length is not 0",
        ));
    }
    if !(ptr as usize).is_multiple_of(align_of::<T>()) {
        let mut f = Failure::argument(ISLETS_MISALIGNED, name, "");
        f.message(format_args!(
            "{}: is not aligned to {} bytes",
            name.to_str().unwrap_or("pointer"),
            align_of::<T>()
        ));
        return Err(f);
    }
    match len.checked_mul(size_of::<T>()) {
        Some(bytes) if bytes <= isize::MAX as usize => Ok(()),
        _ => Err(Failure::argument(
            ISLETS_BAD_ARGUMENT,
            name,
            "its length overflows the address space",
        )),
    }
}

/// Borrows `len` elements at `ptr` (any pointer when `len == 0`).
///
/// # Safety
/// When `len > 0` and `ptr` is non-NULL, `ptr` must be valid for reads of `len`
/// elements of `T`, initialised, and not written during `'a`.
pub(crate) unsafe fn slice_in<'a, T>(
    ptr: *const T,
    len: usize,
    name: &'static CStr,
) -> Result<&'a [T], Failure> {
    if len == 0 {
        return Ok(&[]);
    }
    check_ptr(ptr, len, name)?;
    // SAFETY: `ptr` is non-NULL, aligned for `T`, and `len * size_of::<T>()` fits in
    // `isize` (checked above); the caller guarantees it is valid for `len` initialised,
    // unaliased-by-writes elements during `'a`.
    Ok(unsafe { core::slice::from_raw_parts(ptr, len) })
}

/// Borrows `len` elements at `ptr` mutably after zeroing them (any pointer when
/// `len == 0`). Zeroing makes the memory initialised whatever the caller passed.
///
/// # Safety
/// When `len > 0` and `ptr` is non-NULL, `ptr` must be valid for writes of `len`
/// elements of `T` (initialised or not), and not accessed by anything else during `'a`;
/// `T` must be plain data (integers, doubles, arrays and `repr(C)` structs of them) for
/// which all-zero bytes are a valid value.
pub(crate) unsafe fn slice_out<'a, T>(
    ptr: *mut T,
    len: usize,
    name: &'static CStr,
) -> Result<&'a mut [T], Failure> {
    if len == 0 {
        return Ok(&mut []);
    }
    check_ptr(ptr, len, name)?;
    // SAFETY: `ptr` is non-NULL and aligned, the byte size fits in `isize`, and the
    // caller guarantees it is valid for writes of `len` elements; all-zero is a valid
    // `T` (caller contract), so after `write_bytes` the memory is initialised.
    unsafe {
        core::ptr::write_bytes(ptr, 0, len);
        Ok(core::slice::from_raw_parts_mut(ptr, len))
    }
}

/// Checks an out-pointer: non-NULL and aligned.
pub(crate) fn out_ptr<T>(ptr: *mut T, name: &'static CStr) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(Failure::argument(ISLETS_NULL_ARGUMENT, name, "is NULL"));
    }
    check_ptr(ptr.cast_const(), 1, name)
}

/// An `ISLETS_INVALID_OPTION` failure naming `field`.
pub(crate) fn invalid_option(field: &'static CStr, why: core::fmt::Arguments<'_>) -> Failure {
    let mut f = Failure::argument(ISLETS_INVALID_OPTION, field, "");
    f.message(format_args!(
        "{}: {why}",
        field.to_str().unwrap_or("option")
    ));
    f
}

/// A C flag: 0 or 1.
fn flag(value: u32, field: &'static CStr) -> Result<bool, Failure> {
    match value {
        0 => Ok(false),
        1 => Ok(true),
        other => {
            let mut f = invalid_option(field, format_args!("{other} is not 0 or 1"));
            f.detail.value = other as f64;
            Err(f)
        }
    }
}

/// "0 (a), 1 (b) or 2 (c)": the values of an enum's C field.
struct Names<'a, T>(&'a [(T, &'a str)]);

impl<T> core::fmt::Display for Names<'_, T> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        for (i, (_, name)) in self.0.iter().enumerate() {
            let sep = match i {
                0 => "",
                _ if i + 1 == self.0.len() => " or ",
                _ => ", ",
            };
            write!(f, "{sep}{i} ({name})")?;
        }
        Ok(())
    }
}

/// An enum's C value: `names[value]` is its variant and spelling.
fn choice<T: Copy>(value: u32, field: &'static CStr, names: &[(T, &str)]) -> Result<T, Failure> {
    if let Some(&(v, _)) = names.get(value as usize) {
        return Ok(v);
    }
    let mut f = invalid_option(field, format_args!("{value} is not {}", Names(names)));
    f.detail.value = value as f64;
    Err(f)
}

/// The refinement criteria of C options, 0 (and for `max_area` infinity, for
/// `max_steiner` `SIZE_MAX`) meaning none, checked as the core checks them
/// (`Error::InvalidOption`) before any work, with the field named.
fn quality_in(o: &islets_options) -> Result<Quality, Failure> {
    let bad = |field: &'static CStr, value: f64, why: &str| {
        let mut f = invalid_option(field, format_args!("{value} is not {why}"));
        f.detail.value = value;
        f
    };
    let min_angle = match o.min_angle {
        0.0 => None,
        a if a > 0.0 && a < 60.0 => Some(a),
        a => {
            return Err(bad(
                c"options->min_angle",
                a,
                "0 (none), or above 0 and below 60 degrees",
            ))
        }
    };
    let max_area = match o.max_area {
        a if a == 0.0 || a == f64::INFINITY => None,
        a if a > 0.0 && a.is_finite() => Some(a),
        a => {
            return Err(bad(
                c"options->max_area",
                a,
                "0 (no limit), positive or infinite",
            ))
        }
    };
    let placement = choice(
        o.placement,
        c"options->placement",
        &[
            (Placement::Farthest, "farthest"),
            (Placement::OffCenter, "off-center"),
            (Placement::Petal, "petal"),
        ],
    )?;
    Ok(Quality {
        min_angle,
        max_area,
        max_steiner: match o.max_steiner {
            0 | usize::MAX => None,
            most => Some(most),
        },
        split_segments: !flag(o.no_split_segments, c"options->no_split_segments")?,
        placement,
    })
}

/// Converts C options (NULL means the defaults: [`islets_options::default`]) for an
/// input of `n_points` points.
pub(crate) fn options_in(
    opts: Option<&islets_options>,
    n_points: usize,
) -> Result<Options<'static>, Failure> {
    let default = islets_options::default();
    let o = opts.unwrap_or(&default);
    let domain = choice(
        o.domain,
        c"options->domain",
        &[
            (Domain::Nesting, "nesting"),
            (Domain::ConvexHull, "convex hull"),
            (Domain::HoleSeeds, "hole seeds"),
        ],
    )?;
    let keep_islets = flag(o.keep_islets, c"options->keep_islets")?;
    let fill = choice(
        o.fill,
        c"options->fill",
        &[(Fill::EvenOdd, "even-odd"), (Fill::Winding, "winding")],
    )?;
    let crossings = choice(
        o.crossings,
        c"options->crossings",
        &[
            (Crossings::Resolve, "resolve"),
            (Crossings::Refuse, "refuse"),
        ],
    )?;
    let quality = quality_in(o)?;
    // Too many input points on their own is the input's error (ISLETS_TOO_MANY_POINTS).
    let room = islets::sizing::MAX_POINTS.saturating_sub(n_points);
    if n_points <= islets::sizing::MAX_POINTS && o.steiner_capacity > room {
        let mut f = invalid_option(
            c"options->steiner_capacity",
            format_args!(
                "{} added points with {n_points} input points exceed ISLETS_MAX_POINTS ({})",
                o.steiner_capacity,
                islets::sizing::MAX_POINTS
            ),
        );
        f.detail.value = o.steiner_capacity as f64;
        return Err(f);
    }
    let regions = flag(o.regions, c"options->regions")?;
    let search_stack = match o.search_stack {
        0 => ISLETS_DEFAULT_STACK,
        s if s <= ISLETS_DEFAULT_STACK => s,
        s => {
            let mut f = invalid_option(
                c"options->search_stack",
                format_args!("{s} is above ISLETS_DEFAULT_STACK ({ISLETS_DEFAULT_STACK})"),
            );
            f.detail.value = s as f64;
            return Err(f);
        }
    };
    Ok(Options {
        domain,
        keep_islets,
        regions,
        fill,
        crossings,
        steiner_capacity: o.steiner_capacity,
        crossing_capacity: NonZeroUsize::new(o.crossing_capacity).map(NonZeroUsize::get),
        quality,
        threads: NonZeroUsize::new(o.threads),
        search_stack: NonZeroUsize::new(search_stack as usize).unwrap_or(NonZeroUsize::MIN),
        observer: None,
    })
}

/// Reads the `input` and `options` arguments of an entry point: `input` must not be NULL,
/// NULL `options` means the defaults.
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` readable for its `struct_size`
/// whose arrays are valid for their lengths during `'a`; `options` NULL or readable for
/// its `struct_size`.
pub(crate) unsafe fn arguments<'a>(
    input: *const islets_input,
    options: *const islets_options,
) -> Result<(Borrowed<'a>, Options<'static>), Failure> {
    // SAFETY: `input` is NULL or readable for its struct_size (caller contract).
    let Some(c_input) = (unsafe { sized::read_in(input, c"input", c"input->struct_size")? }) else {
        return Err(Failure::argument(ISLETS_NULL_ARGUMENT, c"input", "is NULL"));
    };
    // SAFETY: `options` is NULL or readable for its struct_size (caller contract).
    let c_options = unsafe { sized::read_in(options, c"options", c"options->struct_size")? };
    let opts = options_in(c_options.as_ref(), c_input.n_points)?;
    // SAFETY: the arrays of `c_input` are valid for their lengths (caller contract).
    let borrowed = unsafe { self::input(&c_input)? };
    Ok((borrowed, opts))
}

/// An input converted to the core's types, with the byte spans it reads.
pub(crate) struct Borrowed<'a> {
    pub input: Input<'a>,
    pub spans: [Span; 7],
}

/// Converts a C input.
///
/// # Safety
/// Every array of `c` must satisfy [`slice_in`]'s contract for its length during `'a`.
pub(crate) unsafe fn input<'a>(c: &islets_input) -> Result<Borrowed<'a>, Failure> {
    if c.n_points > islets::sizing::MAX_POINTS {
        return Err(Failure::from_error(&islets::Error::TooManyPoints {
            count: c.n_points,
            max: islets::sizing::MAX_POINTS,
        }));
    }
    // Each array below is valid for its length (caller contract). `[f64; 2]` has the
    // size and alignment of two `f64`s, so `2 * n` interleaved doubles are `n` pairs.
    // SAFETY: as just said.
    let points: &[[f64; 2]] = unsafe {
        slice_in(
            c.points_xy.cast::<[f64; 2]>(),
            c.n_points,
            c"input->points_xy",
        )?
    };
    // SAFETY: see above.
    let ring_indices =
        unsafe { slice_in(c.ring_indices, c.n_ring_indices, c"input->ring_indices")? };
    // SAFETY: see above.
    let ring_starts = unsafe { slice_in(c.ring_starts, c.n_ring_starts, c"input->ring_starts")? };
    // SAFETY: see above.
    let bl_indices = unsafe {
        slice_in(
            c.breakline_indices,
            c.n_breakline_indices,
            c"input->breakline_indices",
        )?
    };
    // SAFETY: see above.
    let bl_starts = unsafe {
        slice_in(
            c.breakline_starts,
            c.n_breakline_starts,
            c"input->breakline_starts",
        )?
    };
    // SAFETY: see above.
    let seeds: &[[f64; 2]] = unsafe {
        slice_in(
            c.hole_seeds_xy.cast::<[f64; 2]>(),
            c.n_hole_seeds,
            c"input->hole_seeds_xy",
        )?
    };
    // `z` has no length of its own: NULL means none, else one height per point.
    let z_len = if c.z.is_null() { 0 } else { c.n_points };
    // SAFETY: see above.
    let z = unsafe { slice_in(c.z, z_len, c"input->z")? };
    let spans = [
        Span::of(points, c"input->points_xy"),
        Span::of(ring_indices, c"input->ring_indices"),
        Span::of(ring_starts, c"input->ring_starts"),
        Span::of(bl_indices, c"input->breakline_indices"),
        Span::of(bl_starts, c"input->breakline_starts"),
        Span::of(seeds, c"input->hole_seeds_xy"),
        Span::of(z, c"input->z"),
    ];
    Ok(Borrowed {
        input: Input {
            points,
            rings: Polylines::new(ring_indices, ring_starts),
            breaklines: Polylines::new(bl_indices, bl_starts),
            hole_seeds: seeds,
            z,
        },
        spans,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(o: islets_options, n: usize) -> (crate::islets_status, String, String) {
        options_in(Some(&o), n).unwrap_err().parts()
    }

    fn base() -> islets_options {
        islets_options::default()
    }

    #[test]
    fn zeroed_options_are_the_rust_defaults() {
        // Every field's 0 is the core's default: the farthest point, every core.
        assert_eq!(options_in(Some(&base()), 10).unwrap(), Options::DEFAULT);
        assert_eq!(options_in(None, 10).unwrap(), Options::DEFAULT);
        assert_eq!(Options::DEFAULT.quality.placement, Placement::Farthest);
        assert_eq!(base().struct_size, size_of::<islets_options>());
        assert_eq!(islets_input::default().struct_size, ISLETS_INPUT_MIN_SIZE);
    }

    #[test]
    fn every_option_value_is_converted() {
        let o = islets_options {
            domain: ISLETS_DOMAIN_HOLE_SEEDS,
            keep_islets: 1,
            fill: ISLETS_FILL_WINDING,
            crossings: ISLETS_CROSSINGS_REFUSE,
            steiner_capacity: 7,
            min_angle: 25.5,
            max_area: 0.25,
            max_steiner: 100,
            no_split_segments: 1,
            placement: ISLETS_PLACEMENT_PETAL,
            threads: 3,
            regions: 1,
            search_stack: 16,
            crossing_capacity: 5,
            ..base()
        };
        let want = Options {
            domain: Domain::HoleSeeds,
            keep_islets: true,
            regions: true,
            fill: Fill::Winding,
            crossings: Crossings::Refuse,
            steiner_capacity: 7,
            crossing_capacity: Some(5),
            quality: Quality {
                min_angle: Some(25.5),
                max_area: Some(0.25),
                max_steiner: Some(100),
                split_segments: false,
                placement: Placement::Petal,
            },
            threads: NonZeroUsize::new(3),
            search_stack: NonZeroUsize::new(16).unwrap(),
            observer: None,
        };
        assert_eq!(options_in(Some(&o), 10).unwrap(), want);
        for (value, placement) in [
            (ISLETS_PLACEMENT_FARTHEST, Placement::Farthest),
            (ISLETS_PLACEMENT_OFF_CENTER, Placement::OffCenter),
            (ISLETS_PLACEMENT_PETAL, Placement::Petal),
        ] {
            let o = islets_options {
                placement: value,
                ..base()
            };
            let got = options_in(Some(&o), 10).unwrap().quality.placement;
            assert_eq!(got, placement, "{value}");
        }
    }

    #[test]
    fn the_c_sentinels_are_none() {
        let q = options_in(Some(&base()), 10).unwrap().quality;
        assert_eq!(q, Quality::OFF);
        assert!(!q.is_on());
        let angle = islets_options {
            min_angle: 30.0,
            ..base()
        };
        let q = options_in(Some(&angle), 10).unwrap().quality;
        assert_eq!(q, Quality::angle(30.0));
        assert_eq!(q.max_steiner, None);
        assert!(q.split_segments);
        let inf = islets_options {
            max_area: f64::INFINITY,
            max_steiner: usize::MAX,
            ..base()
        };
        let q = options_in(Some(&inf), 10).unwrap().quality;
        assert!(!q.is_on());
        assert_eq!((q.max_area, q.max_steiner), (None, None));
        let o = options_in(Some(&base()), 10).unwrap();
        assert_eq!((o.threads, o.crossing_capacity), (None, None));
        assert_eq!(o.search_stack.get(), islets::DEFAULT_STACK);
    }

    #[test]
    fn a_bad_quality_names_its_field() {
        for bad in [-1.0, 60.0, 75.0, f64::NAN, f64::INFINITY, -0.5] {
            let (s, arg, msg) = refused(
                islets_options {
                    min_angle: bad,
                    ..base()
                },
                10,
            );
            assert_eq!(
                (s, arg.as_str()),
                (ISLETS_INVALID_OPTION, "options->min_angle"),
                "{bad}"
            );
            assert!(msg.starts_with("options->min_angle: "), "{msg}");
        }
        for bad in [-1.0, f64::NAN, f64::NEG_INFINITY] {
            let f = options_in(
                Some(&islets_options {
                    max_area: bad,
                    ..base()
                }),
                10,
            )
            .unwrap_err();
            let (s, arg, _) = f.parts();
            assert_eq!(
                (s, arg.as_str()),
                (ISLETS_INVALID_OPTION, "options->max_area"),
                "{bad}"
            );
            assert!(f.detail.value.is_nan() || f.detail.value == bad);
        }
        let (s, arg, msg) = refused(
            islets_options {
                no_split_segments: 2,
                ..base()
            },
            10,
        );
        assert_eq!(
            (s, arg.as_str()),
            (ISLETS_INVALID_OPTION, "options->no_split_segments")
        );
        assert_eq!(msg, "options->no_split_segments: 2 is not 0 or 1");
        let (s, arg, msg) = refused(
            islets_options {
                placement: 3,
                ..base()
            },
            10,
        );
        assert_eq!(
            (s, arg.as_str()),
            (ISLETS_INVALID_OPTION, "options->placement")
        );
        assert_eq!(
            msg,
            "options->placement: 3 is not 0 (farthest), 1 (off-center) or 2 (petal)"
        );
    }

    #[test]
    fn a_bad_option_names_its_field() {
        let (s, arg, msg) = refused(islets_options { fill: 2, ..base() }, 10);
        assert_eq!((s, arg.as_str()), (ISLETS_INVALID_OPTION, "options->fill"));
        assert_eq!(msg, "options->fill: 2 is not 0 (even-odd) or 1 (winding)");
        let (s, arg, msg) = refused(
            islets_options {
                crossings: 9,
                ..base()
            },
            10,
        );
        assert_eq!(
            (s, arg.as_str()),
            (ISLETS_INVALID_OPTION, "options->crossings")
        );
        assert_eq!(
            msg,
            "options->crossings: 9 is not 0 (resolve) or 1 (refuse)"
        );
        let (_, arg, msg) = refused(
            islets_options {
                domain: 3,
                ..base()
            },
            10,
        );
        assert_eq!(arg, "options->domain");
        assert_eq!(
            msg,
            "options->domain: 3 is not 0 (nesting), 1 (convex hull) or 2 (hole seeds)"
        );
        for (o, field) in [
            (
                islets_options {
                    keep_islets: 2,
                    ..base()
                },
                "options->keep_islets",
            ),
            (
                islets_options {
                    regions: 2,
                    ..base()
                },
                "options->regions",
            ),
            (
                islets_options {
                    search_stack: ISLETS_DEFAULT_STACK + 1,
                    ..base()
                },
                "options->search_stack",
            ),
        ] {
            let (s, arg, _) = refused(o, 10);
            assert_eq!((s, arg.as_str()), (ISLETS_INVALID_OPTION, field));
        }
    }

    #[test]
    fn the_steiner_capacity_must_leave_room_under_the_point_limit() {
        let room = islets::sizing::MAX_POINTS - 10;
        let at = islets_options {
            steiner_capacity: room,
            ..base()
        };
        assert_eq!(options_in(Some(&at), 10).unwrap().steiner_capacity, room);
        let over = islets_options {
            steiner_capacity: room + 1,
            ..at
        };
        let (s, arg, msg) = refused(over, 10);
        assert_eq!(
            (s, arg.as_str()),
            (ISLETS_INVALID_OPTION, "options->steiner_capacity")
        );
        assert!(msg.contains("exceed ISLETS_MAX_POINTS"), "{msg}");
        let huge = islets_options {
            steiner_capacity: usize::MAX,
            ..at
        };
        assert_eq!(refused(huge, 0).0, ISLETS_INVALID_OPTION);
        // Too many input points is the input's error, reported after the options.
        assert!(options_in(Some(&base()), usize::MAX).is_ok());
    }

    #[test]
    fn options_from_an_older_header_default_the_fields_it_lacks() {
        // A caller whose header ends at `threads` (ISLETS_OPTIONS_MIN_SIZE): the bytes
        // past it are garbage in its memory, and never read.
        let mut bytes = [0xFFu8; size_of::<islets_options>()];
        let set = islets_options {
            struct_size: ISLETS_OPTIONS_MIN_SIZE,
            keep_islets: 1,
            threads: 2,
            ..base()
        };
        // SAFETY: `set` is plain data of `size_of::<islets_options>()` bytes.
        let head = unsafe {
            core::slice::from_raw_parts(
                (&set as *const islets_options).cast::<u8>(),
                ISLETS_OPTIONS_MIN_SIZE,
            )
        };
        bytes[..ISLETS_OPTIONS_MIN_SIZE].copy_from_slice(head);
        let mut aligned = [0usize; size_of::<islets_options>() / 8];
        // SAFETY: both are `size_of::<islets_options>()` bytes.
        unsafe {
            core::ptr::copy_nonoverlapping(
                bytes.as_ptr(),
                aligned.as_mut_ptr().cast::<u8>(),
                bytes.len(),
            )
        };
        let ptr = aligned.as_ptr().cast::<islets_options>();
        // SAFETY: readable for its struct_size.
        let read = unsafe { sized::read_in(ptr, c"options", c"options->struct_size") }
            .unwrap()
            .unwrap();
        assert_eq!(
            (read.regions, read.search_stack, read.crossing_capacity),
            (0, 0, 0)
        );
        let o = options_in(Some(&read), 10).unwrap();
        assert_eq!(
            o,
            Options {
                keep_islets: true,
                threads: NonZeroUsize::new(2),
                ..Options::DEFAULT
            }
        );
    }
}
