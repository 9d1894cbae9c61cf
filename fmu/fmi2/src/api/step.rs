//! The entry points of a communication step and its status: fmi2DoStep, fmi2CancelStep and the
//! status queries (steps are synchronous), and the capabilities these FMUs do not provide.
use super::*;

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
