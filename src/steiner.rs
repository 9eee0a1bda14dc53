//! Inserting an added point into the constrained mesh: locate it by the visibility walk,
//! split its triangle (or the edge it lies on), and restore the constrained Delaunay
//! property by Lawson flips that never flip a constraint edge (`delaunay::legalize`).
//! The mesh is a constrained Delaunay triangulation before and after.

use crate::delaunay::{legalize, locate, Loc};
use crate::mesh::{Mesh, GHOST};
use crate::verts::Verts;
use crate::Error;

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
    let cap = || Error::CapacityExceeded {
        what: "triangle arena (added points)",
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
    let start = legalize(points, mesh, h, v, degree);
    // Flips and splits move half-edges between slots only inside the new star: point every
    // vertex of it at its edge to `v`.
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
    Ok(placed)
}
