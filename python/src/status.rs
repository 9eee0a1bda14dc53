//! The C status name of each core error, as `islets-ffi` assigns them
//! (`ffi/src/detail.rs`, `Failure::from_error`). `tests/status.rs` provokes every error
//! through the C ABI and checks that this table gives the same name, so the two cannot
//! drift apart silently.

use islets::Error;

/// An argument of the call itself is wrong (shape, dtype, a negative length).
pub const BAD_ARGUMENT: &str = "ISLETS_BAD_ARGUMENT";
/// An option has an invalid value (`domain`, `fill`).
pub const INVALID_OPTION: &str = "ISLETS_INVALID_OPTION";
/// A quality refinement criterion is out of range (`quality`, `max_area`).
pub const INVALID_QUALITY: &str = "ISLETS_INVALID_QUALITY";
/// A polyline refers to a point that does not exist (also a negative index).
pub const POINT_INDEX_OUT_OF_RANGE: &str = "ISLETS_POINT_INDEX_OUT_OF_RANGE";
/// A `starts` array is malformed (also a negative entry).
pub const BAD_POLYLINE_STARTS: &str = "ISLETS_BAD_POLYLINE_STARTS";
/// A panic was caught at the boundary (a bug).
pub const PANIC: &str = "ISLETS_PANIC";
/// Memory could not be allocated.
pub const OUT_OF_MEMORY: &str = "ISLETS_OUT_OF_MEMORY";
/// A core error this version does not know.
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
        Error::CapacityExceeded { .. } => "ISLETS_CAPACITY_EXCEEDED",
        Error::SteinerCapacity { .. } => "ISLETS_STEINER_CAPACITY",
        Error::InvalidQuality { .. } => INVALID_QUALITY,
        _ => UNKNOWN_ERROR,
    }
}
