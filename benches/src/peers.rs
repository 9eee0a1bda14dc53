//! The Rust peers. Each `run_*` does its set-up (copies, index lists, buffers) outside
//! the timed region and times only the triangulation plus islet/hole removal; dropping
//! the result is not timed either.

use crate::format::BenchInput;
use std::num::NonZeroUsize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// What one timed run produced.
pub struct Run {
    pub ms: f64,
    pub triangles: usize,
    /// Extra numbers for the report (name, value).
    pub extra: Vec<(&'static str, f64)>,
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

pub struct IsletsInput {
    pub points: Vec<[f64; 2]>,
    pub rings: islets::PolylineSet,
    pub breaklines: islets::PolylineSet,
    /// The file's hole seeds (Triangle's; used only by [`run_islets_refine`]).
    pub seeds: Vec<[f64; 2]>,
}

impl IsletsInput {
    pub fn new(b: &BenchInput) -> Self {
        let rings = islets::PolylineSet {
            indices: b.ring_indices.clone(),
            starts: b.ring_starts.clone(),
        };
        let breaklines = islets::PolylineSet {
            indices: b.breakline_indices.clone(),
            starts: b.breakline_starts.clone(),
        };
        IsletsInput {
            points: b.points.clone(),
            rings,
            breaklines,
            seeds: b.seeds.clone(),
        }
    }
    pub fn input(&self) -> islets::Input<'_> {
        islets::Input {
            rings: self.rings.as_polylines(),
            breaklines: self.breaklines.as_polylines(),
            ..islets::Input::points(&self.points)
        }
    }
}

/// The default options (nesting parity, islets removed) with the Delaunay phase on one
/// thread: with the feature `parallel` the default (`threads: None`) would take every core,
/// and `triangulate_into` would allocate the strips' copies.
pub fn options_one_thread() -> islets::Options<'static> {
    islets::Options {
        threads: Some(NonZeroUsize::MIN),
        ..islets::Options::default()
    }
}

/// `islets::triangulate` with [`options_one_thread`], but the Delaunay phase on up to
/// `threads` threads (the `islets` peer: 1; `islets_threads`: 2). It allocates its
/// workspace and output inside the timed call, as the other peers do.
pub fn run_islets(inp: &IsletsInput, threads: usize) -> Result<Run, String> {
    let input = inp.input();
    let opts = islets::Options {
        threads: Some(NonZeroUsize::new(threads).ok_or("threads: 0")?),
        ..options_one_thread()
    };
    let t = Instant::now();
    let mesh = islets::triangulate(&input, &opts).map_err(|e| format!("{e:?}"))?;
    let ms = ms_since(t);
    let s = mesh.summary;
    Ok(Run {
        ms,
        triangles: mesh.triangles.len(),
        extra: vec![
            ("workspace_bytes", s.workspace_bytes as f64),
            ("vertices", s.vertices as f64),
            ("duplicates", s.duplicates as f64),
            ("islet_triangles", s.islet_triangles as f64),
            ("removed", s.removed as f64),
            ("steiner", mesh.steiner.len() as f64),
            ("crossings", s.crossings as f64),
            ("threads", s.threads as f64),
        ],
    })
}

/// The placement of a refinement peer (`islets_refine`, `islets_refine_petal`,
/// `islets_refine_farthest`), or `None` for a peer that does not refine.
pub fn refine_placement(peer: &str) -> Option<islets::Placement> {
    match peer {
        "islets_refine" => Some(islets::Placement::OffCenter),
        "islets_refine_petal" => Some(islets::Placement::Petal),
        "islets_refine_farthest" => Some(islets::Placement::Farthest),
        _ => None,
    }
}

/// The options of the refinement rows: Triangle's domain (`Domain::HoleSeeds`: eaten from
/// the hull and from each hole seed up to the constraints, as Triangle's `-p`) and its
/// `-q30` (`Quality::angle(30.0)`), everything else default.
pub fn refine_options(placement: islets::Placement) -> islets::Options<'static> {
    islets::Options {
        domain: islets::Domain::HoleSeeds,
        quality: islets::Quality {
            placement,
            ..islets::Quality::angle(30.0)
        },
        // Refinement runs on one thread anyway; said here so the rows mean that.
        ..options_one_thread()
    }
}

/// `islets::triangulate` with [`refine_options`] and the file's hole seeds; the same timing
/// rule as [`run_islets`] (the call only, workspace and output allocated inside it).
/// Returns the mesh too, for the quality measures taken outside the timing.
pub fn run_islets_refine(
    inp: &IsletsInput,
    placement: islets::Placement,
) -> Result<(Run, islets::Mesh), String> {
    let input = islets::Input {
        hole_seeds: &inp.seeds,
        ..inp.input()
    };
    let opts = refine_options(placement);
    let t = Instant::now();
    let mesh = islets::triangulate(&input, &opts).map_err(|e| format!("{e:?}"))?;
    let ms = ms_since(t);
    let s = mesh.summary;
    let run = Run {
        ms,
        triangles: mesh.triangles.len(),
        extra: vec![
            ("workspace_bytes", s.workspace_bytes as f64),
            ("vertices", s.vertices as f64),
            ("duplicates", s.duplicates as f64),
            ("steiner", mesh.steiner.len() as f64),
            ("crossings", s.crossings as f64),
            ("refined", s.refined as f64),
            ("min_angle_deg", s.min_angle_deg),
            ("left_input_angle", s.left_input_angle as f64),
            ("left_budget", s.left_budget as f64),
            ("left_unsplit", s.left_unsplit as f64),
        ],
    };
    Ok((run, mesh))
}

/// How many times one `islets::triangulate` call runs the pipeline (it counts the starts
/// of `Phase::Delaunay`): more than once when its first guess of room for added points
/// is too small and it starts again with four times more. Not timed.
pub fn islets_attempts(inp: &IsletsInput) -> Result<usize, String> {
    struct Count(AtomicUsize);
    impl islets::Observer for Count {
        fn phase(&self, phase: islets::Phase) {
            if phase == islets::Phase::Delaunay {
                self.0.fetch_add(1, Ordering::Relaxed);
            }
        }
    }
    let count = Count(AtomicUsize::new(0));
    let options = islets::Options {
        observer: Some(&count),
        ..options_one_thread()
    };
    islets::triangulate(&inp.input(), &options).map_err(|e| format!("{e:?}"))?;
    Ok(count.0.into_inner())
}

/// Buffers for the no-alloc path, allocated (and touched) once, outside the timing.
pub struct IntoBuffers {
    pub options: islets::Options<'static>,
    pub workspace: Vec<u32>,
    pub out: Vec<[u32; 3]>,
    pub steiner: Vec<islets::Steiner>,
}

impl IntoBuffers {
    pub fn new(inp: &IsletsInput) -> Result<Self, String> {
        let input = inp.input();
        let mut options = options_one_thread();
        let words = if input.breaklines.is_empty() {
            islets::sizing::workspace_words_bound(input.points.len(), input.segment_entries())
        } else {
            // Room for exactly the points this input needs, found by one untimed run
            // (a firmware caller would size it from its own bound on the crossings).
            let mesh = islets::triangulate(&input, &options).map_err(|e| format!("{e:?}"))?;
            options.steiner_capacity = mesh.steiner.len();
            islets::sizing::workspace_words(&input, &options)
        }
        .map_err(|e| format!("{e:?}"))?;
        let cap = options.steiner_capacity;
        // vec![1; n] writes every page, so no page fault is left for the timed region.
        Ok(IntoBuffers {
            options,
            workspace: vec![1u32; words],
            out: vec![[1u32; 3]; islets::sizing::max_triangles(input.points.len() + cap)],
            steiner: vec![islets::Steiner::default(); cap],
        })
    }
}

/// `islets::triangulate_into` in a preallocated workspace, on one thread
/// ([`options_one_thread`]): no allocation at all.
pub fn run_islets_into(inp: &IsletsInput, buf: &mut IntoBuffers) -> Result<Run, String> {
    let input = inp.input();
    let opts = buf.options;
    let t = Instant::now();
    let out = islets::Output {
        triangles: &mut buf.out,
        regions: None,
        depths: None,
        steiner: (opts.steiner_capacity > 0).then_some(&mut buf.steiner[..]),
    };
    let s = islets::triangulate_into(&input, &opts, &mut buf.workspace, out)
        .map_err(|e| format!("{e:?}"))?;
    let ms = ms_since(t);
    Ok(Run {
        ms,
        triangles: s.triangles,
        extra: vec![
            ("workspace_bytes", s.workspace_bytes as f64),
            ("steiner", s.steiner as f64),
        ],
    })
}

/// The spade and cdt peers here take ring edges only (their floods count every
/// constraint edge as a region boundary).
fn no_breaklines(b: &BenchInput) -> Result<(), String> {
    if b.n_breaklines() > 0 {
        return Err("breaklines: not run".into());
    }
    Ok(())
}

/// spade's `ConstrainedDelaunayTriangulation::bulk_load_cdt`, then a nesting-parity flood
/// over its faces (spade has no domain marking of its own): from the convex hull, every
/// constraint edge crossed flips inside/outside; odd faces are the domain.
pub fn run_spade(b: &BenchInput) -> Result<Run, String> {
    use spade::handles::{FixedFaceHandle, InnerTag};
    use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};
    no_breaklines(b)?;
    let verts: Vec<Point2<f64>> = b.points.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let edges = b.segments();
    let t = Instant::now();
    let cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(verts, edges)
        .map_err(|e| format!("{e:?}"))?;
    let count = if cdt.num_constraints() == 0 {
        cdt.num_inner_faces()
    } else {
        let mut level = vec![u32::MAX; cdt.num_all_faces()];
        let mut stack: Vec<FixedFaceHandle<InnerTag>> = Vec::new();
        for e in cdt.convex_hull() {
            let e = if e.face().is_outer() { e.rev() } else { e };
            if let Some(f) = e.face().as_inner() {
                let f = f.fix();
                if level[f.index()] == u32::MAX {
                    level[f.index()] = e.is_constraint_edge() as u32;
                    stack.push(f);
                }
            }
        }
        let mut odd = 0;
        while let Some(f) = stack.pop() {
            let l = level[f.index()];
            odd += (l & 1) as usize;
            for e in cdt.face(f).adjacent_edges() {
                if let Some(n) = e.rev().face().as_inner() {
                    let n = n.fix();
                    if level[n.index()] == u32::MAX {
                        level[n.index()] = l + e.is_constraint_edge() as u32;
                        stack.push(n);
                    }
                }
            }
        }
        odd
    };
    let ms = ms_since(t);
    drop(cdt);
    Ok(Run {
        ms,
        triangles: count,
        extra: vec![],
    })
}

/// The `cdt` crate (Formlabs): `triangulate_with_edges`, which removes the triangles
/// outside the rings and inside holes by its own odd-even flood.
pub fn run_cdt(b: &BenchInput) -> Result<Run, String> {
    no_breaklines(b)?;
    let pts: Vec<(f64, f64)> = b.points.iter().map(|p| (p[0], p[1])).collect();
    let edges: Vec<(usize, usize)> = b.segments().iter().map(|s| (s[0], s[1])).collect();
    let t = Instant::now();
    let r = std::panic::catch_unwind(|| {
        if edges.is_empty() {
            cdt::triangulate_points(&pts)
        } else {
            cdt::triangulate_with_edges(&pts, &edges)
        }
    });
    let ms = ms_since(t);
    match r {
        Ok(Ok(tris)) => Ok(Run {
            ms,
            triangles: tris.len(),
            extra: vec![],
        }),
        Ok(Err(e)) => Err(format!("{e:?}")),
        Err(_) => Err("panic".into()),
    }
}
