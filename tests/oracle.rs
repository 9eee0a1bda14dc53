//! Property tests against naive oracles: the centroid point-in-polygon test (the paper's
//! baseline) for which triangles are kept and with what region, the domain's area, a
//! brute-force constrained empty-circle test, and independence from the stack capacity.

mod common;
use common::*;
use islets::{check::check, triangulate, Domain, Options};
use proptest::prelude::*;
use std::num::NonZeroUsize;

/// Checks the depth and region of every triangle in keep mode, and that delete mode keeps
/// exactly the even-depth ones, against the centroid oracle (no area check: a ring's first
/// vertex may lie on another ring here).
fn verify_regions(c: &Case) -> Result<(), TestCaseError> {
    let sets = c.sets();
    let inp = input(c, &sets);
    let del = Options::default();
    let keep = Options {
        domain: Domain::Nesting,
        keep_islets: true,
        ..Options::DEFAULT
    };
    let md = triangulate(&inp, &del).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    check(&inp, &del, &md.triangles).map_err(|v| TestCaseError::fail(format!("{v:?}")))?;
    let mk = triangulate(&inp, &keep).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    check(&inp, &keep, &mk.triangles).map_err(|v| TestCaseError::fail(format!("{v:?}")))?;
    let mut even = 0;
    for (i, t) in mk.triangles.iter().enumerate() {
        let (count, inner) = containment(c, centroid(&c.points, t));
        let depth = count as i64 - 1;
        prop_assert_eq!(mk.depths[i] as i64, depth, "depth of {:?}", t);
        let region = if depth % 2 == 1 {
            inner.map_or(0, |r| r as u32 + 1)
        } else {
            0
        };
        prop_assert_eq!(mk.regions[i], region, "region of {:?}", t);
        even += usize::from(depth % 2 == 0);
    }
    prop_assert_eq!(md.triangles.len(), even);
    Ok(())
}

/// Checks a delete-mode and a keep-mode run of `c` against the centroid oracle.
fn verify(c: &Case, domain: Domain) -> Result<(), TestCaseError> {
    let sets = c.sets();
    let inp = input(c, &sets);
    let hull = i64::from(domain == Domain::ConvexHull);
    let del = Options {
        domain,
        keep_islets: false,
        ..Options::DEFAULT
    };
    let keep = Options {
        domain,
        keep_islets: true,
        ..Options::DEFAULT
    };
    let md = triangulate(&inp, &del).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    check(&inp, &del, &md.triangles).map_err(|v| TestCaseError::fail(format!("{v:?}")))?;
    let mk = triangulate(&inp, &keep).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    check(&inp, &keep, &mk.triangles).map_err(|v| TestCaseError::fail(format!("{v:?}")))?;
    for t in &md.triangles {
        let (count, _) = containment(c, centroid(&c.points, t));
        let depth = count as i64 - 1 + hull;
        prop_assert!(depth >= 0 && depth % 2 == 0, "kept {t:?} at depth {depth}");
    }
    for (i, t) in mk.triangles.iter().enumerate() {
        let (count, inner) = containment(c, centroid(&c.points, t));
        let depth = count as i64 - 1 + hull;
        prop_assert!(depth >= 0, "kept outside triangle {t:?}");
        prop_assert_eq!(mk.depths[i] as i64, depth, "depth of {:?}", t);
        let region = if depth % 2 == 1 {
            inner.map_or(0, |r| r as u32 + 1)
        } else {
            0
        };
        prop_assert_eq!(mk.regions[i], region, "region of {:?}", t);
    }
    // Areas: delete mode covers the domain, keep mode the union of all regions.
    let ring_depth: Vec<i64> = (0..c.rings.len())
        .map(|k| {
            let v = c.points[c.rings[k][0] as usize];
            (0..c.rings.len())
                .filter(|&j| j != k)
                .filter(|&j| {
                    let poly: Vec<[f64; 2]> =
                        c.rings[j].iter().map(|&i| c.points[i as usize]).collect();
                    inside(&poly, v)
                })
                .count() as i64
                + hull
        })
        .collect();
    let mut domain_area = 0.0;
    let mut total = 0.0;
    for (k, r) in c.rings.iter().enumerate() {
        let a = ring_area(&c.points, r);
        domain_area += if ring_depth[k] % 2 == 0 { a } else { -a };
        if ring_depth[k] == 0 {
            total += a;
        }
    }
    let kept: f64 = md.triangles.iter().map(|t| area(&c.points, t)).sum();
    let all: f64 = mk.triangles.iter().map(|t| area(&c.points, t)).sum();
    if domain == Domain::Nesting {
        prop_assert!(
            (kept - domain_area).abs() <= 1e-9 * total.max(1.0),
            "area {kept} vs {domain_area}"
        );
        prop_assert!(
            (all - total).abs() <= 1e-9 * total.max(1.0),
            "keep area {all} vs {total}"
        );
    }
    Ok(())
}

/// The touching generator does make T-junctions, shared corners and corners given twice.
#[test]
fn touching_case_has_splits_shared_and_equal_corners() {
    let (mut splits, mut duplicates, mut shared) = (0, 0, 0);
    for seed in 0..40 {
        let c = touching_case(seed);
        let sets = c.sets();
        let m = triangulate(&input(&c, &sets), &Options::default()).unwrap();
        splits += m.summary.splits;
        duplicates += m.summary.duplicates;
        let mut seen = std::collections::HashMap::new();
        for r in &c.rings {
            for &v in r {
                *seen.entry(v).or_insert(0) += 1;
            }
        }
        shared += seen.values().filter(|&&k| k > 1).count();
    }
    assert!(
        splits > 40 && duplicates > 10 && shared > 10,
        "{splits} {duplicates} {shared}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn nested_rings_match_the_centroid_oracle(seed in any::<u64>()) {
        let c = nested_case(seed);
        verify(&c, Domain::Nesting)?;
    }

    #[test]
    fn touching_rings_match_the_centroid_oracle(seed in any::<u64>()) {
        let c = touching_case(seed);
        verify_regions(&c)?;
    }

    #[test]
    fn convex_hull_domain_matches_the_centroid_oracle(seed in any::<u64>()) {
        let mut c = nested_case(seed);
        // Drop the outer boundary: the hull is the boundary, every outer ring an islet.
        c.rings.remove(0);
        verify(&c, Domain::ConvexHull)?;
    }

    #[test]
    fn stack_capacity_does_not_change_the_mesh(seed in any::<u64>()) {
        let c = nested_case(seed);
        let sets = c.sets();
        let inp = input(&c, &sets);
        for keep_islets in [false, true] {
            let o = Options { domain: Domain::Nesting, keep_islets, ..Options::DEFAULT };
            let big = triangulate(&inp, &o).unwrap();
            let one = triangulate(&inp, &Options { search_stack: NonZeroUsize::MIN, ..o }).unwrap();
            let mut a: Vec<_> = big.triangles.iter().zip(big.regions.iter().chain(std::iter::repeat(&0))).map(|(t, r)| (canonical(&[*t])[0], *r)).collect();
            let mut b: Vec<_> = one.triangles.iter().zip(one.regions.iter().chain(std::iter::repeat(&0))).map(|(t, r)| (canonical(&[*t])[0], *r)).collect();
            a.sort();
            b.sort();
            prop_assert_eq!(a, b);
        }
    }

    #[test]
    fn constrained_empty_circle_brute_force(seed in any::<u64>()) {
        let c = nested_case(seed);
        let sets = c.sets();
        let inp = input(&c, &sets);
        let o = Options { domain: Domain::ConvexHull, keep_islets: true, ..Options::DEFAULT };
        let m = triangulate(&inp, &o).unwrap();
        // Constraint segments (input pieces).
        let mut segs: Vec<([f64; 2], [f64; 2])> = Vec::new();
        for r in &c.rings {
            for w in 0..r.len() {
                segs.push((c.points[r[w] as usize], c.points[r[(w + 1) % r.len()] as usize]));
            }
        }
        for b in &c.breaklines {
            for w in b.windows(2) {
                segs.push((c.points[w[0] as usize], c.points[w[1] as usize]));
            }
        }
        use islets::predicates::{circle_sign, orient, Orientation::*};
        let used: std::collections::HashSet<u32> = m.triangles.iter().flatten().copied().collect();
        for t in &m.triangles {
            let (a, b, cc) = (c.points[t[0] as usize], c.points[t[1] as usize], c.points[t[2] as usize]);
            let g = centroid(&c.points, t);
            for &v in &used {
                let p = c.points[v as usize];
                if circle_sign(a, b, cc, p) <= 0 {
                    continue;
                }
                // p is inside the circle: it must be hidden from the triangle by a constraint.
                let blocked = segs.iter().any(|&(s0, s1)| {
                    let o1 = orient(s0, s1, g);
                    let o2 = orient(s0, s1, p);
                    let o3 = orient(g, p, s0);
                    let o4 = orient(g, p, s1);
                    o1 != o2 && o1 != Collinear && o2 != Collinear && o3 != o4
                        || (o2 == Collinear && o3 != o4 && o3 != Collinear && o4 != Collinear)
                });
                prop_assert!(blocked, "point {v} inside the circle of {t:?} and visible");
            }
        }
    }
}
