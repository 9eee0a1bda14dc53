//! Quality refinement (between the domain and the output): Delaunay refinement of the
//! constrained mesh until every triangle of the domain meets [`Quality`]'s criteria.
//!
//! The domain is the set of kept triangles (`kept`, one bit per triangle slot). Its edges
//! that are constraints, or on the hull, are *segments*. The loop (Ruppert's algorithm
//! with Üngör's off-centers and Shewchuk's concentric shells):
//! - a segment whose diametral lens (the points seeing it under at least `180 - 2α`, a
//!   circle without an angle bound) holds the apex of a domain triangle beside it is
//!   *encroached* and split ([`Refine::split`]): at its midpoint, or, when one end is a
//!   corner where another segment meets it at an acute angle, at the power of two from
//!   that corner nearest the midpoint, so that segments meeting at a small angle are split
//!   on the same circles;
//! - otherwise the next triangle from the queue ([`Queue`]: shortest edge first) gets a
//!   point ([`Refine::candidate`]): its circumcenter, or its off-center when that is nearer
//!   to the shortest edge, or below the angle bound a point of the shortest edge's petal:
//!   with [`Placement::Petal`] judged by its cavity ([`placement`]), with
//!   [`Placement::Farthest`] by its distance from the vertices around. The point is found
//!   by a walk that stops at segments; if a segment is in the way, or the point would
//!   encroach a segment of its cavity, those segments are split instead and the triangle
//!   waits.
//!
//! Triangles are left alone when the input forces their small angle (docs/refinement.md; [`Refine::input_limited`]). Flips never cross a constraint, so a new point's
//! star lies in the face of the triangle it split (or, on a segment, in the faces of both
//! sides), whose face ([`Faces`]) and kept bit it takes.
//!
//! Memory, all in the workspace and with no capacity that changes the result: the queue
//! and the set of encroached segments waiting (bit sets swept in slot order), the kept
//! bits, the faces, every vertex's coordinates ([`Packed`]), a shell centre per added
//! point, and a fixed stack for one point's cavity. With heights, a copy of the mesh
//! before refinement gives each new point its height on that surface ([`Tin`]).
//! Termination: every step adds a point (at most `max_steiner`, and the capacity) or
//! retires a triangle; a step budget ends anything else.

use crate::build::delaunay::{classify, legalize, locate, Loc};
use crate::classify::faces::Faces;
use crate::constrain::edges::{Edges, NONE};
use crate::constrain::polyline::segment_ends;
use crate::constrain::steiner::{self, fix_star, Placed};
use crate::error::Error;
use crate::geom::intersect::dist2;
use crate::geom::predicates::{in_circle, orient, Orientation};
use crate::geom::verts::{pack, Packed, Verts, WithAdded};
use crate::input::Input;
use crate::options::{Options, Placement};
use crate::output::Steiner;
use crate::refine::cavity::CAVITY;
use crate::refine::criteria::{shortest, smallest_cos2, Criteria};
use crate::refine::queue::{Pending, Queue, BUCKETS};
use crate::refine::region::circumdisk;
use crate::refine::region::encroaches;
use crate::topo::arenas::Arenas;
use crate::topo::bits::Bits;
use crate::topo::mesh::{next, prev, tri, Mesh, GHOST};

pub(crate) mod cavity;
pub(crate) mod criteria;
mod input_angle;
pub(crate) mod placement;
pub(crate) mod queue;
pub(crate) mod region;
mod split;

/// Two points are on the same shell when their squared distances from its centre differ
/// by at most this much, relatively (0.1% in distance, as Triangle).
const SAME_SHELL: f64 = 0.002;
/// A point is on a segment's line when its distance from it is at most this fraction of
/// the segment's length (`2^-40`).
const ON_LINE: f64 = 1.0 / (1u64 << 40) as f64;
/// And when it is within this fraction of the coordinates (`2^-46`, 64 ulps), however
/// short the segment; nor is a segment that short split at all. "The coordinates" are
/// the larger of the edge's own and the input's largest ([`Refine::scale`]): near the
/// origin a relative bound alone would let corner shells shrink towards 0 until the
/// coordinates leave the predicates' exact range (a runaway found by the property tests).
const NEAR_ULPS: f64 = 1.0 / (1u64 << 46) as f64;
/// A split point this near an apex, relative to the segment's length (`2^-20`), is not
/// made (see [`Refine::next_to_apex`]).
const NEXT_TO: f64 = 1.0 / (1u64 << 20) as f64;
/// Steps of one walk before it gives up.
const WALK: u32 = 1 << 16;

/// The mesh before refinement, for heights: a copy of its half-edges and `vinfo`, and
/// per refinement point a half-edge of the copy near it (where a walk starts).
pub(crate) struct Tin<'a, 'w> {
    pub(crate) mesh: Mesh<'w>,
    pub(crate) vinfo: &'a [u32],
    pub(crate) hint: &'a mut [u32],
}

/// What refinement reports.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Report {
    pub(crate) added: usize,
    pub(crate) min_angle_deg: f64,
    pub(crate) left_input_angle: usize,
    pub(crate) left_budget: usize,
    pub(crate) left_unsplit: usize,
}

/// Why a triangle needs a point.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Bad {
    /// Its smallest angle is below the bound (its `cos^2`).
    Angle(f64),
    /// It is larger than the area bound.
    Area,
    /// Below the angle bound, but the input forces it.
    Input,
}

/// The refinement's state.
pub(crate) struct Refine<'a, 'w> {
    pub(crate) input: &'a Input<'a>,
    pub(crate) mesh: &'a mut Mesh<'w>,
    pub(crate) vinfo: &'a mut [u32],
    /// Read only: refinement's split pieces take no entries (`piece_segment`).
    pub(crate) edges: &'a Edges<'w>,
    pub(crate) added: &'a mut [Steiner],
    /// Points added so far (crossings first).
    pub(crate) n_added: usize,
    /// The first refinement point's index in `added`.
    pub(crate) first: usize,
    /// The domain's triangles.
    pub(crate) kept: &'a mut Bits<'w>,
    /// Triangles to look at, worst first.
    pub(crate) queue: Queue<'a>,
    /// The classification's faces, handed on to new triangles.
    pub(crate) faces: &'a mut Faces<'w>,
    /// Marks of one cavity search (clear between searches).
    pub(crate) seen: &'a mut Bits<'w>,
    /// Per refinement point: the corner whose circles it was put on, or `NONE`.
    pub(crate) shell: &'a mut [u32],
    pub(crate) tin: Option<Tin<'a, 'a>>,
    pub(crate) criteria: Criteria,
    pub(crate) split_segments: bool,
    /// The domain is the convex hull (or hole seeds: what stops the domain's edge at
    /// the hull), for [`Refine::bends_hull`].
    pub(crate) domain: crate::options::Domain,
    /// Refinement points still allowed by `max_steiner`.
    pub(crate) allowed: usize,
    /// Steps left.
    pub(crate) steps: usize,
    /// Encroached segments waiting to be split, by half-edge.
    pub(crate) encroached: Pending<'a>,
    /// The budget (points or steps) ran out.
    pub(crate) out_of_budget: bool,
    /// The binary exponent of the squared shortest edge that bucket 0 holds.
    pub(crate) base_exponent: i64,
    /// The petal's candidates' surroundings ([`Placement::Petal`]), kept between bad
    /// triangles.
    pub(crate) region: crate::refine::region::Region,
    /// The input points' largest coordinate magnitude: the scale below which
    /// ([`NEAR_ULPS`] of it) no length is refined.
    pub(crate) scale: f64,
    /// Every vertex's coordinates, the added points' written as they are made (see
    /// [`Packed`]).
    pub(crate) coords: &'a mut [[u32; 4]],
}

/// The vertices of refinement `$r` as it passes them to the stages generic over [`Verts`]
/// (point location, insertion, flips): the [`Packed`] array, or under feature `compact`
/// the input and added points ([`WithAdded`]: the same coordinates, and the vertex type
/// those stages are compiled for there anyway).
#[cfg(not(feature = "compact"))]
macro_rules! stage_verts {
    ($r:expr) => {
        Packed($r.coords)
    };
}
#[cfg(feature = "compact")]
macro_rules! stage_verts {
    ($r:expr) => {
        WithAdded {
            input: $r.input.points,
            added: &$r.added[..$r.n_added],
        }
    };
}
use stage_verts;

fn internal() -> Error {
    Error::Internal {
        what: "refinement out of step with the mesh",
    }
}

/// The smallest angle of triangle `a b c`, in radians.
fn min_angle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let ang = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
        let (u, w) = ([q[0] - p[0], q[1] - p[1]], [r[0] - p[0], r[1] - p[1]]);
        libm::atan2((u[0] * w[1] - u[1] * w[0]).abs(), u[0] * w[0] + u[1] * w[1])
    };
    ang(a, b, c).min(ang(b, c, a)).min(ang(c, a, b))
}

/// Does edge `e` stop refinement's cavities: a constraint, or on the hull?
fn is_segment(mesh: &Mesh, e: u32) -> bool {
    // A hull edge's other side is its ghost triangle, whose apex is the ghost vertex (one
    // word of the neighbour read, not three).
    mesh.is_constraint(e) || mesh.apex(mesh.twin(e)) == GHOST || mesh.is_ghost(tri(e))
}

impl<'a, 'w> Refine<'a, 'w> {
    /// Refinement of the domain in `a` (classified into `faces`, the output's triangles
    /// in `a.kept`) to `options.quality`, with `crossings` points added so far in `added`
    /// (the points it adds follow them). With heights, a copy of the mesh before
    /// refinement goes into refinement's words. Every vertex's coordinates are packed.
    pub(crate) fn new(
        input: &'a Input<'a>,
        options: &Options,
        a: &'a mut Arenas<'w>,
        edges: &'a Edges<'w>,
        faces: &'a mut Faces<'w>,
        added: &'a mut [Steiner],
        crossings: usize,
    ) -> Self {
        let q = &options.quality;
        let words = &mut a.refine;
        let tin = if words.tin.is_empty() {
            None
        } else {
            let (he, rest) = words.tin.split_at_mut(2 * a.mesh.capacity());
            let (tin_vinfo, hint) = rest.split_at_mut(a.vinfo.len());
            let copy = a.mesh.copy_into(he.as_chunks_mut::<2>().0);
            tin_vinfo.copy_from_slice(a.vinfo);
            Some(Tin {
                mesh: copy,
                vinfo: &*tin_vinfo,
                hint,
            })
        };
        a.marks.clear_all();
        a.spill.clear_all();
        let allowed = q.max_steiner.unwrap_or(usize::MAX);
        let room_points = allowed.min(added.len() - crossings);
        let triangles = a.mesh.triangles as usize;
        let n = input.points.len();
        let (input_words, added_words) = words.coords.split_at_mut(n);
        for (w, p) in input_words.iter_mut().zip(input.points) {
            *w = pack(*p);
        }
        for (w, s) in added_words.iter_mut().zip(&added[..crossings]) {
            *w = pack(s.point);
        }
        Refine {
            input,
            mesh: &mut a.mesh,
            vinfo: &mut *a.vinfo,
            edges,
            added,
            n_added: crossings,
            first: crossings,
            kept: &mut a.kept,
            queue: Queue::new(&mut *words.queue),
            faces,
            seen: &mut a.spill,
            shell: &mut *words.shell,
            tin,
            criteria: Criteria::new(q),
            split_segments: q.split_segments,
            domain: options.domain,
            allowed,
            steps: room_points
                .saturating_add(triangles)
                .saturating_mul(64)
                .saturating_add(4096),
            encroached: Pending::new(&mut *words.pending),
            out_of_budget: false,
            base_exponent: 0,
            region: crate::refine::region::Region::new(),
            scale: input
                .points
                .iter()
                .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs())),
            coords: &mut *words.coords,
        }
    }
}

impl Refine<'_, '_> {
    /// Every vertex's coordinates (past the last added point the array holds nothing
    /// that a vertex of the mesh names).
    fn verts(&self) -> Packed<'_> {
        Packed(self.coords)
    }

    fn at(&self, v: u32) -> [f64; 2] {
        self.verts().at(v)
    }

    /// Records added point `p` as the next one (its `Steiner` entry is the caller's).
    fn add_coords(&mut self, p: [f64; 2]) {
        self.coords[self.input.points.len() + self.n_added] = pack(p);
    }

    /// The refinement point's index in `shell`, or `None` for a corner.
    fn refined(&self, v: u32) -> Option<usize> {
        let k = (v as usize).checked_sub(self.input.points.len() + self.first)?;
        (k < self.n_added - self.first).then_some(k)
    }

    /// Is `v` a point refinement put inside a triangle (not on a segment)?
    fn is_free(&self, v: u32) -> bool {
        self.refined(v)
            .is_some_and(|k| self.added[self.first + k].segments[0] == NONE)
    }

    fn z(&self, v: u32) -> f64 {
        let added = WithAdded {
            input: self.input.points,
            added: &self.added[..self.n_added],
        };
        added.z(self.input.z, v)
    }

    /// Is half-edge `e` a segment: a constraint, or on the hull?
    fn is_segment(&self, e: u32) -> bool {
        is_segment(self.mesh, e)
    }

    /// Why domain triangle `t` needs a point, if it does.
    fn bad(&self, t: u32) -> Option<Bad> {
        let b = 3 * t;
        let (pa, pb, pc) = (
            self.at(self.mesh.org(b)),
            self.at(self.mesh.org(b + 1)),
            self.at(self.mesh.org(b + 2)),
        );
        let area = 0.5 * ((pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]));
        let large = area > self.criteria.max_area;
        let cos2 = smallest_cos2(pa, pb, pc);
        if cos2 > self.criteria.cos2 {
            if self.input_limited(b + shortest(pa, pb, pc)) {
                return Some(if large { Bad::Area } else { Bad::Input });
            }
            return Some(Bad::Angle(cos2));
        }
        large.then_some(Bad::Area)
    }

    /// Queues `t` when it is in the domain and needs a point (by how bad it is), else
    /// takes it out of the queue.
    fn touch(&mut self, t: u32) {
        match self.kept.get(t).then(|| self.failing(t)).flatten() {
            Some(b) => self.queue.put(t, b),
            None => self.queue.remove(t),
        }
    }

    /// The queue bucket of triangle `t` if it fails a criterion. Whether the input forces
    /// its angle ([`Self::input_limited`], which looks around its corners) is asked only
    /// when it leaves the queue: most triangles touched are touched again before that.
    ///
    /// The buckets go by the shortest edge, shortest first (two per factor of two in its
    /// square). Splitting the triangles with the shortest edges first lets the small
    /// features' refinement grade outwards before the large triangles get their points
    /// (on the GSHHG coastlines, 0.55 of the points an order by angle needs).
    fn failing(&self, t: u32) -> Option<usize> {
        let b = 3 * t;
        let (pa, pb, pc) = (
            self.at(self.mesh.org(b)),
            self.at(self.mesh.org(b + 1)),
            self.at(self.mesh.org(b + 2)),
        );
        let area = 0.5 * ((pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0]));
        if area <= self.criteria.max_area && smallest_cos2(pa, pb, pc) <= self.criteria.cos2 {
            return None;
        }
        let l2 = dist2(pa, pb).min(dist2(pb, pc)).min(dist2(pc, pa));
        // Two buckets per binary order of magnitude of the square.
        let bits = l2.to_bits();
        let k =
            2 * (((bits >> 52) & 0x7FF) as i64 - self.base_exponent) + ((bits >> 51) & 1) as i64;
        Some(k.clamp(0, BUCKETS as i64 - 1) as usize)
    }

    /// Does the apex of a domain triangle beside segment `h` encroach it? An apex within
    /// rounding of the segment's line ([`ON_LINE`]: a point of the input on a segment
    /// that a rounded crossing bent away from it) does not count: splitting cannot move
    /// the segment off it, only cascade down to the last bit.
    fn segment_encroached(&self, h: u32) -> bool {
        let (pu, pv) = (self.at(self.mesh.org(h)), self.at(self.mesh.dst(h)));
        let l2 = dist2(pu, pv);
        [h, self.mesh.twin(h)].into_iter().any(|side| {
            let w = self.mesh.apex(side);
            if !self.kept.get(tri(side)) || w == GHOST {
                return false;
            }
            let pw = self.at(w);
            // |orient| / |uv| is the distance from the line.
            let off = crate::geom::predicates::orient_value(pu, pv, pw).abs();
            let size = self.extent(&[pu, pv]);
            encroaches(pu, pv, pw, self.criteria.lens)
                && off > (ON_LINE * l2).max(NEAR_ULPS * size * libm::sqrt(l2))
        })
    }

    /// Queues segment `h` when it is encroached (see [`Self::segment_encroached`]).
    fn check_segment(&mut self, h: u32) {
        if self.split_segments && self.segment_encroached(h) {
            self.encroached.put(h);
        }
    }

    /// Counts a step; false when the budget is spent.
    fn step(&mut self) -> bool {
        if self.steps == 0 {
            self.out_of_budget = true;
            return false;
        }
        self.steps -= 1;
        true
    }

    /// Runs the loop (see the module docs).
    pub(crate) fn run(&mut self) -> Result<(), Error> {
        for h in 0..3 * self.mesh.triangles {
            if self.kept.get(tri(h)) && self.is_segment(h) && h < self.mesh.twin(h) {
                self.check_segment(h);
            }
        }
        let mut least = f64::INFINITY;
        for t in 0..self.mesh.triangles {
            if self.kept.get(t) {
                let b = 3 * t;
                let (pa, pb, pc) = (
                    self.at(self.mesh.org(b)),
                    self.at(self.mesh.org(b + 1)),
                    self.at(self.mesh.org(b + 2)),
                );
                least = least.min(dist2(pa, pb).min(dist2(pb, pc)).min(dist2(pc, pa)));
            }
        }
        self.base_exponent = if least > 0.0 && least.is_finite() {
            ((least.to_bits() >> 52) & 0x7FF) as i64
        } else {
            0
        };
        for t in 0..self.mesh.triangles {
            self.touch(t);
        }
        loop {
            self.split_encroached()?;
            if self.out_of_budget {
                return Ok(());
            }
            let Some(t) = self.queue.pop() else {
                return Ok(());
            };
            if !matches!(self.bad(t), Some(Bad::Angle(_) | Bad::Area)) {
                // Its angle is the input's (see `failing`).
                continue;
            }
            if !self.step() {
                return Ok(());
            }
            // Every change to a slot queues or unqueues it (`touch`), so what comes out
            // is in the domain.
            self.improve(t)?;
        }
    }

    /// Splits every queued encroached segment (and what splitting queues).
    fn split_encroached(&mut self) -> Result<(), Error> {
        // A slot queued may hold another edge by now: each is looked at again.
        while let Some(h) = self.encroached.pop() {
            if h >= 3 * self.mesh.triangles || !self.is_segment(h) || !self.segment_encroached(h) {
                continue;
            }
            if !self.step() {
                return Ok(());
            }
            self.split(h)?;
            if self.out_of_budget {
                return Ok(());
            }
        }
        Ok(())
    }

    /// One point for bad triangle `t`, or the segments in its way split.
    fn improve(&mut self, t: u32) -> Result<(), Error> {
        if self.too_small(t) {
            // Points of the input within a few ulps of each other: no point between them
            // is a double, and refining around them would grade down to the last bit.
            return Ok(());
        }
        let p = self.candidate(t);
        if !representable(p) {
            // A coordinate below the exact range (the input's own scale is near it): the
            // triangle is left, counted with those that could not be refined.
            return Ok(());
        }
        match self.walk(t, p) {
            Walk::Blocked(h) => {
                // A segment in the way is split, and the triangle waits for another look;
                // when it cannot be split, the triangle is left.
                if self.split(h)? {
                    self.touch_if_alive(t);
                }
                Ok(())
            }
            Walk::Lost => Ok(()),
            Walk::Found(e, loc) => {
                if loc == Loc::Vertex {
                    return Ok(());
                }
                if loc == Loc::OnEdge && self.is_segment(e) {
                    if self.split_segments && self.split(e)? {
                        self.touch_if_alive(t);
                    }
                    return Ok(());
                }
                let mut hits: heapless::Vec<(u32, u32), 16> = heapless::Vec::new();
                let mut cavity = Cavity {
                    tris: heapless::Vec::new(),
                    whole: true,
                };
                self.encroached_by(tri(e), p, &mut hits, &mut cavity);
                // A point encroaching a segment is not inserted (it could lie within
                // rounding of it, folding a flat triangle against it): the segments are
                // split instead, and without splitting the triangle is left.
                if !hits.is_empty() {
                    self.forget(&cavity);
                    let mut any = false;
                    for (u, v) in hits {
                        if let Some(h) =
                            crate::constrain::segment::find_edge(self.mesh, self.vinfo, u, v)
                        {
                            any |= self.split(h)?;
                        }
                    }
                    if any {
                        self.touch_if_alive(t);
                    }
                    return Ok(());
                }
                self.insert_free(p, e, &cavity)
            }
        }
    }

    /// Clears the marks of a cavity that [`Self::encroached_by`] left.
    fn forget(&mut self, cavity: &Cavity) {
        for &t in &cavity.tris {
            self.seen.clear(t);
        }
    }

    /// Marks `t` for another look (it may have been replaced: then its slot is looked at).
    fn touch_if_alive(&mut self, t: u32) {
        if t < self.mesh.triangles {
            self.touch(t);
        }
    }

    /// The largest coordinate magnitude of `ps`, or [`Refine::scale`] when larger: what
    /// "within a few ulps" is measured against.
    fn extent(&self, ps: &[[f64; 2]]) -> f64 {
        ps.iter()
            .fold(self.scale, |m, p| m.max(p[0].abs()).max(p[1].abs()))
    }

    /// Is triangle `t`'s shortest edge within [`NEAR_ULPS`] of its coordinates (or of
    /// [`Refine::scale`])?
    fn too_small(&self, t: u32) -> bool {
        let b = 3 * t;
        let [pa, pb, pc] = [b, b + 1, b + 2].map(|e| self.at(self.mesh.org(e)));
        let l2 = dist2(pa, pb).min(dist2(pb, pc)).min(dist2(pc, pa));
        let size = self.extent(&[pa, pb, pc]);
        libm::sqrt(l2) <= NEAR_ULPS * size
    }

    /// The point for bad triangle `t`: its circumcenter, or its off-center (on the
    /// shortest edge's bisector, where that edge is seen under the angle bound) when that
    /// is nearer the edge; below the angle bound, with [`Placement::Petal`] the point of
    /// the shortest edge's petal that makes the fewest bad triangles
    /// ([`placement::choose`]), with [`Placement::Farthest`] the one farthest from the
    /// vertices around ([`placement::farthest`]), this one among them.
    fn candidate(&mut self, t: u32) -> [f64; 2] {
        let b = 3 * t;
        let (pa, pb, pc) = (
            self.at(self.mesh.org(b)),
            self.at(self.mesh.org(b + 1)),
            self.at(self.mesh.org(b + 2)),
        );
        let (cc, _) = circumdisk(pa, pb, pc);
        if self.criteria.off == 0.0 {
            return cc;
        }
        let e = b + shortest(pa, pb, pc);
        let (p, q) = (self.at(self.mesh.org(e)), self.at(self.mesh.dst(e)));
        let m = [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])];
        let d = libm::sqrt(dist2(m, cc));
        let h = 0.5 * libm::sqrt(dist2(p, q)) * self.criteria.off;
        let usual = if d <= h || d == 0.0 {
            cc
        } else {
            let f = h / d;
            [m[0] + f * (cc[0] - m[0]), m[1] + f * (cc[1] - m[1])]
        };
        if self.criteria.placement == Placement::OffCenter
            || smallest_cos2(pa, pb, pc) <= self.criteria.cos2
        {
            return usual;
        }
        let verts = Packed(self.coords);
        let mesh = &*self.mesh;
        let at = |v| verts.at(v);
        let bound = &self.criteria.bound;
        match self.criteria.placement {
            Placement::Farthest => placement::farthest(mesh, &at, t, e, usual, bound),
            _ => placement::choose(
                mesh,
                &at,
                &|e| is_segment(mesh, e),
                e,
                usual,
                bound,
                &mut self.region,
            ),
        }
    }

    /// Walks from triangle `t` to `p` without crossing a segment.
    fn walk(&self, t: u32, p: [f64; 2]) -> Walk {
        let mut t = t;
        let mut came = u32::MAX;
        for step in 0..WALK {
            let base = 3 * t;
            let mut on = [false; 3];
            let mut moved = false;
            for i in 0..3 {
                let e = base + (i + step) % 3;
                if e == came {
                    continue;
                }
                let (a, b) = (self.mesh.org(e), self.mesh.dst(e));
                match orient(self.at(a), self.at(b), p) {
                    Orientation::Cw => {
                        if self.is_segment(e) {
                            return Walk::Blocked(e);
                        }
                        came = self.mesh.twin(e);
                        t = tri(came);
                        moved = true;
                        break;
                    }
                    Orientation::Collinear => on[((e - base) % 3) as usize] = true,
                    Orientation::Ccw => {}
                }
            }
            if !moved {
                let (e, loc) = classify(base, on);
                return Walk::Found(e, loc);
            }
        }
        Walk::Lost
    }

    /// The segments on the border of `p`'s cavity (from triangle `t`, which holds it)
    /// that `p` would encroach, and the cavity (into `cavity`, empty and whole), its
    /// triangles marked in `seen` until [`Self::forget`].
    fn encroached_by(
        &mut self,
        t: u32,
        p: [f64; 2],
        hits: &mut heapless::Vec<(u32, u32), 16>,
        cavity: &mut Cavity,
    ) {
        let verts = Packed(self.coords);
        let mesh = &*self.mesh;
        let lens = self.criteria.lens;
        let mut stack: heapless::Vec<u32, CAVITY> = heapless::Vec::new();
        let seen = &mut cavity.tris;
        let _ = stack.push(t);
        let _ = seen.push(t);
        self.seen.set(t);
        while let Some(t) = stack.pop() {
            let b = 3 * t;
            let vs = [mesh.org(b), mesh.org(b + 1), mesh.org(b + 2)];
            let ps = vs.map(|v| verts.at(v));
            for i in 0..3 {
                let j = (i + 1) % 3;
                let f = mesh.twin(b + i as u32);
                let w = mesh.apex(f);
                // A segment (`is_segment`; the cavity's triangles are no ghosts).
                if mesh.is_constraint(b + i as u32) || w == GHOST {
                    if encroaches(ps[i], ps[j], p, lens) {
                        let _ = hits.push((vs[i], vs[j]));
                    }
                    continue;
                }
                let n = tri(f);
                if self.seen.get(n) || !in_circle(ps[j], ps[i], verts.at(w), p) {
                    continue;
                }
                if seen.push(n).is_err() {
                    cavity.whole = false;
                    continue;
                }
                self.seen.set(n);
                let _ = stack.push(n);
            }
        }
    }

    /// Takes the next added point's slot, if the budget and the capacity allow.
    fn claim(&mut self) -> Result<Option<u32>, Error> {
        if self.allowed == 0 {
            self.out_of_budget = true;
            return Ok(None);
        }
        if self.n_added == self.added.len() {
            let cap = self.added.len();
            return Err(Error::SteinerCapacity {
                capacity: cap,
                needed_at_least: cap + 1,
            });
        }
        Ok(Some((self.input.points.len() + self.n_added) as u32))
    }

    /// Inserts a free point at `p` (in the triangle of `e`, its cavity `cavity`).
    fn insert_free(&mut self, p: [f64; 2], e: u32, cavity: &Cavity) -> Result<(), Error> {
        let claimed = self.claim();
        let Ok(Some(v)) = claimed else {
            self.forget(cavity);
            return claimed.map(|_| ());
        };
        let face = self.faces.of(tri(e));
        let hint = self.tin_hint(self.mesh.org(e));
        let (z, zh) = self.height_at(p, hint);
        self.added[self.n_added] = Steiner {
            point: p,
            z,
            segments: [NONE, NONE],
        };
        self.shell[self.n_added - self.first] = NONE;
        self.add_coords(p);
        self.n_added += 1;
        let verts = stage_verts!(self);
        // By the cavity when it is whole and the star is what flips would make, else by
        // flips.
        let seen = &*self.seen;
        let star = cavity.whole.then(|| {
            crate::refine::cavity::insert(&verts, self.mesh, self.vinfo, v, &cavity.tris, |t| {
                seen.get(t)
            })
        });
        let placed = match star.flatten() {
            Some(_) => Ok(Placed::New),
            None => steiner::insert(&verts, self.mesh, self.vinfo, v, e),
        };
        self.forget(cavity);
        match placed? {
            Placed::New => {}
            Placed::Existing(_) => {
                self.n_added -= 1;
                return Ok(());
            }
            Placed::OnConstraint(..) => return Err(internal()),
        }
        self.allowed -= 1;
        if let Some(tin) = self.tin.as_mut() {
            tin.hint[self.n_added - 1 - self.first] = zh;
        }
        self.after_insert(v, None, [face, face]);
        Ok(())
    }

    /// A half-edge of the copy near vertex `v`.
    fn tin_hint(&self, v: u32) -> u32 {
        let Some(tin) = self.tin.as_ref() else {
            return 0;
        };
        match self.refined(v) {
            Some(k) => tin.hint[k],
            None => match tin.vinfo.get(v as usize) {
                Some(&h) if h & crate::build::delaunay::DUP == 0 => h,
                _ => 0,
            },
        }
    }

    /// The height at `p` on the mesh before refinement, and the copy's half-edge there.
    fn height_at(&self, p: [f64; 2], hint: u32) -> (f64, u32) {
        let Some(tin) = self.tin.as_ref() else {
            return (f64::NAN, 0);
        };
        let verts = stage_verts!(self);
        let mut step = 0;
        let (e, _) = locate(&verts, &tin.mesh, hint, p, &mut step);
        let b = 3 * tri(e);
        let vs = [tin.mesh.org(b), tin.mesh.org(b + 1), tin.mesh.org(b + 2)];
        if vs.contains(&GHOST) {
            return (f64::NAN, e);
        }
        let [pa, pb, pc] = vs.map(|v| verts.at(v));
        let area = crate::geom::predicates::orient_value(pa, pb, pc);
        let la = crate::geom::predicates::orient_value(pb, pc, p) / area;
        let lb = crate::geom::predicates::orient_value(pc, pa, p) / area;
        let lc = 1.0 - la - lb;
        let z = la * self.z(vs[0]) + lb * self.z(vs[1]) + lc * self.z(vs[2]);
        (z, e)
    }

    /// After vertex `w` went in: its star's domain bits and faces (all those of the
    /// triangle it fell in, `faces[0]`, or on a split segment `u - v` each side's: left
    /// `faces[0]`, right `faces[1]`), its queue entries, and the segments it encroaches.
    fn after_insert(&mut self, w: u32, split: Option<(u32, u32, bool, bool)>, faces: [u32; 2]) {
        let start = self.vinfo[w as usize];
        let mut g = start;
        // Past `w -> u` (rotating counter-clockwise from `w -> v`) lies the right side.
        let mut side = match split {
            Some((_, v, _, _)) => {
                // Rotate to w -> v first.
                let mut k = 0;
                while self.mesh.dst(g) != v && k < 1 << 20 {
                    g = self.mesh.rot_ccw(g);
                    k += 1;
                }
                true
            }
            None => true,
        };
        let first = g;
        loop {
            let t = tri(g);
            if let Some((u, _, left, right)) = split {
                if self.mesh.dst(g) == u {
                    side = false;
                }
                if (side && left) || (!side && right) {
                    self.kept.set(t);
                } else {
                    self.kept.clear(t);
                }
                self.faces.put(t, faces[usize::from(!side)]);
            } else {
                self.kept.set(t);
                self.faces.put(t, faces[0]);
            }
            if !self.mesh.is_ghost(t) {
                self.touch(t);
                let link = next(g);
                if self.kept.get(t) && self.is_segment(link) {
                    self.check_segment(link);
                }
            }
            g = self.mesh.rot_ccw(g);
            if g == first {
                break;
            }
        }
        // The halves of a split segment, against their new apexes.
        if let Some((u, v, _, _)) = split {
            for x in [u, v] {
                if let Some(h) = crate::constrain::segment::find_edge(self.mesh, self.vinfo, w, x) {
                    self.check_segment(h);
                }
            }
        }
    }

    /// The report, from the final mesh.
    pub(crate) fn report(&self) -> Report {
        // With no point left to add, whatever fails is left for the budget.
        let out_of_budget = self.out_of_budget || self.allowed == 0;
        let mut r = Report {
            added: self.n_added - self.first,
            ..Report::default()
        };
        // cos^2 of the smallest angle seen: the largest.
        let mut worst = f64::NEG_INFINITY;
        let mut worst_tri = [[0.0; 2]; 3];
        let mut flattest = f64::INFINITY;
        for t in 0..self.mesh.triangles {
            if !self.kept.get(t) || self.mesh.is_ghost(t) {
                continue;
            }
            let b = 3 * t;
            let (pa, pb, pc) = (
                self.at(self.mesh.org(b)),
                self.at(self.mesh.org(b + 1)),
                self.at(self.mesh.org(b + 2)),
            );
            let c = smallest_cos2(pa, pb, pc);
            if c > worst {
                worst = c;
                worst_tri = [pa, pb, pc];
            }
            // Below about 1.8 degrees cos^2 rounds too coarsely to rank: the angles
            // themselves.
            if c > 0.999 {
                flattest = flattest.min(min_angle(pa, pb, pc));
            }
            match self.bad(t) {
                None => {}
                Some(Bad::Input) => r.left_input_angle += 1,
                Some(_) if out_of_budget => r.left_budget += 1,
                Some(_) => {
                    r.left_unsplit += 1;
                }
            }
        }
        // The angle itself by atan2 (acos of a cosine near 1 loses half the digits).
        r.min_angle_deg = if flattest.is_finite() {
            flattest.to_degrees()
        } else if worst.is_finite() {
            let [a, b, c] = worst_tri;
            min_angle(a, b, c).to_degrees()
        } else {
            0.0
        };
        r
    }
}

/// The triangles whose circumcircle holds a point, found from the one it lies in without
/// crossing a segment; `whole` unless the fixed stack cut it short.
struct Cavity {
    tris: heapless::Vec<u32, CAVITY>,
    whole: bool,
}

/// Where a walk ended.
enum Walk {
    Found(u32, Loc),
    /// At segment half-edge `h` (its triangle on the walk's side).
    Blocked(u32),
    Lost,
}

/// Is `m` strictly between `a` and `b` (along the larger coordinate difference)?
fn between(a: [f64; 2], b: [f64; 2], m: [f64; 2]) -> bool {
    if m == a || m == b {
        return false;
    }
    let k = usize::from((b[1] - a[1]).abs() > (b[0] - a[0]).abs());
    (a[k] < m[k] && m[k] < b[k]) || (b[k] < m[k] && m[k] < a[k])
}

/// The nearest of the eight neighbouring doubles of `m` (one ulp in x, y or both) that
/// `ok` accepts.
fn nudge(m: [f64; 2], ok: impl Fn([f64; 2]) -> bool) -> Option<[f64; 2]> {
    let step = |x: f64, d: i32| match d {
        1 => crate::geom::intersect::next_up(x),
        -1 => crate::geom::intersect::next_down(x),
        _ => x,
    };
    for dx in [-1, 0, 1] {
        for dy in [-1, 0, 1] {
            if dx == 0 && dy == 0 {
                continue;
            }
            let c = [step(m[0], dx), step(m[1], dy)];
            if ok(c) {
                return Some(c);
            }
        }
    }
    None
}

/// Can `p` be a vertex: is each coordinate 0 or within the predicates' exact range
/// (as `validate` asks of the input)? Near [`crate::MIN_COORDINATE`] a computed point can
/// fall below it (a fuzzed input at 1e-57 did).
fn representable(p: [f64; 2]) -> bool {
    p.iter().all(|&c| crate::geom::predicates::coordinate_ok(c))
}
