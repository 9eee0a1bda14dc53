//! Point files: `.xyz` (whitespace-, comma- or semicolon-separated `x y [z]` per line) and
//! `.csv` (read with the `csv` crate; a header row picks the `x`, `y` and `z` columns by
//! name, otherwise the first three columns are used).

use crate::error::{CliError, Result};
use crate::terrain::Terrain;

/// One point of a point file, with its line.
pub struct Row {
    /// x, y.
    pub xy: [f64; 2],
    /// z, if given.
    pub z: Option<f64>,
    /// The line it came from.
    pub line: usize,
}

fn num(name: &str, line: usize, tok: &str, what: &str) -> Result<f64> {
    tok.trim().parse().map_err(|_| {
        CliError::at(
            name,
            line,
            format!("{what} `{}` is not a number", tok.trim()),
        )
    })
}

/// Column positions picked from a header row, if it is one.
fn header(fields: &[&str]) -> Option<[Option<usize>; 3]> {
    if fields.iter().all(|f| f.trim().parse::<f64>().is_ok()) {
        return None;
    }
    let find = |names: &[&str]| {
        fields
            .iter()
            .position(|f| names.contains(&f.trim().to_ascii_lowercase().as_str()))
    };
    Some([
        find(&["x", "lon", "long", "longitude", "easting", "e"]).or(Some(0)),
        find(&["y", "lat", "latitude", "northing", "n"]).or(Some(1)),
        find(&["z", "elevation", "height", "alt", "altitude", "h", "depth"])
            .or(if fields.len() > 2 { Some(2) } else { None }),
    ])
}

fn row(name: &str, line: usize, f: &[&str], cols: [Option<usize>; 3]) -> Result<Row> {
    let get = |i: usize, what: &str| -> Result<f64> {
        let tok = f.get(i).ok_or_else(|| {
            CliError::at(name, line, format!("missing {what} (column {})", i + 1))
        })?;
        num(name, line, tok, what)
    };
    let x = get(cols[0].unwrap_or(0), "x")?;
    let y = get(cols[1].unwrap_or(1), "y")?;
    let z = match cols[2] {
        Some(i) if i < f.len() && !f[i].trim().is_empty() => Some(get(i, "z")?),
        _ => None,
    };
    Ok(Row {
        xy: [x, y],
        z,
        line,
    })
}

/// Reads rows of a point file; `csv` picks the `csv` crate.
pub fn read_rows(name: &str, text: &str, csv: bool) -> Result<Vec<Row>> {
    let mut out = Vec::new();
    if csv {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let mut cols = [Some(0), Some(1), Some(2)];
        for (i, rec) in r.records().enumerate() {
            let rec = rec.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line() as usize);
                CliError::at(name, line.max(1), format!("invalid CSV: {e}"))
            })?;
            let line = rec.position().map_or(0, |p| p.line() as usize);
            let f: Vec<&str> = rec.iter().collect();
            if f.iter().all(|x| x.is_empty()) {
                continue;
            }
            if i == 0 {
                if let Some(h) = header(&f) {
                    cols = h;
                    continue;
                }
            }
            out.push(row(name, line, &f, cols)?);
        }
    } else {
        let mut cols = [Some(0), Some(1), Some(2)];
        let mut first = true;
        for (i, l) in text.lines().enumerate() {
            let l = l.split('#').next().unwrap_or("");
            let f: Vec<&str> = l
                .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
                .filter(|s| !s.is_empty())
                .collect();
            if f.is_empty() {
                continue;
            }
            if std::mem::take(&mut first) {
                if let Some(h) = header(&f) {
                    cols = h;
                    continue;
                }
            }
            out.push(row(name, i + 1, &f, cols)?);
        }
    }
    Ok(out)
}

/// Reads a point file as a terrain of survey points (numbered from 1 in the outputs).
pub fn read_points(name: &str, text: &str, csv: bool) -> Result<Terrain> {
    let mut t = Terrain::new(name, 1);
    for r in read_rows(name, text, csv)? {
        t.push_point(r.xy, r.z, r.line);
    }
    Ok(t)
}
