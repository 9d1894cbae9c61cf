//! libstrato's airship in the wind: the held wind of `strato_airship_set_wind` is core's
//! `Plant::set_external_wind`, the config's `wind` is the scenario's `[wind]` table, and the air
//! data and the wind at the airship are core's. The boundary only translates, so every run here
//! must be bit-identical to core's; bad input must be refused with its status (and, for the
//! config, its field, value and range) and change nothing.
mod common;
use common::{bits, ok};
use std::ptr::null_mut;
use strato::*;
use strato_core::{Disturbance, InitialState, Measurement, ModelParams, Plant, Scenario, Simulation, Vector3, Vector6};

const WIND: [f64; 3] = [3.0, -8.0, 0.25];

fn airship_config() -> strato_airship_config {
    let mut cfg = unsafe { std::mem::zeroed::<strato_airship_config>() };
    ok(unsafe { strato_airship_config_default(&mut cfg, std::mem::size_of_val(&cfg)) });
    cfg
}

fn airship(cfg: &strato_airship_config) -> *mut strato_airship {
    let mut a = null_mut();
    ok(unsafe { strato_airship_new(cfg, &mut a, null_mut()) });
    a
}

fn state(a: *const strato_airship) -> ([f64; 6], [f64; 6]) {
    let (mut x1, mut nu) = ([0.0; 6], [0.0; 6]);
    ok(unsafe { strato_airship_x1(a, x1.as_mut_ptr()) });
    ok(unsafe { strato_airship_nu(a, nu.as_mut_ptr()) });
    (x1, nu)
}

fn read3(
    f: unsafe extern "C" fn(*const strato_airship, f64, *mut f64) -> strato_status,
    a: *const strato_airship,
    t: f64,
) -> [f64; 3] {
    let mut out = [0.0; 3];
    ok(unsafe { f(a, t, out.as_mut_ptr()) });
    out
}

/// A thrust that is not zero and varies, so that the airship moves through the air.
fn input(t: f64) -> Vector6 {
    Vector6::new(150.0 + 40.0 * (0.1 * t).sin(), -20.0, 30.0, 0.0, 50.0, -80.0 * (0.05 * t).cos())
}

#[test]
fn a_held_wind_is_the_native_plant_with_the_same_external_wind() {
    // Open loop, 60 s in 10 ms steps: the state after every step, the air data and the wind at
    // the airship equal core's plant with set_external_wind(w) bit for bit.
    let a = airship(&airship_config());
    ok(unsafe { strato_airship_set_wind(a, WIND.as_ptr()) });
    let mut plant =
        Plant::new(ModelParams::strato80(), Disturbance::Paper { scale: 1.0, frequency_scale: 1.0 }).unwrap();
    plant.set_external_wind(Vector3::from(WIND));
    let mut x = InitialState::default().state();
    let (dt, mut t) = (0.01, 0.0);
    let mut still =
        Plant::new(ModelParams::strato80(), Disturbance::Paper { scale: 1.0, frequency_scale: 1.0 }).unwrap();
    for _ in 0..6000 {
        let u = input(t);
        let u_c: [f64; 6] = u.into();
        ok(unsafe { strato_airship_step(a, t, u_c.as_ptr(), dt) });
        x = plant.advance(t, &x, &u, dt, 1e-3).unwrap();
        t += dt;
        let (x1, nu) = state(a);
        assert_eq!((bits(&x1), bits(&nu)), (bits(x.x1.as_slice()), bits(x.nu.as_slice())), "t = {t}");
    }
    let air = plant.air_data(t, &x).unwrap();
    assert_eq!(bits(&read3(strato_airship_air_data, a, t)), bits(&[air.airspeed, air.alpha, air.beta]));
    assert_eq!(bits(&read3(strato_airship_wind, a, t)), bits(&WIND), "the held wind is the whole field");
    // The wind does something: the same body velocity in still air has another airspeed.
    still.set_external_wind(Vector3::zeros());
    assert_ne!(still.air_data(t, &x).unwrap().airspeed.to_bits(), air.airspeed.to_bits());
    unsafe { strato_airship_free(a) };
}

/// The paper's closed loop at 100 Hz for `duration` seconds through the ABI, the airship built
/// from `acfg` and holding `held`; returns the final x1, x2_hat and every u.
fn closed_loop(acfg: &strato_airship_config, held: [f64; 3], duration: f64) -> ([f64; 6], [f64; 6], Vec<[f64; 6]>) {
    unsafe {
        let mut cfg = std::mem::zeroed::<strato_controller_config>();
        ok(strato_controller_config_default(&mut cfg, std::mem::size_of_val(&cfg)));
        cfg.sample_time = 0.01;
        let mut c = null_mut();
        ok(strato_controller_new(&cfg, &mut c, null_mut()));
        let a = airship(acfg);
        ok(strato_airship_set_wind(a, held.as_ptr()));
        let (mut y, mut u, mut all_u, mut t) = ([0.0; 6], [0.0; 6], Vec::new(), 0.0);
        for _ in 0..(duration / 0.01).round() as usize {
            ok(strato_airship_x1(a, y.as_mut_ptr()));
            ok(strato_controller_step(c, t, y.as_ptr(), u.as_mut_ptr()));
            ok(strato_airship_step(a, t, u.as_ptr(), 0.01));
            all_u.push(u);
            t += 0.01;
        }
        let mut x2_hat = [0.0; 6];
        ok(strato_controller_x2_hat(c, x2_hat.as_mut_ptr()));
        ok(strato_airship_x1(a, y.as_mut_ptr()));
        strato_airship_free(a);
        strato_controller_free(c);
        (y, x2_hat, all_u)
    }
}

/// The native sampled simulation of the paper's scenario at 100 Hz in `wind`.
fn native(wind: strato_core::WindConfig, duration: f64) -> ([f64; 6], [f64; 6], Vec<[f64; 6]>) {
    let scenario = Scenario { duration, dt: 0.01, measurement: Measurement::Sampled, wind, ..Scenario::default() };
    let mut sim = Simulation::new(&scenario).unwrap();
    let mut all_u = Vec::new();
    sim.run(|s| all_u.push(s.u.into())).unwrap();
    (sim.plant_state().x1.into(), (*sim.controller().x2_hat()).into(), all_u)
}

fn assert_same_run(c: &([f64; 6], [f64; 6], Vec<[f64; 6]>), n: &([f64; 6], [f64; 6], Vec<[f64; 6]>)) {
    assert_eq!(c.2.len(), n.2.len());
    for (k, (cu, nu)) in c.2.iter().zip(&n.2).enumerate() {
        assert_eq!(bits(cu), bits(nu), "u of sample {k}");
    }
    assert_eq!(bits(&c.0), bits(&n.0), "final x1");
    assert_eq!(bits(&c.1), bits(&n.1), "final x2_hat");
}

#[test]
fn closed_loop_in_a_held_wind_is_strato_simulate_in_that_mean_wind() {
    // A uniform wind held from outside and the same wind as the scenario's mean are one field
    // (core adds them, 0 + w = w exactly), so the C loop is `strato simulate` with
    // `[wind] mean = w`, every u of 60 s bit for bit; and the config's mean is the same run.
    let wind = strato_core::WindConfig { mean: WIND, ..Default::default() };
    let n = native(wind, 60.0);
    assert_same_run(&closed_loop(&airship_config(), WIND, 60.0), &n);
    let mut acfg = airship_config();
    acfg.wind.mean = WIND;
    assert_same_run(&closed_loop(&acfg, [0.0; 3], 60.0), &n);
    // And it is not the still-air run.
    assert_ne!(bits(&n.0), bits(&native(Default::default(), 60.0).0));
}

#[test]
fn the_config_wind_is_the_scenario_wind_table() {
    // Every part of the field through the C struct: the qzw-like profile, moderate turbulence
    // with its seed, a gust, and the ISA atmosphere; the run equals the native one bit for bit.
    let mut acfg = airship_config();
    acfg.wind.mean = [2.0, 5.0, 0.0];
    acfg.wind.turbulence_probability = 1e-3;
    acfg.wind.seed = 7;
    acfg.wind.gust_start = 10.0;
    acfg.wind.gust_duration = 5.0;
    acfg.wind.gust_amplitude = [0.0, 3.0, -0.5];
    acfg.wind.profile_points = 2;
    acfg.wind.profile[0] = [19_000.0, 1.0, 0.0];
    acfg.wind.profile[1] = [21_000.0, -1.0, 2.0];
    acfg.atmosphere = STRATO_ATMOSPHERE_ISA;
    let wind = acfg.wind;
    let mut scenario_wind = strato_core::WindConfig {
        mean: wind.mean,
        turbulence_probability: 1e-3,
        seed: 7,
        gust_start: 10.0,
        gust_duration: 5.0,
        gust_amplitude: wind.gust_amplitude,
        ..Default::default()
    };
    scenario_wind.profile = strato_core::wind::Profile::from_slice(&wind.profile[..2]).unwrap();
    let scenario = Scenario {
        duration: 30.0,
        dt: 0.01,
        measurement: Measurement::Sampled,
        wind: scenario_wind,
        atmosphere: strato_core::Atmosphere::Isa,
        ..Scenario::default()
    };
    let mut sim = Simulation::new(&scenario).unwrap();
    let mut all_u = Vec::new();
    sim.run(|s| all_u.push(s.u.into())).unwrap();
    let n = (sim.plant_state().x1.into(), (*sim.controller().x2_hat()).into(), all_u);
    assert_same_run(&closed_loop(&acfg, [0.0; 3], 30.0), &n);
    // The wind at the airship is the native sample's total wind.
    let a = airship(&acfg);
    let x = InitialState::default().state();
    let (w, _) = sim.plant().wind_at(12.5, &x).unwrap();
    assert_eq!(bits(&read3(strato_airship_wind, a, 12.5)), bits(w.as_slice()));
    unsafe { strato_airship_free(a) };
}

#[test]
fn zero_restores_still_air_bit_for_bit() {
    // Setting a wind and then zero again must leave no trace: the still-air plant exactly.
    let (a, b) = (airship(&airship_config()), airship(&airship_config()));
    ok(unsafe { strato_airship_set_wind(a, WIND.as_ptr()) });
    ok(unsafe { strato_airship_set_wind(a, [0.0; 3].as_ptr()) });
    let mut t = 0.0;
    for _ in 0..2000 {
        let u: [f64; 6] = input(t).into();
        ok(unsafe { strato_airship_step(a, t, u.as_ptr(), 0.01) });
        ok(unsafe { strato_airship_step(b, t, u.as_ptr(), 0.01) });
        t += 0.01;
    }
    assert_eq!(state(a), state(b));
    // In still air the air data are those of the body velocity.
    let (_, nu) = state(b);
    let v = Vector3::new(nu[0], nu[1], nu[2]);
    assert_eq!(read3(strato_airship_air_data, b, t)[0].to_bits(), v.norm().to_bits());
    assert_eq!(read3(strato_airship_wind, b, t), [0.0; 3]);
    unsafe { strato_airship_free(a) };
    unsafe { strato_airship_free(b) };
}

#[test]
fn bad_wind_input_is_refused_and_changes_nothing() {
    // A NaN or infinite component, a NULL pointer, a non-finite time: each refused with its
    // status, the out-parameter untouched, and the airship's next step that of a twin.
    let (a, twin) = (airship(&airship_config()), airship(&airship_config()));
    ok(unsafe { strato_airship_set_wind(a, WIND.as_ptr()) });
    ok(unsafe { strato_airship_set_wind(twin, WIND.as_ptr()) });
    for bad in [[f64::NAN, 0.0, 0.0], [0.0, f64::INFINITY, 0.0], [0.0, 0.0, f64::NEG_INFINITY]] {
        assert_eq!(unsafe { strato_airship_set_wind(a, bad.as_ptr()) }, strato_status::NonFiniteInput);
    }
    assert_eq!(unsafe { strato_airship_set_wind(a, std::ptr::null()) }, strato_status::NullArgument);
    assert_eq!(unsafe { strato_airship_set_wind(null_mut(), WIND.as_ptr()) }, strato_status::NullArgument);
    for f in [strato_airship_air_data, strato_airship_wind] {
        let mut out = [7.0; 3];
        for t in [f64::NAN, f64::INFINITY] {
            assert_eq!(unsafe { f(a, t, out.as_mut_ptr()) }, strato_status::NonFiniteInput);
        }
        assert_eq!(unsafe { f(a, 0.0, null_mut()) }, strato_status::NullArgument);
        assert_eq!(unsafe { f(std::ptr::null(), 0.0, out.as_mut_ptr()) }, strato_status::NullArgument);
        assert_eq!(out, [7.0; 3], "nothing written on a refusal");
    }
    let u: [f64; 6] = input(0.0).into();
    ok(unsafe { strato_airship_step(a, 0.0, u.as_ptr(), 0.01) });
    ok(unsafe { strato_airship_step(twin, 0.0, u.as_ptr(), 0.01) });
    assert_eq!(state(a), state(twin));
    assert_eq!(read3(strato_airship_wind, a, 0.01), WIND);
    unsafe { strato_airship_free(a) };
    unsafe { strato_airship_free(twin) };
}

#[test]
fn a_bad_wind_config_names_its_key_and_builds_nothing() {
    // The constructor reports core's refusal (section wind, the key, the channel, the value and
    // the range) and writes no handle.
    type Spoil = fn(&mut strato_airship_config);
    let cases: [(Spoil, &str, &str, i32); 4] = [
        (|c| c.wind.mean[1] = f64::NAN, "wind", "mean", 1),
        (|c| c.wind.turbulence_step = 0.0, "wind", "turbulence_step", -1),
        (|c| c.wind.profile_points = 99, "wind", "profile_points", -1),
        (|c| c.atmosphere = 3, "", "atmosphere", -1),
    ];
    for (spoil, section, field, index) in cases {
        let mut cfg = airship_config();
        spoil(&mut cfg);
        let sentinel = std::ptr::dangling_mut::<strato_airship>();
        let (mut out, mut err) = (sentinel, unsafe { std::mem::zeroed::<strato_config_error>() });
        assert_eq!(unsafe { strato_airship_new(&cfg, &mut out, &mut err) }, strato_status::InvalidConfig, "{field}");
        assert_eq!(out, sentinel, "{field}: no handle written");
        let text =
            |b: &[core::ffi::c_char]| unsafe { core::ffi::CStr::from_ptr(b.as_ptr()) }.to_str().unwrap().to_owned();
        assert_eq!((text(&err.section).as_str(), text(&err.field).as_str(), err.index), (section, field, index));
        assert!(text(&err.message).starts_with("invalid "), "{}", text(&err.message));
    }
}
