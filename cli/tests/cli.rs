//! The `strato` binary end to end: the default scenario file round-trips through `simulate`,
//! bad files are refused with exit code 2 and a message naming the key, and `--json` has the
//! documented keys.
use std::process::Command;

fn strato(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_strato")).args(args).output().expect("runs")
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
    for k in ["iae_pos", "iae_att", "itae_pos", "itae_att", "ise_force", "ise_torque", "final_error", "settle_1m", "settle_0p1m", "peak_u", "tv_u"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["peak_u"].as_array().unwrap().len(), 6);
}

#[test]
fn bad_scenarios_exit_2_naming_the_key() {
    let cases = [
        ("range.toml", "[controller]\nk2 = 2.5\n", "controller.k2"),
        ("unknown.toml", "[controller]\nk9 = 1.0\n", "k9"),
        ("type.toml", "duration = \"long\"\n", "duration"),
        ("model.toml", "[model]\nm = -1.0\n", "model.m"),
    ];
    for (name, text, key) in cases {
        let file = tmp(name, text);
        let out = strato(&["simulate", file.to_str().unwrap(), "--json"]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(key), "{name}: {err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn sampled_mode_warns_about_the_sample_time() {
    // h l dt = 0.5 > 0.1 at 1 ms: the user is told which sample time the gains need.
    let out = strato(&["simulate", "--measurement", "sampled", "--duration", "0.1", "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.contains("warning") && err.contains("2.000e-4"), "{err}");
    let out = strato(&["simulate", "--measurement", "sampled", "--dt", "0.0001", "--duration", "0.1", "--json"]);
    assert!(out.stderr.is_empty());
}

#[test]
fn paper_writes_csvs_figures_and_report() {
    let dir = std::env::temp_dir().join(format!("strato-paper-test-{}", std::process::id()));
    let out = strato(&["paper", "--duration", "2", "--out", dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("paper BNFTSMC") && text.contains("sampled mode"));
    let files: Vec<String> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    assert_eq!(files.iter().filter(|f| f.ends_with(".csv")).count(), 4);
    assert_eq!(files.iter().filter(|f| f.starts_with("fig") && f.ends_with(".svg")).count(), 14);
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(report.contains("fig13_torques.svg") && report.contains("IAE"));
    let csv = std::fs::read_to_string(dir.join("bnftsmc_continuous.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for c in ["t", "x", "u_Fx", "uraw_Mz", "est_dx", "esterr_dpsi", "D_x", "Dhat_psi", "s_x"] {
        assert!(header.split(',').any(|h| h == c), "no column {c}");
    }
}
