//! The StratoAirship's variables (fmu/README.md and the README's variable tables): what each FMI
//! variable stands for ([`Role`]) and the table they are listed in, in value-reference order.
//! The input, output and initial-state groups are written here; the model parameters come from
//! core's parameter table (`strato_core::schema::MODEL`) through [`strato_fmi2::parameter_rows`].
use strato_core::schema::MODEL;
use strato_core::{InitialState, ModelParams, AXES, INPUTS};
use strato_fmi2::parameter_rows::{push_parameters, Rows};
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
}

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
    t
}
