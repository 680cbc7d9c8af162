//! The module layering of ARCHITECTURE.md: each library module imports
//! (`crate::...`) only modules below it in [`LAYERS`], so imports point
//! downward and there are no cycles. Unit tests (`#[cfg(test)]` items)
//! may reach higher.

use std::collections::BTreeSet;
use std::path::Path;

/// The library's top-level modules, bottom up.
const LAYERS: &[&str] = &[
    "math",
    "signal",
    "ranks",
    "particles",
    "plot",
    "examples",
    "io",
    "case",
    "geometry",
    "neighbors",
    "decomposition",
    "physics",
    "interaction",
    "vessel",
    "sources",
    "measures",
    "mixing",
    "passes",
    "world",
    "scheme",
    "simulation",
    "output",
    "run",
    "bench",
    "render",
    "validate",
];

/// The source without comment lines and without its unit tests: the item
/// after each `#[cfg(test)]`, a `mod tests;` line or a braced block.
fn code(text: &str) -> String {
    let mut out = Vec::new();
    let mut lines = text.lines().filter(|l| !l.trim_start().starts_with("//"));
    while let Some(line) = lines.next() {
        if line.trim() != "#[cfg(test)]" {
            out.push(line);
            continue;
        }
        let mut depth = 0i64;
        for item in lines.by_ref() {
            depth += item.matches('{').count() as i64 - item.matches('}').count() as i64;
            if depth <= 0 && (item.trim_end().ends_with(';') || item.trim_end().ends_with('}')) {
                break;
            }
        }
    }
    out.join("\n")
}

/// The first identifier of `s`.
fn ident(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The top-level modules named by `crate::` paths in `code`, groups
/// (`crate::{a, b::c}`) included.
fn imports(code: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (at, _) in code.match_indices("crate::") {
        let rest = &code[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let (mut depth, mut item_start) = (0, 0);
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        out.insert(ident(group[item_start..k].trim()).to_string());
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.insert(ident(group[item_start..k].trim()).to_string());
                        item_start = k + 1;
                    }
                    _ => {}
                }
            }
        } else {
            out.insert(ident(rest).to_string());
        }
    }
    out.remove("");
    out
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn imports_point_down_the_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut seen = BTreeSet::new();
    let mut upward = Vec::new();
    for path in files {
        let rel = path.strip_prefix(&src).unwrap();
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let top = first.trim_end_matches(".rs").to_string();
        // The binary's own modules sit above the library.
        if top == "lib" || top == "main" || top == "cli" {
            continue;
        }
        let level = LAYERS
            .iter()
            .position(|m| *m == top)
            .unwrap_or_else(|| panic!("module `{top}` is not placed in LAYERS (ARCHITECTURE.md)"));
        seen.insert(top.clone());
        let text = std::fs::read_to_string(&path).unwrap();
        for m in imports(&code(&text)) {
            if m == top || m == "Real" {
                continue;
            }
            match LAYERS.iter().position(|l| *l == m) {
                Some(k) if k < level => {}
                Some(_) => upward.push(format!("{} imports crate::{m}", rel.display())),
                None => panic!("{}: crate::{m} is no module of LAYERS", rel.display()),
            }
        }
    }
    assert!(
        upward.is_empty(),
        "imports must point down the layers:\n{}",
        upward.join("\n")
    );
    let missing: Vec<_> = LAYERS.iter().filter(|m| !seen.contains(**m)).collect();
    assert!(
        missing.is_empty(),
        "LAYERS names missing modules: {missing:?}"
    );
}

#[test]
fn the_import_scanner_reads_paths_and_groups() {
    let code = code(
        "use crate::io::Format;\n// use crate::run;\n#[cfg(test)]\nmod tests;\nuse crate::{\n    case::{Case, PhaseCfg},\n    math,\n};\n#[cfg(test)]\nmod more {\n    use crate::bench;\n}\nfn f() { crate::measures::cavity(); }\n#[cfg(test)]\nmod tests { use crate::validate; }",
    );
    let found: Vec<String> = imports(&code).into_iter().collect();
    assert_eq!(found, ["case", "io", "math", "measures"]);
}
