//! Errors. Every failure names the item at fault: a point by its input index, a ring or
//! breakline by its input number, an edge by its position in its polyline (edge `i` of a
//! polyline joins its vertices `i` and `i + 1`; edge `len - 1` of a ring closes it).

use core::fmt;

/// Which input polyline an item belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Polyline {
    /// Closed ring number `k` of [`crate::Input::rings`].
    Ring(u32),
    /// Open breakline number `k` of [`crate::Input::breaklines`].
    Breakline(u32),
}

/// One input constraint segment: edge `edge` of a polyline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Segment {
    /// The polyline the segment belongs to.
    pub polyline: Polyline,
    /// Edge number within the polyline (edge `i` joins its vertices `i` and `i + 1`).
    pub edge: u32,
}

/// A fixed capacity an input can outgrow ([`Error::Capacity`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
#[allow(missing_docs)] // the fields are named for what they hold
pub enum Capacity {
    /// The workspace's size overflows the address space (too many polyline entries or
    /// added points).
    WorkspaceSize,
    /// More rings than the workspace has slots for (one per three polyline entries), or
    /// than 2^30 - 2.
    Rings,
    /// More than 64 rings meet at input point `point`.
    RingsAtPoint { point: u32 },
    /// A winding number beyond 32767 (rings nested or stacked that deep).
    WindingNumber,
    /// More than 32767 ring pieces on one edge, or rings around one point.
    PiecesOnEdge,
    /// The edge table (constraint pieces and routes) is full: raise
    /// `Options::crossing_capacity` (or `steiner_capacity`).
    EdgeTable,
    /// Segment `segment`'s crossings need more than 64 pending pieces at once.
    CrossingStack { segment: Segment },
    /// Crossing resolution did not settle within its step budget, at segment `segment`.
    CrossingSteps { segment: Segment },
    /// Segment `segment` crosses more edges than the scratch arena holds.
    SegmentCavity { segment: Segment },
}

impl fmt::Display for Capacity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Capacity::WorkspaceSize => f.write_str(
                "the workspace size overflows: too many polyline entries or added points",
            ),
            Capacity::Rings => f.write_str("more rings than the workspace has slots for"),
            Capacity::RingsAtPoint { point } => {
                write!(f, "more than 64 rings meet at point {point}")
            }
            Capacity::WindingNumber => {
                f.write_str("a winding number beyond 32767 (rings nested or stacked that deep)")
            }
            Capacity::PiecesOnEdge => {
                f.write_str("more than 32767 ring pieces on one edge or rings around one point")
            }
            Capacity::EdgeTable => f.write_str(
                "the edge table of constraint pieces is full (raise the crossing capacity)",
            ),
            Capacity::CrossingStack { segment } => {
                write!(f, "{segment} needs more than 64 pending crossing pieces")
            }
            Capacity::CrossingSteps { segment } => write!(
                f,
                "crossing resolution did not settle within its step budget at {segment}"
            ),
            Capacity::SegmentCavity { segment } => {
                write!(
                    f,
                    "{segment} crosses more edges than the scratch arena holds"
                )
            }
        }
    }
}

/// Everything that can go wrong. Variants are never renumbered in the C ABI.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
#[allow(missing_docs)] // the fields are named for what they hold
pub enum Error {
    /// More points than 32-bit half-edge indices allow ([`crate::sizing::MAX_POINTS`]).
    TooManyPoints { count: usize, max: usize },
    /// Fewer than 3 distinct points.
    TooFewPoints { distinct: usize },
    /// All points lie on one line: there is no triangle.
    AllCollinear,
    /// A coordinate is NaN or infinite.
    NonFiniteCoordinate { point: u32 },
    /// A coordinate's magnitude is outside the range where the predicates are exact
    /// (0, or between [`crate::MIN_COORDINATE`] and [`crate::MAX_COORDINATE`]): of input
    /// point `point`, or, for `point = n + k` (`n` input points), of the crossing that
    /// would have been added point `k` (segments near the bottom of the range can cross
    /// below it).
    CoordinateOutOfRange { point: u32, value: f64 },
    /// A hole seed is NaN, infinite or out of range.
    BadHoleSeed { seed: u32 },
    /// The `starts` array of a polyline set is not a non-decreasing list ending at the
    /// number of indices.
    BadPolylineStarts { breaklines: bool, position: u32 },
    /// A polyline refers to a point that does not exist.
    PointIndexOutOfRange {
        polyline: Polyline,
        position: u32,
        index: u32,
    },
    /// A ring has fewer than 3 distinct vertices (after dropping a repeated closing point
    /// and consecutive repeats).
    RingTooShort { ring: u32, distinct: u32 },
    /// A breakline has fewer than 2 distinct vertices.
    BreaklineTooShort { breakline: u32 },
    /// A ring has zero area or a spike at its extreme vertex.
    RingDegenerate { ring: u32 },
    /// A ring passes through the same point twice (`point` is its input index).
    RingSelfTouching { ring: u32, point: u32 },
    /// Two constraint segments cross (or a segment crosses itself).
    ConstraintsCross { first: Segment, second: Segment },
    /// Two constraint segments overlap along a piece of line (or one is given twice).
    ConstraintsOverlap { first: Segment, second: Segment },
    /// Two rings meet at a point and cross each other there.
    RingsCross { first: u32, second: u32, point: u32 },
    /// The caller's workspace is smaller than [`crate::sizing::workspace_bytes`] asks for.
    WorkspaceTooSmall { needed: usize, got: usize },
    /// An output array is shorter than the number of triangles to write.
    OutputTooSmall { needed: usize, got: usize },
    /// A fixed capacity that the input outgrew ([`Capacity`] says which; each is listed
    /// in docs/memory.md).
    Capacity { what: Capacity },
    /// An option out of its range: `option` names the field (`"quality.min_angle"`,
    /// `"quality.max_area"`, `"search_stack"`), `value` is what it held.
    InvalidOption { option: &'static str, value: f64 },
    /// A broken internal invariant: a bug in islets, never the caller's fault (please
    /// report it with the input). `what` says which invariant.
    Internal { what: &'static str },
    /// An option asks for a stage this build left out: `option` names the field
    /// (`"fill"`, `"quality"`), `feature` the cargo feature of the core that has it
    /// (`"resolve"`, `"refine"`; README, "Features").
    FeatureOff {
        option: &'static str,
        feature: &'static str,
    },
    /// The run needs more added points than [`Options::steiner_capacity`](crate::Options::steiner_capacity) allows (or,
    /// for crossings, [`Options::crossing_capacity`]): at least `needed_at_least`, the
    /// crossings' and refinement's together (the run stops at the first point that does
    /// not fit, so the total may be higher).
    ///
    /// [`Options::crossing_capacity`]: crate::Options::crossing_capacity
    SteinerCapacity {
        capacity: usize,
        needed_at_least: usize,
    },
}

impl fmt::Display for Polyline {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Polyline::Ring(k) => write!(f, "ring {k}"),
            Polyline::Breakline(k) => write!(f, "breakline {k}"),
        }
    }
}

impl fmt::Display for Segment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} edge {}", self.polyline, self.edge)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use Error::*;
        match *self {
            TooManyPoints { count, max } => {
                write!(f, "{count} points given, at most {max} are supported")
            }
            TooFewPoints { distinct } => {
                write!(f, "{distinct} distinct points given, at least 3 are needed")
            }
            AllCollinear => write!(f, "all points are collinear: there is no triangle"),
            NonFiniteCoordinate { point } => {
                write!(f, "point {point} has a NaN or infinite coordinate")
            }
            CoordinateOutOfRange { point, value } => write!(
                f,
                "point {point} has coordinate {value:e}, outside the exact range \
                 (0, or 2^-190 to 2^250 in magnitude)"
            ),
            BadHoleSeed { seed } => {
                write!(
                    f,
                    "hole seed {seed} has a NaN, infinite or out-of-range coordinate"
                )
            }
            BadPolylineStarts {
                breaklines,
                position,
            } => write!(
                f,
                "{} starts array is invalid at position {position}",
                if breaklines { "breakline" } else { "ring" }
            ),
            PointIndexOutOfRange {
                polyline,
                position,
                index,
            } => write!(
                f,
                "{polyline} vertex {position} refers to point {index}, which does not exist"
            ),
            RingTooShort { ring, distinct } => write!(
                f,
                "ring {ring} has {distinct} distinct vertices, at least 3 are needed"
            ),
            BreaklineTooShort { breakline } => write!(
                f,
                "breakline {breakline} has fewer than 2 distinct vertices"
            ),
            RingDegenerate { ring } => write!(f, "ring {ring} has zero area or a spike"),
            RingSelfTouching { ring, point } => {
                write!(f, "ring {ring} passes through point {point} twice")
            }
            ConstraintsCross { first, second } => {
                if first == second {
                    write!(f, "{first} crosses itself")
                } else {
                    write!(f, "{first} crosses {second}")
                }
            }
            ConstraintsOverlap { first, second } => write!(f, "{first} overlaps {second}"),
            RingsCross {
                first,
                second,
                point,
            } => write!(f, "ring {first} and ring {second} cross at point {point}"),
            WorkspaceTooSmall { needed, got } => write!(
                f,
                "workspace of {got} bytes is too small, {needed} bytes are needed"
            ),
            OutputTooSmall { needed, got } => write!(
                f,
                "output has room for {got} triangles, {needed} are needed"
            ),
            Capacity { what } => write!(f, "capacity exceeded: {what}"),
            InvalidOption { option, value } => {
                write!(f, "option {option} is out of its range: {value}")
            }
            Internal { what } => write!(
                f,
                "internal error (a bug in islets, please report it with the input): {what}"
            ),
            FeatureOff { option, feature } => write!(
                f,
                "option {option} needs feature \"{feature}\" of islets, which this build leaves out"
            ),
            SteinerCapacity {
                capacity,
                needed_at_least,
            } => write!(
                f,
                "the run needs at least {needed_at_least} added points (crossings and refinement together); the capacity is {capacity}"
            ),
        }
    }
}

#[cfg(feature = "alloc")]
impl core::error::Error for Error {}
