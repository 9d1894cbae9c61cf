//! Sensors slower than the loop through the C ABI: a 100 Hz loop whose position group is fresh
//! every tenth step (a 10 Hz GNSS), through `strato_controller_step_fresh`, must reproduce the
//! native simulation with `[sensors] position_rate = 10` bit for bit, metrics (with the RMS
//! errors over the second half) included; so must a position outage, and a noisy run with the
//! declared noise setting the observer's gains. The C side holds the y of a stale group as a
//! flight loop would (its last measurement) and takes its mask from its own sample counter.
mod common;
use common::{bits, ok};
use std::ptr::null_mut;
use strato::*;
use strato_core::noise::NoiseSource;
use strato_core::sensors::Outages;
use strato_core::{Law, Measurement, Metrics, PositionSensor, Scenario, Sensors, Simulation};

const DT: f64 = 0.01;

/// A 100 Hz scenario of the paper with these sensors and declared noise.
fn scenario(law: Law, duration: f64, sensors: Sensors, declared: [f64; 6]) -> Scenario {
    let mut s = Scenario { duration, dt: DT, measurement: Measurement::Sampled, sensors, ..Scenario::default() };
    s.controller.law = law;
    s.controller.measurement_noise = declared;
    s
}

/// What a run ended with: metrics, final plant position, final velocity estimate.
struct End {
    metrics: strato_metrics,
    x1: [f64; 6],
    x2_hat: [f64; 6],
}

/// The loop a C program writes. `position_fresh(k, t)` is the program's own GNSS schedule.
fn through_abi(s: &Scenario, position_fresh: impl Fn(u64, f64) -> bool) -> End {
    unsafe {
        let mut cfg = std::mem::zeroed::<strato_controller_config>();
        ok(strato_controller_config_default(&mut cfg, std::mem::size_of_val(&cfg)));
        cfg.law = if s.controller.law == Law::Bsmc { STRATO_LAW_BSMC } else { STRATO_LAW_BNFTSMC };
        cfg.sample_time = DT;
        cfg.measurement_noise = s.controller.measurement_noise;
        let mut c = null_mut();
        ok(strato_controller_new(&cfg, &mut c, null_mut()));
        let mut acfg = std::mem::zeroed::<strato_airship_config>();
        ok(strato_airship_config_default(&mut acfg, std::mem::size_of_val(&acfg)));
        let mut a = null_mut();
        ok(strato_airship_new(&acfg, &mut a, null_mut()));
        let mut m = null_mut();
        ok(strato_metrics_new_rms_from(DT, 0.5 * s.duration, &mut m));
        // The sensor noise is the native run's own source, so that both see the same draws.
        let mut noise = NoiseSource::new(s.measurement_noise());
        let (mut x1, mut y, mut u, mut e) = ([0.0; 6], [0.0; 6], [0.0; 6], [0.0; 6]);
        let mut t = 0.0;
        for k in 0..s.steps() {
            ok(strato_airship_x1(a, x1.as_mut_ptr()));
            let n = noise.draw();
            let mask = if position_fresh(k, t) { STRATO_FRESH_ALL } else { STRATO_FRESH_ATTITUDE };
            for i in 0..6 {
                // A stale group keeps its last measurement (the first sample has them all).
                if k == 0 || mask & (1 << (i / 3)) != 0 {
                    y[i] = x1[i] + n[i];
                }
            }
            ok(strato_controller_step_fresh(c, t, y.as_ptr(), mask, u.as_mut_ptr()));
            // The metrics count the true error (the native simulation's), not the law's e1.
            ok(strato_controller_tracking_error(c, t, x1.as_ptr(), e.as_mut_ptr()));
            ok(strato_metrics_record(m, t, e.as_ptr(), u.as_ptr()));
            ok(strato_airship_step(a, t, u.as_ptr(), DT));
            t += DT;
        }
        ok(strato_airship_x1(a, x1.as_mut_ptr()));
        ok(strato_controller_tracking_error(c, t, x1.as_ptr(), e.as_mut_ptr()));
        let mut metrics = std::mem::zeroed::<strato_metrics>();
        ok(strato_metrics_finish(m, t, e.as_ptr(), &mut metrics));
        let mut x2_hat = [0.0; 6];
        ok(strato_controller_x2_hat(c, x2_hat.as_mut_ptr()));
        strato_metrics_free(m);
        strato_airship_free(a);
        strato_controller_free(c);
        End { metrics, x1, x2_hat }
    }
}

fn native(s: &Scenario) -> (Metrics, Simulation) {
    let mut sim = Simulation::new(s).unwrap();
    let m = sim.run(|_| {}).unwrap();
    (m, sim)
}

fn assert_same(c: &End, (m, sim): &(Metrics, Simulation)) {
    let n: strato_metrics = (*m).into();
    let all = |m: &strato_metrics| {
        let mut v = vec![
            m.iae_pos,
            m.iae_att,
            m.itae_pos,
            m.itae_att,
            m.ise_force,
            m.ise_torque,
            m.settle_1m,
            m.settle_0p1m,
            m.rms_pos,
            m.rms_att,
        ];
        v.extend(m.final_error.iter().chain(&m.peak_u).chain(&m.tv_u));
        v
    };
    assert_eq!(bits(&all(&c.metrics)), bits(&all(&n)), "\n{:?}\n{:?}", c.metrics, n);
    assert_eq!(bits(&c.x1), bits(sim.plant_state().x1.as_slice()));
    assert_eq!(bits(&c.x2_hat), bits(sim.controller().x2_hat().as_slice()));
}

#[test]
fn a_10_hz_gnss_under_a_100_hz_loop_is_bit_identical() {
    let sensors = Sensors { position_rate: 10.0, ..Sensors::default() };
    for law in [Law::Bnftsmc, Law::Bsmc] {
        let s = scenario(law, 200.0, sensors, [0.0; 6]);
        let c = through_abi(&s, |k, _| k % 10 == 0);
        assert_same(&c, &native(&s));
        // The second half's RMS is a real number of this run, and the run tracks.
        let rms = c.metrics.rms_pos;
        assert!(rms > 0.0 && rms < 1.0, "{law:?}: rms_pos {rms} m");
        println!("{law:?}, 10 Hz position, no noise: rms_pos {rms:.3e} m, rms_att {:.3e} rad", c.metrics.rms_att);
    }
}

#[test]
fn the_mask_matters() {
    // The same loop told that every position is fresh is another run: the mask reaches core.
    let s = scenario(Law::Bnftsmc, 20.0, Sensors { position_rate: 10.0, ..Sensors::default() }, [0.0; 6]);
    let every = through_abi(&s, |_, _| true);
    let tenth = through_abi(&s, |k, _| k % 10 == 0);
    assert_ne!(bits(&every.x2_hat), bits(&tenth.x2_hat));
}

#[test]
fn a_position_outage_is_bit_identical() {
    // 10 s without GNSS from t = 120 s (the outage), RTK before and after, every sample.
    let sensors = Sensors { outages: Outages::from_slice(&[[120.0, 130.0]]).unwrap(), ..Sensors::default() };
    let s = scenario(Law::Bnftsmc, 160.0, sensors, [0.0; 6]);
    let c = through_abi(&s, |_, t| !(120.0..130.0).contains(&t));
    assert_same(&c, &native(&s));
}

#[test]
fn declared_noise_with_a_10_hz_sbas_receiver_is_bit_identical() {
    // SBAS-class position noise (0.4 m) and an AHRS, a 10 Hz receiver, and the controller told
    // the datasheet figures: the Kalman gains per group, with the noise drawn identically.
    let sensors = Sensors {
        position: Some(PositionSensor::Sbas),
        attitude: Some(strato_core::AttitudeSensor::Ahrs),
        position_rate: 10.0,
        ..Sensors::default()
    };
    let declared = sensors.std();
    for law in [Law::Bnftsmc, Law::Bsmc] {
        let s = scenario(law, 60.0, sensors, declared);
        let c = through_abi(&s, |k, _| k % 10 == 0);
        assert_same(&c, &native(&s));
        println!(
            "{law:?}, SBAS + AHRS at 10 Hz / 100 Hz, declared: rms_pos {:.3e} m, rms_att {:.3e} rad (t >= 30 s)",
            c.metrics.rms_pos, c.metrics.rms_att
        );
    }
    // The declared noise changed the gains (and so the run).
    let s = scenario(Law::Bnftsmc, 5.0, sensors, [0.0; 6]);
    let d = scenario(Law::Bnftsmc, 5.0, sensors, declared);
    assert_ne!(bits(&through_abi(&s, |k, _| k % 10 == 0).x2_hat), bits(&through_abi(&d, |k, _| k % 10 == 0).x2_hat));
}
