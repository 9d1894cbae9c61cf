//! `strato campaign` end to end: seeds reproduce exactly, the thread count changes nothing, an
//! interrupted campaign resumes without redoing cases, impossible cases are reported with a
//! reason without stopping the campaign, and a case replays alone with `simulate --case`.
use std::path::{Path, PathBuf};
use std::process::Command;

fn strato(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_strato")).args(args).output().expect("runs")
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("strato-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const CONFIG: &str = r#"
runs = 4
seed = 7
laws = ["bnftsmc", "bsmc"]
[scenario]
duration = 8.0
[vary]
"mismatch.m" = { dist = "uniform", low = -0.2, high = 0.2 }
"offset.x" = { dist = "normal", mean = 0.0, std = 10.0 }
"noise.z" = { dist = "uniform", low = 0.0, high = 0.001 }
"disturbance.scale" = { dist = "uniform", low = 0.0, high = 2.0 }
"#;

fn campaign(config: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["campaign", config.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = strato(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(out.join("cases.csv")).unwrap()
}

fn config(d: &Path, text: &str) -> PathBuf {
    let p = d.join("campaign.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn seeds_reproduce_and_threads_do_not_matter() {
    let d = dir("seeds");
    let c = config(&d, CONFIG);
    let one = campaign(&c, &d.join("a"), &["--jobs", "1"]);
    let two = campaign(&c, &d.join("b"), &["--jobs", "2"]);
    assert_eq!(one, two, "thread count changed the results");
    let other = campaign(&c, &d.join("c"), &["--seed", "8"]);
    assert_ne!(one, other, "another seed must draw other cases");
    assert_eq!(one.lines().count(), 5);
}

#[test]
fn an_interrupted_campaign_resumes_without_redoing_cases() {
    let d = dir("resume");
    let c = config(&d, CONFIG);
    let fresh = campaign(&c, &d.join("fresh"), &[]);
    let out = d.join("resumed");
    let half = campaign(&c, &out, &["--runs", "2"]);
    // Simulate an interruption mid-write: a torn last line is dropped and that case redone.
    let torn = half.clone() + "3,123,bns";
    std::fs::write(out.join("cases.csv"), torn).unwrap();
    let before = std::fs::metadata(out.join("cases.csv")).unwrap().modified().unwrap();
    let resumed = campaign(&c, &out, &[]);
    assert_eq!(resumed, fresh);
    assert!(std::fs::metadata(out.join("cases.csv")).unwrap().modified().unwrap() >= before);
    // The kept rows are the earlier ones, byte for byte.
    assert!(resumed.starts_with(&half));
}

#[test]
fn impossible_cases_fail_with_a_reason_and_the_campaign_finishes() {
    // +500 % mass: the weight excess 5 m g = 73 kN exceeds the 50 kN force limit, so no law can
    // hold altitude; with a 20 m divergence bound the case also stops early as diverged.
    let d = dir("impossible");
    let text = r#"
runs = 3
[scenario]
duration = 30.0
[criteria]
divergence = 20.0
[vary]
"mismatch.m" = { dist = "uniform", low = 5.0, high = 5.0 }
"#;
    let csv = campaign(&config(&d, text), &d.join("out"), &[]);
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 3);
    for r in rows {
        assert!(r.contains(",error,diverged: |zeta_e|"), "{r}");
    }
    let summary = std::fs::read_to_string(d.join("out/summary.txt")).unwrap();
    assert!(summary.contains("3 stopped with an error") && summary.contains("pass rate 0.0 %"));
    assert!(d.join("out/report.html").exists());
}

#[test]
fn a_case_replays_alone_with_its_seed() {
    let d = dir("replay");
    let c = config(&d, CONFIG);
    let csv = campaign(&c, &d.join("out"), &[]);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(3).unwrap().split(',').collect();
    let col = |n: &str| row[header.iter().position(|h| *h == n).unwrap()];
    let o = strato(&["simulate", c.to_str().unwrap(), "--case", col("seed"), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["iae_pos"].as_f64().unwrap(), col("iae_pos").parse::<f64>().unwrap());
    assert_eq!(v["ise_torque"].as_f64().unwrap(), col("ise_torque").parse::<f64>().unwrap());
}

#[test]
fn resuming_with_another_configuration_is_refused() {
    // Rows of one campaign must never be mixed into another's results.
    let d = dir("other-config");
    let c = config(&d, CONFIG);
    campaign(&c, &d.join("out"), &["--runs", "2"]);
    let o = strato(&["campaign", c.to_str().unwrap(), "--out", d.join("out").to_str().unwrap(), "--seed", "99"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("another campaign configuration"));
}
