//! Phase 6: the islet search of the paper. Seed from both sides of every ring edge (every
//! piece of every segment) whose side is to be removed (or, in keep mode, from every
//! side), pop a triangle, record it, push its neighbours across non-ring edges. The stack
//! is a fixed `heapless::Vec`; when it is full the neighbour goes into a spill set (one bit
//! per triangle, beside the marks) and, once the stack drains, a scan of the spill set
//! refills it, so the result does not depend on the capacity and a face of any size costs
//! time in proportion to its triangles (plus a few scans of `2n` bits).
//!
//! Regions: a face (a set of triangles connected across non-ring edges) just inside ring
//! `k` has depth `d(k) + o`, where `d(k)` counts the rings containing `k` and `o` is 0 for
//! [`Domain::Nesting`] and 1 for [`Domain::ConvexHull`]; just outside `k` it has one less.
//! Depth < 0 is outside (always removed), even depth is land (region 0), odd depth is an
//! islet (region `r + 1` for its innermost ring `r`).
//!
//! [`Domain::Nesting`]: crate::Domain::Nesting
//! [`Domain::ConvexHull`]: crate::Domain::ConvexHull

use crate::build::delaunay;
use crate::classify::ctx::Ctx;
use crate::classify::emit::{check_room, emit_vertices, fill_face, write_land, Found, Sink};
use crate::classify::emit::{Face, LAND};
#[cfg(feature = "refine")]
use crate::classify::faces::Faces;
use crate::classify::rings::{Pieces, SPLIT};
use crate::error::Error;
use crate::geom::verts::Verts;
use crate::options::Options;
use crate::output::{Observer, Phase};
#[cfg(feature = "refine")]
use crate::topo::arenas::Arenas;
use crate::topo::bits::Bits;
use crate::topo::flood::{flood, flood_unordered, for_each_hull_edge, mark_ghosts};
use crate::topo::mesh::{tri, Mesh};

/// What phase 5 found: each ring's depth and parent, and whether the hull is the domain.
pub(crate) struct Depths<'a> {
    pub(crate) depth: &'a [u32],
    pub(crate) parent: &'a [u32],
    pub(crate) hull_is_domain: bool,
}

/// Phase 6 for the ring domains.
pub(crate) fn search(
    ctx: &mut Ctx,
    spill: &mut Bits,
    rings: Depths,
    options: &Options,
    out: &mut Sink,
    observer: &dyn Observer,
) -> Result<Found, Error> {
    let Depths {
        depth,
        parent,
        hull_is_domain,
    } = rings;
    let keep = options.keep_islets;
    let stack = options.search_stack.get();
    let o: i64 = i64::from(hull_is_domain);
    let face_of = |ring: u32, inner: bool| -> Face {
        let d = depth[ring as usize] as i64 + o - i64::from(!inner);
        let region = if d % 2 == 1 {
            if inner {
                ring + 1
            } else {
                parent[ring as usize].wrapping_add(1)
            }
        } else {
            0
        };
        Face { depth: d, region }
    };
    let exterior = Face {
        depth: o - 1,
        region: 0,
    };
    let stop = |m: &Mesh, e: u32| m.is_ring(e);
    let mut removed = 0usize;
    let mut islets = 0usize;
    let Ctx {
        points,
        mesh,
        marks,
        table,
        workers,
        ..
    } = ctx;
    let seeds = Seeds {
        points,
        table,
        face_of: &face_of,
        exterior,
    };
    marks.clear_all();
    let ghosts = mark_ghosts(mesh, marks);
    // Pass 1: the removed faces.
    seeds.for_each(mesh, |seed, face| {
        if face.removed(keep) {
            let c = flood_unordered(stack, mesh, marks, spill, seed, stop);
            removed += c;
            if face.depth >= 0 {
                islets += c;
            }
        }
    });
    let kept = mesh.triangles as usize - ghosts - removed;
    check_room(out, kept)?;
    observer.phase(Phase::Output);
    let mut written = 0usize;
    // Pass 2, only where a kept face is not plain land (islands, kept islets): flooded, to
    // give each triangle its face's region and depth. Land, usually most of the mesh, is
    // then every unmarked triangle: one pass in arena order, no flood.
    if keep || out.wants_faces() {
        let arrays = out.arrays()?;
        seeds.for_each(mesh, |seed, face| {
            if !face.removed(keep) && face != LAND {
                let first = written;
                let c = flood(stack, mesh, marks, spill, seed, stop, |m, t| {
                    emit_vertices(m, arrays, written, t);
                    written += 1;
                });
                fill_face(arrays, first..written, face);
                if face.depth % 2 == 1 {
                    islets += c;
                }
            }
        });
    }
    written = write_land(mesh, marks, out, written, *workers)?;
    if written != kept {
        return Err(Error::Internal {
            what: "face count mismatch",
        });
    }
    Ok(Found {
        removed,
        islets,
        written,
    })
}

/// Where the islet search starts: both sides of every ring edge, then the exterior.
struct Seeds<'a> {
    points: &'a [[f64; 2]],
    table: &'a [[u32; 2]],
    face_of: &'a dyn Fn(u32, bool) -> Face,
    exterior: Face,
}

impl Seeds<'_> {
    /// Calls `f(seed triangle, face)` for both sides of every piece of every ring segment
    /// (a face may touch its rings only at pieces between split points), then for every
    /// real triangle on the hull behind a non-ring edge (the exterior face).
    fn for_each(&self, mesh: &Mesh, mut f: impl FnMut(u32, Face)) {
        for entry in self.table {
            let ring = entry[1] & !SPLIT;
            let (inside, outside) = ((self.face_of)(ring, true), (self.face_of)(ring, false));
            let pieces = Pieces::after(self.points, mesh, self.table, *entry);
            for h in core::iter::once(entry[0]).chain(pieces) {
                f(tri(h), inside);
                f(tri(mesh.twin(h)), outside);
            }
        }
        for_each_hull_edge(mesh, |e| {
            if !mesh.is_ring(e) {
                f(tri(mesh.twin(e)), self.exterior);
            }
        });
    }
}

/// Phase 6 for [`Domain::HoleSeeds`](crate::Domain::HoleSeeds).
pub(crate) fn hole_seeds<P: Verts + ?Sized>(
    points: &P,
    ctx: &mut Ctx,
    spill: &mut Bits,
    options: &Options,
    any_constraint: bool,
    out: &mut Sink,
    observer: &dyn Observer,
) -> Result<Found, Error> {
    let keep = options.keep_islets;
    let stack = options.search_stack.get();
    let input = ctx.input;
    let Ctx {
        mesh,
        marks,
        workers,
        ..
    } = ctx;
    marks.clear_all();
    let ghosts = mark_ghosts(mesh, marks);
    let stop = |m: &Mesh, e: u32| m.is_constraint(e);
    let mut removed = 0;
    if any_constraint {
        for_each_hull_edge(mesh, |e| {
            if !mesh.is_constraint(e) {
                removed += flood_unordered(stack, mesh, marks, spill, tri(mesh.twin(e)), stop);
            }
        });
    }
    // Locate the seeds (a seed outside the hull lies in no triangle and is ignored).
    let start = (0..mesh.triangles)
        .find(|&t| !mesh.is_ghost(t))
        .unwrap_or(0)
        * 3;
    let mut islets = 0;
    // Without a constraint nothing stops a seed: nothing is removed (docs/topology.md).
    let seeds = if any_constraint {
        input.hole_seeds
    } else {
        &[]
    };
    // Each walk starts where the last one ended (seeds given in order are near each
    // other more often than not).
    let mut start = start;
    if !keep {
        for s in seeds {
            let e = delaunay::locate_point(points, mesh, start, *s);
            if !mesh.is_ghost(tri(e)) {
                start = e;
            }
            let c = flood_unordered(stack, mesh, marks, spill, tri(e), stop);
            removed += c;
            islets += c;
        }
    }
    let kept = mesh.triangles as usize - ghosts - removed;
    check_room(out, kept)?;
    observer.phase(Phase::Output);
    let mut written = 0;
    if keep {
        let out = out.arrays()?;
        for (k, s) in seeds.iter().enumerate() {
            let e = delaunay::locate_point(points, mesh, start, *s);
            if !mesh.is_ghost(tri(e)) {
                start = e;
            }
            let face = Face {
                depth: 1,
                region: k as u32 + 1,
            };
            let first = written;
            islets += flood(stack, mesh, marks, spill, tri(e), stop, |m, t| {
                emit_vertices(m, out, written, t);
                written += 1;
            });
            fill_face(out, first..written, face);
        }
    }
    written = write_land(mesh, marks, out, written, *workers)?;
    Ok(Found {
        removed,
        islets,
        written,
    })
}

/// [`hole_seeds`]'s classification recorded as faces, for refinement (see
/// [`Faces`](crate::classify::faces::Faces)): the exterior (removed), each seed's face (an islet,
/// removed, or kept as region `k + 1` at depth 1), and the land (the rest). Sets `kept`
/// (`a.kept`) to the triangles of the output.
#[cfg(feature = "refine")]
pub(crate) fn hole_seed_faces<P: Verts + ?Sized>(
    points: &P,
    a: &mut Arenas,
    faces: &mut Faces,
    seeds: &[[f64; 2]],
    options: &Options,
    any_constraint: bool,
) {
    let (mesh, marks, spill, kept) = (&a.mesh, &mut a.marks, &mut a.spill, &mut a.kept);
    let stack = options.search_stack.get();
    marks.clear_all();
    mark_ghosts(mesh, marks);
    let stop = |m: &Mesh, e: u32| m.is_constraint(e);
    let exterior = faces.open();
    faces.record(
        exterior,
        Face {
            depth: -1,
            region: 0,
        },
        false,
        false,
    );
    if any_constraint {
        for_each_hull_edge(mesh, |e| {
            if !mesh.is_constraint(e) {
                flood(
                    stack,
                    mesh,
                    marks,
                    spill,
                    tri(mesh.twin(e)),
                    stop,
                    |_, t| faces.put(t, exterior),
                );
            }
        });
    }
    let start = (0..mesh.triangles)
        .find(|&t| !mesh.is_ghost(t))
        .unwrap_or(0)
        * 3;
    let keep = options.keep_islets;
    let seeds = if any_constraint { seeds } else { &[] };
    let mut from = start;
    for (k, s) in seeds.iter().enumerate() {
        let e = delaunay::locate_point(points, mesh, from, *s);
        if !mesh.is_ghost(tri(e)) {
            from = e;
        }
        let f = faces.open();
        let face = Face {
            depth: 1,
            region: k as u32 + 1,
        };
        faces.record(f, face, keep, true);
        flood(stack, mesh, marks, spill, tri(e), stop, |_, t| {
            faces.put(t, f)
        });
    }
    let land = faces.open();
    faces.record(land, LAND, true, false);
    kept.clear_all();
    for t in 0..mesh.triangles {
        if !marks.get(t) {
            faces.put(t, land);
        }
        if !mesh.is_ghost(t) && faces.is_kept(faces.of(t)) {
            kept.set(t);
        }
    }
}
