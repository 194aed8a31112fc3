//! Objects in caller memory: the capacity presets, the tag every object
//! starts with, and every pointer conversion of the crate (the only
//! `unsafe` code, each block with its `SAFETY:` argument).
//!
//! An object is a `#[repr(C)]` [`Tagged`] value: a header (magic number,
//! object kind, preset) then the kernel value. Each call checks the handle
//! is non-null, aligned and tagged for its kind before it touches the value.
//! The caller's part of the contract, which no check can enforce: a handle
//! points to memory an `*_init` call filled (or to readable memory of at
//! least the header's 8 bytes), not used from two threads at once.

use core::ffi::c_void;
use core::mem::{align_of, size_of};

use crate::status::{gk_error_detail, gk_status};

/// Capacity preset of an object (the kernel's `caps::Small` and
/// `caps::Shipped`). Objects combined in one call must share a preset.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_preset {
    /// 4 contacts, 12 joints, n_g = 8 (a three-finger hand).
    GK_PRESET_SMALL = 1,
    /// 16 contacts, 32 joints, n_g = 8 (the CLI's capacity).
    GK_PRESET_SHIPPED = 2,
}

/// The preset named by a C value.
pub(crate) fn preset(p: u32) -> Result<gk_preset, gk_error_detail> {
    match p {
        1 => Ok(gk_preset::GK_PRESET_SMALL),
        2 => Ok(gk_preset::GK_PRESET_SHIPPED),
        _ => Err(gk_error_detail::of(gk_status::GK_ERR_BAD_ENUM)),
    }
}

/// "gkcapi" tag of an initialised object.
const MAGIC: u32 = 0x676b_6361;

/// The first 8 bytes of every object.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub(crate) struct Header {
    magic: u32,
    kind: u16,
    preset: u16,
}

/// Object kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u16)]
pub(crate) enum Kind {
    Grasp = 1,
    Analyzer = 2,
    Solver = 3,
}

/// An object as it lies in caller memory.
#[repr(C)]
pub struct Tagged<T> {
    header: Header,
    /// The kernel value.
    pub value: T,
}

/// Bytes and alignment an object of type `T` needs.
pub(crate) const fn layout<T>() -> (usize, usize) {
    (size_of::<Tagged<T>>(), align_of::<Tagged<T>>())
}

/// Checks `mem` can hold a `Tagged<T>`: non-null, aligned, `size` large
/// enough (the detail gives the size or alignment needed).
fn check_mem<T>(mem: *mut c_void, size: usize) -> Result<*mut Tagged<T>, gk_error_detail> {
    let (need, align) = layout::<T>();
    if mem.is_null() {
        return Err(gk_error_detail::of(gk_status::GK_ERR_NULL_POINTER));
    }
    if !(mem as usize).is_multiple_of(align) {
        return Err(gk_error_detail::sizes(
            gk_status::GK_ERR_MISALIGNED,
            align,
            mem as usize % align,
        ));
    }
    if size < need {
        return Err(gk_error_detail::sizes(
            gk_status::GK_ERR_BUFFER_TOO_SMALL,
            need,
            size,
        ));
    }
    Ok(mem.cast::<Tagged<T>>())
}

fn header(kind: Kind, preset: gk_preset) -> Header {
    Header {
        magic: MAGIC,
        kind: kind as u16,
        preset: preset as u16,
    }
}

/// Places `make()` into caller memory `mem` of `size` bytes, tagged. For
/// small objects: the value may pass through the stack.
pub(crate) fn place<T>(
    mem: *mut c_void,
    size: usize,
    kind: Kind,
    preset: gk_preset,
    make: impl FnOnce() -> T,
) -> Result<(), gk_error_detail> {
    let p = check_mem::<T>(mem, size)?;
    // SAFETY: `p` is non-null, aligned for `Tagged<T>` and the caller
    // promises `size` writable bytes, at least size_of::<Tagged<T>>(); the
    // write does not read or drop the old contents (the kernel types own no
    // resources).
    unsafe {
        p.write(Tagged {
            header: header(kind, preset),
            value: make(),
        });
    }
    Ok(())
}

/// A kernel type whose `const fn new()` is all-zero bytes (checked for
/// every implementor by `tests_config::new_is_all_zero_bytes` and, in the kernel,
/// by the link check), so it can be placed by zeroing memory in place,
/// never passing through the stack (an analyzer at the shipped capacity is
/// 694 KB).
///
/// # Safety
/// Implement it only for a type whose `new()` is all-zero bytes: zeroed
/// memory must be a valid value, the one `new()` builds.
pub(crate) unsafe trait ZeroNew {}

// SAFETY (all four): their `new()` is all-zero bytes (`new_is_all_zero_bytes`).
unsafe impl ZeroNew for grasp_kernel::Analyzer<grasp_kernel::caps::Small, crate::Scalar> {}
unsafe impl ZeroNew for grasp_kernel::Analyzer<grasp_kernel::caps::Shipped, crate::Scalar> {}
unsafe impl ZeroNew for grasp_kernel::ContactForceSolver<grasp_kernel::caps::Small, crate::Scalar> {}
unsafe impl ZeroNew
    for grasp_kernel::ContactForceSolver<grasp_kernel::caps::Shipped, crate::Scalar>
{
}

/// Places `T::new()` into caller memory by zeroing it in place, tagged.
pub(crate) fn place_zeroed<T: ZeroNew>(
    mem: *mut c_void,
    size: usize,
    kind: Kind,
    preset: gk_preset,
) -> Result<(), gk_error_detail> {
    let p = check_mem::<T>(mem, size)?;
    // SAFETY: as in `place` for the memory; all-zero bytes are `T::new()`
    // (`ZeroNew`), a valid `T`; the header is then written in place.
    unsafe {
        p.cast::<u8>().write_bytes(0, size_of::<Tagged<T>>());
        core::ptr::addr_of_mut!((*p).header).write(header(kind, preset));
    }
    Ok(())
}

/// The body of a `gk_*_init` of a zero-constructed object: `S` at the
/// small preset, `B` at the shipped one, placed in `mem`; `*out` becomes
/// the handle (the address of `mem`).
pub(crate) fn init_zeroed<S: ZeroNew, B: ZeroNew, H>(
    mem: *mut c_void,
    size: usize,
    preset_value: u32,
    kind: Kind,
    out: *mut *mut H,
) -> Result<(), gk_error_detail> {
    let p = preset(preset_value)?;
    check_ptr(out)?;
    match p {
        gk_preset::GK_PRESET_SMALL => place_zeroed::<S>(mem, size, kind, p)?,
        gk_preset::GK_PRESET_SHIPPED => place_zeroed::<B>(mem, size, kind, p)?,
    }
    write(out, mem.cast::<H>())
}

/// Checks a handle is non-null, 8-byte aligned and an initialised object
/// of `kind`; returns its preset.
pub(crate) fn tag(h: *const c_void, kind: Kind) -> Result<gk_preset, gk_error_detail> {
    if h.is_null() {
        return Err(gk_error_detail::of(gk_status::GK_ERR_NULL_POINTER));
    }
    if !(h as usize).is_multiple_of(align_of::<Header>().max(8)) {
        return Err(gk_error_detail::of(gk_status::GK_ERR_MISALIGNED));
    }
    // SAFETY: non-null and aligned; the caller's contract (module docs)
    // gives at least the 8 readable header bytes, all of whose bit patterns
    // are valid `Header`s.
    let header = unsafe { h.cast::<Header>().read() };
    if header.magic != MAGIC || header.kind != kind as u16 {
        return Err(gk_error_detail::of(gk_status::GK_ERR_NOT_INITIALIZED));
    }
    preset(u32::from(header.preset))
        .map_err(|_| gk_error_detail::of(gk_status::GK_ERR_NOT_INITIALIZED))
}

/// The value of a handle already checked by [`tag`] to hold a `T`.
///
/// # Safety
/// [`tag`] returned the preset whose type is `T` for this `h` and `kind`,
/// and no other reference to the object is live.
pub(crate) unsafe fn value_mut<'a, T>(h: *mut c_void) -> &'a mut T {
    // SAFETY: by the contract above the memory holds an initialised,
    // aligned `Tagged<T>` that `place` wrote, borrowed by nobody else.
    unsafe { &mut (*h.cast::<Tagged<T>>()).value }
}

/// Shared form of [`value_mut`].
///
/// # Safety
/// As [`value_mut`], except that other shared references may be live.
pub(crate) unsafe fn value_ref<'a, T>(h: *const c_void) -> &'a T {
    // SAFETY: as in `value_mut`.
    unsafe { &(*h.cast::<Tagged<T>>()).value }
}

/// Checks `p` is non-null and aligned for `T`, and reads it.
pub(crate) fn read<T: Copy>(p: *const T) -> Result<T, gk_error_detail> {
    check_ptr(p)?;
    // SAFETY: non-null and aligned; the caller passes a pointer to a `T`,
    // and every `T` read here (plain C structs of numbers) is valid for any
    // bit pattern.
    Ok(unsafe { p.read() })
}

/// Checks `p` is non-null and aligned for `T`, and writes `v` there.
pub(crate) fn write<T>(p: *mut T, v: T) -> Result<(), gk_error_detail> {
    check_ptr(p)?;
    // SAFETY: non-null and aligned; the caller passes a writable `T`; the
    // old value is not read or dropped.
    unsafe { p.write(v) };
    Ok(())
}

/// Checks `p` is non-null and aligned for `T`.
pub(crate) fn check_ptr<T>(p: *const T) -> Result<(), gk_error_detail> {
    if p.is_null() {
        return Err(gk_error_detail::of(gk_status::GK_ERR_NULL_POINTER));
    }
    if !(p as usize).is_multiple_of(align_of::<T>()) {
        return Err(gk_error_detail::of(gk_status::GK_ERR_MISALIGNED));
    }
    Ok(())
}

/// The `n` doubles at `p` (`n` = 0 accepts NULL). `n` is bounded by a
/// capacity before any call.
pub(crate) fn doubles<'a>(p: *const f64, n: usize) -> Result<&'a [f64], gk_error_detail> {
    if n == 0 {
        return Ok(&[]);
    }
    check_ptr(p)?;
    // SAFETY: non-null and aligned; the caller passes `n` readable doubles
    // (any bit pattern is a valid f64); `n` is at most a capacity's few
    // thousand entries, far below isize::MAX bytes.
    Ok(unsafe { core::slice::from_raw_parts(p, n) })
}

/// The `n` 32-bit integers at `p` (`n` = 0 accepts NULL); `n` is bounded
/// by the caller before the call.
pub(crate) fn u32s<'a>(p: *const u32, n: usize) -> Result<&'a [u32], gk_error_detail> {
    if n == 0 {
        return Ok(&[]);
    }
    check_ptr(p)?;
    // SAFETY: non-null and aligned; the caller passes `n` readable u32s (any
    // bit pattern is valid); `n` is at most 6 here.
    Ok(unsafe { core::slice::from_raw_parts(p, n) })
}

/// The `n` doubles at `p` for writing (`n` = 0 accepts NULL).
pub(crate) fn doubles_mut<'a>(p: *mut f64, n: usize) -> Result<&'a mut [f64], gk_error_detail> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_ptr(p)?;
    // SAFETY: as in `doubles`, with `n` writable doubles not aliased by any
    // other argument of the call.
    Ok(unsafe { core::slice::from_raw_parts_mut(p, n) })
}

/// Writes the detail (when `detail` is non-null and aligned) and returns
/// its status: the last step of every fallible call.
pub(crate) fn finish(r: Result<(), gk_error_detail>, detail: *mut gk_error_detail) -> gk_status {
    let d = match r {
        Ok(()) => gk_error_detail::of(gk_status::GK_OK),
        Err(d) => d,
    };
    let status = d.status;
    let _ = write(detail, d);
    status
}
