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

/// Runs example `name` with each of `cases`' arguments and checks that it
/// exits with code 2 and one line on stderr containing the case's needle.
pub fn assert_bad_input_exits_2(name: &str, cases: &[(&[&str], &str)]) {
    for (args, needle) in cases {
        let out = run_example(name, args);
        assert_eq!(out.status.code(), Some(2), "{name} {args:?}");
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{name} {args:?}: {stderr}"
        );
        assert!(stderr.contains(needle), "{name} {args:?}: {stderr}");
    }
}
