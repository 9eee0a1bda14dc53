//! Vertex coordinates by id: the input points, then the points added where constraints
//! cross (ids `n, n + 1, ...`). Phases that run before any point is added read the input
//! slice directly; the others take any [`Verts`], so a run without added points costs
//! nothing more. Refinement, which adds many, reads a copy of them all in one array
//! ([`Packed`]). Under feature `compact` every stage generic over [`Verts`] is passed a
//! [`WithAdded`] instead (`input_verts!`, refinement's `stage_verts!`): the same
//! coordinates, and that code compiled once.

use crate::output::Steiner;

/// Coordinates of vertex `v`.
pub(crate) trait Verts {
    fn at(&self, v: u32) -> [f64; 2];
}

impl Verts for [[f64; 2]] {
    #[cfg_attr(not(feature = "compact"), inline(always))]
    #[cfg_attr(feature = "compact", inline(never))]
    fn at(&self, v: u32) -> [f64; 2] {
        self[v as usize]
    }
}

/// The input points `$points` (`&[[f64; 2]]`) as an argument of the stages that are
/// generic over [`Verts`]: the slice itself, or under feature `compact` a [`WithAdded`]
/// without added points, so that those stages are compiled for one vertex type instead of
/// one per kind of caller (the same coordinates; a test more per lookup).
#[cfg(not(feature = "compact"))]
macro_rules! input_verts {
    ($points:expr) => {
        $points
    };
}
#[cfg(feature = "compact")]
macro_rules! input_verts {
    ($points:expr) => {
        &$crate::geom::verts::WithAdded {
            input: $points,
            added: &[],
        }
    };
}
pub(crate) use input_verts;

/// The input points followed by the added points made so far.
#[derive(Clone, Copy)]
#[cfg_attr(not(feature = "resolve"), allow(dead_code))]
pub(crate) struct WithAdded<'a> {
    pub(crate) input: &'a [[f64; 2]],
    pub(crate) added: &'a [Steiner],
}

impl WithAdded<'_> {
    /// Height of vertex `v`: the input's `z` (NaN where there is none), or the added
    /// point's.
    #[cfg_attr(not(feature = "resolve"), allow(dead_code))]
    pub(crate) fn z(&self, input_z: &[f64], v: u32) -> f64 {
        match (v as usize).checked_sub(self.input.len()) {
            None => input_z.get(v as usize).copied().unwrap_or(f64::NAN),
            Some(k) => self.added.get(k).map_or(f64::NAN, |s| s.z),
        }
    }
}

impl Verts for WithAdded<'_> {
    #[cfg_attr(not(feature = "compact"), inline(always))]
    #[cfg_attr(feature = "compact", inline(never))]
    fn at(&self, v: u32) -> [f64; 2] {
        let v = v as usize;
        match self.input.get(v) {
            Some(p) => *p,
            None => self.added[v - self.input.len()].point,
        }
    }
}

/// Every vertex's coordinates in one array of workspace words, four per vertex (the bits
/// of `x`, then of `y`, low word first): the input points, then the added ones.
/// Refinement reads its vertices here by one index, where [`WithAdded`] first asks which
/// array holds a vertex, a branch that a refined mesh, mixing both kinds everywhere,
/// mispredicts often (australia_l refined: a sixth of the mispredicted branches in
/// callgrind's branch simulation; with this array the call takes 0.86 of the time).
#[derive(Clone, Copy)]
#[cfg_attr(not(feature = "refine"), allow(dead_code))]
pub(crate) struct Packed<'a>(pub(crate) &'a [[u32; 4]]);

/// The words of point `p` in a [`Packed`] array.
#[inline(always)]
#[cfg_attr(not(feature = "refine"), allow(dead_code))]
pub(crate) fn pack(p: [f64; 2]) -> [u32; 4] {
    let (x, y) = (p[0].to_bits(), p[1].to_bits());
    [x as u32, (x >> 32) as u32, y as u32, (y >> 32) as u32]
}

impl Verts for Packed<'_> {
    #[cfg_attr(not(feature = "compact"), inline(always))]
    #[cfg_attr(feature = "compact", inline(never))]
    fn at(&self, v: u32) -> [f64; 2] {
        let w = self.0[v as usize];
        let x = u64::from(w[0]) | u64::from(w[1]) << 32;
        let y = u64::from(w[2]) | u64::from(w[3]) << 32;
        [f64::from_bits(x), f64::from_bits(y)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packed_points_read_back_bit_for_bit() {
        let ps = [
            [0.0, -0.0],
            [1.5, -2.25e-300],
            [f64::MAX, f64::MIN_POSITIVE],
            [123_456.789, -9.87e250],
        ];
        let words = ps.map(pack);
        let packed = Packed(&words);
        for (v, p) in ps.iter().enumerate() {
            let q = packed.at(v as u32);
            assert_eq!(q.map(f64::to_bits), p.map(f64::to_bits), "point {v}");
        }
    }
}
