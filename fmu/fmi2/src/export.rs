//! `export_fmi2!`: defines the 34 FMI 2.0 co-simulation functions of one model under their
//! standard names, each a one-line call into [`crate::api`], and checks at compile time that every
//! signature equals the standard header's (the `fmi2XxxTYPE` typedefs from `fmi-sys`).

/// Exports the FMI 2.0 co-simulation API of `$model` from the current cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        use $crate::api as __api;
        use $crate::machine::Function as __F;
        use $crate::sys::*;

        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            __api::types_platform()
        }
        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            __api::version()
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: fmi2Component,
            on: fmi2Boolean,
            n: usize,
            cats: *const fmi2String,
        ) -> fmi2Status {
            unsafe { __api::set_debug_logging::<$model>(c, on, n, cats) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            name: fmi2String,
            kind: fmi2Type,
            guid: fmi2String,
            resources: fmi2String,
            functions: *const fmi2CallbackFunctions,
            visible: fmi2Boolean,
            logging_on: fmi2Boolean,
        ) -> fmi2Component {
            unsafe { __api::instantiate::<$model>(name, kind, guid, resources, functions, visible, logging_on) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
            unsafe { __api::free_instance::<$model>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: fmi2Component,
            tol_defined: fmi2Boolean,
            tol: fmi2Real,
            start: fmi2Real,
            stop_defined: fmi2Boolean,
            stop: fmi2Real,
        ) -> fmi2Status {
            unsafe { __api::setup_experiment::<$model>(c, tol_defined, tol, start, stop_defined, stop) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
            unsafe { __api::enter_initialization_mode::<$model>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
            unsafe { __api::exit_initialization_mode::<$model>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
            unsafe { __api::terminate::<$model>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
            unsafe { __api::reset::<$model>(c) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { __api::get::<$model, __api::Real>(c, vr, n, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *mut fmi2Integer,
        ) -> fmi2Status {
            unsafe { __api::get::<$model, __api::Integer>(c, vr, n, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *mut fmi2Boolean,
        ) -> fmi2Status {
            unsafe { __api::get::<$model, __api::Boolean>(c, vr, n, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *mut fmi2String,
        ) -> fmi2Status {
            unsafe { __api::strings::<$model, fmi2String>(c, $crate::machine::Function::GetString, vr, n, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetReal(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const fmi2Real,
        ) -> fmi2Status {
            unsafe { __api::set::<$model, __api::Real>(c, vr, n, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const fmi2Integer,
        ) -> fmi2Status {
            unsafe { __api::set::<$model, __api::Integer>(c, vr, n, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const fmi2Boolean,
        ) -> fmi2Status {
            unsafe { __api::set::<$model, __api::Boolean>(c, vr, n, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetString(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const fmi2String,
        ) -> fmi2Status {
            unsafe { __api::strings::<$model, fmi2String>(c, $crate::machine::Function::SetString, vr, n, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
            unsafe { __api::get_fmu_state::<$model>(c, s) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
            unsafe { __api::set_fmu_state::<$model>(c, s) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
            unsafe { __api::free_fmu_state::<$model>(c, s) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: fmi2Component,
            s: fmi2FMUstate,
            size: *mut usize,
        ) -> fmi2Status {
            unsafe { __api::serialized_size::<$model>(c, s, size) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: fmi2Component,
            s: fmi2FMUstate,
            b: *mut fmi2Byte,
            size: usize,
        ) -> fmi2Status {
            unsafe { __api::serialize::<$model>(c, s, b, size) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: fmi2Component,
            b: *const fmi2Byte,
            size: usize,
            s: *mut fmi2FMUstate,
        ) -> fmi2Status {
            unsafe { __api::de_serialize::<$model>(c, b, size, s) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: fmi2Component,
            _unknown: *const fmi2ValueReference,
            _n_unknown: usize,
            _known: *const fmi2ValueReference,
            _n_known: usize,
            _dv_known: *const fmi2Real,
            _dv_unknown: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe {
                __api::unsupported::<$model>(
                    c,
                    __F::GetDirectionalDerivative,
                    "directional derivatives are not provided (providesDirectionalDerivative = false)",
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: fmi2Component,
            _vr: *const fmi2ValueReference,
            _n: usize,
            _order: *const fmi2Integer,
            _v: *const fmi2Real,
        ) -> fmi2Status {
            unsafe {
                __api::unsupported::<$model>(
                    c,
                    __F::SetRealInputDerivatives,
                    "inputs are held over a step (canInterpolateInputs = false)",
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: fmi2Component,
            _vr: *const fmi2ValueReference,
            _n: usize,
            _order: *const fmi2Integer,
            _v: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe {
                __api::unsupported::<$model>(
                    c,
                    __F::GetRealOutputDerivatives,
                    "output derivatives are not provided (maxOutputDerivativeOrder = 0)",
                )
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DoStep(
            c: fmi2Component,
            t: fmi2Real,
            h: fmi2Real,
            no_prior: fmi2Boolean,
        ) -> fmi2Status {
            unsafe { __api::do_step::<$model>(c, t, h, no_prior) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
            unsafe {
                __api::unsupported::<$model>(c, __F::CancelStep, "steps are synchronous; there is no step to cancel")
            }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status {
            unsafe { __api::get_status::<$model>(c, k, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2Real,
        ) -> fmi2Status {
            unsafe { __api::get_real_status::<$model>(c, k, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2Integer,
        ) -> fmi2Status {
            unsafe { __api::get_integer_status::<$model>(c, k, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2Boolean,
        ) -> fmi2Status {
            unsafe { __api::get_boolean_status::<$model>(c, k, v) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: fmi2Component,
            k: fmi2StatusKind,
            v: *mut fmi2String,
        ) -> fmi2Status {
            unsafe { __api::get_string_status::<$model>(c, k, v) }
        }

        // Every signature must be the standard header's: a mismatch is a compile error here.
        const _: () = {
            let _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            let _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
            let _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
            let _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
            let _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
            let _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
            let _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
            let _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
            let _: fmi2TerminateTYPE = Some(fmi2Terminate);
            let _: fmi2ResetTYPE = Some(fmi2Reset);
            let _: fmi2GetRealTYPE = Some(fmi2GetReal);
            let _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
            let _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
            let _: fmi2GetStringTYPE = Some(fmi2GetString);
            let _: fmi2SetRealTYPE = Some(fmi2SetReal);
            let _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
            let _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
            let _: fmi2SetStringTYPE = Some(fmi2SetString);
            let _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
            let _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
            let _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
            let _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
            let _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
            let _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
            let _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
            let _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
            let _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
            let _: fmi2DoStepTYPE = Some(fmi2DoStep);
            let _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
            let _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
            let _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
            let _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
            let _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
            let _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        };
    };
}

/// The 34 symbols every FMU library exports, and nothing else (FMI 2.0 co-simulation).
pub const EXPORTS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
