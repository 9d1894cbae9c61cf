//! The FMI 2.0 C entry points, generic over the model: pointer and array checks, then a call
//! into [`Instance`]. Every body runs inside `guarded!`: a panic becomes fmi2Fatal with a
//! logged message and never unwinds into the importer. Out-parameters are written only on
//! success. [`crate::export_fmi2!`] instantiates these under the standard names.
//!
//! An instance or FMU state pointer is used only after the [`registry`] knows it as a live
//! handle of this model: a freed, foreign or made-up pointer gets fmi2Error and is never read.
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

/// fmi2GetTypesPlatform.
pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate: NULL (with a logged reason when a logger exists) for a wrong GUID, a NULL
/// logger or callbacks, an empty instance name or an fmuType other than co-simulation.
///
/// # Safety
/// FMI 2.0 contract for the arguments.
pub unsafe fn instantiate<M: Model>(
    name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    panic_guard!(
        {
            if functions.is_null() {
                return std::ptr::null_mut();
            }
            // SAFETY: non-NULL; copied so the importer's struct need not outlive the call.
            let cb = unsafe { *functions };
            if cb.logger.is_none() {
                return std::ptr::null_mut();
            }
            let refuse = |why: &str| {
                // SAFETY: the importer's logger; `name` is NULL or its C string.
                unsafe {
                    send(
                        cb.logger,
                        cb.componentEnvironment,
                        name,
                        fmi2Status_fmi2Error,
                        Category::StatusError,
                        &format!("fmi2Instantiate: {why}"),
                    )
                };
                std::ptr::null_mut()
            };
            if name.is_null() {
                return refuse("instanceName is NULL");
            }
            // SAFETY: non-NULL C string by contract.
            let name_c = unsafe { CStr::from_ptr(name) };
            if name_c.to_bytes().is_empty() {
                return refuse("instanceName is empty");
            }
            if fmu_type != fmi2Type_fmi2CoSimulation {
                return refuse(&format!(
                    "{} is a co-simulation FMU; fmuType {fmu_type} is not supported",
                    M::IDENTIFIER
                ));
            }
            let logger = Logger::new(cb.logger, cb.componentEnvironment, CString::from(name_c), logging_on != 0);
            let instance = Instance::<M>::new(logger);
            let given = if guid.is_null() { None } else { unsafe { CStr::from_ptr(guid) }.to_str().ok() };
            if given != Some(instance.guid()) {
                return refuse(&format!(
                    "GUID {:?} does not match {} of this {} (modelDescription.xml from another build?)",
                    given.unwrap_or("NULL"),
                    instance.guid(),
                    M::IDENTIFIER
                ));
            }
            instance.logger.event(&format!("instantiated {} {:?}", M::IDENTIFIER, name_c));
            let ptr = Box::into_raw(Box::new(instance));
            registry::add_instance(ptr as usize, tag::<M>());
            ptr as fmi2Component
        },
        |_why| std::ptr::null_mut()
    )
}

/// fmi2FreeInstance: frees the instance and the FMU states it made that are still live. NULL, a
/// freed or a foreign pointer is ignored.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    let ptr = c as *mut Instance<M>;
    let Some(states) = registry::remove_instance(ptr as usize, tag::<M>()) else {
        return;
    };
    panic_guard!(
        {
            // SAFETY: the registry knew it as live: created by Box::into_raw in instantiate; the
            // states likewise by Box::into_raw in get_fmu_state / de_serialize, owned by it.
            let b = unsafe { Box::from_raw(ptr) };
            if !states.is_empty() {
                b.logger.event(&format!("freeing {} FMU state(s) the importer did not free", states.len()));
            }
            for s in states {
                drop(unsafe { Box::from_raw(s as *mut Snapshot<M>) });
            }
            b.logger.event("instance freed");
            drop(b);
        },
        |_why| ()
    )
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let f = Function::SetDebugLogging;
    guarded!(c, M, f, |i| {
        require!(i, f, n, categories);
        let list = unsafe { slice(categories, n) };
        let mut parsed = Vec::with_capacity(n);
        for &p in list {
            if p.is_null() {
                return i.refuse(f, "NULL category name");
            }
            let name = unsafe { CStr::from_ptr(p) }.to_string_lossy();
            match Category::from_name(&name) {
                Some(cat) => parsed.push(cat),
                None => {
                    let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                    return i.refuse(f, &format!("unknown log category {name:?}; known: {}", known.join(", ")));
                }
            }
        }
        if parsed.is_empty() {
            i.logger.set(None, on != 0);
        }
        for cat in parsed {
            i.logger.set(Some(cat), on != 0);
        }
        OK
    })
}

/// fmi2SetupExperiment.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    guarded!(c, M, Function::SetupExperiment, |i| i.setup_experiment(start, (stop_defined != 0).then_some(stop)))
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    guarded!(c, M, Function::EnterInitializationMode, |i| i.enter_initialization_mode())
}

/// fmi2ExitInitializationMode.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    guarded!(c, M, Function::ExitInitializationMode, |i| i.exit_initialization_mode())
}

/// fmi2Terminate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    guarded!(c, M, Function::Terminate, |i| i.terminate())
}

/// fmi2Reset.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    guarded!(c, M, Function::Reset, |i| i.reset())
}

/// An FMI 2 scalar type: its C type, its kind in the variable table, its get/set functions.
pub trait Scalar {
    /// The C type of the values array.
    type C: Copy;
    /// The table kind.
    const KIND: Kind;
    /// `fmi2Get<type>`.
    const GET: Function;
    /// `fmi2Set<type>`.
    const SET: Function;
    /// The C value of a table value of this kind.
    fn to_c(v: Value) -> Option<Self::C>;
    /// The table value of a C value.
    fn from_c(x: Self::C) -> Value;
}

/// A `Scalar` type `$name` for the C type `$c`, stored as `Value::$variant`, with the value
/// conversions `|x| to C` and `|x| from C`.
macro_rules! scalar {
    ($name:ident, $c:ty, $variant:ident, $get:ident, $set:ident, |$x:ident| $to:expr, |$y:ident| $from:expr) => {
        #[doc = concat!("fmi2", stringify!($name), " values.")]
        pub enum $name {}
        impl Scalar for $name {
            type C = $c;
            const KIND: Kind = Kind::$variant;
            const GET: Function = Function::$get;
            const SET: Function = Function::$set;
            fn to_c(v: Value) -> Option<$c> {
                if let Value::$variant($x) = v {
                    Some($to)
                } else {
                    None
                }
            }
            fn from_c($y: $c) -> Value {
                Value::$variant($from)
            }
        }
    };
}

scalar!(Real, fmi2Real, Real, GetReal, SetReal, |x| x, |x| x);
scalar!(Integer, fmi2Integer, Integer, GetInteger, SetInteger, |x| x, |x| x);
scalar!(Boolean, fmi2Boolean, Boolean, GetBoolean, SetBoolean, |b| b as fmi2Boolean, |x| x != 0);

/// fmi2GetReal, fmi2GetInteger, fmi2GetBoolean.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get<M: Model, S: Scalar>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut S::C,
) -> fmi2Status {
    let f = S::GET;
    guarded!(c, M, f, |i| {
        require!(i, f, n, vr, value);
        let vrs = unsafe { slice(vr, n) };
        i.get(f, S::KIND, vrs, |k, v| {
            if let Some(x) = S::to_c(v) {
                unsafe { *value.add(k) = x };
            }
        })
    })
}

/// fmi2SetReal, fmi2SetInteger, fmi2SetBoolean.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set<M: Model, S: Scalar>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const S::C,
) -> fmi2Status {
    let f = S::SET;
    guarded!(c, M, f, |i| {
        require!(i, f, n, vr, value);
        let (vrs, vals) = unsafe { (slice(vr, n), slice(value, n)) };
        i.set(f, S::KIND, vrs, |k| S::from_c(vals[k]))
    })
}

/// fmi2GetString and fmi2SetString (`f`): these models have no String variables, so any value
/// reference is unknown.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn strings<M: Model, T>(
    c: fmi2Component,
    f: Function,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const T,
) -> fmi2Status {
    guarded!(c, M, f, |i| {
        require!(i, f, n, vr, value);
        match unsafe { slice(vr, n) }.first() {
            None => OK,
            Some(v) => i.refuse(f, &format!("unknown value reference {v}: {} has no String variables", M::IDENTIFIER)),
        }
    })
}

/// The FMU state behind `s`, if the registry knows it as a live state of model M.
fn snapshot_ref<'a, M: Model>(s: fmi2FMUstate) -> Option<&'a mut Snapshot<M>> {
    let p = s as *mut Snapshot<M>;
    // SAFETY: registered states are Box<Snapshot<M>> from get_fmu_state / de_serialize, not
    // yet freed; calls on one instance are serialised by the FMI contract.
    (!p.is_null() && registry::is_state(p as usize, tag::<M>())).then(|| unsafe { &mut *p })
}

/// A new FMU state owned by instance `owner`.
fn new_snapshot<M: Model>(s: Snapshot<M>, owner: *const Instance<M>) -> fmi2FMUstate {
    let p = Box::into_raw(Box::new(s));
    registry::add_state(p as usize, tag::<M>(), owner as usize);
    p as fmi2FMUstate
}

/// fmi2GetFMUstate: a new state, or the given one updated in place.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let f = Function::GetFMUstate;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, state);
        let snap = i.snapshot();
        let existing = unsafe { *state };
        if existing.is_null() {
            unsafe { *state = new_snapshot(snap, i) };
        } else if let Some(old) = snapshot_ref::<M>(existing) {
            *old = snap;
        } else {
            return i.refuse(f, "*FMUstate is neither NULL nor a state of this model");
        }
        i.logger.event(&format!("FMU state saved at t = {} s", i.time()));
        OK
    })
}

/// fmi2SetFMUstate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let f = Function::SetFMUstate;
    guarded!(c, M, f, |i| {
        match snapshot_ref::<M>(state) {
            Some(s) => {
                i.restore(s);
                OK
            }
            None => i.refuse(f, &format!("FMUstate is NULL or not a state of {}", M::IDENTIFIER)),
        }
    })
}

/// fmi2FreeFMUstate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let f = Function::FreeFMUstate;
    guarded!(c, M, f, |i| {
        if state.is_null() || unsafe { *state }.is_null() {
            return OK;
        }
        let p = unsafe { *state } as *mut Snapshot<M>;
        if !registry::remove_state(p as usize, tag::<M>()) {
            return i.refuse(f, &format!("FMUstate is not a live state of {}", M::IDENTIFIER));
        }
        // SAFETY: the registry knew it as live: created by Box::into_raw in new_snapshot.
        drop(unsafe { Box::from_raw(p) });
        unsafe { *state = std::ptr::null_mut() };
        OK
    })
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialized_size<M: Model>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    let f = Function::SerializedFMUstateSize;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, size);
        match snapshot_ref::<M>(state) {
            Some(s) => {
                unsafe { *size = s.encode(i.table()).len() };
                OK
            }
            None => i.refuse(f, &format!("FMUstate is NULL or not a state of {}", M::IDENTIFIER)),
        }
    })
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialize<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buffer: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let f = Function::SerializeFMUstate;
    guarded!(c, M, f, |i| {
        require!(i, f, size, buffer);
        let Some(s) = snapshot_ref::<M>(state) else {
            return i.refuse(f, &format!("FMUstate is NULL or not a state of {}", M::IDENTIFIER));
        };
        let bytes = s.encode(i.table());
        if bytes.len() != size {
            return i.refuse(
                f,
                &format!(
                    "buffer of {size} bytes; the state needs exactly {} (fmi2SerializedFMUstateSize)",
                    bytes.len()
                ),
            );
        }
        unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), buffer as *mut u8, size) };
        OK
    })
}

/// fmi2DeSerializeFMUstate.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn de_serialize<M: Model>(
    c: fmi2Component,
    buffer: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let f = Function::DeSerializeFMUstate;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, state);
        require!(i, f, size, buffer);
        let bytes = unsafe { slice(buffer as *const u8, size) };
        match Snapshot::<M>::decode(bytes, i.table()) {
            Ok(s) => {
                let existing = unsafe { *state };
                match snapshot_ref::<M>(existing) {
                    Some(old) => *old = s,
                    None => unsafe { *state = new_snapshot(s, i) },
                }
                OK
            }
            Err(why) => i.refuse(f, &why),
        }
    })
}

/// Unsupported capabilities (directional derivatives, input interpolation, output derivatives,
/// asynchronous steps): refused with a reason.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, f: Function, why: &'static str) -> fmi2Status {
    guarded!(c, M, f, |i| i.refuse(f, why))
}

/// fmi2DoStep.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn do_step<M: Model>(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_prior: fmi2Boolean) -> fmi2Status {
    guarded!(c, M, Function::DoStep, |i| i.do_step(t, h))
}

/// fmi2GetStatus: steps are synchronous, so there is no step status to report.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_status<M: Model>(c: fmi2Component, _kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    let f = Function::GetStatus;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, value);
        i.logger.warning(DISCARD, "fmi2GetStatus: no asynchronous step, no status to report");
        DISCARD
    })
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime is the FMU time after the last accepted step.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    let f = Function::GetRealStatus;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, value);
        if kind == fmi2StatusKind_fmi2LastSuccessfulTime {
            unsafe { *value = i.last_successful_time() };
            OK
        } else {
            i.logger.warning(DISCARD, &format!("fmi2GetRealStatus: status kind {kind} has no real value"));
            DISCARD
        }
    })
}

/// fmi2GetIntegerStatus: no integer status exists.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let f = Function::GetIntegerStatus;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, value);
        i.logger.warning(DISCARD, &format!("fmi2GetIntegerStatus: status kind {kind} has no integer value"));
        DISCARD
    })
}

/// fmi2GetBooleanStatus: fmi2Terminated is always false (the FMU never ends a run itself).
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let f = Function::GetBooleanStatus;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, value);
        if kind == fmi2StatusKind_fmi2Terminated {
            unsafe { *value = 0 };
            OK
        } else {
            i.logger.warning(DISCARD, &format!("fmi2GetBooleanStatus: status kind {kind} has no boolean value"));
            DISCARD
        }
    })
}

/// fmi2GetStringStatus: no pending step, so no pending status.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = Function::GetStringStatus;
    guarded!(c, M, f, |i| {
        require!(i, f, 1usize, value);
        i.logger.warning(DISCARD, &format!("fmi2GetStringStatus: status kind {kind} has no string value"));
        DISCARD
    })
}
