//! Output formats, chosen by extension or `--to`.

pub mod geojson;
pub mod geotiff;
pub mod glb;
pub mod html;
pub mod landxml;
pub mod mesh3d;
pub mod svg;
pub mod triangle;

use std::io::{self, Write};

use crate::run::Tin;
use crate::terrain::Terrain;

pub use geojson::geojson;
pub use mesh3d::{obj, ply};
pub use svg::svg;
pub use triangle::{ele, node};

/// What an output needs beyond the mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Settings {
    /// Whether the islet triangles were kept (with their region ids) rather than removed.
    pub keep_islets: bool,
    /// The cell size of a raster output (`--cell`), in the input's units.
    pub cell: Option<f64>,
}

impl Settings {
    /// The settings of a run with `options`, and no raster cell size.
    pub fn of(options: &islets::Options) -> Self {
        Settings {
            keep_islets: options.keep_islets,
            cell: None,
        }
    }
}

/// z of every vertex for the 3-D outputs, the added points after the input's: the
/// file's z where given, and for an added point the core's ([`islets::Steiner::z`],
/// interpolated along the constraint it lies on); a vertex without z takes the mean z of
/// its mesh neighbours that have one (repeated until nothing changes, so unknown z
/// spread inwards from known ones); 0 where nothing is known (or when the input has no
/// z at all).
pub fn filled_z(t: &Terrain, tin: &Tin) -> Vec<f64> {
    if !t.has_z {
        return vec![0.0; t.points.len() + tin.steiner.len()];
    }
    let mut z = t.z.clone();
    z.extend(tin.steiner.iter().map(|s| s.z));
    let unknown: Vec<usize> = (0..z.len()).filter(|&i| z[i].is_nan()).collect();
    if !unknown.is_empty() {
        let mut nbrs: Vec<Vec<u32>> = vec![Vec::new(); z.len()];
        for tri in &tin.triangles {
            for k in 0..3 {
                let (a, b) = (tri[k] as usize, tri[(k + 1) % 3]);
                nbrs[a].push(b);
                nbrs[b as usize].push(a as u32);
            }
        }
        let mut todo = unknown.clone();
        while !todo.is_empty() {
            let mut next = Vec::new();
            let mut fixed = Vec::new();
            for &i in &todo {
                let known: Vec<f64> = nbrs[i]
                    .iter()
                    .map(|&j| z[j as usize])
                    .filter(|v| !v.is_nan())
                    .collect();
                if known.is_empty() {
                    next.push(i);
                } else {
                    fixed.push((i, known.iter().sum::<f64>() / known.len() as f64));
                }
            }
            if fixed.is_empty() {
                break;
            }
            for (i, v) in fixed {
                z[i] = v;
            }
            todo = next;
        }
    }
    z.iter()
        .map(|v| if v.is_nan() { 0.0 } else { *v })
        .collect()
}

/// An output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutFormat {
    /// Triangle `.ele` (triangles by the input's vertex numbers; region attribute with
    /// --keep-islets).
    Ele,
    /// Triangle `.node` (the input's points with their numbers, then the added points;
    /// z as attribute).
    Node,
    /// Wavefront OBJ, a 3-D TIN.
    Obj,
    /// ASCII PLY, a 3-D TIN with region and depth per face.
    Ply,
    /// GeoJSON, one polygon per triangle with region and depth.
    Geojson,
    /// SVG picture.
    Svg,
    /// LandXML 1.2 TIN surface, with the rings and breaklines as source data.
    Landxml,
    /// GeoTIFF DEM: the TIN rasterised (Float32) at `--cell` size.
    Geotiff,
    /// glTF 2.0 binary: the 3-D TIN for viewers.
    Glb,
    /// One self-contained HTML page showing the TIN in 3-D (WebGL).
    Html,
}

impl OutFormat {
    /// The extensions [`OutFormat::from_path`] knows, for messages.
    pub const EXTENSIONS: &'static str = ".ele .node .obj .ply .geojson .svg .xml .tif .glb .html";

    /// Whether `crs` goes to a `.prj` beside the file, the format having no place of its
    /// own for it (GeoJSON holds an EPSG code but not a WKT; an SVG is only a picture).
    pub fn needs_prj(self, crs: &crate::crs::Crs) -> bool {
        match self {
            OutFormat::Ele | OutFormat::Node | OutFormat::Obj | OutFormat::Ply => true,
            OutFormat::Geojson => crs.epsg.is_none(),
            _ => false,
        }
    }

    /// The format an extension names.
    pub fn from_path(path: &str) -> Option<OutFormat> {
        let ext = std::path::Path::new(path)
            .extension()?
            .to_str()?
            .to_ascii_lowercase();
        Some(match ext.as_str() {
            "ele" => OutFormat::Ele,
            "node" => OutFormat::Node,
            "obj" => OutFormat::Obj,
            "ply" => OutFormat::Ply,
            "geojson" | "json" => OutFormat::Geojson,
            "svg" => OutFormat::Svg,
            "xml" | "landxml" => OutFormat::Landxml,
            "tif" | "tiff" => OutFormat::Geotiff,
            "glb" => OutFormat::Glb,
            "html" | "htm" => OutFormat::Html,
            _ => return None,
        })
    }
}

/// Writes the mesh in `format` to the file `path`, streaming, and beside it a `.prj`
/// with the CRS when the format cannot hold it ([`OutFormat::needs_prj`]). An error
/// while writing the `.prj` names it.
pub fn to_file(
    path: &std::path::Path,
    format: OutFormat,
    t: &Terrain,
    tin: &Tin,
    settings: &Settings,
) -> io::Result<()> {
    let mut w = io::BufWriter::new(std::fs::File::create(path)?);
    write(&mut w, format, t, tin, settings)?;
    w.flush()?;
    if let Some(crs) = t.crs.as_ref().filter(|c| format.needs_prj(c)) {
        let prj = path.with_extension("prj");
        std::fs::write(&prj, crs.prj())
            .map_err(|e| io::Error::new(e.kind(), format!("{}: {e}", prj.display())))?;
    }
    Ok(())
}

/// Writes the mesh in `format`.
pub fn write(
    w: &mut dyn Write,
    format: OutFormat,
    t: &Terrain,
    tin: &Tin,
    settings: &Settings,
) -> io::Result<()> {
    match format {
        OutFormat::Ele => ele(w, t, tin, settings.keep_islets),
        OutFormat::Node => node(w, t, tin),
        OutFormat::Obj => obj(w, t, tin),
        OutFormat::Ply => ply(w, t, tin),
        OutFormat::Geojson => geojson(w, t, tin),
        OutFormat::Svg => svg(w, t, tin),
        OutFormat::Landxml => landxml::write(w, t, tin, settings),
        OutFormat::Geotiff => geotiff::write(w, t, tin, settings),
        OutFormat::Glb => glb::write(w, t, tin),
        OutFormat::Html => html::write(w, t, tin),
    }
}
