//! Delaunay triangulation by incremental insertion (Lawson's flip algorithm).
//!
//! Method: points are inserted in Hilbert order (`sort`); each is located by a visibility
//! walk from the previous one, which terminates on a Delaunay triangulation with exact
//! predicates (Edelsbrunner); the triangle (or edge) found is split and the new vertex's
//! link is made locally Delaunay by flips. The convex hull is closed by ghost triangles on
//! a vertex at infinity, so a point outside the hull is "inside" a ghost triangle and needs
//! no special case: a ghost triangle `(u, v, GHOST)` contains, in the circle sense, the
//! open half-plane to the right of the hull edge `v -> u`.
//!
//! Legalisation: every edge flipped while inserting `p` is an edge of `p`'s link. Link
//! edges wait on a small fixed stack; should it ever fill, a stack-free loop takes over
//! that circulates around `p`, flipping where needed, until it has gone once around
//! without a flip.
//!
//! Cost: expected `O(n log n)` for the sort, and near-linear walking and flipping on
//! spatially coherent input. Invariants on return: every real triangle counter-clockwise,
//! every edge locally Delaunay (exact `incircle`), every point either a vertex or marked as
//! the duplicate of one in `vinfo`.

use crate::build::sort::{hilbert_sort, Points};
use crate::error::Error;
use crate::geom::predicates::{in_circle, orient, Orientation};
use crate::geom::verts::{input_verts, Verts};
use crate::output::Observer;
use crate::topo::mesh::{next, prev, tri, Mesh, GHOST, NONE};
use crate::topo::prefetch;

/// `vinfo` flag: the point is a duplicate of the point in the low 31 bits.
pub const DUP: u32 = 1 << 31;

/// How many insertions ahead the next point's coordinates are prefetched.
const LOOKAHEAD: usize = 8;

pub struct Built {
    pub duplicates: usize,
    pub vertices: usize,
}

#[cfg_attr(not(feature = "compact"), inline(always))]
fn pt<P: Verts + ?Sized>(points: &P, v: u32) -> [f64; 2] {
    points.at(v)
}

/// Sorts the points along the Hilbert curve inside `arena`, the still empty half-edge
/// arena (at least `12 max(n, 3)` words), and leaves the insertion order in its last `n`
/// words, where [`build`] reads it ([`Mesh::order`]).
///
/// Triangles fill the arena from the front, two per inserted point, so while point `k` of
/// the order is inserted the mesh uses at most `12k` words, and the order's unread part
/// starts at word `12n - n + k`: the two never meet.
pub fn sort_order<P: Points + ?Sized>(points: &P, arena: &mut [u32]) {
    let n = points.count();
    let len = arena.len();
    debug_assert!(len >= 12 * n.max(3));
    let (front, temp) = arena.split_at_mut(2 * n);
    let (pairs, _) = front.as_chunks_mut::<2>();
    hilbert_sort(points, pairs, temp);
    // The destination starts past word 11n, the pairs end at word 2n.
    for j in 0..n {
        arena[len - n + j] = arena[2 * j + 1];
    }
}

/// Builds the Delaunay triangulation of `points`, inserting them in the order that
/// [`sort_order`] left in the mesh arena. Fills `vinfo` with one outgoing half-edge per
/// vertex, or `DUP | representative`.
pub fn build(
    points: &[[f64; 2]],
    mesh: &mut Mesh,
    vinfo: &mut [u32],
    observer: &dyn Observer,
) -> Result<Built, Error> {
    let n = points.len();
    if n == 0 {
        return Err(Error::TooFewPoints { distinct: 0 });
    }
    let order = |m: &Mesh, k: usize| m.order(n, k);
    let v0 = order(mesh, 0);
    let p0 = pt(points, v0);
    let Some(i1) = (0..n).find(|&k| pt(points, order(mesh, k)) != p0) else {
        return Err(Error::TooFewPoints { distinct: 1 });
    };
    let v1 = order(mesh, i1);
    let p1 = pt(points, v1);
    let Some(i2) =
        (0..n).find(|&k| orient(p0, p1, pt(points, order(mesh, k))) != Orientation::Collinear)
    else {
        let third = (0..n).any(|k| {
            let p = pt(points, order(mesh, k));
            p != p0 && p != p1
        });
        return Err(if third {
            Error::AllCollinear
        } else {
            Error::TooFewPoints { distinct: 2 }
        });
    };
    let v2 = order(mesh, i2);
    let (a, b, c) = if orient(p0, p1, pt(points, v2)) == Orientation::Ccw {
        (v0, v1, v2)
    } else {
        (v0, v2, v1)
    };
    let cap = || Error::Internal {
        what: "triangle arena full",
    };
    let e = mesh.add(a, b, c).ok_or_else(cap)?;
    let g0 = mesh.add(b, a, GHOST).ok_or_else(cap)?;
    let g1 = mesh.add(c, b, GHOST).ok_or_else(cap)?;
    let g2 = mesh.add(a, c, GHOST).ok_or_else(cap)?;
    mesh.link(e, g0);
    mesh.link(e + 1, g1);
    mesh.link(e + 2, g2);
    mesh.link(g0 + 1, g2 + 2);
    mesh.link(g1 + 1, g0 + 2);
    mesh.link(g2 + 1, g1 + 2);

    // Every point is either inserted (its `vinfo` is set by the pass after the loop) or a
    // duplicate (set in the loop), so the loop reads no `vinfo`: in input order, that
    // would be a cache miss per point.
    let mut hint = e;
    let mut duplicates = 0usize;
    let mut step = 0u32;
    for k in 0..n {
        let v = order(mesh, k);
        if k + LOOKAHEAD < n {
            prefetch::read(&points[order(mesh, k + LOOKAHEAD) as usize]);
        }
        if k == 0 || k == i1 || k == i2 {
            continue;
        }
        if k & 0xFFFF == 0 {
            observer.progress(k, n);
        }
        let p = pt(points, v);
        let (e, loc) = locate(input_verts!(points), mesh, hint, p, &mut step);
        let out = match loc {
            Loc::Vertex => {
                vinfo[v as usize] = DUP | mesh.org(e);
                duplicates += 1;
                continue;
            }
            Loc::Inside => mesh.split_triangle(e, v).ok_or_else(cap)?,
            Loc::OnEdge => mesh.split_edge(e, v).ok_or_else(cap)?,
        };
        let degree = if loc == Loc::OnEdge { 4 } else { 3 };
        hint = legalize::<_, false>(input_verts!(points), mesh, out, v, degree);
    }
    // One outgoing half-edge per vertex.
    for e in 0..3 * mesh.triangles {
        let v = mesh.org(e);
        if v != GHOST {
            vinfo[v as usize] = e;
        }
    }
    Ok(Built {
        duplicates,
        vertices: n - duplicates,
    })
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Loc {
    /// Strictly inside the triangle of the returned half-edge (or in a ghost triangle).
    Inside,
    /// On the returned half-edge.
    OnEdge,
    /// Equal to the origin of the returned half-edge.
    Vertex,
}

/// Visibility walk from the triangle of `start` to the triangle containing `p`.
///
/// In the first triangle every edge is tested; past it, the walk knows the edge it came
/// in by (`p` is strictly left of it), so it tests the other two, both every time, and
/// picks the one to cross by a select rather than a branch per test: which edge a walk
/// leaves by is a coin toss to the branch predictor.
#[cfg_attr(not(feature = "compact"), inline(always))]
pub(crate) fn locate<P: Verts + ?Sized>(
    points: &P,
    mesh: &Mesh,
    start: u32,
    p: [f64; 2],
    step: &mut u32,
) -> (u32, Loc) {
    let mut came = match first_step(points, mesh, start, p, step) {
        Ok(found) => return found,
        Err(came) => came,
    };
    // The triangle entered, `u -> v` being `came`, `w` its apex.
    let mut pu = pt(points, mesh.org(came));
    let mut pv = pt(points, mesh.dst(came));
    let mut steps = 1u32;
    loop {
        // Past one step per triangle (a mesh that is not Delaunay, as hole seeds walk in
        // a CDT, can make a walk circle), a scan of the arena decides.
        steps += 1;
        if steps > mesh.triangles {
            return scan(points, mesh, p);
        }
        *step = step.wrapping_add(1);
        let (e1, e2) = (next(came), prev(came));
        let pw = pt(points, mesh.org(e2));
        let o1 = orient(pv, pw, p);
        let o2 = orient(pw, pu, p);
        let (out1, out2) = (o1 == Orientation::Cw, o2 == Orientation::Cw);
        if !(out1 || out2) {
            let base = 3 * tri(came);
            let mut on = [false; 3];
            on[(e1 - base) as usize] = o1 == Orientation::Collinear;
            on[(e2 - base) as usize] = o2 == Orientation::Collinear;
            return classify(base, on);
        }
        // Out past both: the step's parity picks, so that the walk cannot circle.
        let take1 = out1 && (!out2 || *step & 1 == 0);
        let e = core::hint::select_unpredictable(take1, e1, e2);
        // Crossing v -> w, the next triangle comes in by w -> v; crossing w -> u, by u -> w.
        (pu, pv) = core::hint::select_unpredictable(take1, (pw, pv), (pu, pw));
        came = mesh.twin(e);
        let t = tri(came);
        if mesh.is_ghost(t) {
            // Strictly outside the hull edge crossed.
            return (3 * t, Loc::Inside);
        }
    }
}

/// The walk's first triangle, the one of `start`: every edge but those to the ghost
/// vertex is tested. `Ok` with the answer when `p` is in it (or outside the hull next to
/// it), else `Err` with the half-edge of the next triangle that `p` is strictly left of.
#[cfg_attr(not(feature = "compact"), inline(always))]
fn first_step<P: Verts + ?Sized>(
    points: &P,
    mesh: &Mesh,
    start: u32,
    p: [f64; 2],
    step: &mut u32,
) -> Result<(u32, Loc), u32> {
    *step = step.wrapping_add(1);
    let base = 3 * tri(start);
    let mut on = [false; 3];
    for i in 0..3 {
        // Rotate the first edge tried, as the steps after this one do.
        let e = base + (i + *step) % 3;
        let (a, b) = (mesh.org(e), mesh.dst(e));
        if a == GHOST || b == GHOST {
            continue;
        }
        match orient(pt(points, a), pt(points, b), p) {
            Orientation::Cw => {
                let came = mesh.twin(e);
                let t = tri(came);
                if mesh.is_ghost(t) {
                    // Strictly outside the hull edge a -> b.
                    return Ok((3 * t, Loc::Inside));
                }
                return Err(came);
            }
            Orientation::Collinear => on[(e - base) as usize] = true,
            Orientation::Ccw => {}
        }
    }
    Ok(classify(base, on))
}

/// Where `p` is in a triangle, from which of its edges' lines it lies on.
pub(crate) fn classify(base: u32, on: [bool; 3]) -> (u32, Loc) {
    match on.iter().filter(|&&x| x).count() {
        0 => (base, Loc::Inside),
        1 => (
            base + on.iter().position(|&x| x).unwrap_or(0) as u32,
            Loc::OnEdge,
        ),
        _ => {
            // Two edge lines meet only at their common vertex.
            let i = (0..3).find(|&i| on[i] && on[(i + 2) % 3]).unwrap_or(0);
            (base + i as u32, Loc::Vertex)
        }
    }
}

/// Locates `p` by testing every real triangle: the walk's fallback.
fn scan<P: Verts + ?Sized>(points: &P, mesh: &Mesh, p: [f64; 2]) -> (u32, Loc) {
    let mut outside = NONE;
    for t in 0..mesh.triangles {
        let base = 3 * t;
        let mut on = [false; 3];
        let mut inside = true;
        for e in base..base + 3 {
            let (a, b) = (mesh.org(e), mesh.dst(e));
            if a == GHOST || b == GHOST {
                continue;
            }
            match orient(pt(points, a), pt(points, b), p) {
                Orientation::Cw => {
                    inside = false;
                    if mesh.is_ghost(tri(mesh.twin(e))) {
                        outside = mesh.twin(e);
                    }
                }
                Orientation::Collinear => on[(e - base) as usize] = true,
                Orientation::Ccw => {}
            }
        }
        if inside && !mesh.is_ghost(t) {
            return classify(base, on);
        }
    }
    (3 * tri(outside), Loc::Inside)
}

/// Does the link edge `l` of the new vertex at `p` (its triangle is `x y p`) need a flip?
/// Inlined into the legalisation loop, which reads `p` once.
#[cfg_attr(not(feature = "compact"), inline(always))]
fn needs_flip<P: Verts + ?Sized, const CDT: bool>(
    points: &P,
    mesh: &Mesh,
    l: u32,
    p: [f64; 2],
) -> bool {
    // In a constrained mesh (`CDT`: an added point), a constraint edge is never flipped.
    if CDT && mesh.is_constraint(l) {
        return false;
    }
    let (x, y) = (mesh.org(l), mesh.dst(l));
    let f = mesh.twin(l);
    let z = mesh.apex(f);
    if x == GHOST {
        // opposite triangle (y, GHOST, z) = ghost of hull edge y -> z
        orient(pt(points, z), pt(points, y), p) == Orientation::Ccw
    } else if y == GHOST {
        // opposite triangle (GHOST, x, z) = ghost of hull edge z -> x
        orient(pt(points, x), pt(points, z), p) == Orientation::Ccw
    } else if z == GHOST {
        false
    } else {
        in_circle(pt(points, x), pt(points, y), p, pt(points, z))
    }
}

/// Restores the Delaunay property around new vertex `v`, starting from `h` (out of `v`)
/// in a star of `degree` triangles. Link edges to check wait on a small fixed stack (a
/// flip replaces one link edge by two, always in the two triangles it rewrites, so waiting
/// slots never move); if it overflows, [`circulate`] finishes the job. Returns a half-edge
/// of a real triangle next to `v`, as the next walk's start.
pub(crate) fn legalize<P: Verts + ?Sized, const CDT: bool>(
    points: &P,
    mesh: &mut Mesh,
    h: u32,
    v: u32,
    degree: u32,
) -> u32 {
    let mut stack: heapless::Vec<u32, 64> = heapless::Vec::new();
    let mut x = h;
    for _ in 0..degree {
        let _ = stack.push(next(x));
        x = mesh.rot_ccw(x);
    }
    let mut out = h;
    let mut flips = 0;
    let p = pt(points, v);
    while let Some(l) = stack.pop() {
        if needs_flip::<P, CDT>(points, mesh, l, p) {
            let f = mesh.twin(l);
            mesh.flip(l);
            flips += 1;
            out = l; // now v -> z
            if stack.push(next(l)).is_err() || stack.push(prev(f)).is_err() {
                return circulate::<P, CDT>(points, mesh, out, v, degree + flips);
            }
        }
    }
    real_start(mesh, out, degree + flips)
}

/// The stack-free form: circulate around `v`, flipping where needed, until a full turn
/// passes without a flip.
fn circulate<P: Verts + ?Sized, const CDT: bool>(
    points: &P,
    mesh: &mut Mesh,
    mut h: u32,
    v: u32,
    mut degree: u32,
) -> u32 {
    let mut clean = 0;
    let p = pt(points, v);
    loop {
        let l = next(h);
        if needs_flip::<P, CDT>(points, mesh, l, p) {
            let f = mesh.twin(l);
            mesh.flip(l);
            h = next(f);
            degree += 1;
            clean = 0;
            continue;
        }
        clean += 1;
        if clean >= degree {
            break;
        }
        h = mesh.rot_ccw(h);
    }
    real_start(mesh, h, degree)
}

/// A half-edge out of the same vertex as `h` whose triangle is real.
fn real_start(mesh: &Mesh, mut h: u32, degree: u32) -> u32 {
    for _ in 0..degree {
        if !mesh.is_ghost(tri(h)) {
            return h;
        }
        h = mesh.rot_ccw(h);
    }
    h
}

/// Walks from `e`'s triangle; exported for hole-seed location.
pub fn locate_point<P: Verts + ?Sized>(points: &P, mesh: &Mesh, start: u32, p: [f64; 2]) -> u32 {
    let mut step = 0;
    let (e, _) = locate(points, mesh, start, p, &mut step);
    let _ = prev(e);
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::predicates::circle_sign;
    use crate::output::Quiet;

    /// Builds the triangulation of `pts` in local arrays and checks every edge.
    fn build_and_check(pts: &[[f64; 2]]) -> (usize, usize) {
        let n = pts.len();
        let mut he = [[0u32; 2]; 6 * 64];
        let mut vinfo = [0u32; 64];
        sort_order(pts, he[..6 * n.max(3)].as_flattened_mut());
        let mut mesh = Mesh::new(&mut he[..6 * n.max(3)]);
        let built = build(pts, &mut mesh, &mut vinfo[..n], &Quiet).unwrap();
        let mut real = 0;
        for t in 0..mesh.triangles {
            if mesh.is_ghost(t) {
                continue;
            }
            real += 1;
            let e = 3 * t;
            let p = |v: u32| pts[v as usize];
            assert_eq!(
                orient(p(mesh.org(e)), p(mesh.org(e + 1)), p(mesh.org(e + 2))),
                Orientation::Ccw
            );
            for e in e..e + 3 {
                let z = mesh.apex(mesh.twin(e));
                if z != GHOST {
                    let s = circle_sign(p(mesh.org(e)), p(mesh.dst(e)), p(mesh.apex(e)), p(z));
                    assert!(s <= 0, "edge {e} not locally Delaunay");
                }
            }
        }
        for (v, &i) in vinfo[..n].iter().enumerate() {
            if i & DUP == 0 {
                assert_eq!(mesh.org(i), v as u32, "vinfo of {v}");
            }
        }
        (real, built.duplicates)
    }

    #[test]
    fn grid_with_duplicates_and_collinear_start() {
        // The first points are collinear, then a 5x5 grid (cocircular cells), then copies.
        let mut pts = [[0.0f64; 2]; 40];
        for (i, p) in pts.iter_mut().take(5).enumerate() {
            *p = [i as f64, 0.0];
        }
        for k in 0..25 {
            pts[5 + k] = [(k % 5) as f64, (k / 5) as f64 + 1.0];
        }
        for k in 0..10 {
            pts[30 + k] = pts[k * 3];
        }
        let (real, dups) = build_and_check(&pts);
        assert_eq!(dups, 10);
        // 30 distinct points on a 5x6 grid: 2 * 4 * 5 triangles.
        assert_eq!(real, 40);
    }

    #[test]
    fn points_outside_the_hull_and_on_its_edges() {
        let pts = [
            [0.0, 0.0],
            [4.0, 0.0],
            [0.0, 4.0],
            [2.0, 0.0],
            [-3.0, -3.0],
            [2.0, 2.0],
            [10.0, 10.0],
            [1.0, 0.0],
            [5.0, -1.0],
        ];
        let (real, dups) = build_and_check(&pts);
        assert_eq!(dups, 0);
        assert!(real >= pts.len() - 2);
    }
}
