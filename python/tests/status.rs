//! `src/status.rs` (the C status name of each core error, raised as
//! `IsletsError.status`) against the C ABI: every core error is provoked by a real input,
//! and the name the table gives it must be a status of `islets_status` in
//! `include/islets.h`, and the very status the C ABI's `Failure::from_error`
//! (`ffi/src/detail.rs`) gives the same error; every input and size status of the header
//! (2xx, 3xx) and every error of the C table must be reached. The binding does not link
//! the C ABI (`islets-ffi`): the header and the C table, read as text, are the contract
//! the names follow.
//! Run by `python/ci.sh` (`cargo test --manifest-path python/Cargo.toml`).

#[path = "../src/status.rs"]
mod status;

use std::collections::BTreeMap;
use std::num::NonZeroUsize;

use islets::sizing::{self, MAX_POINTS};
use islets::{Crossings, Domain, Error, Input, Options, Output, PolylineSet, DEFAULT_STACK};

/// The statuses of `enum islets_status` in `include/islets.h`: name to number.
fn header_statuses() -> BTreeMap<String, u32> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../include/islets.h");
    let text = std::fs::read_to_string(path).expect("include/islets.h");
    let body = text
        .split_once("enum islets_status")
        .and_then(|(_, rest)| rest.split_once("};"))
        .map(|(body, _)| body)
        .expect("enum islets_status in the header");
    let statuses: BTreeMap<String, u32> = body
        .lines()
        .filter_map(|line| {
            let (name, value) = line.trim().trim_end_matches(',').split_once(" = ")?;
            Some((
                name.starts_with("ISLETS_").then_some(name)?.to_string(),
                value.parse().ok()?,
            ))
        })
        .collect();
    assert!(statuses.len() > 30, "{statuses:?}");
    statuses
}

/// The C ABI's status of each core error: the match of `Failure::from_error` in
/// `ffi/src/detail.rs`, core variant name (`"_"`: any other) to status name.
fn c_statuses() -> BTreeMap<String, String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../ffi/src/detail.rs");
    let text = std::fs::read_to_string(path).expect("ffi/src/detail.rs");
    let body = text
        .split_once("pub fn from_error(")
        .and_then(|(_, rest)| rest.split_once("let status = match e {"))
        .and_then(|(_, rest)| rest.split_once("};"))
        .map(|(body, _)| body)
        .expect("the status match of Failure::from_error in ffi/src/detail.rs");
    let table: BTreeMap<String, String> = body
        .lines()
        .filter_map(|line| {
            let (arm, status) = line.trim().trim_end_matches(',').split_once(" => ")?;
            let variant = match arm.strip_prefix("Error::") {
                Some(v) => v.split([' ', '{']).next()?.to_string(),
                None if arm == "_" => arm.to_string(),
                None => return None,
            };
            Some((
                variant,
                status.starts_with("ISLETS_").then_some(status)?.to_string(),
            ))
        })
        .collect();
    assert!(table.len() > 20, "{table:?}");
    assert_eq!(table["_"], "ISLETS_UNKNOWN_ERROR", "{table:?}");
    table
}

/// The name of a core error's variant (`TooFewPoints`).
fn variant(e: &Error) -> String {
    format!("{e:?}")
        .chars()
        .take_while(char::is_ascii_alphanumeric)
        .collect()
}

#[derive(Default)]
struct Case {
    points: Vec<[f64; 2]>,
    rings: Vec<Vec<u32>>,
    breaklines: Vec<Vec<u32>>,
    seeds: Vec<[f64; 2]>,
    hole_seeds: bool,
    /// Replaces the ring starts (a malformed array).
    ring_starts: Option<Vec<u32>>,
}

impl Case {
    fn add(&mut self, p: [f64; 2]) -> u32 {
        self.points.push(p);
        self.points.len() as u32 - 1
    }

    fn square(&mut self, x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<u32> {
        vec![
            self.add([x0, y0]),
            self.add([x1, y0]),
            self.add([x1, y1]),
            self.add([x0, y1]),
        ]
    }

    fn options(&self) -> Options<'static> {
        Options {
            domain: if self.hole_seeds {
                Domain::HoleSeeds
            } else {
                Domain::Nesting
            },
            keep_islets: false,
            // Crossings refused: the named errors, not added points.
            crossings: Crossings::Refuse,
            ..Options::DEFAULT
        }
    }

    /// The core's error for this input.
    fn error(&self) -> Error {
        let rings = PolylineSet::from_slices(&self.rings);
        let lines = PolylineSet::from_slices(&self.breaklines);
        let ring_starts = self.ring_starts.clone().unwrap_or(rings.starts.clone());
        let input = Input {
            points: &self.points,
            rings: islets::Polylines::new(&rings.indices, &ring_starts),
            breaklines: lines.as_polylines(),
            hole_seeds: &self.seeds,
            z: &[],
        };
        islets::triangulate(&input, &self.options()).unwrap_err()
    }
}

/// The core's error for two crossing breaklines on the firmware path with a Steiner
/// capacity of 0.
fn steiner_capacity_error() -> Error {
    let pts = [[0.0, 0.0], [2.0, 2.0], [0.0, 2.0], [2.0, 0.0]];
    let lines = [0u32, 1, 2, 3];
    let starts = [0u32, 2, 4];
    let input = Input {
        breaklines: islets::Polylines::new(&lines, &starts),
        ..Input::points(&pts)
    };
    let opts = Options::default();
    let words = sizing::workspace_words(&input, &opts).unwrap();
    let mut ws = vec![0u32; words];
    let mut tris = vec![[0u32; 3]; 8];
    islets::triangulate_into(&input, &opts, &mut ws, Output::triangles(&mut tris)).unwrap_err()
}

/// The statuses of the header whose number says "invalid input" (2xx) or "too small"
/// (3xx): the statuses a core error about its input can map to.
fn input_statuses(header: &BTreeMap<String, u32>) -> Vec<String> {
    header
        .iter()
        .filter(|(_, &n)| (200..400).contains(&n))
        .map(|(name, _)| name.clone())
        .collect()
}

#[test]
fn every_core_error_has_the_c_abi_status_name() {
    let header = header_statuses();
    let c_table = c_statuses();
    let mut variants: Vec<String> = Vec::new();
    // The name is the header's and the C ABI's for the same error.
    let mut same_as_c = |core: &Error| {
        let name = status::name(core);
        assert!(
            header.contains_key(name),
            "{core:?}: {name} is not in the header"
        );
        let v = variant(core);
        let want = c_table
            .get(&v)
            .unwrap_or_else(|| panic!("{v} is not in the C table"));
        assert_eq!(name, want, "{core:?}: the C ABI reports {want}");
        variants.push(v);
        name
    };
    let mut checked: Vec<String> = Vec::new();
    let mut check = |core: Error| {
        let name = same_as_c(&core);
        checked.push(name.to_string());
    };
    let base = |pts: &[[f64; 2]]| Case {
        points: pts.to_vec(),
        ..Case::default()
    };
    let tri = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0]];

    let e = base(&tri[..2]).error();
    assert!(matches!(e, Error::TooFewPoints { .. }));
    check(e);
    let e = base(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).error();
    assert_eq!(e, Error::AllCollinear);
    check(e);
    let e = base(&[[0.0, 0.0], [1.0, 0.0], [f64::NAN, 1.0]]).error();
    assert!(matches!(e, Error::NonFiniteCoordinate { point: 2 }));
    check(e);
    let e = base(&[[0.0, 0.0], [1.0, 0.0], [1e300, 1.0]]).error();
    assert!(matches!(e, Error::CoordinateOutOfRange { point: 2, .. }));
    check(e);

    let mut c = base(&tri);
    c.rings = vec![vec![0, 1, 3, 2]];
    c.seeds = vec![[f64::NAN, 1.0]];
    c.hole_seeds = true;
    let e = c.error();
    assert!(matches!(e, Error::BadHoleSeed { seed: 0 }));
    check(e);

    let mut c = base(&tri);
    c.rings = vec![vec![0, 1, 3, 2]];
    c.ring_starts = Some(vec![0, 9]);
    let e = c.error();
    assert!(matches!(e, Error::BadPolylineStarts { .. }));
    check(e);

    let mut c = base(&tri);
    c.rings = vec![vec![0, 1, 9]];
    let e = c.error();
    assert!(matches!(e, Error::PointIndexOutOfRange { index: 9, .. }));
    check(e);

    let mut c = base(&tri);
    c.rings = vec![vec![0, 1, 0]];
    let e = c.error();
    assert!(matches!(e, Error::RingTooShort { ring: 0, .. }));
    check(e);

    let mut c = base(&tri);
    c.breaklines = vec![vec![2, 2]];
    let e = c.error();
    assert!(matches!(e, Error::BreaklineTooShort { breakline: 0 }));
    check(e);

    // A figure eight through one point.
    let mut c = Case::default();
    let a = c.square(0.0, 0.0, 10.0, 10.0);
    c.add([20.0, 20.0]);
    let m = c.add([20.0, 5.0]);
    let n = c.add([20.0, 0.0]);
    c.rings = vec![vec![a[0], a[1], a[2], m, n, a[1], a[3]]];
    let e = c.error();
    assert!(
        matches!(e, Error::RingSelfTouching { ring: 0, .. }),
        "{e:?}"
    );
    check(e);

    let mut c = Case::default();
    let a = c.square(0.0, 0.0, 10.0, 10.0);
    let b = c.square(5.0, 5.0, 15.0, 15.0);
    c.rings = vec![a.clone(), b];
    let e = c.error();
    assert!(matches!(e, Error::ConstraintsCross { .. }), "{e:?}");
    check(e);
    c.rings = vec![a.clone(), a];
    let e = c.error();
    assert!(matches!(e, Error::ConstraintsOverlap { .. }), "{e:?}");
    check(e);

    // Two squares whose edges cross exactly at two scattered points.
    let mut c = Case::default();
    let outer = c.square(-20.0, -20.0, 30.0, 30.0);
    c.add([10.0, 5.0]);
    c.add([5.0, 0.0]);
    let a = c.square(0.0, 0.0, 10.0, 10.0);
    let b = c.square(5.0, -5.0, 15.0, 5.0);
    c.rings = vec![outer, a, b];
    let e = c.error();
    assert!(matches!(e, Error::RingsCross { .. }), "{e:?}");
    check(e);

    // Sizes: the workspace and the output arrays of the firmware path.
    let pts = tri.to_vec();
    let input = Input::points(&pts);
    let opts = Options::default();
    let words = sizing::workspace_words_bound(pts.len(), 0).unwrap();
    let into = |ws_words: usize, cap: usize| {
        let mut ws = vec![0u32; ws_words];
        let mut tris = vec![[0u32; 3]; cap];
        let out = Output {
            triangles: &mut tris,
            regions: None,
            depths: None,
            steiner: None,
        };
        islets::triangulate_into(&input, &opts, &mut ws, out).unwrap_err()
    };
    let e = into(words - 1, 8);
    assert!(matches!(e, Error::WorkspaceTooSmall { .. }), "{e:?}");
    check(e);
    let e = into(words, 1);
    assert!(matches!(e, Error::OutputTooSmall { .. }), "{e:?}");
    check(e);

    // Two crossing breaklines with no room for the added point.
    let e = steiner_capacity_error();
    assert!(matches!(e, Error::SteinerCapacity { .. }), "{e:?}");
    check(e);

    let e = sizing::workspace_bytes_bound(10, usize::MAX).unwrap_err();
    assert!(matches!(e, Error::Capacity { .. }), "{e:?}");
    check(e);
    let e = sizing::workspace_bytes_bound(MAX_POINTS + 1, 0).unwrap_err();
    assert!(matches!(e, Error::TooManyPoints { .. }), "{e:?}");
    check(e);

    // A refinement criterion out of range: ABI 3's status for any option (ABI 2's
    // ISLETS_INVALID_QUALITY is gone), the Python argument as the detail's option.
    for (min_angle, max_area, argument) in [
        (Some(75.0), None, "quality"),
        (Some(f64::NAN), None, "quality"),
        (Some(30.0), Some(-1.0), "max_area"),
    ] {
        let pts = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0]];
        let quality = islets::Quality {
            min_angle,
            max_area,
            ..islets::Quality::OFF
        };
        let opts = Options {
            quality,
            ..Options::DEFAULT
        };
        let e = islets::triangulate(&Input::points(&pts), &opts).unwrap_err();
        let Error::InvalidOption { option, .. } = e else {
            panic!("{e:?}")
        };
        assert!(option.starts_with("quality."), "{e:?}");
        assert_eq!(status::python_option(option), argument, "{e:?}");
        assert_eq!(same_as_c(&e), status::INVALID_OPTION, "{e:?}");
    }
    // Any other option out of range: the C ABI's status for an option.
    let pts = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]];
    let opts = Options {
        search_stack: NonZeroUsize::new(DEFAULT_STACK + 1).unwrap(),
        ..Options::DEFAULT
    };
    let e = islets::triangulate(&Input::points(&pts), &opts).unwrap_err();
    assert!(
        matches!(
            e,
            Error::InvalidOption {
                option: "search_stack",
                ..
            }
        ),
        "{e:?}"
    );
    // No argument of islets.triangulate sets it: the core's name.
    assert_eq!(status::python_option("search_stack"), "search_stack");
    assert_eq!(same_as_c(&e), status::INVALID_OPTION, "{e:?}");

    // No input reaches a broken invariant (a bug): by hand, ABI 3's status of its own.
    let e = Error::Internal { what: "a test" };
    assert_eq!(same_as_c(&e), status::INTERNAL, "{e:?}");

    // No known input reaches it (a zero-area ring overlaps itself first): by name.
    let e = Error::RingDegenerate { ring: 0 };
    assert_eq!(status::name(&e), "ISLETS_RING_DEGENERATE");
    checked.push(same_as_c(&e).to_string());

    // Every error of the C table is reached here (any other is ISLETS_UNKNOWN_ERROR).
    variants.sort();
    variants.dedup();
    let c_variants: Vec<String> = c_table.keys().filter(|v| *v != "_").cloned().collect();
    assert_eq!(
        variants, c_variants,
        "a core error of the C table is not covered here"
    );

    checked.sort();
    checked.dedup();
    assert_eq!(
        checked,
        input_statuses(&header_statuses()),
        "a 2xx/3xx status of the C ABI is not covered here, or one is not 2xx/3xx"
    );
}

#[test]
fn the_binding_statuses_are_c_abi_names() {
    let header = header_statuses();
    for name in [
        status::BAD_ARGUMENT,
        status::INVALID_OPTION,
        status::POINT_INDEX_OUT_OF_RANGE,
        status::BAD_POLYLINE_STARTS,
        status::CAPACITY_EXCEEDED,
        status::PANIC,
        status::OUT_OF_MEMORY,
        status::INTERNAL,
        status::UNKNOWN_ERROR,
    ] {
        assert!(header.contains_key(name), "{name} is not in the header");
    }
    assert_eq!(header[status::BAD_ARGUMENT] / 100, 1);
    assert_eq!(header[status::INVALID_OPTION], 103);
    assert_eq!(header[status::POINT_INDEX_OUT_OF_RANGE] / 100, 2);
    assert_eq!(header[status::CAPACITY_EXCEEDED] / 100, 3);
    assert_eq!(header[status::PANIC] / 100, 9);
    assert_eq!(header[status::OUT_OF_MEMORY] / 100, 9);
    assert_eq!(header[status::INTERNAL], 902);
    assert_eq!(header[status::UNKNOWN_ERROR], 999);
}

#[test]
fn the_retired_quality_status_is_not_in_the_header() {
    // ABI 3: ISLETS_INVALID_QUALITY (104) is ISLETS_INVALID_OPTION now, and 104 is never
    // used again.
    let header = header_statuses();
    assert!(!header.contains_key("ISLETS_INVALID_QUALITY"), "{header:?}");
    assert!(!header.values().any(|&n| n == 104), "{header:?}");
    let src = include_str!("../src/status.rs");
    let code: String = src
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect();
    assert!(!code.contains("ISLETS_INVALID_QUALITY"));
}
