//! `strato_controller`: an opaque handle on core's `TrackingController`. A step is core's one
//! sampled step (`TrackingController::step`: the observer's correction with y and the law, then
//! the prediction over the interval in substeps of at most max_step), so a C loop reproduces the
//! native `sampled` simulation bit for bit; core refuses atomically, and this boundary only
//! translates, keeps what the accessors report, and remembers why the last call was refused.
use crate::boundary::{boundary, try_vec6};
use crate::config_error::strato_config_error;
use crate::controller_config::strato_controller_config;
use crate::handle::{self, Castable, Configured, Memory};
use crate::status::strato_status;
use core::ffi::{c_char, c_void};
use strato_core::discrete_observer::MAX_SAMPLE_TIME;
use strato_core::{
    ConfigError, Freshness, ObserverKind, ObserverReport, ReferencePoint, ReferenceSource, SampledReference, StepError,
    TrackingController, Vector6,
};

/// `fresh_mask` bit: the position group of y (x, y, z) is a new measurement at this sample (a
/// GNSS fix).
pub const STRATO_FRESH_POSITION: u32 = 1;
/// `fresh_mask` bit: the attitude group of y (phi, theta, psi) is a new measurement (an AHRS
/// output).
pub const STRATO_FRESH_ATTITUDE: u32 = 2;
/// `fresh_mask`: both groups new, what strato_controller_step and _step_at assume.
pub const STRATO_FRESH_ALL: u32 = STRATO_FRESH_POSITION | STRATO_FRESH_ATTITUDE;

/// A running controller, opaque to C. Make one with `strato_controller_new` (on the heap) or
/// `strato_controller_init` (in the caller's storage), release it with `strato_controller_free`.
/// Not thread-safe: use one handle from one thread at a time.
#[allow(non_camel_case_types)]
pub struct strato_controller {
    _private: [u8; 0],
}

/// What a `strato_controller` handle stands for.
pub(crate) struct Controller {
    inner: TrackingController,
    sample_time: f64,
    /// What the accessors report of the last accepted step.
    last: Option<LastSample>,
    /// Why the last refused call was refused (for strato_controller_last_error).
    last_error: Option<Refusal>,
}

/// Why a call on a controller was refused: core's reason, or an argument the boundary refused
/// before core saw it.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Refusal {
    Step(StepError),
    /// A freshness mask with bits that mean nothing.
    FreshMask(u32),
}

impl From<StepError> for Refusal {
    fn from(e: StepError) -> Self {
        Refusal::Step(e)
    }
}

impl core::fmt::Display for Refusal {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Refusal::Step(e) => e.fmt(f),
            Refusal::FreshMask(m) => write!(
                f,
                "invalid fresh_mask = {m:#x}: allowed a combination of STRATO_FRESH_POSITION (0x1) and \
                 STRATO_FRESH_ATTITUDE (0x2)"
            ),
        }
    }
}

/// The freshness a C mask stands for; None when it has other bits (a caller's bug, or a group a
/// later version defines: refused rather than ignored).
fn freshness_of(mask: u32) -> Option<Freshness> {
    (mask & !STRATO_FRESH_ALL == 0).then(|| Freshness::from_bits(mask))
}

impl Castable for strato_controller {
    type RustType = Controller;
}

/// Bytes of caller storage that hold one controller on every supported target (a static buffer
/// for `strato_controller_init`; `strato_controller_storage_size()` gives this target's exact
/// need, which is at most this).
pub const STRATO_CONTROLLER_STORAGE_SIZE: usize = 5120;
/// `STRATO_CONTROLLER_STORAGE_SIZE` in 8-byte words.
pub const STRATO_CONTROLLER_STORAGE_WORDS: usize = STRATO_CONTROLLER_STORAGE_SIZE / 8;
const _: () = assert!(handle::fits::<strato_controller>(STRATO_CONTROLLER_STORAGE_SIZE));

/// Storage for one controller, sized and aligned for `strato_controller_init` (e.g. a static
/// variable on a microcontroller).
#[allow(non_camel_case_types)]
#[repr(C)]
pub struct strato_controller_storage {
    /// Opaque.
    pub words: [u64; STRATO_CONTROLLER_STORAGE_WORDS],
}

/// The part of a step's `ControlOutput` the accessors report (kept small: it is copied on every
/// step).
#[derive(Clone, Copy)]
struct LastSample {
    e1: Vector6,
    s: Vector6,
    u_raw: Vector6,
    u: Vector6,
    restarted: bool,
}

impl Configured for strato_controller {
    type Config = strato_controller_config;
    /// The controller `config` describes, validated completely by core.
    fn build(config: &strato_controller_config) -> Result<Controller, ConfigError> {
        let (cfg, reference, sample_time) = config.validated()?;
        let inner = TrackingController::with_reference(&cfg, reference)?;
        Ok(Controller { inner, sample_time, last: None, last_error: None })
    }
}

impl Controller {
    /// One sample at (t, y) held for h (the configured sample time if None), where only the
    /// groups of `fresh_mask` are new measurements: core's step, nothing else.
    fn step(&mut self, t: f64, y: &Vector6, fresh_mask: u32, h: Option<f64>) -> Result<Vector6, strato_status> {
        let Some(fresh) = freshness_of(fresh_mask) else {
            self.last_error = Some(Refusal::FreshMask(fresh_mask));
            return Err(strato_status::InvalidArgument);
        };
        match self.inner.step_fresh(t, y, fresh, h.unwrap_or(self.sample_time)) {
            Ok(out) => {
                self.last =
                    Some(LastSample { e1: out.e1, s: out.s, u_raw: out.u_raw, u: out.u, restarted: out.restarted });
                self.last_error = None;
                Ok(out.u)
            }
            Err(e) => {
                self.last_error = Some(e.into());
                Err(e.into())
            }
        }
    }

    /// Back to a fresh controller.
    fn reset(&mut self) {
        self.inner.reset();
        self.last = None;
        self.last_error = None;
    }

    /// The external reference point to follow from now on.
    fn set_reference(&mut self, point: ReferencePoint) -> Result<(), strato_status> {
        if !matches!(self.inner.reference(), ReferenceSource::External(_)) {
            return Err(strato_status::ReferenceNotExternal);
        }
        self.inner.set_reference(ReferenceSource::External(SampledReference { point })).map_err(|e| {
            self.last_error = Some(e.into());
            e.into()
        })
    }

    /// What the accessors of the last step report, once there was one.
    fn last(&self) -> Result<LastSample, strato_status> {
        self.last.ok_or(strato_status::NoSample)
    }

    /// The longest sample time the configured observer is meant for.
    fn max_sample_time(&self) -> f64 {
        match self.inner.config().observer {
            ObserverKind::Eso => self.inner.eso().max_sample_time(),
            ObserverKind::Discrete => MAX_SAMPLE_TIME,
        }
    }
}

/// The body of the four step functions (run inside their guards).
///
/// # Safety
/// As for `strato_controller_step_fresh_at`.
unsafe fn step_body(
    c: *mut strato_controller,
    t: f64,
    h: Option<f64>,
    y: *const f64,
    fresh_mask: u32,
    u_out: *mut f64,
) -> strato_status {
    let y = try_vec6!(y);
    // SAFETY: as the caller guarantees.
    unsafe { handle::call(c, u_out, |c| c.step(t, &y, fresh_mask, h)) }
}

/// Builds a controller from `config` on the heap (hosted library only). On success `*out` owns
/// the new handle. `STRATO_STATUS_VERSION_MISMATCH` (nothing read past `config->size`, nothing
/// written) when `config->size` is not this library's size of the struct. On
/// `STRATO_STATUS_INVALID_CONFIG`, `*error` (if `error` is not NULL) says which field, which value
/// and what is allowed (e.g. "invalid omega_o[1] = 0: allowed omega_o > 0 rad/s (and finite)");
/// `*out` is left untouched on any failure.
///
/// Statuses: OK, NULL_ARGUMENT, VERSION_MISMATCH, INVALID_CONFIG.
///
/// # Safety
/// `config` is NULL or a config struct filled by strato_controller_config_default (of any
/// version: only its size field is read until that matches); `out` is NULL or writable; `error`
/// is NULL or writable.
#[cfg(feature = "std")]
#[no_mangle]
pub unsafe extern "C" fn strato_controller_new(
    config: *const strato_controller_config,
    out: *mut *mut strato_controller,
    error: *mut strato_config_error,
) -> strato_status {
    boundary! {
        // SAFETY: config, out and error as the caller guarantees.
        unsafe { handle::create_configured(Memory::Heap, config, out, error) }
    }
}

/// Builds a controller from `config` in `size` bytes of the caller's `storage` (every build;
/// the only constructor of the bare-metal library, which has no heap). Nothing is allocated: the
/// handle written to `*out` is `storage` itself, valid until `strato_controller_free` or until
/// the storage is reused. `STRATO_STATUS_BAD_STORAGE` unless `size >=
/// strato_controller_storage_size()` and `storage` is aligned to `STRATO_STORAGE_ALIGN` (a
/// `strato_controller_storage` is both). Otherwise as `strato_controller_new`.
///
/// Statuses: OK, NULL_ARGUMENT, VERSION_MISMATCH, BAD_STORAGE, INVALID_CONFIG.
///
/// # Safety
/// `storage` is NULL or `size` writable bytes that nothing else uses while the handle lives;
/// `config`, `out` and `error` as for strato_controller_new.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_init(
    storage: *mut c_void,
    size: usize,
    config: *const strato_controller_config,
    out: *mut *mut strato_controller,
    error: *mut strato_config_error,
) -> strato_status {
    boundary! {
        // SAFETY: storage, config, out and error as the caller guarantees.
        unsafe { handle::create_configured(Memory::Caller { storage, size }, config, out, error) }
    }
}

/// The bytes of storage `strato_controller_init` needs on this target (at most
/// `STRATO_CONTROLLER_STORAGE_SIZE`).
#[no_mangle]
pub extern "C" fn strato_controller_storage_size() -> usize {
    boundary! { handle::storage_size::<strato_controller>() }
}

/// Releases a controller made by `strato_controller_new` (its memory goes back to the heap) or
/// by `strato_controller_init` (its storage is the caller's again). NULL is accepted and does
/// nothing.
///
/// # Safety
/// `c` is NULL or a live handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_free(c: *mut strato_controller) {
    boundary! { unsafe { handle::free(c) } }
}

/// Back to the state of a fresh controller (x1_hat is taken from the next measurement). The
/// external reference point, if any, is kept.
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `c` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_reset(c: *mut strato_controller) -> strato_status {
    boundary! {
        // SAFETY: NULL or a live handle by contract.
        unsafe {
            handle::update(c, |c| {
                c.reset();
                Ok(())
            })
        }
    }
}

/// One control sample at the configured rate: reads the measurement `y` (6 doubles: x, y, z
/// [m], phi, theta, psi [rad]) taken at time `t` [s], writes sat(u) (6 doubles: forces [N],
/// torques [N m]) to `u_out`, and advances the controller over `sample_time` with y and u held.
/// Call it every `sample_time` seconds with t accumulated as t += sample_time. Allocation-free.
/// A measurement more than 1 km from the position estimate restarts the controller from it
/// (see strato_controller_restarted). `STRATO_STATUS_DIVERGED` when the run has diverged (strato_controller_last_error names the
/// channel); u is never NaN. On any status other than OK nothing changes and `u_out` is not
/// written.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, SINGULAR_ATTITUDE, DIVERGED.
///
/// # Safety
/// `c` is NULL or a live handle; `y` is NULL or 6 readable doubles; `u_out` is NULL or 6
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_step(
    c: *mut strato_controller,
    t: f64,
    y: *const f64,
    u_out: *mut f64,
) -> strato_status {
    boundary! { unsafe { step_body(c, t, None, y, STRATO_FRESH_ALL, u_out) } }
}

/// `strato_controller_step` for a loop whose sample time varies (jitter): the sample (t, y) is
/// held for `dt` seconds, the actual interval until the next sample, instead of `sample_time`.
/// The observer's gains at the next sample follow dt. `STRATO_STATUS_INVALID_STEP` (nothing
/// changed) unless dt > 0 and finite. Otherwise as `strato_controller_step`.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, SINGULAR_ATTITUDE, INVALID_STEP, DIVERGED.
///
/// # Safety
/// `c` is NULL or a live handle; `y` is NULL or 6 readable doubles; `u_out` is NULL or 6
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_step_at(
    c: *mut strato_controller,
    t: f64,
    dt: f64,
    y: *const f64,
    u_out: *mut f64,
) -> strato_status {
    boundary! { unsafe { step_body(c, t, Some(dt), y, STRATO_FRESH_ALL, u_out) } }
}

/// `strato_controller_step` for sensors that do not give a new measurement at every sample (a
/// 10 Hz GNSS under a 100 Hz loop, an outage): `fresh_mask` says which groups of `y` are new
/// measurements at this sample (`STRATO_FRESH_POSITION`, `STRATO_FRESH_ATTITUDE`, both =
/// `STRATO_FRESH_ALL`, or 0 for none). The observer corrects only the fresh groups, with the gains
/// of the time since that group's last correction, and predicts the others; the a-priori
/// estimate stands in for a stale group's y in the law, so the values passed for a stale group
/// are not used (pass the last measurement; they must still be finite). A position that is
/// not fresh never restarts the controller. With `STRATO_FRESH_ALL` this is exactly
/// strato_controller_step. `STRATO_STATUS_INVALID_ARGUMENT` (nothing changed,
/// strato_controller_last_error names the mask) when `fresh_mask` has any other bit. Otherwise
/// as `strato_controller_step`.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, SINGULAR_ATTITUDE, DIVERGED, INVALID_ARGUMENT.
///
/// # Safety
/// `c` is NULL or a live handle; `y` is NULL or 6 readable doubles; `u_out` is NULL or 6
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_step_fresh(
    c: *mut strato_controller,
    t: f64,
    y: *const f64,
    fresh_mask: u32,
    u_out: *mut f64,
) -> strato_status {
    boundary! { unsafe { step_body(c, t, None, y, fresh_mask, u_out) } }
}

/// `strato_controller_step_fresh` held for `dt` seconds, as `strato_controller_step_at`: a
/// jittered loop with sensors of their own rates.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, SINGULAR_ATTITUDE, INVALID_STEP, DIVERGED,
/// INVALID_ARGUMENT.
///
/// # Safety
/// `c` is NULL or a live handle; `y` is NULL or 6 readable doubles; `u_out` is NULL or 6
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_step_fresh_at(
    c: *mut strato_controller,
    t: f64,
    dt: f64,
    y: *const f64,
    fresh_mask: u32,
    u_out: *mut f64,
) -> strato_status {
    boundary! { unsafe { step_body(c, t, Some(dt), y, fresh_mask, u_out) } }
}

/// The tracking error e1 = y - x1_d(t) (yaw wrapped) at (t, y), without changing anything:
/// e.g. the final error after the last step.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT.
///
/// # Safety
/// `c` is NULL or a live handle; `y` is NULL or 6 readable doubles; `e_out` is NULL or 6
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_tracking_error(
    c: *const strato_controller,
    t: f64,
    y: *const f64,
    e_out: *mut f64,
) -> strato_status {
    boundary! {
        let y = try_vec6!(y);
        // SAFETY: c and e_out as the caller guarantees.
        unsafe { handle::query(c, e_out, |c| c.inner.tracking_error(t, &y).map_err(strato_status::from)) }
    }
}

/// Sets the reference point (position x1_d, velocity and acceleration, 6 doubles each) that a
/// controller built with STRATO_REFERENCE_EXTERNAL follows until the next call. It is zero until
/// first set. `STRATO_STATUS_REFERENCE_NOT_EXTERNAL` for a helix controller.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, REFERENCE_NOT_EXTERNAL.
///
/// # Safety
/// `c` is NULL or a live handle; each array is NULL or 6 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_set_reference(
    c: *mut strato_controller,
    pos: *const f64,
    vel: *const f64,
    acc: *const f64,
) -> strato_status {
    boundary! {
        let point = ReferencePoint { pos: try_vec6!(pos), vel: try_vec6!(vel), acc: try_vec6!(acc) };
        // SAFETY: NULL or a live handle by contract.
        unsafe { handle::update(c, |c| c.set_reference(point)) }
    }
}

/// Observer estimate x1_hat (6 doubles) between samples: the a-priori estimate at the next
/// sample, predicted over the last interval (the next step corrects it with the measurement).
/// Zero before the first step.
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_x1_hat(c: *const strato_controller, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| Ok(c.inner.state().x1_hat)) } }
}

/// Observer estimate x2_hat of x1_dot (6 doubles) between samples (a priori, as x1_hat).
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_x2_hat(c: *const strato_controller, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| Ok(c.inner.state().x2_hat)) } }
}

/// Observer estimate D_hat of the lumped disturbance (6 doubles) between samples (a priori).
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_d_hat(c: *const strato_controller, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| Ok(c.inner.state().d_hat)) } }
}

/// Tracking error e1 = y - x1_d of the last step (6 doubles). `STRATO_STATUS_NO_SAMPLE` before
/// the first step.
///
/// Statuses: OK, NULL_ARGUMENT, NO_SAMPLE.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_e1(c: *const strato_controller, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| c.last().map(|l| l.e1)) } }
}

/// Sliding variable s of the last step (6 doubles). `STRATO_STATUS_NO_SAMPLE` before the first.
///
/// Statuses: OK, NULL_ARGUMENT, NO_SAMPLE.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_s(c: *const strato_controller, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| c.last().map(|l| l.s)) } }
}

/// Unsaturated control u of the last step (6 doubles). `STRATO_STATUS_NO_SAMPLE` before the first.
///
/// Statuses: OK, NULL_ARGUMENT, NO_SAMPLE.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_u_raw(c: *const strato_controller, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| c.last().map(|l| l.u_raw)) } }
}

/// Saturated control sat(u) of the last step (6 doubles; what step wrote to u_out).
///
/// Statuses: OK, NULL_ARGUMENT, NO_SAMPLE.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_u(c: *const strato_controller, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| c.last().map(|l| l.u)) } }
}

/// Writes 1 to `out` when the last accepted step restarted the controller from its measurement,
/// else 0. A measurement farther than 1 km from the position estimate on x, y or z is taken as a
/// new start, as after strato_controller_reset (x2_hat = x2_hat0, D_hat = d_hat0, lambda = 0, no
/// correction; docs/control.md, "Restart on an impossible jump"): e.g. a loop that fed zeros
/// before its sensor was ready. `STRATO_STATUS_NO_SAMPLE` before the first step.
///
/// Statuses: OK, NULL_ARGUMENT, NO_SAMPLE.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_restarted(c: *const strato_controller, out: *mut i32) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| c.last().map(|l| i32::from(l.restarted))) } }
}

/// The longest sample time [s] the configured observer is meant for: h l sample_time <= 0.1
/// for STRATO_OBSERVER_ESO (2e-4 s with the paper's gains; longer samples bias its estimates),
/// 0.1 s for STRATO_OBSERVER_DISCRETE.
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_max_sample_time(
    c: *const strato_controller,
    out: *mut f64,
) -> strato_status {
    boundary! { unsafe { handle::query(c, out, |c| Ok(c.max_sample_time())) } }
}

/// Writes core's advice on sampling this controller every `h` seconds (e.g. the paper's ESO at
/// 10 ms: biased, "sample faster, lower h or l, or use observer = discrete"), NUL-terminated and
/// truncated to `len` bytes, or "" when h is fine for the configured observer. 512 bytes always
/// suffice. Advice only: a step at such h is still taken.
///
/// Statuses: OK, NULL_ARGUMENT, INVALID_STEP.
///
/// # Safety
/// `c` is NULL or a live handle; `buf` is NULL or `len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_sampling_advice(
    c: *const strato_controller,
    h: f64,
    buf: *mut c_char,
    len: usize,
) -> strato_status {
    boundary! {
        let advice = |c: &Controller| {
            if !(h > 0.0 && h.is_finite()) {
                return Err(strato_status::InvalidStep);
            }
            Ok(c.inner.sampling_advice(h))
        };
        // SAFETY: c and buf as the caller guarantees.
        unsafe { handle::query_text::<_, _, 512>(c, buf, len, advice) }
    }
}

/// Writes why the last refused call on this handle was refused (e.g. "diverged: u[1] (Fx) = NaN
/// is not finite", or "singular attitude: theta = 1.5707963267948966 rad is within 0.001 rad of
/// +-90 deg ..."), NUL-terminated and truncated to `len` bytes; "" when the last step succeeded.
/// 256 bytes always suffice.
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `c` is NULL or a live handle; `buf` is NULL or `len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_last_error(
    c: *const strato_controller,
    buf: *mut c_char,
    len: usize,
) -> strato_status {
    boundary! { unsafe { handle::query_text::<_, _, 256>(c, buf, len, |c| Ok(c.last_error)) } }
}

/// The discrete observer's effective correction gains at one sample time and the poles of each
/// channel's error system e+ = (I - K H) A e+ (docs/control.md): on a channel with a declared
/// `measurement_noise` the steady-state Kalman gains, elsewhere the triple pole of `omega_o`.
/// Arrays are per channel (x, y, z, phi, theta, psi); poles three per channel. Filled by
/// `strato_controller_observer_gains`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct strato_observer_gains {
    /// The sample time T the gains are for [s].
    pub sample_time: f64,
    /// The controller's observer (STRATO_OBSERVER_DISCRETE or STRATO_OBSERVER_ESO). With the ESO
    /// these are the gains the discrete observer would use; the controller does not use them.
    pub observer: i32,
    /// 1 on a channel whose gains are the Kalman gains of a declared measurement_noise, else 0.
    pub declared: [i32; 6],
    /// Position gain L1 [1].
    pub l1: [f64; 6],
    /// Velocity gain L2 [1/s].
    pub l2: [f64; 6],
    /// Disturbance gain L3 [1/s2].
    pub l3: [f64; 6],
    /// Real parts of the three discrete poles z of each channel (|z| < 1: stable).
    pub pole_re: [[f64; 3]; 6],
    /// Imaginary parts of the poles.
    pub pole_im: [[f64; 3]; 6],
    /// The equivalent continuous-time rate of each pole, -ln|z| / T [rad/s]: omega_o for the
    /// triple pole of omega_o; INFINITY for a pole at 0 (deadbeat).
    pub pole_rate: [[f64; 3]; 6],
}

impl strato_observer_gains {
    /// Core's report as the C struct; None when a gain or a pole is not finite (a T so short
    /// that the gains overflow).
    fn of(report: &ObserverReport, observer: ObserverKind) -> Option<Self> {
        let t = report.sample_time;
        let g = &report.gains;
        let poles = |f: &dyn Fn(&strato_core::kalman::Pole) -> f64| {
            core::array::from_fn(|i| core::array::from_fn(|j| f(&report.poles[i][j])))
        };
        let out = Self {
            sample_time: t,
            observer: match observer {
                ObserverKind::Eso => crate::controller_config::STRATO_OBSERVER_ESO,
                ObserverKind::Discrete => crate::controller_config::STRATO_OBSERVER_DISCRETE,
            },
            declared: report.declared.map(i32::from),
            l1: g.l1.into(),
            l2: g.l2.into(),
            l3: g.l3.into(),
            pole_re: poles(&|p| p.re),
            pole_im: poles(&|p| p.im),
            pole_rate: poles(&|p| p.rate(t)),
        };
        let finite = [out.l1, out.l2, out.l3].iter().flatten().all(|x| x.is_finite())
            && [out.pole_re, out.pole_im].iter().flatten().flatten().all(|x| x.is_finite());
        finite.then_some(out)
    }
}

/// Writes to `out` the observer's gains at sample time `sample_time` [s] and the poles they
/// give, per channel (see strato_observer_gains): e.g. at cfg.sample_time, or at 0.1 s for the
/// position group of a 10 Hz GNSS under strato_controller_step_fresh (its corrections come
/// every 0.1 s). Pass `size = sizeof *out`: `STRATO_STATUS_VERSION_MISMATCH` (nothing written)
/// when that is not this library's size of the struct. `STRATO_STATUS_INVALID_STEP` unless
/// sample_time > 0 and finite (and long enough that the gains are finite). Changes nothing;
/// allocates nothing, but solves a Riccati equation per declared channel: call it at
/// configuration, not in the loop.
///
/// Statuses: OK, NULL_ARGUMENT, VERSION_MISMATCH, INVALID_STEP.
///
/// # Safety
/// `c` is NULL or a live handle; `out` is NULL or `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn strato_controller_observer_gains(
    c: *const strato_controller,
    sample_time: f64,
    out: *mut strato_observer_gains,
    size: usize,
) -> strato_status {
    boundary! {
        let read = |c: &Controller| {
            if size != core::mem::size_of::<strato_observer_gains>() {
                return Err(strato_status::VersionMismatch);
            }
            if !(sample_time > 0.0 && sample_time.is_finite()) {
                return Err(strato_status::InvalidStep);
            }
            let report = c.inner.observer_report(sample_time);
            strato_observer_gains::of(&report, c.inner.config().observer).ok_or(strato_status::InvalidStep)
        };
        // SAFETY: c and out as the caller guarantees (out is written only when size matched).
        unsafe { handle::query(c, out, read) }
    }
}
