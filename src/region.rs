//! A bad triangle's surroundings, copied once so that its petal's candidates
//! (`placement.rs`) are judged without reading the mesh: the triangles around it whose
//! circumdisks meet the disk holding every candidate. Every candidate's cavity (the
//! triangles whose circumdisk holds it, flooded from the bad triangle across non-segment
//! edges) lies among them, so each candidate is judged by walking a few dozen local
//! triangles instead of the mesh, with its circumdisks computed once for all candidates.
//!
//! The judging is in floating point: it is a choice among candidates, never a change to
//! the mesh (insertion finds the chosen point's cavity again, exactly). Compared with a
//! walk on the mesh by exact predicates, a candidate can only be judged differently
//! where it lies within rounding of a circumcircle (`tests`: the same outcomes on random
//! meshes).

use crate::intersect::dist2;
use crate::mesh::{tri, Mesh};
use crate::refine::encroaches;

/// Triangles a region holds at most (a candidate whose cavity reaches past them is
/// refused); at most 64, a cavity's marks being the bits of a `u64`. On the GSHHG
/// coastlines and the lake district a region has about 11 triangles.
const REGION: usize = 48;
/// The relative margin on the squared sum of radii with which two disks are taken to
/// meet (for the rounding of their centres).
const MEET_MARGIN: f64 = 1e-9;
/// A link: the edge is a segment or on the hull (a cavity stops there).
const SEGMENT: u8 = 0xFF;
/// A link: the neighbour's circumdisk misses the candidates' disk, so no candidate's
/// cavity crosses the edge.
const OUTSIDE: u8 = 0xFE;
/// A link: the neighbour was not copied (the region is full, or its circumdisk is not
/// finite); a candidate whose cavity reaches it is refused.
const UNKNOWN: u8 = 0xFD;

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

/// The copied triangles (see the module docs). Per triangle: its corners, its
/// circumdisk, and per edge `i` (from corner `i` to `i + 1`, half-edge `3 t + i`) the
/// region triangle across it, or [`SEGMENT`], [`OUTSIDE`], [`UNKNOWN`]. Kept between
/// bad triangles (a few kilobytes, so not on the stack of each).
pub(crate) struct Region {
    corners: heapless::Vec<[[f64; 2]; 3], REGION>,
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
            disks: heapless::Vec::new(),
            links: heapless::Vec::new(),
            ids: heapless::Vec::new(),
            vids: heapless::Vec::new(),
            verts: heapless::Vec::new(),
        }
    }

    /// Copies the surroundings of triangle `t` for candidates within the disk `within`
    /// (centre, radius): flooding from `t` across edges that are not segments
    /// (`is_segment`, which holds for hull edges), the triangles whose circumdisk meets
    /// it, up to [`REGION`].
    pub(crate) fn gather(
        &mut self,
        mesh: &Mesh,
        at: &impl Fn(u32) -> [f64; 2],
        is_segment: &impl Fn(u32) -> bool,
        t: u32,
        within: ([f64; 2], f64),
    ) {
        self.corners.clear();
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
        let mut i = 0;
        while i < self.ids.len() {
            let c = self.corners[i];
            let mut links = [UNKNOWN; 3];
            for (j, link) in links.iter_mut().enumerate() {
                let e = 3 * self.ids[i] + j as u32;
                *link = if is_segment(e) {
                    SEGMENT
                } else {
                    self.across(mesh, at, mesh.twin(e), [c[(j + 1) % 3], c[j]], within)
                };
            }
            self.links[i] = links;
            i += 1;
        }
    }

    /// Appends triangle `t` with its corners and circumdisk (there is room).
    fn add(&mut self, t: u32, corners: [[f64; 2]; 3], disk: ([f64; 2], f64)) {
        let _ = self.corners.push(corners);
        let _ = self.disks.push(disk);
        let _ = self.links.push([UNKNOWN; 3]);
        let _ = self.ids.push(t);
    }

    /// The link across to half-edge `f` (of a triangle that is no ghost; it runs from
    /// `ends[0]` to `ends[1]`): the index of its triangle, copied now if its circumdisk
    /// meets `within`.
    fn across(
        &mut self,
        mesh: &Mesh,
        at: &impl Fn(u32) -> [f64; 2],
        f: u32,
        ends: [[f64; 2]; 2],
        within: ([f64; 2], f64),
    ) -> u8 {
        let n = tri(f);
        if let Some(k) = self.ids.iter().position(|&m| m == n) {
            return k as u8;
        }
        let w = mesh.apex(f);
        let pw = at(w);
        let j = (f - 3 * n) as usize;
        let mut c = [pw; 3];
        c[j] = ends[0];
        c[(j + 1) % 3] = ends[1];
        let (centre, r2) = circumdisk(c[0], c[1], c[2]);
        if !r2.is_finite() || !centre.iter().all(|v| v.is_finite()) {
            return UNKNOWN;
        }
        let reach = libm::sqrt(r2) + within.1;
        if dist2(centre, within.0) > reach * reach * (1.0 + MEET_MARGIN) {
            return OUTSIDE;
        }
        if self.ids.is_full() {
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

    /// The squared distance from `x` to the region's nearest vertex. The vertex nearest
    /// a point becomes its neighbour, on its cavity's border, so unless a segment hides
    /// it this is the outcome's `near2`, found without walking the cavity.
    pub(crate) fn nearest2(&self, x: [f64; 2]) -> f64 {
        self.verts
            .iter()
            .fold(f64::INFINITY, |m, &p| m.min(dist2(p, x)))
    }

    /// What inserting `x` (in the first triangle's circumdisk) would make: its cavity,
    /// flooded from the first triangle across non-segment edges to those whose
    /// circumdisk holds it, and the triangles `x` makes with its border, those below the
    /// bound being those whose smallest angle has `sin^2 < 1 - cos2`. `None` when the
    /// cavity reaches a triangle not copied, a border edge does not see `x`, `x`
    /// encroaches a border segment (by the diametral lens `lens`, as refinement), or
    /// `hopeless` holds for the outcome so far (asked after each border edge: `bad`
    /// only grows and `near2` only shrinks as the border is walked).
    pub(crate) fn evaluate(
        &self,
        x: [f64; 2],
        cos2: f64,
        lens: f64,
        hopeless: &impl Fn(&Outcome) -> bool,
    ) -> Option<Outcome> {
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
            let c = &self.corners[k];
            for j in 0..3 {
                let link = self.links[k][j];
                match link {
                    UNKNOWN => return None,
                    SEGMENT | OUTSIDE => {}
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
                let (pu, pv) = (c[j], c[(j + 1) % 3]);
                let s = sin2_min(pu, pv, x);
                if s == 0.0 || (link == SEGMENT && encroaches(pu, pv, x, lens)) {
                    return None;
                }
                out.near2 = out.near2.min(dist2(pu, x)).min(dist2(pv, x));
                out.bad += u32::from(s < sin2);
                if hopeless(&out) {
                    return None;
                }
            }
        }
        Some(out)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::delaunay::{build, sort_order};
    use crate::mesh::GHOST;
    use crate::predicates::in_circle;
    use crate::Quiet;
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
        build(pts, &mut mesh, &mut vinfo, &mut Quiet).unwrap();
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
            r.gather(mesh, &at, &hull(mesh), t, ([0.5, 2.0], 3.0));
            // Its circumcenter (0.5, 1.97) is in its own triangle, 1.97 from all three.
            let cc = [0.5, (16.0 - 0.25) / 8.0];
            let eval = |x, hopeless: &dyn Fn(&Outcome) -> bool| {
                r.evaluate(x, COS2_30, LENS_30, &|o: &Outcome| hopeless(o))
            };
            let o = eval(cc, &|_| false).unwrap();
            assert!((o.near2 - dist2(cc, pts[0])).abs() < 1e-9, "{o:?}");
            assert!((r.nearest2(cc) - o.near2).abs() < 1e-9);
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
        // Every triangle's candidates in a disk about its shortest edge, judged on the
        // region and by walking the mesh with exact predicates: the same outcomes (and
        // None for the same points), and `nearest2` the shortest new edge.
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
                    r.gather(mesh, &at, &hull(mesh), t, (centre, radius));
                    for _ in 0..8 {
                        let x = [
                            centre[0] + (2.0 * noise(&mut seed) - 1.0) * radius,
                            centre[1] + (2.0 * noise(&mut seed) - 1.0) * radius,
                        ];
                        if dist2(x, centre) >= r2 * 0.999 {
                            continue;
                        }
                        let want = walked(mesh, &pts, t, x);
                        let got = r.evaluate(x, COS2_30, LENS_30, &|_| false);
                        assert_eq!(got, want, "triangle {t}, x {x:?}");
                        if let Some(o) = got {
                            assert_eq!(r.nearest2(x), o.near2, "triangle {t}, x {x:?}");
                        }
                        compared += 1;
                    }
                }
            });
        }
        assert!(compared > 5000, "{compared}");
    }
}
