//! The StratoAirship's variables (fmu/README.md and the README's variable tables): what each FMI
//! variable stands for ([`Role`]) and the table they are listed in, in value-reference order.
//! The input, output and initial-state groups are written here; the model and wind-field
//! parameters come from core's parameter tables (`strato_core::schema::MODEL`, `WIND`) through
//! [`strato_fmi2::parameter_rows`]. The wind rows come after every older row, so that the value
//! references of those stay what they were.
use strato_core::schema::{MODEL, WIND};
use strato_core::{InitialState, ModelParams, WindConfig, AXES, INPUTS};
use strato_fmi2::parameter_rows::{push_parameters, Rows, NED};
use strato_fmi2::variable::{Causality as C, Channels, Table, Unit, Value, Variability as V};

/// Names of the body velocities nu.
pub const BODY: [&str; 6] = ["vx", "vy", "vz", "p", "q", "r"];
/// Names of the initial-state parameters: x1(0), then nu(0).
pub const INITIAL: [&str; 12] = ["x0", "y0", "z0", "phi0", "theta0", "psi0", "u0", "v0", "w0", "p0", "q0", "r0"];

/// What an airship variable stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Applied input u (body frame).
    U(usize),
    /// Extra x2-acceleration disturbance.
    D(usize),
    /// x1 = (position, attitude).
    X1(usize),
    /// nu = body velocities.
    Nu(usize),
    /// x2 = R nu.
    X2(usize),
    /// Initial state: x1(0) for i < 6, nu(0) for i >= 6.
    Initial(usize),
    /// Add the paper's D(t).
    PaperDisturbance,
    /// Model parameter (index into core's `schema::MODEL`).
    Param(usize),
    /// Longest RK4 substep.
    MaxStep,
    /// The external wind input, north, east or down.
    Wind(usize),
    /// Air data at the output time: 0 airspeed, 1 angle of attack, 2 sideslip.
    AirData(usize),
    /// Channel `.1` of the wind-field parameter `.0` (index into core's `schema::WIND`).
    WindField(usize, usize),
}

/// The air-data outputs: name, unit, meaning (core's `AirData`).
pub const AIR_DATA: [(&str, Unit, &str); 3] = [
    ("airspeed", Unit::MetrePerSecond, "airspeed |v_r| of the body-frame air-relative velocity v_r = v - R1^T W (W: the wind at the airship, its field plus the wind.* inputs)"),
    ("alpha", Unit::Radian, "angle of attack atan2(w_r, u_r) of the air-relative velocity (0 at zero airspeed)"),
    ("beta", Unit::Radian, "sideslip asin(v_r / |v_r|) of the air-relative velocity (0 at zero airspeed)"),
];

/// The airship's variable table; the start values are what a fresh model reports.
pub fn table() -> Table<Role> {
    let init = InitialState::default().state();
    let mut t = Table::new();
    let group = |c, units, name, description, role| Channels::new(c, V::Continuous, units, name, description, role);
    #[rustfmt::skip] // one line per six-channel group
    let groups = [
        group(C::Input, Unit::INPUT, |i| format!("u.{}", INPUTS[i]), |i| format!("applied input {} (body frame; not saturated here)", INPUTS[i]), Role::U),
        group(C::Input, Unit::ACCELERATION, |i| format!("d.{}", AXES[i]), |i| format!("extra lumped disturbance on d2{}/dt2, added to D(t)", AXES[i]), Role::D),
        group(C::Output, Unit::X1, |i| AXES[i].to_string(), |i| format!("{} (x1: earth-frame position and attitude)", AXES[i]), Role::X1),
        group(C::Output, Unit::X2, |i| BODY[i].to_string(), |i| format!("body velocity {} (nu)", BODY[i]), Role::Nu),
        group(C::Output, Unit::X2, |i| format!("d{}", AXES[i]), |i| format!("d{}/dt (x2 = R nu)", AXES[i]), Role::X2),
    ];
    for g in groups {
        t.push_channels(g);
    }
    for i in 0..12 {
        let (value, unit) = if i < 6 { (init.x1[i], Unit::X1[i]) } else { (init.nu[i - 6], Unit::X2[i - 6]) };
        let what =
            if i < 6 { format!("initial {}", AXES[i]) } else { format!("initial body velocity {}", BODY[i - 6]) };
        let allowed = if i == 4 { "|theta0| away from +-90 deg" } else { "" };
        t.push(INITIAL[i], C::Parameter, V::Fixed, unit, Value::Real(value), what, allowed, Role::Initial(i));
    }
    t.push(
        "paper_disturbance",
        C::Parameter,
        V::Fixed,
        Unit::One,
        Value::Boolean(true),
        "add the paper's lumped disturbance D(t) of eq. 60",
        "",
        Role::PaperDisturbance,
    );
    push_parameters(
        &mut t,
        &MODEL,
        &ModelParams::strato80(),
        Rows { prefix: "", what: "airship", role: &|k, _| Role::Param(k) },
    );
    t.push(
        "max_step",
        C::Parameter,
        V::Fixed,
        Unit::Second,
        Value::Real(1e-3),
        "longest RK4 substep within one communication step",
        "> 0",
        Role::MaxStep,
    );
    for (i, direction) in NED.iter().enumerate() {
        t.push(
            format!("wind.{direction}"),
            C::Input,
            V::Continuous,
            Unit::MetrePerSecond,
            Value::Real(0.0),
            format!(
                "external wind, {direction} (NED, where the air moves to), added to the airship's own wind field \
                 (the wind.* parameters) and held over the step"
            ),
            "",
            Role::Wind(i),
        );
    }
    for (k, (name, unit, what)) in AIR_DATA.iter().enumerate() {
        t.push(*name, C::Output, V::Continuous, *unit, Value::Real(0.0), *what, "", Role::AirData(k));
    }
    push_parameters(
        &mut t,
        &WIND,
        &WindConfig::default(),
        Rows { prefix: "wind.", what: "the airship's wind field", role: &|k, i| Role::WindField(k, i) },
    );
    t
}
