//! The rover example as CI runs it: headless, it prints the documented JSON
//! line; bad flags exit 2.

mod common;

use std::process::Output;

fn run(args: &[&str]) -> Output {
    common::run_example("rover", args)
}

#[test]
fn headless_course_prints_its_json_line() {
    let out = run(&["--headless", "--seconds", "12"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let line = text.lines().last().unwrap();
    for key in [
        "distance_m",
        "max_sinkage_m",
        "mean_slip",
        "finite",
        "upright",
        "steps",
    ] {
        assert!(line.contains(&format!("\"{key}\":")), "{key} in {line}");
    }
    assert!(
        line.contains("\"finite\":true") && line.contains("\"upright\":true"),
        "{line}"
    );
    let distance: f64 = line
        .split("\"distance_m\":")
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(distance > 10.0, "drove {distance} m in 12 s");
}

#[test]
fn bad_flags_exit_2() {
    common::assert_bad_input_exits_2(
        "rover",
        &[
            (&["--headless", "--seconds", "-1"], "--seconds"),
            (&["--frames", "0"], "--frames"),
            (&["--bogus"], "--bogus"),
        ],
    );
}
