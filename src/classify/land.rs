//! The land pass of [`write_land`](crate::classify::emit::write_land): every triangle no
//! flood marked, in arena order, copied a run of consecutive ones at a time (most words
//! of land marks are all clear), into the caller's arrays or packed over the arena; with
//! the `parallel` feature on several threads, to the same output word for word.
//!
//! Method on threads: the triangles are cut into `parts` runs at multiples of 32 (a word
//! of marks each); a popcount of each run's marks gives how many it writes, and so where
//! its output starts. Into the caller's arrays each run writes its own slice. Packed over
//! the arena, each run packs itself over its own front (in place, as one thread does
//! over the whole), then the runs are moved down one after another behind each other:
//! run `j` starts at word `6 a_j` and goes to word `3 w_j`, where `w_j <= a_j` is the
//! count before it, so each move goes down and lands below the next run's words.

use crate::topo::bits::clear_runs;
use crate::topo::mesh::Mesh;

/// Below this many triangles a second thread costs more than it saves.
#[cfg(feature = "parallel")]
const MIN_TRIANGLES: u32 = 1 << 16;

/// How many threads the land pass of `triangles` triangles uses when `workers` may run.
pub(crate) fn parts(workers: usize, triangles: u32) -> usize {
    #[cfg(feature = "parallel")]
    if triangles >= MIN_TRIANGLES {
        return workers.max(1);
    }
    let _ = (workers, triangles);
    1
}

/// Writes the vertices of the unmarked triangles into `slots`, in order, on `parts`
/// threads; returns how many (fewer than there are only when `slots` is full), or `None`
/// if a thread's job failed.
pub(crate) fn write(
    mesh: &Mesh,
    marks: &[u32],
    slots: &mut [[u32; 3]],
    parts: usize,
) -> Option<usize> {
    #[cfg(feature = "parallel")]
    if parts > 1 {
        return on_threads::write(mesh, marks, slots, parts);
    }
    let _ = parts;
    Some(write_runs(mesh, marks, 0, mesh.triangles, slots))
}

/// Packs the unmarked triangles over the front of the arena, in order, on `parts`
/// threads; returns how many, or `None` if a thread's job failed.
pub(crate) fn pack(mesh: &mut Mesh, marks: &[u32], parts: usize) -> Option<usize> {
    #[cfg(feature = "parallel")]
    if parts > 1 {
        return on_threads::pack(mesh, marks, parts);
    }
    let _ = parts;
    let total = mesh.triangles;
    Some(pack_runs(mesh, marks, 0, total))
}

/// Writes the vertices of the unmarked triangles `a .. b` (`a` a multiple of 32) into
/// `slots`, in order; returns how many (fewer only when `slots` is full).
fn write_runs(mesh: &Mesh, marks: &[u32], a: u32, b: u32, slots: &mut [[u32; 3]]) -> usize {
    let mut i = 0;
    for (s, e) in clear_runs(marks, a as usize / 32, b) {
        let count = ((e - s) as usize).min(slots.len() - i);
        mesh.write_run(s, &mut slots[i..i + count]);
        i += count;
        if i == slots.len() {
            break;
        }
    }
    i
}

/// Packs the unmarked triangles `a .. b` over the front of `part`, the mesh of those
/// triangles numbered from `a` (a multiple of 32) ([`Mesh::pack_run`]); returns how many.
fn pack_runs(part: &mut Mesh, marks: &[u32], a: u32, b: u32) -> usize {
    let mut i = 0;
    for (s, e) in clear_runs(marks, a as usize / 32, b) {
        let count = (e - s) as usize;
        part.pack_run(i, s - a, count);
        i += count;
    }
    i
}

/// The pass cut into runs on threads (see the module docs).
#[cfg(feature = "parallel")]
mod on_threads {
    use super::{pack_runs, write_runs};
    use crate::topo::bits::count_clear;
    use crate::topo::mesh::Mesh;
    use crate::topo::threads::run_each;
    use std::vec::Vec;

    /// The runs' first triangles (0, then the cuts) and ends, and each one's land count.
    struct Cut {
        cuts: Vec<u32>,
        starts: Vec<u32>,
        ends: Vec<u32>,
        counts: Vec<usize>,
    }

    fn cut(total: u32, marks: &[u32], parts: usize) -> Cut {
        let cuts: Vec<u32> = (1..parts)
            .map(|j| (total as u64 * j as u64 / parts as u64) as u32 & !31)
            .collect();
        let starts: Vec<u32> = core::iter::once(0).chain(cuts.iter().copied()).collect();
        let ends: Vec<u32> = cuts
            .iter()
            .copied()
            .chain(core::iter::once(total))
            .collect();
        let counts = starts
            .iter()
            .zip(&ends)
            .map(|(&a, &b)| count_clear(marks, a as usize / 32, b))
            .collect();
        Cut {
            cuts,
            starts,
            ends,
            counts,
        }
    }

    pub(super) fn write(
        mesh: &Mesh,
        marks: &[u32],
        slots: &mut [[u32; 3]],
        parts: usize,
    ) -> Option<usize> {
        let c = cut(mesh.triangles, marks, parts);
        let land: usize = c.counts.iter().sum();
        if land > slots.len() {
            // The arrays are full before the end: one thread writes what fits.
            return Some(write_runs(mesh, marks, 0, mesh.triangles, slots));
        }
        let mut rest = &mut slots[..land];
        let mut jobs = Vec::with_capacity(parts);
        for (j, &count) in c.counts.iter().enumerate() {
            let (slice, tail) = core::mem::take(&mut rest).split_at_mut(count);
            jobs.push((c.starts[j], c.ends[j], slice));
            rest = tail;
        }
        run_each(jobs, |(a, b, slice)| write_runs(mesh, marks, a, b, slice))?;
        Some(land)
    }

    pub(super) fn pack(mesh: &mut Mesh, marks: &[u32], parts: usize) -> Option<usize> {
        let c = cut(mesh.triangles, marks, parts);
        let jobs: Vec<_> = mesh.parts(&c.cuts).into_iter().zip(&c.starts).collect();
        run_each(jobs, |(mut part, &a)| {
            let b = a + part.triangles;
            pack_runs(&mut part, marks, a, b)
        })?;
        let words = mesh.words();
        let mut to = 0;
        for (&a, &count) in c.starts.iter().zip(&c.counts) {
            let from = 6 * a as usize;
            words.copy_within(from..from + 3 * count, to);
            to += 3 * count;
        }
        Some(to / 3)
    }
}
