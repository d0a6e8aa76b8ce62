//! The app's modules in layers: each may use only the modules before it in [`ORDER`]. The test
//! reads the sources, so a new `use` against the order fails here rather than growing a cycle;
//! a new module must be given its place. A module may be a folder (`tools/mod.rs` and a file per
//! submodule): its submodules take its place in the order and may use what it may use, and
//! each other.

/// Lowest first: the frame's order and the cameras' settings, plain storage and states, the
/// document and its messages, then input, the tools, the views, the kiosk, the panels and
/// redrawing.
const ORDER: &[&str] = &[
    "schedule",
    "camera",
    "gpu",
    "plain_screen",
    "store",
    "mode",
    "triangulate",
    "skin",
    "tiles",
    "folder",
    "doc",
    "keys",
    "opening",
    "card",
    "entities",
    "input",
    "gallery",
    "guide",
    "tools",
    "sketch",
    "preview",
    "backdrop",
    "kiosk",
    "kiosk_ui",
    "render",
    "partial",
    "share",
    "ui",
    "redraw",
    "floor",
];

/// The names a `use` list starting at `rest` gives at its top level: `a::B` gives `a`,
/// `{a, b::{C, D}}` gives `a` and `b`.
fn first_names(rest: &str) -> Vec<String> {
    let ident = |s: &str| -> String { s.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect() };
    let Some(group) = rest.strip_prefix('{') else { return vec![ident(rest)] };
    let (mut out, mut depth, mut start) = (vec![], 0, 0);
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                out.push(ident(&group[start..i]));
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(ident(&group[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    out.retain(|n| !n.is_empty());
    out
}

/// The crate's top-level modules a source file uses, outside comments and tests. `path` is the
/// file's module path (`["card"]` for `card.rs`, `["tools"]` for `tools/mod.rs`,
/// `["tools", "select"]` for `tools/select.rs`): `super::` climbs from it, `crate::` starts at
/// the root. A path that stays inside the file's own top-level module is not listed.
fn uses(src: &str, path: &[&str]) -> Vec<String> {
    let code = src.split("#[cfg(test)]").next().unwrap_or("");
    let mut out: Vec<String> = vec![];
    for line in code.lines().map(str::trim).filter(|l| !l.starts_with("//")) {
        for (i, _) in line.match_indices("crate::").chain(line.match_indices("super::")) {
            // The start of a path only, not the second `super` of `super::super::`.
            let before = line[..i].chars().next_back();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
                continue;
            }
            let mut rest = &line[i..];
            let level = if let Some(r) = rest.strip_prefix("crate::") {
                rest = r;
                0
            } else {
                let mut up = 0;
                while let Some(r) = rest.strip_prefix("super::") {
                    rest = r;
                    up += 1;
                }
                match path.len().checked_sub(up) {
                    Some(l) => l,
                    None => continue,
                }
            };
            if level > 0 {
                continue; // inside the file's own top-level module
            }
            for name in first_names(rest) {
                if name != path[0] && !out.contains(&name) {
                    out.push(name);
                }
            }
        }
    }
    out
}

/// What is wrong with the uses of the source file at module path `path` (empty: nothing).
fn violations(path: &[&str], src: &str) -> Vec<String> {
    let file = path.join("/");
    let Some(me) = ORDER.iter().position(|m| *m == path[0]) else {
        return vec![format!("{file}: {} has no place in layers::ORDER: give it one", path[0])];
    };
    uses(src, path)
        .into_iter()
        .filter_map(|used| {
            let them = ORDER.iter().position(|m| *m == used)?;
            (them > me).then(|| {
                format!(
                    "{file} uses {used}, which is not below {} in layers::ORDER ({used} is layer {them}, {} is layer {me})",
                    path[0], path[0]
                )
            })
        })
        .collect()
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let stem = |p: &std::path::Path| p.file_stem().and_then(|s| s.to_str()).map(str::to_string);
    // Every source file with its module path: top-level files, and the files of module folders.
    let mut files: Vec<(Vec<String>, std::path::PathBuf)> = vec![];
    for entry in std::fs::read_dir(&dir).expect("the app's sources") {
        let path = entry.expect("a source file").path();
        let Some(name) = stem(&path) else { continue };
        if path.is_dir() {
            for sub in std::fs::read_dir(&path).expect("a module folder") {
                let sub = sub.expect("a source file").path();
                let Some(s) = stem(&sub) else { continue };
                if sub.extension().is_some_and(|e| e == "rs") {
                    let p = if s == "mod" { vec![name.clone()] } else { vec![name.clone(), s] };
                    files.push((p, sub));
                }
            }
        } else if path.extension().is_some_and(|e| e == "rs") && name != "lib" && name != "layers" {
            files.push((vec![name], path));
        }
    }
    let mut seen: Vec<String> = vec![];
    let mut wrong = vec![];
    for (p, file) in &files {
        let src = std::fs::read_to_string(file).expect("readable");
        let p: Vec<&str> = p.iter().map(String::as_str).collect();
        wrong.extend(violations(&p, &src));
        if !seen.contains(&p[0].to_string()) {
            seen.push(p[0].to_string());
        }
    }
    assert!(wrong.is_empty(), "uses against the layers:\n{}", wrong.join("\n"));
    assert!(files.iter().any(|(p, _)| p.len() == 2), "the submodules of module folders are read too");
    assert_eq!(seen.len(), ORDER.len(), "every module in ORDER has a file, and only those: {seen:?}");
}

#[test]
fn the_reader_sees_uses_and_skips_comments_and_tests() {
    let src = "use super::doc::{Action};\n// super::ui in a comment\nfn f() { crate::keys::shortcut(a); }\nuse super::{mode, store::X};\n#[cfg(test)]\nmod t { use super::ui; }";
    assert_eq!(
        uses(src, &["card"]),
        vec!["doc", "keys", "mode", "store"],
        "four uses, not the comment's or the test's"
    );
    assert_eq!(
        uses("use super::super::{doc::{Doc, Edit}, input};", &["tools", "select"]),
        vec!["doc", "input"],
        "a nested group names its modules"
    );
}

#[test]
fn a_submodule_is_read_from_its_folder_and_held_to_its_modules_layer() {
    // In tools/select.rs `super::` is tools: its siblings and tools' own items are not uses.
    let src = "use super::{Ctx, dist};\nuse super::sketch::Near;\nuse crate::doc::Doc;\nuse crate::tools::Tool;";
    assert_eq!(uses(src, &["tools", "select"]), vec!["doc"], "only crate::doc leaves the tools module");
    assert!(violations(&["tools", "select"], src).is_empty(), "doc is below tools");
    // Two levels up is the crate: ui is above tools.
    let bad = "use super::super::ui::Panels;";
    assert_eq!(uses(bad, &["tools", "select"]), vec!["ui"], "super::super from a submodule is the crate");
    let v = violations(&["tools", "select"], bad);
    assert!(
        v.len() == 1 && v[0].starts_with("tools/select uses ui"),
        "a submodule may not use a layer above its module: {v:?}"
    );
    let v = violations(&["tools"], "use crate::preview::Cameras;");
    assert_eq!(v.len(), 1, "tools/mod.rs may not use preview either: {v:?}");
    assert_eq!(violations(&["widgets", "knob"], "").len(), 1, "a folder without a place in ORDER is refused");
}
