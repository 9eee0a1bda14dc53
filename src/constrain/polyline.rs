//! Reading a polyline from the input: its effective vertices, with duplicate points mapped
//! to their representative (the first equal point) and repeats dropped. Used by every
//! phase after the triangulation; holds no borrow of the mesh.

use crate::build::delaunay::DUP;
use crate::topo::mesh::NONE;

/// Point index → the vertex that represents it (itself, or the first equal point).
#[inline(always)]
pub(crate) fn rep(vinfo: &[u32], v: u32) -> u32 {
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
pub(crate) struct Cursor {
    pos: usize,
    end: usize,
    last: u32,
}

impl Cursor {
    pub(crate) fn new(raw: &[u32], vinfo: &[u32], ring: bool) -> Self {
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

    pub(crate) fn step(&mut self, raw: &[u32], vinfo: &[u32]) -> Option<(u32, u32)> {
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
pub(crate) struct Effective<'a> {
    raw: &'a [u32],
    vinfo: &'a [u32],
    cursor: Cursor,
}

impl<'a> Effective<'a> {
    pub(crate) fn new(raw: &'a [u32], vinfo: &'a [u32], ring: bool) -> Self {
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

/// The end vertices of input segment `id` (by global number, [`crate::Steiner::segments`]),
/// through the duplicate mapping: its first vertex and the next distinct one along its
/// polyline.
#[cfg_attr(not(feature = "resolve"), allow(dead_code))]
pub(crate) fn segment_ends(
    input: &crate::input::Input,
    vinfo: &[u32],
    id: u32,
) -> Option<[u32; 2]> {
    let seg = input.segment(id)?;
    let (raw, ring) = match seg.polyline {
        crate::error::Polyline::Ring(k) => (input.rings.get(k as usize)?, true),
        crate::error::Polyline::Breakline(k) => (input.breaklines.get(k as usize)?, false),
    };
    let i = seg.edge as usize;
    let a = rep(vinfo, *raw.get(i)?);
    let len = raw.len();
    let steps = if ring { len } else { len - i };
    let b = (1..steps)
        .map(|k| rep(vinfo, raw[(i + k) % len]))
        .find(|&v| v != a)?;
    Some([a, b])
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
        assert_eq!(crate::build::validate::raw_distinct(&raw, true), 5);
    }
}
