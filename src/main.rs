//! Native entry: the desktop window with no arguments, else the command line (src/cli.rs).

fn main() {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() || args[0] == "window" {
        std::process::exit(gabor_lab::desktop::run(args.get(1..).unwrap_or_default()));
    }
    std::process::exit(gabor_lab::cli::run(&args));
}
