//! LandXML 1.2 (and 1.0, 1.1) input, read by streaming through the file with quick-xml.
//!
//! What is read (docs/formats.md, "LandXML in and out"): `CgPoints/CgPoint` ("northing
//! easting [elevation]", or `pntRef` to another CgPoint's `name`), and of the one
//! `Surfaces/Surface`: `Definition/Pnts/P` (`id` and "northing easting elevation"),
//! `SourceData/Boundaries/Boundary` as rings (`outer`, `void` and `island` alike: the
//! nesting decides what is land), `SourceData/Breaklines/Breakline` as breaklines (a
//! `PntList3D` or `PntList2D`), `SourceData/Chain` (CgPoint names) as a breakline,
//! `SourceData/DataPoints/PntList3D` as points; `CoordinateSystem` (`epsgCode`,
//! `ogcWktCode`) as the CRS. A surface's `Faces` are checked (each `F` must name 3 or 4
//! ids that a `P` has) but not used: islets triangulates again. A file with a second
//! `Surface` is refused, naming both. Element names are matched without their
//! namespace prefix; everything else is skipped.
//!
//! `x` is the easting, `y` the northing. Equal `(x, y)` are one point.

mod collect;
mod text;

use quick_xml::events::{BytesRef, BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

use crate::crs::Crs;
use crate::error::{CliError, Result};
use crate::terrain::Terrain;
use collect::{Collect, Pending, Vertex};
use text::{number, tokens, Lines};

/// Reads the points, breaklines and boundaries of a LandXML file.
pub fn read(path: &str, text: &str) -> Result<Terrain> {
    Parser::new(path, text).run()
}

/// The elements the reader knows, by where they stand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Tag {
    LandXml,
    CoordinateSystem,
    CgPoints,
    CgPoint,
    Surfaces,
    Surface,
    SourceData,
    Boundaries,
    Boundary,
    Breaklines,
    Breakline,
    DataPoints,
    Chain,
    Definition,
    Pnts,
    P,
    Faces,
    F,
    PntList2D,
    PntList3D,
    /// Anything else, and everything inside it.
    Other,
}

impl Tag {
    /// The element `name` inside `parent` (`None`: the root).
    fn of(parent: Option<Tag>, name: &str) -> Tag {
        use Tag::*;
        match (parent, name) {
            (None, "LandXML") => LandXml,
            (None, _) => Other,
            (Some(CgPoint | P | F | PntList2D | PntList3D | Chain), _) => Other,
            (Some(_), "CgPoints") => CgPoints,
            (Some(CgPoints), "CgPoint") => CgPoint,
            (Some(LandXml), "CoordinateSystem") => CoordinateSystem,
            (Some(LandXml), "Surfaces") => Surfaces,
            (Some(Surfaces), "Surface") => Surface,
            (Some(Surface), "SourceData") => SourceData,
            (Some(Surface), "Definition") => Definition,
            (Some(SourceData), "Boundaries") => Boundaries,
            (Some(SourceData), "Breaklines") => Breaklines,
            (Some(SourceData), "DataPoints") => DataPoints,
            (Some(SourceData), "Chain") => Chain,
            (Some(Boundaries), "Boundary") => Boundary,
            (Some(Breaklines), "Breakline") => Breakline,
            (Some(Boundary | Breakline | DataPoints), "PntList2D") => PntList2D,
            (Some(Boundary | Breakline | DataPoints), "PntList3D") => PntList3D,
            (Some(Definition), "Pnts") => Pnts,
            (Some(Definition), "Faces") => Faces,
            (Some(Pnts), "P") => P,
            (Some(Faces), "F") => F,
            _ => Other,
        }
    }

    /// Whether the element's text is read.
    fn has_text(self) -> bool {
        matches!(
            self,
            Tag::CgPoint | Tag::P | Tag::F | Tag::PntList2D | Tag::PntList3D | Tag::Chain
        )
    }
}

/// An element whose text is being read.
#[derive(Default)]
struct Leaf {
    line: usize,
    /// `id` of a `P`, `name` of a `CgPoint` or `Chain`.
    name: Option<String>,
    /// `pntRef` of a `CgPoint`.
    pnt_ref: Option<String>,
    /// The text so far, and the byte offset in the file where it starts.
    text: String,
    start: Option<usize>,
}

/// The streaming reader's state.
struct Parser<'a> {
    path: &'a str,
    text: &'a str,
    lines: Lines<'a>,
    c: Collect,
    stack: Vec<(Tag, usize)>,
    /// The line of the root element, once seen.
    root_line: Option<usize>,
    /// The surface read: its name and line.
    surface: Option<(String, usize)>,
    leaf: Leaf,
}

impl<'a> Parser<'a> {
    fn new(path: &'a str, text: &'a str) -> Self {
        Parser {
            path,
            text,
            lines: Lines::new(text),
            c: Collect::new(path),
            stack: Vec::new(),
            root_line: None,
            surface: None,
            leaf: Leaf::default(),
        }
    }

    fn err(&self, line: usize, msg: impl std::fmt::Display) -> CliError {
        CliError::at(self.path, line, msg)
    }

    fn run(mut self) -> Result<Terrain> {
        let mut reader = Reader::from_str(self.text);
        loop {
            let before = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
            let event = match reader.read_event() {
                Ok(e) => e,
                Err(e) => {
                    let at = usize::try_from(reader.error_position()).unwrap_or(usize::MAX);
                    let line = self.lines.at(at);
                    return Err(self.err(line, format!("malformed XML: {e}")));
                }
            };
            match event {
                Event::Start(e) => self.start(&e, before)?,
                Event::Empty(e) => {
                    self.start(&e, before)?;
                    self.end()?;
                }
                Event::End(_) => self.end()?,
                Event::Text(e) => self.add_text(&e, before),
                Event::CData(e) => self.add_text(&e, before),
                Event::GeneralRef(e) => {
                    let line = self.lines.at(before);
                    let s = reference(&e).ok_or_else(|| {
                        self.err(line, format!("malformed XML: unknown entity &{};", &*e))
                    })?;
                    self.add_text(&s, before);
                }
                Event::Eof => break,
                _ => {}
            }
        }
        if let Some(&(tag, line)) = self.stack.last() {
            let end = self.lines.at(self.text.trim_end().len());
            return Err(self.err(
                end,
                format!(
                    "malformed XML: the file ends inside the {tag:?} element opened at line {line}"
                ),
            ));
        }
        let Some(root_line) = self.root_line else {
            return Err(self.err(1, "no LandXML element: this is not a LandXML file"));
        };
        self.c.finish(root_line)
    }

    /// Appends text to the current element's, when it is one whose text is read.
    fn add_text(&mut self, s: &str, at: usize) {
        if self.stack.last().is_some_and(|(t, _)| t.has_text()) {
            self.leaf.start.get_or_insert(at);
            self.leaf.text.push_str(s);
        }
    }

    fn start(&mut self, e: &BytesStart, at: usize) -> Result<()> {
        let line = self.lines.at(at);
        let parent = self.stack.last().map(|&(t, _)| t);
        let name = e.local_name();
        let tag = Tag::of(parent, name.as_ref());
        if parent.is_none() && tag != Tag::LandXml {
            return Err(self.err(
                line,
                format!(
                    "the root element is <{}>, not <LandXML>: this is not a LandXML file",
                    e.name().as_ref()
                ),
            ));
        }
        self.stack.push((tag, line));
        if tag.has_text() {
            self.leaf = Leaf {
                line,
                ..Leaf::default()
            };
        }
        match tag {
            Tag::LandXml => self.root_line = Some(line),
            Tag::CoordinateSystem => self.coordinate_system(e, line)?,
            Tag::Surface => {
                let name = self.attr(e, "name", line)?.unwrap_or_default();
                if let Some((first, first_line)) = &self.surface {
                    return Err(self.err(
                        line,
                        format!(
                            "a second Surface {name:?} (the first, {first:?}, starts at line \
                             {first_line}): islets reads one surface; keep one Surface in the file"
                        ),
                    ));
                }
                self.surface = Some((name, line));
            }
            Tag::Boundary | Tag::Breakline => {
                let ring = tag == Tag::Boundary;
                let kind = if ring { "Boundary" } else { "Breakline" };
                let count = self.c.polylines.iter().filter(|p| p.ring == ring).count() + 1;
                let mut label = match self.attr(e, "name", line)? {
                    Some(n) => format!("{kind} {n:?}"),
                    None => format!("{kind} {count}"),
                };
                if let Some(t) = self.attr(e, if ring { "bndType" } else { "brkType" }, line)? {
                    label.push_str(&format!(" ({t})"));
                }
                self.c.polylines.push(Pending {
                    ring,
                    label,
                    line,
                    vertices: Vec::new(),
                });
            }
            Tag::P => self.leaf.name = self.attr(e, "id", line)?,
            Tag::CgPoint => {
                self.leaf.name = self.attr(e, "name", line)?;
                self.leaf.pnt_ref = self.attr(e, "pntRef", line)?;
            }
            Tag::Chain => self.leaf.name = self.attr(e, "name", line)?,
            _ => {}
        }
        Ok(())
    }

    /// The value of attribute `key` (matched without a namespace prefix).
    fn attr(&self, e: &BytesStart, key: &str, line: usize) -> Result<Option<String>> {
        for a in e.attributes() {
            let a = a.map_err(|err| self.err(line, format!("malformed XML: {err}")))?;
            if a.key.local_name().as_ref() == key {
                let v = a
                    .normalized_value(XmlVersion::Implicit1_0)
                    .map_err(|err| self.err(line, format!("malformed XML: {err}")))?;
                return Ok(Some(v.into_owned()));
            }
        }
        Ok(None)
    }

    fn coordinate_system(&mut self, e: &BytesStart, line: usize) -> Result<()> {
        let wkt = self
            .attr(e, "ogcWktCode", line)?
            .filter(|w| !w.trim().is_empty());
        let code = self
            .attr(e, "epsgCode", line)?
            .filter(|c| !c.trim().is_empty());
        let mut crs = wkt.as_deref().map(Crs::from_wkt).unwrap_or_default();
        if let Some(code) = code {
            let digits = code.trim();
            let digits = digits
                .get(..5)
                .filter(|p| p.eq_ignore_ascii_case("EPSG:"))
                .map_or(digits, |_| &digits[5..]);
            let n: u32 = digits.trim().parse().map_err(|_| {
                self.err(
                    line,
                    format!(
                        "CoordinateSystem epsgCode {code:?} is not an EPSG code (e.g. \"25832\")"
                    ),
                )
            })?;
            crs.epsg = Some(n);
        }
        if crs.epsg.is_some() || crs.wkt.is_some() {
            self.c.t.crs = Some(crs);
        }
        Ok(())
    }

    fn end(&mut self) -> Result<()> {
        let Some((tag, _)) = self.stack.pop() else {
            return Ok(());
        };
        if !tag.has_text() {
            return Ok(());
        }
        let leaf = std::mem::take(&mut self.leaf);
        match tag {
            Tag::P => self.surface_point(leaf),
            Tag::CgPoint => self.cg_point(leaf),
            Tag::F => self.face(leaf),
            Tag::PntList2D => self.point_list(leaf, 2),
            Tag::PntList3D => self.point_list(leaf, 3),
            Tag::Chain => self.chain(leaf),
            _ => Ok(()),
        }
    }

    /// The numbers of an element's text, with the line of each.
    fn numbers(&mut self, leaf: &Leaf, what: &str) -> Result<Vec<(f64, usize)>> {
        let start = leaf.start.unwrap_or(0);
        let mut out = Vec::new();
        for (off, tok) in tokens(&leaf.text) {
            let line = if leaf.start.is_some() {
                self.lines.at(start + off)
            } else {
                leaf.line
            };
            let v = number(tok).map_err(|m| self.err(line, format!("{what}: {m}")))?;
            out.push((v, line));
        }
        Ok(out)
    }

    fn surface_point(&mut self, leaf: Leaf) -> Result<()> {
        let line = leaf.line;
        let Some(id_text) = leaf.name.as_deref() else {
            return Err(self.err(line, "a surface point P has no id attribute"));
        };
        let id: i64 = id_text
            .trim()
            .parse()
            .map_err(|_| self.err(line, format!("P id {id_text:?} is not a whole number")))?;
        let what = format!("P id=\"{id}\"");
        let v = self.numbers(&leaf, &what)?;
        let [(n, _), (e, _), (z, _)] = v[..] else {
            return Err(self.err(
                line,
                format!(
                    "{what} has {} numbers; a surface point is \"northing easting elevation\"",
                    v.len()
                ),
            ));
        };
        if !self.c.ids.insert(id) {
            return Err(self.err(line, format!("P id {id} is given twice in the surface")));
        }
        self.c.point([e, n], Some(z), line);
        Ok(())
    }

    fn cg_point(&mut self, leaf: Leaf) -> Result<()> {
        let line = leaf.line;
        let what = match &leaf.name {
            Some(n) => format!("CgPoint {n:?}"),
            None => "CgPoint".to_string(),
        };
        let v = self.numbers(&leaf, &what)?;
        let (xy, z) = match v[..] {
            [] => {
                let Some(target) = leaf.pnt_ref else {
                    return Err(self.err(line, format!("{what} has no coordinates and no pntRef")));
                };
                self.c.refs.push((leaf.name, target, line));
                return Ok(());
            }
            [(n, _), (e, _)] => ([e, n], None),
            [(n, _), (e, _), (z, _)] => ([e, n], Some(z)),
            _ => {
                return Err(self.err(
                    line,
                    format!(
                        "{what} has {} numbers; a point is \"northing easting [elevation]\"",
                        v.len()
                    ),
                ))
            }
        };
        let i = self.c.point(xy, z, line);
        if let Some(name) = leaf.name {
            self.c.names.entry(name).or_insert(i);
        }
        Ok(())
    }

    /// Checks a face: 3 or 4 ids, each a surface point's.
    fn face(&mut self, leaf: Leaf) -> Result<()> {
        let line = leaf.line;
        let mut count = 0;
        for (_, tok) in tokens(&leaf.text) {
            count += 1;
            let id: i64 = tok
                .parse()
                .map_err(|_| self.err(line, format!("F: {tok:?} is not a point id")))?;
            if !self.c.ids.contains(id) {
                return Err(self.err(
                    line,
                    format!("F names point id {id}, which no P of the surface has"),
                ));
            }
        }
        if !(3..=4).contains(&count) {
            return Err(self.err(
                line,
                format!("F has {count} point ids; a face has 3 (TIN) or 4 (grid)"),
            ));
        }
        Ok(())
    }

    /// A `PntList2D` or `PntList3D`: vertices of the boundary or breakline it is in, or
    /// points of `DataPoints`.
    fn point_list(&mut self, leaf: Leaf, dim: usize) -> Result<()> {
        let parent = self.stack.last().map(|&(t, _)| t);
        let what = if dim == 3 { "PntList3D" } else { "PntList2D" };
        let v = self.numbers(&leaf, what)?;
        if v.len() % dim != 0 {
            let order = if dim == 3 {
                "northing easting elevation"
            } else {
                "northing easting"
            };
            return Err(self.err(
                leaf.line,
                format!(
                    "{what} has {} numbers, not a multiple of {dim} ({order})",
                    v.len()
                ),
            ));
        }
        for c in v.chunks_exact(dim) {
            let (n, line) = c[0];
            let e = c[1].0;
            let z = c.get(2).map(|&(z, _)| z);
            if parent == Some(Tag::DataPoints) {
                self.c.point([e, n], z, line);
            } else if let Some(p) = self.c.polylines.last_mut() {
                p.vertices.push(Vertex::At([e, n], z, line));
            }
        }
        Ok(())
    }

    /// A `Chain`: CgPoint names, a breakline.
    fn chain(&mut self, leaf: Leaf) -> Result<()> {
        let start = leaf.start.unwrap_or(0);
        let count = self.c.polylines.iter().filter(|p| !p.ring).count() + 1;
        let label = match &leaf.name {
            Some(n) => format!("Chain {n:?}"),
            None => format!("Chain {count}"),
        };
        let mut vertices = Vec::new();
        for (off, tok) in tokens(&leaf.text) {
            let line = if leaf.start.is_some() {
                self.lines.at(start + off)
            } else {
                leaf.line
            };
            vertices.push(Vertex::Named(tok.to_string(), line));
        }
        self.c.polylines.push(Pending {
            ring: false,
            label,
            line: leaf.line,
            vertices,
        });
        Ok(())
    }
}

/// The text of an entity or character reference, or `None` for an unknown entity.
fn reference(e: &BytesRef) -> Option<String> {
    if let Ok(Some(c)) = e.resolve_char_ref() {
        return Some(c.to_string());
    }
    let s = match &**e {
        "lt" => "<",
        "gt" => ">",
        "amp" => "&",
        "apos" => "'",
        "quot" => "\"",
        _ => return None,
    };
    Some(s.to_string())
}
