//! The `islets` command line as a library: file formats, the run of the core with
//! timings and progress, and the outputs. The binary (`src/main.rs`) only parses
//! arguments and prints the one `error:` line.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod crs;
pub mod error;
pub mod formats;
pub mod names;
pub mod run;
pub mod terrain;
pub mod tools;
pub mod write;

pub use error::{CliError, Result};
pub use terrain::Terrain;
