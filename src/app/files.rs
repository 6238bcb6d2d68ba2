//! The window's and the page's ways in for files and full screen: the file dialog, a dropped
//! file, and the full-screen toggle.

use super::*;

/// Full screen: the canvas in the browser (the page's fullscreen API), the window on the desktop.
pub(super) fn toggle_fullscreen(ctx: &egui::Context, shared: &SharedHandle) {
    #[cfg(target_arch = "wasm32")]
    {
        let _ = ctx;
        let document = web_sys::window().and_then(|w| w.document());
        if let Some(document) = document {
            if document.fullscreen_element().is_some() {
                document.exit_fullscreen();
            } else if let Some(canvas) = shared.borrow().canvas.clone()
                && canvas.request_fullscreen().is_err()
            {
                shared.borrow_mut().report(
                    "This page may not go full screen (an iframe needs allow=\"fullscreen\").",
                );
            }
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = shared;
        let fullscreen = ctx.input(|i| i.viewport().fullscreen.unwrap_or(false));
        ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(!fullscreen));
    }
}

/// "Open file…" and "Open an image…": the page's file picker in the browser (index.html's
/// `gaborLabOpenFile`, which calls `loadFile`), a native file dialog on the desktop.
pub(super) fn open_file_dialog(shared: &SharedHandle) {
    #[cfg(target_arch = "wasm32")]
    {
        let opened = web_sys::window()
            .and_then(|w| js_sys::Reflect::get(&w, &"gaborLabOpenFile".into()).ok())
            .and_then(|f| wasm_bindgen::JsCast::dyn_into::<js_sys::Function>(f).ok())
            .map(|f| f.call0(&wasm_bindgen::JsValue::NULL));
        if opened.is_none() {
            shared.borrow_mut().report(
                "This page has no file picker; drop a .glb, PNG or JPEG file on the view instead.",
            );
        }
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        let picked = rfd::FileDialog::new()
            .add_filter(
                "glTF models and images",
                &["glb", "gltf", "png", "jpg", "jpeg"],
            )
            .pick_file();
        if let Some(path) = picked {
            queue_file(shared, &path);
        }
    }
}

/// Queues a file on disk (it is read on the loading or fitting thread, not in a frame): an image
/// (by its name) to fit, else a model to show.
#[cfg(not(target_arch = "wasm32"))]
pub(crate) fn queue_file(shared: &SharedHandle, path: &std::path::Path) {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let mut shared = shared.borrow_mut();
    if crate::jobs::fit::is_image(name.as_deref().unwrap_or(""), None) {
        shared.pending_example = Some(crate::jobs::fit::ExampleFile::from_path(path));
    } else {
        shared.pending_mesh = Some(MeshFile::from_path(path));
    }
}

/// Hands a file dropped on the window to `pending_mesh` or `pending_example`: at once on the
/// desktop, once the browser has read it on the web.
pub(super) fn take_dropped_file(ui: &egui::Ui, shared: &SharedHandle) {
    let Some(file) = ui.input(|i| i.raw.dropped_files.first().cloned()) else {
        return;
    };
    #[cfg(not(target_arch = "wasm32"))]
    queue_file(shared, file.path());
    #[cfg(target_arch = "wasm32")]
    {
        let name = file.path().file_name().map_or_else(
            || "dropped file".into(),
            |n| n.to_string_lossy().into_owned(),
        );
        let shared = shared.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let read = file.bytes_async().await;
            let mut shared = shared.borrow_mut();
            let limit = crate::mesh::MAX_FILE_BYTES;
            match read {
                Ok(bytes) if bytes.len() as u64 > limit => shared.report(format!(
                    "{name} not loaded: it has {} bytes, more than the limit of {limit} for a file",
                    bytes.len()
                )),
                Ok(bytes) => shared.take_file(name, bytes),
                Err(e) => shared.report(format!("{name} could not be read: {e}")),
            }
            shared.request_repaint();
        });
    }
}
