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
//!    and record `(half-edge, ring)` pairs in a table sorted by half-edge.
//! 5. Nesting without touching the whole mesh: for each ring `k`, in order of its
//!    lexicographically smallest vertex `v`, walk from the face just outside `k` at `v`
//!    along the ray leaving `v` to the left, tilted infinitesimally upward (symbolic
//!    perturbation: it never meets a vertex, and every test is a comparison of
//!    coordinates), until it meets a ring edge of some ring `j` or leaves the hull. If the
//!    walk ends inside `j`, `j` is `k`'s parent; if outside, `k` is `j`'s sibling; at the
//!    hull, `k` is outermost. `j` is always earlier in the order, so one pass resolves all.
//!    The walk crosses only the triangles between `k` and its nearest ring to the left.
//! 6. The islet search of the paper: seed from every ring half-edge whose side is to be
//!    removed (or, in keep mode, from every side), pop a triangle, record it, push its
//!    neighbours across non-ring edges. The stack is a fixed `heapless::Vec`; when it is
//!    full the neighbour goes into a spill set (one bit per triangle, in the `vinfo` arena,
//!    which nothing reads any more) and, once the stack drains, a scan of the spill set
//!    refills it, so the result does not depend on the capacity and a face of any size
//!    costs time in proportion to its triangles (plus a few scans of `2n` bits).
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
use crate::predicates::{coordinate_ok, lex_less, orient, Orientation};
use crate::sort::hilbert_sort;
use crate::storage::Layout;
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
    mut out: Output<'_>,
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

    observer.phase(Phase::Delaunay);
    let (pairs, _) = arenas.scratch.as_chunks_mut::<2>();
    hilbert_sort(points, &mut pairs[..n], arenas.half_edges);
    let (half_edges, _) = arenas.half_edges.as_chunks_mut::<2>();
    let mut mesh = Mesh::new(half_edges);
    let vinfo = arenas.vinfo;
    let built = delaunay::build(points, &pairs[..n], &mut mesh, vinfo, observer)?;

    observer.phase(Phase::Constrain);
    let mut marks = Bits(arenas.marks);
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
        // Clear the marks of this ring's chain (its vertices and the points it split at).
        clear_chain(points, &mesh, vinfo, raw, &mut marks);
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
    let mut ctx = Ctx {
        points,
        mesh,
        marks,
        table_len: 0,
    };
    let removed;
    let islet_triangles;
    let written;
    if options.domain == Domain::HoleSeeds {
        let mut spill = spill_set(vinfo, &ctx.mesh);
        (removed, islet_triangles, written) = hole_seeds::<STACK>(
            &mut ctx,
            &mut spill,
            input,
            options,
            constraint_edges > 0,
            &mut out,
            observer,
        )?;
    } else {
        // Ring table: (inner half-edge, ring), sorted by half-edge.
        let mut len = 0usize;
        for k in 0..n_rings {
            let raw = input.rings.get(k).unwrap_or(&[]);
            let ccw =
                ring_ccw(points, raw, vinfo).ok_or(Error::RingDegenerate { ring: k as u32 })?;
            let mut overflow = false;
            let start = len;
            for_chain(points, &ctx.mesh, vinfo, raw, |mesh_he| {
                if len >= pairs.len() {
                    overflow = true;
                    return;
                }
                pairs[len] = [mesh_he, k as u32];
                len += 1;
            });
            if overflow {
                return Err(Error::CapacityExceeded {
                    what: "ring edge table",
                });
            }
            // Flag the inner halves.
            for p in &mut pairs[start..len] {
                let h = if ccw { p[0] } else { ctx.mesh.twin(p[0]) };
                p[0] = h;
                ctx.mesh.set_flags(h, INNER);
            }
        }
        pairs[..len].sort_unstable();
        ctx.table_len = len;
        check_ring_crossings(&ctx, &pairs[..len], vinfo)?;
        let (ring_words, _) = arenas.rings.split_at_mut(3 * n_rings);
        let (depth, rest) = ring_words.split_at_mut(n_rings);
        let (parent, order) = rest.split_at_mut(n_rings);
        nesting(&ctx, input, vinfo, &pairs[..len], depth, parent, order)?;
        let hull_is_domain = options.domain == Domain::ConvexHull || n_rings == 0;
        let mut spill = spill_set(vinfo, &ctx.mesh);
        (removed, islet_triangles, written) = search::<STACK>(
            &mut ctx,
            &mut spill,
            &pairs[..len],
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

/// Calls `f` with every mesh half-edge along the ring's edges, in ring order.
fn for_chain(points: &[[f64; 2]], mesh: &Mesh, vinfo: &[u32], raw: &[u32], mut f: impl FnMut(u32)) {
    let mut it = Effective::new(raw, vinfo, true);
    let Some((_, first)) = it.next() else { return };
    let mut u = first;
    for (_, v) in it.chain(core::iter::once((0, first))) {
        let mut a = u;
        while a != v {
            let Some(h) = constrain::along(points, mesh, vinfo, a, v) else {
                return;
            };
            f(h);
            a = mesh.dst(h);
        }
        u = v;
    }
}

fn clear_chain(points: &[[f64; 2]], mesh: &Mesh, vinfo: &[u32], raw: &[u32], marks: &mut Bits) {
    for (_, v) in Effective::new(raw, vinfo, true) {
        marks.clear(v);
    }
    for_chain(points, mesh, vinfo, raw, |h| marks.clear(mesh.dst(h)));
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
fn check_ring_crossings(ctx: &Ctx, table: &[[u32; 2]], vinfo: &[u32]) -> Result<(), Error> {
    let mesh = &ctx.mesh;
    for entry in table {
        // Visit each vertex once: from the table entry whose half-edge is its vertex's
        // smallest ring half-edge out of it.
        let h0 = entry[0];
        let v = mesh.org(h0);
        let mut h = h0;
        let mut ring_edges = 0;
        let mut smallest = true;
        loop {
            if mesh.is_ring(h) {
                ring_edges += 1;
                if mesh.is_inner(h) && h < h0 {
                    smallest = false;
                }
            }
            h = mesh.rot_ccw(h);
            if h == h0 {
                break;
            }
        }
        if ring_edges <= 2 || !smallest {
            continue;
        }
        let mut stack: heapless::Vec<u32, 64> = heapless::Vec::new();
        let mut h = h0;
        loop {
            if mesh.is_ring(h) {
                let r = ring_of(mesh, table, h);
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
        let _ = vinfo;
    }
    Ok(())
}

/// The ring of a ring half-edge, from the sorted table.
fn ring_of(mesh: &Mesh, table: &[[u32; 2]], h: u32) -> u32 {
    let key = if mesh.is_inner(h) { h } else { mesh.twin(h) };
    match table.binary_search_by_key(&key, |p| p[0]) {
        Ok(i) => table[i][1],
        Err(_) => NONE,
    }
}

struct Ctx<'a, 'w> {
    points: &'a [[f64; 2]],
    mesh: Mesh<'w>,
    marks: Bits<'w>,
    table_len: usize,
}

/// Where the leftward walk from a ring ended.
enum Reach {
    /// Left the convex hull.
    Outside,
    /// Met ring `ring`, from its inside (`true`) or outside.
    Ring(u32, bool),
}

/// Computes each ring's depth and parent (see the module docs, phase 5).
fn nesting(
    ctx: &Ctx,
    input: &Input,
    vinfo: &[u32],
    table: &[[u32; 2]],
    depth: &mut [u32],
    parent: &mut [u32],
    order: &mut [u32],
) -> Result<(), Error> {
    let points = ctx.points;
    let n_rings = depth.len();
    for k in 0..n_rings {
        let raw = input.rings.get(k).unwrap_or(&[]);
        let (v, a, b) =
            extreme(points, raw, vinfo).ok_or(Error::RingDegenerate { ring: k as u32 })?;
        // The counter-clockwise-most of the two neighbours.
        let w = if orient(points[v as usize], points[a as usize], points[b as usize])
            == Orientation::Ccw
        {
            b
        } else {
            a
        };
        depth[k] = v | NOT_DONE;
        parent[k] = w;
        order[k] = k as u32;
    }
    order.sort_unstable_by(|&i, &j| {
        let (vi, vj) = (depth[i as usize] & !NOT_DONE, depth[j as usize] & !NOT_DONE);
        let (pi, pj) = (points[vi as usize], points[vj as usize]);
        if lex_less(pi, pj) {
            core::cmp::Ordering::Less
        } else if lex_less(pj, pi) {
            core::cmp::Ordering::Greater
        } else {
            // Same extreme vertex: the ring whose first edge is further counter-clockwise
            // comes first.
            let (wi, wj) = (parent[i as usize], parent[j as usize]);
            match orient(pi, points[wi as usize], points[wj as usize]) {
                Orientation::Ccw => core::cmp::Ordering::Greater,
                Orientation::Cw => core::cmp::Ordering::Less,
                Orientation::Collinear => i.cmp(&j),
            }
        }
    });
    for &k in order.iter() {
        let k = k as usize;
        let v = depth[k] & !NOT_DONE;
        let w = parent[k];
        let h0 =
            constrain::along(points, &ctx.mesh, vinfo, v, w).ok_or(Error::CapacityExceeded {
                what: "ring chain lost",
            })?;
        let reach = walk_left(ctx, table, v, h0);
        let (d, p) = match reach {
            Reach::Outside => (0, NONE),
            Reach::Ring(j, inside) => {
                if j == NONE {
                    return Err(Error::CapacityExceeded {
                        what: "ring nesting: ring edge missing from the table",
                    });
                }
                let dj = depth[j as usize];
                if dj & NOT_DONE != 0 {
                    return Err(Error::CapacityExceeded {
                        what: "ring nesting order",
                    });
                }
                if inside {
                    (dj + 1, j)
                } else {
                    (dj, parent[j as usize])
                }
            }
        };
        depth[k] = d;
        parent[k] = p;
    }
    Ok(())
}

/// The walk of phase 5 from ring vertex `v`, starting on the left of `h0` (the ring's
/// counter-clockwise-most edge at `v`, whose left side is outside the ring).
fn walk_left(ctx: &Ctx, table: &[[u32; 2]], v: u32, h0: u32) -> Reach {
    let mesh = &ctx.mesh;
    let pv = ctx.points[v as usize];
    // Above the ray y = v.y + eps * (v.x - x), for infinitesimal eps > 0.
    let above = |q: u32| {
        let p = ctx.points[q as usize];
        p[1] > pv[1] || (p[1] == pv[1] && p[0] > pv[0])
    };
    let hit = |h: u32| Reach::Ring(ring_of(mesh, table, h), mesh.is_inner(h));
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

/// The islet search's spill set, one bit per triangle, in `vinfo`: its last reader is
/// the nesting phase, and its `n` words hold 32n bits for at most `2n` triangles.
fn spill_set<'v>(vinfo: &'v mut [u32], mesh: &Mesh) -> Bits<'v> {
    let words = (mesh.triangles as usize).div_ceil(32).min(vinfo.len());
    let mut spill = Bits(&mut vinfo[..words]);
    spill.clear_all();
    spill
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

fn check_room(out: &Output, needed: usize) -> Result<(), Error> {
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
    table: &[[u32; 2]],
    rings: Depths,
    options: &Options,
    out: &mut Output,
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
    let Ctx { mesh, marks, .. } = ctx;
    marks.clear_all();
    let ghosts = mark_ghosts(mesh, marks);
    // Pass 1: the removed faces.
    for_each_seed(mesh, table, &face_of, exterior, |seed, face| {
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
    let full = keep || out.depths.is_some();
    if full {
        for_each_seed(mesh, table, &face_of, exterior, |seed, face| {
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
        let land = Face {
            depth: 0,
            region: 0,
        };
        for t in 0..mesh.triangles {
            if !marks.get(t) {
                emit(mesh, out, written, t, land);
                written += 1;
            }
        }
    }
    if written != kept {
        return Err(Error::CapacityExceeded {
            what: "face count mismatch (internal)",
        });
    }
    Ok((removed, islets, written))
}

/// Calls `f(seed triangle, face)` for both sides of every ring edge, then for every real
/// triangle on the hull behind a non-ring edge (the exterior face).
fn for_each_seed(
    mesh: &Mesh,
    table: &[[u32; 2]],
    face_of: &dyn Fn(u32, bool) -> Face,
    exterior: Face,
    mut f: impl FnMut(u32, Face),
) {
    for entry in table {
        let (h, ring) = (entry[0], entry[1]);
        f(tri(h), face_of(ring, true));
        f(tri(mesh.twin(h)), face_of(ring, false));
    }
    for_each_hull_edge(mesh, |e| {
        if !mesh.is_ring(e) {
            f(tri(mesh.twin(e)), exterior);
        }
    });
}

/// Phase 6 for [`Domain::HoleSeeds`].
fn hole_seeds<const STACK: usize>(
    ctx: &mut Ctx,
    spill: &mut Bits,
    input: &Input,
    options: &Options,
    any_constraint: bool,
    out: &mut Output,
    observer: &mut dyn Observer,
) -> Result<(usize, usize, usize), Error> {
    let keep = options.keep_islets;
    let points = ctx.points;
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
    let land = Face {
        depth: 0,
        region: 0,
    };
    for t in 0..mesh.triangles {
        if !marks.get(t) {
            emit(mesh, out, written, t, land);
            written += 1;
        }
    }
    let _ = NONE;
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
