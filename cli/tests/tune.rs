//! `strato tune` end to end on small campaigns: the optimizer converges on a known optimum
//! through the ask/tell plumbing; the same file, seed and budget give the same bytes at any
//! --jobs, after a kill and resume, and through --ask/--evaluate/--tell (what the Dask runner
//! does); a candidate core refuses is penalized and logged; bad [objective] keys and --params
//! names are refused with the name.
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn strato(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_strato")).args(args).output().expect("runs")
}

fn strato_stdin(args: &[&str], input: &str) -> std::process::Output {
    use std::io::Write;
    let mut c = Command::new(env!("CARGO_BIN_EXE_strato"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    c.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    c.wait_with_output().unwrap()
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("strato-tune-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Two noisy sampled cases of a few seconds: enough to move the objective, cheap to run.
fn campaign(duration: f64) -> String {
    format!(
        r#"
runs = 2
seed = 5
laws = ["bsmc"]
setups = [{{ measurement = "sampled", dt = 0.01, observer = "discrete" }}]
[criteria]
after = 1.0
[scenario]
duration = {duration}
plant_max_step = 0.01
[scenario.sensors]
position_std = 0.05
[vary]
"mismatch.m" = {{ dist = "uniform", low = -0.1, high = 0.1 }}
"disturbance.scale" = {{ dist = "uniform", low = 0.0, high = 2.0 }}
"#
    )
}

fn write(d: &Path, text: &str) -> String {
    let p = d.join("campaign.toml");
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn ok(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn outputs(out: &Path) -> (String, String) {
    (
        std::fs::read_to_string(out.join("tuned.toml")).unwrap(),
        std::fs::read_to_string(out.join("history.csv")).unwrap(),
    )
}

fn tune(file: &str, out: &Path, extra: &[&str]) -> String {
    let mut a = vec!["tune", file, "--law", "bsmc", "--out", out.to_str().unwrap(), "--quiet"];
    a.extend_from_slice(extra);
    ok(&strato(&a))
}

#[test]
fn the_same_tune_gives_the_same_bytes_at_any_jobs_after_a_kill_and_through_ask_tell() {
    let d = dir("determinism");
    let file = write(&d, &campaign(20.0));
    let base = ["--budget", "30", "--seed", "3"];
    let one = d.join("one");
    let text = tune(&file, &one, &[&base[..], &["--jobs", "1"]].concat());
    assert!(text.contains("held-out: 2 cases"), "{text}");
    let two = d.join("two");
    tune(&file, &two, &[&base[..], &["--jobs", "2"]].concat());
    assert_eq!(outputs(&one), outputs(&two), "--jobs changed the tune");
    assert_eq!(outputs(&one).1.lines().count(), 31);

    // Killed mid-run (and a torn last line, as a kill during a write leaves), then resumed.
    let killed = d.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_strato"))
        .args(["tune", &file, "--law", "bsmc", "--out", killed.to_str().unwrap(), "--quiet", "--jobs", "1"])
        .args(base)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let state = killed.join("state.jsonl");
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&state).map_or(0, |s| s.lines().count()) < 6 && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = std::fs::read_to_string(&state).unwrap().lines().count();
    assert!(before < 31, "the tune finished before the kill ({before} lines)");
    std::fs::OpenOptions::new()
        .append(true)
        .open(&state)
        .and_then(|mut f| {
            use std::io::Write;
            write!(f, "{{\"index\": 29, \"generation\"")
        })
        .unwrap();
    tune(&file, &killed, &[&base[..], &["--jobs", "2"]].concat());
    assert_eq!(outputs(&one), outputs(&killed), "the resumed tune differs");

    // --ask / --evaluate / --tell, one candidate per task as the Dask runner does.
    let asked = d.join("asked");
    let a = asked.to_str().unwrap();
    let opts = ["--law", "bsmc", "--budget", "30", "--seed", "3"];
    loop {
        let asks = ok(&strato(&[&["tune", &file, "--out", a, "--ask"][..], &opts].concat()));
        if asks.is_empty() {
            break;
        }
        for line in asks.lines().rev() {
            let r = ok(&strato_stdin(&[&["tune", &file, "--evaluate"][..], &opts].concat(), &format!("{line}\n")));
            ok(&strato_stdin(&[&["tune", &file, "--out", a, "--tell", "-"][..], &opts].concat(), &r));
            // A retried task's duplicate is ignored.
            ok(&strato_stdin(&[&["tune", &file, "--out", a, "--tell", "-"][..], &opts].concat(), &r));
        }
    }
    tune(&file, &asked, &base);
    assert_eq!(outputs(&one), outputs(&asked), "ask/tell differs from the local tune");

    // The tuned file runs as is.
    let sim = ok(&strato(&["simulate", one.join("tuned.toml").to_str().unwrap(), "--json"]));
    assert!(sim.contains("rms_pos"), "{sim}");
}

fn value_of(toml: &str, key: &str) -> f64 {
    let line = toml.lines().find(|l| l.starts_with(&format!("{key} = "))).unwrap_or_else(|| panic!("no {key}"));
    let v = line.split('=').nth(1).unwrap().split('#').next().unwrap().trim();
    let first = v.trim_start_matches('[').split(',').next().unwrap().trim_end_matches(']').trim();
    first.parse().unwrap()
}

#[test]
fn the_optimizer_converges_on_a_known_optimum_through_ask_and_tell() {
    // A synthetic objective told for each asked candidate: its minimum is at k2 = 1.15 and
    // r1 (position) = 3; the tune must end within 1e-3 relative of both.
    let d = dir("optimum");
    let file = write(&d, &campaign(2.0));
    let out = d.join("out");
    let o = out.to_str().unwrap();
    let opts = ["--law", "bnftsmc", "--params", "k2,r1.position", "--budget", "240", "--seed", "9"];
    let (k2_0, r1_0) = (1.0885, 8.7);
    loop {
        let asks = ok(&strato(&[&["tune", &file, "--out", o, "--ask"][..], &opts].concat()));
        if asks.is_empty() {
            break;
        }
        let mut told = String::new();
        for line in asks.lines() {
            let a: serde_json::Value = serde_json::from_str(line).unwrap();
            let z: Vec<f64> = a["z"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
            let (k2, r1) = (k2_0 + 0.25 * z[0], r1_0 * z[1].exp());
            let value = (k2 - 1.15).powi(2) * 100.0 + (r1 / 3.0).ln().powi(2);
            told += &serde_json::json!({
                "index": a["index"], "generation": a["generation"], "run": a["run"], "z": a["z"],
                "value": value, "objective": value, "passed": 2, "stopped": 0, "cases": 2,
                "rms_pos": null, "rms_att": null, "status": "ok"
            })
            .to_string();
            told.push('\n');
        }
        ok(&strato_stdin(&[&["tune", &file, "--out", o, "--tell", "-"][..], &opts].concat(), &told));
    }
    // A told result that was never asked is refused.
    let bad = r#"{"index":999,"generation":0,"run":0,"z":[0.0,0.0],"value":1.0,"objective":1.0,"passed":0,"stopped":0,"cases":2,"rms_pos":null,"rms_att":null,"status":"ok"}"#;
    let o2 = strato_stdin(&[&["tune", &file, "--out", o, "--tell", "-"][..], &opts].concat(), bad);
    assert!(!o2.status.success());
    ok(&strato(&[&["tune", &file, "--out", o, "--quiet"][..], &opts].concat()));
    let tuned = std::fs::read_to_string(out.join("tuned.toml")).unwrap();
    let (k2, r1) = (value_of(&tuned, "k2"), value_of(&tuned, "r1"));
    assert!((k2 - 1.15).abs() < 1.15e-3, "k2 = {k2}");
    assert!((r1 - 3.0).abs() < 3e-3, "r1 = {r1}");
    assert!(tuned.starts_with("# Tuned by `strato tune campaign.toml --law bnftsmc --budget 240 --seed 9`"), "{tuned}");
}

#[test]
fn a_candidate_core_refuses_is_penalized_and_logged() {
    // k2 alone with k1 = 1.2 fixed: every k2 above 1.2 breaks core's k1 >= k2.
    let d = dir("refused");
    let file = write(&d, &campaign(2.0));
    let out = d.join("out");
    let text = ok(&strato(&[
        "tune",
        &file,
        "--law",
        "bnftsmc",
        "--params",
        "k2",
        "--budget",
        "16",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]));
    assert!(text.contains("refused by core (first: evaluation"), "{text}");
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let refused: Vec<&str> = history.lines().filter(|l| l.contains("refused: invalid controller.k1")).collect();
    assert!(!refused.is_empty(), "{history}");
    assert!(refused.iter().all(|l| l.contains(",1000,")), "penalty missing: {refused:?}");
    assert!(history.lines().any(|l| l.ends_with(",ok")), "{history}");
}

#[test]
fn bad_objective_keys_and_params_names_are_refused_with_the_name() {
    let d = dir("bad");
    for (text, key) in [
        (campaign(2.0) + "[objective]\nrms_pos = 1.0\n", "rms_pos"),
        (campaign(2.0) + "[objective]\ntv_force = -2.0\n", "objective.tv_force"),
    ] {
        let f = write(&d, &text);
        let o = strato(&["tune", &f, "--law", "bsmc", "--out", d.join("x").to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains(key), "{}", String::from_utf8_lossy(&o.stderr));
        // `strato campaign` checks the table too (and otherwise ignores it).
        let o = strato(&["campaign", &f, "--out", d.join("c").to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains(key), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let f = write(&d, &(campaign(2.0) + "[objective]\nrms_attitude = 10.0\n"));
    ok(&strato(&["campaign", &f, "--out", d.join("c").to_str().unwrap()]));
    let good = write(&d, &campaign(2.0));
    for (list, key) in [("c1,omega", "`omega`"), ("switching", "`switching`"), ("eta.yaw", "`eta.yaw`")] {
        let o = strato(&["tune", &good, "--law", "bsmc", "--params", list, "--out", d.join("y").to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains(key), "{}", String::from_utf8_lossy(&o.stderr));
    }
}
