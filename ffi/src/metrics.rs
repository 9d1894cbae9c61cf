//! `strato_metrics_accumulator` and `strato_metrics`: core's performance metrics (docs/scenario.md,
//! "Metrics") so that a C loop reports exactly the numbers `strato simulate --json` prints.
use crate::boundary::{boundary, try_vec6};
use crate::handle::{self, Castable, Memory};
use crate::status::strato_status;
use core::ffi::c_void;
use strato_core::{Metrics, MetricsAccumulator, Vector6};

/// The metrics of one run (the keys of `strato simulate --json`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct strato_metrics {
    /// IAE of the position error [m s].
    pub iae_pos: f64,
    /// IAE of the attitude error [rad s].
    pub iae_att: f64,
    /// ITAE of the position error [m s^2].
    pub itae_pos: f64,
    /// ITAE of the attitude error [rad s^2].
    pub itae_att: f64,
    /// ISE of the applied force [N^2 s].
    pub ise_force: f64,
    /// ISE of the applied torque [N^2 m^2 s].
    pub ise_torque: f64,
    /// e1 at the end of the run.
    pub final_error: [f64; 6],
    /// Time after which |zeta_e| < 1 m for good [s]; NaN if it never settles (JSON null).
    pub settle_1m: f64,
    /// Time after which |zeta_e| < 0.1 m for good [s]; NaN if it never settles (JSON null).
    pub settle_0p1m: f64,
    /// Peak |sat(u)| per channel.
    pub peak_u: [f64; 6],
    /// Total variation of sat(u) per second, per channel.
    pub tv_u: [f64; 6],
    /// RMS of |zeta_e| over the samples with t >= the accumulator's rms_from [m] (0 when there
    /// are none): with noisy sensors, the error the final error is one noisy sample of.
    /// `strato simulate` takes it over the second half (rms_from = duration / 2).
    pub rms_pos: f64,
    /// RMS of |gamma_e| over the same samples [rad].
    pub rms_att: f64,
}

impl From<Metrics> for strato_metrics {
    fn from(m: Metrics) -> Self {
        Self {
            iae_pos: m.iae_pos,
            iae_att: m.iae_att,
            itae_pos: m.itae_pos,
            itae_att: m.itae_att,
            ise_force: m.ise_force,
            ise_torque: m.ise_torque,
            final_error: m.final_error,
            settle_1m: m.settle_1m.unwrap_or(f64::NAN),
            settle_0p1m: m.settle_0p1m.unwrap_or(f64::NAN),
            peak_u: m.peak_u,
            tv_u: m.tv_u,
            rms_pos: m.rms_pos,
            rms_att: m.rms_att,
        }
    }
}

/// Accumulates metrics sample by sample in constant memory; opaque to C. Make one with
/// `strato_metrics_new` (heap) or `strato_metrics_init` (caller storage), release it with
/// `strato_metrics_free`.
#[allow(non_camel_case_types)]
pub struct strato_metrics_accumulator {
    _private: [u8; 0],
}

impl Castable for strato_metrics_accumulator {
    type RustType = MetricsAccumulator;
}

/// Bytes of caller storage that hold one accumulator on every supported target
/// (`strato_metrics_storage_size()` gives this target's exact need).
pub const STRATO_METRICS_STORAGE_SIZE: usize = 384;
/// `STRATO_METRICS_STORAGE_SIZE` in 8-byte words.
pub const STRATO_METRICS_STORAGE_WORDS: usize = STRATO_METRICS_STORAGE_SIZE / 8;
const _: () = assert!(handle::fits::<strato_metrics_accumulator>(STRATO_METRICS_STORAGE_SIZE));

/// Storage for one accumulator, sized and aligned for `strato_metrics_init`.
#[allow(non_camel_case_types)]
#[repr(C)]
pub struct strato_metrics_storage {
    /// Opaque.
    pub words: [u64; STRATO_METRICS_STORAGE_WORDS],
}

/// `STRATO_STATUS_INVALID_STEP` unless `dt` > 0 and finite.
fn check_interval(dt: f64) -> Result<(), strato_status> {
    if dt > 0.0 && dt.is_finite() {
        Ok(())
    } else {
        Err(strato_status::InvalidStep)
    }
}

/// The accumulator for samples `dt` apart, its RMS errors over t >= `rms_from`.
fn build(dt: f64, rms_from: f64) -> Result<MetricsAccumulator, strato_status> {
    check_interval(dt)?;
    if !rms_from.is_finite() {
        return Err(strato_status::NonFiniteInput);
    }
    Ok(MetricsAccumulator::new(dt).with_rms_from(rms_from))
}

/// The body of both record functions (run inside their guards): the sample held for `dt`, or
/// for the accumulator's own interval when None.
///
/// # Safety
/// As for `strato_metrics_record_over`.
unsafe fn record_body(
    m: *mut strato_metrics_accumulator,
    t: f64,
    dt: Option<f64>,
    e1: *const f64,
    u: *const f64,
) -> strato_status {
    let e1 = try_vec6!(e1);
    let u = try_vec6!(u);
    let record = |m: &mut MetricsAccumulator| {
        dt.map_or(Ok(()), check_interval)?;
        if !(t.is_finite() && all_finite(&e1) && all_finite(&u)) {
            return Err(strato_status::NonFiniteInput);
        }
        match dt {
            Some(dt) => m.record_over(t, dt, &e1, &u),
            None => m.record(t, &e1, &u),
        }
        Ok(())
    };
    // SAFETY: NULL or a live handle by contract.
    unsafe { handle::update(m, record) }
}

fn all_finite(v: &Vector6) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// A new accumulator for samples `dt` seconds apart, on the heap (hosted library only); its
/// rms_pos and rms_att are over the whole run (strato_metrics_new_rms_from chooses the start).
/// `STRATO_STATUS_INVALID_STEP` unless dt > 0 and finite.
///
/// Statuses: OK, NULL_ARGUMENT, INVALID_STEP.
///
/// # Safety
/// `out` is NULL or writable.
#[cfg(feature = "std")]
#[no_mangle]
pub unsafe extern "C" fn strato_metrics_new(dt: f64, out: *mut *mut strato_metrics_accumulator) -> strato_status {
    boundary! {
        // SAFETY: out is NULL or writable by contract.
        unsafe { handle::create(Memory::Heap, out, || build(dt, 0.0)) }
    }
}

/// `strato_metrics_new` whose rms_pos and rms_att count only the samples at t >= `rms_from`
/// [s]: `rms_from = duration / 2` gives the second half of a run, as `strato simulate` reports
/// it. `STRATO_STATUS_NON_FINITE_INPUT` unless rms_from is finite (any finite value; <= 0 is the
/// whole run).
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, INVALID_STEP.
///
/// # Safety
/// `out` is NULL or writable.
#[cfg(feature = "std")]
#[no_mangle]
pub unsafe extern "C" fn strato_metrics_new_rms_from(
    dt: f64,
    rms_from: f64,
    out: *mut *mut strato_metrics_accumulator,
) -> strato_status {
    boundary! {
        // SAFETY: out is NULL or writable by contract.
        unsafe { handle::create(Memory::Heap, out, || build(dt, rms_from)) }
    }
}

/// A new accumulator in `size` bytes of the caller's `storage`, allocating nothing (see
/// strato_controller_init); RMS errors over the whole run, as strato_metrics_new. `STRATO_STATUS_BAD_STORAGE` unless `size >=
/// strato_metrics_storage_size()` and `storage` is aligned to `STRATO_STORAGE_ALIGN`;
/// `STRATO_STATUS_INVALID_STEP` unless dt > 0 and finite.
///
/// Statuses: OK, NULL_ARGUMENT, BAD_STORAGE, INVALID_STEP.
///
/// # Safety
/// `storage` is NULL or `size` writable bytes that nothing else uses while the handle lives;
/// `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn strato_metrics_init(
    storage: *mut c_void,
    size: usize,
    dt: f64,
    out: *mut *mut strato_metrics_accumulator,
) -> strato_status {
    boundary! {
        // SAFETY: storage and out as the caller guarantees.
        unsafe { handle::create(Memory::Caller { storage, size }, out, || build(dt, 0.0)) }
    }
}

/// `strato_metrics_init` with the start of the RMS errors, as strato_metrics_new_rms_from.
///
/// Statuses: OK, NULL_ARGUMENT, BAD_STORAGE, NON_FINITE_INPUT, INVALID_STEP.
///
/// # Safety
/// `storage` is NULL or `size` writable bytes that nothing else uses while the handle lives;
/// `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn strato_metrics_init_rms_from(
    storage: *mut c_void,
    size: usize,
    dt: f64,
    rms_from: f64,
    out: *mut *mut strato_metrics_accumulator,
) -> strato_status {
    boundary! {
        // SAFETY: storage and out as the caller guarantees.
        unsafe { handle::create(Memory::Caller { storage, size }, out, || build(dt, rms_from)) }
    }
}

/// The bytes of storage `strato_metrics_init` needs on this target (at most
/// `STRATO_METRICS_STORAGE_SIZE`).
#[no_mangle]
pub extern "C" fn strato_metrics_storage_size() -> usize {
    boundary! { handle::storage_size::<strato_metrics_accumulator>() }
}

/// Releases an accumulator made by `strato_metrics_new` or `strato_metrics_init`. NULL is
/// accepted and does nothing.
///
/// # Safety
/// `m` is NULL or a live handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn strato_metrics_free(m: *mut strato_metrics_accumulator) {
    boundary! { unsafe { handle::free(m) } }
}

/// Adds the sample at time `t` with tracking error `e1` and applied input `u` (6 doubles each;
/// take e1 from strato_controller_e1 and u from strato_controller_step), held for the `dt` the
/// accumulator was made with.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT.
///
/// # Safety
/// `m` is NULL or a live handle; `e1` and `u` are NULL or 6 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_metrics_record(
    m: *mut strato_metrics_accumulator,
    t: f64,
    e1: *const f64,
    u: *const f64,
) -> strato_status {
    boundary! { unsafe { record_body(m, t, None, e1, u) } }
}

/// Adds the sample at time `t` held for `dt` seconds (a loop whose sample time varies, driven
/// by strato_controller_step_at): each sample counts with its own interval, as in the native
/// simulation's `step_over`. `STRATO_STATUS_INVALID_STEP` unless dt > 0 and finite.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, INVALID_STEP.
///
/// # Safety
/// `m` is NULL or a live handle; `e1` and `u` are NULL or 6 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_metrics_record_over(
    m: *mut strato_metrics_accumulator,
    t: f64,
    dt: f64,
    e1: *const f64,
    u: *const f64,
) -> strato_status {
    boundary! { unsafe { record_body(m, t, Some(dt), e1, u) } }
}

/// The metrics at the end time `t_end` with the final error `e_final` (6 doubles; the error at
/// the state after the last step, from strato_controller_tracking_error). The accumulator is
/// unchanged, so this can be called at any point of a run.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT.
///
/// # Safety
/// `m` is NULL or a live handle; `e_final` is NULL or 6 readable doubles; `out` NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn strato_metrics_finish(
    m: *const strato_metrics_accumulator,
    t_end: f64,
    e_final: *const f64,
    out: *mut strato_metrics,
) -> strato_status {
    boundary! {
        let e = try_vec6!(e_final);
        let finish = |m: &MetricsAccumulator| {
            if !(t_end.is_finite() && all_finite(&e)) {
                return Err(strato_status::NonFiniteInput);
            }
            Ok(strato_metrics::from(m.finish(t_end, &e)))
        };
        // SAFETY: m and out as the caller guarantees.
        unsafe { handle::query(m, out, finish) }
    }
}
