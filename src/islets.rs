//! The pipeline, ring nesting and the islet search.
//!
//! Phases of [`run`]:
//! 1. Validate: coordinates, polyline arrays and indices, ring lengths.
//! 2. Hilbert sort and Delaunay triangulation of all points (`delaunay`); duplicates are
//!    merged into their first vertex and every polyline is read through that mapping.
//! 3. Embed ring edges, then breakline edges (`constrain`), naming the segments at fault
//!    on a crossing or an overlap; a ring that passes a point twice is refused.
//! 4. Trace every ring's edge chain in the finished mesh: set the [`INNER`] flag on the
//!    half of each ring edge that faces the ring's interior (orientation comes from the
//!    exact turn at the ring's lexicographically smallest vertex, never from the caller),
//!    and record, per ring segment, `(inner half-edge out of the segment's first vertex,
//!    ring)` in a table sorted by half-edge: one pair per segment however often points on
//!    it split it (see [`ring_of`]). Check every vertex where rings meet.
//! 5. Nesting without touching the whole mesh: for each ring `k`, walk from the face just
//!    outside `k` at its lexicographically smallest vertex `v` along the ray leaving `v`
//!    to the left, tilted infinitesimally upward (symbolic perturbation: it never meets a
//!    vertex, and every test is a comparison of coordinates), until it meets a ring edge
//!    of some ring `j` or leaves the hull. If the walk ends inside `j`, `j` is `k`'s
//!    parent; if outside, `k` is `j`'s sibling; at the hull, `k` is outermost. `j`'s
//!    smallest vertex is smaller than `v`, so following these links always ends; they are
//!    resolved in one pass by reversing each path of links as it is followed (no stack,
//!    no sort). The walk crosses only the triangles between `k` and its nearest ring to
//!    the left.
//! 6. The islet search of the paper: seed from both sides of every ring edge (every
//!    piece of every segment) whose side is to be removed (or, in keep mode, from every
//!    side), pop a triangle, record it, push its neighbours across non-ring edges. The
//!    stack is a fixed `heapless::Vec`; when it is full the neighbour goes into a spill set
//!    (one bit per triangle, beside the marks) and, once the stack drains, a scan of the
//!    spill set refills it, so the result does not depend on the capacity and a face of
//!    any size costs time in proportion to its triangles (plus a few scans of `2n` bits).
//! 7. Output: kept triangles counter-clockwise by input index, with region id and depth.
//!
//! Regions: a face (a set of triangles connected across non-ring edges) just inside ring
//! `k` has depth `d(k) + o`, where `d(k)` counts the rings containing `k` and `o` is 0 for
//! [`Domain::Nesting`] and 1 for [`Domain::ConvexHull`]; just outside `k` it has one less.
//! Depth < 0 is outside (always removed), even depth is land (region 0), odd depth is an
//! islet (region `r + 1` for its innermost ring `r`).

use crate::constrain::{self, Hit};
use crate::delaunay::{self, DUP};
use crate::mesh::{next, prev, tri, Mesh, GHOST, INNER, NONE};
use crate::predicates::{coordinate_ok, lex_less, orient, strictly_between, Orientation};
use crate::storage::{Layout, RING_WORDS};
use crate::{
    Domain, Error, Input, Observer, Options, Output, Phase, Polyline, Polylines, Segment, Summary,
};

/// Default capacity of the islet search stack (entries of 4 bytes).
pub const DEFAULT_STACK: usize = 1024;

const NOT_DONE: u32 = 1 << 31;

/// Point index → the vertex that represents it (itself, or the first equal point).
#[inline(always)]
fn rep(vinfo: &[u32], v: u32) -> u32 {
    let i = vinfo[v as usize];
    if i & DUP != 0 {
        i & !DUP
    } else {
        v
    }
}

/// The effective vertices of a polyline: duplicates mapped to their representative,
/// consecutive repeats dropped, and for a ring trailing repeats of the first vertex
/// dropped. Yields `(input position, vertex)`. The cursor holds no borrow, so the caller
/// may change the mesh between steps (duplicate marks in `vinfo` never change).
#[derive(Clone, Copy)]
struct Cursor {
    pos: usize,
    end: usize,
    last: u32,
}

impl Cursor {
    fn new(raw: &[u32], vinfo: &[u32], ring: bool) -> Self {
        let mut end = raw.len();
        if ring && end > 0 {
            let first = rep(vinfo, raw[0]);
            while end > 1 && rep(vinfo, raw[end - 1]) == first {
                end -= 1;
            }
        }
        Cursor {
            pos: 0,
            end,
            last: NONE,
        }
    }

    fn step(&mut self, raw: &[u32], vinfo: &[u32]) -> Option<(u32, u32)> {
        while self.pos < self.end {
            let p = self.pos;
            self.pos += 1;
            let v = rep(vinfo, raw[p]);
            if v != self.last {
                self.last = v;
                return Some((p as u32, v));
            }
        }
        None
    }
}

/// [`Cursor`] as an iterator, borrowing the arrays.
struct Effective<'a> {
    raw: &'a [u32],
    vinfo: &'a [u32],
    cursor: Cursor,
}

impl<'a> Effective<'a> {
    fn new(raw: &'a [u32], vinfo: &'a [u32], ring: bool) -> Self {
        Effective {
            raw,
            vinfo,
            cursor: Cursor::new(raw, vinfo, ring),
        }
    }
}

impl Iterator for Effective<'_> {
    type Item = (u32, u32);
    fn next(&mut self) -> Option<(u32, u32)> {
        self.cursor.step(self.raw, self.vinfo)
    }
}

/// Raw version for validation before the triangulation exists: no duplicate mapping.
fn raw_distinct(raw: &[u32], ring: bool) -> u32 {
    let mut end = raw.len();
    if ring && end > 0 {
        while end > 1 && raw[end - 1] == raw[0] {
            end -= 1;
        }
    }
    let mut count = 0;
    let mut last = u32::MAX;
    for &v in &raw[..end] {
        if v != last {
            count += 1;
            last = v;
        }
    }
    count
}

fn validate_polylines(set: &Polylines, breaklines: bool, n: usize) -> Result<(), Error> {
    if !set.starts.is_empty() {
        let bad = |position: usize| Error::BadPolylineStarts {
            breaklines,
            position: position as u32,
        };
        if set.starts[0] != 0 {
            return Err(bad(0));
        }
        for i in 1..set.starts.len() {
            if set.starts[i] < set.starts[i - 1] || set.starts[i] as usize > set.indices.len() {
                return Err(bad(i));
            }
        }
        if *set.starts.last().unwrap_or(&0) as usize != set.indices.len() {
            return Err(bad(set.starts.len() - 1));
        }
    } else if !set.indices.is_empty() {
        return Err(Error::BadPolylineStarts {
            breaklines,
            position: 0,
        });
    }
    for k in 0..set.len() {
        let raw = set.get(k).unwrap_or(&[]);
        let polyline = if breaklines {
            Polyline::Breakline(k as u32)
        } else {
            Polyline::Ring(k as u32)
        };
        for (position, &index) in raw.iter().enumerate() {
            if index as usize >= n {
                return Err(Error::PointIndexOutOfRange {
                    polyline,
                    position: position as u32,
                    index,
                });
            }
        }
        let distinct = raw_distinct(raw, !breaklines);
        if breaklines && distinct < 2 {
            return Err(Error::BreaklineTooShort {
                breakline: k as u32,
            });
        }
        if !breaklines && distinct < 3 {
            return Err(Error::RingTooShort {
                ring: k as u32,
                distinct,
            });
        }
    }
    Ok(())
}

/// A bit set over the marks arena.
struct Bits<'w>(&'w mut [u32]);
impl Bits<'_> {
    #[inline(always)]
    fn get(&self, i: u32) -> bool {
        self.0[(i >> 5) as usize] & (1 << (i & 31)) != 0
    }
    #[inline(always)]
    fn set(&mut self, i: u32) {
        self.0[(i >> 5) as usize] |= 1 << (i & 31);
    }
    #[inline(always)]
    fn clear(&mut self, i: u32) {
        self.0[(i >> 5) as usize] &= !(1 << (i & 31));
    }
    fn clear_all(&mut self) {
        self.0.iter_mut().for_each(|w| *w = 0);
    }
    /// Moves set bits to `stack` (clearing them) until it is full, scanning words from
    /// `cursor` and wrapping around once; leaves `cursor` at the word it stopped in and
    /// returns how many bits it moved.
    fn take_into<const N: usize>(
        &mut self,
        cursor: &mut usize,
        stack: &mut heapless::Vec<u32, N>,
    ) -> usize {
        let words = self.0.len();
        let mut moved = 0;
        for _ in 0..=words {
            let i = *cursor % words.max(1);
            let Some(w) = self.0.get_mut(i) else {
                return moved;
            };
            while *w != 0 {
                let bit = w.trailing_zeros();
                if stack.push((i as u32) << 5 | bit).is_err() {
                    return moved;
                }
                *w &= *w - 1;
                moved += 1;
            }
            *cursor = i + 1;
        }
        moved
    }
}

/// Runs the whole pipeline (see the module docs).
pub fn run<const STACK: usize>(
    input: &Input<'_>,
    options: &Options,
    workspace: &mut [u32],
    mut out: Sink<'_>,
    observer: &mut dyn Observer,
) -> Result<Summary, Error> {
    const {
        assert!(
            STACK >= 1,
            "the islet search stack needs room for one entry"
        )
    };
    observer.phase(Phase::Validate);
    let points = input.points;
    let n = points.len();
    let layout = Layout::new(n, input.segment_entries())?;
    let arenas = layout.split(workspace)?;
    for (i, p) in points.iter().enumerate() {
        if !p[0].is_finite() || !p[1].is_finite() {
            return Err(Error::NonFiniteCoordinate { point: i as u32 });
        }
        for v in *p {
            if !coordinate_ok(v) {
                return Err(Error::CoordinateOutOfRange {
                    point: i as u32,
                    value: v,
                });
            }
        }
    }
    validate_polylines(&input.rings, false, n)?;
    validate_polylines(&input.breaklines, true, n)?;
    if options.domain == Domain::HoleSeeds {
        for (i, s) in input.hole_seeds.iter().enumerate() {
            if !s[0].is_finite()
                || !s[1].is_finite()
                || !coordinate_ok(s[0])
                || !coordinate_ok(s[1])
            {
                return Err(Error::BadHoleSeed { seed: i as u32 });
            }
        }
    }
    let n_rings = input.rings.len();
    if n_rings > layout.ring_slots {
        return Err(Error::CapacityExceeded { what: "ring slots" });
    }
    if n_rings >= NONE as usize {
        return Err(Error::CapacityExceeded {
            what: "rings (at most 2^30 - 2)",
        });
    }

    observer.phase(Phase::Delaunay);
    delaunay::sort_order(points, arenas.half_edges);
    let (half_edges, _) = arenas.half_edges.as_chunks_mut::<2>();
    let mut mesh = Mesh::new(half_edges);
    let vinfo = arenas.vinfo;
    let built = delaunay::build(points, &mut mesh, vinfo, observer)?;
    let (pairs, _) = arenas.scratch.as_chunks_mut::<2>();

    observer.phase(Phase::Constrain);
    let (mark_words, spill_words) = arenas.marks.split_at_mut(arenas.marks.len() / 2);
    let mut marks = Bits(mark_words);
    marks.clear_all();
    let mut splits = 0usize;
    let mut constraint_edges = 0usize;
    for k in 0..n_rings {
        if k & 0xFF == 0 {
            observer.progress(k, n_rings);
        }
        let raw = input.rings.get(k).unwrap_or(&[]);
        let count = Effective::new(raw, vinfo, true).count();
        if count < 3 {
            return Err(Error::RingTooShort {
                ring: k as u32,
                distinct: count as u32,
            });
        }
        let mut result = Ok(());
        let mut first: Option<(u32, u32)> = None;
        let mut last: Option<(u32, u32)> = None;
        let mut cursor = Cursor::new(raw, vinfo, true);
        let mut counts = (0usize, 0usize);
        while let Some((pos, v)) = cursor.step(raw, vinfo) {
            if marks.get(v) {
                result = Err(Error::RingSelfTouching {
                    ring: k as u32,
                    point: v,
                });
                break;
            }
            marks.set(v);
            if let Some(from) = last {
                result = insert_ring_edge(
                    input,
                    points,
                    &mut mesh,
                    vinfo,
                    pairs,
                    &mut marks,
                    k,
                    from,
                    v,
                    &mut counts,
                );
                if result.is_err() {
                    break;
                }
            }
            first = first.or(Some((pos, v)));
            last = Some((pos, v));
        }
        if result.is_ok() {
            if let (Some(from), Some(f)) = (last, first) {
                // The closing edge ends at a vertex that is marked already.
                marks.clear(f.1);
                result = insert_ring_edge(
                    input,
                    points,
                    &mut mesh,
                    vinfo,
                    pairs,
                    &mut marks,
                    k,
                    from,
                    f.1,
                    &mut counts,
                );
                marks.set(f.1);
            }
        }
        splits += counts.0;
        constraint_edges += counts.1;
        // Clear the marks of this ring's chain: its vertices, and the points it split at.
        clear_chain(points, &mesh, vinfo, raw, &mut marks, counts.0 > 0);
        result?;
        // After the edges, so that a crossing or an overlap is named first.
        ring_ccw(points, raw, vinfo).ok_or(Error::RingDegenerate { ring: k as u32 })?;
    }
    for k in 0..input.breaklines.len() {
        let raw = input.breaklines.get(k).unwrap_or(&[]);
        let polyline = Polyline::Breakline(k as u32);
        let mut last: Option<(u32, u32)> = None;
        let mut any = false;
        let mut cursor = Cursor::new(raw, vinfo, false);
        while let Some((pos, v)) = cursor.step(raw, vinfo) {
            if let Some((lpos, u)) = last {
                any = true;
                let seg = Segment {
                    polyline,
                    edge: lpos,
                };
                match constrain::insert(points, &mut mesh, vinfo, pairs, u, v, &mut |_| true) {
                    Ok((s, e)) => {
                        splits += s as usize;
                        constraint_edges += e as usize;
                    }
                    Err(hit) => return Err(hit_error(input, points, &mesh, vinfo, seg, hit)),
                }
            }
            last = Some((pos, v));
        }
        if !any {
            return Err(Error::BreaklineTooShort {
                breakline: k as u32,
            });
        }
    }

    observer.phase(Phase::Islets);
    let vinfo: &[u32] = vinfo;
    let mut spill = Bits(spill_words);
    spill.clear_all();
    let mut ctx = Ctx {
        points,
        input,
        vinfo,
        mesh,
        marks,
        table: &[],
    };
    let removed;
    let islet_triangles;
    let written;
    if options.domain == Domain::HoleSeeds {
        (removed, islet_triangles, written) = hole_seeds::<STACK>(
            &mut ctx,
            &mut spill,
            options,
            constraint_edges > 0,
            &mut out,
            observer,
        )?;
    } else {
        // Flag the inner half of every ring edge; the table gets, per ring segment, the
        // inner half-edge out of the segment's first vertex (in the inner halves'
        // direction), and is sorted by half-edge.
        let mut len = 0usize;
        for k in 0..n_rings {
            let raw = input.rings.get(k).unwrap_or(&[]);
            let ccw =
                ring_ccw(points, raw, vinfo).ok_or(Error::RingDegenerate { ring: k as u32 })?;
            let mut chain = Chain::new(raw, vinfo);
            while let Some((h, first, last)) = chain.step(points, &ctx.mesh, vinfo, raw) {
                let inner = if ccw { h } else { ctx.mesh.twin(h) };
                ctx.mesh.set_flags(inner, INNER);
                if (ccw && first) || (!ccw && last) {
                    let Some(slot) = pairs.get_mut(len) else {
                        return Err(Error::CapacityExceeded {
                            what: "ring edge table",
                        });
                    };
                    let split = if first && last { 0 } else { SPLIT };
                    *slot = [inner, k as u32 | split];
                    len += 1;
                }
            }
        }
        pairs[..len].sort_unstable();
        ctx.table = &pairs[..len];
        check_ring_crossings(&mut ctx)?;
        let (ring_words, _) = arenas.rings.split_at_mut(RING_WORDS * n_rings);
        let (depth, parent) = ring_words.split_at_mut(n_rings);
        nesting(&ctx, depth, parent)?;
        let hull_is_domain = options.domain == Domain::ConvexHull || n_rings == 0;
        (removed, islet_triangles, written) = search::<STACK>(
            &mut ctx,
            &mut spill,
            Depths {
                depth,
                parent,
                hull_is_domain,
            },
            options,
            &mut out,
            observer,
        )?;
    }

    observer.phase(Phase::Done);
    Ok(Summary {
        points: n,
        vertices: built.vertices,
        duplicates: built.duplicates,
        triangles: written,
        removed,
        islet_triangles,
        constraint_edges,
        splits,
        rings: n_rings,
        workspace_bytes: layout.total * 4,
    })
}

/// Inserts ring `ring`'s edge from `from = (input position, vertex)` to `to`, refusing
/// points already marked as on this ring. Adds (splits, constraint edges) to `counts`.
#[allow(clippy::too_many_arguments)]
fn insert_ring_edge(
    input: &Input,
    points: &[[f64; 2]],
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    pairs: &mut [[u32; 2]],
    marks: &mut Bits,
    ring: usize,
    from: (u32, u32),
    to: u32,
    counts: &mut (usize, usize),
) -> Result<(), Error> {
    let seg = Segment {
        polyline: Polyline::Ring(ring as u32),
        edge: from.0,
    };
    let mut refused = NONE;
    let r = constrain::insert(points, mesh, vinfo, pairs, from.1, to, &mut |x| {
        if marks.get(x) {
            refused = x;
            false
        } else {
            marks.set(x);
            true
        }
    });
    match r {
        Ok((s, e)) => {
            counts.0 += s as usize;
            counts.1 += e as usize;
            Ok(())
        }
        Err(Hit::Refused) => Err(Error::RingSelfTouching {
            ring: ring as u32,
            point: refused,
        }),
        Err(hit) => Err(hit_error(input, points, mesh, vinfo, seg, hit)),
    }
}

/// True when the ring (by its effective vertices) is counter-clockwise, false when
/// clockwise, `None` when its turn at the lexicographically smallest vertex is flat.
fn ring_ccw(points: &[[f64; 2]], raw: &[u32], vinfo: &[u32]) -> Option<bool> {
    let (lo, prev_v, next_v) = extreme(points, raw, vinfo)?;
    match orient(
        points[prev_v as usize],
        points[lo as usize],
        points[next_v as usize],
    ) {
        Orientation::Ccw => Some(true),
        Orientation::Cw => Some(false),
        Orientation::Collinear => None,
    }
}

/// The ring's lexicographically smallest effective vertex with its two neighbours
/// `(vertex, previous, next)`.
fn extreme(points: &[[f64; 2]], raw: &[u32], vinfo: &[u32]) -> Option<(u32, u32, u32)> {
    let mut best = (0usize, NONE);
    let mut m = 0usize;
    for (i, (_, v)) in Effective::new(raw, vinfo, true).enumerate() {
        if best.1 == NONE || lex_less(points[v as usize], points[best.1 as usize]) {
            best = (i, v);
        }
        m += 1;
    }
    if m < 3 {
        return None;
    }
    let nth = |i: usize| Effective::new(raw, vinfo, true).nth(i).map(|x| x.1);
    Some((best.1, nth((best.0 + m - 1) % m)?, nth((best.0 + 1) % m)?))
}

/// Steps through the mesh half-edges along a ring's edges, in ring order, as
/// `(half-edge, first piece of its segment, last piece of its segment)`: a segment split
/// at points lying on it has several pieces. Holds no borrow, so the caller may flag
/// half-edges between steps.
struct Chain {
    cursor: Cursor,
    /// The ring's first vertex (the closing segment's end).
    start: u32,
    /// The current segment `from -> to`, and the vertex reached along it.
    from: u32,
    to: u32,
    at: u32,
    closed: bool,
}

impl Chain {
    fn new(raw: &[u32], vinfo: &[u32]) -> Self {
        Chain {
            cursor: Cursor::new(raw, vinfo, true),
            start: NONE,
            from: NONE,
            to: NONE,
            at: NONE,
            closed: false,
        }
    }

    fn step(
        &mut self,
        points: &[[f64; 2]],
        mesh: &Mesh,
        vinfo: &[u32],
        raw: &[u32],
    ) -> Option<(u32, bool, bool)> {
        while self.at == self.to {
            let v = match self.cursor.step(raw, vinfo) {
                Some((_, v)) => v,
                None if !self.closed && self.start != NONE => {
                    self.closed = true;
                    self.start
                }
                None => return None,
            };
            if self.start == NONE {
                self.start = v;
                (self.from, self.at, self.to) = (v, v, v);
                continue;
            }
            (self.from, self.at, self.to) = (self.to, self.to, v);
        }
        let h = constrain::along(points, mesh, vinfo, self.at, self.to)?;
        let first = self.at == self.from;
        self.at = mesh.dst(h);
        Some((h, first, self.at == self.to))
    }
}

fn clear_chain(
    points: &[[f64; 2]],
    mesh: &Mesh,
    vinfo: &[u32],
    raw: &[u32],
    marks: &mut Bits,
    split: bool,
) {
    for (_, v) in Effective::new(raw, vinfo, true) {
        marks.clear(v);
    }
    if split {
        let mut chain = Chain::new(raw, vinfo);
        while let Some((h, _, _)) = chain.step(points, mesh, vinfo, raw) {
            marks.clear(mesh.dst(h));
        }
    }
}

/// Names the segments of a failed insertion.
fn hit_error(
    input: &Input,
    points: &[[f64; 2]],
    mesh: &Mesh,
    vinfo: &[u32],
    seg: Segment,
    hit: Hit,
) -> Error {
    let he = match hit {
        Hit::Cross(h) | Hit::Overlap(h) => h,
        _ => {
            return Error::CapacityExceeded {
                what: "a segment crosses more edges than the scratch arena holds",
            }
        }
    };
    let (u, w) = (points[mesh.org(he) as usize], points[mesh.dst(he) as usize]);
    let other = find_segment(input, points, vinfo, seg, u, w).unwrap_or(seg);
    match hit {
        Hit::Overlap(_) => Error::ConstraintsOverlap {
            first: seg,
            second: other,
        },
        _ => Error::ConstraintsCross {
            first: seg,
            second: other,
        },
    }
}

/// The earliest segment, inserted before `current`, whose closed span holds `u` and `w`.
fn find_segment(
    input: &Input,
    points: &[[f64; 2]],
    vinfo: &[u32],
    current: Segment,
    u: [f64; 2],
    w: [f64; 2],
) -> Option<Segment> {
    let contains = |p: [f64; 2], q: [f64; 2], x: [f64; 2]| {
        orient(p, q, x) == Orientation::Collinear
            && x[0] >= p[0].min(q[0])
            && x[0] <= p[0].max(q[0])
            && x[1] >= p[1].min(q[1])
            && x[1] <= p[1].max(q[1])
    };
    let sets = [(&input.rings, true), (&input.breaklines, false)];
    for (set, ring) in sets {
        for k in 0..set.len() {
            let polyline = if ring {
                Polyline::Ring(k as u32)
            } else {
                Polyline::Breakline(k as u32)
            };
            let raw = set.get(k).unwrap_or(&[]);
            let mut it = Effective::new(raw, vinfo, ring);
            let Some(first) = it.next() else { continue };
            let mut last = first;
            let closing = if ring { Some(first) } else { None };
            for (pos, v) in it.map(Some).chain(core::iter::once(closing)).flatten() {
                let seg = Segment {
                    polyline,
                    edge: last.0,
                };
                if seg == current {
                    return None;
                }
                let (p, q) = (points[last.1 as usize], points[v as usize]);
                if contains(p, q, u) && contains(p, q, w) {
                    return Some(seg);
                }
                last = (pos, v);
            }
        }
    }
    None
}

/// Rings may touch at a vertex but not cross there: around every vertex where ring
/// edges of two or more rings meet, the rings' edge pairs must nest like parentheses.
fn check_ring_crossings(ctx: &mut Ctx) -> Result<(), Error> {
    // A vertex has more than two ring edges only where two rings pass it: a vertex of two
    // rings is the origin of two table entries (one per ring), and a vertex inside a
    // segment is a point that split it. Every other ring vertex has exactly two. The
    // vertex marks count the origins.
    ctx.marks.clear_all();
    for entry in ctx.table {
        let h0 = entry[0];
        let v = ctx.mesh.org(h0);
        if ctx.marks.get(v) {
            check_vertex(ctx, h0)?;
        } else {
            ctx.marks.set(v);
        }
        for q in Pieces::after(ctx.points, &ctx.mesh, ctx.table, *entry) {
            check_vertex(ctx, q)?;
        }
    }
    Ok(())
}

/// The crossing check around the origin of ring half-edge `h0`.
fn check_vertex(ctx: &Ctx, h0: u32) -> Result<(), Error> {
    let mesh = &ctx.mesh;
    let v = mesh.org(h0);
    let mut h = h0;
    let mut ring_edges = 0;
    loop {
        if mesh.is_ring(h) {
            ring_edges += 1;
        }
        h = mesh.rot_ccw(h);
        if h == h0 {
            break;
        }
    }
    if ring_edges <= 2 {
        return Ok(());
    }
    let mut stack: heapless::Vec<u32, 64> = heapless::Vec::new();
    let mut h = h0;
    loop {
        if mesh.is_ring(h) {
            let r = ring_of(ctx, h);
            if stack.last() == Some(&r) {
                stack.pop();
            } else if stack.contains(&r) {
                let other = *stack.last().unwrap_or(&r);
                return Err(Error::RingsCross {
                    first: other.min(r),
                    second: other.max(r),
                    point: v,
                });
            } else if stack.push(r).is_err() {
                return Err(Error::CapacityExceeded {
                    what: "more than 64 rings meet at one point",
                });
            }
        }
        h = mesh.rot_ccw(h);
        if h == h0 {
            break;
        }
    }
    Ok(())
}

/// The ring of ring half-edge `h`: the ring whose inside is on `h`'s side if `h` is an
/// inner half, else on its twin's. The table holds the inner half-edge out of each
/// segment's first vertex; a piece of a segment split at points lying on it is traced
/// back along the segment's line, through the split points, to that half-edge. `NONE`
/// if the mesh does not have the chain.
fn ring_of(ctx: &Ctx, h: u32) -> u32 {
    let mesh = &ctx.mesh;
    let pt = |v: u32| ctx.points[v as usize];
    let mut key = if mesh.is_inner(h) { h } else { mesh.twin(h) };
    for _ in 0..mesh.triangles {
        if let Ok(i) = ctx.table.binary_search_by_key(&key, |p| p[0]) {
            return ctx.table[i][1] & !SPLIT;
        }
        // `key` runs x -> y from a split point x: the piece before it comes into x from
        // the opposite direction along the same line. No other ring edge can lie there
        // (it would overlap this segment).
        let (x, y) = (mesh.org(key), mesh.dst(key));
        let mut q = mesh.rot_ccw(key);
        let before = loop {
            if q == key {
                return NONE;
            }
            let w = mesh.dst(q);
            if w != GHOST
                && mesh.is_constraint(q)
                && orient(pt(y), pt(x), pt(w)) == Orientation::Collinear
                && strictly_between(pt(y), pt(w), pt(x))
            {
                break mesh.twin(q);
            }
            q = mesh.rot_ccw(q);
        };
        if !mesh.is_inner(before) {
            return NONE;
        }
        key = before;
    }
    NONE
}

/// What phases 4 to 7 share.
struct Ctx<'a, 'w> {
    points: &'a [[f64; 2]],
    input: &'a Input<'a>,
    vinfo: &'a [u32],
    mesh: Mesh<'w>,
    marks: Bits<'w>,
    /// The ring table (see [`ring_of`]).
    table: &'a [[u32; 2]],
}

/// Where the leftward walk from a ring ended.
enum Reach {
    /// Left the convex hull.
    Outside,
    /// Met ring `ring`, from its inside (`true`) or outside.
    Ring(u32, bool),
}

/// Flag of a ring table entry's ring word: points on the segment split it into pieces.
const SPLIT: u32 = 1 << 31;

/// Flag of a `parent` word in [`nesting`] before it is resolved: the walk met the ring in
/// the low bits from its inside.
const INSIDE: u32 = 1 << 31;

/// Computes each ring's depth and parent (see the module docs, phase 5), in the two words
/// per ring it returns them in.
fn nesting(ctx: &Ctx, depth: &mut [u32], parent: &mut [u32]) -> Result<(), Error> {
    let points = ctx.points;
    let n_rings = depth.len();
    // The walks: `parent[k]` = the ring met (with INSIDE), or NONE for the hull.
    for k in 0..n_rings {
        let raw = ctx.input.rings.get(k).unwrap_or(&[]);
        let (v, a, b) =
            extreme(points, raw, ctx.vinfo).ok_or(Error::RingDegenerate { ring: k as u32 })?;
        // The counter-clockwise-most of the two neighbours.
        let w = if orient(points[v as usize], points[a as usize], points[b as usize])
            == Orientation::Ccw
        {
            b
        } else {
            a
        };
        let h0 = constrain::along(points, &ctx.mesh, ctx.vinfo, v, w).ok_or(
            Error::CapacityExceeded {
                what: "ring chain lost",
            },
        )?;
        parent[k] = match walk_left(ctx, v, h0) {
            Reach::Outside => NONE,
            Reach::Ring(NONE, _) => {
                return Err(Error::CapacityExceeded {
                    what: "ring nesting: ring edge missing from the table",
                })
            }
            Reach::Ring(j, _) if j as usize >= n_rings || j as usize == k => {
                return Err(Error::CapacityExceeded {
                    what: "ring nesting order",
                })
            }
            Reach::Ring(j, inside) => j | if inside { INSIDE } else { 0 },
        };
        depth[k] = NOT_DONE;
    }
    // Resolve: a ring met from the inside is the parent, one met from the outside is a
    // sibling. The ring met has a smaller extreme vertex, so following the links always
    // ends; the path down is kept by reversing the links (no stack), then resolved on
    // the way back.
    let resolve = |depth: &[u32], parent: &[u32], link: u32| -> (u32, u32) {
        if link == NONE {
            return (0, NONE);
        }
        let j = (link & !INSIDE) as usize;
        if link & INSIDE != 0 {
            (depth[j] + 1, j as u32)
        } else {
            (depth[j], parent[j])
        }
    };
    let cycle = Error::CapacityExceeded {
        what: "ring nesting order",
    };
    for k in 0..n_rings {
        if depth[k] & NOT_DONE == 0 {
            continue;
        }
        let (mut u, mut back) = (k as u32, NONE);
        let mut steps = 0usize;
        loop {
            let link = parent[u as usize];
            if link == NONE {
                break;
            }
            let j = (link & !INSIDE) as usize;
            steps += 1;
            if j >= n_rings || steps > n_rings {
                return Err(cycle);
            }
            if depth[j] & NOT_DONE == 0 {
                break;
            }
            parent[u as usize] = back | (link & INSIDE);
            (back, u) = (u, j as u32);
        }
        let mut link = parent[u as usize];
        loop {
            let (d, p) = resolve(depth, parent, link);
            if d & NOT_DONE != 0 {
                return Err(cycle);
            }
            depth[u as usize] = d;
            parent[u as usize] = p;
            if back == NONE {
                break;
            }
            let reversed = parent[back as usize];
            link = u | (reversed & INSIDE);
            (u, back) = (back, reversed & !INSIDE);
        }
    }
    Ok(())
}

/// The walk of phase 5 from ring vertex `v`, starting on the left of `h0` (the ring's
/// counter-clockwise-most edge at `v`, whose left side is outside the ring).
fn walk_left(ctx: &Ctx, v: u32, h0: u32) -> Reach {
    let mesh = &ctx.mesh;
    let pv = ctx.points[v as usize];
    // Above the ray y = v.y + eps * (v.x - x), for infinitesimal eps > 0.
    let above = |q: u32| {
        let p = ctx.points[q as usize];
        p[1] > pv[1] || (p[1] == pv[1] && p[0] > pv[0])
    };
    let hit = |h: u32| Reach::Ring(ring_of(ctx, h), mesh.is_inner(h));
    // Rotate around v through the triangles outside the ring.
    let mut h = h0;
    let mut cur;
    let mut guard = 0u32;
    loop {
        if mesh.is_ghost(tri(h)) {
            return Reach::Outside;
        }
        let x = mesh.dst(h);
        let y = mesh.apex(h);
        if above(x) && !above(y) {
            cur = next(h);
            break;
        }
        let back = prev(h); // y -> v
        if mesh.is_ring(back) {
            return hit(back);
        }
        h = mesh.rot_ccw(h);
        guard += 1;
        if h == h0 || guard > 1 << 30 {
            return Reach::Outside;
        }
    }
    // Straight walk: `cur` runs from a vertex above the ray to one below it.
    loop {
        if mesh.is_ring(cur) {
            return hit(cur);
        }
        let y = mesh.twin(cur);
        if mesh.is_ghost(tri(y)) {
            return Reach::Outside;
        }
        let e = mesh.apex(y);
        cur = if above(e) { prev(y) } else { next(y) };
    }
}

/// What to do with a face.
#[derive(Clone, Copy, PartialEq, Eq)]
struct Face {
    /// Depth of the face (`-1` outside).
    depth: i64,
    /// Region id (0 land, `r + 1` islet ring `r`).
    region: u32,
}

impl Face {
    fn removed(&self, keep: bool) -> bool {
        self.depth < 0 || (!keep && self.depth % 2 == 1)
    }
}

/// Floods the face of triangle `seed` across edges for which `stop` is false, calling
/// `visit` on each triangle once. Returns the number of triangles visited.
///
/// A triangle is marked when it is pushed. When the stack is full, a neighbour is marked
/// and put in `spill` instead; once the stack drains, a scan of `spill` (from where the
/// last one stopped, wrapping around) moves spilled triangles back onto the stack. Every
/// triangle is spilled at most once, and `spill` is empty again on return.
fn flood<const STACK: usize>(
    mesh: &Mesh,
    marks: &mut Bits,
    spill: &mut Bits,
    seed: u32,
    stop: impl Fn(&Mesh, u32) -> bool,
    mut visit: impl FnMut(&Mesh, u32),
) -> usize {
    // Ghost triangles are marked before any flood.
    if marks.get(seed) {
        return 0;
    }
    let mut stack: heapless::Vec<u32, STACK> = heapless::Vec::new();
    marks.set(seed);
    let _ = stack.push(seed);
    let mut spilled = 0usize;
    let mut cursor = 0usize;
    let mut count = 0;
    loop {
        while let Some(t) = stack.pop() {
            visit(mesh, t);
            count += 1;
            for e in 3 * t..3 * t + 3 {
                if stop(mesh, e) {
                    continue;
                }
                let u = tri(mesh.twin(e));
                if marks.get(u) {
                    continue;
                }
                marks.set(u);
                if stack.push(u).is_err() {
                    spill.set(u);
                    spilled += 1;
                }
            }
        }
        if spilled == 0 {
            return count;
        }
        spilled -= spill.take_into(&mut cursor, &mut stack);
    }
}

/// Where the kept triangles go.
pub enum Sink<'o> {
    /// The caller's arrays.
    Arrays(Output<'o>),
    /// Packed at the front of the workspace, over the half-edge arena (which starts it),
    /// by the last pass of delete mode: triangle `i` in words `3i .. 3i + 3`. Only for
    /// delete mode without regions or depths, where the kept triangles are written in
    /// arena order, so triangle `t` is read before its words are overwritten (see
    /// [`Mesh::pack`]).
    Packed,
}

impl<'o> Sink<'o> {
    fn arrays(&mut self) -> Result<&mut Output<'o>, Error> {
        match self {
            Sink::Arrays(o) => Ok(o),
            Sink::Packed => Err(Error::CapacityExceeded {
                what: "packed output in keep mode (internal)",
            }),
        }
    }

    fn wants_faces(&self) -> bool {
        matches!(self, Sink::Arrays(o) if o.depths.is_some() || o.regions.is_some())
    }
}

/// The last pass of delete mode: every unmarked triangle, as land, in arena order from
/// output number `written`. Returns the new count.
fn write_land(mesh: &mut Mesh, marks: &Bits, out: &mut Sink, mut written: usize) -> usize {
    let land = Face {
        depth: 0,
        region: 0,
    };
    match out {
        Sink::Arrays(o) => {
            for t in 0..mesh.triangles {
                if !marks.get(t) {
                    emit(mesh, o, written, t, land);
                    written += 1;
                }
            }
        }
        Sink::Packed => {
            debug_assert_eq!(written, 0);
            for t in 0..mesh.triangles {
                if !marks.get(t) {
                    mesh.pack(written, t);
                    written += 1;
                }
            }
        }
    }
    written
}

/// Writes triangle `t` as output number `i`.
fn emit(mesh: &Mesh, out: &mut Output, i: usize, t: u32, face: Face) {
    let b = 3 * t;
    out.triangles[i] = [mesh.org(b), mesh.org(b + 1), mesh.org(b + 2)];
    if let Some(r) = out.regions.as_deref_mut() {
        r[i] = face.region;
    }
    if let Some(d) = out.depths.as_deref_mut() {
        d[i] = face.depth.max(0) as u32;
    }
}

fn check_room(out: &Sink, needed: usize) -> Result<(), Error> {
    // Packed: the arena holds 12 words per point, the output at most 6.
    let Sink::Arrays(out) = out else {
        return Ok(());
    };
    let mut got = out.triangles.len();
    if let Some(r) = out.regions.as_deref() {
        got = got.min(r.len());
    }
    if let Some(d) = out.depths.as_deref() {
        got = got.min(d.len());
    }
    if needed > got {
        return Err(Error::OutputTooSmall { needed, got });
    }
    Ok(())
}

/// Calls `f` with the hull half-edge (both ends real, in the ghost triangle) of every
/// ghost triangle, walking around the vertex at infinity: `O(hull)`, not `O(mesh)`.
/// Returns the number of ghost triangles.
fn for_each_hull_edge(mesh: &Mesh, mut f: impl FnMut(u32)) -> usize {
    // The first ghost triangle in the arena is found within the first few triangles.
    let Some(t) = (0..mesh.triangles).find(|&t| mesh.is_ghost(t)) else {
        return 0;
    };
    let g0 = (3 * t..3 * t + 3)
        .find(|&e| mesh.org(e) == GHOST)
        .unwrap_or(3 * t);
    let mut g = g0;
    let mut count = 0;
    loop {
        f(next(g)); // g: GHOST -> b, next(g): b -> a, the hull edge seen from outside
        count += 1;
        g = mesh.rot_ccw(g);
        if g == g0 || count > mesh.triangles as usize {
            return count;
        }
    }
}

/// Marks every ghost triangle, so that no flood enters one; returns how many there are.
fn mark_ghosts(mesh: &Mesh, marks: &mut Bits) -> usize {
    for_each_hull_edge(mesh, |e| marks.set(tri(e)))
}

/// What phase 5 found: each ring's depth and parent, and whether the hull is the domain.
struct Depths<'a> {
    depth: &'a [u32],
    parent: &'a [u32],
    hull_is_domain: bool,
}

/// Phase 6 for the ring domains. Returns (removed, islet triangles, written).
fn search<const STACK: usize>(
    ctx: &mut Ctx,
    spill: &mut Bits,
    rings: Depths,
    options: &Options,
    out: &mut Sink,
    observer: &mut dyn Observer,
) -> Result<(usize, usize, usize), Error> {
    let Depths {
        depth,
        parent,
        hull_is_domain,
    } = rings;
    let keep = options.keep_islets;
    let o: i64 = i64::from(hull_is_domain);
    let face_of = |ring: u32, inner: bool| -> Face {
        let d = depth[ring as usize] as i64 + o - i64::from(!inner);
        let region = if d % 2 == 1 {
            if inner {
                ring + 1
            } else {
                parent[ring as usize].wrapping_add(1)
            }
        } else {
            0
        };
        Face { depth: d, region }
    };
    let exterior = Face {
        depth: o - 1,
        region: 0,
    };
    let stop = |m: &Mesh, e: u32| m.is_ring(e);
    let mut removed = 0usize;
    let mut islets = 0usize;
    let Ctx {
        points,
        mesh,
        marks,
        table,
        ..
    } = ctx;
    let seeds = Seeds {
        points,
        table,
        face_of: &face_of,
        exterior,
    };
    marks.clear_all();
    let ghosts = mark_ghosts(mesh, marks);
    // Pass 1: the removed faces.
    seeds.for_each(mesh, |seed, face| {
        if face.removed(keep) {
            let c = flood::<STACK>(mesh, marks, spill, seed, stop, |_, _| {});
            removed += c;
            if face.depth >= 0 {
                islets += c;
            }
        }
    });
    let kept = mesh.triangles as usize - ghosts - removed;
    check_room(out, kept)?;
    observer.phase(Phase::Output);
    let mut written = 0usize;
    if keep || out.wants_faces() {
        let out = out.arrays()?;
        seeds.for_each(mesh, |seed, face| {
            if !face.removed(keep) {
                let c = flood::<STACK>(mesh, marks, spill, seed, stop, |m, t| {
                    emit(m, out, written, t, face);
                    written += 1;
                });
                if face.depth % 2 == 1 {
                    islets += c;
                }
            }
        });
    } else {
        written = write_land(mesh, marks, out, written);
    }
    if written != kept {
        return Err(Error::CapacityExceeded {
            what: "face count mismatch (internal)",
        });
    }
    Ok((removed, islets, written))
}

/// Where the islet search starts: both sides of every ring edge, then the exterior.
struct Seeds<'a> {
    points: &'a [[f64; 2]],
    table: &'a [[u32; 2]],
    face_of: &'a dyn Fn(u32, bool) -> Face,
    exterior: Face,
}

impl Seeds<'_> {
    /// Calls `f(seed triangle, face)` for both sides of every piece of every ring segment
    /// (a face may touch its rings only at pieces between split points), then for every
    /// real triangle on the hull behind a non-ring edge (the exterior face).
    fn for_each(&self, mesh: &Mesh, mut f: impl FnMut(u32, Face)) {
        for entry in self.table {
            let ring = entry[1] & !SPLIT;
            let (inside, outside) = ((self.face_of)(ring, true), (self.face_of)(ring, false));
            let pieces = Pieces::after(self.points, mesh, self.table, *entry);
            for h in core::iter::once(entry[0]).chain(pieces) {
                f(tri(h), inside);
                f(tri(mesh.twin(h)), outside);
            }
        }
        for_each_hull_edge(mesh, |e| {
            if !mesh.is_ring(e) {
                f(tri(mesh.twin(e)), self.exterior);
            }
        });
    }
}

/// The pieces of a ring table entry's segment after the first (the entry's half-edge), in
/// the inner halves' direction: through the points that split it, up to the next table
/// entry or a turn. None unless the entry is flagged [`SPLIT`].
struct Pieces<'a, 'w> {
    points: &'a [[f64; 2]],
    mesh: &'a Mesh<'w>,
    table: &'a [[u32; 2]],
    at: u32,
    left: u32,
}

impl<'a, 'w> Pieces<'a, 'w> {
    fn after(
        points: &'a [[f64; 2]],
        mesh: &'a Mesh<'w>,
        table: &'a [[u32; 2]],
        entry: [u32; 2],
    ) -> Self {
        let left = if entry[1] & SPLIT != 0 {
            mesh.triangles
        } else {
            0
        };
        Pieces {
            points,
            mesh,
            table,
            at: entry[0],
            left,
        }
    }
}

impl Iterator for Pieces<'_, '_> {
    type Item = u32;
    fn next(&mut self) -> Option<u32> {
        self.left = self.left.checked_sub(1)?;
        let q = next_piece(self.points, self.mesh, self.at)?;
        if self.table.binary_search_by_key(&q, |p| p[0]).is_ok() {
            self.left = 0;
            return None;
        }
        self.at = q;
        Some(q)
    }
}

/// The inner ring half-edge that continues inner half-edge `h` (x -> y) straight on from
/// `y`, if any: the next piece of a split segment, or the first piece of a collinear next
/// segment (no other ring edge can lie there: it would overlap).
fn next_piece(points: &[[f64; 2]], mesh: &Mesh, h: u32) -> Option<u32> {
    let pt = |v: u32| points[v as usize];
    let (x, y) = (mesh.org(h), mesh.dst(h));
    let start = mesh.twin(h); // y -> x
    let mut q = mesh.rot_ccw(start);
    while q != start {
        let w = mesh.dst(q);
        if w != GHOST
            && mesh.is_constraint(q)
            && mesh.is_inner(q)
            && orient(pt(x), pt(y), pt(w)) == Orientation::Collinear
            && strictly_between(pt(x), pt(w), pt(y))
        {
            return Some(q);
        }
        q = mesh.rot_ccw(q);
    }
    None
}

/// Phase 6 for [`Domain::HoleSeeds`].
fn hole_seeds<const STACK: usize>(
    ctx: &mut Ctx,
    spill: &mut Bits,
    options: &Options,
    any_constraint: bool,
    out: &mut Sink,
    observer: &mut dyn Observer,
) -> Result<(usize, usize, usize), Error> {
    let keep = options.keep_islets;
    let (points, input) = (ctx.points, ctx.input);
    let Ctx { mesh, marks, .. } = ctx;
    marks.clear_all();
    let ghosts = mark_ghosts(mesh, marks);
    let stop = |m: &Mesh, e: u32| m.is_constraint(e);
    let mut removed = 0;
    if any_constraint {
        for_each_hull_edge(mesh, |e| {
            if !mesh.is_constraint(e) {
                removed += flood::<STACK>(mesh, marks, spill, tri(mesh.twin(e)), stop, |_, _| {});
            }
        });
    }
    // Locate the seeds (a seed outside the hull lies in no triangle and is ignored).
    let start = (0..mesh.triangles)
        .find(|&t| !mesh.is_ghost(t))
        .unwrap_or(0)
        * 3;
    let mut islets = 0;
    // Without a constraint nothing stops a seed: nothing is removed (README).
    let seeds = if any_constraint {
        input.hole_seeds
    } else {
        &[]
    };
    if !keep {
        for s in seeds {
            let e = delaunay::locate_point(points, mesh, start, *s);
            let c = flood::<STACK>(mesh, marks, spill, tri(e), stop, |_, _| {});
            removed += c;
            islets += c;
        }
    }
    let kept = mesh.triangles as usize - ghosts - removed;
    check_room(out, kept)?;
    observer.phase(Phase::Output);
    let mut written = 0;
    if keep {
        let out = out.arrays()?;
        for (k, s) in seeds.iter().enumerate() {
            let e = delaunay::locate_point(points, mesh, start, *s);
            let face = Face {
                depth: 1,
                region: k as u32 + 1,
            };
            islets += flood::<STACK>(mesh, marks, spill, tri(e), stop, |m, t| {
                emit(m, out, written, t, face);
                written += 1;
            });
        }
    }
    written = write_land(mesh, marks, out, written);
    Ok((removed, islets, written))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn effective_vertices_drop_repeats_and_the_closing_point() {
        // Point 4 duplicates point 0.
        let vinfo = [0, 0, 0, 0, DUP];
        let raw = [0u32, 1, 1, 2, 3, 4, 0];
        let v: heapless::Vec<(u32, u32), 8> = Effective::new(&raw, &vinfo, true).collect();
        assert_eq!(&v[..], &[(0, 0), (1, 1), (3, 2), (4, 3)]);
        let v: heapless::Vec<(u32, u32), 8> = Effective::new(&raw, &vinfo, false).collect();
        assert_eq!(&v[..], &[(0, 0), (1, 1), (3, 2), (4, 3), (5, 0)]);
        // Before the triangulation duplicates are unknown: point 4 still counts.
        assert_eq!(raw_distinct(&raw, true), 5);
    }

    #[test]
    fn orientation_from_the_extreme_vertex() {
        let pts = [[0.0, 0.0], [2.0, 0.0], [1.0, 1.0], [2.0, 2.0], [0.0, 2.0]];
        let vinfo = [0u32; 5];
        // A concave pentagon, counter-clockwise, then reversed.
        let ccw = [0u32, 1, 2, 3, 4];
        let cw = [4u32, 3, 2, 1, 0];
        assert_eq!(ring_ccw(&pts, &ccw, &vinfo), Some(true));
        assert_eq!(ring_ccw(&pts, &cw, &vinfo), Some(false));
        assert_eq!(extreme(&pts, &ccw, &vinfo), Some((0, 4, 1)));
        let flat = [0u32, 2, 3];
        assert_eq!(ring_ccw(&pts, &flat, &vinfo), None);
    }
}
