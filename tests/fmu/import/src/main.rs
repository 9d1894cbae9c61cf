//! Benchmark: the cost of one controller fmi2DoStep at H = 1 ms through the FMU (via
//! rust-fmi's function pointers; the law is evaluated inside doStep, as when no output is read)
//! against TrackingController::step called directly, in the same run and the same measurement
//! sequence; also the full sample a master does (fmi2SetReal y, fmi2GetReal u, fmi2DoStep).
//!
//! `native-grid LAW OBSERVER N H...` prints the native reference of a co-simulation on a time
//! grid instead: `Simulation::step_over` in `sampled` mode (plant substeps = the controller's
//! max_step, as the airship FMU's default), N samples with the steps H... in turn.
//!
//! `native-scenario FILE N` prints the native run of a scenario file (TOML, as `strato simulate`
//! reads it; `[sensors]` included) over N samples of its dt, with each sample's measurement noise
//! and freshness, for a master that reproduces it through the FMUs.
use fmi::fmi2::instance::{CoSimulation, Common};
use std::time::Instant;
use strato_core::noise::NoiseSource;
use strato_core::{
    ControllerConfig, Law, Measurement, ObserverKind, Scenario, Simulation, TrackingController, Vector6,
};
use strato_fmu_import::{controller, measurement};

/// One line per sample: t, x1, nu (before the step), sat(u), e1, as the hexadecimal bits of each
/// f64; then `end` with the final x1 and nu, or `refused <t> <reason>` where a step was refused.
fn native_grid(args: &[String]) {
    let law = match args[0].as_str() {
        "bnftsmc" => Law::Bnftsmc,
        "bsmc" => Law::Bsmc,
        other => panic!("law {other:?}: bnftsmc or bsmc"),
    };
    let observer = match args[1].as_str() {
        "eso" => ObserverKind::Eso,
        "discrete" => ObserverKind::Discrete,
        other => panic!("observer {other:?}: eso or discrete"),
    };
    let n: usize = args[2].parse().expect("N");
    let grid: Vec<f64> = args[3..].iter().map(|h| h.parse().expect("H [s]")).collect();
    assert!(!grid.is_empty(), "at least one step H");
    let mut scenario = Scenario { measurement: Measurement::Sampled, plant_max_step: 0.0, ..Scenario::default() };
    scenario.controller.law = law;
    scenario.controller.observer = observer;
    let mut sim = Simulation::new(&scenario).expect("a valid scenario");
    let hex = |v: &[f64]| v.iter().map(|x| format!("{:016x}", x.to_bits())).collect::<Vec<_>>().join(" ");
    let mut out = String::new();
    for k in 0..n {
        let t = sim.time();
        match sim.step_over(grid[k % grid.len()]) {
            Ok(s) => {
                let mut row = vec![s.t];
                for v in [&s.x1, &s.nu, &s.u, &s.e1] {
                    row.extend(v.iter());
                }
                out.push_str(&hex(&row));
                out.push('\n');
            }
            Err(e) => {
                out.push_str(&format!("refused {:016x} {e}\n", t.to_bits()));
                print!("{out}");
                return;
            }
        }
    }
    let p = sim.plant_state();
    let mut end: Vec<f64> = p.x1.iter().copied().collect();
    end.extend(p.nu.iter());
    out.push_str(&format!("end {}\n", hex(&end)));
    print!("{out}");
}

/// As `native_grid`, each row followed by the noise n_k the sample added to x1 (the measurement
/// is x1 + n_k where its group is fresh) and `f<bits>`, core's freshness mask of the sample.
fn native_scenario(args: &[String]) {
    let text = std::fs::read_to_string(&args[0]).expect("the scenario file");
    let scenario: Scenario = toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", args[0]));
    scenario.validate().unwrap_or_else(|e| panic!("{}: {e}", args[0]));
    let n: u64 = args[1].parse().expect("N");
    let mut sim = Simulation::new(&scenario).expect("a valid scenario");
    // The same source, drawn once per sample in the same order, as the simulation draws it.
    let mut noise = NoiseSource::new(scenario.measurement_noise());
    let hex = |v: &[f64]| v.iter().map(|x| format!("{:016x}", x.to_bits())).collect::<Vec<_>>().join(" ");
    let mut out = String::new();
    for k in 0..n {
        let t = sim.time();
        match sim.step() {
            Ok(s) => {
                let mut row = vec![s.t];
                for v in [&s.x1, &s.nu, &s.u, &s.e1, &noise.draw()] {
                    row.extend(v.iter());
                }
                let fresh = scenario.sensors.fresh_at(k, t, scenario.dt).bits();
                out.push_str(&format!("{} f{fresh}\n", hex(&row)));
            }
            Err(e) => {
                out.push_str(&format!("refused {:016x} {e}\n", t.to_bits()));
                print!("{out}");
                return;
            }
        }
    }
    let p = sim.plant_state();
    let mut end: Vec<f64> = p.x1.iter().copied().collect();
    end.extend(p.nu.iter());
    out.push_str(&format!("end {}\n", hex(&end)));
    print!("{out}");
}

fn per_step(n: usize, start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e9 / n as f64
}

/// `only KIND N`: runs one kind alone (fmu-step, core-step, fmu-sample, core-sample) so that an
/// outside counter (`perf stat -e instructions:u`) measures it independently of machine load.
fn only(kind: &str, n: usize) {
    let h = 1e-3;
    let mut acc = 0.0;
    let mut t = 0.0;
    let mut u = [0.0; 6];
    let y = measurement(0);
    match kind {
        "fmu-step" | "fmu-sample" => {
            let mut fmu = controller(false);
            fmu.instance.set_real(&fmu.y, &y).unwrap();
            for k in 0..n {
                if kind == "fmu-step" {
                    fmu.instance.do_step(t, h, true).unwrap();
                } else {
                    fmu.sample(t, &measurement(k), h, &mut u);
                }
                t += h;
            }
        }
        _ => {
            let mut core = TrackingController::new(&ControllerConfig::default()).unwrap();
            for k in 0..n {
                let yk = if kind == "core-step" { y } else { measurement(k) };
                acc += core.step(t, &Vector6::from_row_slice(&yk), h).unwrap().u[0];
                t += h;
            }
        }
    }
    std::hint::black_box((acc, u));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("only") {
        return only(&args[2], args[3].parse().expect("N"));
    }
    if args.get(1).map(String::as_str) == Some("native-grid") {
        return native_grid(&args[2..]);
    }
    if args.get(1).map(String::as_str) == Some("native-scenario") {
        return native_scenario(&args[2..]);
    }
    // Short blocks, many rounds, minimum per kind: robust against other load on the machine.
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let rounds: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(15);
    let h = 1e-3;
    let y = measurement(0);
    let ys: Vec<[f64; 6]> = (0..n).map(measurement).collect();
    let (mut step, mut core_step, mut sample, mut core_sample) = (f64::MAX, f64::MAX, f64::MAX, f64::MAX);
    for _round in 0..rounds {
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
    println!("controller at H = 1 ms, best of {rounds} rounds of {n} steps:");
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
