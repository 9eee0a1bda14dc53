//! A bit set over a word arena of the workspace: the vertex and triangle marks of the
//! later phases, and the islet search's spill set.

/// A bit set over the marks arena.
pub(crate) struct Bits<'w>(pub(crate) &'w mut [u32]);
impl Bits<'_> {
    #[inline(always)]
    pub(crate) fn get(&self, i: u32) -> bool {
        self.0[(i >> 5) as usize] & (1 << (i & 31)) != 0
    }
    #[inline(always)]
    pub(crate) fn set(&mut self, i: u32) {
        self.0[(i >> 5) as usize] |= 1 << (i & 31);
    }
    #[inline(always)]
    pub(crate) fn clear(&mut self, i: u32) {
        self.0[(i >> 5) as usize] &= !(1 << (i & 31));
    }
    pub(crate) fn clear_all(&mut self) {
        self.0.iter_mut().for_each(|w| *w = 0);
    }
    /// Moves set bits to `stack` (clearing them) until it is full, scanning words from
    /// `cursor` and wrapping around once; leaves `cursor` at the word it stopped in and
    /// returns how many bits it moved.
    pub(crate) fn take_into<const N: usize>(
        &mut self,
        cursor: &mut usize,
        stack: &mut heapless::Vec<u32, N>,
    ) -> usize {
        let words = self.0.len();
        let mut moved = 0;
        for _ in 0..=words {
            let i = *cursor % words.max(1);
            let Some(w) = self.0.get_mut(i) else {
                return moved;
            };
            while *w != 0 {
                let bit = w.trailing_zeros();
                if stack.push((i as u32) << 5 | bit).is_err() {
                    return moved;
                }
                *w &= *w - 1;
                moved += 1;
            }
            *cursor = i + 1;
        }
        moved
    }
}
