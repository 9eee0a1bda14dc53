//! The status codes of the C ABI and their static descriptions.
//!
//! Numbers are grouped by hundreds and never renumbered: a new code takes the next free
//! number of its group. Values reach Rust from C only as `u32` (see
//! [`islets_status_str`]); the enum itself only travels from Rust to C.

use core::ffi::{c_char, CStr};

/// The result of every fallible `islets_*` call. `ISLETS_OK` is 0; every other value is
/// an error. The numbers are part of the ABI and never change:
///
/// * 1xx: the call itself is wrong (NULL pointer, misaligned or overlapping buffer,
///   invalid option value, a struct_size not set, size overflow);
/// * 2xx: the input is invalid (the core names the item at fault in
///   `islets_error_detail`);
/// * 3xx: a buffer or capacity is too small;
/// * 4xx: `islets_validate` found a broken invariant in the given triangles;
/// * 9xx: internal failures (a caught panic, out of memory, a broken invariant, an error
///   unknown to this version of the ABI).
#[allow(non_camel_case_types)]
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum islets_status {
    /// Success.
    ISLETS_OK = 0,

    /// A required pointer argument is NULL (`islets_error_detail.argument` names it).
    ISLETS_NULL_ARGUMENT = 100,
    /// A pointer is not aligned for its type: `double` arrays to 8 bytes, `uint32_t`
    /// arrays and the workspace to 4 bytes, out-structs to their alignment.
    ISLETS_MISALIGNED = 101,
    /// An argument is out of range: a length whose byte size overflows, or buffers that
    /// overlap (an output buffer or the workspace overlapping any other buffer).
    ISLETS_BAD_ARGUMENT = 102,
    /// An `islets_options` field has an invalid value (`domain` not one of
    /// `ISLETS_DOMAIN_*`, `keep_islets`, `regions` or `no_split_segments` neither 0 nor 1,
    /// `fill` not one of `ISLETS_FILL_*`, `crossings` not one of `ISLETS_CROSSINGS_*`,
    /// `placement` not one of `ISLETS_PLACEMENT_*`, `steiner_capacity` above
    /// `ISLETS_MAX_POINTS - n_points`, `search_stack` above `ISLETS_DEFAULT_STACK`,
    /// `min_angle` neither 0 nor above 0 and below 60 degrees, `max_area` negative or
    /// NaN); `argument` names the field (`"options->min_angle"`), `value` holds it when it
    /// is a number. (ABI 2's `ISLETS_INVALID_QUALITY`, 104, for `min_angle` and
    /// `max_area`, is this status now; 104 is not used again.)
    ISLETS_INVALID_OPTION = 103,
    /// A struct's `struct_size` is not one this library accepts: 0 or below the struct's
    /// `ISLETS_*_MIN_SIZE` (the struct was not initialised: `islets_options_init` and its
    /// siblings set it), above `ISLETS_STRUCT_SIZE_MAX`, or larger than this library's
    /// struct with a non-zero byte past it (a newer header's field that this library does
    /// not know was set). `argument` names the field (`"options->struct_size"`), `got` is
    /// the size given, `needed` the smallest size accepted (for a newer header's struct:
    /// this library's size).
    ISLETS_STRUCT_SIZE = 105,

    /// More points than `ISLETS_MAX_POINTS`.
    ISLETS_TOO_MANY_POINTS = 200,
    /// Fewer than 3 distinct points.
    ISLETS_TOO_FEW_POINTS = 201,
    /// All points lie on one line.
    ISLETS_ALL_COLLINEAR = 202,
    /// A point has a NaN or infinite coordinate (`point`).
    ISLETS_NON_FINITE_COORDINATE = 203,
    /// A coordinate is outside the range where the predicates are exact (`point`,
    /// `value`).
    ISLETS_COORDINATE_OUT_OF_RANGE = 204,
    /// A hole seed is NaN, infinite or out of range (`seed`).
    ISLETS_BAD_HOLE_SEED = 205,
    /// A `*_starts` array is not non-decreasing from 0 to the number of indices
    /// (`first.kind` tells rings from breaklines, `position` is the bad entry).
    ISLETS_BAD_POLYLINE_STARTS = 206,
    /// A polyline refers to a point that does not exist (`first`, `position`, `point`).
    ISLETS_POINT_INDEX_OUT_OF_RANGE = 207,
    /// A ring has fewer than 3 distinct vertices (`first`, `got`).
    ISLETS_RING_TOO_SHORT = 208,
    /// A breakline has fewer than 2 distinct vertices (`first`).
    ISLETS_BREAKLINE_TOO_SHORT = 209,
    /// A ring has zero area or a spike (`first`).
    ISLETS_RING_DEGENERATE = 210,
    /// A ring passes through the same point twice (`first`, `point`).
    ISLETS_RING_SELF_TOUCHING = 211,
    /// Two constraint segments cross (`first`, `second`).
    ISLETS_CONSTRAINTS_CROSS = 212,
    /// Two constraint segments overlap along a piece of line (`first`, `second`).
    ISLETS_CONSTRAINTS_OVERLAP = 213,
    /// Two rings meet at a point and cross there (`first`, `second`, `point`).
    ISLETS_RINGS_CROSS = 214,

    /// The workspace is smaller than `islets_workspace_size` asks for (`needed`, `got`
    /// in bytes).
    ISLETS_WORKSPACE_TOO_SMALL = 300,
    /// An output array is too short (`needed`, `got` in triangles; for the `steiner`
    /// array, in added points).
    ISLETS_OUTPUT_TOO_SMALL = 301,
    /// A fixed capacity was exhausted: the workspace's size overflows, too many rings, a
    /// winding number too deep, the edge table full (raise `crossing_capacity`)...
    /// (`message` says which).
    ISLETS_CAPACITY_EXCEEDED = 302,
    /// The run needs more added points, crossings' and refinement's together, than
    /// `islets_options.steiner_capacity` (or, for the crossings, `crossing_capacity`)
    /// gives (`needed`: at least that many, `got`: the capacity given).
    ISLETS_STEINER_CAPACITY = 303,

    /// `islets_validate`: a triangle refers to a missing, repeated or duplicate point
    /// (`triangle`).
    ISLETS_INVALID_VERTEX = 400,
    /// `islets_validate`: a triangle is clockwise or flat (`triangle`).
    ISLETS_INVALID_ORIENTATION = 401,
    /// `islets_validate`: a directed edge is used by two triangles (`from`, `to`).
    ISLETS_INVALID_EDGE_USED_TWICE = 402,
    /// `islets_validate`: a non-constraint edge is not locally Delaunay (`from`, `to`).
    ISLETS_INVALID_NOT_DELAUNAY = 403,
    /// `islets_validate`: a ring edge is missing (`first`).
    ISLETS_INVALID_MISSING_RING_EDGE = 404,
    /// `islets_validate`: a breakline runs through a triangle (`first`).
    ISLETS_INVALID_MISSING_BREAKLINE = 405,
    /// `islets_validate`: a boundary edge lies neither on a ring nor on the convex hull
    /// (`from`, `to`).
    ISLETS_INVALID_STRAY_BOUNDARY = 406,
    /// `islets_validate`: in keep mode the triangles do not cover the convex hull
    /// (`needed` expected triangles, `got`).
    ISLETS_INVALID_HULL_NOT_COVERED = 407,

    /// A panic inside the library was caught at the boundary (a bug: please report it).
    ISLETS_PANIC = 900,
    /// The handle API could not allocate memory (`needed` bytes).
    ISLETS_OUT_OF_MEMORY = 901,
    /// A broken internal invariant: a bug in islets, never the caller's fault (`message`
    /// says which; please report it with the input).
    ISLETS_INTERNAL = 902,
    /// The core reported an error this version of the ABI does not know.
    ISLETS_UNKNOWN_ERROR = 999,
}

/// Every status, in numeric order (for tests).
#[cfg(test)]
pub const ALL: [islets_status; 37] = {
    use islets_status::*;
    [
        ISLETS_OK,
        ISLETS_NULL_ARGUMENT,
        ISLETS_MISALIGNED,
        ISLETS_BAD_ARGUMENT,
        ISLETS_INVALID_OPTION,
        ISLETS_STRUCT_SIZE,
        ISLETS_TOO_MANY_POINTS,
        ISLETS_TOO_FEW_POINTS,
        ISLETS_ALL_COLLINEAR,
        ISLETS_NON_FINITE_COORDINATE,
        ISLETS_COORDINATE_OUT_OF_RANGE,
        ISLETS_BAD_HOLE_SEED,
        ISLETS_BAD_POLYLINE_STARTS,
        ISLETS_POINT_INDEX_OUT_OF_RANGE,
        ISLETS_RING_TOO_SHORT,
        ISLETS_BREAKLINE_TOO_SHORT,
        ISLETS_RING_DEGENERATE,
        ISLETS_RING_SELF_TOUCHING,
        ISLETS_CONSTRAINTS_CROSS,
        ISLETS_CONSTRAINTS_OVERLAP,
        ISLETS_RINGS_CROSS,
        ISLETS_WORKSPACE_TOO_SMALL,
        ISLETS_OUTPUT_TOO_SMALL,
        ISLETS_CAPACITY_EXCEEDED,
        ISLETS_STEINER_CAPACITY,
        ISLETS_INVALID_VERTEX,
        ISLETS_INVALID_ORIENTATION,
        ISLETS_INVALID_EDGE_USED_TWICE,
        ISLETS_INVALID_NOT_DELAUNAY,
        ISLETS_INVALID_MISSING_RING_EDGE,
        ISLETS_INVALID_MISSING_BREAKLINE,
        ISLETS_INVALID_STRAY_BOUNDARY,
        ISLETS_INVALID_HULL_NOT_COVERED,
        ISLETS_PANIC,
        ISLETS_OUT_OF_MEMORY,
        ISLETS_INTERNAL,
        ISLETS_UNKNOWN_ERROR,
    ]
};

/// The static description of a status value (any `u32`).
pub(crate) fn describe(status: u32) -> &'static CStr {
    match status {
        0 => c"success",
        100 => c"a required pointer argument is NULL",
        101 => c"a pointer is misaligned for its type",
        102 => c"an argument is out of range or buffers overlap",
        103 => c"an option has an invalid value",
        105 => c"a struct_size is not one this library accepts",
        200 => c"too many points",
        201 => c"fewer than 3 distinct points",
        202 => c"all points are collinear",
        203 => c"a point has a NaN or infinite coordinate",
        204 => c"a coordinate is outside the exact range",
        205 => c"a hole seed is NaN, infinite or out of range",
        206 => c"a polyline starts array is invalid",
        207 => c"a polyline refers to a point that does not exist",
        208 => c"a ring has fewer than 3 distinct vertices",
        209 => c"a breakline has fewer than 2 distinct vertices",
        210 => c"a ring has zero area or a spike",
        211 => c"a ring passes through the same point twice",
        212 => c"two constraint segments cross",
        213 => c"two constraint segments overlap",
        214 => c"two rings cross at a shared point",
        300 => c"the workspace is too small",
        301 => c"an output array is too small",
        302 => c"an internal capacity was exceeded",
        303 => c"more added points are needed than the Steiner capacity",
        400 => c"invalid mesh: bad triangle vertex",
        401 => c"invalid mesh: triangle not counter-clockwise",
        402 => c"invalid mesh: directed edge used twice",
        403 => c"invalid mesh: edge not locally Delaunay",
        404 => c"invalid mesh: ring edge missing",
        405 => c"invalid mesh: breakline runs through a triangle",
        406 => c"invalid mesh: stray boundary edge",
        407 => c"invalid mesh: convex hull not covered",
        900 => c"internal error: a panic was caught",
        901 => c"out of memory",
        902 => c"internal error: a broken invariant",
        999 => c"unknown error",
        _ => c"unknown status value",
    }
}

/// Returns a static, NUL-terminated, English description of `status`.
///
/// `status` is taken as a plain integer, so any value is accepted; values that are not an
/// `islets_status` give "unknown status value".
///
/// # Returns
/// A pointer to a static string, never NULL; the caller must not free it.
///
/// # Safety
/// None: every value is valid.
#[no_mangle]
pub extern "C" fn islets_status_str(status: u32) -> *const c_char {
    describe(status).as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_status_has_its_own_description() {
        let mut seen = std::collections::HashSet::new();
        for s in ALL {
            let text = describe(s as u32);
            assert_ne!(text, c"unknown status value", "{s:?}");
            assert!(seen.insert(text), "{s:?} shares its text");
        }
        assert_eq!(describe(12345), c"unknown status value");
    }
}
