//! LAS 1.0-1.4 and LAZ input (not written yet).

use super::Filter;
use crate::error::{CliError, Result};
use crate::terrain::Terrain;

/// Reads the points of a LAS or LAZ file that `filter` keeps.
pub fn read(path: &str, _filter: &Filter) -> Result<Terrain> {
    Err(CliError::file(path, "LAS input is not written yet"))
}
