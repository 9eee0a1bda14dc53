//! Checks of a LAS or LAZ file's layout against its length, made before the `las` crate
//! reads it: that crate trusts the sizes a header gives and would allocate what a
//! garbled header asks for (an extended VLR of 2^60 bytes), or read the bytes after the
//! last point as points. A LAZ file's compressed data is checked by `laz_check.rs`.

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
    /// The point format, 0-10.
    pub format: u8,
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
        format,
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
