//! The StratoController's variables (fmu/README.md, "Controller parameters" and the README's
//! variable tables): what each FMI variable stands for ([`Role`]) and the table they are listed
//! in, in value-reference order. The measurement, reference and output groups are written here;
//! every setting and the nominal model come from core's parameter tables
//! (`strato_core::schema::CONTROLLER`, `CONTROLLER_INITIAL`, `MODEL`) through
//! [`strato_fmi2::parameter_rows`].
use crate::reference::reference_rows;
use strato_core::reference::{ReferenceConfig, MAX_WAYPOINTS};
use strato_core::schema::{Parameter, CONTROLLER, CONTROLLER_INITIAL, MODEL};
use strato_core::ReferenceKind;
use strato_core::{ControllerConfig, InitialState, Vector6, AXES, INPUTS};
use strato_fmi2::parameter_rows::NED;
use strato_fmi2::parameter_rows::{push_parameters, Rows};
use strato_fmi2::variable::{Causality as C, Channels, Table, Unit, Value, Variability as V};

/// What a controller variable stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Measurement y = x1, component i.
    Y(usize),
    /// External reference x1_d.
    RefPos(usize),
    /// External reference x1_d_dot.
    RefVel(usize),
    /// External reference x1_d_ddot.
    RefAcc(usize),
    /// Saturated command sat(u).
    U(usize),
    /// Observer x2_hat.
    EstVel(usize),
    /// Observer D_hat.
    EstDist(usize),
    /// Tracking error e1.
    Err(usize),
    /// Channel `.1` of the real setting `.0` (index into [`setting`]).
    Setting(usize, usize),
    /// The code setting `.0` (law, observer, switching), kept as set.
    Code(usize),
    /// A nominal model parameter (index into core's `schema::MODEL`).
    Nominal(usize),
    /// Which reference the controller follows (`reference_source`).
    ReferenceSource,
    /// Whether u and err hold the last sample until an input is set.
    HoldOutput,
    /// Whether measurement group `.0` of y (0 = position, 1 = attitude) is a new measurement.
    Fresh(usize),
    /// Channel `.1` of the hold or route parameter `.0` (index into
    /// [`crate::reference::reference_rows`]).
    Reference(usize, usize),
    /// How many waypoints the route flies.
    WaypointCount,
    /// Waypoint `.0`, component `.1` (north, east, down).
    Waypoint(usize, usize),
}

impl Role {
    /// An input: setting it starts a new sample (the held outputs are dropped).
    pub fn is_input(self) -> bool {
        matches!(self, Role::Y(_) | Role::RefPos(_) | Role::RefVel(_) | Role::RefAcc(_) | Role::Fresh(_))
    }

    /// An output computed from the inputs at the same communication point (u and err); est.* is
    /// state.
    pub fn feeds_through(self) -> bool {
        matches!(self, Role::U(_) | Role::Err(_))
    }
}

/// The freshness inputs, by group (core's `Freshness::group` order).
pub const FRESH_INPUTS: [&str; 2] = ["position_fresh", "attitude_fresh"];

/// Number of controller settings in core's table (`schema::controller_parameters`).
pub const SETTINGS: usize = CONTROLLER.len() + CONTROLLER_INITIAL.len();

/// Setting `i` of core's controller table.
pub fn setting(i: usize) -> &'static Parameter<ControllerConfig> {
    if i < CONTROLLER.len() {
        &CONTROLLER[i]
    } else {
        &CONTROLLER_INITIAL[i - CONTROLLER.len()]
    }
}

/// The start of the y inputs: the scenario's initial position and attitude, the same core
/// constant the airship's x0..psi0 start from, so that a loop wired from the start values agrees.
pub fn y0() -> Vector6 {
    InitialState::default().state().x1
}

/// The controller's variable table; the start values are what a fresh model reports.
pub fn table() -> Table<Role> {
    let d = ControllerConfig::default();
    let mut t = Table::new();
    let (input, output) = ((C::Input, V::Continuous), (C::Output, V::Discrete));
    let group = |(c, v), units, name, description, role| Channels::new(c, v, units, name, description, role);
    #[rustfmt::skip] // one line per six-channel group
    let groups = [
        group(input, Unit::X1, |i| format!("y.{}", AXES[i]), |i| format!("measured {} (x1)", AXES[i]), Role::Y).starting_at(y0().into()),
        group(input, Unit::X1, |i| format!("ref.{}", AXES[i]), |i| format!("reference {} (x1_d); read only when reference_source = 2", AXES[i]), Role::RefPos),
        group(input, Unit::X2, |i| format!("ref.d{}", AXES[i]), |i| format!("reference rate d{}/dt; read only when reference_source = 2", AXES[i]), Role::RefVel),
        group(input, Unit::ACCELERATION, |i| format!("ref.dd{}", AXES[i]), |i| format!("reference acceleration d2{}/dt2; read only when reference_source = 2", AXES[i]), Role::RefAcc),
        group(output, Unit::INPUT, |i| format!("u.{}", INPUTS[i]), |i| format!("saturated command {} (body frame), held over the step", INPUTS[i]), Role::U),
        group(output, Unit::X2, |i| format!("est.d{}", AXES[i]), |i| format!("observer estimate x2_hat of d{}/dt between samples (a priori: predicted to the FMU time)", AXES[i]), Role::EstVel),
        group(output, Unit::ACCELERATION, |i| format!("est.{}", ["Dx", "Dy", "Dz", "Dphi", "Dtheta", "Dpsi"][i]), |i| format!("observer estimate D_hat of the lumped disturbance, {} channel, between samples (a priori)", AXES[i]), Role::EstDist),
        group(output, Unit::X1, |i| format!("err.{}", AXES[i]), |i| format!("tracking error e1 = y - x1_d, {}{}", AXES[i], if i == 5 { " (wrapped to [-pi, pi))" } else { "" }), Role::Err),
    ];
    for g in groups {
        t.push_channels(g);
    }
    // Every setting of core's parameter table, in its order: name, unit, description, allowed
    // range, variability and default come from there.
    let settings: Vec<Parameter<ControllerConfig>> = (0..SETTINGS).map(|k| *setting(k)).collect();
    let role = |k: usize, i: usize| match setting(k).kind {
        strato_core::schema::Kind::Code(_) => Role::Code(k),
        strato_core::schema::Kind::Real => Role::Setting(k, i),
    };
    push_parameters(&mut t, &settings, &d, Rows { prefix: "", what: "", role: &role });
    push_parameters(
        &mut t,
        &MODEL,
        &d.nominal,
        Rows { prefix: "", what: "nominal model", role: &|k, _| Role::Nominal(k) },
    );
    t.push(
        "reference_source",
        C::Parameter,
        V::Fixed,
        Unit::One,
        Value::Integer(ReferenceKind::Helix.code()),
        "reference: 1 = the paper's helix (docs/scenario.md), 2 = the ref.* inputs, 3 = hold a point \
         (reference.point[1..3], reference.heading), 4 = a waypoint route (reference.waypoint_count, \
         reference.waypoints[k].*, reference.speed, reference.blend_time)",
        ReferenceKind::ALLOWED,
        Role::ReferenceSource,
    )
    .enumeration("ReferenceSource", ReferenceKind::PARAMETRIC);
    t.push(
        "hold_output",
        C::Parameter,
        V::Fixed,
        Unit::One,
        Value::Boolean(true),
        "true: after fmi2DoStep, u and err keep the values of the sample the step held until an input is \
         set, so a master that reads outputs before it sets the next inputs (a Jacobi master such as \
         fmpy.ssp) passes on the command the controller's observer assumed; false: a get before the set \
         computes them from the inputs as they stand (the previous y at the new time)",
        "",
        Role::HoldOutput,
    );
    // After every other row, so that the value references of the rows above stay those of
    // earlier versions (hold_output is Boolean 0).
    let what = ["position (y.x, y.y, y.z: a new GNSS fix)", "attitude (y.phi, y.theta, y.psi: a new AHRS output)"];
    for (g, name) in FRESH_INPUTS.iter().enumerate() {
        t.push(
            *name,
            C::Input,
            V::Discrete,
            Unit::One,
            Value::Boolean(true),
            format!(
                "true: the {} inputs are a new measurement at this communication point (the observer corrects \
                 that group with the gains of the time since its last fresh sample); false: they are stale (a \
                 sensor slower than the communication step, an outage), the group is only predicted and its \
                 estimate stands in for it in the law",
                what[g]
            ),
            "",
            Role::Fresh(g),
        );
    }
    // The hold and route parameters, after every older row (their value references unchanged).
    push_parameters(
        &mut t,
        &reference_rows(),
        &ReferenceConfig::default(),
        Rows { prefix: "reference.", what: "", role: &|k, i| Role::Reference(k, i) },
    );
    let defaults = crate::reference::ReferenceValues::default();
    t.push(
        "reference.waypoint_count",
        C::Parameter,
        V::Fixed,
        Unit::One,
        Value::Integer(defaults.waypoint_count),
        "route: how many of the waypoints reference.waypoints[1..8] it flies, in order",
        "2 to 8 waypoints (MAX_WAYPOINTS)",
        Role::WaypointCount,
    );
    for k in 0..MAX_WAYPOINTS {
        for (i, direction) in NED.iter().enumerate() {
            t.push(
                format!("reference.waypoints[{}].{direction}", k + 1),
                C::Parameter,
                V::Fixed,
                Unit::Metre,
                Value::Real(defaults.waypoints[k][i]),
                format!("route: waypoint {}, {direction} (NED)", k + 1),
                "a finite number; legs at least speed x blend_time long, with horizontal extent",
                Role::Waypoint(k, i),
            );
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ControllerModel;
    use strato_core::schema;
    use strato_fmi2::model::Model;
    use strato_fmi2::parameter_rows::{unit, variability};
    use strato_fmi2::variable::Kind;

    #[test]
    fn fresh_model_reports_the_table_starts() {
        // get/set derive from the table: every non-output start must be what a fresh model holds.
        let t = ControllerModel::table();
        let mut m = ControllerModel::new();
        for v in t.rows() {
            if let Some(start) = v.start {
                assert_eq!(m.get(v.role, 0.0).unwrap(), start, "{}", v.name);
            }
        }
        assert_eq!(t.rows().iter().filter(|v| v.kind == Kind::Real && v.causality == C::Output).count(), 24);
    }

    #[test]
    fn set_then_get_round_trips_every_parameter_and_input() {
        let t = ControllerModel::table();
        let mut m = ControllerModel::new();
        for (k, v) in t.rows().iter().enumerate() {
            if v.causality == C::Output {
                continue;
            }
            let value = match v.kind {
                Kind::Real => Value::Real(1000.0 + k as f64),
                Kind::Integer => Value::Integer(7 + k as i32),
                Kind::Boolean => Value::Boolean(true),
            };
            m.set(v.role, value);
            assert_eq!(m.get(v.role, 0.0).unwrap(), value, "{}", v.name);
        }
    }

    #[test]
    fn the_rows_are_core_s_parameter_table() {
        // One definition per parameter: every setting of core's table is a variable with its
        // key, unit, range and variability, and the reference-source words are its codes.
        let t = ControllerModel::table();
        for p in schema::controller_parameters() {
            for i in 0..p.channels {
                let v = t.by_name(&p.channel_name(i)).unwrap_or_else(|| panic!("{}", p.key));
                assert_eq!(
                    (v.allowed, v.unit, v.variability),
                    (p.allowed, unit(p.units[i]), variability(p.variability))
                );
                assert!(v.description.starts_with(p.description), "{}", v.name);
            }
        }
        for p in MODEL.iter() {
            let v = t.by_name(p.key).unwrap();
            assert_eq!((v.allowed, v.unit), (p.allowed, unit(p.units[0])));
        }
        // reference_source: core's parametric codes and allowed text, nothing written here.
        let source = t.by_name("reference_source").unwrap();
        assert_eq!(
            (source.allowed, source.items.as_ref().unwrap().1),
            (ReferenceKind::ALLOWED, ReferenceKind::PARAMETRIC)
        );
        for p in reference_rows() {
            for i in 0..p.channels {
                let v = t.by_name(&format!("reference.{}", p.channel_name(i))).unwrap();
                assert_eq!((v.allowed, v.unit), (p.allowed, unit(p.units[i])), "{}", v.name);
            }
        }
    }
}
