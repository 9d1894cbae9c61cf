//! `cargo run --release -p strato-fmu --bin package-fmus`: builds the two FMU libraries (the
//! model crates `strato-controller-fmu` and `strato-airship-fmu` as cdylibs with their `export`
//! feature) for every platform whose
//! toolchain is present, and writes `target/fmu/StratoController.fmu`,
//! `target/fmu/StratoAirship.fmu` and the closed loop `target/fmu/StratoLoop.ssp`. A platform
//! that cannot be built here is skipped with the reason.
//!
//! Options: `--no-build` packages libraries already built; `--out DIR` writes elsewhere;
//! `--variable-tables` prints the README's Markdown variable tables instead.
use std::path::{Path, PathBuf};
use std::process::{exit, Command};
use strato_airship::AirshipModel;
use strato_controller::ControllerModel;
use strato_fmu::documentation::markdown_table;
use strato_fmu::package::{write_fmu, Platform, PLATFORMS, WIN64};
use strato_fmu::ssp::write_ssp;

/// The model crates, each built as its FMU's library with its `export` feature, and the file
/// name cargo gives that library.
const CRATES: [(&str, &str); 2] =
    [("strato-controller-fmu", "strato_controller"), ("strato-airship-fmu", "strato_airship")];

fn fail(why: &str) -> ! {
    eprintln!("package-fmus: {why}");
    exit(1)
}

/// clang's own headers for bindgen when it parses the FMI headers for the Windows target
/// (`mm_malloc.h` is not found otherwise).
fn clang_include() -> Option<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir("/usr/lib")
        .ok()?
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("llvm-"))
        .flat_map(|e| std::fs::read_dir(e.path().join("lib/clang")).into_iter().flatten().flatten())
        .map(|e| e.path().join("include"))
        .filter(|p| p.join("stddef.h").is_file())
        .collect();
    found.sort();
    found.pop()
}

fn build(root: &Path, platform: Platform) {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "--release"]).current_dir(root);
    for (krate, _) in CRATES {
        cmd.args(["-p", krate, "--features", &format!("{krate}/export")]);
    }
    if !platform.is_host() {
        cmd.args(["--target", platform.triple]);
    }
    if platform == WIN64 {
        let var = "BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu";
        if std::env::var_os(var).is_none() {
            if let Some(inc) = clang_include() {
                cmd.env(var, format!("-isystem {}", inc.display()));
            }
        }
    }
    match cmd.status() {
        Ok(s) if s.success() => {}
        Ok(s) => fail(&format!("building the {} libraries failed ({s})", platform.name)),
        Err(e) => fail(&format!("cannot run cargo: {e}")),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--variable-tables") {
        println!(
            "### StratoController\n\n{}\n### StratoAirship\n\n{}",
            markdown_table::<ControllerModel>(),
            markdown_table::<AirshipModel>()
        );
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
    let no_build = args.iter().any(|a| a == "--no-build");
    let mut built = Vec::new();
    for platform in PLATFORMS {
        if let Some(why) = platform.missing_toolchain() {
            println!("package-fmus: {} skipped: {why}", platform.name);
            continue;
        }
        if !no_build {
            build(&root, platform);
        }
        built.push(platform);
    }
    if built.is_empty() {
        fail("no platform can be built here");
    }
    let libraries =
        |lib: &str| -> Vec<(Platform, PathBuf)> { built.iter().map(|p| (*p, p.cargo_output(&target, lib))).collect() };
    type Write = fn(&[(Platform, PathBuf)], &Path) -> std::io::Result<()>;
    let jobs: [(&str, Write, &str); 2] = [
        ("StratoController", write_fmu::<ControllerModel>, CRATES[0].1),
        ("StratoAirship", write_fmu::<AirshipModel>, CRATES[1].1),
    ];
    let mut fmus = Vec::new();
    for (id, write, lib) in jobs {
        let fmu = out.join(format!("{id}.fmu"));
        if let Err(e) = write(&libraries(lib), &fmu) {
            fail(&format!("{id}: {e}"));
        }
        let names: Vec<&str> = built.iter().map(|p| p.name).collect();
        println!("wrote {} ({})", fmu.display(), names.join(", "));
        fmus.push(fmu);
    }
    let ssp = out.join("StratoLoop.ssp");
    if let Err(e) = write_ssp(&fmus[0], &fmus[1], &ssp) {
        fail(&format!("StratoLoop.ssp: {e}"));
    }
    println!("wrote {}", ssp.display());
}
