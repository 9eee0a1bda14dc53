//! Phase 7: the output. Kept triangles go counter-clockwise, by input index, into the
//! caller's arrays with their region id and depth, or packed over the front of the
//! workspace (delete mode without regions).

use crate::classify::land;
use crate::error::Error;
use crate::output::Output;
use crate::topo::bits::Bits;
use crate::topo::mesh::Mesh;

/// What a classification found, in triangles.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Found {
    /// Of the convex hull, removed (outside the rings, or in islets).
    pub(crate) removed: usize,
    /// Inside islets (removed, or kept with a region id).
    pub(crate) islets: usize,
    /// Written to the output.
    pub(crate) written: usize,
}

/// What to do with a face.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) struct Face {
    /// Depth of the face (`-1` outside).
    pub(crate) depth: i64,
    /// Region id (0 land, `r + 1` islet ring `r`).
    pub(crate) region: u32,
}

/// Land outside every islet: depth 0, region 0.
pub(crate) const LAND: Face = Face {
    depth: 0,
    region: 0,
};

impl Face {
    pub(crate) fn removed(&self, keep: bool) -> bool {
        self.depth < 0 || (!keep && self.depth % 2 == 1)
    }
}

/// Where the kept triangles go.
pub(crate) enum Sink<'o> {
    /// The caller's arrays.
    Arrays(Output<'o>),
    /// Packed at the front of the workspace, over the half-edge arena (which starts it),
    /// by the last pass of delete mode: triangle `i` in words `3i .. 3i + 3`. Only for
    /// delete mode without regions or depths, where the kept triangles are written in
    /// arena order, so triangle `t` is read before its words are overwritten (see
    /// [`Mesh::pack`]). Made only by the `Vec` API (feature `alloc`).
    #[cfg_attr(not(feature = "alloc"), allow(dead_code))]
    Packed(&'o mut [crate::output::Steiner]),
    /// Nothing written: the classification only marks the kept triangles (the domain
    /// that refinement works in).
    #[cfg_attr(not(feature = "refine"), allow(dead_code))]
    Domain,
}

impl<'o> Sink<'o> {
    /// Takes the array for added points out of the sink (empty when there is none).
    pub(crate) fn take_added(&mut self) -> &'o mut [crate::output::Steiner] {
        match self {
            Sink::Arrays(o) => o.steiner.take().unwrap_or(&mut []),
            Sink::Packed(s) => core::mem::take(s),
            Sink::Domain => &mut [],
        }
    }

    pub(crate) fn arrays(&mut self) -> Result<&mut Output<'o>, Error> {
        match self {
            Sink::Arrays(o) => Ok(o),
            Sink::Packed(_) | Sink::Domain => Err(Error::Internal {
                what: "packed output in keep mode",
            }),
        }
    }

    pub(crate) fn wants_faces(&self) -> bool {
        matches!(self, Sink::Arrays(o) if o.depths.is_some() || o.regions.is_some())
    }
}

/// The last pass: every triangle no flood has marked, as land, in arena order from
/// output number `written`, on up to `workers` threads (feature `parallel`; the same
/// output, [`land`]). Returns the new count.
pub(crate) fn write_land(
    mesh: &mut Mesh,
    marks: &Bits,
    out: &mut Sink,
    written: usize,
    workers: usize,
) -> Result<usize, Error> {
    let parts = land::parts(workers, mesh.triangles);
    land_in_parts(mesh, marks, out, written, parts)
}

/// [`write_land`] on `parts` threads.
fn land_in_parts(
    mesh: &mut Mesh,
    marks: &Bits,
    out: &mut Sink,
    written: usize,
    parts: usize,
) -> Result<usize, Error> {
    let failed = Error::Internal {
        what: "a thread of the land pass failed",
    };
    match out {
        Sink::Arrays(o) => {
            let slots = o.triangles.get_mut(written..).unwrap_or_default();
            let n = land::write(mesh, marks.0, slots, parts).ok_or(failed)?;
            fill_face(o, written..written + n, LAND);
            Ok(written + n)
        }
        Sink::Domain => Ok(written),
        Sink::Packed(_) => {
            debug_assert_eq!(written, 0);
            land::pack(mesh, marks.0, parts).ok_or(failed)
        }
    }
}

/// Gives output triangles `run` (written by [`emit_vertices`]) the region and depth of
/// `face`.
pub(crate) fn fill_face(out: &mut Output, run: core::ops::Range<usize>, face: Face) {
    if let Some(r) = out.regions.as_deref_mut() {
        r[run.clone()].fill(face.region);
    }
    if let Some(d) = out.depths.as_deref_mut() {
        d[run].fill(face.depth.max(0) as u32);
    }
}

/// Writes triangle `t`'s vertices as output number `i`; its region and depth follow with
/// the rest of its face's ([`fill_face`]).
#[inline(always)]
pub(crate) fn emit_vertices(mesh: &Mesh, out: &mut Output, i: usize, t: u32) {
    out.triangles[i] = mesh.vertices(t);
}

/// Writes triangle `t` as output number `i`, with the region and depth of `face`.
#[cfg_attr(not(feature = "resolve"), allow(dead_code))]
pub(crate) fn emit(mesh: &Mesh, out: &mut Output, i: usize, t: u32, face: Face) {
    emit_vertices(mesh, out, i, t);
    fill_face(out, i..i + 1, face);
}

/// Packs triangles `ts`, in increasing order, over the front of the arena
/// ([`Sink::Packed`], see [`Mesh::pack`]); returns how many.
#[cfg_attr(not(feature = "resolve"), allow(dead_code))]
pub(crate) fn pack(mesh: &mut Mesh, ts: impl Iterator<Item = u32>) -> usize {
    let mut i = 0;
    for t in ts {
        mesh.pack(i, t);
        i += 1;
    }
    i
}

pub(crate) fn check_room(out: &Sink, needed: usize) -> Result<(), Error> {
    // Packed: the arena holds 12 words per point, the output at most 6.
    let Sink::Arrays(out) = out else {
        return Ok(());
    };
    let got = room(out);
    if needed > got {
        return Err(Error::OutputTooSmall { needed, got });
    }
    Ok(())
}

/// Triangles the output arrays hold (the shortest of them).
pub(crate) fn room(o: &Output) -> usize {
    let mut got = o.triangles.len();
    if let Some(r) = o.regions.as_deref() {
        got = got.min(r.len());
    }
    if let Some(d) = o.depths.as_deref() {
        got = got.min(d.len());
    }
    got
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::build::delaunay;
    use std::vec;
    use std::vec::Vec;

    /// The land pass before it went a word of marks at a time: every triangle, one by one,
    /// unless marked (the reference the fast pass must match; land's region and depth
    /// are 0).
    fn reference(mesh: &Mesh, marks: &Bits) -> Vec<[u32; 3]> {
        (0..mesh.triangles)
            .filter(|&t| !marks.get(t))
            .map(|t| {
                let b = 3 * t;
                [mesh.org(b), mesh.org(b + 1), mesh.org(b + 2)]
            })
            .collect()
    }

    fn next(seed: &mut u64) -> u64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *seed >> 16
    }

    /// Every triangle no flood marked, in arena order, as the reference wrote them: in
    /// arrays after earlier output (with and without regions and depths) and packed over
    /// the arena, for marks in runs of whole words, single bits and the hull's ghosts.
    #[test]
    fn land_pass_writes_what_the_reference_writes() {
        let mut seed = 7u64;
        let n = 700;
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|_| {
                [
                    (next(&mut seed) % 1000) as f64,
                    (next(&mut seed) % 1000) as f64,
                ]
            })
            .collect();
        let mut he = vec![[0u32; 2]; 6 * n];
        let mut vinfo = vec![0u32; n];
        delaunay::sort_order(&pts[..], he.as_flattened_mut());
        let mut mesh = Mesh::new(&mut he);
        delaunay::build(&pts, &mut mesh, &mut vinfo, &crate::output::Quiet).unwrap();
        let slots = mesh.triangles as usize;
        let mut words = vec![0u32; slots.div_ceil(32) + 1];
        for round in 0..40 {
            for w in words.iter_mut() {
                *w = match (round + next(&mut seed) as usize) % 5 {
                    0 => 0,
                    1 => u32::MAX,
                    2 => 1 << (next(&mut seed) % 32),
                    3 => !(1 << (next(&mut seed) % 32)),
                    _ => next(&mut seed) as u32,
                };
            }
            let mut marks = Bits(&mut words);
            if round == 0 {
                marks.clear_all();
            }
            crate::topo::flood::mark_ghosts(&mesh, &mut marks);
            let want = reference(&mesh, &marks);
            let before = 5;
            for (workers, faces) in WORKERS.iter().flat_map(|&w| [(w, false), (w, true)]) {
                let (mut tris, mut regions, mut depths) = (
                    vec![[9; 3]; slots + 8],
                    vec![9; slots + 8],
                    vec![9; slots + 8],
                );
                let mut out = Sink::Arrays(Output {
                    triangles: &mut tris,
                    regions: faces.then_some(&mut regions[..]),
                    depths: faces.then_some(&mut depths[..]),
                    steiner: None,
                });
                let end = land_in_parts(&mut mesh, &marks, &mut out, before, workers).unwrap();
                assert_eq!(end, before + want.len());
                assert_eq!(&tris[before..end], &want[..]);
                assert!(tris[..before]
                    .iter()
                    .chain(&tris[end..])
                    .all(|t| *t == [9; 3]));
                for a in [&regions, &depths] {
                    let mut untouched = a[..before].iter().chain(&a[end..]);
                    assert!(untouched.all(|&x| x == 9));
                    let land = if faces { 0 } else { 9 };
                    assert!(a[before..end].iter().all(|&x| x == land));
                }
            }
            for &workers in WORKERS {
                let mut copy = vec![[0u32; 2]; 6 * n];
                let mut packed = mesh.copy_into(&mut copy);
                let count =
                    land_in_parts(&mut packed, &marks, &mut Sink::Packed(&mut []), 0, workers)
                        .unwrap();
                assert_eq!(count, want.len());
                assert_eq!(&copy.as_flattened()[..3 * count], want.as_flattened());
            }
        }
    }

    /// The thread counts the land pass is tested with.
    #[cfg(feature = "parallel")]
    const WORKERS: &[usize] = &[1, 2, 3, 5];
    #[cfg(not(feature = "parallel"))]
    const WORKERS: &[usize] = &[1];
}
