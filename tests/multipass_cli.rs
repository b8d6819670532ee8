//! The multipass example as a user runs it.

mod common;

#[test]
fn prints_one_row_per_pass_and_plots() {
    let plot = std::env::temp_dir().join(format!("multipass-{}.png", std::process::id()));
    let out = common::run_example(
        "multipass",
        &[
            "--soil",
            "table1",
            "--passes",
            "3",
            "--plot",
            plot.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("pass,sinkage_m,rut_depth_m,drawbar_pull_n,torque_nm,compaction_n")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], (k + 1) as f64);
        assert!(
            row[2] > 0.0 && row[2] < row[1],
            "the rut is shallower than the sinkage: {row:?}"
        );
    }
    assert!(
        rows[2][1] > rows[0][1],
        "the third pass sinks deeper than the first"
    );
    let png = std::fs::read(&plot).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    std::fs::remove_file(plot).ok();
}

#[test]
fn bad_input_exits_2_with_one_line() {
    for args in [
        &["--passes", "0"][..],
        &["--soil", "gravel"],
        &["--slip", "1.5"],
        &["--load", "-3"],
    ] {
        let out = common::run_example("multipass", args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}
