//! The command line (native only), parsed by clap: the desktop window by default, `render` an
//! image to PNG and raw f32, `sample` Bridson's sampler, `bench` the CPU and GPU. Every command
//! has its `--help`; a bad flag or value exits with status 2 and a message naming what is allowed
//! (a mistyped command gets the one meant). The settings' names and allowed values come from the
//! one table the URL and the panel use (`AppState::set`).

mod bench;
mod bench_plane;
mod fit;
mod render;
mod sample;

pub use render::{MAX_PARAMS_BYTES, parse_params};

use crate::app::state::{AppState, DISPLAY_NAMES};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// The whole command line.
#[derive(Parser, Debug)]
#[command(
    name = "gabor-lab",
    version,
    about = "An interactive laboratory for procedural Gabor noise: the desktop app (no command), \
             and headless rendering, sampling and benchmarks.",
    after_help = "`gabor-lab --help` lists every setting's name and allowed values.",
    after_long_help = settings_help(),
    // A flag given twice takes its last value (but --set, which gathers all).
    args_override_self = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The window's settings and model file, when there is no command.
    #[command(flatten)]
    pub window: WindowArgs,
}

/// What the desktop window opens with.
#[derive(Args, Debug, Default, Clone, PartialEq)]
pub struct WindowArgs {
    /// A setting, as in the page's URL (its names below); repeatable. A bad one is reported in
    /// the window and skipped.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// A model file (.glb, or .gltf with its buffers) to show in the surface view.
    #[arg(long, value_name = "FILE")]
    pub open: Option<PathBuf>,
    /// The last window's state file (given by the watcher when it opens the window again).
    #[arg(long, value_name = "FILE", hide = true)]
    pub resume: Option<PathBuf>,
}

impl WindowArgs {
    /// The arguments that give these back (for the window's own process).
    pub fn to_args(&self) -> Vec<String> {
        let mut args = Vec::new();
        for pair in &self.set {
            args.extend(["--set".to_string(), pair.clone()]);
        }
        for (flag, path) in [("--open", &self.open), ("--resume", &self.resume)] {
            if let Some(path) = path {
                args.extend([flag.to_string(), path.display().to_string()]);
            }
        }
        args
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Opens the desktop window (what no command does).
    Window(WindowArgs),
    /// Renders the plane or a surface to a PNG and, with --raw, the raw values as f32.
    Render(render::RenderArgs),
    /// Runs Bridson's Poisson-disk sampler in a box; writes the samples as f32 x, y, z triples.
    Sample(sample::SampleArgs),
    /// Prints the benchmarks' figures (the 2D noise by default).
    Bench(bench::BenchArgs),
    /// Fits a photograph's power spectrum by a table of lobes (Gabor noise by example); writes a
    /// --params file and prints one JSON line (lobes, residual, seconds).
    Fit(fit::FitArgs),
}

/// How a command failed: bad usage (exit 2) or a failure while running (exit 1).
#[derive(Debug)]
pub enum CliError {
    Usage(String),
    Failed(String),
}

impl CliError {
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Usage(m) => write!(f, "{m}\n(`gabor-lab --help` for the usage)"),
            CliError::Failed(m) => write!(f, "{m}"),
        }
    }
}

fn usage(message: impl Into<String>) -> CliError {
    CliError::Usage(message.into())
}

/// Parses the command line (without the program's name); on a bad one, or `--help`, what to
/// print and the exit status.
pub fn parse(args: &[String]) -> Result<Cli, (String, i32)> {
    let program = std::iter::once("gabor-lab".to_string());
    Cli::try_parse_from(program.chain(args.iter().cloned())).map_err(|e| {
        let text = e.render().to_string();
        (text, if e.use_stderr() { 2 } else { 0 })
    })
}

/// Runs a command (not the window); returns the process exit code.
pub fn run(command: Command) -> i32 {
    let result = match command {
        Command::Render(args) => render::run(args),
        Command::Sample(args) => sample::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Fit(args) => fit::run(args),
        Command::Window(_) => Err(CliError::Failed(
            "the window is not a headless command".into(),
        )),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("gabor-lab: {e}");
            e.exit_code()
        }
    }
}

/// What `value` may be for the setting `name`, in the words its refusal uses (the one table: a
/// probe the setter refuses, so the help cannot drift from the check).
pub fn allowed_values(name: &str) -> String {
    let mut state = AppState::default();
    match state.set(name, "\u{1}") {
        Err(e) => match e.message.rsplit_once("allowed") {
            Some((_, allowed)) => allowed.trim_start_matches([':', ' ']).to_string(),
            None => e.message,
        },
        Ok(()) => "any value".to_string(),
    }
}

/// Every setting's name and allowed values, for `--help`.
pub fn settings_help() -> String {
    let mut text = String::from(
        "Settings (--set NAME=VALUE; the same names as the page's URL, the panel's tooltips, JSON \
         --params and gaborLab.set):\n",
    );
    for name in crate::noise::params::NAMES
        .iter()
        .chain(DISPLAY_NAMES.iter())
    {
        text.push_str(&format!("  {name:<14} {}\n", allowed_values(name)));
    }
    text.push_str(
        "\nMeshes (render --mesh): icosphere, torus, cube, square, bunny, metaballs (at --set \
         time=T, resolution=N), or a .glb / .gltf file; method=uv needs texture coordinates (the \
         first four, or a file's TEXCOORD_0).",
    );
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_setting_has_its_allowed_values_in_the_help() {
        let help = settings_help();
        for name in crate::noise::params::NAMES
            .iter()
            .chain(DISPLAY_NAMES.iter())
        {
            let allowed = allowed_values(name);
            assert!(!allowed.is_empty() && allowed != "any value", "{name}");
            assert!(help.contains(&format!("  {name:<14} {allowed}")), "{name}");
        }
        assert_eq!(
            allowed_values("kernel"),
            "gabor, isotropic, cosine, anisotropic"
        );
        assert_eq!(allowed_values("method"), "setup-free, solid, uv");
    }

    #[test]
    fn every_command_has_its_help_and_bad_ones_exit_2() {
        for command in ["render", "sample", "bench", "fit", "window"] {
            let (text, code) = parse(&[command.to_string(), "--help".to_string()]).unwrap_err();
            assert_eq!(code, 0, "{command}");
            assert!(text.contains("Usage: gabor-lab"), "{command}: {text}");
        }
        let (text, code) = parse(&["rendr".to_string()]).unwrap_err();
        assert_eq!(code, 2);
        assert!(text.contains("'render'"), "{text}");
        let args = ["bench", "polygonize", "--bogus", "flag"].map(String::from);
        let (text, code) = parse(&args).unwrap_err();
        assert_eq!(code, 2);
        assert!(text.contains("--bogus"), "{text}");
        let args = ["--set", "a=0.03", "--set", "kernel=cosine"].map(String::from);
        let window = parse(&args).unwrap();
        assert!(window.command.is_none());
        assert_eq!(window.window.set, ["a=0.03", "kernel=cosine"]);
        assert_eq!(
            parse(&window.window.to_args()).unwrap().window,
            window.window
        );
    }
}
