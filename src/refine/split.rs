//! Splitting an encroached segment ([`Refine::split`]): at its midpoint, or, next to a
//! corner where another segment meets it at an acute angle, on the power-of-two shell
//! around that corner nearest the midpoint, so that segments at a small angle are split on
//! the same circles (Ruppert's and Shewchuk's concentric shells); never where the point
//! would bend the hull, sit next to an apex, or fold a triangle over.

use super::*;

impl Refine<'_, '_> {
    /// Splits segment `h`; false when it cannot be split (too short in doubles, or the
    /// split point would fold a triangle over).
    pub(super) fn split(&mut self, h: u32) -> Result<bool, Error> {
        if !self.split_segments {
            return Ok(false);
        }
        let (u, v) = (self.mesh.org(h), self.mesh.dst(h));
        let (pu, pv) = (self.at(u), self.at(v));
        let size = self.extent(&[pu, pv]);
        if libm::sqrt(dist2(pu, pv)) <= NEAR_ULPS * size {
            return Ok(false);
        }
        let (f, center) = self.split_fraction(u, v, pu, pv);
        let mut m = [pu[0] + f * (pv[0] - pu[0]), pu[1] + f * (pv[1] - pu[1])];
        let mut f = f;
        // A segment on the hull too (a ring or breakline along it) must keep it convex,
        // strictly where it can (see `hull_point`).
        let hull = self.mesh.is_ghost(tri(h)) || self.mesh.is_ghost(tri(self.mesh.twin(h)));
        if hull && !self.bends_hull(u, v) {
            match self.hull_point(h, pu, pv, f, m) {
                Some(x) if x != m => {
                    // The point moved along the edge: its height is the segment's there.
                    f = fraction_along(pu, pv, x);
                    m = x;
                }
                Some(_) => {}
                None => return Ok(false),
            }
        }
        if !between(pu, pv, m) || self.next_to_apex(h, m) || !representable(m) {
            return Ok(false);
        }
        if !self.fits(h, m) {
            return Ok(false);
        }
        let Some(w) = self.claim()? else {
            return Ok(false);
        };
        let (zu, zv) = (self.z(u), self.z(v));
        let z = zu + f * (zv - zu);
        let segment = self.piece_segment(u, v);
        self.added[self.n_added] = Steiner {
            point: m,
            z,
            segments: [segment, NONE],
        };
        self.shell[self.n_added - self.first] = center;
        self.add_coords(m);
        let zh = self.tin_hint(u);
        self.n_added += 1;
        self.allowed -= 1;
        if let Some(tin) = self.tin.as_mut() {
            tin.hint[self.n_added - 1 - self.first] = zh;
        }
        // The sides' domain bits, by the side of u -> v.
        let left = self.kept.get(tri(h));
        let right = self.kept.get(tri(self.mesh.twin(h)));
        let sides = [self.faces.of(tri(h)), self.faces.of(tri(self.mesh.twin(h)))];
        let start = self.mesh.split_edge(h, w).ok_or(Error::Internal {
            what: "triangle arena full (added points)",
        })?;
        let verts = stage_verts!(self);
        // On the hull only the two real triangles' far edges: the ghosts' would be flipped
        // where `w` bends the hull in by rounding (`bends_hull`), taking a constraint's
        // point off the hull (and with a convex hull they are never flipped).
        let (start, degree) = if hull {
            (self.first_real(start), 2)
        } else {
            (start, 4)
        };
        let start = legalize::<_, true>(&verts, self.mesh, start, w, degree);
        fix_star(self.mesh, self.vinfo, w, start);
        // The halves take no edge table entries: their segment is `w`'s
        // (`piece_segment`), and nothing after refinement reads their windings (the
        // faces are found before it).
        self.after_insert(w, Some((u, v, left, right)), sides);
        Ok(true)
    }

    /// May hull edge `u - v` be split where rounding puts the point, bending the hull in
    /// by an ulp (as any segment is split)? Yes for a ring's piece outside a convex-hull
    /// domain, and for any constraint with hole seeds: the domain's edge is the
    /// constraint, not the hull, whose shape nothing after refinement reads (the walks
    /// stop at segments; a point inserted inside a triangle never reaches a ghost). The
    /// hull of a convex-hull domain (and of a nesting domain along a breakline) must stay
    /// convex: its edges are the output's boundary.
    pub(super) fn bends_hull(&self, u: u32, v: u32) -> bool {
        use crate::options::Domain;
        let s = self.piece_segment(u, v);
        if s == NONE {
            return false;
        }
        match self.domain {
            Domain::ConvexHull => false,
            Domain::HoleSeeds => true,
            _ => (s as usize) < self.input.rings.indices.len(),
        }
    }

    /// The half-edge out of split point `w` (`start`, one of its four) in the first of its
    /// two real triangles counter-clockwise.
    fn first_real(&self, start: u32) -> u32 {
        let mut g = start;
        for _ in 0..4 {
            let prev_g = self.mesh.rot_ccw(self.mesh.rot_ccw(self.mesh.rot_ccw(g)));
            if !self.mesh.is_ghost(tri(g)) && self.mesh.is_ghost(tri(prev_g)) {
                return g;
            }
            g = self.mesh.rot_ccw(g);
        }
        start
    }

    /// The point at which to split hull edge `h` (`pu -> pv`, at fraction `f`: `m`): the
    /// nearest double to `m` that keeps the hull strictly convex at it and at the edge's
    /// ends, or failing that convex ([`Self::hull_turns`]), searched next to `m`
    /// and along the edge ([`along`]). A point exactly on the line of an oblique edge
    /// leaves its halves with no double on their line between their ends, and so no
    /// point to split them at that keeps the hull convex; a point bent out leaves a strip
    /// between the halves' lines and their neighbours' that holds doubles.
    pub(super) fn hull_point(
        &self,
        h: u32,
        pu: [f64; 2],
        pv: [f64; 2],
        f: f64,
        m: [f64; 2],
    ) -> Option<[f64; 2]> {
        let axis = pu[0] == pv[0] || pu[1] == pv[1];
        let strict = |x| self.hull_turns(h, x) == Some(true) && between(pu, pv, x);
        let convex = |x| self.hull_turns(h, x).is_some() && between(pu, pv, x);
        let near = |ok: &dyn Fn([f64; 2]) -> bool| {
            along(pu, pv, f, |x| if ok(x) { Some(x) } else { nudge(x, ok) })
        };
        // Along the axes every double between the ends is on the line.
        if (axis || self.hull_turns(h, m) == Some(true)) && convex(m) {
            return Some(m);
        }
        near(&strict).or_else(|| near(&convex))
    }

    /// How splitting hull edge `h` at `m` turns the hull: `None` with a reflex turn (`m`
    /// inside the edge's line, or at its ends), `Some(true)` when every turn is strictly
    /// convex, `Some(false)` when one is straight.
    pub(super) fn hull_turns(&self, h: u32, m: [f64; 2]) -> Option<bool> {
        // `k`: the hull edge `a -> b` with the mesh on its left.
        let k = if self.mesh.is_ghost(tri(h)) {
            self.mesh.twin(h)
        } else {
            h
        };
        let g = self.mesh.twin(k); // b -> a in the ghost triangle (b, a, ghost)
        let before = self.mesh.dst(next(self.mesh.twin(next(g))));
        let after = self.mesh.org(prev(self.mesh.twin(prev(g))));
        let (a, b) = (self.mesh.org(k), self.mesh.dst(k));
        if [before, after].contains(&GHOST) {
            return None;
        }
        let (pa, pb) = (self.at(a), self.at(b));
        let turns = [
            orient(pb, pa, m),
            orient(self.at(before), pa, m),
            orient(m, pb, self.at(after)),
        ];
        if turns.contains(&Orientation::Cw) {
            return None;
        }
        Some(!turns.contains(&Orientation::Collinear))
    }

    /// Would split point `m` of segment `h` fall next to an apex beside it (within
    /// [`NEXT_TO`] of the segment's length)? Only a point of the input lying on the
    /// segment (that a rounded crossing bent the segment past) is there; a split point on
    /// top of it would start a cascade of splits down to the last bit.
    pub(super) fn next_to_apex(&self, h: u32, m: [f64; 2]) -> bool {
        let l2 = dist2(self.at(self.mesh.org(h)), self.at(self.mesh.dst(h)));
        [h, self.mesh.twin(h)].into_iter().any(|side| {
            let w = self.mesh.apex(side);
            w != GHOST && dist2(self.at(w), m) <= NEXT_TO * NEXT_TO * l2
        })
    }

    /// Can `h` (`u -> v`) be split at `m` with every triangle staying counter-clockwise?
    pub(super) fn fits(&self, h: u32, m: [f64; 2]) -> bool {
        for side in [h, self.mesh.twin(h)] {
            let (a, b, c) = (
                self.mesh.org(side),
                self.mesh.dst(side),
                self.mesh.apex(side),
            );
            if c == GHOST || a == GHOST || b == GHOST {
                continue;
            }
            let (pa, pb, pc) = (self.at(a), self.at(b), self.at(c));
            if orient(pa, m, pc) != Orientation::Ccw || orient(m, pb, pc) != Orientation::Ccw {
                return false;
            }
        }
        true
    }

    /// Where to split `u - v`: the fraction from `u`, and the corner whose circles it
    /// lies on (`NONE` for a midpoint).
    pub(super) fn split_fraction(&self, u: u32, v: u32, pu: [f64; 2], pv: [f64; 2]) -> (f64, u32) {
        let (cu, cv) = (self.corner_of(u, v), self.corner_of(v, u));
        let len = libm::sqrt(dist2(pu, pv));
        let shell = |from_u: bool, center: u32| {
            // The power of two nearest half the length, within [1/3, 2/3] of it.
            let half = 0.5 * len;
            let mut r = libm::exp2(libm::floor(libm::log2(half)));
            if half / r > 4.0 / 3.0 {
                r *= 2.0;
            }
            let f = (r / len).clamp(1.0 / 3.0, 2.0 / 3.0);
            (if from_u { f } else { 1.0 - f }, center)
        };
        match (cu, cv) {
            (Some(a), None) => shell(true, a),
            (None, Some(b)) => shell(false, b),
            // A piece between two points on the same circles stays on them.
            (None, None) => {
                let (su, sv) = (self.shell_of(u), self.shell_of(v));
                if su != NONE && su == sv {
                    let pa = self.at(su);
                    let (du, dv) = (libm::sqrt(dist2(pa, pu)), libm::sqrt(dist2(pa, pv)));
                    if du < dv {
                        return self.shell_between(du, dv, len, su, true);
                    }
                    return self.shell_between(dv, du, len, su, false);
                }
                (0.5, NONE)
            }
            (Some(_), Some(_)) => (0.5, NONE),
        }
    }

    /// On a piece from radius `near` to `far` around a corner: the power of two between
    /// them nearest their middle (a midpoint when there is none within a third).
    pub(super) fn shell_between(
        &self,
        near: f64,
        far: f64,
        len: f64,
        center: u32,
        from_u: bool,
    ) -> (f64, u32) {
        let mid = 0.5 * (near + far);
        let mut r = libm::exp2(libm::floor(libm::log2(mid)));
        if mid / r > 4.0 / 3.0 {
            r *= 2.0;
        }
        let f = (r - near) / len;
        if !(1.0 / 3.0..=2.0 / 3.0).contains(&f) {
            return (0.5, NONE);
        }
        (if from_u { f } else { 1.0 - f }, center)
    }

    /// `Some(v)` when `v` is a corner (not put on a segment by refinement) where another
    /// segment meets `v - other` at an acute angle: the centre of concentric shells.
    pub(super) fn corner_of(&self, v: u32, other: u32) -> Option<u32> {
        if self.refined(v).is_some() {
            return None;
        }
        let (pv, po) = (self.at(v), self.at(other));
        let d = [po[0] - pv[0], po[1] - pv[1]];
        let start = self.vinfo[v as usize];
        let mut g = start;
        loop {
            let w = self.mesh.dst(g);
            if w != other && w != GHOST && self.is_segment(g) {
                let pw = self.at(w);
                if d[0] * (pw[0] - pv[0]) + d[1] * (pw[1] - pv[1]) > 0.0 {
                    return Some(v);
                }
            }
            g = self.mesh.rot_ccw(g);
            if g == start {
                return None;
            }
        }
    }

    pub(super) fn shell_of(&self, v: u32) -> u32 {
        self.refined(v).map_or(NONE, |k| self.shell[k])
    }
}

/// How many positions either side of the split point [`along`] tries.
const ALONG: u32 = 48;

/// The first point that `pick` finds next to the point at fraction `f` of `u -> v`, or
/// next to one of the [`ALONG`] positions either side of it, an ulp of the coordinates
/// apart along the segment (nearest first). Between two hull points bent out by an ulp,
/// the strip that keeps the hull convex is narrower than an ulp: no double next to the
/// midpoint may lie in it, but some a few ulps along it does (the lake district of
/// `islets-bench gen shore` left triangles of 5 degrees beside such pieces, unsplit).
fn along(
    pu: [f64; 2],
    pv: [f64; 2],
    f: f64,
    pick: impl Fn([f64; 2]) -> Option<[f64; 2]>,
) -> Option<[f64; 2]> {
    let len = libm::sqrt(dist2(pu, pv));
    let size = [pu, pv]
        .iter()
        .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
    // An ulp of the larger coordinate, as a fraction of the length.
    let step = (crate::geom::intersect::next_up(size) - size) / len;
    let at = |g: f64| [pu[0] + g * (pv[0] - pu[0]), pu[1] + g * (pv[1] - pu[1])];
    (0..=ALONG).find_map(|k| {
        let d = f64::from(k) * step;
        pick(at(f - d)).or_else(|| (k > 0).then(|| pick(at(f + d))).flatten())
    })
}

/// Where `x` projects onto the segment `pu -> pv`, as a fraction of it (0 at `pu`, 1 at
/// `pv`): the parameter of a split point moved off the one its fraction gave.
fn fraction_along(pu: [f64; 2], pv: [f64; 2], x: [f64; 2]) -> f64 {
    let (dx, dy) = (pv[0] - pu[0], pv[1] - pu[1]);
    let t = ((x[0] - pu[0]) * dx + (x[1] - pu[1]) * dy) / (dx * dx + dy * dy);
    t.clamp(0.0, 1.0)
}
