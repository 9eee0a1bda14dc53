//! The workspace cut into typed arenas, once per run ([`Layout::arenas`]): the half-edge
//! mesh, the per-vertex words, the scratch pairs, the three bit sets, and the words that
//! later stages build their own structures over (the edge table, the faces, the ring
//! words, refinement's queue, shells and coordinates). Stages borrow what they need from
//! one [`Arenas`]; none cuts the workspace again.
//!
//! [`Layout::arenas`]: crate::sizing::layout::Layout::arenas

use crate::topo::bits::Bits;
use crate::topo::mesh::Mesh;

/// Every arena of one run (the table of `sizing/layout.rs` gives their sizes).
#[cfg_attr(not(feature = "resolve"), allow(dead_code))]
pub(crate) struct Arenas<'w> {
    /// The half-edge mesh (before the triangulation, the spatial sort's scratch).
    pub(crate) mesh: Mesh<'w>,
    /// Per vertex: one outgoing half-edge, or its duplicate's representative.
    pub(crate) vinfo: &'w mut [u32],
    /// Each segment's cavity, then the ring table.
    pub(crate) pairs: &'w mut [[u32; 2]],
    /// One bit per vertex while embedding, per triangle in the classification.
    pub(crate) marks: Bits<'w>,
    /// The islet search's spill set (refinement: the triangles seen).
    pub(crate) spill: Bits<'w>,
    /// The triangles of the output (with the topology arenas; else empty).
    pub(crate) kept: Bits<'w>,
    /// Per ring: depth and parent (clean topology), or its non-simple flag (the edge
    /// table's path).
    pub(crate) rings: &'w mut [u32],
    /// Rings in the input: the used part of `rings`.
    pub(crate) n_rings: usize,
    /// The edge table's words (empty without the topology arenas).
    pub(crate) edges: &'w mut [u32],
    /// Refinement's words (all empty without refinement).
    pub(crate) refine: RefineWords<'w>,
}

/// Refinement's arenas, as words its stages build their structures over.
#[cfg_attr(not(feature = "refine"), allow(dead_code))]
pub(crate) struct RefineWords<'w> {
    /// The copy of the mesh before refinement, for heights (empty without heights).
    pub(crate) tin: &'w mut [u32],
    /// Per added point, its shell centre.
    pub(crate) shell: &'w mut [u32],
    /// The bad-triangle queue.
    pub(crate) queue: &'w mut [u32],
    /// The encroached segments waiting.
    pub(crate) pending: &'w mut [u32],
    /// Every vertex's coordinates, packed.
    pub(crate) coords: &'w mut [[u32; 4]],
    /// Each triangle slot's face, and what the faces are.
    pub(crate) faces: &'w mut [u32],
}
