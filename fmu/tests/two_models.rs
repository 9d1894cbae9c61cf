//! What the two FMUs must agree on, and what one model's glue refuses of the other's: tests that
//! need both models (the glue crate knows neither; each model crate knows only itself).
use strato_airship::AirshipModel;
use strato_controller::ControllerModel;
use strato_core::{InitialState, AXES};
use strato_fmi2::machine::Phase;
use strato_fmi2::model::Model;
use strato_fmi2::snapshot::{Snapshot, VERSION};
use strato_fmi2::variable::Value;

#[test]
fn the_controller_y_starts_are_the_airship_initial_position() {
    // One fact in one place: a loop wired from start values (an SSP runner's first exchange)
    // must see the controller and the plant agree.
    let ship = AirshipModel::table();
    let ctrl = ControllerModel::table();
    for (a, x0) in AXES.iter().zip(["x0", "y0", "z0", "phi0", "theta0", "psi0"]) {
        let y = ctrl.by_name(&format!("y.{a}")).unwrap().start;
        assert_eq!(y, ship.by_name(x0).unwrap().start, "{a}");
    }
    assert_eq!(ship.by_name("z0").unwrap().start, Some(Value::Real(InitialState::default().position[2])));
}

#[test]
fn a_state_round_trips_and_foreign_bytes_are_refused() {
    let table = ControllerModel::table();
    let mut m = ControllerModel::new();
    m.initialize(0.0).unwrap();
    m.do_step(0.0, 1e-3).unwrap();
    let s = Snapshot::new(Phase::StepComplete, 1e-3, 0.0, Some(20.0), m);
    let bytes = s.encode(&table);
    let back = Snapshot::<ControllerModel>::decode(&bytes, &table).unwrap();
    assert_eq!(back.encode(&table), bytes, "decode(encode(s)) must be s");
    assert_eq!(back.stop_time, Some(20.0));
    // Truncated, extended, corrupted, or another model's state: each refused with a reason.
    assert!(Snapshot::<ControllerModel>::decode(&bytes[..bytes.len() - 1], &table).is_err());
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(Snapshot::<ControllerModel>::decode(&longer, &table).is_err());
    let mut bad = bytes.clone();
    bad[100] ^= 1;
    assert!(Snapshot::<ControllerModel>::decode(&bad, &table).unwrap_err().contains("checksum"));
    // A state written by the previous layout is refused by its version.
    let mut old = bytes.clone();
    old[16..20].copy_from_slice(&(VERSION - 1).to_le_bytes());
    let e = Snapshot::<ControllerModel>::decode(&old, &table).unwrap_err();
    assert!(e.contains(&format!("version {}, this FMU reads version {VERSION}", VERSION - 1)), "{e}");
    let at = AirshipModel::table();
    let ship = Snapshot::new(Phase::Instantiated, 0.0, 0.0, None, AirshipModel::new()).encode(&at);
    assert!(Snapshot::<ControllerModel>::decode(&ship, &table).unwrap_err().contains("StratoAirship"));
}
