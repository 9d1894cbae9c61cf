//! Core's modules depend on each other one way (docs/ARCHITECTURE.md, "Layers"): configuration
//! types at the bottom, the tables reading them, physics, estimation and laws above, the
//! controller and the loop on top. This test reads every `core/src/**/*.rs`, collects each file
//! module's references to other modules of the crate (`use crate::...`, `crate::x::...` in code,
//! `super::...`, resolved through `pub use` re-exports), and fails naming a cycle if the graph
//! has one. Comments, string literals, the unit tests at the end of a file (`#[cfg(test)]`) and
//! a folder's `pub use` of its own files (its facade) are not dependencies; the crate root (lib.rs) only declares modules, re-exports and the
//! six-vector types, so references to its own items are not edges.
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// One file module: its path (`a::b`), its child modules, its `pub use` re-exports by name (the
/// path they name, as written, and whether it starts at `crate`), and the paths it references.
#[derive(Default)]
struct Module {
    children: BTreeSet<String>,
    reexports: BTreeMap<String, Vec<String>>,
    references: Vec<Vec<String>>,
    file: PathBuf,
}

#[derive(Debug, Clone, PartialEq)]
enum Token {
    Ident(String),
    Path,
    Open,
    Close,
    Comma,
    Semi,
    Star,
    Other(char),
}

/// Code without comments, string and char literals, and without the unit tests at the end.
fn code_of(text: &str) -> String {
    let text = match text.find("#[cfg(test)]") {
        Some(i) => &text[..i],
        None => text,
    };
    let b: Vec<char> = text.chars().collect();
    let mut out = String::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == '/' && b.get(i + 1) == Some(&'/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && b.get(i + 1) == Some(&'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == '*' && b[i + 1] == '/') {
                i += 1;
            }
            i += 2;
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                i += if b[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' && b.get(i + 2) == Some(&'\'') {
            i += 3; // 'x'
        } else if c == '\'' && b.get(i + 1) == Some(&'\\') {
            i += 2;
            while i < b.len() && b[i] != '\'' {
                i += 1;
            }
            i += 1;
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn tokens(code: &str) -> Vec<Token> {
    let b: Vec<char> = code.chars().collect();
    let mut t = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_alphabetic() || c == '_' {
            let s = i;
            while i < b.len() && (b[i].is_alphanumeric() || b[i] == '_') {
                i += 1;
            }
            t.push(Token::Ident(b[s..i].iter().collect()));
            continue;
        }
        match c {
            ':' if b.get(i + 1) == Some(&':') => {
                t.push(Token::Path);
                i += 1;
            }
            '{' => t.push(Token::Open),
            '}' => t.push(Token::Close),
            ',' => t.push(Token::Comma),
            ';' => t.push(Token::Semi),
            '*' => t.push(Token::Star),
            c if c.is_whitespace() => {}
            c => t.push(Token::Other(c)),
        }
        i += 1;
    }
    t
}

/// Expands a use tree starting at `t[*i]` with the segments `prefix` already read; returns
/// (path, alias) pairs, the alias being the name the path is bound to.
fn use_tree(t: &[Token], i: &mut usize, prefix: Vec<String>, out: &mut Vec<(Vec<String>, String)>) {
    let mut path = prefix;
    loop {
        match t.get(*i) {
            Some(Token::Ident(s)) => {
                path.push(s.clone());
                *i += 1;
                if t.get(*i) == Some(&Token::Path) {
                    *i += 1;
                    continue;
                }
                let mut alias = path.last().cloned().unwrap_or_default();
                if t.get(*i) == Some(&Token::Ident("as".into())) {
                    if let Some(Token::Ident(a)) = t.get(*i + 1) {
                        alias = a.clone();
                    }
                    *i += 2;
                }
                if alias == "self" {
                    path.pop();
                    alias = path.last().cloned().unwrap_or_default();
                }
                out.push((path, alias));
                return;
            }
            Some(Token::Open) => {
                *i += 1;
                while !matches!(t.get(*i), Some(Token::Close) | None) {
                    use_tree(t, i, path.clone(), out);
                    if t.get(*i) == Some(&Token::Comma) {
                        *i += 1;
                    }
                }
                *i += 1;
                return;
            }
            Some(Token::Star) => {
                *i += 1;
                out.push((path, "*".into()));
                return;
            }
            _ => return,
        }
    }
}

/// The module path of a file under src/: lib.rs is the root (empty), `a/mod.rs` is `a`.
fn module_path(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if matches!(parts.last().map(String::as_str), Some("mod") | Some("lib")) {
        parts.pop();
    }
    parts.join("::")
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn join(a: &str, b: &str) -> String {
    if a.is_empty() {
        b.into()
    } else {
        format!("{a}::{b}")
    }
}

/// Reads src/ into modules.
fn read(src: &Path) -> BTreeMap<String, Module> {
    let mut all = Vec::new();
    files(src, &mut all);
    let mut modules = BTreeMap::new();
    for file in all {
        let name = module_path(src, &file);
        let t = tokens(&code_of(&std::fs::read_to_string(&file).unwrap()));
        let parent = name.rsplit_once("::").map_or(String::new(), |(p, _)| p.to_string());
        let mut m = Module { file: file.clone(), ..Module::default() };
        let mut i = 0;
        while i < t.len() {
            let is = |k: usize, s: &str| matches!(t.get(k), Some(Token::Ident(x)) if x == s);
            if is(i, "mod") {
                if let (Some(Token::Ident(c)), Some(Token::Semi)) = (t.get(i + 1), t.get(i + 2)) {
                    m.children.insert(c.clone());
                }
                i += 1;
            } else if is(i, "use") {
                let public = i > 0 && (is(i - 1, "pub") || t.get(i - 1) == Some(&Token::Other(')')));
                i += 1;
                let mut uses = Vec::new();
                use_tree(&t, &mut i, Vec::new(), &mut uses);
                let own: Vec<String> = name.split("::").filter(|s| !s.is_empty()).map(String::from).collect();
                for (path, alias) in uses {
                    let absolute = absolute(&name, &parent, &m.children, &path);
                    if let Some(abs) = absolute.clone() {
                        // A folder's mod.rs re-exporting its own files is their facade, not a
                        // dependency of the folder (its files may use the items it defines).
                        let facade = public && abs.len() > own.len() && abs.starts_with(&own);
                        if !facade {
                            m.references.push(abs);
                        }
                    }
                    if public && alias != "*" {
                        // A relative path names a child (or an external crate: no edge).
                        let target = absolute.unwrap_or_else(|| path.clone());
                        m.reexports.insert(alias, target);
                    }
                }
            } else if (is(i, "crate") || is(i, "super")) && t.get(i + 1) == Some(&Token::Path) {
                let mut path = Vec::new();
                let mut k = i;
                while let Some(Token::Ident(s)) = t.get(k) {
                    path.push(s.clone());
                    if t.get(k + 1) != Some(&Token::Path) {
                        break;
                    }
                    k += 2;
                }
                let macro_call = t.get(k + 1) == Some(&Token::Other('!'));
                if !macro_call {
                    if let Some(abs) = absolute(&name, &parent, &m.children, &path) {
                        m.references.push(abs);
                    }
                }
                i = k + 1;
            } else {
                i += 1;
            }
        }
        modules.insert(name, m);
    }
    modules
}

/// A path as segments from the crate root (`crate::` and `super::` resolved), or None when it
/// leaves the crate (std, nalgebra, serde).
fn absolute(name: &str, parent: &str, children: &BTreeSet<String>, path: &[String]) -> Option<Vec<String>> {
    let base: Vec<String> = match path.first().map(String::as_str) {
        Some("crate") => return Some(path[1..].to_vec()),
        Some("super") => parent.split("::").filter(|s| !s.is_empty()).map(String::from).collect(),
        Some("self") => name.split("::").filter(|s| !s.is_empty()).map(String::from).collect(),
        Some(first) if children.contains(first) => {
            let mut b: Vec<String> = name.split("::").filter(|s| !s.is_empty()).map(String::from).collect();
            b.extend(path.iter().cloned());
            return Some(b);
        }
        _ => return None,
    };
    Some(base.into_iter().chain(path[1..].iter().cloned()).collect())
}

/// The file module a path from the root lands in: child modules are entered, re-exported names
/// followed to where they are defined; an item defined in the module itself stops there.
fn resolve(modules: &BTreeMap<String, Module>, path: &[String], depth: usize) -> String {
    let mut at = String::new();
    for (k, seg) in path.iter().enumerate() {
        let Some(m) = modules.get(&at) else { break };
        if m.children.contains(seg) {
            at = join(&at, seg);
        } else if let Some(target) = m.reexports.get(seg) {
            if depth > 16 {
                break;
            }
            let mut full = target.clone();
            full.extend(path[k + 1..].iter().cloned());
            return resolve(modules, &full, depth + 1);
        } else {
            break;
        }
    }
    at
}

/// Edges between file modules (the root excluded: it only declares and re-exports).
fn graph(modules: &BTreeMap<String, Module>) -> BTreeMap<String, BTreeSet<String>> {
    let mut g = BTreeMap::new();
    for (name, m) in modules {
        if name.is_empty() {
            continue;
        }
        let edges: BTreeSet<String> =
            m.references.iter().map(|p| resolve(modules, p, 0)).filter(|to| !to.is_empty() && to != name).collect();
        g.insert(name.clone(), edges);
    }
    g
}

/// A cycle of the graph, as the modules along it (first repeated at the end), if there is one.
fn find_cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.into(), 1);
        stack.push(n.into());
        for m in g.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = stack.iter().position(|s| s == m).unwrap();
                    let mut cycle = stack[start..].to_vec();
                    cycle.push(m.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(m, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.into(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(n, g, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn src_dir() -> PathBuf {
    // STRATO_CORE_SRC points the test at another tree (an older layout, to see it fail).
    std::env::var_os("STRATO_CORE_SRC").map_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), PathBuf::from)
}

#[test]
fn core_modules_depend_one_way() {
    let modules = read(&src_dir());
    let g = graph(&modules);
    if let Some(cycle) = find_cycle(&g) {
        let files: Vec<String> = cycle.iter().map(|m| modules[m].file.display().to_string()).collect();
        panic!("import cycle between core's modules: {}\n(files: {})", cycle.join(" -> "), files.join(", "));
    }
}

#[test]
fn the_reader_sees_a_cycle_when_there_is_one() {
    // The test above could pass by seeing no edges at all: on a small tree with a known circle
    // (a imports b by `use`, b names a inline, c is a re-export through a parent), the reader
    // must find it.
    let dir = std::env::temp_dir().join(format!("strato-module-layers-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("p")).unwrap();
    std::fs::write(dir.join("lib.rs"), "pub mod a;\npub mod p;\npub use p::b as bee;\npub type V = f64;\n").unwrap();
    std::fs::write(
        dir.join("a.rs"),
        "//! a uses crate::p::c in a comment only\nuse crate::bee::Thing;\nuse crate::V;\n",
    )
    .unwrap();
    std::fs::write(dir.join("p/mod.rs"), "pub mod b;\npub mod c;\npub use c::Other;\n").unwrap();
    std::fs::write(dir.join("p/b.rs"), "pub struct Thing;\nfn f() { let _ = crate::p::Other; }\n").unwrap();
    std::fs::write(dir.join("p/c.rs"), "pub struct Other(crate::a::X);\n").unwrap();
    let g = graph(&read(&dir));
    let cycle = find_cycle(&g).expect("the circle a -> p::b -> p::c -> a");
    assert_eq!(cycle.len(), 4, "{cycle:?}");
    assert!(!g["a"].contains("p::c"), "a comment is not a dependency");
    // Cut the circle: no cycle is left.
    std::fs::write(dir.join("p/c.rs"), "pub struct Other;\n").unwrap();
    assert_eq!(find_cycle(&graph(&read(&dir))), None);
    std::fs::remove_dir_all(&dir).unwrap();
}
