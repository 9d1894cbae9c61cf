//! The controller with real navigation sensors (docs/control.md, "Declared measurement noise";
//! docs/scenario.md, "Sensors"): the paper scenario sampled at 100 Hz with the discrete observer
//! and the paper's gains, white noise of GNSS and AHRS accuracy classes on y, RMS errors over the
//! second half of each run, averaged over noise seeds. Runs are 140 s instead of 200 s (the
//! transient is over by 70 s; the ranking is the same as over 200 s, docs/control.md).
use strato_core::sensors::Outages;
use strato_core::*;

const DURATION: f64 = 140.0;

fn scenario(law: Law, position: PositionSensor, seed: u64) -> Scenario {
    let mut sc = Scenario { dt: 1e-2, duration: DURATION, measurement: Measurement::Sampled, ..Scenario::default() };
    sc.controller.law = law;
    sc.sensors = Sensors { position: Some(position), attitude: Some(AttitudeSensor::Ahrs), ..Default::default() };
    sc.noise.seed = seed;
    sc
}

fn declared(mut sc: Scenario) -> Scenario {
    sc.controller.measurement_noise = sc.sensors.std();
    sc
}

fn rms(sc: &Scenario) -> (f64, f64) {
    match Simulation::new(sc).unwrap().run(|_| {}) {
        Ok(m) => (m.rms_pos, m.rms_att),
        Err(_) => (f64::INFINITY, f64::INFINITY),
    }
}

/// The mean over seeds 1..=n of the RMS errors, the runs spread over two threads.
fn mean_rms(n: u64, make: impl Fn(u64) -> Scenario + Sync) -> (f64, f64) {
    let runs: Vec<(f64, f64)> = std::thread::scope(|s| {
        let make = &make;
        let handles: Vec<_> = (1..=n).map(|seed| s.spawn(move || rms(&make(seed)))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let k = runs.len() as f64;
    (runs.iter().map(|r| r.0).sum::<f64>() / k, runs.iter().map(|r| r.1).sum::<f64>() / k)
}

#[test]
fn declared_noise_gains_match_the_best_fixed_bandwidth() {
    // The Kalman gains are the minimum-variance gains of the observer's own model, so with the
    // true noise declared no fixed triple pole of the grid can be much better: within 1.25x of
    // the grid's best, SBAS class, BNFTSMC (the law that suffers most from noise).
    let seeds = 2;
    let (law, sensor) = (Law::Bnftsmc, PositionSensor::Sbas);
    let kalman = mean_rms(seeds, |s| declared(scenario(law, sensor, s)));
    let mut best = f64::INFINITY;
    for wp in [20.0, 10.0, 5.0, 2.0, 1.0, 0.5] {
        for wa in [20.0, 5.0, 2.0] {
            let grid = mean_rms(seeds, |s| {
                let mut sc = scenario(law, sensor, s);
                sc.controller.omega_o = [wp, wp, wp, wa, wa, wa];
                sc
            });
            best = best.min(grid.0);
        }
    }
    assert!(kalman.0 <= 1.25 * best, "declared noise {:.4} m against the grid's best {best:.4} m", kalman.0);
    assert!(kalman.1 <= 5e-3, "attitude RMS {:.5} rad", kalman.1);
    // And the default bandwidth loses the airship with this sensor.
    let default = mean_rms(seeds, |s| scenario(law, sensor, s));
    assert!(default.0 > 10.0 * kalman.0, "defaults {:.3} m, declared {:.4} m", default.0, kalman.0);
}

#[test]
fn a_ten_hertz_gnss_under_a_hundred_hertz_loop() {
    // The position group corrects every tenth sample with the gains of 0.1 s and predicts in
    // between: RTK accuracy still holds the helix to centimetres, and attitude to milliradians.
    let (pos, att) = mean_rms(2, |s| {
        let mut sc = declared(scenario(Law::Bnftsmc, PositionSensor::Rtk, s));
        sc.sensors.position_rate = 10.0;
        sc
    });
    assert!(pos < 0.05 && att < 5e-3, "RMS {pos:.4} m, {att:.5} rad");
}

/// Peak |zeta_e| over [120, 160] s with a 10 s position outage from 120 s (RTK, 200 s run).
fn outage_peak(law: Law, seed: u64, declare: bool) -> f64 {
    outage_peak_with(law, seed, declare, DisturbanceModel::Constant)
}

fn outage_peak_with(law: Law, seed: u64, declare: bool, model: DisturbanceModel) -> f64 {
    let mut sc = scenario(law, PositionSensor::Rtk, seed);
    sc.duration = 200.0;
    sc.sensors.outages = Outages::from_slice(&[[120.0, 130.0]]).unwrap();
    sc.controller.disturbance_model = model;
    if declare {
        sc = declared(sc);
    }
    let mut peak = 0.0f64;
    let _ = Simulation::new(&sc).unwrap().run(|s| {
        if (120.0..=160.0).contains(&s.t) {
            peak = peak.max(s.e1.rows(0, 3).norm());
        }
    });
    peak
}

#[test]
fn a_ten_second_outage_is_flown_on_prediction() {
    // Through the outage the observer predicts with D_hat held while the paper's disturbance
    // changes at up to 6.5 mm/s^3 (1.08 m of drift in 10 s alone) and D_hat carries its noise
    // and lag from before the outage; the first fix is corrected with the gains of the 10 s
    // interval. Measured (docs/control.md): peaks 0.9-2.7 m over seeds 1-8, mean 2.0 m, above
    // 1.5 m; the ramp model (next test) brings it within.
    let peaks: Vec<f64> = std::thread::scope(|s| {
        let h: Vec<_> = (1..=2).map(|seed| s.spawn(move || outage_peak(Law::Bnftsmc, seed, true))).collect();
        h.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for p in &peaks {
        assert!(*p < 3.0, "peak {p:.3} m");
    }
    // With the default bandwidth (20 rad/s) D_hat is noisy at the outage's start, and held for
    // 10 s that noise flies the airship tens of metres off: why the noise must be declared.
    assert!(outage_peak(Law::Bnftsmc, 1, false) > 20.0);
}

#[test]
fn the_ramp_model_flies_the_outage_within_the_goal() {
    // With D's rate estimated, the prediction carries D along its ramp through the outage: the
    // paper's disturbance (a sinusoid of period 63 s) then drifts the estimate only by its
    // curvature, and D_hat is less noisy at the outage's start (the ramp model needs a smaller
    // process noise to follow the same D). Measured (docs/control.md): peaks 0.45-1.25 m over
    // seeds 1-8, mean 0.87 m (BNFTSMC; BSMC mean 0.90 m), against 2.0 m with the constant model
    // and the goal's 1.5 m.
    let peaks: Vec<f64> = std::thread::scope(|s| {
        let h: Vec<_> = (1..=2)
            .map(|seed| s.spawn(move || outage_peak_with(Law::Bnftsmc, seed, true, DisturbanceModel::Ramp)))
            .collect();
        h.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for p in &peaks {
        assert!(*p < 1.5, "peak {p:.3} m");
    }
}

/// The measurements docs/control.md quotes for the ramp model, printed: the outage peaks of
/// seeds 1-8 for both disturbance models, and RMS |zeta_e| over t >= 100 s (mean of 4 seeds) per
/// sensor class, law and model. Slow (about 100 runs of 200 s): run it with
/// `cargo test --release -p strato-core --test sensors -- --ignored ramp_model_measurements --nocapture`.
#[test]
#[ignore = "a measurement that prints the docs' table; several minutes"]
fn ramp_model_measurements() {
    let models = [DisturbanceModel::Constant, DisturbanceModel::Ramp];
    for law in [Law::Bnftsmc, Law::Bsmc] {
        for model in models {
            let peaks: Vec<f64> = (1..=8).map(|seed| outage_peak_with(law, seed, true, model)).collect();
            println!("outage {law:?} {model:?}: {peaks:.2?}, mean {:.2} m", peaks.iter().sum::<f64>() / 8.0);
        }
    }
    for sensor in [PositionSensor::Rtk, PositionSensor::Sbas, PositionSensor::Gps] {
        for rate in [0.0, 10.0] {
            for law in [Law::Bnftsmc, Law::Bsmc] {
                for model in models {
                    let (pos, att) = mean_rms(4, |seed| {
                        let mut sc = declared(scenario(law, sensor, seed));
                        sc.duration = 200.0;
                        sc.sensors.position_rate = rate;
                        sc.controller.disturbance_model = model;
                        sc
                    });
                    println!(
                        "{sensor:?} at {rate} Hz (0: every sample) {law:?} {model:?}: RMS {pos:.4} m, {:.2} mrad",
                        att * 1e3
                    );
                }
            }
        }
    }
}

#[test]
fn the_estimate_as_tracking_error_removes_bnftsmc_noise_amplification() {
    // With 2.5 m GPS noise, e1 from the measurement puts the raw noise into phi1 and phi2, which
    // the terminal term and r1 sig^k1(phi1) amplify into the command; e1 from the observer's
    // estimate does not (docs/control.md, "Why BNFTSMC amplifies noise").
    let base = |s| declared(scenario(Law::Bnftsmc, PositionSensor::Gps, s));
    let measured = mean_rms(2, base);
    let estimated = mean_rms(2, |s| {
        let mut sc = base(s);
        sc.controller.error_source = ErrorSource::Estimate;
        sc
    });
    assert!(measured.0 > 3.0, "measurement: {:.3} m", measured.0);
    assert!(estimated.0 < 0.6, "estimate: {:.3} m", estimated.0);
}

#[test]
fn without_declared_noise_the_disturbance_rate_is_unused() {
    // disturbance_rate only enters the Kalman gains of channels with declared noise: every
    // existing result (no noise declared) is bit for bit what it was.
    let mut sc = Scenario { dt: 1e-2, duration: 20.0, measurement: Measurement::Sampled, ..Scenario::default() };
    let a = Simulation::new(&sc).unwrap().run(|_| {}).unwrap();
    sc.controller.disturbance_rate = [1.0; 6];
    let b = Simulation::new(&sc).unwrap().run(|_| {}).unwrap();
    assert_eq!(a, b);
}

#[test]
fn sensors_and_noise_in_one_place() {
    // [noise].std and a [sensors] noise would be two truths about one sensor: refused.
    let mut sc = scenario(Law::Bnftsmc, PositionSensor::Rtk, 1);
    sc.noise.std[0] = 0.1;
    let e = sc.validate().unwrap_err();
    assert_eq!((e.section, e.field), (Some("noise"), "std"));
    // Rates and outages are samples: continuous measurement has none.
    let mut sc = Scenario::default();
    sc.sensors.position_rate = 10.0;
    let e = sc.validate().unwrap_err();
    assert_eq!((e.section, e.field), (Some("sensors"), "position_rate"));
}
