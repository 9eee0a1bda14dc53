//! `islets_error_detail`: what went wrong, with the item at fault, for C callers.
//!
//! Every failure inside the ABI is a [`Failure`]: a status plus a filled detail struct.
//! It is built from a core [`islets::Error`], a [`islets::check::Violation`] or an
//! argument check of the ABI itself, and written to the caller's out-parameter (if any)
//! only when the call fails. Formatting the message uses a fixed buffer, never the heap.

use core::ffi::{c_char, CStr};
use core::fmt::{self, Write};

use islets::check::Violation;
use islets::{Error, Polyline, Segment};

use crate::status::islets_status::{self, *};

/// Value of an index field of `islets_error_detail` that does not apply.
pub const ISLETS_NO_INDEX: u32 = u32::MAX;
/// `islets_segment_ref.kind`: no polyline.
pub const ISLETS_POLYLINE_NONE: u32 = 0;
/// `islets_segment_ref.kind`: a ring of `islets_input.ring_*`.
pub const ISLETS_POLYLINE_RING: u32 = 1;
/// `islets_segment_ref.kind`: a breakline of `islets_input.breakline_*`.
pub const ISLETS_POLYLINE_BREAKLINE: u32 = 2;
/// Size in bytes of `islets_error_detail.message`, including its terminating NUL.
pub const ISLETS_MESSAGE_BYTES: usize = 192;

/// A polyline, or one edge of it, named in an error. Output only.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct islets_segment_ref {
    /// `ISLETS_POLYLINE_NONE`, `ISLETS_POLYLINE_RING` or `ISLETS_POLYLINE_BREAKLINE`.
    pub kind: u32,
    /// The ring or breakline number (its position in the `*_starts` array), or
    /// `ISLETS_NO_INDEX`.
    pub index: u32,
    /// The edge within the polyline (edge `i` joins its vertices `i` and `i + 1`; edge
    /// `len - 1` of a ring closes it), or `ISLETS_NO_INDEX`.
    pub edge: u32,
}

impl islets_segment_ref {
    const NONE: Self = islets_segment_ref {
        kind: ISLETS_POLYLINE_NONE,
        index: ISLETS_NO_INDEX,
        edge: ISLETS_NO_INDEX,
    };

    fn polyline(p: Polyline) -> Self {
        match p {
            Polyline::Ring(k) => Self::ring(k),
            Polyline::Breakline(k) => Self::breakline(k),
        }
    }

    fn ring(k: u32) -> Self {
        islets_segment_ref {
            kind: ISLETS_POLYLINE_RING,
            index: k,
            edge: ISLETS_NO_INDEX,
        }
    }

    fn breakline(k: u32) -> Self {
        islets_segment_ref {
            kind: ISLETS_POLYLINE_BREAKLINE,
            index: k,
            edge: ISLETS_NO_INDEX,
        }
    }

    fn segment(s: Segment) -> Self {
        islets_segment_ref {
            edge: s.edge,
            ..Self::polyline(s.polyline)
        }
    }
}

/// What went wrong in a failed call, naming the item at fault. Output only: the caller
/// owns the struct, the library fills all of it when a call that takes it fails, and
/// leaves it untouched when the call succeeds. Fields that do not apply to `status` are
/// `ISLETS_NO_INDEX` (indices), 0 (sizes, `value`) or NULL (`argument`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct islets_error_detail {
    /// The status the call returned.
    pub status: u32,
    /// A point index: the point with a bad coordinate, the point a ring passes twice, the
    /// point where two rings cross, or the out-of-range index a polyline refers to.
    pub point: u32,
    /// The first (or only) polyline or segment at fault.
    pub first: islets_segment_ref,
    /// The second segment or ring, for crossings and overlaps.
    pub second: islets_segment_ref,
    /// A position in an array: the bad entry of a `*_starts` array, or the vertex
    /// position within `first` of an out-of-range point index.
    pub position: u32,
    /// The hole seed at fault (`ISLETS_BAD_HOLE_SEED`).
    pub seed: u32,
    /// The triangle at fault (`islets_validate`), an index into the given triangles.
    pub triangle: usize,
    /// Start vertex of the edge at fault (`islets_validate`).
    pub from: u32,
    /// End vertex of the edge at fault (`islets_validate`).
    pub to: u32,
    /// What was needed: bytes of workspace, triangles of output, the point limit
    /// (`ISLETS_TOO_MANY_POINTS`), 3 distinct points or ring vertices, or the expected
    /// triangle count (`ISLETS_INVALID_HULL_NOT_COVERED`), bytes (`ISLETS_OUT_OF_MEMORY`),
    /// the smallest `struct_size` accepted, or for a newer header's struct this library's
    /// size (`ISLETS_STRUCT_SIZE`).
    pub needed: usize,
    /// What was given, in the same unit as `needed`.
    pub got: usize,
    /// The offending coordinate value (`ISLETS_COORDINATE_OUT_OF_RANGE`), or the option
    /// value out of range (`ISLETS_INVALID_OPTION`, when it is a number).
    pub value: f64,
    /// For 1xx statuses, a static NUL-terminated name of the argument at fault (for
    /// example `"input->points_xy"`); otherwise NULL. Never to be freed.
    pub argument: *const c_char,
    /// An English, NUL-terminated, one-line description of the failure (truncated to fit).
    pub message: [c_char; ISLETS_MESSAGE_BYTES],
}

/// A failed call: the status and its filled detail.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Failure {
    pub status: islets_status,
    pub detail: islets_error_detail,
}

impl Failure {
    /// A blank failure with `status` and its generic description as message.
    pub fn new(status: islets_status) -> Self {
        let mut f = Failure {
            status,
            detail: islets_error_detail {
                status: status as u32,
                point: ISLETS_NO_INDEX,
                first: islets_segment_ref::NONE,
                second: islets_segment_ref::NONE,
                position: ISLETS_NO_INDEX,
                seed: ISLETS_NO_INDEX,
                triangle: usize::MAX,
                from: ISLETS_NO_INDEX,
                to: ISLETS_NO_INDEX,
                needed: 0,
                got: 0,
                value: 0.0,
                argument: core::ptr::null(),
                message: [0; ISLETS_MESSAGE_BYTES],
            },
        };
        let text = crate::status::describe(status as u32);
        f.message(format_args!("{}", text.to_str().unwrap_or("error")));
        f
    }

    /// The status of this failure.
    #[cfg(test)]
    pub fn status(&self) -> islets_status {
        self.status
    }

    /// The message, up to its NUL (for tests).
    #[cfg(test)]
    pub fn text(&self) -> String {
        let bytes: Vec<u8> = self
            .detail
            .message
            .iter()
            .take_while(|&&c| c != 0)
            .map(|&c| c as u8)
            .collect();
        String::from_utf8(bytes).unwrap()
    }

    /// The status, the name of the argument at fault ("" when none) and the message
    /// (for tests).
    #[cfg(test)]
    pub fn parts(&self) -> (islets_status, String, String) {
        let arg = if self.detail.argument.is_null() {
            String::new()
        } else {
            // SAFETY: a non-null `argument` is a static NUL-terminated name
            // (`Failure::argument` sets it from a `&'static CStr`).
            let name = unsafe { CStr::from_ptr(self.detail.argument) };
            name.to_str().unwrap().to_owned()
        };
        (self.status, arg, self.text())
    }

    /// An argument failure (1xx) naming `argument`.
    pub fn argument(status: islets_status, argument: &'static CStr, why: &str) -> Self {
        let mut f = Failure::new(status);
        f.detail.argument = argument.as_ptr();
        let name = argument.to_str().unwrap_or("argument");
        f.message(format_args!("{name}: {why}"));
        f
    }

    /// Replaces the message (truncating it to fit, always NUL-terminated).
    pub fn message(&mut self, args: fmt::Arguments<'_>) {
        let mut w = MessageWriter {
            buf: &mut self.detail.message,
            len: 0,
        };
        // A truncated message is still a message: the writer never fails.
        let _ = w.write_fmt(args);
        let end = w.len;
        self.detail.message[end] = 0;
    }

    /// The failure of a core error.
    pub fn from_error(e: &Error) -> Self {
        let status = match e {
            Error::TooManyPoints { .. } => ISLETS_TOO_MANY_POINTS,
            Error::TooFewPoints { .. } => ISLETS_TOO_FEW_POINTS,
            Error::AllCollinear => ISLETS_ALL_COLLINEAR,
            Error::NonFiniteCoordinate { .. } => ISLETS_NON_FINITE_COORDINATE,
            Error::CoordinateOutOfRange { .. } => ISLETS_COORDINATE_OUT_OF_RANGE,
            Error::BadHoleSeed { .. } => ISLETS_BAD_HOLE_SEED,
            Error::BadPolylineStarts { .. } => ISLETS_BAD_POLYLINE_STARTS,
            Error::PointIndexOutOfRange { .. } => ISLETS_POINT_INDEX_OUT_OF_RANGE,
            Error::RingTooShort { .. } => ISLETS_RING_TOO_SHORT,
            Error::BreaklineTooShort { .. } => ISLETS_BREAKLINE_TOO_SHORT,
            Error::RingDegenerate { .. } => ISLETS_RING_DEGENERATE,
            Error::RingSelfTouching { .. } => ISLETS_RING_SELF_TOUCHING,
            Error::ConstraintsCross { .. } => ISLETS_CONSTRAINTS_CROSS,
            Error::ConstraintsOverlap { .. } => ISLETS_CONSTRAINTS_OVERLAP,
            Error::RingsCross { .. } => ISLETS_RINGS_CROSS,
            Error::WorkspaceTooSmall { .. } => ISLETS_WORKSPACE_TOO_SMALL,
            Error::OutputTooSmall { .. } => ISLETS_OUTPUT_TOO_SMALL,
            Error::Capacity { .. } => ISLETS_CAPACITY_EXCEEDED,
            Error::SteinerCapacity { .. } => ISLETS_STEINER_CAPACITY,
            Error::InvalidOption { .. } => ISLETS_INVALID_OPTION,
            Error::Internal { .. } => ISLETS_INTERNAL,
            _ => ISLETS_UNKNOWN_ERROR,
        };
        let mut f = Failure::new(status);
        let d = &mut f.detail;
        match *e {
            Error::TooManyPoints { count, max } => {
                d.needed = max;
                d.got = count;
            }
            Error::TooFewPoints { distinct } => {
                d.needed = 3;
                d.got = distinct;
            }
            Error::NonFiniteCoordinate { point } => d.point = point,
            Error::CoordinateOutOfRange { point, value } => {
                d.point = point;
                d.value = value;
            }
            Error::BadHoleSeed { seed } => d.seed = seed,
            Error::BadPolylineStarts {
                breaklines,
                position,
            } => {
                d.first.kind = if breaklines {
                    ISLETS_POLYLINE_BREAKLINE
                } else {
                    ISLETS_POLYLINE_RING
                };
                d.position = position;
            }
            Error::PointIndexOutOfRange {
                polyline,
                position,
                index,
            } => {
                d.first = islets_segment_ref::polyline(polyline);
                d.position = position;
                d.point = index;
            }
            Error::RingTooShort { ring, distinct } => {
                d.first = islets_segment_ref::ring(ring);
                d.needed = 3;
                d.got = distinct as usize;
            }
            Error::BreaklineTooShort { breakline } => {
                d.first = islets_segment_ref::breakline(breakline);
                d.needed = 2;
            }
            Error::RingDegenerate { ring } => d.first = islets_segment_ref::ring(ring),
            Error::RingSelfTouching { ring, point } => {
                d.first = islets_segment_ref::ring(ring);
                d.point = point;
            }
            Error::ConstraintsCross { first, second }
            | Error::ConstraintsOverlap { first, second } => {
                d.first = islets_segment_ref::segment(first);
                d.second = islets_segment_ref::segment(second);
            }
            Error::RingsCross {
                first,
                second,
                point,
            } => {
                d.first = islets_segment_ref::ring(first);
                d.second = islets_segment_ref::ring(second);
                d.point = point;
            }
            Error::WorkspaceTooSmall { needed, got } | Error::OutputTooSmall { needed, got } => {
                d.needed = needed;
                d.got = got;
            }
            Error::SteinerCapacity {
                capacity,
                needed_at_least,
            } => {
                d.needed = needed_at_least;
                d.got = capacity;
            }
            Error::InvalidOption { option, value } => {
                // The core names the Rust field ("quality.min_angle"); the C field of the
                // same meaning is the argument at fault.
                let field = c_option(option);
                d.argument = field.as_ptr();
                d.value = value;
                let name = field.to_str().unwrap_or("options");
                f.message(format_args!("{name}: {e}"));
                return f;
            }
            _ => {}
        }
        f.message(format_args!("{e}"));
        f
    }

    /// The failure of a broken invariant found by `islets::check::check`.
    pub fn from_violation(v: &Violation) -> Self {
        let status = match v {
            Violation::BadVertex { .. } => ISLETS_INVALID_VERTEX,
            Violation::NotCounterClockwise { .. } => ISLETS_INVALID_ORIENTATION,
            Violation::EdgeUsedTwice { .. } => ISLETS_INVALID_EDGE_USED_TWICE,
            Violation::NotDelaunay { .. } => ISLETS_INVALID_NOT_DELAUNAY,
            Violation::MissingRingEdge { .. } => ISLETS_INVALID_MISSING_RING_EDGE,
            Violation::MissingBreakline { .. } => ISLETS_INVALID_MISSING_BREAKLINE,
            Violation::StrayBoundary { .. } => ISLETS_INVALID_STRAY_BOUNDARY,
            Violation::HullNotCovered { .. } => ISLETS_INVALID_HULL_NOT_COVERED,
            // The input checks before `check` rule this out; kept for completeness.
            Violation::BadInput { .. } => ISLETS_POINT_INDEX_OUT_OF_RANGE,
            // No new status (the ABI only grows under a SONAME bump): a crossed piece is
            // a constraint the mesh does not respect.
            Violation::CrossesConstraint { segment, .. } => match segment.polyline {
                Polyline::Ring(_) => ISLETS_INVALID_MISSING_RING_EDGE,
                Polyline::Breakline(_) => ISLETS_INVALID_MISSING_BREAKLINE,
            },
            // `islets_validate` passes no added points, so these cannot occur yet.
            Violation::BadSteiner { .. } | Violation::SteinerOffSegment { .. } => {
                ISLETS_INVALID_VERTEX
            }
        };
        let mut f = Failure::new(status);
        let d = &mut f.detail;
        let small = |x: usize| u32::try_from(x).unwrap_or(ISLETS_NO_INDEX);
        match *v {
            Violation::BadVertex { triangle } => {
                d.triangle = triangle;
                f.message(format_args!(
                    "triangle {triangle} refers to a missing, repeated or duplicate point"
                ));
            }
            Violation::NotCounterClockwise { triangle } => {
                d.triangle = triangle;
                f.message(format_args!("triangle {triangle} is not counter-clockwise"));
            }
            Violation::EdgeUsedTwice { from, to } => {
                d.from = from;
                d.to = to;
                f.message(format_args!(
                    "directed edge {from} -> {to} is used by two triangles"
                ));
            }
            Violation::NotDelaunay { from, to } => {
                d.from = from;
                d.to = to;
                f.message(format_args!("edge {from} - {to} is not locally Delaunay"));
            }
            Violation::MissingRingEdge { ring, edge } => {
                d.first = islets_segment_ref {
                    edge: small(edge),
                    ..islets_segment_ref::ring(small(ring))
                };
                f.message(format_args!("ring {ring} edge {edge} is missing"));
            }
            Violation::MissingBreakline { breakline, edge } => {
                d.first = islets_segment_ref {
                    edge: small(edge),
                    ..islets_segment_ref::breakline(small(breakline))
                };
                f.message(format_args!(
                    "breakline {breakline} edge {edge} runs through a triangle"
                ));
            }
            Violation::StrayBoundary { from, to } => {
                d.from = from;
                d.to = to;
                f.message(format_args!(
                    "boundary edge {from} -> {to} lies on no ring and not on the convex hull"
                ));
            }
            Violation::HullNotCovered { expected, got } => {
                d.needed = expected;
                d.got = got;
                f.message(format_args!(
                    "{got} triangles given, the convex hull needs {expected}"
                ));
            }
            Violation::BadInput { rings, polyline } => {
                let kind = if rings { "ring" } else { "breakline" };
                d.first = if rings {
                    islets_segment_ref::ring(small(polyline))
                } else {
                    islets_segment_ref::breakline(small(polyline))
                };
                f.message(format_args!("{kind} {polyline} is malformed"));
            }
            Violation::CrossesConstraint { from, to, segment } => {
                d.from = from;
                d.to = to;
                d.first = islets_segment_ref::segment(segment);
                f.message(format_args!("edge {from} - {to} crosses {segment}"));
            }
            Violation::BadSteiner { steiner } => {
                f.message(format_args!("added point {steiner} is invalid"));
            }
            Violation::SteinerOffSegment { steiner, segment } => {
                f.message(format_args!(
                    "added point {steiner} is off its segment {segment}"
                ));
            }
        }
        f
    }
}

/// The `islets_options` field of a core option's name (`Error::InvalidOption`).
fn c_option(option: &str) -> &'static CStr {
    match option {
        "quality.min_angle" => c"options->min_angle",
        "quality.max_area" => c"options->max_area",
        "quality.max_steiner" => c"options->max_steiner",
        "quality.placement" => c"options->placement",
        "search_stack" => c"options->search_stack",
        "threads" => c"options->threads",
        "steiner_capacity" => c"options->steiner_capacity",
        "crossing_capacity" => c"options->crossing_capacity",
        _ => c"options",
    }
}

/// Writes UTF-8 into a C char buffer, leaving room for the NUL, truncating silently at
/// a character boundary.
struct MessageWriter<'b> {
    buf: &'b mut [c_char; ISLETS_MESSAGE_BYTES],
    len: usize,
}

impl Write for MessageWriter<'_> {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for ch in s.chars() {
            let mut tmp = [0u8; 4];
            let bytes = ch.encode_utf8(&mut tmp).as_bytes();
            if self.len + bytes.len() >= ISLETS_MESSAGE_BYTES {
                return Ok(());
            }
            for &b in bytes {
                self.buf[self.len] = b as c_char;
                self.len += 1;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(f: &Failure) -> String {
        f.text()
    }

    #[test]
    fn crossing_names_both_segments() {
        let e = Error::ConstraintsCross {
            first: Segment {
                polyline: Polyline::Ring(2),
                edge: 5,
            },
            second: Segment {
                polyline: Polyline::Breakline(0),
                edge: 1,
            },
        };
        let f = Failure::from_error(&e);
        assert_eq!(f.status(), ISLETS_CONSTRAINTS_CROSS);
        assert_eq!(
            f.detail.first,
            islets_segment_ref {
                kind: ISLETS_POLYLINE_RING,
                index: 2,
                edge: 5
            }
        );
        assert_eq!(f.detail.second.kind, ISLETS_POLYLINE_BREAKLINE);
        assert_eq!(text(&f), "ring 2 edge 5 crosses breakline 0 edge 1");
    }

    #[test]
    fn steiner_capacity_gives_what_was_needed_and_given() {
        let f = Failure::from_error(&Error::SteinerCapacity {
            capacity: 4,
            needed_at_least: 5,
        });
        assert_eq!(f.status(), ISLETS_STEINER_CAPACITY);
        assert_eq!((f.detail.needed, f.detail.got), (5, 4));
        assert!(text(&f).contains("at least 5 added points"), "{}", text(&f));
    }

    #[test]
    fn an_invalid_option_names_the_c_field() {
        for (option, field) in [
            ("quality.min_angle", c"options->min_angle"),
            ("quality.max_area", c"options->max_area"),
            ("search_stack", c"options->search_stack"),
            ("threads", c"options->threads"),
            ("crossing_capacity", c"options->crossing_capacity"),
            ("something new", c"options"),
        ] {
            let e = Error::InvalidOption {
                option,
                value: 75.0,
            };
            let f = Failure::from_error(&e);
            assert_eq!(f.status(), ISLETS_INVALID_OPTION);
            assert_eq!(f.detail.status, ISLETS_INVALID_OPTION as u32);
            assert_eq!(f.detail.value, 75.0);
            // SAFETY: `argument` is a static NUL-terminated name.
            assert_eq!(unsafe { CStr::from_ptr(f.detail.argument) }, field);
            let want = format!(
                "{}: option {option} is out of its range: 75",
                field.to_str().unwrap()
            );
            assert_eq!(text(&f), want);
        }
    }

    #[test]
    fn a_capacity_and_a_broken_invariant_have_their_statuses_and_messages() {
        let f = Failure::from_error(&Error::Capacity {
            what: islets::Capacity::EdgeTable,
        });
        assert_eq!(f.status(), ISLETS_CAPACITY_EXCEEDED);
        assert_eq!(
            text(&f),
            "capacity exceeded: the edge table of constraint pieces is full (raise the \
             crossing capacity)"
        );
        let f = Failure::from_error(&Error::Internal { what: "a test" });
        assert_eq!(f.status(), ISLETS_INTERNAL);
        assert!(
            text(&f).starts_with("internal error (a bug in islets"),
            "{}",
            text(&f)
        );
        assert!(text(&f).ends_with(": a test"), "{}", text(&f));
    }

    #[test]
    fn long_messages_are_truncated_and_terminated() {
        let mut f = Failure::new(ISLETS_BAD_ARGUMENT);
        let long = "é".repeat(400);
        f.message(format_args!("{long}"));
        let t = text(&f);
        assert!(t.len() < ISLETS_MESSAGE_BYTES && t.chars().all(|c| c == 'é'));
        assert_eq!(f.detail.message[t.len()], 0);
    }
}
