//! The mesh as the page draws it: land vertices then water vertices (a water triangle
//! never shares a vertex with land, so that the page can tell them by vertex range),
//! local coordinates, and the rings and breaklines as segments.

use super::water;
use crate::run::Tin;
use crate::terrain::Terrain;

/// Where the water came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Water {
    /// No islet triangles at all.
    None,
    /// The kept islet triangles (`--keep-islets`: regions other than 0).
    Regions,
    /// The removed islets, triangulated again from the mesh's holes.
    Filled,
    /// The holes could not be filled (the message says why); no water is drawn.
    Failed(String),
}

/// The mesh ready to be written into the page.
pub struct ViewMesh {
    /// The mesh vertex of each page vertex: land first, then water.
    pub vertices: Vec<u32>,
    /// How many of `vertices` are land.
    pub land_vertices: usize,
    /// Triangles by page vertex: land first, then water.
    pub triangles: Vec<[u32; 3]>,
    /// How many of `triangles` are land.
    pub land_triangles: usize,
    /// Segments by page vertex: ring edges first, then breakline edges.
    pub segments: Vec<[u32; 2]>,
    /// How many of `segments` are ring edges.
    pub ring_segments: usize,
    /// Where the water came from.
    pub water: Water,
    /// x, y, z of every mesh vertex (z filled, 0 without z).
    pub xyz: Vec<[f64; 3]>,
    /// The smallest and largest x, y, z of the page's vertices.
    pub min: [f64; 3],
    /// See `min`.
    pub max: [f64; 3],
}

/// Page numbers for mesh vertices, given on first use.
struct Numbering {
    page: Vec<u32>,
    vertices: Vec<u32>,
}

impl Numbering {
    fn new(n: usize) -> Self {
        Numbering {
            page: vec![u32::MAX; n],
            vertices: Vec::new(),
        }
    }

    /// The page number of mesh vertex `v`, given now if it has none.
    fn number(&mut self, v: u32, offset: usize) -> Option<u32> {
        let slot = self.page.get_mut(v as usize)?;
        if *slot == u32::MAX {
            *slot = (offset + self.vertices.len()) as u32;
            self.vertices.push(v);
        }
        Some(*slot)
    }

    fn get(&self, v: u32) -> Option<u32> {
        self.page
            .get(v as usize)
            .copied()
            .filter(|&p| p != u32::MAX)
    }
}

impl ViewMesh {
    /// The page's mesh for `tin` over `t`, with `z` per mesh vertex.
    pub fn new(t: &Terrain, tin: &Tin, z: &[f64]) -> Self {
        let pts = tin.points(t);
        let xyz: Vec<[f64; 3]> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| [p[0], p[1], z.get(i).copied().unwrap_or(0.0)])
            .collect();
        let kept = (0..tin.triangles.len()).any(|i| tin.is_islet(i));
        let land_tris: Vec<[u32; 3]>;
        let water_tris: Vec<[u32; 3]>;
        let water;
        if kept {
            let (w, l): (Vec<usize>, Vec<usize>) =
                (0..tin.triangles.len()).partition(|&i| tin.is_islet(i));
            land_tris = l.iter().map(|&i| tin.triangles[i]).collect();
            water_tris = w.iter().map(|&i| tin.triangles[i]).collect();
            water = Water::Regions;
        } else {
            land_tris = tin.triangles.clone();
            if tin.summary.islet_triangles == 0 {
                water_tris = Vec::new();
                water = Water::None;
            } else {
                match water::fill_holes(&pts, &land_tris) {
                    Ok(w) => {
                        water_tris = w;
                        water = Water::Filled;
                    }
                    Err(e) => {
                        water_tris = Vec::new();
                        water = Water::Failed(e);
                    }
                }
            }
        }
        let n = xyz.len();
        let mut land = Numbering::new(n);
        let mut triangles = Vec::with_capacity(land_tris.len() + water_tris.len());
        for tri in &land_tris {
            if let [Some(a), Some(b), Some(c)] = tri.map(|v| land.number(v, 0)) {
                triangles.push([a, b, c]);
            }
        }
        let land_triangles = triangles.len();
        let land_vertices = land.vertices.len();
        let mut wet = Numbering::new(n);
        for tri in &water_tris {
            if let [Some(a), Some(b), Some(c)] = tri.map(|v| wet.number(v, land_vertices)) {
                triangles.push([a, b, c]);
            }
        }
        let page = |v: u32| land.get(v).or_else(|| wet.get(v));
        let mut segments = Vec::new();
        for ring in &t.rings {
            let closing = ring.last().zip(ring.first()).map(|(&a, &b)| [a, b]);
            let edges = ring.windows(2).map(|w| [w[0], w[1]]).chain(closing);
            segments.extend(edges.filter_map(|[a, b]| Some([page(a)?, page(b)?])));
        }
        let ring_segments = segments.len();
        for line in &t.breaklines {
            let edges = line.windows(2).map(|w| [w[0], w[1]]);
            segments.extend(edges.filter_map(|[a, b]| Some([page(a)?, page(b)?])));
        }
        segments.retain(|s| s[0] != s[1]);
        let mut vertices = land.vertices;
        vertices.extend(wet.vertices);
        let (mut min, mut max) = ([f64::MAX; 3], [f64::MIN; 3]);
        for &v in &vertices {
            let p = xyz[v as usize];
            for k in 0..3 {
                if p[k].is_finite() {
                    min[k] = min[k].min(p[k]);
                    max[k] = max[k].max(p[k]);
                }
            }
        }
        for k in 0..3 {
            if min[k] > max[k] {
                (min[k], max[k]) = (0.0, 0.0);
            }
        }
        ViewMesh {
            vertices,
            land_vertices,
            triangles,
            land_triangles,
            segments,
            ring_segments,
            water,
            xyz,
            min,
            max,
        }
    }

    /// The local origin: the middle of the bounding box.
    pub fn origin(&self) -> [f64; 3] {
        [0, 1, 2].map(|k| (self.min[k] + self.max[k]) / 2.0)
    }
}
