//! Benchmark (issue 3): the cost of one controller fmi2DoStep at H = 1 ms through the FMU (via
//! rust-fmi's function pointers; the law is evaluated inside doStep, as when no output is read)
//! against TrackingController::step called directly, in the same run and the same measurement
//! sequence; also the full sample a master does (fmi2SetReal y, fmi2GetReal u, fmi2DoStep).
use fmi::fmi2::instance::{CoSimulation, Common};
use std::time::Instant;
use strato_core::{ControllerConfig, TrackingController, Vector6};
use strato_fmu_import::{controller, measurement};

fn per_step(n: usize, start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e9 / n as f64
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(200_000);
    let h = 1e-3;
    let y = measurement(0);
    let ys: Vec<[f64; 6]> = (0..n).map(measurement).collect();
    let (mut step, mut core_step, mut sample, mut core_sample) = (f64::MAX, f64::MAX, f64::MAX, f64::MAX);
    for _round in 0..5 {
        // doStep alone, y held (the law runs inside doStep).
        let mut fmu = controller(false);
        fmu.instance.set_real(&fmu.y, &y).unwrap();
        let mut t = 0.0;
        let s = Instant::now();
        for _ in 0..n {
            fmu.instance.do_step(t, h, true).unwrap();
            t += h;
        }
        step = step.min(per_step(n, s));
        let mut core = TrackingController::new(&ControllerConfig::default()).unwrap();
        let yv = Vector6::from_row_slice(&y);
        let (mut t, mut acc) = (0.0, 0.0);
        let s = Instant::now();
        for _ in 0..n {
            acc += core.step(t, &yv, h).unwrap().u[0];
            t += h;
        }
        core_step = core_step.min(per_step(n, s));
        // The full master sample: set y, get u, doStep.
        let mut fmu = controller(false);
        let (mut u, mut t) = ([0.0; 6], 0.0);
        let s = Instant::now();
        for yk in &ys {
            fmu.sample(t, yk, h, &mut u);
            t += h;
        }
        sample = sample.min(per_step(n, s));
        let mut core = TrackingController::new(&ControllerConfig::default()).unwrap();
        let mut t = 0.0;
        let s = Instant::now();
        for yk in &ys {
            acc += core.step(t, &Vector6::from_row_slice(yk), h).unwrap().u[0];
            t += h;
        }
        core_sample = core_sample.min(per_step(n, s));
        std::hint::black_box(acc);
    }
    println!("controller at H = 1 ms, {n} steps, best of 5:");
    println!(
        "  fmi2DoStep {step:.0} ns vs TrackingController::step {core_step:.0} ns: ratio {:.3} (FMI layer {:+.1} %)",
        step / core_step,
        (step / core_step - 1.0) * 100.0
    );
    println!(
        "  set y + get u + fmi2DoStep {sample:.0} ns vs TrackingController::step {core_sample:.0} ns: ratio {:.3} ({:+.1} %)",
        sample / core_sample,
        (sample / core_sample - 1.0) * 100.0
    );
}
