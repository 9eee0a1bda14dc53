//! `islets._native`: the Rust half of the `islets` Python package.
//!
//! The Python half (`python/islets/__init__.py`) turns array-likes, index sequences and
//! shapely geometries into the exact arrays this module takes: C-contiguous `float64`
//! points `(n, 2)` and `uint32` index and start arrays. Here they are borrowed in place
//! (no copy), the triangulation runs with the GIL released, and its output vectors
//! become numpy arrays without a copy either.
//!
//! Nothing from Rust reaches Python as a crash: every core call runs under
//! `catch_unwind`, allocations of input-sized buffers are fallible, and every error
//! becomes an `islets.IsletsError` carrying the C status name and the item at fault.
#![deny(clippy::undocumented_unsafe_blocks)]

mod status;
mod write;

use std::alloc::{alloc_zeroed, Layout};
use std::num::NonZeroUsize;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::str::FromStr;

use islets::sizing::{self, MAX_POINTS};
use islets::{
    Crossings, Domain, Error, Fill, Input, Options, Output, ParseError, Placement, Polyline,
    Polylines, Segment, Steiner, Summary,
};
use islets_cli::run::{Timings, Tin, Watch};
use islets_cli::tools::{self, Sample};
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// A failure on its way to Python: message, status name and the items at fault.
struct Failure {
    message: String,
    status: &'static str,
    detail: Vec<(&'static str, Item)>,
}

/// A value in `IsletsError.detail`.
enum Item {
    Int(u64),
    Float(f64),
    Bool(bool),
    Text(String),
    Segment(Segment),
}

impl Failure {
    fn new(status: &'static str, message: impl Into<String>) -> Self {
        Failure {
            message: message.into(),
            status,
            detail: Vec::new(),
        }
    }

    fn with(mut self, key: &'static str, value: Item) -> Self {
        self.detail.push((key, value));
        self
    }

    /// The failure of a core error: its `Display` text, its C status name, and the
    /// fields that name the item at fault.
    fn from_error(e: &Error) -> Self {
        use Item::*;
        let f = Failure::new(status::name(e), e.to_string());
        let n = |x: u32| Int(u64::from(x));
        let z = |x: usize| Int(x as u64);
        let polyline = |f: Failure, p: Polyline| match p {
            Polyline::Ring(k) => f.with("ring", n(k)),
            Polyline::Breakline(k) => f.with("breakline", n(k)),
        };
        match *e {
            Error::TooManyPoints { count, max } => f.with("count", z(count)).with("max", z(max)),
            Error::TooFewPoints { distinct } => f.with("distinct", z(distinct)),
            Error::NonFiniteCoordinate { point } => f.with("point", n(point)),
            Error::CoordinateOutOfRange { point, value } => {
                f.with("point", n(point)).with("value", Float(value))
            }
            Error::BadHoleSeed { seed } => f.with("seed", n(seed)),
            Error::BadPolylineStarts {
                breaklines,
                position,
            } => f
                .with("breaklines", Bool(breaklines))
                .with("position", n(position)),
            Error::PointIndexOutOfRange {
                polyline: p,
                position,
                index,
            } => polyline(f, p)
                .with("position", n(position))
                .with("index", n(index)),
            Error::RingTooShort { ring, distinct } => {
                f.with("ring", n(ring)).with("distinct", n(distinct))
            }
            Error::BreaklineTooShort { breakline } => f.with("breakline", n(breakline)),
            Error::RingDegenerate { ring } => f.with("ring", n(ring)),
            Error::RingSelfTouching { ring, point } => {
                f.with("ring", n(ring)).with("point", n(point))
            }
            Error::ConstraintsCross { first, second }
            | Error::ConstraintsOverlap { first, second } => f
                .with("first", Segment(first))
                .with("second", Segment(second)),
            Error::RingsCross {
                first,
                second,
                point,
            } => f
                .with("first", n(first))
                .with("second", n(second))
                .with("point", n(point)),
            Error::WorkspaceTooSmall { needed, got } | Error::OutputTooSmall { needed, got } => {
                f.with("needed", z(needed)).with("got", z(got))
            }
            Error::Capacity { what } => f.with("what", Text(what.to_string())),
            Error::SteinerCapacity {
                capacity,
                needed_at_least,
            } => f
                .with("capacity", z(capacity))
                .with("needed_at_least", z(needed_at_least)),
            // As the C ABI's detail: the argument at fault, here the Python one
            // (`quality` sets `quality.min_angle`), and the value it held.
            Error::InvalidOption { option, value } => f
                .with("option", Text(status::python_option(option).into()))
                .with("value", Float(value)),
            _ => f,
        }
    }

    fn out_of_memory(bytes: usize) -> Self {
        Failure::new(
            status::OUT_OF_MEMORY,
            format!("could not allocate {bytes} bytes"),
        )
        .with("needed", Item::Int(bytes as u64))
    }

    /// The `islets.IsletsError` for this failure.
    fn into_py(self, py: Python<'_>) -> PyErr {
        let build = || -> PyResult<PyErr> {
            let detail = PyDict::new(py);
            for (key, value) in self.detail {
                match value {
                    Item::Int(v) => detail.set_item(key, v)?,
                    Item::Float(v) => detail.set_item(key, v)?,
                    Item::Bool(v) => detail.set_item(key, v)?,
                    Item::Text(v) => detail.set_item(key, v)?,
                    Item::Segment(s) => {
                        let d = PyDict::new(py);
                        match s.polyline {
                            Polyline::Ring(k) => d.set_item("ring", k)?,
                            Polyline::Breakline(k) => d.set_item("breakline", k)?,
                        }
                        d.set_item("edge", s.edge)?;
                        detail.set_item(key, d)?
                    }
                }
            }
            let class = py.import("islets._error")?.getattr("IsletsError")?;
            let err = class.call1((self.message, self.status, detail))?;
            Ok(PyErr::from_value(err))
        };
        build().unwrap_or_else(|e| e)
    }
}

/// The payload of a caught panic, for the message.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    let what = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".to_string());
    format!("internal error, a panic was caught (please report it): {what}")
}

/// Runs `body` without the GIL; a panic inside becomes an `ISLETS_PANIC` failure.
fn detached<T: Send>(
    py: Python<'_>,
    body: impl FnOnce() -> Result<T, Failure> + Send,
) -> PyResult<T> {
    py.detach(|| {
        catch_unwind(AssertUnwindSafe(body))
            .unwrap_or_else(|p| Err(Failure::new(status::PANIC, panic_text(&*p))))
    })
    .map_err(|f| f.into_py(py))
}

/// Element types whose all-zero bit pattern is a valid value.
trait Zeroable: Copy {}
impl Zeroable for u32 {}
impl Zeroable for [u32; 3] {}
// Two f64 and two u32 (`#[repr(C)]`): all zeros is the point (0, 0) at height 0.
impl Zeroable for Steiner {}

/// A zeroed `Vec` of `len` elements from the allocator's zeroed pages (as fast as
/// `vec![0; len]`), or `None` when the memory is not there: a huge input is an
/// `ISLETS_OUT_OF_MEMORY` error, never an abort of the interpreter.
fn zeroed<T: Zeroable>(len: usize) -> Result<Vec<T>, Failure> {
    let bytes = len.saturating_mul(size_of::<T>());
    if len == 0 {
        return Ok(Vec::new());
    }
    let layout = Layout::array::<T>(len).map_err(|_| Failure::out_of_memory(bytes))?;
    // SAFETY: `layout` has a non-zero size (`len > 0` and `T` is not zero-sized).
    let ptr = unsafe { alloc_zeroed(layout) }.cast::<T>();
    if ptr.is_null() {
        return Err(Failure::out_of_memory(bytes));
    }
    // SAFETY: `ptr` comes from the global allocator with the layout of `len` values of
    // `T` (so capacity `len` is exact), and all `len` of them are initialised: the
    // memory is zeroed and zero is a valid `T` (`Zeroable`).
    Ok(unsafe { Vec::from_raw_parts(ptr, len, len) })
}

/// A borrowed C-contiguous array as a slice, or a `BAD_ARGUMENT` failure naming it.
fn contiguous<'a, T: numpy::Element>(
    a: &'a PyReadonlyArray1<'_, T>,
    name: &str,
) -> Result<&'a [T], Failure> {
    in_place(a.as_untyped(), name)?;
    a.as_slice().map_err(|_| {
        Failure::new(
            status::BAD_ARGUMENT,
            format!("{name} must be a C-contiguous array"),
        )
    })
}

/// Checks that an array can be read in place as a slice: C-contiguous (row-major) and
/// aligned to its element. Either failure is a `BAD_ARGUMENT` naming that cause (the
/// package's Python layer copies such arrays before they get here).
fn in_place(a: &Bound<'_, PyUntypedArray>, name: &str) -> Result<(), Failure> {
    let bad = |msg: String| Failure::new(status::BAD_ARGUMENT, format!("{name} {msg}"));
    if !a.is_c_contiguous() {
        let layout = if a.is_fortran_contiguous() {
            "Fortran-ordered (column-major)"
        } else {
            "strided"
        };
        return Err(bad(format!(
            "must be C-contiguous (row-major), got a {layout} array; \
             numpy.ascontiguousarray(a) copies it"
        )));
    }
    if !a.is_aligned() {
        return Err(bad(
            "is not aligned to its element size (numpy.frombuffer at an odd offset makes \
             such an array); numpy.require(a, requirements=\"CA\") copies it"
                .into(),
        ));
    }
    Ok(())
}

/// `(n, 2)` C-contiguous `float64` as `&[[f64; 2]]`, in place.
fn xy<'a>(a: &'a PyReadonlyArray2<'_, f64>, name: &str) -> Result<&'a [[f64; 2]], Failure> {
    let bad = || {
        Failure::new(
            status::BAD_ARGUMENT,
            format!(
                "{name} must be a float64 array of shape (n, 2), got shape {:?}",
                a.shape()
            ),
        )
    };
    if a.shape()[1] != 2 {
        return Err(bad());
    }
    in_place(a.as_untyped(), name)?;
    let flat = a.as_slice().map_err(|_| bad())?;
    let (pairs, rest) = flat.as_chunks::<2>();
    if !rest.is_empty() {
        return Err(bad());
    }
    Ok(pairs)
}

/// `value` read by the core's `FromStr` as the `option` argument; a name it does not know
/// is an `INVALID_OPTION` failure with the core's message (`ParseError`).
fn parse<T: FromStr<Err = ParseError>>(value: &str, option: &str) -> Result<T, Failure> {
    value.parse().map_err(|e: ParseError| {
        Failure::new(status::INVALID_OPTION, e.to_string())
            .with("option", Item::Text(option.into()))
    })
}

/// A named option's value in the core's spelling (`Display`): `"hole_seeds"` as
/// `"hole-seeds"`.
fn canonical<T: FromStr<Err = ParseError> + std::fmt::Display>(
    value: &str,
    option: &str,
) -> Result<String, Failure> {
    Ok(parse::<T>(value, option)?.to_string())
}

/// What one triangulation gives back, before it becomes numpy arrays.
struct Result3 {
    triangles: Vec<[u32; 3]>,
    regions: Vec<u32>,
    depths: Vec<u32>,
    steiner: Vec<Steiner>,
    summary: Summary,
    timings: Timings,
}

/// The same work as `islets::triangulate` with `options.regions` (what the CLI runs),
/// timed by the CLI's own phase watch, with fallible allocation of the workspace and the
/// outputs. The room for added points is the core's (`sizing::with_room`: a run that runs
/// out is repeated with more).
fn run(input: &Input<'_>, options: &Options<'_>) -> Result<Result3, Failure> {
    let n = input.points.len();
    if n > MAX_POINTS {
        let e = Error::TooManyPoints {
            count: n,
            max: MAX_POINTS,
        };
        return Err(Failure::from_error(&e));
    }
    // A core error ends the loop or asks for more room; any other failure ends it as a
    // result of its own.
    match sizing::with_room(input, options, |sized| run_once(input, sized)) {
        Ok(r) => r,
        Err(e) => Err(Failure::from_error(&e)),
    }
}

/// One run with the room for added points of `options`, watched from its start: the
/// core's error, or the result (a failure to allocate among them).
fn run_once(input: &Input<'_>, options: &Options<'_>) -> Result<Result<Result3, Failure>, Error> {
    let words = sizing::workspace_words(input, options)?;
    let watch = Watch::new(false);
    let options = Options {
        observer: Some(&watch),
        ..*options
    };
    let cap = sizing::max_triangles(input.points.len().saturating_add(options.steiner_capacity));
    let buffers = || -> Result<_, Failure> {
        Ok((
            zeroed::<u32>(words)?,
            zeroed::<[u32; 3]>(cap)?,
            zeroed::<u32>(cap)?,
            zeroed::<u32>(cap)?,
            zeroed::<Steiner>(options.steiner_capacity)?,
        ))
    };
    let (mut workspace, mut triangles, mut regions, mut depths, mut steiner) = match buffers() {
        Ok(b) => b,
        Err(f) => return Ok(Err(f)),
    };
    let out = Output {
        triangles: &mut triangles,
        regions: Some(&mut regions),
        depths: Some(&mut depths),
        steiner: (options.steiner_capacity > 0).then_some(&mut steiner[..]),
    };
    // The Delaunay phase on up to `options.threads` threads (the core's feature
    // `parallel`); one below two strips of `MIN_STRIP_POINTS` and with refinement.
    let summary = islets::triangulate_into(input, &options, &mut workspace, out)?;
    drop(workspace);
    let m = summary.triangles;
    for v in [&mut regions, &mut depths] {
        v.truncate(m);
        v.shrink_to_fit();
    }
    triangles.truncate(m);
    triangles.shrink_to_fit();
    steiner.truncate(summary.steiner);
    steiner.shrink_to_fit();
    watch.finish();
    Ok(Ok(Result3 {
        triangles,
        regions,
        depths,
        steiner,
        summary,
        timings: watch.timings(),
    }))
}

/// `(m, 3)` `uint32` from a `Vec` of triangles, without a copy.
fn triangles_array(py: Python<'_>, t: Vec<[u32; 3]>) -> PyResult<Bound<'_, PyArray2<u32>>> {
    let m = t.len();
    PyArray1::from_vec(py, t.into_flattened()).reshape([m, 3])
}

/// The added points as numpy arrays and Python tuples: `(points (k, 2) float64, z (k,)
/// float64, segments (k, 2) uint32, sources)`, `sources[i]` the pair of
/// `(kind, polyline, edge)` tuples (`kind` "ring" or "breakline") that `segments[i]`
/// decode to, `None` for `u32::MAX` (no segment: refinement points).
type SteinerArrays<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<u32>>,
    Bound<'py, PyList>,
);

fn steiner_arrays<'py>(
    py: Python<'py>,
    steiner: &[Steiner],
    input: &Input<'_>,
) -> PyResult<SteinerArrays<'py>> {
    let k = steiner.len();
    let points: Vec<f64> = steiner.iter().flat_map(|s| s.point).collect();
    let z: Vec<f64> = steiner.iter().map(|s| s.z).collect();
    let segments: Vec<u32> = steiner.iter().flat_map(|s| s.segments).collect();
    let sources = PyList::empty(py);
    for s in steiner {
        // `u32::MAX`: no segment (a refinement point's second, or both off the segments).
        let decode = |id: u32| match input.segment(id) {
            _ if id == u32::MAX => None,
            Some(Segment {
                polyline: Polyline::Ring(r),
                edge,
            }) => Some(("ring", r, edge)),
            Some(Segment {
                polyline: Polyline::Breakline(b),
                edge,
            }) => Some(("breakline", b, edge)),
            None => Some(("unknown", id, 0)),
        };
        sources.append((decode(s.segments[0]), decode(s.segments[1])))?;
    }
    Ok((
        PyArray1::from_vec(py, points).reshape([k, 2])?,
        PyArray1::from_vec(py, z),
        PyArray1::from_vec(py, segments).reshape([k, 2])?,
        sources,
    ))
}

/// The options of one triangulation: the dict `islets.triangulate` builds, keyed by the
/// names below (`domain`, `keep_islets`, `fill` and `crossings` required, the others
/// with the defaults of `islets.triangulate`), values exactly typed.
#[derive(FromPyObject)]
struct TriangulateOptions {
    #[pyo3(item)]
    domain: String,
    #[pyo3(item)]
    keep_islets: bool,
    #[pyo3(item)]
    fill: String,
    #[pyo3(item)]
    crossings: String,
    #[pyo3(item, default)]
    min_angle: Option<f64>,
    #[pyo3(item, default)]
    max_area: Option<f64>,
    #[pyo3(item, default)]
    max_steiner: Option<usize>,
    #[pyo3(item, default = true)]
    split_segments: bool,
    #[pyo3(item, default)]
    threads: usize,
    #[pyo3(item, default)]
    placement: Option<String>,
}

impl TriangulateOptions {
    /// The keys of the dict, every one of them.
    const KEYS: [&'static str; 10] = [
        "domain",
        "keep_islets",
        "fill",
        "crossings",
        "min_angle",
        "max_area",
        "max_steiner",
        "split_segments",
        "threads",
        "placement",
    ];

    /// The dict read, a key it does not know a `BAD_ARGUMENT` failure (a misspelt key
    /// would otherwise be a default silently).
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        for key in d.keys() {
            let known = key
                .extract::<String>()
                .is_ok_and(|k| Self::KEYS.contains(&k.as_str()));
            if !known {
                let f = Failure::new(
                    status::BAD_ARGUMENT,
                    format!("{key} is not an option of the native triangulate"),
                );
                return Err(f.into_py(d.py()));
            }
        }
        d.extract()
    }

    /// The core's options; a name it does not know an `INVALID_OPTION` failure.
    fn core(&self) -> Result<Options<'static>, Failure> {
        Ok(Options {
            domain: parse(&self.domain, "domain")?,
            keep_islets: self.keep_islets,
            fill: parse(&self.fill, "fill")?,
            crossings: parse(&self.crossings, "crossings")?,
            quality: islets::Quality {
                min_angle: self.min_angle,
                max_area: self.max_area,
                max_steiner: self.max_steiner,
                split_segments: self.split_segments,
                placement: match &self.placement {
                    Some(p) => parse(p, "placement")?,
                    None => Placement::default(),
                },
            },
            threads: NonZeroUsize::new(self.threads),
            ..Options::DEFAULT
        })
    }
}

/// A polyline set as the Python side passes it: `(indices, starts)`, `uint32`.
type PolylineArrays<'py> = (PyReadonlyArray1<'py, u32>, PyReadonlyArray1<'py, u32>);

/// What `triangulate` returns: `(triangles (m, 3) uint32, regions (m,) uint32, depths
/// (m,) uint32, summary dict, steiner)`, `steiner` as [`steiner_arrays`] gives it.
type Triangulation<'py> = (
    Bound<'py, PyArray2<u32>>,
    Bound<'py, PyArray1<u32>>,
    Bound<'py, PyArray1<u32>>,
    Bound<'py, PyDict>,
    SteinerArrays<'py>,
);

/// Triangulates; the arguments are exactly typed by `islets.triangulate`: the points,
/// their z (empty or one per point), the rings and the breaklines as `(indices, starts)`,
/// the hole seeds and the options (a dict, [`TriangulateOptions`]).
///
/// Returns a [`Triangulation`]. Raises `islets.IsletsError`.
#[pyfunction]
fn triangulate<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    rings: PolylineArrays<'py>,
    breaklines: PolylineArrays<'py>,
    hole_seeds: PyReadonlyArray2<'py, f64>,
    options: &Bound<'py, PyDict>,
) -> PyResult<Triangulation<'py>> {
    let options = TriangulateOptions::from_dict(options)?;
    let (ring_indices, ring_starts) = &rings;
    let (breakline_indices, breakline_starts) = &breaklines;
    let borrowed = || -> Result<(Input<'_>, Options<'static>), Failure> {
        let points = xy(&points, "points")?;
        let z = contiguous(&z, "z")?;
        if !z.is_empty() && z.len() != points.len() {
            return Err(Failure::new(
                status::BAD_ARGUMENT,
                format!("z has {} values for {} points", z.len(), points.len()),
            ));
        }
        let input = Input {
            points,
            rings: Polylines::new(
                contiguous(ring_indices, "ring indices")?,
                contiguous(ring_starts, "ring starts")?,
            ),
            breaklines: Polylines::new(
                contiguous(breakline_indices, "breakline indices")?,
                contiguous(breakline_starts, "breakline starts")?,
            ),
            hole_seeds: xy(&hole_seeds, "holes")?,
            z,
        };
        Ok((input, options.core()?))
    };
    let (input, options) = borrowed().map_err(|f| f.into_py(py))?;
    let r = detached(py, || run(&input, &options))?;
    let summary = summary_dict(py, &r.summary, &r.timings, &input, &options)?;
    let steiner = steiner_arrays(py, &r.steiner, &input)?;
    Ok((
        triangles_array(py, r.triangles)?,
        PyArray1::from_vec(py, r.regions),
        PyArray1::from_vec(py, r.depths),
        summary,
        steiner,
    ))
}

/// The keys and meaning of the CLI's `--stats` object, where they apply (`file` and
/// `dropped_zero_length_segments` do not; `min_angle_deg` is added by the Python side
/// when first asked for).
fn summary_dict<'py>(
    py: Python<'py>,
    s: &Summary,
    t: &Timings,
    input: &Input<'_>,
    options: &Options<'_>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let round = |x: f64| (x * 1000.0).round() / 1000.0;
    d.set_item("points", s.points)?;
    d.set_item("vertices", s.vertices)?;
    d.set_item("duplicates", s.duplicates)?;
    d.set_item("rings", s.rings)?;
    d.set_item("breaklines", input.breaklines.len())?;
    d.set_item("hole_seeds", input.hole_seeds.len())?;
    d.set_item("triangles", s.triangles)?;
    d.set_item("removed", s.removed)?;
    d.set_item("islet_triangles", s.islet_triangles)?;
    let removed = if options.keep_islets {
        0
    } else {
        s.islet_triangles
    };
    d.set_item("islet_triangles_removed", removed)?;
    d.set_item("constraint_edges", s.constraint_edges)?;
    d.set_item("splits", s.splits)?;
    d.set_item("steiner", s.steiner)?;
    d.set_item("refined", s.refined)?;
    d.set_item("left_input_angle", s.left_input_angle)?;
    d.set_item("left_budget", s.left_budget)?;
    d.set_item("left_unsplit", s.left_unsplit)?;
    d.set_item("crossings", s.crossings)?;
    d.set_item("overlaps", s.overlaps)?;
    d.set_item("z_conflicts", s.z_conflicts)?;
    d.set_item("workspace_bytes", s.workspace_bytes)?;
    d.set_item("threads", s.threads)?;
    d.set_item("validate_ms", round(t.validate_ms))?;
    d.set_item("delaunay_ms", round(t.delaunay_ms))?;
    d.set_item("constrain_ms", round(t.constrain_ms))?;
    d.set_item("islets_ms", round(t.islets_ms))?;
    d.set_item("refine_ms", round(t.refine_ms))?;
    d.set_item("output_ms", round(t.output_ms))?;
    d.set_item("total_ms", round(t.total_ms))?;
    Ok(d)
}

/// A mesh's points and triangles, borrowed.
type MeshSlices<'a> = (&'a [[f64; 2]], &'a [[u32; 3]]);

/// Checks that every triangle refers to an existing point (a `Mesh`'s arrays can be
/// replaced by the caller before `interpolate` or `contours`).
fn mesh_arrays<'a>(
    points: &'a PyReadonlyArray2<'_, f64>,
    triangles: &'a PyReadonlyArray2<'_, u32>,
) -> Result<MeshSlices<'a>, Failure> {
    let pts = xy(points, "points")?;
    let bad = || {
        Failure::new(
            status::BAD_ARGUMENT,
            "triangles must be a C-contiguous uint32 array of shape (m, 3)",
        )
    };
    if triangles.shape()[1] != 3 {
        return Err(bad());
    }
    let (tris, _) = triangles.as_slice().map_err(|_| bad())?.as_chunks::<3>();
    if let Some(i) = tris
        .iter()
        .position(|t| t.iter().any(|&v| v as usize >= pts.len()))
    {
        return Err(Failure::new(
            status::POINT_INDEX_OUT_OF_RANGE,
            format!("triangle {i} refers to a point that does not exist"),
        )
        .with("triangle", Item::Int(i as u64)));
    }
    Ok((pts, tris))
}

fn z_of<'a>(z: &'a PyReadonlyArray1<'_, f64>, n: usize) -> Result<&'a [f64], Failure> {
    let z = contiguous(z, "z")?;
    if z.len() != n {
        return Err(Failure::new(
            status::BAD_ARGUMENT,
            format!("z has {} values for {n} points", z.len()),
        ));
    }
    Ok(z)
}

/// Linear interpolation of `z` at `(x[i], y[i])`: NaN outside every triangle and inside
/// a kept islet triangle (a region other than 0).
#[pyfunction]
fn interpolate<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    triangles: PyReadonlyArray2<'py, u32>,
    regions: PyReadonlyArray1<'py, u32>,
    x: PyReadonlyArray1<'py, f64>,
    y: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let args = || -> Result<_, Failure> {
        let (pts, tris) = mesh_arrays(&points, &triangles)?;
        let z = z_of(&z, pts.len())?;
        let regions = contiguous(&regions, "regions")?;
        let (x, y) = (contiguous(&x, "x")?, contiguous(&y, "y")?);
        if x.len() != y.len() {
            return Err(Failure::new(
                status::BAD_ARGUMENT,
                format!("x has {} values and y {}", x.len(), y.len()),
            ));
        }
        Ok((pts, tris, z, regions, x, y))
    };
    let (pts, tris, z, regions, x, y) = args().map_err(|f| f.into_py(py))?;
    let values = detached(py, || {
        let tin = Tin {
            triangles: tris.to_vec(),
            regions: if regions.len() == tris.len() {
                regions.to_vec()
            } else {
                Vec::new()
            },
            ..Tin::default()
        };
        let queries: Vec<[f64; 2]> = x.iter().zip(y).map(|(&a, &b)| [a, b]).collect();
        Ok(tools::interpolate(pts, z, &tin, &queries)
            .into_iter()
            .map(|s| match s {
                Sample::Z(v) => v,
                Sample::Islet | Sample::Outside => f64::NAN,
            })
            .collect::<Vec<f64>>())
    })?;
    Ok(PyArray1::from_vec(py, values))
}

/// Contour lines at `base + k * interval`: a list of `(level, points (k, 2) float64)`;
/// a closed line repeats its first point at the end.
#[pyfunction]
fn contours<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    z: PyReadonlyArray1<'py, f64>,
    triangles: PyReadonlyArray2<'py, u32>,
    interval: f64,
    base: f64,
) -> PyResult<Bound<'py, PyList>> {
    let args = || -> Result<_, Failure> {
        let (pts, tris) = mesh_arrays(&points, &triangles)?;
        Ok((pts, tris, z_of(&z, pts.len())?))
    };
    let (pts, tris, z) = args().map_err(|f| f.into_py(py))?;
    let lines = detached(py, || {
        tools::contours(pts, z, tris, interval, base).map_err(|m| {
            Failure::new(status::BAD_ARGUMENT, m).with("interval", Item::Float(interval))
        })
    })?;
    let out = PyList::empty(py);
    for c in lines {
        let xy = PyArray1::from_vec(py, c.points.into_flattened());
        let n = xy.len() / 2;
        out.append((c.z, xy.reshape([n, 2])?))?;
    }
    Ok(out)
}

/// The smallest angle of the triangles in degrees (the CLI's `min_angle_deg`).
#[pyfunction]
fn min_angle_deg<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    triangles: PyReadonlyArray2<'py, u32>,
) -> PyResult<f64> {
    let (pts, tris) = mesh_arrays(&points, &triangles).map_err(|f| f.into_py(py))?;
    detached(py, || Ok(islets::metrics::min_angle_deg(pts, tris)))
}

/// Raises the core's `TooManyPoints` error when `n` points are more than it supports:
/// checked before a huge array is copied into the layout the core needs.
#[pyfunction]
fn check_point_count(py: Python<'_>, n: usize) -> PyResult<()> {
    if n > MAX_POINTS {
        let e = Error::TooManyPoints {
            count: n,
            max: MAX_POINTS,
        };
        return Err(Failure::from_error(&e).into_py(py));
    }
    Ok(())
}

/// The name of `value` for the named `option` ("domain", "fill", "crossings" or
/// "placement") as the core reads it and spells it: `"hole_seeds"` gives `"hole-seeds"`.
/// Raises `islets.IsletsError` (`ISLETS_INVALID_OPTION`, the core's message) for a name
/// it does not know.
#[pyfunction]
fn parse_option(py: Python<'_>, option: &str, value: &str) -> PyResult<String> {
    match option {
        "domain" => canonical::<Domain>(value, option),
        "fill" => canonical::<Fill>(value, option),
        "crossings" => canonical::<Crossings>(value, option),
        "placement" => canonical::<Placement>(value, option),
        _ => Err(Failure::new(
            status::BAD_ARGUMENT,
            format!("{option} is not a named option"),
        )),
    }
    .map_err(|f| f.into_py(py))
}

/// The names of a core enum's values, in its order (`ALL`).
fn names<T: Copy + std::fmt::Display, const N: usize>(all: [T; N]) -> Vec<String> {
    all.iter().map(T::to_string).collect()
}

/// Raises the `IsletsError` of a caught panic (for the test that no panic crosses).
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    detached(py, || -> Result<(), Failure> {
        panic!("deliberate test panic")
    })
}

/// The Rust half of the `islets` package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(triangulate, m)?)?;
    m.add_function(wrap_pyfunction!(interpolate, m)?)?;
    m.add_function(wrap_pyfunction!(contours, m)?)?;
    m.add_function(wrap_pyfunction!(write::write_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(min_angle_deg, m)?)?;
    m.add_function(wrap_pyfunction!(check_point_count, m)?)?;
    m.add_function(wrap_pyfunction!(parse_option, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    m.add("BAD_ARGUMENT", status::BAD_ARGUMENT)?;
    m.add("INVALID_OPTION", status::INVALID_OPTION)?;
    m.add("POINT_INDEX_OUT_OF_RANGE", status::POINT_INDEX_OUT_OF_RANGE)?;
    m.add("BAD_POLYLINE_STARTS", status::BAD_POLYLINE_STARTS)?;
    m.add("MAX_POINTS", MAX_POINTS)?;
    let py = m.py();
    m.add("DOMAINS", PyTuple::new(py, names(Domain::ALL))?)?;
    m.add("FILLS", PyTuple::new(py, names(Fill::ALL))?)?;
    m.add("CROSSINGS", PyTuple::new(py, names(Crossings::ALL))?)?;
    m.add("PLACEMENTS", PyTuple::new(py, names(Placement::ALL))?)?;
    Ok(())
}
