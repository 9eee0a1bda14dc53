//! The two entry points: [`triangulate`] (allocating) and [`triangulate_into`] (all
//! memory the caller's).

use crate::classify::emit::Sink;
use crate::error::Error;
use crate::input::Input;
use crate::options::Options;
#[cfg(feature = "alloc")]
use crate::output::Mesh;
use crate::output::{Output, Summary};
use crate::pipeline;
#[cfg(feature = "alloc")]
use crate::sizing::{self, layout};

/// Triangulates `input` entirely inside `workspace` (at least
/// [`sizing::workspace_words`](crate::sizing::workspace_words) words) and writes the
/// triangles into `out`. On one thread (`options.threads` of 1, one strip of points, or
/// without the `parallel` feature) nothing is allocated; several threads allocate the
/// strips' copies of the points ([`Options::threads`]). On error, `out` may be partly
/// written.
pub fn triangulate_into(
    input: &Input<'_>,
    options: &Options<'_>,
    workspace: &mut [u32],
    out: Output<'_>,
) -> Result<Summary, Error> {
    let threads = match threads_for(options) {
        1 => pipeline::NO_ALLOCATION,
        t => t,
    };
    pipeline::run(input, options, workspace, Sink::Arrays(out), threads)
}

/// Triangulates `input`: sizes the workspace ([`sizing::with_room`]), runs the pipeline in
/// it and returns the triangles in `Vec`s of their own size. With `options.keep_islets` or
/// `options.regions` the mesh has region ids and depths.
#[cfg(feature = "alloc")]
pub fn triangulate(input: &Input<'_>, options: &Options<'_>) -> Result<Mesh, Error> {
    let n = input.points.len();
    if n > layout::MAX_POINTS {
        return Err(Error::TooManyPoints {
            count: n,
            max: layout::MAX_POINTS,
        });
    }
    let with_regions = options.keep_islets || options.regions;
    sizing::with_room(input, options, |sized| {
        triangulate_sized(input, sized, with_regions)
    })
}

/// The threads [`Options::threads`] asks for: `None` is every core the machine reports.
#[cfg(feature = "parallel")]
fn threads_for(options: &Options) -> usize {
    match options.threads {
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        Some(t) => t.get(),
    }
}

/// Without the `parallel` feature, one thread.
#[cfg(not(feature = "parallel"))]
fn threads_for(_: &Options) -> usize {
    1
}

/// One run of [`triangulate`] with the room for added points of `options`.
#[cfg(feature = "alloc")]
fn triangulate_sized(
    input: &Input<'_>,
    options: &Options,
    with_regions: bool,
) -> Result<Mesh, Error> {
    use crate::output::Steiner;
    use alloc::vec;
    let words = sizing::workspace_words(input, options)?;
    let m = layout::steiner_room(options);
    let mut steiner = vec![Steiner::default(); m];
    let threads = threads_for(options);
    if !with_regions {
        // The triangles are packed over the half-edge arena at the front of the
        // workspace, which `front` then copies out (small) or cuts down (large).
        let mut workspace = vec![[0u32; 3]; words.div_ceil(3)];
        let summary = pipeline::run(
            input,
            options,
            &mut workspace.as_flattened_mut()[..words],
            Sink::Packed(&mut steiner),
            threads,
        )?;
        return Ok(Mesh {
            triangles: front(workspace, summary.triangles),
            regions: vec![],
            depths: vec![],
            steiner: cut(steiner, summary.steiner),
            summary,
        });
    }
    let mut workspace = vec![0u32; words];
    let cap = sizing::max_triangles(input.points.len() + m);
    let mut triangles = vec![[0u32; 3]; cap];
    let mut regions = vec![0u32; cap];
    let mut depths = vec![0u32; cap];
    let out = Output {
        triangles: &mut triangles,
        regions: Some(&mut regions[..]),
        depths: Some(&mut depths[..]),
        steiner: Some(&mut steiner),
    };
    let summary = pipeline::run(input, options, &mut workspace, Sink::Arrays(out), threads)?;
    drop(workspace);
    let t = summary.triangles;
    Ok(Mesh {
        triangles: cut(triangles, t),
        regions: cut(regions, t),
        depths: cut(depths, t),
        steiner: cut(steiner, summary.steiner),
        summary,
    })
}

/// Below this size the packed triangles are copied out of the workspace, above it the
/// workspace is cut down in place ([`front`]); glibc's largest dynamic mmap threshold
/// (`DEFAULT_MMAP_THRESHOLD_MAX`, 32 MiB on 64-bit targets, mallopt(3)).
#[cfg(feature = "alloc")]
const COPY_BELOW_BYTES: usize = 32 << 20;

/// The first `len` entries of the workspace `buffer` (the packed triangles), in a `Vec`
/// of their own size. A small workspace is copied from and freed whole, so the allocator
/// keeps its memory for the next call: glibc raises its mmap threshold to a freed
/// mapping's size and serves later ones from its heap, where a workspace cut down in
/// place left each call to map, fault in and unmap fresh pages (of `triangulate` called
/// in a loop: 8% of its time on gshhg_north_america_l, 10% on australia_l refined, 5 to
/// 10% on lakes_n20000_k300 refined). A large one is cut down in place, which keeps the
/// peak at the workspace.
#[cfg(feature = "alloc")]
fn front<T: Clone>(buffer: alloc::vec::Vec<T>, len: usize) -> alloc::vec::Vec<T> {
    if core::mem::size_of_val(buffer.as_slice()) < COPY_BELOW_BYTES {
        return buffer[..len].to_vec();
    }
    cut(buffer, len)
}

/// The first `len` entries of `buffer`, cut down in place (`realloc`, no copy): for
/// arrays beside a workspace that is freed whole.
#[cfg(feature = "alloc")]
fn cut<T>(mut buffer: alloc::vec::Vec<T>, len: usize) -> alloc::vec::Vec<T> {
    buffer.truncate(len);
    buffer.shrink_to_fit();
    buffer
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    #[test]
    fn front_keeps_the_first_entries_in_a_buffer_of_their_size() {
        // One buffer copied out, one (over COPY_BELOW_BYTES) cut down in place.
        for entries in [1_000u32, (COPY_BELOW_BYTES / 4) as u32 + 1_000] {
            let kept = front((0..entries).collect::<Vec<u32>>(), 700);
            assert_eq!(kept, (0..700).collect::<Vec<u32>>(), "{entries} entries");
            assert_eq!(kept.capacity(), 700, "{entries} entries");
        }
    }
}
