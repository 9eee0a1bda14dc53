//! Refinement's choices beyond `islets_options`: under `libislets.so.2` no public struct
//! may grow (README, "ABI policy"), so they come in a struct of their own, taken by
//! `islets_triangulate_refined` (the handle path) and `islets_triangulate_into_refined`
//! (the firmware path).

use islets::{Options, Placement};

use crate::detail::Failure;
use crate::input::invalid_option;

/// `islets_refinement.placement`: a triangle below the angle bound gets its
/// circumcenter, or its off-center when that is nearer its shortest edge, as Triangle
/// (the C default, and what `islets_triangulate` and `islets_triangulate_into` do: 0
/// keeps the meaning it had in islets 0.3 under `libislets.so.2`, while the Rust, CLI
/// and Python default became `ISLETS_PLACEMENT_FARTHEST`'s point in islets 0.4).
pub const ISLETS_PLACEMENT_OFF_CENTER: u32 = 0;
/// `islets_refinement.placement`: the point of its shortest edge's petal whose cavity
/// makes the fewest new triangles below the bound, among 10 (after Erten and Üngör's
/// locally optimal Steiner points): on the GSHHG coastlines and a lake district 0.66 to
/// 0.98 of the off-center's added points, in 1.2 to 1.5 times its time (README,
/// "Quality refinement"). It needs no more workspace than the off-center.
pub const ISLETS_PLACEMENT_PETAL: u32 = 1;
/// `islets_refinement.placement`: of its usual point (the circumcenter or off-center, as
/// `ISLETS_PLACEMENT_OFF_CENTER`) and five points of its shortest edge's petal, the one
/// farthest from the six vertices around the triangle (its corners and the apexes across
/// its edges): on the GSHHG coastlines and a lake district 0.77 to 0.98 of the
/// off-center's added points, in fewer instructions (README, "Quality refinement"). It
/// needs no more workspace than the off-center. The recommended choice: the default of
/// the other bindings, and the one that adds at most 0.85 of Triangle `pq30`'s points on
/// every input of `benches/run.sh`.
pub const ISLETS_PLACEMENT_FARTHEST: u32 = 2;

/// How quality refinement places its points. Input only, owned by the caller. A
/// zero-initialised struct, or a NULL pointer, means the defaults (what
/// `islets_triangulate` does). Every field is checked: a value out of range gives
/// `ISLETS_INVALID_OPTION` naming it in `islets_error_detail.argument`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
#[allow(non_camel_case_types)]
pub struct islets_refinement {
    /// Input: where a triangle below the angle bound gets its point:
    /// `ISLETS_PLACEMENT_OFF_CENTER` (0), `ISLETS_PLACEMENT_PETAL` (1) or
    /// `ISLETS_PLACEMENT_FARTHEST` (2). The petal and the farthest point need the angle
    /// criterion or the area one (`islets_options.min_angle` or `max_area`), else
    /// `ISLETS_INVALID_OPTION`, as a choice that would do nothing.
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
        ISLETS_PLACEMENT_FARTHEST => Placement::Farthest,
        other => {
            return Err(invalid_option(
                c"refinement->placement",
                format_args!("{other} is not 0 (off-center), 1 (petal) or 2 (farthest)"),
            ))
        }
    };
    if !opts.quality.is_on() {
        let chosen = match placement {
            Placement::OffCenter => None,
            Placement::Petal => Some("1 (petal)"),
            Placement::Farthest => Some("2 (farthest)"),
        };
        if let Some(chosen) = chosen {
            return Err(invalid_option(
                c"refinement->placement",
                format_args!(
                    "{chosen} needs quality refinement: options->min_angle or \
                     options->max_area"
                ),
            ));
        }
    }
    let mut opts = opts;
    opts.quality.placement = placement;
    Ok(opts)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The status, the argument named and the message of `refinement_in`'s failure.
    fn refused(placement: u32, opts: Options) -> (crate::islets_status, String, String) {
        refinement_in(Some(&islets_refinement { placement }), opts)
            .unwrap_err()
            .parts()
    }

    fn refined() -> Options {
        Options {
            quality: islets::Quality::angle(30.0),
            ..Options::DEFAULT
        }
    }

    #[test]
    fn every_placement_is_converted() {
        for (value, want) in [
            (ISLETS_PLACEMENT_OFF_CENTER, Placement::OffCenter),
            (ISLETS_PLACEMENT_PETAL, Placement::Petal),
            (ISLETS_PLACEMENT_FARTHEST, Placement::Farthest),
        ] {
            let r = islets_refinement { placement: value };
            let got = refinement_in(Some(&r), refined()).unwrap();
            assert_eq!(got.quality.placement, want, "placement {value}");
            assert_eq!(
                got,
                Options {
                    quality: islets::Quality {
                        placement: want,
                        ..refined().quality
                    },
                    ..refined()
                }
            );
        }
        // NULL: the options as they are; a zeroed struct: the off-center (`C_PLACEMENT`),
        // whatever they had.
        assert_eq!(refinement_in(None, refined()).unwrap(), refined());
        let zero = islets_refinement::default();
        let got = refinement_in(Some(&zero), Options::DEFAULT).unwrap();
        assert_eq!(got.quality.placement, crate::input::C_PLACEMENT);
        assert_eq!(got.quality.placement, Placement::OffCenter);
    }

    #[test]
    fn a_bad_placement_names_the_field() {
        let (status, arg, msg) = refused(3, refined());
        assert_eq!(status, crate::islets_status::ISLETS_INVALID_OPTION);
        assert_eq!(arg, "refinement->placement");
        assert_eq!(
            msg,
            "refinement->placement: 3 is not 0 (off-center), 1 (petal) or 2 (farthest)"
        );
        for (value, name) in [
            (ISLETS_PLACEMENT_PETAL, "1 (petal)"),
            (ISLETS_PLACEMENT_FARTHEST, "2 (farthest)"),
        ] {
            let (status, arg, msg) = refused(value, Options::DEFAULT);
            assert_eq!(status, crate::islets_status::ISLETS_INVALID_OPTION);
            assert_eq!(arg, "refinement->placement");
            assert_eq!(
                msg,
                format!(
                    "refinement->placement: {name} needs quality refinement: \
                     options->min_angle or options->max_area"
                )
            );
        }
    }
}
