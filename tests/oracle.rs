//! Property tests against naive oracles: the centroid point-in-polygon test (the paper's
//! baseline) for which triangles are kept and with what region, the domain's area, a
//! brute-force constrained empty-circle test, and independence from the stack capacity.

mod common;
use common::*;
use islets::{check::check, triangulate, triangulate_with_stack, Domain, Options};
use proptest::prelude::*;

/// Land with lakes, islands in lakes, lakes in those islands, scattered points (some on a
/// lattice, some exactly on ring edges) and a few breaklines in empty cells.
fn nested_case(seed: u64) -> Case {
    let mut rng = Rng(seed);
    let mut c = Case::default();
    let s = 1000.0;
    let concave = rng.below(2) == 0;
    let outer = if concave {
        {
            let ccw = rng.below(2) == 0;
            star(
                &mut rng,
                [s / 2.0, s / 2.0],
                24,
                0.8 * s / 2.0,
                0.98 * s / 2.0,
                ccw,
            )
        }
    } else {
        vec![[0.0, 0.0], [s, 0.0], [s, s], [0.0, s]]
    };
    c.ring(&outer);
    let cells = 2 + rng.below(5) as usize; // cells per side
    let cell = 0.6 * s / cells as f64;
    let base = 0.2 * s;
    for i in 0..cells {
        for j in 0..cells {
            let center = [
                base + (i as f64 + 0.5) * cell,
                base + (j as f64 + 0.5) * cell,
            ];
            match rng.below(4) {
                0 => {
                    // A breakline in an empty cell.
                    let a = c.add([center[0] - cell * 0.3, center[1]]);
                    let b = c.add([center[0], center[1] + cell * 0.2]);
                    let d = c.add([center[0] + cell * 0.3, center[1] - cell * 0.1]);
                    c.breaklines.push(vec![a, b, d]);
                }
                _ => {
                    let r1 = 0.45 * cell;
                    let r0 = 0.3 * cell;
                    let k = 6 + rng.below(6) as usize;
                    let ccw = rng.below(2) == 0;
                    let lake = star(&mut rng, center, k, r0, r1, ccw);
                    if lake.len() >= 3 {
                        c.ring(&lake);
                    }
                    if rng.below(2) == 0 {
                        let ccw = rng.below(2) == 0;
                        let island = star(&mut rng, center, 6, 0.25 * r0, 0.38 * r0, ccw);
                        if island.len() >= 3 {
                            c.ring(&island);
                            if rng.below(2) == 0 {
                                let pond = {
                                    let ccw = rng.below(2) == 0;
                                    star(&mut rng, center, 6, 0.06 * r0, 0.12 * r0, ccw)
                                };
                                if pond.len() >= 3 {
                                    c.ring(&pond);
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    // Points exactly on ring edges (integer midpoints).
    let rings = c.rings.clone();
    for r in &rings {
        for w in 0..r.len() {
            let (a, b) = (
                c.points[r[w] as usize],
                c.points[r[(w + 1) % r.len()] as usize],
            );
            if ((a[0] - b[0]) as i64) % 2 == 0
                && ((a[1] - b[1]) as i64) % 2 == 0
                && rng.below(3) == 0
            {
                c.add([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]);
            }
        }
    }
    // Scattered points, half on a lattice (cocircular cells, duplicates of ring vertices).
    let m = 50 + rng.below(400) as usize;
    for _ in 0..m {
        let p = if rng.below(2) == 0 {
            [(rng.f() * s).round(), (rng.f() * s).round()]
        } else {
            [rng.f() * s * 1.1 - 0.05 * s, rng.f() * s * 1.1 - 0.05 * s]
        };
        c.add(p);
    }
    c
}

/// Lakes touching one another: squares on a checkerboard sharing corners (by index or by
/// equal coordinates), triangles whose apex touches a lake's edge from outside and islands
/// whose apex touches it from inside (T-junctions: the lake's segment is split there),
/// random orientations, and scattered points, some exactly on the lakes' edges.
fn touching_case(seed: u64) -> Case {
    let mut rng = Rng(seed);
    let mut c = Case::default();
    let cells = 3 + rng.below(4) as usize;
    let (cell, margin) = (100.0, 50.0);
    let side = cells as f64 * cell + 2.0 * margin;
    c.ring(&[[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]]);
    let mut corner = std::collections::HashMap::new();
    let mut lakes = std::collections::HashSet::new();
    let ring = |c: &mut Case, rng: &mut common::Rng, mut r: Vec<u32>| {
        if rng.below(2) == 0 {
            r.reverse();
        }
        c.rings.push(r);
    };
    for i in 0..cells {
        for j in 0..cells {
            let (x0, y0) = (margin + i as f64 * cell, margin + j as f64 * cell);
            if (i + j) % 2 == 0 && rng.below(4) != 0 {
                lakes.insert((i, j));
                let mut r = Vec::new();
                for (di, dj) in [(0, 0), (1, 0), (1, 1), (0, 1)] {
                    let key = (i + di, j + dj);
                    let p = [x0 + di as f64 * cell, y0 + dj as f64 * cell];
                    let v = match corner.get(&key) {
                        Some(&v) if rng.below(2) == 0 => v,
                        _ => {
                            let v = c.add(p);
                            corner.insert(key, v);
                            v
                        }
                    };
                    r.push(v);
                }
                ring(&mut c, &mut rng, r);
                if rng.below(2) == 0 {
                    // An island touching the lake's bottom edge from inside.
                    let r = vec![
                        c.add([x0 + 50.0, y0]),
                        c.add([x0 + 70.0, y0 + 60.0]),
                        c.add([x0 + 30.0, y0 + 60.0]),
                    ];
                    ring(&mut c, &mut rng, r);
                }
            } else if (i + j) % 2 == 1 && i > 0 && lakes.contains(&(i - 1, j)) && rng.below(2) == 0
            {
                // A lake touching its left neighbour's right edge from outside.
                let r = vec![
                    c.add([x0, y0 + 50.0]),
                    c.add([x0 + 60.0, y0 + 20.0]),
                    c.add([x0 + 60.0, y0 + 80.0]),
                ];
                ring(&mut c, &mut rng, r);
            }
        }
    }
    let m = 20 + rng.below(300) as usize;
    for _ in 0..m {
        let p = match rng.below(3) {
            0 => [(rng.f() * side).round(), (rng.f() * side).round()],
            1 => {
                // On a lake's vertical edge.
                let i = rng.below(cells as u64 + 1) as f64;
                [
                    margin + i * cell,
                    (margin + rng.f() * cells as f64 * cell).round(),
                ]
            }
            _ => [rng.f() * side, rng.f() * side],
        };
        c.add(p);
    }
    c
}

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
            let one = triangulate_with_stack::<1>(&inp, &o).unwrap();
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
