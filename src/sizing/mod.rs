//! How much memory a run needs, and the room for added points: the workspace's layout
//! ([`workspace_words`], exact), the output's size ([`max_triangles`]) and, for the entry
//! points that allocate, the room for added points ([`first_room`], [`next_room`]) with
//! the one retry loop over it ([`with_room`]), which [`triangulate`](crate::triangulate),
//! the C ABI and the Python binding share.
//!
//! The room has two parts (docs/memory.md): [`Options::steiner_capacity`], every added
//! point, and of it [`Options::crossing_capacity`], the points crossings may add. A point
//! of room costs the arenas about 60 bytes (130 with refinement's); a point of crossing
//! room about 270 more, for the edge table entries of the pieces it cuts a segment into.

#[cfg(feature = "alloc")]
pub(crate) mod estimate;
pub(crate) mod layout;
mod room;

use crate::error::Error;
use crate::input::Input;
use crate::options::Options;

pub use layout::{max_triangles, MAX_POINTS};
#[cfg(feature = "alloc")]
pub use room::{
    crossing_capacity_for, crossing_guess, first_room, next_room, steiner_capacity_for,
};
pub use room::{next_steiner_capacity, refinement_estimate};

/// Words (`u32`) of workspace [`triangulate_into`](crate::triangulate_into) needs for
/// `input` with `options`. Exact: it uses all of it.
pub fn workspace_words(input: &Input<'_>, options: &Options<'_>) -> Result<usize, Error> {
    options.check()?;
    Ok(layout::Layout::for_input(input, options)?.total)
}

/// [`workspace_words`] in bytes.
pub fn workspace_bytes(input: &Input<'_>, options: &Options<'_>) -> Result<usize, Error> {
    Ok(workspace_words(input, options)? * 4)
}

/// Words of workspace for `n_points` points and `n_segment_entries` polyline vertex
/// entries ([`Input::segment_entries`]) with the default [`Options`]: crossings resolved
/// with no room for added points (without feature `resolve`, refused: no edge table). For
/// a buffer sized before the input is known; for other options use [`workspace_words`].
pub fn workspace_words_bound(n_points: usize, n_segment_entries: usize) -> Result<usize, Error> {
    let topology = layout::topology(&Options::DEFAULT);
    Ok(layout::Layout::new(n_points, n_segment_entries, 0, 0, topology)?.total)
}

/// [`workspace_words_bound`] in bytes.
pub fn workspace_bytes_bound(n_points: usize, n_segment_entries: usize) -> Result<usize, Error> {
    Ok(workspace_words_bound(n_points, n_segment_entries)? * 4)
}

/// The retry loop of the entry points that allocate: runs `attempt` with the room
/// [`first_room`] gives, and again with [`next_room`]'s while it fails with
/// [`Error::SteinerCapacity`]; returns its first other result, or that error once the
/// room cannot grow. `attempt` sizes its memory from the options it is given
/// ([`workspace_words`], [`max_triangles`] of the points plus
/// [`Options::steiner_capacity`]).
#[cfg(feature = "alloc")]
pub fn with_room<'a, T>(
    input: &Input<'_>,
    options: &Options<'a>,
    mut attempt: impl FnMut(&Options<'a>) -> Result<T, Error>,
) -> Result<T, Error> {
    let mut options = first_room(input, options);
    loop {
        match attempt(&options) {
            Err(e @ Error::SteinerCapacity { .. }) => {
                options = next_room(input, &options).ok_or(e)?;
            }
            r => return r,
        }
    }
}
