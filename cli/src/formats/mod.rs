//! Input formats, chosen by extension or `--from`.

pub mod geo;
pub mod poly;
pub mod xyz;

use std::path::Path;

use crate::error::{CliError, Result};
use crate::terrain::Terrain;

/// An input format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum InFormat {
    /// Triangle `.poly` (points, segments, holes).
    Poly,
    /// Triangle `.node` (points).
    Node,
    /// GeoJSON.
    Geojson,
    /// Well-known text.
    Wkt,
    /// Whitespace-separated `x y [z]` lines.
    Xyz,
    /// Comma-separated `x,y[,z]` with an optional header.
    Csv,
}

impl InFormat {
    /// The format an extension names.
    pub fn from_path(path: &str) -> Option<InFormat> {
        let ext = Path::new(path).extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "poly" => InFormat::Poly,
            "node" => InFormat::Node,
            "geojson" | "json" => InFormat::Geojson,
            "wkt" => InFormat::Wkt,
            "xyz" | "txt" | "pts" => InFormat::Xyz,
            "csv" => InFormat::Csv,
            _ => return None,
        })
    }
}

/// Reads a whole file as text.
pub fn read_text(path: &str) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| CliError::io(path, &e))
}

/// Reads `path` in `format` (or the one its extension names).
pub fn read(path: &str, format: Option<InFormat>) -> Result<Terrain> {
    let format = format
        .or_else(|| InFormat::from_path(path))
        .ok_or_else(|| {
            CliError::file(
                path,
                "unknown input format; use --from poly|node|geojson|wkt|xyz|csv",
            )
        })?;
    let text = read_text(path)?;
    parse(path, &text, format)
}

/// Parses `text` (read from `path`) in `format`.
pub fn parse(path: &str, text: &str, format: InFormat) -> Result<Terrain> {
    match format {
        InFormat::Poly => poly::read_poly(path, text, &mut || {
            let node = Path::new(path).with_extension("node");
            let node = node.to_string_lossy().into_owned();
            let text = read_text(&node).map_err(|e| {
                CliError::file(
                    path,
                    format!("lists no vertices and its .node file is unreadable ({e})"),
                )
            })?;
            Ok((node, text))
        }),
        InFormat::Node => poly::read_node(path, text),
        InFormat::Geojson => geo::read_geojson(path, text),
        InFormat::Wkt => geo::read_wkt(path, text),
        InFormat::Xyz => xyz::read_points(path, text, false),
        InFormat::Csv => xyz::read_points(path, text, true),
    }
}
