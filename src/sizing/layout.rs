//! Capacity bounds and the layout of the caller's workspace.
//!
//! n points give at most `2n - 2` triangles once the convex hull is closed by ghost
//! triangles around one vertex at infinity (Euler's formula on the sphere), so `6n`
//! half-edges always suffice, and embedding non-crossing constraints adds no vertex.
//! Every arena is therefore sized once, before the run, from `n` and the number `s` of
//! polyline vertex entries (rings plus breaklines):
//!
//! | arena | words | use |
//! | --- | --- | --- |
//! | `half_edges` | `2 * 6n` | per half-edge: its origin vertex, and its twin with 2 flag bits on top; before the triangulation, the spatial sort, whose insertion order then waits in the arena's last `n` words |
//! | `vinfo` | `n` | per point: one outgoing half-edge, or its duplicate's representative |
//! | `scratch` | `2(max(n, s) + 8)` | each segment's cavity, then the ring table (one pair per ring segment) |
//! | `marks` | `2 (2n / 32)` | one bit per point while embedding; in the islet search, one per triangle, and the search's spill set |
//! | `rings` | `2(s / 3 + 1)` | per ring: depth, parent |
//!
//! That is `52.5` bytes per point plus `8 max(n, s) + 2.67 s` bytes: `60.5` bytes per
//! point for scattered points, `63.2` when every point is a ring vertex (`s = n`).

use crate::constrain::edges::EDGE_WORDS;
use crate::error::Error;
use crate::input::Input;
use crate::options::{Fill, Options};
use crate::topo::arenas::{Arenas, RefineWords};
use crate::topo::bits::Bits;
use crate::topo::mesh::Mesh;

/// Most points one triangulation accepts: `6n` half-edge indices must fit in 30 bits
/// (the top 2 bits of `twin` hold the constraint flags).
pub const MAX_POINTS: usize = (1 << 30) / 6 - 1;

/// Extra scratch pairs beyond `max(n, s)`: a segment's cavity holds one pair per crossed
/// edge plus 3, and crosses fewer edges than there are points when its boundary is
/// simple; the ring table holds one pair per effective ring segment, at most `s`.
const SCRATCH_SLACK: usize = 8;

/// Words per ring slot: depth and parent.
pub(crate) const RING_WORDS: usize = 2;

/// Does the run need the topology arenas (the edge table, the kept bits, room for added
/// points)? With crossings resolved, or the winding rule (never without feature
/// `resolve`: [`Options::resolves`]).
pub(crate) fn topology(options: &Options) -> bool {
    options.resolves() || options.fill == Fill::Winding || options.quality.is_on()
}

/// The added points the workspace has room for: [`Options::steiner_capacity`] when
/// crossings are resolved or the mesh is refined, else none.
pub(crate) fn steiner_room(options: &Options) -> usize {
    if options.resolves() || options.quality.is_on() {
        options.steiner_capacity
    } else {
        0
    }
}

/// Of [`steiner_room`], the points crossings may add: [`Options::crossing_capacity`]
/// (0: all of it) when crossings are resolved, else none. Only they take edge table
/// entries; refinement's points do not.
pub(crate) fn crossing_room(options: &Options) -> usize {
    let m = steiner_room(options);
    match (options.resolves(), options.crossing_capacity) {
        (false, _) => 0,
        (true, None) => m,
        (true, Some(c)) => c.min(m),
    }
}

/// Entries of the edge table for `s` polyline entries and `m` points added at crossings:
/// one per constraint piece (a segment's pieces between points on it, 3 more per added
/// point) and per route (2 per added point), at a load of at most 4/5.
pub(crate) fn edge_slots(s: usize, m: usize) -> Option<usize> {
    let entries = s.checked_add(m.checked_mul(6)?)?.checked_add(64)?;
    entries.checked_add(entries / 4)
}

/// Triangles an output array must hold for `n_points` points, whatever the input:
/// `2n - 5` for `n >= 3` (a triangulation of n points has `2n - 2 - h` triangles, h >= 3
/// hull vertices).
pub fn max_triangles(n_points: usize) -> usize {
    n_points.saturating_mul(2).saturating_sub(5).max(1)
}

/// Word offsets of each arena in the workspace.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Layout {
    pub half_edges: usize,
    pub n: usize,
    pub scratch: usize,
    pub marks: usize,
    pub ring_slots: usize,
    /// Added points the arenas have room for.
    pub steiner: usize,
    /// Of `steiner`, the points crossings may add ([`crossing_room`]).
    #[cfg_attr(not(feature = "resolve"), allow(dead_code))]
    pub crossings: usize,
    /// Edge table entries (0 without the topology arenas).
    pub edge_slots: usize,
    /// Refinement's words ([`Layout::with_refinement`]; 0 without refinement).
    pub refine: usize,
    /// Of `refine`, the copy of the mesh for heights (0 without heights).
    pub tin: usize,
    /// Of `refine`, the bad-triangle queue (`queue::words_for` the triangle slots).
    pub queue: usize,
    /// Of `refine`, each triangle slot's face and what the faces are (`faces::words_for`).
    pub faces: usize,
    /// Of `refine`, the encroached segments waiting (a bit per half-edge slot).
    pub pending: usize,
    /// Of `refine`, every vertex's coordinates in one array (`verts::Packed`: 4 words
    /// per vertex).
    pub coords: usize,
    pub total: usize,
}

impl Layout {
    /// The layout for `input` with `options`.
    pub fn for_input(input: &Input, options: &Options) -> Result<Layout, Error> {
        // First the options' own checks (also of the features this build has).
        options.check()?;
        let topo = topology(options);
        let (m, c) = (steiner_room(options), crossing_room(options));
        let layout = Layout::new(input.points.len(), input.segment_entries(), m, c, topo)?;
        if options.quality.is_on() {
            return layout.with_refinement(!input.z.is_empty());
        }
        Ok(layout)
    }

    /// Adds refinement's arenas: per added point its shell centre, the bad-triangle
    /// queue, the faces of the classification, every vertex's coordinates, and with
    /// `heights` a copy of the mesh before refinement (its half-edges and `vinfo`) with
    /// one word per added point (where a walk in the copy starts).
    pub fn with_refinement(mut self, heights: bool) -> Result<Layout, Error> {
        let too_many = Error::Capacity {
            what: crate::error::Capacity::WorkspaceSize,
        };
        self.tin = if heights {
            (2 * self.half_edges + self.n)
                .checked_add(self.steiner)
                .ok_or(too_many)?
        } else {
            0
        };
        // (Without feature `refine` no run refines: `Options::check`.)
        #[cfg(feature = "refine")]
        {
            self.queue = crate::refine::queue::words_for(2 * self.n.max(3));
            self.pending = crate::refine::queue::pending_words(6 * self.n.max(3));
        }
        self.faces = crate::classify::faces::words_for(2 * self.n.max(3));
        self.coords = self.n.checked_mul(4).ok_or(too_many)?;
        self.refine = self
            .tin
            .checked_add(self.steiner)
            .and_then(|x| x.checked_add(self.queue))
            .and_then(|x| x.checked_add(self.faces))
            .and_then(|x| x.checked_add(self.pending))
            .and_then(|x| x.checked_add(self.coords))
            .ok_or(too_many)?;
        self.total = self.total.checked_add(self.refine).ok_or(too_many)?;
        if self.total > (isize::MAX as usize) / 4 {
            return Err(too_many);
        }
        Ok(self)
    }

    /// `n_points` points, `n_segments` polyline entries, room for `steiner` added points
    /// of which `crossings` (at most `steiner`) at crossings, and the topology arenas
    /// when `topology` is true.
    pub fn new(
        n_points: usize,
        n_segments: usize,
        steiner: usize,
        crossings: usize,
        topology: bool,
    ) -> Result<Layout, Error> {
        let crossings = crossings.min(steiner);
        let too_many = Error::Capacity {
            what: crate::error::Capacity::WorkspaceSize,
        };
        let vertices = n_points.checked_add(steiner).ok_or(too_many)?;
        if vertices > MAX_POINTS {
            return Err(Error::TooManyPoints {
                count: vertices,
                max: MAX_POINTS,
            });
        }
        let nv = vertices.max(3);
        let half_edges = 6 * nv;
        let scratch = vertices
            .max(n_segments)
            .checked_add(SCRATCH_SLACK)
            .and_then(|x| x.checked_mul(2))
            .ok_or(too_many)?;
        let bitsets = if topology { 3 } else { 2 };
        let marks = bitsets * (2 * nv).div_ceil(32);
        let ring_slots = n_segments / 3 + 1;
        let edge_slots = if topology {
            edge_slots(n_segments, crossings).ok_or(too_many)?
        } else {
            0
        };
        let total = (2 * half_edges + vertices + marks)
            .checked_add(scratch)
            .and_then(|x| x.checked_add(RING_WORDS * ring_slots))
            .and_then(|x| x.checked_add(edge_slots.checked_mul(EDGE_WORDS)?))
            .ok_or(too_many)?;
        if total > (isize::MAX as usize) / 4 {
            return Err(too_many);
        }
        Ok(Layout {
            half_edges,
            n: vertices,
            scratch,
            marks,
            ring_slots,
            steiner,
            crossings,
            edge_slots,
            refine: 0,
            tin: 0,
            queue: 0,
            faces: 0,
            pending: 0,
            coords: 0,
            total,
        })
    }
}

impl Layout {
    /// Cuts `workspace` into the run's typed arenas (see the table above); `n_rings` is
    /// the input's number of rings.
    pub fn arenas<'w>(
        &self,
        workspace: &'w mut [u32],
        n_rings: usize,
    ) -> Result<Arenas<'w>, Error> {
        if workspace.len() < self.total {
            return Err(Error::WorkspaceTooSmall {
                needed: self.total * 4,
                got: workspace.len() * 4,
            });
        }
        let (half_edges, rest) = workspace.split_at_mut(2 * self.half_edges);
        let (vinfo, rest) = rest.split_at_mut(self.n);
        let (scratch, rest) = rest.split_at_mut(self.scratch);
        let (marks, rest) = rest.split_at_mut(self.marks);
        let (rings, rest) = rest.split_at_mut(RING_WORDS * self.ring_slots);
        let (edges, rest) = rest.split_at_mut(EDGE_WORDS * self.edge_slots);
        let (refine, _) = rest.split_at_mut(self.refine);
        // Three bit sets of one bit per triangle slot (the third with the topology
        // arenas).
        let bitset = (2 * self.half_edges / 6).div_ceil(32);
        let (mark_words, rest) = marks.split_at_mut(bitset);
        let (spill_words, kept_words) = rest.split_at_mut(bitset);
        Ok(Arenas {
            mesh: Mesh::new(half_edges.as_chunks_mut::<2>().0),
            vinfo,
            pairs: scratch.as_chunks_mut::<2>().0,
            marks: Bits(mark_words),
            spill: Bits(spill_words),
            kept: Bits(kept_words),
            rings,
            n_rings,
            edges,
            refine: self.refine_words(refine),
        })
    }

    /// Refinement's words, cut as [`Layout::with_refinement`] sized them.
    fn refine_words<'w>(&self, words: &'w mut [u32]) -> RefineWords<'w> {
        let (tin, rest) = words.split_at_mut(self.tin.min(words.len()));
        let shell_words = if self.refine > 0 { self.steiner } else { 0 };
        let (shell, rest) = rest.split_at_mut(shell_words);
        let (queue, rest) = rest.split_at_mut(self.queue);
        let (pending, rest) = rest.split_at_mut(self.pending);
        let (coords, faces) = rest.split_at_mut(self.coords);
        RefineWords {
            tin,
            shell,
            queue,
            pending,
            coords: coords.as_chunks_mut::<4>().0,
            faces,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_per_point_stay_under_64() {
        // Scattered points, and every point a ring vertex (s = n, as in GSHHG), without
        // the edge table (crossings refused).
        let n = 1_000_000;
        for s in [0, n / 100, n] {
            let bytes = Layout::new(n, s, 0, 0, false).unwrap().total * 4;
            assert!(bytes as f64 / n as f64 <= 64.0, "s = {s}: {bytes}");
        }
    }

    #[test]
    fn too_many_points_is_an_error() {
        assert!(matches!(
            Layout::new(MAX_POINTS + 1, 0, 0, 0, true),
            Err(Error::TooManyPoints { .. })
        ));
    }
}
