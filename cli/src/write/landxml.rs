//! LandXML 1.2 output.

use std::io::{self, Write};

use super::Settings;
use crate::run::Tin;
use crate::terrain::Terrain;

/// Writes the mesh (not written yet).
pub fn write(_w: &mut dyn Write, _t: &Terrain, _tin: &Tin, _s: &Settings) -> io::Result<()> {
    Err(io::Error::other("not written yet"))
}
