//! `strato simulate` runs every reference kind of a scenario file (docs/scenario.md,
//! "Reference"): a hold, a route and a table read beside the file; a bad table is refused with
//! its file and line and exit code 2.
use std::process::Command;

fn strato(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_strato")).args(args).output().expect("runs")
}

fn json_number(out: &str, key: &str) -> f64 {
    let v: serde_json::Value = serde_json::from_str(out).expect("json");
    v[key].as_f64().unwrap_or_else(|| panic!("no {key} in {out}"))
}

const SAMPLED: &str = "duration = 120.0\nmeasurement = \"sampled\"\ndt = 0.01\n[disturbance]\nkind = \"none\"\n";

#[test]
fn a_table_of_the_helix_is_followed_like_the_helix() {
    // The paper's helix sampled every 2 s into a CSV: the interpolating spline of those rows is
    // the helix to within its interpolation error, so the run's tracking error is as small as
    // the helix's own. A table the run outlives is refused.
    let dir = std::env::temp_dir().join(format!("strato-reference-test-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("data")).unwrap();
    let mut csv = String::from("t,x,y,z,phi,theta,psi\n");
    for i in 0..=70 {
        let t = 2.0 * i as f64 - 10.0;
        let (s, c) = (0.01 * t).sin_cos();
        csv.push_str(&format!("{t},{},{},{},0,0,{}\n", 500.0 * s, 500.0 * c, -t - 20000.0, -0.01 * t));
    }
    std::fs::write(dir.join("data/helix.csv"), csv).unwrap();
    let table = dir.join("table.toml");
    std::fs::write(&table, format!("{SAMPLED}[reference]\nkind = \"table\"\nfile = \"data/helix.csv\"\n")).unwrap();
    let helix = dir.join("helix.toml");
    std::fs::write(&helix, SAMPLED).unwrap();
    let run = |p: &std::path::Path| {
        let out = strato(&["simulate", p.to_str().unwrap(), "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let (a, b) = (json_number(&run(&table), "rms_pos"), json_number(&run(&helix), "rms_pos"));
    println!("rms_pos: table {a:.3e} m, helix {b:.3e} m");
    assert!((a - b).abs() < 1e-3, "table {a} vs helix {b}");
    let long = dir.join("long.toml");
    std::fs::write(
        &long,
        format!("{}[reference]\nkind = \"table\"\nfile = \"data/helix.csv\"\n", SAMPLED.replace("120.0", "200.0")),
    )
    .unwrap();
    let out = strato(&["simulate", long.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("reference.t = 130") && err.contains("last t >= duration"), "{err}");
    std::fs::write(dir.join("data/bad.csv"), "0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n2,0,0,0,0,0,0\n").unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, format!("{SAMPLED}[reference]\nkind = \"table\"\nfile = \"data/bad.csv\"\n")).unwrap();
    let out = strato(&["simulate", bad.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("bad.csv: line 3: invalid t = 0.5: allowed strictly increasing"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn hold_and_route_scenarios_run() {
    // Station keeping into a 5 m/s wind and a three-leg route both run to the end and track
    // their reference (no disturbance, no noise: the error is the controller's transient).
    let dir = std::env::temp_dir().join(format!("strato-reference-kinds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let start = "[initial]\nposition = [0.0, 0.0, -20000.0]\nvelocity = [0.0, 0.0, 0.0]\n";
    let hold = dir.join("hold.toml");
    std::fs::write(
        &hold,
        format!("{SAMPLED}{start}[wind]\nmean = [0.0, 5.0, 0.0]\n[reference]\nkind = \"hold\"\npoint = [0.0, 0.0, -20000.0]\nheading = \"into_wind\"\n"),
    )
    .unwrap();
    let route = dir.join("route.toml");
    std::fs::write(
        &route,
        format!("{SAMPLED}{start}[reference]\nkind = \"route\"\nwaypoints = [[0.0, 0.0, -20000.0], [300.0, 0.0, -20000.0], [300.0, 300.0, -20000.0]]\nspeed = 5.0\nblend_time = 20.0\n"),
    )
    .unwrap();
    for p in [&hold, &route] {
        let out = strato(&["simulate", p.to_str().unwrap(), "--json"]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let rms = json_number(&String::from_utf8(out.stdout).unwrap(), "rms_pos");
        println!("{}: rms_pos {rms:.3e} m", p.display());
        assert!(rms < 0.5, "{}: {rms}", p.display());
    }
    std::fs::remove_dir_all(&dir).ok();
}
