//! The invariant checker: one function that tests, fuzz targets and the C `validate` call
//! all use. It looks only at the input and the output triangles, never at internal state,
//! so it checks the library from outside.
//!
//! Checked, all with exact predicates:
//! 1. every triangle refers to existing, distinct, non-duplicate points and is
//!    counter-clockwise;
//! 2. every directed edge is used once at most (a consistently oriented manifold);
//! 3. every edge shared by two triangles that is not on a constraint is locally Delaunay
//!    (the opposite vertex is not strictly inside the circle);
//! 4. every piece of a ring (split at points lying on it) is an output edge; every piece
//!    of a breakline, and with the convex hull or hole seeds as domain of a ring, is an
//!    output edge or runs through no output triangle (both its sides were removed);
//! 5. every boundary edge of the output (used by one triangle) lies on a ring or on the
//!    convex hull;
//! 6. in `keep_islets` mode with the convex hull as domain, every triangle of the hull is
//!    present.

use alloc::vec::Vec;
use hashbrown::{HashMap, HashSet};

use crate::predicates::{circle_sign, lex_less, orient, strictly_between, Orientation};
use crate::{Domain, Input, Options};

/// The first invariant found broken.
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs)]
pub enum Violation {
    /// A triangle refers to a point that does not exist, twice to one point, or to a
    /// duplicate point instead of its first occurrence.
    BadVertex { triangle: usize },
    /// A triangle is clockwise or flat.
    NotCounterClockwise { triangle: usize },
    /// A directed edge is used by two triangles.
    EdgeUsedTwice { from: u32, to: u32 },
    /// A non-constraint edge is not locally Delaunay.
    NotDelaunay { from: u32, to: u32 },
    /// A ring piece runs through an output triangle without being an edge.
    MissingRingEdge { ring: usize, edge: usize },
    /// A breakline piece passes through an output triangle without being an edge.
    MissingBreakline { breakline: usize, edge: usize },
    /// A boundary edge of the output lies neither on a ring nor on the convex hull.
    StrayBoundary { from: u32, to: u32 },
    /// Keep mode lost triangles: the output does not cover the convex hull.
    HullNotCovered { expected: usize, got: usize },
    /// The input itself is malformed (a polyline's `starts` or a point index out of
    /// range), so there is nothing to check against.
    BadInput { rings: bool, polyline: usize },
}

/// Checks `triangles` as the output of triangulating `input` with `options`.
pub fn check(input: &Input, options: &Options, triangles: &[[u32; 3]]) -> Result<(), Violation> {
    let pts = input.points;
    let n = pts.len();
    // Representative of each point: its first occurrence.
    let mut first: HashMap<(u64, u64), u32> = HashMap::with_capacity(n);
    let mut rep = Vec::with_capacity(n);
    for (i, p) in pts.iter().enumerate() {
        // -0.0 and 0.0 are one point.
        let key = ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits());
        rep.push(*first.entry(key).or_insert(i as u32));
    }
    let p = |v: u32| pts[v as usize];
    for (set, rings) in [(&input.rings, true), (&input.breaklines, false)] {
        let bad_starts = set.starts.windows(2).any(|w| w[0] > w[1])
            || set
                .starts
                .last()
                .is_some_and(|&e| e as usize > set.indices.len());
        if bad_starts {
            return Err(Violation::BadInput { rings, polyline: 0 });
        }
        for k in 0..set.len() {
            if set
                .get(k)
                .is_some_and(|r| r.iter().any(|&v| v as usize >= n))
            {
                return Err(Violation::BadInput { rings, polyline: k });
            }
        }
    }

    // 1, 2.
    let mut edges: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * triangles.len());
    let mut out_of: HashMap<u32, Vec<u32>> = HashMap::new();
    let mut around: HashMap<u32, Vec<u32>> = HashMap::new();
    for (i, t) in triangles.iter().enumerate() {
        if t.iter().any(|&v| v as usize >= n || rep[v as usize] != v)
            || t[0] == t[1]
            || t[1] == t[2]
            || t[0] == t[2]
        {
            return Err(Violation::BadVertex { triangle: i });
        }
        if orient(p(t[0]), p(t[1]), p(t[2])) != Orientation::Ccw {
            return Err(Violation::NotCounterClockwise { triangle: i });
        }
        for k in 0..3 {
            let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            if edges.insert((a, b), c).is_some() {
                return Err(Violation::EdgeUsedTwice { from: a, to: b });
            }
            out_of.entry(a).or_default().push(b);
            around.entry(a).or_default().push(b);
            around.entry(b).or_default().push(a);
        }
    }

    // The constraint pieces, walked along output edges.
    let mut constraint: HashSet<(u32, u32)> = HashSet::new();
    let mut ring_pieces: HashSet<(u32, u32)> = HashSet::new();
    let polylines = [(&input.rings, true), (&input.breaklines, false)];
    for (set, ring) in polylines {
        for k in 0..set.len() {
            let raw = set.get(k).unwrap_or(&[]);
            let mut verts: Vec<(usize, u32)> = Vec::new();
            for (pos, &v) in raw.iter().enumerate() {
                let r = rep[v as usize];
                if verts.last().map(|x| x.1) != Some(r) {
                    verts.push((pos, r));
                }
            }
            if ring {
                while verts.len() > 1 && verts.last().map(|x| x.1) == Some(verts[0].1) {
                    verts.pop();
                }
                if let Some(&f) = verts.first() {
                    verts.push(f);
                }
            }
            for w in verts.windows(2) {
                let ((pos, a), (_, b)) = (w[0], w[1]);
                // Walk from a to b along collinear output edges. A piece that is not an
                // output edge must run through no output triangle (both its sides were
                // removed); the walk then steps to the next point on the segment.
                let mut u = a;
                while u != b {
                    let next = around.get(&u).and_then(|outs| {
                        outs.iter().copied().find(|&x| {
                            x == b
                                || (orient(p(a), p(b), p(x)) == Orientation::Collinear
                                    && strictly_between(p(u), p(b), p(x)))
                        })
                    });
                    if let Some(x) = next {
                        constraint.insert((u.min(x), u.max(x)));
                        if ring {
                            ring_pieces.insert((u.min(x), u.max(x)));
                        }
                        u = x;
                        continue;
                    }
                    let x = next_on_segment(pts, &rep, a, b, u);
                    // With nesting every ring piece has land on one side, so it must be
                    // there; in the other domains both sides may be gone (an islet edge on
                    // the hull, a ring eaten from a seed).
                    let strict = ring && options.domain == Domain::Nesting;
                    if strict
                        || runs_through(&out_of, &edges, pts, u, x)
                        || runs_through(&out_of, &edges, pts, x, u)
                    {
                        return Err(if ring {
                            Violation::MissingRingEdge { ring: k, edge: pos }
                        } else {
                            Violation::MissingBreakline {
                                breakline: k,
                                edge: pos,
                            }
                        });
                    }
                    u = x;
                }
            }
        }
    }

    // 3.
    for (&(a, b), &c) in &edges {
        if a < b {
            if let Some(&d) = edges.get(&(b, a)) {
                if !constraint.contains(&(a, b)) && circle_sign(p(a), p(b), p(c), p(d)) > 0 {
                    return Err(Violation::NotDelaunay { from: a, to: b });
                }
            }
        }
    }

    // 5.
    let hull = hull_edges(pts, &rep);
    for &(a, b) in edges.keys() {
        if !edges.contains_key(&(b, a)) {
            let key = (a.min(b), a.max(b));
            let on_constraint = if options.domain == Domain::HoleSeeds {
                constraint.contains(&key)
            } else {
                ring_pieces.contains(&key)
            };
            if !on_constraint && !hull.contains(&(a, b)) {
                return Err(Violation::StrayBoundary { from: a, to: b });
            }
        }
    }

    // 6.
    if options.keep_islets && options.domain == Domain::ConvexHull {
        let distinct = first.len();
        let h = hull.len();
        let expected = (2 * distinct).saturating_sub(2 + h);
        if triangles.len() != expected {
            return Err(Violation::HullNotCovered {
                expected,
                got: triangles.len(),
            });
        }
    }
    Ok(())
}

/// The point nearest to `u` lying on segment `a b` strictly between `u` and `b`, or `b`.
fn next_on_segment(pts: &[[f64; 2]], rep: &[u32], a: u32, b: u32, u: u32) -> u32 {
    let p = |v: u32| pts[v as usize];
    let mut best = b;
    for (i, &r) in rep.iter().enumerate() {
        let x = i as u32;
        if r != x || x == u || x == b {
            continue;
        }
        if orient(p(a), p(b), p(x)) == Orientation::Collinear
            && strictly_between(p(u), p(best), p(x))
        {
            best = x;
        }
    }
    best
}

/// Does the segment from `u` toward `b` start inside an output triangle at `u`?
fn runs_through(
    out_of: &HashMap<u32, Vec<u32>>,
    edges: &HashMap<(u32, u32), u32>,
    pts: &[[f64; 2]],
    u: u32,
    b: u32,
) -> bool {
    let p = |v: u32| pts[v as usize];
    let Some(outs) = out_of.get(&u) else {
        return false;
    };
    outs.iter().any(|&x| {
        let Some(&y) = edges.get(&(u, x)) else {
            return false;
        };
        // Triangle u, x, y (counter-clockwise): is b's direction strictly inside the angle at u?
        orient(p(u), p(x), p(b)) == Orientation::Ccw && orient(p(u), p(y), p(b)) == Orientation::Cw
    })
}

/// Directed convex hull edges (counter-clockwise), with collinear boundary points kept.
fn hull_edges(pts: &[[f64; 2]], rep: &[u32]) -> HashSet<(u32, u32)> {
    let mut idx: Vec<u32> = (0..pts.len() as u32)
        .filter(|&i| rep[i as usize] == i)
        .collect();
    idx.sort_by(|&a, &b| {
        let (pa, pb) = (pts[a as usize], pts[b as usize]);
        if lex_less(pa, pb) {
            core::cmp::Ordering::Less
        } else if lex_less(pb, pa) {
            core::cmp::Ordering::Greater
        } else {
            core::cmp::Ordering::Equal
        }
    });
    let p = |v: u32| pts[v as usize];
    let chain = |iter: &mut dyn Iterator<Item = u32>| {
        let mut h: Vec<u32> = Vec::new();
        for v in iter {
            while h.len() >= 2
                && orient(p(h[h.len() - 2]), p(h[h.len() - 1]), p(v)) == Orientation::Cw
            {
                h.pop();
            }
            h.push(v);
        }
        h
    };
    let lower = chain(&mut idx.iter().copied());
    let upper = chain(&mut idx.iter().rev().copied());
    let mut set = HashSet::new();
    for w in lower.windows(2).chain(upper.windows(2)) {
        set.insert((w[0], w[1]));
    }
    set
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{PolylineSet, Polylines};
    use alloc::vec;

    const SQUARE: [[f64; 2]; 5] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [1.0, 1.0]];

    fn fan() -> Vec<[u32; 3]> {
        vec![[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]]
    }

    #[test]
    fn accepts_a_valid_mesh() {
        let input = Input::points(&SQUARE);
        assert_eq!(check(&input, &Options::default(), &fan()), Ok(()));
    }

    #[test]
    fn catches_each_broken_invariant() {
        let input = Input::points(&SQUARE);
        let o = Options::default();
        let mut cw = fan();
        cw[0] = [0, 4, 1];
        assert_eq!(
            check(&input, &o, &cw),
            Err(Violation::NotCounterClockwise { triangle: 0 })
        );
        let mut twice = fan();
        twice.push([0, 1, 4]);
        assert!(matches!(
            check(&input, &o, &twice),
            Err(Violation::EdgeUsedTwice { .. })
        ));
        let mut bad = fan();
        bad[1] = [1, 2, 9];
        assert_eq!(
            check(&input, &o, &bad),
            Err(Violation::BadVertex { triangle: 1 })
        );
        // A stray hole: drop one triangle, leaving a boundary edge inside the hull.
        let hole = fan()[1..].to_vec();
        assert!(matches!(
            check(&input, &o, &hole),
            Err(Violation::StrayBoundary { .. })
        ));
        // Not Delaunay: a thin quad split along its long diagonal.
        let thin = [[0.0, 0.0], [10.0, -1.0], [20.0, 0.0], [10.0, 1.0]];
        let input = Input::points(&thin);
        let long = [[0, 1, 2], [0, 2, 3]];
        assert!(matches!(
            check(&input, &o, &long),
            Err(Violation::NotDelaunay { .. })
        ));
        assert_eq!(check(&input, &o, &[[0, 1, 3], [1, 2, 3]]), Ok(()));
        // The long diagonal is fine when it is a constraint.
        let line = PolylineSet::from_slices(&[&[0u32, 2][..]]);
        let input = Input {
            breaklines: line.as_polylines(),
            ..Input::points(&thin)
        };
        assert_eq!(check(&input, &o, &long), Ok(()));
        // But then the short-diagonal mesh misses the breakline.
        assert!(matches!(
            check(&input, &o, &[[0, 1, 3], [1, 2, 3]]),
            Err(Violation::MissingBreakline { breakline: 0, .. })
        ));
        // With nesting a ring always has land on one side: no triangles is wrong.
        let idx = [0u32, 1, 2, 3];
        let starts = [0u32, 4];
        let input = Input {
            rings: Polylines::new(&idx, &starts),
            ..Input::points(&thin)
        };
        assert!(matches!(
            check(&input, &o, &[]),
            Err(Violation::MissingRingEdge { ring: 0, .. })
        ));
        let hull = Options {
            domain: Domain::ConvexHull,
            keep_islets: false,
            ..Options::DEFAULT
        };
        assert_eq!(check(&input, &hull, &[]), Ok(()));
        // Malformed input is reported, not a panic.
        let idx = [0u32, 1, 99];
        let starts = [0u32, 3];
        let input = Input {
            rings: Polylines::new(&idx, &starts),
            ..Input::points(&thin)
        };
        assert_eq!(
            check(&input, &o, &long),
            Err(Violation::BadInput {
                rings: true,
                polyline: 0
            })
        );
        // A ring edge that is missing.
        let idx = [0u32, 1, 2, 3];
        let starts = [0u32, 4];
        let input = Input {
            rings: Polylines::new(&idx, &starts),
            ..Input::points(&thin)
        };
        assert_eq!(check(&input, &o, &[[0, 1, 3], [1, 2, 3]]), Ok(()));
        let idx = [0u32, 1, 2];
        let starts = [0u32, 3];
        let input = Input {
            rings: Polylines::new(&idx, &starts),
            ..Input::points(&thin)
        };
        assert!(matches!(
            check(&input, &o, &[[0, 1, 3], [1, 2, 3]]),
            Err(Violation::MissingRingEdge { ring: 0, .. })
        ));
    }

    #[test]
    fn keep_mode_must_cover_the_hull() {
        let input = Input::points(&SQUARE);
        let o = Options {
            domain: Domain::ConvexHull,
            keep_islets: true,
            ..Options::DEFAULT
        };
        assert_eq!(check(&input, &o, &fan()), Ok(()));
        assert!(matches!(
            check(&input, &o, &fan()[..3]),
            Err(Violation::StrayBoundary { .. }) | Err(Violation::HullNotCovered { .. })
        ));
    }
}
