//! Parallel Delaunay construction (feature `parallel`): the same triangulation as
//! [`delaunay::build`], from vertical strips triangulated on their own threads and a merge
//! that touches only the triangles near the strips' borders.
//!
//! Method (after Funke and Sanders, *Parallel d-D Delaunay Triangulations in Shared and
//! Distributed Memory*, ALENEX 2017, in its two-dimensional form):
//!
//! 1. **Strips.** Split keys, quantiles in lexicographic `(x, y)` order of a fixed sample
//!    of the points, cut the plane into strips `K_j <= p < K_(j+1)`. Equal points share a
//!    strip, so duplicates are found inside one.
//! 2. **Each strip** is sorted and triangulated by [`delaunay::build`] in its own region of
//!    the half-edge arena (two triangles per point, as for the whole), on a copy of its
//!    points, then renumbered to input indices and global half-edge ids.
//! 3. **Safe triangles.** A strip triangle whose closed circumdisk lies strictly inside the
//!    strip's open x-range (a float test with a conservative margin) has no point of any
//!    other strip in its circle: it is a triangle of the whole triangulation and stays
//!    where it is. Every other one (and every ghost) is *unsafe*: it is removed, and its
//!    vertices are *border* vertices `B`.
//! 4. **The border triangulation** `DT(B)`, sequential, small (`B` is a few points per
//!    unit of border length). Every unsafe triangle of the whole has its vertices in `B`,
//!    so it is in `DT(B)`, and these tile exactly the area the removed triangles left.
//!    Of `DT(B)`, a triangle is kept when its vertices lie in two strips or more, or it is
//!    an unsafe triangle of its one strip; every other one lies under safe triangles.
//!    Every ghost of `DT(B)` is kept: `B` holds every strip's hull, so `B`'s hull is the
//!    whole one.
//! 5. **Assembly.** The kept triangles fill the removed slots; live triangles beyond the
//!    final count move down; new edges are linked to each other and to the safe triangles
//!    around the hole by a table of directed edges.
//!
//! Why it is the same triangulation: the predicates' tie rule (the symbolic perturbation of
//! [`in_circle`](crate::geom::predicates::in_circle)) makes the Delaunay triangulation of every
//! point set unique, whatever the insertion order, and each step above only selects
//! triangles of the unique triangulation. The half-edge layout differs from the
//! sequential one (the output lists the same triangles in another order). A final pass
//! checks the assembled mesh's topology and Euler count; should it ever fail, the caller
//! builds sequentially instead.
//!
//! Memory: per point, a copy of its coordinates, its input index and a `vinfo` word in its
//! strip (24 bytes), and a byte per triangle slot in the merge, allocated here (each
//! allocation fallible: if one fails, the caller builds sequentially); the border
//! triangulation is small.

use crate::build::delaunay::{self, Built, DUP};
use crate::build::sort::Picked;
use crate::geom::predicates::lex_less;
use crate::output::Quiet;
use crate::topo::mesh::{next, tri, Mesh, GHOST, NONE};
use hashbrown::{HashMap, HashSet};
use std::vec;
use std::vec::Vec;

/// Points sampled per strip to choose the split keys.
const SAMPLE: usize = 256;

/// Relative margin of the float safe-triangle test (see [`inside_strip`]).
const MARGIN: f64 = 1e-9;

/// One strip's result, in global ids.
struct Strip {
    /// Its first triangle slot and how many it uses.
    first: u32,
    triangles: u32,
    /// Slots of its unsafe triangles (ghosts included), increasing.
    removed: Vec<u32>,
    /// Its unsafe real triangles, as [`canonical`] vertex triples.
    unsafe_triangles: Vec<[u32; 3]>,
    /// Vertices of its unsafe triangles.
    border: Vec<u32>,
    /// Its points' input indices, in insertion order, and each one's `vinfo`: a half-edge out of
    /// it (global id; for a border vertex possibly in a removed triangle, which the merge
    /// mends), or `DUP | representative`.
    ids: Vec<u32>,
    links: Vec<u32>,
    /// How many of its points are duplicates.
    duplicates: usize,
}

/// Builds the Delaunay triangulation of `points` in `arena` (the half-edge arena's words,
/// at least `12 n`) with `parts` strips on as many threads, and fills `vinfo` as
/// [`delaunay::build`] does. Returns the mesh's triangle count and the counts, or `None`
/// when the input does not split (a strip with fewer than three distinct points, or all
/// collinear; or a border that does not assemble): the caller then builds sequentially
/// from scratch.
pub fn build(
    points: &[[f64; 2]],
    arena: &mut [u32],
    vinfo: &mut [u32],
    parts: usize,
) -> Option<(u32, Built)> {
    let n = points.len();
    let keys = split_keys(points, parts)?;
    let strips = build_strips(points, &keys, arena)?;
    let (half_edges, _) = arena.as_chunks_mut::<2>();
    let mut mesh = Mesh::new(half_edges);
    let (triangles, touched) = merge(points, &keys, &strips, &mut mesh)?;
    mesh.triangles = triangles;
    let mut duplicates = 0;
    for s in &strips {
        for (&v, &link) in s.ids.iter().zip(&s.links) {
            vinfo[v as usize] = link;
        }
        duplicates += s.duplicates;
    }
    let vertices = n - duplicates;
    if triangles as usize != 2 * vertices - 2 || !check_and_link(&mesh, vinfo, &touched) {
        debug_assert!(false, "the parallel merge did not assemble");
        return None;
    }
    Some((
        triangles,
        Built {
            duplicates,
            vertices,
        },
    ))
}

/// The triangulation as one strip, on the calling thread: [`delaunay::build`] on a copy
/// of the points in insertion order (20 bytes per point, and 4 for the strip's `vinfo`;
/// [`whole_in_order`]), then renumbered to input indices. The mesh is the sequential one, slot for slot, with
/// the same `vinfo`; the copy makes a point's neighbours, inserted shortly before it,
/// its neighbours in memory (at 4e6 points the points and the arena are larger than the
/// cache). `None` when an allocation fails or the points do not triangulate: the caller
/// then builds in place.
pub fn build_copied(
    points: &[[f64; 2]],
    arena: &mut [u32],
    vinfo: &mut [u32],
) -> Option<(u32, Built)> {
    let n = points.len();
    let strip = build_strip(points, &[], 0, arena.get_mut(..12 * n)?, 0)?;
    for (&v, &link) in strip.ids.iter().zip(&strip.links) {
        vinfo[v as usize] = link;
    }
    Some((
        strip.triangles,
        Built {
            duplicates: strip.duplicates,
            vertices: n - strip.duplicates,
        },
    ))
}

/// The `parts - 1` split keys, strictly increasing, from an evenly spaced sample of the
/// points (the same keys for the same input); `None` if the sample has too few distinct
/// points to cut.
fn split_keys(points: &[[f64; 2]], parts: usize) -> Option<Vec<[f64; 2]>> {
    let step = (points.len() / (SAMPLE * parts)).max(1);
    let mut sample: Vec<[f64; 2]> = points.iter().step_by(step).copied().collect();
    // Coordinates are finite (validated): arrays compare lexicographically.
    sample.sort_unstable_by(|a, b| a.partial_cmp(b).unwrap_or(core::cmp::Ordering::Equal));
    let keys: Vec<[f64; 2]> = (1..parts)
        .map(|j| sample[sample.len() * j / parts])
        .collect();
    let increasing = keys.windows(2).all(|w| lex_less(w[0], w[1]));
    (increasing && !keys.is_empty() && keys[0] != sample[0]).then_some(keys)
}

/// The strip of `p`: how many keys are at most `p`.
#[inline]
fn strip_of(keys: &[[f64; 2]], p: [f64; 2]) -> usize {
    keys.iter().take_while(|&&k| !lex_less(p, k)).count()
}

/// Triangulates every strip on its own thread (the calling thread takes the first), each
/// in a region of `12 n_j` words of `arena`, in strip order.
fn build_strips(points: &[[f64; 2]], keys: &[[f64; 2]], arena: &mut [u32]) -> Option<Vec<Strip>> {
    let parts = keys.len() + 1;
    let mut sizes = vec![0usize; parts];
    for &p in points {
        sizes[strip_of(keys, p)] += 1;
    }
    if sizes.iter().any(|&s| s < 3) {
        return None;
    }
    let mut regions = Vec::with_capacity(parts);
    let mut rest = arena;
    let mut first = 0u32;
    for &s in &sizes {
        let (region, tail) = rest.split_at_mut(12 * s);
        regions.push((first, region));
        first += 2 * s as u32;
        rest = tail;
    }
    std::thread::scope(|scope| {
        let mut regions = regions.into_iter().enumerate();
        let (_, (first0, region0)) = regions.next()?;
        // A thread the system cannot start is a strip not built: the caller then builds
        // sequentially (no panic).
        let handles: Vec<_> = regions
            .map(|(j, (first, region))| {
                std::thread::Builder::new()
                    .spawn_scoped(scope, move || build_strip(points, keys, j, region, first))
            })
            .collect();
        let mut strips = vec![build_strip(points, keys, 0, region0, first0)];
        for h in handles {
            strips.push(h.ok().and_then(|h| h.join().ok().flatten()));
        }
        strips.into_iter().collect()
    })
}

/// Strip `j`: copies its points, triangulates them in `region`, finds its unsafe
/// triangles and border vertices, and renumbers the region to input indices and to
/// global half-edge ids (triangle slots from `first`).
fn build_strip(
    points: &[[f64; 2]],
    keys: &[[f64; 2]],
    j: usize,
    region: &mut [u32],
    first: u32,
) -> Option<Strip> {
    let size = region.len() / 12;
    let (pts, ids) = if keys.is_empty() {
        whole_in_order(points, region)?
    } else {
        strip_in_order(points, keys, j, region)?
    };
    let mut local_vinfo: Vec<u32> = try_vec(size)?;
    local_vinfo.resize(size, 0);
    let (half_edges, _) = region.as_chunks_mut::<2>();
    let mut mesh = Mesh::new(half_edges);
    delaunay::build(&pts, &mut mesh, &mut local_vinfo, &Quiet).ok()?;
    let mut strip = Strip {
        first,
        triangles: mesh.triangles,
        removed: Vec::new(),
        unsafe_triangles: Vec::new(),
        border: Vec::new(),
        ids: Vec::new(),
        links: Vec::new(),
        duplicates: 0,
    };
    // One strip (no keys) is the whole triangulation: nothing to classify.
    if !keys.is_empty() {
        let lo = if j == 0 {
            f64::NEG_INFINITY
        } else {
            keys[j - 1][0]
        };
        let hi = keys.get(j).map_or(f64::INFINITY, |k| k[0]);
        classify(&mut strip, &mesh, &pts, &ids, lo, hi);
    }
    let offset = 3 * first;
    for info in &mut local_vinfo {
        if *info & DUP != 0 {
            *info = DUP | ids[(*info & !DUP) as usize];
            strip.duplicates += 1;
        } else {
            *info += offset;
        }
    }
    let used = 3 * mesh.triangles as usize;
    for he in &mut region.as_chunks_mut::<2>().0[..used] {
        if he[0] != GHOST {
            he[0] = ids[he[0] as usize];
        }
        he[1] += offset;
    }
    strip.ids = ids;
    strip.links = local_vinfo;
    Some(strip)
}

/// Records the strip's unsafe triangles (those whose circumdisk may reach past `lo` or
/// `hi`, and the ghosts) and their vertices, the border.
fn classify(strip: &mut Strip, mesh: &Mesh, pts: &[[f64; 2]], ids: &[u32], lo: f64, hi: f64) {
    let mut on_border = vec![false; pts.len()];
    for t in 0..mesh.triangles {
        let v = [mesh.org(3 * t), mesh.org(3 * t + 1), mesh.org(3 * t + 2)];
        let real = !v.contains(&GHOST);
        if real && inside_strip(v.map(|v| pts[v as usize]), lo, hi) {
            continue;
        }
        strip.removed.push(strip.first + t);
        if real {
            strip
                .unsafe_triangles
                .push(canonical(v.map(|v| ids[v as usize])));
        }
        for v in v.into_iter().filter(|&v| v != GHOST) {
            if !core::mem::replace(&mut on_border[v as usize], true) {
                strip.border.push(ids[v as usize]);
            }
        }
    }
}

/// Strip `j`'s points (`keys` cut the plane) copied in insertion order, with their input
/// indices, the order sorted into the last `n` words of `region` and left there as
/// `0, 1, ..., n - 1` ([`in_insertion_order`]). The sort reads the points through the
/// strip's input indices ([`Picked`]): the points are copied once, in insertion order.
fn strip_in_order(
    points: &[[f64; 2]],
    keys: &[[f64; 2]],
    j: usize,
    region: &mut [u32],
) -> Option<(Vec<[f64; 2]>, Vec<u32>)> {
    let n = region.len() / 12;
    let mut ids: Vec<u32> = try_vec(n)?;
    ids.extend((0..points.len() as u32).filter(|&i| strip_of(keys, points[i as usize]) == j));
    delaunay::sort_order(&Picked { points, ids: &ids }, region);
    let order = &mut region[11 * n..12 * n];
    // The strip's ids in insertion order, over its ids in input order.
    let mut sorted: Vec<u32> = try_vec(n)?;
    sorted.extend(order.iter().map(|&k| ids[k as usize]));
    drop(ids);
    in_insertion_order(points, sorted, order)
}

/// As [`strip_in_order`] for the one strip of all the points: they are sorted where
/// they are (a strip's copy in input order would be the input itself: at 4e6 points
/// 80 MB written, and faulted in, for nothing).
fn whole_in_order(points: &[[f64; 2]], region: &mut [u32]) -> Option<(Vec<[f64; 2]>, Vec<u32>)> {
    let n = points.len();
    delaunay::sort_order(points, region);
    let order = region.get_mut(11 * n..12 * n)?;
    let mut ids: Vec<u32> = try_vec(n)?;
    ids.extend_from_slice(order);
    in_insertion_order(points, ids, order)
}

/// The points of `ids` (input indices, in insertion order) copied from the input in that
/// order, and `order`, the insertion order `delaunay::sort_order` left in the region's
/// last words, set to `0, 1, ..., n - 1`: the build then reads the points one after
/// another, and a vertex's neighbours, inserted shortly before it, are near it in memory
/// (at 4e6 points the strips' data is larger than the cache). The points are gathered
/// from the input by index (loads that do not wait on each other, where following the
/// permutation's cycles in place waits on a cache miss per point); `None` when the copy
/// cannot be allocated.
fn in_insertion_order(
    points: &[[f64; 2]],
    ids: Vec<u32>,
    order: &mut [u32],
) -> Option<(Vec<[f64; 2]>, Vec<u32>)> {
    let mut pts: Vec<[f64; 2]> = try_vec(ids.len())?;
    pts.extend(ids.iter().map(|&i| points[i as usize]));
    for (k, o) in order.iter_mut().enumerate() {
        *o = k as u32;
    }
    Some((pts, ids))
}

/// Is the closed circumdisk of the counter-clockwise triangle `p` strictly between the
/// vertical lines `x = lo` and `x = hi`? Conservative: a triangle too flat for its float
/// circumcentre to be trusted, or within a relative [`MARGIN`] of a line, is not.
fn inside_strip(p: [[f64; 2]; 3], lo: f64, hi: f64) -> bool {
    let (bx, by) = (p[1][0] - p[0][0], p[1][1] - p[0][1]);
    let (cx, cy) = (p[2][0] - p[0][0], p[2][1] - p[0][1]);
    let (l, r) = (bx * cy, by * cx);
    let d = 2.0 * (l - r);
    // The float determinant is then accurate to a few parts in 1e10, and so the centre.
    if d.abs() <= 1e-6 * 2.0 * (l.abs() + r.abs()) {
        return false;
    }
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let inv = 1.0 / d;
    let ux = (cy * b2 - by * c2) * inv;
    let uy = (bx * c2 - cx * b2) * inv;
    let radius2 = ux * ux + uy * uy;
    let centre = p[0][0] + ux;
    // The disk is inside when each side's distance, less the relative margin of the
    // coordinates, exceeds the radius grown by the margin: compared squared, no root.
    let slack = MARGIN * (centre.abs() + p[0][0].abs());
    let grown = radius2 * (1.0 + MARGIN) * (1.0 + MARGIN);
    let (left, right) = (centre - lo - slack, hi - centre - slack);
    left > 0.0 && right > 0.0 && left * left > grown && right * right > grown
}

/// An empty vector with room for `n` items, or `None` when that allocation fails.
fn try_vec<T>(n: usize) -> Option<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(n).ok()?;
    Some(v)
}

/// A triangle's vertices rotated so that the smallest comes first (orientation kept).
fn canonical(v: [u32; 3]) -> [u32; 3] {
    let i = (0..3).min_by_key(|&i| v[i]).unwrap_or(0);
    [v[i], v[(i + 1) % 3], v[(i + 2) % 3]]
}

/// Steps 4 and 5: triangulates the border vertices, picks the triangles that fill the
/// removed ones' place, and assembles the mesh. Returns its triangle count and the slots
/// it wrote (the moved triangles' and the new ones').
fn merge(
    points: &[[f64; 2]],
    keys: &[[f64; 2]],
    strips: &[Strip],
    mesh: &mut Mesh,
) -> Option<(u32, Vec<u32>)> {
    let fill = border_triangles(points, keys, strips)?;
    let removed: usize = strips.iter().map(|s| s.removed.len()).sum();
    let live: usize = strips.iter().map(|s| s.triangles as usize).sum::<usize>() - removed;
    let total = u32::try_from(live + fill.len()).ok()?;
    let end = strips.last().map_or(0, |s| s.first + s.triangles);
    let mut gone: Vec<bool> = try_vec(end as usize)?;
    gone.resize(end as usize, false);
    for s in strips {
        for &t in &s.removed {
            gone[t as usize] = true;
        }
    }
    // The slots below `total` that are free (removed, or a strip's unused tail), in
    // increasing order, and the live triangles at or above it, which move down into the
    // first of them.
    let mut holes = Vec::new();
    let mut movers = Vec::new();
    for (j, s) in strips.iter().enumerate() {
        let tail = strips.get(j + 1).map_or(s.first + s.triangles, |x| x.first);
        let free = s.removed.iter().copied().chain(s.first + s.triangles..tail);
        holes.extend(free.take_while(|&t| t < total));
        let above = total.max(s.first)..s.first + s.triangles;
        movers.extend(above.filter(|&t| !gone[t as usize]));
    }
    if holes.len() != movers.len() + fill.len() {
        return None;
    }
    // The safe side of every edge around the removed triangles, before anything moves.
    let mut around = Vec::new();
    for s in strips {
        for &t in &s.removed {
            for e in 3 * t..3 * t + 3 {
                let w = mesh.twin(e);
                if !gone[tri(w) as usize] {
                    around.push(w);
                }
            }
        }
    }
    let moved: HashMap<u32, u32> = movers.iter().copied().zip(holes.iter().copied()).collect();
    let remap = |e: u32| moved.get(&tri(e)).map_or(e, |&t| 3 * t + e % 3);
    for (&from, &to) in movers.iter().zip(&holes) {
        let e = 3 * from;
        let twins = [mesh.twin(e), mesh.twin(e + 1), mesh.twin(e + 2)];
        let to = mesh.reset(to, mesh.org(e), mesh.org(e + 1), mesh.org(e + 2));
        for (i, twin) in (0..3).zip(twins) {
            if !gone[tri(twin) as usize] {
                mesh.link(to + i, remap(twin));
            }
        }
    }
    let mut open: HashMap<(u32, u32), u32> = HashMap::with_capacity(around.len());
    for w in around {
        let w = remap(w);
        open.insert((mesh.org(w), mesh.dst(w)), w);
    }
    let slots = &holes[movers.len()..];
    for (&t, v) in slots.iter().zip(&fill) {
        mesh.reset(t, v[0], v[1], v[2]);
    }
    for &t in slots {
        for e in 3 * t..3 * t + 3 {
            let (a, b) = (mesh.org(e), mesh.dst(e));
            match open.remove(&(b, a)) {
                Some(w) => mesh.link(e, w),
                None => {
                    if open.insert((a, b), e).is_some() {
                        return None;
                    }
                }
            }
        }
    }
    open.is_empty().then_some((total, holes))
}

/// The triangles of the border vertices' triangulation that the merged mesh keeps: those
/// with vertices in two strips or more, every ghost, and those that are an unsafe triangle
/// of their strip. Vertices by input index, counter-clockwise.
fn border_triangles(
    points: &[[f64; 2]],
    keys: &[[f64; 2]],
    strips: &[Strip],
) -> Option<Vec<[u32; 3]>> {
    let ids: Vec<u32> = strips
        .iter()
        .flat_map(|s| s.border.iter().copied())
        .collect();
    let pts: Vec<[f64; 2]> = ids.iter().map(|&v| points[v as usize]).collect();
    let mut arena = vec![0u32; 12 * pts.len().max(3)];
    delaunay::sort_order(&pts[..], &mut arena);
    let mut vinfo = vec![0u32; pts.len()];
    let (half_edges, _) = arena.as_chunks_mut::<2>();
    let mut mesh = Mesh::new(half_edges);
    let built = delaunay::build(&pts, &mut mesh, &mut vinfo, &Quiet).ok()?;
    if built.duplicates != 0 {
        return None;
    }
    let unsafe_triangles: HashSet<[u32; 3]> = strips
        .iter()
        .flat_map(|s| s.unsafe_triangles.iter().copied())
        .collect();
    let global = |v: u32| if v == GHOST { GHOST } else { ids[v as usize] };
    let keep = |v: [u32; 3]| {
        if v.contains(&GHOST) {
            return true;
        }
        let s = v.map(|v| strip_of(keys, points[v as usize]));
        s[0] != s[1] || s[1] != s[2] || unsafe_triangles.contains(&canonical(v))
    };
    Some(
        (0..mesh.triangles)
            .map(|t| [3 * t, 3 * t + 1, 3 * t + 2].map(|e| global(mesh.org(e))))
            .filter(|&v| keep(v))
            .collect(),
    )
}

/// The final checks and `vinfo` of the slots the merge wrote: each of their half-edges'
/// twins points back and starts where it ends, and each of their vertices gets an
/// outgoing half-edge among them (every border vertex is one of theirs, and so is every
/// vertex whose link was in a moved triangle).
fn check_and_link(mesh: &Mesh, vinfo: &mut [u32], touched: &[u32]) -> bool {
    for &t in touched {
        for e in 3 * t..3 * t + 3 {
            let w = mesh.twin(e);
            if w == NONE || w >= 3 * mesh.triangles || mesh.twin(w) != e {
                return false;
            }
            if mesh.org(w) != mesh.org(next(e)) {
                return false;
            }
            let v = mesh.org(e);
            if v != GHOST {
                vinfo[v as usize] = e;
            }
        }
    }
    true
}
