//! LAS 1.0-1.4 and LAZ input (not written yet).

use std::io::{Read, Seek};

use super::Filter;
use crate::error::{CliError, Result};
use crate::terrain::Terrain;

/// Reads the points of the LAS or LAZ file at `path` that `filter` keeps.
pub fn read(path: &str, filter: &Filter) -> Result<Terrain> {
    let file = std::fs::File::open(path).map_err(|e| CliError::io(path, &e))?;
    read_from(path, std::io::BufReader::new(file), filter)
}

/// Reads the points of a LAS or LAZ stream (named `name` in messages) that `filter` keeps.
pub fn read_from<R: Read + Seek + Send + Sync + 'static>(
    name: &str,
    _source: R,
    _filter: &Filter,
) -> Result<Terrain> {
    Err(CliError::file(name, "LAS input is not written yet"))
}
