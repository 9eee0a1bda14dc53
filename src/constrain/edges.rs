//! The edge table of a run that resolves topology: one entry per constraint edge, keyed by
//! its two vertices, holding what the half-edge arena has no room for. Open addressing
//! with linear probing in a fixed arena of the workspace (`storage::edge_slots`); nothing
//! is ever removed: a constraint edge split at an added point stays as a *route* to it.
//!
//! Entry words (`EDGE_WORDS = 9`), for the edge `u -> v` with `u < v`:
//!
//! | word | holds |
//! | --- | --- |
//! | 0 | `u`, or [`EMPTY`] |
//! | 1 | `v`, with [`ROUTED`] and [`KNOWN`] on top |
//! | 2 | routed: the added point the edge was split at |
//! | 3 | partner: for a piece of a split edge, the far end of the edge it was split from |
//! | 4 | winding deltas: `W(left) - W(right)` of `u -> v`, normalised (low 16 bits) and as given (high), two `i16` |
//! | 5 | the smallest ring with a piece here whose inside (normalised) is on the left of `u -> v`, or [`NONE`] |
//! | 6 | the first input segment laid here (`Steiner::segments`), or [`NONE`] |
//! | 7 | once [`KNOWN`]: the winding numbers on the left of `u -> v`, packed as word 4 |
//! | 8 | as word 5, for the right of `u -> v` |
// Without feature `resolve` only the sizing reads this file (`EDGE_WORDS`).
#![cfg_attr(not(feature = "resolve"), allow(dead_code))]

/// Words per edge table entry.
pub(crate) const EDGE_WORDS: usize = 9;

/// An empty slot.
pub(crate) const EMPTY: u32 = u32::MAX;
/// No ring, segment or vertex.
pub(crate) const NONE: u32 = u32::MAX;
/// The edge was split at the point in word 2; it is no longer in the mesh.
const ROUTED: u32 = 1 << 31;
/// Word 7 holds the winding numbers on the edge's left.
const KNOWN: u32 = 1 << 30;
const VERTEX: u32 = (1 << 30) - 1;

/// Two winding numbers (normalised, as given), as entries store them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Wind {
    pub(crate) norm: i32,
    pub(crate) given: i32,
}

impl Wind {
    pub(crate) const ZERO: Wind = Wind { norm: 0, given: 0 };

    pub(crate) fn pack(self) -> Option<u32> {
        let n = i16::try_from(self.norm).ok()?;
        let g = i16::try_from(self.given).ok()?;
        Some(u32::from(n as u16) | (u32::from(g as u16) << 16))
    }

    pub(crate) fn unpack(w: u32) -> Wind {
        Wind {
            norm: i32::from(w as u16 as i16),
            given: i32::from((w >> 16) as u16 as i16),
        }
    }

    pub(crate) fn plus(self, o: Wind) -> Wind {
        Wind {
            norm: self.norm + o.norm,
            given: self.given + o.given,
        }
    }

    pub(crate) fn minus(self, o: Wind) -> Wind {
        Wind {
            norm: self.norm - o.norm,
            given: self.given - o.given,
        }
    }

    pub(crate) fn neg(self) -> Wind {
        Wind::ZERO.minus(self)
    }
}

/// What a constraint piece lays on its edge, for the direction it runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Tag {
    /// `W(left) - W(right)` of the piece's direction.
    pub(crate) wind: Wind,
    /// The smallest ring with its inside on the left of the piece's direction, and on its
    /// right ([`NONE`]: none; both for a breakline).
    pub(crate) rings: [u32; 2],
    /// Its input segment.
    pub(crate) segment: u32,
}

/// Why an entry could not be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Full {
    /// No free slot within the load limit.
    Table,
    /// A winding delta left the `i16` range.
    Winding,
}

/// The table over its arena.
pub(crate) struct Edges<'w> {
    words: &'w mut [u32],
    slots: usize,
    used: usize,
}

fn key(a: u32, b: u32) -> (u32, u32) {
    if a < b {
        (a, b)
    } else {
        (b, a)
    }
}

impl<'w> Edges<'w> {
    /// An empty table over `words` (a multiple of `EDGE_WORDS`).
    pub(crate) fn new(words: &'w mut [u32]) -> Self {
        let slots = words.len() / EDGE_WORDS;
        for s in 0..slots {
            words[s * EDGE_WORDS] = EMPTY;
        }
        Edges {
            words,
            slots,
            used: 0,
        }
    }

    fn home(&self, u: u32, v: u32) -> usize {
        let h = (u64::from(u).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ u64::from(v).wrapping_mul(0xC2B2_AE3D_27D4_EB4F))
            >> 32;
        ((h * self.slots as u64) >> 32) as usize
    }

    #[inline]
    fn w(&self, slot: usize, i: usize) -> u32 {
        self.words[slot * EDGE_WORDS + i]
    }

    #[inline]
    fn set(&mut self, slot: usize, i: usize, x: u32) {
        self.words[slot * EDGE_WORDS + i] = x;
    }

    /// The slot of edge `{a, b}`, if it has one.
    pub(crate) fn find(&self, a: u32, b: u32) -> Option<usize> {
        if self.slots == 0 {
            return None;
        }
        let (u, v) = key(a, b);
        let mut s = self.home(u, v);
        loop {
            let x = self.w(s, 0);
            if x == EMPTY {
                return None;
            }
            if x == u && self.w(s, 1) & VERTEX == v {
                return Some(s);
            }
            s = if s + 1 == self.slots { 0 } else { s + 1 };
        }
    }

    /// The slot of edge `{a, b}`, made empty (no piece, no route) if it had none.
    pub(crate) fn entry(&mut self, a: u32, b: u32) -> Result<usize, Full> {
        if let Some(s) = self.find(a, b) {
            return Ok(s);
        }
        // Keep a fifth of the slots free, so that probes stay short and end.
        if 5 * (self.used + 1) > 4 * self.slots {
            return Err(Full::Table);
        }
        let (u, v) = key(a, b);
        let mut s = self.home(u, v);
        while self.w(s, 0) != EMPTY {
            s = if s + 1 == self.slots { 0 } else { s + 1 };
        }
        self.used += 1;
        let words = [u, v, NONE, NONE, 0, NONE, NONE, 0, NONE];
        self.words[s * EDGE_WORDS..(s + 1) * EDGE_WORDS].copy_from_slice(&words);
        Ok(s)
    }

    /// Slots (for scans).
    pub(crate) fn slots(&self) -> usize {
        self.slots
    }

    /// The edge's vertices `(u, v)`, `u < v`, or `None` for an empty slot.
    pub(crate) fn ends(&self, s: usize) -> Option<(u32, u32)> {
        let u = self.w(s, 0);
        (u != EMPTY).then(|| (u, self.w(s, 1) & VERTEX))
    }

    /// The added point the edge was split at.
    pub(crate) fn route(&self, s: usize) -> Option<u32> {
        (self.w(s, 1) & ROUTED != 0).then(|| self.w(s, 2))
    }

    pub(crate) fn set_route(&mut self, s: usize, p: u32) {
        let v = self.w(s, 1);
        self.set(s, 1, v | ROUTED);
        self.set(s, 2, p);
    }

    /// For a piece of a split edge, the far end of the edge it came from.
    pub(crate) fn partner(&self, s: usize) -> Option<u32> {
        let p = self.w(s, 3);
        (p != NONE).then_some(p)
    }

    pub(crate) fn set_partner(&mut self, s: usize, p: u32) {
        self.set(s, 3, p);
    }

    /// Does a piece lie on this edge?
    pub(crate) fn has_piece(&self, s: usize) -> bool {
        self.w(s, 6) != NONE
    }

    /// Lays a piece running `from -> to` (the edge's two ends) with `tag`.
    pub(crate) fn lay(&mut self, s: usize, from: u32, tag: Tag) -> Result<(), Full> {
        let wind = if from == self.w(s, 0) {
            tag.wind
        } else {
            tag.wind.neg()
        };
        let sum = Wind::unpack(self.w(s, 4)).plus(wind);
        self.set(s, 4, sum.pack().ok_or(Full::Winding)?);
        let forward = from == self.w(s, 0);
        let [l, r] = if forward {
            tag.rings
        } else {
            [tag.rings[1], tag.rings[0]]
        };
        for (word, ring) in [(5, l), (8, r)] {
            if ring < self.w(s, word) {
                self.set(s, word, ring);
            }
        }
        if self.w(s, 6) == NONE {
            self.set(s, 6, tag.segment);
        }
        Ok(())
    }

    /// Everything laid on the edge, as a tag for the direction `from -> to`.
    pub(crate) fn tag(&self, s: usize, from: u32) -> Tag {
        let wind = Wind::unpack(self.w(s, 4));
        let (l, r) = (self.w(s, 5), self.w(s, 8));
        let forward = from == self.w(s, 0);
        Tag {
            wind: if forward { wind } else { wind.neg() },
            rings: if forward { [l, r] } else { [r, l] },
            segment: self.w(s, 6),
        }
    }

    /// The sum of the windings laid, for the direction `from -> to`.
    pub(crate) fn wind(&self, s: usize, from: u32) -> Wind {
        self.tag(s, from).wind
    }

    /// The winding numbers on the left of `from -> to`, once known.
    pub(crate) fn left(&self, s: usize, from: u32) -> Option<Wind> {
        if self.w(s, 1) & KNOWN == 0 {
            return None;
        }
        let l = Wind::unpack(self.w(s, 7));
        Some(if from == self.w(s, 0) {
            l
        } else {
            // The left of v -> u is the right of u -> v: W(left) minus the delta.
            l.minus(Wind::unpack(self.w(s, 4)))
        })
    }

    /// Records the winding numbers `w` on the left of `from -> to`.
    pub(crate) fn set_left(&mut self, s: usize, from: u32, w: Wind) -> Result<(), Full> {
        let l = if from == self.w(s, 0) {
            w
        } else {
            w.plus(Wind::unpack(self.w(s, 4)))
        };
        self.set(s, 7, l.pack().ok_or(Full::Winding)?);
        let v = self.w(s, 1);
        self.set(s, 1, v | KNOWN);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_sum_by_direction_and_routes_stay() {
        let mut words = [0u32; 8 * EDGE_WORDS];
        let mut t = Edges::new(&mut words);
        let s = t.entry(7, 3).unwrap();
        assert_eq!(t.find(3, 7), Some(s));
        let up = Tag {
            wind: Wind { norm: 1, given: 1 },
            rings: [4, NONE],
            segment: 9,
        };
        t.lay(s, 3, up).unwrap();
        t.lay(
            s,
            7,
            Tag {
                rings: [2, NONE],
                ..up
            },
        )
        .unwrap();
        // Opposite directions cancel; each side's ring and the first segment stay.
        assert_eq!(t.tag(s, 3).wind, Wind::ZERO);
        // Ring 2 ran 7 -> 3 with its inside on its left: the right of 3 -> 7.
        assert_eq!(t.tag(s, 3).rings, [4, 2]);
        assert_eq!(t.tag(s, 3).segment, 9);
        t.lay(s, 3, up).unwrap();
        assert_eq!(
            t.wind(s, 7),
            Wind {
                norm: -1,
                given: -1
            }
        );
        t.set_left(s, 7, Wind { norm: 2, given: 0 }).unwrap();
        assert_eq!(t.left(s, 3), Some(Wind { norm: 3, given: 1 }));
        assert_eq!(t.left(s, 7), Some(Wind { norm: 2, given: 0 }));
        t.set_route(s, 11);
        assert_eq!(t.route(s), Some(11));
        assert_eq!(t.ends(s), Some((3, 7)));
        // A fifth of the slots stays free.
        for k in 0..5 {
            t.entry(100 + k, 200).unwrap();
        }
        assert_eq!(t.entry(300, 301), Err(Full::Table));
        assert_eq!(t.used, 6);
    }
}
