//! The editor's labels use only glyphs of egui's default fonts (kittest has no others, and a
//! missing glyph would be drawn as a box).
#[test]
fn glyphs() {
    let ctx = egui::Context::default();
    let mut out = ctx.run_ui(Default::default(), |_| {});
    out.textures_delta.clear();
    // Every non-ASCII character the editor shows.
    let chars = "·—γ–…•σ°ωτκβ×µ";
    let mut missing = String::new();
    ctx.fonts_mut(|f| {
        for c in chars.chars() {
            if !f.has_glyph(&egui::FontId::proportional(12.0), c) {
                missing.push(c);
            }
        }
    });
    assert!(missing.is_empty(), "missing: {missing}");
}
