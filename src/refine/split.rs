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
        // A segment on the hull too (a ring or breakline along it) must keep it convex.
        let hull = self.mesh.is_ghost(tri(h)) || self.mesh.is_ghost(tri(self.mesh.twin(h)));
        if hull && !self.keeps_hull_convex(h, m) {
            match nudge(m, |x| self.keeps_hull_convex(h, x) && between(pu, pv, x)) {
                Some(x) => m = x,
                None => {
                    return Ok(false);
                }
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
        let start = legalize::<_, true>(&verts, self.mesh, start, w, 4);
        fix_star(self.mesh, self.vinfo, w, start);
        // The halves take no edge table entries: their segment is `w`'s
        // (`piece_segment`), and nothing after refinement reads their windings (the
        // faces are found before it).
        self.after_insert(w, Some((u, v, left, right)), sides);
        Ok(true)
    }

    /// Does splitting hull edge `h` at `m` keep the hull convex (`m` on or outside the
    /// edge's line, and no reflex turn at its ends)?
    pub(super) fn keeps_hull_convex(&self, h: u32, m: [f64; 2]) -> bool {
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
            return false;
        }
        let (pa, pb) = (self.at(a), self.at(b));
        orient(pa, pb, m) != Orientation::Ccw
            && orient(self.at(before), pa, m) != Orientation::Cw
            && orient(m, pb, self.at(after)) != Orientation::Cw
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
