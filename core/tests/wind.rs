//! The airship in a wind field and the standard atmosphere (docs/model.md, "Wind", "Atmosphere"):
//! Galilean invariance in a steady uniform wind, a neutrally buoyant hull carried by an
//! accelerating air mass, buoyancy in the ISA, the still-air path unchanged, and the paper's helix
//! tracked in a mean wind.
use strato_core::wind::{Profile, WindConfig};
use strato_core::*;

fn open_loop(plant: &Plant, x0: PlantState, u: &Vector6, h: f64, steps: usize, mut each: impl FnMut(f64, &PlantState)) {
    let mut x = x0;
    let mut p = *plant;
    for k in 0..steps {
        let t = k as f64 * h;
        p.sync_wind(t);
        x = p.advance(t, &x, u, h, 1e-3).unwrap();
        each(t + h, &x);
    }
}

#[test]
fn a_steady_uniform_wind_carries_the_still_air_motion() {
    // x_w(t) - W t = x_0(t) with the same attitude, from the same air-relative initial velocity
    // and inputs, over 300 s of open-loop flight (thrust, side force and a yaw torque, so the
    // hull turns, pitches and rolls; the paper's disturbance too).
    let params = ModelParams::strato80();
    let still = Plant::new(params, Disturbance::default()).unwrap();
    let w = Vector3::new(6.0, -8.0, 0.4);
    let cfg = WindConfig { mean: [w[0], w[1], w[2]], ..WindConfig::default() };
    let windy = still.with_environment(&cfg, Atmosphere::Constant).unwrap();
    let x0 = PlantState {
        x1: Vector6::new(-40.0, 460.0, -19960.0, 0.02, -0.03, 0.7),
        nu: Vector6::new(4.5, 0.3, -0.1, 0.001, 0.002, 0.01),
    };
    let kin = Kinematics::of_x1(&x0.x1).unwrap();
    let v_c = kin.r1.transpose() * w;
    let xw0 = PlantState { x1: x0.x1, nu: x0.nu + Vector6::new(v_c[0], v_c[1], v_c[2], 0.0, 0.0, 0.0) };
    let u = Vector6::new(300.0, 40.0, -20.0, 50.0, -200.0, 800.0);
    // 10 ms communication steps of 1 ms RK4 substeps, the plant's default.
    let (h, steps) = (0.01, 30_000);
    let mut still_path = Vec::with_capacity(steps);
    open_loop(&still, x0, &u, h, steps, |_, x| still_path.push(x.x1));
    let (mut dpos, mut datt) = (0.0f64, 0.0f64);
    let mut k = 0;
    open_loop(&windy, xw0, &u, h, steps, |t, x| {
        let s = still_path[k];
        for i in 0..3 {
            dpos = dpos.max((x.x1[i] - w[i] * t - s[i]).abs());
            datt = datt.max((x.x1[3 + i] - s[3 + i]).abs());
        }
        k += 1;
    });
    let last = still_path[steps - 1];
    let travelled = ((last[0] + 40.0).powi(2) + (last[1] - 460.0).powi(2)).sqrt();
    println!("Galilean invariance over 300 s: position {dpos:.3e} m, attitude {datt:.3e} rad (still-air path {travelled:.0} m, yaw {:.2} rad)", last[5] - 0.7);
    assert!(travelled > 500.0 && (last[5] - 0.7).abs() > 0.5, "the flight must move and turn");
    assert!(dpos < 1e-6, "position difference {dpos} m");
    assert!(datt < 1e-9, "attitude difference {datt} rad");
}

#[test]
fn a_neutrally_buoyant_hull_moves_with_an_accelerating_air_mass() {
    // A hull as heavy as the air it displaces (B = m g), CG at the centre of volume, at rest in
    // the air: a 1-cosine gust accelerates the air around it and the pressure gradient that
    // does so accelerates the hull alike (G. I. Taylor's result for a body in an accelerating
    // fluid), so it never moves relative to the air: no aerodynamic force, and it is displaced
    // by the gust's integral A d / 2. Without the Froude-Krylov term it would lag the air.
    let mut params = ModelParams::strato80();
    params.z_g = 0.0;
    let amp = Vector3::new(3.0, -2.0, 0.5);
    let cfg = WindConfig {
        gust_start: 1.0,
        gust_duration: 8.0,
        gust_amplitude: [amp[0], amp[1], amp[2]],
        ..WindConfig::default()
    };
    let plant = Plant::new(params, Disturbance::None).unwrap().with_environment(&cfg, Atmosphere::Constant).unwrap();
    let x0 = PlantState { x1: Vector6::new(0.0, 0.0, -20000.0, 0.0, 0.0, 0.0), nu: Vector6::zeros() };
    let mut worst: f64 = 0.0;
    let mut end = x0;
    open_loop(&plant, x0, &Vector6::zeros(), 0.01, 1200, |t, x| {
        worst = worst.max(plant.air_velocity(t, x).unwrap().norm());
        end = *x;
    });
    let moved = Vector3::new(end.x1[0], end.x1[1], end.x1[2] + 20000.0);
    assert!(worst < 1e-9, "air-relative speed {worst} m/s");
    assert!((moved - amp * 4.0).norm() < 1e-6, "displacement {moved:?}");
    assert!(end.nu.norm() < 1e-9, "at rest again after the gust: {:?}", end.nu);
    // A heavier hull (10 % more mass than air) is left behind by the gust: it feels the air.
    let heavy = Plant::new(ModelParams { m: params.m * 1.1, ..params }, Disturbance::None)
        .unwrap()
        .with_environment(&cfg, Atmosphere::Constant)
        .unwrap();
    let mut lag: f64 = 0.0;
    open_loop(&heavy, x0, &Vector6::zeros(), 0.01, 500, |t, x| lag = lag.max(heavy.air_velocity(t, x).unwrap().norm()));
    assert!(lag > 1e-3, "a heavier hull lags the air: {lag}");
}

#[test]
fn isa_buoyancy_lifts_below_the_neutral_altitude() {
    // Constant volume: B(h) = B rho_isa(h) / rho. strato80 is neutral at rho = 0.08891 (ISA at
    // 20 km); 1 km lower the air is denser and the hull, level and at rest, accelerates up by
    // (B ratio - W) / (m + a33) (the heave is not coupled to rotation by a vertical CG offset).
    let p = ModelParams::strato80();
    let plant =
        Plant::new(p, Disturbance::None).unwrap().with_environment(&WindConfig::default(), Atmosphere::Isa).unwrap();
    for z_up in [19_000.0, 20_000.0, 21_000.0] {
        let x = PlantState { x1: Vector6::new(0.0, 0.0, -z_up, 0.0, 0.0, 0.0), nu: Vector6::zeros() };
        let d = plant.derivative(0.0, &x, &Vector6::zeros()).unwrap();
        let ratio = atmosphere::isa_density(z_up) / p.rho;
        let expected = (p.weight() - p.buoyancy * ratio) / (p.m + p.a33);
        assert!((d.nu[2] - expected).abs() < 1e-12, "z = {z_up}: {} against {expected}", d.nu[2]);
        if z_up < 20_000.0 {
            assert!(d.nu[2] < -0.05, "lift below 20 km: {}", d.nu[2]);
        }
    }
    assert!((atmosphere::isa_density(20_000.0) / p.rho - 1.0).abs() < 1e-4);
}

#[test]
fn still_air_is_the_old_plant_bit_for_bit() {
    // A calm [wind] and the constant atmosphere take today's path: identical states.
    let old = Plant::new(ModelParams::strato80(), Disturbance::default()).unwrap();
    let new = old.with_environment(&WindConfig::default(), Atmosphere::Constant).unwrap();
    let x0 = InitialState::default().state();
    let u = Vector6::new(100.0, -50.0, 20.0, 1e3, -2e3, 5e2);
    let (a, b) = (old.advance(0.0, &x0, &u, 1.0, 1e-3).unwrap(), new.advance(0.0, &x0, &u, 1.0, 1e-3).unwrap());
    assert_eq!(a, b);
    // A zero-speed wind with a profile is not calm; a wind of exactly zero everywhere is the
    // same motion through the other path, equal to rounding.
    let zero = WindConfig { profile: Profile::from_slice(&[[0.0, 0.0, 0.0]]).unwrap(), ..WindConfig::default() };
    let other = old.with_environment(&zero, Atmosphere::Constant).unwrap();
    let c = other.advance(0.0, &x0, &u, 1.0, 1e-3).unwrap();
    assert!((c.x1 - a.x1).abs().max() < 1e-9 && (c.nu - a.nu).abs().max() < 1e-12);
}

#[test]
fn turbulence_in_the_plant_is_deterministic_and_independent_of_the_step_pattern() {
    // The turbulence is a function of the seed and time: one 2 s advance and 200 advances of
    // 10 ms with syncs give states equal to rounding of the step pattern, and a second run the
    // same bits.
    let cfg = WindConfig { mean: [5.0, 0.0, 0.0], turbulence_probability: 1e-5, seed: 9, ..WindConfig::default() };
    let plant = Plant::new(ModelParams::strato80(), Disturbance::None)
        .unwrap()
        .with_environment(&cfg, Atmosphere::Isa)
        .unwrap();
    let x0 = InitialState::default().state();
    let u = Vector6::new(100.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let one = plant.advance(0.0, &x0, &u, 2.0, 1e-3).unwrap();
    let mut p = plant;
    let mut x = x0;
    for k in 0..200 {
        let t = k as f64 * 0.01;
        p.sync_wind(t);
        x = p.advance(t, &x, &u, 0.01, 1e-3).unwrap();
    }
    assert!((one.nu - x.nu).abs().max() < 1e-9, "{:?} against {:?}", one.nu, x.nu);
    assert_eq!(plant.advance(0.0, &x0, &u, 2.0, 1e-3).unwrap(), one);
    // The gusty air does push the hull: the run differs from the mean wind alone.
    let calm = Plant::new(ModelParams::strato80(), Disturbance::None)
        .unwrap()
        .with_environment(&WindConfig { mean: [5.0, 0.0, 0.0], ..WindConfig::default() }, Atmosphere::Isa)
        .unwrap();
    assert!((calm.advance(0.0, &x0, &u, 2.0, 1e-3).unwrap().nu - one.nu).norm() > 1e-6);
}

fn norm3(v: &[f64]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[test]
fn the_helix_is_tracked_in_a_mean_wind_at_100_hz() {
    // The paper's helix at 100 Hz with the discrete observer, in a 5 m/s mean wind (blowing to
    // 53 deg) and in still air: the wind's aerodynamic force is a slowly varying disturbance the
    // lumped estimate D_hat absorbs (it differs from the still-air run's by that force), so
    // BNFTSMC tracks at the still-air level; BSMC's error grows with the larger D it rejects.
    let base = Scenario { measurement: Measurement::Sampled, dt: 0.01, ..Scenario::default() };
    let windy = Scenario { wind: WindConfig { mean: [3.0, 4.0, 0.0], ..WindConfig::default() }, ..base };
    for (law, bound) in [(Law::Bnftsmc, 1e-3), (Law::Bsmc, 0.5)] {
        let mut rms = [0.0; 2];
        let mut d_hat: [Vec<Vector6>; 2] = [Vec::new(), Vec::new()];
        for (i, sc) in [base, windy].iter().enumerate() {
            let mut sc = *sc;
            sc.controller.law = law;
            let mut sim = Simulation::new(&sc).unwrap();
            let m = sim.run(|s| d_hat[i].push(s.d_hat)).unwrap();
            rms[i] = m.rms_pos;
        }
        let shift = d_hat[0].iter().zip(&d_hat[1]).map(|(a, b)| norm3(&(a - b).as_slice()[..3])).fold(0.0, f64::max);
        println!(
            "{law:?} 100 Hz discrete: RMS |zeta_e| (100-200 s) still air {:.3e} m, 5 m/s wind {:.3e} m; max |D_hat shift| {shift:.3e} m/s^2",
            rms[0], rms[1]
        );
        assert!(rms[1] < bound, "{law:?}: RMS |zeta_e| {} m in wind", rms[1]);
        assert!(shift > 0.01, "{law:?}: the estimate must take up the wind's force: {shift}");
    }
}
