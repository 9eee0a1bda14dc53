//! GeoTIFF DEM output: the TIN rasterised by linear interpolation on its constrained
//! triangles ([`rasterise`]) on an aligned grid of `--cell` cells ([`grid`]), written as
//! a tiled, Deflate-compressed Float32 GeoTIFF ([`container`]). docs/formats.md, "GeoTIFF
//! DEM out", has the details.
//!
//! The raster and the compressed file are built in memory (the TIFF encoder seeks), then
//! copied to the writer: at most [`grid::MAX_CELLS`] cells of 4 bytes, plus the file.

pub mod container;
pub mod grid;
pub mod rasterise;

use std::io::{self, Write};

pub use grid::Grid;
pub use rasterise::NODATA;

use super::{filled_z, Settings};
use crate::run::Tin;
use crate::terrain::Terrain;

/// The grid and the raster (row-major from the north-west, [`NODATA`] where no triangle
/// covers a cell's centre) of the TIN at `cell`. The grid covers the bounding box of the
/// triangles' vertices. Refused (with the message) when the TIN has no z or no triangle,
/// a height does not fit Float32, or the grid would be too large.
pub fn dem(t: &Terrain, tin: &Tin, cell: f64) -> Result<(Grid, Vec<f32>), String> {
    if !t.has_z {
        return Err(format!("{} has no z values: a DEM needs heights", t.name));
    }
    let pts = tin.points(t);
    let z = filled_z(t, tin);
    let mut bbox = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
    for &v in tin.triangles.iter().flatten() {
        let (Some(p), Some(&h)) = (pts.get(v as usize), z.get(v as usize)) else {
            return Err(format!("triangle vertex {v} is not a point of the TIN"));
        };
        if h.abs() > f32::MAX as f64 {
            return Err(format!(
                "{}: point {}: z {h} does not fit a Float32 DEM",
                t.name,
                t.id(v)
            ));
        }
        bbox = [
            bbox[0].min(p[0]),
            bbox[1].min(p[1]),
            bbox[2].max(p[0]),
            bbox[3].max(p[1]),
        ];
    }
    if tin.triangles.is_empty() {
        return Err(format!("{}: no triangles to rasterise", t.name));
    }
    let grid = Grid::covering(bbox, cell)?;
    let values = rasterise::rasterise(&grid, &pts, &z, &tin.triangles);
    Ok((grid, values))
}

/// Writes the mesh as a GeoTIFF DEM of `settings.cell` cells, in the terrain's CRS.
pub fn write(w: &mut dyn Write, t: &Terrain, tin: &Tin, settings: &Settings) -> io::Result<()> {
    let cell = settings
        .cell
        .ok_or_else(|| io::Error::other("a GeoTIFF DEM needs its cell size (--cell SIZE)"))?;
    let (grid, values) = dem(t, tin, cell).map_err(io::Error::other)?;
    let bytes = container::encode(&grid, &values, t.crs.as_ref())?;
    w.write_all(&bytes)
}
