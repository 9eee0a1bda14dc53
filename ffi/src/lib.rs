//! # islets-ffi: the C ABI of `islets`
//!
//! This crate builds `libislets.a` and `libislets.so`; `include/islets.h` is generated
//! from it by cbindgen (`c_tests/gen_header.sh`). All the `unsafe` of the project lives
//! here, each block with a `// SAFETY:` comment.
//!
//! Conventions (after rustls-ffi):
//! * every fallible function returns an `islets_status` (`ISLETS_OK` = 0); its outputs
//!   go through trailing out-parameters, written only on success; an optional trailing
//!   `islets_error_detail *` is filled only on failure;
//! * every pointer is checked for NULL and alignment; a buffer is followed by its
//!   length or capacity; `islets_mesh_free(NULL)` is a no-op; the library never frees
//!   what it did not allocate;
//! * values from C arrive as integers and are converted (never transmuted into a Rust
//!   enum or `bool`);
//! * no panic crosses the boundary: every entry point runs under `catch_unwind` and a
//!   caught panic is `ISLETS_PANIC`;
//! * the structs that grow (`islets_input`, `islets_options`, `islets_output`,
//!   `islets_summary`) begin with `size_t struct_size`, which the caller sets with the
//!   header's `islets_*_init` (module `sized`: the library reads and writes only what the
//!   caller's header has).
//!
//! Two ways to triangulate, with the same options (placement and threads among them):
//! * the firmware path, [`islets_triangulate_into`]: everything in caller memory (a
//!   workspace of [`islets_workspace_size`] bytes, the arrays of an `islets_output`), no
//!   allocator call with `threads` 1;
//! * the desktop path, [`islets_triangulate`]: an opaque `islets_mesh` handle owning its
//!   arrays, read through accessors and released with [`islets_mesh_free`], sized by the
//!   core's one retry loop (`islets::sizing::with_room`).
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(clippy::undocumented_unsafe_blocks)]
#![warn(missing_docs)]
// A `Failure` (status + detail with its message buffer) travels by value on purpose: the
// firmware path must not allocate, so it cannot be boxed.
#![allow(clippy::result_large_err)]

mod detail;
mod firmware;
mod input;
mod mesh;
mod sized;
mod status;
mod steiner;
mod validate;

use core::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

pub use detail::{
    islets_error_detail, islets_segment_ref, ISLETS_MESSAGE_BYTES, ISLETS_NO_INDEX,
    ISLETS_POLYLINE_BREAKLINE, ISLETS_POLYLINE_NONE, ISLETS_POLYLINE_RING,
};
pub use firmware::{
    islets_max_triangles, islets_output, islets_summary, islets_triangulate_into,
    islets_workspace_bound, islets_workspace_size, ISLETS_MAX_POINTS, ISLETS_OUTPUT_MIN_SIZE,
    ISLETS_SUMMARY_MIN_SIZE,
};
pub use input::{
    islets_input, islets_options, ISLETS_CROSSINGS_REFUSE, ISLETS_CROSSINGS_RESOLVE,
    ISLETS_DEFAULT_STACK, ISLETS_DOMAIN_CONVEX_HULL, ISLETS_DOMAIN_HOLE_SEEDS,
    ISLETS_DOMAIN_NESTING, ISLETS_FILL_EVEN_ODD, ISLETS_FILL_WINDING, ISLETS_INPUT_MIN_SIZE,
    ISLETS_OPTIONS_MIN_SIZE, ISLETS_PLACEMENT_FARTHEST, ISLETS_PLACEMENT_OFF_CENTER,
    ISLETS_PLACEMENT_PETAL,
};
pub use mesh::{
    islets_mesh, islets_mesh_depths, islets_mesh_free, islets_mesh_regions, islets_mesh_steiner,
    islets_mesh_steiner_count, islets_mesh_summary, islets_mesh_triangle_count,
    islets_mesh_triangles, islets_triangulate,
};
pub use sized::ISLETS_STRUCT_SIZE_MAX;
pub use status::{islets_status, islets_status_str};
pub use steiner::islets_steiner;
pub use validate::islets_validate;

use detail::Failure;
use status::islets_status::*;

/// The ABI's major version: the SONAME is `libislets.so.3`. It changes only with a
/// break (README, "ABI policy"); the `ISLETS_VERSION_*` numbers are the crate's.
pub const ISLETS_ABI_MAJOR: u32 = 3;

/// Major version of the library this header belongs to.
pub const ISLETS_VERSION_MAJOR: u32 = 0;
/// Minor version of the library this header belongs to.
pub const ISLETS_VERSION_MINOR: u32 = 5;
/// Patch version of the library this header belongs to.
pub const ISLETS_VERSION_PATCH: u32 = 0;

/// Returns the version of the linked library as a static NUL-terminated string
/// `"MAJOR.MINOR.PATCH"`. Compare it with the `ISLETS_VERSION_*` macros of the header
/// to detect a header/library mismatch.
///
/// # Returns
/// A pointer to a static string, never NULL; the caller must not free it.
///
/// # Safety
/// None: the function takes no argument.
#[no_mangle]
pub extern "C" fn islets_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// Runs an entry point body, turning a panic into an `ISLETS_PANIC` failure.
pub(crate) fn run(body: impl FnOnce() -> Result<(), Failure>) -> Result<(), Failure> {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|_| Err(Failure::new(ISLETS_PANIC)))
}

/// The status of a result, for entry points without a detail out-parameter.
pub(crate) fn status_of(result: Result<(), Failure>) -> islets_status {
    result.err().map_or(ISLETS_OK, |f| f.status)
}

/// The status of a result; on failure also writes the detail when `detail` is non-NULL
/// and aligned.
///
/// # Safety
/// `detail` must be NULL or valid for writing one `islets_error_detail`.
pub(crate) unsafe fn finish(
    detail: *mut islets_error_detail,
    result: Result<(), Failure>,
) -> islets_status {
    let Err(failure) = result else {
        return ISLETS_OK;
    };
    if !detail.is_null() && detail.is_aligned() {
        // SAFETY: non-NULL and aligned (checked); the caller guarantees it is valid for
        // writing one `islets_error_detail`, which is plain data (`write` drops nothing).
        unsafe { detail.write(failure.detail) };
    }
    failure.status
}

/// Runs an infallible entry point body, returning `fallback` if it panics.
pub(crate) fn quiet<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::ffi::CStr;

    #[test]
    fn version_constants_match_the_crate() {
        let v = |s: &str| s.parse::<u32>().unwrap();
        assert_eq!(ISLETS_VERSION_MAJOR, v(env!("CARGO_PKG_VERSION_MAJOR")));
        assert_eq!(ISLETS_VERSION_MINOR, v(env!("CARGO_PKG_VERSION_MINOR")));
        assert_eq!(ISLETS_VERSION_PATCH, v(env!("CARGO_PKG_VERSION_PATCH")));
        // SAFETY: `islets_version` returns a static NUL-terminated string.
        let s = unsafe { CStr::from_ptr(islets_version()) };
        assert_eq!(s.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
    }

    #[test]
    fn the_abi_major_is_the_sonames() {
        // ffi/Cargo.toml, [package.metadata.capi.library] version: its major is the SONAME.
        let toml = include_str!("../Cargo.toml");
        let library = toml
            .split("[package.metadata.capi.library]")
            .nth(1)
            .unwrap();
        let version = library
            .lines()
            .find_map(|l| l.strip_prefix("version = \""))
            .unwrap();
        let major = version.split('.').next().unwrap();
        assert_eq!(major.parse::<u32>().unwrap(), ISLETS_ABI_MAJOR);
    }

    #[test]
    fn a_panic_becomes_a_status_and_a_detail() {
        let mut d = core::mem::MaybeUninit::<islets_error_detail>::uninit();
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        // SAFETY: `d` is valid for writing one detail.
        let s = unsafe { finish(d.as_mut_ptr(), run(|| panic!("boom"))) };
        assert_eq!(s, ISLETS_PANIC);
        // SAFETY: `guard` wrote the detail on failure.
        let d = unsafe { d.assume_init() };
        assert_eq!(d.status, ISLETS_PANIC as u32);
        let s = status_of(run(|| panic!("boom")));
        assert_eq!(s, ISLETS_PANIC);
        assert_eq!(quiet(7, || panic!("boom")), 7);
        std::panic::set_hook(prev);
    }
}
