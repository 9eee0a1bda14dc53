//! The 3-D HTML view.

use std::io::{self, Write};

use crate::run::Tin;
use crate::terrain::Terrain;

/// Writes the mesh (not written yet).
pub fn write(_w: &mut dyn Write, _t: &Terrain, _tin: &Tin) -> io::Result<()> {
    Err(io::Error::other("not written yet"))
}
