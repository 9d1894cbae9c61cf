//! Build script of both FMU libraries (`strato-controller-fmu`, `strato-airship-fmu`): with the
//! crate's `export` feature (the FMU's library, as package-fmus builds it) hands the export list
//! to the linker of the cdylib and makes the library self-contained; without it (the crate as a
//! Rust dependency of the packager and the tests) the cdylib exports nothing and needs nothing.
//!
//! - Linux: the version script `fmi2.map` (the 34 FMI functions global, everything else local),
//!   immediate binding, no undefined symbols, and the unwinder of libgcc linked in whole
//!   (`libgcc_eh.a`), so that the library needs only libc and libm at run time and not
//!   `libgcc_s.so.1` (the panic guard unwinds, so an unwinder is needed).
//! - Windows (mingw-w64): the module-definition file `fmi2.def`; the GNU target links libgcc and
//!   the mingw runtime statically, so the DLL imports only system DLLs.
//! - Both: symbols stripped.
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    let here = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it")).join("../exports");
    let here = here.canonicalize().unwrap_or(here);
    for f in ["fmi2.map", "fmi2.def", "build.rs"] {
        println!("cargo:rerun-if-changed={}", here.join(f).display());
    }
    if std::env::var_os("CARGO_FEATURE_EXPORT").is_none() {
        return;
    }
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let env = std::env::var("CARGO_CFG_TARGET_ENV").unwrap_or_default();
    let arg = |a: String| println!("cargo:rustc-cdylib-link-arg={a}");
    match (os.as_str(), env.as_str()) {
        ("linux", "gnu") => {
            arg(format!("-Wl,--version-script={}", here.join("fmi2.map").display()));
            arg("-Wl,-z,now".into());
            arg("-Wl,--no-undefined".into());
            arg("-s".into());
            match libgcc_eh() {
                Some(dir) => {
                    println!("cargo:rustc-link-search=native={}", dir.display());
                    // Whole archive: the unwinder is resolved here, before std asks for libgcc_s.
                    println!("cargo:rustc-link-lib=static:+whole-archive,-bundle=gcc_eh");
                }
                None => println!("cargo:warning=libgcc_eh.a not found: the library will need libgcc_s.so.1"),
            }
        }
        ("windows", "gnu") => {
            arg(here.join("fmi2.def").display().to_string());
            arg("-s".into());
        }
        _ => {}
    }
}

/// The directory of the C compiler's static unwinder, for a native build (a cross build to
/// another Linux would need that target's compiler).
fn libgcc_eh() -> Option<PathBuf> {
    if std::env::var("TARGET").ok()? != std::env::var("HOST").ok()? {
        return None;
    }
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(cc).arg("-print-file-name=libgcc_eh.a").output().ok()?;
    let path = PathBuf::from(String::from_utf8(out.stdout).ok()?.trim());
    // Without the file, gcc prints the bare name back.
    path.is_absolute().then(|| path.parent().map(Path::to_path_buf)).flatten()
}
