//! C input structs and their checked conversion to the core's borrowed types.
//!
//! Every raw pointer from C goes through [`slice_in`] or [`slice_out`]: a zero length
//! gives an empty slice whatever the pointer, a NULL pointer with a non-zero length is
//! `ISLETS_NULL_ARGUMENT`, a misaligned one `ISLETS_MISALIGNED`, and a length whose byte
//! size exceeds `isize::MAX` `ISLETS_BAD_ARGUMENT`. Points are reinterpreted in place as
//! `&[[f64; 2]]` (zero copy). Integer option values are converted here, never
//! transmuted into Rust enums or `bool`.

use core::ffi::CStr;
use core::mem::{align_of, size_of};

use islets::{Crossings, Domain, Fill, Input, Options, Polylines};

use crate::detail::Failure;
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

/// What to triangulate. Input only: the caller owns every array, which must stay valid
/// and unchanged during the call; the library reads them and keeps no pointer after the
/// call returns (not even in an `islets_mesh`). A zero-initialised struct is a valid,
/// empty input (which fails with `ISLETS_TOO_FEW_POINTS`).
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

/// How to triangulate. Input only, owned by the caller. Every field is checked: a value
/// out of range gives `ISLETS_INVALID_OPTION` (`ISLETS_INVALID_QUALITY` for `min_angle`
/// and `max_area`), naming the field in `islets_error_detail.argument`. A
/// zero-initialised struct (`islets_options o = {0};`, or a NULL pointer) means the
/// defaults: nesting domain, islets removed, even-odd fill, crossings resolved, no room
/// for added points on the firmware path, no quality refinement. Every field added to
/// this struct has a zero value meaning what the library did before it existed
/// (README, "ABI policy"), so code that zero-initialises the struct and sets only the
/// fields it knows keeps its meaning when rebuilt against a newer header.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct islets_options {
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
    /// Input: the most points `islets_triangulate_into` may add where constraints cross
    /// (with `ISLETS_CROSSINGS_RESOLVE`); the workspace (`islets_workspace_size_for`), the
    /// `steiner` array and the triangle arrays (`islets_max_triangles(n_points +
    /// steiner_capacity)`) are sized for it, and running out is
    /// `ISLETS_STEINER_CAPACITY`. At most `ISLETS_MAX_POINTS - n_points`. Ignored by
    /// `islets_triangulate`, which sizes it itself, and by `islets_validate`. With quality
    /// refinement (`min_angle` or `max_area`) it is the room for the crossings' and the
    /// refinement's added points together, also with `ISLETS_CROSSINGS_REFUSE`.
    pub steiner_capacity: usize,
    /// Input: quality refinement: the smallest angle every triangle of the domain should
    /// have, in degrees, at least 0 and below 60 (else `ISLETS_INVALID_QUALITY`); 0 (the
    /// default) turns the angle criterion off. Met up to 30 except where two
    /// constraints meet at a smaller angle (`islets_summary.left_input_angle`); 30 is
    /// Triangle's `-q`. Refinement adds points (after the crossings' ones, see
    /// `islets_steiner`) and needs room for them: `steiner_capacity` on the firmware path.
    pub min_angle: f64,
    /// Input: quality refinement: the largest triangle area; 0 (the default) or infinity
    /// means no limit; negative or NaN is `ISLETS_INVALID_QUALITY`.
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

/// Borrows an optional in-struct pointer (NULL allowed: returns `None`).
///
/// # Safety
/// `ptr` must be NULL or valid for reading one `T`.
pub(crate) unsafe fn struct_in<'a, T>(
    ptr: *const T,
    name: &'static CStr,
) -> Result<Option<&'a T>, Failure> {
    if ptr.is_null() {
        return Ok(None);
    }
    check_ptr(ptr, 1, name)?;
    // SAFETY: non-NULL and aligned (checked); the caller guarantees it points to a
    // readable, initialised `T`.
    Ok(Some(unsafe { &*ptr }))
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

/// An `ISLETS_INVALID_QUALITY` failure naming `field`.
fn invalid_quality(field: &'static CStr, why: core::fmt::Arguments<'_>) -> Failure {
    let mut f = invalid_option(field, why);
    f.status = ISLETS_INVALID_QUALITY;
    f.detail.status = ISLETS_INVALID_QUALITY as u32;
    f
}

/// The refinement criteria of C options, checked as the core checks them
/// (`Error::InvalidQuality`), with the field named.
fn quality_in(o: &islets_options) -> Result<islets::Quality, Failure> {
    if !(0.0..60.0).contains(&o.min_angle) {
        return Err(invalid_quality(
            c"options->min_angle",
            format_args!("{} is not at least 0 and below 60 degrees", o.min_angle),
        ));
    }
    if o.max_area.is_nan() || o.max_area < 0.0 {
        return Err(invalid_quality(
            c"options->max_area",
            format_args!("{} is not 0 (no limit), positive or infinite", o.max_area),
        ));
    }
    let split_segments = match o.no_split_segments {
        0 => true,
        1 => false,
        other => {
            return Err(invalid_option(
                c"options->no_split_segments",
                format_args!("{other} is not 0 or 1"),
            ))
        }
    };
    Ok(islets::Quality {
        min_angle: o.min_angle,
        max_area: o.max_area,
        max_steiner: if o.max_steiner == 0 {
            usize::MAX
        } else {
            o.max_steiner
        },
        split_segments,
        // `islets_options` has no field for it under `libislets.so.2`.
        placement: C_PLACEMENT,
    })
}

/// The placement of refinement through the C ABI unless `islets_refinement` asks for
/// another: the off-center, what 0 meant when `ISLETS_PLACEMENT_*` came (islets 0.3),
/// kept under `libislets.so.2` (the ABI policy: a constant's meaning does not change under
/// one SONAME), while the Rust default became `Placement::Farthest` in islets 0.4.
pub(crate) const C_PLACEMENT: islets::Placement = islets::Placement::OffCenter;

/// The options of a NULL `islets_options`: the core's defaults, with [`C_PLACEMENT`].
fn c_defaults() -> Options {
    let d = Options::default();
    Options {
        quality: islets::Quality {
            placement: C_PLACEMENT,
            ..d.quality
        },
        ..d
    }
}

/// Converts C options (NULL means the defaults) for an input of `n_points` points.
pub(crate) fn options_in(
    opts: Option<&islets_options>,
    n_points: usize,
) -> Result<Options, Failure> {
    let Some(o) = opts else {
        return Ok(c_defaults());
    };
    let domain = match o.domain {
        ISLETS_DOMAIN_NESTING => Domain::Nesting,
        ISLETS_DOMAIN_CONVEX_HULL => Domain::ConvexHull,
        ISLETS_DOMAIN_HOLE_SEEDS => Domain::HoleSeeds,
        other => {
            return Err(invalid_option(
                c"options->domain",
                format_args!("{other} is not 0 (nesting), 1 (convex hull) or 2 (hole seeds)"),
            ))
        }
    };
    let keep_islets = match o.keep_islets {
        0 => false,
        1 => true,
        other => {
            return Err(invalid_option(
                c"options->keep_islets",
                format_args!("{other} is not 0 or 1"),
            ))
        }
    };
    let fill = match o.fill {
        ISLETS_FILL_EVEN_ODD => Fill::EvenOdd,
        ISLETS_FILL_WINDING => Fill::Winding,
        other => {
            return Err(invalid_option(
                c"options->fill",
                format_args!("{other} is not 0 (even-odd) or 1 (winding)"),
            ))
        }
    };
    let crossings = match o.crossings {
        ISLETS_CROSSINGS_RESOLVE => Crossings::Resolve,
        ISLETS_CROSSINGS_REFUSE => Crossings::Refuse,
        other => {
            return Err(invalid_option(
                c"options->crossings",
                format_args!("{other} is not 0 (resolve) or 1 (refuse)"),
            ))
        }
    };
    let quality = quality_in(o)?;
    // Too many input points on their own is the input's error (ISLETS_TOO_MANY_POINTS).
    let room = islets::MAX_POINTS.saturating_sub(n_points);
    if n_points <= islets::MAX_POINTS && o.steiner_capacity > room {
        return Err(invalid_option(
            c"options->steiner_capacity",
            format_args!(
                "{} added points with {n_points} input points exceed ISLETS_MAX_POINTS ({})",
                o.steiner_capacity,
                islets::MAX_POINTS
            ),
        ));
    }
    Ok(Options {
        domain,
        keep_islets,
        fill,
        crossings,
        steiner_capacity: o.steiner_capacity,
        // All of it for crossings (`islets_options` has no field for a part under
        // `libislets.so.2`; the handle path sizes it itself).
        crossing_capacity: 0,
        quality,
        // One thread, as before threads existed: `islets_triangulate_into` never starts
        // one, and the handle path sets `threads` itself (1 for `islets_triangulate`).
        threads: 1,
    })
}

/// Reads the `input` and `options` arguments of an entry point: `input` must not be NULL,
/// NULL `options` means the defaults.
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` whose arrays are valid for their
/// lengths during `'a`; `options` NULL or valid for reading.
pub(crate) unsafe fn arguments<'a>(
    input: *const islets_input,
    options: *const islets_options,
) -> Result<(Borrowed<'a>, Options), Failure> {
    // SAFETY: `input` is NULL or valid (caller contract).
    let Some(c_input) = (unsafe { struct_in(input, c"input")? }) else {
        return Err(Failure::argument(ISLETS_NULL_ARGUMENT, c"input", "is NULL"));
    };
    // SAFETY: `options` is NULL or valid (caller contract).
    let opts = options_in(unsafe { struct_in(options, c"options")? }, c_input.n_points)?;
    // SAFETY: the arrays of `c_input` are valid for their lengths (caller contract).
    let borrowed = unsafe { self::input(c_input)? };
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
    if c.n_points > islets::MAX_POINTS {
        return Err(Failure::from_error(&islets::Error::TooManyPoints {
            count: c.n_points,
            max: islets::MAX_POINTS,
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

    #[test]
    fn zeroed_options_are_the_defaults() {
        // One thread: the firmware path never starts one; the handle path sets its own.
        // The placement is the off-center, as in islets 0.3 (`C_PLACEMENT`).
        let c = Options {
            quality: islets::Quality {
                placement: islets::Placement::OffCenter,
                ..islets::Quality::OFF
            },
            ..Options::DEFAULT
        };
        assert_eq!(
            options_in(Some(&islets_options::default()), 10).unwrap(),
            Options { threads: 1, ..c }
        );
        assert_eq!(options_in(None, 10).unwrap(), c);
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
        };
        let want = Options {
            domain: Domain::HoleSeeds,
            keep_islets: true,
            fill: Fill::Winding,
            crossings: Crossings::Refuse,
            steiner_capacity: 7,
            crossing_capacity: 0,
            quality: islets::Quality {
                min_angle: 25.5,
                max_area: 0.25,
                max_steiner: 100,
                split_segments: false,
                placement: islets::Placement::OffCenter,
            },
            threads: 1,
        };
        assert_eq!(options_in(Some(&o), 10).unwrap(), want);
    }

    #[test]
    fn quality_fields_default_to_off_and_no_limits() {
        let base = islets_options::default();
        let off_center = |q: islets::Quality| islets::Quality {
            placement: islets::Placement::OffCenter,
            ..q
        };
        let q = options_in(Some(&base), 10).unwrap().quality;
        assert_eq!(q, off_center(islets::Quality::OFF));
        assert!(!q.is_on());
        let angle = islets_options {
            min_angle: 30.0,
            ..base
        };
        let q = options_in(Some(&angle), 10).unwrap().quality;
        assert_eq!(q, off_center(islets::Quality::angle(30.0)));
        assert_eq!(q.max_steiner, usize::MAX);
        assert!(q.split_segments);
        let inf = islets_options {
            max_area: f64::INFINITY,
            max_steiner: usize::MAX,
            ..base
        };
        let q = options_in(Some(&inf), 10).unwrap().quality;
        assert!(!q.is_on());
        assert_eq!(q.max_steiner, usize::MAX);
    }

    #[test]
    fn a_bad_quality_names_its_field() {
        let base = islets_options::default();
        for bad in [-1.0, 60.0, 75.0, f64::NAN, f64::INFINITY] {
            let (s, arg, msg) = refused(
                islets_options {
                    min_angle: bad,
                    ..base
                },
                10,
            );
            assert_eq!(
                (s, arg.as_str()),
                (ISLETS_INVALID_QUALITY, "options->min_angle"),
                "{bad}"
            );
            assert!(msg.starts_with("options->min_angle: "), "{msg}");
        }
        for bad in [-1.0, f64::NAN, f64::NEG_INFINITY] {
            let (s, arg, _) = refused(
                islets_options {
                    max_area: bad,
                    ..base
                },
                10,
            );
            assert_eq!(
                (s, arg.as_str()),
                (ISLETS_INVALID_QUALITY, "options->max_area"),
                "{bad}"
            );
        }
        let (s, arg, msg) = refused(
            islets_options {
                no_split_segments: 2,
                ..base
            },
            10,
        );
        assert_eq!(
            (s, arg.as_str()),
            (ISLETS_INVALID_OPTION, "options->no_split_segments")
        );
        assert_eq!(msg, "options->no_split_segments: 2 is not 0 or 1");
    }

    #[test]
    fn a_bad_option_names_its_field() {
        let base = islets_options::default();
        let (s, arg, msg) = refused(islets_options { fill: 2, ..base }, 10);
        assert_eq!((s, arg.as_str()), (ISLETS_INVALID_OPTION, "options->fill"));
        assert_eq!(msg, "options->fill: 2 is not 0 (even-odd) or 1 (winding)");
        let (s, arg, msg) = refused(
            islets_options {
                crossings: 9,
                ..base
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
        let (_, arg, _) = refused(islets_options { domain: 3, ..base }, 10);
        assert_eq!(arg, "options->domain");
        let (_, arg, _) = refused(
            islets_options {
                keep_islets: 2,
                ..base
            },
            10,
        );
        assert_eq!(arg, "options->keep_islets");
    }

    #[test]
    fn the_steiner_capacity_must_leave_room_under_the_point_limit() {
        let room = islets::MAX_POINTS - 10;
        let at = islets_options {
            steiner_capacity: room,
            ..islets_options::default()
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
        assert!(options_in(Some(&islets_options::default()), usize::MAX).is_ok());
    }
}
