//! Structs that grow without a new SONAME: each begins with `size_t struct_size`, which
//! the caller sets to `sizeof` of the struct as its header declares it (the header's
//! `islets_*_init` functions do). The rule, the same for every such struct:
//!
//! * `struct_size` below the struct's `ISLETS_*_MIN_SIZE` (0 among them: a struct that was
//!   never initialised) or above [`ISLETS_STRUCT_SIZE_MAX`] is `ISLETS_STRUCT_SIZE`,
//!   naming the field (`"options->struct_size"`), `needed` the least size accepted and
//!   `got` the one given;
//! * from an older header (smaller than this library's struct): the library reads, or
//!   writes, only the bytes below `struct_size`; the fields past it take their default,
//!   which for every field is its zero value;
//! * from a newer header (larger): the bytes past this library's struct are the fields it
//!   does not know. In a struct the caller fills in (`islets_input`, `islets_options`,
//!   `islets_output`) they must be zero, their fields' defaults, else the call fails with
//!   `ISLETS_STRUCT_SIZE` (a field set that this library would ignore); in a struct the
//!   library fills in (`islets_summary`) it writes them as zeros.
//!
//! A struct grows only at its end, at or after its previous size, with no padding, and
//! every field's zero value is its default: so a zeroed struct with `struct_size` set is
//! the defaults in every version, and an older caller's missing fields mean what they
//! would have meant had it set them to zero.

use core::ffi::CStr;
use core::mem::{align_of, size_of};

use crate::detail::Failure;
use crate::status::islets_status::*;

/// The largest `struct_size` accepted: a larger value is taken for a struct that was never
/// initialised, and its memory is not read.
pub const ISLETS_STRUCT_SIZE_MAX: usize = 4096;

/// A C struct that begins with `size_t struct_size`.
///
/// # Safety
/// The implementor must be `#[repr(C)]`, begin with a `usize` field, have no padding, and
/// be made of integers, floating-point numbers and raw pointers only, so that every byte
/// pattern (all zeros among them) is a valid value.
pub(crate) unsafe trait Extensible: Copy {
    /// The smallest `struct_size` accepted (`ISLETS_*_MIN_SIZE`).
    const MIN_SIZE: usize;
    /// The C type's name, for messages.
    const TYPE: &'static str;
}

/// A value of `T` with every byte zero: every field at its default.
pub(crate) fn zeroed<T: Extensible>() -> T {
    // SAFETY: all-zero bytes are a valid `T` (the `Extensible` contract).
    unsafe { core::mem::zeroed() }
}

/// The `ISLETS_STRUCT_SIZE` failure of `struct_size` (`field`), with `why`.
fn bad_size<T: Extensible>(
    field: &'static CStr,
    struct_size: usize,
    why: core::fmt::Arguments<'_>,
) -> Failure {
    let mut f = Failure::argument(ISLETS_STRUCT_SIZE, field, "");
    f.detail.needed = T::MIN_SIZE;
    f.detail.got = struct_size;
    f.message(format_args!(
        "{}: {struct_size} {why}",
        field.to_str().unwrap_or("struct_size")
    ));
    f
}

/// Checks that `ptr` (non-NULL) is aligned for `T` and reads its `struct_size`, which must
/// be between `T::MIN_SIZE` and [`ISLETS_STRUCT_SIZE_MAX`]. `name` is the argument
/// (`"options"`), `field` its `struct_size` (`"options->struct_size"`).
///
/// # Safety
/// `ptr` must be NULL or valid for reading a `usize` at its start.
unsafe fn struct_size<T: Extensible>(
    ptr: *const T,
    name: &'static CStr,
    field: &'static CStr,
) -> Result<usize, Failure> {
    if ptr.is_null() {
        return Err(Failure::argument(ISLETS_NULL_ARGUMENT, name, "is NULL"));
    }
    if !(ptr as usize).is_multiple_of(align_of::<T>()) {
        let mut f = Failure::argument(ISLETS_MISALIGNED, name, "");
        f.message(format_args!(
            "{}: is not aligned to {} bytes",
            name.to_str().unwrap_or("struct"),
            align_of::<T>()
        ));
        return Err(f);
    }
    // SAFETY: non-NULL and aligned (checked, `T`'s alignment is at least `usize`'s as it
    // begins with one); the caller guarantees the `usize` at its start is readable.
    let size = unsafe { ptr.cast::<usize>().read() };
    if size < T::MIN_SIZE {
        return Err(bad_size::<T>(
            field,
            size,
            format_args!(
                "is below the smallest {} ({} bytes): set it with {}_init or sizeof",
                T::TYPE,
                T::MIN_SIZE,
                T::TYPE
            ),
        ));
    }
    if size > ISLETS_STRUCT_SIZE_MAX {
        return Err(bad_size::<T>(
            field,
            size,
            format_args!(
                "is above ISLETS_STRUCT_SIZE_MAX ({ISLETS_STRUCT_SIZE_MAX}): set it with {}_init \
                 or sizeof",
                T::TYPE
            ),
        ));
    }
    Ok(size)
}

/// Reads a struct the caller filled in: NULL gives `None`; otherwise its `struct_size` is
/// checked, the bytes below it (at most `size_of::<T>()`) are read over a zeroed `T`, and
/// the bytes past `size_of::<T>()` (a newer header's fields) must be zero.
///
/// # Safety
/// `ptr` must be NULL or valid for reading `struct_size` bytes (the value at its start,
/// when that passes the checks above).
pub(crate) unsafe fn read_in<T: Extensible>(
    ptr: *const T,
    name: &'static CStr,
    field: &'static CStr,
) -> Result<Option<T>, Failure> {
    if ptr.is_null() {
        return Ok(None);
    }
    // SAFETY: non-NULL, and its first `usize` is readable (caller contract).
    let size = unsafe { struct_size(ptr, name, field)? };
    let ours = size_of::<T>();
    let mut value = zeroed::<T>();
    // SAFETY: the caller's struct is readable for `size` bytes and ours is `ours` bytes
    // long, so `min(size, ours)` bytes can be copied; every byte pattern is a valid `T`
    // (the `Extensible` contract); the two do not overlap (ours is a local).
    unsafe {
        core::ptr::copy_nonoverlapping(
            ptr.cast::<u8>(),
            (&mut value as *mut T).cast::<u8>(),
            size.min(ours),
        );
    }
    if size > ours {
        // SAFETY: the caller's struct is readable for `size` bytes (caller contract), so
        // its bytes from `ours` to `size` are.
        let newer = unsafe { core::slice::from_raw_parts(ptr.cast::<u8>().add(ours), size - ours) };
        if let Some(at) = newer.iter().position(|&b| b != 0) {
            let mut f = bad_size::<T>(
                field,
                size,
                format_args!(
                    "is from a newer islets.h: byte {} is not zero, a field this library \
                     (islets {}, {} of {ours} bytes) does not know",
                    ours + at,
                    env!("CARGO_PKG_VERSION"),
                    T::TYPE
                ),
            );
            f.detail.needed = ours;
            return Err(f);
        }
    }
    Ok(Some(value))
}

/// A struct the library fills in, checked before the call's work: its `struct_size`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Out<T> {
    ptr: *mut T,
    size: usize,
}

impl<T: Extensible> Out<T> {
    /// Checks `ptr`: non-NULL, aligned, a `struct_size` in range.
    ///
    /// # Safety
    /// `ptr` must be NULL or valid for reading and writing `struct_size` bytes, during
    /// the lifetime of the result.
    pub(crate) unsafe fn new(
        ptr: *mut T,
        name: &'static CStr,
        field: &'static CStr,
    ) -> Result<Out<T>, Failure> {
        // SAFETY: NULL or readable (caller contract).
        let size = unsafe { struct_size(ptr.cast_const(), name, field)? };
        Ok(Out { ptr, size })
    }

    /// Writes `value` past `struct_size` and below the caller's `struct_size`, and zeros
    /// past this library's struct (the fields of a newer header it does not know). The
    /// caller's `struct_size` stays as it was.
    pub(crate) fn write(self, value: &T) {
        let ours = size_of::<T>();
        let head = size_of::<usize>();
        // SAFETY: `Out::new`'s caller guaranteed `ptr` valid for writing `size` bytes;
        // `value` is `ours` bytes long; the ranges written lie below `size`, and ours is a
        // separate value.
        unsafe {
            let dst = self.ptr.cast::<u8>();
            let src = (value as *const T).cast::<u8>();
            core::ptr::copy_nonoverlapping(
                src.add(head),
                dst.add(head),
                self.size.min(ours) - head,
            );
            if self.size > ours {
                core::ptr::write_bytes(dst.add(ours), 0, self.size - ours);
            }
        }
    }
}

/// Asserts at compile time that a struct has no padding: its size is the sum of its
/// fields' sizes.
macro_rules! no_padding {
    ($ty:ty { $($field:ident),+ $(,)? }) => {
        const _: () = {
            let fields = 0 $(+ {
                const fn size<T>(_: *const T) -> usize { core::mem::size_of::<T>() }
                let u = core::mem::MaybeUninit::<$ty>::uninit();
                // SAFETY: only the field's address is taken, never read.
                size(unsafe { &raw const (*u.as_ptr()).$field })
            })+;
            assert!(fields == core::mem::size_of::<$ty>(), "padding in an extensible struct");
        };
    };
}
pub(crate) use no_padding;

#[cfg(test)]
mod tests {
    use super::*;

    #[repr(C)]
    #[derive(Clone, Copy, Debug, PartialEq)]
    struct Two {
        struct_size: usize,
        a: u32,
        b: u32,
        c: usize,
    }
    no_padding!(Two {
        struct_size,
        a,
        b,
        c
    });

    // SAFETY: `repr(C)`, begins with a `usize`, no padding, integers only.
    unsafe impl Extensible for Two {
        const MIN_SIZE: usize = 16;
        const TYPE: &'static str = "two";
    }

    fn read(bytes: &[usize]) -> Result<Option<Two>, Failure> {
        // SAFETY: `bytes` is readable for its length, which the tests set as struct_size.
        unsafe { read_in(bytes.as_ptr().cast::<Two>(), c"two", c"two->struct_size") }
    }

    #[test]
    fn an_older_struct_reads_its_bytes_and_defaults_the_rest() {
        assert_eq!(
            read(&[24, 7 | 9 << 32, 5]).unwrap(),
            Some(Two {
                struct_size: 24,
                a: 7,
                b: 9,
                c: 5
            })
        );
        // 16 bytes: `c` is past it, and 0 whatever lies there.
        assert_eq!(
            read(&[16, 7 | 9 << 32, 5]).unwrap(),
            Some(Two {
                struct_size: 16,
                a: 7,
                b: 9,
                c: 0
            })
        );
    }

    #[test]
    fn null_is_none() {
        // SAFETY: NULL.
        let r = unsafe { read_in::<Two>(core::ptr::null(), c"two", c"two->struct_size") };
        assert_eq!(r.unwrap(), None);
    }

    #[test]
    fn a_size_out_of_range_names_the_field() {
        for size in [0, 8, 15, ISLETS_STRUCT_SIZE_MAX + 1, usize::MAX] {
            let (s, arg, msg) = read(&[size, 0, 0]).unwrap_err().parts();
            assert_eq!(
                (s, arg.as_str()),
                (ISLETS_STRUCT_SIZE, "two->struct_size"),
                "{size}"
            );
            assert!(
                msg.starts_with(&format!("two->struct_size: {size} is ")),
                "{msg}"
            );
        }
        let f = read(&[3, 0, 0]).unwrap_err();
        assert_eq!((f.detail.needed, f.detail.got), (16, 3));
    }

    #[test]
    fn a_newer_struct_is_accepted_when_its_unknown_bytes_are_zero() {
        assert_eq!(
            read(&[40, 1, 2, 0, 0]).unwrap(),
            Some(Two {
                struct_size: 40,
                a: 1,
                b: 0,
                c: 2
            })
        );
        let f = read(&[40, 1, 2, 0, 1 << 8]).unwrap_err();
        let (s, arg, msg) = f.parts();
        assert_eq!((s, arg.as_str()), (ISLETS_STRUCT_SIZE, "two->struct_size"));
        assert!(msg.contains("newer islets.h: byte 33 is not zero"), "{msg}");
        assert_eq!((f.detail.needed, f.detail.got), (24, 40));
    }

    #[test]
    fn a_misaligned_struct_is_refused_before_it_is_read() {
        let bytes = [0usize; 4];
        // SAFETY: the pointer is misaligned, which is refused before anything is read.
        let r = unsafe {
            read_in(
                bytes.as_ptr().cast::<u8>().add(1).cast::<Two>(),
                c"two",
                c"two->struct_size",
            )
        };
        assert_eq!(r.unwrap_err().parts().0, ISLETS_MISALIGNED);
    }

    #[test]
    fn a_write_stops_at_the_callers_size_and_zeros_what_it_does_not_know() {
        let value = Two {
            struct_size: 24,
            a: 1,
            b: 2,
            c: 3,
        };
        for (size, want) in [
            (16, [16, 1 | 2usize << 32, 99, 99, 99]),
            (24, [24, 1 | 2usize << 32, 3, 99, 99]),
            (40, [40, 1 | 2usize << 32, 3, 0, 0]),
        ] {
            let mut buf = [size, 99, 99, 99, 99];
            // SAFETY: `buf` is readable and writable for 40 bytes.
            let out =
                unsafe { Out::new(buf.as_mut_ptr().cast::<Two>(), c"two", c"two->struct_size") };
            out.unwrap().write(&value);
            assert_eq!(buf, want, "{size}");
        }
        let mut small = [4usize, 0];
        // SAFETY: readable for its first word, which is refused.
        let r = unsafe {
            Out::new(
                small.as_mut_ptr().cast::<Two>(),
                c"two",
                c"two->struct_size",
            )
        };
        assert_eq!(r.unwrap_err().parts().0, ISLETS_STRUCT_SIZE);
    }
}
