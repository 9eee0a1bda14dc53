//! Phase 5 and 6 for resolved topology: regions by winding numbers.
//!
//! Every ring piece laid on an edge added its winding delta to the edge's entry
//! ([`edges`](crate::edges)): `W(left) - W(right)` normalised (each ring counter-clockwise
//! at its extreme vertex) and as given. An edge with a ring piece is a *ring edge* (its
//! `INNER` flag is set), even where the pieces cancel (a ring given twice in opposite
//! orientations, lakes or parcels sharing an edge): `W` is then the same on both sides,
//! but each side stays its own face, so adjacent islets keep their own region ids.
//!
//! A face (triangles connected across non-ring edges) has one pair of winding numbers
//! `W`. The faces on the hull, outside every ring, have `W = 0` (plus one for the hull
//! itself with [`Domain::ConvexHull`](crate::Domain)). Each face is flooded once, from a
//! seed on the fixed stack of the islet search (`search::flood`, with its spill set), and
//! every ring edge on its border passes `W` across to the neighbouring face through the
//! edge's entry, whose slot waits on a second fixed stack (or, when that is full, is found
//! again by a scan of the table). Then:
//! - outside: normalised `W = 0`: removed;
//! - land: even-odd, normalised `W` odd; winding, given `W > 0`: kept, region 0;
//! - otherwise an islet: removed, or kept with region `r + 1`, where `r` is the innermost
//!   ring on the face's border: among its ring edges, those with the face on their side of
//!   larger normalised `|W|` first, then the largest `|W|` beyond the edge, then the
//!   smallest ring index;
//! - depth: `|W| - 1`, normalised.
//!
//! Where rings nest without touching, `W` counts the rings around a face and this is
//! exactly the nesting parity, depth and region of [`search`](crate::search).

use crate::bits::Bits;
use crate::constrain::find_edge;
use crate::edges::{Edges, Full, Wind, NONE};
use crate::mesh::{tri, Mesh, INNER};
use crate::output::{emit, Sink};
use crate::search::{flood, for_each_hull_edge, mark_ghosts, Face};
use crate::{Error, Fill, Observer, Options, Phase};

/// The arenas the phase works in.
pub(crate) struct Arenas<'a, 'w> {
    pub(crate) mesh: &'a mut Mesh<'w>,
    pub(crate) vinfo: &'a [u32],
    pub(crate) edges: &'a mut Edges<'w>,
    pub(crate) marks: &'a mut Bits<'w>,
    pub(crate) spill: &'a mut Bits<'w>,
    pub(crate) kept: &'a mut Bits<'w>,
}

/// Counts from the phase: (removed, islet triangles, written).
pub(crate) type Counts = (usize, usize, usize);

fn wind_error(_: Full) -> Error {
    Error::CapacityExceeded {
        what: "winding numbers beyond 32767 (rings nested or stacked that deep)",
    }
}

/// Flags the ring edges: entries with a ring piece that were not split.
fn flag_ring_edges(a: &mut Arenas) -> Result<(), Error> {
    for s in 0..a.edges.slots() {
        let Some((u, v)) = a.edges.ends(s) else {
            continue;
        };
        if !a.edges.has_piece(s) || a.edges.route(s).is_some() {
            continue;
        }
        if a.edges.tag(s, u).ring == NONE {
            continue;
        }
        let h = find_edge(a.mesh, a.vinfo, u, v).ok_or(Error::CapacityExceeded {
            what: "edge table out of step with the mesh (internal)",
        })?;
        a.mesh.set_flags(h, INNER);
    }
    Ok(())
}

/// What one face is, from its winding numbers.
fn classify(w: Wind, options: &Options, offset: i32) -> (Face, bool) {
    let norm = w.norm + offset;
    let given = w.given + offset;
    let depth = i64::from(norm.unsigned_abs()) - 1;
    if norm == 0 {
        return (
            Face {
                depth: -1,
                region: 0,
            },
            false,
        );
    }
    let land = match options.fill {
        Fill::EvenOdd => norm % 2 != 0,
        Fill::Winding => given > 0,
    };
    (
        Face {
            depth: depth.max(0),
            region: 0,
        },
        land,
    )
}

/// Phases 5 and 6: flood every face with its winding numbers, write the kept ones.
pub(crate) fn regions<const STACK: usize>(
    a: &mut Arenas,
    options: &Options,
    hull_is_domain: bool,
    out: &mut Sink,
    observer: &mut dyn Observer,
) -> Result<Counts, Error> {
    flag_ring_edges(a)?;
    let offset = i32::from(hull_is_domain);
    let keep = options.keep_islets;
    a.marks.clear_all();
    a.kept.clear_all();
    mark_ghosts(a.mesh, a.marks);
    observer.phase(Phase::Output);

    let mut pending: heapless::Vec<u32, STACK> = heapless::Vec::new();
    let mut overflow = false;
    let mut state = State {
        removed: 0,
        islets: 0,
        written: 0,
        capacity_short: false,
    };
    let mut hull_cursor = 0usize;
    loop {
        if let Some(s) = pending.pop() {
            seed_from(
                a,
                s as usize,
                options,
                offset,
                keep,
                out,
                &mut state,
                &mut pending,
                &mut overflow,
            )?;
            continue;
        }
        if overflow {
            overflow = false;
            for s in 0..a.edges.slots() {
                seed_from(
                    a,
                    s,
                    options,
                    offset,
                    keep,
                    out,
                    &mut state,
                    &mut pending,
                    &mut overflow,
                )?;
            }
            continue;
        }
        // The next faces on the hull, up to a stack's worth, from where the last stopped.
        let mut chunk: heapless::Vec<(u32, Wind), STACK> = heapless::Vec::new();
        let (mut k, mut next) = (0usize, hull_cursor);
        {
            let (mesh, edges, marks) = (&*a.mesh, &*a.edges, &*a.marks);
            for_each_hull_edge(mesh, |e| {
                k += 1;
                if k <= hull_cursor || chunk.is_full() {
                    return;
                }
                next = k;
                let r = tri(mesh.twin(e));
                if marks.get(r) {
                    return;
                }
                let w = if mesh.is_ring(e) {
                    edges
                        .find(mesh.org(e), mesh.dst(e))
                        .map_or(Wind::ZERO, |s| edges.wind(s, mesh.dst(e)))
                } else {
                    Wind::ZERO
                };
                let _ = chunk.push((r, w));
            });
        }
        hull_cursor = next;
        if chunk.is_empty() {
            break;
        }
        for (r, w) in chunk {
            face::<STACK>(
                a,
                r,
                w,
                options,
                offset,
                keep,
                out,
                &mut state,
                &mut pending,
                &mut overflow,
            )?;
        }
    }
    let written = match out {
        Sink::Packed(_) => {
            let mut i = 0;
            for t in 0..a.mesh.triangles {
                if a.kept.get(t) {
                    a.mesh.pack(i, t);
                    i += 1;
                }
            }
            i
        }
        Sink::Arrays(o) => {
            if state.capacity_short {
                let got = o.triangles.len();
                return Err(Error::OutputTooSmall {
                    needed: state.written,
                    got,
                });
            }
            state.written
        }
    };
    Ok((state.removed, state.islets, written))
}

struct State {
    removed: usize,
    islets: usize,
    written: usize,
    capacity_short: bool,
}

/// Floods the unflooded sides of the ring edge in slot `s` whose winding numbers are known.
#[allow(clippy::too_many_arguments)]
fn seed_from<const STACK: usize>(
    a: &mut Arenas,
    s: usize,
    options: &Options,
    offset: i32,
    keep: bool,
    out: &mut Sink,
    state: &mut State,
    pending: &mut heapless::Vec<u32, STACK>,
    overflow: &mut bool,
) -> Result<(), Error> {
    let Some((u, v)) = a.edges.ends(s) else {
        return Ok(());
    };
    if a.edges.route(s).is_some() || !a.edges.has_piece(s) {
        return Ok(());
    }
    let Some(h) = find_edge(a.mesh, a.vinfo, u, v) else {
        return Ok(());
    };
    for side in [h, a.mesh.twin(h)] {
        let t = tri(side);
        if a.marks.get(t) {
            continue;
        }
        if let Some(w) = a.edges.left(s, a.mesh.org(side)) {
            face::<STACK>(
                a, t, w, options, offset, keep, out, state, pending, overflow,
            )?;
        }
    }
    Ok(())
}

/// Floods the face of triangle `seed`, whose winding numbers are `w`: writes or removes
/// it, and passes `W` across every ring edge on its border.
#[allow(clippy::too_many_arguments)]
fn face<const STACK: usize>(
    a: &mut Arenas,
    seed: u32,
    w: Wind,
    options: &Options,
    offset: i32,
    keep: bool,
    out: &mut Sink,
    state: &mut State,
    pending: &mut heapless::Vec<u32, STACK>,
    overflow: &mut bool,
) -> Result<(), Error> {
    if a.marks.get(seed) {
        return Ok(());
    }
    let (mut face, land) = classify(w, options, offset);
    let removed = face.depth < 0 || (!land && !keep);
    let islet = face.depth >= 0 && !land;
    let start = state.written;
    // The innermost ring on the border: (W beyond it, ring), largest W then smallest ring.
    let mut inner: Option<(bool, i32, core::cmp::Reverse<u32>)> = None;
    let mut error = None;
    let edges = &mut *a.edges;
    let kept_bits = &mut *a.kept;
    let mut pack = matches!(out, Sink::Packed(_));
    let mut arrays = match out {
        Sink::Arrays(o) => Some(o),
        Sink::Packed(_) => None,
    };
    let mut written = state.written;
    let mut short = state.capacity_short;
    let count = flood::<STACK>(
        a.mesh,
        a.marks,
        a.spill,
        seed,
        |m: &Mesh, e| m.is_ring(e),
        |m: &Mesh, t| {
            for e in 3 * t..3 * t + 3 {
                if !m.is_ring(e) {
                    continue;
                }
                let (from, to) = (m.org(e), m.dst(e));
                let Some(s) = edges.find(from, to) else {
                    continue;
                };
                let beyond = w.minus(edges.wind(s, from));
                if edges.left(s, to).is_none() {
                    if let Err(f) = edges.set_left(s, to, beyond) {
                        error = Some(f);
                    }
                    if pending.push(s as u32).is_err() {
                        *overflow = true;
                    }
                }
                let ring = edges.tag(s, from).ring;
                if ring != NONE {
                    // Rank: rings the face is inside of (|W| larger here) first, by the
                    // largest |W| beyond; then the smallest ring index.
                    let (here, there) = (w.norm.abs(), beyond.norm.abs());
                    let cand = (here > there, there, core::cmp::Reverse(ring));
                    inner = Some(match inner {
                        Some(b) if b >= cand => b,
                        _ => cand,
                    });
                }
            }
            if removed {
                return;
            }
            if pack {
                kept_bits.set(t);
                return;
            }
            if let Some(o) = arrays.as_deref_mut() {
                if written < o.triangles.len() {
                    emit(m, o, written, t, face);
                } else {
                    short = true;
                }
            }
            written += 1;
        },
    );
    pack = false;
    let _ = pack;
    if let Some(f) = error {
        return Err(wind_error(f));
    }
    state.written = written;
    state.capacity_short = short;
    if removed {
        state.removed += count;
    }
    if islet {
        state.islets += count;
        if !removed {
            face.region = inner.map_or(0, |(_, _, r)| r.0 + 1);
            if let Sink::Arrays(o) = out {
                if let Some(r) = o.regions.as_deref_mut() {
                    let end = state.written.min(r.len());
                    for x in &mut r[start.min(end)..end] {
                        *x = face.region;
                    }
                }
            }
        }
    }
    Ok(())
}
