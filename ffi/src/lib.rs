//! # strato-ffi: libstrato, the C ABI of Strato
//!
//! A thin boundary over `strato-core` for C and C++ flight software running at a fixed rate:
//! opaque handles (`strato_controller`, `strato_airship`, `strato_metrics_accumulator`) owned by
//! the caller and released with their `_free`, plain config structs filled by `_default`
//! functions, and a `strato_status` from every fallible call. The header `include/strato.h` is
//! generated from this crate by cbindgen (see `tests/header.rs`).
//!
//! Boundary rules, enforced in [`boundary`]: every exported function runs inside one panic
//! guard (a panic becomes `STRATO_STATUS_PANIC`), NULL pointers are refused with
//! `STRATO_STATUS_NULL_ARGUMENT` before anything is read, out-parameters are written only on
//! success, a refused step changes nothing, and `strato_controller_step` never allocates.
//! No control logic lives here: everything is core's.
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

mod boundary;

pub mod airship;
pub mod config_error;
pub mod controller;
pub mod controller_config;
pub mod metrics;
pub mod model;
pub mod status;
pub mod version;

pub use airship::*;
pub use config_error::strato_config_error;
pub use controller::*;
pub use controller_config::*;
pub use metrics::*;
pub use model::*;
pub use status::*;
pub use version::*;
