//! The digital controller at the rates flight computers run (docs/control.md, "Discrete-time
//! ESO"; docs/scenario.md, "Sampled measurement"): the discrete observer tracks from 10 Hz to
//! 1 kHz with one bandwidth, the paper's ESO sampled at 100 Hz does not, a 5 Hz BNFTSMC run ends
//! with a clear divergence error, and a 10 ms plant step at 100 Hz changes the metrics by rounding
//! only.
use strato_core::*;

fn sampled(dt: f64, law: Law, observer: ObserverKind) -> Scenario {
    let mut sc = Scenario { dt, measurement: Measurement::Sampled, ..Scenario::default() };
    sc.controller.law = law;
    sc.controller.observer = observer;
    sc
}

fn run(sc: &Scenario) -> Result<Metrics, StepError> {
    Simulation::new(sc).unwrap().run(|s| assert!(s.u.iter().all(|u| u.is_finite())))
}

#[test]
fn default_sampled_controller_tracks_at_100_hz() {
    // The discrete observer is exact for the sampled double integrator with constant D, so the
    // estimate carries no sampling bias and the finite-time law converges as in continuous mode.
    let sc = sampled(1e-2, Law::Bnftsmc, ObserverKind::default());
    assert_eq!(sc.controller.observer, ObserverKind::Discrete, "the default of sampled runs");
    let m = run(&sc).unwrap();
    assert!(m.final_position_error() < 1e-3, "final |zeta_e| = {}", m.final_position_error());
    assert!(m.final_attitude_error() < 1e-3);
}

#[test]
fn one_bandwidth_serves_10_hz_to_1_khz() {
    // omega_o = 20 rad/s places the discrete poles at exp(-20 T): inside the unit circle at every
    // T, and with no bias, so BNFTSMC tracks to below a millimetre at every rate; BSMC's sign
    // switching leaves a chattering band that grows with T (measured 1.1 cm at 100 Hz, 7.7 cm at
    // 10 Hz) but stays bounded.
    for dt in [1e-3, 1e-2, 5e-2, 1e-1] {
        for law in [Law::Bnftsmc, Law::Bsmc] {
            let m = run(&sampled(dt, law, ObserverKind::Discrete)).unwrap();
            let limit = if law == Law::Bnftsmc { 1e-3 } else { 0.15 };
            assert!(m.final_position_error() < limit, "{law:?} at {dt} s: {}", m.final_position_error());
        }
    }
}

#[test]
fn the_papers_eso_loses_the_airship_at_100_hz() {
    // h l T = 5 at 100 Hz: the ESO integrated over held samples is far outside its validity
    // (h l T <= 0.1), which is why the discrete observer exists. Either it ends far off or diverges.
    match run(&sampled(1e-2, Law::Bnftsmc, ObserverKind::Eso)) {
        Ok(m) => assert!(m.final_position_error() > 1.0, "{}", m.final_position_error()),
        Err(e) => assert!(matches!(e, StepError::Diverged { .. }), "{e}"),
    }
}

#[test]
fn five_hertz_bnftsmc_ends_with_the_divergence_error() {
    // At 5 Hz the roll pendulum (about 0.7 rad/s) is no longer held between samples and BNFTSMC
    // diverges: the run must stop with Diverged naming the channel, never hand out NaN.
    let mut sim = Simulation::new(&sampled(0.2, Law::Bnftsmc, ObserverKind::Discrete)).unwrap();
    let e = sim.run(|s| assert!(s.u.iter().chain(s.x1.iter()).all(|v| v.is_finite()))).unwrap_err();
    assert!(matches!(e, StepError::Diverged { .. }), "{e}");
    assert!(e.to_string().starts_with("diverged: "), "{e}");
    assert!(sim.time() > 1.0 && sim.time() < 200.0);
    assert!(sim.plant_state().is_finite(), "the refused step changed nothing");
    // BSMC holds at 5 Hz.
    let m = run(&sampled(0.2, Law::Bsmc, ObserverKind::Discrete)).unwrap();
    assert!(m.final_position_error() < 0.5, "{}", m.final_position_error());
}

#[test]
fn a_10_ms_plant_step_at_100_hz_barely_changes_the_metrics() {
    // The airship's fastest mode (roll, about 0.7 rad/s) is slow against 100 Hz: RK4's local error
    // at 10 ms is O((0.7 * 0.01)^5), so with BNFTSMC's smooth command IAE and ITAE agree with 1 ms
    // plant substeps to about 1e-7 relative (asserted at 1e-6). BSMC's sign switching makes the
    // held command jump every sample, which the plant step resolves differently: measured 5e-5
    // (position IAE) to 6e-3 (attitude IAE), asserted at 2e-2.
    for law in [Law::Bnftsmc, Law::Bsmc] {
        let tolerance = if law == Law::Bnftsmc { 1e-6 } else { 2e-2 };
        let fine = sampled(1e-2, law, ObserverKind::Discrete);
        let coarse = Scenario { plant_max_step: 1e-2, ..fine };
        let (a, b) = (run(&fine).unwrap(), run(&coarse).unwrap());
        for (x, y, name) in [
            (a.iae_pos, b.iae_pos, "iae_pos"),
            (a.itae_pos, b.itae_pos, "itae_pos"),
            (a.iae_att, b.iae_att, "iae_att"),
            (a.itae_att, b.itae_att, "itae_att"),
        ] {
            let rel = (x - y).abs() / x.abs();
            eprintln!("{law:?} {name}: 1 ms plant {x:.12e}, 10 ms plant {y:.12e}, relative {rel:.2e}");
            assert!(rel < tolerance, "{law:?} {name}: {x} vs {y}");
        }
    }
}

#[test]
fn a_constant_interval_through_step_over_is_the_fixed_step_run() {
    // step_over(dt) with the scenario's dt is the same computation as step(): bit for bit.
    let sc = Scenario { duration: 20.0, ..sampled(1e-2, Law::Bnftsmc, ObserverKind::Discrete) };
    let (mut a, mut b) = (Simulation::new(&sc).unwrap(), Simulation::new(&sc).unwrap());
    while !a.is_finished() {
        assert_eq!(a.step().unwrap(), b.step_over(sc.dt).unwrap());
    }
    assert_eq!(a.metrics(), b.metrics());
}

#[test]
fn a_jittered_100_hz_loop_tracks() {
    // The gains follow the actual interval (each correction uses the interval its prediction
    // spanned), so a 9-11 ms jitter changes nothing essential: the loop still converges.
    let sc = sampled(1e-2, Law::Bnftsmc, ObserverKind::Discrete);
    let mut sim = Simulation::new(&sc).unwrap();
    let mut seed = 12345u64;
    while sim.time() < 200.0 {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let dt = 9e-3 + 2e-3 * ((seed >> 11) as f64 / (1u64 << 53) as f64);
        sim.step_over(dt).unwrap();
    }
    let m = sim.metrics();
    assert!(m.final_position_error() < 1e-3, "{}", m.final_position_error());
}

/// 200 s at 100 Hz under a Jacobi co-simulation master (fmpy's SSP runner): every connection
/// starts at 0, and each exchange passes on the outputs read right after the step, so u reaches
/// the plant one step late. `hold`: the u read after the step is the command of the sample the
/// step held (the FMU's hold_output); otherwise the sample at the new time from the previous y.
/// Returns the final |zeta_e| and the number of restarts.
fn jacobi_master(hold: bool) -> (f64, u32) {
    let h = 1e-2;
    let plant = Plant::new(ModelParams::strato80(), Disturbance::default()).unwrap();
    let mut ctrl = TrackingController::new(&ControllerConfig::default()).unwrap();
    let mut x = InitialState::default().state();
    let (mut conn_y, mut conn_u) = (Vector6::zeros(), Vector6::zeros());
    let (mut t, mut restarts) = (0.0, 0);
    for _ in 0..20_000 {
        let sample = ctrl.output(t, &conn_y).unwrap();
        restarts += sample.restarted as u32;
        let held = sample.u;
        ctrl.commit(h).unwrap();
        let u_out = if hold { held } else { ctrl.output(t + h, &conn_y).unwrap().u };
        x = plant.advance(t, &x, &conn_u, h, 1e-3).unwrap();
        conn_y = x.x1;
        conn_u = u_out;
        t += h;
    }
    let e = ctrl.tracking_error(t, &x.x1).unwrap();
    (e.rows(0, 3).norm(), restarts)
}

#[test]
fn a_master_that_feeds_zeros_before_the_first_exchange_recovers() {
    // The controller's first y is (0, 0, 0), the next is the airship 20 km away: the jump
    // restarts the controller from the real measurement (REACQUIRE_DISTANCE), so the loop
    // recovers instead of diverging. Because the late u is the command of the sample that
    // assumed it, the observer's disturbance estimate absorbs the delay and the loop tracks as
    // closely as an exact one; recomputing it from the previous y at the new time corrects the
    // new prediction with the wrong measurement, a bias the hold avoids.
    let (held, restarts) = jacobi_master(true);
    let (recomputed, _) = jacobi_master(false);
    eprintln!("final |zeta_e|: held u {held:.3e} m, recomputed u {recomputed:.3e} m");
    assert_eq!(restarts, 1, "one restart, at the first real measurement");
    assert!(held < 1e-3, "final |zeta_e| = {held}");
    assert!(recomputed > 10.0 * held, "held {held}, recomputed {recomputed}");
}
