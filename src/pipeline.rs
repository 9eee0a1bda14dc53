//! The pipeline: one function, [`run`], through the phases of ARCHITECTURE.md, each in
//! its own module:
//! 1. [`validate`]: coordinates, polyline arrays and indices, ring lengths.
//! 2. [`delaunay`]: Hilbert sort and Delaunay triangulation of all points;
//!    duplicates are merged into their first vertex and every polyline is read through
//!    that mapping ([`polyline`](crate::constrain::polyline)).
//! 3. [`embed`](crate::constrain::embed): ring edges, then breakline edges, as constraints
//!    ([`constrain`](crate::constrain::segment)), naming the segments at fault on a crossing or an
//!    overlap; a ring that passes a point twice is refused. Unless crossings are refused,
//!    such an input (and every input under the winding rule) is embedded again by
//!    [`resolve`](crate::constrain::resolve) with the edge table, and phases 4 to 6 are
//!    [`winding`](crate::classify::winding)'s.
//! 4. [`rings`]: the ring table (inner halves flagged, one entry per
//!    segment), and the check at every vertex where rings meet.
//! 5. [`nesting`]: each ring's depth and parent, by a short walk to the
//!    left from its extreme vertex.
//! 6. [`search`](crate::classify::search): the islet search of the paper, on a fixed stack with a
//!    spill set, or Triangle's hole seeds.
//! 7. [`output`](crate::classify::emit): kept triangles counter-clockwise by input index, with
//!    region id and depth.

use crate::build::delaunay;
use crate::build::validate;
use crate::classify::ctx::Ctx;
use crate::classify::emit::Sink;
use crate::classify::faces::Faces;
use crate::classify::nesting;
use crate::classify::rings;
use crate::classify::search::{hole_seed_faces, hole_seeds, search, Depths};
use crate::classify::winding;
use crate::constrain::edges::Edges;
use crate::constrain::embed::Embed;
use crate::constrain::resolve::{Counts, Resolve};
use crate::error::Error;
use crate::geom::verts::{pack, WithAdded};
use crate::input::Input;
use crate::options::{Crossings, Domain, Fill, Options};
use crate::output::{Observer, Phase, Summary};
use crate::refine::queue::{Pending, Queue};
use crate::refine::{Criteria, Refine, Report, Tin};
use crate::sizing::layout::{self, Layout, RING_WORDS};
use crate::topo::bits::Bits;
use crate::topo::mesh::Mesh;

/// [`run`]'s `threads` for the firmware path: one thread, and nothing allocated. Any
/// other value is the most threads the Delaunay phase may use (feature `parallel`), which
/// may then allocate copies of the points (and builds in place when that fails).
pub(crate) const NO_ALLOCATION: usize = 0;

/// From this many points one thread builds on a copy in insertion order (when it may
/// allocate): below, the points and the arena fit in the cache, and the copy only costs.
#[cfg(feature = "parallel")]
const COPY_MIN_POINTS: usize = 1 << 16;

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
    let observer = options.observer();
    options.phase(Phase::Validate);
    let points = input.points;
    let n = points.len();
    let layout = Layout::for_input(input, options)?;
    let added = out.take_added();
    if added.len() < layout.steiner {
        return Err(Error::OutputTooSmall {
            needed: layout.steiner,
            got: added.len(),
        });
    }
    let added = &mut added[..layout.steiner];
    let arenas = layout.split(workspace)?;
    validate::input(input, options, &layout)?;
    let n_rings = input.rings.len();

    options.phase(Phase::Delaunay);
    let vinfo = arenas.vinfo;
    // Refinement's order follows the mesh's layout, which differs with the strips.
    let strips = if options.quality.is_on() {
        1
    } else {
        strips(n, threads)
    };
    #[cfg(feature = "parallel")]
    let parallel = if strips > 1 {
        crate::build::parallel::build(points, arenas.half_edges, vinfo, strips)
    } else if threads != NO_ALLOCATION && n >= COPY_MIN_POINTS {
        crate::build::parallel::build_copied(points, arenas.half_edges, vinfo)
    } else {
        None
    };
    #[cfg(not(feature = "parallel"))]
    let parallel: Option<(u32, delaunay::Built)> = None;
    let threads = if parallel.is_some() { strips } else { 1 };
    if parallel.is_none() {
        delaunay::sort_order(points, arenas.half_edges);
    }
    let (half_edges, _) = arenas.half_edges.as_chunks_mut::<2>();
    let mut mesh = Mesh::new(half_edges);
    let built = match parallel {
        Some((triangles, built)) => {
            mesh.triangles = triangles;
            built
        }
        None => delaunay::build(points, &mut mesh, vinfo, observer)?,
    };
    let (pairs, _) = arenas.scratch.as_chunks_mut::<2>();

    options.phase(Phase::Constrain);
    let bitset = (2 * layout.half_edges / 6).div_ceil(32);
    let (mark_words, rest) = arenas.marks.split_at_mut(bitset);
    let (spill_words, kept_words) = rest.split_at_mut(bitset);
    let mut marks = Bits(mark_words);
    let mut spill = Bits(spill_words);
    marks.clear_all();
    let resolving = layout::topology(options) && options.crossings == Crossings::Resolve;
    let refining = options.quality.is_on();
    let summary =
        |(removed, islet_triangles, written), counts: Counts, steiner, r: Report| Summary {
            points: n,
            vertices: built.vertices + steiner,
            duplicates: built.duplicates,
            triangles: written,
            removed,
            islet_triangles,
            constraint_edges: counts.constraint_edges,
            splits: counts.splits,
            rings: n_rings,
            workspace_bytes: layout.total * 4,
            steiner,
            crossings: counts.crossings,
            overlaps: counts.overlaps,
            z_conflicts: counts.z_conflicts,
            refined: r.added,
            min_angle_deg: r.min_angle_deg,
            left_input_angle: r.left_input_angle,
            left_budget: r.left_budget,
            left_unsplit: r.left_unsplit,
            threads,
        };

    // Refinement starts from the mesh the same run without it makes (so that its heights
    // lie on that surface): the fast path's embedding first, even where it stops at a
    // crossing, as below.
    if options.fill == Fill::EvenOdd && refining {
        let mut embed = Embed {
            input,
            points,
            mesh: &mut mesh,
            vinfo: &mut *vinfo,
            pairs: &mut *pairs,
            marks: &mut marks,
            splits: 0,
            constraint_edges: 0,
        };
        match embed.rings(observer).and_then(|()| embed.breaklines()) {
            Err(e) if !resolving || !messy(&e) => return Err(e),
            _ => mesh.clear_flags(),
        }
    }
    // The fast path, without the edge table, while nothing needs it.
    if options.fill == Fill::EvenOdd && !refining {
        let arenas = CleanArenas {
            mesh: &mut mesh,
            vinfo: &mut *vinfo,
            pairs: &mut *pairs,
            marks: &mut marks,
            spill: &mut spill,
            rings: &mut *arenas.rings,
        };
        match clean(input, options, arenas, &mut out, observer) {
            Ok((found, counts)) => {
                options.phase(Phase::Done);
                return Ok(summary(found, counts, 0, Report::default()));
            }
            Err(e) if !resolving || !messy(&e) => return Err(e),
            // Start again with the edge table, from the same Delaunay triangulation.
            Err(_) => mesh.clear_flags(),
        }
    }
    marks.clear_all();

    let mut edges = Edges::new(arenas.edges);
    // Per ring: 1 when it passes a point twice or crosses itself (its inside is then not
    // one side of its edges; see `winding`).
    let nonsimple = &mut arenas.rings[..n_rings];
    nonsimple.fill(0);
    let segments = input.segment_entries();
    let mut resolve = Resolve {
        input,
        mesh: &mut mesh,
        vinfo,
        pairs,
        edges: &mut edges,
        // Crossings take room only up to theirs: the edge table is sized for them.
        added: &mut added[..layout.crossings],
        n_added: 0,
        refuse: !resolving,
        marks: &mut marks,
        nonsimple: &mut *nonsimple,
        ring: crate::constrain::edges::NONE,
        chain: heapless::Vec::new(),
        counts: Counts::default(),
        budget: 64 * (segments + layout.crossings) + 4096,
    };
    resolve.rings(observer)?;
    resolve.breaklines()?;
    let (counts, mut steiner) = (resolve.counts, resolve.n_added);

    let mut report = Report::default();
    let mut kept = Bits(kept_words);
    let (tin_words, rest) = arenas
        .refine
        .split_at_mut(layout.tin.min(arenas.refine.len()));
    let (shell, rest) = rest.split_at_mut(if refining { layout.steiner } else { 0 });
    let (queue_words, rest) = rest.split_at_mut(layout.queue);
    let (pending_words, rest) = rest.split_at_mut(layout.pending);
    let (coord_words, face_words) = rest.split_at_mut(layout.coords);
    let mut faces = Faces::new(face_words);
    if refining {
        options.phase(Phase::Islets);
        let room = Room {
            layout: &layout,
            tin: tin_words,
            shell,
            queue: queue_words,
            pending: pending_words,
            coords: coord_words.as_chunks_mut::<4>().0,
        };
        let mut domain = DomainArenas {
            faces: &mut faces,
            mesh: &mut mesh,
            vinfo: &mut *vinfo,
            edges: &mut edges,
            marks: &mut marks,
            spill: &mut spill,
            kept: &mut kept,
            nonsimple: &*nonsimple,
        };
        domain.find(
            input,
            options,
            &added[..steiner],
            counts.constraint_edges > 0,
        )?;
        options.phase(Phase::Refine);
        report = refine_mesh(input, options, &mut domain, room, added, steiner)?;
        steiner += report.added;
    }
    let verts = WithAdded {
        input: points,
        added: &added[..steiner],
    };

    if !refining {
        options.phase(Phase::Islets);
    }
    let vinfo: &[u32] = vinfo;
    spill.clear_all();
    let found = if refining {
        // The faces of the domain pass, as refinement handed them on.
        options.phase(Phase::Output);
        faces.write(&mut mesh, &kept, &mut out)?
    } else if options.domain == Domain::HoleSeeds {
        let mut ctx = Ctx {
            points,
            input,
            vinfo,
            mesh: &mut mesh,
            marks: &mut marks,
            table: &[],
        };
        let any = counts.constraint_edges > 0;
        hole_seeds(
            &verts, &mut ctx, &mut spill, options, any, &mut out, observer,
        )?
    } else {
        let mut arenas = winding::Arenas {
            mesh: &mut mesh,
            vinfo,
            edges: &mut edges,
            marks: &mut marks,
            spill: &mut spill,
            kept: &mut kept,
            nonsimple,
            faces: None,
        };
        let hull_is_domain = options.domain == Domain::ConvexHull || n_rings == 0;
        winding::regions(&mut arenas, options, hull_is_domain, &mut out, observer)?
    };
    options.phase(Phase::Done);
    Ok(summary(found, counts, steiner, report))
}

/// The arenas the domain and refinement work in.
struct DomainArenas<'a, 'w> {
    faces: &'a mut Faces<'w>,
    mesh: &'a mut Mesh<'w>,
    vinfo: &'a mut [u32],
    edges: &'a mut Edges<'w>,
    marks: &'a mut Bits<'w>,
    spill: &'a mut Bits<'w>,
    kept: &'a mut Bits<'w>,
    nonsimple: &'a [u32],
}

impl DomainArenas<'_, '_> {
    /// The triangles the output will hold, as `kept` bits: the classification of phases
    /// 5 and 6 without writing anything.
    fn find(
        &mut self,
        input: &Input,
        options: &Options,
        added: &[crate::output::Steiner],
        any_constraint: bool,
    ) -> Result<(), Error> {
        let quiet = options.without_observer();
        let mut sink = Sink::Domain;
        self.spill.clear_all();
        if options.domain == Domain::HoleSeeds {
            let verts = WithAdded {
                input: input.points,
                added,
            };
            hole_seed_faces(
                &verts,
                self.mesh,
                self.marks,
                self.spill,
                input.hole_seeds,
                options,
                any_constraint,
                self.faces,
                self.kept,
            );
        } else {
            let mut arenas = winding::Arenas {
                mesh: self.mesh,
                vinfo: self.vinfo,
                edges: self.edges,
                marks: self.marks,
                spill: self.spill,
                kept: self.kept,
                nonsimple: self.nonsimple,
                faces: Some(&mut *self.faces),
            };
            let hull_is_domain = options.domain == Domain::ConvexHull || input.rings.is_empty();
            winding::regions(
                &mut arenas,
                options,
                hull_is_domain,
                &mut sink,
                quiet.observer(),
            )?;
        }
        Ok(())
    }
}

/// Refinement's words of the workspace: for the copy of the mesh (heights), the shell
/// centres, the queue.
struct Room<'a, 'w> {
    layout: &'a Layout,
    tin: &'w mut [u32],
    shell: &'w mut [u32],
    queue: &'w mut [u32],
    pending: &'w mut [u32],
    /// Every vertex's coordinates (`verts::Packed`), written here.
    coords: &'w mut [[u32; 4]],
}

/// Phase 6b: quality refinement of the domain (`refine`), with `crossings` points added
/// so far. Returns its report; the points it adds follow those in `added`.
fn refine_mesh(
    input: &Input,
    options: &Options,
    a: &mut DomainArenas,
    room: Room,
    added: &mut [crate::output::Steiner],
    crossings: usize,
) -> Result<Report, Error> {
    let q = &options.quality;
    let m = room.layout.steiner;
    let (tin_words, shell, queue_words) = (room.tin, room.shell, room.queue);
    let tin = if tin_words.is_empty() {
        None
    } else {
        let (he, rest) = tin_words.split_at_mut(2 * room.layout.half_edges);
        let (tin_vinfo, hint) = rest.split_at_mut(room.layout.n);
        let (he, _) = he.as_chunks_mut::<2>();
        let copy = a.mesh.copy_into(he);
        tin_vinfo.copy_from_slice(&a.vinfo[..room.layout.n]);
        Some(Tin {
            mesh: copy,
            vinfo: &*tin_vinfo,
            hint,
        })
    };
    a.marks.clear_all();
    a.spill.clear_all();
    let allowed = q.max_steiner.unwrap_or(usize::MAX);
    let room_points = allowed.min(m - crossings);
    let triangles = a.mesh.triangles as usize;
    let n = input.points.len();
    let (input_words, added_words) = room.coords.split_at_mut(n);
    for (w, p) in input_words.iter_mut().zip(input.points) {
        *w = pack(*p);
    }
    for (w, s) in added_words.iter_mut().zip(&added[..crossings]) {
        *w = pack(s.point);
    }
    let mut r = Refine {
        input,
        mesh: &mut *a.mesh,
        vinfo: &mut *a.vinfo,
        edges: &*a.edges,
        added,
        n_added: crossings,
        first: crossings,
        kept: &mut *a.kept,
        queue: Queue::new(queue_words),
        faces: &mut *a.faces,
        seen: &mut *a.spill,
        shell,
        tin,
        criteria: Criteria::new(q),
        split_segments: q.split_segments,
        allowed,
        steps: room_points
            .saturating_add(triangles)
            .saturating_mul(64)
            .saturating_add(4096),
        encroached: Pending::new(room.pending),
        out_of_budget: false,
        base_exponent: 0,
        region: crate::refine::region::Region::new(),
        scale: input
            .points
            .iter()
            .fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs())),
        coords: room.coords,
    };
    r.run()?;
    let report = r.report();
    a.marks.clear_all();
    a.spill.clear_all();
    Ok(report)
}

/// Errors the edge table resolves: the fast path stops at them and the run starts again.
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

/// The arenas of the fast path.
struct CleanArenas<'a, 'w> {
    mesh: &'a mut Mesh<'w>,
    vinfo: &'a mut [u32],
    pairs: &'a mut [[u32; 2]],
    marks: &'a mut Bits<'w>,
    spill: &'a mut Bits<'w>,
    rings: &'a mut [u32],
}

/// Phases 3 to 7 without the edge table (clean topology, even-odd): the embedding of
/// [`embed`](crate::constrain::embed), the ring table, nesting and the paper's search. Returns
/// `((removed, islet triangles, written), counts)`.
fn clean(
    input: &Input,
    options: &Options,
    a: CleanArenas,
    out: &mut Sink,
    observer: &dyn Observer,
) -> Result<((usize, usize, usize), Counts), Error> {
    let points = input.points;
    let n_rings = input.rings.len();
    let mut embed = Embed {
        input,
        points,
        mesh: &mut *a.mesh,
        vinfo: &mut *a.vinfo,
        pairs: &mut *a.pairs,
        marks: &mut *a.marks,
        splits: 0,
        constraint_edges: 0,
    };
    embed.rings(observer)?;
    embed.breaklines()?;
    let counts = Counts {
        splits: embed.splits,
        constraint_edges: embed.constraint_edges,
        ..Counts::default()
    };

    options.phase(Phase::Islets);
    a.spill.clear_all();
    let mut ctx = Ctx {
        points,
        input,
        vinfo: a.vinfo,
        mesh: a.mesh,
        marks: a.marks,
        table: &[],
    };
    let found = if options.domain == Domain::HoleSeeds {
        let any = counts.constraint_edges > 0;
        hole_seeds(points, &mut ctx, a.spill, options, any, out, observer)?
    } else {
        ctx.table = rings::table(input, points, ctx.vinfo, ctx.mesh, a.pairs)?;
        rings::check_crossings(&mut ctx)?;
        let (ring_words, _) = a.rings.split_at_mut(RING_WORDS * n_rings);
        let (depth, parent) = ring_words.split_at_mut(n_rings);
        nesting::nesting(&ctx, depth, parent)?;
        let hull_is_domain = options.domain == Domain::ConvexHull || n_rings == 0;
        let depths = Depths {
            depth,
            parent,
            hull_is_domain,
        };
        search(&mut ctx, a.spill, depths, options, out, observer)?
    };
    Ok((found, counts))
}

/// How many strips (threads) the Delaunay phase of `n` points uses when `threads` may run.
fn strips(n: usize, threads: usize) -> usize {
    threads
        .min(n / crate::options::MIN_STRIP_POINTS)
        .clamp(1, crate::options::MAX_THREADS)
}
