//! The soak run as CI runs it: three simulated minutes of random driving
//! stay finite and within the force limit; bad flags exit 2. The hour-long
//! run is `cargo run --release --example soak -- --minutes 60`.

mod common;

#[test]
fn three_minutes_of_random_driving_stay_finite() {
    let out = common::run_example("soak", &["--minutes", "3", "--seed", "7"]);
    let line = String::from_utf8(out.stdout).unwrap();
    assert!(
        out.status.success(),
        "{line} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    for key in [
        "simulated_s",
        "commands",
        "respawns",
        "max_speed_mps",
        "max_sinkage_m",
        "max_slip",
        "max_normal_n",
        "finite",
    ] {
        assert!(line.contains(&format!("\"{key}\":")), "{key} in {line}");
    }
    assert!(line.contains("\"finite\":true"), "{line}");
    assert!(line.contains("\"simulated_s\":180"), "{line}");
}

#[test]
fn bad_flags_exit_2() {
    common::assert_bad_input_exits_2(
        "soak",
        &[
            (&["--minutes", "0"], "--minutes"),
            (&["--minutes", "601"], "--minutes"),
            (&["--seed", "-3"], "-3"),
            (&["--bogus"], "--bogus"),
        ],
    );
}
