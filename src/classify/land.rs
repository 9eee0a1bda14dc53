//! The land pass of [`write_land`](crate::classify::emit::write_land) on several threads
//! (feature `parallel`): every triangle no flood marked, in arena order, as on one thread.
//!
//! Method: the triangles are cut into `parts` runs at multiples of 32 (a word of marks
//! each); a popcount of each run's marks gives how many it writes, and so where its
//! output starts. Into the caller's arrays each run writes its own slice. Packed over
//! the arena, each run packs itself over its own front (in place, as the sequential pass
//! does over the whole), then the runs are moved down one after another behind each
//! other: run `j` starts at word `6 a_j` and goes to word `3 w_j`, where `w_j <= a_j` is
//! the count before it, so each move goes down and lands below the next run's words.
//! The output is the sequential one, word for word.

use crate::classify::emit::{fill_face, pack_land_runs, write_land_runs, Sink, LAND};
use crate::topo::bits::count_clear;
use crate::topo::mesh::Mesh;
use crate::topo::threads::run_each;
use std::vec::Vec;

/// Below this many triangles a second thread costs more than it saves.
pub(crate) const MIN_TRIANGLES: u32 = 1 << 16;

/// Writes the unmarked triangles of `mesh` from output number `written` on `parts`
/// threads; returns the new count, or `None` if a thread's job failed (nothing is then
/// known of the output).
pub(crate) fn write(
    mesh: &mut Mesh,
    marks: &[u32],
    out: &mut Sink,
    written: usize,
    parts: usize,
) -> Option<usize> {
    let total = mesh.triangles;
    let cuts: Vec<u32> = (1..parts)
        .map(|j| (total as u64 * j as u64 / parts as u64) as u32 & !31)
        .collect();
    let starts: Vec<u32> = core::iter::once(0).chain(cuts.iter().copied()).collect();
    let ends: Vec<u32> = cuts
        .iter()
        .copied()
        .chain(core::iter::once(total))
        .collect();
    let counts: Vec<usize> = starts
        .iter()
        .zip(&ends)
        .map(|(&a, &b)| count_clear(marks, a as usize / 32, b))
        .collect();
    let land: usize = counts.iter().sum();
    match out {
        Sink::Domain => Some(written),
        Sink::Arrays(o) => {
            let mut rest = o.triangles.get_mut(written..written + land)?;
            let mut jobs = Vec::with_capacity(parts);
            for (j, &c) in counts.iter().enumerate() {
                let (slice, tail) = core::mem::take(&mut rest).split_at_mut(c);
                jobs.push((starts[j], ends[j], slice));
                rest = tail;
            }
            let mesh = &*mesh;
            run_each(jobs, |(a, b, slice)| {
                write_land_runs(mesh, marks, a, b, slice)
            })?;
            fill_face(o, written..written + land, LAND);
            Some(written + land)
        }
        Sink::Packed(_) => {
            let jobs: Vec<_> = mesh.parts(&cuts).into_iter().zip(&starts).collect();
            run_each(jobs, |(mut part, &a)| {
                let b = a + part.triangles;
                pack_land_runs(&mut part, marks, a, b)
            })?;
            let words = mesh.words();
            let mut to = 0;
            for (&a, &c) in starts.iter().zip(&counts) {
                let from = 6 * a as usize;
                words.copy_within(from..from + 3 * c, to);
                to += 3 * c;
            }
            Some(land)
        }
    }
}
