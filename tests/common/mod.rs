//! Running the workspace's examples from its integration tests.

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The built example `name`: integration tests live in
/// target/<profile>/deps, and cargo builds the examples next door before
/// running them (unless a `--test` filter leaves them out).
pub fn example(name: &str) -> PathBuf {
    let mut path = std::env::current_exe().unwrap();
    path.pop();
    path.pop();
    path.join("examples").join(name)
}

/// Runs example `name` with `args`.
pub fn run_example(name: &str, args: &[&str]) -> Output {
    Command::new(example(name))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{name} runs: {e}"))
}
