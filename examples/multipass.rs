//! One wheel driven over the same strip of soil N times: the soil keeps
//! the ruts (the plugin's deformation record), and each pass sinks on from
//! the one before. CSV per pass, and a PNG.
//!
//! ```text
//! cargo run --release --example multipass -- --soil lete-sand --passes 5
//! cargo run --release --example multipass -- --soil table1 --passes 4 --load 1500 --slip 0.3 --plot passes.png
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use terramech::{Model, Preset};
use testbed::multipass::{SPEED, STRIP, run};
use testbed::plot::{Panel, Series, write_png};
use testbed::run_cli;

const PROGRAM: &str = "multipass";

/// The paper's wheel (r = 0.2794 m, b = 0.25 m) on a soil-bin carriage at
/// 0.5 m/s and a held slip, over a 3 m strip of a soil that remembers,
/// `--passes` times; under 9.81 m/s^2, stepped at 1/60 s.
///
/// Prints CSV to stdout, one row per pass: pass, sinkage_m (the mean
/// sinkage below the undisturbed surface over the last 70% of the strip
/// [m]), rut_depth_m (the surface's mean lowering there after the pass
/// [m]), drawbar_pull_n (the soil's mean forward force on the wheel [N]),
/// torque_nm (the mean torque the soil resists the spin with [N m]),
/// compaction_n (the mean compaction resistance [N]). Bad input exits with
/// code 2 and a one-line message.
#[derive(Debug, Parser)]
#[command(name = PROGRAM)]
struct Args {
    /// Soil preset, with Wong-Reece parameters: table1, dry-sand,
    /// sandy-loam, clayey-soil, heavy-clay, snow, lete-sand,
    /// lunar-regolith.
    #[arg(long, default_value = "lete-sand")]
    soil: String,
    /// Passes over the strip, in [1, 100].
    #[arg(long, default_value_t = 4, allow_negative_numbers = true)]
    passes: i64,
    /// The wheel's load W [N], in (0, 1e5] (default: the paper's 116 kg x
    /// 9.81 m/s^2).
    #[arg(long, default_value_t = 1137.96, allow_negative_numbers = true)]
    load: f32,
    /// The held slip i [-], in [0, 0.9].
    #[arg(long, default_value_t = 0.2, allow_negative_numbers = true)]
    slip: f32,
    /// Also draw sinkage, rut and forces against the pass into this PNG.
    #[arg(long, value_name = "FILE.png")]
    plot: Option<PathBuf>,
}

fn main() -> ExitCode {
    run_cli::<Args>(PROGRAM, run_passes)
}

fn run_passes(args: &Args) -> Result<(), String> {
    let preset = Preset::from_name(&args.soil).ok_or_else(|| {
        let names: Vec<_> = Preset::ALL.iter().map(|p| p.name()).collect();
        format!(
            "unknown soil '{}': expected one of {}",
            args.soil,
            names.join(", ")
        )
    })?;
    let soil = preset
        .soil()
        .wong_reece
        .ok_or_else(|| format!("soil '{}' has no Wong-Reece parameters", args.soil))?;
    if !(1..=100).contains(&args.passes) {
        return Err(format!(
            "--passes {} is out of range: expected an integer in [1, 100]",
            args.passes
        ));
    }
    if !(args.load > 0.0 && args.load <= 1e5) {
        return Err(format!(
            "--load {} is out of range: expected (0, 1e5] N",
            args.load
        ));
    }
    if !(0.0..=0.9).contains(&args.slip) {
        return Err(format!(
            "--slip {} is out of range: expected [0, 0.9]",
            args.slip
        ));
    }
    let rows = run(
        Model::WongReece(soil),
        &vec![args.load; args.passes as usize],
        args.slip,
    );
    println!("pass,sinkage_m,rut_depth_m,drawbar_pull_n,torque_nm,compaction_n");
    for r in &rows {
        println!(
            "{},{:.6},{:.6},{:.3},{:.3},{:.3}",
            r.pass, r.sinkage, r.rut_depth, r.drawbar_pull, r.torque, r.compaction
        );
    }
    let Some(path) = &args.plot else {
        return Ok(());
    };
    let series = |label: &str, y: fn(&testbed::multipass::PassRow) -> f64| {
        Series::markers(label, rows.iter().map(|r| (r.pass as f64, y(r))).collect())
    };
    let panel = |title: &str, y_label: &str, series: Vec<Series>| Panel {
        title: title.to_owned(),
        x_label: "pass".to_owned(),
        y_label: y_label.to_owned(),
        series,
    };
    write_png(
        path,
        &format!(
            "{}, load {} N, slip {}, {STRIP} m strip at {SPEED} m/s",
            preset.name(),
            args.load,
            args.slip
        ),
        &[
            panel(
                "Sinkage and rut",
                "depth [m]",
                vec![
                    series("sinkage below the undisturbed surface", |r| r.sinkage),
                    series("rut left", |r| r.rut_depth),
                ],
            ),
            panel(
                "Forces",
                "F [N]",
                vec![
                    series("drawbar pull", |r| r.drawbar_pull),
                    series("compaction", |r| r.compaction),
                ],
            ),
            panel(
                "Torque resisting the spin",
                "T [N m]",
                vec![series("torque", |r| r.torque)],
            ),
        ],
        3,
        (1500, 500),
    )
}
