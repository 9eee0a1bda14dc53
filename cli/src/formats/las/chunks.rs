//! A LAS or LAZ file read in chunks of points: coordinates with the header's scale and
//! offset applied, class and return numbers, so that a reader never holds the file's
//! records and the points built from them at once.

use std::io::{Read, Seek};

use las::{LazParallelism, PointData, PointDataBuilder, Reader, ReaderOptions};

use super::check::{self, Layout};
use super::laz_check;
use crate::crs::Crs;
use crate::error::{CliError, Result};

/// Points `first`, `first + 1`, ... of a file, one entry per point in every column.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Chunk {
    /// The file's number (from 0) of the chunk's first point.
    pub first: u64,
    /// `x, y, z` of each point: the record's integers times the header's scale plus its
    /// offset (`X * x_scale + x_offset`, as the LAS specification and laspy compute them).
    pub xyz: Vec<[f64; 3]>,
    /// The ASPRS class: 5 bits in point formats 0-5, a byte in 6-10.
    pub class: Vec<u8>,
    /// The return number (0-7 in formats 0-5, 0-15 in 6-10).
    pub return_number: Vec<u8>,
    /// The number of returns of the pulse (0-7 in formats 0-5, 0-15 in 6-10).
    pub number_of_returns: Vec<u8>,
}

impl Chunk {
    /// The number of points.
    pub fn len(&self) -> usize {
        self.xyz.len()
    }

    /// Whether the chunk has no point.
    pub fn is_empty(&self) -> bool {
        self.xyz.is_empty()
    }
}

/// An open LAS or LAZ file, read chunk by chunk (LAS 1.0-1.4, point formats 0-10).
pub struct Chunks {
    name: String,
    reader: Reader,
    records: PointData,
    next: u64,
    total: u64,
    crs: Option<Crs>,
    layout: Layout,
}

impl std::fmt::Debug for Chunks {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Chunks")
            .field("name", &self.name)
            .field("next", &self.next)
            .field("total", &self.total)
            .field("crs", &self.crs)
            .finish_non_exhaustive()
    }
}

impl Chunks {
    /// Opens the LAS or LAZ stream `source`, named `name` in messages: reads and checks
    /// its header (signature, version, point format, sizes against the stream's length,
    /// for LAZ the chunk table) and its CRS.
    pub fn open<R: Read + Seek + Send + Sync + 'static>(name: &str, mut source: R) -> Result<Self> {
        let layout = check::layout(name, &mut source)?;
        let header = las::Header::new(&mut source).map_err(|e| check::header_error(name, e))?;
        let total = header.number_of_points();
        let crs = super::crs::of_header(name, &header)?;
        let mut parallel = laz_check::Parallel::No;
        if layout.compressed {
            let vlr = header
                .laz_vlr()
                .map_err(|e| check::header_error(name, format!("LAZ: {e}")))?;
            parallel = laz_check::laz_chunks(name, &mut source, &layout, &vlr, total)?;
        } else {
            check::points_fit(name, &layout, total)?;
        }
        source
            .seek(std::io::SeekFrom::Start(0))
            .map_err(|e| CliError::io(name, &e))?;
        let laz = match parallel {
            laz_check::Parallel::Yes => LazParallelism::Yes,
            laz_check::Parallel::No => LazParallelism::No,
        };
        let options = ReaderOptions::default().with_laz_parallelism(laz);
        let reader =
            Reader::with_options(source, options).map_err(|e| check::header_error(name, e))?;
        let records = PointDataBuilder::new().for_header(reader.header()).build();
        Ok(Chunks {
            name: name.to_string(),
            reader,
            records,
            next: 0,
            total,
            crs,
            layout,
        })
    }

    /// The number of points the header counts.
    pub fn total(&self) -> u64 {
        self.total
    }

    /// The number of points read so far.
    pub fn read(&self) -> u64 {
        self.next
    }

    /// The file's CRS (see [`super::crs::of_header`]).
    pub fn crs(&self) -> Option<&Crs> {
        self.crs.as_ref()
    }

    /// The file's header, as the `las` crate read it.
    pub fn header(&self) -> &las::Header {
        self.reader.header()
    }

    /// The file's length in bytes.
    pub fn file_len(&self) -> u64 {
        self.layout.len
    }

    /// Reads the next `max` points or fewer (at least one when `max > 0`), `None` after
    /// the last. A point whose coordinates are not finite (a scale or offset of
    /// infinity, or out of f64's range) is an error naming it.
    pub fn next_chunk(&mut self, max: usize) -> Result<Option<Chunk>> {
        let want = (max as u64).min(self.total - self.next);
        if want == 0 {
            return Ok(None);
        }
        let first = self.next;
        let got = self
            .reader
            .fill_points(want, &mut self.records)
            .map_err(|e| {
                CliError::file(
                    &self.name,
                    format!(
                        "points {first}-{}: {e} (the file is cut short or corrupt)",
                        first + want - 1
                    ),
                )
            })?;
        if got == 0 {
            return Err(CliError::file(
                &self.name,
                format!(
                    "point {first}: not in the file (the header counts {})",
                    self.total
                ),
            ));
        }
        self.next += got;
        let r = &self.records;
        let mut chunk = Chunk {
            first,
            xyz: Vec::with_capacity(r.len()),
            class: r.classification().collect(),
            return_number: r.return_number().collect(),
            number_of_returns: r.number_of_returns().collect(),
        };
        for (k, ((x, y), z)) in r.x().zip(r.y()).zip(r.z()).enumerate() {
            if !(x.is_finite() && y.is_finite() && z.is_finite()) {
                return Err(self.non_finite(first + k as u64, [x, y, z]));
            }
            chunk.xyz.push([x, y, z]);
        }
        Ok(Some(chunk))
    }

    /// The error for point `i` at `xyz`, one of them not finite.
    fn non_finite(&self, i: u64, xyz: [f64; 3]) -> CliError {
        let t = self.reader.header().transforms();
        let transforms = [t.x, t.y, t.z];
        let axis = (0..3).find(|&a| !xyz[a].is_finite()).unwrap_or(0);
        let label = ["x", "y", "z"][axis];
        let tr = transforms[axis];
        CliError::file(
            &self.name,
            format!(
                "point {i}: {label} is {} (the header's {label} scale {} and offset {})",
                xyz[axis], tr.scale, tr.offset
            ),
        )
    }
}
