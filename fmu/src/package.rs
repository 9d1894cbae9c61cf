//! Writes an FMU: the zip with `modelDescription.xml`, `binaries/<platform>/<id>.<ext>` for every
//! platform built, and `documentation/index.html`, all generated from the model's table except
//! the libraries. Also finds which platforms can be built here ([`Platform`]).
use crate::description::model_description_xml;
use crate::documentation::html;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use strato_fmi2::model::{Feedthrough, Model};
use zip::write::SimpleFileOptions;

/// A platform of the FMI 2.0 binaries directory and how its library is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// The FMI platform name (`binaries/<name>/`).
    pub name: &'static str,
    /// The Rust target triple.
    pub triple: &'static str,
    /// Extension of the library inside the FMU.
    pub extension: &'static str,
    /// Prefix cargo gives the cdylib's file (`lib` on Linux).
    pub cargo_prefix: &'static str,
}

/// linux64: x86-64 glibc, built natively.
pub const LINUX64: Platform =
    Platform { name: "linux64", triple: "x86_64-unknown-linux-gnu", extension: "so", cargo_prefix: "lib" };
/// win64: x86-64 Windows, cross-compiled with rustup's GNU target and mingw-w64.
pub const WIN64: Platform =
    Platform { name: "win64", triple: "x86_64-pc-windows-gnu", extension: "dll", cargo_prefix: "" };
/// Every platform the packager knows.
pub const PLATFORMS: [Platform; 2] = [LINUX64, WIN64];

/// The mingw-w64 C compiler that links the win64 DLL (and is its cargo linker).
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

impl Platform {
    /// Path of the shared library inside the FMU.
    pub fn binary_path(&self, identifier: &str) -> String {
        format!("binaries/{}/{identifier}.{}", self.name, self.extension)
    }

    /// Where `cargo build --release` leaves the library of crate `lib_name` for this platform.
    pub fn cargo_output(&self, target_dir: &Path, lib_name: &str) -> PathBuf {
        let dir =
            if self.is_host() { target_dir.join("release") } else { target_dir.join(self.triple).join("release") };
        dir.join(format!("{}{lib_name}.{}", self.cargo_prefix, self.extension))
    }

    /// The packager runs on this platform: its library is built without `--target`.
    pub fn is_host(&self) -> bool {
        self.triple == host_triple()
    }

    /// Why this platform cannot be built here, or None when it can.
    pub fn missing_toolchain(&self) -> Option<String> {
        if self.is_host() {
            return None;
        }
        if *self == WIN64 {
            let sysroot = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
                .args(["--print", "sysroot"])
                .output()
                .ok()
                .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
            let std_lib = sysroot.map(|s| s.join("lib/rustlib").join(self.triple).join("lib"));
            if !std_lib.as_deref().is_some_and(Path::is_dir) {
                return Some(format!(
                    "the Rust target {} is not installed (rustup target add {})",
                    self.triple, self.triple
                ));
            }
            if Command::new(MINGW_GCC).arg("--version").output().map(|o| !o.status.success()).unwrap_or(true) {
                return Some(format!("{MINGW_GCC} not found (Debian: apt-get install gcc-mingw-w64-x86-64)"));
            }
            return None;
        }
        Some(format!("the packager runs on {} and cannot build {}", host_triple(), self.triple))
    }
}

/// The target triple this packager was built for.
pub fn host_triple() -> &'static str {
    if cfg!(all(target_os = "linux", target_arch = "x86_64", target_env = "gnu")) {
        "x86_64-unknown-linux-gnu"
    } else if cfg!(all(target_os = "windows", target_arch = "x86_64", target_env = "gnu")) {
        "x86_64-pc-windows-gnu"
    } else {
        "unsupported-host"
    }
}

/// Writes `out` (the .fmu) for model M with `libraries` = (platform, library file) pairs.
pub fn write_fmu<M: Model + Feedthrough>(libraries: &[(Platform, PathBuf)], out: &Path) -> std::io::Result<()> {
    let mut entries: Vec<(String, Vec<u8>, u32)> =
        vec![("modelDescription.xml".into(), model_description_xml::<M>().into_bytes(), 0o644)];
    for (platform, library) in libraries {
        let bytes = std::fs::read(library)
            .map_err(|e| std::io::Error::new(e.kind(), format!("reading {}: {e}", library.display())))?;
        entries.push((platform.binary_path(M::IDENTIFIER), bytes, 0o755));
    }
    entries.push(("documentation/index.html".into(), html::<M>().into_bytes(), 0o644));
    write_zip(&entries, out)
}

/// Writes a zip of (name, bytes, unix mode) entries, deflated, in the given order, with a fixed
/// timestamp so that the same inputs give the same bytes.
pub fn write_zip(entries: &[(String, Vec<u8>, u32)], out: &Path) -> std::io::Result<()> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let file = std::fs::File::create(out)?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes, mode) in entries {
        zip.start_file(name.as_str(), opts.unix_permissions(*mode)).map_err(std::io::Error::other)?;
        zip.write_all(bytes)?;
    }
    zip.finish().map_err(std::io::Error::other)?;
    Ok(())
}
