//! What to triangulate: the points, the rings and breaklines as compressed polylines,
//! the hole seeds and the heights.

use crate::error::{Polyline, Segment};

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
    /// is allowed. Their roles come from nesting (see [`Domain`](crate::Domain)).
    pub rings: Polylines<'a>,
    /// Open breaklines: constraint edges that do not bound a region.
    pub breaklines: Polylines<'a>,
    /// Hole seed points, used only by [`Domain::HoleSeeds`](crate::Domain::HoleSeeds).
    pub hole_seeds: &'a [[f64; 2]],
    /// Heights, one per point, or empty. Only used to give added (Steiner) points a
    /// height, interpolated along the constraint they lie on ([`Steiner::z`](crate::Steiner::z)).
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
    /// `n_segments` argument of [`sizing::workspace_bytes_bound`](crate::sizing::workspace_bytes_bound) for this input.
    pub fn segment_entries(&self) -> usize {
        self.rings.indices.len() + self.breaklines.indices.len()
    }

    /// The segment with global number `id` ([`Steiner::segments`](crate::Steiner::segments)): edge `i` of the ring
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
