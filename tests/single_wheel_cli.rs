//! The single_wheel example as a user runs it: the steady scenarios reach
//! the steady state the terramech crate predicts, the unstable explicit
//! case is reported, and bad flags exit 2.

mod common;

use std::process::Output;

use terramech::steady::{Actuation, single_wheel_steady_state};
use terramech::{Decomposition, Model, Preset, Support, Wheel};

fn run(args: &[&str]) -> Output {
    common::run_example("single_wheel", args)
}

/// The value of `key` in the last stdout line's JSON object.
fn json_value(out: &Output, key: &str) -> String {
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().last().expect("a JSON line");
    let start = line
        .find(&format!("\"{key}\":"))
        .unwrap_or_else(|| panic!("{key} in {line}"))
        + key.len()
        + 3;
    let rest = &line[start..];
    rest[..rest.find([',', '}']).unwrap()].to_owned()
}

fn json_number(out: &Output, key: &str) -> f64 {
    json_value(out, key).parse().unwrap()
}

const LOAD: f64 = 116.0 * 9.81;

fn assert_steady(out: &Output, model: &Model, support: Support, t_max: f64, pull: f64, what: &str) {
    assert!(
        out.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(json_value(out, "stable"), "true", "{what}");
    let p = single_wheel_steady_state(
        model,
        &Wheel::paper(),
        support,
        pull,
        &Actuation::paper(t_max).unwrap(),
    )
    .unwrap();
    for (key, want) in [
        ("slip", p.point.slip),
        ("omega_rad_s", p.omega),
        ("vx_m_s", p.vx),
    ] {
        let got = json_number(out, key);
        assert!(
            (got - want).abs() < 0.01 * want.abs(),
            "{what}: {key} {got} vs predicted {want}"
        );
    }
}

#[test]
fn steady_cone_index_runs_reach_the_predicted_steady_state() {
    let soil = Preset::Table1.soil().cone_index.unwrap();
    let cases = [
        ("cone-index-force", Decomposition::ForceEquivalent, 250.0),
        ("cone-index-torque", Decomposition::TorqueEquivalent, 150.0),
    ];
    for (name, decomposition, load) in cases {
        for dt in ["0.016", "0.001"] {
            let out = run(&[
                "--scenario",
                "steady",
                "--model",
                name,
                "--dt",
                dt,
                "--duration",
                "15",
            ]);
            let model = Model::ConeIndex(soil, decomposition);
            assert_steady(
                &out,
                &model,
                Support::Load(LOAD),
                load,
                load,
                &format!("{name} dt {dt}"),
            );
            let bn = json_number(&out, "bn");
            assert!(
                (bn - 400e3 * 0.25 * 0.5588 / LOAD / (1.0 + 3.0 * 0.25 / 0.5588)).abs() < 0.05,
                "Bn {bn}"
            );
        }
    }
}

#[test]
fn steady_wong_reece_run_reaches_the_steady_state_at_its_sinkage() {
    for dt in ["0.016", "0.001"] {
        let out = run(&[
            "--scenario",
            "steady",
            "--model",
            "wong-reece",
            "--dt",
            dt,
            "--regularized",
        ]);
        let z = json_number(&out, "sinkage_m");
        let model = Model::WongReece(Preset::Table1.soil().wong_reece.unwrap());
        assert_steady(
            &out,
            &model,
            Support::Sinkage(z),
            150.0,
            150.0,
            &format!("Wong-Reece dt {dt}"),
        );
        assert_eq!(json_value(&out, "bn"), "null");
    }
}

#[test]
fn undamped_explicit_run_is_reported_unstable_and_exits_0() {
    let out = run(&["--mode", "explicit", "--dt", "0.016"]);
    assert!(out.status.success());
    assert_eq!(json_value(&out, "stable"), "false");
    let damped = run(&["--mode", "explicit", "--damping", "0.1", "--dt", "0.016"]);
    assert_eq!(json_value(&damped, "stable"), "true");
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
        18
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
