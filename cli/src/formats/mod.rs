//! Input formats, chosen by extension or `--from`.

pub mod geo;
pub mod landxml;
pub mod las;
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
    /// ASPRS LAS 1.0-1.4, or LAZ (compressed LAS).
    Las,
    /// LandXML 1.2: `CgPoints`, surface points, breaklines and boundaries.
    Landxml,
}

/// Which points of a LiDAR file to keep.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Filter {
    /// Keep only these ASPRS classes (`--classes 2,9`); `None` keeps every class.
    pub classes: Option<Vec<u8>>,
    /// Which returns of each pulse to keep (`--returns`).
    pub returns: Returns,
}

impl Filter {
    /// Whether the filter keeps everything.
    pub fn is_all(&self) -> bool {
        self.classes.is_none() && self.returns == Returns::All
    }
}

/// The returns of a pulse to keep.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Returns {
    /// Every return.
    #[default]
    All,
    /// The first return of each pulse (return number 1).
    First,
    /// The last return of each pulse (return number equal to the number of returns).
    Last,
}

/// Parses `--classes`: comma-separated ASPRS class numbers, 0 to 255.
pub fn parse_classes(text: &str) -> std::result::Result<Vec<u8>, String> {
    let mut out = Vec::new();
    for part in text.split(',') {
        let part = part.trim();
        let n: u64 = part
            .parse()
            .map_err(|_| format!("class {part:?} is not a whole number (e.g. `--classes 2,9`)"))?;
        let c = u8::try_from(n)
            .map_err(|_| format!("class {n} is above 255, the largest ASPRS class"))?;
        if !out.contains(&c) {
            out.push(c);
        }
    }
    Ok(out)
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
            "las" | "laz" => InFormat::Las,
            "xml" | "landxml" => InFormat::Landxml,
            _ => return None,
        })
    }
}

/// Reads a whole file as text.
pub fn read_text(path: &str) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| CliError::io(path, &e))
}

/// Reads `path` in `format` (or the one its extension names), keeping every point.
pub fn read(path: &str, format: Option<InFormat>) -> Result<Terrain> {
    read_with(path, format, &Filter::default())
}

/// Reads `path` in `format` (or the one its extension names), keeping the points that
/// `filter` keeps. A filter on a format without classes or returns is an error.
pub fn read_with(path: &str, format: Option<InFormat>, filter: &Filter) -> Result<Terrain> {
    let format = format
        .or_else(|| InFormat::from_path(path))
        .ok_or_else(|| {
            CliError::file(
                path,
                "unknown input format; use --from poly|node|geojson|wkt|xyz|csv|las|landxml",
            )
        })?;
    if format == InFormat::Las {
        return las::read(path, filter);
    }
    if !filter.is_all() {
        return Err(CliError::file(
            path,
            "--classes and --returns filter LiDAR points; this input is not a .las or .laz file",
        ));
    }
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
        InFormat::Las => Err(CliError::file(
            path,
            "LAS is binary: read it with `read_with`",
        )),
        InFormat::Landxml => landxml::read(path, text),
    }
}
