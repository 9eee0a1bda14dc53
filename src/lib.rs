//! # islets
//!
//! Constrained Delaunay triangulation (CDT) of terrain points with islets: an outer
//! boundary, lakes (holes), islands in lakes, nested to any depth, and open breaklines.
//! The method is the one of Dong Wei and Xinghua Liu, *Study on Delaunay Triangulation
//! with the Islets Constraints* (2010): triangulate every point, embed every ring edge as
//! a constraint, then find the triangles inside each islet by a stack-driven search that
//! crosses only non-constraint edges, and delete them or keep them with a region id.
//!
//! The core is `#![no_std]` and does not allocate inside the algorithm: every arena lives
//! in one caller-provided workspace of [`workspace_size`] bytes ([`triangulate_into`]).
//! With the `alloc` feature (default), [`triangulate`] sizes that workspace once with a
//! `Vec` and returns a [`Mesh`].
//!
//! ```
//! use islets::{triangulate, Input, Options, PolylineSet};
//! // A 4x4 square of land with a 2x2 lake in the middle.
//! let points = [
//!     [0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0],
//!     [1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0],
//! ];
//! let rings = PolylineSet::from_slices(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
//! let input = Input { rings: rings.as_polylines(), ..Input::points(&points) };
//! let mesh = triangulate(&input, &Options::default()).unwrap();
//! assert_eq!(mesh.triangles.len(), 8); // the lake's 2 triangles are removed
//! assert_eq!(mesh.summary.removed, 2);
//! ```
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(any(test, feature = "parallel"))]
extern crate std;

mod bits;
mod cavity;
#[cfg(feature = "alloc")]
pub mod check;
mod constrain;
mod dd;
mod delaunay;
mod edges;
mod embed;
pub mod error;
#[cfg(feature = "alloc")]
mod estimate;
mod faces;
mod intersect;
mod mesh;
pub mod metrics;
mod nesting;
mod output;
#[cfg(feature = "parallel")]
mod parallel;
mod pipeline;
mod placement;
mod polyline;
pub mod predicates;
mod prefetch;
mod queue;
mod refine;
mod region;
mod resolve;
mod rings;
mod room;
mod search;
mod sort;
mod steiner;
pub mod storage;
mod validate;
mod verts;
mod winding;

pub use error::{Error, Polyline, Segment};
#[cfg(feature = "alloc")]
pub use room::{crossing_capacity_for, crossing_guess, next_room_for, sized, steiner_capacity_for};
pub use room::{next_room, next_steiner_capacity, refinement_estimate};
pub use storage::{
    max_triangles, workspace_size, workspace_size_for, workspace_words, workspace_words_for,
    MAX_POINTS,
};

/// Smallest non-zero coordinate magnitude accepted: below it the exact predicates could
/// underflow (2^-190).
pub const MIN_COORDINATE: f64 = f64::from_bits((1023 - 190) << 52);
/// Largest coordinate magnitude accepted: above it the exact predicates could overflow
/// (2^250).
pub const MAX_COORDINATE: f64 = f64::from_bits((1023 + 250) << 52);

/// A set of polylines (rings or breaklines) in compressed form: polyline `k` is
/// `indices[starts[k] .. starts[k + 1]]`, a list of point indices. `starts` has one more
/// entry than there are polylines and ends with `indices.len()`; an empty `starts` means
/// no polylines.
#[derive(Clone, Copy, Debug, Default)]
pub struct Polylines<'a> {
    /// Point indices of all polylines, one after another.
    pub indices: &'a [u32],
    /// Where each polyline starts in `indices`, plus the end.
    pub starts: &'a [u32],
}

impl<'a> Polylines<'a> {
    /// No polylines at all.
    pub const EMPTY: Polylines<'static> = Polylines {
        indices: &[],
        starts: &[],
    };

    /// Wraps the two arrays; they are checked when triangulating.
    pub const fn new(indices: &'a [u32], starts: &'a [u32]) -> Self {
        Polylines { indices, starts }
    }

    /// Number of polylines.
    pub fn len(&self) -> usize {
        self.starts.len().saturating_sub(1)
    }

    /// True when there are no polylines.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Polyline `k`, or `None` when it does not exist or `starts` is malformed there.
    pub fn get(&self, k: usize) -> Option<&'a [u32]> {
        let lo = *self.starts.get(k)? as usize;
        let hi = *self.starts.get(k + 1)? as usize;
        self.indices.get(lo..hi)
    }
}

/// An owned [`Polylines`], built from nested lists.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PolylineSet {
    /// Point indices of all polylines.
    pub indices: alloc::vec::Vec<u32>,
    /// Start of each polyline, plus the end.
    pub starts: alloc::vec::Vec<u32>,
}

#[cfg(feature = "alloc")]
impl PolylineSet {
    /// Builds the set from one slice of point indices per polyline.
    pub fn from_slices<S: AsRef<[u32]>>(polylines: &[S]) -> Self {
        let mut set = PolylineSet::default();
        for p in polylines {
            set.push(p.as_ref());
        }
        set
    }

    /// Appends one polyline.
    pub fn push(&mut self, polyline: &[u32]) {
        if self.starts.is_empty() {
            self.starts.push(0);
        }
        self.indices.extend_from_slice(polyline);
        self.starts.push(self.indices.len() as u32);
    }

    /// Borrows the set as [`Polylines`].
    pub fn as_polylines(&self) -> Polylines<'_> {
        Polylines::new(&self.indices, &self.starts)
    }
}

/// What to triangulate. Points are never copied; output triangles refer to them by index.
#[derive(Clone, Copy, Debug, Default)]
pub struct Input<'a> {
    /// The points `(x, y)`. A `z` rides along with the caller: it is never needed here.
    pub points: &'a [[f64; 2]],
    /// Closed rings (boundaries and islets), in any orientation; a repeated closing point
    /// is allowed. Their roles come from nesting (see [`Domain`]).
    pub rings: Polylines<'a>,
    /// Open breaklines: constraint edges that do not bound a region.
    pub breaklines: Polylines<'a>,
    /// Hole seed points, used only by [`Domain::HoleSeeds`].
    pub hole_seeds: &'a [[f64; 2]],
    /// Heights, one per point, or empty. Only used to give added (Steiner) points a
    /// height, interpolated along the constraint they lie on ([`Steiner::z`]).
    pub z: &'a [f64],
}

impl<'a> Input<'a> {
    /// Just points: the Delaunay triangulation of their convex hull.
    pub fn points(points: &'a [[f64; 2]]) -> Self {
        Input {
            points,
            ..Input::default()
        }
    }

    /// Total number of polyline vertex entries (rings plus breaklines): the
    /// `n_segments` argument of [`workspace_size`] for this input.
    pub fn segment_entries(&self) -> usize {
        self.rings.indices.len() + self.breaklines.indices.len()
    }

    /// The segment with global number `id` ([`Steiner::segments`]): edge `i` of the ring
    /// or breakline whose entry `id` is.
    pub fn segment(&self, id: u32) -> Option<Segment> {
        let id = id as usize;
        let r = self.rings.indices.len();
        let (set, local, ring) = if id < r {
            (&self.rings, id, true)
        } else {
            (&self.breaklines, id - r, false)
        };
        let k = set
            .starts
            .partition_point(|&s| s as usize <= local)
            .checked_sub(1)?;
        let start = *set.starts.get(k)? as usize;
        if local >= *set.starts.get(k + 1)? as usize {
            return None;
        }
        let edge = (local - start) as u32;
        Some(Segment {
            polyline: if ring {
                Polyline::Ring(k as u32)
            } else {
                Polyline::Breakline(k as u32)
            },
            edge,
        })
    }
}

/// Which triangles make up the domain.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Domain {
    /// Regions by nesting parity, as CGAL's `mark_domain_in_triangulation`: outside every
    /// ring is out, inside an outermost ring is land (depth 0), a ring inside it is an
    /// islet (depth 1), a ring inside that is an island (depth 2, land), and so on. With no
    /// rings at all the domain is the convex hull.
    #[default]
    Nesting,
    /// The convex hull is the outer boundary (depth 0) and every outermost ring is an
    /// islet (depth 1); nesting continues below that.
    ConvexHull,
    /// Triangle-style: every ring and breakline is a plain constraint; the triangles
    /// reachable from each hole seed, and from the convex hull, without crossing a
    /// constraint are removed (when there is at least one constraint).
    HoleSeeds,
}

/// Which points are inside the rings: the fill rule (README, "Islet semantics").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fill {
    /// Land where a point lies inside an odd number of rings (the sum of the rings'
    /// winding numbers is odd). Where rings nest without sharing edges this is the nesting
    /// parity; ring edges that overlap cancel in pairs. Ring orientation does not matter.
    #[default]
    EvenOdd,
    /// Land where the sum of the rings' winding numbers is positive, orientation as given
    /// (exteriors counter-clockwise, holes clockwise, as OGC and RFC 7946): overlapping
    /// polygons unite, polygons sharing edges merge.
    Winding,
}

/// What to do where constraint segments cross.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Crossings {
    /// Split both segments at one added (Steiner) point at the intersection; merge
    /// overlapping pieces; accept rings that pass a point twice or cross themselves.
    #[default]
    Resolve,
    /// Refuse crossings, overlaps and self-touching rings with a named error, and add no
    /// point (the behaviour of islets 0.1).
    Refuse,
}

/// Quality refinement: Delaunay refinement of the finished mesh until every triangle of
/// the domain meets the criteria (README, "Quality meshing"). Off by default
/// ([`Quality::OFF`]). Refinement adds points (numbered after the input's and the
/// crossings', in [`Output::steiner`]), so it needs [`Options::steiner_capacity`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// Smallest angle every triangle should have, in degrees; `0` turns the angle
    /// criterion off. Met for every bound up to 30 except where the input forces a
    /// smaller angle (README, "Quality meshing"); above 30 a best effort within the
    /// budget. At most 60 (exclusive).
    pub min_angle: f64,
    /// Largest triangle area; `0` (or infinity) means no limit.
    pub max_area: f64,
    /// Most points refinement may add; when they run out, refinement stops and
    /// [`Summary::left_budget`] counts the triangles still failing a criterion.
    pub max_steiner: usize,
    /// Split constraint segments (rings, breaklines, the hull as the domain's edge) where
    /// they are encroached; `false` keeps every input segment whole (Triangle's `-Y`), at
    /// the cost of triangles left below the criteria ([`Summary::left_unsplit`]).
    pub split_segments: bool,
    /// Where a triangle below the angle bound gets its point (README, "Quality meshing").
    pub placement: Placement,
}

/// Where refinement puts the point of a triangle below the angle bound.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Placement {
    /// Its circumcenter, or its off-center (Üngör) when that is nearer its shortest edge,
    /// as Triangle does (the default of islets 0.3, and still what the C ABI's 0 means
    /// under `libislets.so.2`).
    OffCenter,
    /// The point of its shortest edge's petal whose cavity makes the fewest new triangles
    /// below the bound, among 10 (after Erten and Üngör's locally optimal Steiner points):
    /// on the inputs of `benches/run.sh` 0.66 to 0.98 of [`Placement::OffCenter`]'s
    /// points, in 1.2 to 1.5 times its time.
    Petal,
    /// The point among its usual one and five of its shortest edge's petal that lies
    /// farthest from the six vertices around the triangle (its corners and the apexes
    /// across its edges): on the inputs of `benches/run.sh` 0.77 to 0.98 of
    /// [`Placement::OffCenter`]'s points (0.43 to 0.77 of Triangle `pq30`'s) in fewer
    /// instructions, the fewer points paying for the choice (README, "Quality
    /// meshing"). The default since islets 0.4: the only placement that meets issue
    /// #13's targets against Triangle on every input of `benches/run.sh`.
    #[default]
    Farthest,
}

impl Quality {
    /// No refinement.
    pub const OFF: Quality = Quality {
        min_angle: 0.0,
        max_area: 0.0,
        max_steiner: usize::MAX,
        split_segments: true,
        placement: Placement::Farthest,
    };

    /// Refinement to a smallest angle of `degrees`, with no area limit or budget.
    pub const fn angle(degrees: f64) -> Quality {
        Quality {
            min_angle: degrees,
            ..Quality::OFF
        }
    }

    /// Does this ask for refinement at all?
    pub fn is_on(&self) -> bool {
        self.min_angle != 0.0 || (self.max_area != 0.0 && self.max_area != f64::INFINITY)
    }
}

impl Default for Quality {
    fn default() -> Self {
        Quality::OFF
    }
}

/// With the `parallel` feature, each thread of the Delaunay phase triangulates a strip of at
/// least this many points ([`Options::threads`]): fewer cost more in threads than they save.
pub const MIN_STRIP_POINTS: usize = 1024;

/// With the `parallel` feature, the most threads the Delaunay phase starts, whatever
/// [`Options::threads`] asks.
pub const MAX_THREADS: usize = 64;

/// How to triangulate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Options {
    /// Which triangles make up the domain.
    pub domain: Domain,
    /// Keep islet triangles (with their region id) instead of removing them.
    pub keep_islets: bool,
    /// The fill rule for regions.
    pub fill: Fill,
    /// Crossing constraints: resolved with added points, or refused.
    pub crossings: Crossings,
    /// Most points [`triangulate_into`] may add (with [`Crossings::Resolve`] or
    /// [`Options::quality`]), crossings and refinement together; the workspace
    /// ([`workspace_words_for`]) and [`Output::steiner`] are sized for it. Running out is
    /// [`Error::SteinerCapacity`]. [`triangulate`] sizes it itself.
    pub steiner_capacity: usize,
    /// Of [`Options::steiner_capacity`], the most points crossings may add (with
    /// [`Crossings::Resolve`]); 0 (the default) is all of it. Only these take room in the
    /// workspace's edge table (about 270 bytes each; README, "Memory"), so a refinement
    /// that expects few crossings needs far less workspace with a small value here.
    /// Running out is [`Error::SteinerCapacity`] with this capacity. [`triangulate`]
    /// sizes it itself ([`sized`]).
    pub crossing_capacity: usize,
    /// Quality refinement ([`Quality::OFF`]: none).
    pub quality: Quality,
    /// Threads for the Delaunay phase: 0 (the default) for as many as the machine has, 1
    /// for one. They are used only with the `parallel` feature, by [`triangulate`] and the
    /// other entry points that allocate, for inputs of at least two strips of
    /// [`MIN_STRIP_POINTS`] points (at most [`MAX_THREADS`]), and without refinement (whose order follows the
    /// mesh's memory layout); [`triangulate_into`] never starts a thread. On one thread
    /// (or one strip) the entry points that allocate build on a copy of the points in
    /// insertion order, the same mesh slot for slot (README, "Threads").
    /// [`Summary::threads`] says how many ran. The triangles are the same for any number
    /// of threads (README, "Threads"); only their order in the output differs.
    pub threads: usize,
}

impl Options {
    /// The defaults, usable in `const` items: nesting domain, delete mode, even-odd fill,
    /// crossings resolved, no added points.
    pub const DEFAULT: Options = Options {
        domain: Domain::Nesting,
        keep_islets: false,
        fill: Fill::EvenOdd,
        crossings: Crossings::Resolve,
        steiner_capacity: 0,
        crossing_capacity: 0,
        quality: Quality::OFF,
        threads: 0,
    };
}

/// A point added where constraints cross, or by quality refinement. Added points are
/// numbered after the input points: added point `k` is vertex `n + k` of the output
/// triangles. The crossings come first, then the refinement's points.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Steiner {
    /// Its coordinates: the exact intersection, rounded once (README, "Crossings").
    pub point: [f64; 2],
    /// Its height, or NaN without input z: at a crossing, interpolated along
    /// `segments[0]`'s piece; a refinement point lies on the surface of the mesh before
    /// refinement (interpolated in the triangle, or along the segment, it falls in).
    pub z: f64,
    /// The input segments it lies on, by global segment number: the entry index in
    /// `rings.indices` of the segment's first vertex, or `rings.indices.len()` plus the
    /// entry index in `breaklines.indices` (see [`Input::segment`]). At a crossing, two
    /// (`segments[0]` was embedded first); a refinement point on a segment has
    /// `[segment, u32::MAX]`, one off the segments `[u32::MAX, u32::MAX]`.
    pub segments: [u32; 2],
}

/// Where [`triangulate_into`] writes its result. Triangle `i` is `triangles[i]`,
/// counter-clockwise, by input point index; `regions[i]` is 0 for land and `k + 1` for
/// a triangle inside islet ring `k` (hole seed `k` in [`Domain::HoleSeeds`]); `depths[i]`
/// is the nesting depth of the region (0 for the outermost land). Arrays of at least
/// [`max_triangles`] entries always suffice.
#[derive(Debug)]
pub struct Output<'o> {
    /// Output triangles.
    pub triangles: &'o mut [[u32; 3]],
    /// Region id per triangle (optional).
    pub regions: Option<&'o mut [u32]>,
    /// Nesting depth per triangle (optional).
    pub depths: Option<&'o mut [u32]>,
    /// Added points, at least [`Options::steiner_capacity`] entries when that is not 0.
    pub steiner: Option<&'o mut [Steiner]>,
}

impl<'o> Output<'o> {
    /// Triangles only.
    pub fn triangles(triangles: &'o mut [[u32; 3]]) -> Self {
        Output {
            triangles,
            regions: None,
            depths: None,
            steiner: None,
        }
    }
}

/// Counts from one triangulation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    /// Input points.
    pub points: usize,
    /// Distinct points in the triangulation.
    pub vertices: usize,
    /// Points merged into an equal earlier point.
    pub duplicates: usize,
    /// Triangles written.
    pub triangles: usize,
    /// Triangles of the convex hull removed (outside the rings, or in islets).
    pub removed: usize,
    /// Triangles inside islets (removed, or kept with a region id).
    pub islet_triangles: usize,
    /// Constraint edges in the mesh (after splitting at points on them).
    pub constraint_edges: usize,
    /// Times a constraint segment was split at a point lying on it.
    pub splits: usize,
    /// Rings.
    pub rings: usize,
    /// Workspace bytes used.
    pub workspace_bytes: usize,
    /// Points added: where constraints cross, and by refinement (numbered from `points`
    /// on, in that order).
    pub steiner: usize,
    /// Crossings resolved: pairs of constraint pieces that crossed (several through one
    /// added point count once each).
    pub crossings: usize,
    /// Constraint pieces laid over an existing constraint edge (overlaps merged).
    pub overlaps: usize,
    /// Added points where two constraints with different heights cross: the earlier
    /// constraint's height is kept (README, "Crossings").
    pub z_conflicts: usize,
    /// Of `steiner`, the points added by quality refinement.
    pub refined: usize,
    /// With refinement: the smallest angle of any output triangle, in degrees (0 without
    /// refinement).
    pub min_angle_deg: f64,
    /// With refinement: output triangles still below the angle bound because the input
    /// forces it (README, "Quality meshing": two constraints meeting at a small angle).
    pub left_input_angle: usize,
    /// With refinement: output triangles still failing a criterion because
    /// [`Quality::max_steiner`] ran out.
    pub left_budget: usize,
    /// With refinement: output triangles still failing a criterion because a segment could
    /// not be split ([`Quality::split_segments`] off, or too short to split in doubles).
    pub left_unsplit: usize,
    /// Threads the Delaunay phase ran on (see [`Options::threads`]).
    pub threads: usize,
}

/// The phases of a triangulation, reported to an [`Observer`] as each starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Checking the input.
    Validate,
    /// Spatial sort and Delaunay triangulation of all points.
    Delaunay,
    /// Embedding ring and breakline edges.
    Constrain,
    /// Ring nesting and the islet search (the removed faces).
    Islets,
    /// Quality refinement (only with [`Options::quality`]).
    Refine,
    /// Writing the output triangles (in keep mode, flooding the kept faces as it writes).
    Output,
    /// Finished.
    Done,
}

/// Watches a triangulation's progress (for timing or a progress bar).
pub trait Observer {
    /// Called when `phase` starts.
    fn phase(&mut self, _phase: Phase) {}
    /// Called now and then within a phase with work done out of `total`.
    fn progress(&mut self, _done: usize, _total: usize) {}
}

/// An observer that ignores everything.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;
impl Observer for Quiet {}

/// Triangulates `input` entirely inside `workspace` (at least
/// `workspace_words(points, segment entries)` words; see [`workspace_size`]) and writes
/// the triangles into `out`. Nothing is allocated. On error, `out` may be partly written.
pub fn triangulate_into(
    input: &Input<'_>,
    options: &Options,
    workspace: &mut [u32],
    out: Output<'_>,
    observer: &mut dyn Observer,
) -> Result<Summary, Error> {
    into_arrays(
        input,
        options,
        workspace,
        out,
        observer,
        pipeline::NO_ALLOCATION,
    )
}

/// [`triangulate_into`] with the Delaunay phase on up to `threads` threads.
fn into_arrays(
    input: &Input<'_>,
    options: &Options,
    workspace: &mut [u32],
    out: Output<'_>,
    observer: &mut dyn Observer,
    threads: usize,
) -> Result<Summary, Error> {
    pipeline::run::<{ pipeline::DEFAULT_STACK }>(
        input,
        options,
        workspace,
        output::Sink::Arrays(out),
        observer,
        threads,
    )
}

/// As [`triangulate_into`], with the Delaunay phase on up to [`Options::threads`] threads
/// (feature `parallel`). Besides `workspace` it allocates the strips' copies of the points
/// (24 bytes per point) and a byte per triangle; when an allocation fails it builds on
/// one thread, as [`triangulate_into`] does. The triangles are the same for any number of
/// threads, in another order.
#[cfg(feature = "parallel")]
pub fn triangulate_into_threads(
    input: &Input<'_>,
    options: &Options,
    workspace: &mut [u32],
    out: Output<'_>,
    observer: &mut dyn Observer,
) -> Result<Summary, Error> {
    into_arrays(
        input,
        options,
        workspace,
        out,
        observer,
        threads_for(options),
    )
}

/// As [`triangulate_into`], with an islet search stack of `STACK` entries. The result is
/// the same for every `STACK >= 1`; a small stack only costs rescans.
pub fn triangulate_into_with_stack<const STACK: usize>(
    input: &Input<'_>,
    options: &Options,
    workspace: &mut [u32],
    out: Output<'_>,
    observer: &mut dyn Observer,
) -> Result<Summary, Error> {
    pipeline::run::<STACK>(
        input,
        options,
        workspace,
        output::Sink::Arrays(out),
        observer,
        pipeline::NO_ALLOCATION,
    )
}

/// A triangulation owned in `Vec`s.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Triangles, counter-clockwise, by input point index.
    pub triangles: alloc::vec::Vec<[u32; 3]>,
    /// Region id per triangle (0 = land, `k + 1` = islet ring `k`).
    pub regions: alloc::vec::Vec<u32>,
    /// Nesting depth per triangle.
    pub depths: alloc::vec::Vec<u32>,
    /// Added points: vertex `points.len() + k` is `steiner[k]`.
    pub steiner: alloc::vec::Vec<Steiner>,
    /// Counts.
    pub summary: Summary,
}

/// Triangulates `input`: sizes the workspace once, then runs [`triangulate_into`].
#[cfg(feature = "alloc")]
pub fn triangulate(input: &Input<'_>, options: &Options) -> Result<Mesh, Error> {
    triangulate_observed(input, options, &mut Quiet)
}

/// As [`triangulate`], reporting phases to `observer`.
#[cfg(feature = "alloc")]
pub fn triangulate_observed(
    input: &Input<'_>,
    options: &Options,
    observer: &mut dyn Observer,
) -> Result<Mesh, Error> {
    triangulate_vec::<{ pipeline::DEFAULT_STACK }>(input, options, observer, options.keep_islets)
}

/// As [`triangulate`], with an islet search stack of `STACK` entries.
#[cfg(feature = "alloc")]
pub fn triangulate_with_stack<const STACK: usize>(
    input: &Input<'_>,
    options: &Options,
) -> Result<Mesh, Error> {
    triangulate_vec::<STACK>(input, options, &mut Quiet, options.keep_islets)
}

/// As [`triangulate_observed`], with region ids and depths for every kept triangle in
/// delete mode too (land is region 0; its depth tells an island from the outer land).
#[cfg(feature = "alloc")]
pub fn triangulate_with_regions(
    input: &Input<'_>,
    options: &Options,
    observer: &mut dyn Observer,
) -> Result<Mesh, Error> {
    triangulate_vec::<{ pipeline::DEFAULT_STACK }>(input, options, observer, true)
}

#[cfg(feature = "alloc")]
fn triangulate_vec<const STACK: usize>(
    input: &Input<'_>,
    options: &Options,
    observer: &mut dyn Observer,
    with_regions: bool,
) -> Result<Mesh, Error> {
    let n = input.points.len();
    if n > MAX_POINTS {
        return Err(Error::TooManyPoints {
            count: n,
            max: MAX_POINTS,
        });
    }
    let mut options = sized(input, options);
    loop {
        match triangulate_sized::<STACK>(input, &options, observer, with_regions) {
            Err(e @ Error::SteinerCapacity { .. }) => {
                options = next_room_for(input, &options).ok_or(e)?;
            }
            r => return r,
        }
    }
}

/// The threads [`Options::threads`] asks for: 0 is every core the machine reports.
#[cfg(feature = "parallel")]
fn threads_for(options: &Options) -> usize {
    match options.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        t => t,
    }
}

/// Without the `parallel` feature, one thread.
#[cfg(all(feature = "alloc", not(feature = "parallel")))]
fn threads_for(_: &Options) -> usize {
    1
}

/// One run of [`triangulate_vec`] with the Steiner capacity of `options`.
#[cfg(feature = "alloc")]
fn triangulate_sized<const STACK: usize>(
    input: &Input<'_>,
    options: &Options,
    observer: &mut dyn Observer,
    with_regions: bool,
) -> Result<Mesh, Error> {
    use alloc::vec;
    let words = workspace_words_for(input, options)?;
    let m = storage::steiner_room(options);
    let mut steiner = vec![Steiner::default(); m];
    if !with_regions {
        // The triangles are packed over the half-edge arena at the front of the
        // workspace, which `front` then copies out (small) or cuts down (large).
        let mut workspace = vec![[0u32; 3]; words.div_ceil(3)];
        let summary = pipeline::run::<STACK>(
            input,
            options,
            &mut workspace.as_flattened_mut()[..words],
            output::Sink::Packed(&mut steiner),
            observer,
            threads_for(options),
        )?;
        return Ok(Mesh {
            triangles: front(workspace, summary.triangles),
            regions: vec![],
            depths: vec![],
            steiner: cut(steiner, summary.steiner),
            summary,
        });
    }
    let mut workspace = vec![0u32; words];
    let cap = max_triangles(input.points.len() + m);
    let mut triangles = vec![[0u32; 3]; cap];
    let mut regions = vec![0u32; cap];
    let mut depths = vec![0u32; cap];
    let out = Output {
        triangles: &mut triangles,
        regions: Some(&mut regions[..]),
        depths: Some(&mut depths[..]),
        steiner: Some(&mut steiner),
    };
    let summary = pipeline::run::<STACK>(
        input,
        options,
        &mut workspace,
        output::Sink::Arrays(out),
        observer,
        threads_for(options),
    )?;
    drop(workspace);
    let t = summary.triangles;
    Ok(Mesh {
        triangles: cut(triangles, t),
        regions: cut(regions, t),
        depths: cut(depths, t),
        steiner: cut(steiner, summary.steiner),
        summary,
    })
}

/// Below this size the packed triangles are copied out of the workspace, above it the
/// workspace is cut down in place ([`front`]); glibc's largest dynamic mmap threshold
/// (`DEFAULT_MMAP_THRESHOLD_MAX`, 32 MiB on 64-bit targets, mallopt(3)).
#[cfg(feature = "alloc")]
const COPY_BELOW_BYTES: usize = 32 << 20;

/// The first `len` entries of the workspace `buffer` (the packed triangles), in a `Vec`
/// of their own size. A small workspace is copied from and freed whole, so the allocator
/// keeps its memory for the next call: glibc raises its mmap threshold to a freed
/// mapping's size and serves later ones from its heap, where a workspace cut down in
/// place left each call to map, fault in and unmap fresh pages (of `triangulate` called
/// in a loop: 8% of its time on gshhg_north_america_l, 10% on australia_l refined, 5 to
/// 10% on lakes_n20000_k300 refined). A large one is cut down in place, which keeps the
/// peak at the workspace.
#[cfg(feature = "alloc")]
fn front<T: Clone>(buffer: alloc::vec::Vec<T>, len: usize) -> alloc::vec::Vec<T> {
    if core::mem::size_of_val(buffer.as_slice()) < COPY_BELOW_BYTES {
        return buffer[..len].to_vec();
    }
    cut(buffer, len)
}

/// The first `len` entries of `buffer`, cut down in place (`realloc`, no copy): for
/// arrays beside a workspace that is freed whole.
#[cfg(feature = "alloc")]
fn cut<T>(mut buffer: alloc::vec::Vec<T>, len: usize) -> alloc::vec::Vec<T> {
    buffer.truncate(len);
    buffer.shrink_to_fit();
    buffer
}

/// The README's Rust examples, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    #[test]
    fn front_keeps_the_first_entries_in_a_buffer_of_their_size() {
        // One buffer copied out, one (over COPY_BELOW_BYTES) cut down in place.
        for entries in [1_000u32, (COPY_BELOW_BYTES / 4) as u32 + 1_000] {
            let kept = front((0..entries).collect::<Vec<u32>>(), 700);
            assert_eq!(kept, (0..700).collect::<Vec<u32>>(), "{entries} entries");
            assert_eq!(kept.capacity(), 700, "{entries} entries");
        }
    }
}
