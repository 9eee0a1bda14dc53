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

use islets::{Domain, Input, Options, Polylines};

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
}

/// How to triangulate. Input only, owned by the caller. Every field is an integer and is
/// checked: a value out of range gives `ISLETS_INVALID_OPTION`. A zero-initialised struct
/// (or a NULL pointer) means the defaults: nesting domain, islets removed.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct islets_options {
    /// Input: which triangles make up the domain: `ISLETS_DOMAIN_NESTING` (0),
    /// `ISLETS_DOMAIN_CONVEX_HULL` (1) or `ISLETS_DOMAIN_HOLE_SEEDS` (2).
    pub domain: u32,
    /// Input: 1 keeps islet triangles (each with its region id), 0 removes them.
    pub keep_islets: u32,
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
/// `T` must be a plain integer type (or an array of them) for which all-zero bytes are
/// a valid value.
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

/// Converts C options (NULL means the defaults).
pub(crate) fn options_in(opts: Option<&islets_options>) -> Result<Options, Failure> {
    let Some(o) = opts else {
        return Ok(Options::default());
    };
    let domain = match o.domain {
        ISLETS_DOMAIN_NESTING => Domain::Nesting,
        ISLETS_DOMAIN_CONVEX_HULL => Domain::ConvexHull,
        ISLETS_DOMAIN_HOLE_SEEDS => Domain::HoleSeeds,
        other => {
            let mut f = Failure::argument(ISLETS_INVALID_OPTION, c"options->domain", "");
            f.message(format_args!(
                "options->domain: {other} is not 0 (nesting), 1 (convex hull) or 2 (hole seeds)"
            ));
            return Err(f);
        }
    };
    let keep_islets = match o.keep_islets {
        0 => false,
        1 => true,
        other => {
            let mut f = Failure::argument(ISLETS_INVALID_OPTION, c"options->keep_islets", "");
            f.message(format_args!("options->keep_islets: {other} is not 0 or 1"));
            return Err(f);
        }
    };
    // ABI 0 has no option for crossings: it keeps refusing them (no added points).
    Ok(Options {
        domain,
        keep_islets,
        crossings: islets::Crossings::Refuse,
        ..Options::DEFAULT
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
    let opts = options_in(unsafe { struct_in(options, c"options")? })?;
    // SAFETY: the arrays of `c_input` are valid for their lengths (caller contract).
    let borrowed = unsafe { self::input(c_input)? };
    Ok((borrowed, opts))
}

/// An input converted to the core's types, with the byte spans it reads.
pub(crate) struct Borrowed<'a> {
    pub input: Input<'a>,
    pub spans: [Span; 6],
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
    let spans = [
        Span::of(points, c"input->points_xy"),
        Span::of(ring_indices, c"input->ring_indices"),
        Span::of(ring_starts, c"input->ring_starts"),
        Span::of(bl_indices, c"input->breakline_indices"),
        Span::of(bl_starts, c"input->breakline_starts"),
        Span::of(seeds, c"input->hole_seeds_xy"),
    ];
    Ok(Borrowed {
        input: Input {
            points,
            rings: Polylines::new(ring_indices, ring_starts),
            breaklines: Polylines::new(bl_indices, bl_starts),
            hole_seeds: seeds,
            z: &[],
        },
        spans,
    })
}
