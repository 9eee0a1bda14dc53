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

use crate::Error;

/// Most points one triangulation accepts: `6n` half-edge indices must fit in 30 bits
/// (the top 2 bits of `twin` hold the constraint flags).
pub const MAX_POINTS: usize = (1 << 30) / 6 - 1;

/// Extra scratch pairs beyond `max(n, s)`: a segment's cavity holds one pair per crossed
/// edge plus 3, and crosses fewer edges than there are points when its boundary is
/// simple; the ring table holds one pair per effective ring segment, at most `s`.
const SCRATCH_SLACK: usize = 8;

/// Words per ring slot: depth and parent.
pub(crate) const RING_WORDS: usize = 2;

/// Bytes of workspace needed for `n_points` points and `n_segments` polyline vertex
/// entries (`Input::segment_entries`). Exact: [`crate::triangulate_into`] uses all of it.
pub fn workspace_size(n_points: usize, n_segments: usize) -> Result<usize, Error> {
    Ok(workspace_words(n_points, n_segments)? * 4)
}

/// [`workspace_size`] in 32-bit words: the length of the `&mut [u32]` workspace.
pub fn workspace_words(n_points: usize, n_segments: usize) -> Result<usize, Error> {
    Ok(Layout::new(n_points, n_segments)?.total)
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
    pub total: usize,
}

impl Layout {
    pub fn new(n_points: usize, n_segments: usize) -> Result<Layout, Error> {
        if n_points > MAX_POINTS {
            return Err(Error::TooManyPoints {
                count: n_points,
                max: MAX_POINTS,
            });
        }
        let too_many = Error::CapacityExceeded {
            what: "polyline entries overflow the workspace size",
        };
        let nv = n_points.max(3);
        let half_edges = 6 * nv;
        let scratch = n_points
            .max(n_segments)
            .checked_add(SCRATCH_SLACK)
            .and_then(|x| x.checked_mul(2))
            .ok_or(too_many)?;
        let marks = 2 * (2 * nv).div_ceil(32);
        let ring_slots = n_segments / 3 + 1;
        let total = (2 * half_edges + n_points + marks)
            .checked_add(scratch)
            .and_then(|x| x.checked_add(RING_WORDS * ring_slots))
            .ok_or(too_many)?;
        if total > (isize::MAX as usize) / 4 {
            return Err(too_many);
        }
        Ok(Layout {
            half_edges,
            n: n_points,
            scratch,
            marks,
            ring_slots,
            total,
        })
    }
}

/// The workspace cut into its arenas.
pub(crate) struct Arenas<'w> {
    pub half_edges: &'w mut [u32],
    pub vinfo: &'w mut [u32],
    pub scratch: &'w mut [u32],
    pub marks: &'w mut [u32],
    pub rings: &'w mut [u32],
}

impl Layout {
    pub fn split<'w>(&self, workspace: &'w mut [u32]) -> Result<Arenas<'w>, Error> {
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
        let (rings, _) = rest.split_at_mut(RING_WORDS * self.ring_slots);
        Ok(Arenas {
            half_edges,
            vinfo,
            scratch,
            marks,
            rings,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_per_point_stay_under_64() {
        // Scattered points, and every point a ring vertex (s = n, as in GSHHG).
        let n = 1_000_000;
        for s in [0, n / 100, n] {
            let bytes = workspace_size(n, s).unwrap();
            assert!(bytes as f64 / n as f64 <= 64.0, "s = {s}: {bytes}");
        }
    }

    #[test]
    fn too_many_points_is_an_error() {
        assert!(matches!(
            workspace_size(MAX_POINTS + 1, 0),
            Err(Error::TooManyPoints { .. })
        ));
    }
}
