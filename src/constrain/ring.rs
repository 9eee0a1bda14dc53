//! A ring in the mesh: its orientation (from the exact turn at its lexicographically
//! smallest effective vertex, never from the caller) and the walk along its mesh edges
//! ([`Chain`]), which the embedding and the ring table share.

use crate::constrain::polyline::{Cursor, Effective};
use crate::constrain::segment;
use crate::geom::predicates::{lex_less, orient, Orientation};
use crate::geom::verts::input_verts;
use crate::topo::mesh::{Mesh, NONE};

/// True when the ring (by its effective vertices) is counter-clockwise, false when
/// clockwise, `None` when its turn at the lexicographically smallest vertex is flat.
pub(crate) fn ring_ccw(points: &[[f64; 2]], raw: &[u32], vinfo: &[u32]) -> Option<bool> {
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
pub(crate) fn extreme(points: &[[f64; 2]], raw: &[u32], vinfo: &[u32]) -> Option<(u32, u32, u32)> {
    // One pass: the best vertex's predecessor is the vertex before it (the last one when
    // the best is the first), its successor the vertex after it (the first one when the
    // best is the last).
    let (mut first, mut last) = (NONE, NONE);
    let (mut best, mut before, mut after) = (NONE, NONE, NONE);
    let mut m = 0usize;
    for (_, v) in Effective::new(raw, vinfo, true) {
        if after == NONE && best != NONE {
            after = v;
        }
        if best == NONE || lex_less(points[v as usize], points[best as usize]) {
            (best, before, after) = (v, last, NONE);
        }
        if first == NONE {
            first = v;
        }
        last = v;
        m += 1;
    }
    if m < 3 {
        return None;
    }
    let before = if before == NONE { last } else { before };
    let after = if after == NONE { first } else { after };
    Some((best, before, after))
}

/// Steps through the mesh half-edges along a ring's edges, in ring order, as
/// `(half-edge, first piece of its segment, last piece of its segment)`: a segment split
/// at points lying on it has several pieces. Holds no borrow, so the caller may flag
/// half-edges between steps.
pub(crate) struct Chain {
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
    pub(crate) fn new(raw: &[u32], vinfo: &[u32]) -> Self {
        Chain {
            cursor: Cursor::new(raw, vinfo, true),
            start: NONE,
            from: NONE,
            to: NONE,
            at: NONE,
            closed: false,
        }
    }

    pub(crate) fn step(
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
        let h = segment::along(input_verts!(points), mesh, vinfo, self.at, self.to)?;
        let first = self.at == self.from;
        self.at = mesh.dst(h);
        Some((h, first, self.at == self.to))
    }
}
