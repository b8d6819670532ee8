//! What the workspace's examples, tests and benchmarks share, free of Bevy:
//! one-line command-line failures, PNG plots, the paper's single-wheel rig
//! and its runs, the four-wheel and the rocker-bogie rover in plain Rapier, the demo terrain,
//! the measured-wheel files and a Rapier world stepped through the plugin. Not a public API
//! (`publish = false`).

pub mod car;
pub mod multipass;
pub mod plot;
pub mod rig;
pub mod rocker_bogie;
pub mod rover;
pub mod single_wheel;
pub mod terrain;
pub mod validation;
pub mod world;

use std::fmt::Display;
use std::process::ExitCode;

/// Prints `program: message` on one line to stderr and gives exit code 2,
/// the code every example uses for bad input.
pub fn fail(program: &str, message: impl Display) -> ExitCode {
    let text = message.to_string();
    let line = text.lines().map(str::trim).collect::<Vec<_>>().join(" ");
    eprintln!("{program}: {line}");
    ExitCode::from(2)
}

/// Parses the command line with clap, turning every parse error into a
/// one-line message and exit code 2; `--help` prints and exits 0.
pub fn parse_args<T: clap::Parser>(program: &str) -> Result<T, ExitCode> {
    T::try_parse().map_err(|err| {
        use clap::error::ErrorKind;
        match err.kind() {
            ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                let _ = err.print();
                ExitCode::SUCCESS
            }
            _ => {
                // clap names a missing argument on the lines after the
                // first; the usage and help hints that follow are noise.
                let text = err.to_string();
                let message: Vec<&str> = text
                    .lines()
                    .map(str::trim)
                    .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more"))
                    .filter(|l| !l.is_empty())
                    .collect();
                let message = message.join(" ");
                fail(program, message.trim_start_matches("error: "))
            }
        }
    })
}

/// The body of an example's `main`: parses the command line as `T`, runs
/// `run` on it, and turns its error into one line and exit code 2.
pub fn run_cli<T: clap::Parser>(
    program: &str,
    run: impl FnOnce(&T) -> Result<(), String>,
) -> ExitCode {
    match parse_args::<T>(program).map(|args| run(&args)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(message)) => fail(program, message),
        Err(code) => code,
    }
}
