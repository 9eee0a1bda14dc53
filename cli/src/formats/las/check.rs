//! Checks of a LAS or LAZ file's layout against its length, made before the `las` crate
//! reads it: that crate trusts the sizes a header gives and would allocate what a
//! garbled header asks for (an extended VLR of 2^60 bytes, a LAZ chunk table of 2^32
//! entries), or read the bytes after the last point as points.

use std::io::{Read, Seek, SeekFrom};

use las::raw;

use crate::error::{CliError, Result};

/// Where things are in the file, from the raw header, once they fit in its length.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    /// The file's length in bytes.
    pub len: u64,
    /// Where the point records start.
    pub offset_to_point_data: u64,
    /// Bytes per point record (uncompressed).
    pub record_len: u64,
    /// Whether the points are LAZ-compressed (bit 7 of the format byte).
    pub compressed: bool,
}

/// A problem with the header, worded `NAME: header: ...`.
pub fn header_error(name: &str, msg: impl std::fmt::Display) -> CliError {
    CliError::file(name, format!("header: {msg}"))
}

/// Reads the raw header at the start of `source` and checks that its offsets and sizes
/// fit in the file; leaves `source` at its start.
pub fn layout<R: Read + Seek>(name: &str, source: &mut R) -> Result<Layout> {
    let io = |e: std::io::Error| CliError::io(name, &e);
    let len = source.seek(SeekFrom::End(0)).map_err(io)?;
    source.seek(SeekFrom::Start(0)).map_err(io)?;
    let raw = raw::Header::read_from(&mut *source).map_err(|e| match e {
        las::Error::InvalidFileSignature(_) => {
            header_error(name, format!("{e}: this is not a LAS or LAZ file"))
        }
        las::Error::Io(ref io) if io.kind() == std::io::ErrorKind::UnexpectedEof => header_error(
            name,
            format!("the file ends inside the header ({len} bytes)"),
        ),
        _ => header_error(name, e),
    })?;
    // Bit 7 (and in old LAZ files bit 6) marks compression; the rest is the format.
    let format = raw.point_data_record_format & 0x3f;
    if format > 10 {
        return Err(header_error(
            name,
            format!("point format {format} is not one of LAS's formats 0-10"),
        ));
    }
    let offset = u64::from(raw.offset_to_point_data);
    if offset > len {
        return Err(header_error(
            name,
            format!(
                "the point data starts at byte {offset}, past the end of the file ({len} bytes)"
            ),
        ));
    }
    let record_len = u64::from(raw.point_data_record_length);
    if let Some(large) = &raw.large_file {
        let end = large
            .number_of_point_records
            .checked_mul(record_len)
            .and_then(|b| b.checked_add(offset));
        if end.is_none() {
            return Err(header_error(
                name,
                format!(
                    "{} points of {record_len} bytes are more than any file holds",
                    large.number_of_point_records
                ),
            ));
        }
    }
    if let Some(evlr) = &raw.evlr {
        check_evlrs(name, source, len, evlr)?;
    }
    source.seek(SeekFrom::Start(0)).map_err(io)?;
    Ok(Layout {
        len,
        offset_to_point_data: offset,
        record_len,
        compressed: raw.point_data_record_format & 0x80 != 0,
    })
}

/// Checks that each extended VLR (LAS 1.4) lies inside the file: its 60-byte header and
/// the length that header gives.
fn check_evlrs<R: Read + Seek>(
    name: &str,
    source: &mut R,
    len: u64,
    evlr: &raw::header::Evlr,
) -> Result<()> {
    let mut at = evlr.start_of_first_evlr;
    for k in 0..evlr.number_of_evlrs {
        let past = |what: String| {
            header_error(
                name,
                format!("extended VLR {k} at byte {at}: {what} (the file has {len} bytes)"),
            )
        };
        if at.checked_add(60).is_none_or(|end| end > len) {
            return Err(past("its header runs past the end of the file".into()));
        }
        // The record length is the u64 after the reserved u16, the 16-byte user id and
        // the u16 record id.
        source
            .seek(SeekFrom::Start(at + 20))
            .map_err(|e| CliError::io(name, &e))?;
        let mut b = [0u8; 8];
        source
            .read_exact(&mut b)
            .map_err(|e| CliError::io(name, &e))?;
        let data = u64::from_le_bytes(b);
        match (at + 60).checked_add(data) {
            Some(end) if end <= len => at = end,
            _ => {
                return Err(past(format!(
                    "its {data} bytes of data run past the end of the file"
                )))
            }
        }
    }
    Ok(())
}

/// Checks that an uncompressed file holds the `n` points its header counts.
pub fn points_fit(name: &str, layout: &Layout, n: u64) -> Result<()> {
    let Layout {
        len,
        offset_to_point_data: offset,
        record_len,
        ..
    } = *layout;
    // `layout` checked that the point data starts inside the file; a record length of
    // 0 (which the `las` crate refuses later) holds any count.
    let held = (len - offset).checked_div(record_len).unwrap_or(n);
    if held < n {
        return Err(CliError::file(
            name,
            format!(
                "point {held}: the file ends inside it or before it: the header counts {n} \
                 points of {record_len} bytes from byte {offset}, the file has {len} bytes \
                 ({held} whole points)"
            ),
        ));
    }
    Ok(())
}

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
    let layers = layer_count(vlr);
    if compressor(vlr) == POINTWISE {
        // One arithmetic-coded stream after the first point, without a chunk table.
        let at = layout.offset_to_point_data + layout.record_len;
        coder_start(name, source, at, "the points")?;
        source.seek(SeekFrom::Start(0)).map_err(io)?;
        return Ok(Parallel::No);
    }
    let Some(table_at) = chunk_table_offset(source, layout).map_err(io)? else {
        source.seek(SeekFrom::Start(0)).map_err(io)?;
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
            coder_start(name, source, at, "chunk 0")?;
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
    for (k, entry) in table.as_ref().iter().enumerate() {
        let bad = |msg: String| CliError::file(name, format!("LAZ chunk {k}: {msg}"));
        let sizes_at = start + layout.record_len + 4;
        let head = layout.record_len + 4 + 4 * layers;
        if head > entry.byte_count {
            return Err(bad(format!(
                "{} bytes, too few for its first point and {layers} layer sizes",
                entry.byte_count
            )));
        }
        source.seek(SeekFrom::Start(sizes_at)).map_err(io)?;
        let mut sizes = Vec::with_capacity(layers as usize);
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
                coder_start(name, source, at, &format!("chunk {k}'s layer {l}"))?;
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
            let what = format!("chunk {k}");
            coder_start(name, source, start + layout.record_len, &what)?;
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
fn coder_start<R: Read + Seek>(name: &str, source: &mut R, at: u64, what: &str) -> Result<()> {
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
