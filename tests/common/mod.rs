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

/// The JSON object on the last line of `out`'s stdout.
pub fn last_json_line(out: &Output) -> serde_json::Map<String, serde_json::Value> {
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().last().expect("a JSON line on stdout");
    match serde_json::from_str(line) {
        Ok(serde_json::Value::Object(map)) => map,
        other => panic!("not a JSON object: {line} ({other:?})"),
    }
}

/// Asserts that `object` has exactly `keys`, each a finite number, except
/// `booleans`, which are booleans.
pub fn assert_fields(
    object: &serde_json::Map<String, serde_json::Value>,
    numbers: &[&str],
    booleans: &[&str],
) {
    let mut expected: Vec<&str> = numbers.iter().chain(booleans).copied().collect();
    expected.sort_unstable();
    let mut got: Vec<&str> = object.keys().map(String::as_str).collect();
    got.sort_unstable();
    assert_eq!(got, expected, "{object:?}");
    for key in numbers {
        assert!(
            object[*key].as_f64().is_some_and(f64::is_finite),
            "{key}: {}",
            object[*key]
        );
    }
    for key in booleans {
        assert!(object[*key].is_boolean(), "{key}: {}", object[*key]);
    }
}
