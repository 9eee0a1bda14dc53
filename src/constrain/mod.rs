//! Stage 3: ring and breakline edges embedded as constraints. The fast path
//! ([`embed`]) stops at the first crossing; the edge table's path ([`resolve`]) splits
//! crossing segments at added points and merges overlaps.

pub(crate) mod edges;
pub(crate) mod embed;
pub(crate) mod polyline;
pub(crate) mod resolve;
pub(crate) mod ring;
pub(crate) mod segment;
pub(crate) mod steiner;
