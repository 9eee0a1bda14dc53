//! Phase 1: validation before anything is built. Coordinates (finite, in the exact
//! predicates' range), polyline arrays (starts, indices in range, enough distinct
//! vertices), hole seeds, and the ring count against the workspace. Every failure is an
//! [`Error`] naming the item at fault.

use crate::error::{Error, Polyline};
use crate::geom::predicates::coordinate_ok;
use crate::input::{Input, Polylines};
use crate::options::{Domain, Options};
use crate::topo::mesh::NONE;

/// Checks `input` and `options` (see the module docs) for a workspace of `ring_slots`
/// ring slots.
pub(crate) fn input(input: &Input<'_>, options: &Options, ring_slots: usize) -> Result<(), Error> {
    options.check()?;
    let n = input.points.len();
    for (i, p) in input.points.iter().enumerate() {
        if !p[0].is_finite() || !p[1].is_finite() {
            return Err(Error::NonFiniteCoordinate { point: i as u32 });
        }
        for v in *p {
            if !coordinate_ok(v) {
                return Err(Error::CoordinateOutOfRange {
                    point: i as u32,
                    value: v,
                });
            }
        }
    }
    polylines(&input.rings, false, n)?;
    polylines(&input.breaklines, true, n)?;
    if options.domain == Domain::HoleSeeds {
        for (i, s) in input.hole_seeds.iter().enumerate() {
            if !s[0].is_finite()
                || !s[1].is_finite()
                || !coordinate_ok(s[0])
                || !coordinate_ok(s[1])
            {
                return Err(Error::BadHoleSeed { seed: i as u32 });
            }
        }
    }
    let n_rings = input.rings.len();
    if n_rings > ring_slots {
        return Err(Error::Capacity {
            what: crate::error::Capacity::Rings,
        });
    }
    if n_rings >= NONE as usize {
        return Err(Error::Capacity {
            what: crate::error::Capacity::Rings,
        });
    }
    Ok(())
}

/// Raw version for validation before the triangulation exists: no duplicate mapping.
pub(crate) fn raw_distinct(raw: &[u32], ring: bool) -> u32 {
    let mut end = raw.len();
    if ring && end > 0 {
        while end > 1 && raw[end - 1] == raw[0] {
            end -= 1;
        }
    }
    let mut count = 0;
    let mut last = u32::MAX;
    for &v in &raw[..end] {
        if v != last {
            count += 1;
            last = v;
        }
    }
    count
}

/// One polyline set's arrays, and each polyline's indices and length.
fn polylines(set: &Polylines, breaklines: bool, n: usize) -> Result<(), Error> {
    if !set.starts.is_empty() {
        let bad = |position: usize| Error::BadPolylineStarts {
            breaklines,
            position: position as u32,
        };
        if set.starts[0] != 0 {
            return Err(bad(0));
        }
        for i in 1..set.starts.len() {
            if set.starts[i] < set.starts[i - 1] || set.starts[i] as usize > set.indices.len() {
                return Err(bad(i));
            }
        }
        if *set.starts.last().unwrap_or(&0) as usize != set.indices.len() {
            return Err(bad(set.starts.len() - 1));
        }
    } else if !set.indices.is_empty() {
        return Err(Error::BadPolylineStarts {
            breaklines,
            position: 0,
        });
    }
    for k in 0..set.len() {
        let raw = set.get(k).unwrap_or(&[]);
        let polyline = if breaklines {
            Polyline::Breakline(k as u32)
        } else {
            Polyline::Ring(k as u32)
        };
        for (position, &index) in raw.iter().enumerate() {
            if index as usize >= n {
                return Err(Error::PointIndexOutOfRange {
                    polyline,
                    position: position as u32,
                    index,
                });
            }
        }
        let distinct = raw_distinct(raw, !breaklines);
        if breaklines && distinct < 2 {
            return Err(Error::BreaklineTooShort {
                breakline: k as u32,
            });
        }
        if !breaklines && distinct < 3 {
            return Err(Error::RingTooShort {
                ring: k as u32,
                distinct,
            });
        }
    }
    Ok(())
}
