//! Vertex coordinates by id: the input points, then the points added where constraints
//! cross (ids `n, n + 1, ...`). Phases that run before any point is added read the input
//! slice directly; the others take any [`Verts`], so a run without added points costs
//! nothing more.

use crate::Steiner;

/// Coordinates of vertex `v`.
pub(crate) trait Verts {
    fn at(&self, v: u32) -> [f64; 2];
}

impl Verts for [[f64; 2]] {
    #[inline(always)]
    fn at(&self, v: u32) -> [f64; 2] {
        self[v as usize]
    }
}

/// The input points followed by the added points made so far.
#[derive(Clone, Copy)]
pub(crate) struct WithAdded<'a> {
    pub(crate) input: &'a [[f64; 2]],
    pub(crate) added: &'a [Steiner],
}

impl WithAdded<'_> {
    /// Height of vertex `v`: the input's `z` (NaN where there is none), or the added
    /// point's.
    pub(crate) fn z(&self, input_z: &[f64], v: u32) -> f64 {
        match (v as usize).checked_sub(self.input.len()) {
            None => input_z.get(v as usize).copied().unwrap_or(f64::NAN),
            Some(k) => self.added.get(k).map_or(f64::NAN, |s| s.z),
        }
    }
}

impl Verts for WithAdded<'_> {
    #[inline(always)]
    fn at(&self, v: u32) -> [f64; 2] {
        let v = v as usize;
        match self.input.get(v) {
            Some(p) => *p,
            None => self.added[v - self.input.len()].point,
        }
    }
}
