//! LandXML 1.2 input (not written yet).

use crate::error::{CliError, Result};
use crate::terrain::Terrain;

/// Reads the points, breaklines and boundaries of a LandXML file.
pub fn read(path: &str, _text: &str) -> Result<Terrain> {
    Err(CliError::file(path, "LandXML input is not written yet"))
}
