//! `strato_airship`: an opaque handle on core's simulated airship (plant and its disturbance) so
//! that a C program can close the loop without Rust. `strato_airship_step` is the plant half of
//! the native `sampled` loop: RK4 substeps of at most max_step with u held, D(t) at stage times,
//! and the simulation's bound on the airship's velocities. The airship flies in the wind field
//! of its config (`strato_wind`) plus a held uniform wind set from outside
//! (`strato_airship_set_wind`, as the airship FMU's `wind` inputs), and reports its air data
//! (docs/model.md, "Wind").
use crate::boundary::{boundary, try_vec3, try_vec6, write_config, SizedConfig};
use crate::config_error::strato_config_error;
use crate::handle::{self, Castable, Configured, Memory};
use crate::model::strato_model_params;
use crate::status::strato_status;
use crate::wind::strato_wind;
use core::ffi::{c_char, c_void};
use strato_core::schema::ATMOSPHERE;
use strato_core::{
    Atmosphere, ConfigError, Disturbance, InitialState, ModelParams, Plant, PlantState, StepError, Vector3, Vector6,
    WindConfig,
};

/// Major version of the layout of `strato_airship_config`. Version 3 (this header) added
/// `atmosphere` and `wind`; version 2 had added the leading `size` field. Older layouts are
/// refused.
pub const STRATO_AIRSHIP_CONFIG_VERSION: u32 = 3;

/// `atmosphere`: the model's constant rho (the default).
pub const STRATO_ATMOSPHERE_CONSTANT: i32 = 1;
/// `atmosphere`: the ISA 1976 density at the airship's altitude.
pub const STRATO_ATMOSPHERE_ISA: i32 = 2;

/// `disturbance`: none.
pub const STRATO_DISTURBANCE_NONE: i32 = 0;
/// `disturbance`: the paper's eq. 60, scaled (the default).
pub const STRATO_DISTURBANCE_PAPER: i32 = 1;

/// Everything an airship is built from. Start from `strato_airship_config_default(&cfg,
/// sizeof cfg)`. Layout version 3 (`STRATO_AIRSHIP_CONFIG_VERSION`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct strato_airship_config {
    /// sizeof(strato_airship_config) of the header the program was compiled with; set by
    /// strato_airship_config_default, checked by the constructors. Do not change it.
    pub size: u32,
    /// Physical parameters (the plant's, which may differ from the controller's nominal model).
    pub params: strato_model_params,
    /// Initial x1 = (x, y, z [m], phi, theta, psi [rad]) in the earth frame.
    pub initial_x1: [f64; 6],
    /// Initial body velocities nu = (u, v, w [m/s], p, q, r [rad/s]).
    pub initial_nu: [f64; 6],
    /// STRATO_DISTURBANCE_NONE or STRATO_DISTURBANCE_PAPER.
    pub disturbance: i32,
    /// Amplitude factor of the paper's disturbance (1 = the paper).
    pub disturbance_scale: f64,
    /// Frequency factor of the paper's disturbance (1 = the paper's 0.1 rad/s).
    pub disturbance_frequency_scale: f64,
    /// Longest RK4 substep [s] (1e-3).
    pub max_step: f64,
    /// Air density of the plant: 1 = the model's constant rho, 2 = ISA 1976 at the altitude
    /// (buoyancy scaled with it; the controller keeps the constant rho). Allowed: 1 (constant) or
    /// 2 (isa). Default: 1 (constant).
    pub atmosphere: i32,
    /// The wind field (default: still air). `strato_airship_set_wind` adds a uniform wind to it.
    pub wind: strato_wind,
}

// SAFETY: repr(C), and the first field is `size: u32`.
unsafe impl SizedConfig for strato_airship_config {}

impl strato_airship_config {
    /// The paper's scenario: strato80, its initial state, the paper's disturbance.
    pub fn paper_default() -> Self {
        let x0 = InitialState::default().state();
        Self {
            size: Self::SIZE,
            params: ModelParams::strato80().into(),
            initial_x1: x0.x1.into(),
            initial_nu: x0.nu.into(),
            disturbance: STRATO_DISTURBANCE_PAPER,
            disturbance_scale: 1.0,
            disturbance_frequency_scale: 1.0,
            max_step: strato_core::ControllerConfig::default().max_step,
            atmosphere: Atmosphere::default().code(),
            wind: WindConfig::default().into(),
        }
    }

    fn validated(&self) -> Result<(Plant, PlantState, f64), ConfigError> {
        let disturbance = match self.disturbance {
            STRATO_DISTURBANCE_NONE => Disturbance::None,
            STRATO_DISTURBANCE_PAPER => {
                Disturbance::Paper { scale: self.disturbance_scale, frequency_scale: self.disturbance_frequency_scale }
            }
            other => return Err(ConfigError::new("disturbance", other as f64, "0 (none) or 1 (paper)")),
        };
        if !(self.max_step > 0.0 && self.max_step.is_finite()) {
            return Err(ConfigError::new("max_step", self.max_step, "max_step > 0 and finite"));
        }
        for (name, v) in [("initial_x1", &self.initial_x1), ("initial_nu", &self.initial_nu)] {
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(ConfigError::at(name, i, v[i], "a finite number"));
            }
        }
        let state = PlantState { x1: Vector6::from(self.initial_x1), nu: Vector6::from(self.initial_nu) };
        if state.x2().is_err() {
            return Err(ConfigError::at("initial_x1", 4, self.initial_x1[4], "|theta| away from 90 deg"));
        }
        let mut atmosphere = Atmosphere::default();
        ATMOSPHERE[0].assign(&mut atmosphere, 0, f64::from(self.atmosphere))?;
        let wind = self.wind.to_core()?;
        let plant = Plant::new(self.params.to_core()?, disturbance)?.with_environment(&wind, atmosphere)?;
        Ok((plant, state, self.max_step))
    }
}

/// A simulated airship, opaque to C. Make one with `strato_airship_new` (heap) or
/// `strato_airship_init` (caller storage), release it with `strato_airship_free`.
#[allow(non_camel_case_types)]
pub struct strato_airship {
    _private: [u8; 0],
}

/// What a `strato_airship` handle stands for.
pub(crate) struct SimulatedAirship {
    plant: Plant,
    initial: PlantState,
    state: PlantState,
    max_step: f64,
    last_error: Option<StepError>,
}

impl Castable for strato_airship {
    type RustType = SimulatedAirship;
}

impl Configured for strato_airship {
    type Config = strato_airship_config;
    /// The airship `config` describes.
    fn build(config: &strato_airship_config) -> Result<SimulatedAirship, ConfigError> {
        let (plant, initial, max_step) = config.validated()?;
        Ok(SimulatedAirship { plant, initial, state: initial, max_step, last_error: None })
    }
}

impl SimulatedAirship {
    /// Advances from t by h with u held; the state changes only if the step is accepted (the
    /// turbulence cache moves to t either way, which changes no result).
    fn step(&mut self, t: f64, u: &Vector6, h: f64) -> Result<(), strato_status> {
        if t.is_finite() {
            self.plant.sync_wind(t);
        }
        let advanced = self.plant.advance(t, &self.state, u, h, self.max_step).and_then(|next| {
            next.check_bounds()?;
            Ok(next)
        });
        match advanced {
            Ok(next) => {
                self.state = next;
                self.last_error = None;
                Ok(())
            }
            Err(e) => {
                self.last_error = Some(e);
                Err(e.into())
            }
        }
    }

    /// The further constant disturbance, if finite.
    fn set_extra_disturbance(&mut self, d: Vector6) -> Result<(), strato_status> {
        if !d.iter().all(|x| x.is_finite()) {
            return Err(strato_status::NonFiniteInput);
        }
        self.plant.extra = d;
        Ok(())
    }

    /// The held external wind (NED), if finite.
    fn set_wind(&mut self, w: Vector3) -> Result<(), strato_status> {
        if !w.iter().all(|x| x.is_finite()) {
            return Err(strato_status::NonFiniteInput);
        }
        self.plant.set_external_wind(w);
        Ok(())
    }

    /// (airspeed, alpha, beta) at time t.
    fn air_data(&self, t: f64) -> Result<Vector3, strato_status> {
        if !t.is_finite() {
            return Err(strato_status::NonFiniteInput);
        }
        let a = self.plant.air_data(t, &self.state)?;
        Ok(Vector3::new(a.airspeed, a.alpha, a.beta))
    }

    /// The total wind at the airship at time t (NED).
    fn wind(&self, t: f64) -> Result<Vector3, strato_status> {
        if !t.is_finite() {
            return Err(strato_status::NonFiniteInput);
        }
        Ok(self.plant.wind_at(t, &self.state)?.0)
    }
}

/// Bytes of caller storage that hold one airship on every supported target
/// (`strato_airship_storage_size()` gives this target's exact need).
pub const STRATO_AIRSHIP_STORAGE_SIZE: usize = 3072;
/// `STRATO_AIRSHIP_STORAGE_SIZE` in 8-byte words.
pub const STRATO_AIRSHIP_STORAGE_WORDS: usize = STRATO_AIRSHIP_STORAGE_SIZE / 8;
const _: () = assert!(handle::fits::<strato_airship>(STRATO_AIRSHIP_STORAGE_SIZE));

/// Storage for one airship, sized and aligned for `strato_airship_init`.
#[allow(non_camel_case_types)]
#[repr(C)]
pub struct strato_airship_storage {
    /// Opaque.
    pub words: [u64; STRATO_AIRSHIP_STORAGE_WORDS],
}

/// Fills `out` with the paper's scenario plant (strato80, x0 = (-40, 460, -19960) m, level,
/// 4.5 m/s forward, the paper's disturbance, max_step = 1e-3 s) and `size`. Pass
/// `size = sizeof *out`: `STRATO_STATUS_VERSION_MISMATCH` (nothing written) when that is not this
/// library's size of the struct.
///
/// Statuses: OK, NULL_ARGUMENT, VERSION_MISMATCH.
///
/// # Safety
/// `out` is NULL or points to `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_config_default(out: *mut strato_airship_config, size: usize) -> strato_status {
    boundary! {
        // SAFETY: NULL or `size` writable bytes by contract.
        unsafe { write_config(out, size, strato_airship_config::paper_default()) }
    }
}

/// This library's sizeof(strato_airship_config).
#[no_mangle]
pub extern "C" fn strato_airship_config_size() -> usize {
    boundary! { core::mem::size_of::<strato_airship_config>() }
}

/// Builds an airship from `config` on the heap (hosted library only).
/// `STRATO_STATUS_VERSION_MISMATCH` (nothing written) when `config->size` is not this library's
/// size of the struct. On `STRATO_STATUS_INVALID_CONFIG`, `*error` (if not NULL) names the field,
/// value and allowed range; `*out` is written on success only.
///
/// Statuses: OK, NULL_ARGUMENT, VERSION_MISMATCH, INVALID_CONFIG.
///
/// # Safety
/// `config` is NULL or a config struct filled by strato_airship_config_default (of any version:
/// only its size field is read until that matches); `out` and `error` are NULL or writable.
#[cfg(feature = "std")]
#[no_mangle]
pub unsafe extern "C" fn strato_airship_new(
    config: *const strato_airship_config,
    out: *mut *mut strato_airship,
    error: *mut strato_config_error,
) -> strato_status {
    boundary! {
        // SAFETY: config, out and error as the caller guarantees.
        unsafe { handle::create_configured(Memory::Heap, config, out, error) }
    }
}

/// Builds an airship from `config` in `size` bytes of the caller's `storage`, allocating
/// nothing (see strato_controller_init). `STRATO_STATUS_BAD_STORAGE` unless `size >=
/// strato_airship_storage_size()` and `storage` is aligned to `STRATO_STORAGE_ALIGN`. Otherwise as
/// `strato_airship_new`.
///
/// Statuses: OK, NULL_ARGUMENT, VERSION_MISMATCH, BAD_STORAGE, INVALID_CONFIG.
///
/// # Safety
/// `storage` is NULL or `size` writable bytes that nothing else uses while the handle lives;
/// `config`, `out` and `error` as for strato_airship_new.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_init(
    storage: *mut c_void,
    size: usize,
    config: *const strato_airship_config,
    out: *mut *mut strato_airship,
    error: *mut strato_config_error,
) -> strato_status {
    boundary! {
        // SAFETY: storage, config, out and error as the caller guarantees.
        unsafe { handle::create_configured(Memory::Caller { storage, size }, config, out, error) }
    }
}

/// The bytes of storage `strato_airship_init` needs on this target (at most
/// `STRATO_AIRSHIP_STORAGE_SIZE`).
#[no_mangle]
pub extern "C" fn strato_airship_storage_size() -> usize {
    boundary! { handle::storage_size::<strato_airship>() }
}

/// Releases an airship made by `strato_airship_new` or `strato_airship_init`. NULL is accepted
/// and does nothing.
///
/// # Safety
/// `a` is NULL or a live handle, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_free(a: *mut strato_airship) {
    boundary! { unsafe { handle::free(a) } }
}

/// Back to the initial state (the extra disturbance and the held wind are kept).
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `a` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_reset(a: *mut strato_airship) -> strato_status {
    boundary! {
        // SAFETY: NULL or a live handle by contract.
        unsafe {
            handle::update(a, |a| {
                a.state = a.initial;
                a.last_error = None;
                Ok(())
            })
        }
    }
}

/// Advances the airship from time `t` by `h` seconds with the body-frame input `u` (6 doubles:
/// forces [N], torques [N m], applied as given) held. `STRATO_STATUS_DIVERGED` when the new
/// velocities leave the simulation's bounds (|nu| <= 1e3 m/s, 1e2 rad/s) or become non-finite.
/// On any status other than OK the state is unchanged.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, SINGULAR_ATTITUDE, INVALID_STEP, DIVERGED.
///
/// # Safety
/// `a` is NULL or a live handle; `u` is NULL or 6 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_step(a: *mut strato_airship, t: f64, u: *const f64, h: f64) -> strato_status {
    boundary! {
        let u = try_vec6!(u);
        // SAFETY: NULL or a live handle by contract.
        unsafe { handle::update(a, |a| a.step(t, &u, h)) }
    }
}

/// Sets a further constant acceleration disturbance in x2 coordinates (6 doubles), added to
/// D(t) from the next step on (zero at creation).
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT.
///
/// # Safety
/// `a` is NULL or a live handle; `d` is NULL or 6 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_set_extra_disturbance(a: *mut strato_airship, d: *const f64) -> strato_status {
    boundary! {
        let d = try_vec6!(d);
        // SAFETY: NULL or a live handle by contract.
        unsafe { handle::update(a, |a| a.set_extra_disturbance(d)) }
    }
}

/// Holds a uniform wind `w` = (north, east, down) [m/s] (NED: where the air moves to), added to
/// the config's wind field from the next step on, until the next call; zero (the value at
/// creation, kept by `strato_airship_reset`) leaves the field alone, bit for bit. This is the
/// airship FMU's `wind.north`, `wind.east`, `wind.down`: a weather model can drive it between
/// steps. A held value has no rate: changing it applies a step in the wind, whose impulse on the
/// added mass is not modelled. A NaN or infinite component is refused with
/// `STRATO_STATUS_NON_FINITE_INPUT`, the wind unchanged.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT.
///
/// # Safety
/// `a` is NULL or a live handle; `w` is NULL or 3 readable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_set_wind(a: *mut strato_airship, w: *const f64) -> strato_status {
    boundary! {
        let w = try_vec3!(w);
        // SAFETY: NULL or a live handle by contract.
        unsafe { handle::update(a, |a| a.set_wind(w)) }
    }
}

/// The air data at time `t` (the time the state is at: the `t + h` of the last step), 3
/// doubles: airspeed [m/s] (|v_r|, the body velocity relative to the air), angle of attack
/// alpha = atan2(w_r, u_r) [rad] and sideslip beta = asin(v_r / |v_r|) [rad] (both 0 at zero
/// airspeed). In still air v_r is the body velocity.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, SINGULAR_ATTITUDE.
///
/// # Safety
/// `a` is NULL or a live handle; `out` is NULL or 3 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_air_data(a: *const strato_airship, t: f64, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(a, out, |a| a.air_data(t)) } }
}

/// The total wind at the airship at time `t`, 3 doubles (north, east, down) [m/s]: the config's
/// field (mean, profile, turbulence, gust) plus the held wind of `strato_airship_set_wind`, the
/// `wind_north`, `wind_east`, `wind_down` of `strato simulate --csv`.
///
/// Statuses: OK, NULL_ARGUMENT, NON_FINITE_INPUT, SINGULAR_ATTITUDE.
///
/// # Safety
/// `a` is NULL or a live handle; `out` is NULL or 3 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_wind(a: *const strato_airship, t: f64, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(a, out, |a| a.wind(t)) } }
}

/// Position and attitude x1 = (x, y, z, phi, theta, psi), 6 doubles: what a sensor measures.
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `a` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_x1(a: *const strato_airship, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(a, out, |a| Ok(a.state.x1)) } }
}

/// Body velocities nu = (u, v, w, p, q, r), 6 doubles.
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `a` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_nu(a: *const strato_airship, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(a, out, |a| Ok(a.state.nu)) } }
}

/// x2 = x1_dot = R nu, 6 doubles (`STRATO_STATUS_SINGULAR_ATTITUDE` at |theta| near 90 deg).
///
/// Statuses: OK, NULL_ARGUMENT, SINGULAR_ATTITUDE.
///
/// # Safety
/// `a` is NULL or a live handle; `out` is NULL or 6 writable doubles.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_x2(a: *const strato_airship, out: *mut f64) -> strato_status {
    boundary! { unsafe { handle::query(a, out, |a| a.state.x2().map_err(strato_status::from)) } }
}

/// Writes why the last refused step was refused, NUL-terminated and truncated to `len` bytes;
/// "" when the last step succeeded. 256 bytes always suffice.
///
/// Statuses: OK, NULL_ARGUMENT.
///
/// # Safety
/// `a` is NULL or a live handle; `buf` is NULL or `len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn strato_airship_last_error(
    a: *const strato_airship,
    buf: *mut c_char,
    len: usize,
) -> strato_status {
    boundary! { unsafe { handle::query_text::<_, _, 256>(a, buf, len, |a| Ok(a.last_error)) } }
}
