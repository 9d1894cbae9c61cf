//! `cargo run --release -p strato-fmu --bin package-fmus`: builds the two export crates (release
//! static libraries), links each into `<modelIdentifier>.so` and writes `target/fmu/StratoController.fmu` and `target/fmu/StratoAirship.fmu`.
//!
//! Options: `--no-build` packages libraries already built; `--out DIR` writes elsewhere;
//! `--variable-tables` prints the README's Markdown variable tables instead.
use std::path::{Path, PathBuf};
use std::process::{exit, Command};
use strato_fmu::airship::AirshipModel;
use strato_fmu::controller::ControllerModel;
use strato_fmu::documentation::markdown_table;
use strato_fmu::package::{link_shared_library, write_fmu};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--variable-tables") {
        println!("### StratoController\n\n{}\n### StratoAirship\n\n{}", markdown_table::<ControllerModel>(), markdown_table::<AirshipModel>());
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").canonicalize().expect("the workspace exists");
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    let out = args
        .iter()
        .position(|a| a == "--out")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from)
        .unwrap_or_else(|| target.join("fmu"));
    if !args.iter().any(|a| a == "--no-build") {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .args(["build", "--release", "-p", "strato-fmu", "--examples"])
            .current_dir(&root)
            .status();
        match status {
            Ok(s) if s.success() => {}
            Ok(s) => {
                eprintln!("package-fmus: building the FMU libraries failed ({s})");
                exit(1);
            }
            Err(e) => {
                eprintln!("package-fmus: cannot run cargo: {e}");
                exit(1);
            }
        }
    }
    let staticlib = |name: &str| target.join("release").join("examples").join(format!("lib{name}.a"));
    let script = root.join("fmu").join("fmi2-exports.map");
    type Write = fn(&Path, &Path) -> std::io::Result<()>;
    let jobs: [(&str, Write, PathBuf); 2] = [
        ("StratoController", write_fmu::<ControllerModel>, staticlib("strato_controller")),
        ("StratoAirship", write_fmu::<AirshipModel>, staticlib("strato_airship")),
    ];
    for (id, write, lib) in jobs {
        let so = out.join("lib").join(format!("{id}.so"));
        let fmu = out.join(format!("{id}.fmu"));
        if let Err(e) = link_shared_library(&lib, &script, &so).and_then(|_| write(&so, &fmu)) {
            eprintln!("package-fmus: {id}: {e}");
            exit(1);
        }
        println!("wrote {}", fmu.display());
    }
}
