//! The missions shipped in scenarios/ and campaigns/ run as written, and station keeping meets
//! its goal: into a steady 5 m/s wind at 20 km (no turbulence, no sensor noise) both laws hold
//! the point to within 0.5 m RMS over the second half of a 300 s run (docs/scenario.md,
//! "Reference: hold").
use std::path::PathBuf;
use std::process::Command;

fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

/// `strato simulate ARGS --json`: the parsed report, or a panic with the error.
fn simulate(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_strato")).arg("simulate").args(args).arg("--json").output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn rms_pos(v: &serde_json::Value) -> f64 {
    v["rms_pos"].as_f64().unwrap()
}

#[test]
fn station_keeping_into_a_steady_wind_holds_the_point() {
    // The hold's reference is constant and the mean wind is a constant force the observer's D_hat
    // takes up (drag of the 5 m/s airspeed), so after the turn-in transient only the observer's
    // residual remains; measured 1.0e-5 m (BNFTSMC) and 3.0e-4 m (BSMC), goal 0.5 m.
    let text = std::fs::read_to_string(repo("scenarios/station_keeping.toml")).unwrap();
    let calm: String = text
        .lines()
        .filter(|l| {
            !l.starts_with("turbulence_probability")
                && !l.starts_with("position = \"")
                && !l.starts_with("attitude = \"")
        })
        .map(|l| if l.starts_with("mean = ") { "mean = [0.0, 5.0, 0.0]" } else { l })
        .filter(|l| !l.starts_with("measurement_noise"))
        .collect::<Vec<_>>()
        .join("\n");
    assert!(calm.contains("kind = \"hold\"") && !calm.contains("sbas"), "the steady variant of the shipped file");
    let dir = std::env::temp_dir().join(format!("strato-missions-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("steady.toml");
    std::fs::write(&file, calm).unwrap();
    for law in ["bnftsmc", "bsmc"] {
        let r = rms_pos(&simulate(&[file.to_str().unwrap(), "--law", law]));
        assert!(r <= 0.5, "{law}: RMS {r} m");
    }
}

#[test]
fn every_shipped_scenario_runs_with_both_laws() {
    // Each file is a scenario `strato simulate` runs as is; none loses the airship (the laws'
    // figures are in README.md; here only that the run ends with a bounded error).
    for f in ["scenarios/station_keeping.toml", "scenarios/transit.toml", "scenarios/paper_in_wind.toml"] {
        for law in ["bnftsmc", "bsmc"] {
            let r = rms_pos(&simulate(&[repo(f).to_str().unwrap(), "--law", law]));
            assert!(r < 2.0, "{f} {law}: RMS {r} m");
        }
    }
}

#[test]
fn the_stratosphere_campaign_runs() {
    // The shipped campaign parses and its cases run (two, to keep the test short).
    let out_dir = std::env::temp_dir().join(format!("strato-stratosphere-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out_dir);
    let out = Command::new(env!("CARGO_BIN_EXE_strato"))
        .args(["campaign", repo("campaigns/stratosphere.toml").to_str().unwrap(), "--runs", "2", "--out"])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let cases = std::fs::read_to_string(out_dir.join("cases.csv")).unwrap();
    assert_eq!(cases.lines().count(), 3, "a header and two cases");
    assert!(cases.lines().next().unwrap().contains("wind.speed"));
}
