//! # strato-ffi: libstrato, the C ABI of Strato
//!
//! A thin boundary over `strato-core` for C and C++ flight software sampling at a fixed or a
//! varying rate: opaque handles (`strato_controller`, `strato_airship`,
//! `strato_metrics_accumulator`) owned by the caller, made on the heap by `_new` or in the
//! caller's storage by `_init`, and released with their `_free` (one generic mechanism,
//! `handle`); plain config structs led by their size and filled by `_default` functions; and a
//! `strato_status` from every fallible call. The header `include/strato.h` is generated from this
//! crate by cbindgen (see `tests/header.rs`).
//!
//! Two builds: the default `std` feature gives the hosted library (Linux x86_64 and aarch64);
//! without it (`--no-default-features`, e.g. for `thumbv7em-none-eabihf`) the crate is `no_std`
//! and has no heap: the `_new` functions are absent, handles live in caller storage, and a panic
//! traps (panic = abort) instead of returning `STRATO_STATUS_PANIC`. Every other function and
//! every status value is the same in both.
//!
//! Boundary rules, enforced in `boundary`: every exported function runs inside one panic
//! guard, NULL pointers are refused with `STRATO_STATUS_NULL_ARGUMENT` before anything is read,
//! a config whose size is not this library's is refused with `STRATO_STATUS_VERSION_MISMATCH`
//! before anything past its size is read, out-parameters are written only on success, a refused
//! step changes nothing, and `strato_controller_step` never allocates. No control logic lives
//! here: the step is core's `TrackingController::step`.
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]
// cbindgen copies these doc comments into strato.h, where `[s]` and `[m]` are the units a C
// reader expects; rustdoc would read them as links.
#![allow(rustdoc::broken_intra_doc_links)]

mod boundary;
mod handle;
mod mirror;

pub mod airship;
pub mod config_error;
pub mod controller;
pub mod controller_config;
pub mod metrics;
pub mod model;
pub mod status;
pub mod version;
pub mod wind;

pub use airship::*;
pub use config_error::strato_config_error;
pub use controller::*;
pub use controller_config::*;
pub use metrics::*;
pub use model::*;
pub use status::*;
pub use version::*;
pub use wind::*;

/// The alignment of the storage given to the `strato_*_init` functions, in bytes (the
/// `strato_*_storage` structs have it).
pub const STRATO_STORAGE_ALIGN: usize = 8;
// A literal for cbindgen, which does not follow paths; the handles are checked against it.
const _: () = assert!(STRATO_STORAGE_ALIGN == handle::STORAGE_ALIGN);

/// Without std a panic cannot be caught, and a bare-metal program has no process to end: stop
/// at an undefined instruction, which the target's fault handler (or a watchdog) then deals
/// with. No status is returned; a panic is a bug of this library.
#[cfg(all(not(feature = "std"), not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        #[cfg(target_arch = "arm")]
        // SAFETY: a permanently undefined instruction; it only raises the target's fault.
        unsafe {
            core::arch::asm!("udf #0")
        };
        #[cfg(any(target_arch = "x86_64", target_arch = "x86"))]
        // SAFETY: as above (ud2 raises SIGILL on a host).
        unsafe {
            core::arch::asm!("ud2")
        };
        #[cfg(target_arch = "aarch64")]
        // SAFETY: as above.
        unsafe {
            core::arch::asm!("udf #0")
        };
    }
}

/// Core links Rust's `alloc` crate (only its scenario parsing uses it), so a `no_std` build must
/// name an allocator. This one has no memory: every request fails. No exported function ever
/// asks (tests/c/run.sh links the bare-metal library into a program and checks that no allocator
/// symbol is left in it).
#[cfg(not(feature = "std"))]
struct NoHeap;

#[cfg(not(feature = "std"))]
// SAFETY: returning NULL is a valid answer to every request (allocation failure).
unsafe impl core::alloc::GlobalAlloc for NoHeap {
    unsafe fn alloc(&self, _: core::alloc::Layout) -> *mut u8 {
        core::ptr::null_mut()
    }
    unsafe fn dealloc(&self, _: *mut u8, _: core::alloc::Layout) {}
}

#[cfg(not(feature = "std"))]
#[global_allocator]
static NO_HEAP: NoHeap = NoHeap;
