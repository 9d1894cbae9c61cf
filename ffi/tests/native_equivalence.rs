//! The paper's scenario closed through the C ABI (controller, airship and metrics handles, time
//! accumulated as t += dt) must reproduce core's native `sampled` simulation bit for bit: the
//! boundary only translates, so any difference would be a translation bug.
use std::ptr::{null_mut, NonNull};
use strato::*;
use strato_core::{Law, Measurement, Metrics, Scenario, Simulation};

struct CRun {
    metrics: strato_metrics,
    x1: [f64; 6],
    x2_hat: [f64; 6],
}

fn ok(s: strato_status) {
    assert_eq!(s, strato_status::Ok);
}

/// The loop a C program writes (tests/c/closed_loop.c does the same in C).
fn run_through_abi(law: i32, duration: f64, dt: f64) -> CRun {
    unsafe {
        let mut cfg = std::mem::zeroed::<strato_controller_config>();
        ok(strato_controller_config_default(&mut cfg));
        cfg.law = law;
        cfg.sample_time = dt;
        let mut c = null_mut();
        ok(strato_controller_new(&cfg, &mut c, null_mut()));
        let mut acfg = std::mem::zeroed::<strato_airship_config>();
        ok(strato_airship_config_default(&mut acfg));
        let mut a = null_mut();
        ok(strato_airship_new(&acfg, &mut a, null_mut()));
        let mut m = null_mut();
        ok(strato_metrics_new(dt, &mut m));
        let (c, a, m) = (NonNull::new(c).unwrap().as_ptr(), NonNull::new(a).unwrap().as_ptr(), m);

        let steps = (duration / dt).round() as u64;
        let (mut y, mut u, mut e) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        let mut t = 0.0;
        for _ in 0..steps {
            ok(strato_airship_x1(a, y.as_mut_ptr()));
            ok(strato_controller_step(c, t, y.as_ptr(), u.as_mut_ptr()));
            ok(strato_controller_e1(c, e.as_mut_ptr()));
            ok(strato_metrics_record(m, t, e.as_ptr(), u.as_ptr()));
            ok(strato_airship_step(a, t, u.as_ptr(), dt));
            t += dt;
        }
        ok(strato_airship_x1(a, y.as_mut_ptr()));
        ok(strato_controller_tracking_error(c, t, y.as_ptr(), e.as_mut_ptr()));
        let mut metrics = std::mem::zeroed::<strato_metrics>();
        ok(strato_metrics_finish(m, t, e.as_ptr(), &mut metrics));
        let mut x2_hat = [0.0; 6];
        ok(strato_controller_x2_hat(c, x2_hat.as_mut_ptr()));
        strato_metrics_free(m);
        strato_airship_free(a);
        strato_controller_free(c);
        CRun { metrics, x1: y, x2_hat }
    }
}

fn native(law: Law, duration: f64, dt: f64) -> (Metrics, Simulation) {
    let mut scenario = Scenario { duration, dt, measurement: Measurement::Sampled, ..Scenario::default() };
    scenario.controller.law = law;
    let mut sim = Simulation::new(&scenario).unwrap();
    let m = sim.run(|_| {}).unwrap();
    (m, sim)
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn assert_same(c: &CRun, (m, sim): &(Metrics, Simulation)) {
    let n: strato_metrics = (*m).into();
    let scalars = |m: &strato_metrics| {
        vec![m.iae_pos, m.iae_att, m.itae_pos, m.itae_att, m.ise_force, m.ise_torque, m.settle_1m, m.settle_0p1m]
    };
    assert_eq!(bits(&scalars(&c.metrics)), bits(&scalars(&n)), "{:?}\n{:?}", c.metrics, n);
    assert_eq!(bits(&c.metrics.final_error), bits(&n.final_error));
    assert_eq!(bits(&c.metrics.peak_u), bits(&n.peak_u));
    assert_eq!(bits(&c.metrics.tv_u), bits(&n.tv_u));
    assert_eq!(bits(&c.x1), bits(sim.plant_state().x1.as_slice()));
    assert_eq!(bits(&c.x2_hat), bits(sim.controller().x2_hat().as_slice()));
}

#[test]
fn paper_scenario_bnftsmc_is_bit_identical() {
    let c = run_through_abi(STRATO_LAW_BNFTSMC, 20.0, 1e-3);
    let n = native(Law::Bnftsmc, 20.0, 1e-3);
    assert_same(&c, &n);
    // The run must actually track (a trivially equal pair of diverged runs proves nothing).
    assert!(c.metrics.final_error[..3].iter().all(|e| e.abs() < 50.0), "{:?}", c.metrics.final_error);
}

#[test]
fn paper_scenario_bsmc_is_bit_identical() {
    assert_same(&run_through_abi(STRATO_LAW_BSMC, 20.0, 1e-3), &native(Law::Bsmc, 20.0, 1e-3));
}

#[test]
fn long_samples_take_the_same_substeps() {
    // sample_time 10 ms with max_step 1 ms: ten RK4 substeps per call, as in the native loop.
    assert_same(&run_through_abi(STRATO_LAW_BNFTSMC, 5.0, 1e-2), &native(Law::Bnftsmc, 5.0, 1e-2));
}
