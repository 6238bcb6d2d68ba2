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
    std::process::exit(gabor_lab::cli::run(&args));
}
