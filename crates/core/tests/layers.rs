//! The core's modules form layers without cycles: each module's code outside its tests uses only
//! modules before it in the list at the top of `src/lib.rs` (the same list as ARCHITECTURE.md's
//! "Inside the core"). This reads every `crate::` path in `src/` (doc comments and comments
//! skipped, `#[cfg(test)] mod …` blocks and files skipped: a test of a low module may solve a
//! whole design) and fails on any path into a module at or above the module's own layer, on a module missing
//! from the list, and on a listed module with no file.

use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// The layer list: the backticked names of the paragraph after the line starting with
/// `marker` (`//! Layers, lowest first` in lib.rs, `Layers, lowest first` in ARCHITECTURE.md).
fn layer_list(text: &str, marker: &str) -> Vec<String> {
    let mut names = vec![];
    let mut lines = text.lines().skip_while(|l| !l.trim_start().starts_with(marker));
    lines.next();
    for line in lines {
        let body = line.trim_start().trim_start_matches("//!").trim();
        if body.is_empty() {
            break;
        }
        let mut parts = body.split('`');
        parts.next();
        while let (Some(name), rest) = (parts.next(), parts.next()) {
            names.push(name.to_string());
            if rest.is_none() {
                break;
            }
        }
    }
    names
}

/// The code of a source file without comments and without its `#[cfg(test)] mod …` blocks (a
/// test block is skipped from its attribute to the brace that closes it).
fn code_outside_tests(src: &str) -> String {
    let mut out = String::new();
    let mut lines = src.lines().peekable();
    while let Some(line) = lines.next() {
        let t = line.trim();
        if t == "#[cfg(test)]"
            && lines
                .peek()
                .is_some_and(|n| n.trim_start().starts_with("mod ") || n.trim_start().starts_with("pub mod "))
        {
            // Skip to the matching closing brace (or the `;` of `mod tests;`).
            let mut depth = 0i32;
            let mut opened = false;
            for l in lines.by_ref() {
                let code = strip_comment(l);
                if !opened && code.trim_end().ends_with(';') && !code.contains('{') {
                    break;
                }
                for c in code.chars() {
                    match c {
                        '{' => {
                            depth += 1;
                            opened = true;
                        }
                        '}' => depth -= 1,
                        _ => {}
                    }
                }
                if opened && depth <= 0 {
                    break;
                }
            }
            continue;
        }
        out.push_str(strip_comment(line));
        out.push('\n');
    }
    out
}

/// A line without its `//` comment (one outside a string literal).
fn strip_comment(line: &str) -> &str {
    let mut in_str = false;
    let b = line.as_bytes();
    for i in 0..b.len() {
        match b[i] {
            b'"' if i == 0 || b[i - 1] != b'\\' => in_str = !in_str,
            b'/' if !in_str && b.get(i + 1) == Some(&b'/') => return &line[..i],
            _ => {}
        }
    }
    line
}

/// The first path component after each `crate::` in `code`, with the names in a
/// `crate::{a, b::c}` group. Root re-exports (`crate::Model`) map to their module by `roots`.
fn used_modules(code: &str, roots: &HashMap<String, String>) -> BTreeSet<String> {
    let ident = |s: &str| s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>();
    let mut out = BTreeSet::new();
    let mut push = |name: String| {
        if name.is_empty() || name == "self" {
            return;
        }
        out.insert(roots.get(&name).cloned().unwrap_or(name));
    };
    for (i, _) in code.match_indices("crate::") {
        if i > 0 && code[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_') {
            continue; // `foldlings_crate::` and the like
        }
        let rest = &code[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 0;
            let mut start = 0;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        push(ident(group[start..k].trim()));
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        push(ident(group[start..k].trim()));
                        start = k + 1;
                    }
                    _ => {}
                }
            }
        } else {
            push(ident(rest));
        }
    }
    out
}

/// `pub use module::{A, B};` lines of lib.rs: root name → module.
fn root_reexports(lib: &str) -> HashMap<String, String> {
    let mut map = HashMap::new();
    for line in lib.lines() {
        let Some(rest) = line.trim().strip_prefix("pub use ") else { continue };
        let rest = rest.trim_end_matches(';');
        let Some((module, names)) = rest.split_once("::") else { continue };
        for n in names.trim_start_matches('{').trim_end_matches('}').split(',') {
            let n = n.trim();
            map.insert(n.rsplit(" as ").next().unwrap_or(n).to_string(), module.to_string());
        }
    }
    map
}

/// Every violation of the layer order by one module's code.
fn violations(module: &str, code: &str, order: &[String], roots: &HashMap<String, String>) -> Vec<String> {
    let rank = |m: &str| order.iter().position(|o| o == m);
    let Some(mine) = rank(module) else {
        return vec![format!("module `{module}` is not in the layer list")];
    };
    used_modules(code, roots)
        .into_iter()
        .filter(|used| used != module)
        .filter_map(|used| match rank(&used) {
            Some(r) if r < mine => None,
            Some(_) => Some(format!("`{module}` uses `{used}`, which is not below it in the layer list")),
            None => Some(format!("`{module}` uses `{used}`, which is not in the layer list")),
        })
        .collect()
}

/// The files of modules declared test-only in `src` (`#[cfg(test)] mod name;` in `dir/x.rs` or
/// `dir/mod.rs`: `dir/name.rs`; with `#[path = "file.rs"]` between them: `dir/file.rs`), which
/// are tests like `#[cfg(test)] mod tests { … }` blocks.
fn test_only_files(path: &Path, src: &str) -> Vec<PathBuf> {
    let dir = path.parent().expect("a file in a folder");
    let lines: Vec<&str> = src.lines().map(str::trim).collect();
    let mut out = vec![];
    for (k, line) in lines.iter().enumerate() {
        if *line != "#[cfg(test)]" {
            continue;
        }
        let file = lines.get(k + 1).and_then(|l| l.strip_prefix("#[path = \"")).and_then(|l| l.strip_suffix("\"]"));
        let decl = lines.get(k + 1 + usize::from(file.is_some()));
        let Some(name) = decl.and_then(|l| l.strip_prefix("mod ")).and_then(|m| m.strip_suffix(';')) else { continue };
        out.push(dir.join(file.map_or_else(|| format!("{name}.rs"), str::to_string)));
    }
    out
}

/// Every `.rs` file under `dir`, with the module it belongs to (its first component under src).
fn sources(src: &Path) -> Vec<(String, PathBuf)> {
    let mut out = vec![];
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(src).expect("under src");
                let first = rel.components().next().expect("a component").as_os_str().to_string_lossy().into_owned();
                out.push((first.trim_end_matches(".rs").to_string(), path));
            }
        }
    }
    out.sort();
    out
}

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn modules_use_only_lower_layers() {
    let src = crate_dir().join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).expect("lib.rs");
    let order = layer_list(&lib, "//! Layers, lowest first");
    assert!(order.len() >= 10, "lib.rs lists the layers (found {order:?})");
    let roots = root_reexports(&lib);
    let mut found = BTreeSet::new();
    let mut bad = vec![];
    let files = sources(&src);
    let mut tests_only = BTreeSet::new();
    for (_, path) in &files {
        tests_only.extend(test_only_files(path, &std::fs::read_to_string(path).expect("a source file")));
    }
    for (module, path) in files {
        if tests_only.contains(&path) {
            continue;
        }
        // The crate root and the crate's own property tests sit above every layer.
        if module == "lib" || module == "proptests" {
            continue;
        }
        found.insert(module.clone());
        let text = std::fs::read_to_string(&path).expect("a source file");
        for v in violations(&module, &code_outside_tests(&text), &order, &roots) {
            bad.push(format!("{}: {v}", path.display()));
        }
    }
    for m in &order {
        if !found.contains(m) {
            bad.push(format!("the layer list names `{m}`, which has no file in src"));
        }
    }
    assert!(bad.is_empty(), "imports against the layer order:\n{}", bad.join("\n"));
}

#[test]
fn architecture_lists_the_same_layers() {
    let lib = std::fs::read_to_string(crate_dir().join("src/lib.rs")).expect("lib.rs");
    let doc = std::fs::read_to_string(crate_dir().join("../../ARCHITECTURE.md"))
        .expect("ARCHITECTURE.md at the workspace root");
    let (a, b) = (layer_list(&lib, "//! Layers, lowest first"), layer_list(&doc, "Layers, lowest first"));
    assert!(!a.is_empty(), "lib.rs has the layer list");
    assert_eq!(a, b, "lib.rs and ARCHITECTURE.md list the same layers in the same order");
}

#[test]
fn the_check_finds_an_upward_import() {
    let order: Vec<String> = ["geom", "sketch", "model"].map(String::from).to_vec();
    let roots = HashMap::from([("Model".to_string(), "model".to_string())]);
    let upward = "use crate::geom::EPS;\nuse crate::{model::Model, geom};\n";
    assert_eq!(
        violations("sketch", &code_outside_tests(upward), &order, &roots).len(),
        1,
        "a grouped upward import is found"
    );
    let root = "fn f(m: &crate::Model) {}\n";
    assert_eq!(
        violations("geom", &code_outside_tests(root), &order, &roots).len(),
        1,
        "a root re-export maps to its module"
    );
    let unknown = "use crate::nowhere::X;\n";
    assert_eq!(violations("model", unknown, &order, &roots).len(), 1, "a module missing from the list is reported");
    let fine = "use crate::geom; // crate::model in a comment\n/// [`crate::model::Model`]\n#[cfg(test)]\nmod tests {\n    use crate::model::Model;\n    fn g() { if true { } }\n}\nfn after() { crate::geom::x(); }\n";
    let code = code_outside_tests(fine);
    assert!(violations("sketch", &code, &order, &roots).is_empty(), "comments and test blocks are not imports: {code}");
    assert!(code.contains("fn after()"), "code after a test block is still read: {code}");
    assert_eq!(
        violations("sketch", "let s = \"//\"; crate::model::f();", &order, &roots).len(),
        1,
        "a // inside a string is no comment"
    );
    let declared = test_only_files(
        Path::new("/src/shape/mod.rs"),
        "mod real;\n#[cfg(test)]\nmod truncate_tests;\n#[cfg(test)]\nmod tests {\n}\n#[cfg(test)]\n#[path = \"real_tests.rs\"]\nmod tests;\n",
    );
    assert_eq!(
        declared,
        vec![PathBuf::from("/src/shape/truncate_tests.rs"), PathBuf::from("/src/shape/real_tests.rs")],
        "a test-only module file is found, an inline one and a real one are not"
    );
}
