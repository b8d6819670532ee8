//! The rover example as CI runs it: headless, it prints the documented JSON
//! line; bad flags exit 2.

mod common;

use std::process::Output;

fn run(args: &[&str]) -> Output {
    common::run_example("rover", args)
}

/// Over the whole scripted course (40 s: the firm bumps, the sand, the
/// ramp), the rocker-bogie's linkage keeps all six wheels down on at least
/// 0.95 of the steps, where the four-wheel rover, jointed straight to its
/// chassis, lifts a wheel on the firm clay's bumps (one run: 0.974
/// against 0.580).
#[test]
fn the_rocker_bogie_keeps_every_wheel_down_over_the_course() {
    let fraction = |vehicle| {
        let out = run(&["--headless", "--vehicle", vehicle]);
        assert!(out.status.success(), "{vehicle}");
        common::last_json_line(&out)["all_wheels_on_ground_fraction"]
            .as_f64()
            .unwrap()
    };
    let (rocker_bogie, four_wheel) = (fraction("rocker-bogie"), fraction("four-wheel"));
    assert!(rocker_bogie >= 0.95, "rocker-bogie {rocker_bogie}");
    assert!(four_wheel < 0.8, "four-wheel {four_wheel}");
}

#[test]
fn headless_course_prints_its_json_line() {
    let mut distances = Vec::new();
    for vehicle in ["rocker-bogie", "four-wheel", "raycast"] {
        let out = run(&["--headless", "--seconds", "12", "--vehicle", vehicle]);
        assert!(
            out.status.success(),
            "{vehicle}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let json = common::last_json_line(&out);
        common::assert_fields(
            &json,
            &[
                "distance_m",
                "max_sinkage_m",
                "mean_slip",
                "max_rut_depth_m",
                "rut_area_m2",
                "all_wheels_on_ground_fraction",
                "steps",
            ],
            &["finite", "upright"],
        );
        let on_ground = json["all_wheels_on_ground_fraction"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&on_ground), "{vehicle}: {on_ground}");
        // The soils remember the tracks by default.
        assert!(json["rut_area_m2"].as_f64().unwrap() > 0.0, "{vehicle}");
        // Exit 0 means a finite run that stayed upright.
        assert_eq!(json["finite"], true, "{vehicle}");
        assert_eq!(json["upright"], true, "{vehicle}");
        distances.push(json["distance_m"].as_f64().unwrap());
    }
    // The ray-cast twin has the four-wheel rover's masses, wheels and
    // motors: it drives the same course about as far.
    let [_, body, raycast] = distances[..] else {
        unreachable!()
    };
    assert!(
        (raycast - body).abs() < 0.1 * body,
        "the ray-cast twin drove {raycast} m, the rover {body} m"
    );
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
            (&["--vehicle", "boat"], "boat"),
            (&["--bogus"], "--bogus"),
        ],
    );
}

/// The soils keep the rover's tracks: the record's deepest rut holds most
/// of the deepest sinkage (the soil's rebound is a few percent; the record
/// also keeps the rover's settling before the course, which the sinkage
/// does not count), and the tracks cover at least half the four wheels'
/// width along the distance driven. With `--no-ruts` they keep none.
#[test]
fn the_json_line_reports_the_tracks() {
    let out = run(&[
        "--headless",
        "--seconds",
        "8",
        "--no-ruts",
        "--vehicle",
        "four-wheel",
    ]);
    assert!(out.status.success());
    let json = common::last_json_line(&out);
    assert_eq!(json["rut_area_m2"], 0.0, "{json:?}");
    assert_eq!(json["max_rut_depth_m"], 0.0, "{json:?}");
    let out = run(&["--headless", "--seconds", "8", "--vehicle", "four-wheel"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = common::last_json_line(&out);
    let number = |key: &str| json[key].as_f64().unwrap();
    let (depth, sinkage) = (number("max_rut_depth_m"), number("max_sinkage_m"));
    assert!(depth > 0.5 * sinkage && depth < 2.0 * sinkage, "{json:?}");
    // Four 0.25 m wide tracks, half of them at least.
    let area = number("rut_area_m2");
    assert!(area > 0.5 * 4.0 * 0.25 * number("distance_m"), "{json:?}");
}
