//! Constraint edge insertion by cavity retriangulation (Anglada 1997; Shewchuk and Brown
//! 2015 discuss the same cavities).
//!
//! To insert segment `a -> b`: walk from `a` along the segment, recording the triangles it
//! crosses and the cavity's boundary: the right chain `a, r1, ..., b` and the left chain
//! `b, ..., l1, a`. Each chain is a pseudo-polygon whose constrained Delaunay triangulation
//! is built by the classic recursion: on base edge `x -> y`, the chain vertex `c` whose
//! circle through `x, y` holds no other chain vertex gives triangle `x y c`, and the two
//! sides of `c` recurse. The smaller side is handled first and the larger is pushed, so
//! the explicit stack never exceeds `log2` of the chain length. The crossed triangles are
//! reused for the new ones (`k` crossed edges free `k + 1` triangles and the two chains need
//! exactly `k + 1`), so the arena never grows.
//!
//! A vertex lying exactly on the segment splits it there. Crossing an existing constraint
//! or running along one is reported to the caller, which names the segments.
//!
//! Cost: `O(k^2)` worst case per segment for `k` crossed edges (the chain scans), `O(k)`
//! typically; segments that are already Delaunay edges cost one circulation.
//!
//! Scratch: the chains live in the scratch arena as `[outside twin, freed triangle]`
//! pairs, the right chain from the bottom, the left chain from the top.

use crate::geom::predicates::{in_circle, orient, segments_cross, strictly_between, Orientation};
use crate::geom::verts::Verts;
use crate::topo::mesh::{next, prev, tri, Mesh, CONSTRAINT, GHOST, NONE};

/// Why a segment could not be inserted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hit {
    /// The segment crosses the constraint edge of this half-edge.
    Cross(u32),
    /// The segment runs along the constraint edge of this half-edge.
    Overlap(u32),
    /// The segment's cavity does not fit in the scratch arena, or the mesh is broken.
    Capacity,
    /// The vertex callback refused a vertex (the caller keeps the reason).
    Refused,
    /// Internal: the cavity boundary passes a vertex twice.
    NonSimple,
}

#[inline(always)]
fn pt<P: Verts + ?Sized>(points: &P, v: u32) -> [f64; 2] {
    points.at(v)
}

/// The first step from `a` toward `b` around `a`: either the half-edge leading along the
/// segment (to `b` or to a vertex on it), or the half-edge `a -> c` whose triangle the
/// segment enters.
enum Step {
    Along(u32),
    Enter(u32),
}

fn first_step<P: Verts + ?Sized>(
    points: &P,
    mesh: &Mesh,
    vinfo: &[u32],
    a: u32,
    b: u32,
) -> Option<Step> {
    let start = vinfo[a as usize];
    let (pa, pb) = (pt(points, a), pt(points, b));
    // One turn around `a`. Where `a -> b` is an edge no triangle at `a` has `b` strictly
    // inside its angle and no vertex lies strictly between them, so the edge is the
    // first answer found; testing its end first spares most steps their geometry (ring
    // vertices are close, and many segments are edges already).
    let mut h = start;
    loop {
        let c = mesh.dst(h);
        if c == b {
            return Some(Step::Along(h));
        }
        if c != GHOST {
            let pc = pt(points, c);
            if orient(pa, pb, pc) == Orientation::Collinear && strictly_between(pa, pb, pc) {
                return Some(Step::Along(h));
            }
            let d = mesh.apex(h);
            if d != GHOST
                && orient(pa, pc, pb) == Orientation::Ccw
                && orient(pa, pt(points, d), pb) == Orientation::Cw
            {
                return Some(Step::Enter(h));
            }
        }
        h = mesh.rot_ccw(h);
        if h == start {
            return None;
        }
    }
}

/// The half-edge out of `a` that runs along segment `a -> b` (to `b` or to a vertex lying
/// on it), if the segment is an edge chain of the mesh.
pub fn along<P: Verts + ?Sized>(
    points: &P,
    mesh: &Mesh,
    vinfo: &[u32],
    a: u32,
    b: u32,
) -> Option<u32> {
    match first_step(points, mesh, vinfo, a, b)? {
        Step::Along(h) => Some(h),
        Step::Enter(_) => None,
    }
}

/// Inserts segment `a -> b` (distinct vertices) as a constraint. `on_vertex` is called for
/// every vertex found lying on the segment, before it splits it. Returns the number of
/// splits and the number of constraint edges created.
pub fn insert<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    scratch: &mut [[u32; 2]],
    mut a: u32,
    b: u32,
    on_vertex: &mut dyn FnMut(u32) -> bool,
) -> Result<(u32, u32), Hit> {
    let mut splits = 0;
    let mut edges = 0;
    while a != b {
        let (end, existed) = step(points, mesh, vinfo, scratch, a, b)?;
        if existed {
            return Err(Hit::Overlap(
                along(points, mesh, vinfo, a, end).unwrap_or(NONE),
            ));
        }
        edges += 1;
        if end != b {
            if !on_vertex(end) {
                return Err(Hit::Refused);
            }
            splits += 1;
        }
        a = end;
    }
    Ok((splits, edges))
}

/// Makes the first piece of segment `a -> b` a constraint edge: from `a` to `b`, or to the
/// first vertex lying on the segment, which it returns, with `true` when that edge was a
/// constraint already (nothing changed). A crossed constraint is `Hit::Cross`, and then
/// the mesh is unchanged.
pub fn step<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    scratch: &mut [[u32; 2]],
    a: u32,
    b: u32,
) -> Result<(u32, bool), Hit> {
    match first_step(points, mesh, vinfo, a, b).ok_or(Hit::Capacity)? {
        Step::Along(h) => {
            if mesh.is_constraint(h) {
                return Ok((mesh.dst(h), true));
            }
            mesh.constrain(h);
            Ok((mesh.dst(h), false))
        }
        Step::Enter(h) => Ok((cavity(points, mesh, vinfo, scratch, a, b, h)?, false)),
    }
}

/// Which side of the segment a cavity boundary edge lies on.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Right,
    Left,
}

/// Walks segment `a -> b` from `a`, entering the triangle of `h = a -> c`, up to `b` or
/// to the first vertex lying on the segment, which it returns. Calls `cross` with every
/// crossed half-edge (running from the right of the segment to its left) and `boundary`
/// with every cavity boundary edge: its side, its half-edge inside the cavity, the crossed
/// triangle it belongs to (`NONE` when that triangle was reported already) and whether it
/// touches the end of the walk.
fn walk<P: Verts + ?Sized>(
    points: &P,
    mesh: &Mesh,
    a: u32,
    b: u32,
    h: u32,
    cross: &mut dyn FnMut(u32) -> Result<(), Hit>,
    boundary: &mut dyn FnMut(Side, u32, u32, bool) -> Result<(), Hit>,
) -> Result<u32, Hit> {
    let (pa, pb) = (pt(points, a), pt(points, b));
    boundary(Side::Right, h, tri(h), false)?;
    boundary(Side::Left, prev(h), NONE, false)?;
    let mut cur = next(h);
    loop {
        if mesh.is_constraint(cur) {
            return Err(Hit::Cross(cur));
        }
        cross(cur)?;
        let y = mesh.twin(cur); // left -> right, in the next triangle
        let (y1, y2) = (next(y), prev(y));
        let e = mesh.apex(y);
        if e == GHOST {
            return Err(Hit::Capacity);
        }
        let o = if e == b {
            Orientation::Collinear
        } else {
            orient(pa, pb, pt(points, e))
        };
        match o {
            Orientation::Collinear => {
                boundary(Side::Right, y1, tri(y), true)?;
                boundary(Side::Left, y2, NONE, true)?;
                return Ok(e);
            }
            Orientation::Ccw => {
                boundary(Side::Left, y2, tri(y), false)?;
                cur = y1;
            }
            Orientation::Cw => {
                boundary(Side::Right, y1, tri(y), false)?;
                cur = y2;
            }
        }
    }
}

/// Flag in `vinfo` marking a vertex already on the current cavity's chains.
const ON_CHAIN: u32 = 1 << 30;

/// Walks the segment from `a` (entering the triangle of `h = a -> c`) to `b` or to the
/// first vertex on it, then retriangulates the cavity. Returns the vertex reached. When
/// the cavity's boundary passes a vertex twice (a dangling edge or a pinch, possible with
/// long thin triangles), it falls back to [`flip_insert`].
fn cavity<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    scratch: &mut [[u32; 2]],
    a: u32,
    b: u32,
    h: u32,
) -> Result<u32, Hit> {
    let top = scratch.len();
    let mut nr = 0usize; // right chain: scratch[0 .. nr]
    let mut nl = 0usize; // left chain: scratch[top - nl .. top]
    let walked = {
        let m: &Mesh = mesh;
        walk(
            points,
            m,
            a,
            b,
            h,
            &mut |_| Ok(()),
            &mut |side, inside, t, last| {
                let o = m.twin(inside);
                // The chain vertex this edge adds (none for the edge touching the end).
                let v = match side {
                    Side::Right => m.org(o),
                    Side::Left => m.dst(o),
                };
                if !last {
                    if vinfo[v as usize] & ON_CHAIN != 0 {
                        return Err(Hit::NonSimple);
                    }
                    vinfo[v as usize] |= ON_CHAIN;
                }
                if nr + nl >= top {
                    return Err(Hit::Capacity);
                }
                match side {
                    Side::Right => {
                        scratch[nr] = [o, t];
                        nr += 1;
                    }
                    Side::Left => {
                        nl += 1;
                        scratch[top - nl] = [o, t];
                    }
                }
                Ok(())
            },
        )
    };
    // Clear the chain marks whatever happened.
    for i in (0..nr).chain(top - nl..top) {
        let o = scratch[i][0];
        for v in [mesh.org(o), mesh.dst(o)] {
            vinfo[v as usize] &= !ON_CHAIN;
        }
    }
    let end = match walked {
        Err(Hit::NonSimple) => return flip_insert(points, mesh, vinfo, scratch, a, b, h),
        r => r?,
    };
    // The freed triangles, in chain order.
    let mut pool = Pool {
        idx: 0,
        nr,
        nl,
        top,
    };
    let (right, rest) = scratch.split_at_mut(nr);
    let left_from = rest.len() - nl;
    let left = &mut rest[left_from..];
    let sides = [&*right, &*left];
    let hr = solve(points, mesh, vinfo, sides, &mut pool, [end, a], true)?;
    let hl = solve(points, mesh, vinfo, sides, &mut pool, [a, end], false)?;
    mesh.link(hr, hl);
    mesh.constrain(hr);
    Ok(end)
}

/// Hands out the triangles freed by the cavity.
struct Pool {
    idx: usize,
    nr: usize,
    nl: usize,
    top: usize,
}

impl Pool {
    fn take(&mut self, right: &[[u32; 2]], left: &[[u32; 2]]) -> Option<u32> {
        while self.idx < self.nr + self.nl {
            let i = self.idx;
            self.idx += 1;
            let t = if i < self.nr {
                right[i][1]
            } else {
                left[i - self.nr][1]
            };
            if t != NONE {
                return Some(t);
            }
        }
        let _ = self.top;
        None
    }
}

/// Triangulates the pseudo-polygon with base edge `x -> y` and chain edges `chain`
/// (edge `i` runs from vertex `i` to vertex `i + 1`; vertex 0 is `y`, the last is `x`).
/// The cavity's chains are `sides`, right then left; the chain is the right one when
/// `chain_is_right`, and `base` is `[x, y]`. Returns the base half-edge `x -> y` of the
/// new triangles.
fn solve<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    sides: [&[[u32; 2]]; 2],
    pool: &mut Pool,
    base: [u32; 2],
    chain_is_right: bool,
) -> Result<u32, Hit> {
    let [x, y] = base;
    let [right, left] = sides;
    let chain = if chain_is_right { right } else { left };
    let q = chain.len();
    if q < 2 {
        return Err(Hit::Capacity);
    }
    debug_assert_eq!(mesh.org(chain[q - 1][0]), x);
    // Vertex i of the chain: y, then the origin of each outside twin.
    let vert = |mesh: &Mesh, i: usize| -> u32 {
        if i == 0 {
            y
        } else {
            mesh.org(chain[i - 1][0])
        }
    };
    let mut stack: heapless::Vec<(u32, u32, u32), 64> = heapless::Vec::new();
    let mut current = Some((0u32, (q - 1) as u32, NONE));
    let mut top_edge = NONE;
    while let Some((lo, hi, link)) = current.take().or_else(|| stack.pop()) {
        let (lo, hi) = (lo as usize, hi as usize);
        let vx = vert(mesh, hi + 1);
        let vy = vert(mesh, lo);
        let (px, py) = (pt(points, vx), pt(points, vy));
        let mut best = lo + 1;
        let mut pc = pt(points, vert(mesh, best));
        for j in lo + 2..=hi {
            let pj = pt(points, vert(mesh, j));
            if in_circle(px, py, pc, pj) {
                best = j;
                pc = pj;
            }
        }
        let vc = vert(mesh, best);
        let t = pool.take(right, left).ok_or(Hit::Capacity)?;
        let e = mesh.reset(t, vx, vy, vc);
        vinfo[vx as usize] = e;
        vinfo[vy as usize] = e + 1;
        vinfo[vc as usize] = e + 2;
        if link == NONE {
            top_edge = e;
        } else {
            mesh.link(e, link);
        }
        // Side 1: base c -> y over chain edges lo .. best-1; side 2: base x -> c over
        // chain edges best .. hi.
        let mut pending: [Option<(u32, u32, u32)>; 2] = [None, None];
        for (k, (l2, h2, he)) in [(lo, best - 1, e + 1), (best, hi, e + 2)]
            .into_iter()
            .enumerate()
        {
            if l2 == h2 {
                let o = chain[l2][0];
                mesh.link(he, o);
                if mesh.is_constraint(o) {
                    mesh.set_flags(he, CONSTRAINT);
                }
            } else {
                pending[k] = Some((l2 as u32, h2 as u32, he));
            }
        }
        match pending {
            [Some(s1), Some(s2)] => {
                let (small, large) = if s1.1 - s1.0 <= s2.1 - s2.0 {
                    (s1, s2)
                } else {
                    (s2, s1)
                };
                stack.push(large).map_err(|_| Hit::Capacity)?;
                current = Some(small);
            }
            [Some(s), None] | [None, Some(s)] => current = Some(s),
            [None, None] => {}
        }
    }
    let _ = next;
    Ok(top_edge)
}

/// The half-edge `u -> v`, if that edge exists.
pub(crate) fn find_edge(mesh: &Mesh, vinfo: &[u32], u: u32, v: u32) -> Option<u32> {
    let start = vinfo[u as usize];
    let mut h = start;
    loop {
        if mesh.dst(h) == v {
            return Some(h);
        }
        h = mesh.rot_ccw(h);
        if h == start {
            return None;
        }
    }
}

/// [`Mesh::flip`], keeping `vinfo` pointing at half-edges out of each vertex.
pub(crate) fn flip_tracked(mesh: &mut Mesh, vinfo: &mut [u32], e: u32) {
    let f = mesh.twin(e);
    let (a, b) = (mesh.org(e), mesh.dst(e));
    mesh.flip(e);
    // Now e: c -> d, next(e): d -> b, prev(e): b -> c, f: d -> c, next(f): c -> a,
    // prev(f): a -> d.
    vinfo[mesh.org(e) as usize] = e;
    vinfo[mesh.org(f) as usize] = f;
    vinfo[b as usize] = prev(e);
    vinfo[a as usize] = prev(f);
}

/// Segment insertion by flips (Sloan 1993), for cavities whose boundary is not simple:
/// flip crossed edges whose quadrilateral is strictly convex until none crosses the
/// segment, then restore the Delaunay property on the new edges by flips. Crossed edges
/// are kept as vertex pairs (flips move half-edges between slots), one scratch entry per
/// crossed edge, updated in place. Returns the vertex reached.
fn flip_insert<P: Verts + ?Sized>(
    points: &P,
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    scratch: &mut [[u32; 2]],
    a: u32,
    b: u32,
    h: u32,
) -> Result<u32, Hit> {
    let top = scratch.len();
    let mut q = 0usize;
    let end = {
        let m: &Mesh = mesh;
        walk(
            points,
            m,
            a,
            b,
            h,
            &mut |cur| {
                if q >= top {
                    return Err(Hit::Capacity);
                }
                scratch[q] = [m.org(cur), m.dst(cur)];
                q += 1;
                Ok(())
            },
            &mut |_, _, _, _| Ok(()),
        )?
    };
    let p = |v: u32| pt(points, v);
    let (pa, pe) = (p(a), p(end));
    // Entries stay in place: a crossed edge still to flip, or (flag NEW) a new edge.
    const NEW: u32 = 1 << 31;
    let entries = &mut scratch[..q];
    loop {
        let mut pending = false;
        let mut progressed = false;
        for entry in entries.iter_mut() {
            let [u, v] = *entry;
            if u & NEW != 0 {
                continue;
            }
            let e = find_edge(mesh, vinfo, u, v).ok_or(Hit::Capacity)?;
            let (c, d) = (mesh.apex(e), mesh.apex(mesh.twin(e)));
            let (oc, od) = (orient(p(c), p(d), p(u)), orient(p(c), p(d), p(v)));
            if oc != Orientation::Collinear && od != Orientation::Collinear && oc != od {
                flip_tracked(mesh, vinfo, e);
                progressed = true;
                if segments_cross(pa, pe, p(c), p(d)) {
                    *entry = [c, d];
                    pending = true;
                } else {
                    *entry = [c | NEW, d];
                }
            } else {
                pending = true;
            }
        }
        if !pending {
            break;
        }
        if !progressed {
            return Err(Hit::Capacity);
        }
    }
    let e = find_edge(mesh, vinfo, a, end).ok_or(Hit::Capacity)?;
    mesh.constrain(e);
    // Restore the Delaunay property on the new edges.
    loop {
        let mut changed = false;
        for entry in entries.iter_mut() {
            let [u, v] = [entry[0] & !NEW, entry[1]];
            let Some(e) = find_edge(mesh, vinfo, u, v) else {
                continue;
            };
            if mesh.is_constraint(e) {
                continue;
            }
            let (c, d) = (mesh.apex(e), mesh.apex(mesh.twin(e)));
            if c == GHOST || d == GHOST {
                continue;
            }
            if in_circle(p(u), p(v), p(c), p(d)) {
                flip_tracked(mesh, vinfo, e);
                *entry = [c | NEW, d];
                changed = true;
            }
        }
        if !changed {
            return Ok(end);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::delaunay::{build, sort_order};
    use crate::output::Quiet;

    struct Fixture {
        he: [[u32; 2]; 6 * 32],
        vinfo: [u32; 32],
        pairs: [[u32; 2]; 64],
    }

    fn with_mesh(pts: &[[f64; 2]], f: impl FnOnce(&mut Mesh, &mut [u32], &mut [[u32; 2]])) {
        let n = pts.len();
        let mut fx = Fixture {
            he: [[0; 2]; 6 * 32],
            vinfo: [0; 32],
            pairs: [[0; 2]; 64],
        };
        sort_order(pts, fx.he[..6 * n].as_flattened_mut());
        let mut mesh = Mesh::new(&mut fx.he[..6 * n]);
        build(pts, &mut mesh, &mut fx.vinfo[..n], &Quiet).unwrap();
        f(&mut mesh, &mut fx.vinfo[..n], &mut fx.pairs);
    }

    /// A segment across a fan of thin triangles, and a point on it.
    fn fan() -> [[f64; 2]; 12] {
        let mut pts = [[0.0; 2]; 12];
        pts[0] = [0.0, 0.0];
        pts[1] = [20.0, 0.5];
        for i in 0..5 {
            pts[2 + 2 * i] = [2.0 + 3.0 * i as f64, 3.0 + (i % 2) as f64];
            pts[3 + 2 * i] = [3.0 + 3.0 * i as f64, -3.0 - (i % 3) as f64];
        }
        pts
    }

    #[test]
    fn insert_across_a_fan() {
        let pts = fan();
        with_mesh(&pts, |mesh, vinfo, scratch| {
            assert!(along(&pts[..], mesh, vinfo, 0, 1).is_none());
            let r = insert(&pts[..], mesh, vinfo, scratch, 0, 1, &mut |_| true);
            assert_eq!(r, Ok((0, 1)));
            let h = along(&pts[..], mesh, vinfo, 0, 1).unwrap();
            assert_eq!(mesh.dst(h), 1);
            assert!(mesh.is_constraint(h) && mesh.is_constraint(mesh.twin(h)));
            // Inserting it again is an overlap; a crossing segment is named by its hit.
            assert!(matches!(
                insert(&pts[..], mesh, vinfo, scratch, 1, 0, &mut |_| true),
                Err(Hit::Overlap(_))
            ));
            assert!(matches!(
                insert(&pts[..], mesh, vinfo, scratch, 2, 3, &mut |_| true),
                Err(Hit::Cross(_))
            ));
        });
    }

    #[test]
    fn a_point_on_the_segment_splits_it() {
        let mut pts = [[0.0; 2]; 7];
        pts[..6].copy_from_slice(&[
            [0.0, 0.0],
            [8.0, 0.0],
            [4.0, 3.0],
            [4.0, -3.0],
            [2.0, 1.0],
            [6.0, -1.0],
        ]);
        pts[6] = [4.0, 0.0];
        with_mesh(&pts, |mesh, vinfo, scratch| {
            let mut seen = [false; 7];
            let r = insert(&pts[..], mesh, vinfo, scratch, 0, 1, &mut |v| {
                seen[v as usize] = true;
                true
            });
            assert_eq!(r, Ok((1, 2)));
            assert!(seen[6]);
            let h = along(&pts[..], mesh, vinfo, 0, 1).unwrap();
            assert_eq!(mesh.dst(h), 6);
            // The callback may refuse the point (a ring passing it twice).
            let r = insert(&pts[..], mesh, vinfo, scratch, 2, 3, &mut |_| false);
            assert_eq!(r, Err(Hit::Refused));
        });
    }
}
