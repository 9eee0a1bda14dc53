//! `Mesh.write(path)`: a mesh in any of the command line's output formats, picked by
//! the path's extension, with the command line's own writers.

use islets::Steiner;
use islets_cli::crs::Crs;
use islets_cli::run::Tin;
use islets_cli::write::{self, OutFormat, Settings};
use islets_cli::Terrain;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;

use super::{contiguous, detached, mesh_arrays, status, z_of, Failure};

/// Polylines as the flat index array and its starts (`starts` ends with the length).
type Flat<'py> = (PyReadonlyArray1<'py, u32>, PyReadonlyArray1<'py, u32>);

/// The polylines of `flat`, each without a repeated closing point when `closed`.
fn polylines(
    flat: &Flat<'_>,
    what: &str,
    closed: bool,
    n: usize,
) -> Result<Vec<Vec<u32>>, Failure> {
    let idx = contiguous(&flat.0, what)?;
    let starts = contiguous(&flat.1, what)?;
    let mut out = Vec::with_capacity(starts.len().saturating_sub(1));
    for (k, w) in starts.windows(2).enumerate() {
        let (a, b) = (w[0] as usize, w[1] as usize);
        let Some(p) = idx.get(a..b) else {
            return Err(Failure::new(
                status::BAD_POLYLINE_STARTS,
                format!(
                    "{what} {k}: starts {a}..{b} lie outside its {} indices",
                    idx.len()
                ),
            ));
        };
        if let Some(&v) = p.iter().find(|&&v| v as usize >= n) {
            return Err(Failure::new(
                status::POINT_INDEX_OUT_OF_RANGE,
                format!("{what} {k} refers to point {v}, which does not exist"),
            ));
        }
        let mut p = p.to_vec();
        if closed && p.len() > 1 && p.first() == p.last() {
            p.pop();
        }
        out.push(p);
    }
    Ok(out)
}

/// The CRS that Python gave as its WKT and EPSG code (pyproj's `to_wkt`, `to_epsg`).
fn crs_of(wkt: Option<String>, epsg: Option<u32>) -> Option<Crs> {
    match (wkt, epsg) {
        (Some(w), code) => Some(Crs {
            epsg: code.or(Crs::from_wkt(&w).epsg),
            wkt: Some(w),
        }),
        (None, Some(c)) => Some(Crs::epsg(c)),
        (None, None) => None,
    }
}

/// The arrays of a `Mesh`: points, z (empty without z), triangles, regions, depths.
type MeshArgs<'py> = (
    PyReadonlyArray2<'py, f64>,
    PyReadonlyArray1<'py, f64>,
    PyReadonlyArray2<'py, u32>,
    PyReadonlyArray1<'py, u32>,
    PyReadonlyArray1<'py, u32>,
);

/// Writes a mesh to `path` in the format its extension names (as `islets triangulate
/// --out` does): `mesh`'s points are the `n_input` input points then the added ones;
/// `constraints` are the rings and breaklines (flat indices and starts) and `n_input`;
/// `settings` are keep_islets, the CRS's WKT and EPSG code, and the raster cell size. An unknown extension is `IsletsError`; a file that
/// cannot be written, `OSError`.
#[pyfunction]
pub fn write_mesh<'py>(
    py: Python<'py>,
    path: &str,
    mesh: MeshArgs<'py>,
    constraints: (Flat<'py>, Flat<'py>, usize),
    settings: (bool, Option<String>, Option<u32>, Option<f64>),
) -> PyResult<()> {
    let (points, z, triangles, regions, depths) = mesh;
    let (rings, breaklines, n_input) = constraints;
    let (keep_islets, crs_wkt, crs_epsg, cell) = settings;
    let args = || -> Result<_, Failure> {
        let format = OutFormat::from_path(path).ok_or_else(|| {
            Failure::new(
                status::BAD_ARGUMENT,
                format!(
                    "{path}: unknown output format; use {}",
                    OutFormat::EXTENSIONS
                ),
            )
        })?;
        let (pts, tris) = mesh_arrays(&points, &triangles)?;
        if n_input > pts.len() {
            return Err(Failure::new(
                status::BAD_ARGUMENT,
                format!("{n_input} input points, but the mesh has {}", pts.len()),
            ));
        }
        let z = if contiguous(&z, "z")?.is_empty() {
            None
        } else {
            Some(z_of(&z, pts.len())?)
        };
        let regions = contiguous(&regions, "regions")?;
        let depths = contiguous(&depths, "depths")?;
        match (format, cell) {
            (OutFormat::Geotiff, None) => {
                return Err(Failure::new(
                    status::BAD_ARGUMENT,
                    "a GeoTIFF DEM needs its cell size: give cell=SIZE",
                ))
            }
            (_, Some(c)) if !(c.is_finite() && c > 0.0) => {
                return Err(Failure::new(
                    status::BAD_ARGUMENT,
                    format!("cell must be a positive number, not {c}"),
                ))
            }
            _ => {}
        }
        let rings = polylines(&rings, "ring", true, n_input)?;
        let breaklines = polylines(&breaklines, "breakline", false, n_input)?;
        Ok((format, pts, tris, z, regions, depths, rings, breaklines))
    };
    let (format, pts, tris, z, regions, depths, rings, breaklines) =
        args().map_err(|f| f.into_py(py))?;
    let crs = crs_of(crs_wkt, crs_epsg);
    let written = detached(py, || {
        let mut t = Terrain::new(path, 0);
        t.points = pts[..n_input].to_vec();
        t.has_z = z.is_some();
        t.z = match z {
            Some(z) => z[..n_input].to_vec(),
            None => vec![f64::NAN; n_input],
        };
        t.lines = vec![0; n_input];
        t.rings = rings;
        t.breaklines = breaklines;
        t.crs = crs;
        let tin = Tin {
            triangles: tris.to_vec(),
            regions: regions.to_vec(),
            depths: depths.to_vec(),
            steiner: (n_input..pts.len())
                .map(|i| Steiner {
                    point: pts[i],
                    z: z.map_or(f64::NAN, |z| z[i]),
                    segments: [u32::MAX; 2],
                })
                .collect(),
            ..Tin::default()
        };
        let settings = Settings { keep_islets, cell };
        Ok(write::to_file(
            std::path::Path::new(path),
            format,
            &t,
            &tin,
            &settings,
        ))
    })?;
    written.map_err(|e| PyOSError::new_err(format!("{path}: {e}")))
}
