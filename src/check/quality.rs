//! The quality checker: a refined mesh against the same input triangulated without
//! refinement (docs/refinement.md). It looks only at the input, the options and the
//! two outputs. [`check_quality`] checks, after everything [`super::check_mesh`] checks:
//! 1. the crossings are the unrefined mesh's (bit for bit, first), every later added point
//!    is a refinement point;
//! 2. the domain's area is the unrefined mesh's (relative tolerance [`AREA_TOLERANCE`]);
//! 3. every refinement point lies in the unrefined domain (closed: on its boundary is
//!    fine; a removed islet gets none) — within [`NEAR`] of it for a point nudged off a
//!    convex-hull edge to keep the hull convex;
//! 4. with input heights, every refinement point's z is on the piecewise-linear surface
//!    of the unrefined mesh (all of it, removed triangles too), within [`Z_TOLERANCE`];
//!    without, z is NaN;
//! 5. with regions in the output, every refined triangle's region id and depth are those
//!    of an unrefined triangle containing its centroid (for a sliver thinner than
//!    rounding, the distance of 3., also of one within that distance of it: split points
//!    on a ring edge are rounded to either side of it);
//!
//! and it measures the criteria ([`QualityReport`]): per triangle its smallest angle and
//! area against [`Quality`]'s bounds, and whether the smallest angle is *input-limited* by
//! the checkable rule (the spec's rule (a)): both edges at its vertex lie on segments
//! (pieces of a ring's or breakline's chain, or convex-hull edges).
//! [`QualityReport::agrees_with`] holds the counts against the run's [`Summary`].

use alloc::boxed::Box;
use alloc::vec::Vec;
use core::ops::RangeInclusive;

use super::{check_mesh_facts, key, Facts, Violation};
use crate::error::Error;
use crate::geom::predicates::{orient, Orientation};
use crate::input::Input;
use crate::options::{Domain, Options, Quality};
use crate::output::{Mesh, Steiner, Summary};
use crate::triangulate::triangulate;

/// Relative tolerance of the domain's area (refined against unrefined).
pub const AREA_TOLERANCE: f64 = 1e-9;
/// Tolerance of a refinement point's height, relative to the largest input height (and
/// absolute below 1).
pub const Z_TOLERANCE: f64 = 1e-9;
/// How far (relative to the mesh's extent) a refinement point may lie outside the
/// unrefined domain, or a centroid outside the unrefined mesh: points put on a
/// convex-hull edge may be nudged an ulp outward to keep the hull convex.
pub const NEAR: f64 = 1e-12;
/// The relative margin by which an angle or area counts as surely meeting (or surely
/// failing) a bound: the core's float tests and this checker's differ in rounding.
pub const MARGIN: f64 = 1e-9;

/// What [`check_quality`] found wrong.
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs)]
pub enum QualityViolation {
    /// The refined mesh fails [`super::check_mesh`].
    Mesh(Violation),
    /// The same input without refinement failed (nothing to compare with).
    Unrefined(Error),
    /// The unrefined mesh fails [`super::check_mesh`].
    UnrefinedMesh(Violation),
    /// Added point `steiner` is not the unrefined mesh's crossing of the same number, or
    /// a crossing follows the unrefined mesh's crossings.
    Crossings { steiner: usize },
    /// The domain's area changed.
    AreaChanged { before: f64, after: f64 },
    /// Refinement point `steiner` lies outside the unrefined domain (in a removed region).
    OutsideDomain { steiner: usize, point: [f64; 2] },
    /// Refinement point `steiner`'s height is not on the unrefined surface.
    HeightOffSurface {
        steiner: usize,
        z: f64,
        expected: f64,
    },
    /// Refined triangle `triangle`'s region or depth is not the unrefined mesh's there.
    RegionChanged {
        triangle: usize,
        got: (u32, u32),
        expected: Vec<(u32, u32)>,
    },
    /// The run's summary disagrees with what the checker counted.
    Counts {
        what: &'static str,
        summary: Box<Summary>,
        report: Box<QualityReport>,
    },
}

impl From<Violation> for QualityViolation {
    fn from(v: Violation) -> Self {
        QualityViolation::Mesh(v)
    }
}

/// The criteria measured on a refined mesh. "Surely" below a bound is below it by more
/// than [`MARGIN`]; "maybe" is below it by less (or just above it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QualityReport {
    /// Output triangles.
    pub triangles: usize,
    /// Refinement points (added points after the crossings).
    pub refined: usize,
    /// The domain's area before refinement.
    pub area_before: f64,
    /// The domain's area after refinement.
    pub area_after: f64,
    /// The smallest angle of any output triangle, in degrees (0 with no triangles).
    pub min_angle_deg: f64,
    /// Triangles surely failing a criterion (angle or area).
    pub failing: usize,
    /// Triangles surely or maybe failing a criterion.
    pub failing_maybe: usize,
    /// Triangles surely below the angle bound whose smallest angle is input-limited by
    /// rule (a) between two pieces of segments' chains (or hull edges), and surely within
    /// the area bound (the core counts each in `left_input_angle`).
    pub input_angle: usize,
    /// Triangles surely failing a criterion that rule (a) does not explain: surely below
    /// the angle bound with an angle not input-limited by (a) even counting every edge
    /// within rounding of a segment, or surely above the area bound. A sliver whose
    /// smallest angle lies between a chain's piece and an edge within an ulp of the
    /// segment beside it is neither: the core may count it in `left_input_angle` or, as a
    /// split impossible in doubles, in `left_unsplit`.
    pub unexplained: usize,
    /// Triangles surely above the area bound.
    pub over_area: usize,
}

impl QualityReport {
    /// Holds the counts against the run's `summary` (made with `quality`):
    /// - `refined` and the smallest angle are the summary's;
    /// - the triangles the summary leaves failing (`left_input_angle + left_budget +
    ///   left_unsplit`) are between those surely and maybe failing;
    /// - every triangle rule (a) explains is in `left_input_angle`, and every one it does
    ///   not is in `left_budget`, `left_unsplit`, or the rest of `left_input_angle` (the
    ///   spec's rule (b), which the output cannot show);
    /// - `left_budget` only with a budget ([`Quality::max_steiner`]), which is never
    ///   exceeded;
    /// - without refinement ([`Quality::is_on`] false) all of these are 0.
    pub fn agrees_with(
        &self,
        summary: &Summary,
        quality: &Quality,
    ) -> Result<(), QualityViolation> {
        let bad = |what| {
            Err(QualityViolation::Counts {
                what,
                summary: Box::new(*summary),
                report: Box::new(*self),
            })
        };
        let s = summary;
        if s.refined != self.refined {
            return bad("refined");
        }
        if s.refined > quality.max_steiner.unwrap_or(usize::MAX) {
            return bad("refined > max_steiner");
        }
        if s.triangles != self.triangles {
            return bad("triangles");
        }
        if !quality.is_on() {
            // No refinement: nothing added or counted, no smallest angle reported.
            let none = s.refined == 0
                && s.min_angle_deg == 0.0
                && s.left_input_angle + s.left_budget + s.left_unsplit == 0;
            return if none {
                Ok(())
            } else {
                bad("counts without refinement")
            };
        }
        if (s.min_angle_deg - self.min_angle_deg).abs() > 1e-9 * self.min_angle_deg.max(1.0) {
            return bad("min_angle_deg");
        }
        let left = s.left_input_angle + s.left_budget + s.left_unsplit;
        if left < self.failing {
            return bad("fewer triangles left failing than surely fail");
        }
        if left > self.failing_maybe {
            return bad("more triangles left failing than fail");
        }
        if s.left_input_angle < self.input_angle {
            return bad("left_input_angle misses input-limited triangles (rule a)");
        }
        if self.unexplained
            > s.left_budget + s.left_unsplit + (s.left_input_angle - self.input_angle)
        {
            return bad("unexplained triangles below the criteria");
        }
        if s.left_budget > 0 && quality.max_steiner.is_none() {
            return bad("left_budget without a budget");
        }
        Ok(())
    }
}

/// The options of the same run without refinement.
fn unrefined(options: &Options) -> Options<'static> {
    Options {
        quality: Quality::OFF,
        steiner_capacity: 0,
        regions: true,
        observer: None,
        ..*options
    }
}

/// Checks `mesh`, the result of `triangulate(input, options)` (with or without
/// `regions`) with refinement, against `input` triangulated without it
/// (the module documentation lists what is checked), and measures the criteria.
pub fn check_quality(
    input: &Input,
    options: &Options,
    mesh: &Mesh,
) -> Result<QualityReport, QualityViolation> {
    let facts = check_mesh_facts(input, options, &mesh.triangles, &mesh.steiner)?;
    let base = unrefined(options);
    let before = triangulate(input, &base).map_err(QualityViolation::Unrefined)?;
    check_mesh_facts(input, &base, &before.triangles, &before.steiner)
        .map_err(QualityViolation::UnrefinedMesh)?;
    // The whole unrefined triangulation (the surface the heights come from).
    let all = Options {
        domain: Domain::ConvexHull,
        keep_islets: true,
        ..base
    };
    let whole = triangulate(input, &all).map_err(QualityViolation::Unrefined)?;

    // 1.
    let k0 = before.steiner.len();
    if mesh.steiner.len() < k0 {
        return Err(QualityViolation::Crossings {
            steiner: mesh.steiner.len(),
        });
    }
    for (k, s) in mesh.steiner.iter().enumerate() {
        let ok = if k < k0 {
            same_point(s, &before.steiner[k]) && same_point(s, &whole.steiner[k])
        } else {
            s.segments[1] == u32::MAX
        };
        if !ok || whole.steiner.len() != k0 {
            return Err(QualityViolation::Crossings { steiner: k });
        }
    }
    let n = input.points.len();
    let old_pos: Vec<[f64; 2]> = input
        .points
        .iter()
        .copied()
        .chain(before.steiner.iter().map(|s| s.point))
        .collect();
    let pos = &facts.pos;

    // 2.
    let area_before: f64 = before.triangles.iter().map(|t| area(&old_pos, t)).sum();
    let area_after: f64 = mesh.triangles.iter().map(|t| area(pos, t)).sum();
    let whole_area: f64 = whole.triangles.iter().map(|t| area(&old_pos, t)).sum();
    // A point put on the domain's boundary is rounded to a double (and on the hull moved
    // outwards by an ulp or two to keep it convex): each bends the boundary by a few ulps
    // of the coordinates over a piece of it, so the area may move by that much times the
    // boundary's length.
    let ulp = f64::EPSILON
        * old_pos
            .iter()
            .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs()));
    let rounding = 4.0 * ulp * boundary_length(&old_pos, &before.triangles);
    if (area_after - area_before).abs() > AREA_TOLERANCE * area_before.max(whole_area) + rounding {
        return Err(QualityViolation::AreaChanged {
            before: area_before,
            after: area_after,
        });
    }

    let extent = extent(pos);
    // Within rounding of the unrefined domain: a relative `NEAR`, or four ulps of the
    // coordinates (hull splits move outwards by an ulp or two to keep the hull convex).
    let near = (NEAR * extent).max(4.0 * ulp);
    let domain = Locator::new(&old_pos, &before.triangles);
    let surface = Locator::new(&old_pos, &whole.triangles);
    let zs: Vec<f64> = (0..old_pos.len())
        .map(|v| {
            if v < n {
                input.z.get(v).copied().unwrap_or(f64::NAN)
            } else {
                before.steiner[v - n].z
            }
        })
        .collect();
    let zscale = zs
        .iter()
        .filter(|z| z.is_finite())
        .fold(1.0f64, |m, z| m.max(z.abs()));
    for (k, s) in mesh.steiner.iter().enumerate().skip(k0) {
        let q = s.point;
        // 3.
        if domain.containing(q).next().is_none() && domain.nearest(q).is_none_or(|(_, d)| d > near)
        {
            return Err(QualityViolation::OutsideDomain {
                steiner: k,
                point: q,
            });
        }
        // 4.
        if input.z.is_empty() {
            if !s.z.is_nan() {
                return Err(QualityViolation::HeightOffSurface {
                    steiner: k,
                    z: s.z,
                    expected: f64::NAN,
                });
            }
            continue;
        }
        // On an edge or a vertex the point is in several triangles; where they are flat
        // (a rounded crossing next to a point on its segment) their planes differ: any of
        // them is the surface there.
        let mut candidates: Vec<usize> = surface.containing(q).collect();
        candidates.extend(surface.near_edges(q, near));
        if candidates.is_empty() {
            candidates.extend(surface.nearest(q).filter(|&(_, d)| d <= near).map(|x| x.0));
        }
        if candidates.is_empty() {
            return Err(QualityViolation::OutsideDomain {
                steiner: k,
                point: q,
            });
        }
        // Each candidate height with its slack: the relative tolerance, plus the plane's
        // slope times a few ulps of the coordinates (the point itself is rounded; on steep
        // slivers of millimetre detail far from the origin that is more than 1e-9 of z).
        let heights: Vec<(f64, f64)> = candidates
            .iter()
            .flat_map(|&t| {
                let tri = &whole.triangles[t];
                let slack = 4.0 * ulp * slope(&old_pos, &zs, tri);
                [
                    (interpolate(&old_pos, &zs, tri, q), slack),
                    (along_edge(&old_pos, &zs, tri, q), 0.0),
                ]
            })
            .collect();
        if !heights.iter().any(|h| h.0.is_finite()) {
            continue;
        }
        let on = heights
            .iter()
            .any(|&(h, slack)| h.is_finite() && (s.z - h).abs() <= Z_TOLERANCE * zscale + slack);
        if !on {
            return Err(QualityViolation::HeightOffSurface {
                steiner: k,
                z: s.z,
                expected: heights
                    .iter()
                    .map(|h| h.0)
                    .find(|h| h.is_finite())
                    .unwrap_or(f64::NAN),
            });
        }
    }

    // 5.
    if !mesh.regions.is_empty() && mesh.regions.len() == mesh.triangles.len() {
        for (i, t) in mesh.triangles.iter().enumerate() {
            let c = centroid(pos, t);
            let got = (mesh.regions[i], mesh.depths.get(i).copied().unwrap_or(0));
            let mut expected: Vec<(u32, u32)> = domain
                .containing(c)
                .map(|j| (before.regions[j], before.depths[j]))
                .collect();
            // A sliver along a ring edge (a flat triangle of the unrefined mesh, its edge
            // split at a point rounded an ulp to the other side) straddles the edge by
            // rounding, and so may its centroid: either side's region is right. Only for
            // slivers: any other triangle's centroid is where its region is.
            if is_sliver(pos, t, near) {
                expected.extend(
                    domain
                        .near_edges(c, near)
                        .map(|j| (before.regions[j], before.depths[j])),
                );
            }
            if expected.is_empty() {
                if let Some((j, d)) = domain.nearest(c) {
                    if d <= near {
                        expected.push((before.regions[j], before.depths[j]));
                    }
                }
            }
            if !expected.contains(&got) {
                return Err(QualityViolation::RegionChanged {
                    triangle: i,
                    got,
                    expected,
                });
            }
        }
    }

    Ok(measure(
        &facts,
        options,
        mesh,
        QualityReport {
            triangles: mesh.triangles.len(),
            refined: mesh.steiner.len() - k0,
            area_before,
            area_after,
            ..QualityReport::default()
        },
    ))
}

/// The criteria, per triangle (see [`QualityReport`]).
fn measure(facts: &Facts, options: &Options, mesh: &Mesh, mut r: QualityReport) -> QualityReport {
    let q = &options.quality;
    let pos = &facts.pos;
    let bound = q.angle_bound();
    let max_area = q.area_bound();
    let hull = |u: u32, v: u32| facts.hull.contains(&(u, v)) || facts.hull.contains(&(v, u));
    // Surely along a segment: a piece of its chain, or a hull edge; maybe: any edge within
    // rounding of a segment (a sliver's edge beside the chain, which the core may take for
    // a segment or not).
    let surely_segment = |u: u32, v: u32| facts.chain.contains(&key(u, v)) || hull(u, v);
    let maybe_segment = |u: u32, v: u32| facts.constraint.contains(&key(u, v)) || hull(u, v);
    let mut min = f64::INFINITY;
    for t in &mesh.triangles {
        let p = [pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]];
        let angles = [0, 1, 2].map(|i| angle_at(p[i], p[(i + 1) % 3], p[(i + 2) % 3]));
        let smallest = angles.iter().copied().fold(f64::INFINITY, f64::min);
        min = min.min(smallest);
        let a = 0.5
            * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1])
                - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
        let angle_surely = smallest < bound * (1.0 - MARGIN);
        let angle_maybe = smallest < bound * (1.0 + MARGIN);
        let area_surely = a > max_area * (1.0 + MARGIN);
        let area_maybe = a > max_area * (1.0 - MARGIN);
        // Rule (a) at a vertex with the smallest angle (ties: any of them).
        let limited = |segment: &dyn Fn(u32, u32) -> bool| {
            (0..3).any(|i| {
                angles[i] <= smallest * (1.0 + MARGIN)
                    && segment(t[i], t[(i + 1) % 3])
                    && segment(t[i], t[(i + 2) % 3])
            })
        };
        let (surely, maybe) = (limited(&surely_segment), limited(&maybe_segment));
        r.failing += usize::from(angle_surely || area_surely);
        r.failing_maybe += usize::from(angle_maybe || area_maybe);
        r.input_angle += usize::from(angle_surely && surely && !area_maybe);
        r.unexplained += usize::from((angle_surely && !maybe) || area_surely);
        r.over_area += usize::from(area_surely);
    }
    r.min_angle_deg = if min.is_finite() { min } else { 0.0 };
    r
}

/// Added points bit for bit (a NaN height equals itself).
fn same_point(a: &Steiner, b: &Steiner) -> bool {
    a.point[0].to_bits() == b.point[0].to_bits()
        && a.point[1].to_bits() == b.point[1].to_bits()
        && a.z.to_bits() == b.z.to_bits()
        && a.segments == b.segments
}

/// The angle at `p` of triangle `p q r`, in degrees.
fn angle_at(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> f64 {
    let (u, w) = ([q[0] - p[0], q[1] - p[1]], [r[0] - p[0], r[1] - p[1]]);
    libm::atan2((u[0] * w[1] - u[1] * w[0]).abs(), u[0] * w[0] + u[1] * w[1]).to_degrees()
}

/// The slope of triangle `t`'s plane (`|grad z|`; 0 for a flat or vertical triangle,
/// whose plane is left to [`along_edge`]).
fn slope(pos: &[[f64; 2]], z: &[f64], t: &[u32; 3]) -> f64 {
    let p = t.map(|v| pos[v as usize]);
    let h = t.map(|v| z[v as usize]);
    let (u, w) = (
        [p[1][0] - p[0][0], p[1][1] - p[0][1], h[1] - h[0]],
        [p[2][0] - p[0][0], p[2][1] - p[0][1], h[2] - h[0]],
    );
    let n = [
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
    ];
    let g = libm::hypot(n[0], n[1]) / n[2].abs();
    if g.is_finite() {
        g
    } else {
        0.0
    }
}

/// The length of the boundary of `triangles`: their edges without a twin among them.
fn boundary_length(pos: &[[f64; 2]], triangles: &[[u32; 3]]) -> f64 {
    let mut directed = hashbrown::HashSet::new();
    for t in triangles {
        for i in 0..3 {
            directed.insert((t[i], t[(i + 1) % 3]));
        }
    }
    directed
        .iter()
        .filter(|&&(a, b)| !directed.contains(&(b, a)))
        .map(|&(a, b)| {
            let (p, q) = (pos[a as usize], pos[b as usize]);
            libm::hypot(q[0] - p[0], q[1] - p[1])
        })
        .sum()
}

fn area(pos: &[[f64; 2]], t: &[u32; 3]) -> f64 {
    let (a, b, c) = (pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

/// Is triangle `t` thinner than `d`: its centroid within `d` of one of its edges?
fn is_sliver(pos: &[[f64; 2]], t: &[u32; 3], d: f64) -> bool {
    let c = centroid(pos, t);
    (0..3).any(|i| segment_distance(pos[t[i] as usize], pos[t[(i + 1) % 3] as usize], c) <= d)
}

fn centroid(pos: &[[f64; 2]], t: &[u32; 3]) -> [f64; 2] {
    let (a, b, c) = (pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]);
    [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0]
}

/// The largest coordinate difference of the points (at least the smallest normal).
fn extent(pos: &[[f64; 2]]) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in pos {
        for i in 0..2 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE)
}

/// The height at `q` on the plane through triangle `t`'s vertices (barycentric).
fn interpolate(pos: &[[f64; 2]], z: &[f64], t: &[u32; 3], q: [f64; 2]) -> f64 {
    let p = [pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]];
    let w =
        |a: [f64; 2], b: [f64; 2]| (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
    let l = [w(p[1], p[2]), w(p[2], p[0]), w(p[0], p[1])];
    let sum = l[0] + l[1] + l[2];
    (0..3).map(|i| l[i] / sum * z[t[i] as usize]).sum::<f64>()
}

/// The heights at `q` along the edges of triangle `t` that `q` lies on (within `1e-12`
/// of the edge's length): on an edge every triangle's plane gives the edge's line, except
/// a flat triangle's (a rounded crossing next to a point on its segment), which rounding
/// leaves undefined. NaN when `q` is on no edge.
fn along_edge(pos: &[[f64; 2]], z: &[f64], t: &[u32; 3], q: [f64; 2]) -> f64 {
    for i in 0..3 {
        let (a, b) = (pos[t[i] as usize], pos[t[(i + 1) % 3] as usize]);
        let l2 = (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]);
        if l2 == 0.0 || segment_distance(a, b, q) > 1e-12 * libm::sqrt(l2) {
            continue;
        }
        let f =
            (((q[0] - a[0]) * (b[0] - a[0]) + (q[1] - a[1]) * (b[1] - a[1])) / l2).clamp(0.0, 1.0);
        let (za, zb) = (z[t[i] as usize], z[t[(i + 1) % 3] as usize]);
        return za + f * (zb - za);
    }
    f64::NAN
}

/// Distance from `q` to the segment `a b`.
fn segment_distance(a: [f64; 2], b: [f64; 2], q: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    libm::hypot(a[0] + t * d[0] - q[0], a[1] + t * d[1] - q[1])
}

/// Triangles by the cells of a uniform grid their bounding boxes overlap.
struct Locator<'a> {
    pos: &'a [[f64; 2]],
    tris: &'a [[u32; 3]],
    lo: [f64; 2],
    size: [f64; 2],
    cells: usize,
    /// Cell `c` holds `items[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl<'a> Locator<'a> {
    fn new(pos: &'a [[f64; 2]], tris: &'a [[u32; 3]]) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for t in tris {
            for &v in t {
                for i in 0..2 {
                    lo[i] = lo[i].min(pos[v as usize][i]);
                    hi[i] = hi[i].max(pos[v as usize][i]);
                }
            }
        }
        let cells = (libm::sqrt(tris.len() as f64) as usize).clamp(1, 1024);
        let size = [0, 1].map(|i| {
            let s = (hi[i] - lo[i]) / cells as f64;
            if s.is_finite() && s > 0.0 {
                s
            } else {
                1.0
            }
        });
        let mut l = Locator {
            pos,
            tris,
            lo,
            size,
            cells,
            start: alloc::vec![0; cells * cells + 1],
            items: Vec::new(),
        };
        for t in tris {
            let (xs, ys) = l.cells_of(t);
            for cx in xs {
                for cy in ys.clone() {
                    l.start[cx * cells + cy + 1] += 1;
                }
            }
        }
        for c in 0..cells * cells {
            l.start[c + 1] += l.start[c];
        }
        let mut fill = l.start.clone();
        l.items = alloc::vec![0; l.start[cells * cells] as usize];
        for (k, t) in tris.iter().enumerate() {
            let (xs, ys) = l.cells_of(t);
            for cx in xs {
                for cy in ys.clone() {
                    let c = cx * cells + cy;
                    l.items[fill[c] as usize] = k as u32;
                    fill[c] += 1;
                }
            }
        }
        l
    }

    fn cell(&self, c: f64, i: usize) -> usize {
        let f = (c - self.lo[i]) / self.size[i];
        if f.is_nan() {
            return 0;
        }
        (f.max(0.0) as usize).min(self.cells - 1)
    }

    /// The columns and rows of the cells triangle `t`'s bounding box overlaps.
    fn cells_of(&self, t: &[u32; 3]) -> (RangeInclusive<usize>, RangeInclusive<usize>) {
        let p = t.map(|v| self.pos[v as usize]);
        let range = |i: usize| {
            let lo = p[0][i].min(p[1][i]).min(p[2][i]);
            let hi = p[0][i].max(p[1][i]).max(p[2][i]);
            self.cell(lo, i)..=self.cell(hi, i)
        };
        (range(0), range(1))
    }

    /// The triangles containing `q` (on their boundary too), by exact predicates.
    fn containing(&self, q: [f64; 2]) -> impl Iterator<Item = usize> + '_ {
        self.in_cell(q)
            .iter()
            .map(|&k| k as usize)
            .filter(move |&k| {
                let t = self.tris[k];
                let p = t.map(|v| self.pos[v as usize]);
                (0..3).all(|i| orient(p[i], p[(i + 1) % 3], q) != Orientation::Cw)
            })
    }

    /// The triangles whose bounding boxes overlap `q`'s cell.
    fn in_cell(&self, q: [f64; 2]) -> &[u32] {
        if self.tris.is_empty() {
            return &[];
        }
        let c = self.cell(q[0], 0) * self.cells + self.cell(q[1], 1);
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// The triangles of `q`'s cell with an edge within `d` of `q`.
    fn near_edges(&self, q: [f64; 2], d: f64) -> impl Iterator<Item = usize> + '_ {
        self.in_cell(q)
            .iter()
            .map(|&k| k as usize)
            .filter(move |&k| {
                let p = self.tris[k].map(|v| self.pos[v as usize]);
                (0..3).any(|i| segment_distance(p[i], p[(i + 1) % 3], q) <= d)
            })
    }

    /// The triangle nearest to `q` and its distance (every triangle tried).
    fn nearest(&self, q: [f64; 2]) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (k, t) in self.tris.iter().enumerate() {
            let p = t.map(|v| self.pos[v as usize]);
            let d = (0..3)
                .map(|i| segment_distance(p[i], p[(i + 1) % 3], q))
                .fold(f64::INFINITY, f64::min);
            if best.is_none_or(|b| d < b.1) {
                best = Some((k, d));
            }
        }
        best
    }
}
