//! The fonts the app ships: egui's Ubuntu Light and its few icons, for every family. egui's
//! default set adds Hack for monospace text, 150 KB of the browser's download (gzipped) for one
//! line (the share link); without it the WASM module stays under 2.5 MB.

use egui::{FontData, FontDefinitions, FontFamily, FontTweak};
use std::sync::Arc;

pub fn definitions() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    fonts.font_data.insert(
        "Ubuntu-Light".to_owned(),
        Arc::new(FontData::from_static(epaint_default_fonts::UBUNTU_LIGHT)),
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
