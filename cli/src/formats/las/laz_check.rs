//! Checks of a LAZ file's compressed data, made before the `laz` crate decompresses it:
//! that crate trusts what the LAZ VLR and the chunk table say, and would allocate what a
//! garbled one asks for (a chunk table of 2^32 entries, a layer of 3.5 GB), or panic on
//! items that do not make the record or on a coded stream no coder wrote.

use std::io::{Read, Seek, SeekFrom};

use super::check::{header_error, Layout};
use crate::error::{CliError, Result};

/// The most points a byte of LAZ data can hold, for [`laz_chunks`]: LASzip compresses a
/// million identical points to about 140 points a byte (lazrs 0.8, formats 0-7), and
/// surveys to well under one; ten times the identical points' density is taken as the
/// bound beyond which a count is garbage (which the decompressor would otherwise try to
/// fill, point after point, from a few bytes).
pub const LAZ_POINTS_PER_BYTE: u64 = 1_000;

/// Checks a LAZ file's chunk table against the `n` points its header counts: a count
/// beyond [`LAZ_POINTS_PER_BYTE`], a table too long for the file, chunks that end past it, or fewer points in the chunks than
/// the header counts are errors. A file without a chunk table (a writer that could not
/// seek back) passes when its chunks have a fixed size, as the decompressor reads it.
/// Leaves `source` at its start.
pub fn laz_chunks<R: Read + Seek>(
    name: &str,
    source: &mut R,
    layout: &Layout,
    vlr: &laz::LazVlr,
    n: u64,
) -> Result<Parallel> {
    let io = |e: std::io::Error| CliError::io(name, &e);
    let laz_error = |msg: String| CliError::file(name, format!("LAZ chunk table: {msg}"));
    let data = layout.len - layout.offset_to_point_data;
    if n > data.saturating_mul(LAZ_POINTS_PER_BYTE) {
        return Err(header_error(
            name,
            format!(
                "{n} points in {data} bytes of LAZ data: more than {LAZ_POINTS_PER_BYTE} \
                 a byte, which compression does not reach; the count is corrupt"
            ),
        ));
    }
    if vlr.items_size() != layout.record_len {
        return Err(header_error(
            name,
            format!(
                "LAZ: the compressed records have {} bytes, the header says {}",
                vlr.items_size(),
                layout.record_len
            ),
        ));
    }
    check_items(name, vlr, layout)?;
    let layers = layer_count(vlr);
    if compressor(vlr) == POINTWISE {
        // One arithmetic-coded stream after the first point, without a chunk table.
        let at = layout.offset_to_point_data + layout.record_len;
        coder_start(name, source, at, format_args!("the points"))?;
        source.seek(SeekFrom::Start(0)).map_err(io)?;
        return Ok(Parallel::No);
    }
    let Some(table_at) = chunk_table_offset(source, layout).map_err(io)? else {
        return if vlr.uses_variable_size_chunks() {
            Err(laz_error(
                "missing; chunks of variable size cannot be read without it".into(),
            ))
        } else if layers.is_some() {
            Err(laz_error(
                "missing; the layered chunks of formats 6-10 are checked against it".into(),
            ))
        } else if n > u64::from(vlr.chunk_size()) {
            Err(laz_error(format!(
                "missing; {n} points are more than one chunk of {}, and the chunks after \
                 the first are found and checked only through it",
                vlr.chunk_size()
            )))
        } else {
            let at = layout.offset_to_point_data + 8 + layout.record_len;
            coder_start(name, source, at, format_args!("chunk 0"))?;
            source.seek(SeekFrom::Start(0)).map_err(io)?;
            Ok(Parallel::No)
        };
    };
    // Each entry is at least one compressed chunk, which stores its first point whole
    // (20 bytes or more): a count beyond that is garbage, and laz would allocate it.
    source
        .seek(SeekFrom::Start(table_at.saturating_add(4)))
        .map_err(io)?;
    let mut b = [0u8; 4];
    source
        .read_exact(&mut b)
        .map_err(|_| laz_error(format!("byte {table_at} is past the end of the file")))?;
    let chunks = u64::from(u32::from_le_bytes(b));
    if chunks.saturating_mul(20) > layout.len {
        return Err(laz_error(format!(
            "{chunks} chunks cannot fit in a file of {} bytes",
            layout.len
        )));
    }
    source
        .seek(SeekFrom::Start(layout.offset_to_point_data))
        .map_err(io)?;
    let table = laz::laszip::ChunkTable::read_from(&mut *source, vlr).map_err(|e| match e {
        laz::LasZipError::IoError(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
            laz_error("the file ends inside it".into())
        }
        e => laz_error(e.to_string()),
    })?;
    let bytes: u64 = table
        .as_ref()
        .iter()
        .fold(0u64, |s, e| s.saturating_add(e.byte_count));
    let data_start = layout.offset_to_point_data + 8;
    if data_start.saturating_add(bytes) > layout.len {
        return Err(laz_error(format!(
            "its {} chunks hold {bytes} bytes from byte {data_start}, past the end of the \
             file ({} bytes)",
            table.len(),
            layout.len
        )));
    }
    match layers {
        Some(k) => check_layers(name, source, layout, &table, k)?,
        None => check_chunk_coders(name, source, layout, &table)?,
    }
    source.seek(SeekFrom::Start(0)).map_err(io)?;
    let held = if vlr.uses_variable_size_chunks() {
        table
            .as_ref()
            .iter()
            .fold(0u64, |s, e| s.saturating_add(e.point_count))
    } else {
        (table.len() as u64).saturating_mul(u64::from(vlr.chunk_size()))
    };
    if held < n {
        return Err(CliError::file(
            name,
            format!(
                "point {held}: not in the file: the header counts {n} points, the LAZ \
                 chunk table {held}"
            ),
        ));
    }
    // The parallel decompressor sizes its buffers by the largest chunk's point count
    // before it reads a byte: only chunks whose records fit in `PARALLEL_CHUNK_BYTES`
    // go to it (a garbled chunk size of 2^31 had it allocate 58 GB).
    let largest = if vlr.uses_variable_size_chunks() {
        table
            .as_ref()
            .iter()
            .map(|e| e.point_count)
            .max()
            .unwrap_or(0)
    } else {
        u64::from(vlr.chunk_size())
    };
    Ok(
        if largest.saturating_mul(layout.record_len) <= PARALLEL_CHUNK_BYTES {
            Parallel::Yes
        } else {
            Parallel::No
        },
    )
}

/// The bytes of each point format's record without extra bytes (LAS 1.4 R15, table 7 and
/// on).
const RECORD_BYTES: [u64; 11] = [20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67];

/// Checks the LAZ VLR's items against the point format: LASzip compresses format `f` with
/// `e` extra bytes as the items `LazItemRecordBuilder::default_for_point_format_id(f, e)`
/// lists, each of its type's size, in versions 1-2 (formats 0-5) or 3-4 (6-10). The `laz`
/// crate takes the items as they are, and panics on a list it cannot cut the record by
/// (an empty one, or a wave packet item of 20 bytes for its decompressor's 29).
fn check_items(name: &str, vlr: &laz::LazVlr, layout: &Layout) -> Result<()> {
    let f = layout.format;
    let bad = |msg: String| header_error(name, format!("LAZ: point format {f}: {msg}"));
    let base = RECORD_BYTES[usize::from(f.min(10))];
    let extra = layout
        .record_len
        .checked_sub(base)
        .and_then(|e| u16::try_from(e).ok())
        .ok_or_else(|| {
            bad(format!(
                "records of {} bytes, the format has {base}",
                layout.record_len
            ))
        })?;
    let expected = laz::LazItemRecordBuilder::default_for_point_format_id(f, extra)
        .map_err(|e| bad(e.to_string()))?;
    let versions = if f <= 5 { 1..=2 } else { 3..=4 };
    let got = vlr.items();
    let describe = |items: &[laz::LazItem]| {
        items
            .iter()
            .map(|i| format!("{:?} ({} bytes)", i.item_type(), i.size()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let same = got.len() == expected.len()
        && got
            .iter()
            .zip(&expected)
            .all(|(g, e)| g.item_type() == e.item_type() && g.size() == e.size());
    if !same {
        return Err(bad(format!(
            "the LAZ items are [{}], LASzip writes [{}]",
            describe(got),
            describe(&expected)
        )));
    }
    if let Some(i) = got.iter().find(|i| !versions.contains(&i.version())) {
        return Err(bad(format!(
            "LAZ item {:?} in version {}, which this format is not compressed in \
             (versions {}-{})",
            i.item_type(),
            i.version(),
            versions.start(),
            versions.end()
        )));
    }
    Ok(())
}

/// Whether a LAZ file may be decompressed by the `las` crate's parallel decompressor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parallel {
    /// Yes: its chunk table was read and checked, and its largest chunk's records fit in
    /// [`PARALLEL_CHUNK_BYTES`].
    Yes,
    /// No: the sequential decompressor reads it (no table, or a chunk too large).
    No,
}

/// The most bytes of records in one LAZ chunk for the parallel decompressor (LASzip's
/// default chunk is 50,000 points, 1.7 MB at most).
pub const PARALLEL_CHUNK_BYTES: u64 = 64 << 20;

/// The number of layers of each chunk (the point fields compressed apart, LAZ of point
/// formats 6-10), `None` when the items are not layered.
fn layer_count(vlr: &laz::LazVlr) -> Option<u64> {
    use laz::LazItemType as T;
    let mut layered = false;
    let mut n = 0u64;
    for item in vlr.items() {
        n += match item.item_type() {
            T::Point14 => 9,
            T::RGB14 | T::WavePacket14 => 1,
            T::RGBNIR14 => 2,
            T::Byte14(bytes) => u64::from(bytes),
            _ => continue,
        };
        layered = true;
    }
    layered.then_some(n)
}

/// Checks that the layers of each layered chunk fit in the chunk, as the chunk table
/// gives its length: the decompressor allocates each layer's size before it reads it.
/// A chunk holds its first point whole, the u32 point count, one u32 size per layer and
/// then the layers.
fn check_layers<R: Read + Seek>(
    name: &str,
    source: &mut R,
    layout: &Layout,
    table: &laz::laszip::ChunkTable,
    layers: u64,
) -> Result<()> {
    let io = |e: std::io::Error| CliError::io(name, &e);
    let mut start = layout.offset_to_point_data + 8;
    let head = layout.record_len + 4 + 4 * layers;
    let mut sizes = Vec::with_capacity(layers as usize);
    for (k, entry) in table.as_ref().iter().enumerate() {
        let bad = |msg: String| CliError::file(name, format!("LAZ chunk {k}: {msg}"));
        let sizes_at = start + layout.record_len + 4;
        if head > entry.byte_count {
            return Err(bad(format!(
                "{} bytes, too few for its first point and {layers} layer sizes",
                entry.byte_count
            )));
        }
        source.seek(SeekFrom::Start(sizes_at)).map_err(io)?;
        sizes.clear();
        for _ in 0..layers {
            let mut b = [0u8; 4];
            source
                .read_exact(&mut b)
                .map_err(|_| bad("the file ends inside its layer sizes".into()))?;
            sizes.push(u64::from(u32::from_le_bytes(b)));
        }
        let total: u64 = sizes.iter().sum();
        if head + total > entry.byte_count {
            return Err(bad(format!(
                "its layers have {total} bytes, more than the chunk's {}",
                entry.byte_count
            )));
        }
        // The layers follow the sizes in the same order, each its own coded stream.
        let mut at = start + head;
        for (l, &size) in sizes.iter().enumerate() {
            if size >= 4 {
                coder_start(name, source, at, format_args!("chunk {k}'s layer {l}"))?;
            }
            at += size;
        }
        start += entry.byte_count;
    }
    Ok(())
}

/// Checks that the arithmetic-coded stream of each chunk of a file whose items are not
/// layered (point formats 0-5) starts with a value the coder can have written; see
/// [`coder_start`]. A chunk holds its first point whole, then the stream.
fn check_chunk_coders<R: Read + Seek>(
    name: &str,
    source: &mut R,
    layout: &Layout,
    table: &laz::laszip::ChunkTable,
) -> Result<()> {
    let mut start = layout.offset_to_point_data + 8;
    for (k, entry) in table.as_ref().iter().enumerate() {
        if entry.byte_count >= layout.record_len + 4 {
            let at = start + layout.record_len;
            coder_start(name, source, at, format_args!("chunk {k}"))?;
        }
        start += entry.byte_count;
    }
    Ok(())
}

/// Checks the first four bytes of an arithmetic-coded stream at `at`, `what` in the
/// message. They are the decoder's starting value, which is below its starting interval
/// of `0xFFFF_FFFF` in any stream a coder wrote; the `laz` crate (0.13) does not check
/// it, and a stream starting with `FF FF FF FF` has it index past its symbol tables (a
/// panic) a few symbols later. A stream that ends before four bytes is left to the
/// decoder, which reports the end of the data.
fn coder_start<R: Read + Seek>(
    name: &str,
    source: &mut R,
    at: u64,
    what: std::fmt::Arguments,
) -> Result<()> {
    source
        .seek(SeekFrom::Start(at))
        .map_err(|e| CliError::io(name, &e))?;
    let mut b = [0u8; 4];
    if source.read_exact(&mut b).is_ok() && b == [0xff; 4] {
        return Err(CliError::file(
            name,
            format!(
                "LAZ: the coded stream of {what} starts with FF FF FF FF (byte {at}), which \
                 no arithmetic coder writes: the data is corrupt"
            ),
        ));
    }
    Ok(())
}

/// The LAZ VLR's compressor of the point-wise scheme without chunks (LASzip 1.x).
const POINTWISE: u16 = 1;

/// The compressor the LAZ VLR names: its first u16 (0 none, 1 point-wise, 2 point-wise in
/// chunks, 3 layered in chunks).
fn compressor(vlr: &laz::LazVlr) -> u16 {
    let mut bytes = Vec::new();
    // Writing to a Vec does not fail; an empty Vec reads as compressor 0.
    let _ = vlr.write_to(&mut bytes);
    bytes
        .get(..2)
        .map_or(0, |b| u16::from_le_bytes([b[0], b[1]]))
}

/// Where the chunk table starts: the i64 at the start of the point data, or (when the
/// writer could not update it) the last 8 bytes of the file, as LASzip writes them;
/// `None` when neither points past the point data.
fn chunk_table_offset<R: Read + Seek>(
    source: &mut R,
    layout: &Layout,
) -> std::io::Result<Option<u64>> {
    let start = layout.offset_to_point_data;
    if start.saturating_add(8) > layout.len {
        return Ok(None);
    }
    let mut read_i64 = |at: SeekFrom| -> std::io::Result<i64> {
        source.seek(at)?;
        let mut b = [0u8; 8];
        source.read_exact(&mut b)?;
        Ok(i64::from_le_bytes(b))
    };
    let past = |o: i64| u64::try_from(o).ok().filter(|&o| o > start);
    if let Some(o) = past(read_i64(SeekFrom::Start(start))?) {
        return Ok(Some(o));
    }
    Ok(past(read_i64(SeekFrom::End(-8))?))
}
