//! LAS 1.0-1.4 and LAZ input, point formats 0-10, read with the `las` crate in chunks
//! ([`Chunks`]): x, y, z of every point the filters (`--classes`, `--returns`) keep, the
//! per-class counts, and the CRS of the VLRs.
//!
//! Points are numbered from 0 in file order in messages (as laspy and PDAL index them),
//! and the terrain numbers its points from 0.

pub mod check;
pub mod chunks;
pub mod crs;
pub mod laz_check;

use std::io::{Read, Seek};

pub use chunks::{Chunk, Chunks};

use super::{Filter, Returns};
use crate::error::{CliError, Result};
use crate::terrain::{ClassCount, Terrain};

/// Points per chunk read from a LAS file: 2^16 (about 2 MB of records, which stay in
/// cache).
pub const CHUNK: usize = 1 << 16;

/// Points per chunk read from a LAZ file: 2^20, about 20 of LAZ's usual 50,000-point
/// chunks, so that the `las` crate's parallel decompressor has chunks to share out
/// between the cores (about 60 MB of records and points in flight).
pub const LAZ_CHUNK: usize = 1 << 20;

/// Reads the points of the LAS or LAZ file at `path` that `filter` keeps.
pub fn read(path: &str, filter: &Filter) -> Result<Terrain> {
    let file = std::fs::File::open(path).map_err(|e| CliError::io(path, &e))?;
    read_from(
        path,
        std::io::BufReader::with_capacity(1 << 20, file),
        filter,
    )
}

/// Reads the points of a LAS or LAZ stream (named `name` in messages) that `filter` keeps.
pub fn read_from<R: Read + Seek + Send + Sync + 'static>(
    name: &str,
    source: R,
    filter: &Filter,
) -> Result<Terrain> {
    let mut chunks = Chunks::open(name, source)?;
    let mut t = Terrain::new(name, 0);
    t.crs = chunks.crs().cloned();
    t.has_z = true;
    // Room for every point when all are kept: the header's count is checked against the
    // file's length (LAS); a LAZ file's count only against its chunk table, so room for
    // at most 8 points a byte is made in advance there.
    let expect = if filter.is_all() {
        let cap = if chunks.header().point_format().is_compressed {
            chunks.file_len().saturating_mul(8)
        } else {
            chunks.total()
        };
        usize::try_from(chunks.total().min(cap)).unwrap_or(0)
    } else {
        0
    };
    t.points.reserve(expect);
    t.z.reserve(expect);
    let mut read = [0u64; 256];
    let mut kept = [0u64; 256];
    let max = if chunks.header().point_format().is_compressed {
        LAZ_CHUNK
    } else {
        CHUNK
    };
    while let Some(c) = chunks.next_chunk(max)? {
        for (i, p) in c.xyz.iter().enumerate() {
            let (class, rn, nr) = (c.class[i], c.return_number[i], c.number_of_returns[i]);
            read[usize::from(class)] += 1;
            if keeps(filter, class, rn, nr) {
                kept[usize::from(class)] += 1;
                t.points.push([p[0], p[1]]);
                t.z.push(p[2]);
            }
        }
    }
    t.classes = (0..=255u8)
        .zip(read.iter().zip(&kept))
        .filter(|(_, (&r, _))| r > 0)
        .map(|(class, (&read, &kept))| ClassCount { class, read, kept })
        .collect();
    if t.points.is_empty() {
        return Err(nothing_kept(name, filter, &t.classes));
    }
    Ok(t)
}

/// Whether `filter` keeps a point of class `class`, return `rn` of `nr`.
///
/// `--returns first` keeps return number 1, `last` the return whose number equals the
/// number of returns. A point with return number 0 or number of returns 0 (which the
/// specification does not allow, but some writers give every point) carries no return
/// information: it is taken as the only return of its pulse, so `first` and `last` both
/// keep it.
pub fn keeps(filter: &Filter, class: u8, rn: u8, nr: u8) -> bool {
    if let Some(classes) = &filter.classes {
        if !classes.contains(&class) {
            return false;
        }
    }
    let single = rn == 0 || nr == 0;
    match filter.returns {
        Returns::All => true,
        Returns::First => single || rn == 1,
        Returns::Last => single || rn == nr,
    }
}

/// The error for a file of which the filter kept no point.
fn nothing_kept(name: &str, filter: &Filter, classes: &[ClassCount]) -> CliError {
    let read: u64 = classes.iter().map(|c| c.read).sum();
    if read == 0 {
        return CliError::file(name, "the file holds no points");
    }
    let mut by = Vec::new();
    if let Some(cs) = &filter.classes {
        let list: Vec<String> = cs.iter().map(u8::to_string).collect();
        by.push(format!("--classes {}", list.join(",")));
    }
    match filter.returns {
        Returns::All => {}
        Returns::First => by.push("--returns first".into()),
        Returns::Last => by.push("--returns last".into()),
    }
    let found: Vec<String> = classes
        .iter()
        .map(|c| format!("class {} ({} points)", c.class, c.read))
        .collect();
    CliError::file(
        name,
        format!(
            "{} keeps no point: {read} points read, of {}",
            by.join(" "),
            found.join(", ")
        ),
    )
}
