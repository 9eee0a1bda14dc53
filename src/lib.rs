//! # islets
//!
//! Constrained Delaunay triangulation (CDT) of terrain points with islets: an outer
//! boundary, lakes (holes), islands in lakes, nested to any depth, and open breaklines.
//! The method is the one of Dong Wei and Xinghua Liu, *Study on Delaunay Triangulation
//! with the Islets Constraints* (2010): triangulate every point, embed every ring edge as
//! a constraint, then find the triangles inside each islet by a stack-driven search that
//! crosses only non-constraint edges, and delete them or keep them with a region id.
//!
//! The core is `#![no_std]` and does not allocate inside the algorithm: every arena lives
//! in one caller-provided workspace of [`sizing::workspace_bytes`] bytes ([`triangulate_into`]).
//! With the `alloc` feature (default), [`triangulate`] sizes that workspace once with a
//! `Vec` and returns a [`Mesh`].
//!
//! ```
//! use islets::{triangulate, Input, Options, PolylineSet};
//! // A 4x4 square of land with a 2x2 lake in the middle.
//! let points = [
//!     [0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0],
//!     [1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0],
//! ];
//! let rings = PolylineSet::from_slices(&[&[0, 1, 2, 3], &[4, 5, 6, 7]]);
//! let input = Input { rings: rings.as_polylines(), ..Input::points(&points) };
//! let mesh = triangulate(&input, &Options::default()).unwrap();
//! assert_eq!(mesh.triangles.len(), 8); // the lake's 2 triangles are removed
//! assert_eq!(mesh.summary.removed, 2);
//! ```
#![no_std]
#![deny(unsafe_code)]
#![deny(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(any(test, feature = "parallel"))]
extern crate std;

// The vocabulary: what goes in, how, and what comes out.
pub mod error;
mod input;
mod options;
mod output;

// The stages, bottom up (ARCHITECTURE.md: each imports only from the layers below it).
mod build;
mod classify;
mod constrain;
mod geom;
mod pipeline;
#[cfg(feature = "refine")]
mod refine;
pub mod sizing;
mod topo;
mod triangulate;

#[cfg(feature = "check")]
pub mod check;
pub mod metrics;

pub use error::{Capacity, Error, Polyline, Segment};
pub use geom::predicates;
pub use geom::predicates::{MAX_COORDINATE, MIN_COORDINATE};
#[cfg(feature = "alloc")]
pub use input::PolylineSet;
pub use input::{Input, Polylines};
pub use options::{
    Crossings, Domain, Fill, Options, ParseError, Placement, Quality, DEFAULT_STACK, MAX_THREADS,
    MIN_STRIP_POINTS,
};
#[cfg(feature = "alloc")]
pub use output::Mesh;
pub use output::{Observer, Output, Phase, Steiner, Summary};
#[cfg(feature = "alloc")]
pub use triangulate::triangulate;
pub use triangulate::triangulate_into;

/// The README's Rust examples, compiled and run as doctests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
