//! The committed `include/strato.h` must be exactly what the pinned cbindgen generates from the
//! sources: a stale header would let C code compile against a different ABI.
//! Regenerate after an API change: `STRATO_BLESS_HEADER=1 cargo test -p strato-ffi --test header`.
use std::path::Path;

fn generate() -> Vec<u8> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    // Parse the sources directly from lib.rs, which cbindgen follows into every `mod` (no
    // `cargo metadata`, so neither network nor the build lock is needed).
    let builder = cbindgen::Builder::new().with_config(config).with_src(root.join("src/lib.rs"));
    let mut out = Vec::new();
    builder.generate().expect("cbindgen failed").write(&mut out);
    out
}

#[test]
fn committed_header_is_current() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/strato.h");
    let fresh = generate();
    if std::env::var_os("STRATO_BLESS_HEADER").is_some() {
        std::fs::write(&path, &fresh).unwrap();
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    if committed != fresh {
        let (a, b) = (String::from_utf8_lossy(&committed), String::from_utf8_lossy(&fresh));
        let first =
            a.lines().zip(b.lines()).position(|(x, y)| x != y).unwrap_or(a.lines().count().min(b.lines().count()));
        panic!(
            "include/strato.h is stale (first difference at line {}):\n  committed: {:?}\n  generated: {:?}\n\
             regenerate with STRATO_BLESS_HEADER=1 cargo test -p strato-ffi --test header",
            first + 1,
            a.lines().nth(first),
            b.lines().nth(first)
        );
    }
}

#[test]
fn header_declares_the_whole_api() {
    // The header is the contract: each function the C tests rely on must be in it.
    let h = String::from_utf8(generate()).unwrap();
    for name in [
        "strato_status strato_controller_step(",
        "strato_status strato_controller_step_at(struct strato_controller *c,",
        "strato_status strato_controller_config_default(struct strato_controller_config *out,",
        "strato_status strato_airship_config_default(struct strato_airship_config *out, size_t size)",
        "size_t strato_controller_config_size(void)",
        "strato_status strato_metrics_record_over(",
        "strato_status strato_controller_sampling_advice(",
        "strato_status strato_controller_restarted(",
        "STRATO_STATUS_DIVERGED = 6",
        "STRATO_STATUS_VERSION_MISMATCH = 10",
        "#define STRATO_OBSERVER_ESO 1",
        "#define STRATO_OBSERVER_DISCRETE 2",
        "#define STRATO_CONTROLLER_CONFIG_VERSION 4",
        "#define STRATO_REFERENCE_HOLD 3",
        "#define STRATO_REFERENCE_ROUTE 4",
        "#define STRATO_MAX_WAYPOINTS 8",
        "double waypoints[STRATO_MAX_WAYPOINTS][3];",
        "strato_hold hold;",
        "strato_route route;",
        "double omega_o[6];",
        "double measurement_noise[6];",
        "double disturbance_rate[6];",
        "strato_status strato_controller_step_fresh(struct strato_controller *c,",
        "strato_status strato_controller_step_fresh_at(struct strato_controller *c,",
        "uint32_t fresh_mask,",
        "#define STRATO_FRESH_POSITION 1",
        "#define STRATO_FRESH_ATTITUDE 2",
        "#define STRATO_FRESH_ALL (STRATO_FRESH_POSITION | STRATO_FRESH_ATTITUDE)",
        "STRATO_STATUS_INVALID_ARGUMENT = 12",
        "strato_status strato_controller_observer_gains(const struct strato_controller *c,",
        "double pole_re[6][3];",
        "double rms_pos;",
        "strato_status strato_metrics_new_rms_from(double dt,",
        "strato_status strato_metrics_init_rms_from(void *storage,",
        "Config versions (the ABI rule)",
        "strato_status strato_controller_new(",
        "void strato_controller_free(",
        "strato_status strato_airship_step(",
        "strato_status strato_airship_set_wind(struct strato_airship *a, const double *w)",
        "strato_status strato_airship_air_data(const struct strato_airship *a, double t, double *out)",
        "strato_status strato_airship_wind(const struct strato_airship *a, double t, double *out)",
        "#define STRATO_AIRSHIP_CONFIG_VERSION 3",
        "#define STRATO_WIND_MAX_PROFILE 16",
        "#define STRATO_ATMOSPHERE_ISA 2",
        "strato_wind wind;",
        "double profile[STRATO_WIND_MAX_PROFILE][3];",
        "strato_status strato_metrics_finish(",
        "const char *strato_status_message(int32_t status)",
        "const char *strato_version(void)",
        "STRATO_STATUS_OK = 0",
        "STRATO_STATUS_PANIC = 100",
        "typedef struct strato_controller strato_controller;",
        "#define STRATO_VERSION_MAJOR",
        "double r1[6];",
        "char field[48];",
        "strato_status strato_controller_init(void *storage,",
        "size_t strato_controller_storage_size(void)",
        "strato_status strato_airship_init(void *storage,",
        "strato_status strato_metrics_init(void *storage,",
        "typedef struct strato_controller_storage {",
        "uint64_t words[STRATO_CONTROLLER_STORAGE_WORDS];",
        "#define STRATO_STORAGE_ALIGN 8",
        "STRATO_STATUS_BAD_STORAGE = 11",
        "#if defined(STRATO_STD)",
        "Handles are the caller's contract",
    ] {
        assert!(h.contains(name), "header lacks {name:?}");
    }
}

#[test]
fn every_fallible_function_documents_its_statuses() {
    // A C caller must be able to read, for each call, every status it can get back: each
    // function returning strato_status has a "Statuses:" line naming only real statuses, OK first.
    let h = String::from_utf8(generate()).unwrap();
    let names: Vec<String> = strato::strato_status::ALL
        .iter()
        .map(|s| {
            let line = h.lines().find(|l| l.trim_end().ends_with(&format!(" = {},", *s as i32))).expect("enum value");
            line.trim().trim_start_matches("STRATO_STATUS_").split(' ').next().unwrap().to_owned()
        })
        .collect();
    assert_eq!(names.len(), 14);
    let mut checked = 0;
    for (i, decl) in h.match_indices("enum strato_status strato_") {
        let doc_end = h[..i].rfind("*/").unwrap();
        let doc_start = h[..doc_end].rfind("/**").unwrap();
        let doc = h[doc_start..doc_end].replace("\n *", " ");
        let name: String = h[i + decl.len() - "strato_".len()..].chars().take_while(|c| *c != '(').collect();
        let line = doc.split("Statuses: ").nth(1).unwrap_or_else(|| panic!("{name} has no Statuses line"));
        let listed: Vec<&str> = line.split('.').next().unwrap().split(", ").map(str::trim).collect();
        assert_eq!(listed[0], "OK", "{name}");
        for s in &listed {
            assert!(names.iter().any(|n| n == s), "{name}: unknown status {s}");
            assert_ne!(*s, "PANIC", "{name}: PANIC is documented once, in the header's preamble");
        }
        checked += 1;
    }
    assert_eq!(checked, 43, "functions returning strato_status");
}
