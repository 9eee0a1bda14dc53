//! What a triangulation gives back: the triangles (with region ids and depths), the
//! added points, the counts, and the phases an observer sees.

/// A point added where constraints cross, or by quality refinement. Added points are
/// numbered after the input points: added point `k` is vertex `n + k` of the output
/// triangles. The crossings come first, then the refinement's points.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Steiner {
    /// Its coordinates: the exact intersection, rounded once (docs/topology.md, "Crossings").
    pub point: [f64; 2],
    /// Its height, or NaN without input z: at a crossing, interpolated along
    /// `segments[0]`'s piece; a refinement point lies on the surface of the mesh before
    /// refinement (interpolated in the triangle, or along the segment, it falls in).
    pub z: f64,
    /// The input segments it lies on, by global segment number: the entry index in
    /// `rings.indices` of the segment's first vertex, or `rings.indices.len()` plus the
    /// entry index in `breaklines.indices` (see [`Input::segment`](crate::Input::segment)). At a crossing, two
    /// (`segments[0]` was embedded first); a refinement point on a segment has
    /// `[segment, u32::MAX]`, one off the segments `[u32::MAX, u32::MAX]`.
    pub segments: [u32; 2],
}

/// Where [`triangulate_into`](crate::triangulate_into) writes its result. Triangle `i` is `triangles[i]`,
/// counter-clockwise, by input point index; `regions[i]` is 0 for land and `k + 1` for
/// a triangle inside islet ring `k` (hole seed `k` in [`Domain::HoleSeeds`](crate::Domain::HoleSeeds)); `depths[i]`
/// is the nesting depth of the region (0 for the outermost land). Arrays of at least
/// [`sizing::max_triangles`](crate::sizing::max_triangles) entries always suffice.
#[derive(Debug)]
pub struct Output<'o> {
    /// Output triangles.
    pub triangles: &'o mut [[u32; 3]],
    /// Region id per triangle (optional).
    pub regions: Option<&'o mut [u32]>,
    /// Nesting depth per triangle (optional).
    pub depths: Option<&'o mut [u32]>,
    /// Added points, at least [`Options::steiner_capacity`](crate::Options::steiner_capacity) entries when that is not 0.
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
    /// constraint's height is kept (docs/topology.md, "Crossings").
    pub z_conflicts: usize,
    /// Of `steiner`, the points added by quality refinement.
    pub refined: usize,
    /// With refinement: the smallest angle of any output triangle, in degrees (0 without
    /// refinement).
    pub min_angle_deg: f64,
    /// With refinement: output triangles still below the angle bound because the input
    /// forces it (docs/refinement.md: two constraints meeting at a small angle).
    pub left_input_angle: usize,
    /// With refinement: output triangles still failing a criterion because
    /// [`Quality::max_steiner`](crate::Quality::max_steiner) ran out.
    pub left_budget: usize,
    /// With refinement: output triangles still failing a criterion because a segment could
    /// not be split ([`Quality::split_segments`](crate::Quality::split_segments) off, or too short to split in doubles).
    pub left_unsplit: usize,
    /// Threads the Delaunay phase ran on (see [`Options::threads`](crate::Options::threads)).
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
    /// Quality refinement (only with [`Options::quality`](crate::Options::quality)).
    Refine,
    /// Writing the output triangles (in keep mode, flooding the kept faces as it writes).
    Output,
    /// Finished.
    Done,
}

/// Watches a triangulation's progress (for timing or a progress bar), given as
/// [`Options::observer`](crate::Options::observer). It is shared (`&self`, `Sync`): keep
/// its state in atomics or behind a lock.
pub trait Observer {
    /// Called when `phase` starts.
    fn phase(&self, _phase: Phase) {}
    /// Called now and then within a phase with work done out of `total`.
    fn progress(&self, _done: usize, _total: usize) {}
}

/// An observer that ignores everything (what runs without [`Options::observer`](crate::Options::observer)).
///
pub(crate) struct Quiet;
impl Observer for Quiet {}

/// A triangulation owned in `Vec`s.
/// What [`triangulate`](crate::triangulate) returns.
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
