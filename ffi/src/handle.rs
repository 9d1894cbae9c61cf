//! One ownership mechanism for every opaque handle, in the shape rustls-ffi uses: the C type is
//! an empty struct that C only ever holds pointers to, and [`Castable`] names the Rust value
//! behind it. A handle's memory is either the heap (`strato_*_new`, hosted builds only) or
//! storage the caller provides (`strato_*_init`, every build, the only kind without std);
//! `strato_*_free` releases either. The exported functions of each handle are one-line calls
//! into the generic functions here ([`create_configured`], [`free`], [`query`], [`call`],
//! [`update`], [`query_text`]), so no handle has its own allocation, NULL-check or
//! write-on-success code.
use crate::boundary::{try_config, try_handle, try_handle_mut, try_out, write_display, Output, SizedConfig};
use crate::config_error::{report, strato_config_error};
use crate::status::strato_status;
use core::ffi::{c_char, c_void};
use core::mem::{align_of, size_of};
use strato_core::ConfigError;

/// An opaque C handle type and the Rust value a pointer to it stands for.
pub(crate) trait Castable {
    /// The value behind the handle.
    type RustType;
}

/// Where a handle's memory came from.
#[derive(Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
enum Placement {
    /// A Box made by `strato_*_new`; `strato_*_free` returns it to the allocator.
    #[cfg(feature = "std")]
    Heap,
    /// The caller's storage given to `strato_*_init`; `strato_*_free` only ends the value.
    Caller,
}

/// What a handle pointer points to.
#[repr(C)]
struct Slot<T> {
    value: T,
    placement: Placement,
}

/// The alignment caller storage must have (`STRATO_STORAGE_ALIGN`).
pub(crate) const STORAGE_ALIGN: usize = 8;

/// The bytes of caller storage one handle of type C needs on this target.
pub(crate) const fn storage_size<C: Castable>() -> usize {
    size_of::<Slot<C::RustType>>()
}

/// Whether a handle of type C fits `bound` bytes aligned to [`STORAGE_ALIGN`] (the header's
/// storage sizes are bounds that hold on every supported target; checked at compile time).
pub(crate) const fn fits<C: Castable>(bound: usize) -> bool {
    size_of::<Slot<C::RustType>>() <= bound && align_of::<Slot<C::RustType>>() <= STORAGE_ALIGN
}

/// The memory a new handle is placed in.
#[derive(Clone, Copy)]
pub(crate) enum Memory {
    /// A new Box.
    #[cfg(feature = "std")]
    Heap,
    /// `size` bytes of the caller's at `storage`.
    Caller { storage: *mut c_void, size: usize },
}

/// Makes a handle: checks `out` and the memory, builds the value (`build` reports its own
/// refusal), places it and writes `*out`, all or nothing.
///
/// # Safety
/// `out` is NULL or writable; for [`Memory::Caller`], `storage` is NULL or `size` writable bytes
/// that nothing else uses while the handle lives.
pub(crate) unsafe fn create<C: Castable>(
    memory: Memory,
    out: *mut *mut C,
    build: impl FnOnce() -> Result<C::RustType, strato_status>,
) -> strato_status {
    if out.is_null() {
        return strato_status::NullArgument;
    }
    #[allow(irrefutable_let_patterns)] // without std, caller storage is the only memory
    if let Memory::Caller { storage, size } = memory {
        if storage.is_null() {
            return strato_status::NullArgument;
        }
        if size < storage_size::<C>() || (storage as usize) % align_of::<Slot<C::RustType>>() != 0 {
            return strato_status::BadStorage;
        }
    }
    let value = match build() {
        Ok(v) => v,
        Err(status) => return status,
    };
    let handle = match memory {
        #[cfg(feature = "std")]
        Memory::Heap => Box::into_raw(Box::new(Slot { value, placement: Placement::Heap })) as *mut C,
        Memory::Caller { storage, .. } => {
            let slot = storage as *mut Slot<C::RustType>;
            // SAFETY: checked non-NULL, large enough and aligned; the caller's to use.
            unsafe { slot.write(Slot { value, placement: Placement::Caller }) };
            slot as *mut C
        }
    };
    // SAFETY: checked non-NULL; writable by contract.
    unsafe { out.write(handle) };
    strato_status::Ok
}

/// A handle built from a config struct led by its size (`strato_controller`, `strato_airship`).
pub(crate) trait Configured: Castable {
    /// The config struct.
    type Config: SizedConfig;
    /// The value `config` describes, or core's refusal.
    fn build(config: &Self::Config) -> Result<Self::RustType, ConfigError>;
}

/// The body of `strato_*_new` and `strato_*_init` for a configured handle: the config checked
/// (NULL, then its size), then [`create`]; a refusal is reported to `error` (if not NULL) and
/// returns `STRATO_STATUS_INVALID_CONFIG`.
///
/// # Safety
/// `config` as [`crate::boundary::config_ref`] requires; `out` and `error` are NULL or writable;
/// `memory` as for [`create`].
pub(crate) unsafe fn create_configured<C: Configured>(
    memory: Memory,
    config: *const C::Config,
    out: *mut *mut C,
    error: *mut strato_config_error,
) -> strato_status {
    let config = try_config!(config);
    let build = || {
        C::build(config).map_err(|refusal| {
            // SAFETY: error is NULL or writable by contract.
            unsafe { report(error, &refusal) };
            strato_status::InvalidConfig
        })
    };
    // SAFETY: as the caller guarantees.
    unsafe { create(memory, out, build) }
}

/// Ends a handle made by [`create`]; NULL does nothing.
///
/// # Safety
/// `p` is NULL or a live handle of type C, not used afterwards.
pub(crate) unsafe fn free<C: Castable>(p: *mut C) {
    let slot = p as *mut Slot<C::RustType>;
    if slot.is_null() {
        return;
    }
    // SAFETY: a live handle points to an initialised Slot.
    match unsafe { (*slot).placement } {
        // SAFETY: made by Box::into_raw in create and not freed before.
        #[cfg(feature = "std")]
        Placement::Heap => drop(unsafe { Box::from_raw(slot) }),
        // SAFETY: initialised by create; the storage itself stays the caller's.
        Placement::Caller => unsafe { core::ptr::drop_in_place(slot) },
    }
}

/// The value behind a handle, or None for NULL.
///
/// # Safety
/// `p` is NULL or a live handle of type C.
#[inline]
pub(crate) unsafe fn get<'a, C: Castable>(p: *const C) -> Option<&'a C::RustType> {
    // SAFETY: a live handle points to an initialised Slot.
    unsafe { (p as *const Slot<C::RustType>).as_ref() }.map(|s| &s.value)
}

/// The value behind a handle, mutably, or None for NULL.
///
/// # Safety
/// `p` is NULL or a live handle of type C used by no one else during the call.
#[inline]
pub(crate) unsafe fn get_mut<'a, C: Castable>(p: *mut C) -> Option<&'a mut C::RustType> {
    // SAFETY: a live handle points to an initialised Slot, used only by this call.
    unsafe { (p as *mut Slot<C::RustType>).as_mut() }.map(|s| &mut s.value)
}

/// The body of a read-only query: the handle and `out` checked for NULL, then `read`, then
/// `*out` written on success only.
///
/// # Safety
/// `h` is NULL or a live handle; `out` is NULL or writable (six doubles for a vector).
pub(crate) unsafe fn query<C: Castable, T: Output>(
    h: *const C,
    out: *mut T::Target,
    read: impl FnOnce(&C::RustType) -> Result<T, strato_status>,
) -> strato_status {
    let value = try_handle!(h);
    let out = try_out!(out);
    // SAFETY: checked non-NULL; writable by contract.
    unsafe { crate::boundary::write_on_success(out, read(value)) }
}

/// The body of a call that changes the handle and writes a result: as [`query`], with `out`
/// checked before `f` runs, so that a NULL `out` changes nothing.
///
/// # Safety
/// `h` is NULL or a live handle used by no one else during the call; `out` as for [`query`].
pub(crate) unsafe fn call<C: Castable, T: Output>(
    h: *mut C,
    out: *mut T::Target,
    f: impl FnOnce(&mut C::RustType) -> Result<T, strato_status>,
) -> strato_status {
    let value = try_handle_mut!(h);
    let out = try_out!(out);
    // SAFETY: checked non-NULL; writable by contract.
    unsafe { crate::boundary::write_on_success(out, f(value)) }
}

/// The body of a call that changes the handle and writes nothing.
///
/// # Safety
/// `h` is NULL or a live handle used by no one else during the call.
pub(crate) unsafe fn update<C: Castable>(
    h: *mut C,
    f: impl FnOnce(&mut C::RustType) -> Result<(), strato_status>,
) -> strato_status {
    let value = try_handle_mut!(h);
    f(value).err().unwrap_or(strato_status::Ok)
}

/// The body of a text query: the handle and `buf` checked for NULL, then `read`, then the text
/// (at most N bytes; "" for None) written NUL-terminated and truncated to `len` bytes, on
/// success only.
///
/// # Safety
/// `h` is NULL or a live handle; `buf` is NULL or `len` writable bytes.
pub(crate) unsafe fn query_text<C: Castable, T: core::fmt::Display, const N: usize>(
    h: *const C,
    buf: *mut c_char,
    len: usize,
    read: impl FnOnce(&C::RustType) -> Result<Option<T>, strato_status>,
) -> strato_status {
    let value = try_handle!(h);
    let buf = try_out!(buf);
    let text = crate::boundary::try_status!(read(value));
    // SAFETY: checked non-NULL; len writable bytes by contract.
    unsafe { write_display::<N>(buf, len, text.as_ref().map(|t| t as &dyn core::fmt::Display)) };
    strato_status::Ok
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Probe;
    struct Value {
        id: u64,
        _token: std::rc::Rc<()>,
    }
    impl Castable for Probe {
        type RustType = Value;
    }

    #[test]
    fn storage_is_checked_and_free_ends_the_value_either_way() {
        // The value's destructor must run exactly once whichever memory the handle lives in,
        // and bad storage must be refused before anything is built.
        let token = std::rc::Rc::new(());
        let mut out: *mut Probe = core::ptr::null_mut();
        let heap = unsafe { create::<Probe>(Memory::Heap, &mut out, || Ok(Value { id: 7, _token: token.clone() })) };
        assert_eq!(heap, strato_status::Ok);
        assert_eq!(unsafe { get(out) }.map(|v| v.id), Some(7));
        assert_eq!(std::rc::Rc::strong_count(&token), 2);
        unsafe { free(out) };
        assert_eq!(std::rc::Rc::strong_count(&token), 1);

        let mut storage = [0u64; 8];
        let size = core::mem::size_of_val(&storage);
        let p = storage.as_mut_ptr() as *mut c_void;
        let try_create = |memory| {
            let mut built = false;
            let mut out: *mut Probe = core::ptr::null_mut();
            let s = unsafe {
                create::<Probe>(memory, &mut out, || {
                    built = true;
                    Ok(Value { id: 9, _token: token.clone() })
                })
            };
            (s, out, built)
        };
        let refused = [
            (Memory::Caller { storage: core::ptr::null_mut(), size }, strato_status::NullArgument),
            (Memory::Caller { storage: p, size: storage_size::<Probe>() - 1 }, strato_status::BadStorage),
            (
                Memory::Caller { storage: unsafe { (p as *mut u8).add(4) } as *mut c_void, size: size - 4 },
                strato_status::BadStorage,
            ),
        ];
        for (memory, status) in refused {
            let (s, out, built) = try_create(memory);
            assert_eq!(s, status);
            assert!(!built && out.is_null(), "nothing built or written for bad storage");
        }
        let (s, out, _) = try_create(Memory::Caller { storage: p, size });
        assert_eq!(s, strato_status::Ok);
        assert_eq!(out as *mut c_void, p, "the handle is the storage");
        assert_eq!(unsafe { get_mut(out) }.map(|v| v.id), Some(9));
        assert_eq!(std::rc::Rc::strong_count(&token), 2);
        unsafe { free(out) };
        assert_eq!(std::rc::Rc::strong_count(&token), 1);
        unsafe { free::<Probe>(core::ptr::null_mut()) };
    }
}
