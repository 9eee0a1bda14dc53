//! Inserting a refinement point by its cavity (Bowyer and Watson): refinement has already
//! found the triangles whose circumcircle holds the point, walking from the one it lies in
//! without crossing a segment (`Refine::encroached_by`, which needs them to see which
//! segments the point would encroach). Those triangles are replaced by the point's star,
//! with no predicate evaluated twice, where Lawson flips (`steiner::insert`) would test
//! every edge again.
//!
//! The star is made only where it is exactly what the flips make: a cavity whose boundary
//! is one loop of `k + 2` distinct vertices for its `k` triangles (a disk with every vertex
//! on its rim), with no constraint inside it and the point strictly to the left of every
//! boundary edge. Anything else (a cavity reaching around the end of a segment, one cut
//! short by the fixed stack) returns `None` with the mesh unchanged, and the caller
//! inserts by flips.

use crate::geom::predicates::{orient, Orientation};
use crate::geom::verts::Verts;
use crate::topo::mesh::{next, tri, Mesh};

/// The most triangles a cavity may have (refinement's fixed stack).
pub(crate) const CAVITY: usize = 128;

/// Inserts vertex `v` at `points.at(v)` in place of the triangles `cavity` (`member`
/// tells a triangle slot in it), keeping `vinfo` pointing at a half-edge out of every
/// vertex whose star changed. Returns a half-edge out of `v`, or `None` (nothing changed)
/// when the star would not be the flips' triangulation (see the module docs) or there are
/// not two free triangle slots.
pub(crate) fn insert<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    v: u32,
    cavity: &[u32],
    member: impl Fn(u32) -> bool,
) -> Option<u32> {
    let mut ring: heapless::Vec<(u32, u32), { CAVITY + 2 }> = heapless::Vec::new();
    if !boundary(points, mesh, v, cavity, &member, &mut ring) {
        return None;
    }
    let h = mesh.star(v, cavity, &ring)?;
    vinfo[v as usize] = h;
    // From `v -> ring[i].0` the triangle's next half-edge is its boundary edge, out of
    // ring[i].0; rotating counter-clockwise around `v` reaches triangle i + 1.
    let mut g = h;
    for _ in 0..ring.len() {
        let e = next(g);
        vinfo[mesh.org(e) as usize] = e;
        g = mesh.rot_ccw(g);
    }
    Some(h)
}

/// Puts the cavity's boundary half-edges in `ring`, counter-clockwise around `v` as
/// (origin, twin word); false if the cavity is not one the star may replace (see the
/// module docs).
fn boundary<P: Verts + ?Sized>(
    points: &P,
    mesh: &Mesh,
    v: u32,
    cavity: &[u32],
    member: &impl Fn(u32) -> bool,
    ring: &mut heapless::Vec<(u32, u32), { CAVITY + 2 }>,
) -> bool {
    let p = points.at(v);
    let outside = |e: u32| !member(tri(mesh.twin(e)));
    let mut first = None;
    for &t in cavity {
        for e in 3 * t..3 * t + 3 {
            let out = outside(e);
            if mesh.is_constraint(e) && !out {
                return false; // a constraint inside the cavity
            }
            if out && first.is_none() {
                first = Some(e);
            }
        }
    }
    let Some(first) = first else {
        return false;
    };
    let mut b = first;
    loop {
        let (u, w) = (mesh.org(b), mesh.dst(b));
        if orient(points.at(u), points.at(w), p) != Orientation::Ccw
            || ring.iter().any(|&(x, _)| x == u)
            || ring.push((u, mesh.word(b))).is_err()
        {
            return false;
        }
        // The next boundary edge out of `w`: clockwise around `w` inside the cavity.
        let mut e = next(b);
        let mut turns = 0;
        while !outside(e) {
            e = next(mesh.twin(e));
            turns += 1;
            if turns > cavity.len() {
                return false;
            }
        }
        b = e;
        if b == first {
            break;
        }
    }
    ring.len() == cavity.len() + 2
}
