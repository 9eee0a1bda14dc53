//! Shared pieces of the fuzz targets: decoding fuzz bytes into a core input, and the
//! checks every result must pass. A failed check panics, which libFuzzer reports as a
//! crash with the input that caused it.

use arbitrary::{Result, Unstructured};
use islets::predicates::{orient, Orientation};
use islets::sizing::{max_triangles, workspace_bytes, workspace_words};
use islets::{
    check::{self, Violation},
    triangulate, triangulate_into, Crossings, Domain, Error, Fill, Input, Mesh, Options, Output,
    Polylines, Quality, Steiner,
};
use std::num::NonZeroUsize;

/// Fails the current check with a message (the caller adds the input).
macro_rules! fail {
    ($($m:tt)+) => {
        return Err(format!($($m)+))
    };
}

/// Fails unless the condition holds.
macro_rules! ensure {
    ($c:expr, $($m:tt)+) => {
        if !$c {
            fail!($($m)+);
        }
    };
}

/// Fails unless both sides are equal.
macro_rules! ensure_eq {
    ($a:expr, $b:expr, $($m:tt)+) => {{
        let (a, b) = (&$a, &$b);
        if a != b {
            fail!("{}: {:?} != {:?}", format!($($m)+), a, b);
        }
    }};
}

/// What a check returns: `Err` with a message when something is wrong.
pub type Checked = core::result::Result<(), String>;

/// A decoded core input, owning its arrays.
#[derive(Clone, Debug, Default)]
pub struct Case {
    /// Points.
    pub points: Vec<[f64; 2]>,
    /// Ring indices and starts (possibly malformed).
    pub rings: (Vec<u32>, Vec<u32>),
    /// Breakline indices and starts (possibly malformed).
    pub breaklines: (Vec<u32>, Vec<u32>),
    /// Hole seeds.
    pub seeds: Vec<[f64; 2]>,
    /// Heights: empty, or one per point.
    pub z: Vec<f64>,
    /// Options.
    pub options: Options<'static>,
}

impl Case {
    /// The core's view of the case.
    pub fn input(&self) -> Input<'_> {
        Input {
            points: &self.points,
            rings: Polylines::new(&self.rings.0, &self.rings.1),
            breaklines: Polylines::new(&self.breaklines.0, &self.breaklines.1),
            hole_seeds: &self.seeds,
            z: &self.z,
        }
    }
}

/// How coordinates are drawn.
#[derive(Clone, Copy, Debug)]
enum Coords {
    /// Small integers: many collinear, cocircular and equal points.
    Small,
    /// A 5 by 5 lattice: segments cross at lattice points and overlap often.
    Lattice,
    /// Anything, from raw bits: NaN, infinities, subnormals, huge values.
    Raw,
    /// UTM-like: 6,000,000 m with millimetre detail.
    Utm,
    /// Small integers times one power of two near the ends of the exact range.
    Scaled(i32),
}

fn coord(u: &mut Unstructured, mode: Coords) -> Result<f64> {
    Ok(match mode {
        Coords::Small => f64::from(u.int_in_range(-8i8..=8)?),
        Coords::Lattice => f64::from(u.int_in_range(0u8..=4)?),
        Coords::Raw => match u.int_in_range(0u8..=3)? {
            0 => f64::from_bits(u.arbitrary()?),
            1 => f64::from(u.arbitrary::<i16>()?) + f64::from(u.arbitrary::<u8>()?) / 256.0,
            _ => f64::from(u.int_in_range(-4i8..=4)?),
        },
        Coords::Utm => 6_000_000.0 + f64::from(u.int_in_range(-64i16..=64)?) * 0.001,
        Coords::Scaled(e) => f64::from(u.int_in_range(-8i8..=8)?) * 2f64.powi(e),
    })
}

fn point(u: &mut Unstructured, mode: Coords) -> Result<[f64; 2]> {
    Ok([coord(u, mode)?, coord(u, mode)?])
}

/// One polyline: random indices (sometimes out of range), a star-shaped ring around the
/// mean of a random subset of points (a simple ring, often with points inside), a
/// rectangle of new points, or, for crossings and overlaps: a copy of an earlier polyline
/// (maybe reversed, maybe through equal new points), a bowtie (two crossing diagonals), a
/// ring pinched at one point (its lobes either way round), or a path through existing
/// points (crossing whatever lies between).
fn polyline(
    u: &mut Unstructured,
    points: &mut Vec<[f64; 2]>,
    mode: Coords,
    earlier: &[Vec<u32>],
) -> Result<Vec<u32>> {
    let n = points.len() as u32;
    match u.int_in_range(0u8..=9)? {
        0 | 1 => {
            let len = u.int_in_range(0u8..=10)?;
            let mut v = Vec::with_capacity(len as usize);
            for _ in 0..len {
                v.push(match u.int_in_range(0u8..=31)? {
                    0 => u.arbitrary()?,
                    _ => u32::from(u.arbitrary::<u8>()?) % (n + 2),
                });
            }
            Ok(v)
        }
        2 if n >= 3 => {
            // A star-shaped ring through a subset of the existing points.
            let k = u.int_in_range(3..=n.min(12))?;
            let mut idx: Vec<u32> = (0..k)
                .map(|_| Ok(u32::from(u.arbitrary::<u8>()?) % n))
                .collect::<Result<_>>()?;
            idx.sort_unstable();
            idx.dedup();
            star(&mut idx, points);
            Ok(idx)
        }
        3 if !earlier.is_empty() => {
            let k = u.choose_index(earlier.len())?;
            let mut v = earlier[k].clone();
            if u.arbitrary::<bool>()? {
                v = v
                    .iter()
                    .map(|&i| match points.get(i as usize) {
                        Some(&p) => {
                            points.push(p);
                            (points.len() - 1) as u32
                        }
                        None => i,
                    })
                    .collect();
            }
            if u.arbitrary::<bool>()? {
                v.reverse();
            }
            Ok(v)
        }
        4 => {
            let a = point(u, mode)?;
            let b = point(u, mode)?;
            let base = points.len() as u32;
            points.extend([a, b, [b[0], a[1]], [a[0], b[1]]]);
            Ok(vec![base, base + 1, base + 2, base + 3])
        }
        5 => {
            let v = point(u, mode)?;
            let lobes = (0..4).map(|_| point(u, mode)).collect::<Result<Vec<_>>>()?;
            let base = points.len() as u32;
            points.push(v);
            points.extend(&lobes);
            let mut r = vec![base, base + 1, base + 2, base, base + 3, base + 4];
            if u.arbitrary::<bool>()? {
                r.swap(1, 2);
            }
            Ok(r)
        }
        6 if n >= 2 => {
            let len = u.int_in_range(2u8..=5)?;
            (0..len)
                .map(|_| Ok(u32::from(u.arbitrary::<u8>()?) % n))
                .collect()
        }
        _ => {
            // A rectangle of new points, maybe with a point on an edge.
            let a = point(u, mode)?;
            let b = point(u, mode)?;
            let base = points.len() as u32;
            points.extend([a, [b[0], a[1]], b, [a[0], b[1]]]);
            let mut v = vec![base, base + 1, base + 2, base + 3];
            if u.arbitrary::<bool>()? {
                points.push([(a[0] + b[0]) / 2.0, a[1]]);
                v.insert(1, base + 4);
            }
            if u.arbitrary::<bool>()? {
                v.reverse();
            }
            Ok(v)
        }
    }
}

/// Orders `idx` by angle around the mean of its points.
fn star(idx: &mut [u32], points: &[[f64; 2]]) {
    let k = idx.len() as f64;
    let (mx, my) = idx.iter().fold((0.0, 0.0), |(x, y), &i| {
        let p = points[i as usize];
        (x + p[0] / k, y + p[1] / k)
    });
    idx.sort_by(|&i, &j| {
        let a = points[i as usize];
        let b = points[j as usize];
        let ta = (a[1] - my).atan2(a[0] - mx);
        let tb = (b[1] - my).atan2(b[0] - mx);
        ta.total_cmp(&tb)
    });
}

fn polylines(
    u: &mut Unstructured,
    points: &mut Vec<[f64; 2]>,
    mode: Coords,
    max: u8,
) -> Result<(Vec<u32>, Vec<u32>)> {
    let count = u.int_in_range(0..=max)?;
    let (mut indices, mut starts) = (Vec::new(), Vec::new());
    let mut earlier: Vec<Vec<u32>> = Vec::new();
    for _ in 0..count {
        starts.push(indices.len() as u32);
        let p = polyline(u, points, mode, &earlier)?;
        indices.extend(&p);
        earlier.push(p);
    }
    if count > 0 {
        starts.push(indices.len() as u32);
    }
    // Now and then, malformed starts.
    if u.int_in_range(0u8..=15)? == 0 {
        let len = u.int_in_range(0u8..=6)?;
        starts = (0..len)
            .map(|_| {
                Ok(match u.int_in_range(0u8..=3)? {
                    0 => u.arbitrary()?,
                    _ => u32::from(u.arbitrary::<u8>()?) % (indices.len() as u32 + 2),
                })
            })
            .collect::<Result<_>>()?;
    }
    Ok((indices, starts))
}

/// Decodes a whole case from fuzz bytes.
pub fn decode(u: &mut Unstructured) -> Result<Case> {
    let mode = match u.int_in_range(0u8..=7)? {
        0 | 1 => Coords::Small,
        2 | 3 => Coords::Lattice,
        4 => Coords::Raw,
        5 => Coords::Utm,
        _ => Coords::Scaled(u.int_in_range(-200i32..=260)?),
    };
    let domain = match u.int_in_range(0u8..=2)? {
        0 => Domain::Nesting,
        1 => Domain::ConvexHull,
        _ => Domain::HoleSeeds,
    };
    let keep_islets = u.arbitrary()?;
    let fill = if u.arbitrary()? {
        Fill::Winding
    } else {
        Fill::EvenOdd
    };
    let crossings = if u.int_in_range(0u8..=3)? == 0 {
        Crossings::Refuse
    } else {
        Crossings::Resolve
    };
    let n = u.int_in_range(0u8..=48)?;
    let mut points = (0..n).map(|_| point(u, mode)).collect::<Result<Vec<_>>>()?;
    let rings = polylines(u, &mut points, mode, 5)?;
    let breaklines = polylines(u, &mut points, mode, 3)?;
    let n_seeds = u.int_in_range(0u8..=3)?;
    let seeds = (0..n_seeds)
        .map(|_| point(u, mode))
        .collect::<Result<Vec<_>>>()?;
    // Heights now and then, small integers: added points interpolate them.
    let z = if u.int_in_range(0u8..=3)? == 0 {
        (0..points.len())
            .map(|_| Ok(f64::from(u.int_in_range(-4i8..=4)?)))
            .collect::<Result<Vec<_>>>()?
    } else {
        Vec::new()
    };
    // Last, so that older seeds (which end before it) decode as before: no refinement.
    let quality = quality(u, &points)?;
    Ok(Case {
        points,
        rings,
        breaklines,
        seeds,
        z,
        options: Options {
            domain,
            keep_islets,
            fill,
            crossings,
            quality,
            ..Options::DEFAULT
        },
    })
}

/// Refinement one time in four: an angle bound of 0 (none) to 35 degrees (now and then with
/// a fraction), an area bound (a part of the points' bounding box) now and then, a small
/// budget (always above 30 degrees or with an area bound, where the points refinement
/// needs are not bounded by the input's features), segments split or not, and each
/// placement (the off-centers half the time, the petal's or the farthest point, the
/// default).
fn quality(u: &mut Unstructured, points: &[[f64; 2]]) -> Result<Quality> {
    if u.int_in_range(0u8..=3)? != 3 {
        return Ok(Quality::OFF);
    }
    let mut min_angle = f64::from(u.int_in_range(0u8..=35)?);
    if u.int_in_range(0u8..=3)? == 0 {
        min_angle += f64::from(u.int_in_range(0u8..=99)?) / 100.0;
    }
    let mut max_area = 0.0;
    if u.int_in_range(0u8..=2)? == 0 {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points {
            for i in 0..2 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        let area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
        let parts = f64::from(u.int_in_range(1u16..=400)?);
        if area.is_finite() && area > 0.0 {
            max_area = area / parts;
        }
    }
    let bounded = max_area > 0.0 || min_angle > 30.0;
    let max_steiner = match u.int_in_range(0u8..=3)? {
        0 if !bounded => None,
        1 => Some(0),
        _ => Some(usize::from(u.int_in_range(1u16..=256)?)),
    };
    let split_segments = u.int_in_range(0u8..=3)? != 0;
    // Last; 0 (what an input that ends before it reads) is the off-centers, the default
    // before islets 0.4, so that the corpus keeps its meaning; 3 stays the petal, as
    // before the farthest point was added.
    let placement = match u.int_in_range(0u8..=3)? {
        3 => islets::Placement::Petal,
        2 => islets::Placement::Farthest,
        _ => islets::Placement::OffCenter,
    };
    // An angle of 0 and an area of 0 read as no criterion, as they meant before `Option`.
    Ok(Quality {
        min_angle: (min_angle > 0.0).then_some(min_angle),
        max_area: (max_area > 0.0).then_some(max_area),
        max_steiner,
        split_segments,
        placement,
    })
}

/// With refinement: the mesh against the same input without it
/// ([`check::check_quality`]) and its counts against the summary (running out of budget
/// is a success, with what is left in `left_budget`).
pub fn check_refined(input: &Input, options: &Options, mesh: &Mesh) -> Checked {
    if !options.quality.is_on() {
        return Ok(());
    }
    let report = match check::check_quality(input, options, mesh) {
        Ok(r) => r,
        Err(v) => fail!("check_quality: {v:?}"),
    };
    if let Err(v) = report.agrees_with(&mesh.summary, &options.quality) {
        fail!("quality counts: {v:?}");
    }
    Ok(())
}

/// Number of distinct points on the convex hull's boundary (collinear ones included), by
/// exact predicates; `None` when all points are collinear.
pub fn hull_points(points: &[[f64; 2]]) -> Option<usize> {
    // `+ 0.0` turns -0 into +0: equal values, one point.
    let mut p: Vec<[f64; 2]> = points.iter().map(|q| [q[0] + 0.0, q[1] + 0.0]).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup_by(|a, b| a[0] == b[0] && a[1] == b[1]);
    if p.len() < 3 {
        return None;
    }
    // Monotone chain keeping collinear boundary points: pop only on a right turn.
    let chain = |pts: &mut dyn Iterator<Item = [f64; 2]>| {
        let mut h: Vec<[f64; 2]> = Vec::new();
        for q in pts {
            while h.len() >= 2 && orient(h[h.len() - 2], h[h.len() - 1], q) == Orientation::Cw {
                h.pop();
            }
            h.push(q);
        }
        h
    };
    let lower = chain(&mut p.iter().copied());
    let upper = chain(&mut p.iter().rev().copied());
    if p[2..]
        .iter()
        .all(|&q| orient(p[0], p[1], q) == Orientation::Collinear)
    {
        return None;
    }
    let total = lower.len() + upper.len() - 2;
    Some(total)
}

/// A triangle rotated to start at its smallest vertex.
pub fn normalise(t: [u32; 3]) -> [u32; 3] {
    let k = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
    [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
}

/// Triangles as a sorted list of rotated triangles (order-free comparison).
pub fn sorted(ts: impl IntoIterator<Item = [u32; 3]>) -> Vec<[u32; 3]> {
    let mut v: Vec<[u32; 3]> = ts.into_iter().map(normalise).collect();
    v.sort_unstable();
    v
}

/// The invariant checker with the added points (one place to add a known exception,
/// should one be needed).
pub fn checker(
    input: &Input,
    options: &Options,
    triangles: &[[u32; 3]],
    steiner: &[Steiner],
) -> Result<(), Violation> {
    check::check_mesh(input, options, triangles, steiner)
}

/// Checks one `Ok` mesh of `triangulate` against the checker and its own summary.
pub fn check_mesh(input: &Input, options: &Options, mesh: &Mesh) -> Checked {
    if let Err(v) = checker(input, options, &mesh.triangles, &mesh.steiner) {
        fail!("checker: {v:?}");
    }
    let s = &mesh.summary;
    let n = input.points.len();
    ensure_eq!(s.triangles, mesh.triangles.len(), "summary.triangles");
    ensure_eq!(s.points, n, "summary.points");
    ensure_eq!(s.steiner, mesh.steiner.len(), "summary.steiner");
    // The triangulation's vertices include the added points.
    ensure_eq!(
        s.vertices + s.duplicates,
        n + s.steiner,
        "vertices + duplicates"
    );
    ensure!(
        s.triangles <= max_triangles(n + s.steiner),
        "more than max_triangles"
    );
    if options.crossings == Crossings::Refuse {
        // Refinement's points only (they follow the crossings', of which there are none).
        ensure_eq!(s.steiner, s.refined, "added points with crossings refused");
        ensure_eq!(s.crossings, 0, "crossings resolved while refused");
    }
    // The workspace held at least the room for the points added, of which the crossings'
    // for crossings (at least 1, as when 0 meant all of it).
    let room = Options {
        steiner_capacity: s.steiner,
        crossing_capacity: Some((s.steiner - s.refined).max(1)),
        ..*options
    };
    let least = workspace_bytes(input, &room).unwrap();
    ensure!(
        s.workspace_bytes >= least,
        "workspace_bytes {} < {least}",
        s.workspace_bytes
    );
    // Heights: NaN without input heights, finite when every input height is.
    let finite = !input.z.is_empty() && input.z.iter().all(|z| z.is_finite());
    for p in &mesh.steiner {
        ensure!(
            if input.z.is_empty() {
                p.z.is_nan()
            } else {
                !finite || p.z.is_finite()
            },
            "added point height {p:?} (input heights: {})",
            input.z.len()
        );
    }
    if options.keep_islets || options.regions {
        ensure_eq!(mesh.regions.len(), s.triangles, "regions");
        ensure_eq!(mesh.depths.len(), s.triangles, "depths");
        // Delete mode keeps land only.
        if !options.keep_islets {
            ensure!(
                mesh.regions.iter().all(|&r| r == 0),
                "an islet region in delete mode"
            );
        }
        // Even-odd: land is where the winding number W is odd, at depth |W| - 1 (even);
        // an islet at odd depth, or at depth 0 where W = 0 inside the hull as domain.
        if options.fill == Fill::EvenOdd {
            let hull = options.domain == Domain::ConvexHull;
            for (&r, &d) in mesh.regions.iter().zip(&mesh.depths) {
                let islet_at_0 = hull && r != 0 && d == 0;
                ensure!(
                    (r == 0) == (d % 2 == 0) || islet_at_0,
                    "region {r} at depth {d}"
                );
            }
        }
    }
    Ok(())
}

/// An error must display, and `triangulate` (which sizes every buffer) must never say a
/// buffer is too small.
pub fn check_error(input: &Input, e: &Error) -> Checked {
    let msg = e.to_string();
    ensure!(!msg.is_empty(), "empty message for {e:?}");
    match e {
        Error::WorkspaceTooSmall { .. } | Error::OutputTooSmall { .. } => {
            fail!("triangulate sized its own buffers, yet: {e}")
        }
        // (A broken invariant was a capacity error before it had a variant of its own.)
        Error::Capacity { .. } | Error::Internal { .. } if input.rings.len() < 64 => {
            fail!("capacity exceeded with {} rings: {e}", input.rings.len())
        }
        _ => {}
    }
    Ok(())
}

/// What `triangulate_into` gave: triangles, added points, counts.
type Into = (Vec<[u32; 3]>, Vec<Steiner>, islets::Summary);

/// Runs `triangulate_into` on the firmware path (one thread, no allocation) with buffers
/// of the given sizes: `words` of workspace, `cap` triangles, and `room` added points in
/// the output (`options.steiner_capacity` is the capacity asked for).
fn into(
    input: &Input,
    options: &Options,
    words: usize,
    cap: usize,
    room: usize,
) -> core::result::Result<Into, Error> {
    let mut ws = vec![0u32; words];
    let mut tri = vec![[0u32; 3]; cap];
    let mut added = vec![Steiner::default(); room];
    let out = Output {
        triangles: &mut tri,
        regions: None,
        depths: None,
        steiner: (room > 0).then_some(&mut added[..]),
    };
    let options = Options {
        threads: Some(NonZeroUsize::MIN),
        ..*options
    };
    let s = triangulate_into(input, &options, &mut ws, out)?;
    tri.truncate(s.triangles);
    added.truncate(s.steiner);
    Ok((tri, added, s))
}

/// Everything the core target checks for one input.
pub fn run_core(input: &Input, options: &Options) {
    if let Err(msg) = core_checks(input, options) {
        panic!("{msg}\ninput: {input:?}\noptions: {options:?}");
    }
}

/// Added points bit for bit (a NaN height equals itself).
pub fn steiner_bits(s: &[Steiner]) -> Vec<([u64; 3], [u32; 2])> {
    s.iter()
        .map(|s| {
            let b = [s.point[0].to_bits(), s.point[1].to_bits(), s.z.to_bits()];
            (b, s.segments)
        })
        .collect()
}

/// Counts equal but for the workspace (`triangulate` chooses its own Steiner capacity)
/// and the threads (`triangulate` may use several, `triangulate_into` never does).
fn same_counts(a: &islets::Summary, b: &islets::Summary) -> bool {
    islets::Summary {
        workspace_bytes: 0,
        threads: 0,
        ..*a
    } == islets::Summary {
        workspace_bytes: 0,
        threads: 0,
        ..*b
    }
}

fn core_checks(input: &Input, options: &Options) -> Checked {
    let n = input.points.len();
    let result = triangulate(input, options);
    match &result {
        Ok(mesh) => {
            check_mesh(input, options, mesh)?;
            check_refined(input, options, mesh)?;
        }
        Err(e) => check_error(input, e)?,
    }
    // The firmware path with room for exactly the points `triangulate` added.
    let added = result.as_ref().map_or(0, |m| m.steiner.len());
    let exact_options = Options {
        steiner_capacity: added,
        ..*options
    };
    let Ok(words) = workspace_words(input, &exact_options) else {
        return Ok(());
    };
    let cap = max_triangles(n + added);
    let exact = into(input, &exact_options, words, cap, added);
    match (&result, &exact) {
        (Ok(m), Ok((t, st, s))) => {
            // Known since #10: under the winding rule, or with added points, the packed
            // output of `triangulate` (delete mode) lists the same triangles in another
            // order than the arrays do.
            ensure_eq!(
                sorted(m.triangles.iter().copied()),
                sorted(t.iter().copied()),
                "triangulate_into differs"
            );
            ensure_eq!(
                steiner_bits(&m.steiner),
                steiner_bits(st),
                "triangulate_into's added points differ"
            );
            ensure!(
                same_counts(&m.summary, s),
                "triangulate_into summary differs: {:?} vs {s:?}",
                m.summary
            );
            ensure_eq!(s.workspace_bytes, 4 * words, "workspace_bytes");
        }
        // With no room for added points the firmware path may run out before it finds
        // what `triangulate` (which makes room) failed on.
        (Err(_), Err(Error::SteinerCapacity { capacity: 0, .. })) => {}
        (Err(a), Err(b)) => ensure_eq!(a, b, "triangulate_into error differs"),
        (a, b) => fail!("triangulate {a:?} but triangulate_into {b:?}"),
    }
    // One word less.
    if words > 0 {
        let short = into(input, &exact_options, words - 1, cap, added);
        match (&result, short) {
            (Ok(_), Err(Error::WorkspaceTooSmall { needed, got })) => {
                ensure_eq!(
                    (needed, got),
                    (4 * words, 4 * (words - 1)),
                    "WorkspaceTooSmall sizes"
                );
            }
            (Ok(_), other) => fail!("one word short: {other:?}"),
            (Err(_), Ok(_)) => fail!("one word short succeeded where the full size failed"),
            (Err(_), Err(_)) => {}
        }
    }
    let Ok(mesh) = result else { return Ok(()) };
    // Output: exactly enough, then one too few; room for one added point less.
    let t = mesh.summary.triangles;
    match into(input, &exact_options, words, t, added) {
        Ok(tight) => ensure_eq!(
            sorted(tight.0),
            sorted(mesh.triangles.iter().copied()),
            "output of exactly the count"
        ),
        Err(e) => fail!("output of exactly the triangle count: {e:?}"),
    }
    if t > 0 {
        match into(input, &exact_options, words, t - 1, added) {
            Err(Error::OutputTooSmall { needed, got }) => {
                ensure_eq!((needed, got), (t, t - 1), "OutputTooSmall sizes")
            }
            other => fail!("output one short: {other:?}"),
        }
    }
    if added > 0 {
        match into(input, &exact_options, words, cap, added - 1) {
            Err(Error::OutputTooSmall { .. }) => {}
            other => fail!("room for one added point less than the capacity: {other:?}"),
        }
        let less = Options {
            steiner_capacity: added - 1,
            ..*options
        };
        let words = workspace_words(input, &less).unwrap();
        match into(input, &less, words, cap, added - 1) {
            Err(Error::SteinerCapacity {
                capacity,
                needed_at_least,
            }) => ensure!(
                capacity == added - 1 && needed_at_least >= added,
                "SteinerCapacity {capacity}, needs {needed_at_least}; {added} were added"
            ),
            other => fail!("capacity one short of the added points: {other:?}"),
        }
    }
    // Refused crossings succeeded: resolving them changes nothing.
    if options.crossings == Crossings::Refuse {
        let resolve = Options {
            crossings: Crossings::Resolve,
            ..*options
        };
        match triangulate(input, &resolve) {
            Ok(m) => {
                ensure_eq!(m.triangles, mesh.triangles, "resolve vs refuse");
                ensure_eq!(m.regions, mesh.regions, "resolve vs refuse regions");
                ensure_eq!(m.depths, mesh.depths, "resolve vs refuse depths");
            }
            Err(e) => fail!("refused crossings succeed, resolved fail: {e:?}"),
        }
    }
    // Refinement refines islets too in keep mode: keep and delete differ, and the
    // vertex count below includes the added points.
    if options.quality.is_on() {
        return Ok(());
    }
    // Keep and delete: the same mesh, islets kept or not (nothing lost either way).
    let other = Options {
        keep_islets: !options.keep_islets,
        ..*options
    };
    let (keep, delete) = match triangulate(input, &other) {
        Ok(m2) => {
            check_mesh(input, &other, &m2)?;
            if options.keep_islets {
                (mesh, m2)
            } else {
                (m2, mesh)
            }
        }
        Err(e) => fail!("ok with {options:?}, {e:?} with {other:?}"),
    };
    ensure_eq!(
        steiner_bits(&keep.steiner),
        steiner_bits(&delete.steiner),
        "added points, keep vs delete"
    );
    let land = keep
        .triangles
        .iter()
        .zip(&keep.regions)
        .filter(|(_, &r)| r == 0)
        .map(|(t, _)| *t);
    ensure_eq!(
        sorted(land),
        sorted(delete.triangles.iter().copied()),
        "keep mode's land differs from delete mode's triangles"
    );
    let islet = keep.regions.iter().filter(|&&r| r != 0).count();
    ensure_eq!(
        islet,
        keep.summary.islet_triangles,
        "islet_triangles (keep)"
    );
    ensure_eq!(
        islet,
        delete.summary.islet_triangles,
        "islet_triangles (delete)"
    );
    // No constraints: the Delaunay triangulation of the hull, 2v - 2 - h triangles, in
    // every domain (hole seeds remove nothing without a constraint).
    if input.rings.is_empty() && input.breaklines.is_empty() {
        if let Some(h) = hull_points(input.points) {
            let v = delete.summary.vertices;
            ensure_eq!(delete.summary.triangles, 2 * v - 2 - h, "2v - 2 - h");
        }
    }
    Ok(())
}

/// What the reader targets do with a reader's result: an error must be one clean line;
/// a terrain is triangulated through the CLI (which names file items in its errors) and
/// through [`run_core`].
pub fn run_terrain(opt: u8, read: islets_cli::Result<islets_cli::Terrain>) {
    let t = match read {
        Ok(t) => t,
        Err(e) => {
            let msg = e.to_string();
            assert!(
                !msg.is_empty() && !msg.contains('\n'),
                "reader error: {msg:?}"
            );
            return;
        }
    };
    // Keep the core runs small: the readers are the target here.
    if t.points.len() > 4096 {
        return;
    }
    let options = islets_cli::run::options(opt & 1 != 0, opt & 2 != 0, opt & 4 != 0);
    let (rings, breaklines) = t.polyline_sets();
    let input = t.input(&rings, &breaklines);
    if let Err(msg) = cli_checks(&t, &input, &options) {
        panic!("{msg}\ninput: {input:?}\noptions: {options:?}");
    }
    run_core(&input, &options);
}

fn cli_checks(t: &islets_cli::Terrain, input: &Input, options: &Options) -> Checked {
    let watch = islets_cli::run::Watch::new(false);
    match islets_cli::run::triangulate(t, options, &watch) {
        Ok(tin) => {
            // The CLI asks for regions and depths in delete mode too.
            let options = &Options {
                regions: true,
                ..*options
            };
            let mesh = Mesh {
                triangles: tin.triangles,
                regions: tin.regions,
                depths: tin.depths,
                steiner: tin.steiner,
                summary: tin.summary,
            };
            check_mesh(input, options, &mesh)
        }
        Err(e) => {
            let msg = e.to_string();
            ensure!(!msg.is_empty() && !msg.contains('\n'), "cli error: {msg:?}");
            Ok(())
        }
    }
}
