//! The FMI 2.0 C entry points, generic over the model: pointer and array checks, then a call
//! into [`Instance`]. Every body runs inside `guarded!`: a panic becomes fmi2Fatal with a
//! logged message and never unwinds into the importer. Out-parameters are written only on
//! success. [`crate::export_fmi2!`] instantiates these under the standard names.
//!
//! An instance or FMU state pointer is used only after the [`registry`] knows it as a live
//! handle of this model: a freed, foreign or made-up pointer gets fmi2Error and is never read.
//!
//! One file per group of entry points: [`lifecycle`] (instantiate to reset), [`values`] (get and
//! set), [`state`] (FMU states) and [`step`] (doStep and the status queries); the guard macros
//! and the pointer helpers they share are here.
// guarded!'s inner closure is what gives `return` in an entry point's body its scope.
#![allow(clippy::redundant_closure_call)]
use crate::instance::Instance;
use crate::logger::{send, Category, Logger};
use crate::machine::Function;
use crate::model::Model;
use crate::registry;
use crate::snapshot::Snapshot;
use crate::sys::*;
use crate::variable::{Kind, Value};
use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".into())
}

/// The panic guard around every entry point: runs `$body` inside catch_unwind; a panic yields
/// `$on_panic` with `$why` bound to the panic message. Nothing ever unwinds into the importer.
macro_rules! panic_guard {
    ($body:block, |$why:ident| $on_panic:expr) => {
        match catch_unwind(AssertUnwindSafe(|| $body)) {
            Ok(value) => value,
            Err(payload) => {
                let $why = panic_text(&*payload);
                $on_panic
            }
        }
    };
}

/// An entry point on an instance: checks the instance pointer and the call's legality in the
/// current state, then runs `$body` with `$i: &mut Instance<M>` inside [`panic_guard!`]; a panic
/// makes the instance Fatal with a logged message. A NULL, freed or foreign instance gets
/// fmi2Error (there is no logger to tell).
macro_rules! guarded {
    ($c:expr, $m:ty, $f:expr, |$i:ident| $body:expr) => {{
        let ptr = $c as *mut Instance<$m>;
        if ptr.is_null() || !registry::is_instance(ptr as usize, tag::<$m>()) {
            return ERROR;
        }
        panic_guard!(
            {
                // SAFETY: the registry holds only instances created by Box::into_raw in
                // instantiate and not yet freed.
                let $i: &mut Instance<$m> = unsafe { &mut *ptr };
                match $i.enter($f) {
                    Err(s) => s,
                    Ok(()) => (|| $body)(),
                }
            },
            |why| unsafe { &mut *ptr }.panicked($f, &why)
        )
    }};
}

/// Refuses NULL arrays when n > 0 (names the function and the argument).
macro_rules! require {
    ($i:expr, $f:expr, $n:expr, $($p:ident),+) => {
        $(
            if $n > 0 && $p.is_null() {
                return $i.refuse($f, concat!("NULL ", stringify!($p), " array with n > 0"));
            }
        )+
    };
}

fn tag<M: Model>() -> u64 {
    registry::tag(M::IDENTIFIER)
}

unsafe fn slice<'a, T>(p: *const T, n: usize) -> &'a [T] {
    if n == 0 || p.is_null() {
        &[]
    } else {
        // SAFETY: the importer passes arrays of n elements (FMI contract); NULL checked above.
        unsafe { std::slice::from_raw_parts(p, n) }
    }
}

pub mod lifecycle;
pub mod state;
pub mod step;
pub mod values;

pub use lifecycle::*;
pub use state::*;
pub use step::*;
pub use values::*;
