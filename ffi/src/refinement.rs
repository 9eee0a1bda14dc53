//! Refinement's choices beyond `islets_options`: under `libislets.so.2` no public struct
//! may grow (README, "ABI policy"), so they come in a struct of their own, taken by
//! `islets_triangulate_refined` (the handle path) and `islets_triangulate_into_refined`
//! (the firmware path).

use islets::{Options, Placement};

use crate::detail::Failure;
use crate::input::invalid_option;

/// `islets_refinement.placement`: a triangle below the angle bound gets its
/// circumcenter, or its off-center when that is nearer its shortest edge, as Triangle
/// (the default, and what `islets_triangulate` and `islets_triangulate_into` do).
pub const ISLETS_PLACEMENT_OFF_CENTER: u32 = 0;
/// `islets_refinement.placement`: the point of its shortest edge's petal whose cavity
/// makes the fewest new triangles below the bound, among 10 (after Erten and Üngör's
/// locally optimal Steiner points): on the GSHHG coastlines and a lake district 0.66 to
/// 0.98 of the default's added points, in 1.2 to 1.5 times its time (README, "Quality
/// refinement"). It needs no more workspace than the default.
pub const ISLETS_PLACEMENT_PETAL: u32 = 1;

/// How quality refinement places its points. Input only, owned by the caller. A
/// zero-initialised struct, or a NULL pointer, means the defaults (what
/// `islets_triangulate` does). Every field is checked: a value out of range gives
/// `ISLETS_INVALID_OPTION` naming it in `islets_error_detail.argument`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
#[allow(non_camel_case_types)]
pub struct islets_refinement {
    /// Input: where a triangle below the angle bound gets its point:
    /// `ISLETS_PLACEMENT_OFF_CENTER` (0) or `ISLETS_PLACEMENT_PETAL` (1). The petal needs
    /// the angle criterion or the area one (`islets_options.min_angle` or `max_area`),
    /// else `ISLETS_INVALID_OPTION`, as a choice that would do nothing.
    pub placement: u32,
}

/// `opts` with the choices of `r` (NULL: the defaults).
pub(crate) fn refinement_in(
    r: Option<&islets_refinement>,
    opts: Options,
) -> Result<Options, Failure> {
    let Some(r) = r else {
        return Ok(opts);
    };
    let placement = match r.placement {
        ISLETS_PLACEMENT_OFF_CENTER => Placement::OffCenter,
        ISLETS_PLACEMENT_PETAL => Placement::Petal,
        other => {
            return Err(invalid_option(
                c"refinement->placement",
                format_args!("{other} is not 0 (off-center) or 1 (petal)"),
            ))
        }
    };
    if placement == Placement::Petal && !opts.quality.is_on() {
        return Err(invalid_option(
            c"refinement->placement",
            format_args!(
                "1 (petal) needs quality refinement: options->min_angle or \
                 options->max_area"
            ),
        ));
    }
    let mut opts = opts;
    opts.quality.placement = placement;
    Ok(opts)
}
