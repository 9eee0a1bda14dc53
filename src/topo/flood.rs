//! The flood over a face: the triangles reachable from a seed without crossing a
//! stopping edge, on a fixed stack of [`DEFAULT_STACK`] entries (of which the run's
//! `search_stack` are used) with a spill set beside it, so that a face of any size costs
//! time in proportion to its triangles.

use crate::options::DEFAULT_STACK;
use crate::topo::bits::Bits;
use crate::topo::mesh::{next, tri, Mesh, GHOST};

/// Floods the face of triangle `seed` across edges for which `stop` is false, calling
/// `visit` on each triangle once. Returns the number of triangles visited.
///
/// Depth first: `visit` sees the triangles in the order the output keeps. A triangle is
/// marked when it is pushed, and its half-edges are prefetched then (the walk reads them
/// when it pops it). When the stack is full, a neighbour is marked and put in `spill`
/// instead; once the stack drains, a scan of `spill` (from where the last one stopped,
/// wrapping around) moves spilled triangles back onto the stack. Every triangle is
/// spilled at most once, and `spill` is empty again on return.
pub(crate) fn flood(
    stack: usize,
    mesh: &Mesh,
    marks: &mut Bits,
    spill: &mut Bits,
    seed: u32,
    stop: impl Fn(&Mesh, u32) -> bool,
    visit: impl FnMut(&Mesh, u32),
) -> usize {
    flood_in::<false>(stack, mesh, marks, spill, seed, stop, visit)
}

/// As [`flood`] without a visit, for the floods whose result is only the marks and the
/// count (the removed faces): breadth first, so that a triangle waits in the queue behind
/// the others while its prefetched half-edges arrive, instead of being popped right after
/// it was pushed.
pub(crate) fn flood_unordered(
    stack: usize,
    mesh: &Mesh,
    marks: &mut Bits,
    spill: &mut Bits,
    seed: u32,
    stop: impl Fn(&Mesh, u32) -> bool,
) -> usize {
    flood_in::<true>(stack, mesh, marks, spill, seed, stop, |_, _| {})
}

/// [`flood`] (`FIFO` false: a stack) or [`flood_unordered`] (`FIFO` true: a queue).
fn flood_in<const FIFO: bool>(
    limit: usize,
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
    let mut stack: heapless::Deque<u32, DEFAULT_STACK> = heapless::Deque::new();
    // `search_stack` entries of it are used: a full stack spills.
    let limit = limit.min(DEFAULT_STACK);
    marks.set(seed);
    let _ = stack.push_back(seed);
    let mut spilled = 0usize;
    let mut cursor = 0usize;
    let mut count = 0;
    loop {
        while let Some(t) = if FIFO {
            stack.pop_front()
        } else {
            stack.pop_back()
        } {
            visit(mesh, t);
            count += 1;
            for e in 3 * t..3 * t + 3 {
                if stop(mesh, e) {
                    continue;
                }
                let u = tri(mesh.twin(e));
                if !marks.insert(u) {
                    continue;
                }
                mesh.prefetch(u);
                if stack.len() >= limit || stack.push_back(u).is_err() {
                    spill.set(u);
                    spilled += 1;
                }
            }
        }
        if spilled == 0 {
            return count;
        }
        spilled -= spill.take_into(&mut cursor, |i| {
            stack.len() < limit && stack.push_back(i).is_ok()
        });
    }
}

/// Calls `f` with the hull half-edge (both ends real, in the ghost triangle) of every
/// ghost triangle, walking around the vertex at infinity: `O(hull)`, not `O(mesh)`.
/// Returns the number of ghost triangles.
pub(crate) fn for_each_hull_edge(mesh: &Mesh, mut f: impl FnMut(u32)) -> usize {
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
pub(crate) fn mark_ghosts(mesh: &Mesh, marks: &mut Bits) -> usize {
    for_each_hull_edge(mesh, |e| marks.set(tri(e)))
}
