//! The app's modules in layers: each may use only the modules before it in [`ORDER`] (and the
//! crate root's `AppSet`). The test reads the sources, so a new `use` against the order fails
//! here rather than growing a cycle; a new module must be given its place.

/// Lowest first: plain storage and states, the document and its messages, then input, the
/// tools, the views, the kiosk and the panels.
const ORDER: &[&str] = &[
    "gpu",
    "plain_screen",
    "store",
    "mode",
    "triangulate",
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
    "kiosk",
    "kiosk_ui",
    "render",
    "partial",
    "share",
    "ui",
    "floor",
];

/// The modules a source file uses (`super::m` or `crate::m`), outside comments and tests.
fn uses(src: &str) -> Vec<String> {
    let code = src.split("#[cfg(test)]").next().unwrap_or("");
    let mut out = vec![];
    for line in code.lines().map(str::trim).filter(|l| !l.starts_with("//")) {
        for prefix in ["super::", "crate::"] {
            for (i, _) in line.match_indices(prefix) {
                let rest = &line[i + prefix.len()..];
                // `super::{a, b::C}` names several.
                let names: Vec<&str> = match rest.strip_prefix('{') {
                    Some(group) => group.split('}').next().unwrap_or("").split(',').collect(),
                    None => vec![rest],
                };
                for n in names {
                    let name: String = n.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                    if !name.is_empty() && !out.contains(&name) {
                        out.push(name);
                    }
                }
            }
        }
    }
    out
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).expect("the app's sources") {
        let path = entry.expect("a source file").path();
        let Some(name) = path.file_stem().and_then(|s| s.to_str()) else { continue };
        if path.extension().is_none_or(|e| e != "rs") || name == "lib" || name == "layers" {
            continue;
        }
        let Some(me) = ORDER.iter().position(|m| *m == name) else {
            panic!("crates/app/src/{name}.rs has no place in layers::ORDER: give it one");
        };
        seen += 1;
        let src = std::fs::read_to_string(&path).expect("readable");
        for used in uses(&src) {
            if let Some(them) = ORDER.iter().position(|m| *m == used) {
                assert!(
                    them < me,
                    "{name} uses {used}, which is not below it in layers::ORDER ({used} is layer {them}, {name} is layer {me})"
                );
            }
        }
    }
    assert_eq!(seen, ORDER.len(), "every module in ORDER has a file");
}

#[test]
fn the_reader_sees_uses_and_skips_comments_and_tests() {
    let src = "use super::doc::{Action};\n// super::ui in a comment\nfn f() { crate::keys::shortcut(a); }\nuse super::{mode, store::X};\n#[cfg(test)]\nmod t { use super::ui; }";
    assert_eq!(uses(src), vec!["doc", "keys", "mode", "store"], "four uses, not the comment's or the test's");
}
