//! The pipeline: one function, [`run`], through the phases of ARCHITECTURE.md, each in
//! its own module:
//! 1. [`validate`]: coordinates, polyline arrays and indices, ring lengths.
//! 2. [`delaunay`]: Hilbert sort and Delaunay triangulation of all points;
//!    duplicates are merged into their first vertex and every polyline is read through
//!    that mapping ([`polyline`](crate::polyline)).
//! 3. [`embed`](crate::embed): ring edges, then breakline edges, as constraints
//!    ([`constrain`](crate::constrain)), naming the segments at fault on a crossing or an
//!    overlap; a ring that passes a point twice is refused.
//! 4. [`rings`]: the ring table (inner halves flagged, one entry per
//!    segment), and the check at every vertex where rings meet.
//! 5. [`nesting`]: each ring's depth and parent, by a short walk to the
//!    left from its extreme vertex.
//! 6. [`search`](crate::search): the islet search of the paper, on a fixed stack with a
//!    spill set, or Triangle's hole seeds.
//! 7. [`output`](crate::output): kept triangles counter-clockwise by input index, with
//!    region id and depth.

use crate::bits::Bits;
use crate::delaunay;
use crate::embed::Embed;
use crate::mesh::Mesh;
use crate::output::Sink;
use crate::search::{hole_seeds, search, Depths};
use crate::storage::{Layout, RING_WORDS};
use crate::{nesting, rings, validate};
use crate::{Domain, Error, Input, Observer, Options, Phase, Summary};

/// Default capacity of the islet search stack (entries of 4 bytes).
pub const DEFAULT_STACK: usize = 1024;

/// What phases 4 to 7 share.
pub(crate) struct Ctx<'a, 'w> {
    pub(crate) points: &'a [[f64; 2]],
    pub(crate) input: &'a Input<'a>,
    pub(crate) vinfo: &'a [u32],
    pub(crate) mesh: Mesh<'w>,
    pub(crate) marks: Bits<'w>,
    /// The ring table (see [`ring_of`](crate::rings::ring_of)).
    pub(crate) table: &'a [[u32; 2]],
}

/// Runs the whole pipeline (see the module docs) in `workspace`, writing into `out`.
pub(crate) fn run<const STACK: usize>(
    input: &Input<'_>,
    options: &Options,
    workspace: &mut [u32],
    mut out: Sink<'_>,
    observer: &mut dyn Observer,
) -> Result<Summary, Error> {
    const {
        assert!(
            STACK >= 1,
            "the islet search stack needs room for one entry"
        )
    };
    observer.phase(Phase::Validate);
    let points = input.points;
    let n = points.len();
    let layout = Layout::for_input(input, options)?;
    let arenas = layout.split(workspace)?;
    validate::input(input, options, &layout)?;
    let n_rings = input.rings.len();

    observer.phase(Phase::Delaunay);
    delaunay::sort_order(points, arenas.half_edges);
    let (half_edges, _) = arenas.half_edges.as_chunks_mut::<2>();
    let mut mesh = Mesh::new(half_edges);
    let vinfo = arenas.vinfo;
    let built = delaunay::build(points, &mut mesh, vinfo, observer)?;
    let (pairs, _) = arenas.scratch.as_chunks_mut::<2>();

    observer.phase(Phase::Constrain);
    let bitset = (2 * layout.half_edges / 6).div_ceil(32);
    let (mark_words, rest) = arenas.marks.split_at_mut(bitset);
    let (spill_words, _kept_words) = rest.split_at_mut(bitset);
    let mut marks = Bits(mark_words);
    marks.clear_all();
    let mut embed = Embed {
        input,
        points,
        mesh: &mut mesh,
        vinfo,
        pairs,
        marks: &mut marks,
        splits: 0,
        constraint_edges: 0,
    };
    embed.rings(observer)?;
    embed.breaklines()?;
    let (splits, constraint_edges) = (embed.splits, embed.constraint_edges);

    observer.phase(Phase::Islets);
    let vinfo: &[u32] = vinfo;
    let mut spill = Bits(spill_words);
    spill.clear_all();
    let mut ctx = Ctx {
        points,
        input,
        vinfo,
        mesh,
        marks,
        table: &[],
    };
    let (removed, islet_triangles, written) = if options.domain == Domain::HoleSeeds {
        hole_seeds::<STACK>(
            &mut ctx,
            &mut spill,
            options,
            constraint_edges > 0,
            &mut out,
            observer,
        )?
    } else {
        ctx.table = rings::table(input, points, vinfo, &mut ctx.mesh, pairs)?;
        rings::check_crossings(&mut ctx)?;
        let (ring_words, _) = arenas.rings.split_at_mut(RING_WORDS * n_rings);
        let (depth, parent) = ring_words.split_at_mut(n_rings);
        nesting::nesting(&ctx, depth, parent)?;
        let hull_is_domain = options.domain == Domain::ConvexHull || n_rings == 0;
        search::<STACK>(
            &mut ctx,
            &mut spill,
            Depths {
                depth,
                parent,
                hull_is_domain,
            },
            options,
            &mut out,
            observer,
        )?
    };

    observer.phase(Phase::Done);
    Ok(Summary {
        points: n,
        vertices: built.vertices,
        duplicates: built.duplicates,
        triangles: written,
        removed,
        islet_triangles,
        constraint_edges,
        splits,
        rings: n_rings,
        workspace_bytes: layout.total * 4,
        steiner: 0,
        crossings: 0,
        overlaps: 0,
        z_conflicts: 0,
    })
}
