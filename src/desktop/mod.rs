//! The desktop app (native): the same app as the browser's, in an eframe window.
//! `gabor-lab [window] [--set NAME=VALUE]... [--open FILE]` starts it with those settings (and
//! that model file).
//!
//! The window runs in a child process that this one watches (`supervise`): a lost GPU device
//! cannot be survived inside eframe (egui-wgpu panics on its next paint), so the window's process
//! ends, and a new one opens with the same settings and file, on a new device with every GPU
//! resource made again: the desktop's twin of the page starting a new instance on its canvas.

mod self_test;
mod window;

use crate::cli::WindowArgs;
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

/// Names the file where the window's process keeps its settings (set by `supervise`; its
/// presence makes the process the window).
const STATE_FILE_ENV: &str = "GABOR_LAB_WINDOW_STATE";
/// Why the last window closed, for the next one to say.
const RESTART_NOTE_ENV: &str = "GABOR_LAB_RESTART_NOTE";
/// The window's exit status when its device was lost.
const DEVICE_LOST_EXIT: i32 = 75;
/// A Rust program's exit status after a panic.
const PANIC_EXIT: i32 = 101;
/// More starts than this within a minute (a device lost again and again, a crash at every start)
/// end the app with a message instead of looping.
const MAX_STARTS_PER_MINUTE: usize = 4;

pub fn run(args: WindowArgs) -> i32 {
    match std::env::var_os(STATE_FILE_ENV) {
        Some(state_file) => window::run(args, PathBuf::from(state_file)),
        None => supervise(args),
    }
}

/// Why a window's process that ended so should open again: its device was lost, or it crashed.
fn restart_reason(status: std::process::ExitStatus) -> Option<String> {
    match status.code() {
        Some(DEVICE_LOST_EXIT) => return Some("its GPU device was lost".into()),
        Some(PANIC_EXIT) => return Some(format!("it stopped on an error ({status})")),
        _ => {}
    }
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        // SIGILL, SIGABRT, SIGBUS, SIGFPE, SIGSEGV: a crash (not a signal asking it to stop).
        if let Some(signal) = status.signal().filter(|s| [4, 6, 7, 8, 11].contains(s)) {
            return Some(format!("it crashed (signal {signal})"));
        }
    }
    None
}

/// Runs the window in a child process, and again with its last settings whenever it ends from a
/// lost device or a crash.
fn supervise(args: WindowArgs) -> i32 {
    let exe = match std::env::current_exe() {
        Ok(exe) => exe,
        Err(e) => {
            eprintln!("gabor-lab: cannot find its own program to open the window: {e}");
            return 1;
        }
    };
    let state_file =
        std::env::temp_dir().join(format!("gabor-lab-window-{}.txt", std::process::id()));
    let _ = std::fs::remove_file(&state_file);
    let mut child_args = args.to_args();
    let mut note = None;
    let mut starts: Vec<Instant> = Vec::new();
    let code = loop {
        starts.retain(|t| t.elapsed() < Duration::from_secs(60));
        starts.push(Instant::now());
        if starts.len() > MAX_STARTS_PER_MINUTE {
            eprintln!(
                "gabor-lab: the window closed {} times within a minute; not opening it again",
                starts.len() - 1
            );
            break 1;
        }
        let mut command = Command::new(&exe);
        command
            .arg("window")
            .args(&child_args)
            .env(STATE_FILE_ENV, &state_file);
        if let Some(note) = &note {
            command.env(RESTART_NOTE_ENV, note);
        }
        let status = match command.status() {
            Ok(status) => status,
            Err(e) => {
                eprintln!("gabor-lab: could not start the window's process: {e}");
                break 1;
            }
        };
        let Some(why) = restart_reason(status) else {
            // Closed by the user, a bad argument (2), no window to open (1), a signal to stop.
            break status.code().unwrap_or(1);
        };
        if !state_file.exists() {
            // It never drew a frame: starting it again would fail the same way.
            eprintln!("gabor-lab: the window closed before it opened ({status})");
            break 1;
        }
        eprintln!(
            "gabor-lab: the window closed because {why}; opening it again with the same settings"
        );
        child_args = WindowArgs {
            resume: Some(state_file.clone()),
            ..WindowArgs::default()
        }
        .to_args();
        note = Some(why);
    };
    let _ = std::fs::remove_file(&state_file);
    code
}

#[cfg(all(test, unix))]
mod tests {
    use super::restart_reason;
    use std::os::unix::process::ExitStatusExt;
    use std::process::ExitStatus;

    #[test]
    fn a_lost_device_or_a_crash_opens_the_window_again_and_nothing_else_does() {
        let exit = |code: i32| ExitStatus::from_raw(code << 8);
        let signal = ExitStatus::from_raw;
        let lost = restart_reason(exit(75)).expect("a lost device");
        assert!(lost.contains("GPU device was lost"), "{lost}");
        for crash in [exit(101), signal(11), signal(6)] {
            assert!(restart_reason(crash).is_some(), "{crash}");
        }
        // Closed, refused arguments, no window, interrupted, terminated, killed, hung up.
        for other in [
            exit(0),
            exit(1),
            exit(2),
            signal(2),
            signal(15),
            signal(9),
            signal(1),
        ] {
            assert_eq!(restart_reason(other), None, "{other}");
        }
    }
}
