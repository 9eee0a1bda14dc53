//! What the reader collects while it streams through the file, and the terrain it makes
//! of it at the end.
//!
//! Points (`CgPoint`, surface `P`, `DataPoints`) are taken in document order, equal
//! `(x, y)` being one point (the first keeps its place; a later z fills in a missing
//! one). Boundaries, breaklines and chains are kept as coordinates (or CgPoint names)
//! until the end, then resolved to points, a vertex not among the points being added
//! after them: so a file's `SourceData`, which comes before its `Definition`, does not
//! change the order of the surface's points.

use std::collections::{HashMap, HashSet};

use crate::error::{CliError, Result};
use crate::terrain::{key, EdgeRef, Origin, Terrain};

/// A polyline's vertex before it is resolved.
pub enum Vertex {
    /// Coordinates `(x, y)`, maybe z, and the line.
    At([f64; 2], Option<f64>, usize),
    /// A CgPoint's name, and the line.
    Named(String, usize),
}

/// A ring or breakline being read.
pub struct Pending {
    /// A ring (boundary) rather than a breakline.
    pub ring: bool,
    /// How the file names it, e.g. `Boundary "pond" (void)`.
    pub label: String,
    /// The line where it starts.
    pub line: usize,
    /// Its vertices.
    pub vertices: Vec<Vertex>,
}

/// The surface point ids seen so far: `1..=n` in order without a set (islets' own
/// files), else a set.
#[derive(Default)]
pub struct IdSet {
    dense: u64,
    set: Option<HashSet<i64>>,
}

impl IdSet {
    /// Adds `id`; false when it was there already.
    pub fn insert(&mut self, id: i64) -> bool {
        if self.set.is_none() {
            if u64::try_from(id).is_ok_and(|u| u == self.dense + 1) {
                self.dense += 1;
                return true;
            }
            if self.contains(id) {
                return false;
            }
            self.set = Some(
                (1..=self.dense)
                    .filter_map(|u| i64::try_from(u).ok())
                    .collect(),
            );
        }
        self.set.as_mut().is_some_and(|s| s.insert(id))
    }

    /// Whether `id` was added.
    pub fn contains(&self, id: i64) -> bool {
        match &self.set {
            Some(s) => s.contains(&id),
            None => u64::try_from(id).is_ok_and(|u| u >= 1 && u <= self.dense),
        }
    }
}

/// Everything read so far.
pub struct Collect {
    /// The terrain being built (its points so far).
    pub t: Terrain,
    at: HashMap<(u64, u64), u32>,
    /// The surface point ids.
    pub ids: IdSet,
    /// CgPoint names and their points.
    pub names: HashMap<String, u32>,
    /// CgPoints that only refer to another (`pntRef`): their name (if any), the name
    /// they refer to, and their line.
    pub refs: Vec<(Option<String>, String, usize)>,
    /// Rings and breaklines.
    pub polylines: Vec<Pending>,
}

impl Collect {
    /// Nothing read yet from `path`.
    pub fn new(path: &str) -> Self {
        Collect {
            t: Terrain::new(path, 1),
            at: HashMap::new(),
            ids: IdSet::default(),
            names: HashMap::new(),
            refs: Vec::new(),
            polylines: Vec::new(),
        }
    }

    /// The point at `p` (added when new); a z fills in a missing one.
    pub fn point(&mut self, p: [f64; 2], z: Option<f64>, line: usize) -> u32 {
        if let Some(&i) = self.at.get(&key(p)) {
            if let (Some(z), Some(old)) = (z, self.t.z.get_mut(i as usize)) {
                if old.is_nan() {
                    *old = z;
                    self.t.has_z = true;
                }
            }
            return i;
        }
        let i = self.t.push_point(p, z, line);
        self.at.insert(key(p), i);
        i
    }

    /// The terrain: references checked, polylines resolved.
    pub fn finish(mut self, root_line: usize) -> Result<Terrain> {
        self.resolve_refs()?;
        let polylines = std::mem::take(&mut self.polylines);
        for p in polylines {
            self.add_polyline(p)?;
        }
        if self.t.points.is_empty() {
            return Err(CliError::at(
                &self.t.name,
                root_line,
                "no points: the file has no CgPoint, no surface P, no DataPoints and no \
                 boundary or breakline",
            ));
        }
        Ok(self.t)
    }

    /// Gives every CgPoint that only refers to another the point it refers to (in any
    /// order of the file, chains of references included).
    fn resolve_refs(&mut self) -> Result<()> {
        let mut todo = std::mem::take(&mut self.refs);
        loop {
            let before = todo.len();
            let mut left = Vec::new();
            for (name, target, line) in todo {
                match self.names.get(&target).copied() {
                    Some(i) => {
                        if let Some(n) = name {
                            self.names.entry(n).or_insert(i);
                        }
                    }
                    None => left.push((name, target, line)),
                }
            }
            if left.is_empty() {
                return Ok(());
            }
            if left.len() == before {
                if let Some((_, target, line)) = left.first() {
                    return Err(CliError::at(
                        &self.t.name,
                        *line,
                        format!("CgPoint pntRef {target:?} names no CgPoint of the file"),
                    ));
                }
            }
            todo = left;
        }
    }

    /// Resolves a polyline's vertices to points and adds it as a ring (without its
    /// repeated closing point) or a breakline.
    fn add_polyline(&mut self, p: Pending) -> Result<()> {
        let mut v: Vec<u32> = Vec::with_capacity(p.vertices.len());
        let mut lines: Vec<usize> = Vec::with_capacity(p.vertices.len());
        for vertex in p.vertices {
            let (i, line) = match vertex {
                Vertex::At(xy, z, line) => (self.point(xy, z, line), line),
                Vertex::Named(name, line) => match self.names.get(&name) {
                    Some(&i) => (i, line),
                    None => {
                        return Err(CliError::at(
                            &self.t.name,
                            line,
                            format!(
                                "{} names CgPoint {name:?}, which the file does not have",
                                p.label
                            ),
                        ))
                    }
                },
            };
            v.push(i);
            lines.push(line);
        }
        if p.ring && v.len() > 1 && v.first() == v.last() {
            v.pop();
            lines.pop();
        }
        let edges = (0..v.len())
            .map(|j| EdgeRef {
                label: format!("{}, edge {}", p.label, j + 1),
                line: lines.get(j).copied().unwrap_or(p.line),
            })
            .collect();
        let origin = Origin {
            label: p.label,
            edges,
            line: p.line,
        };
        if p.ring {
            self.t.rings.push(v);
            self.t.ring_origin.push(origin);
        } else {
            self.t.breaklines.push(v);
            self.t.breakline_origin.push(origin);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_dense_then_sparse() {
        let mut s = IdSet::default();
        assert!(s.insert(1) && s.insert(2));
        assert!(!s.insert(2));
        assert!(s.contains(2) && !s.contains(3) && !s.contains(0));
        assert!(s.insert(10));
        assert!(s.contains(1) && s.contains(10) && !s.contains(3));
        assert!(!s.insert(1));
        assert!(s.insert(-4) && s.contains(-4));
    }
}
