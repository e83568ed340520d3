//! The viewer's text font is a subset of Ubuntu Light (`crate/viewer/assets/README.md`): every
//! character physcam's own text uses that the full font has, the subset has too.
#![allow(missing_docs, clippy::unwrap_used)]

use std::path::Path;

fn sources(dir: &Path, out: &mut String) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let p = entry.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push_str(&std::fs::read_to_string(&p).unwrap());
        }
    }
}

/// The Rust sources whose text the viewer can show.
fn physcam_sources(root: &Path) -> String {
    let mut text = String::new();
    for c in ["crate/viewer/src", "crate/core/src", "crate/dynamics/src", "crate/input/src", "crate/scene/src"] {
        sources(&root.join(c), &mut text);
    }
    text
}

#[test]
fn the_font_subset_covers_what_physcam_writes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = physcam_sources(&root);
    let subset_bytes = std::fs::read(root.join("crate/viewer/assets/Ubuntu-Light-subset.ttf")).unwrap();
    let subset = ttf_parser::Face::parse(&subset_bytes, 0).unwrap();
    let full = ttf_parser::Face::parse(epaint_default_fonts::UBUNTU_LIGHT, 0).unwrap();
    let mut used: Vec<char> = text.chars().filter(|c| !c.is_control()).collect();
    used.sort_unstable();
    used.dedup();
    assert!(used.len() > 95, "{} characters", used.len());
    let lost: Vec<char> = used.iter().copied().filter(|&c| full.glyph_index(c).is_some() && subset.glyph_index(c).is_none()).collect();
    assert!(lost.is_empty(), "characters the subset lost: {lost:?}");
    // And the scripts a user's names and lessons commonly use.
    for c in ['é', 'ß', 'ł', 'ő', 'Ж', 'λ', 'ệ', '€', '→', '≤'] {
        assert_eq!(subset.glyph_index(c).is_some(), full.glyph_index(c).is_some(), "{c}");
    }
}

/// The characters of `text` outside comments: the text a user can see (strings, labels).
fn outside_comments(text: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .map(|l| l.split_once(" // ").map_or(l, |(code, _)| code))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_character_the_viewer_writes_has_a_glyph_in_a_bundled_font() {
    // A character no bundled font has is drawn by eframe's canvas fallback in a browser (several
    // ms the first time, in the browser's own style) and as a box natively.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = physcam_sources(&root);
    let fonts: Vec<Vec<u8>> = ["Ubuntu-Light-subset.ttf", "DejaVuSans-symbols.ttf"]
        .iter()
        .map(|f| std::fs::read(root.join("crate/viewer/assets").join(f)).unwrap())
        .chain([epaint_default_fonts::EGUI_ICONS.to_vec()])
        .collect();
    let faces: Vec<ttf_parser::Face<'_>> = fonts.iter().map(|b| ttf_parser::Face::parse(b, 0).unwrap()).collect();
    let mut shown: Vec<char> = outside_comments(&text).chars().filter(|c| !c.is_control() && !c.is_whitespace()).collect();
    shown.sort_unstable();
    shown.dedup();
    assert!(shown.contains(&'●') && shown.contains(&'a'), "the scan found the viewer's strings");
    let missing: Vec<char> = shown.into_iter().filter(|&c| faces.iter().all(|f| f.glyph_index(c).is_none())).collect();
    assert!(missing.is_empty(), "characters no bundled font draws: {missing:?}");
}
