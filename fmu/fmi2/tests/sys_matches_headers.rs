//! src/sys.rs (the FMI 2 types written out) against fmi-sys's bindgen of the standard headers:
//! the same types, constants, struct layout and function signatures, so the exported functions
//! have exactly the standard's ABI.
use fmi_sys::fmi2 as h;
use std::mem::{align_of, offset_of, size_of};
use strato_fmi2::sys as s;

/// Compiles only when both arguments have the same type.
fn same<T>(_: T, _: T) {}

#[test]
fn scalar_types_and_constants_are_the_headers() {
    same::<s::fmi2Component>(std::ptr::null_mut(), std::ptr::null_mut::<std::ffi::c_void>() as h::fmi2Component);
    let (r, i, b, vr): (h::fmi2Real, h::fmi2Integer, h::fmi2Boolean, h::fmi2ValueReference) = (0.0, 0, 0, 0);
    same::<s::fmi2Real>(r, 0.0);
    same::<s::fmi2Integer>(i, 0);
    same::<s::fmi2Boolean>(b, 0);
    same::<s::fmi2ValueReference>(vr, 0);
    same::<s::fmi2String>(std::ptr::null() as h::fmi2String, std::ptr::null());
    same::<s::fmi2Byte>(0 as h::fmi2Byte, 0);
    same::<s::fmi2FMUstate>(std::ptr::null_mut() as h::fmi2FMUstate, std::ptr::null_mut());
    let statuses = [
        (s::fmi2Status_fmi2OK, h::fmi2Status_fmi2OK),
        (s::fmi2Status_fmi2Warning, h::fmi2Status_fmi2Warning),
        (s::fmi2Status_fmi2Discard, h::fmi2Status_fmi2Discard),
        (s::fmi2Status_fmi2Error, h::fmi2Status_fmi2Error),
        (s::fmi2Status_fmi2Fatal, h::fmi2Status_fmi2Fatal),
        (s::fmi2Status_fmi2Pending, h::fmi2Status_fmi2Pending),
        (s::fmi2Type_fmi2ModelExchange, h::fmi2Type_fmi2ModelExchange),
        (s::fmi2Type_fmi2CoSimulation, h::fmi2Type_fmi2CoSimulation),
        (s::fmi2StatusKind_fmi2DoStepStatus, h::fmi2StatusKind_fmi2DoStepStatus),
        (s::fmi2StatusKind_fmi2PendingStatus, h::fmi2StatusKind_fmi2PendingStatus),
        (s::fmi2StatusKind_fmi2LastSuccessfulTime, h::fmi2StatusKind_fmi2LastSuccessfulTime),
        (s::fmi2StatusKind_fmi2Terminated, h::fmi2StatusKind_fmi2Terminated),
    ];
    for (ours, theirs) in statuses {
        assert_eq!(ours, theirs);
    }
    assert_eq!((s::fmi2True, s::fmi2False), (h::fmi2True, h::fmi2False));
    assert_eq!((s::fmi2TypesPlatform, s::fmi2Version), (h::fmi2TypesPlatform, h::fmi2Version));
}

#[test]
fn the_callback_struct_has_the_headers_layout() {
    assert_eq!(size_of::<s::fmi2CallbackFunctions>(), size_of::<h::fmi2CallbackFunctions>());
    assert_eq!(align_of::<s::fmi2CallbackFunctions>(), align_of::<h::fmi2CallbackFunctions>());
    assert_eq!(offset_of!(s::fmi2CallbackFunctions, logger), offset_of!(h::fmi2CallbackFunctions, logger));
    assert_eq!(
        offset_of!(s::fmi2CallbackFunctions, allocateMemory),
        offset_of!(h::fmi2CallbackFunctions, allocateMemory)
    );
    assert_eq!(offset_of!(s::fmi2CallbackFunctions, freeMemory), offset_of!(h::fmi2CallbackFunctions, freeMemory));
    assert_eq!(offset_of!(s::fmi2CallbackFunctions, stepFinished), offset_of!(h::fmi2CallbackFunctions, stepFinished));
    assert_eq!(
        offset_of!(s::fmi2CallbackFunctions, componentEnvironment),
        offset_of!(h::fmi2CallbackFunctions, componentEnvironment)
    );
    same::<s::fmi2CallbackLogger>(None::<<h::fmi2CallbackLogger as IntoIterator>::Item>, None);
    same::<s::fmi2CallbackAllocateMemory>(None::<<h::fmi2CallbackAllocateMemory as IntoIterator>::Item>, None);
    same::<s::fmi2CallbackFreeMemory>(None::<<h::fmi2CallbackFreeMemory as IntoIterator>::Item>, None);
    same::<s::fmi2StepFinished>(None::<<h::fmi2StepFinished as IntoIterator>::Item>, None);
}

/// Every function type but fmi2Instantiate's is built from scalar types only, so the types must be
/// identical; fmi2Instantiate takes the callback struct, whose layout the test above checks.
#[test]
fn the_function_types_are_the_headers() {
    macro_rules! same_type {
        ($($t:ident),* $(,)?) => {
            $( same::<s::$t>(None::<<h::$t as IntoIterator>::Item>, None); )*
        };
    }
    same_type!(
        fmi2GetTypesPlatformTYPE,
        fmi2GetVersionTYPE,
        fmi2SetDebugLoggingTYPE,
        fmi2FreeInstanceTYPE,
        fmi2SetupExperimentTYPE,
        fmi2EnterInitializationModeTYPE,
        fmi2ExitInitializationModeTYPE,
        fmi2TerminateTYPE,
        fmi2ResetTYPE,
        fmi2GetRealTYPE,
        fmi2GetIntegerTYPE,
        fmi2GetBooleanTYPE,
        fmi2GetStringTYPE,
        fmi2SetRealTYPE,
        fmi2SetIntegerTYPE,
        fmi2SetBooleanTYPE,
        fmi2SetStringTYPE,
        fmi2GetFMUstateTYPE,
        fmi2SetFMUstateTYPE,
        fmi2FreeFMUstateTYPE,
        fmi2SerializedFMUstateSizeTYPE,
        fmi2SerializeFMUstateTYPE,
        fmi2DeSerializeFMUstateTYPE,
        fmi2GetDirectionalDerivativeTYPE,
        fmi2SetRealInputDerivativesTYPE,
        fmi2GetRealOutputDerivativesTYPE,
        fmi2DoStepTYPE,
        fmi2CancelStepTYPE,
        fmi2GetStatusTYPE,
        fmi2GetRealStatusTYPE,
        fmi2GetIntegerStatusTYPE,
        fmi2GetBooleanStatusTYPE,
        fmi2GetStringStatusTYPE,
    );
}

/// The linker's export lists (fmu/exports, used by both FMU libraries' build script) name exactly
/// the 34 functions the export macro defines.
#[test]
fn the_export_lists_are_the_34_functions() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../exports");
    let want: std::collections::BTreeSet<&str> = strato_fmi2::export::EXPORTS.into_iter().collect();
    assert_eq!(want.len(), 34);
    let map = std::fs::read_to_string(dir.join("fmi2.map")).unwrap();
    let global = &map[map.find("global:").unwrap() + 7..map.find("local:").unwrap()];
    let names: std::collections::BTreeSet<&str> = global.split(';').map(str::trim).filter(|s| !s.is_empty()).collect();
    assert_eq!(names, want, "fmi2.map");
    assert!(map.contains("local: *;"), "everything else local");
    let def = std::fs::read_to_string(dir.join("fmi2.def")).unwrap();
    let body = &def[def.find("EXPORTS").unwrap() + 7..];
    let names: std::collections::BTreeSet<&str> = body.split_whitespace().collect();
    assert_eq!(names, want, "fmi2.def");
}
