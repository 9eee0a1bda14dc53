//! How many points crossings will add, counted before the run (the `Vec` API sizes its
//! room with it): the pairs of polyline segments whose interiors cross, found with a
//! uniform grid (each segment walked through the cells it passes, Amanatides and Woo
//! 1987), each pair tested with exact `orient` and counted once. Rounding can add a few
//! points more and shared crossing points fewer, so the caller leaves a margin and still
//! grows the room when a run runs out. `None` when counting would cost too much (many
//! segments through one cell).

use alloc::vec::Vec;
use hashbrown::HashSet;

use crate::geom::predicates::segments_cross;
use crate::input::Input;

/// Most cell entries per segment, and most pair tests per segment, before giving up.
const ENTRIES_PER_SEGMENT: usize = 64;
const TESTS_PER_SEGMENT: usize = 256;

/// A polyline segment and its bounding box.
#[derive(Clone, Copy)]
struct Seg {
    p: [f64; 2],
    q: [f64; 2],
    lo: [f64; 2],
    hi: [f64; 2],
}

/// The polyline segments of `input` (consecutive repeats dropped), with their boxes.
fn segments(input: &Input) -> Vec<Seg> {
    let pts = input.points;
    let mut out = Vec::with_capacity(input.segment_entries());
    for (set, ring) in [(&input.rings, true), (&input.breaklines, false)] {
        for k in 0..set.len() {
            let Some(raw) = set.get(k) else { continue };
            let n = raw.len();
            let m = if ring { n } else { n.saturating_sub(1) };
            for i in 0..m {
                let (a, b) = (raw[i] as usize, raw[(i + 1) % n] as usize);
                if let (Some(&p), Some(&q)) = (pts.get(a), pts.get(b)) {
                    if p != q {
                        let lo = [p[0].min(q[0]), p[1].min(q[1])];
                        let hi = [p[0].max(q[0]), p[1].max(q[1])];
                        out.push(Seg { p, q, lo, hi });
                    }
                }
            }
        }
    }
    out
}

/// The number of crossing segment pairs, or `None` when it would cost too much.
pub(crate) fn crossings(input: &Input) -> Option<usize> {
    let segs = segments(input);
    let s = segs.len();
    if s < 2 {
        return Some(0);
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for seg in &segs {
        for i in 0..2 {
            lo[i] = lo[i].min(seg.lo[i]);
            hi[i] = hi[i].max(seg.hi[i]);
        }
    }
    let g = (libm::sqrt(s as f64) as usize).clamp(1, 4096);
    let size = [(hi[0] - lo[0]) / g as f64, (hi[1] - lo[1]) / g as f64];
    if !(size[0] > 0.0 && size[1] > 0.0 && size[0].is_finite() && size[1].is_finite()) {
        return None;
    }
    // Cells per unit, so that finding a cell multiplies rather than divides.
    let per = [g as f64 / (hi[0] - lo[0]), g as f64 / (hi[1] - lo[1])];
    let cell = |v: f64, i: usize| (((v - lo[i]) * per[i]) as usize).min(g - 1);
    let budget = ENTRIES_PER_SEGMENT * s + 1024;
    let mut entries: Vec<(u32, u32)> = Vec::with_capacity(2 * s);
    for (k, &Seg { p, q, .. }) in segs.iter().enumerate() {
        let (mut i, mut j) = (cell(p[0], 0), cell(p[1], 1));
        let (i1, j1) = (cell(q[0], 0), cell(q[1], 1));
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        let next = |c: usize, d: f64, axis: usize, from: f64| -> (f64, f64) {
            if d == 0.0 {
                return (f64::INFINITY, f64::INFINITY);
            }
            let edge = lo[axis] + (c + usize::from(d > 0.0)) as f64 * size[axis];
            ((edge - from) / d, size[axis] / d.abs())
        };
        let (mut tx, step_x) = next(i, dx, 0, p[0]);
        let (mut ty, step_y) = next(j, dy, 1, p[1]);
        let steps = i.abs_diff(i1) + j.abs_diff(j1) + 1;
        for _ in 0..steps {
            entries.push(((i * g + j) as u32, k as u32));
            if (i, j) == (i1, j1) {
                break;
            }
            if tx < ty {
                tx += step_x;
                i = if dx > 0.0 {
                    (i + 1).min(g - 1)
                } else {
                    i.saturating_sub(1)
                };
            } else {
                ty += step_y;
                j = if dy > 0.0 {
                    (j + 1).min(g - 1)
                } else {
                    j.saturating_sub(1)
                };
            }
        }
        if entries.len() > budget {
            return None;
        }
    }
    let by_cell = group_by_cell(&entries, g * g);
    let mut pairs: HashSet<(u32, u32)> = HashSet::new();
    let mut tests = 0usize;
    for cellsegs in by_cell.starts.windows(2) {
        let cellsegs = &by_cell.segments[cellsegs[0] as usize..cellsegs[1] as usize];
        tests += cellsegs.len() * cellsegs.len() / 2;
        if tests > TESTS_PER_SEGMENT * s + 100_000 {
            return None;
        }
        for (x, &a) in cellsegs.iter().enumerate() {
            for &b in &cellsegs[x + 1..] {
                if a != b && may_cross(&segs[a as usize], &segs[b as usize]) {
                    pairs.insert((a.min(b), a.max(b)));
                }
            }
        }
    }
    Some(pairs.len())
}

/// The segments of each cell, cell after cell: `segments[starts[c]..starts[c + 1]]`.
struct ByCell {
    starts: Vec<u32>,
    segments: Vec<u32>,
}

/// Groups the `(cell, segment)` entries by cell with a counting sort (linear, where a
/// comparison sort of the entries was a tenth of a ring-heavy run).
fn group_by_cell(entries: &[(u32, u32)], cells: usize) -> ByCell {
    let mut starts = alloc::vec![0u32; cells + 1];
    for &(c, _) in entries {
        starts[c as usize + 1] += 1;
    }
    for c in 0..cells {
        starts[c + 1] += starts[c];
    }
    let mut fill = starts.clone();
    let mut segments = alloc::vec![0u32; entries.len()];
    for &(c, k) in entries {
        segments[fill[c as usize] as usize] = k;
        fill[c as usize] += 1;
    }
    ByCell { starts, segments }
}

/// Do the interiors of segments `a` and `b` cross? Exact; segments whose bounding boxes
/// are apart, or which share an end (then only collinear overlap could touch, which is
/// no crossing), are answered without a predicate.
fn may_cross(a: &Seg, b: &Seg) -> bool {
    if a.hi[0] < b.lo[0] || b.hi[0] < a.lo[0] || a.hi[1] < b.lo[1] || b.hi[1] < a.lo[1] {
        return false;
    }
    if a.p == b.p || a.p == b.q || a.q == b.p || a.q == b.q {
        return false;
    }
    segments_cross(a.p, a.q, b.p, b.q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::PolylineSet;

    #[test]
    fn a_grid_of_lines_crosses_rows_times_columns() {
        let mut pts = Vec::new();
        let mut lines = Vec::new();
        for k in 0..10u32 {
            let x = k as f64 + 0.5;
            pts.extend([
                [x, -1.0],
                [x, 20.0],
                [-1.0, 2.0 * x],
                [20.0, 2.0 * x + 0.25],
            ]);
            lines.push(alloc::vec![4 * k, 4 * k + 1]);
            lines.push(alloc::vec![4 * k + 2, 4 * k + 3]);
        }
        let set = PolylineSet::from_slices(&lines);
        let input = Input {
            breaklines: set.as_polylines(),
            ..Input::points(&pts)
        };
        assert_eq!(crossings(&input), Some(100));
    }
}
