//! Phase 4: the ring table. Trace every ring's chain of mesh edges, set [`INNER`] on the
//! half of each ring edge that faces the ring's interior (orientation from the exact turn
//! at the ring's lexicographically smallest vertex, never from the caller), and record,
//! per ring segment, `(inner half-edge out of the segment's first vertex, ring)` in a
//! table sorted by half-edge: one pair per segment however often points on it split it
//! (see [`ring_of`]). Then check every vertex where rings meet: they may touch there, not
//! cross.

use crate::classify::ctx::Ctx;
use crate::constrain::ring::{ring_ccw, Chain};
use crate::error::Error;
use crate::geom::predicates::{orient, strictly_between, Orientation};
use crate::input::Input;
use crate::topo::mesh::{Mesh, GHOST, INNER, NONE};

/// Flag of a ring table entry's ring word: points on the segment split it into pieces.
pub(crate) const SPLIT: u32 = 1 << 31;

/// Flags the inner half of every ring edge and writes the ring table into `pairs`: per
/// ring segment, the inner half-edge out of the segment's first vertex (in the inner
/// halves' direction) and the ring, flagged [`SPLIT`] when points split the segment.
/// Returns the table, sorted by half-edge.
pub(crate) fn table<'p>(
    input: &Input<'_>,
    points: &[[f64; 2]],
    vinfo: &[u32],
    mesh: &mut Mesh,
    pairs: &'p mut [[u32; 2]],
) -> Result<&'p [[u32; 2]], Error> {
    let mut len = 0usize;
    for k in 0..input.rings.len() {
        let raw = input.rings.get(k).unwrap_or(&[]);
        let ccw = ring_ccw(points, raw, vinfo).ok_or(Error::RingDegenerate { ring: k as u32 })?;
        let mut chain = Chain::new(raw, vinfo);
        while let Some((h, first, last)) = chain.step(points, mesh, vinfo, raw) {
            let inner = if ccw { h } else { mesh.twin(h) };
            mesh.set_flags(inner, INNER);
            if (ccw && first) || (!ccw && last) {
                let Some(slot) = pairs.get_mut(len) else {
                    return Err(Error::Internal {
                        what: "ring table larger than its arena",
                    });
                };
                let split = if first && last { 0 } else { SPLIT };
                *slot = [inner, k as u32 | split];
                len += 1;
            }
        }
    }
    let table = &mut pairs[..len];
    // By half-edge, then ring (two rings may share one), as one u64 comparison.
    crate::build::sort::sort_pairs(table);
    Ok(table)
}

/// Rings may touch at a vertex but not cross there: around every vertex where ring
/// edges of two or more rings meet, the rings' edge pairs must nest like parentheses.
pub(crate) fn check_crossings(ctx: &mut Ctx) -> Result<(), Error> {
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
        for q in Pieces::after(ctx.points, ctx.mesh, ctx.table, *entry) {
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
                return Err(Error::Capacity {
                    what: crate::error::Capacity::RingsAtPoint { point: v },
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
pub(crate) fn ring_of(ctx: &Ctx, h: u32) -> u32 {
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

/// The pieces of a ring table entry's segment after the first (the entry's half-edge), in
/// the inner halves' direction: through the points that split it, up to the next table
/// entry or a turn. None unless the entry is flagged [`SPLIT`].
pub(crate) struct Pieces<'a, 'w> {
    points: &'a [[f64; 2]],
    mesh: &'a Mesh<'w>,
    table: &'a [[u32; 2]],
    at: u32,
    left: u32,
}

impl<'a, 'w> Pieces<'a, 'w> {
    pub(crate) fn after(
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constrain::ring::extreme;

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

    #[test]
    fn the_extreme_vertex_and_its_neighbours_in_every_rotation() {
        // The smallest vertex first, in the middle and last, with a repeated closing point.
        let pts = [
            [3.0, 1.0],
            [1.0, 0.0],
            [0.0, 2.0],
            [0.0, 1.0],
            [2.0, 3.0],
            [4.0, 2.0],
        ];
        let vinfo = [0u32; 6];
        let ring = [0u32, 1, 2, 3, 4, 5];
        for r in 0..6 {
            let raw: [u32; 7] = core::array::from_fn(|i| ring[(i + r) % 6]);
            assert_eq!(
                extreme(&pts, &raw[..6], &vinfo),
                Some((3, 2, 4)),
                "rotation {r}"
            );
            assert_eq!(
                extreme(&pts, &raw, &vinfo),
                Some((3, 2, 4)),
                "rotation {r}, closed"
            );
        }
    }
}
