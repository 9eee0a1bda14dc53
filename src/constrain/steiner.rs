//! Inserting an added point into the constrained mesh: locate it by the visibility walk,
//! split its triangle (or the edge it lies on), and restore the constrained Delaunay
//! property by Lawson flips that never flip a constraint edge (`delaunay::legalize`).
//! The mesh is a constrained Delaunay triangulation before and after.

use crate::build::delaunay::{legalize, locate, Loc};
use crate::constrain::segment::{find_edge, flip_tracked};
use crate::error::Error;
use crate::geom::predicates::in_circle;
use crate::geom::verts::Verts;
use crate::topo::mesh::{Mesh, GHOST};

/// Where an added point went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Placed {
    /// Into a triangle, or onto an edge that is not a constraint.
    New,
    /// Onto constraint edge `a - b`, which it split into two constraint edges.
    OnConstraint(u32, u32),
    /// Exactly onto existing vertex `w`: nothing was inserted.
    Existing(u32),
}

/// Inserts vertex `v` at `points.at(v)`, walking from the triangle of `hint`. Keeps
/// `vinfo` pointing at a half-edge out of every vertex whose star changed.
pub(crate) fn insert<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    v: u32,
    hint: u32,
) -> Result<Placed, Error> {
    let cap = || Error::Internal {
        what: "triangle arena full (added points)",
    };
    let p = points.at(v);
    let mut step = 0;
    let (e, loc) = locate(points, mesh, hint, p, &mut step);
    let (h, degree, placed) = match loc {
        Loc::Vertex => return Ok(Placed::Existing(mesh.org(e))),
        Loc::Inside => (mesh.split_triangle(e, v).ok_or_else(cap)?, 3, Placed::New),
        Loc::OnEdge => {
            let (a, b) = (mesh.org(e), mesh.dst(e));
            let placed = if mesh.is_constraint(e) {
                Placed::OnConstraint(a, b)
            } else {
                Placed::New
            };
            (mesh.split_edge(e, v).ok_or_else(cap)?, 4, placed)
        }
    };
    let start = legalize::<_, true>(points, mesh, h, v, degree);
    fix_star(mesh, vinfo, v, start);
    Ok(placed)
}

/// Points `vinfo` of every vertex of `v`'s star at its edge to `v`, and `v`'s at `start`
/// (flips and splits move half-edges between slots only inside the new star).
pub(crate) fn fix_star(mesh: &Mesh, vinfo: &mut [u32], v: u32, start: u32) {
    vinfo[v as usize] = start;
    let mut g = start;
    loop {
        let w = mesh.dst(g);
        if w != GHOST {
            vinfo[w as usize] = mesh.twin(g);
        }
        g = mesh.rot_ccw(g);
        if g == start {
            break;
        }
    }
}

/// Restores the constrained Delaunay property around edge `e` (just unflagged: it was
/// forced in as a constraint and may not be locally Delaunay): Lawson flips from it,
/// never of a constraint edge, keeping `vinfo` valid. Edges to check wait on a small
/// fixed stack; if it ever overflows, passes over the whole mesh finish the job (until
/// one flips nothing).
pub(crate) fn legalize_edge<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    e: u32,
) {
    let mut stack: heapless::Vec<(u32, u32), 64> = heapless::Vec::new();
    let mut overflow = false;
    let _ = stack.push((mesh.org(e), mesh.dst(e)));
    loop {
        while let Some((u, v)) = stack.pop() {
            if let Some(h) = find_edge(mesh, vinfo, u, v) {
                if let Some([c, d]) = flip_if_illegal(points, mesh, vinfo, h) {
                    for pair in [(u, c), (c, v), (v, d), (d, u)] {
                        overflow |= stack.push(pair).is_err();
                    }
                }
            }
        }
        if !overflow {
            return;
        }
        overflow = false;
        for h in 0..3 * mesh.triangles {
            if let Some([c, d]) = flip_if_illegal(points, mesh, vinfo, h) {
                let _ = (c, d);
                overflow = true;
            }
        }
    }
}

/// Flips `h` when it is not a constraint and not locally Delaunay (then its quadrilateral
/// is strictly convex); returns the two apexes, the ends of the new edge.
fn flip_if_illegal<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    h: u32,
) -> Option<[u32; 2]> {
    if mesh.is_constraint(h) {
        return None;
    }
    let (u, v) = (mesh.org(h), mesh.dst(h));
    let (c, d) = (mesh.apex(h), mesh.apex(mesh.twin(h)));
    if [u, v, c, d].contains(&GHOST) {
        return None;
    }
    if !in_circle(points.at(u), points.at(v), points.at(c), points.at(d)) {
        return None;
    }
    flip_tracked(mesh, vinfo, h);
    Some([c, d])
}
