//! The paper's Table 1: the islet search (the flood from ring edges across
//! non-constraint edges) against the centroid point-in-polygon baseline.

use crate::format::BenchInput;
use crate::peers::IsletsInput;
use std::sync::Mutex;
use std::time::Instant;

/// Records when each phase starts.
#[derive(Default)]
pub struct PhaseClock {
    pub at: Mutex<Vec<(islets::Phase, Instant)>>,
}

impl islets::Observer for PhaseClock {
    fn phase(&self, p: islets::Phase) {
        let now = Instant::now();
        self.at.lock().unwrap().push((p, now));
    }
}

impl PhaseClock {
    fn when(&self, p: islets::Phase) -> Option<Instant> {
        let at = self.at.lock().unwrap();
        at.iter().find(|(q, _)| *q == p).map(|(_, t)| *t)
    }
    /// Milliseconds from the start of phase `a` to the start of phase `b`.
    pub fn between(&self, a: islets::Phase, b: islets::Phase) -> f64 {
        match (self.when(a), self.when(b)) {
            (Some(x), Some(y)) => (y - x).as_secs_f64() * 1e3,
            _ => f64::NAN,
        }
    }
}

/// One islet polygon, with its bounding box.
struct Poly {
    lo: [f64; 2],
    hi: [f64; 2],
    xy: Vec<[f64; 2]>,
}

/// Crossing-number test (W. R. Franklin's pnpoly).
fn crossing_inside(xy: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let mut j = xy.len() - 1;
    for i in 0..xy.len() {
        let (a, b) = (xy[i], xy[j]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]
        {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// The baseline: for every triangle, its centroid against every islet polygon (bounding
/// box first, then crossing number). A triangle inside an odd number of islet rings is in
/// an islet. Returns the number of islet triangles.
fn centroid_method(points: &[[f64; 2]], triangles: &[[u32; 3]], polys: &[Poly]) -> usize {
    let mut count = 0;
    for t in triangles {
        let (a, b, c) = (
            points[t[0] as usize],
            points[t[1] as usize],
            points[t[2] as usize],
        );
        let g = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
        let mut depth = 0u32;
        for p in polys {
            if g[0] >= p.lo[0]
                && g[0] <= p.hi[0]
                && g[1] >= p.lo[1]
                && g[1] <= p.hi[1]
                && crossing_inside(&p.xy, g)
            {
                depth += 1;
            }
        }
        count += (depth & 1) as usize;
    }
    count
}

pub struct Table1Row {
    pub triangles: usize,
    pub islet_triangles: usize,
    pub total_ms: f64,
    /// Validate start to Islets start: the CDT with its constraints, before any
    /// classification (what the centroid baseline needs as its input).
    pub cdt_ms: f64,
    /// Islets phase start to Output phase start: ring nesting plus the search.
    pub search_ms: f64,
    /// Islets phase start to Done, as the brief defines it (includes writing the output).
    pub islets_to_done_ms: f64,
    /// The full triangulation the baseline starts from (ConvexHull, keep_islets).
    pub full_tri_ms: f64,
    pub full_triangles: usize,
    pub centroid_ms: f64,
    pub centroid_islet_triangles: usize,
}

/// Islets on the input with `Domain::Nesting` (islets removed), timed by phase; then
/// the full triangulation of the convex hull (`Domain::ConvexHull`, `keep_islets`) and the
/// centroid method on all of its triangles, against the rings of depth 1 (islets).
pub fn run(b: &BenchInput) -> Result<Table1Row, String> {
    let inp = IsletsInput::new(b);
    let input = inp.input();
    let clock = PhaseClock::default();
    // One thread, as the matrix's `islets` peer (the feature `parallel` is on).
    let one = crate::peers::options_one_thread();
    let observed = islets::Options {
        observer: Some(&clock),
        ..one
    };
    let t = Instant::now();
    let mesh = islets::triangulate(&input, &observed).map_err(|e| format!("{e:?}"))?;
    let total_ms = t.elapsed().as_secs_f64() * 1e3;
    use islets::Phase::*;
    let search_ms = clock.between(Islets, Output);
    let cdt_ms = clock.between(Validate, Islets);
    let islets_to_done_ms = clock.between(Islets, Done);

    let full_opts = islets::Options {
        domain: islets::Domain::ConvexHull,
        keep_islets: true,
        ..one
    };
    let t = Instant::now();
    let full = islets::triangulate(&input, &full_opts).map_err(|e| format!("{e:?}"))?;
    let full_tri_ms = t.elapsed().as_secs_f64() * 1e3;

    let polys: Vec<Poly> = (0..b.n_rings())
        .filter(|&k| b.ring_depth[k] % 2 == 1)
        .map(|k| {
            let xy: Vec<[f64; 2]> = b.ring(k).iter().map(|&i| b.points[i as usize]).collect();
            let mut lo = [f64::INFINITY; 2];
            let mut hi = [f64::NEG_INFINITY; 2];
            for p in &xy {
                for d in 0..2 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
            }
            Poly { lo, hi, xy }
        })
        .collect();
    let t = Instant::now();
    let centroid_islet_triangles = centroid_method(&b.points, &full.triangles, &polys);
    let centroid_ms = t.elapsed().as_secs_f64() * 1e3;
    Ok(Table1Row {
        triangles: mesh.triangles.len(),
        islet_triangles: mesh.summary.islet_triangles,
        total_ms,
        cdt_ms,
        search_ms,
        islets_to_done_ms,
        full_tri_ms,
        full_triangles: full.triangles.len(),
        centroid_ms,
        centroid_islet_triangles,
    })
}
