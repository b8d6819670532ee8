//! The single_wheel example's command line: its JSON line, CSV, figures
//! and exit codes. The physics of its runs (the paper's section 4) is
//! checked in `tests/paper_section4.rs`, on the same rig.

mod common;

use std::process::Output;

fn run(args: &[&str]) -> Output {
    common::run_example("single_wheel", args)
}

const NUMBERS: [&str; 8] = [
    "slip",
    "omega_rad_s",
    "vx_m_s",
    "sinkage_m",
    "fn_n",
    "ft_n",
    "fc_n",
    "trr_nm",
];

#[test]
fn a_run_ends_with_its_json_line() {
    for model in ["wong-reece", "cone-index-force", "cone-index-torque"] {
        let out = run(&[
            "--scenario",
            "steady",
            "--model",
            model,
            "--duration",
            "0.5",
        ]);
        assert!(
            out.status.success(),
            "{model}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut json = common::last_json_line(&out);
        let bn = json.remove("bn").expect("bn");
        // The mobility number exists for the cone-index model only.
        assert_eq!(bn.is_null(), model == "wong-reece", "{model}: bn {bn}");
        if !bn.is_null() {
            assert!(bn.as_f64().is_some_and(f64::is_finite), "{model}: bn {bn}");
        }
        common::assert_fields(&json, &NUMBERS, &["stable"]);
    }
}

#[test]
fn undamped_explicit_run_is_reported_unstable_and_exits_0() {
    let out = run(&["--mode", "explicit", "--dt", "0.016"]);
    assert!(out.status.success());
    assert_eq!(common::last_json_line(&out)["stable"], false);
    let damped = run(&["--mode", "explicit", "--damping", "0.1", "--dt", "0.016"]);
    assert_eq!(common::last_json_line(&damped)["stable"], true);
}

#[test]
fn csv_has_one_row_per_step_and_figures_are_written() {
    let dir = std::env::temp_dir().join(format!("single_wheel_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let out = run(&[
        "--duration",
        "0.5",
        "--dt",
        "0.01",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with(
            "time_s,vx_m_s,vz_m_s,omega_rad_s,slip,sinkage_m,fn_desired_n,fn_applied_n"
        )
    );
    assert_eq!(lines.count(), 50);
    let figures = dir.join("figures");
    let out = run(&["--figures", figures.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in ["fig3.png", "fig4.png", "fig5.png", "fig6.png", "fig7.png"] {
        let bytes = std::fs::read(figures.join(name)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{name}");
    }
    let summary = std::fs::read_to_string(figures.join("summary.md")).unwrap();
    assert_eq!(
        summary
            .lines()
            .filter(|l| l.starts_with("| fig") && !l.starts_with("| figure"))
            .count(),
        22
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn invalid_flags_exit_2_with_a_message() {
    let cases: [(&[&str], &str); 6] = [
        (&["--dt", "-0.001"], "--dt = -0.001"),
        (&["--dt", "0.2"], "--dt = 0.2"),
        (&["--model", "bogus"], "bogus"),
        (&["--duration", "0"], "--duration = 0"),
        (&["--mode", "explicit", "--damping", "-1"], "--damping = -1"),
        (&["--t-max", "nan"], "--t-max = NaN"),
    ];
    common::assert_bad_input_exits_2("single_wheel", &cases);
}
