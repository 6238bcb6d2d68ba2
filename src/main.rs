//! Native entry: the desktop window with no arguments, else the command line (src/cli.rs).

fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args: Vec<String> = std::env::args().skip(1).collect();
    // No command (or only --set flags) opens the window.
    match args.first().map(String::as_str) {
        None | Some("--set") => std::process::exit(gabor_lab::desktop::run(&args)),
        Some("window") => std::process::exit(gabor_lab::desktop::run(&args[1..])),
        _ => {}
    }
    // The commands render headless. Mesa's Vulkan device-select layer, which picks a display's
    // GPU, connects to the desktop session to do so and prints "XDG_RUNTIME_DIR is invalid or not
    // set" where there is none (and costs ~0.2 s); wgpu picks the adapter itself here, so the
    // layer is turned off unless the user set NODEVICE_SELECT.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: no other thread exists yet (the logger spawns none), so nothing reads the
        // environment while it changes.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
    std::process::exit(gabor_lab::cli::run(&args));
}
