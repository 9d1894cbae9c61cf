//! What the integration tests share: the importer's callbacks with a recording logger.
use std::ffi::{c_char, c_void};
use strato_fmi2::sys::*;

/// A logger that takes the FMU's one "%s" argument as a sixth fixed one (the FMU never passes
/// more, and on x86-64 SysV it arrives in the same register as a variadic argument).
pub type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char, *const c_char);

/// Callbacks whose logger is `logger`, with `env` as the component environment it receives.
/// The FMU copies the struct; only `env` must outlive the instance.
pub fn callbacks<T>(logger: Logger, env: &mut T) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        // SAFETY: same ABI for these arguments on x86-64 SysV (see `Logger`).
        logger: Some(unsafe {
            std::mem::transmute::<
                *const (),
                unsafe extern "C" fn(*mut c_void, *const c_char, fmi2Status, *const c_char, *const c_char, ...),
            >(logger as *const ())
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env as *mut T as *mut c_void,
    }
}
