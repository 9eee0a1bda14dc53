//! The invariant checker: one function that tests, fuzz targets and the C `validate` call
//! all use. It looks only at the input and the output (triangles and added points), never
//! at internal state, so it checks the library from outside.
//!
//! Vertex `v` of the output is input point `v` when `v < n` (`n = input.points.len()`) and
//! added point `steiner[v - n]` otherwise ([`check_mesh`]; [`check`] is the case of no
//! added points). Checked, all with exact predicates unless said otherwise:
//! 1. every added point is finite, in the predicates' exact range, distinct from every
//!    other point, and lies within [`STEINER_TOLERANCE`] of its segments: both of a
//!    crossing's (`segments` two segment numbers), the one of a refinement point on a
//!    segment (`[segment, u32::MAX]`); a free refinement point (`[u32::MAX, u32::MAX]`,
//!    inside the domain or on a convex-hull edge) names none. The crossings come first;
//! 2. every triangle refers to existing, distinct, non-duplicate points and is
//!    counter-clockwise;
//! 3. every directed edge is used once at most (a consistently oriented manifold);
//! 4. every input segment is covered: a chain of pieces from one end to the other, each
//!    an output edge, whose inner vertices are input points exactly on the segment or
//!    vertices within [`STEINER_TOLERANCE`] of it (added points, and input points that
//!    crossings next to them were snapped to). A piece that is not an output edge
//!    must run through no output triangle (both its sides were removed), and for a ring
//!    piece that is allowed only where the fill rule removes both sides: with nesting or
//!    the convex hull as domain, a ring piece over which the rings' multiplicity (the
//!    signed count of ring pieces running over it) is odd under even-odd, or non-zero in
//!    keep mode (any, inside the hull as domain), must be an output edge;
//! 5. every edge shared by two triangles that is not a constraint piece (an output edge
//!    between two vertices of a segment's chain) is locally Delaunay (the opposite vertex
//!    is not strictly inside the circle);
//! 6. no output edge properly crosses a constraint piece;
//! 7. every boundary edge of the output (used by one triangle) lies on a ring piece (any
//!    constraint piece with hole seeds) or on the convex hull;
//! 8. in `keep_islets` mode with the convex hull as domain, every triangle of the hull is
//!    present (nothing inside the hull is outside).
//!
//! The tolerance tests of 1 and 4 are in floating point (with a margin for its rounding);
//! everything else is exact.
//!
//! [`check_quality`] (in `check/quality.rs`) checks a refined mesh against the same input
//! triangulated without refinement: the domain's area, the angle and area criteria with
//! the input-angle exception, the heights of the refinement points, and (in keep mode)
//! the regions.

use alloc::vec::Vec;
use hashbrown::{HashMap, HashSet};

use crate::error::{Polyline, Segment};
use crate::geom::predicates::{
    circle_sign, coordinate_ok, lex_less, orient, segments_cross, Orientation,
};
use crate::input::{Input, Polylines};
use crate::options::{Domain, Fill, Options};
use crate::output::Steiner;

mod quality;
pub use quality::{check_quality, QualityReport, QualityViolation, MARGIN};

/// How far an added point (or an input point a crossing was snapped to) may lie from a
/// segment it is on, relative to the longest of that segment and the added point's own two
/// segments (the core's bound is 2^-48, about 3.6e-15; this leaves room for the float
/// distance test). Four ulps of the largest coordinate involved are allowed on top.
pub const STEINER_TOLERANCE: f64 = 1e-12;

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
    /// A ring piece runs through an output triangle without being an edge, or is missing
    /// where the fill rule keeps one of its sides.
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
    /// Output edge `from - to` properly crosses a piece of constraint segment `segment`.
    CrossesConstraint {
        from: u32,
        to: u32,
        segment: Segment,
    },
    /// Added point `steiner` (vertex `n + steiner`) is not finite, out of the exact range,
    /// equal to another point, or names a segment that does not exist.
    BadSteiner { steiner: usize },
    /// Added point `steiner` lies farther than [`STEINER_TOLERANCE`] from `segment`, one of
    /// its two segments (by global number, [`Input::segment`]).
    SteinerOffSegment { steiner: usize, segment: u32 },
}

/// Checks `triangles` as the output of triangulating `input` with `options`, with no added
/// points: [`check_mesh`] with an empty `steiner`.
pub fn check(input: &Input, options: &Options, triangles: &[[u32; 3]]) -> Result<(), Violation> {
    check_mesh(input, options, triangles, &[])
}

/// Checks `triangles` and the added points `steiner` (vertex `n + k` is `steiner[k]`) as
/// the output of triangulating `input` with `options` (the module documentation lists
/// what is checked).
pub fn check_mesh(
    input: &Input,
    options: &Options,
    triangles: &[[u32; 3]],
    steiner: &[Steiner],
) -> Result<(), Violation> {
    check_mesh_facts(input, options, triangles, steiner).map(|_| ())
}

/// What [`check_mesh`] learnt about a mesh that passed, for [`check_quality`].
pub(crate) struct Facts {
    /// Coordinates by vertex id.
    pub(crate) pos: Vec<[f64; 2]>,
    /// Undirected constraint edges (low, high): every output edge between two vertices on
    /// a ring's or breakline's segment, within rounding of it.
    pub(crate) constraint: HashSet<(u32, u32)>,
    /// Of those, the pieces of the segments' chains (the edges the walk along each
    /// segment took): the others are slivers' edges within an ulp of a segment.
    pub(crate) chain: HashSet<(u32, u32)>,
    /// Directed convex-hull edges, counter-clockwise.
    pub(crate) hull: HashSet<(u32, u32)>,
}

/// [`check_mesh`], keeping what it found.
pub(crate) fn check_mesh_facts(
    input: &Input,
    options: &Options,
    triangles: &[[u32; 3]],
    steiner: &[Steiner],
) -> Result<Facts, Violation> {
    check_input(input)?;
    let v = Vertices::new(input, steiner)?;
    let total = v.pos.len();
    let p = |x: u32| v.pos[x as usize];

    // 2, 3.
    let mut edges: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * triangles.len());
    let mut out_of: HashMap<u32, Vec<u32>> = HashMap::new();
    let mut around: HashMap<u32, Vec<u32>> = HashMap::new();
    for (i, t) in triangles.iter().enumerate() {
        if t.iter()
            .any(|&x| x as usize >= total || v.rep[x as usize] != x)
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

    // 4: every segment walked along output edges, through the vertices lying on it.
    let mut constraint: HashSet<(u32, u32)> = HashSet::new();
    let mut ring_pieces: HashSet<(u32, u32)> = HashSet::new();
    // Per ring piece (low, high): the signed counts of ring pieces over it from low to
    // high, with rings as given and (first) oriented counter-clockwise at their extreme
    // vertex.
    let mut mult: HashMap<(u32, u32), (i64, i64)> = HashMap::new();
    let mut pieces: Vec<(u32, u32, Segment)> = Vec::new();
    let mut seen_pieces: HashSet<(u32, u32)> = HashSet::new();
    // Ring pieces that are not output edges: (from, to, ring, edge).
    let mut missing: Vec<(u32, u32, usize, usize)> = Vec::new();
    for (set, ring) in [(&input.rings, true), (&input.breaklines, false)] {
        for k in 0..set.len() {
            let verts = effective(set.get(k).unwrap_or(&[]), &v.rep, ring);
            let sign = if ring {
                let loop_: Vec<u32> = verts[..verts.len().saturating_sub(1)]
                    .iter()
                    .map(|x| x.1)
                    .collect();
                ring_sign(&v.pos, &loop_)
            } else {
                0
            };
            for w in verts.windows(2) {
                let ((pos, a), (_, b)) = (w[0], w[1]);
                let segment = Segment {
                    polyline: if ring {
                        Polyline::Ring(k as u32)
                    } else {
                        Polyline::Breakline(k as u32)
                    },
                    edge: pos as u32,
                };
                let line = Line::new(&v, a, b);
                let Some((chain, reached)) = walk(&line, &v, &around, &out_of, &edges, a) else {
                    return Err(missing_piece(segment));
                };
                let mut count = |u: u32, y: u32| {
                    let d = if u < y { 1 } else { -1 };
                    let m = mult.entry(key(u, y)).or_insert((0, 0));
                    m.0 += sign * d;
                    m.1 += d;
                };
                let mut u = a;
                let mut on_chain: HashSet<(u32, u32)> = HashSet::new();
                for &(x, gap) in &chain {
                    if ring {
                        if gap {
                            missing.push((u, x, k, pos));
                        }
                        count(u, x);
                    }
                    on_chain.insert((u, x));
                    if seen_pieces.insert(key(u, x)) {
                        pieces.push((u, x, segment));
                    }
                    u = x;
                }
                // Every output edge between two vertices on the segment lies along it
                // (within the bound): a constraint, even where it skips a vertex (a piece
                // through an added point may pass a vertex on the segment by an ulp,
                // leaving a sliver), with the segment's multiplicity.
                for &u in &reached {
                    for &y in around.get(&u).map_or(&[][..], |o| &o[..]) {
                        if line.ahead(&v, u, y) {
                            constraint.insert(key(u, y));
                            if ring {
                                ring_pieces.insert(key(u, y));
                                if !on_chain.contains(&(u, y)) {
                                    count(u, y);
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    // The signed multiplicities over the piece `u -> x` (normalised, as given): by how
    // much the winding numbers drop from its left side to its right.
    let mult_along = |u: u32, x: u32| {
        let m = mult.get(&key(u, x)).copied().unwrap_or((0, 0));
        if u < x {
            m
        } else {
            (-m.0, -m.1)
        }
    };
    let hull = hull_edges(&v.pos, &v.rep);
    let bonus = i64::from(options.domain == Domain::ConvexHull);
    // Whether a face of winding numbers `(normalised, given)` is kept: inside the hull as
    // the domain nothing is outside (docs/topology.md, "Fill rules").
    let hull_domain = options.domain == Domain::ConvexHull;
    let kept = |(w, given): (i64, i64)| {
        (w != 0 || hull_domain)
            && (options.keep_islets
                || match options.fill {
                    Fill::EvenOdd => w % 2 != 0,
                    Fill::Winding => given > 0,
                })
    };
    if options.domain != Domain::HoleSeeds {
        for &(u, x, ring, edge) in &missing {
            let bad = if hull.contains(&(u, x)) || hull.contains(&(x, u)) {
                // Outside the hull nothing is kept; inside, the winding number next to
                // the hull is the hull's and that of the ring pieces along it.
                let (m, given) = if hull.contains(&(u, x)) {
                    mult_along(u, x)
                } else {
                    mult_along(x, u)
                };
                kept((bonus + m, bonus + given))
            } else {
                // Both sides inside the hull: their winding numbers differ by `m`.
                let m = mult_along(u, x).0;
                if options.keep_islets {
                    hull_domain || m != 0
                } else {
                    options.fill == Fill::EvenOdd && m % 2 != 0
                }
            };
            if bad {
                return Err(Violation::MissingRingEdge { ring, edge });
            }
        }
    }

    // 5.
    for (&(a, b), &c) in &edges {
        if a < b {
            if let Some(&d) = edges.get(&(b, a)) {
                if !constraint.contains(&(a, b)) && circle_sign(p(a), p(b), p(c), p(d)) > 0 {
                    return Err(Violation::NotDelaunay { from: a, to: b });
                }
            }
        }
    }

    // 6.
    let undirected: Vec<(u32, u32)> = edges
        .keys()
        .copied()
        .filter(|&(a, b)| a < b || !edges.contains_key(&(b, a)))
        .collect();
    if let Some((from, to, segment)) = crossing(&v.pos, &undirected, &pieces) {
        return Err(Violation::CrossesConstraint { from, to, segment });
    }

    // 7.
    for &(a, b) in edges.keys() {
        if !edges.contains_key(&(b, a)) {
            let on_constraint = if options.domain == Domain::HoleSeeds {
                constraint.contains(&key(a, b))
            } else {
                ring_pieces.contains(&key(a, b))
            };
            if !on_constraint && !hull.contains(&(a, b)) {
                return Err(Violation::StrayBoundary { from: a, to: b });
            }
        }
    }

    // 8.
    if options.keep_islets && hull_domain {
        let h = hull.len();
        let expected = (2 * v.distinct).saturating_sub(2 + h);
        if triangles.len() != expected {
            return Err(Violation::HullNotCovered {
                expected,
                got: triangles.len(),
            });
        }
    }
    Ok(Facts {
        pos: v.pos,
        constraint,
        chain: seen_pieces,
        hull,
    })
}

/// The input's own consistency: `starts` and point indices in range.
fn check_input(input: &Input) -> Result<(), Violation> {
    let n = input.points.len();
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
    Ok(())
}

/// The exact key of a point: -0.0 and 0.0 are one point.
fn point_key(p: [f64; 2]) -> (u64, u64) {
    ((p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits())
}

/// Undirected edge key.
fn key(a: u32, b: u32) -> (u32, u32) {
    (a.min(b), a.max(b))
}

/// Every vertex of the output: input points, then added points.
struct Vertices {
    /// Coordinates by vertex id.
    pos: Vec<[f64; 2]>,
    /// The vertex each id stands for: the first of equal input points; itself for an
    /// added point.
    rep: Vec<u32>,
    /// Per vertex: 0 for an input point or a free refinement point, the length of its
    /// longest segment for an added point on segments (the scale of its error bound).
    scale: Vec<f64>,
    /// Number of distinct vertices.
    distinct: usize,
}

impl Vertices {
    /// Collects the vertices, checking every added point (invariant 1).
    fn new(input: &Input, steiner: &[Steiner]) -> Result<Self, Violation> {
        let pts = input.points;
        let n = pts.len();
        let mut first: HashMap<(u64, u64), u32> = HashMap::with_capacity(n + steiner.len());
        let mut rep = Vec::with_capacity(n + steiner.len());
        for (i, &p) in pts.iter().enumerate() {
            rep.push(*first.entry(point_key(p)).or_insert(i as u32));
        }
        let mut pos = pts.to_vec();
        let mut scale = alloc::vec![0.0; n];
        let mut refined = false;
        for (k, s) in steiner.iter().enumerate() {
            let bad = Violation::BadSteiner { steiner: k };
            // A crossing names two segments, a refinement point one (first) or none; no
            // crossing after a refinement point.
            let named = match s.segments {
                [u32::MAX, u32::MAX] => 0,
                [_, u32::MAX] => 1,
                [u32::MAX, _] => return Err(bad),
                _ if refined => return Err(bad),
                _ => 2,
            };
            refined |= named < 2;
            let q = s.point;
            if !q.iter().all(|&c| c.is_finite() && coordinate_ok(c)) {
                return Err(bad);
            }
            let id = (n + k) as u32;
            if first.insert(point_key(q), id).is_some() {
                return Err(bad);
            }
            let mut ends = [(0, 0); 2];
            for (j, &segment) in s.segments[..named].iter().enumerate() {
                ends[j] = segment_ends(input, &rep[..n], segment).ok_or(bad.clone())?;
            }
            let ends = &ends[..named];
            let length = |&(a, b): &(u32, u32)| distance(pts[a as usize], pts[b as usize]);
            let sc = ends.iter().map(length).fold(0.0, f64::max);
            for (j, &(a, b)) in ends.iter().enumerate() {
                if !near_segment(pts[a as usize], pts[b as usize], q, sc) {
                    return Err(Violation::SteinerOffSegment {
                        steiner: k,
                        segment: s.segments[j],
                    });
                }
            }
            pos.push(q);
            rep.push(id);
            scale.push(sc);
        }
        Ok(Vertices {
            pos,
            rep,
            scale,
            distinct: first.len(),
        })
    }
}

/// The end points (representatives) of segment `id` ([`Input::segment`]): the vertex at
/// its entry and the next different one along the polyline.
fn segment_ends(input: &Input, rep: &[u32], id: u32) -> Option<(u32, u32)> {
    let seg = input.segment(id)?;
    let (set, ring, k): (&Polylines, bool, u32) = match seg.polyline {
        Polyline::Ring(k) => (&input.rings, true, k),
        Polyline::Breakline(k) => (&input.breaklines, false, k),
    };
    let raw = set.get(k as usize)?;
    let e = seg.edge as usize;
    let a = rep[*raw.get(e)? as usize];
    for step in 1..raw.len() {
        let i = if ring {
            (e + step) % raw.len()
        } else {
            e + step
        };
        let b = rep[*raw.get(i)? as usize];
        if b != a {
            return Some((a, b));
        }
    }
    None
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    libm::hypot(b[0] - a[0], b[1] - a[1])
}

/// Is `q` within the added points' bound of the segment `a b` (floating point, with
/// room for its rounding)? `scale` is the length the bound is relative to.
fn near_segment(a: [f64; 2], b: [f64; 2], q: [f64; 2], scale: f64) -> bool {
    let d = [b[0] - a[0], b[1] - a[1]];
    let w = [q[0] - a[0], q[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let len = libm::sqrt(l2);
    // Within the segment's extent, and off its line by twice the area over the length
    // (from the adaptive area: accurate where a float foot point would not be, for
    // segments far longer than their distance to q).
    let t = if l2 > 0.0 {
        (w[0] * d[0] + w[1] * d[1]) / l2
    } else {
        0.0
    };
    let mq = q[0].abs().max(q[1].abs());
    let off = if len > 0.0 && (-1e-9..=1.0 + 1e-9).contains(&t) {
        crate::geom::predicates::orient_value(a, b, q).abs() / len
    } else {
        distance(a, q).min(distance(b, q))
    };
    // The bound: relative to the segment, but never more than 2^-40 of q's coordinates
    // (the core snaps within 2^-42 of a piece's length and 2^-46 of the coordinates).
    let bound = (STEINER_TOLERANCE * scale.max(len)).min(mq * (1.0 / (1u64 << 40) as f64));
    off <= bound + 4.0 * f64::EPSILON * mq
}

/// The effective vertices of a polyline as `(input position, representative)`:
/// consecutive repeats dropped; a ring closed by repeating its first vertex at the end.
fn effective(raw: &[u32], rep: &[u32], ring: bool) -> Vec<(usize, u32)> {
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
    verts
}

/// +1 when the ring (its effective vertices, not closed) turns counter-clockwise at its
/// lexicographically smallest vertex (its first visit there), -1 when clockwise; by the
/// sign of its area when that vertex is a spike.
fn ring_sign(pos: &[[f64; 2]], ring: &[u32]) -> i64 {
    let k = ring.len();
    if k < 3 {
        return 1;
    }
    let p = |i: usize| pos[ring[i] as usize];
    let mut m = 0;
    for i in 1..k {
        if lex_less(p(i), p(m)) {
            m = i;
        }
    }
    match orient(p((m + k - 1) % k), p(m), p((m + 1) % k)) {
        Orientation::Ccw => 1,
        Orientation::Cw => -1,
        // A spike there: the sign of the area, as the core decides (0 counts as
        // counter-clockwise).
        Orientation::Collinear => {
            let o = p(0);
            let area: f64 = (0..k)
                .map(|i| {
                    let (a, b) = (p(i), p((i + 1) % k));
                    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
                })
                .sum();
            if area >= 0.0 {
                1
            } else {
                -1
            }
        }
    }
}

/// The violation for a piece of `segment` that runs through an output triangle.
fn missing_piece(segment: Segment) -> Violation {
    let edge = segment.edge as usize;
    match segment.polyline {
        Polyline::Ring(k) => Violation::MissingRingEdge {
            ring: k as usize,
            edge,
        },
        Polyline::Breakline(k) => Violation::MissingBreakline {
            breakline: k as usize,
            edge,
        },
    }
}

/// One input segment `a -> b`, for walking it through the vertices on it.
struct Line {
    a: [f64; 2],
    b: [f64; 2],
    end: u32,
    /// The coordinate that orders points along the segment and its direction, then the
    /// other coordinate's direction (ties between points an ulp apart).
    axis: usize,
    sign: [f64; 2],
    length: f64,
}

impl Line {
    fn new(v: &Vertices, a: u32, b: u32) -> Self {
        let (pa, pb) = (v.pos[a as usize], v.pos[b as usize]);
        let d = [pb[0] - pa[0], pb[1] - pa[1]];
        let axis = usize::from(d[1].abs() > d[0].abs());
        Line {
            a: pa,
            b: pb,
            end: b,
            axis,
            sign: [
                if d[axis] > 0.0 { 1.0 } else { -1.0 },
                if d[1 - axis] < 0.0 { -1.0 } else { 1.0 },
            ],
            length: distance(pa, pb),
        }
    }

    /// Position of vertex `x` along the segment (exact order of the points on it).
    fn along(&self, v: &Vertices, x: u32) -> [f64; 2] {
        let q = v.pos[x as usize];
        [q[self.axis] * self.sign[0], q[1 - self.axis] * self.sign[1]]
    }

    /// Is `x` before `y` along the segment?
    fn before(&self, v: &Vertices, x: u32, y: u32) -> bool {
        let (a, b) = (self.along(v, x), self.along(v, y));
        a[0] < b[0] || (a[0] == b[0] && a[1] < b[1])
    }

    /// Is `x` the end, or a vertex on the segment strictly between `u` and the end: a
    /// point exactly on it, or within the bound?
    fn ahead(&self, v: &Vertices, u: u32, x: u32) -> bool {
        if x == self.end {
            return true;
        }
        if !(self.before(v, u, x) && self.before(v, x, self.end)) {
            return false;
        }
        // An input point exactly on it, or any vertex within the bound (an input point
        // may be where crossings within the bound of it were snapped to).
        let q = v.pos[x as usize];
        orient(self.a, self.b, q) == Orientation::Collinear
            || near_segment(self.a, self.b, q, self.length.max(v.scale[x as usize]))
    }

    /// The vertex on the segment nearest to `u` beyond it, or the end.
    fn next_vertex(&self, v: &Vertices, u: u32) -> u32 {
        let mut best = self.end;
        for x in 0..v.pos.len() as u32 {
            if v.rep[x as usize] == x
                && x != u
                && x != self.end
                && self.before(v, x, best)
                && self.ahead(v, u, x)
            {
                best = x;
            }
        }
        best
    }
}

/// One step of a segment's chain: the vertex reached, and whether by a gap (no output
/// edge, both sides removed).
type Step = (u32, bool);

/// How many of the farthest vertices reached [`walk`] tries a gap from, per gap.
const GAP_TRIES: usize = 8;

/// The chain of a segment from `a` to its end with the fewest gaps, as `(vertex, gap)`
/// steps: each step an output edge to a vertex ahead on the segment, or a gap to the next
/// vertex on the segment that runs through no output triangle (both sides removed). A
/// search in layers: every vertex reachable along output edges first, then gaps from the
/// farthest of them (two vertices an ulp apart may both be on the segment, with the
/// edges through either). Also every vertex reached on the segment. `None` when no chain
/// is found.
fn walk(
    line: &Line,
    v: &Vertices,
    around: &HashMap<u32, Vec<u32>>,
    out_of: &HashMap<u32, Vec<u32>>,
    edges: &HashMap<(u32, u32), u32>,
    a: u32,
) -> Option<(Vec<Step>, Vec<u32>)> {
    // Per vertex reached: where from, and whether by a gap.
    let mut parent: HashMap<u32, (u32, bool)> = HashMap::new();
    parent.insert(a, (a, false));
    let mut layer = alloc::vec![a];
    loop {
        let mut reached = layer.clone();
        let mut stack = layer;
        while let Some(u) = stack.pop() {
            for &x in around.get(&u).map_or(&[][..], |o| &o[..]) {
                if !parent.contains_key(&x) && line.ahead(v, u, x) {
                    parent.insert(x, (u, false));
                    stack.push(x);
                    reached.push(x);
                }
            }
        }
        if parent.contains_key(&line.end) {
            break;
        }
        reached.sort_by(|&x, &y| {
            if line.before(v, y, x) {
                core::cmp::Ordering::Less
            } else if line.before(v, x, y) {
                core::cmp::Ordering::Greater
            } else {
                core::cmp::Ordering::Equal
            }
        });
        layer = Vec::new();
        for &u in reached.iter().take(GAP_TRIES) {
            let x = line.next_vertex(v, u);
            if !parent.contains_key(&x)
                && !runs_through(out_of, edges, &v.pos, u, x)
                && !runs_through(out_of, edges, &v.pos, x, u)
            {
                parent.insert(x, (u, true));
                layer.push(x);
            }
        }
        if layer.is_empty() {
            return None;
        }
    }
    let mut steps = Vec::new();
    let mut x = line.end;
    while x != a {
        let (u, gap) = parent[&x];
        steps.push((x, gap));
        x = u;
    }
    steps.reverse();
    Some((steps, parent.into_keys().collect()))
}

/// Does the segment from `u` toward `b` start inside an output triangle at `u`?
fn runs_through(
    out_of: &HashMap<u32, Vec<u32>>,
    edges: &HashMap<(u32, u32), u32>,
    pos: &[[f64; 2]],
    u: u32,
    b: u32,
) -> bool {
    let p = |v: u32| pos[v as usize];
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

/// A uniform grid of `cells` by `cells` over a bounding box, for finding the output edges
/// near a segment.
struct Grid {
    lo: [f64; 2],
    span: [f64; 2],
    cells: usize,
}

impl Grid {
    fn cell(&self, c: f64, i: usize) -> usize {
        if self.span[i].is_nan() || self.span[i] <= 0.0 {
            return 0;
        }
        let f = (c - self.lo[i]) / self.span[i] * self.cells as f64;
        (f.max(0.0) as usize).min(self.cells - 1)
    }

    /// Calls `f` with every cell the segment `p q` may pass through (a cell of margin
    /// around the float estimate of its rows in each column).
    fn cover(&self, p: [f64; 2], q: [f64; 2], mut f: impl FnMut(usize)) {
        let g = self.cells;
        let (x0, x1) = (p[0].min(q[0]), p[0].max(q[0]));
        let (y0, y1) = (p[1].min(q[1]), p[1].max(q[1]));
        let (cx0, cx1) = (self.cell(x0, 0), self.cell(x1, 0));
        let (cy0, cy1) = (self.cell(y0, 1), self.cell(y1, 1));
        let w = self.span[0] / g as f64;
        for cx in cx0..=cx1 {
            let (mut r0, mut r1) = (cy0, cy1);
            if q[0] != p[0] && w > 0.0 {
                let xa = (self.lo[0] + cx as f64 * w).max(x0);
                let xb = (self.lo[0] + (cx + 1) as f64 * w).min(x1);
                let slope = (q[1] - p[1]) / (q[0] - p[0]);
                let (ya, yb) = (p[1] + (xa - p[0]) * slope, p[1] + (xb - p[0]) * slope);
                if ya.is_finite() && yb.is_finite() {
                    r0 = self.cell(ya.min(yb), 1).saturating_sub(1).max(cy0);
                    r1 = (self.cell(ya.max(yb), 1) + 1).min(cy1);
                }
            }
            for cy in r0..=r1 {
                f(cx * g + cy);
            }
        }
    }
}

/// An output edge that properly crosses a constraint piece, with the piece's segment.
fn crossing(
    pos: &[[f64; 2]],
    edges: &[(u32, u32)],
    pieces: &[(u32, u32, Segment)],
) -> Option<(u32, u32, Segment)> {
    if edges.is_empty() || pieces.is_empty() {
        return None;
    }
    let p = |v: u32| pos[v as usize];
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for &(a, b) in edges {
        for q in [p(a), p(b)] {
            for i in 0..2 {
                lo[i] = lo[i].min(q[i]);
                hi[i] = hi[i].max(q[i]);
            }
        }
    }
    let cells = (libm::sqrt(edges.len() as f64) as usize).clamp(1, 2048);
    let grid = Grid {
        lo,
        span: [hi[0] - lo[0], hi[1] - lo[1]],
        cells,
    };
    // The edges by cell, compressed: cell `c` holds `items[start[c]..start[c + 1]]`.
    let mut start = alloc::vec![0u32; cells * cells + 1];
    for &(a, b) in edges {
        grid.cover(p(a), p(b), |c| start[c + 1] += 1);
    }
    for c in 0..cells * cells {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut items = alloc::vec![0u32; start[cells * cells] as usize];
    for (i, &(a, b)) in edges.iter().enumerate() {
        grid.cover(p(a), p(b), |c| {
            items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        });
    }
    let mut stamp = alloc::vec![0u32; edges.len()];
    for (k, &(u, x, segment)) in pieces.iter().enumerate() {
        let mark = k as u32 + 1;
        let mut found = None;
        grid.cover(p(u), p(x), |c| {
            for &e in &items[start[c] as usize..start[c + 1] as usize] {
                if found.is_some() || stamp[e as usize] == mark {
                    continue;
                }
                stamp[e as usize] = mark;
                let (a, b) = edges[e as usize];
                if a != u && a != x && b != u && b != x && segments_cross(p(a), p(b), p(u), p(x)) {
                    found = Some((a, b, segment));
                }
            }
        });
        if found.is_some() {
            return found;
        }
    }
    None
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
    use crate::input::{PolylineSet, Polylines};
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

    const KEEP_HULL: Options = Options {
        domain: Domain::ConvexHull,
        keep_islets: true,
        ..Options::DEFAULT
    };

    /// Two crossing diagonals of a 2x2 square: one added point at (1, 1).
    fn crossing_diagonals() -> (Vec<[u32; 3]>, Steiner) {
        let s = Steiner {
            point: [1.0, 1.0],
            z: f64::NAN,
            segments: [0, 2],
        };
        (fan(), s)
    }

    #[test]
    fn added_points_are_vertices_on_their_segments() {
        let lines = PolylineSet::from_slices(&[&[0u32, 2][..], &[1, 3][..]]);
        let input = Input {
            breaklines: lines.as_polylines(),
            ..Input::points(&SQUARE[..4])
        };
        let o = Options::default();
        let (tris, s) = crossing_diagonals();
        assert_eq!(check_mesh(&input, &o, &tris, &[s]), Ok(()));
        assert_eq!(check_mesh(&input, &KEEP_HULL, &tris, &[s]), Ok(()));
        // Without the added point vertex 4 does not exist.
        assert_eq!(
            check(&input, &o, &tris),
            Err(Violation::BadVertex { triangle: 0 })
        );
        // Within the tolerance (an ulp off) is fine, farther is not.
        let ulp = Steiner {
            point: [1.0 + f64::EPSILON, 1.0],
            ..s
        };
        assert_eq!(check_mesh(&input, &o, &tris, &[ulp]), Ok(()));
        let off = Steiner {
            point: [1.0, 1.0 + 1e-9],
            ..s
        };
        assert_eq!(
            check_mesh(&input, &o, &tris, &[off]),
            Err(Violation::SteinerOffSegment {
                steiner: 0,
                segment: 0
            })
        );
        for bad in [
            Steiner {
                point: [f64::NAN, 1.0],
                ..s
            },
            Steiner {
                point: [2.0, 2.0],
                ..s
            },
            Steiner {
                segments: [0, 7],
                ..s
            },
            // Entry 1 is the last vertex of breakline 0: no segment starts there.
            Steiner {
                segments: [1, 2],
                ..s
            },
        ] {
            assert_eq!(
                check_mesh(&input, &o, &tris, &[bad]),
                Err(Violation::BadSteiner { steiner: 0 })
            );
        }
        // A mesh that ignores the added point misses the other diagonal.
        let tris = [[0, 1, 2], [0, 2, 3]];
        assert_eq!(
            check_mesh(&input, &o, &tris, &[s]),
            Err(Violation::MissingBreakline {
                breakline: 1,
                edge: 0
            })
        );
    }

    #[test]
    fn refinement_points_name_one_segment_or_none() {
        let line = PolylineSet::from_slices(&[&[0u32, 2][..]]);
        let input = Input {
            breaklines: line.as_polylines(),
            ..Input::points(&SQUARE[..4])
        };
        let o = Options::default();
        let on = Steiner {
            point: [1.0, 1.0],
            z: f64::NAN,
            segments: [0, u32::MAX],
        };
        assert_eq!(check_mesh(&input, &o, &fan(), &[on]), Ok(()));
        // Off the segment it names.
        let off = Steiner {
            point: [1.0, 1.0 + 1e-9],
            ..on
        };
        assert_eq!(
            check_mesh(&input, &o, &fan(), &[off]),
            Err(Violation::SteinerOffSegment {
                steiner: 0,
                segment: 0
            })
        );
        // Free: no segment to be on, but the breakline must still run through it.
        let free = Steiner {
            segments: [u32::MAX, u32::MAX],
            ..on
        };
        assert_eq!(check_mesh(&input, &o, &fan(), &[free]), Ok(()));
        assert_eq!(
            check_mesh(&Input::points(&SQUARE[..4]), &o, &fan(), &[free]),
            Ok(())
        );
        // A second segment without a first, an unknown segment, and a crossing after a
        // refinement point are malformed.
        let lines = PolylineSet::from_slices(&[&[0u32, 2][..], &[1, 3][..]]);
        let input = Input {
            breaklines: lines.as_polylines(),
            ..Input::points(&SQUARE[..4])
        };
        for bad in [[u32::MAX, 0], [5, u32::MAX]] {
            let s = Steiner {
                segments: bad,
                ..on
            };
            assert_eq!(
                check_mesh(&input, &o, &fan(), &[s]),
                Err(Violation::BadSteiner { steiner: 0 })
            );
        }
        let cross = Steiner {
            segments: [0, 2],
            ..on
        };
        let refined = Steiner {
            point: [0.5, 1.5],
            z: f64::NAN,
            segments: [u32::MAX, u32::MAX],
        };
        assert_eq!(
            check_mesh(&input, &o, &[], &[refined, cross]),
            Err(Violation::BadSteiner { steiner: 1 })
        );
    }

    #[test]
    fn an_edge_crossing_a_removed_piece_is_caught() {
        // The breakline runs through no triangle at its ends, but one triangle straddles
        // its middle.
        let p = [
            [0.0, 0.0],
            [10.0, 0.0],
            [4.0, -1.0],
            [6.0, -1.0],
            [5.0, 1.0],
        ];
        let line = PolylineSet::from_slices(&[&[0u32, 1][..]]);
        let input = Input {
            breaklines: line.as_polylines(),
            ..Input::points(&p)
        };
        let o = Options {
            domain: Domain::HoleSeeds,
            ..Options::DEFAULT
        };
        let segment = Segment {
            polyline: Polyline::Breakline(0),
            edge: 0,
        };
        assert!(matches!(
            check(&input, &o, &[[2, 3, 4]]),
            Err(Violation::CrossesConstraint { segment: s, .. }) if s == segment
        ));
        assert!(segments_cross([4.0, -1.0], [5.0, 1.0], p[0], p[1]));
        assert!(!segments_cross([4.0, -1.0], [5.0, 0.0], p[0], p[1]));
    }

    #[test]
    fn a_shared_ring_edge_may_be_missing_where_both_sides_go() {
        // A 4x4 shore and a 2x2 lake in its corner sharing two edges with it: the
        // L-shaped land. Even-odd: the lake (inside both) is removed up to the shore.
        let p = [
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 4.0],
            [0.0, 4.0],
            [2.0, 0.0],
            [2.0, 2.0],
            [0.0, 2.0],
        ];
        let rings = PolylineSet::from_slices(&[&[0u32, 1, 2, 3][..], &[0, 4, 5, 6][..]]);
        let input = Input {
            rings: rings.as_polylines(),
            ..Input::points(&p)
        };
        let land = [[4, 1, 5], [1, 2, 5], [5, 2, 3], [5, 3, 6]];
        assert_eq!(check(&input, &Options::default(), &land), Ok(()));
        // In keep mode the lake is kept, and under winding it is land (the union).
        for o in [
            Options {
                keep_islets: true,
                ..Options::DEFAULT
            },
            Options {
                fill: Fill::Winding,
                ..Options::DEFAULT
            },
        ] {
            assert!(matches!(
                check(&input, &o, &land),
                Err(Violation::MissingRingEdge { .. })
            ));
        }
        // The lake given clockwise: winding number 0 in the lake under winding.
        let rings = PolylineSet::from_slices(&[&[0u32, 1, 2, 3][..], &[6, 5, 4, 0][..]]);
        let input = Input {
            rings: rings.as_polylines(),
            ..Input::points(&p)
        };
        let winding = Options {
            fill: Fill::Winding,
            ..Options::DEFAULT
        };
        assert_eq!(check(&input, &winding, &land), Ok(()));
    }

    #[test]
    fn keep_mode_covers_the_hull_even_where_the_winding_number_is_0() {
        // A ring pinched at (2, 1): its left lobe counter-clockwise once normalised, its
        // right lobe clockwise, so with the hull the right lobe has winding number 0 (an
        // islet, not outside: docs/topology.md, "Fill rules").
        let p = [
            [2.0, 1.0],
            [3.0, 0.0],
            [4.0, 1.0],
            [3.0, 2.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [1.0, 2.0],
        ];
        let ring = PolylineSet::from_slices(&[&[0u32, 1, 2, 3, 0, 4, 5, 6][..]]);
        let input = Input {
            rings: ring.as_polylines(),
            ..Input::points(&p)
        };
        let all = [
            [4, 1, 0],
            [0, 3, 6],
            [4, 0, 5],
            [5, 0, 6],
            [0, 1, 2],
            [0, 2, 3],
        ];
        assert_eq!(check(&input, &KEEP_HULL, &all), Ok(()));
        // Without the right lobe its outer ring edges have a kept side and no triangle.
        assert_eq!(
            check(&input, &KEEP_HULL, &all[..4]),
            Err(Violation::MissingRingEdge { ring: 0, edge: 1 })
        );
        // In delete mode the lobe (W = 0, even) goes.
        let hull = Options {
            keep_islets: false,
            ..KEEP_HULL
        };
        assert_eq!(check(&input, &hull, &all[..4]), Ok(()));
    }
}
