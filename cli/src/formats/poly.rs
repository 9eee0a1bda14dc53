//! Triangle's `.node` and `.poly` files (Shewchuk's formats).
//!
//! ```text
//! # comment                            blank lines and `#` comments are ignored
//! <nV> <dim=2> <nAttr> <nMarkers>      then nV lines: i x y [attr...] [marker]
//! <nS> <nMarkers>                      then nS lines: i a b [marker]
//! <nH>                                 then nH lines: i x y
//! [<nR>                                then nR lines: i x y attr [max area]]
//! ```
//! The numbering base (0 or 1) is that of the first vertex; later vertices must follow
//! in sequence. z is the first vertex attribute. A `.poly` with `nV = 0` takes its
//! vertices from the `.node` file of the same name. Segments are assembled into rings and
//! breaklines by [`crate::terrain::assemble`], one boundary marker at a time.

use std::str::FromStr;

/// Most items reserved up front from a count in a file header (a hostile header must
/// not ask for gigabytes before a single line is read).
const PREALLOCATE: usize = 1 << 16;

use crate::error::{CliError, Result};
use crate::terrain::{add_assembled, assemble, Seg, Terrain};

/// Lines of a file split into tokens, comments and blank lines dropped.
pub struct Tokens<'a> {
    file: &'a str,
    lines: Vec<(usize, Vec<&'a str>)>,
    pos: usize,
    last_line: usize,
}

impl<'a> Tokens<'a> {
    /// Splits `text` (from `file`) into tokenised lines.
    pub fn new(file: &'a str, text: &'a str) -> Self {
        let mut last_line = 0;
        let lines = text
            .lines()
            .enumerate()
            .filter_map(|(i, l)| {
                last_line = i + 1;
                let l = l.split('#').next().unwrap_or("");
                let t: Vec<&str> = l.split_whitespace().collect();
                (!t.is_empty()).then_some((i + 1, t))
            })
            .collect();
        Tokens {
            file,
            lines,
            pos: 0,
            last_line,
        }
    }

    /// True when no lines are left.
    pub fn at_end(&self) -> bool {
        self.pos >= self.lines.len()
    }

    /// The next line, or an error naming `what` was expected.
    pub fn next(&mut self, what: &str) -> Result<(usize, Vec<&'a str>)> {
        match self.lines.get(self.pos) {
            Some((n, t)) => {
                self.pos += 1;
                Ok((*n, t.clone()))
            }
            None => Err(CliError::at(
                self.file,
                self.last_line.max(1),
                format!("unexpected end of file, expected {what}"),
            )),
        }
    }

    /// Parses token `i` of a line as a `T` (`what` names it in the message).
    pub fn parse<T: FromStr>(&self, line: usize, t: &[&str], i: usize, what: &str) -> Result<T> {
        let tok = t.get(i).ok_or_else(|| {
            CliError::at(
                self.file,
                line,
                format!("missing {what} (column {})", i + 1),
            )
        })?;
        tok.parse().map_err(|_| {
            CliError::at(
                self.file,
                line,
                format!("{what} `{tok}` is not a valid {}", kind::<T>()),
            )
        })
    }

    /// Parses an optional header field, with a default.
    fn field(&self, line: usize, t: &[&str], i: usize, what: &str, dflt: usize) -> Result<usize> {
        if i < t.len() {
            self.parse(line, t, i, what)
        } else {
            Ok(dflt)
        }
    }
}

fn kind<T>() -> &'static str {
    let n = std::any::type_name::<T>();
    if n.starts_with('f') {
        "number"
    } else {
        "whole number"
    }
}

/// Largest count accepted in a header (guards against absurd allocations).
const MAX_COUNT: usize = 1 << 30;

/// Reads the vertex section (header and vertices) into `t`.
fn read_vertices(tok: &mut Tokens, t: &mut Terrain, what: &str) -> Result<()> {
    let (l, h) = tok.next(&format!(
        "the {what} header `<#vertices> 2 <#attributes> <#markers>`"
    ))?;
    let nv: usize = tok.parse(l, &h, 0, "vertex count")?;
    let dim = tok.field(l, &h, 1, "dimension", 2)?;
    let nattr = tok.field(l, &h, 2, "attribute count", 0)?;
    let nmark = tok.field(l, &h, 3, "boundary marker count", 0)?;
    if dim != 2 {
        return Err(CliError::at(
            tok.file,
            l,
            format!("dimension is {dim}, only 2 is supported (z goes in the first attribute)"),
        ));
    }
    if nv > MAX_COUNT {
        return Err(CliError::at(
            tok.file,
            l,
            format!("vertex count {nv} is too large"),
        ));
    }
    if nmark > 1 {
        return Err(CliError::at(
            tok.file,
            l,
            format!("boundary marker count is {nmark}, must be 0 or 1"),
        ));
    }
    // The header's count is not trusted for memory: grow as lines arrive.
    t.points.reserve(nv.min(PREALLOCATE));
    for i in 0..nv {
        let (l, v) = tok.next(&format!("vertex {} of {nv}", i + 1))?;
        let num: i64 = tok.parse(l, &v, 0, "vertex number")?;
        if i == 0 {
            if num != 0 && num != 1 {
                return Err(CliError::at(
                    tok.file,
                    l,
                    format!(
                        "the first vertex is numbered {num}; vertices are numbered from 0 or 1"
                    ),
                ));
            }
            t.base = num;
        } else if num != t.base + i as i64 {
            return Err(CliError::at(
                tok.file,
                l,
                format!(
                    "vertex numbered {num}, expected {} (vertices are numbered in sequence)",
                    t.base + i as i64
                ),
            ));
        }
        let x: f64 = tok.parse(l, &v, 1, "x coordinate")?;
        let y: f64 = tok.parse(l, &v, 2, "y coordinate")?;
        let mut z = None;
        for a in 0..nattr {
            let val: f64 = tok.parse(l, &v, 3 + a, "vertex attribute")?;
            if a == 0 {
                z = Some(val);
            }
        }
        if nmark == 1 && v.len() > 3 + nattr {
            let _: i64 = tok.parse(l, &v, 3 + nattr, "boundary marker")?;
        }
        if v.len() > 3 + nattr + nmark {
            return Err(CliError::at(
                tok.file,
                l,
                format!(
                    "vertex {num} has {} columns, the header allows {}",
                    v.len(),
                    3 + nattr + nmark
                ),
            ));
        }
        t.push_point([x, y], z, l);
    }
    Ok(())
}

/// Reads a `.node` file.
pub fn read_node(name: &str, text: &str) -> Result<Terrain> {
    let mut tok = Tokens::new(name, text);
    let mut t = Terrain::new(name, 1);
    read_vertices(&mut tok, &mut t, ".node")?;
    Ok(t)
}

/// Reads a `.poly` file; `node` gives the text of the `.node` file of the same name, for a
/// `.poly` that lists no vertices of its own (called only then).
pub fn read_poly(
    name: &str,
    text: &str,
    node: &mut dyn FnMut() -> Result<(String, String)>,
) -> Result<Terrain> {
    let mut tok = Tokens::new(name, text);
    // Peek at the vertex count.
    let first = tok.lines.first().map(|(l, t)| (*l, t.clone()));
    let mut t = match first {
        Some((l, h)) if tok.parse::<usize>(l, &h, 0, "vertex count")? == 0 => {
            tok.pos += 1;
            let (node_name, node_text) = node()?;
            let mut t = read_node(&node_name, &node_text)?;
            t.name = name.to_string();
            t
        }
        _ => {
            let mut t = Terrain::new(name, 1);
            read_vertices(&mut tok, &mut t, ".poly vertex")?;
            t
        }
    };
    let nv = t.points.len() as i64;

    let (l, h) = tok.next("the segment header `<#segments> <#markers>`")?;
    let ns: usize = tok.parse(l, &h, 0, "segment count")?;
    let smark = tok.field(l, &h, 1, "segment marker count", 0)?;
    if ns > MAX_COUNT {
        return Err(CliError::at(
            name,
            l,
            format!("segment count {ns} is too large"),
        ));
    }
    if smark > 1 {
        return Err(CliError::at(
            name,
            l,
            format!("segment marker count is {smark}, must be 0 or 1"),
        ));
    }
    let mut segs = Vec::with_capacity(ns.min(PREALLOCATE));
    for i in 0..ns {
        let (l, s) = tok.next(&format!("segment {} of {ns}", i + 1))?;
        let number: i64 = tok.parse(l, &s, 0, "segment number")?;
        let mut end = [0u32; 2];
        for (j, e) in end.iter_mut().enumerate() {
            let v: i64 = tok.parse(l, &s, 1 + j, "segment endpoint")?;
            let k = v - t.base;
            if k < 0 || k >= nv {
                return Err(CliError::at(
                    name,
                    l,
                    format!(
                        "segment {number} endpoint {v} is not a vertex (vertices are numbered {} to {})",
                        t.base,
                        t.base + nv - 1
                    ),
                ));
            }
            *e = k as u32;
        }
        let group = if smark == 1 {
            Some(tok.parse::<i64>(l, &s, 3, "segment boundary marker")?)
        } else {
            None
        };
        if s.len() > 3 + smark {
            return Err(CliError::at(
                name,
                l,
                format!(
                    "segment {number} has {} columns, the header allows {}",
                    s.len(),
                    3 + smark
                ),
            ));
        }
        segs.push(Seg {
            a: end[0],
            b: end[1],
            group,
            number,
            line: l,
        });
    }
    let asm = assemble(&segs, &t.points);
    add_assembled(&mut t, &segs, asm);

    if tok.at_end() {
        return Ok(t);
    }
    let (l, h) = tok.next("the hole count")?;
    let nh: usize = tok.parse(l, &h, 0, "hole count")?;
    if nh > MAX_COUNT {
        return Err(CliError::at(
            name,
            l,
            format!("hole count {nh} is too large"),
        ));
    }
    for i in 0..nh {
        let (l, s) = tok.next(&format!("hole {} of {nh}", i + 1))?;
        let _: i64 = tok.parse(l, &s, 0, "hole number")?;
        let x: f64 = tok.parse(l, &s, 1, "hole x")?;
        let y: f64 = tok.parse(l, &s, 2, "hole y")?;
        t.hole_seeds.push([x, y]);
        t.hole_lines.push(l);
    }
    if tok.at_end() {
        return Ok(t);
    }
    // Regional attributes: read for validity, not used.
    let (l, h) = tok.next("the regional attribute count")?;
    let nr: usize = tok.parse(l, &h, 0, "regional attribute count")?;
    for i in 0..nr {
        let (l, s) = tok.next(&format!("region {} of {nr}", i + 1))?;
        for (j, what) in ["region x", "region y", "region attribute"]
            .iter()
            .enumerate()
        {
            let _: f64 = tok.parse(l, &s, 1 + j, what)?;
        }
    }
    if !tok.at_end() {
        let (l, _) = tok.next("")?;
        return Err(CliError::at(
            name,
            l,
            "unexpected data after the regional attributes",
        ));
    }
    Ok(t)
}

/// Reads Triangle's `.ele` (triangles by vertex number) against `t`'s numbering.
pub fn read_ele(name: &str, text: &str, t: &Terrain) -> Result<Vec<[u32; 3]>> {
    let mut tok = Tokens::new(name, text);
    let (l, h) = tok.next("the header `<#triangles> 3 <#attributes>`")?;
    let nt: usize = tok.parse(l, &h, 0, "triangle count")?;
    let per = tok.field(l, &h, 1, "nodes per triangle", 3)?;
    if per != 3 {
        return Err(CliError::at(
            name,
            l,
            format!("{per} nodes per triangle, only 3 is supported"),
        ));
    }
    if nt > MAX_COUNT {
        return Err(CliError::at(
            name,
            l,
            format!("triangle count {nt} is too large"),
        ));
    }
    let n = t.points.len() as i64;
    let mut tris = Vec::with_capacity(nt.min(PREALLOCATE));
    for i in 0..nt {
        let (l, s) = tok.next(&format!("triangle {} of {nt}", i + 1))?;
        let mut tri = [0u32; 3];
        for (j, v) in tri.iter_mut().enumerate() {
            let num: i64 = tok.parse(l, &s, 1 + j, "triangle corner")?;
            let k = num - t.base;
            if k < 0 || k >= n {
                return Err(CliError::at(
                    name,
                    l,
                    format!(
                        "corner {num} is not a vertex of the .node file (numbered {} to {})",
                        t.base,
                        t.base + n - 1
                    ),
                ));
            }
            *v = k as u32;
        }
        tris.push(tri);
    }
    Ok(tris)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_node() -> Result<(String, String)> {
        Err(CliError::new("no node"))
    }

    #[test]
    fn reads_zero_based_square_with_hole() {
        let text = "8 2 1 0\n0 0 0 5\n1 4 0 5\n2 4 4 5\n3 0 4 5\n\
                    4 1 1 0\n5 3 1 0\n6 3 3 0\n7 1 3 0\n\
                    8 1\n0 0 1 1\n1 1 2 1\n2 2 3 1\n3 3 0 1\n\
                    4 4 5 2\n5 5 6 2\n6 6 7 2\n7 7 4 2\n1\n0 2 2\n";
        let t = read_poly("sq.poly", text, &mut no_node).unwrap();
        assert_eq!(t.base, 0);
        assert_eq!(t.points.len(), 8);
        assert_eq!(t.rings.len(), 2);
        assert!(t.has_z);
        assert_eq!(t.z[0], 5.0);
        assert_eq!(t.hole_seeds, vec![[2.0, 2.0]]);
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = read_poly("x.poly", "3 2 0 0\n1 0 0\n2 1 zero\n", &mut no_node).unwrap_err();
        assert_eq!(
            e.message(),
            "x.poly:3: y coordinate `zero` is not a valid number"
        );
        let e = read_poly(
            "x.poly",
            "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n1 1\n1 1 4 0\n",
            &mut no_node,
        )
        .unwrap_err();
        assert!(
            e.message().starts_with("x.poly:6: segment 1 endpoint 4"),
            "{e}"
        );
        let e = read_poly("x.poly", "3 2 0 0\n1 0 0\n", &mut no_node).unwrap_err();
        assert!(
            e.message().starts_with("x.poly:2: unexpected end of file"),
            "{e}"
        );
    }
}
