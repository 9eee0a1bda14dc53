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
    /// Sets bit `i`; true when it was clear (one read and one write of its word).
    #[inline(always)]
    pub(crate) fn insert(&mut self, i: u32) -> bool {
        let w = &mut self.0[(i >> 5) as usize];
        let bit = 1 << (i & 31);
        let was_clear = *w & bit == 0;
        *w |= bit;
        was_clear
    }
    #[inline(always)]
    pub(crate) fn clear(&mut self, i: u32) {
        self.0[(i >> 5) as usize] &= !(1 << (i & 31));
    }
    /// The indices below `len` whose bit is `value`, in increasing order, found a word at
    /// a time (a word with none costs one test).
    #[cfg_attr(not(feature = "resolve"), allow(dead_code))]
    pub(crate) fn indices(&self, value: bool, len: u32) -> Indices<'_> {
        Indices::new(self.0, value, 0, len)
    }
    pub(crate) fn clear_all(&mut self) {
        self.0.iter_mut().for_each(|w| *w = 0);
    }
    /// Moves set bits to `push` (clearing them) until it returns false (the stack is
    /// full), scanning words from `cursor` and wrapping around once; leaves `cursor` at the
    /// word it stopped in and returns how many bits it moved.
    pub(crate) fn take_into(
        &mut self,
        cursor: &mut usize,
        mut push: impl FnMut(u32) -> bool,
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
                if !push((i as u32) << 5 | bit) {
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

/// The iterator of [`Bits::indices`].
#[cfg_attr(not(feature = "resolve"), allow(dead_code))]
pub(crate) struct Indices<'a> {
    words: core::slice::Iter<'a, u32>,
    /// `u32::MAX` to find clear bits, 0 to find set ones.
    flip: u32,
    /// The bits of the current word still to report (flipped).
    word: u32,
    /// The index of the current word's bit 0.
    base: u32,
    len: u32,
}

#[cfg_attr(not(feature = "resolve"), allow(dead_code))]
impl<'a> Indices<'a> {
    /// The indices from `32 * first` and below `len` whose bit in `words` is `value`.
    pub(crate) fn new(words: &'a [u32], value: bool, first: usize, len: u32) -> Self {
        Indices {
            words: words.get(first..).unwrap_or_default().iter(),
            flip: if value { 0 } else { u32::MAX },
            word: 0,
            base: ((first as u32) << 5).wrapping_sub(32),
            len,
        }
    }
}

/// The runs of consecutive indices from `32 * first` and below `len` whose bit in
/// `words` is clear, as `(start, end)`, increasing and maximal: a marks pass copies
/// whole runs (most words of land are all clear) rather than going index by index.
pub(crate) fn clear_runs(words: &[u32], first: usize, len: u32) -> ClearRuns<'_> {
    ClearRuns {
        words: words.get(first..).unwrap_or_default().iter().enumerate(),
        first,
        mask: 0,
        base: 0,
        len,
        pending: None,
    }
}

/// The iterator of [`clear_runs`].
pub(crate) struct ClearRuns<'a> {
    words: core::iter::Enumerate<core::slice::Iter<'a, u32>>,
    first: usize,
    /// The current word's clear bits not reported yet, as set bits.
    mask: u32,
    /// The index of the current word's bit 0.
    base: u32,
    len: u32,
    /// The run found last, reported once the next one does not extend it.
    pending: Option<(u32, u32)>,
}

impl Iterator for ClearRuns<'_> {
    type Item = (u32, u32);

    fn next(&mut self) -> Option<(u32, u32)> {
        loop {
            if self.mask == 0 {
                let Some((i, &w)) = self.words.next() else {
                    return self.pending.take();
                };
                self.base = ((self.first + i) as u32) << 5;
                if self.base >= self.len {
                    self.words = [].iter().enumerate();
                    return self.pending.take();
                }
                let left = self.len - self.base;
                self.mask = if left < 32 {
                    !w & ((1 << left) - 1)
                } else {
                    !w
                };
                if self.mask == 0 {
                    if let Some(p) = self.pending.take() {
                        return Some(p);
                    }
                    continue;
                }
            }
            let from = self.mask.trailing_zeros();
            let ones = (self.mask >> from).trailing_ones();
            self.mask = if from + ones >= 32 {
                0
            } else {
                self.mask & !(((1 << ones) - 1) << from)
            };
            let (start, end) = (self.base + from, self.base + from + ones);
            match self.pending {
                Some((s, e)) if e == start => self.pending = Some((s, end)),
                Some(p) => {
                    self.pending = Some((start, end));
                    return Some(p);
                }
                None => self.pending = Some((start, end)),
            }
        }
    }
}

/// How many of the indices from `32 * first` and below `len` have their bit in `words`
/// clear: a popcount a word.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
pub(crate) fn count_clear(words: &[u32], first: usize, len: u32) -> usize {
    let last = (len as usize).div_ceil(32);
    let end = last.min(words.len());
    let mut count: usize = words
        .get(first..end)
        .unwrap_or_default()
        .iter()
        .map(|w| w.count_zeros() as usize)
        .sum();
    // The bits of the last word at and past `len` are not indices.
    if end == last && end > first && !len.is_multiple_of(32) {
        let tail = words[end - 1] | (u32::MAX << (len % 32));
        count -= words[end - 1].count_zeros() as usize - tail.count_zeros() as usize;
    }
    count
}

impl Iterator for Indices<'_> {
    type Item = u32;

    #[inline(always)]
    fn next(&mut self) -> Option<u32> {
        while self.word == 0 {
            self.base = self.base.wrapping_add(32);
            if self.base >= self.len {
                return None;
            }
            self.word = self.words.next()? ^ self.flip;
        }
        let i = self.base + self.word.trailing_zeros();
        self.word &= self.word - 1;
        (i < self.len).then_some(i)
    }
}

#[cfg(test)]
mod tests {
    use super::Bits;

    #[test]
    fn indices_and_counts_from_a_word_on() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut words = [0u32; 6];
        for round in 0..100 {
            for (i, w) in words.iter_mut().enumerate() {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                *w = match (round % 4, (seed >> 40) % 3) {
                    (0, _) => u32::MAX,
                    // Runs across whole words of land, and ending at a word's edges.
                    (1, 0) | (2, _) if i % 2 == 0 => 0,
                    (1, 1) => 1 << 31,
                    (1, _) => 1,
                    _ => seed as u32,
                };
            }
            let bits = Bits(&mut words);
            for first in 0..7 {
                for len in [0u32, 5, 32, 63, 64, 65, 150, 191, 192, 500] {
                    let want: std::vec::Vec<u32> = ((32 * first as u32)..len.min(192))
                        .filter(|&i| !bits.get(i))
                        .collect();
                    let got: std::vec::Vec<u32> =
                        super::Indices::new(bits.0, false, first, len).collect();
                    assert_eq!(got, want, "first {first} len {len}");
                    let runs: std::vec::Vec<(u32, u32)> =
                        super::clear_runs(bits.0, first, len).collect();
                    let flat: std::vec::Vec<u32> = runs.iter().flat_map(|&(s, e)| s..e).collect();
                    assert_eq!(flat, want, "runs: first {first} len {len}");
                    // Maximal: no run is empty or touches the next.
                    assert!(runs.iter().all(|&(s, e)| s < e));
                    assert!(runs.windows(2).all(|w| w[0].1 < w[1].0));
                    assert_eq!(super::count_clear(bits.0, first, len), want.len());
                }
            }
        }
    }

    #[test]
    fn indices_are_the_bits_with_the_value_below_the_length() {
        let mut words = [0u32; 5];
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        for round in 0..200 {
            for w in words.iter_mut() {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                *w = match round % 4 {
                    0 => 0,
                    1 => u32::MAX,
                    _ => (seed >> 32) as u32 & (seed >> 16) as u32,
                };
            }
            words[round % 5] = (seed >> 40) as u32;
            let bits = Bits(&mut words);
            for len in [0, 1, 31, 32, 33, 64, 100, 159, 160, 161, 1000] {
                for value in [false, true] {
                    let got = bits.indices(value, len);
                    let want = (0..len.min(160)).filter(|&i| bits.get(i) == value);
                    assert!(got.eq(want), "round {round} len {len} value {value}");
                }
            }
        }
    }
}
