//! The command line as a user runs it: renders and their raw layout (`render`), the presets
//! (`presets`), and noise by example (`by_example`).

mod by_example;
mod presets;
mod render;
