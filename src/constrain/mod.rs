//! Stage 3: ring and breakline edges embedded as constraints. The fast path
//! ([`embed`]) stops at the first crossing; the edge table's path ([`resolve`]) splits
//! crossing segments at added points and merges overlaps.

pub(crate) mod edges;
pub(crate) mod embed;
pub(crate) mod polyline;
#[cfg(feature = "resolve")]
pub(crate) mod resolve;
pub(crate) mod ring;
pub(crate) mod segment;
#[cfg(feature = "resolve")]
pub(crate) mod steiner;

/// The embedding's counts for the summary.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Counts {
    pub(crate) splits: usize,
    pub(crate) constraint_edges: usize,
    pub(crate) crossings: usize,
    pub(crate) overlaps: usize,
    pub(crate) z_conflicts: usize,
}
