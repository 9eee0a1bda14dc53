//! Stages 1 and 2: the input checked, then every point sorted and triangulated (on
//! several threads with the `parallel` feature).

pub(crate) mod delaunay;
#[cfg(feature = "parallel")]
pub(crate) mod parallel;
pub(crate) mod sort;
pub(crate) mod validate;
