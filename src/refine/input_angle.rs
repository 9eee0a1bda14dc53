//! Which small angles the input forces, so that refinement leaves those triangles
//! ([`Refine::input_limited`], asked when a triangle leaves the queue): an angle below the
//! bound between two segments, or a shortest edge whose ends lie on two segments from a
//! common corner at one distance from it (on the concentric shells, Shewchuk's rule for
//! small input angles, as in Triangle). The helpers tell which input segments a vertex
//! lies on, through the added points' records and the edge table.

use super::*;

/// Two angles of a triangle within this fraction of each other are tied for the smallest
/// (their rounding, in a nearly flat triangle, can order them either way).
const TIED: f64 = 1e-6;

impl Refine<'_, '_> {
    /// Is the small angle opposite `e` (the shortest edge `p -> q` of its triangle, apex
    /// `r`) forced by the input? Either an angle below the bound lies between two
    /// segments, or `p` and `q` lie on two segments with a common end `a`, at the same
    /// distance from it (within [`SAME_SHELL`]), and the segments meet there at an angle
    /// below the bound: the concentric shells around `a` put them there, and splitting
    /// the triangle would only start the next shell (Shewchuk's rule for small input
    /// angles). Triangle applies the rule at any angle between the segments; at an angle
    /// the input does not force it left a triangle of 29 degrees on the lake district
    /// of `islets-bench gen shore 3000 300 4` that Triangle `pq30` splits.
    pub(super) fn input_limited(&self, e: u32) -> bool {
        // The smallest angle, below the bound, between two segments (or, in a nearly flat
        // triangle, either of the two small angles when they are within rounding of each
        // other). A smaller angle beside a forced one is not forced: Triangle splits it.
        let b = 3 * tri(e);
        for f in b..b + 3 {
            // Each edge a segment edge or a chord of one input segment; both may be
            // chords (a crossing rounded next to two points exactly on its segment leaves
            // two flat triangles, and the second one's edges are all chords).
            if !self.below_at_apex(f)
                || !self.along_segment(next(f))
                || !self.along_segment(prev(f))
            {
                continue;
            }
            let angles = [b, b + 1, b + 2].map(|g| self.apex_angle(g));
            let least = angles[0].min(angles[1]).min(angles[2]);
            if angles[(f - b) as usize] <= least * (1.0 + TIED) + f64::MIN_POSITIVE {
                return true;
            }
        }
        let (p, q) = (self.mesh.org(e), self.mesh.dst(e));
        let ap = self.joins(p);
        if ap.is_empty() {
            return false;
        }
        let aq = self.joins(q);
        let (pp, pq) = (self.at(p), self.at(q));
        let shells = ap.iter().filter(|a| aq.contains(a)).any(|&a| {
            if a == p || a == q {
                return false;
            }
            let pa = self.at(a);
            let (dp, dq) = (dist2(pa, pp), dist2(pa, pq));
            orient(pa, pp, pq) != Orientation::Collinear
                && (dp - dq).abs() <= SAME_SHELL * dp.max(dq)
                && self.below(pp, pq, pa)
        });
        // On one segment, `p` and `q` are at one distance from its ends only because they
        // are close together: no shells of a corner put them there.
        shells && {
            let (sp, sq) = (self.segments_at(p), self.segments_at(q));
            !sp.iter().any(|s| *s != NONE && sq.contains(s))
        }
    }

    /// Does edge `e` lie along a segment: a segment edge, or a chord between two points
    /// of one input segment (a crossing rounded next to a point exactly on the segment
    /// leaves a flat triangle whose other edges are such chords)?
    pub(super) fn along_segment(&self, e: u32) -> bool {
        if self.is_segment(e) {
            return true;
        }
        // Chords need a point that resolving crossings added: without one, every vertex
        // exactly on a segment is on its chain of constraint edges, and an edge between two
        // of them is one of the chain's (any other would overlap it).
        if self.first == 0 {
            return false;
        }
        let (a, b) = (self.mesh.org(e), self.mesh.dst(e));
        // A free point (most of a refined mesh's) is on no segment: it is never put on a
        // constraint, and a segment's chords join points the crossings put on it.
        if self.is_free(a) || self.is_free(b) {
            return false;
        }
        let mut candidates: heapless::Vec<u32, 16> = heapless::Vec::new();
        for v in [a, b] {
            for s in self.segments_at(v) {
                if s != NONE && !candidates.contains(&s) {
                    let _ = candidates.push(s);
                }
            }
        }
        candidates
            .iter()
            .any(|&s| self.lies_on(a, s) && self.lies_on(b, s))
    }

    /// The input segments vertex `v` is on, as far as the mesh tells: an added point's,
    /// and those laid on the constraint edges out of it.
    pub(super) fn segments_at(&self, v: u32) -> heapless::Vec<u32, 8> {
        let mut out = heapless::Vec::new();
        if let Some(k) = (v as usize).checked_sub(self.input.points.len()) {
            for s in self.added[k].segments {
                let _ = out.push(s);
            }
        }
        let start = self.vinfo[v as usize];
        let mut g = start;
        loop {
            let w = self.mesh.dst(g);
            if w != GHOST && self.mesh.is_constraint(g) {
                let s = self.piece_segment(v, w);
                if s != NONE && !out.contains(&s) && out.push(s).is_err() {
                    return out;
                }
            }
            g = self.mesh.rot_ccw(g);
            if g == start {
                return out;
            }
        }
    }

    /// The input segment that constraint edge `u - v` lies along ([`NONE`] for a hull edge
    /// that is no constraint): a refinement split point's at either end (the edge is a
    /// half of the piece it split), else the edge table's entry for the piece (between
    /// input points and crossings).
    pub(super) fn piece_segment(&self, u: u32, v: u32) -> u32 {
        for x in [u, v] {
            if let Some(k) = self.refined(x) {
                let s = self.added[self.first + k].segments[0];
                if s != NONE {
                    return s;
                }
            }
        }
        self.edges
            .find(u, v)
            .map_or(NONE, |slot| self.edges.tag(slot, u).segment)
    }

    /// Is vertex `v` on input segment `s`: an end of it, an added point on it, or exactly
    /// on it?
    pub(super) fn lies_on(&self, v: u32, s: u32) -> bool {
        if let Some(k) = (v as usize).checked_sub(self.input.points.len()) {
            if self.added[k].segments.contains(&s) {
                return true;
            }
        }
        let Some([a, b]) = self.segment_ends(s) else {
            return false;
        };
        if v == a || v == b {
            return true;
        }
        let (pa, pb, pv) = (self.at(a), self.at(b), self.at(v));
        orient(pa, pb, pv) == Orientation::Collinear && between(pa, pb, pv)
    }

    /// The angle at the apex of `f` (opposite it), in radians.
    pub(super) fn apex_angle(&self, f: u32) -> f64 {
        let (p, q, r) = (
            self.at(self.mesh.org(f)),
            self.at(self.mesh.dst(f)),
            self.at(self.mesh.apex(f)),
        );
        let (u, w) = ([p[0] - r[0], p[1] - r[1]], [q[0] - r[0], q[1] - r[1]]);
        libm::atan2((u[0] * w[1] - u[1] * w[0]).abs(), u[0] * w[0] + u[1] * w[1])
    }

    /// Is the angle at the apex of `f` (opposite it) below the bound?
    pub(super) fn below_at_apex(&self, f: u32) -> bool {
        let (p, q, r) = (
            self.at(self.mesh.org(f)),
            self.at(self.mesh.dst(f)),
            self.at(self.mesh.apex(f)),
        );
        self.below(p, q, r)
    }

    /// Is the angle `p r q` (at `r`) below the bound?
    pub(super) fn below(&self, p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> bool {
        let (u, w) = ([p[0] - r[0], p[1] - r[1]], [q[0] - r[0], q[1] - r[1]]);
        let dot = u[0] * w[0] + u[1] * w[1];
        dot > 0.0
            && dot * dot
                > self.criteria.cos2 * (u[0] * u[0] + u[1] * u[1]) * (w[0] * w[0] + w[1] * w[1])
    }

    /// The ends of the segments vertex `v` lies on (for a corner, of the segments out of
    /// it), and the centre of the shells it was put on: where its segments may join
    /// another's.
    pub(super) fn joins(&self, v: u32) -> heapless::Vec<u32, 8> {
        let mut out = heapless::Vec::new();
        let mut add = |x: u32| {
            if x != NONE && !out.contains(&x) {
                let _ = out.push(x);
            }
        };
        if let Some(k) = self.refined(v) {
            add(self.shell[k]);
            let segment = self.added[self.first + k].segments[0];
            if segment == NONE {
                return out;
            }
            if let Some([a, b]) = self.segment_ends(segment) {
                add(a);
                add(b);
            }
            return out;
        }
        let start = self.vinfo[v as usize];
        let mut g = start;
        loop {
            let y = self.mesh.dst(g);
            if y != GHOST && self.is_segment(g) {
                match self.refined(y) {
                    None => add(y),
                    Some(k) => {
                        add(self.shell[k]);
                        if let Some([a, b]) =
                            self.segment_ends(self.added[self.first + k].segments[0])
                        {
                            add(a);
                            add(b);
                        }
                    }
                }
            }
            g = self.mesh.rot_ccw(g);
            if g == start {
                return out;
            }
        }
    }

    /// The end vertices of input segment `id` (see [`Steiner::segments`]).
    pub(super) fn segment_ends(&self, id: u32) -> Option<[u32; 2]> {
        segment_ends(self.input, self.vinfo, id)
    }
}
