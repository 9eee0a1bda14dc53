//! How much room for added points the entry points that allocate give a run: a first
//! guess from the input ([`first_room`]), then, whenever a run reports
//! [`crate::Error::SteinerCapacity`], the counted crossings if rings' crossings were
//! guessed, else four times more ([`next_room`]). Callers of
//! [`crate::triangulate_into`] who want the same sizing use these functions ([`first_room`],
//! [`next_room`]).
//!
//! The room has two parts (docs/memory.md): [`Options::steiner_capacity`], every added
//! point, and of it [`Options::crossing_capacity`], the points crossings may add. A
//! point of room costs the arenas about 60 bytes (130 with refinement's); a point of
//! crossing room about 270 more, for the edge table entries of the pieces it cuts a
//! segment into. Refinement's points take none, so a guess that keeps the two apart keeps
//! a refinement's workspace small.

use crate::input::Input;
#[cfg(feature = "alloc")]
use crate::options::Options;
use crate::options::Quality;
use crate::sizing::layout::MAX_POINTS;

/// The room for added points [`crate::triangulate`] starts with: for the crossings
/// ([`crossing_capacity_for`]) plus, for refinement ([`Options::quality`]),
/// [`Quality::max_steiner`] when it is set, else [`refinement_estimate`]. With
/// [`next_steiner_capacity`], the rule for callers of [`crate::triangulate_into`] who want
/// `triangulate`'s sizing ([`first_room`] sets both parts of the room).
#[cfg(feature = "alloc")]
pub fn steiner_capacity_for(input: &Input<'_>, options: &Options) -> usize {
    with_refinement(input, options, crossing_capacity_for(input, options))
}

/// `crossings` plus the room for refinement (see [`steiner_capacity_for`]).
#[cfg(feature = "alloc")]
fn with_refinement(input: &Input<'_>, options: &Options, crossings: usize) -> usize {
    let refine = if !options.quality.is_on() {
        0
    } else if let Some(most) = options.quality.max_steiner {
        most
    } else {
        refinement_estimate(input, &options.quality)
    };
    let most = MAX_POINTS.saturating_sub(input.points.len());
    crossings.saturating_add(refine).min(most)
}

/// The room for points at crossings [`crate::triangulate`] starts with (none when they
/// are refused): the pairs of polyline segments that cross, counted up front (a uniform
/// grid and exact tests), plus an eighth and 64, or, when counting would cost too much,
/// [`crossing_guess`].
#[cfg(feature = "alloc")]
pub fn crossing_capacity_for(input: &Input<'_>, options: &Options) -> usize {
    if !options.resolves() {
        return 0;
    }
    match crate::sizing::estimate::crossings(input) {
        Some(c) => (c + c / 8 + 64).min(MAX_POINTS.saturating_sub(input.points.len())),
        None => crossing_guess(input, options),
    }
}

/// `options` with the room [`crate::triangulate`] starts with:
/// [`Options::steiner_capacity`] from [`steiner_capacity_for`], and
/// [`Options::crossing_capacity`] (at least 1): with breaklines, [`crossing_capacity_for`] (counted); with rings alone,
/// [`crossing_guess`], since rings seldom cross and counting costs about a seventh of a
/// ring-heavy run (`gshhg_world_c`: 12.7 ms against 10.9 without it). A run whose guess
/// runs out is repeated with [`next_room`], which counts.
#[cfg(feature = "alloc")]
pub fn first_room<'a>(input: &Input<'_>, options: &Options<'a>) -> Options<'a> {
    // (The crossings are counted at most once.)
    let crossings = if input.breaklines.is_empty() {
        crossing_guess(input, options)
    } else {
        crossing_capacity_for(input, options)
    };
    with_crossings(input, options, crossings)
}

/// `options` with `crossings` points of crossing room, and that plus refinement's room
/// in all.
#[cfg(feature = "alloc")]
fn with_crossings<'a>(input: &Input<'_>, options: &Options<'a>, crossings: usize) -> Options<'a> {
    let steiner_capacity = with_refinement(input, options, crossings);
    Options {
        steiner_capacity,
        crossing_capacity: Some(crossings.clamp(1, steiner_capacity.max(1))),
        ..*options
    }
}

/// The crossing room [`first_room`] gives rings without counting (none when crossings are
/// refused): 256 plus one per 16 polyline entries, also what [`crossing_capacity_for`]
/// gives when counting would cost too much.
#[cfg(feature = "alloc")]
pub fn crossing_guess(input: &Input<'_>, options: &Options) -> usize {
    if !options.resolves() {
        return 0;
    }
    (256 + input.segment_entries() / 16).min(MAX_POINTS.saturating_sub(input.points.len()))
}

/// The room to try after a run of `input` with `options` ran out
/// ([`crate::Error::SteinerCapacity`]): the counted crossing room
/// ([`crossing_capacity_for`]) when it is more than the run had (a guess, [`first_room`]),
/// with refinement's part as it was; else four times more.
#[cfg(feature = "alloc")]
pub fn next_room<'a>(input: &Input<'_>, options: &Options<'a>) -> Option<Options<'a>> {
    if let Some(had) = options.crossing_capacity {
        let counted = crossing_capacity_for(input, options);
        if counted > had {
            let most = MAX_POINTS.saturating_sub(input.points.len());
            let steiner_capacity = (options.steiner_capacity - had.min(options.steiner_capacity))
                .saturating_add(counted)
                .min(most);
            return Some(Options {
                steiner_capacity,
                crossing_capacity: Some(counted.clamp(1, steiner_capacity.max(1))),
                ..*options
            });
        }
    }
    grown(options, input.points.len())
}

/// A first guess of the points refinement to `quality` adds, for sizing: five per
/// input point and polyline entry, plus 1024, plus (with an area limit) two per
/// `max_area` of the points' bounding box. Refinement needs what the input's features
/// ask for, so this can fall short (then [`next_steiner_capacity`]) or be generous.
pub fn refinement_estimate(input: &Input<'_>, quality: &Quality) -> usize {
    let per_feature = 5usize.saturating_mul(input.points.len() + input.segment_entries());
    let mut guess = per_feature.saturating_add(1024);
    if let Some(max_area) = quality.max_area {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in input.points {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
        let by_area = 2.0 * area / max_area;
        if by_area.is_finite() && by_area > 0.0 {
            guess = guess.saturating_add(by_area.min(MAX_POINTS as f64) as usize);
        }
    }
    guess.min(MAX_POINTS)
}

/// The room to try after `tried` ran out ([`crate::Error::SteinerCapacity`]; the run stops at the
/// first point that does not fit, so the total is not known): four times more, at most
/// what [`MAX_POINTS`] leaves beside `n_points`; `None` when `tried` was that already.
pub fn next_steiner_capacity(tried: usize, n_points: usize) -> Option<usize> {
    let most = MAX_POINTS.saturating_sub(n_points);
    let grown = tried.saturating_mul(4).max(1).min(most);
    (grown > tried).then_some(grown)
}

/// `options` with four times the room after a run with it ran out
/// ([`crate::Error::SteinerCapacity`]): both [`Options::steiner_capacity`] (by
/// [`next_steiner_capacity`]) and [`Options::crossing_capacity`] (within the new total),
/// since either part may have been the one; `None` when neither can grow.
#[cfg(feature = "alloc")]
fn grown<'a>(options: &Options<'a>, n_points: usize) -> Option<Options<'a>> {
    let total = options.steiner_capacity;
    let grown = next_steiner_capacity(total, n_points).unwrap_or(total);
    let crossings = options
        .crossing_capacity
        .map(|c| c.saturating_mul(4).min(grown).max(c));
    if grown == total && crossings == options.crossing_capacity {
        return None;
    }
    Some(Options {
        steiner_capacity: grown,
        crossing_capacity: crossings,
        ..*options
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_room_grows_both_parts_and_stops_when_neither_can() {
        let o = Options {
            steiner_capacity: 100,
            crossing_capacity: Some(10),
            ..Options::DEFAULT
        };
        let g = grown(&o, 5).unwrap();
        assert_eq!((g.steiner_capacity, g.crossing_capacity), (400, Some(40)));
        // The total at its most: the crossings' part still grows, up to the total.
        let most = MAX_POINTS - 5;
        let o = Options {
            steiner_capacity: most,
            crossing_capacity: Some(most / 2),
            ..Options::DEFAULT
        };
        let g = grown(&o, 5).unwrap();
        assert_eq!(
            (g.steiner_capacity, g.crossing_capacity),
            (most, Some(most))
        );
        assert!(grown(&g, 5).is_none());
        // None ("all of it") stays None.
        let o = Options {
            steiner_capacity: 3,
            ..Options::DEFAULT
        };
        assert_eq!(grown(&o, 5).unwrap().crossing_capacity, None);
    }

    /// A comb of `teeth` teeth (two vertical sides each) and a band across them: four
    /// crossings a tooth, as rings or as the band a breakline.
    fn comb(
        teeth: u32,
    ) -> (
        alloc::vec::Vec<[f64; 2]>,
        alloc::vec::Vec<u32>,
        alloc::vec::Vec<u32>,
    ) {
        let mut pts = alloc::vec::Vec::new();
        for k in 0..teeth {
            let x = f64::from(4 * k);
            pts.extend([[x, 0.0], [x, 10.0], [x + 2.0, 10.0], [x + 2.0, 0.0]]);
        }
        let right = f64::from(4 * teeth);
        pts.extend([[right, -1.0], [-1.0, -1.0]]);
        let comb: alloc::vec::Vec<u32> = (0..pts.len() as u32).collect();
        let n = pts.len() as u32;
        pts.extend([
            [-2.0, 4.0],
            [right + 1.0, 4.0],
            [right + 1.0, 6.0],
            [-2.0, 6.0],
        ]);
        (pts, comb, (n..n + 4).collect())
    }

    #[test]
    fn rings_start_with_the_guess_and_count_when_it_runs_out() {
        let (pts, comb_ring, band) = comb(200);
        let set = crate::input::PolylineSet::from_slices(&[comb_ring, band.clone()]);
        let rings = Input {
            rings: set.as_polylines(),
            ..Input::points(&pts)
        };
        let o = Options::DEFAULT;
        let counted = crossing_capacity_for(&rings, &o);
        // 800 crossings, counted with the margin; the guess is far below.
        assert_eq!(counted, 800 + 100 + 64);
        let first = first_room(&rings, &o);
        assert_eq!(first.crossing_capacity, Some(crossing_guess(&rings, &o)));
        assert!(first.crossing_capacity < Some(800));
        // The retry counts, keeping refinement's part (none here).
        let next = next_room(&rings, &first).unwrap();
        assert_eq!(
            (next.steiner_capacity, next.crossing_capacity),
            (counted, Some(counted))
        );
        // Counted once, a retry grows fourfold.
        let again = next_room(&rings, &next).unwrap();
        assert_eq!(again.crossing_capacity, Some(4 * counted));
        // The Vec API gets there: a point at each crossing.
        let mesh = crate::triangulate(&rings, &o).unwrap();
        assert_eq!(mesh.steiner.len(), 800);
        // With a breakline, counted at once.
        let lines = crate::input::PolylineSet::from_slices(&[band]);
        let with_line = Input {
            breaklines: lines.as_polylines(),
            ..rings
        };
        let first = first_room(&with_line, &o);
        assert_eq!(
            first.crossing_capacity,
            Some(crossing_capacity_for(&with_line, &o))
        );
    }

    #[test]
    fn a_retry_after_refinement_ran_out_grows_fourfold() {
        let (pts, comb_ring, _) = comb(3);
        let set = crate::input::PolylineSet::from_slices(&[comb_ring]);
        let input = Input {
            rings: set.as_polylines(),
            ..Input::points(&pts)
        };
        // No crossings: the counted room (64) is below what the run had.
        let o = Options {
            steiner_capacity: 1000,
            crossing_capacity: Some(300),
            ..Options::DEFAULT
        };
        let next = next_room(&input, &o).unwrap();
        assert_eq!(
            (next.steiner_capacity, next.crossing_capacity),
            (4000, Some(1200))
        );
    }
}
