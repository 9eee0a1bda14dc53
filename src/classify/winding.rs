//! Phase 5 and 6 for resolved topology: regions by winding numbers.
//!
//! Every ring piece laid on an edge added its winding delta to the edge's entry
//! ([`edges`](crate::constrain::edges)): `W(left) - W(right)` normalised (each ring counter-clockwise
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
//! - outside: normalised `W = 0` (never with the hull as the boundary): removed;
//! - land: even-odd, normalised `W` odd; winding, given `W > 0`: kept, region 0;
//! - otherwise an islet: removed, or kept with region `r + 1`, `r` its innermost ring: the
//!   ring on the face's border with its inside towards the face (for rings that pass no
//!   point twice and do not cross themselves, the inside is one side of every edge) and
//!   larger normalised `|W|` in the face than beyond, the largest `|W|` beyond first, then
//!   the smallest index. A face with none (walled in by other rings' insides, as between
//!   overlapping lakes) takes it from the face it was entered from: that face's innermost
//!   ring, or the ring around that one when the edge crossed leaves it. Faces reached only
//!   by the table scan after the entry stack overflowed take a ring on their border;
//! - depth: `|W| - 1`, normalised.
//!
//! Where rings nest without touching, `W` counts the rings around a face and this is
//! exactly the nesting parity, depth and region of [`search`](crate::classify::search).

use crate::classify::emit::Face;
use crate::classify::emit::{emit_vertices, fill_face, pack, room, Found, Sink};
use crate::classify::faces::Faces;
use crate::constrain::edges::{Edges, Full, Wind, NONE};
use crate::constrain::segment::find_edge;
use crate::error::Error;
use crate::options::{Fill, Options, DEFAULT_STACK};
use crate::output::{Observer, Phase};
use crate::topo::arenas::Arenas as RunArenas;
use crate::topo::bits::Bits;
use crate::topo::flood::{flood, for_each_hull_edge, mark_ghosts};
use crate::topo::mesh::{tri, Mesh, INNER};

/// The arenas the phase works in.
pub(crate) struct Arenas<'a, 'w, 'f> {
    pub(crate) mesh: &'a mut Mesh<'w>,
    pub(crate) vinfo: &'a [u32],
    pub(crate) edges: &'a mut Edges<'w>,
    pub(crate) marks: &'a mut Bits<'w>,
    pub(crate) spill: &'a mut Bits<'w>,
    pub(crate) kept: &'a mut Bits<'w>,
    /// Per ring: non-zero when it passes a point twice or crosses itself.
    pub(crate) nonsimple: &'a [u32],
    /// Where the classification is recorded per triangle (the domain pass of refinement).
    pub(crate) faces: Option<&'a mut Faces<'f>>,
}

impl<'a, 'w, 'f> Arenas<'a, 'w, 'f> {
    /// The phase's view of the run's arenas, with the edge table and, for refinement's
    /// domain pass, the faces to record.
    pub(crate) fn new(
        a: &'a mut RunArenas<'w>,
        edges: &'a mut Edges<'w>,
        faces: Option<&'a mut Faces<'f>>,
    ) -> Self {
        Arenas {
            mesh: &mut a.mesh,
            vinfo: &*a.vinfo,
            edges,
            marks: &mut a.marks,
            spill: &mut a.spill,
            kept: &mut a.kept,
            nonsimple: &a.rings[..a.n_rings],
            faces,
        }
    }
}

fn wind_error(_: Full) -> Error {
    Error::Capacity {
        what: crate::error::Capacity::WindingNumber,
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
        if a.edges.tag(s, u).rings == [NONE, NONE] {
            continue;
        }
        let h = find_edge(a.mesh, a.vinfo, u, v).ok_or(Error::Internal {
            what: "edge table out of step with the mesh",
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
    // Outside every ring; with the hull as the boundary, nothing inside it is outside.
    if norm == 0 && offset == 0 {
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
pub(crate) fn regions(
    a: &mut Arenas,
    options: &Options,
    hull_is_domain: bool,
    out: &mut Sink,
    observer: &dyn Observer,
) -> Result<Found, Error> {
    flag_ring_edges(a)?;
    let offset = i32::from(hull_is_domain);
    let keep = options.keep_islets;
    a.marks.clear_all();
    a.kept.clear_all();
    mark_ghosts(a.mesh, a.marks);
    observer.phase(Phase::Output);

    let mut walk = Walk {
        options,
        offset,
        keep,
        stack: options.search_stack.get(),
        out,
        state: State {
            removed: 0,
            islets: 0,
            written: 0,
            capacity_short: false,
        },
        pending: heapless::Vec::new(),
        overflow: false,
    };
    let mut hull_cursor = 0usize;
    loop {
        if let Some(seed) = walk.pending.pop() {
            seed_from(a, &mut walk, seed.slot as usize, Some(seed))?;
            continue;
        }
        if walk.overflow {
            walk.overflow = false;
            for s in 0..a.edges.slots() {
                seed_from(a, &mut walk, s, None)?;
            }
            continue;
        }
        // The next faces on the hull, up to a stack's worth, from where the last stopped.
        let mut chunk: heapless::Vec<(u32, Wind), DEFAULT_STACK> = heapless::Vec::new();
        let (mut k, mut next) = (0usize, hull_cursor);
        {
            let (mesh, edges, marks) = (&*a.mesh, &*a.edges, &*a.marks);
            for_each_hull_edge(mesh, |e| {
                k += 1;
                if k <= hull_cursor || chunk.len() >= walk.stack || chunk.is_full() {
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
            face(a, &mut walk, r, w, OUTSIDE)?;
        }
    }
    let state = walk.state;
    let written = match walk.out {
        Sink::Domain => 0,
        Sink::Packed(_) => pack(a.mesh, a.kept.indices(true, a.mesh.triangles)),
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
    Ok(Found {
        removed: state.removed,
        islets: state.islets,
        written,
    })
}

/// A ring edge whose far side waits to be flooded, with what the face that passed its
/// winding numbers across knew: its innermost ring and the one around that.
#[derive(Clone, Copy)]
struct Seed {
    slot: u32,
    region: u32,
    parent: u32,
}

/// Where a face was entered from: that face's innermost ring and the one around it, and
/// the ring crossed (with its inside towards that face), or `NONE`s when not known.
#[derive(Clone, Copy)]
struct Origin {
    region: u32,
    parent: u32,
    crossed: u32,
    known: bool,
}

/// The faces on the hull are entered from outside every ring.
const OUTSIDE: Origin = Origin {
    region: NONE,
    parent: NONE,
    crossed: NONE,
    known: true,
};

/// One run of the phase: what every face's flood reads and updates.
struct Walk<'r, 'o, 'p> {
    options: &'r Options<'p>,
    /// 1 when the hull is the domain's boundary (its outside is depth 0), else 0.
    offset: i32,
    keep: bool,
    /// Entries of the search stack the run may use (`Options::search_stack`).
    stack: usize,
    out: &'r mut Sink<'o>,
    state: State,
    /// Ring edges whose far side waits, up to `stack` of them.
    pending: heapless::Vec<Seed, DEFAULT_STACK>,
    /// Set when a seed did not fit in `pending`: every slot is then scanned again.
    overflow: bool,
}

struct State {
    removed: usize,
    islets: usize,
    written: usize,
    capacity_short: bool,
}

/// Floods the unflooded sides of the ring edge in slot `s` whose winding numbers are known.
fn seed_from(a: &mut Arenas, walk: &mut Walk, s: usize, from: Option<Seed>) -> Result<(), Error> {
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
            // The ring crossed into this side: inside towards the other side.
            let crossed = a.edges.tag(s, a.mesh.org(side)).rings[1];
            let origin = match from {
                Some(seed) => Origin {
                    region: seed.region,
                    parent: seed.parent,
                    crossed,
                    known: true,
                },
                None => Origin {
                    region: NONE,
                    parent: NONE,
                    crossed,
                    known: false,
                },
            };
            face(a, walk, t, w, origin)?;
        }
    }
    Ok(())
}

/// Floods the face of triangle `seed`, whose winding numbers are `w`: writes or removes
/// it, and passes `W` across every ring edge on its border.
fn face(a: &mut Arenas, walk: &mut Walk, seed: u32, w: Wind, origin: Origin) -> Result<(), Error> {
    let (keep, stack) = (walk.keep, walk.stack);
    let (state, pending, overflow) = (&mut walk.state, &mut walk.pending, &mut walk.overflow);
    if a.marks.get(seed) {
        return Ok(());
    }
    let (mut face, land) = classify(w, walk.options, walk.offset);
    let removed = face.depth < 0 || (!land && !keep);
    let islet = face.depth >= 0 && !land;
    let start = state.written;
    let pushed_from = pending.len();
    // The innermost ring on the border: (W beyond it, ring), largest W then smallest ring.
    let mut inner: Option<(bool, i32, core::cmp::Reverse<u32>)> = None;
    // Else a ring without an inside side on the border, else any ring on it.
    let mut fallback = [NONE; 2];
    let nonsimple = a.nonsimple;
    let mut error = None;
    let edges = &mut *a.edges;
    let kept_bits = &mut *a.kept;
    let mut pack = matches!(walk.out, Sink::Packed(_) | Sink::Domain);
    let mut arrays = match &mut *walk.out {
        Sink::Arrays(o) => Some(o),
        Sink::Packed(_) | Sink::Domain => None,
    };
    let mut written = state.written;
    let mut short = state.capacity_short;
    let mut faces = a.faces.as_deref_mut();
    let id = faces.as_deref_mut().map(|f| f.open());
    let count = flood(
        stack,
        a.mesh,
        a.marks,
        a.spill,
        seed,
        |m: &Mesh, e| m.is_ring(e),
        |m: &Mesh, t| {
            if let (Some(f), Some(id)) = (faces.as_deref_mut(), id) {
                f.put(t, id);
            }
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
                    let seed = Seed {
                        slot: s as u32,
                        region: NONE,
                        parent: NONE,
                    };
                    if pending.len() >= stack || pending.push(seed).is_err() {
                        *overflow = true;
                    }
                }
                // The face is on the left of `e`: the rings with their inside there (a
                // ring that crosses itself or passes a point twice has no inside side;
                // it only names a face bounded by no other ring).
                let rings = edges.tag(s, from).rings;
                for r in rings {
                    if r == NONE {
                        continue;
                    }
                    if nonsimple.get(r as usize) != Some(&0) {
                        fallback[0] = fallback[0].min(r);
                    }
                    fallback[1] = fallback[1].min(r);
                }
                let ring = rings[0];
                if ring != NONE && nonsimple.get(ring as usize) == Some(&0) {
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
                    emit_vertices(m, o, written, t);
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
    // The face's innermost ring: a ring on its border it lies inside of; else, entered
    // from a known face, that face's innermost ring (or, when the face left it, the one
    // around it); else a ring on the border.
    let simple = |r: u32| nonsimple.get(r as usize) == Some(&0);
    let inherited = match origin {
        o if !o.known || o.region == NONE => None,
        // Left the origin's innermost ring: the one around it, when known.
        o if o.region == o.crossed && simple(o.crossed) => {
            (o.parent != NONE).then_some((o.parent, NONE))
        }
        o if o.crossed == NONE || simple(o.crossed) => Some((o.region, o.parent)),
        _ => None,
    };
    let (innermost, parent) = match (inner, inherited) {
        (Some((true, _, r)), _) => (r.0, origin.region),
        (_, Some(x)) => x,
        (Some((_, _, r)), _) => (r.0, NONE),
        _ if fallback[0] != NONE => (fallback[0], NONE),
        _ => (fallback[1], NONE),
    };
    for seed in &mut pending[pushed_from..] {
        seed.region = innermost;
        seed.parent = parent;
    }
    if islet {
        state.islets += count;
        if !removed {
            face.region = innermost.wrapping_add(1);
        }
    }
    if let (false, Sink::Arrays(o)) = (removed, &mut *walk.out) {
        let end = state.written.min(room(o));
        fill_face(o, start.min(end)..end, face);
    }
    if let (Some(f), Some(id)) = (a.faces.as_deref_mut(), id) {
        f.record(id, face, !removed, islet);
    }
    Ok(())
}
