//! Multi-pass physics through the plugin, against the steady state of each
//! pass computed here from the soil law in a rut.
//!
//! Expectations, from Wong's repetitive-loading model ("Theory of Ground
//! Vehicles", 4th ed., sec. 2.4.3) with the unloading line of
//! `WongReeceParams::unloading_modulus`:
//! - one pass leaves a rut of the wheel's sinkage less its elastic rebound
//!   sigma(z) / K_u, sigma on the virgin curve;
//! - each later pass of the same wheel and load sinks on from the rut the
//!   ones before left, to where the in-rut law carries the load (the
//!   soil reloads along its unloading line, then follows the virgin
//!   curve), by less than the pass before, and meets less compaction
//!   resistance;
//! - a heavier wheel in a lighter one's rut sinks on from the rut's floor.
//!
//! The wheel's sinkage is read from where its body is, the forces from
//! its change of momentum: what the bodies do.

use terramech::{Decomposition, Model, Preset, SideSlip, WongReeceSoil};
use testbed::multipass::{PassRow, run, wheel};

const LOAD: f32 = 1137.96;
const SLIP: f32 = 0.2;

/// The sinkage below a rut's floor that carries `load` \[N\] on `soil`, by
/// bisection on the law's vertical resultant.
fn sinkage_in_rut(soil: &WongReeceSoil, load: f32, rut: f64) -> f64 {
    let w = wheel();
    let (mut lo, mut hi) = (0.0, w.radius() - rut);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let fz = soil
            .resultants_in_rut(&w, mid, f64::from(SLIP), SideSlip::default(), rut)
            .fz();
        if fz < f64::from(load) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The rut a wheel `sinkage` \[m\] deep leaves: its sinkage less sigma / K_u.
fn rut_left(soil: &WongReeceSoil, sinkage: f64) -> f64 {
    let law = soil.unloading_law(&wheel(), f64::from(SLIP));
    sinkage - law.modulus * sinkage.powf(law.exponent) / soil.unloading_modulus()
}

fn close(got: f64, want: f64, tolerance: f64) -> bool {
    (got - want).abs() <= tolerance * want.abs()
}

#[test]
fn each_pass_sinks_to_the_steady_state_of_the_rut_before_it() {
    for preset in [Preset::Table1, Preset::LeteSand] {
        let soil = preset.soil().wong_reece.unwrap();
        let rows = run(Model::WongReece(soil), &[LOAD; 4], SLIP);
        let mut rut = 0.0;
        let mut before: Option<PassRow> = None;
        for row in &rows {
            let name = format!("{} pass {}", preset.name(), row.pass);
            let expected = rut + sinkage_in_rut(&soil, LOAD, rut);
            println!(
                "{name}: sinkage {:.5} m (steady state {expected:.5}), rut {:.5} m (from the sinkage {:.5}), compaction {:.1} N",
                row.sinkage,
                row.rut_depth,
                rut_left(&soil, row.sinkage),
                row.compaction
            );
            // Within 2%: each pass sinks its few millimetres over the run-in
            // at the soil's rate resistance, and the rut keeps the deepest
            // the wheel went at each cell, not its mean.
            assert!(close(row.sinkage, expected, 0.02), "{name}");
            assert!(
                close(row.rut_depth, rut_left(&soil, row.sinkage), 0.02),
                "{name}"
            );
            assert!(row.rut_depth < row.sinkage, "{name}: the soil springs back");
            if let Some(b) = before {
                let (step, step_before) = (
                    row.sinkage - b.sinkage,
                    b.sinkage - rut_before(&rows, b.pass),
                );
                assert!(
                    step > 0.0 && step < step_before,
                    "{name}: {step} after {step_before}"
                );
                assert!(row.compaction < b.compaction, "{name}");
            }
            rut = row.rut_depth;
            before = Some(*row);
        }
    }
}

/// The sinkage before pass `pass` (1-based): the previous pass's, 0 before
/// the first.
fn rut_before(rows: &[PassRow], pass: usize) -> f64 {
    if pass <= 1 {
        0.0
    } else {
        rows[pass - 2].sinkage
    }
}

#[test]
fn a_heavier_wheel_sinks_on_from_a_lighter_ones_rut() {
    let soil = Preset::LeteSand.soil().wong_reece.unwrap();
    let (light, heavy) = (800.0, 1600.0);
    let rows = run(Model::WongReece(soil), &[light, heavy], SLIP);
    let rut = rows[0].rut_depth;
    let expected = rut + sinkage_in_rut(&soil, heavy, rut);
    let virgin_heavy = sinkage_in_rut(&soil, heavy, 0.0);
    println!(
        "light {:.5} m leaves {rut:.5} m; heavy {:.5} m in it (steady state {expected:.5}), {virgin_heavy:.5} m on virgin soil",
        rows[0].sinkage, rows[1].sinkage
    );
    assert!(close(rows[1].sinkage, expected, 0.02));
    assert!(rows[1].sinkage > virgin_heavy);
}

/// A cone-index soil is elastic (its k_z spring): it keeps no rut, and
/// the second pass is the first.
#[test]
fn an_elastic_soil_keeps_no_rut() {
    let soil = Preset::Table1.soil().cone_index.unwrap();
    let rows = run(
        Model::ConeIndex(soil, Decomposition::ForceEquivalent),
        &[LOAD; 2],
        SLIP,
    );
    assert_eq!(rows[0].rut_depth, 0.0);
    assert!(close(rows[1].sinkage, rows[0].sinkage, 1e-3), "{rows:?}");
}
