//! The modules of cli/src depend on each other one way: no module reaches, through `use` lines
//! or inline paths (`crate::a::b`, `super::x`, `child::y`), a module that reaches it back
//! (docs/DESIGN.md, "The CLI's layers"). A cycle means two files that cannot be understood, tested
//! or moved apart; the test names every cycle it finds, file by file.
//!
//! Each source file is one module (`a.rs` and `a/mod.rs` are `a`, `a/b.rs` is `a::b`); a path is
//! resolved to the deepest module it names, so `crate::campaign::run::header` is an edge to
//! `campaign::run` and `super::Tune` in `tune/output.rs` an edge to `tune`. Unit tests (from the
//! first `#[cfg(test)]`) and comments are not read.
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Module path ("" is the crate root, main.rs) of every .rs file under `dir`.
fn modules(dir: &Path, prefix: &[String], out: &mut BTreeMap<Vec<String>, PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        if p.is_dir() {
            let mut sub = prefix.to_vec();
            sub.push(p.file_name().unwrap().to_string_lossy().into_owned());
            modules(&p, &sub, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let mut m = prefix.to_vec();
            if !(name == "mod" || (prefix.is_empty() && name == "main")) {
                m.push(name);
            }
            out.insert(m, p);
        }
    }
}

/// The source without unit tests, comments and string literals (which may hold `crate::` text).
fn code(text: &str) -> String {
    let text = text.split("#[cfg(test)]").next().unwrap_or("");
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let line = line.split("//").next().unwrap_or("");
        let mut in_string = false;
        let mut prev = ' ';
        for c in line.chars() {
            if c == '"' && prev != '\\' {
                in_string = !in_string;
            } else if !in_string {
                out.push(c);
            }
            prev = c;
        }
        out.push('\n');
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Paths of a `use` tree body (`a::{b, c::d}` expands to `a::b`, `a::c::d`).
/// A renaming `a::b as c` comes out as `a::b@c`.
fn expand(tree: &str) -> Vec<String> {
    let tree: String = tree.replace(" as ", "@").chars().filter(|c| !c.is_whitespace()).collect();
    let Some(open) = tree.find('{') else {
        return vec![tree];
    };
    let head = &tree[..open];
    let body = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let (mut parts, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, c) in body.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&body[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&body[start..]);
    parts.iter().filter(|p| !p.is_empty()).flat_map(|p| expand(&format!("{head}{p}"))).collect()
}

/// The paths of the `use` statements of the code.
fn use_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    // `use` statements, braces expanded.
    for stmt in code.split(';') {
        if let Some(pos) = stmt.find("use ") {
            if pos == 0 || !is_ident(stmt[..pos].chars().last().unwrap_or(' ')) {
                out.extend(expand(&stmt[pos + 4..]));
            }
        }
    }
    out
}

/// Every path of the code: its `use` paths, and the inline ones that start with `crate::`,
/// `super::`, `self::`, a child module or a name a `use` gave a module (`local`).
fn paths(code: &str, local: &BTreeSet<String>) -> Vec<String> {
    let mut out: Vec<String> = use_paths(code).into_iter().map(|p| p.split('@').next().unwrap().to_string()).collect();
    let chars: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        if is_ident(chars[i]) && (i == 0 || !is_ident(chars[i - 1]) && chars[i - 1] != ':') {
            let mut j = i;
            while j < chars.len() && (is_ident(chars[j]) || (chars[j] == ':' && chars.get(j + 1) == Some(&':'))) {
                j += if chars[j] == ':' { 2 } else { 1 };
            }
            let p: String = chars[i..j].iter().collect();
            let first = p.split("::").next().unwrap_or("");
            if p.contains("::")
                && !p.ends_with("::")
                && (["crate", "super", "self"].contains(&first) || local.contains(first))
            {
                out.push(p);
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    out
}

/// Names that `use` lines give modules: (module, name) -> the module named.
type Aliases = BTreeMap<(Vec<String>, String), Vec<String>>;

/// The module a path names, from module `at` (None: outside the crate), and whether every
/// segment was a module.
fn target(
    path: &str,
    at: &[String],
    known: &BTreeMap<Vec<String>, PathBuf>,
    aliases: &Aliases,
) -> Option<(Vec<String>, bool)> {
    let mut segs = path.split("::").filter(|s| !s.is_empty()).peekable();
    let mut base: Vec<String> = match *segs.peek()? {
        "crate" => {
            segs.next();
            Vec::new()
        }
        "self" => {
            segs.next();
            at.to_vec()
        }
        "super" => {
            let mut b = at.to_vec();
            while segs.peek() == Some(&"super") {
                segs.next();
                b.pop();
            }
            b
        }
        _ => at.to_vec(), // a child module
    };
    for s in segs {
        let mut next = base.clone();
        next.push(s.to_string());
        if known.contains_key(&next) {
            base = next;
        } else if let Some(a) = aliases.get(&(base.clone(), s.to_string())) {
            base = a.clone();
        } else {
            return Some((base, false));
        }
    }
    Some((base, true))
}

fn name(m: &[String]) -> String {
    if m.is_empty() {
        "main".into()
    } else {
        m.join("::")
    }
}

/// The dependency edges of cli/src, module -> modules it uses.
fn graph(src: &Path) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut known = BTreeMap::new();
    modules(src, &[], &mut known);
    let codes: BTreeMap<Vec<String>, String> =
        known.iter().map(|(m, f)| (m.clone(), code(&std::fs::read_to_string(f).unwrap()))).collect();
    // Re-exports of modules (`use a::b;`, `use a::b as c;`), resolved until nothing changes
    // (an alias may go through another).
    let mut aliases = Aliases::new();
    loop {
        let before = aliases.len();
        for (m, code) in &codes {
            for p in use_paths(code) {
                let (path, rename) = p.split_once('@').map_or((p.as_str(), None), |(a, b)| (a, Some(b)));
                let name = rename.unwrap_or_else(|| path.rsplit("::").next().unwrap_or(path));
                if let Some((t, true)) = target(path, m, &known, &aliases) {
                    aliases.entry((m.clone(), name.to_string())).or_insert(t);
                }
            }
        }
        if aliases.len() == before {
            break;
        }
    }
    let mut edges = BTreeMap::new();
    for (m, code) in &codes {
        let mut local: BTreeSet<String> =
            known.keys().filter(|k| k.len() == m.len() + 1 && k.starts_with(m)).map(|k| k[m.len()].clone()).collect();
        local.extend(aliases.keys().filter(|(at, _)| at == m).map(|(_, n)| n.clone()));
        let to: BTreeSet<Vec<String>> = paths(code, &local)
            .iter()
            .filter_map(|p| target(p, m, &known, &aliases))
            .map(|(t, _)| t)
            .filter(|t| t != m && known.contains_key(t))
            .collect();
        edges.insert(m.clone(), to);
    }
    edges
}

/// The modules reachable from `start` (itself only through a cycle).
fn reach(start: &Vec<String>, edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> BTreeSet<Vec<String>> {
    let mut seen = BTreeSet::new();
    let mut todo: Vec<&Vec<String>> = edges[start].iter().collect();
    while let Some(n) = todo.pop() {
        if seen.insert(n.clone()) {
            todo.extend(edges[n].iter());
        }
    }
    seen
}

/// One cycle through `start` if there is one (depth-first search).
fn cycle_through(
    start: &Vec<String>,
    edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
) -> Option<Vec<Vec<String>>> {
    fn walk(
        at: &Vec<String>,
        start: &Vec<String>,
        edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        path: &mut Vec<Vec<String>>,
        seen: &mut BTreeSet<Vec<String>>,
    ) -> bool {
        for n in &edges[at] {
            if n == start {
                return true;
            }
            if seen.insert(n.clone()) {
                path.push(n.clone());
                if walk(n, start, edges, path, seen) {
                    return true;
                }
                path.pop();
            }
        }
        false
    }
    let mut path = vec![start.clone()];
    walk(start, start, edges, &mut path, &mut BTreeSet::new()).then_some(path)
}

#[test]
fn cli_modules_form_no_import_cycle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let edges = graph(&src);
    let mut cycles: Vec<String> = Vec::new();
    let mut covered: BTreeSet<Vec<String>> = BTreeSet::new();
    for m in edges.keys() {
        if covered.contains(m) {
            continue;
        }
        if let Some(c) = cycle_through(m, &edges) {
            // Every module of this cycle's strongly connected part is reported once, by this cycle.
            let part: Vec<Vec<String>> =
                reach(m, &edges).into_iter().filter(|n| reach(n, &edges).contains(m)).collect();
            let names: Vec<String> = c.iter().chain(std::iter::once(m)).map(|x| name(x)).collect();
            let all: Vec<String> = part.iter().map(|x| name(x)).collect();
            cycles.push(format!("{} (all in one circle: {})", names.join(" -> "), all.join(", ")));
            covered.extend(part);
        }
    }
    assert!(cycles.is_empty(), "import cycles in cli/src:\n  {}", cycles.join("\n  "));
}

/// The reader itself: on a made-up crate with a known cycle and a known clean chain it finds
/// exactly the cycle, so a passing main test is not a reader that sees nothing.
#[test]
fn the_reader_finds_a_known_cycle_and_only_it() {
    let dir = std::env::temp_dir().join(format!("strato-module-layers-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("a")).unwrap();
    std::fs::write(dir.join("main.rs"), "mod a;\nmod b;\nmod c;\nuse a::x as old_x;\nfn main() { b::go(); }\n")
        .unwrap();
    std::fs::write(dir.join("a/mod.rs"), "mod x;\npub use x::Thing;\n").unwrap();
    std::fs::write(dir.join("a/x.rs"), "// crate::b::nothing in a comment\npub struct Thing;\n").unwrap();
    std::fs::write(dir.join("b.rs"), "use crate::{a::Thing, c};\npub fn go() { c::f(); }\n").unwrap();
    std::fs::write(
        dir.join("c.rs"),
        "pub fn f() { let _ = \"crate::b\"; crate::b::go(); crate::old_x::g(); }\n#[cfg(test)]\nuse crate::a;\n",
    )
    .unwrap();
    let edges = graph(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    let m = |s: &str| s.split("::").filter(|x| !x.is_empty()).map(String::from).collect::<Vec<_>>();
    assert_eq!(edges[&m("b")], [m("a"), m("c")].into_iter().collect());
    assert_eq!(edges[&m("")], [m("a::x"), m("b")].into_iter().collect());
    assert_eq!(edges[&m("c")], [m("a::x"), m("b")].into_iter().collect());
    assert_eq!(edges[&m("a")], [m("a::x")].into_iter().collect());
    assert!(edges[&m("a::x")].is_empty());
    assert!(cycle_through(&m("b"), &edges).is_some());
    assert!(cycle_through(&m("a"), &edges).is_none());
}
