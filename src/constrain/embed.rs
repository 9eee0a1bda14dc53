//! Phase 3: embed every ring edge, then every breakline edge, as constraints
//! (`constrain::insert`). A ring may not pass a point twice (its vertices and the points
//! it is split at are marked while it is inserted); a crossing or an overlap names both
//! segments, the earlier one found again by [`find_segment`].

use crate::build::delaunay::DUP;
use crate::constrain::polyline::{Cursor, Effective};
use crate::constrain::ring::{ring_ccw, Chain};
use crate::constrain::segment::{self, Hit};
use crate::error::{Error, Polyline, Segment};
use crate::geom::predicates::{orient, Orientation};
use crate::geom::verts::input_verts;
use crate::input::Input;
use crate::output::Observer;
use crate::topo::arenas::Arenas;
use crate::topo::bits::Bits;
use crate::topo::mesh::{tri, Mesh, NONE};
use crate::topo::prefetch;

/// The embedding's state: the mesh and arenas it works in, and what it added so far.
pub(crate) struct Embed<'a, 'w> {
    pub(crate) input: &'a Input<'a>,
    pub(crate) points: &'a [[f64; 2]],
    pub(crate) mesh: &'a mut Mesh<'w>,
    pub(crate) vinfo: &'a mut [u32],
    /// The scratch arena for each segment's cavity chains.
    pub(crate) pairs: &'a mut [[u32; 2]],
    /// Vertex marks: the points of the ring being inserted.
    pub(crate) marks: &'a mut Bits<'w>,
    /// Points found lying on segments (each splits one).
    pub(crate) splits: usize,
    /// Constraint edges made.
    pub(crate) constraint_edges: usize,
}

impl<'a, 'w> Embed<'a, 'w> {
    /// The embedding of `input`'s polylines into the triangulation in `a`.
    pub(crate) fn new(input: &'a Input<'a>, a: &'a mut Arenas<'w>) -> Self {
        Embed {
            input,
            points: input.points,
            mesh: &mut a.mesh,
            vinfo: &mut *a.vinfo,
            pairs: &mut *a.pairs,
            marks: &mut a.marks,
            splits: 0,
            constraint_edges: 0,
        }
    }
}

impl Embed<'_, '_> {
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

    /// Embeds ring `k`: its edges in order, then the closing edge; then clears its marks
    /// and checks that it turns at its extreme vertex (after the edges, so that a
    /// crossing or an overlap is named first).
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
        let mut result = Ok(());
        let mut first: Option<(u32, u32)> = None;
        let mut last: Option<(u32, u32)> = None;
        let mut cursor = Cursor::new(raw, self.vinfo, true);
        let mut counts = (0usize, 0usize);
        while let Some((pos, v)) = cursor.step(raw, self.vinfo) {
            if self.marks.get(v) {
                result = Err(Error::RingSelfTouching {
                    ring: k as u32,
                    point: v,
                });
                break;
            }
            self.marks.set(v);
            self.prefetch_ahead(k, pos as usize);
            if let Some(from) = last {
                result = self.ring_edge(k, from, v, &mut counts);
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
                self.marks.clear(f.1);
                result = self.ring_edge(k, from, f.1, &mut counts);
                self.marks.set(f.1);
            }
        }
        self.splits += counts.0;
        self.constraint_edges += counts.1;
        // Clear the marks of this ring's chain: its vertices, and the points it split at.
        clear_chain(
            self.points,
            self.mesh,
            self.vinfo,
            raw,
            self.marks,
            counts.0 > 0,
        );
        result?;
        ring_ccw(self.points, raw, self.vinfo).ok_or(Error::RingDegenerate { ring: k as u32 })?;
        Ok(())
    }

    /// Hints the CPU to fetch what the edges a few ahead of ring `k`'s vertex at `pos`
    /// will read first (their start vertex's `vinfo` word, and a step later the triangle
    /// it names), reading on into ring `k + 1`: ring vertices are scattered over the
    /// arena, and each edge's first read would be a cache miss. No effect on the result.
    #[inline(always)]
    fn prefetch_ahead(&self, k: usize, pos: usize) {
        /// How many vertices ahead the triangle, and twice that the `vinfo` word.
        const AHEAD: usize = 3;
        let rings = self.input.rings;
        let vertex = |d: usize| {
            let raw = rings.get(k)?;
            match raw.get(pos + d) {
                Some(&v) => Some(v),
                None => rings.get(k + 1)?.get(pos + d - raw.len()).copied(),
            }
        };
        if let Some(v) = vertex(2 * AHEAD) {
            if let Some(info) = self.vinfo.get(v as usize) {
                prefetch::read(info);
            }
        }
        if let Some(&info) = vertex(AHEAD).and_then(|v| self.vinfo.get(v as usize)) {
            self.mesh.prefetch(tri(info & !DUP));
        }
    }

    /// Inserts ring `ring`'s edge from `from = (input position, vertex)` to `to`, refusing
    /// points already marked as on this ring. Adds (splits, constraint edges) to `counts`.
    fn ring_edge(
        &mut self,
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
        let marks = &mut *self.marks;
        let r = segment::insert(
            input_verts!(self.points),
            self.mesh,
            self.vinfo,
            self.pairs,
            from.1,
            to,
            &mut |x| {
                if marks.get(x) {
                    refused = x;
                    false
                } else {
                    marks.set(x);
                    true
                }
            },
        );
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
            Err(hit) => Err(hit_error(
                self.input,
                self.points,
                self.mesh,
                self.vinfo,
                seg,
                hit,
            )),
        }
    }

    /// Embeds every breakline, in input order.
    pub(crate) fn breaklines(&mut self) -> Result<(), Error> {
        let input = self.input;
        for k in 0..input.breaklines.len() {
            let raw = input.breaklines.get(k).unwrap_or(&[]);
            let polyline = Polyline::Breakline(k as u32);
            let mut last: Option<(u32, u32)> = None;
            let mut any = false;
            let mut cursor = Cursor::new(raw, self.vinfo, false);
            while let Some((pos, v)) = cursor.step(raw, self.vinfo) {
                if let Some((lpos, u)) = last {
                    any = true;
                    let seg = Segment {
                        polyline,
                        edge: lpos,
                    };
                    let r = segment::insert(
                        input_verts!(self.points),
                        self.mesh,
                        self.vinfo,
                        self.pairs,
                        u,
                        v,
                        &mut |_| true,
                    );
                    match r {
                        Ok((s, e)) => {
                            self.splits += s as usize;
                            self.constraint_edges += e as usize;
                        }
                        Err(hit) => {
                            return Err(hit_error(
                                input,
                                self.points,
                                self.mesh,
                                self.vinfo,
                                seg,
                                hit,
                            ))
                        }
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
        Ok(())
    }
}

/// Clears the marks of a ring's vertices and, when points split it, of those points.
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
pub(crate) fn hit_error(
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
            return Error::Capacity {
                what: crate::error::Capacity::SegmentCavity { segment: seg },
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
