//! `islets_validate`: the core's invariant checker (`islets::check::check`) for C.

use islets::{Error, Polyline, Polylines};

use crate::detail::{islets_error_detail, Failure};
use crate::input::{self, islets_input, islets_options};
use crate::status::islets_status;

/// The checker indexes points by the polylines' entries, so they must be well formed
/// first: the same checks, and the same errors, as the core's input validation.
fn polylines_in_range(set: &Polylines, breaklines: bool, n: usize) -> Result<(), Error> {
    let bad = |position: usize| Error::BadPolylineStarts {
        breaklines,
        position: position as u32,
    };
    if set.starts.is_empty() {
        return if set.indices.is_empty() {
            Ok(())
        } else {
            Err(bad(0))
        };
    }
    if set.starts[0] != 0 {
        return Err(bad(0));
    }
    for i in 1..set.starts.len() {
        if set.starts[i] < set.starts[i - 1] || set.starts[i] as usize > set.indices.len() {
            return Err(bad(i));
        }
    }
    if set.starts[set.starts.len() - 1] as usize != set.indices.len() {
        return Err(bad(set.starts.len() - 1));
    }
    for k in 0..set.len() {
        let polyline = if breaklines {
            Polyline::Breakline(k as u32)
        } else {
            Polyline::Ring(k as u32)
        };
        for (position, &index) in set.get(k).unwrap_or(&[]).iter().enumerate() {
            if index as usize >= n {
                return Err(Error::PointIndexOutOfRange {
                    polyline,
                    position: position as u32,
                    index,
                });
            }
        }
    }
    Ok(())
}

/// Checks `triangles` as the output of triangulating `input` with `options`, with the
/// same invariant checker the library's own tests use: vertices exist, are distinct and
/// are first occurrences of duplicates; triangles are counter-clockwise; every directed
/// edge is used once; non-constraint edges are locally Delaunay (exact incircle); every
/// ring edge and breakline is present; every boundary edge lies on a ring or the convex
/// hull; in keep mode (`ISLETS_DOMAIN_CONVEX_HULL` or `ISLETS_DOMAIN_HOLE_SEEDS`) the
/// triangles cover the convex hull. It knows only the input points: a triangle using an
/// added point (vertex `n_points` or above) is `ISLETS_INVALID_VERTEX`.
///
/// * `input`: required; `options`: NULL for the defaults;
/// * `triangles`, `n_triangles`: the triangles to check (NULL allowed when 0), owned by
///   the caller and only read;
/// * `out_detail`: optional, filled on failure (for a broken invariant, `triangle`,
///   `from`/`to` or `first` name the item at fault).
///
/// This call allocates (hash tables proportional to the input); it is a desktop and
/// test tool, not part of the firmware path.
///
/// # Returns
/// `ISLETS_OK` when every invariant holds; a 4xx status naming the first broken
/// invariant; `ISLETS_BAD_POLYLINE_STARTS` or `ISLETS_POINT_INDEX_OUT_OF_RANGE` for
/// malformed polylines; a 1xx status for a bad argument (`ISLETS_STRUCT_SIZE` for a bad
/// `struct_size`).
///
/// # Safety
/// `input` must be NULL or point to an `islets_input` readable for its `struct_size`
/// whose arrays are valid for their lengths; `options` NULL or readable for its
/// `struct_size`; `triangles` NULL or valid for reading `n_triangles` triangles;
/// `out_detail` NULL or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn islets_validate(
    input: *const islets_input,
    options: *const islets_options,
    triangles: *const [u32; 3],
    n_triangles: usize,
    out_detail: *mut islets_error_detail,
) -> islets_status {
    let result = crate::run(|| {
        // SAFETY: `input` and `options` are NULL or valid (caller contract).
        let (borrowed, opts) = unsafe { input::arguments(input, options)? };
        // SAFETY: `triangles` is valid for `n_triangles` reads (caller contract).
        let tris = unsafe { input::slice_in(triangles, n_triangles, c"triangles")? };
        let inp = &borrowed.input;
        let n = inp.points.len();
        polylines_in_range(&inp.rings, false, n)
            .and_then(|()| polylines_in_range(&inp.breaklines, true, n))
            .map_err(|e| Failure::from_error(&e))?;
        islets::check::check(inp, &opts, tris).map_err(|v| Failure::from_violation(&v))
    });
    // SAFETY: `out_detail` is NULL or writable (caller contract).
    unsafe { crate::finish(out_detail, result) }
}
