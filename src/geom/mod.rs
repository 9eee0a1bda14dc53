//! Geometry: the exact predicates, exact intersections in double-double, and the vertex
//! coordinates every stage reads through.

#[cfg(feature = "resolve")]
pub(crate) mod dd;
pub(crate) mod exact;
#[cfg(feature = "resolve")]
pub(crate) mod intersect;
pub mod predicates;
pub(crate) mod verts;
