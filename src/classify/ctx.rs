//! What the classification of clean topology (rings, nesting, the islet search) shares.

use crate::input::Input;
use crate::topo::bits::Bits;
use crate::topo::mesh::Mesh;

/// What phases 4 to 7 share.
pub(crate) struct Ctx<'a, 'w> {
    pub(crate) points: &'a [[f64; 2]],
    pub(crate) input: &'a Input<'a>,
    pub(crate) vinfo: &'a [u32],
    pub(crate) mesh: &'a mut Mesh<'w>,
    pub(crate) marks: &'a mut Bits<'w>,
    /// The ring table (see [`ring_of`](crate::classify::rings::ring_of)).
    pub(crate) table: &'a [[u32; 2]],
    /// Threads the passes that can use them may run on: as many as the Delaunay phase ran
    /// on (1 by default, on the firmware path and below two strips; feature `parallel`).
    pub(crate) workers: usize,
}

impl<'a, 'w> Ctx<'a, 'w> {
    /// The classification's view of `input`'s triangulation, with the ring table `table`
    /// (empty for hole seeds).
    pub(crate) fn new(
        input: &'a Input<'a>,
        mesh: &'a mut Mesh<'w>,
        vinfo: &'a [u32],
        marks: &'a mut Bits<'w>,
        table: &'a [[u32; 2]],
    ) -> Self {
        Ctx {
            points: input.points,
            input,
            vinfo,
            mesh,
            marks,
            table,
            workers: 1,
        }
    }
}
