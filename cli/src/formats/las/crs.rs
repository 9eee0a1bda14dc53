//! The CRS of a LAS file, from its (extended) variable length records.

use las::crs::GeoTiffData;
use las::Header;

use crate::crs::Crs;
use crate::error::{CliError, Result};

/// The GeoTIFF key of a projected CRS's EPSG code (ProjectedCSTypeGeoKey).
const PROJECTED_KEY: u16 = 3072;
/// The GeoTIFF key of a geographic CRS's EPSG code (GeographicTypeGeoKey).
const GEOGRAPHIC_KEY: u16 = 2048;

/// The file's CRS: the OGC WKT record (`LASF_Projection` 2112) when there is one, else
/// the EPSG code of the GeoKeyDirectory (34735): its projected CRS key (3072), else its
/// geographic one (2048); codes outside 1024-32766 (user-defined 32767, reserved,
/// private) name no EPSG system and are skipped. VLRs and extended VLRs both count.
/// A CRS record that cannot be read is an error naming it.
pub fn of_header(name: &str, header: &Header) -> Result<Option<Crs>> {
    let bad = |what: &str, msg: String| CliError::file(name, format!("header: {what}: {msg}"));
    if let Some(bytes) = header.get_wkt_crs_bytes() {
        let text = std::str::from_utf8(bytes)
            .map_err(|e| bad("the OGC WKT VLR (LASF_Projection 2112)", e.to_string()))?;
        let wkt = text.trim_matches(|c: char| c == '\0' || c.is_whitespace());
        if !wkt.is_empty() {
            return Ok(Some(Crs::from_wkt(wkt)));
        }
    }
    let keys = header.get_geotiff_crs().map_err(|e| {
        bad(
            "the GeoKeyDirectory VLR (LASF_Projection 34735)",
            e.to_string(),
        )
    })?;
    let Some(keys) = keys else {
        return Ok(None);
    };
    let code = |id: u16| {
        keys.entries.iter().find_map(|k| match k.data {
            GeoTiffData::U16(v) if k.id == id && (1024..=32766).contains(&v) => Some(v),
            _ => None,
        })
    };
    Ok(code(PROJECTED_KEY)
        .or_else(|| code(GEOGRAPHIC_KEY))
        .map(|c| Crs::epsg(u32::from(c))))
}
