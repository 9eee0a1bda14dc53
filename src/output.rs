//! Phase 7: the output. Kept triangles go counter-clockwise, by input index, into the
//! caller's arrays with their region id and depth, or packed over the front of the
//! workspace (delete mode without regions).

use crate::bits::Bits;
use crate::mesh::Mesh;
use crate::search::{Face, LAND};
use crate::{Error, Output};

/// Where the kept triangles go.
pub(crate) enum Sink<'o> {
    /// The caller's arrays.
    Arrays(Output<'o>),
    /// Packed at the front of the workspace, over the half-edge arena (which starts it),
    /// by the last pass of delete mode: triangle `i` in words `3i .. 3i + 3`. Only for
    /// delete mode without regions or depths, where the kept triangles are written in
    /// arena order, so triangle `t` is read before its words are overwritten (see
    /// [`Mesh::pack`]).
    Packed(&'o mut [crate::Steiner]),
    /// Nothing written: the classification only marks the kept triangles (the domain
    /// that refinement works in).
    Domain,
}

impl<'o> Sink<'o> {
    /// Takes the array for added points out of the sink (empty when there is none).
    pub(crate) fn take_added(&mut self) -> &'o mut [crate::Steiner] {
        match self {
            Sink::Arrays(o) => o.steiner.take().unwrap_or(&mut []),
            Sink::Packed(s) => core::mem::take(s),
            Sink::Domain => &mut [],
        }
    }

    pub(crate) fn arrays(&mut self) -> Result<&mut Output<'o>, Error> {
        match self {
            Sink::Arrays(o) => Ok(o),
            Sink::Packed(_) | Sink::Domain => Err(Error::CapacityExceeded {
                what: "packed output in keep mode (internal)",
            }),
        }
    }

    pub(crate) fn wants_faces(&self) -> bool {
        matches!(self, Sink::Arrays(o) if o.depths.is_some() || o.regions.is_some())
    }
}

/// The last pass: every triangle no flood has marked, as land, in arena order from
/// output number `written`. Returns the new count.
pub(crate) fn write_land(
    mesh: &mut Mesh,
    marks: &Bits,
    out: &mut Sink,
    mut written: usize,
) -> usize {
    match out {
        Sink::Arrays(o) => {
            for t in 0..mesh.triangles {
                if !marks.get(t) {
                    emit(mesh, o, written, t, LAND);
                    written += 1;
                }
            }
        }
        Sink::Domain => {}
        Sink::Packed(_) => {
            debug_assert_eq!(written, 0);
            for t in 0..mesh.triangles {
                if !marks.get(t) {
                    mesh.pack(written, t);
                    written += 1;
                }
            }
        }
    }
    written
}

/// Writes triangle `t` as output number `i`.
pub(crate) fn emit(mesh: &Mesh, out: &mut Output, i: usize, t: u32, face: Face) {
    let b = 3 * t;
    out.triangles[i] = [mesh.org(b), mesh.org(b + 1), mesh.org(b + 2)];
    if let Some(r) = out.regions.as_deref_mut() {
        r[i] = face.region;
    }
    if let Some(d) = out.depths.as_deref_mut() {
        d[i] = face.depth.max(0) as u32;
    }
}

pub(crate) fn check_room(out: &Sink, needed: usize) -> Result<(), Error> {
    // Packed: the arena holds 12 words per point, the output at most 6.
    let Sink::Arrays(out) = out else {
        return Ok(());
    };
    let got = room(out);
    if needed > got {
        return Err(Error::OutputTooSmall { needed, got });
    }
    Ok(())
}

/// Triangles the output arrays hold (the shortest of them).
pub(crate) fn room(o: &Output) -> usize {
    let mut got = o.triangles.len();
    if let Some(r) = o.regions.as_deref() {
        got = got.min(r.len());
    }
    if let Some(d) = o.depths.as_deref() {
        got = got.min(d.len());
    }
    got
}
