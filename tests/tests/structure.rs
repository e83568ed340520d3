//! The code's shape: no two files of a crate refer to each other (dependencies point one way), and
//! no source file — of any crate, the xtask or the page's scripts — grows past 400 lines without
//! saying why in its module doc.
#![allow(missing_docs, clippy::unwrap_used)]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// A file's module path inside its crate: `src/panel/mod.rs` → `panel`, `src/lib.rs` → ``.
fn module_of(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let parts: Vec<String> = rel.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
    let parts: Vec<&str> = parts.iter().map(String::as_str).filter(|p| *p != "mod").collect();
    if parts == ["lib"] || parts == ["main"] { String::new() } else { parts.join("::") }
}

/// The crate's modules that `text` names through `crate::…` or `super::…` (outside comments).
fn references(text: &str, module: &str, modules: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let parent = module.rsplit_once("::").map_or("", |(p, _)| p);
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        for (prefix, base) in [("crate::", ""), ("super::", parent)] {
            let mut rest = code;
            while let Some(i) = rest.find(prefix) {
                rest = &rest[i + prefix.len()..];
                let path: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
                let mut segments: Vec<&str> = if base.is_empty() { Vec::new() } else { base.split("::").collect() };
                segments.extend(path.split("::").filter(|s| !s.is_empty()));
                // The longest prefix that is a module of this crate.
                while !segments.is_empty() {
                    let candidate = segments.join("::");
                    if modules.contains(&candidate) {
                        out.insert(candidate);
                        break;
                    }
                    segments.pop();
                }
                if segments.is_empty() && prefix == "super::" {
                    out.insert(base.to_owned());
                }
            }
        }
    }
    out.remove(module);
    out
}

fn crate_sources() -> Vec<PathBuf> {
    let root = root();
    let mut srcs: Vec<PathBuf> =
        std::fs::read_dir(root.join("crate")).unwrap().map(|e| e.unwrap().path().join("src")).filter(|p| p.is_dir()).collect();
    srcs.push(root.join("xtask/src"));
    srcs.sort();
    srcs
}

#[test]
fn no_two_files_import_each_other() {
    let mut cycles = Vec::new();
    for src in crate_sources() {
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        let texts: BTreeMap<String, String> = files.iter().map(|f| (module_of(&src, f), std::fs::read_to_string(f).unwrap())).collect();
        let modules: BTreeSet<String> = texts.keys().cloned().collect();
        let refs: BTreeMap<&String, BTreeSet<String>> = texts.iter().map(|(m, t)| (m, references(t, m, &modules))).collect();
        for (a, ra) in &refs {
            for b in ra {
                if a.as_str() < b.as_str() && refs.get(b).is_some_and(|rb| rb.contains(a.as_str())) {
                    cycles.push(format!("{}: `{a}` <-> `{b}`", src.display()));
                }
            }
        }
    }
    assert!(cycles.is_empty(), "files that refer to each other:\n{}", cycles.join("\n"));
}

#[test]
fn the_checker_finds_a_cycle() {
    // The test above would pass vacuously if `references` found nothing: check it on a known pair.
    let modules: BTreeSet<String> = ["app", "panel", "panel::presets"].iter().map(|s| (*s).to_owned()).collect();
    assert_eq!(references("use crate::panel::presets::Section;", "app", &modules), ["panel::presets".to_owned()].into());
    assert_eq!(references("use super::Thing; // crate::app", "panel::presets", &modules), ["panel".to_owned()].into());
    assert!(references("// use crate::app;", "panel", &modules).is_empty());
}

/// The source files of every crate, the xtask and the page's own scripts (`web/*.js`,
/// `web/page/*.js`; tests,
/// vendored decoders and generated files aside) that are over 400 lines without saying why in
/// their module doc (`//!` in Rust, the leading `//` comment in JavaScript).
fn long_files() -> Vec<String> {
    let mut files = Vec::new();
    for src in crate_sources() {
        rust_files(&src, &mut files);
    }
    for dir in ["web", "web/page"] {
        for entry in std::fs::read_dir(root().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "js") {
                files.push(path);
            }
        }
    }
    let mut long = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let lines = text.lines().count();
        let doc = if f.extension().is_some_and(|e| e == "rs") { "//!" } else { "//" };
        if lines > 400 && !text.lines().take_while(|l| l.starts_with(doc)).any(|l| l.contains("longer than 400 lines because")) {
            long.push(format!("{} ({lines} lines)", f.display()));
        }
    }
    long
}

#[test]
fn source_files_stay_short_or_say_why() {
    let long = long_files();
    assert!(long.is_empty(), "source files over 400 lines without a reason in the module doc: {long:?}");
}

#[test]
fn the_length_rule_sees_every_crate_and_the_page() {
    // The rule above would pass vacuously if it looked at no files: it must see each place.
    let mut files = Vec::new();
    for src in crate_sources() {
        rust_files(&src, &mut files);
    }
    for place in
        ["crate/core/src", "crate/dynamics/src", "crate/scene/src", "crate/input/src", "crate/viewer/src", "crate/camsim/src", "xtask/src"]
    {
        assert!(files.iter().any(|f| f.starts_with(root().join(place))), "{place} is checked");
    }
    assert!(
        root().join("web/physcam.js").exists() && root().join("web/page/api.js").exists(),
        "the page's scripts are where the rule looks"
    );
}

/// The physics' transcendental calls in `text` outside its tests: `std`'s, which differ between
/// the native C library and wasm in the last bit (takes must replay to the bit on both).
fn std_transcendentals(text: &str) -> Vec<String> {
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let calls = [
        ".exp()",
        ".exp_m1()",
        ".sin()",
        ".cos()",
        ".sin_cos()",
        ".tan()",
        ".atan2(",
        ".atan()",
        ".asin()",
        ".acos()",
        ".ln()",
        ".ln_1p()",
        ".powf(",
        ".log10()",
        ".hypot(",
    ];
    code.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .filter(|l| calls.iter().any(|c| l.contains(c)))
        .map(|l| l.trim().to_owned())
        .collect()
}

#[test]
fn the_physics_uses_one_maths_library_on_every_target() {
    let src = root().join("crate/dynamics/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut found = Vec::new();
    for f in files {
        // schema.rs formats numbers for the README; math.rs wraps libm.
        if f.ends_with("schema.rs") || f.ends_with("math.rs") {
            continue;
        }
        for line in std_transcendentals(&std::fs::read_to_string(&f).unwrap()) {
            found.push(format!("{}: {line}", f.display()));
        }
    }
    assert!(found.is_empty(), "use crate::math (libm) instead of std's:\n{}", found.join("\n"));
    assert_eq!(
        std_transcendentals("let a = x.exp();\n#[cfg(test)]\nlet b = y.sin();"),
        vec!["let a = x.exp();"],
        "the checker finds a call"
    );
}
