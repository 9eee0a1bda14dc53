//! A bad triangle's surroundings, copied as its petal's candidates (`placement.rs`)
//! need them, so that each triangle is read from the mesh and has its circumdisk computed
//! once for all the candidates. A candidate's cavity (the triangles whose circumdisk holds
//! it, flooded from the bad triangle across non-segment edges) is walked on the copy,
//! which grows by the triangles across the edges the walk reaches first; the candidates
//! share most of their cavities, and on the GSHHG coastlines and the lake district a
//! region holds 9 to 11 triangles on average, 35 at most.
//!
//! The judging is in floating point: it is a choice among candidates, never a change to
//! the mesh (insertion finds the chosen point's cavity again, exactly). Compared with a
//! walk on the mesh by exact predicates, a candidate can only be judged differently
//! where it lies within rounding of a circumcircle (`tests`: the same outcomes on random
//! meshes).

use crate::geom::intersect::dist2;
use crate::topo::mesh::{tri, Mesh};

/// Triangles a region holds at most (a candidate whose cavity reaches past them is
/// refused); at most 64, a cavity's marks being the bits of a `u64`.
const REGION: usize = 48;
/// A link: the edge is a segment or on the hull (a cavity stops there).
const SEGMENT: u8 = 0xFF;
/// A link: the neighbour cannot be copied (the region is full, or its circumdisk is not
/// finite); a candidate whose cavity reaches it is refused.
const UNKNOWN: u8 = 0xFD;
/// A link not looked at yet.
const UNRESOLVED: u8 = 0xFC;

/// Where a region's triangles come from: the mesh, the vertices' coordinates, and which
/// edges stop a cavity (segments, and the hull's edges).
pub(crate) struct Around<'a, 'w, A, S> {
    pub(crate) mesh: &'a Mesh<'w>,
    pub(crate) at: A,
    pub(crate) is_segment: S,
}

/// The circumdisk of `a b c`: its centre and squared radius (not finite for a flat
/// triangle).
pub(crate) fn circumdisk(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> ([f64; 2], f64) {
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let d = 2.0 * (bx * cy - by * cx);
    let (ox, oy) = ((cy * b2 - by * c2) / d, (bx * c2 - cx * b2) / d);
    ([a[0] + ox, a[1] + oy], ox * ox + oy * oy)
}

/// What inserting a candidate would make, as far as its cavity shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Outcome {
    /// New triangles below the bound.
    pub(crate) bad: u32,
    /// The squared length of the shortest new edge.
    pub(crate) near2: f64,
}

/// The copied triangles (see the module docs). Per triangle: its corners, its edges'
/// squared lengths, its circumdisk, and per edge `i` (from corner `i` to `i + 1`,
/// half-edge `3 t + i`) the region triangle across it, or [`SEGMENT`], [`UNKNOWN`],
/// [`UNRESOLVED`]. Kept between bad triangles (about 6 KB, so not on the stack of each).
pub(crate) struct Region {
    corners: heapless::Vec<[[f64; 2]; 3], REGION>,
    /// Squared edge lengths, edge `i` from corner `i` to `i + 1`.
    lengths: heapless::Vec<[f64; 3], REGION>,
    disks: heapless::Vec<([f64; 2], f64), REGION>,
    links: heapless::Vec<[u8; 3], REGION>,
    /// The mesh's triangles, by region index.
    ids: heapless::Vec<u32, REGION>,
    /// The region's vertices (the first triangle's three, then at most one per triangle
    /// copied) and their coordinates.
    vids: heapless::Vec<u32, { REGION + 2 }>,
    verts: heapless::Vec<[f64; 2], { REGION + 2 }>,
}

impl Region {
    /// An empty region.
    pub(crate) fn new() -> Region {
        Region {
            corners: heapless::Vec::new(),
            lengths: heapless::Vec::new(),
            disks: heapless::Vec::new(),
            links: heapless::Vec::new(),
            ids: heapless::Vec::new(),
            vids: heapless::Vec::new(),
            verts: heapless::Vec::new(),
        }
    }

    /// Starts a region at triangle `t` (its neighbours are copied as candidates'
    /// cavities reach them).
    pub(crate) fn start<A, S>(&mut self, around: &Around<'_, '_, A, S>, t: u32)
    where
        A: Fn(u32) -> [f64; 2],
    {
        let (mesh, at) = (around.mesh, &around.at);
        self.corners.clear();
        self.lengths.clear();
        self.disks.clear();
        self.links.clear();
        self.ids.clear();
        self.vids.clear();
        self.verts.clear();
        let vs = [3 * t, 3 * t + 1, 3 * t + 2].map(|h| mesh.org(h));
        let c = vs.map(at);
        for (v, p) in vs.into_iter().zip(c) {
            let _ = self.vids.push(v);
            let _ = self.verts.push(p);
        }
        self.add(t, c, circumdisk(c[0], c[1], c[2]));
    }

    /// The link across edge `j` of region triangle `k`, copying the triangle there.
    fn resolve<A, S>(&mut self, around: &Around<'_, '_, A, S>, k: usize, j: usize) -> u8
    where
        A: Fn(u32) -> [f64; 2],
        S: Fn(u32) -> bool,
    {
        let e = 3 * self.ids[k] + j as u32;
        let link = if (around.is_segment)(e) {
            SEGMENT
        } else {
            let c = self.corners[k];
            self.across(around, around.mesh.twin(e), [c[(j + 1) % 3], c[j]])
        };
        self.links[k][j] = link;
        link
    }

    /// Appends triangle `t` with its corners and circumdisk (there is room).
    fn add(&mut self, t: u32, corners: [[f64; 2]; 3], disk: ([f64; 2], f64)) {
        let _ = self.corners.push(corners);
        let _ = self
            .lengths
            .push([0, 1, 2].map(|i| dist2(corners[i], corners[(i + 1) % 3])));
        let _ = self.disks.push(disk);
        let _ = self.links.push([UNRESOLVED; 3]);
        let _ = self.ids.push(t);
    }

    /// The link across to half-edge `f` (of a triangle that is no ghost; it runs from
    /// `ends[0]` to `ends[1]`): the index of its triangle, copied now if its circumdisk
    /// meets `within`.
    fn across<A, S>(&mut self, around: &Around<'_, '_, A, S>, f: u32, ends: [[f64; 2]; 2]) -> u8
    where
        A: Fn(u32) -> [f64; 2],
    {
        let n = tri(f);
        if let Some(k) = self.ids.iter().position(|&m| m == n) {
            return k as u8;
        }
        let w = around.mesh.apex(f);
        let pw = (around.at)(w);
        let j = (f - 3 * n) as usize;
        let mut c = [pw; 3];
        c[j] = ends[0];
        c[(j + 1) % 3] = ends[1];
        let (centre, r2) = circumdisk(c[0], c[1], c[2]);
        if !r2.is_finite() || !centre.iter().all(|v| v.is_finite()) || self.ids.is_full() {
            return UNKNOWN;
        }
        self.add(n, c, (centre, r2));
        if !self.vids.contains(&w) {
            let _ = self.vids.push(w);
            let _ = self.verts.push(pw);
        }
        (self.ids.len() - 1) as u8
    }

    /// The circumdisk of the triangle the region grew from.
    pub(crate) fn first_disk(&self) -> ([f64; 2], f64) {
        self.disks[0]
    }

    /// Is every vertex copied so far at least `sqrt(r2)` from `x`? The vertex nearest a
    /// point becomes its neighbour, on its cavity's border, so (unless a segment hides
    /// it) a point failing this makes a new edge shorter than that, found without
    /// walking its cavity.
    pub(crate) fn clear_of(&self, x: [f64; 2], r2: f64) -> bool {
        self.verts.iter().all(|&p| dist2(p, x) >= r2)
    }

    /// What inserting `x` (in the first triangle's circumdisk) would make: its cavity,
    /// flooded from the first triangle across non-segment edges to those whose
    /// circumdisk holds it, and the triangles `x` makes with its border, those below the
    /// bound being those whose smallest angle has `sin^2 < 1 - cos2`. `None` when the
    /// cavity reaches a triangle not copied, a border edge does not see `x`, `x`
    /// encroaches a border segment (by the diametral lens `lens`, as refinement), or
    /// `hopeless` holds for the outcome so far (asked after each border edge: `bad`
    /// only grows and `near2` only shrinks as the border is walked).
    pub(crate) fn evaluate<A, S>(
        &mut self,
        around: &Around<'_, '_, A, S>,
        x: [f64; 2],
        cos2: f64,
        lens: f64,
        hopeless: &impl Fn(&Outcome) -> bool,
    ) -> Option<Outcome>
    where
        A: Fn(u32) -> [f64; 2],
        S: Fn(u32) -> bool,
    {
        let sin2 = 1.0 - cos2;
        let mut inside: u64 = 1;
        let mut order: heapless::Vec<u8, REGION> = heapless::Vec::new();
        let _ = order.push(0);
        let mut out = Outcome {
            bad: 0,
            near2: f64::INFINITY,
        };
        let mut i = 0;
        while i < order.len() {
            let k = usize::from(order[i]);
            i += 1;
            for j in 0..3 {
                let mut link = self.links[k][j];
                if link == UNRESOLVED {
                    link = self.resolve(around, k, j);
                }
                match link {
                    UNKNOWN => return None,
                    SEGMENT => {}
                    n if inside & (1 << n) != 0 => continue,
                    n => {
                        let (centre, r2) = self.disks[usize::from(n)];
                        if dist2(centre, x) < r2 {
                            inside |= 1 << n;
                            let _ = order.push(n);
                            continue;
                        }
                    }
                }
                let c = &self.corners[k];
                let (pu, pv) = (c[j], c[(j + 1) % 3]);
                // The new triangle `u v x`: its smallest angle lies between its two
                // longer edges, `sin = 2A / (|a| |b|)` ([`sin2_min`], without dividing).
                let area2 = (pv[0] - pu[0]) * (x[1] - pu[1]) - (pv[1] - pu[1]) * (x[0] - pu[0]);
                if area2 <= 0.0 || (link == SEGMENT && encroaches(pu, pv, x, lens)) {
                    return None;
                }
                let (uv, du, dv) = (self.lengths[k][j], dist2(pu, x), dist2(pv, x));
                let least = uv.min(du).min(dv);
                let prod = if least == uv {
                    du * dv
                } else if least == du {
                    uv * dv
                } else {
                    uv * du
                };
                // Every border vertex starts a border edge: its origin's distance is
                // enough.
                out.near2 = out.near2.min(du);
                out.bad += u32::from(area2 * area2 < sin2 * prod);
                if hopeless(&out) {
                    return None;
                }
            }
        }
        Some(out)
    }
}

/// Is `w` inside the diametral lens (or circle, `lens < 0`) of `u - v`?
pub(crate) fn encroaches(pu: [f64; 2], pv: [f64; 2], pw: [f64; 2], lens: f64) -> bool {
    let (a, b) = (
        [pu[0] - pw[0], pu[1] - pw[1]],
        [pv[0] - pw[0], pv[1] - pw[1]],
    );
    let dot = a[0] * b[0] + a[1] * b[1];
    if dot >= 0.0 {
        return false;
    }
    lens < 0.0 || dot * dot >= lens * (a[0] * a[0] + a[1] * a[1]) * (b[0] * b[0] + b[1] * b[1])
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::build::delaunay::{build, sort_order};
    use crate::geom::predicates::in_circle;
    use crate::output::Quiet;
    use crate::topo::mesh::GHOST;
    use std::vec;
    use std::vec::Vec;

    pub(crate) const COS2_30: f64 = 0.75;
    pub(crate) const LENS_30: f64 = 0.25;

    /// The Delaunay triangulation of `pts`, handed to `f`.
    pub(crate) fn with_mesh(pts: &[[f64; 2]], f: impl FnOnce(&Mesh)) {
        let n = pts.len();
        let mut he = vec![[0u32; 2]; 6 * n];
        let mut vinfo = vec![0u32; n];
        sort_order(pts, he.as_flattened_mut());
        let mut mesh = Mesh::new(&mut he);
        build(pts, &mut mesh, &mut vinfo, &Quiet).unwrap();
        f(&mesh);
    }

    /// The triangle with vertices `abc` (input indices, in any rotation).
    pub(crate) fn find(mesh: &Mesh, abc: [u32; 3]) -> u32 {
        (0..mesh.triangles)
            .find(|&t| {
                let v = [mesh.org(3 * t), mesh.org(3 * t + 1), mesh.org(3 * t + 2)];
                (0..3).any(|r| v == [abc[r], abc[(r + 1) % 3], abc[(r + 2) % 3]])
            })
            .expect("the triangle is in the mesh")
    }

    /// Hull edges stop cavities in these meshes (they have no constraints).
    pub(crate) fn hull<'m>(mesh: &'m Mesh<'_>) -> impl Fn(u32) -> bool + 'm {
        |e: u32| mesh.is_ghost(e / 3) || mesh.apex(mesh.twin(e)) == GHOST
    }

    /// The outcome by walking the mesh with exact predicates (the reference).
    fn walked(mesh: &Mesh, pts: &[[f64; 2]], t: u32, x: [f64; 2]) -> Option<Outcome> {
        let at = |v: u32| pts[v as usize];
        let is_segment = hull(mesh);
        let mut cavity = vec![t];
        let mut out = Outcome {
            bad: 0,
            near2: f64::INFINITY,
        };
        let mut i = 0;
        while i < cavity.len() {
            let t = cavity[i];
            i += 1;
            for e in 3 * t..3 * t + 3 {
                let (u, v) = (mesh.org(e), mesh.dst(e));
                let segment = is_segment(e);
                if !segment {
                    let f = mesh.twin(e);
                    if cavity.contains(&tri(f)) {
                        continue;
                    }
                    if in_circle(at(v), at(u), at(mesh.apex(f)), x) {
                        cavity.push(tri(f));
                        continue;
                    }
                }
                let s = sin2_min(at(u), at(v), x);
                if s == 0.0 || (segment && encroaches(at(u), at(v), x, LENS_30)) {
                    return None;
                }
                out.near2 = out.near2.min(dist2(at(u), x)).min(dist2(at(v), x));
                out.bad += u32::from(s < 1.0 - COS2_30);
            }
        }
        Some(out)
    }

    /// A small generator (xorshift), for reproducible meshes.
    fn noise(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn sin2_min_is_the_smallest_angle() {
        // A 30-60-90 triangle: sin^2 30 = 1/4.
        let s = sin2_min([0.0, 0.0], [3f64.sqrt(), 0.0], [0.0, 1.0]);
        assert!((s - 0.25).abs() < 1e-12, "{s}");
        // Equilateral: 3/4.
        let s = sin2_min([0.0, 0.0], [1.0, 0.0], [0.5, 0.75f64.sqrt()]);
        assert!((s - 0.75).abs() < 1e-12, "{s}");
        // Clockwise or flat: 0.
        assert_eq!(sin2_min([0.0, 0.0], [0.0, 1.0], [1.0, 0.0]), 0.0);
        assert_eq!(sin2_min([0.0, 0.0], [1.0, 0.0], [2.0, 0.0]), 0.0);
    }

    /// `sin^2` of the smallest angle of triangle `a b c`; 0 when it is not counter-clockwise.
    pub(crate) fn sin2_min(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
        let area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if area2 <= 0.0 {
            return 0.0;
        }
        let (x, y, z) = (dist2(a, b), dist2(b, c), dist2(c, a));
        // The smallest angle lies between the two longer edges: sin = 2A / (|u| |w|).
        let least = x.min(y).min(z);
        let prod = if least == x {
            y * z
        } else if least == y {
            x * z
        } else {
            x * y
        };
        area2 * area2 / prod
    }

    /// A skinny triangle 0 1 2 (its short edge 0 - 1) in a ring of far points.
    pub(crate) const SKINNY_IN_RING: [[f64; 2]; 7] = [
        [0.0, 0.0],
        [1.0, 0.0],
        [0.5, 4.0],
        [-6.0, -6.0],
        [7.0, -6.0],
        [7.0, 9.0],
        [-6.0, 9.0],
    ];

    #[test]
    fn evaluate_counts_the_cavity_triangles_below_the_bound() {
        let pts = SKINNY_IN_RING;
        with_mesh(&pts, |mesh| {
            let at = |v: u32| pts[v as usize];
            let t = find(mesh, [0, 1, 2]);
            let mut r = Region::new();
            let around = Around {
                mesh,
                at,
                is_segment: hull(mesh),
            };
            r.start(&around, t);
            // Its circumcenter (0.5, 1.97) is in its own triangle, 1.97 from all three.
            let cc = [0.5, (16.0 - 0.25) / 8.0];
            let mut eval = |x, hopeless: &dyn Fn(&Outcome) -> bool| {
                r.evaluate(&around, x, COS2_30, LENS_30, &|o: &Outcome| hopeless(o))
            };
            let o = eval(cc, &|_| false).unwrap();
            assert!((o.near2 - dist2(cc, pts[0])).abs() < 1e-9, "{o:?}");
            // The new triangles with 0 - 1 (seen from 1.97 above: fine) and with the
            // long edges out to the ring; with 1 - 2 and 2 - 0 from inside their
            // lenses at least one is below 30 degrees.
            assert!(o.bad >= 1 && o.bad < 8, "{o:?}");
            assert_eq!(Some(o), walked(mesh, &pts, t, cc));
            // Refused: a vertex nearer than asked, or more bad triangles than allowed.
            assert!(eval(cc, &|o| o.near2 < 5.0).is_none());
            assert!(eval(cc, &|k| k.bad >= o.bad).is_none());
        });
    }

    #[test]
    fn outcomes_are_those_of_the_exact_walk_on_random_meshes() {
        // Points in each triangle's circumdisk, judged on the
        // region and by walking the mesh with exact predicates: the same outcomes (and
        // None for the same points), and `clear_of` the shortest new edge; a region
        // kept for all a triangle's points, as the petal's candidates share one.
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut compared = 0;
        for _ in 0..20 {
            let pts: Vec<[f64; 2]> = (0..60)
                .map(|_| [noise(&mut seed) * 100.0, noise(&mut seed) * 100.0])
                .collect();
            with_mesh(&pts, |mesh| {
                let at = |v: u32| pts[v as usize];
                let mut r = Region::new();
                for t in 0..mesh.triangles {
                    if mesh.is_ghost(t) {
                        continue;
                    }
                    let c = [3 * t, 3 * t + 1, 3 * t + 2].map(|h| at(mesh.org(h)));
                    let (centre, r2) = circumdisk(c[0], c[1], c[2]);
                    let radius = libm::sqrt(r2);
                    let around = Around {
                        mesh,
                        at,
                        is_segment: hull(mesh),
                    };
                    r.start(&around, t);
                    for _ in 0..8 {
                        let x = [
                            centre[0] + (2.0 * noise(&mut seed) - 1.0) * radius,
                            centre[1] + (2.0 * noise(&mut seed) - 1.0) * radius,
                        ];
                        if dist2(x, centre) >= r2 * 0.999 {
                            continue;
                        }
                        let want = walked(mesh, &pts, t, x);
                        let got = r.evaluate(&around, x, COS2_30, LENS_30, &|_| false);
                        assert_eq!(got, want, "triangle {t}, x {x:?}");
                        if let Some(o) = got {
                            assert!(r.clear_of(x, o.near2), "triangle {t}, x {x:?}");
                            assert!(!r.clear_of(x, o.near2 * (1.0 + 1e-12)), "{t}, {x:?}");
                        }
                        compared += 1;
                    }
                }
            });
        }
        assert!(compared > 5000, "{compared}");
    }
}
