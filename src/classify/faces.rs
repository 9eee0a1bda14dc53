//! The classification kept across refinement: per triangle slot the face it belongs to,
//! and per face what the winding rule made of it (region, depth, kept or removed, islet
//! or land). The domain pass records it ([`winding`](crate::classify::winding) with
//! [`Sink::Domain`](crate::classify::emit::Sink)); refinement hands every new triangle the face
//! of the triangle it replaced, so that region ids and depths stay exactly those of the
//! unrefined mesh (a second classification could choose another ring where docs/topology.md's
//! region rule is only a best effort); the output is then written from it.
// Without feature `refine` only the sizing reads this file (`words_for`).
#![cfg_attr(not(feature = "refine"), allow(dead_code))]

use crate::classify::emit::Face;
use crate::classify::emit::{emit, room, Found, Sink};
use crate::error::Error;
use crate::output::Output;
use crate::topo::bits::Bits;
use crate::topo::mesh::Mesh;

/// A triangle slot in no face yet (ghosts).
pub(crate) const NO_FACE: u32 = u32::MAX;
const KEPT: u32 = 1 << 31;
const ISLET: u32 = 1 << 30;
const DEPTH: u32 = ISLET - 1;

/// Words for `slots` triangle slots: a face per slot, and per face (at most one per slot)
/// its region and its depth with two flags.
pub(crate) const fn words_for(slots: usize) -> usize {
    3 * slots
}

/// The faces (see the module docs).
pub(crate) struct Faces<'w> {
    of: &'w mut [u32],
    /// Slots below this have their face word written (`NO_FACE` or a face): the words
    /// are written from the first slot up as the slots are used, so that a refinement
    /// that adds fewer points than its room touches no more pages than it needs.
    ready: usize,
    table: &'w mut [u32],
    count: u32,
}

impl<'w> Faces<'w> {
    /// No face yet, over [`words_for`] words.
    pub(crate) fn new(words: &'w mut [u32]) -> Self {
        let slots = words.len() / 3;
        let (of, rest) = words.split_at_mut(slots);
        Faces {
            of,
            ready: 0,
            table: &mut rest[..2 * slots],
            count: 0,
        }
    }

    /// A new face; its triangles follow with [`Faces::put`], what it is with
    /// [`Faces::record`].
    pub(crate) fn open(&mut self) -> u32 {
        self.count += 1;
        self.count - 1
    }

    /// Triangle slot `t` belongs to face `f`.
    pub(crate) fn put(&mut self, t: u32, f: u32) {
        let t = t as usize;
        if t >= self.of.len() {
            return;
        }
        if t >= self.ready {
            self.of[self.ready..t].fill(NO_FACE);
            self.ready = t + 1;
        }
        self.of[t] = f;
    }

    /// The face of slot `t`.
    pub(crate) fn of(&self, t: u32) -> u32 {
        let t = t as usize;
        if t < self.ready {
            self.of[t]
        } else {
            NO_FACE
        }
    }

    /// What face `f` is.
    pub(crate) fn record(&mut self, f: u32, face: Face, kept: bool, islet: bool) {
        let i = 2 * f as usize;
        if i + 1 < self.table.len() {
            self.table[i] = face.region;
            let depth = (face.depth.max(0) as u32).min(DEPTH);
            self.table[i + 1] = depth | if kept { KEPT } else { 0 } | if islet { ISLET } else { 0 };
        }
    }

    /// Is face `f` kept in the output?
    pub(crate) fn is_kept(&self, f: u32) -> bool {
        self.entry(f).is_some_and(|e| e.1)
    }

    fn entry(&self, f: u32) -> Option<(Face, bool, bool)> {
        let i = 2 * f as usize;
        let w = *self.table.get(i + 1)?;
        let face = Face {
            region: self.table[i],
            depth: i64::from(w & DEPTH),
        };
        Some((face, w & KEPT != 0, w & ISLET != 0))
    }

    /// Writes every kept triangle of `kept` with its face's region and depth, in arena
    /// order; returns what it found.
    pub(crate) fn write(
        &self,
        mesh: &mut Mesh,
        kept: &Bits,
        out: &mut Sink,
    ) -> Result<Found, Error> {
        let (mut removed, mut islets, mut written) = (0, 0, 0);
        let mut arrays: Option<&mut Output> = match out {
            Sink::Arrays(o) => Some(o),
            _ => None,
        };
        let room = arrays.as_ref().map_or(usize::MAX, |o| room(o));
        for t in 0..mesh.triangles {
            let Some((face, _, islet)) = self.entry(self.of(t)) else {
                continue;
            };
            if mesh.is_ghost(t) {
                continue;
            }
            islets += usize::from(islet);
            if !kept.get(t) {
                removed += 1;
                continue;
            }
            match arrays.as_deref_mut() {
                Some(o) if written < room => emit(mesh, o, written, t, face),
                Some(_) => {}
                None => mesh.pack(written, t),
            }
            written += 1;
        }
        if written > room {
            return Err(Error::OutputTooSmall {
                needed: written,
                got: room,
            });
        }
        Ok(Found {
            removed,
            islets,
            written,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whatever the words held, a slot has no face until it is given one, and slots
    /// skipped on the way up have none either.
    #[test]
    fn a_slot_has_no_face_until_put_whatever_the_memory_held() {
        let mut words = [7u32; words_for(16)];
        let mut faces = Faces::new(&mut words);
        assert_eq!(faces.of(3), NO_FACE);
        faces.put(5, 2);
        assert_eq!(
            (faces.of(5), faces.of(4), faces.of(0)),
            (2, NO_FACE, NO_FACE)
        );
        faces.put(1, 9);
        faces.put(5, 3);
        assert_eq!((faces.of(1), faces.of(5), faces.of(6)), (9, 3, NO_FACE));
        faces.put(99, 1); // beyond the slots: ignored
        assert_eq!(faces.of(99), NO_FACE);
    }
}
