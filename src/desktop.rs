//! The desktop window (native): the same app as the browser's, in an eframe window.
//! `gabor-lab [window] [--set NAME=VALUE]...` starts it with those settings.

use crate::app::GaborApp;
use crate::app::shared::Shared;
use crate::app::state::AppState;

pub fn run(args: &[String]) -> i32 {
    let mut state = AppState::default();
    let mut messages = Vec::new();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match (arg.as_str(), it.next()) {
            ("--set", Some(pair)) => match pair.split_once('=') {
                Some((k, v)) => {
                    messages.extend(state.set(k, v).err().map(|e| format!("--set ignored: {e}")))
                }
                None => messages.push(format!("--set '{pair}' ignored: expected NAME=VALUE")),
            },
            _ => {
                eprintln!(
                    "gabor-lab: unknown argument '{arg}'\n\n{}",
                    crate::cli::USAGE
                );
                return 2;
            }
        }
    }
    let shared = Shared::new_handle(state, messages);
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("gabor-lab"),
        ..Default::default()
    };
    let result = eframe::run_native(
        "gabor-lab",
        options,
        Box::new(move |cc| Ok(Box::new(GaborApp::new(cc, shared)))),
    );
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("gabor-lab: could not open the window: {e}");
            1
        }
    }
}
