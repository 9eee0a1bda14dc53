//! Topology: the half-edge mesh, bit sets over its triangles, and the flood over faces.
//! Nothing here reads a coordinate.

pub(crate) mod arenas;
pub(crate) mod bits;
pub(crate) mod flood;
pub(crate) mod mesh;
pub(crate) mod prefetch;
#[cfg(feature = "parallel")]
pub(crate) mod threads;
