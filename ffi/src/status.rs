//! `strato_status`: what every fallible call returns, with a fixed numeric value per outcome (the
//! values are part of the ABI and never change meaning), and its static message. The messages
//! are defined here once, by an exhaustive match on the enum: a new status cannot ship without
//! one, and `strato_status_message` reads nothing else.
use crate::boundary::boundary;
use core::ffi::{c_char, CStr};
use strato_core::StepError;

/// Outcome of a call. `STRATO_STATUS_OK` is 0; every other value means the call changed nothing
/// and wrote no output.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum strato_status {
    /// Success.
    Ok = 0,
    /// A required pointer argument was NULL.
    NullArgument = 1,
    /// A configuration value is outside its allowed range; the `strato_config_error` out-param
    /// names the field, the value and the range.
    InvalidConfig = 2,
    /// A time, measurement, input or reference value was NaN or infinite.
    NonFiniteInput = 3,
    /// The pitch angle is within 1 mrad of +-90 deg, where the attitude kinematics are singular.
    SingularAttitude = 4,
    /// A step size that is not strictly positive and finite.
    InvalidStep = 5,
    /// The step was refused because the run diverged: the new state would be non-finite or
    /// beyond the documented physical bounds (|x2_hat|, |D_hat| of the controller, |nu| of the
    /// airship), or the law gave a non-finite u. `strato_controller_last_error` (or
    /// `strato_airship_last_error`) names the quantity, the channel, the value and the bound.
    Diverged = 6,
    /// A name (model preset) that the library does not know.
    UnknownName = 7,
    /// No sample yet: a value of the last sample (e1, s, u) was asked for before the first
    /// accepted step (or after a reset).
    NoSample = 8,
    /// An external reference was given to a controller that follows the built-in helix.
    ReferenceNotExternal = 9,
    /// A config struct's `size` field (or the size passed to `strato_*_config_default`) is not
    /// this library's `sizeof` of that struct: the program was compiled against a strato.h of
    /// another version. Nothing was read past the size field and nothing was written.
    VersionMismatch = 10,
    /// The storage given to a `strato_*_init` function is smaller than its
    /// `strato_*_storage_size()` or not aligned to `STRATO_STORAGE_ALIGN`.
    BadStorage = 11,
    /// An argument that is not a number has a value the call does not define: a freshness mask
    /// with bits other than `STRATO_FRESH_POSITION` and `STRATO_FRESH_ATTITUDE`. The
    /// `last_error` of the handle names the argument and its value.
    InvalidArgument = 12,
    /// A bug inside the library was caught at the boundary; free the handle involved. Only the
    /// hosted library returns it: the bare-metal library traps on a panic instead.
    Panic = 100,
}

impl strato_status {
    /// Every status, in the order of their values.
    pub const ALL: [strato_status; 14] = [
        Self::Ok,
        Self::NullArgument,
        Self::InvalidConfig,
        Self::NonFiniteInput,
        Self::SingularAttitude,
        Self::InvalidStep,
        Self::Diverged,
        Self::UnknownName,
        Self::NoSample,
        Self::ReferenceNotExternal,
        Self::VersionMismatch,
        Self::BadStorage,
        Self::InvalidArgument,
        Self::Panic,
    ];

    /// The status with this value, if it is one.
    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|s| *s as i32 == code)
    }

    /// The static description of this status (what `strato_status_message` returns).
    pub const fn message(self) -> &'static CStr {
        match self {
            Self::Ok => c"ok",
            Self::NullArgument => c"a required pointer argument is NULL",
            Self::InvalidConfig => {
                c"invalid configuration: a value is outside its allowed range (see strato_config_error)"
            }
            Self::NonFiniteInput => {
                c"non-finite input: a time, measurement, input or reference value is NaN or infinite"
            }
            Self::SingularAttitude => {
                c"singular attitude: |theta| is within 1 mrad of 90 deg, where R2 is not invertible"
            }
            Self::InvalidStep => c"invalid step: the step size must be > 0 and finite",
            Self::Diverged => c"diverged: the state would leave its physical bounds or become non-finite (the last_error of the handle names the channel)",
            Self::UnknownName => c"unknown name",
            Self::NoSample => c"no sample yet: take a step first",
            Self::ReferenceNotExternal => c"the controller follows the helix, not an external reference",
            Self::VersionMismatch => c"version mismatch: the config's size field is not this library's sizeof of the struct; the program was compiled against a strato.h of another version (fill configs with strato_*_config_default(&cfg, sizeof cfg))",
            Self::BadStorage => c"bad storage: smaller than strato_*_storage_size() or not aligned to STRATO_STORAGE_ALIGN",
            Self::InvalidArgument => {
                c"invalid argument: a mask or flag has a value the call does not define (the last_error of the handle names it)"
            }
            Self::Panic => c"internal error (panic) caught at the library boundary",
        }
    }
}

impl From<StepError> for strato_status {
    fn from(e: StepError) -> Self {
        match e {
            StepError::NonFiniteInput { .. } => strato_status::NonFiniteInput,
            StepError::SingularAttitude { .. } => strato_status::SingularAttitude,
            StepError::NonFiniteState | StepError::Diverged { .. } => strato_status::Diverged,
            StepError::InvalidStep { .. } => strato_status::InvalidStep,
            // A commit without an output: strato_controller_step computes the output itself, so
            // this means there is no sample to advance from.
            StepError::NoSample => strato_status::NoSample,
        }
    }
}

/// The static, NUL-terminated description of a status value (any integer is accepted; unknown
/// values get "unknown status"). The pointer stays valid for the life of the program.
#[no_mangle]
pub extern "C" fn strato_status_message(status: i32) -> *const c_char {
    boundary! {
        strato_status::from_code(status).map_or(c"unknown status", strato_status::message).as_ptr()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_errors_map_to_their_status() {
        // C callers branch on these values; each core refusal has its own.
        assert_eq!(strato_status::from(StepError::NonFiniteInput { what: "y" }), strato_status::NonFiniteInput);
        assert_eq!(strato_status::from(StepError::SingularAttitude { theta: 1.57 }), strato_status::SingularAttitude);
        assert_eq!(strato_status::from(StepError::NonFiniteState), strato_status::Diverged);
        let diverged = StepError::Diverged { quantity: "x2_hat", channel: 2, value: 2e3, bound: 1e3 };
        assert_eq!(strato_status::from(diverged), strato_status::Diverged);
        assert_eq!(strato_status::from(StepError::NoSample), strato_status::NoSample);
        assert_eq!(strato_status::from(StepError::InvalidStep { dt: 0.0 }), strato_status::InvalidStep);
    }

    #[test]
    fn every_status_has_its_own_message() {
        // A C caller prints strato_status_message(s) for any s it got back: each must say
        // something specific, and values outside the enum must not crash.
        let unknown = unsafe { CStr::from_ptr(strato_status_message(-7)) };
        let mut seen = std::collections::HashSet::new();
        for s in strato_status::ALL {
            let m = unsafe { CStr::from_ptr(strato_status_message(s as i32)) };
            assert_eq!(m, s.message());
            assert_ne!(m, unknown, "{s:?}");
            assert!(seen.insert(m.to_owned()), "duplicate message for {s:?}");
        }
        assert_eq!(unknown.to_str().unwrap(), "unknown status");
    }

    #[test]
    fn all_lists_every_value_once_in_order() {
        // from_code reads ALL: a status missing from it would print "unknown status". The values
        // 0..=12 are consecutive and PANIC is 100 (fixed by the ABI).
        let codes: Vec<i32> = strato_status::ALL.iter().map(|s| *s as i32).collect();
        assert_eq!(codes, (0..=12).chain([100]).collect::<Vec<_>>());
        for code in -5..200 {
            assert_eq!(strato_status::from_code(code).map(|s| s as i32), codes.contains(&code).then_some(code));
        }
    }
}
