//! Native entry: the desktop window with no command, else the command line (src/cli).

fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cli = match gabor_lab::cli::parse(&args) {
        Ok(cli) => cli,
        Err((text, code)) => {
            // --help and --version go to stdout; a bad command line to stderr with status 2.
            if code == 0 {
                print!("{text}");
            } else {
                eprint!("{text}");
            }
            std::process::exit(code);
        }
    };
    let command = match cli.command {
        None => std::process::exit(gabor_lab::desktop::run(cli.window)),
        Some(gabor_lab::cli::Command::Window(window)) => {
            std::process::exit(gabor_lab::desktop::run(window))
        }
        Some(command) => command,
    };
    // The commands render headless. Mesa's Vulkan device-select layer, which picks a display's
    // GPU, connects to the desktop session to do so and prints "XDG_RUNTIME_DIR is invalid or not
    // set" where there is none (and costs ~0.2 s); wgpu picks the adapter itself here, so the
    // layer is turned off unless the user set NODEVICE_SELECT.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: no other thread exists yet (the logger and the parser spawn none), so nothing
        // reads the environment while it changes.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
    std::process::exit(gabor_lab::cli::run(command));
}
