//! Refinement's bad-triangle queue, in the workspace: one bit set over the triangle
//! slots per priority bucket, and a word per slot naming the bucket it is in.
//! [`Queue::pop`] takes a slot from the lowest non-empty bucket, in slot order from where
//! that bucket's last pop stopped, wrapping around (a sweep: on the GSHHG coastlines it
//! needs a fifth fewer points than first-in first-out order within a bucket). The order
//! depends only on which slots are in which bucket, never on a capacity: there is none
//! to overflow.
//!
//! Only the summaries are cleared up front. A word of a bit set whose summary bit is
//! clear holds nothing, whatever its memory says (its first bit overwrites it), and the
//! bucket words are written from the first slot up as the slots are used: the arenas are
//! sized for every point the room allows, and a refinement that needs few of them
//! touches few pages.

/// Priority buckets.
pub(crate) const BUCKETS: usize = 64;

/// Words for `slots` triangle slots: per slot its bucket; per bucket a bit per slot, and
/// a summary bit per word of those (set when the word is not zero), so that a sweep skips
/// empty stretches 1024 slots at a time.
pub(crate) const fn words_for(slots: usize) -> usize {
    let per = slots.div_ceil(32);
    slots + BUCKETS * (per + per.div_ceil(32))
}

const OUT: u32 = u32::MAX;

/// The queue (see the module docs).
pub(crate) struct Queue<'w> {
    bucket: &'w mut [u32],
    /// Slots below this have a bucket word written (`OUT` or their bucket).
    ready: usize,
    bits: &'w mut [u32],
    summary: &'w mut [u32],
    per: usize,
    per_summary: usize,
    counts: [u32; BUCKETS],
    cursors: [u32; BUCKETS],
}

impl<'w> Queue<'w> {
    /// An empty queue over `words` ([`words_for`] a number of slots).
    pub(crate) fn new(words: &'w mut [u32]) -> Self {
        // slots + BUCKETS * ceil(slots / 32) = words
        let mut slots = words.len() * 32 / (32 + BUCKETS + 1);
        while words_for(slots + 1) <= words.len() {
            slots += 1;
        }
        while words_for(slots) > words.len() {
            slots -= 1;
        }
        let per = slots.div_ceil(32);
        let (bucket, rest) = words.split_at_mut(slots);
        let (bits, rest) = rest.split_at_mut(BUCKETS * per);
        let (summary, _) = rest.split_at_mut(BUCKETS * per.div_ceil(32));
        summary.fill(0);
        Queue {
            bucket,
            ready: 0,
            bits,
            summary,
            per,
            per_summary: per.div_ceil(32),
            counts: [0; BUCKETS],
            cursors: [0; BUCKETS],
        }
    }

    /// Puts slot `t` in bucket `b` (`b < BUCKETS`), out of any other.
    pub(crate) fn put(&mut self, t: u32, b: usize) {
        self.remove(t);
        self.bucket[t as usize] = b as u32;
        set_bit(
            &mut self.bits[b * self.per..(b + 1) * self.per],
            &mut self.summary[b * self.per_summary..(b + 1) * self.per_summary],
            t,
        );
        self.counts[b] += 1;
    }

    /// Takes slot `t` out of the queue.
    pub(crate) fn remove(&mut self, t: u32) {
        let t_ = t as usize;
        if t_ >= self.ready {
            // Slots are written up to `t` on their first use.
            self.bucket[self.ready..=t_].fill(OUT);
            self.ready = t_ + 1;
            return;
        }
        let b = self.bucket[t_];
        if b != OUT {
            let (b, w) = (b as usize, (t >> 5) as usize);
            let word = &mut self.bits[b * self.per + w];
            *word &= !(1 << (t & 31));
            if *word == 0 {
                self.summary[b * self.per_summary + (w >> 5)] &= !(1 << (w & 31));
            }
            self.counts[b] -= 1;
            self.bucket[t as usize] = OUT;
        }
    }

    /// Takes the next slot (see the module docs).
    pub(crate) fn pop(&mut self) -> Option<u32> {
        let b = (0..BUCKETS).find(|&b| self.counts[b] > 0)?;
        let set = &self.bits[b * self.per..(b + 1) * self.per];
        let summary = &self.summary[b * self.per_summary..(b + 1) * self.per_summary];
        let t = next_set(set, summary, self.cursors[b]).or_else(|| next_set(set, summary, 0))?;
        self.cursors[b] = t + 1;
        self.remove(t);
        Some(t)
    }
}

/// Sets bit `h` of `set`, whose words hold nothing where their bit in `summary` is clear
/// (see the module docs).
fn set_bit(set: &mut [u32], summary: &mut [u32], h: u32) {
    let w = (h >> 5) as usize;
    let s = &mut summary[w >> 5];
    if *s & (1 << (w & 31)) == 0 {
        *s |= 1 << (w & 31);
        set[w] = 1 << (h & 31);
    } else {
        set[w] |= 1 << (h & 31);
    }
}

/// Is bit `h` of `set` set (see [`set_bit`])?
fn get_bit(set: &[u32], summary: &[u32], h: u32) -> bool {
    let w = (h >> 5) as usize;
    summary[w >> 5] & (1 << (w & 31)) != 0 && set[w] & (1 << (h & 31)) != 0
}

/// The first set bit of `set` from bit `from` on; `summary` has a bit per word of `set`,
/// set when the word is not zero (a word whose bit is clear holds nothing).
fn next_set(set: &[u32], summary: &[u32], from: u32) -> Option<u32> {
    let i = (from >> 5) as usize;
    let live = *summary.get(i >> 5)? & (1 << (i & 31)) != 0;
    let w = if live {
        *set.get(i)? & (u32::MAX << (from & 31))
    } else {
        0
    };
    if w != 0 {
        return Some((i as u32) << 5 | w.trailing_zeros());
    }
    // The next non-zero word after `i`, by the summary.
    let j = i + 1;
    let mut k = j >> 5;
    let mut s = *summary.get(k)? & u32::MAX.checked_shl((j & 31) as u32).unwrap_or(0);
    loop {
        if s != 0 {
            let word = k << 5 | s.trailing_zeros() as usize;
            return Some((word as u32) << 5 | set[word].trailing_zeros());
        }
        k += 1;
        s = *summary.get(k)?;
    }
}

/// Words for a [`Pending`] set over `slots` slots.
pub(crate) const fn pending_words(slots: usize) -> usize {
    let per = slots.div_ceil(32);
    per + per.div_ceil(32)
}

/// A set of slots taken in sweeps (refinement's encroached segments, by half-edge): one
/// bit per slot and a summary bit per word. [`Pending::pop`] takes the next slot at or
/// after where the last stopped, wrapping around: an order given by the calls alone, with
/// no capacity to overflow.
pub(crate) struct Pending<'w> {
    bits: &'w mut [u32],
    summary: &'w mut [u32],
    count: usize,
    cursor: u32,
}

impl<'w> Pending<'w> {
    /// An empty set over [`pending_words`] words.
    pub(crate) fn new(words: &'w mut [u32]) -> Self {
        let mut per = words.len() * 32 / 33;
        while per + per.div_ceil(32) > words.len() {
            per -= 1;
        }
        let (bits, rest) = words.split_at_mut(per);
        let (summary, _) = rest.split_at_mut(per.div_ceil(32));
        summary.fill(0);
        Pending {
            bits,
            summary,
            count: 0,
            cursor: 0,
        }
    }

    /// Adds slot `h`.
    pub(crate) fn put(&mut self, h: u32) {
        if (h >> 5) as usize >= self.bits.len() || get_bit(self.bits, self.summary, h) {
            return;
        }
        set_bit(self.bits, self.summary, h);
        self.count += 1;
    }

    /// Takes the next slot (see the type's docs).
    pub(crate) fn pop(&mut self) -> Option<u32> {
        if self.count == 0 {
            return None;
        }
        let h = next_set(self.bits, self.summary, self.cursor)
            .or_else(|| next_set(self.bits, self.summary, 0))?;
        self.cursor = h + 1;
        let w = (h >> 5) as usize;
        self.bits[w] &= !(1 << (h & 31));
        if self.bits[w] == 0 {
            self.summary[w >> 5] &= !(1 << (w & 31));
        }
        self.count -= 1;
        Some(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    #[test]
    fn pops_the_lowest_bucket_first_sweeping_slots_from_the_cursor() {
        let mut words = [0u32; words_for(64)];
        let mut q = Queue::new(&mut words);
        q.put(40, 3);
        q.put(5, 3);
        q.put(33, 1);
        q.put(7, 3);
        assert_eq!(q.pop(), Some(33));
        assert_eq!(q.pop(), Some(5));
        q.put(4, 3); // behind the cursor: after the wrap
        assert_eq!(q.pop(), Some(7));
        assert_eq!(q.pop(), Some(40));
        assert_eq!(q.pop(), Some(4));
        assert_eq!(q.pop(), None);
    }

    #[test]
    fn the_sweep_skips_empty_stretches_and_wraps() {
        let mut words = [0u32; words_for(5000)];
        let mut q = Queue::new(&mut words);
        for t in [4999, 3, 2048, 1025] {
            q.put(t, 7);
        }
        assert_eq!(q.pop(), Some(3));
        assert_eq!(q.pop(), Some(1025));
        q.put(1024, 7);
        q.put(2047, 7);
        assert_eq!(q.pop(), Some(2047));
        assert_eq!(q.pop(), Some(2048));
        assert_eq!(q.pop(), Some(4999));
        assert_eq!(q.pop(), Some(1024));
        assert_eq!(q.pop(), None);
    }

    #[test]
    fn pending_sweeps_from_where_it_stopped() {
        let mut words = [0u32; pending_words(3000)];
        let mut p = Pending::new(&mut words);
        for h in [2999, 40, 7, 40] {
            p.put(h);
        }
        assert_eq!(p.pop(), Some(7));
        p.put(3); // behind the cursor: after the wrap
        p.put(1500);
        assert_eq!(p.pop(), Some(40));
        assert_eq!(p.pop(), Some(1500));
        assert_eq!(p.pop(), Some(2999));
        assert_eq!(p.pop(), Some(3));
        assert_eq!(p.pop(), None);
    }

    /// The same pops from memory holding anything (only the summaries are cleared).
    #[test]
    fn what_the_words_held_before_does_not_matter() {
        let run = |fill: &dyn Fn(usize) -> u32| {
            let mut words: Vec<u32> = (0..words_for(3000)).map(fill).collect();
            let mut q = Queue::new(&mut words);
            let mut pending_words: Vec<u32> = (0..pending_words(3000)).map(fill).collect();
            let mut p = Pending::new(&mut pending_words);
            let mut out = Vec::new();
            let mut x = 12345u64;
            for _ in 0..4000 {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let t = ((x >> 33) % 3000) as u32;
                match (x >> 20) % 4 {
                    0 => q.remove(t),
                    1 => out.push(q.pop().map_or(u64::MAX, u64::from)),
                    2 => p.put(t),
                    _ => q.put(t, ((x >> 40) % 8) as usize),
                }
                if x.is_multiple_of(7) {
                    out.push(p.pop().map_or(u64::MAX, |h| u64::from(h) << 32));
                }
            }
            while let Some(t) = q.pop() {
                out.push(u64::from(t));
            }
            out
        };
        let zero = run(&|_| 0);
        assert!(zero.iter().filter(|&&t| t != u64::MAX).count() > 1000);
        assert_eq!(run(&|_| u32::MAX), zero);
        assert_eq!(
            run(&|i| (i as u32).wrapping_mul(2654435761) ^ 0x5bd1_e995),
            zero
        );
    }

    #[test]
    fn put_moves_a_slot_and_remove_takes_it_out() {
        let mut words = [0u32; words_for(32)];
        let mut q = Queue::new(&mut words);
        q.put(3, 9);
        q.put(3, 2);
        q.put(4, 9);
        q.remove(4);
        q.remove(5);
        assert_eq!(q.pop(), Some(3));
        assert_eq!(q.pop(), None);
    }
}
