//! Phase 3 for messy topology: embed every ring and breakline as constraints while
//! resolving what [`embed`](crate::constrain::embed) refuses. Crossing pieces get one added point at
//! their intersection ([`intersect`](crate::geom::intersect)) and both go on through it; a piece
//! laid over an existing constraint edge adds to that edge's entry in the edge table
//! ([`edges`](crate::constrain::edges)); rings may pass a point twice or cross themselves.
//!
//! Each segment becomes *items* on a small fixed stack: `(from, to, tag)`, the tag being
//! what its pieces lay on their edges (winding deltas, ring, segment). An item whose pair
//! was split before (a *route*) is replaced by its two halves; otherwise one piece is made
//! ([`constrain::step`]) up to `to` or to the first vertex on the way. When the piece
//! crosses a constraint edge `c - d`:
//! - the intersection `x` is computed once and snapped to `c` or `d` when it lies within
//!   [`SNAP`] of the item's length of it (the item then bends through it), or to `from` or
//!   `to` within `SNAP` of the crossed edge's length, so that several segments through one
//!   point share one vertex;
//! - otherwise `x` is a new vertex: `c - d` loses its constraint flag, `x` is inserted
//!   ([`steiner::insert`]), `c - d` becomes a route to `x` and its halves `c - x`,
//!   `x - d` are laid again with its tag, before the item goes on as `from - x`, `x - to`.
//!
//! Termination: every crossing either adds a vertex (at most `steiner_capacity`, then
//! [`Error::SteinerCapacity`]) or replaces an item by pieces ending at existing vertices
//! nearer along it; a global step budget turns any remaining loop into a named error.

use crate::build::delaunay::{locate, Loc};
use crate::constrain::edges::{Edges, Full, Tag, Wind, NONE};
use crate::constrain::embed::hit_error;
use crate::constrain::polyline::{segment_ends, Cursor, Effective};
use crate::constrain::ring::ring_ccw;
use crate::constrain::segment::{self, find_edge, Hit};
use crate::constrain::steiner::{self, Placed};
use crate::constrain::Counts;
use crate::error::{Capacity, Error, Segment};
use crate::geom::intersect::{crossing, dist2, fraction, in_box, touching};
use crate::geom::predicates::{
    coordinate_ok, orient, segments_cross, strictly_between, Orientation,
};
use crate::geom::verts::{Verts, WithAdded};
use crate::input::Input;
use crate::output::{Observer, Steiner};
use crate::topo::arenas::Arenas;
use crate::topo::bits::Bits;
use crate::topo::mesh::Mesh;

/// Snapping distance, relative to the length of the piece a snap bends: `2^-42`.
pub(crate) const SNAP: f64 = 1.0 / (1u64 << 42) as f64;
/// And relative to the crossing's coordinates: `2^-46` (64 ulps).
const SNAP_ABS: f64 = 1.0 / (1u64 << 46) as f64;

/// A crossing `x` in the predicates' exact range: as it is, or with a coordinate below
/// [`crate::MIN_COORDINATE`] moved to 0 or to `MIN_COORDINATE` (whichever is nearer) when
/// that moves it by at most [`SNAP_ABS`] of its other coordinate (no farther than a snap
/// may). Else the coordinate that cannot be represented: the crossing of segments
/// near the bottom of the range (of coordinates near `2^-190`) may lie below it.
fn in_range(x: [f64; 2]) -> Result<[f64; 2], f64> {
    let mut out = x;
    for i in 0..2 {
        let c = x[i];
        if coordinate_ok(c) {
            continue;
        }
        let m = crate::geom::predicates::MIN_COORDINATE;
        let to = if c.abs() < m - c.abs() {
            0.0
        } else {
            m.copysign(c)
        };
        let moved = (to - c).abs();
        if moved.is_nan() || moved > SNAP_ABS * x[1 - i].abs() {
            return Err(c);
        }
        out[i] = to;
    }
    Ok(out)
}

/// Work items one segment may have waiting.
const ITEMS: usize = 64;

/// One piece of work: lay `from -> to` with `tag`. `partner`: for the two halves of a
/// split edge, the far end of the edge they came from.
#[derive(Clone, Copy)]
struct Item {
    from: u32,
    to: u32,
    tag: Tag,
    partner: u32,
}

/// The embedding's state.
pub(crate) struct Resolve<'a, 'w> {
    pub(crate) input: &'a Input<'a>,
    pub(crate) mesh: &'a mut Mesh<'w>,
    pub(crate) vinfo: &'a mut [u32],
    pub(crate) pairs: &'a mut [[u32; 2]],
    pub(crate) edges: &'a mut Edges<'w>,
    /// The added points (capacity: its length).
    pub(crate) added: &'a mut [Steiner],
    pub(crate) n_added: usize,
    /// Refuse crossings (the winding rule with `Crossings::Refuse`).
    pub(crate) refuse: bool,
    /// Vertex marks: the vertices of the ring being embedded.
    pub(crate) marks: &'a mut Bits<'w>,
    /// Per ring: set to 1 when it passes a point twice or crosses itself.
    pub(crate) nonsimple: &'a mut [u32],
    /// The ring being embedded ([`NONE`] for breaklines), and the vertices its pieces
    /// reached (to clear their marks; when full, all marks are cleared).
    pub(crate) ring: u32,
    pub(crate) chain: heapless::Vec<u32, 1024>,
    pub(crate) counts: Counts,
    /// Steps left before the embedding is declared stuck.
    pub(crate) budget: usize,
}

fn table_error(f: Full) -> Error {
    match f {
        Full::Table => Error::Capacity {
            what: crate::error::Capacity::EdgeTable,
        },
        Full::Winding => Error::Capacity {
            what: crate::error::Capacity::PiecesOnEdge,
        },
    }
}

impl<'a, 'w> Resolve<'a, 'w> {
    /// The embedding of `input`'s polylines with the edge table `edges` into the
    /// triangulation in `a`, with room for the points crossings add in `added` (none when
    /// `refuse`: a crossing is then an error).
    pub(crate) fn new(
        input: &'a Input<'a>,
        a: &'a mut Arenas<'w>,
        edges: &'a mut Edges<'w>,
        added: &'a mut [Steiner],
        refuse: bool,
    ) -> Self {
        let nonsimple = &mut a.rings[..a.n_rings];
        nonsimple.fill(0);
        let budget = 64 * (input.segment_entries() + added.len()) + 4096;
        Resolve {
            input,
            mesh: &mut a.mesh,
            vinfo: &mut *a.vinfo,
            pairs: &mut *a.pairs,
            edges,
            added,
            n_added: 0,
            refuse,
            marks: &mut a.marks,
            nonsimple,
            ring: NONE,
            chain: heapless::Vec::new(),
            counts: Counts::default(),
            budget,
        }
    }
}

impl Resolve<'_, '_> {
    fn verts(&self) -> WithAdded<'_> {
        WithAdded {
            input: self.input.points,
            added: &self.added[..self.n_added],
        }
    }

    fn at(&self, v: u32) -> [f64; 2] {
        self.verts().at(v)
    }

    /// Height of vertex `v` (NaN without input heights).
    fn z(&self, v: u32) -> f64 {
        self.verts().z(self.input.z, v)
    }

    /// Embeds every ring, in input order.
    pub(crate) fn rings(&mut self, observer: &dyn Observer) -> Result<(), Error> {
        let n_rings = self.input.rings.len();
        for k in 0..n_rings {
            if k & 0xFF == 0 {
                observer.progress(k, n_rings);
            }
            self.ring(k)?;
        }
        Ok(())
    }

    /// Ring `k`: each edge with the ring's winding (normalised: counter-clockwise at its
    /// extreme vertex, or by its signed area when that vertex is a spike).
    fn ring(&mut self, k: usize) -> Result<(), Error> {
        let input = self.input;
        let raw = input.rings.get(k).unwrap_or(&[]);
        let count = Effective::new(raw, self.vinfo, true).count();
        if count < 3 {
            return Err(Error::RingTooShort {
                ring: k as u32,
                distinct: count as u32,
            });
        }
        let ccw = match ring_ccw(input.points, raw, self.vinfo) {
            Some(c) => c,
            None if self.refuse => return Err(Error::RingDegenerate { ring: k as u32 }),
            None => signed_area(input.points, raw, self.vinfo) >= 0.0,
        };
        let norm = if ccw { 1 } else { -1 };
        self.ring = k as u32;
        let base = input.rings.starts[k];
        let mut cursor = Cursor::new(raw, self.vinfo, true);
        let mut first: Option<(u32, u32)> = None;
        let mut last: Option<(u32, u32)> = None;
        loop {
            let step = cursor.step(raw, self.vinfo);
            // After the last vertex, the closing edge back to the first.
            let Some((pos, v)) = step.or(first.filter(|_| last.is_some())) else {
                break;
            };
            if let Some((lpos, u)) = last {
                // The ring's inside is on the left of its edges when it turns
                // counter-clockwise, else on their right.
                let inside = if norm > 0 {
                    [k as u32, NONE]
                } else {
                    [NONE, k as u32]
                };
                let tag = Tag {
                    wind: Wind { norm, given: 1 },
                    rings: inside,
                    segment: base + lpos,
                };
                self.segment(u, v, tag)?;
            }
            if step.is_none() {
                break;
            }
            first = first.or(Some((pos, v)));
            last = Some((pos, v));
        }
        // Clear the marks of the ring's chain.
        if self.chain.is_full() {
            self.marks.clear_all();
        } else {
            for (_, v) in Effective::new(raw, self.vinfo, true) {
                self.marks.clear(v);
            }
            for &v in &self.chain {
                self.marks.clear(v);
            }
        }
        self.chain.clear();
        self.ring = NONE;
        Ok(())
    }

    /// Embeds every breakline, in input order.
    pub(crate) fn breaklines(&mut self) -> Result<(), Error> {
        let input = self.input;
        let offset = input.rings.indices.len() as u32;
        for k in 0..input.breaklines.len() {
            let raw = input.breaklines.get(k).unwrap_or(&[]);
            let base = offset + input.breaklines.starts[k];
            let mut last: Option<(u32, u32)> = None;
            let mut any = false;
            let mut cursor = Cursor::new(raw, self.vinfo, false);
            while let Some((pos, v)) = cursor.step(raw, self.vinfo) {
                if let Some((lpos, u)) = last {
                    any = true;
                    let tag = Tag {
                        wind: Wind::ZERO,
                        rings: [NONE, NONE],
                        segment: base + lpos,
                    };
                    self.segment(u, v, tag)?;
                }
                last = Some((pos, v));
            }
            if !any {
                return Err(Error::BreaklineTooShort {
                    breakline: k as u32,
                });
            }
        }
        Ok(())
    }

    /// Lays segment `a -> b` with `tag`, resolving what it meets.
    fn segment(&mut self, a: u32, b: u32, tag: Tag) -> Result<(), Error> {
        let mut work: heapless::Vec<Item, ITEMS> = heapless::Vec::new();
        let input = self.input;
        let full = || stack_full(input, tag);
        work.push(Item {
            from: a,
            to: b,
            tag,
            partner: NONE,
        })
        .map_err(|_| full())?;
        while let Some(item) = work.pop() {
            if item.from == item.to {
                continue;
            }
            let Some(budget) = self.budget.checked_sub(1) else {
                return Err(named(input, item.tag, |segment| Capacity::CrossingSteps {
                    segment,
                }));
            };
            self.budget = budget;
            self.item(item, &mut work)?;
        }
        Ok(())
    }

    /// One item: route it, or make its first piece, or resolve the crossing it meets.
    fn item(&mut self, it: Item, work: &mut heapless::Vec<Item, ITEMS>) -> Result<(), Error> {
        let (x, y) = (it.from, it.to);
        let input = self.input;
        let full = || stack_full(input, it.tag);
        let push2 = |work: &mut heapless::Vec<Item, ITEMS>, first: Item, then: Item| {
            // `first` is handled first: pushed last.
            work.push(then).map_err(|_| full())?;
            work.push(first).map_err(|_| full())
        };
        let half = |from, to| Item {
            from,
            to,
            tag: it.tag,
            partner: NONE,
        };
        if let Some(p) = self.edges.find(x, y).and_then(|s| self.edges.route(s)) {
            return push2(work, half(x, p), half(p, y));
        }
        if let Some(z) = self.routed_along(x, y) {
            return push2(work, half(x, z), half(z, y));
        }
        let verts = WithAdded {
            input: self.input.points,
            added: &self.added[..self.n_added],
        };
        match segment::step(&verts, self.mesh, self.vinfo, self.pairs, x, y) {
            Ok((z, existed)) => {
                let s = self.edges.entry(x, z).map_err(table_error)?;
                if existed && self.edges.has_piece(s) {
                    if self.refuse {
                        return Err(self.refused(it, Hit::Overlap(self.half_edge(x, z)?)));
                    }
                    self.counts.overlaps += 1;
                } else if !existed {
                    self.counts.constraint_edges += 1;
                }
                self.edges.lay(s, x, it.tag).map_err(table_error)?;
                self.visit(z, it.tag);
                if z == y && it.partner != NONE {
                    self.edges.set_partner(s, it.partner);
                }
                if z != y {
                    self.counts.splits += 1;
                    work.push(Item { from: z, ..it }).map_err(|_| full())?;
                }
                Ok(())
            }
            Err(Hit::Cross(h)) => self.cross(h, it, work),
            Err(_) => Err(named(self.input, it.tag, |segment| {
                Capacity::SegmentCavity { segment }
            })),
        }
    }

    /// The vertex `z` strictly inside `x -> y` such that `x - z` was split before and now
    /// runs through a constraint neighbour of `x`: the item must follow that route.
    fn routed_along(&self, x: u32, y: u32) -> Option<u32> {
        let start = self.vinfo[x as usize];
        let (px, py) = (self.at(x), self.at(y));
        let mut h = start;
        loop {
            if self.mesh.is_constraint(h) {
                let w = self.mesh.dst(h);
                let mut s = self.edges.find(x, w);
                // Follow the pieces up through the edges they were split from.
                for _ in 0..8 {
                    let Some(z) = s.and_then(|s| self.edges.partner(s)) else {
                        break;
                    };
                    if z != y && z != x {
                        let pz = self.at(z);
                        if orient(px, py, pz) == Orientation::Collinear
                            && strictly_between(px, py, pz)
                        {
                            return Some(z);
                        }
                    }
                    s = self.edges.find(x, z);
                }
            }
            h = self.mesh.rot_ccw(h);
            if h == start {
                return None;
            }
        }
    }

    /// Unflags constraint edge `c - d`, if it is still an edge, and restores the
    /// constrained Delaunay property around it (it was forced in).
    fn unconstrain(&mut self, c: u32, d: u32) {
        if let Some(e) = find_edge(self.mesh, self.vinfo, c, d) {
            if self.mesh.is_constraint(e) {
                self.mesh.unconstrain(e);
                let verts = WithAdded {
                    input: self.input.points,
                    added: &self.added[..self.n_added],
                };
                steiner::legalize_edge(&verts, self.mesh, self.vinfo, e);
            }
        }
    }

    /// Marks `z`, the far end of a piece of the ring being embedded: a second visit means
    /// the ring passes a point twice (or crosses itself there).
    fn visit(&mut self, z: u32, tag: Tag) {
        if self.ring == NONE || !tag.rings.contains(&self.ring) {
            return;
        }
        if self.marks.get(z) {
            self.nonsimple[self.ring as usize] = 1;
        }
        self.marks.set(z);
        if (z as usize) >= self.input.points.len() || !self.chain.is_full() {
            let _ = self.chain.push(z);
        }
    }

    /// The end points of input segment `id` (see [`Steiner::segments`]).
    fn ends(&self, id: u32) -> Option<([f64; 2], [f64; 2])> {
        let [a, b] = segment_ends(self.input, self.vinfo, id)?;
        let pts = self.input.points;
        Some((pts[a as usize], pts[b as usize]))
    }

    /// The named error of refused crossings and overlaps (no point was added).
    fn refused(&self, it: Item, hit: Hit) -> Error {
        match self.input.segment(it.tag.segment) {
            Some(seg) => hit_error(
                self.input,
                self.input.points,
                self.mesh,
                self.vinfo,
                seg,
                hit,
            ),
            None => internal(),
        }
    }

    /// The half-edge `a -> b`.
    fn half_edge(&self, a: u32, b: u32) -> Result<u32, Error> {
        find_edge(self.mesh, self.vinfo, a, b).ok_or(internal())
    }

    /// Item `it` crosses constraint half-edge `h`.
    fn cross(
        &mut self,
        h: u32,
        it: Item,
        work: &mut heapless::Vec<Item, ITEMS>,
    ) -> Result<(), Error> {
        let (x, y) = (it.from, it.to);
        let (c, d) = (self.mesh.org(h), self.mesh.dst(h));
        if self.refuse {
            return Err(self.refused(it, Hit::Cross(h)));
        }
        let sc = self.edges.find(c, d).ok_or(internal())?;
        let ctag = self.edges.tag(sc, c);
        // A ring crossing one of its own pieces.
        let ring = it.tag.rings[0].min(it.tag.rings[1]);
        if ring != NONE && ctag.rings.contains(&ring) {
            self.nonsimple[ring as usize] = 1;
        }
        let (px, py, pc, pd) = (self.at(x), self.at(y), self.at(c), self.at(d));
        // From the input segments where they cross (the pieces may start at rounded added
        // points), or where one ends on the other if that is in both pieces' boxes (they
        // cross beside it; routing a piece through a point beyond its ends would turn it
        // back), else from the pieces.
        let meet = match (self.ends(it.tag.segment), self.ends(ctag.segment)) {
            (Some((a, b)), Some((e, f))) if segments_cross(a, b, e, f) => {
                Some(crossing(a, b, e, f))
            }
            (Some((a, b)), Some((e, f))) => {
                touching(a, b, e, f).filter(|&m| in_box(m, px, py) && in_box(m, pc, pd))
            }
            _ => None,
        }
        .unwrap_or_else(|| crossing(px, py, pc, pd));
        self.counts.crossings += 1;
        // Snapping to an end of one piece bends the other: within SNAP of its length.
        let (item, crossed) = (dist2(px, py), dist2(pc, pd));
        // And within 2^-46 of the coordinates (64 ulps), so that a piece far longer than
        // its neighbourhood is not bent through a vertex that is only relatively near.
        let size = meet[0].abs().max(meet[1].abs()) * SNAP_ABS;
        let near = [(c, item), (d, item), (x, crossed), (y, crossed)]
            .into_iter()
            .map(|(w, len2)| (dist2(meet, self.at(w)), len2, w))
            .filter(|&(d2, len2, _)| d2 <= (len2 * SNAP * SNAP).min(size * size))
            .map(|(d2, _, w)| (d2, w))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, w)| w);
        let w = match near {
            Some(w) => w,
            None => self.add_point(meet, sc, c, d, it)?,
        };
        let input = self.input;
        let full = || stack_full(input, it.tag);
        // The item's part first onto the stack, so that the split edge's halves, pushed
        // on top, are laid before it goes on.
        if w == x || w == y {
            // The crossed edge passes through an end of the item: retry the item.
            work.push(it).map_err(|_| full())?;
        } else {
            // The item goes through `w`; an identical segment later follows it there.
            let s = self.edges.entry(x, y).map_err(table_error)?;
            if self.edges.route(s).is_none() && !self.edges.has_piece(s) {
                self.edges.set_route(s, w);
            }
            for (from, to) in [(w, y), (x, w)] {
                work.push(Item {
                    from,
                    to,
                    partner: NONE,
                    ..it
                })
                .map_err(|_| full())?;
            }
        }
        if w != c && w != d {
            self.split_edge_at(sc, c, d, w, ctag, work)?;
        }
        Ok(())
    }

    /// Unflags constraint edge `c - d`, routes it through vertex `w` and queues its halves
    /// with its tag (on top of `work`, two items).
    fn split_edge_at(
        &mut self,
        sc: usize,
        c: u32,
        d: u32,
        w: u32,
        ctag: Tag,
        work: &mut heapless::Vec<Item, ITEMS>,
    ) -> Result<(), Error> {
        self.unconstrain(c, d);
        self.edges.set_route(sc, w);
        let input = self.input;
        let full = || stack_full(input, ctag);
        work.push(Item {
            from: w,
            to: d,
            tag: ctag,
            partner: c,
        })
        .map_err(|_| full())?;
        work.push(Item {
            from: c,
            to: w,
            tag: ctag,
            partner: d,
        })
        .map_err(|_| full())?;
        Ok(())
    }

    /// Adds the vertex at `meet` where item `it` crosses constraint edge `c - d` (entry
    /// `sc`); returns it, or the existing vertex exactly there.
    fn add_point(
        &mut self,
        meet: [f64; 2],
        sc: usize,
        c: u32,
        d: u32,
        it: Item,
    ) -> Result<u32, Error> {
        let n = self.input.points.len();
        let v = (n + self.n_added) as u32;
        let (pc, pd) = (self.at(c), self.at(d));
        let z = {
            let f = fraction(pc, pd, meet);
            let (zc, zd) = (self.z(c), self.z(d));
            zc + f * (zd - zc)
        };
        let z_other = {
            let (px, py) = (self.at(it.from), self.at(it.to));
            let f = fraction(px, py, meet);
            let (zx, zy) = (self.z(it.from), self.z(it.to));
            zx + f * (zy - zx)
        };
        if (z - z_other).abs() > 1e-9 * z.abs().max(z_other.abs()).max(1.0) {
            self.counts.z_conflicts += 1;
        }
        // Near the bottom of the exact range a crossing may fall below it.
        let meet = match in_range(meet) {
            Ok(m) => m,
            Err(value) => return Err(Error::CoordinateOutOfRange { point: v, value }),
        };
        let cap = self.added.len();
        if self.n_added == cap {
            // No room, which a crossing exactly at an existing vertex does not need: the
            // run with room for exactly the points it adds must not fail there.
            let verts = WithAdded {
                input: self.input.points,
                added: &self.added[..self.n_added],
            };
            let mut step = 0;
            let (e, loc) = locate(&verts, self.mesh, self.vinfo[c as usize], meet, &mut step);
            if loc != Loc::Vertex {
                return Err(Error::SteinerCapacity {
                    capacity: cap,
                    needed_at_least: cap + 1,
                });
            }
            // Read the vertex before `unconstrain`, whose flips may move `e`.
            let w = self.mesh.org(e);
            self.unconstrain(c, d);
            return Ok(w);
        }
        let segment0 = self.edges.tag(sc, c).segment;
        self.added[self.n_added] = Steiner {
            point: meet,
            z,
            segments: [segment0, it.tag.segment],
        };
        self.n_added += 1;
        self.unconstrain(c, d);
        let hint = self.vinfo[c as usize];
        let verts = WithAdded {
            input: self.input.points,
            added: &self.added[..self.n_added],
        };
        match steiner::insert(&verts, self.mesh, self.vinfo, v, hint)? {
            Placed::New => Ok(v),
            Placed::Existing(w) => {
                // Exactly an existing vertex: the caller routes both through it.
                self.n_added -= 1;
                Ok(w)
            }
            Placed::OnConstraint(a, b) => {
                // Another constraint runs exactly through the new point: split its entry.
                let s = self.edges.find(a, b).ok_or(internal())?;
                let tag = self.edges.tag(s, a);
                self.edges.set_route(s, v);
                for (from, to, partner) in [(a, v, b), (v, b, a)] {
                    let e = self.edges.entry(from, to).map_err(table_error)?;
                    self.edges.lay(e, from, tag).map_err(table_error)?;
                    self.edges.set_partner(e, partner);
                }
                Ok(v)
            }
        }
    }
}

/// The capacity error `what` at the input segment of `tag`.
fn named(input: &Input, tag: Tag, what: impl FnOnce(Segment) -> Capacity) -> Error {
    match input.segment(tag.segment) {
        Some(segment) => Error::Capacity {
            what: what(segment),
        },
        None => internal(),
    }
}

/// The work stack of the segment of `tag` is full.
fn stack_full(input: &Input, tag: Tag) -> Error {
    named(input, tag, |segment| Capacity::CrossingStack { segment })
}

fn internal() -> Error {
    Error::Internal {
        what: "edge table out of step with the mesh",
    }
}

/// Twice the signed area of a ring, in floats (the orientation of a ring whose extreme
/// vertex is a spike).
fn signed_area(points: &[[f64; 2]], raw: &[u32], vinfo: &[u32]) -> f64 {
    let mut it = Effective::new(raw, vinfo, true);
    let Some((_, first)) = it.next() else {
        return 0.0;
    };
    let p0 = points[first as usize];
    let mut last = first;
    let mut sum = 0.0;
    for (_, v) in it.chain(core::iter::once((0, first))) {
        let (a, b) = (points[last as usize], points[v as usize]);
        sum += (a[0] - p0[0]) * (b[1] - p0[1]) - (a[1] - p0[1]) * (b[0] - p0[0]);
        last = v;
    }
    sum
}
