//! The options of stages a build leaves out (features `resolve` and `refine`): a clear
//! error naming the feature, or, for crossings, the named error of `Crossings::Refuse`;
//! and with the features, the same options run.

use islets::{
    sizing, triangulate_into, Crossings, Error, Fill, Input, Options, Output, Polylines, Quality,
    Segment,
};

/// A square ring crossed by a breakline from outside to inside.
const POINTS: [[f64; 2]; 7] = [
    [0.0, 0.0],
    [4.0, 0.0],
    [4.0, 4.0],
    [0.0, 4.0],
    [-1.0, 2.0],
    [2.0, 2.5],
    [2.0, 1.0],
];
const RING: [u32; 4] = [0, 1, 2, 3];
const STARTS: [u32; 2] = [0, 4];
const LINE: [u32; 2] = [4, 5];

/// Runs `options` on the square, with the breakline when `crossing`, in memory sized by
/// `islets::sizing` (exact for the build's features).
fn run(options: &Options, crossing: bool) -> Result<usize, Error> {
    let starts = [0u32, 2];
    let input = Input {
        rings: Polylines::new(&RING, &STARTS),
        breaklines: if crossing {
            Polylines::new(&LINE, &starts)
        } else {
            Polylines::EMPTY
        },
        ..Input::points(&POINTS)
    };
    let options = Options {
        steiner_capacity: 64,
        ..*options
    };
    let words = sizing::workspace_words(&input, &options)?;
    let mut workspace = vec![0u32; words];
    let m = sizing::max_triangles(POINTS.len() + 64);
    let mut triangles = vec![[0u32; 3]; m];
    let mut steiner = vec![islets::Steiner::default(); 64];
    let out = Output {
        steiner: Some(&mut steiner),
        ..Output::triangles(&mut triangles)
    };
    let summary = triangulate_into(&input, &options, &mut workspace, out)?;
    assert_eq!(summary.workspace_bytes, words * 4, "the sizing is exact");
    Ok(summary.triangles)
}

#[test]
fn the_winding_rule_needs_resolve() {
    let options = Options {
        fill: Fill::Winding,
        ..Options::DEFAULT
    };
    let got = run(&options, false);
    if cfg!(feature = "resolve") {
        assert!(got.unwrap() > 0);
    } else {
        let e = Error::FeatureOff {
            option: "fill",
            feature: "resolve",
        };
        assert_eq!(got, Err(e));
        assert_eq!(
            sizing::workspace_words(&Input::points(&POINTS), &options),
            Err(e)
        );
    }
}

#[test]
fn a_quality_needs_refine() {
    let options = Options {
        quality: Quality::angle(25.0),
        ..Options::DEFAULT
    };
    let got = run(&options, false);
    if cfg!(feature = "refine") {
        assert!(got.unwrap() > 0);
    } else {
        assert_eq!(
            got,
            Err(Error::FeatureOff {
                option: "quality",
                feature: "refine",
            })
        );
    }
}

#[test]
fn crossings_are_refused_without_resolve() {
    let refused = run(
        &Options {
            crossings: Crossings::Refuse,
            ..Options::DEFAULT
        },
        true,
    );
    let first = |e: Result<usize, Error>| match e {
        Err(Error::ConstraintsCross { first, second }) => (first, second),
        other => panic!("not a crossing error: {other:?}"),
    };
    let (a, b): (Segment, Segment) = first(refused);
    assert_ne!(a, b);
    let resolved = run(&Options::DEFAULT, true);
    if cfg!(feature = "resolve") {
        assert!(resolved.unwrap() > 0);
    } else {
        // The same error as `Crossings::Refuse`.
        assert_eq!(first(resolved), (a, b));
    }
    // Clean input runs in every build.
    assert!(run(&Options::DEFAULT, false).unwrap() > 0);
}
