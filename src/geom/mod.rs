//! Geometry: the exact predicates, exact intersections in double-double, and the vertex
//! coordinates every stage reads through.

pub(crate) mod dd;
pub(crate) mod intersect;
pub mod predicates;
pub(crate) mod verts;
