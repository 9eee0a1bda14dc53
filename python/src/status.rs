//! The C status name of each core error (`IsletsError.status`): the names of the C ABI's
//! `islets_status` (`include/islets.h`, ABI 3), kept here so that the binding needs
//! nothing of `islets-ffi`. The table is the one of the C ABI's `Failure::from_error`
//! (`ffi/src/detail.rs`), so that one input gives a Python and a C caller one status.
//! `tests/status.rs` provokes every core error and checks that this table names a status
//! the header declares, and that every input and size status of the header (2xx, 3xx) is
//! reached, so the two cannot drift apart silently.

use islets::Error;

/// An argument of the call itself is wrong (shape, dtype, a negative length).
pub const BAD_ARGUMENT: &str = "ISLETS_BAD_ARGUMENT";
/// An option has an invalid value: every option, the quality criteria (`quality`,
/// `max_area`) among them (the core's `Error::InvalidOption`). ABI 2's
/// `ISLETS_INVALID_QUALITY` is this status in ABI 3.
pub const INVALID_OPTION: &str = "ISLETS_INVALID_OPTION";
/// A polyline refers to a point that does not exist (also a negative index).
pub const POINT_INDEX_OUT_OF_RANGE: &str = "ISLETS_POINT_INDEX_OUT_OF_RANGE";
/// A `starts` array is malformed (also a negative entry).
pub const BAD_POLYLINE_STARTS: &str = "ISLETS_BAD_POLYLINE_STARTS";
/// A fixed capacity of the core was exhausted (the core's `Error::Capacity`).
pub const CAPACITY_EXCEEDED: &str = "ISLETS_CAPACITY_EXCEEDED";
/// A panic was caught at the boundary (a bug).
pub const PANIC: &str = "ISLETS_PANIC";
/// Memory could not be allocated.
pub const OUT_OF_MEMORY: &str = "ISLETS_OUT_OF_MEMORY";
/// A broken internal invariant: a bug in islets (the core's `Error::Internal`).
pub const INTERNAL: &str = "ISLETS_INTERNAL";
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
        Error::Capacity { .. } => CAPACITY_EXCEEDED,
        Error::SteinerCapacity { .. } => "ISLETS_STEINER_CAPACITY",
        Error::InvalidOption { .. } => INVALID_OPTION,
        Error::Internal { .. } => INTERNAL,
        _ => UNKNOWN_ERROR,
    }
}

/// The Python argument of a core option's name (`Error::InvalidOption`), as the C ABI
/// names the `islets_options` field of the same meaning (`ffi/src/detail.rs`,
/// `c_option`): `quality.min_angle` is set by `quality`. An option that no argument of
/// `islets.triangulate` sets keeps the core's name.
pub fn python_option(option: &str) -> &str {
    match option {
        "quality.min_angle" => "quality",
        "quality.max_area" => "max_area",
        "quality.max_steiner" => "max_steiner",
        "quality.placement" => "placement",
        other => other,
    }
}
