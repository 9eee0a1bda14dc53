//! `islets_steiner`: a point added where constraints cross or by quality refinement, for
//! C callers.
//!
//! It has the layout of the core's `#[repr(C)] islets::Steiner` (`point: [f64; 2]`,
//! `z: f64`, `segments: [u32; 2]`), checked field by field at compile time below, so a
//! caller's `islets_steiner` array is handed to the core as `&mut [Steiner]` in place:
//! the firmware path needs no second buffer and no copy.

use core::mem::{align_of, offset_of, size_of};

use islets::Steiner;

/// A point the library added: where two constraint segments cross, or by quality
/// refinement (`islets_options.min_angle`, `max_area`; after the crossings' points).
/// Output only. Added point `k` is vertex `n_points + k` of the output triangles.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct islets_steiner {
    /// x: at a crossing, of the exact intersection, rounded once to a double.
    pub x: f64,
    /// y: at a crossing, of the exact intersection, rounded once to a double.
    pub y: f64,
    /// The height, or NaN when `islets_input.z` is NULL: at a crossing, interpolated
    /// along `segment0` (the constraint embedded first); a refinement point's lies on the
    /// surface of the mesh before refinement.
    pub z: f64,
    /// The first input segment the point lies on, by global segment number: the entry
    /// index in `ring_indices` of the segment's first vertex, or `n_ring_indices` plus
    /// the entry index in `breakline_indices`. `ISLETS_NO_INDEX` for a refinement point
    /// on no input segment (inside the domain, or on a convex-hull edge that is no input
    /// segment).
    pub segment0: u32,
    /// The second input segment the point lies on (numbered as `segment0`) at a crossing;
    /// `ISLETS_NO_INDEX` for a refinement point.
    pub segment1: u32,
}

// The two structs must agree byte for byte: the casts in `as_core` and `from_core` rely
// on it.
const _: () = {
    assert!(size_of::<islets_steiner>() == size_of::<Steiner>());
    assert!(align_of::<islets_steiner>() == align_of::<Steiner>());
    assert!(offset_of!(islets_steiner, x) == offset_of!(Steiner, point));
    assert!(offset_of!(islets_steiner, y) == offset_of!(Steiner, point) + size_of::<f64>());
    assert!(offset_of!(islets_steiner, z) == offset_of!(Steiner, z));
    assert!(offset_of!(islets_steiner, segment0) == offset_of!(Steiner, segments));
    assert!(
        offset_of!(islets_steiner, segment1) == offset_of!(Steiner, segments) + size_of::<u32>()
    );
};

/// The caller's array as the core's type, in place.
pub(crate) fn as_core(s: &mut [islets_steiner]) -> &mut [Steiner] {
    // SAFETY: `islets_steiner` and `Steiner` have the same size, alignment and field
    // offsets (asserted above), and both are plain `f64`/`u32` data for which every bit
    // pattern is valid; the new slice covers exactly the same memory and borrows it for
    // as long as `s` did.
    unsafe { core::slice::from_raw_parts_mut(s.as_mut_ptr().cast::<Steiner>(), s.len()) }
}

/// The core's added points as the C type, in place.
pub(crate) fn from_core(s: &[Steiner]) -> &[islets_steiner] {
    // SAFETY: as in `as_core`, the layouts are identical and every bit pattern valid.
    unsafe { core::slice::from_raw_parts(s.as_ptr().cast::<islets_steiner>(), s.len()) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_land_where_the_core_puts_them() {
        let mut c = [islets_steiner::default(); 2];
        as_core(&mut c)[1] = Steiner {
            point: [1.5, -2.0],
            z: 7.0,
            segments: [3, 9],
        };
        assert_eq!(
            c[1],
            islets_steiner {
                x: 1.5,
                y: -2.0,
                z: 7.0,
                segment0: 3,
                segment1: 9
            }
        );
        let core = [Steiner {
            point: [0.25, 4.0],
            z: f64::NAN,
            segments: [0, 1],
        }];
        let back = from_core(&core);
        assert_eq!((back[0].x, back[0].y, back[0].segment1), (0.25, 4.0, 1));
        assert!(back[0].z.is_nan());
    }
}
