//! Phase 5: nesting without touching the whole mesh. For each ring `k`, walk from the face
//! just outside `k` at its lexicographically smallest vertex `v` along the ray leaving `v`
//! to the left, tilted infinitesimally upward (symbolic perturbation: it never meets a
//! vertex, and every test is a comparison of coordinates), until it meets a ring edge of
//! some ring `j` or leaves the hull. If the walk ends inside `j`, `j` is `k`'s parent; if
//! outside, `k` is `j`'s sibling; at the hull, `k` is outermost. `j`'s smallest vertex is
//! smaller than `v`, so following these links always ends; they are resolved in one pass
//! by reversing each path of links as it is followed (no stack, no sort). The walk crosses
//! only the triangles between `k` and its nearest ring to the left.

use crate::classify::ctx::Ctx;
use crate::classify::rings::ring_of;
use crate::constrain::ring::extreme;
use crate::constrain::segment;
use crate::error::Error;
use crate::geom::predicates::{orient, Orientation};
use crate::geom::verts::input_verts;
use crate::topo::mesh::{next, prev, tri, NONE};

/// Flag of a `depth` word before it is resolved.
const NOT_DONE: u32 = 1 << 31;

/// Where the leftward walk from a ring ended.
enum Reach {
    /// Left the convex hull.
    Outside,
    /// Met ring `ring`, from its inside (`true`) or outside.
    Ring(u32, bool),
}

/// Flag of a `parent` word in [`nesting`] before it is resolved: the walk met the ring in
/// the low bits from its inside.
const INSIDE: u32 = 1 << 31;

/// The ring words cut into `(depth, parent)`, one word per ring each.
pub(crate) fn ring_words(words: &mut [u32], n_rings: usize) -> (&mut [u32], &mut [u32]) {
    let (depth, rest) = words.split_at_mut(n_rings);
    (depth, &mut rest[..n_rings])
}

/// Computes each ring's depth and parent (see the module docs, phase 5), in the two words
/// per ring it returns them in.
pub(crate) fn nesting(ctx: &Ctx, depth: &mut [u32], parent: &mut [u32]) -> Result<(), Error> {
    let n_rings = depth.len();
    walks(ctx, depth, parent)?;
    // Resolve: a ring met from the inside is the parent, one met from the outside is a
    // sibling. The ring met has a smaller extreme vertex, so following the links always
    // ends; the path down is kept by reversing the links (no stack), then resolved on
    // the way back.
    let resolve = |depth: &[u32], parent: &[u32], link: u32| -> (u32, u32) {
        if link == NONE {
            return (0, NONE);
        }
        let j = (link & !INSIDE) as usize;
        if link & INSIDE != 0 {
            (depth[j] + 1, j as u32)
        } else {
            (depth[j], parent[j])
        }
    };
    let cycle = Error::Internal {
        what: "ring nesting order",
    };
    for k in 0..n_rings {
        if depth[k] & NOT_DONE == 0 {
            continue;
        }
        let (mut u, mut back) = (k as u32, NONE);
        let mut steps = 0usize;
        loop {
            let link = parent[u as usize];
            if link == NONE {
                break;
            }
            let j = (link & !INSIDE) as usize;
            steps += 1;
            if j >= n_rings || steps > n_rings {
                return Err(cycle);
            }
            if depth[j] & NOT_DONE == 0 {
                break;
            }
            parent[u as usize] = back | (link & INSIDE);
            (back, u) = (u, j as u32);
        }
        let mut link = parent[u as usize];
        loop {
            let (d, p) = resolve(depth, parent, link);
            if d & NOT_DONE != 0 {
                return Err(cycle);
            }
            depth[u as usize] = d;
            parent[u as usize] = p;
            if back == NONE {
                break;
            }
            let reversed = parent[back as usize];
            link = u | (reversed & INSIDE);
            (u, back) = (back, reversed & !INSIDE);
        }
    }
    Ok(())
}

/// Below this many rings a second thread for the walks costs more than it saves.
#[cfg(feature = "parallel")]
const PARALLEL_RINGS: usize = 256;

/// The walks of every ring, on up to `ctx.workers`
/// threads (feature `parallel`): `parent[k]` is the ring met (with [`INSIDE`]) or
/// [`NONE`] for the hull, `depth[k]` is [`NOT_DONE`]. The walks only read the mesh, and
/// each ring's words are its own, so the rings are cut into runs, one a thread; the first
/// error in ring order is the one returned, as on one thread.
fn walks(ctx: &Ctx, depth: &mut [u32], parent: &mut [u32]) -> Result<(), Error> {
    #[cfg(feature = "parallel")]
    if ctx.workers > 1 && depth.len() >= PARALLEL_RINGS {
        let run = depth.len().div_ceil(ctx.workers);
        let jobs: std::vec::Vec<_> = depth
            .chunks_mut(run)
            .zip(parent.chunks_mut(run))
            .enumerate()
            .map(|(i, (d, p))| (i * run, d, p))
            .collect();
        let results =
            crate::topo::threads::run_each(jobs, |(at, d, p)| walks_in_order(ctx, at, d, p))
                .ok_or(Error::Internal {
                    what: "a thread of the nesting walks failed",
                })?;
        return results.into_iter().collect();
    }
    walks_in_order(ctx, 0, depth, parent)
}

/// [`walks`] on the calling thread.
fn walks_in_order(
    ctx: &Ctx,
    first: usize,
    depth: &mut [u32],
    parent: &mut [u32],
) -> Result<(), Error> {
    let points = ctx.points;
    let n_rings = ctx.input.rings.len();
    for (i, (d, p)) in depth.iter_mut().zip(parent.iter_mut()).enumerate() {
        let k = first + i;
        let raw = ctx.input.rings.get(k).unwrap_or(&[]);
        let (v, a, b) =
            extreme(points, raw, ctx.vinfo).ok_or(Error::RingDegenerate { ring: k as u32 })?;
        // The counter-clockwise-most of the two neighbours.
        let w = if orient(points[v as usize], points[a as usize], points[b as usize])
            == Orientation::Ccw
        {
            b
        } else {
            a
        };
        let verts = input_verts!(points);
        let h0 = segment::along(verts, ctx.mesh, ctx.vinfo, v, w).ok_or(Error::Internal {
            what: "ring chain lost",
        })?;
        *p = match walk_left(ctx, v, h0) {
            Reach::Outside => NONE,
            Reach::Ring(NONE, _) => {
                return Err(Error::Internal {
                    what: "ring nesting: ring edge missing from the table",
                })
            }
            Reach::Ring(j, _) if j as usize >= n_rings || j as usize == k => {
                return Err(Error::Internal {
                    what: "ring nesting order",
                })
            }
            Reach::Ring(j, inside) => j | if inside { INSIDE } else { 0 },
        };
        *d = NOT_DONE;
    }
    Ok(())
}

/// The walk of phase 5 from ring vertex `v`, starting on the left of `h0` (the ring's
/// counter-clockwise-most edge at `v`, whose left side is outside the ring).
fn walk_left(ctx: &Ctx, v: u32, h0: u32) -> Reach {
    let mesh = &ctx.mesh;
    let pv = ctx.points[v as usize];
    // Above the ray y = v.y + eps * (v.x - x), for infinitesimal eps > 0.
    let above = |q: u32| {
        let p = ctx.points[q as usize];
        p[1] > pv[1] || (p[1] == pv[1] && p[0] > pv[0])
    };
    let hit = |h: u32| Reach::Ring(ring_of(ctx, h), mesh.is_inner(h));
    // Rotate around v through the triangles outside the ring.
    let mut h = h0;
    let mut cur;
    let mut guard = 0u32;
    loop {
        if mesh.is_ghost(tri(h)) {
            return Reach::Outside;
        }
        let x = mesh.dst(h);
        let y = mesh.apex(h);
        if above(x) && !above(y) {
            cur = next(h);
            break;
        }
        let back = prev(h); // y -> v
        if mesh.is_ring(back) {
            return hit(back);
        }
        h = mesh.rot_ccw(h);
        guard += 1;
        if h == h0 || guard > 1 << 30 {
            return Reach::Outside;
        }
    }
    // Straight walk: `cur` runs from a vertex above the ray to one below it.
    loop {
        if mesh.is_ring(cur) {
            return hit(cur);
        }
        let y = mesh.twin(cur);
        if mesh.is_ghost(tri(y)) {
            return Reach::Outside;
        }
        // Both ways on are asked for before the apex's point is read, so that the next
        // triangle arrives while it does (no effect on the result).
        mesh.prefetch(tri(mesh.twin(prev(y))));
        mesh.prefetch(tri(mesh.twin(next(y))));
        let e = mesh.apex(y);
        cur = if above(e) { prev(y) } else { next(y) };
    }
}
