//! Writes an FMU: the zip with `modelDescription.xml`, `binaries/linux64/<id>.so` and
//! `documentation/index.html`, all generated from the model's table except the library.
use crate::description::{model_description_xml, Feedthrough};
use crate::documentation::html;
use crate::model::Model;
use std::io::Write;
use std::path::Path;
use zip::write::SimpleFileOptions;

/// Path of the shared library inside the FMU.
pub fn binary_path(identifier: &str) -> String {
    format!("binaries/linux64/{identifier}.so")
}

/// Writes `out` (the .fmu) for model M with the shared library at `library`.
pub fn write_fmu<M: Model + Feedthrough>(library: &Path, out: &Path) -> std::io::Result<()> {
    let so = std::fs::read(library)
        .map_err(|e| std::io::Error::new(e.kind(), format!("reading {}: {e}", library.display())))?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let file = std::fs::File::create(out)?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let entries: [(String, Vec<u8>); 3] = [
        ("modelDescription.xml".into(), model_description_xml::<M>().into_bytes()),
        (binary_path(M::IDENTIFIER), so),
        ("documentation/index.html".into(), html::<M>().into_bytes()),
    ];
    for (name, bytes) in entries {
        let o = if name.ends_with(".so") { opts.unix_permissions(0o755) } else { opts.unix_permissions(0o644) };
        zip.start_file(name, o).map_err(std::io::Error::other)?;
        zip.write_all(&bytes)?;
    }
    zip.finish().map_err(std::io::Error::other)?;
    Ok(())
}

/// Links the export crate's static library into the FMU's shared library `out`: only the
/// [`crate::export::EXPORTS`] (version script `fmi2-exports.map`), unused code dropped, libgcc
/// linked statically so that the library needs nothing but libc (and libm) at run time.
pub fn link_shared_library(staticlib: &Path, version_script: &Path, out: &Path) -> std::io::Result<()> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let mut cmd = std::process::Command::new(cc);
    cmd.arg("-shared").arg("-o").arg(out);
    // The FMI functions are the roots: the linker keeps what they reach and nothing else.
    for sym in crate::export::EXPORTS {
        cmd.arg(format!("-Wl,-u,{sym}"));
    }
    cmd.arg(format!("-Wl,--version-script={}", version_script.display()))
        .args(["-Wl,--gc-sections", "-Wl,--no-undefined", "-Wl,-z,now", "-s"])
        .arg(staticlib)
        .args(["-static-libgcc", "-Wl,-Bstatic", "-lgcc_eh", "-Wl,-Bdynamic", "-Wl,--as-needed"])
        .args(["-lpthread", "-ldl", "-lm", "-lc"]);
    let status = cmd.status().map_err(|e| std::io::Error::new(e.kind(), format!("running the C linker: {e}")))?;
    if !status.success() {
        return Err(std::io::Error::other(format!("linking {} failed ({status})", out.display())));
    }
    Ok(())
}
