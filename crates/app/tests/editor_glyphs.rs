//! The editor's labels use only glyphs of egui's default fonts (kittest has no others, and a
//! missing glyph would be drawn as a box). The characters checked are every non-ASCII character
//! inside a string literal of the editor's sources, so a new label is checked as it is written.
#![allow(clippy::unwrap_used)] // helpers outside #[test] functions unwrap too: this is test code

/// Every non-ASCII character between double quotes on the non-comment lines of `src/`.
fn label_characters() -> Vec<char> {
    fn walk(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    walk(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    let mut chars = Vec::new();
    for f in files {
        for line in std::fs::read_to_string(&f).unwrap().lines() {
            if line.trim_start().starts_with("//") {
                continue;
            }
            // The odd-numbered pieces between quotes are string contents (escaped quotes are
            // rare in labels and only shift which ASCII pieces are looked at).
            for (k, piece) in line.split('"').enumerate() {
                if k % 2 == 1 {
                    chars.extend(piece.chars().filter(|c| !c.is_ascii()));
                }
            }
        }
    }
    chars.sort_unstable();
    chars.dedup();
    chars
}

#[test]
fn glyphs() {
    let ctx = egui::Context::default();
    let mut out = ctx.run_ui(Default::default(), |_| {});
    out.textures_delta.clear();
    let chars = label_characters();
    // The sources do have such labels (γ, σ, °, ², …): an empty list would mean the scan broke.
    assert!(chars.len() >= 5, "only {chars:?} found");
    let mut missing = String::new();
    ctx.fonts_mut(|f| {
        for &c in &chars {
            if !f.has_glyph(&egui::FontId::proportional(12.0), c) {
                missing.push(c);
            }
        }
    });
    assert!(missing.is_empty(), "glyphs missing from egui's default fonts: {missing} (of {chars:?})");
}
