//! The `strato` binary end to end: the default scenario file round-trips through `simulate`,
//! bad files are refused with exit code 2 and a message naming the key, and `--json` has the
//! documented keys.
use std::process::Command;

fn strato(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_strato")).args(args).output().expect("runs")
}

/// Runs strato, which must refuse with exit code 2; returns its (stderr, stdout).
fn refused(args: &[&str]) -> (String, String) {
    let out = strato(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    (err, String::from_utf8_lossy(&out.stdout).into_owned())
}

fn tmp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("strato-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn print_default_round_trips_through_simulate() {
    // The printed defaults are the built-in scenario: the same run, bit for bit.
    let out = strato(&["scenario", "--print-default"]);
    assert!(out.status.success());
    let file = tmp("default.toml", std::str::from_utf8(&out.stdout).unwrap());
    for mode in ["continuous", "sampled"] {
        let a = strato(&["simulate", file.to_str().unwrap(), "--duration", "2", "--measurement", mode, "--json"]);
        let b = strato(&["simulate", "--duration", "2", "--measurement", mode, "--json"]);
        assert!(a.status.success() && b.status.success());
        assert_eq!(a.stdout, b.stdout);
    }
}

#[test]
fn json_has_the_documented_keys() {
    let out = strato(&["simulate", "--duration", "1", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let keys = "iae_pos iae_att itae_pos itae_att ise_force ise_torque final_error settle_1m settle_0p1m peak_u tv_u \
                rms_pos rms_att final_position_error final_attitude_error";
    for k in keys.split(' ') {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["peak_u"].as_array().unwrap().len(), 6);
    assert!(v.get("observer").is_none(), "continuous runs have no discrete observer to report");
}

#[test]
fn flags_apply_before_the_file_is_validated() {
    // Sensor rates need sampled measurement: a file without it runs when the flag gives it.
    let file = tmp("rates.toml", "[sensors]\nposition_rate = 10.0\n");
    let out = strato(&[
        "simulate",
        file.to_str().unwrap(),
        "--measurement",
        "sampled",
        "--dt",
        "0.01",
        "--duration",
        "1",
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (err, _) = refused(&["simulate", file.to_str().unwrap(), "--duration", "1", "--json"]);
    assert!(err.contains("sensors.position_rate"), "{err}");
}

#[test]
fn json_reports_the_observer_gains_of_a_declared_noise() {
    // SBAS noise declared on position at 100 Hz: Kalman gains there (their poles near the
    // Butterworth radius (q^2 / (sigma^2 T))^(1/6) = 1 rad/s), the triple pole elsewhere.
    let file = tmp(
        "declared.toml",
        "measurement = \"sampled\"\ndt = 0.01\n[controller]\nmeasurement_noise = [0.4, 0.4, 0.4, 0, 0, 0]\n",
    );
    let out = strato(&["simulate", file.to_str().unwrap(), "--duration", "1", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ch = v["observer"]["channels"].as_array().unwrap();
    assert_eq!(ch.len(), 6);
    assert_eq!((ch[0]["declared_noise"].as_bool(), ch[3]["declared_noise"].as_bool()), (Some(true), Some(false)));
    let fastest =
        |c: &serde_json::Value| c["rates"].as_array().unwrap().iter().map(|r| r.as_f64().unwrap()).fold(0.0, f64::max);
    assert!((fastest(&ch[0]) - 1.0).abs() < 0.05, "{}", ch[0]);
    // The triple pole at omega_o = 20 rad/s.
    for r in ch[3]["rates"].as_array().unwrap() {
        assert!((r.as_f64().unwrap() - 20.0).abs() < 1e-3 * 20.0 + 0.5, "{}", ch[3]);
    }
}

#[test]
fn bad_scenarios_exit_2_naming_the_key() {
    let cases = [
        ("range.toml", "[controller]\nk2 = 2.5\n", "controller.k2"),
        ("unknown.toml", "[controller]\nk9 = 1.0\n", "k9"),
        ("type.toml", "duration = \"long\"\n", "duration"),
        ("model.toml", "[model]\nm = -1.0\n", "model.m"),
        // The sensors work: each new key refused with its section, name and range.
        (
            "noise.toml",
            "[controller]\nmeasurement_noise = [0.1, 0.1, -0.1, 0, 0, 0]\n",
            "controller.measurement_noise[3]",
        ),
        ("rate.toml", "[controller]\ndisturbance_rate = 0.0\n", "controller.disturbance_rate[1]"),
        ("source.toml", "[controller]\nerror_source = \"filtered\"\n", "error_source"),
        ("preset.toml", "[sensors]\nposition = \"galileo\"\n", "galileo"),
        ("std.toml", "[sensors]\nattitude_std = -0.01\n", "sensors.attitude_std[1]"),
        (
            "divisor.toml",
            "measurement = \"sampled\"\ndt = 0.01\n[sensors]\nposition_rate = 30.0\n",
            "sensors.position_rate",
        ),
        (
            "faster.toml",
            "measurement = \"sampled\"\ndt = 0.01\n[sensors]\nattitude_rate = 200.0\n",
            "sensors.attitude_rate",
        ),
        ("outage.toml", "measurement = \"sampled\"\n[sensors]\noutages = [[5.0, 4.0]]\n", "sensors.outages[1]"),
        ("both.toml", "[noise]\nstd = [0.1, 0, 0, 0, 0, 0]\n[sensors]\nposition = \"rtk\"\n", "noise.std[1]"),
        ("continuous.toml", "[sensors]\nposition_rate = 10.0\n", "sensors.position_rate"),
    ];
    for (name, text, key) in cases {
        let file = tmp(name, text);
        let (err, stdout) = refused(&["simulate", file.to_str().unwrap(), "--json"]);
        assert!(err.contains(key), "{name}: {err}");
        assert!(stdout.is_empty());
    }
}

#[test]
fn sampled_mode_warns_about_the_sample_time() {
    // The paper's ESO at 1 ms: h l dt = 0.5 > 0.1, so core's advice names the sample time its
    // gains need and the fix.
    let out = strato(&["simulate", "--measurement", "sampled", "--observer", "eso", "--duration", "0.1", "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.contains("warning") && err.contains("<= 0.0002 s"), "{err}");
    assert!(err.contains("use observer = discrete"), "{err}");
    let out = strato(&[
        "simulate",
        "--measurement",
        "sampled",
        "--observer",
        "eso",
        "--dt",
        "0.0001",
        "--duration",
        "0.1",
        "--json",
    ]);
    assert!(out.status.success() && out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn the_discrete_observer_never_warns_up_to_a_tenth_of_a_second() {
    // It is exact for the sampled double integrator: no sample-time bias to warn about up to
    // T = 0.1 s (docs/control.md); beyond it the roll mode is not held between samples.
    for dt in ["0.001", "0.01", "0.05", "0.1"] {
        let out = strato(&["simulate", "--measurement", "sampled", "--dt", dt, "--duration", "1", "--json"]);
        assert!(out.status.success() && out.stderr.is_empty(), "dt {dt}: {}", String::from_utf8_lossy(&out.stderr));
    }
    let out = strato(&["simulate", "--measurement", "sampled", "--dt", "0.2", "--duration", "1", "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.contains("warning") && err.contains("0.2 s"), "{err}");
}

#[test]
fn the_default_sampled_controller_tracks_at_100_hz() {
    // The default observer of a sampled run is the discrete ESO: at 100 Hz it has no sampling
    // bias, so BNFTSMC converges as in the paper's continuous analysis (docs/control.md).
    let out = strato(&["simulate", "--measurement", "sampled", "--dt", "0.01", "--json"]);
    assert!(out.status.success() && out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let e: Vec<f64> = v["final_error"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let pos = (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt();
    assert!(pos < 1e-3, "final |zeta_e| = {pos} m after 200 s at 100 Hz");
}

#[test]
fn a_diverging_run_exits_2_with_the_reason() {
    // At 5 Hz BNFTSMC's loop is not held between samples and diverges (docs/control.md): core's
    // divergence guard refuses the step, and the user gets that message, not NaN metrics.
    let (err, stdout) = refused(&["simulate", "--measurement", "sampled", "--dt", "0.2", "--json"]);
    assert!(err.contains("strato simulate: diverged at t = 6.400 s: ") && err.contains("not finite"), "{err}");
    assert!(!err.contains("diverged: diverged"), "{err}");
    assert!(stdout.is_empty(), "no metrics for a refused run");
    let (_, stdout) = refused(&["simulate", "--measurement", "sampled", "--dt", "0.2"]);
    assert!(!stdout.contains("NaN"));
}

#[test]
fn observer_flags_equal_the_scenario_keys() {
    // --observer and --omega-o are the scenario's controller.observer / controller.omega_o.
    let base = ["simulate", "--measurement", "sampled", "--dt", "0.01", "--duration", "5", "--json"];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        let o = strato(&a);
        assert!(o.status.success(), "{extra:?}: {}", String::from_utf8_lossy(&o.stderr));
        o.stdout
    };
    let eso_file = tmp("eso.toml", "[controller]\nobserver = \"eso\"\n");
    assert_eq!(run(&["--observer", "eso"]), run(&[eso_file.to_str().unwrap()]));
    assert_ne!(run(&["--observer", "eso"]), run(&[]), "the default observer is the discrete one");
    assert_eq!(run(&["--observer", "discrete"]), run(&[]));
    let w_file = tmp("omega.toml", "[controller]\nomega_o = 5.0\n");
    assert_eq!(run(&["--omega-o", "5"]), run(&["--omega-o", "5,5,5,5,5,5"]));
    assert_eq!(run(&["--omega-o", "5"]), run(&[w_file.to_str().unwrap()]));
    assert_ne!(run(&["--omega-o", "5"]), run(&[]));
    assert_ne!(run(&["--omega-o", "5,5,5,20,20,20"]), run(&["--omega-o", "5"]), "per channel");
}

#[test]
fn bad_observer_flags_exit_2_naming_them() {
    let (err, _) = refused(&["simulate", "--measurement", "sampled", "--omega-o", "0", "--json"]);
    assert!(err.contains("controller.omega_o[1] = 0") && err.contains("omega_o > 0"), "{err}");
    for bad in ["1,2", "fast"] {
        let (err, _) = refused(&["simulate", "--omega-o", bad, "--json"]);
        assert!(err.contains("six comma-separated"), "{bad}");
    }
    let (err, _) = refused(&["simulate", "--observer", "kalman", "--json"]);
    assert!(err.contains("discrete"));
}

#[test]
fn continuous_measurement_says_the_observer_flags_do_not_apply() {
    // Continuous measurement has no samples: it integrates the paper's ESO whatever is asked.
    let a = strato(&["simulate", "--duration", "1", "--observer", "discrete", "--json"]);
    let b = strato(&["simulate", "--duration", "1", "--observer", "eso", "--json"]);
    assert!(a.status.success() && b.status.success());
    assert_eq!(a.stdout, b.stdout);
    assert!(String::from_utf8_lossy(&a.stderr).contains("apply to --measurement sampled"));
}

#[test]
fn paper_writes_csvs_figures_and_report() {
    // 8 s reach the divergence of BNFTSMC at 5 Hz (t = 6.4 s), so the refused runs show too.
    let dir = std::env::temp_dir().join(format!("strato-paper-test-{}", std::process::id()));
    let out = strato(&["paper", "--duration", "8", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("paper BNFTSMC") && text.contains("continuous measurement (the paper's analysis)"));
    assert!(text.contains("As deployed"));
    // Both laws x both observers x 1 kHz, 100 Hz, 10 Hz, each a row of eight numbers.
    for law in ["BNFTSMC", "BSMC"] {
        for obs in ["discrete", "paper ESO"] {
            for rate in ["1 kHz", "100 Hz", "10 Hz"] {
                let row = text
                    .lines()
                    .find(|l| l.starts_with(law) && l.contains(obs) && l.contains(&format!(" {rate} ")))
                    .unwrap_or_else(|| panic!("no row {law} {obs} {rate}"));
                let numbers = row
                    .split_once("Hz")
                    .unwrap()
                    .1
                    .split_whitespace()
                    .filter(|w| w.parse::<f64>().is_ok_and(f64::is_finite))
                    .count();
                assert_eq!(numbers, 8, "{row}");
            }
        }
    }
    assert!(
        text.contains("Refused by the divergence guard")
            && text.contains("BNFTSMC with the discrete observer at 5 Hz (diverged at t = 6.400 s"),
        "{text}"
    );
    let files: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert_eq!(files.iter().filter(|f| f.ends_with(".csv")).count(), 6, "{files:?}");
    for f in ["bnftsmc_continuous.csv", "bsmc_sampled_eso_100hz.csv", "bnftsmc_sampled_discrete_100hz.csv"] {
        assert!(files.contains(&f.to_string()), "no {f}");
    }
    assert_eq!(files.iter().filter(|f| f.starts_with("fig") && f.ends_with(".svg")).count(), 17);
    // The station-keeping section: both laws in the shipped file and in its steady variant.
    assert!(files.contains(&"fig20_station_keeping.svg".to_string()), "{files:?}");
    assert!(text.contains("Station keeping (scenarios/station_keeping.toml"), "{text}");
    // The real-sensors section: three classes x two laws x three gains, each with two numbers.
    assert!(files.contains(&"fig19_noise.svg".to_string()), "{files:?}");
    let sensors = text.lines().filter(|l| ["RTK (", "SBAS (", "GPS ("].iter().any(|p| l.starts_with(p))).count();
    assert_eq!(sensors, 18, "{text}");
    let fig = std::fs::read_to_string(dir.join("fig18_sample_rate.svg")).unwrap();
    assert!(fig.contains("diverged") && fig.contains("sample rate [Hz]") && !fig.contains("NaN"));
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(report.contains("fig13_torques.svg") && report.contains("fig18_sample_rate.svg") && report.contains("IAE"));
    assert!(report.contains("<li>BNFTSMC with the discrete observer: final |zeta_e|"), "the figure's statement");
    let csv = std::fs::read_to_string(dir.join("bnftsmc_continuous.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for c in ["t", "x", "u_Fx", "uraw_Mz", "est_dx", "esterr_dpsi", "D_x", "Dhat_psi", "s_x"] {
        assert!(header.split(',').any(|h| h == c), "no column {c}");
    }
    // By default a row every 0.2 s (times on the grid), then the final row at the end time.
    let sampled = std::fs::read_to_string(dir.join("bsmc_sampled_discrete_100hz.csv")).unwrap();
    let times: Vec<&str> = sampled.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert_eq!(times.len(), 40 + 1);
    assert_eq!((times[1], times[39], times[40]), ("0.2", "7.8", "8"));
    let size: u64 = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().metadata().unwrap().len()).sum();
    assert!(size < 2_000_000, "8 s of output: {size} bytes");
}

#[test]
fn paper_full_traces_write_every_step() {
    let dir = std::env::temp_dir().join(format!("strato-paper-full-test-{}", std::process::id()));
    let out = strato(&[
        "paper",
        "--duration",
        "1",
        "--observer",
        "discrete",
        "--full-traces",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let lines = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap().lines().count();
    assert_eq!(lines("bsmc_sampled_discrete_100hz.csv"), 1 + 100 + 1);
    assert_eq!(lines("bnftsmc_continuous.csv"), 1 + 1000 + 1);
    let (err, _) = refused(&["paper", "--csv-interval", "-1", "--out", dir.to_str().unwrap()]);
    assert!(err.contains("invalid --csv-interval = -1: allowed >= 0 s"), "{err}");
}

#[test]
fn negative_numbers_reach_the_validator() {
    // `--dt -0.01` is a value, not an unknown flag: the scenario's range check answers.
    let (err, _) = refused(&["simulate", "--dt", "-0.01"]);
    assert!(err.contains("dt = -0.01") && err.contains("allowed"), "{err}");
    let (err, _) = refused(&["simulate", "--duration", "-5"]);
    assert!(err.contains("duration = -5") && err.contains("allowed"), "{err}");
}

#[test]
fn json_ends_with_the_final_error_norms() {
    let out = strato(&["simulate", "--measurement", "sampled", "--dt", "0.01", "--duration", "5", "--json"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let e: Vec<f64> = v["final_error"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let norm = |a: &[f64]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    assert_eq!(v["final_position_error"].as_f64().unwrap(), norm(&e[..3]));
    assert_eq!(v["final_attitude_error"].as_f64().unwrap(), norm(&e[3..]));
    assert!(text.trim_end().ends_with('}') && text.find("\"final_attitude_error\"") > text.find("\"tv_u\""), "{text}");
}

#[test]
fn simulate_csv_chains_into_score() {
    // `simulate --csv` then `score` of that file: the JSON of `simulate --json`, byte for byte
    // (up to the "observer" report that simulate adds last, which is the controller's, not a metric).
    for mode in ["continuous", "sampled"] {
        let csv = std::env::temp_dir().join(format!("strato-chain-{}-{mode}.csv", std::process::id()));
        let args = ["simulate", "--measurement", mode, "--dt", "0.01", "--duration", "20"];
        let run = strato(&[&args[..], &["--json", "--csv", csv.to_str().unwrap()]].concat());
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        let scored = strato(&["score", csv.to_str().unwrap()]);
        assert!(scored.status.success(), "{}", String::from_utf8_lossy(&scored.stderr));
        let (scored, ran) = (String::from_utf8(scored.stdout).unwrap(), String::from_utf8(run.stdout).unwrap());
        let metrics = scored.trim_end().strip_suffix('}').unwrap();
        assert!(ran.starts_with(metrics), "{mode}:\n{scored}\n{ran}");
        let mut v: serde_json::Value = serde_json::from_str(&ran).unwrap();
        v.as_object_mut().unwrap().remove("observer");
        assert_eq!(serde_json::from_str::<serde_json::Value>(&scored).unwrap(), v, "{mode}");
        std::fs::remove_file(&csv).ok();
    }
    let help = String::from_utf8(strato(&["score", "--help"]).stdout).unwrap();
    assert!(help.contains("final row") && help.contains("u.Fx ... u.Mz") && help.contains("simulate --csv"), "{help}");
}

#[test]
fn paper_observer_flag_keeps_one_observer() {
    let dir = std::env::temp_dir().join(format!("strato-paper-obs-test-{}", std::process::id()));
    let out = strato(&[
        "paper",
        "--duration",
        "1",
        "--observer",
        "discrete",
        "--omega-o",
        "10",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("omega_o = 10 rad/s") && !text.contains("paper ESO "), "{text}");
}
