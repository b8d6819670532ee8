//! The rover benchmark's output format (its figures are measured, not
//! tested) and its bad flags.

mod common;

#[test]
fn prints_the_documented_csv() {
    for (vehicle, header) in [
        (
            "body",
            "rovers,steps,us_per_step_rigid,us_per_step_soil,ratio",
        ),
        (
            "raycast",
            "rovers,steps,us_per_step_rapier_raycast,us_per_step_soil_raycast,ratio",
        ),
    ] {
        let out = common::run_example(
            "rover_bench",
            &[
                "--vehicle",
                vehicle,
                "--rovers",
                "1,3",
                "--steps",
                "3",
                "--repeats",
                "1",
                "--warmup",
                "3",
            ],
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], header);
        assert_eq!(lines.len(), 3, "{text}");
        for (line, rovers) in lines[1..].iter().zip(["1", "3"]) {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), 5, "{line}");
            assert_eq!(fields[0], rovers);
            assert_eq!(fields[1], "3");
            let values: Vec<f64> = fields[2..].iter().map(|v| v.parse().unwrap()).collect();
            assert!(values.iter().all(|v| v.is_finite() && *v > 0.0), "{line}");
            assert!(
                (values[1] / values[0] - values[2]).abs() < 0.01 * values[2],
                "{line}"
            );
        }
    }
}

#[test]
fn bad_flags_exit_2() {
    common::assert_bad_input_exits_2(
        "rover_bench",
        &[
            (&["--rovers", "0"], "--rovers"),
            (&["--rovers", "1001"], "--rovers"),
            (&["--rovers", "ten"], "ten"),
            (&["--steps", "0"], "--steps"),
            (&["--stepping", "sideways"], "sideways"),
            (&["--vehicle", "boat"], "boat"),
            (&["--bogus"], "--bogus"),
        ],
    );
}
