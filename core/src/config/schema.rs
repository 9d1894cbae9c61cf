//! The parameter tables: one entry per setting of the controller ([`CONTROLLER`]) and per
//! physical parameter of the airship ([`MODEL`]), with its key (the scenario-file key, the FMU
//! variable name with `[i]` per channel, the C field), unit, meaning, allowed range and accessor.
//! Validation, the scenario comments of `strato scenario --print-default`, the FMU variable rows,
//! the C header's comments and the bindings all read these tables (docs/control.md, "Defaults and
//! allowed ranges"; docs/model.md, "Validity of the parameters").
use crate::config::controller::{ControllerConfig, DisturbanceModel, Law};
use crate::error::ConfigError;
use crate::estimation::sampled_observer::ObserverKind;
use crate::law::error_source::ErrorSource;
use crate::law::switching::Switching;
use crate::model::atmosphere::Atmosphere;
use crate::model::params::ModelParams;
use crate::model::wind::WindConfig;
use crate::reference::{HeadingSetting, ReferenceConfig, ReferenceKind};

/// How a parameter is stored and exchanged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A real number (per channel for six-channel parameters).
    Real,
    /// An integer code with its names: FMU Integer, C int, a lowercase string in scenario files.
    Code(&'static [(i32, &'static str)]),
}

/// Whether an FMU importer may change the parameter between steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before initialisation only.
    Fixed,
    /// May change at any communication point (takes effect at the next step).
    Tunable,
}

/// One configurable quantity.
#[derive(Debug, Clone, Copy)]
pub struct Parameter<C: 'static> {
    /// Scenario key, C field, FMU name (`key[i]`, i = 1..6, for six channels).
    pub key: &'static str,
    /// 1 or 6 (per channel x, y, z, phi, theta, psi; Fx .. Mz for limits).
    pub channels: usize,
    /// SI unit of each channel, in the FMU's unit names (`m`, `rad/s`, `N.m`, `1` for none).
    pub units: [&'static str; 6],
    /// What it is.
    pub description: &'static str,
    /// The allowed range in words: the text of a [`ConfigError`].
    pub allowed: &'static str,
    /// Real or code.
    pub kind: Kind,
    /// FMU variability.
    pub variability: Variability,
    /// Value of channel i.
    pub get: fn(&C, usize) -> f64,
    /// Sets channel i (a code is rounded toward zero; validation reports a bad one).
    pub set: fn(&mut C, usize, f64),
    /// True when channel i's value is allowed, given the rest of the configuration.
    pub check: fn(&C, usize, f64) -> bool,
}

impl<C> Parameter<C> {
    /// The FMU variable name of channel i (0-based): `key` or `key[i+1]`.
    pub fn channel_name(&self, i: usize) -> alloc::string::String {
        if self.channels == 1 {
            self.key.into()
        } else {
            alloc::format!("{}[{}]", self.key, i + 1)
        }
    }

    /// Checks every channel; the error names the key, the channel, the value and the range.
    pub fn validate(&self, c: &C) -> Result<(), ConfigError> {
        for i in 0..self.channels {
            let v = (self.get)(c, i);
            if !(self.check)(c, i, v) {
                return Err(if self.channels == 1 {
                    ConfigError::new(self.key, v, self.allowed)
                } else {
                    ConfigError::at(self.key, i, v, self.allowed)
                });
            }
        }
        Ok(())
    }

    /// Sets channel i to v if v is allowed there (given the rest of the configuration), else
    /// the error validation would give, leaving the configuration unchanged.
    pub fn assign(&self, c: &mut C, i: usize, v: f64) -> Result<(), ConfigError> {
        if (self.check)(c, i, v) {
            (self.set)(c, i, v);
            Ok(())
        } else if self.channels == 1 {
            Err(ConfigError::new(self.key, v, self.allowed))
        } else {
            Err(ConfigError::at(self.key, i, v, self.allowed))
        }
    }

    /// The name of code `v`, if it is one.
    pub fn code_name(&self, v: i32) -> Option<&'static str> {
        match self.kind {
            Kind::Code(codes) => codes.iter().find(|(c, _)| *c == v).map(|(_, n)| *n),
            Kind::Real => None,
        }
    }
}

/// The entry of `key` in `table`.
pub fn find<C>(table: &'static [Parameter<C>], key: &str) -> Option<&'static Parameter<C>> {
    table.iter().find(|p| p.key == key)
}

use crate::config::units::*;

fn finite(v: f64) -> bool {
    v.is_finite()
}
fn positive(v: f64) -> bool {
    v > 0.0 && v.is_finite()
}
fn non_negative(v: f64) -> bool {
    v >= 0.0 && v.is_finite()
}
fn non_positive(v: f64) -> bool {
    v <= 0.0 && v.is_finite()
}

fn code_of(v: f64) -> i32 {
    if v.is_finite() && v.abs() < 1e9 {
        v as i32
    } else {
        0
    }
}

macro_rules! scalar {
    ($key:literal, $field:ident, $units:expr, $var:ident, $desc:literal, $allowed:literal, $check:expr) => {
        Parameter::<ControllerConfig> {
            key: $key,
            channels: 1,
            units: $units,
            description: $desc,
            allowed: $allowed,
            kind: Kind::Real,
            variability: Variability::$var,
            get: |c, _| c.$field,
            set: |c, _, v| c.$field = v,
            check: $check,
        }
    };
}

macro_rules! channels {
    ($key:literal, $field:ident, $units:expr, $var:ident, $desc:literal, $allowed:literal, $check:expr) => {
        Parameter::<ControllerConfig> {
            key: $key,
            channels: 6,
            units: $units,
            description: $desc,
            allowed: $allowed,
            kind: Kind::Real,
            variability: Variability::$var,
            get: |c, i| c.$field[i],
            set: |c, i, v| c.$field[i] = v,
            check: $check,
        }
    };
}

macro_rules! code {
    ($key:literal, $field:ident, $ty:ty, $var:ident, $desc:expr, $allowed:literal) => {
        Parameter::<ControllerConfig> {
            key: $key,
            channels: 1,
            units: ONE,
            description: $desc,
            allowed: $allowed,
            kind: Kind::Code(<$ty>::CODES),
            variability: Variability::$var,
            get: |c, _| c.$field.code() as f64,
            set: |c, _, v| {
                if let Some(x) = <$ty>::from_code(code_of(v)) {
                    c.$field = x
                }
            },
            check: |_, _, v| <$ty>::from_code(code_of(v)).is_some() && v == code_of(v) as f64,
        }
    };
}

/// The first two codes of [`crate::reference::ReferenceKind::CODES`] (helix, external), which the
/// FMU listed before hold and route; new code reads `ReferenceKind::CODES` (every kind) or
/// `ReferenceKind::PARAMETRIC` (what a parameter can select).
pub const REFERENCE_SOURCE_CODES: &[(i32, &str)] = crate::reference::ReferenceKind::CODES.split_at(2).0;

/// Every setting of [`ControllerConfig`] except its nominal model (see [`MODEL`]).
#[rustfmt::skip] // one entry per line: the line that defines the parameter
pub static CONTROLLER: [Parameter<ControllerConfig>; 27] = [
    code!("law", law, Law, Fixed, "control law: 1 = BNFTSMC (the paper's), 2 = BSMC (the baseline)",
        "1 (bnftsmc) or 2 (bsmc)"),
    code!("observer", observer, ObserverKind, Fixed,
        "observer of sampled runs: 1 = the paper's ESO, 2 = the discrete-time ESO \
         (continuous measurement always integrates the paper's ESO)",
        "1 (eso) or 2 (discrete)"),
    channels!("omega_o", omega_o, BANDWIDTH, Tunable, "discrete-observer bandwidth", "omega_o > 0 rad/s (and finite)",
        |_, _, v| positive(v)),
    channels!("measurement_noise", measurement_noise, NOISE, Tunable,
        "declared measurement noise std of y (0 = not declared: omega_o sets the gains; > 0: the discrete \
         observer's steady-state Kalman gains)", ">= 0 and finite", |_, _, v| non_negative(v)),
    channels!("disturbance_rate", disturbance_rate, DISTURBANCE_RATE, Tunable,
        "rate of change of the lumped disturbance D (random-walk intensity q of the Kalman gains)",
        "disturbance_rate > 0 (and finite)", |_, _, v| positive(v)),
    code!("disturbance_model", disturbance_model, DisturbanceModel, Fixed,
        "model of D on declared-noise channels: 1 = constant (a random walk: three states per channel), 2 = ramp \
         (a fourth state estimates D's rate)", "1 (constant) or 2 (ramp)"),
    channels!("disturbance_rate_change", disturbance_rate_change, DISTURBANCE_RATE_CHANGE, Tunable,
        "rate of change of D's rate under the ramp model (random-walk intensity q_r of its Kalman gains)",
        "disturbance_rate_change > 0 (and finite)", |_, _, v| positive(v)),
    scalar!("l", l, ONE, Tunable, "ESO scaling gain l", "l > 0", |_, _, v| positive(v)),
    scalar!("h", h, ONE, Tunable, "ESO gain h", "h > l", |c, _, v| v.is_finite() && v > c.l),
    scalar!("a1", a1, ONE, Tunable, "ESO gain a1", "a1 > 0 (A Hurwitz)", |_, _, v| positive(v)),
    scalar!("a2", a2, ONE, Tunable, "ESO gain a2", "a2 > 0 (A Hurwitz)", |_, _, v| positive(v)),
    scalar!("a3", a3, ONE, Tunable, "ESO gain a3", "0 < a3 < a1 a2 (A Hurwitz)",
        |c, _, v| positive(v) && v < c.a1 * c.a2),
    scalar!("k2", k2, ONE, Tunable, "surface exponent k2", "1 < k2 < 2", |_, _, v| v > 1.0 && v < 2.0),
    scalar!("k1", k1, ONE, Tunable, "surface exponent k1", "k1 >= k2 (and finite)", |c, _, v| v.is_finite() && v >= c.k2),
    channels!("r1", r1, ONE, Tunable, "BNFTSMC gain r1", "> 0", |_, _, v| positive(v)),
    channels!("r2", r2, ONE, Tunable, "BNFTSMC gain r2", "> 0", |_, _, v| positive(v)),
    channels!("c1", c1, PER_SECOND, Tunable, "auxiliary-system / BSMC gain c1", "> 0", |_, _, v| positive(v)),
    channels!("c2", c2, PER_SECOND, Tunable, "auxiliary-system gain c2", "> 0", |_, _, v| positive(v)),
    channels!("rho_s", rho_s, PER_SECOND, Tunable, "reaching-law gain rho_s", "> 0", |_, _, v| positive(v)),
    channels!("eta", eta, ACCEL, Tunable, "switching gain eta", ">= 0", |_, _, v| non_negative(v)),
    code!("switching", switching, Switching, Tunable,
        "switching function: 1 = sign (the paper's), 2 = sat(s/eps), 3 = tanh(s/eps)", "1 (sign), 2 (sat) or 3 (tanh)"),
    code!("error_source", error_source, ErrorSource, Tunable,
        "what the tracking error e1 is formed from: 1 = the measurement y (the paper's), 2 = the observer's estimate \
         x1_hat (filters sensor noise)", "1 (measurement) or 2 (estimate)"),
    scalar!("boundary_layer", boundary_layer, ONE, Tunable, "boundary layer eps of sat/tanh switching",
        "finite, and boundary_layer > 0 unless switching = sign",
        |c, _, v| v.is_finite() && (c.switching == Switching::Sign || v > 0.0)),
    channels!("u_max", u_max, INPUT, Tunable, "upper actuator limit", "finite, u_min < u_max",
        |c, i, v| finite(v) && v > c.u_min[i]),
    channels!("u_min", u_min, INPUT, Tunable, "lower actuator limit", "finite, u_min < u_max",
        |c, i, v| finite(v) && v < c.u_max[i]),
    scalar!("max_step", max_step, SECOND, Fixed, "longest RK4 substep of the controller state within one sample",
        "max_step > 0", |_, _, v| positive(v)),
    channels!("x2_hat0", x2_hat0, RATE, Fixed, "initial observer velocity x2_hat", "a finite number", |_, _, v| finite(v)),
];

/// The initial disturbance estimate, kept apart so that [`CONTROLLER`] stays the order of the
/// FMU table; validated with it.
#[rustfmt::skip]
pub static CONTROLLER_INITIAL: [Parameter<ControllerConfig>; 1] =
    [channels!("d_hat0", d_hat0, ACCEL, Fixed, "initial disturbance estimate D_hat", "a finite number", |_, _, v| finite(v))];

/// Every controller setting, for validation and listings.
pub fn controller_parameters() -> impl Iterator<Item = &'static Parameter<ControllerConfig>> {
    CONTROLLER.iter().chain(CONTROLLER_INITIAL.iter())
}

/// One real, fixed (set before initialisation), single-channel field of a table of `$ty`: the
/// shape every model and wind entry shares.
macro_rules! fixed_real {
    ($ty:ty, $key:literal, $field:ident, $unit:literal, $desc:literal, $allowed:literal, $check:expr) => {
        Parameter::<$ty> {
            key: $key,
            channels: 1,
            units: [$unit; 6],
            description: $desc,
            allowed: $allowed,
            kind: Kind::Real,
            variability: Variability::Fixed,
            get: |p, _| p.$field,
            set: |p, _, v| p.$field = v,
            check: $check,
        }
    };
}

macro_rules! model {
    ($key:literal, $field:ident, $unit:literal, $desc:literal, $allowed:literal, $check:expr) => {
        fixed_real!(ModelParams, $key, $field, $unit, $desc, $allowed, $check)
    };
}

/// Every physical parameter of [`ModelParams`], in the order of `ModelParams::fields`. The mass
/// matrix must also be positive definite (`ModelParams::validate` checks that after these).
#[rustfmt::skip] // one entry per line: the line that defines the parameter
pub static MODEL: [Parameter<ModelParams>; 21] = [
    model!("m", m, "kg", "mass", "m > 0", |_, _, v| positive(v)),
    model!("a11", a11, "kg", "added mass along x", ">= 0 (added mass)", |_, _, v| non_negative(v)),
    model!("a22", a22, "kg", "added mass along y", ">= 0 (added mass)", |_, _, v| non_negative(v)),
    model!("a33", a33, "kg", "added mass along z", ">= 0 (added mass)", |_, _, v| non_negative(v)),
    model!("Jx", jx, "kg.m2", "roll inertia incl. added inertia", "Jx > 0", |_, _, v| positive(v)),
    model!("Jy", jy, "kg.m2", "pitch inertia incl. added inertia", "> 0 (inertia positive definite)", |_, _, v| positive(v)),
    model!("Jz", jz, "kg.m2", "yaw inertia incl. added inertia", "> 0 (inertia positive definite)", |_, _, v| positive(v)),
    model!("Jxz", jxz, "kg.m2", "product of inertia", "Jxz^2 < Jx Jz (inertia positive definite)",
        |p, _, v| finite(v) && p.jx * p.jz - v * v > 0.0),
    model!("x_g", x_g, "m", "centre of gravity x", "a finite number (mass matrix positive definite)", |_, _, v| finite(v)),
    model!("y_g", y_g, "m", "centre of gravity y", "a finite number (mass matrix positive definite)", |_, _, v| finite(v)),
    model!("z_g", z_g, "m", "centre of gravity z (below the centre of volume)",
        "a finite number (mass matrix positive definite)", |_, _, v| finite(v)),
    model!("rho", rho, "kg/m3", "air density", "rho > 0", |_, _, v| positive(v)),
    model!("g", g, "m/s2", "gravity", "g > 0", |_, _, v| positive(v)),
    model!("vol", vol, "m3", "envelope volume", "vol > 0", |_, _, v| positive(v)),
    model!("buoyancy", buoyancy, "N", "buoyancy B", "buoyancy >= 0", |_, _, v| non_negative(v)),
    model!("CD0", cd0, "1", "zero-lift drag coefficient", "CD0 >= 0", |_, _, v| non_negative(v)),
    model!("CYbeta", cy_beta, "1/rad", "side-force slope", "a finite number", |_, _, v| finite(v)),
    model!("CLalpha", cl_alpha, "1/rad", "lift slope", "a finite number", |_, _, v| finite(v)),
    model!("Clp", clp, "1/rad", "roll damping", "<= 0 (damping)", |_, _, v| non_positive(v)),
    model!("Cmq", cmq, "1/rad", "pitch damping", "<= 0 (damping)", |_, _, v| non_positive(v)),
    model!("Cnr", cnr, "1/rad", "yaw damping", "<= 0 (damping)", |_, _, v| non_positive(v)),
];

macro_rules! wind {
    ($key:literal, $field:ident, $desc:literal, $unit:literal, $allowed:literal, $check:expr) => {
        fixed_real!(WindConfig, $key, $field, $unit, $desc, $allowed, $check)
    };
    ($key:literal, $field:ident[3], $desc:literal, $unit:literal, $allowed:literal, $check:expr) => {
        Parameter::<WindConfig> {
            key: $key,
            channels: 3,
            units: [$unit; 6],
            description: $desc,
            allowed: $allowed,
            kind: Kind::Real,
            variability: Variability::Fixed,
            get: |c, i| c.$field[i],
            set: |c, i, v| c.$field[i] = v,
            check: $check,
        }
    };
}

/// The largest turbulence seed the table exchanges as a real number (2^53: every integer below
/// it is exact in an f64).
pub const MAX_WIND_SEED: f64 = 9_007_199_254_740_992.0;

/// Every scalar and vector key of the scenario's `[wind]` table ([`WindConfig`]), in the order of
/// its fields; the altitude `profile`, a list of up to [`crate::model::wind::MAX_PROFILE`] points, is
/// validated by `WindConfig::validate` after these. Three-channel keys are north, east, down.
#[rustfmt::skip] // one entry per line: the line that defines the parameter
pub static WIND: [Parameter<WindConfig>; 11] = [
    wind!("mean", mean[3], "mean wind, where the air moves to (north, east, down)", "m/s", "a finite number",
        |_, _, v| finite(v)),
    wind!("turbulence_probability", turbulence_probability,
        "Dryden intensity by probability of exceedance (MIL-F-8785C high-altitude figure); 0 = off", "1",
        "0 or one of 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6",
        |_, _, v| v == 0.0 || crate::model::turbulence::exceedance_row(v).is_some()),
    wind!("turbulence_altitude", turbulence_altitude, "altitude the exceedance figure is read at", "m",
        "a finite number", |_, _, v| finite(v)),
    wind!("turbulence_sigma", turbulence_sigma, "explicit Dryden std of each component (instead of the probability); 0 = off",
        "m/s", ">= 0 and finite", |_, _, v| non_negative(v)),
    wind!("turbulence_length", turbulence_length, "Dryden scale length L of each component", "m", "> 0 and finite",
        |_, _, v| positive(v)),
    wind!("turbulence_airspeed", turbulence_airspeed, "airspeed V the frozen field is crossed at; 0 = the mean wind's speed",
        "m/s", ">= 0 and finite", |_, _, v| non_negative(v)),
    wind!("turbulence_step", turbulence_step, "time step of the turbulence grid", "s", "0 < turbulence_step <= 10 s",
        |_, _, v| v > 0.0 && v <= 10.0),
    Parameter::<WindConfig> {
        key: "seed",
        channels: 1,
        units: ONE,
        description: "seed of the turbulence",
        allowed: "a whole number 0 <= seed < 2^53",
        kind: Kind::Real,
        variability: Variability::Fixed,
        get: |c, _| c.seed as f64,
        set: |c, _, v| {
            if (0.0..MAX_WIND_SEED).contains(&v) {
                c.seed = v as u64
            }
        },
        check: |_, _, v| (0.0..MAX_WIND_SEED).contains(&v) && v == libm::trunc(v),
    },
    wind!("gust_start", gust_start, "start of the 1-cosine gust", "s", "a finite number", |_, _, v| finite(v)),
    wind!("gust_duration", gust_duration, "duration of the 1-cosine gust; 0 = no gust", "s", ">= 0 and finite",
        |_, _, v| non_negative(v)),
    wind!("gust_amplitude", gust_amplitude[3], "peak wind of the gust (north, east, down)", "m/s", "a finite number",
        |_, _, v| finite(v)),
];

/// Quantities derived from [`WIND`]'s `mean` that a campaign draws: its horizontal speed and the
/// direction it blows to (rad from north, clockwise). Setting one keeps the other and the down
/// component.
#[rustfmt::skip]
pub static WIND_DERIVED: [Parameter<WindConfig>; 2] = [
    Parameter::<WindConfig> {
        key: "speed", channels: 1, units: ["m/s"; 6], description: "horizontal speed of the mean wind",
        allowed: ">= 0 and finite", kind: Kind::Real, variability: Variability::Fixed,
        get: |c, _| libm::hypot(c.mean[0], c.mean[1]),
        set: |c, _, v| {
            let dir = libm::atan2(c.mean[1], c.mean[0]);
            c.mean[0] = v * libm::cos(dir);
            c.mean[1] = v * libm::sin(dir);
        },
        check: |_, _, v| non_negative(v),
    },
    Parameter::<WindConfig> {
        key: "direction", channels: 1, units: ["rad"; 6],
        description: "direction the mean wind blows to, from north clockwise",
        allowed: "a finite number", kind: Kind::Real, variability: Variability::Fixed,
        get: |c, _| libm::atan2(c.mean[1], c.mean[0]),
        set: |c, _, v| {
            let speed = libm::hypot(c.mean[0], c.mean[1]);
            c.mean[0] = speed * libm::cos(v);
            c.mean[1] = speed * libm::sin(v);
        },
        check: |_, _, v| finite(v),
    },
];

/// The plant's atmosphere, a scenario-level key kept apart from [`MODEL`] (whose entries are the
/// reals of `ModelParams`, iterated by the FMU and C tables).
pub static ATMOSPHERE: [Parameter<Atmosphere>; 1] = [Parameter::<Atmosphere> {
    key: "atmosphere",
    channels: 1,
    units: ONE,
    description: "air density of the plant: 1 = the model's constant rho, 2 = ISA 1976 at the altitude \
                  (buoyancy scaled with it; the controller keeps the constant rho)",
    allowed: "1 (constant) or 2 (isa)",
    kind: Kind::Code(Atmosphere::CODES),
    variability: Variability::Fixed,
    get: |a, _| a.code() as f64,
    set: |a, _, v| {
        if let Some(x) = Atmosphere::from_code(code_of(v)) {
            *a = x
        }
    },
    check: |_, _, v| Atmosphere::from_code(code_of(v)).is_some() && v == code_of(v) as f64,
}];

macro_rules! reference {
    ($key:literal, $($field:ident).+, $unit:literal, $desc:literal, $allowed:literal, $check:expr) => {
        Parameter::<ReferenceConfig> {
            key: $key,
            channels: 1,
            units: [$unit; 6],
            description: $desc,
            allowed: $allowed,
            kind: Kind::Real,
            variability: Variability::Fixed,
            get: |c, _| c.$($field).+,
            set: |c, _, v| c.$($field).+ = v,
            check: $check,
        }
    };
}

/// Every numeric key of the scenario's `[reference]` table ([`ReferenceConfig`]) and its
/// `kind`; a kind uses its own keys only (docs/scenario.md, "Reference"). The waypoint list
/// and the table's file are checked by `ReferenceConfig::validate` after these.
#[rustfmt::skip] // one entry per line: the line that defines the parameter
pub static REFERENCE: [Parameter<ReferenceConfig>; 10] = [
    Parameter::<ReferenceConfig> {
        key: "kind", channels: 1, units: ONE,
        description: "the reference: 1 = the paper's helix, 3 = hold a point, 4 = a waypoint route, 5 = a CSV table",
        allowed: "\"helix\", \"hold\", \"route\" or \"table\"", kind: Kind::Code(ReferenceKind::CODES),
        variability: Variability::Fixed,
        get: |c, _| c.kind.code() as f64,
        set: |c, _, v| {
            if let Ok(k) = ReferenceKind::from_code(code_of(v)) {
                c.kind = k
            }
        },
        check: |_, _, v| {
            v == code_of(v) as f64 && ReferenceKind::from_code(code_of(v)).is_ok_and(|k| k != ReferenceKind::External)
        },
    },
    reference!("radius", helix.radius, "m", "helix radius R", "a finite number", |_, _, v| finite(v)),
    reference!("omega", helix.omega, "rad/s", "helix angular rate w", "a finite number", |_, _, v| finite(v)),
    reference!("climb_rate", helix.climb_rate, "m/s", "helix climb rate c", "a finite number", |_, _, v| finite(v)),
    reference!("altitude", helix.altitude, "m", "helix altitude at t = 0", "a finite number", |_, _, v| finite(v)),
    Parameter::<ReferenceConfig> {
        key: "point", channels: 3, units: ["m"; 6], description: "hold: the point (north, east, down)",
        allowed: "a finite number", kind: Kind::Real, variability: Variability::Fixed,
        get: |c, i| c.point[i], set: |c, i, v| c.point[i] = v, check: |_, _, v| finite(v),
    },
    Parameter::<ReferenceConfig> {
        key: "heading", channels: 1, units: ["rad"; 6],
        description: "hold: the heading (or \"into_wind\": the nose into the steady wind at the point)",
        allowed: "a finite number [rad] or \"into_wind\"", kind: Kind::Real, variability: Variability::Fixed,
        get: |c, _| match c.heading {
            HeadingSetting::Angle(a) => a,
            HeadingSetting::IntoWind => 0.0,
        },
        set: |c, _, v| c.heading = HeadingSetting::Angle(v),
        check: |_, _, v| finite(v),
    },
    reference!("speed", speed, "m/s", "route: cruise speed along the legs", "speed > 0 m/s (and finite)",
        |_, _, v| positive(v)),
    reference!("blend_time", blend_time, "s", "route: duration of the velocity blend at each corner",
        "blend_time > 0 s (and finite)", |_, _, v| positive(v)),
    reference!("smoothing", smoothing, "1", "table: smoothing parameter p of the cubic smoothing spline (1 = interpolate)",
        "0 <= smoothing <= 1", |_, _, v| (0.0..=1.0).contains(&v)),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_controller_key_is_a_scenario_key() {
        // The table is the scenario file's [controller] section: serialising the default config
        // yields exactly the table's keys (the nominal model lives in [model]).
        let cfg = ControllerConfig::default();
        let json = serde_json::to_value(cfg).unwrap();
        let mut keys: std::vec::Vec<_> = json.as_object().unwrap().keys().cloned().collect();
        keys.sort();
        let mut table: std::vec::Vec<_> = controller_parameters().map(|p| p.key.to_string()).collect();
        table.sort();
        assert_eq!(keys, table);
    }

    #[test]
    fn get_set_round_trip_and_defaults_are_valid() {
        let mut c = ControllerConfig::default();
        for p in controller_parameters() {
            p.validate(&c).unwrap();
            for i in 0..p.channels {
                let v = (p.get)(&c, i);
                (p.set)(&mut c, i, v);
                assert_eq!((p.get)(&c, i), v, "{}", p.key);
            }
        }
        assert_eq!(c, ControllerConfig::default());
        let mut m = ModelParams::strato80();
        for (p, (name, value)) in MODEL.iter().zip(ModelParams::strato80().fields()) {
            assert_eq!((p.key, (p.get)(&m, 0)), (name, value), "MODEL follows ModelParams::fields");
            p.validate(&m).unwrap();
            (p.set)(&mut m, 0, value);
        }
        assert_eq!(m, ModelParams::strato80());
    }

    #[test]
    fn every_wind_key_is_a_scenario_key() {
        // The table is the [wind] section: serialising the default yields the table's keys (the
        // profile list is skipped when empty), and get/set round-trips a non-default table.
        let json = serde_json::to_value(WindConfig::default()).unwrap();
        let mut keys: std::vec::Vec<_> = json.as_object().unwrap().keys().cloned().collect();
        keys.sort();
        let mut table: std::vec::Vec<_> = WIND.iter().map(|p| p.key.to_string()).collect();
        table.sort();
        assert_eq!(keys, table);
        let mut c = WindConfig { mean: [3.0, -4.0, 0.5], seed: 77, gust_duration: 2.0, ..WindConfig::default() };
        let before = c;
        for p in &WIND {
            p.validate(&c).unwrap();
            for i in 0..p.channels {
                let v = (p.get)(&c, i);
                (p.set)(&mut c, i, v);
            }
        }
        assert_eq!(c, before);
        let speed = find(&WIND_DERIVED, "speed").unwrap();
        let dir = find(&WIND_DERIVED, "direction").unwrap();
        assert!(((speed.get)(&c, 0) - 5.0).abs() < 1e-12);
        speed.assign(&mut c, 0, 10.0).unwrap();
        assert!((c.mean[0] - 6.0).abs() < 1e-12 && (c.mean[1] + 8.0).abs() < 1e-12 && c.mean[2] == 0.5);
        dir.assign(&mut c, 0, core::f64::consts::FRAC_PI_2).unwrap();
        assert!(c.mean[0].abs() < 1e-12 && (c.mean[1] - 10.0).abs() < 1e-12);
        assert!(find(&WIND, "seed").unwrap().assign(&mut c, 0, 1.5).is_err());
        let mut a = Atmosphere::Constant;
        ATMOSPHERE[0].assign(&mut a, 0, 2.0).unwrap();
        assert_eq!(a, Atmosphere::Isa);
        assert!(ATMOSPHERE[0].assign(&mut a, 0, 3.0).is_err());
    }

    #[test]
    fn every_reference_key_round_trips_and_defaults_are_valid() {
        // The table is the numeric part of [reference]: each row reads and writes its field,
        // and the defaults of every kind's keys are in range.
        let mut c = ReferenceConfig { point: [1.0, 2.0, 3.0], speed: 7.0, ..ReferenceConfig::default() };
        let before = c;
        for p in &REFERENCE {
            p.validate(&c).unwrap();
            for i in 0..p.channels {
                let v = (p.get)(&c, i);
                (p.set)(&mut c, i, v);
            }
        }
        assert_eq!(c, before);
        let kind = find(&REFERENCE, "kind").unwrap();
        assert!(kind.assign(&mut c, 0, 2.0).is_err(), "external is not a scenario's reference");
        kind.assign(&mut c, 0, 3.0).unwrap();
        assert_eq!(c.kind, ReferenceKind::Hold);
        c.heading = HeadingSetting::IntoWind;
        find(&REFERENCE, "heading").unwrap().assign(&mut c, 0, 0.5).unwrap();
        assert_eq!(c.heading, HeadingSetting::Angle(0.5), "a drawn heading replaces into_wind");
        assert!(find(&REFERENCE, "smoothing").unwrap().assign(&mut c, 0, 1.5).is_err());
    }

    #[test]
    fn code_tables_match_the_enums() {
        // code(), name() and from_code() read CODES by declaration order: they must agree.
        for (c, n) in Law::CODES {
            assert_eq!(Law::from_code(*c).map(|l| (l.code(), l.name())), Some((*c, *n)));
        }
        for (c, n) in ObserverKind::CODES {
            assert_eq!(ObserverKind::from_code(*c).map(|l| (l.code(), l.name())), Some((*c, *n)));
        }
        for (c, n) in Switching::CODES {
            assert_eq!(Switching::from_code(*c).map(|l| (l.code(), l.name())), Some((*c, *n)));
        }
        assert_eq!(Law::from_code(0), None);
        // The serde names are the code names.
        assert_eq!(serde_json::to_string(&Switching::Tanh).unwrap(), "\"tanh\"");
        assert_eq!(serde_json::to_string(&ObserverKind::Eso).unwrap(), "\"eso\"");
    }

    #[test]
    fn a_bad_value_names_key_channel_and_range() {
        let mut c = ControllerConfig::default();
        let p = find(&CONTROLLER, "omega_o").unwrap();
        (p.set)(&mut c, 3, -1.0);
        let e = p.validate(&c).unwrap_err();
        assert_eq!((e.field, e.index, e.allowed), ("omega_o", Some(3), p.allowed));
        let obs = find(&CONTROLLER, "observer").unwrap();
        assert!(!(obs.check)(&c, 0, 3.0) && !(obs.check)(&c, 0, 1.5) && (obs.check)(&c, 0, 2.0));
        assert_eq!(obs.code_name(2), Some("discrete"));
        assert_eq!(obs.assign(&mut c, 0, 3.0).unwrap_err().field, "observer");
        assert_eq!(c.observer, ObserverKind::Discrete, "a refused assign changes nothing");
        obs.assign(&mut c, 0, 1.0).unwrap();
        assert_eq!(c.observer, ObserverKind::Eso);
    }
}
