//! Every character the UI's strings use is in the fonts the app ships (src/app/fonts.rs). A missing one is drawn by
//! eframe's browser fallback, which reads each glyph back from a 2D canvas: on a software GPU
//! (SwiftShader) the first frame of the plane mode's panel took 2.4 s for "◀" and "☰".

use egui::epaint::text::{Fonts, TextOptions};
use egui::{FontFamily, FontId};
use std::path::Path;

/// The string literals of a Rust source (comments skipped; escapes kept as written, which are
/// ASCII).
fn string_literals(source: &str) -> Vec<String> {
    let mut literals = Vec::new();
    let mut chars = source.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '/' if chars.peek() == Some(&'/') => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        break;
                    }
                }
            }
            // A char literal such as '"' would start a string: skip quoted chars.
            '\'' => {
                let mut rest = chars.clone();
                let (a, b) = (rest.next(), rest.next());
                if a == Some('\\') || b == Some('\'') {
                    while let Some(c) = chars.next() {
                        if c == '\\' {
                            chars.next();
                        } else if c == '\'' {
                            break;
                        }
                    }
                }
            }
            '"' => {
                let mut literal = String::new();
                while let Some(c) = chars.next() {
                    match c {
                        '\\' => {
                            chars.next();
                        }
                        '"' => break,
                        c => literal.push(c),
                    }
                }
                literals.push(literal);
            }
            _ => {}
        }
    }
    literals
}

#[test]
fn every_character_of_the_ui_is_in_the_shipped_fonts() {
    let mut fonts = Fonts::new(TextOptions::default(), gabor_lab::app::fonts::definitions());
    let mut missing = Vec::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = 0;
    // The folders and their subfolders (src/noise/surface holds messages too).
    let mut folders = vec![root.join("src/app"), root.join("src/noise")];
    while let Some(dir) = folders.pop() {
        for entry in std::fs::read_dir(&dir).expect("a source folder") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                folders.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            files += 1;
            let source = std::fs::read_to_string(&path).expect("a source file");
            for literal in string_literals(&source) {
                for c in literal.chars().filter(|c| !c.is_ascii()) {
                    // The link is monospace; everything else is proportional.
                    let font = FontId::new(14.0, FontFamily::Proportional);
                    if !fonts.has_glyph(&font, c) {
                        missing.push(format!(
                            "{c:?} (U+{:04X}) in {}: {literal:?}",
                            c as u32,
                            path.display()
                        ));
                    }
                }
            }
        }
    }
    assert!(files > 10, "only {files} source files were read");
    // The scanner itself: a literal with a missing glyph is found.
    assert_eq!(
        string_literals("// \"x\"\nlet c = '\"'; ui.button(\"◀ a\")"),
        vec!["◀ a"]
    );
    assert!(!fonts.has_glyph(&FontId::proportional(14.0), '◀'));
    assert!(
        missing.is_empty(),
        "characters the fonts lack:\n{}",
        missing.join("\n")
    );
}
