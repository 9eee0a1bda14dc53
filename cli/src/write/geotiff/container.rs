//! The TIFF container of a DEM: one Float32 band in 256 x 256 Deflate tiles, with the
//! GeoTIFF georeferencing (pixel scale, tie point, geokeys) and GDAL's nodata tag.
//!
//! The `tiff` crate's image encoder writes strips only, so the tiles are compressed with
//! its Deflate compressor and written, with their tags, through its directory encoder.

use std::io::{self, Cursor};

use tiff::encoder::compression::{CompressionAlgorithm, Deflate, DeflateLevel};
use tiff::encoder::TiffEncoder;
use tiff::tags::Tag;

use super::grid::Grid;
use super::rasterise::NODATA;
use crate::crs::Crs;

/// The side of a tile, in cells.
pub const TILE: usize = 256;

/// GeoTIFF's code for a user-defined coordinate system (never written: see [`geokeys`]).
const USER_DEFINED: u16 = 32767;

/// EPSG codes known to be geographic 2-D systems (latitude and longitude): WGS 84,
/// ETRS89, NAD83, NAD27, GDA94, SIRGAS 2000, ED50, DHDN, Pulkovo 1942, GDA2020, NAD83(CSRS),
/// JGD2000, NZGD2000, CGCS2000, NAD83(2011), JGD2011, ITRF2014, WGS 72.
pub const GEOGRAPHIC_EPSG: &[u32] = &[
    4326, 4258, 4269, 4267, 4283, 4674, 4230, 4314, 4284, 7844, 4617, 4612, 4167, 4490, 6318, 6668,
    9000, 4322,
];

/// What the geokeys say about the CRS.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// A projected system (GTModelType 1), ProjectedCSTypeGeoKey = the code.
    Projected(Option<u32>),
    /// A geographic system (GTModelType 2), GeographicTypeGeoKey = the code.
    Geographic(Option<u32>),
    /// Neither, or not known (a compound, vertical or local system): no model type.
    Other,
}

impl Model {
    /// The model of `crs`: from its WKT's outermost keyword when it has a WKT (`GEOGCS`,
    /// `GEOGCRS`, `GEOGRAPHICCRS`, `GEODCRS` geographic; `PROJCS`, `PROJCRS`,
    /// `PROJECTEDCRS` projected); from the code alone, geographic only for
    /// [`GEOGRAPHIC_EPSG`] and projected otherwise.
    pub fn of(crs: &Crs) -> Model {
        if let Some(wkt) = &crs.wkt {
            let word: String = wkt
                .trim_start()
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect::<String>()
                .to_ascii_uppercase();
            return match word.as_str() {
                "GEOGCS" | "GEOGCRS" | "GEOGRAPHICCRS" | "GEODCRS" | "GEODETICCRS" => {
                    Model::Geographic(crs.epsg)
                }
                "PROJCS" | "PROJCRS" | "PROJECTEDCRS" => Model::Projected(crs.epsg),
                _ => Model::Other,
            };
        }
        match crs.epsg {
            Some(c) if GEOGRAPHIC_EPSG.contains(&c) => Model::Geographic(Some(c)),
            Some(c) => Model::Projected(Some(c)),
            None => Model::Other,
        }
    }
}

/// The GeoKeyDirectoryTag's shorts and the GeoAsciiParamsTag's text for `crs`: always
/// GTRasterTypeGeoKey = PixelIsArea; with an EPSG code (that a geokey holds: below
/// 65536, not 32767), GTModelTypeGeoKey and the ProjectedCSTypeGeoKey or
/// GeographicTypeGeoKey ([`Model::of`]); with a WKT, GTCitationGeoKey holding it
/// (non-ASCII characters and `|` replaced by `?`). A CRS without a code gets no model
/// type: a user-defined system without its parameters makes readers invent one (GDAL
/// reads an "unknown" geographic system), so it is left to the citation.
pub fn geokeys(crs: Option<&Crs>) -> (Vec<u16>, String) {
    // (key, location, count, value)
    let mut keys: Vec<[u16; 4]> = vec![[1025, 0, 1, 1]];
    let mut ascii = String::new();
    if let Some(crs) = crs {
        let code = |c: Option<u32>| {
            c.and_then(|c| u16::try_from(c).ok())
                .filter(|&c| c != USER_DEFINED)
        };
        match Model::of(crs) {
            Model::Projected(c) => {
                if let Some(c) = code(c) {
                    keys.extend([[1024, 0, 1, 1], [3072, 0, 1, c]]);
                }
            }
            Model::Geographic(c) => {
                if let Some(c) = code(c) {
                    keys.extend([[1024, 0, 1, 2], [2048, 0, 1, c]]);
                }
            }
            Model::Other => {}
        }
        if let Some(wkt) = &crs.wkt {
            ascii = wkt
                .chars()
                .map(|c| {
                    if c.is_ascii() && c != '|' && c != '\0' {
                        c
                    } else {
                        '?'
                    }
                })
                .collect();
            ascii.push('|');
            let len = u16::try_from(ascii.len()).unwrap_or(u16::MAX);
            if len < u16::MAX {
                keys.push([1026, 34737, len, 0]);
            } else {
                ascii.clear();
            }
        }
    }
    keys.sort_by_key(|k| k[0]);
    let mut dir: Vec<u16> = vec![1, 1, 0, keys.len() as u16];
    dir.extend(keys.iter().flatten());
    (dir, ascii)
}

/// The text of the GDAL_NODATA tag: [`NODATA`] in the shortest form that reads back to it.
pub fn nodata_text() -> String {
    format!("{:e}", NODATA as f64)
}

fn tiff_error(e: tiff::TiffError) -> io::Error {
    io::Error::other(format!("TIFF encoder: {e}"))
}

/// The tiles of `values` (row-major on `grid`), each compressed: `TILE` x `TILE` cells,
/// row by row of tiles from the north-west; cells past the raster's edge are [`NODATA`].
fn tiles(grid: &Grid, values: &[f32]) -> io::Result<Vec<Vec<u8>>> {
    let across = grid.width.div_ceil(TILE);
    let down = grid.height.div_ceil(TILE);
    let mut out = Vec::with_capacity(across * down);
    let mut raw = Vec::with_capacity(TILE * TILE * 4);
    for tj in 0..down {
        for ti in 0..across {
            raw.clear();
            for r in 0..TILE {
                let j = tj * TILE + r;
                for c in 0..TILE {
                    let i = ti * TILE + c;
                    let v = if i < grid.width && j < grid.height {
                        values.get(j * grid.width + i).copied().unwrap_or(NODATA)
                    } else {
                        NODATA
                    };
                    // The file is in this machine's byte order (the encoder's header says so).
                    raw.extend_from_slice(&v.to_ne_bytes());
                }
            }
            let mut packed = Vec::new();
            Deflate::with_level(DeflateLevel::Fast).write_to(&mut packed, &raw)?;
            out.push(packed);
        }
    }
    Ok(out)
}

/// The GeoTIFF of `values` (row-major on `grid`, [`NODATA`] where there is none) in
/// `crs`, built in memory.
pub fn encode(grid: &Grid, values: &[f32], crs: Option<&Crs>) -> io::Result<Vec<u8>> {
    let too_big = || io::Error::other("the DEM does not fit a classic TIFF (4 GiB)");
    let width = u32::try_from(grid.width).map_err(|_| too_big())?;
    let height = u32::try_from(grid.height).map_err(|_| too_big())?;
    let tiles = tiles(grid, values)?;
    let mut file = Cursor::new(Vec::new());
    let mut tiff = TiffEncoder::new(&mut file).map_err(tiff_error)?;
    let mut dir = tiff.image_directory().map_err(tiff_error)?;
    let mut offsets: Vec<u32> = Vec::with_capacity(tiles.len());
    let mut counts: Vec<u32> = Vec::with_capacity(tiles.len());
    for t in &tiles {
        let at = dir.write_data(&t[..]).map_err(tiff_error)?;
        offsets.push(u32::try_from(at).map_err(|_| too_big())?);
        counts.push(u32::try_from(t.len()).map_err(|_| too_big())?);
    }
    let (keys, ascii) = geokeys(crs);
    let tile = TILE as u32;
    let tags: [(Tag, u32); 4] = [
        (Tag::ImageWidth, width),
        (Tag::ImageLength, height),
        (Tag::TileWidth, tile),
        (Tag::TileLength, tile),
    ];
    for (tag, v) in tags {
        dir.write_tag(tag, v).map_err(tiff_error)?;
    }
    let shorts: [(Tag, u16); 6] = [
        (Tag::BitsPerSample, 32),
        // Deflate (Adobe).
        (Tag::Compression, 8),
        // BlackIsZero.
        (Tag::PhotometricInterpretation, 1),
        (Tag::SamplesPerPixel, 1),
        // Chunky.
        (Tag::PlanarConfiguration, 1),
        // IEEE floating point.
        (Tag::SampleFormat, 3),
    ];
    for (tag, v) in shorts {
        dir.write_tag(tag, v).map_err(tiff_error)?;
    }
    dir.write_tag(Tag::TileOffsets, &offsets[..])
        .map_err(tiff_error)?;
    dir.write_tag(Tag::TileByteCounts, &counts[..])
        .map_err(tiff_error)?;
    // No version: the committed samples of the reader tests stay current across releases.
    dir.write_tag(Tag::Software, "islets").map_err(tiff_error)?;
    dir.write_tag(Tag::ModelPixelScaleTag, &[grid.cell, grid.cell, 0.0][..])
        .map_err(tiff_error)?;
    dir.write_tag(
        Tag::ModelTiepointTag,
        &[0.0, 0.0, 0.0, grid.x0, grid.y0, 0.0][..],
    )
    .map_err(tiff_error)?;
    dir.write_tag(Tag::GeoKeyDirectoryTag, &keys[..])
        .map_err(tiff_error)?;
    if !ascii.is_empty() {
        dir.write_tag(Tag::GeoAsciiParamsTag, ascii.as_str())
            .map_err(tiff_error)?;
    }
    dir.write_tag(Tag::GdalNodata, nodata_text().as_str())
        .map_err(tiff_error)?;
    dir.finish().map_err(tiff_error)?;
    Ok(file.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn models_and_geokeys() {
        assert_eq!(Model::of(&Crs::epsg(4326)), Model::Geographic(Some(4326)));
        assert_eq!(Model::of(&Crs::epsg(25832)), Model::Projected(Some(25832)));
        let geog = Crs::from_wkt(r#"GEOGCS["x",AUTHORITY["EPSG","4167"]]"#);
        assert_eq!(Model::of(&geog), Model::Geographic(Some(4167)));
        let local = Crs::from_wkt(r#"LOCAL_CS["site"]"#);
        assert_eq!(Model::of(&local), Model::Other);
        let (keys, ascii) = geokeys(Some(&Crs::epsg(25832)));
        assert_eq!(
            keys,
            vec![1, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, 25832]
        );
        assert!(ascii.is_empty());
        let (keys, ascii) = geokeys(Some(&local));
        assert_eq!(keys[3], 2);
        assert_eq!(&keys[8..12], &[1026, 34737, ascii.len() as u16, 0]);
        assert_eq!(ascii, "LOCAL_CS[\"site\"]|");
        // A projected WKT without a code: the citation only, no model type.
        let (keys, ascii) = geokeys(Some(&Crs::from_wkt(r#"PROJCS["x",GEOGCS["y"]]"#)));
        assert_eq!(keys, vec![1, 1, 0, 2, 1025, 0, 1, 1, 1026, 34737, 24, 0]);
        assert_eq!(ascii.len(), 24);
        // With a code, the model and the code beside the citation.
        let utm = Crs::from_wkt(r#"PROJCS["x",AUTHORITY["EPSG","25832"]]"#);
        assert_eq!(geokeys(Some(&utm)).0[3], 4);
        assert_eq!(geokeys(None).0, vec![1, 1, 0, 1, 1025, 0, 1, 1]);
        assert_eq!(nodata_text().parse::<f32>(), Ok(f32::MIN));
    }
}
