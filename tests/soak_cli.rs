//! The soak run as CI runs it: three simulated minutes of random driving
//! on soils that remember stay finite and within the force limit, and
//! leave tracks; bad flags exit 2. The hour-long run is
//! `cargo run --release --example soak -- --minutes 60 --ruts`.

mod common;

#[test]
fn three_minutes_of_random_driving_stay_finite() {
    for vehicle in ["rocker-bogie", "four-wheel", "raycast"] {
        three_minutes_of(vehicle);
    }
}

fn three_minutes_of(vehicle: &str) {
    let out = common::run_example(
        "soak",
        &[
            "--minutes",
            "3",
            "--seed",
            "7",
            "--vehicle",
            vehicle,
            "--ruts",
        ],
    );
    assert!(
        out.status.success(),
        "{vehicle}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = common::last_json_line(&out);
    common::assert_fields(
        &json,
        &[
            "simulated_s",
            "steps",
            "commands",
            "respawns",
            "distance_m",
            "max_speed_mps",
            "max_sinkage_m",
            "max_slip",
            "max_normal_n",
            "clamped_wheel_steps",
            "first_minute_step_us",
            "last_minute_step_us",
            "max_rut_depth_m",
            "rut_area_m2",
            "record_bytes",
            "wall_s",
        ],
        &["finite"],
    );
    assert_eq!(json["finite"], true, "{vehicle}");
    assert!(
        json["record_bytes"].as_f64().unwrap() > 0.0,
        "{vehicle}: no tracks"
    );
    // 10800 steps of 1/60 s, summed in f32.
    let simulated = json["simulated_s"].as_f64().unwrap();
    assert!((simulated - 180.0).abs() < 1e-3, "simulated {simulated} s");
}

#[test]
fn bad_flags_exit_2() {
    common::assert_bad_input_exits_2(
        "soak",
        &[
            (&["--minutes", "0"], "--minutes"),
            (&["--minutes", "601"], "--minutes"),
            (&["--seed", "-3"], "-3"),
            (&["--vehicle", "boat"], "boat"),
            (&["--bogus"], "--bogus"),
        ],
    );
}
