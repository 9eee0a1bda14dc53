//! Quality refinement (#13): property tests on nested and messy inputs (lakes, islands in
//! lakes, breaklines, crossing and overlapping rings, heights), every domain, keep and
//! delete mode, angle bounds 20 to 33 degrees, with and without an area bound, a budget and
//! segment splitting. Each refined mesh passes the invariant checker and
//! `check::check_quality` against the same input without refinement (the domain's area,
//! refinement points inside the unrefined domain and on its surface, regions and depths,
//! the criteria with the input-angle exception, the summary's counts), and is the same
//! whatever the islet search's stack capacity. Then the named cases.

mod common;
use common::*;
use islets::check::{check_mesh, check_quality, QualityReport};
use islets::{
    triangulate, Domain, Error, Fill, Input, Mesh, Options, Placement, PolylineSet, Quality,
    Steiner,
};
use proptest::prelude::*;
use std::num::NonZeroUsize;

/// An input with hole seeds and heights.
#[derive(Clone, Debug, Default)]
struct Terrain {
    case: Case,
    seeds: Vec<[f64; 2]>,
    z: Vec<f64>,
}

impl Terrain {
    fn input<'a>(&'a self, sets: &'a (PolylineSet, PolylineSet)) -> Input<'a> {
        Input {
            hole_seeds: &self.seeds,
            z: &self.z,
            ..input(&self.case, sets)
        }
    }
}

/// Rectangles on a lattice that overlap and cross (lakes sharing edges, bowties), an outer
/// ring now and then, breaklines across all of it, scattered lattice points.
fn messy_case(seed: u64) -> Case {
    let mut rng = common::Rng(seed);
    let mut c = Case::default();
    let l = [8.0, 16.0, 24.0][rng.below(3) as usize];
    let coord = |rng: &mut common::Rng| rng.below(l as u64 + 1) as f64;
    if rng.below(2) == 0 {
        c.ring(&[[0.0, 0.0], [l, 0.0], [l, l], [0.0, l]]);
    }
    for _ in 0..1 + rng.below(4) {
        let (a, b, d, e) = (
            coord(&mut rng),
            coord(&mut rng),
            coord(&mut rng),
            coord(&mut rng),
        );
        if a == b || d == e {
            continue;
        }
        let (x0, x1, y0, y1) = (a.min(b), a.max(b), d.min(e), d.max(e));
        let mut r = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        if rng.below(4) == 0 {
            // A bowtie: two crossing diagonals and two sides.
            r = vec![[x0, y0], [x1, y1], [x1, y0], [x0, y1]];
        }
        if rng.below(2) == 0 {
            r.reverse();
        }
        c.ring(&r);
    }
    for _ in 0..rng.below(4) {
        let mut b: Vec<u32> = Vec::new();
        for _ in 0..2 + rng.below(3) {
            let p = [coord(&mut rng), coord(&mut rng)];
            if b.last().map(|&i| c.points[i as usize]) != Some(p) {
                b.push(c.add(p));
            }
        }
        if b.len() >= 2 {
            c.breaklines.push(b);
        }
    }
    for _ in 0..rng.below(30) {
        c.add([coord(&mut rng), coord(&mut rng)]);
    }
    // Never all on one line.
    c.add([-1.0, -1.0]);
    c.add([l + 1.0, -1.0]);
    c.add([l / 2.0, l + 1.0]);
    c
}

/// A nested case (`kind` 0) or a messy one, with a few hole seeds and, now and then,
/// heights (a tilted plane plus small integer bumps).
fn terrain(seed: u64, kind: u8, heights: bool) -> Terrain {
    let case = if kind == 0 {
        nested_case(seed)
    } else {
        messy_case(seed)
    };
    let mut rng = common::Rng(seed ^ 0x5eed);
    let seeds = (0..rng.below(3))
        .filter_map(|_| {
            let r = case
                .rings
                .get(rng.below(case.rings.len().max(1) as u64) as usize)?;
            let p = case.points[r[0] as usize];
            let q = case.points[r[r.len() / 2] as usize];
            Some([(p[0] + q[0]) / 2.0, (p[1] + q[1]) / 2.0])
        })
        .collect();
    let z = if heights {
        case.points
            .iter()
            .map(|p| 0.5 * p[0] - 0.25 * p[1] + rng.below(7) as f64 - 3.0)
            .collect()
    } else {
        Vec::new()
    };
    Terrain { case, seeds, z }
}

/// At most one ring (a square shore, half the time), crossing breaklines on the lattice,
/// scattered points off it, heights: refinement without nested regions.
fn shore_case(seed: u64) -> Terrain {
    let mut rng = common::Rng(seed);
    let mut case = Case::default();
    let l = 24.0;
    if rng.below(2) == 0 {
        case.ring(&[[0.0, 0.0], [l, 0.0], [l, l], [0.0, l]]);
    }
    for _ in 0..1 + rng.below(4) {
        let mut p = || [rng.below(25) as f64, rng.below(25) as f64];
        let (a, b) = (p(), p());
        if a != b {
            let (a, b) = (case.add(a), case.add(b));
            case.breaklines.push(vec![a, b]);
        }
    }
    for _ in 0..3 + rng.below(30) {
        case.add([rng.f() * l, rng.f() * l]);
    }
    let z = case
        .points
        .iter()
        .map(|p| 0.5 * p[0] - 0.3 * p[1] + rng.below(5) as f64)
        .collect();
    Terrain {
        case,
        seeds: vec![[l / 2.0 + 0.25, l / 2.0 + 0.125]],
        z,
    }
}

fn bbox_area(points: &[[f64; 2]]) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for i in 0..2 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    (hi[0] - lo[0]) * (hi[1] - lo[1])
}

fn fail<E: std::fmt::Debug>(what: &str, t: &Terrain, o: &Options, e: E) -> TestCaseError {
    TestCaseError::fail(format!("{what}: {e:?}\noptions: {o:?}\ncase: {t:?}"))
}

/// Added points bit for bit (a NaN height equals itself).
fn bits(s: &[Steiner]) -> Vec<([u64; 3], [u32; 2])> {
    s.iter()
        .map(|s| {
            let b = [s.point[0].to_bits(), s.point[1].to_bits(), s.z.to_bits()];
            (b, s.segments)
        })
        .collect()
}

/// Everything for one refined run of `t` with `o`; returns the mesh and the report
/// (`None` when the input itself is refused, as it is without refinement).
fn verify(t: &Terrain, o: &Options) -> Result<Option<(Mesh, QualityReport)>, TestCaseError> {
    let sets = t.case.sets();
    let inp = t.input(&sets);
    let base = Options {
        quality: Quality::OFF,
        ..*o
    };
    let before = triangulate(&inp, &base);
    let m = match (before, triangulate(&inp, o)) {
        (Err(a), Err(b)) => {
            prop_assert_eq!(a, b, "errors with and without refinement");
            return Ok(None);
        }
        (Ok(_), Err(e)) => return Err(fail("refinement failed", t, o, e)),
        (Err(e), Ok(_)) => return Err(fail("only refinement succeeded", t, o, e)),
        (Ok(_), Ok(m)) => m,
    };
    check_mesh(&inp, o, &m.triangles, &m.steiner).map_err(|v| fail("checker", t, o, v))?;
    let report = check_quality(&inp, o, &m).map_err(|v| fail("check_quality", t, o, v))?;
    report
        .agrees_with(&m.summary, &o.quality)
        .map_err(|v| fail("counts", t, o, v))?;
    let s = &m.summary;
    prop_assert_eq!(s.steiner, m.steiner.len());
    prop_assert_eq!(s.triangles, m.triangles.len());
    if o.quality.max_steiner == Some(0) {
        // Nothing added; every triangle failing a criterion and not forced by the input
        // is left for the budget.
        prop_assert_eq!(s.refined, 0);
        prop_assert_eq!(s.left_unsplit, 0, "{:?}", s);
        prop_assert!(report.unexplained == 0 || s.left_budget > 0, "{:?}", s);
    }
    // The same mesh whatever the islet search's stack capacity.
    let stack_1 = Options {
        search_stack: NonZeroUsize::MIN,
        ..*o
    };
    let one = triangulate(&inp, &stack_1).map_err(|e| fail("stack 1", t, o, e))?;
    prop_assert_eq!(
        canonical(&one.triangles),
        canonical(&m.triangles),
        "stack 1"
    );
    prop_assert_eq!(bits(&one.steiner), bits(&m.steiner), "stack 1 added points");
    prop_assert_eq!(one.summary, m.summary, "stack 1 summary");
    // With regions in delete mode too: the same triangles, and each keeps the region and
    // depth of the unrefined triangle under its centroid.
    let regions = Options {
        regions: true,
        ..*o
    };
    let r = triangulate(&inp, &regions).map_err(|e| fail("regions", t, o, e))?;
    prop_assert_eq!(
        canonical(&r.triangles),
        canonical(&m.triangles),
        "with regions"
    );
    prop_assert_eq!(
        bits(&r.steiner),
        bits(&m.steiner),
        "with regions, added points"
    );
    check_quality(&inp, o, &r).map_err(|v| fail("check_quality with regions", t, o, v))?;
    exact_room(&inp, o, &r).map_err(|v| fail("exact room", t, o, v))?;
    Ok(Some((m, report)))
}

/// `r` again through the firmware path, with room for exactly the points it added, of
/// which exactly the crossings' for crossings: the same mesh, from a workspace whose edge
/// table holds only the crossings' pieces; one point less of crossing room is
/// `SteinerCapacity` naming that room.
fn exact_room(inp: &Input, o: &Options, r: &Mesh) -> Result<(), String> {
    let s = &r.summary;
    let at_crossings = s.steiner - s.refined;
    let run = |crossing_capacity: Option<usize>| {
        let o = Options {
            steiner_capacity: s.steiner,
            crossing_capacity,
            threads: Some(NonZeroUsize::MIN),
            ..*o
        };
        let words = islets::sizing::workspace_words(inp, &o).map_err(|e| format!("{e:?}"))?;
        let cap = islets::sizing::max_triangles(inp.points.len() + s.steiner);
        let (mut tris, mut regions, mut depths) = (vec![[0; 3]; cap], vec![0; cap], vec![0; cap]);
        let mut added = vec![Steiner::default(); s.steiner];
        let out = islets::Output {
            triangles: &mut tris,
            regions: Some(&mut regions),
            depths: Some(&mut depths),
            steiner: Some(&mut added),
        };
        let mut ws = vec![0u32; words];
        let got = islets::triangulate_into(inp, &o, &mut ws, out);
        Ok::<_, String>((got, tris, regions, added, words))
    };
    if s.steiner == 0 {
        return Ok(());
    }
    let (got, tris, regions, added, words) = run(Some(at_crossings.max(1)))?;
    let summary = got.map_err(|e| format!("with the exact room: {e:?}"))?;
    let t = summary.triangles;
    if tris[..t] != r.triangles[..]
        || regions[..t] != r.regions[..]
        || bits(&added) != bits(&r.steiner)
    {
        return Err("another mesh with the exact room".into());
    }
    let (.., all_words) = run(None)?;
    if at_crossings + 1 < s.steiner && words >= all_words {
        return Err(format!(
            "crossing room {at_crossings} of {}: {words} words, all of it {all_words}",
            s.steiner
        ));
    }
    // (None is all of the room.)
    if at_crossings > 1 {
        let (got, ..) = run(Some(at_crossings - 1))?;
        match got {
            Err(Error::SteinerCapacity { capacity, .. }) if capacity == at_crossings - 1 => {}
            other => return Err(format!("one point less of crossing room: {other:?}")),
        }
    }
    Ok(())
}

/// The placement a property test asked for: 0 and 1 the farthest point (the default), 2
/// the petal's cavity judging, 3 the off-centers.
fn placement(k: u8) -> Placement {
    match k {
        2 => Placement::Petal,
        3 => Placement::OffCenter,
        _ => Placement::Farthest,
    }
}

fn domain(k: u8) -> Domain {
    [Domain::Nesting, Domain::ConvexHull, Domain::HoleSeeds][k as usize % 3]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(40)))]

    /// Angle bounds alone, splitting segments, no budget: every triangle meets the bound
    /// unless the input forces it (rule (a), or counted by the summary).
    #[test]
    fn refined_meshes_pass_the_checkers(
        seed in any::<u64>(),
        kind in 0u8..2,
        dom in 0u8..3,
        keep_islets in any::<bool>(),
        winding in prop::bool::weighted(0.25),
        angle in 20u32..=33,
        heights in prop::bool::weighted(0.3),
        place in 0u8..4,
    ) {
        let t = terrain(seed, kind, heights);
        let o = Options {
            domain: domain(dom),
            keep_islets,
            fill: if winding { Fill::Winding } else { Fill::EvenOdd },
            quality: Quality {
                placement: placement(place),
                ..Quality::angle(f64::from(angle))
            },
            ..Options::DEFAULT
        };
        if let Some((m, report)) = verify(&t, &o)? {
            prop_assert_eq!(m.summary.left_budget, 0);
            // (An empty domain, every triangle removed, has no smallest angle: 0.)
            prop_assert!(
                report.min_angle_deg >= f64::from(angle) * (1.0 - 1e-9)
                    || report.failing > 0
                    || report.triangles == 0,
                "{:?}",
                report
            );
        }
    }

    /// Everything at once: area bounds, budgets (also 0), unsplit segments.
    #[test]
    fn refinement_with_area_budget_and_unsplit_segments(
        seed in any::<u64>(),
        kind in 0u8..2,
        dom in 0u8..3,
        keep_islets in any::<bool>(),
        angle in prop_oneof![Just(0u32), 20u32..=33],
        area in prop::option::of(10u32..400),
        budget in prop::option::of(prop_oneof![Just(0usize), 1usize..300]),
        split_segments in prop::bool::weighted(0.6),
        heights in prop::bool::weighted(0.3),
        place in 0u8..4,
    ) {
        let t = terrain(seed, kind, heights);
        let max_area = area.map(|k| bbox_area(&t.case.points) / f64::from(k));
        let quality = Quality {
            min_angle: (angle > 0).then(|| f64::from(angle)),
            max_area,
            max_steiner: budget,
            split_segments,
            placement: placement(place),
        };
        let o = Options {
            domain: domain(dom),
            keep_islets,
            quality,
            ..Options::DEFAULT
        };
        verify(&t, &o)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(64)))]

    /// Without nested regions (one shore at most, crossing breaklines, heights): every
    /// criterion, budget and domain.
    #[test]
    fn refinement_of_a_shore_with_breaklines(
        seed in any::<u64>(),
        dom in 0u8..3,
        keep_islets in any::<bool>(),
        angle in prop_oneof![Just(0u32), 20u32..=33],
        area in prop::option::of(2u32..200),
        budget in prop::option::of(0usize..100),
        split_segments in prop::bool::weighted(0.7),
        place in 0u8..4,
    ) {
        let t = shore_case(seed);
        let max_area = area.map(|k| bbox_area(&t.case.points) / f64::from(k));
        let o = Options {
            domain: domain(dom),
            keep_islets,
            quality: Quality {
                min_angle: (angle > 0).then(|| f64::from(angle)),
                max_area,
                max_steiner: budget,
                split_segments,
                placement: placement(place),
            },
            ..Options::DEFAULT
        };
        if let Some((m, report)) = verify(&t, &o)? {
            if budget.is_none() && split_segments {
                prop_assert_eq!(m.summary.left_budget, 0);
                prop_assert!(
                    report.unexplained <= m.summary.left_unsplit + m.summary.left_input_angle
                );
            }
        }
    }
}

/// Bad criteria are a named error, before anything else is done: an angle bound outside
/// (0, 60) (0 included: no angle criterion is `None`), an area bound that is not positive
/// and finite (no area limit is `None`).
#[test]
fn bad_quality_values_are_refused() {
    let mut t = Terrain {
        case: messy_case(7),
        ..Terrain::default()
    };
    t.case.rings.clear();
    let sets = t.case.sets();
    let inp = t.input(&sets);
    for (q, option) in [
        (Quality::angle(-1.0), "quality.min_angle"),
        (Quality::angle(0.0), "quality.min_angle"),
        (Quality::angle(60.0), "quality.min_angle"),
        (Quality::angle(75.0), "quality.min_angle"),
        (Quality::angle(f64::NAN), "quality.min_angle"),
        (Quality::angle(f64::INFINITY), "quality.min_angle"),
        (
            Quality {
                max_area: Some(-1.0),
                ..Quality::angle(30.0)
            },
            "quality.max_area",
        ),
        (
            Quality {
                max_area: Some(0.0),
                ..Quality::angle(30.0)
            },
            "quality.max_area",
        ),
        (
            Quality {
                max_area: Some(f64::INFINITY),
                ..Quality::angle(20.0)
            },
            "quality.max_area",
        ),
        (
            Quality {
                max_area: Some(f64::NAN),
                ..Quality::OFF
            },
            "quality.max_area",
        ),
    ] {
        let o = Options {
            quality: q,
            ..Options::DEFAULT
        };
        assert!(
            matches!(
                triangulate(&inp, &o),
                Err(Error::InvalidOption { option: got, .. }) if got == option
            ),
            "{q:?}: {:?}",
            triangulate(&inp, &o).map(|m| m.summary)
        );
    }
    // The edges of the valid range are fine: no angle criterion (what an angle of 0 was),
    // 59.5 degrees, and no area limit (what an infinite area was).
    for q in [
        Quality::OFF,
        Quality::angle(59.5),
        Quality {
            max_area: None,
            ..Quality::angle(20.0)
        },
    ] {
        let o = Options {
            quality: Quality {
                max_steiner: Some(200),
                ..q
            },
            ..Options::DEFAULT
        };
        let m = triangulate(&inp, &o).unwrap_or_else(|e| panic!("{q:?}: {e}"));
        check_mesh(&inp, &o, &m.triangles, &m.steiner).unwrap();
    }
}

/// A budget of 0 adds nothing and reports what is left.
#[test]
fn no_budget_adds_nothing() {
    let t = terrain(11, 0, true);
    let sets = t.case.sets();
    let inp = t.input(&sets);
    let o = Options {
        quality: Quality {
            max_steiner: Some(0),
            ..Quality::angle(30.0)
        },
        ..Options::DEFAULT
    };
    let m = triangulate(&inp, &o).unwrap();
    let plain = triangulate(&inp, &Options::DEFAULT).unwrap();
    assert_eq!(m.summary.refined, 0);
    assert_eq!(m.steiner.len(), plain.steiner.len());
    assert_eq!(canonical(&m.triangles), canonical(&plain.triangles));
    assert!(m.summary.left_budget > 0, "{:?}", m.summary);
    let report = check_quality(&inp, &o, &m).unwrap();
    report.agrees_with(&m.summary, &o.quality).unwrap();
}

/// One nested and one messy case refined to 30 degrees with heights in keep mode: a
/// fixed example that always runs (the property tests draw their own).
#[test]
fn a_lake_district_refined_to_30_degrees() {
    for kind in [0, 1] {
        let t = terrain(3, kind, true);
        for domain in [Domain::Nesting, Domain::ConvexHull] {
            let o = Options {
                domain,
                keep_islets: true,
                quality: Quality::angle(30.0),
                ..Options::DEFAULT
            };
            let (m, report) = verify(&t, &o).unwrap().unwrap();
            assert!(m.summary.refined > 0, "{:?}", m.summary);
            assert_eq!(m.summary.left_budget, 0);
            assert!(report.unexplained <= m.summary.left_unsplit + m.summary.left_input_angle);
        }
    }
}

/// `Placement::Petal` and `Placement::Farthest` pass the same checks with fewer points
/// than the off-centers.
#[test]
fn petal_placements_add_fewer_points() {
    let mut added = [0usize; 3];
    let placements = [Placement::OffCenter, Placement::Petal, Placement::Farthest];
    for kind in [0, 1] {
        let t = terrain(3, kind, true);
        for (i, placement) in placements.into_iter().enumerate() {
            let o = Options {
                quality: Quality {
                    placement,
                    ..Quality::angle(30.0)
                },
                ..Options::DEFAULT
            };
            let (m, report) = verify(&t, &o).unwrap().unwrap();
            assert_eq!(m.summary.left_budget, 0);
            assert!(report.unexplained <= m.summary.left_unsplit + m.summary.left_input_angle);
            added[i] += m.summary.refined;
        }
    }
    let [off, petal, farthest] = added;
    assert!(
        off > 100 && 10 * petal < 9 * off && 10 * farthest < 9 * off,
        "off-center {off}, petal {petal}, farthest {farthest}"
    );
}

/// A square of land, a lake in it and an island in the lake.
fn nested_squares() -> Terrain {
    let mut case = Case::default();
    case.ring(&[[0.0, 0.0], [8.0, 0.0], [8.0, 8.0], [0.0, 8.0]]);
    case.ring(&[[2.0, 2.0], [6.0, 2.0], [6.0, 6.0], [2.0, 6.0]]);
    case.ring(&[[3.0, 3.0], [5.0, 3.0], [5.0, 5.0], [3.0, 5.0]]);
    Terrain {
        case,
        ..Terrain::default()
    }
}

/// Regression (found by `refined_meshes_pass_the_checkers`, core at 9dc4084): with
/// refinement on, the domain loses regions. Land 8x8, lake 4x4, island 2x2 (areas: land
/// 64 - 16 + 4 = 52 in delete mode, 64 in keep mode): refined to 30 degrees, delete mode
/// with nesting keeps area 48 (the island is dropped) and keep mode 60 (the island is not
/// output); with `max_steiner: 0` the hull domain in delete mode outputs no triangle at
/// all (unrefined: 12, the lake's ring of land), and the summary's `removed` and
/// `islet_triangles` differ from the unrefined run's. `check_quality` reports
/// `AreaChanged`.
#[test]
fn regression_refinement_keeps_every_region_of_nested_squares() {
    let t = nested_squares();
    for quality in [
        Quality::angle(30.0),
        Quality {
            max_steiner: Some(0),
            ..Quality::angle(30.0)
        },
        Quality {
            max_area: Some(1.0),
            ..Quality::OFF
        },
    ] {
        for domain in [Domain::Nesting, Domain::ConvexHull] {
            for keep_islets in [false, true] {
                let o = Options {
                    domain,
                    keep_islets,
                    quality,
                    ..Options::DEFAULT
                };
                verify(&t, &o).unwrap();
            }
        }
    }
}

/// Regression (core at 9dc4084): `max_steiner: 0` on a nested case (land with lakes and
/// islands, `nested_case(7)`) outputs no triangle at all in delete mode (913 unrefined),
/// so every ring edge is missing (`MissingRingEdge { ring: 0, edge: 0 }`).
#[test]
fn regression_zero_budget_keeps_the_unrefined_mesh() {
    let t = Terrain {
        case: nested_case(7),
        ..Terrain::default()
    };
    let o = Options {
        quality: Quality {
            max_steiner: Some(0),
            ..Quality::angle(30.0)
        },
        ..Options::DEFAULT
    };
    verify(&t, &o).unwrap();
}

/// Regression (found by `refinement_of_a_shore_with_breaklines`, core at 9dc4084): two
/// breaklines and no ring, refined to 20 degrees (nesting, delete mode). Breakline 0,
/// (10, 22) -> (3, 0), is split many times; the output then holds triangles whose three
/// vertices all lie on it (refinement points `[0, u32::MAX]` and its ends, e.g. the
/// points at (7.667, 14.667), (5.333, 7.333), (6.5, 11.0)), counter-clockwise only by
/// rounding, smallest angle 1e-14 degrees. The summary says `min_angle_deg` 6.66 and counts
/// 8 triangles left (`left_unsplit`), none of them these slivers; the checker counts 15
/// below the bound. `QualityReport::agrees_with` reports `min_angle_deg`.
#[test]
fn regression_no_flat_triangles_along_a_split_breakline() {
    let t = shore_case(18031967308262462314);
    assert_eq!(t.case.breaklines, [[0, 1], [2, 3]]);
    assert_eq!(t.case.points[..2], [[10.0, 22.0], [3.0, 0.0]]);
    let o = Options {
        quality: Quality::angle(20.0),
        ..Options::DEFAULT
    };
    verify(&t, &o).unwrap();
}

/// Regression (found by `refinement_of_a_shore_with_breaklines`, core at 9dc4084; not
/// yet reduced): `shore_case(12486644629448356682)` (no ring, breaklines), nesting,
/// delete mode, 26 degrees: the refined mesh has boundary edge 7 -> 1 on neither a ring
/// nor the convex hull (`StrayBoundary { from: 7, to: 1 }`).
#[test]
fn regression_no_stray_boundary_after_refining_breaklines() {
    let o = Options {
        quality: Quality::angle(26.0),
        ..Options::DEFAULT
    };
    verify(&shore_case(12486644629448356682), &o).unwrap();
}

/// Regression (found by `refinement_of_a_shore_with_breaklines`, core at 9dc4084; not
/// yet reduced): `shore_case(16142071739043499890)` (no ring, breaklines), nesting,
/// delete mode, 20 degrees, segments unsplit: the output has triangles below the bound
/// whose smallest angle lies between two segment edges (rule (a)), yet the summary's
/// `left_input_angle` is smaller than their count (they are counted elsewhere or not at
/// all): `agrees_with` reports "left_input_angle misses input-limited triangles".
#[test]
fn regression_input_limited_triangles_are_counted_as_such() {
    let o = Options {
        quality: Quality {
            split_segments: false,
            ..Quality::angle(20.0)
        },
        ..Options::DEFAULT
    };
    verify(&shore_case(16142071739043499890), &o).unwrap();
}

/// Regression (found by `refined_meshes_pass_the_checkers`, core at 404f0ea): a messy case
/// (a bowtie lake crossing the outer rings, duplicate points, breaklines), nesting, keep
/// mode, 20 degrees. Point 33, (7, 8), lies exactly on ring segment 14, between its
/// crossings 58 and 59, which are rounded: the unrefined mesh has the flat triangle
/// 59 58 33 (region 2, depth 1) on one side of the ring edge 59 -> 58 and region 0, depth
/// 2 on the other. Refinement splits that edge at its midpoint, rounded an ulp to the other
/// side, so the sliver 116 58 33 (area 2e-16, region 2) straddles the old edge and its
/// centroid falls in region 0: `check_quality` reported `RegionChanged { triangle: 44,
/// got: (2, 1), expected: [(0, 2)] }`. The region was right; the checker now takes either
/// side's for a sliver thinner than rounding.
#[test]
fn regression_a_sliver_along_a_split_ring_edge_keeps_its_region() {
    let t = terrain(18022731375937532617, 1, false);
    assert_eq!(t.case.points[33], [7.0, 8.0]);
    assert_eq!(t.case.rings[3], [12, 13, 14, 15]);
    let o = Options {
        domain: Domain::Nesting,
        keep_islets: true,
        quality: Quality::angle(20.0),
        ..Options::DEFAULT
    };
    verify(&t, &o).unwrap();
}

/// Regression (found by `refinement_with_area_budget_and_unsplit_segments`, core at
/// 404f0ea): a messy case (two bowtie rings, breaklines, duplicate points), nesting,
/// delete mode, 20 degrees, segments unsplit. Breakline segment 9, (1, 8) -> (7, 2),
/// passes exactly through points 37 (4, 5) and 26 (5, 4) and is crossed by ring segment 2
/// at a rounded point, 52: the constraint edge 52 -> 53 passes them by an ulp, leaving
/// the flat triangles 52 53 26 and 52 26 37. The second has no segment edge (all three
/// are chords of segment 9), so the core did not count its angle as input-limited and
/// left it as `left_unsplit`; the checker's rule (a) does: `agrees_with` reported
/// "left_input_angle misses input-limited triangles (rule a)".
#[test]
fn regression_a_flat_triangle_of_chords_is_input_limited() {
    let t = terrain(13076808224767282466, 1, false);
    assert_eq!(t.case.breaklines[0], [8, 9, 10, 11]);
    assert_eq!(
        (t.case.points[26], t.case.points[37]),
        ([5.0, 4.0], [4.0, 5.0])
    );
    let o = Options {
        domain: Domain::Nesting,
        quality: Quality {
            split_segments: false,
            ..Quality::angle(20.0)
        },
        ..Options::DEFAULT
    };
    verify(&t, &o).unwrap();
}

/// Regression (found by `refinement_with_area_budget_and_unsplit_segments`, core at
/// 404f0ea and before): a nested case refined in the convex-hull domain to 29 degrees with
/// an area bound ran for more than 20 minutes. Corner shells near the origin shrank
/// towards 0, below the predicates' exact range (points at 1e-79), where walks to the
/// new points circled until their cap, over and over. No length below 2^-46 of the
/// input's largest coordinate is refined now; the run takes a fraction of a second.
#[test]
fn regression_no_refinement_below_the_inputs_scale_near_the_origin() {
    let t = terrain(12937064283170928227, 0, true);
    let o = Options {
        domain: Domain::ConvexHull,
        keep_islets: true,
        quality: Quality {
            max_area: Some(bbox_area(&t.case.points) / 350.0),
            ..Quality::angle(29.0)
        },
        ..Options::DEFAULT
    };
    let (m, _) = verify(&t, &o).unwrap().expect("it triangulates");
    assert_eq!(m.summary.left_budget, 0);
    let tiny = m
        .steiner
        .iter()
        .flat_map(|s| s.point)
        .filter(|c| *c != 0.0 && c.abs() < 1e-40)
        .count();
    assert_eq!(tiny, 0, "points below the exact range");
}
