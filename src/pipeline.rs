//! The pipeline: [`run`] orders the stages of ARCHITECTURE.md; each stage lives in its
//! own folder and builds its own state from the run's [`Arenas`]:
//! 1. [`validate`]: coordinates, polyline arrays and indices, ring lengths, options.
//! 2. [`delaunay`] (or [`parallel`](crate::build::parallel)): Hilbert sort and Delaunay
//!    triangulation of all points; duplicates are merged into their first vertex and
//!    every polyline is read through that mapping.
//! 3. [`Embed`]: ring edges, then breakline edges, as constraints, naming the segments
//!    at fault on a crossing or an overlap. Unless crossings are refused, such an input
//!    (and every input under the winding rule, or refined) is embedded again by
//!    [`Resolve`] with the edge table, and stages 4 to 6 are [`winding`]'s.
//! 4. [`rings`]: the ring table, and the check at every vertex where rings meet.
//! 5. [`nesting`]: each ring's depth and parent.
//! 6. [`search`]: the islet search of the paper, or Triangle's hole seeds.
//!    6b. [`Refine`]: quality refinement of the domain.
//! 7. [`emit`](crate::classify::emit): kept triangles counter-clockwise by input index,
//!    with region id and depth.

use crate::build::{delaunay, validate};
use crate::classify::ctx::Ctx;
use crate::classify::emit::{Found, Sink};
#[cfg(feature = "resolve")]
use crate::classify::faces::Faces;
#[cfg(feature = "refine")]
use crate::classify::search::hole_seed_faces;
use crate::classify::search::{hole_seeds, search, Depths};
#[cfg(feature = "resolve")]
use crate::classify::winding;
use crate::classify::{nesting, rings};
use crate::constrain::embed::Embed;
use crate::constrain::Counts;
#[cfg(feature = "resolve")]
use crate::constrain::{edges::Edges, resolve::Resolve};
use crate::error::Error;
use crate::geom::verts::input_verts;
#[cfg(feature = "resolve")]
use crate::geom::verts::WithAdded;
use crate::input::Input;
#[cfg(feature = "resolve")]
use crate::options::Fill;
use crate::options::{Domain, Options, MAX_THREADS, MIN_STRIP_POINTS};
#[cfg(feature = "refine")]
use crate::output::Quiet;
#[cfg(feature = "resolve")]
use crate::output::Steiner;
use crate::output::{Observer, Phase, Summary};
#[cfg(feature = "refine")]
use crate::refine::{Refine, Report};
#[cfg(feature = "resolve")]
use crate::sizing::layout;
use crate::sizing::layout::Layout;
use crate::topo::arenas::Arenas;

/// [`run`]'s `threads` for the firmware path: one thread, and nothing allocated. Any
/// other value is the most threads the Delaunay phase may use (feature `parallel`), which
/// may then allocate copies of the points (and builds in place when that fails).
pub(crate) const NO_ALLOCATION: usize = 0;

/// From this many points one thread builds on a copy in insertion order (when it may
/// allocate): below, the points and the arena fit in the cache, and the copy only costs.
#[cfg(feature = "parallel")]
const COPY_MIN_POINTS: usize = 1 << 16;

/// What a run knows for its summary before the classification.
struct Run<'l> {
    layout: &'l Layout,
    built: delaunay::Built,
    points: usize,
    rings: usize,
    threads: usize,
}

impl Run<'_> {
    /// The summary of the run, from what each stage found (refinement's part in
    /// `refined`).
    fn summary(&self, found: Found, counts: Counts, steiner: usize) -> Summary {
        Summary {
            points: self.points,
            vertices: self.built.vertices + steiner,
            duplicates: self.built.duplicates,
            triangles: found.written,
            removed: found.removed,
            islet_triangles: found.islets,
            constraint_edges: counts.constraint_edges,
            splits: counts.splits,
            rings: self.rings,
            workspace_bytes: self.layout.total * 4,
            steiner,
            crossings: counts.crossings,
            overlaps: counts.overlaps,
            z_conflicts: counts.z_conflicts,
            threads: self.threads,
            ..Summary::default()
        }
    }
}

/// Runs the whole pipeline (see the module docs) in `workspace`, writing into `out`, with
/// the Delaunay phase on up to `threads` threads (with the `parallel` feature), or with
/// [`NO_ALLOCATION`].
pub(crate) fn run(
    input: &Input<'_>,
    options: &Options,
    workspace: &mut [u32],
    mut out: Sink<'_>,
    threads: usize,
) -> Result<Summary, Error> {
    let observer = options.observer_or_quiet();
    options.phase(Phase::Validate);
    let layout = Layout::for_input(input, options)?;
    let added = out.take_added();
    if added.len() < layout.steiner {
        return Err(Error::OutputTooSmall {
            needed: layout.steiner,
            got: added.len(),
        });
    }
    let added = &mut added[..layout.steiner];
    let mut a = layout.arenas(workspace, input.rings.len())?;
    validate::input(input, options, layout.ring_slots)?;

    options.phase(Phase::Delaunay);
    let (built, threads) = triangulate_points(input.points, &mut a, options, threads, observer)?;
    let run = Run {
        layout: &layout,
        built,
        points: input.points.len(),
        rings: input.rings.len(),
        threads,
    };

    options.phase(Phase::Constrain);
    a.marks.clear_all();
    #[cfg(not(feature = "resolve"))]
    {
        // Without the edge table every run is the fast path's: `Options::check` refuses
        // the winding rule and refinement, and crossings are refused.
        let _ = added;
        let (found, counts) = clean(input, options, &mut a, &mut out, run.threads, observer)?;
        options.phase(Phase::Done);
        Ok(run.summary(found, counts, 0))
    }
    #[cfg(feature = "resolve")]
    with_edge_table(input, options, &run, a, added, out, observer)
}

/// Stages 3 to 7 of a run that may need the edge table (feature `resolve`): the fast
/// path first where it can serve, then the edge table's embedding, refinement and the
/// winding rule's classification. `added` is the room for added points.
#[cfg(feature = "resolve")]
fn with_edge_table(
    input: &Input<'_>,
    options: &Options,
    run: &Run,
    mut a: Arenas,
    added: &mut [Steiner],
    mut out: Sink<'_>,
    observer: &dyn Observer,
) -> Result<Summary, Error> {
    let layout = run.layout;
    let resolving = layout::topology(options) && options.resolves();
    let refining = options.quality.is_on();
    if options.fill == Fill::EvenOdd {
        // Refinement starts from the mesh the same run without it makes (so that its
        // heights lie on that surface): the fast path's embedding first, even where it
        // stops at a crossing. Without refinement the fast path classifies too, without
        // the edge table, while nothing needs it.
        let fast = if refining {
            let mut embed = Embed::new(input, &mut a);
            embed
                .rings(observer)
                .and_then(|()| embed.breaklines())
                .map(|()| None)
        } else {
            clean(input, options, &mut a, &mut out, run.threads, observer).map(Some)
        };
        match fast {
            Ok(Some((found, counts))) => {
                options.phase(Phase::Done);
                return Ok(run.summary(found, counts, 0));
            }
            Err(e) if !resolving || !messy(&e) => return Err(e),
            // Start again with the edge table, from the same Delaunay triangulation.
            _ => a.mesh.clear_flags(),
        }
    }
    a.marks.clear_all();

    let mut edges = Edges::new(core::mem::take(&mut a.edges));
    let mut resolve = Resolve::new(
        input,
        &mut a,
        &mut edges,
        &mut added[..layout.crossings],
        !resolving,
    );
    resolve.rings(observer)?;
    resolve.breaklines()?;
    #[cfg_attr(not(feature = "refine"), allow(unused_mut))]
    let (counts, mut steiner) = (resolve.counts, resolve.n_added);

    #[cfg(feature = "refine")]
    let mut report = Report::default();
    #[cfg_attr(not(feature = "refine"), allow(unused_mut))]
    let mut faces = Faces::new(core::mem::take(&mut a.refine.faces));
    #[cfg(feature = "refine")]
    if refining {
        options.phase(Phase::Islets);
        domain(
            input,
            options,
            &mut a,
            &mut edges,
            &mut faces,
            &added[..steiner],
            counts.constraint_edges > 0,
        )?;
        options.phase(Phase::Refine);
        let mut refine = Refine::new(input, options, &mut a, &edges, &mut faces, added, steiner);
        refine.run()?;
        report = refine.report();
        a.marks.clear_all();
        a.spill.clear_all();
        steiner += report.added;
    }
    let verts = WithAdded {
        input: input.points,
        added: &added[..steiner],
    };

    if !refining {
        options.phase(Phase::Islets);
    }
    a.spill.clear_all();
    let found = if refining {
        // The faces of the domain pass, as refinement handed them on.
        options.phase(Phase::Output);
        faces.write(&mut a.mesh, &a.kept, &mut out)?
    } else if options.domain == Domain::HoleSeeds {
        let any = counts.constraint_edges > 0;
        let mut ctx = Ctx::new(input, &mut a.mesh, a.vinfo, &mut a.marks, &[]);
        ctx.workers = run.threads;
        hole_seeds(
            &verts,
            &mut ctx,
            &mut a.spill,
            options,
            any,
            &mut out,
            observer,
        )?
    } else {
        let mut arenas = winding::Arenas::new(&mut a, &mut edges, None);
        let hull_is_domain = options.domain == Domain::ConvexHull || input.rings.is_empty();
        winding::regions(&mut arenas, options, hull_is_domain, &mut out, observer)?
    };
    options.phase(Phase::Done);
    let summary = run.summary(found, counts, steiner);
    #[cfg(feature = "refine")]
    let summary = refined(summary, report);
    Ok(summary)
}

/// `summary` with what refinement reports.
#[cfg(feature = "refine")]
fn refined(summary: Summary, r: Report) -> Summary {
    Summary {
        refined: r.added,
        min_angle_deg: r.min_angle_deg,
        left_input_angle: r.left_input_angle,
        left_budget: r.left_budget,
        left_unsplit: r.left_unsplit,
        ..summary
    }
}

/// Stage 2: sorts and triangulates every point into `a.mesh`, on up to `threads` threads
/// (feature `parallel`). Returns what the build found and the threads it ran on.
fn triangulate_points(
    points: &[[f64; 2]],
    a: &mut Arenas,
    options: &Options,
    threads: usize,
    observer: &dyn Observer,
) -> Result<(delaunay::Built, usize), Error> {
    let n = points.len();
    // Refinement's order follows the mesh's layout, which differs with the strips.
    let strips = if options.quality.is_on() {
        1
    } else {
        strips(n, threads)
    };
    #[cfg(feature = "parallel")]
    let parallel = if strips > 1 {
        crate::build::parallel::build(points, a.mesh.words(), a.vinfo, strips)
    } else if threads != NO_ALLOCATION && n >= COPY_MIN_POINTS {
        crate::build::parallel::build_copied(points, a.mesh.words(), a.vinfo)
    } else {
        None
    };
    #[cfg(not(feature = "parallel"))]
    let parallel: Option<(u32, delaunay::Built)> = None;
    Ok(match parallel {
        Some((triangles, built)) => {
            a.mesh.triangles = triangles;
            (built, strips)
        }
        None => {
            delaunay::sort_order(points, a.mesh.words());
            (delaunay::build(points, &mut a.mesh, a.vinfo, observer)?, 1)
        }
    })
}

/// Stages 5 and 6 for refinement: the triangles the output will hold, as `a.kept` bits,
/// and the faces they make, without writing anything. `added` are the points added so
/// far.
#[cfg(feature = "refine")]
fn domain<'w>(
    input: &Input,
    options: &Options,
    a: &mut Arenas<'w>,
    edges: &mut Edges<'w>,
    faces: &mut Faces,
    added: &[Steiner],
    any_constraint: bool,
) -> Result<(), Error> {
    a.spill.clear_all();
    if options.domain == Domain::HoleSeeds {
        let verts = WithAdded {
            input: input.points,
            added,
        };
        hole_seed_faces(&verts, a, faces, input.hole_seeds, options, any_constraint);
    } else {
        let mut arenas = winding::Arenas::new(a, edges, Some(faces));
        let hull_is_domain = options.domain == Domain::ConvexHull || input.rings.is_empty();
        winding::regions(
            &mut arenas,
            options,
            hull_is_domain,
            &mut Sink::Domain,
            &Quiet,
        )?;
    }
    Ok(())
}

/// Errors the edge table resolves: the fast path stops at them and the run starts again.
#[cfg(feature = "resolve")]
fn messy(e: &Error) -> bool {
    matches!(
        e,
        Error::ConstraintsCross { .. }
            | Error::ConstraintsOverlap { .. }
            | Error::RingSelfTouching { .. }
            | Error::RingsCross { .. }
            | Error::RingDegenerate { .. }
    )
}

/// Stages 3 to 7 without the edge table (clean topology, even-odd): the embedding, the
/// ring table, nesting and the paper's search.
fn clean(
    input: &Input,
    options: &Options,
    a: &mut Arenas,
    out: &mut Sink,
    threads: usize,
    observer: &dyn Observer,
) -> Result<(Found, Counts), Error> {
    let n_rings = input.rings.len();
    let mut embed = Embed::new(input, a);
    embed.rings(observer)?;
    embed.breaklines()?;
    let counts = Counts {
        splits: embed.splits,
        constraint_edges: embed.constraint_edges,
        ..Counts::default()
    };

    options.phase(Phase::Islets);
    a.spill.clear_all();
    let Arenas {
        mesh,
        vinfo,
        pairs,
        marks,
        spill,
        rings: ring_words,
        ..
    } = a;
    let found = if options.domain == Domain::HoleSeeds {
        let any = counts.constraint_edges > 0;
        let mut ctx = Ctx::new(input, mesh, vinfo, marks, &[]);
        ctx.workers = threads;
        let verts = input_verts!(input.points);
        hole_seeds(verts, &mut ctx, spill, options, any, out, observer)?
    } else {
        let table = rings::table(input, input.points, vinfo, mesh, pairs)?;
        let mut ctx = Ctx::new(input, mesh, vinfo, marks, table);
        ctx.workers = threads;
        rings::check_crossings(&mut ctx)?;
        let (depth, parent) = nesting::ring_words(ring_words, n_rings);
        nesting::nesting(&ctx, depth, parent)?;
        let hull_is_domain = options.domain == Domain::ConvexHull || n_rings == 0;
        let depths = Depths {
            depth,
            parent,
            hull_is_domain,
        };
        search(&mut ctx, spill, depths, options, out, observer)?
    };
    Ok((found, counts))
}

/// How many strips (threads) the Delaunay phase of `n` points uses when `threads` may run.
fn strips(n: usize, threads: usize) -> usize {
    threads.min(n / MIN_STRIP_POINTS).clamp(1, MAX_THREADS)
}
