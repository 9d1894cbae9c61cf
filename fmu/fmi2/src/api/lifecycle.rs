//! The entry points of an instance's life: fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate,
//! fmi2FreeInstance, fmi2SetDebugLogging, fmi2SetupExperiment, fmi2EnterInitializationMode,
//! fmi2ExitInitializationMode, fmi2Terminate and fmi2Reset (fmu/README.md, "Statuses").
use super::*;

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
