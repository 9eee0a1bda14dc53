//! The C status name of each core error (`IsletsError.status`): the names of the C ABI's
//! `islets_status` (`include/islets.h`), kept here so that the binding needs nothing of
//! `islets-ffi`. `tests/status.rs` provokes every core error and checks that this table
//! names a status the header declares, and that every input and size status of the
//! header (2xx, 3xx) is reached, so the two cannot drift apart silently.

use islets::Error;

/// An argument of the call itself is wrong (shape, dtype, a negative length).
pub const BAD_ARGUMENT: &str = "ISLETS_BAD_ARGUMENT";
/// An option has an invalid value (`domain`, `fill`; the core's `Error::InvalidOption`).
pub const INVALID_OPTION: &str = "ISLETS_INVALID_OPTION";
/// A quality refinement criterion is out of range (`quality`, `max_area`; the core's
/// `Error::InvalidOption` for `quality.min_angle` and `quality.max_area`).
pub const INVALID_QUALITY: &str = "ISLETS_INVALID_QUALITY";
/// A polyline refers to a point that does not exist (also a negative index).
pub const POINT_INDEX_OUT_OF_RANGE: &str = "ISLETS_POINT_INDEX_OUT_OF_RANGE";
/// A `starts` array is malformed (also a negative entry).
pub const BAD_POLYLINE_STARTS: &str = "ISLETS_BAD_POLYLINE_STARTS";
/// A panic was caught at the boundary (a bug).
pub const PANIC: &str = "ISLETS_PANIC";
/// Memory could not be allocated.
pub const OUT_OF_MEMORY: &str = "ISLETS_OUT_OF_MEMORY";
/// A core error this version does not know, and the core's `Error::Internal` (a broken
/// invariant: a bug), for which the C ABI has no status of its own.
pub const UNKNOWN_ERROR: &str = "ISLETS_UNKNOWN_ERROR";

/// The `islets_status` name of a core error.
pub fn name(e: &Error) -> &'static str {
    match e {
        Error::TooManyPoints { .. } => "ISLETS_TOO_MANY_POINTS",
        Error::TooFewPoints { .. } => "ISLETS_TOO_FEW_POINTS",
        Error::AllCollinear => "ISLETS_ALL_COLLINEAR",
        Error::NonFiniteCoordinate { .. } => "ISLETS_NON_FINITE_COORDINATE",
        Error::CoordinateOutOfRange { .. } => "ISLETS_COORDINATE_OUT_OF_RANGE",
        Error::BadHoleSeed { .. } => "ISLETS_BAD_HOLE_SEED",
        Error::BadPolylineStarts { .. } => BAD_POLYLINE_STARTS,
        Error::PointIndexOutOfRange { .. } => POINT_INDEX_OUT_OF_RANGE,
        Error::RingTooShort { .. } => "ISLETS_RING_TOO_SHORT",
        Error::BreaklineTooShort { .. } => "ISLETS_BREAKLINE_TOO_SHORT",
        Error::RingDegenerate { .. } => "ISLETS_RING_DEGENERATE",
        Error::RingSelfTouching { .. } => "ISLETS_RING_SELF_TOUCHING",
        Error::ConstraintsCross { .. } => "ISLETS_CONSTRAINTS_CROSS",
        Error::ConstraintsOverlap { .. } => "ISLETS_CONSTRAINTS_OVERLAP",
        Error::RingsCross { .. } => "ISLETS_RINGS_CROSS",
        Error::WorkspaceTooSmall { .. } => "ISLETS_WORKSPACE_TOO_SMALL",
        Error::OutputTooSmall { .. } => "ISLETS_OUTPUT_TOO_SMALL",
        Error::Capacity { .. } => "ISLETS_CAPACITY_EXCEEDED",
        Error::SteinerCapacity { .. } => "ISLETS_STEINER_CAPACITY",
        Error::InvalidOption { option, .. } if option.starts_with("quality.") => INVALID_QUALITY,
        Error::InvalidOption { .. } => INVALID_OPTION,
        Error::Internal { .. } => UNKNOWN_ERROR,
        _ => UNKNOWN_ERROR,
    }
}
