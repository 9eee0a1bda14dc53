//! The C ABI through its Rust entry points, with valid pointers built from fuzz data
//! (some NULL with a non-zero length, some misaligned, some overlapping, bad option
//! values, and now and then a `struct_size` other than the header's): no panic, the
//! documented status for each misuse, the desktop and firmware paths agree with each
//! other (triangle for triangle in the same order when both ask for the same arrays with
//! the default search stack, as under ABI 2; as sets otherwise) and with the core (the
//! firmware path with a small room for added points may run out of it:
//! `ISLETS_STEINER_CAPACITY`), and every mesh without added points passes
//! `islets_validate`.
//!
//! Under ABI 2 both paths also ran through `islets_triangulate_refined` and
//! `islets_triangulate_into_refined`; their placement is an option now
//! (`islets_options.placement`), decoded from the byte that chose them, as are the
//! other options new in ABI 3 (`threads` on the desktop path, `regions`, `search_stack`,
//! `crossing_capacity`). The firmware path always runs on one thread (`threads` 1,
//! where it calls no allocator). Every struct with a `struct_size` lies at the start of a
//! zeroed buffer of `ISLETS_STRUCT_SIZE_MAX` bytes more, so that any size the library
//! accepts is readable: a size it must refuse gives `ISLETS_STRUCT_SIZE` naming the
//! field (the summary untouched), any other the answer for the bytes below it.
#![no_main]

use std::ffi::CStr;
use std::mem::size_of;
use std::num::NonZeroUsize;
use std::ptr;

use arbitrary::{Result, Unstructured};
use islets_ffi::islets_status::{self, *};
use islets_ffi::{
    islets_error_detail, islets_input, islets_max_triangles, islets_mesh, islets_mesh_depths,
    islets_mesh_free, islets_mesh_regions, islets_mesh_steiner, islets_mesh_steiner_count,
    islets_mesh_summary, islets_mesh_triangle_count, islets_mesh_triangles, islets_options,
    islets_output, islets_status_str, islets_steiner, islets_summary, islets_triangulate,
    islets_triangulate_into, islets_validate, islets_workspace_size, ISLETS_DEFAULT_STACK,
    ISLETS_INPUT_MIN_SIZE, ISLETS_MAX_POINTS, ISLETS_OPTIONS_MIN_SIZE, ISLETS_OUTPUT_MIN_SIZE,
    ISLETS_PLACEMENT_FARTHEST, ISLETS_PLACEMENT_OFF_CENTER, ISLETS_PLACEMENT_PETAL,
    ISLETS_STRUCT_SIZE_MAX, ISLETS_SUMMARY_MIN_SIZE,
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

/// A `struct_size` as a caller may set it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Size {
    /// `sizeof` as this header declares it (what `islets_*_init` sets).
    Exact,
    /// Another value; the bytes past the struct are 0.
    Value(usize),
    /// A value above the struct's size with a non-zero byte at the offset given (at or
    /// past the struct's end, below the value): a newer header's field, set.
    Tail(usize, usize),
}

impl Size {
    fn value(self, ours: usize) -> usize {
        match self {
            Size::Exact => ours,
            Size::Value(v) | Size::Tail(v, _) => v,
        }
    }

    /// Whether the library takes it, for a struct it reads (`read`: a non-zero byte past
    /// its own struct is refused) or writes.
    fn accepted(self, min: usize, ours: usize, read: bool) -> bool {
        let v = self.value(ours);
        (min..=ISLETS_STRUCT_SIZE_MAX).contains(&v) && !(read && matches!(self, Size::Tail(..)))
    }
}

/// Mostly the header's size; now and then one below the least accepted, one accepted
/// (below the struct's size, where the fields past it default, or above it with zeros),
/// one from a newer header with a field set, or one above `ISLETS_STRUCT_SIZE_MAX`.
fn size(u: &mut Unstructured, min: usize, ours: usize) -> Result<Size> {
    Ok(match u.int_in_range(0u8..=31)? {
        28 => Size::Value(match u.int_in_range(0u8..=3)? {
            0 => 0,
            1 => min - 1,
            _ => u.int_in_range(0..=min - 1)?,
        }),
        29 => Size::Value(match u.int_in_range(0u8..=3)? {
            0 => ISLETS_STRUCT_SIZE_MAX,
            _ => u.int_in_range(min..=ours + 64)?,
        }),
        30 => {
            let value = u.int_in_range(ours + 1..=ISLETS_STRUCT_SIZE_MAX)?;
            Size::Tail(value, u.int_in_range(ours..=value - 1)?)
        }
        31 => Size::Value(match u.int_in_range(0u8..=2)? {
            0 => ISLETS_STRUCT_SIZE_MAX + 1,
            1 => usize::MAX,
            _ => u.arbitrary::<usize>()? | (ISLETS_STRUCT_SIZE_MAX + 1),
        }),
        _ => Size::Exact,
    })
}

/// The `struct_size` of each struct that has one.
#[derive(Clone, Copy, Debug)]
struct Sizes {
    input: Size,
    options: Size,
    output: Size,
    summary: Size,
}

/// A byte the library must not write (summaries) or that marks a newer header's field.
const SENTINEL: u8 = 0xA5;

/// A struct beginning with `struct_size`, followed by `ISLETS_STRUCT_SIZE_MAX` bytes: any
/// `struct_size` the library accepts lies within it.
#[repr(C)]
struct Padded<T> {
    value: T,
    tail: [u8; ISLETS_STRUCT_SIZE_MAX],
}

impl<T: Copy> Padded<T> {
    /// `value` with `struct_size` set as `size` says, the bytes past it 0 but for a
    /// `Size::Tail`'s.
    ///
    /// `T` must be one of the ABI's extensible structs: `repr(C)`, beginning with a
    /// `usize`, without padding, of integers, floats and raw pointers only.
    fn new(value: T, size: Size) -> Box<Self> {
        let mut p = Box::new(Padded {
            value,
            tail: [0; ISLETS_STRUCT_SIZE_MAX],
        });
        let ours = size_of::<T>();
        let bytes = p.bytes_mut();
        bytes[..size_of::<usize>()].copy_from_slice(&size.value(ours).to_ne_bytes());
        if let Size::Tail(_, at) = size {
            bytes[at] = SENTINEL;
        }
        p
    }

    /// Every byte after `struct_size` (`size`) the sentinel: for a struct the library
    /// writes.
    fn sentinel(value: T, size: Size) -> Box<Self> {
        let mut p = Padded::new(value, size);
        p.bytes_mut()[size_of::<usize>()..].fill(SENTINEL);
        p
    }

    fn ptr(&self) -> *const T {
        (self as *const Self).cast()
    }

    fn mut_ptr(&mut self) -> *mut T {
        (self as *mut Self).cast()
    }

    fn bytes(&self) -> &[u8] {
        // SAFETY: `Padded<T>` has no padding (`T` has none and its size is a multiple
        // of 8, as is the tail's), so all its bytes are initialised.
        unsafe { std::slice::from_raw_parts(self.ptr().cast::<u8>(), size_of::<Self>()) }
    }

    fn bytes_mut(&mut self) -> &mut [u8] {
        // SAFETY: as in `bytes`; every byte pattern is a valid `T` (plain data).
        unsafe { std::slice::from_raw_parts_mut(self.mut_ptr().cast::<u8>(), size_of::<Self>()) }
    }

    /// The struct as the library reads it with `struct_size` `size`: the bytes below
    /// it, the fields past it zero (their defaults).
    fn seen(&self, size: Size) -> T {
        let ours = size_of::<T>();
        // SAFETY: `T` is plain data (see `new`): all-zero bytes are a valid value.
        let mut v: T = unsafe { std::mem::zeroed() };
        let n = size.value(ours).min(ours);
        // SAFETY: `n` bytes lie within both `self` and `v`, which are distinct, and every
        // byte pattern is a valid `T`.
        unsafe { ptr::copy_nonoverlapping(self.ptr().cast::<u8>(), (&mut v as *mut T).cast(), n) };
        v
    }
}

/// The bytes of a plain-data value.
fn raw<T>(v: &T) -> &[u8] {
    // SAFETY: used on `islets_summary`, `repr(C)` without padding: every byte initialised.
    unsafe { std::slice::from_raw_parts((v as *const T).cast::<u8>(), size_of::<T>()) }
}

/// Checks a summary the library wrote into `buf` with `struct_size` `size`: `want`'s
/// fields below the size, zeros past the library's struct, the sentinel elsewhere, the
/// size as it was.
fn check_written(buf: &Padded<islets_summary>, size: Size, want: &islets_summary, what: &str) {
    let ours = size_of::<islets_summary>();
    let v = size.value(ours);
    let want = raw(want);
    let head = size.value(ours).to_ne_bytes();
    for (i, &b) in buf.bytes().iter().enumerate() {
        let expected = if i < head.len() {
            head[i]
        } else if i < v.min(ours) {
            want[i]
        } else if i >= ours && i < v {
            0
        } else {
            SENTINEL
        };
        assert_eq!(
            b, expected,
            "{what}: byte {i} of a summary of struct_size {v}\nwritten: {:?}\nwanted: {want:?}",
            buf.value
        );
    }
}

/// Checks that the library left a summary alone.
fn check_untouched(buf: &Padded<islets_summary>, size: Size, what: &str) {
    let head = size.value(size_of::<islets_summary>()).to_ne_bytes();
    let bytes = buf.bytes();
    assert_eq!(bytes[..head.len()], head, "{what}: struct_size written");
    if let Some(i) = bytes[head.len()..].iter().position(|&b| b != SENTINEL) {
        panic!("{what}: byte {} of the summary written", head.len() + i);
    }
}

struct Ffi {
    xy: Vec<f64>,
    rings: (Vec<u32>, Vec<u32>),
    breaklines: (Vec<u32>, Vec<u32>),
    seeds: Vec<f64>,
    /// Heights, one per point, or empty (NULL).
    z: Vec<f64>,
    /// The options as decoded (`threads` for the desktop path).
    options: islets_options,
    null_options: bool,
    misuse: Misuse,
    sizes: Sizes,
    /// The firmware path writes regions and depths also when the desktop path has none
    /// (delete mode without `regions`).
    fw_regions: bool,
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
    let null_options = u.int_in_range(0u8..=15)? == 0;
    // Under ABI 2 this byte chose the entry points: the plain ones (0), or the
    // `_refined` ones with a NULL (1) or zeroed (2) `islets_refinement`, whose placement
    // is now an option. Refinement is off here, so each gives the same mesh.
    let placement = match u.int_in_range(0u8..=2)? {
        0 => ISLETS_PLACEMENT_FARTHEST,
        1 => ISLETS_PLACEMENT_OFF_CENTER,
        _ => ISLETS_PLACEMENT_PETAL,
    };
    let mut options = islets_options {
        domain,
        keep_islets,
        fill,
        crossings,
        steiner_capacity,
        placement,
        // Quality refinement off: this target fuzzes the arguments and the topology.
        ..islets_options::default()
    };
    // What ABI 3 added, after everything older so that older inputs decode as before
    // (0 where the data ran out: one thread, as `islets_triangulate` under ABI 2, each
    // new option's default, the header's struct sizes).
    options.threads = match u.int_in_range(0u8..=7)? {
        5 => 0,
        6 => 2,
        7 => u.arbitrary()?,
        _ => 1,
    };
    options.regions = match u.int_in_range(0u8..=15)? {
        12..=14 => 1,
        15 => u.arbitrary()?,
        _ => 0,
    };
    options.search_stack = match u.int_in_range(0u8..=15)? {
        12 | 13 => u.int_in_range(1..=16)?,
        14 => ISLETS_DEFAULT_STACK,
        15 => u.arbitrary()?,
        _ => 0,
    };
    options.crossing_capacity = match u.int_in_range(0u8..=7)? {
        7 => usize::from(u.int_in_range(1u8..=8)?),
        _ => 0,
    };
    // Now and then a refinement field out of range, or one that leaves it off (a valid
    // criterion would turn refinement on).
    match u.int_in_range(0u8..=15)? {
        11 => options.max_steiner = u.arbitrary()?,
        12 => options.placement = u.arbitrary()?,
        13 => {
            let bad = [
                -0.0,
                -1.0,
                60.0,
                1e300,
                f64::NAN,
                f64::INFINITY,
                -f64::INFINITY,
            ];
            options.min_angle = bad[u.choose_index(bad.len())?];
        }
        14 => {
            let bad = [-0.0, f64::INFINITY, -1.0, -1e-300, f64::NAN, -f64::INFINITY];
            options.max_area = bad[u.choose_index(bad.len())?];
        }
        15 => options.no_split_segments = u.arbitrary()?,
        _ => {}
    }
    let sizes = Sizes {
        input: size(u, ISLETS_INPUT_MIN_SIZE, size_of::<islets_input>())?,
        options: size(u, ISLETS_OPTIONS_MIN_SIZE, size_of::<islets_options>())?,
        output: size(u, ISLETS_OUTPUT_MIN_SIZE, size_of::<islets_output>())?,
        summary: size(u, ISLETS_SUMMARY_MIN_SIZE, size_of::<islets_summary>())?,
    };
    Ok(Ffi {
        xy: flat(&case.points),
        rings: case.rings,
        breaklines: case.breaklines,
        seeds: flat(&case.seeds),
        z,
        options,
        null_options,
        misuse,
        sizes,
        fw_regions: u.arbitrary()?,
    })
}

/// The option fields the library must refuse (`ISLETS_INVALID_OPTION`), by name.
fn bad_fields(o: &islets_options, n: usize) -> Vec<&'static str> {
    let angle_ok = o.min_angle == 0.0 || (o.min_angle > 0.0 && o.min_angle < 60.0);
    let area_ok = o.max_area == 0.0 || o.max_area == f64::INFINITY || o.max_area > 0.0;
    let room = ISLETS_MAX_POINTS.saturating_sub(n);
    [
        (o.domain > 2, "options->domain"),
        (o.keep_islets > 1, "options->keep_islets"),
        (o.fill > 1, "options->fill"),
        (o.crossings > 1, "options->crossings"),
        (!angle_ok, "options->min_angle"),
        (!area_ok, "options->max_area"),
        (o.placement > 2, "options->placement"),
        (o.no_split_segments > 1, "options->no_split_segments"),
        (o.steiner_capacity > room, "options->steiner_capacity"),
        (o.regions > 1, "options->regions"),
        (
            o.search_stack > ISLETS_DEFAULT_STACK,
            "options->search_stack",
        ),
    ]
    .into_iter()
    .filter_map(|(bad, name)| bad.then_some(name))
    .collect()
}

/// What a call must refuse before any work: the status, and the arguments the detail
/// may name.
type Refusal = (islets_status, Vec<&'static str>);

fn expect_refusal(s: islets_status, detail: &islets_error_detail, r: &Refusal, what: &str) {
    assert_eq!(s, r.0, "{what}: refused for {:?}", r.1);
    assert_eq!(detail.status, s as u32, "{what}: detail.status");
    assert!(!detail.argument.is_null(), "{what}: no argument named");
    // SAFETY: a non-NULL `argument` is a static NUL-terminated name.
    let arg = unsafe { CStr::from_ptr(detail.argument) }.to_str().unwrap();
    assert!(
        r.1.contains(&arg),
        "{what}: {arg} named, not one of {:?}",
        r.1
    );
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
    assert_ne!(s, ISLETS_INTERNAL, "{what}: a broken internal invariant");
    assert_ne!(s, ISLETS_UNKNOWN_ERROR, "{what}: unknown error");
    let text = islets_status_str(s as u32);
    assert!(!text.is_null(), "{what}: no status string");
}

/// Triangles with their region and depth, in an order-free form.
fn tagged(t: &[[u32; 3]], r: &[u32], d: &[u32]) -> Vec<([u32; 3], u32, u32)> {
    let mut v: Vec<_> = t
        .iter()
        .zip(r.iter().zip(d))
        .map(|(&t, (&r, &d))| (islets_fuzz::normalise(t), r, d))
        .collect();
    v.sort_unstable();
    v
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
    let input = Padded::new(
        islets_input {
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
            ..islets_input::default()
        },
        f.sizes.input,
    );
    let options_size = if f.null_options {
        Size::Exact
    } else {
        f.sizes.options
    };
    let options = Padded::new(f.options, options_size);
    let opts: *const islets_options = if f.null_options {
        ptr::null()
    } else {
        options.ptr()
    };
    // The firmware path on one thread, where it calls no allocator: with NULL options
    // for the desktop path, the defaults but for that.
    let fw_options = Padded::new(
        islets_options {
            threads: 1,
            ..if f.null_options {
                islets_options::default()
            } else {
                f.options
            }
        },
        options_size,
    );

    // What the library sees, and what it must refuse before any work.
    let input_ok = f
        .sizes
        .input
        .accepted(ISLETS_INPUT_MIN_SIZE, size_of::<islets_input>(), true);
    let options_ok =
        options_size.accepted(ISLETS_OPTIONS_MIN_SIZE, size_of::<islets_options>(), true);
    let seen = if f.null_options {
        islets_options::default()
    } else {
        options.seen(options_size)
    };
    let bad = bad_fields(&seen, n);
    let misused_points = n > 0 && matches!(f.misuse, Misuse::NullPoints | Misuse::MisalignedPoints);
    let refusal: Option<Refusal> = if !input_ok {
        Some((ISLETS_STRUCT_SIZE, vec!["input->struct_size"]))
    } else if !options_ok {
        Some((ISLETS_STRUCT_SIZE, vec!["options->struct_size"]))
    } else if !bad.is_empty() {
        // Options are checked before the input's arrays.
        Some((ISLETS_INVALID_OPTION, bad))
    } else if misused_points {
        let s = if f.misuse == Misuse::NullPoints {
            ISLETS_NULL_ARGUMENT
        } else {
            ISLETS_MISALIGNED
        };
        Some((s, vec!["input->points_xy"]))
    } else {
        None
    };
    let args_ok = refusal.is_none();
    let with_regions = seen.keep_islets == 1 || seen.regions == 1;
    // The islet search stack of ABI 2, the only one it had.
    let default_stack = seen.search_stack == 0 || seen.search_stack == ISLETS_DEFAULT_STACK;

    // The desktop path.
    let mut mesh: *mut islets_mesh = ptr::null_mut();
    let mut detail = empty_detail();
    // SAFETY: every array of `input` is valid for its length (or NULL / misaligned with
    // a length the ABI must refuse), `input` and `opts` (NULL or not) readable for any
    // struct_size the library accepts, the out-pointers valid.
    let desktop = unsafe { islets_triangulate(input.ptr(), opts, &mut mesh, &mut detail) };
    status_ok(desktop, "islets_triangulate");
    if let Some(r) = &refusal {
        expect_refusal(desktop, &detail, r, "islets_triangulate");
    }
    if desktop != ISLETS_OK {
        assert_eq!(detail.status, desktop as u32, "detail.status");
        assert!(mesh.is_null(), "*out_mesh written on failure");
    }
    // The core's answer for the same input (points as given) and options (on one
    // thread: the same triangles for any number).
    let core_pts: Vec<[f64; 2]> = f.xy.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let core_seeds: Vec<[f64; 2]> = f.seeds.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let core_input = islets::Input {
        points: &core_pts,
        rings: islets::Polylines::new(&f.rings.0, &f.rings.1),
        breaklines: islets::Polylines::new(&f.breaklines.0, &f.breaklines.1),
        hole_seeds: &core_seeds,
        z: &f.z,
    };
    let core_options = islets::Options {
        domain: match seen.domain {
            0 => islets::Domain::Nesting,
            1 => islets::Domain::ConvexHull,
            _ => islets::Domain::HoleSeeds,
        },
        keep_islets: seen.keep_islets == 1,
        fill: if seen.fill == 1 {
            islets::Fill::Winding
        } else {
            islets::Fill::EvenOdd
        },
        crossings: if seen.crossings == 1 {
            islets::Crossings::Refuse
        } else {
            islets::Crossings::Resolve
        },
        regions: seen.regions == 1,
        steiner_capacity: seen.steiner_capacity,
        crossing_capacity: None,
        quality: islets::Quality {
            max_steiner: match seen.max_steiner {
                0 | usize::MAX => None,
                most => Some(most),
            },
            split_segments: seen.no_split_segments == 0,
            placement: match seen.placement {
                ISLETS_PLACEMENT_FARTHEST => islets::Placement::Farthest,
                ISLETS_PLACEMENT_OFF_CENTER => islets::Placement::OffCenter,
                _ => islets::Placement::Petal,
            },
            ..islets::Quality::OFF
        },
        threads: Some(NonZeroUsize::MIN),
        search_stack: NonZeroUsize::new(match seen.search_stack {
            0 => ISLETS_DEFAULT_STACK as usize,
            s => s as usize,
        })
        .unwrap(),
        observer: None,
    };
    let core = args_ok.then(|| islets::triangulate(&core_input, &core_options));
    if let Some(core) = &core {
        assert_eq!(
            desktop == ISLETS_OK,
            core.is_ok(),
            "desktop {desktop:?}, core {core:?}"
        );
    }
    let mut desktop_tris: Vec<[u32; 3]> = Vec::new();
    let mut desktop_regions: Vec<u32> = Vec::new();
    let mut desktop_depths: Vec<u32> = Vec::new();
    let mut desktop_steiner: Vec<islets_steiner> = Vec::new();
    let mut desktop_summary = None;
    if desktop == ISLETS_OK {
        // SAFETY: `mesh` is a live mesh from `islets_triangulate`.
        let count = unsafe { islets_mesh_triangle_count(mesh) };
        // SAFETY: as above; the accessors return arrays of `count` (x3) entries or NULL
        // when the count is 0 (regions and depths also without them asked for).
        let (tris, regions, depths) = unsafe {
            (
                islets_mesh_triangles(mesh),
                islets_mesh_regions(mesh),
                islets_mesh_depths(mesh),
            )
        };
        if count > 0 {
            assert!(!tris.is_null(), "no triangles");
            assert_eq!(!regions.is_null(), with_regions, "regions given or not");
            assert_eq!(!depths.is_null(), with_regions, "depths given or not");
            // SAFETY: the mesh owns `3 * count` vertex indices at `tris`.
            let flat = unsafe { std::slice::from_raw_parts(tris, 3 * count) };
            desktop_tris = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
            if with_regions {
                // SAFETY: the mesh owns `count` regions and depths at these.
                unsafe {
                    desktop_regions = std::slice::from_raw_parts(regions, count).to_vec();
                    desktop_depths = std::slice::from_raw_parts(depths, count).to_vec();
                }
            }
        } else {
            assert!(
                tris.is_null() && regions.is_null() && depths.is_null(),
                "arrays of an empty mesh"
            );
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
        assert_eq!(summary.struct_size, size_of::<islets_summary>());
        assert_eq!(summary.triangles, count);
        assert_eq!(summary.steiner, added);
        // Several threads only for two strips of points.
        if n < 2 * islets::MIN_STRIP_POINTS {
            assert_eq!(summary.threads, 1, "threads of a small input");
        }
        // The same counts into a summary of the decoded struct_size.
        let mut sized = Padded::sentinel(islets_summary::default(), f.sizes.summary);
        // SAFETY: `mesh` is live; `sized` is readable and writable for any struct_size
        // the library accepts.
        let s = unsafe { islets_mesh_summary(mesh, sized.mut_ptr()) };
        status_ok(s, "islets_mesh_summary");
        let ours = size_of::<islets_summary>();
        if f.sizes
            .summary
            .accepted(ISLETS_SUMMARY_MIN_SIZE, ours, false)
        {
            assert_eq!(s, ISLETS_OK, "summary of struct_size {:?}", f.sizes.summary);
            check_written(&sized, f.sizes.summary, &summary, "islets_mesh_summary");
        } else {
            assert_eq!(
                s, ISLETS_STRUCT_SIZE,
                "summary of struct_size {:?}",
                f.sizes.summary
            );
            check_untouched(&sized, f.sizes.summary, "islets_mesh_summary refused");
        }
        assert!(
            desktop_tris
                .iter()
                .flatten()
                .all(|&v| (v as usize) < n + added),
            "a triangle refers to a vertex that does not exist"
        );
        if let Some(Ok(m)) = &core {
            // Same triangles; the order may differ (the core packs them in delete mode).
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
            if with_regions {
                assert_eq!(
                    tagged(&m.triangles, &m.regions, &m.depths),
                    tagged(&desktop_tris, &desktop_regions, &desktop_depths),
                    "desktop regions and depths differ from core"
                );
            }
        }
        // The checker knows only the input points, and (on main today) neither the
        // constraint pieces merged where segments overlap nor the winding rule (which may
        // drop a ring's edges with the faces on both sides): it checks the meshes that
        // even-odd fill with crossings refused would also give.
        let even_odd = seen.fill == 0;
        if even_odd && added == 0 && summary.overlaps == 0 && summary.crossings == 0 {
            let mut vd = empty_detail();
            // SAFETY: `input` and `opts` as above; `desktop_tris` holds `count` triangles.
            let v = unsafe {
                islets_validate(
                    input.ptr(),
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
        desktop_summary = Some(summary);
        // SAFETY: `mesh` is live and freed once.
        unsafe { islets_mesh_free(mesh) };
    }
    // SAFETY: freeing NULL is a no-op.
    unsafe { islets_mesh_free(ptr::null_mut()) };

    // The firmware path, with room for `steiner_capacity` added points, of which
    // `crossing_capacity` (0: all) for crossings.
    let room = seen.steiner_capacity;
    let crossing_room = match seen.crossing_capacity {
        0 => room,
        c => c.min(room),
    };
    let mut ws_bytes = 0usize;
    let mut wd = empty_detail();
    // SAFETY: `input` and `opts` as above, `ws_bytes` and `wd` writable.
    let s = unsafe { islets_workspace_size(input.ptr(), opts, &mut ws_bytes, &mut wd) };
    status_ok(s, "islets_workspace_size");
    if let Some(r) = &refusal {
        expect_refusal(s, &wd, r, "islets_workspace_size");
    }
    if s != ISLETS_OK {
        // Only a misused argument or option fails here, and the desktop path saw it too.
        assert_eq!(s, desktop, "workspace size and desktop statuses differ");
        return;
    }
    // The same size for every thread count.
    let mut fw_bytes = 0usize;
    // SAFETY: as above.
    let s = unsafe { islets_workspace_size(input.ptr(), fw_options.ptr(), &mut fw_bytes, &mut wd) };
    assert_eq!(
        (s, fw_bytes),
        (ISLETS_OK, ws_bytes),
        "workspace size on one thread"
    );
    let mut cap = 0usize;
    // SAFETY: `cap` is writable.
    let s = unsafe { islets_max_triangles(n + room, &mut cap) };
    assert_eq!(s, ISLETS_OK);
    let output_ok =
        f.sizes
            .output
            .accepted(ISLETS_OUTPUT_MIN_SIZE, size_of::<islets_output>(), true);
    let summary_ok =
        f.sizes
            .summary
            .accepted(ISLETS_SUMMARY_MIN_SIZE, size_of::<islets_summary>(), false);
    // Regions and depths as the desktop path has them, or also in delete mode.
    let fw_regions = with_regions || f.fw_regions;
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
        let output = Padded::new(
            islets_output {
                struct_size: 0,
                triangles: tri_ptr,
                triangles_cap: tri_cap,
                regions: if fw_regions {
                    regions.as_mut_ptr()
                } else {
                    ptr::null_mut()
                },
                regions_cap: if fw_regions { cap } else { 0 },
                depths: if fw_regions {
                    depths.as_mut_ptr()
                } else {
                    ptr::null_mut()
                },
                depths_cap: if fw_regions { cap } else { 0 },
                steiner: added.as_mut_ptr(),
                steiner_cap: room,
            },
            f.sizes.output,
        );
        let mut summary = Padded::sentinel(islets_summary::default(), f.sizes.summary);
        let mut detail = empty_detail();
        // SAFETY: the workspace is valid for `4 * words` bytes, each output array for its
        // capacity (the overlapping one lies inside the workspace, which the ABI must
        // refuse before writing), the input as above, `output` and `summary` readable
        // (and writable) for any struct_size the library accepts, `detail` writable.
        let fw = unsafe {
            islets_triangulate_into(
                input.ptr(),
                fw_options.ptr(),
                ws.as_mut_ptr().cast(),
                words * 4,
                output.ptr(),
                summary.mut_ptr(),
                &mut detail,
            )
        };
        status_ok(fw, "islets_triangulate_into");
        let fw_refusal = refusal.clone().or_else(|| {
            if !output_ok {
                Some((ISLETS_STRUCT_SIZE, vec!["output->struct_size"]))
            } else if !summary_ok {
                Some((ISLETS_STRUCT_SIZE, vec!["out_summary->struct_size"]))
            } else if overlap {
                Some((ISLETS_BAD_ARGUMENT, vec!["workspace", "output->triangles"]))
            } else {
                None
            }
        });
        if fw != ISLETS_OK {
            assert_eq!(detail.status, fw as u32, "firmware detail.status");
            check_untouched(&summary, f.sizes.summary, "islets_triangulate_into failed");
        }
        if let Some(r) = &fw_refusal {
            expect_refusal(fw, &detail, r, "islets_triangulate_into");
            continue;
        }
        if short == 0 && fw == ISLETS_STEINER_CAPACITY {
            // The desktop path makes room as it needs; the firmware path had `room`
            // (`crossing_room` for crossings) and stopped at the first point that did not
            // fit. With more room the run goes on, to the end or to an input error found
            // later in the embedding.
            assert!(
                desktop == ISLETS_OK || (200..300).contains(&(desktop as u32)),
                "out of added points, but the desktop path failed with {desktop:?}"
            );
            assert!(
                detail.needed > crossing_room && detail.got == crossing_room,
                "steiner capacity detail: needed {}, got {} of {crossing_room}",
                detail.needed,
                detail.got
            );
            assert!(
                desktop != ISLETS_OK || desktop_steiner.len() > crossing_room,
                "out of room the desktop path did not need"
            );
        } else if short == 0 {
            assert_eq!(fw, desktop, "firmware and desktop statuses differ");
            if fw == ISLETS_OK {
                // The desktop path's counts, but for the workspace (sized here as asked)
                // and the threads (one).
                let want = islets_summary {
                    workspace_bytes: words * 4,
                    threads: 1,
                    ..desktop_summary.expect("the desktop path succeeded")
                };
                check_written(&summary, f.sizes.summary, &want, "islets_triangulate_into");
                let t = summary.value.triangles;
                tris.truncate(t);
                if fw_regions && !with_regions {
                    // Delete mode: land only.
                    assert!(
                        regions[..t].iter().all(|&r| r == 0),
                        "an islet region in delete mode"
                    );
                }
                if default_stack && fw_regions == with_regions {
                    // The same arrays asked for, as under ABI 2 (where both paths always
                    // asked for regions): the same triangles in the same order.
                    assert_eq!(tris, desktop_tris, "firmware and desktop triangles differ");
                    if with_regions {
                        assert_eq!(regions[..t], desktop_regions, "regions differ");
                        assert_eq!(depths[..t], desktop_depths, "depths differ");
                    }
                } else if with_regions {
                    // A smaller islet search stack rescans its spill set, in an order
                    // the workspace's layout (the room for added points) may change: the
                    // same triangles, regions and depths, perhaps in another order.
                    assert_eq!(
                        tagged(&tris, &regions[..t], &depths[..t]),
                        tagged(&desktop_tris, &desktop_regions, &desktop_depths),
                        "firmware and desktop triangles, regions or depths differ"
                    );
                } else {
                    // So may a smaller stack, and regions written where the desktop path
                    // wrote none.
                    assert_eq!(
                        islets_fuzz::sorted(tris.iter().copied()),
                        islets_fuzz::sorted(desktop_tris.iter().copied()),
                        "firmware and desktop triangles differ"
                    );
                }
                added.truncate(summary.value.steiner);
                let bits = |s: &[islets_steiner]| -> Vec<([u64; 3], [u32; 2])> {
                    s.iter()
                        .map(|p| {
                            let xyz = [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
                            (xyz, [p.segment0, p.segment1])
                        })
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
