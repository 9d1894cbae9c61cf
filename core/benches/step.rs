//! Benchmarks of the hot paths: one sampled controller step (correction + law + prediction +
//! auxiliary RK4 over 1 ms) with each observer, one plant RK4 step, and whole 200 s paper runs
//! (continuous at 1 kHz, sampled at 1 kHz, and sampled at 100 Hz with a 10 ms plant step). Each group also times a baseline in the same process (12 libm `pow`
//! calls, the law's irreducible transcendental cost) so the figures can be read as ratios that do
//! not depend on the machine's clock.
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use strato_core::*;

fn baseline_pow(c: &mut Criterion) -> f64 {
    let mut g = c.benchmark_group("baseline");
    g.bench_function("12 libm pow", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..12 {
                acc += libm::pow(black_box(0.3 + i as f64), black_box(1.0885));
            }
            acc
        })
    });
    g.finish();
    0.0
}

fn controller_step(c: &mut Criterion) {
    baseline_pow(c);
    let mut g = c.benchmark_group("controller");
    for law in [Law::Bnftsmc, Law::Bsmc] {
        for observer in [ObserverKind::Discrete, ObserverKind::Eso] {
            let cfg = ControllerConfig { law, observer, ..ControllerConfig::default() };
            let mut ctrl = TrackingController::new(&cfg).unwrap();
            let mut y = Vector6::new(-40.0, 460.0, -19960.0, 0.01, -0.02, 0.03);
            let mut t = 0.0;
            g.bench_function(format!("{} {} step", law.name(), observer.name()), |b| {
                b.iter(|| {
                    t += 1e-3;
                    y[0] += 1e-4;
                    black_box(ctrl.step(t, black_box(&y), 1e-3).unwrap())
                })
            });
        }
    }
    // A declared noise (SBAS/AHRS) changes the gains, computed once per interval length, not
    // the step: the same cost as the triple pole's.
    let declared =
        ControllerConfig { measurement_noise: [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017], ..ControllerConfig::default() };
    let mut ctrl = TrackingController::new(&declared).unwrap();
    let mut y = Vector6::new(-40.0, 460.0, -19960.0, 0.01, -0.02, 0.03);
    let mut t = 0.0;
    g.bench_function("bnftsmc discrete step, noise declared", |b| {
        b.iter(|| {
            t += 1e-3;
            y[0] += 1e-4;
            black_box(ctrl.step(t, black_box(&y), 1e-3).unwrap())
        })
    });
    g.finish();
}

fn plant_step(c: &mut Criterion) {
    let plant = Plant::new(ModelParams::strato80(), Disturbance::default()).unwrap();
    let x = InitialState::default().state();
    let u = Vector6::new(100.0, -50.0, 20.0, 1e3, -2e3, 5e2);
    let mut g = c.benchmark_group("plant");
    g.bench_function("rk4 step", |b| {
        b.iter(|| black_box(plant.step(black_box(1.0), black_box(&x), &u, 1e-3).unwrap()))
    });
    // The same step in a mean wind, and with Dryden turbulence (synced once per step, as the
    // simulation does): their ratios to "rk4 step" are the cost of the wind.
    let mean = WindConfig { mean: [3.0, 4.0, 0.0], ..WindConfig::default() };
    let windy = plant.with_environment(&mean, Atmosphere::Constant).unwrap();
    g.bench_function("rk4 step, mean wind", |b| {
        b.iter(|| black_box(windy.step(black_box(1.0), black_box(&x), &u, 1e-3).unwrap()))
    });
    let gusty = WindConfig { turbulence_probability: 1e-5, ..mean };
    let mut turbulent = plant.with_environment(&gusty, Atmosphere::Isa).unwrap();
    let mut t = 0.0;
    g.bench_function("rk4 step, turbulence and isa", |b| {
        b.iter(|| {
            t += 1e-3;
            turbulent.sync_wind(t);
            black_box(turbulent.step(black_box(t), black_box(&x), &u, 1e-3).unwrap())
        })
    });
    g.finish();
}

fn paper_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper");
    g.sample_size(10);
    let runs = [
        ("200 s bnftsmc continuous 1 kHz", Scenario::default()),
        ("200 s bnftsmc sampled 1 kHz discrete", Scenario { measurement: Measurement::Sampled, ..Scenario::default() }),
        (
            "200 s bnftsmc sampled 100 Hz discrete, plant step 10 ms",
            Scenario { measurement: Measurement::Sampled, dt: 1e-2, plant_max_step: 1e-2, ..Scenario::default() },
        ),
    ];
    for (name, sc) in runs {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut sim = Simulation::new(&sc).unwrap();
                black_box(sim.run(|_| {}).unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, controller_step, plant_step, paper_run);
criterion_main!(benches);
