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
    let json = common::last_json_line(&out);
    common::assert_fields(
        &json,
        &["distance_m", "max_sinkage_m", "mean_slip", "steps"],
        &["finite", "upright"],
    );
    // Exit 0 means a finite run that stayed upright.
    assert_eq!(json["finite"], true);
    assert_eq!(json["upright"], true);
}

#[test]
fn without_a_display_it_says_so_and_exits_2() {
    let out = std::process::Command::new(common::example("rover"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("rover runs");
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("no display") && stderr.contains("--headless"),
        "{stderr}"
    );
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
