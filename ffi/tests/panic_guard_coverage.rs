//! Every exported function must run inside the one panic guard (`boundary!`), so that no panic
//! can ever unwind into C. This reads the sources: a new `extern "C"` function without the
//! guard fails here before it can ship.
use std::path::Path;

#[test]
fn every_exported_function_is_guarded() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let (mut checked, mut exported) = (0, 0);
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        exported += text.matches("#[no_mangle]").count();
        let mut rest = text.as_str();
        while let Some(i) = rest.find("extern \"C\" fn ") {
            let after = &rest[i..];
            let name: String = after["extern \"C\" fn ".len()..].chars().take_while(|c| *c != '(').collect();
            // The body is the text up to the next exported function (or the end of the file).
            let body_end = after[1..].find("#[no_mangle]").map_or(after.len(), |j| j + 1);
            let body = &after[..body_end];
            let open = body.find('{').expect("function body");
            let first_statement = body[open + 1..].trim_start();
            assert!(
                first_statement.starts_with("boundary!"),
                "{}: `{name}` does not start with boundary!",
                path.display()
            );
            checked += 1;
            rest = &after[1..];
        }
    }
    // Every #[no_mangle] item was found by the scan (it must not pass vacuously).
    assert!(checked >= 30, "only {checked} exported functions found");
    assert_eq!(checked, exported, "some #[no_mangle] items were not scanned");
}
