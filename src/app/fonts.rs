//! The fonts the app ships: egui's Ubuntu Light, cut down to the characters the app draws
//! (assets/fonts/UbuntuLightDerivativeGaborLab.ttf, made by scripts/subset_font.py: 77 kB of the
//! browser's download gzipped instead of the whole font's 171 kB), and egui's few icons, for
//! every family. egui's default set adds Hack for monospace text, 150 kB gzipped for one line (the
//! share link). tests/it/ui_glyphs.rs holds the fonts to every string the UI draws.

use egui::{FontData, FontDefinitions, FontFamily, FontTweak};
use std::sync::Arc;

/// Ubuntu Light derivative gabor-lab (Ubuntu Font Licence 1.0: assets/fonts/UFL.txt).
static UBUNTU_LIGHT_SUBSET: &[u8] =
    include_bytes!("../../assets/fonts/UbuntuLightDerivativeGaborLab.ttf");

pub fn definitions() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    fonts.font_data.insert(
        "Ubuntu-Light".to_owned(),
        Arc::new(FontData::from_static(UBUNTU_LIGHT_SUBSET)),
    );
    // The handful of icons egui's widgets draw (as egui's defaults tweak them).
    fonts.font_data.insert(
        "egui-icons".to_owned(),
        Arc::new(
            FontData::from_static(epaint_default_fonts::EGUI_ICONS).tweak(FontTweak {
                scale: 0.90,
                ..Default::default()
            }),
        ),
    );
    for family in [FontFamily::Proportional, FontFamily::Monospace] {
        fonts.families.insert(
            family,
            vec!["Ubuntu-Light".to_owned(), "egui-icons".to_owned()],
        );
    }
    fonts
}
