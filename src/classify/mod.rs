//! Stages 4 to 7: which triangles are land, islet or outside. The ring table
//! ([`rings`]), nesting ([`nesting`]) and the paper's islet search ([`search`]) for clean
//! topology under even-odd; the winding numbers of the edge table ([`winding`]) otherwise;
//! the faces refinement keeps ([`faces`]); and the writing of the output ([`emit`]).

pub(crate) mod ctx;
pub(crate) mod emit;
pub(crate) mod faces;
pub(crate) mod land;
pub(crate) mod nesting;
pub(crate) mod rings;
pub(crate) mod search;
#[cfg(feature = "resolve")]
pub(crate) mod winding;
