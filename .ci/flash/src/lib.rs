//! The flash-size probe (`.ci/flash.sh`): one exported function that triangulates into
//! caller-provided memory, as firmware would call the core. Its options come from the
//! caller at run time, so that every stage the build has stays reachable and nothing is
//! left out because a constant made it dead.
#![no_std]

use islets::{Crossings, Domain, Fill, Input, Options, Output, Polylines, Quality, Steiner};

/// Firmware decides what a panic does; here it stops.
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// Flag bits of [`flash_triangulate`]'s `flags`.
const HOLE_SEEDS: u32 = 1;
const KEEP_ISLETS: u32 = 2;
const REFUSE: u32 = 4;
const WINDING: u32 = 8;

/// Triangulates `n_points` points with the rings `indices`/`starts` into `workspace`
/// (`workspace_len` words), `triangles` and `steiner`. `flags` picks the domain, mode,
/// crossings and fill rule; `min_angle` above 0 refines. Returns the triangles written,
/// or -1 on error.
///
/// # Safety
/// Every pointer is valid for its length, and the buffers do not overlap.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn flash_triangulate(
    points: *const [f64; 2],
    n_points: usize,
    indices: *const u32,
    n_indices: usize,
    starts: *const u32,
    n_starts: usize,
    workspace: *mut u32,
    workspace_len: usize,
    triangles: *mut [u32; 3],
    triangles_len: usize,
    steiner: *mut Steiner,
    steiner_len: usize,
    flags: u32,
    min_angle: f64,
) -> isize {
    // SAFETY: the caller's contract above.
    let (points, indices, starts, workspace, triangles, steiner) = unsafe {
        (
            core::slice::from_raw_parts(points, n_points),
            core::slice::from_raw_parts(indices, n_indices),
            core::slice::from_raw_parts(starts, n_starts),
            core::slice::from_raw_parts_mut(workspace, workspace_len),
            core::slice::from_raw_parts_mut(triangles, triangles_len),
            core::slice::from_raw_parts_mut(steiner, steiner_len),
        )
    };
    let input = Input {
        rings: Polylines::new(indices, starts),
        ..Input::points(points)
    };
    let on = |bit: u32| flags & bit != 0;
    let options = Options {
        domain: if on(HOLE_SEEDS) {
            Domain::HoleSeeds
        } else {
            Domain::Nesting
        },
        keep_islets: on(KEEP_ISLETS),
        crossings: if on(REFUSE) {
            Crossings::Refuse
        } else {
            Crossings::Resolve
        },
        fill: if on(WINDING) {
            Fill::Winding
        } else {
            Fill::EvenOdd
        },
        quality: if min_angle > 0.0 {
            Quality::angle(min_angle)
        } else {
            Quality::OFF
        },
        steiner_capacity: steiner_len,
        ..Options::DEFAULT
    };
    let out = Output {
        steiner: Some(steiner),
        ..Output::triangles(triangles)
    };
    match islets::triangulate_into(&input, &options, workspace, out) {
        Ok(summary) => summary.triangles as isize,
        Err(_) => -1,
    }
}
