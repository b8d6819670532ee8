//! A wheel in a rut: the in-rut law against an adaptive quadrature of the
//! stresses written here, and the multi-pass expectations of repetitive
//! loading from the steady state of each pass.
//!
//! The expectations are those of Wong's repetitive-loading model ("Theory
//! of Ground Vehicles", 4th ed., sec. 2.4.3): soil loaded to a sinkage z
//! and unloaded keeps z - sigma(z) / K_u; reloaded, it follows the
//! unloading line up to the pressure it carried and the virgin curve
//! beyond, so that each pass of the same load sinks less than the one
//! before.

mod common;

use common::Reference;
use terramech::{Preset, SideSlip, Wheel, WongReeceSoil};

const SLIP: f64 = 0.2;

fn soils() -> [(&'static str, WongReeceSoil); 3] {
    [Preset::LeteSand, Preset::Table1, Preset::HeavyClay]
        .map(|p| (p.name(), p.soil().wong_reece.unwrap()))
}

/// The vertical resultant in a rut of `rut_depth` at `sinkage` below its floor.
fn fz(soil: &WongReeceSoil, wheel: &Wheel, sinkage: f64, rut_depth: f64) -> f64 {
    soil.resultants_in_rut(wheel, sinkage, SLIP, SideSlip::default(), rut_depth)
        .fz()
}

/// The sinkage below a rut's floor that carries `load` [N].
fn sinkage_in_rut(soil: &WongReeceSoil, wheel: &Wheel, load: f64, rut_depth: f64) -> f64 {
    // Bisection: F_z grows with the sinkage below the floor.
    let (mut lo, mut hi) = (0.0, wheel.radius() - rut_depth);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if fz(soil, wheel, mid, rut_depth) < load {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_rut_of_no_depth_is_virgin_soil() {
    let wheel = Wheel::paper();
    for (_, soil) in soils() {
        let side = SideSlip {
            tan_angle: 0.1,
            gravity: 9.81,
        };
        assert_eq!(
            soil.resultants_in_rut(&wheel, 0.03, SLIP, side, 0.0),
            soil.resultants_with_side_slip(&wheel, 0.03, SLIP, side)
        );
    }
}

/// Every resultant in a rut, within 1e-4 of its integral of absolute
/// values from the adaptive reference: on the reloading line, across the
/// kink where it meets the virgin curve, and on the curve, driving and
/// braking.
#[test]
fn the_in_rut_law_matches_an_adaptive_quadrature() {
    let wheel = Wheel::paper();
    let mut worst: f64 = 0.0;
    for (name, soil) in soils() {
        let k_u = soil.unloading_modulus();
        let cases = [(0.002, 0.03), (0.01, 0.02), (0.04, 0.01), (0.03, 0.1)];
        for ((z, rut_depth), slip) in cases.into_iter().flat_map(|c| [(c, SLIP), (c, -0.3)]) {
            let law = soil.resultants_in_rut(&wheel, z, slip, SideSlip::default(), rut_depth);
            let got = [
                law.f_sigma_x,
                law.f_sigma_z,
                law.f_tau_x,
                law.f_tau_z,
                law.t_tau,
                law.shear_strength,
            ];
            let reference = Reference::in_rut(soil.params(), &wheel, z, slip, rut_depth, k_u);
            let (want, l1) = reference.resultants();
            for q in 0..6 {
                let error = (got[q] - want[q]).abs() / l1[q].max(1e-9);
                worst = worst.max(error);
                assert!(
                    error < 1e-4,
                    "{name}, z {z}, rut {rut_depth}, slip {slip}, resultant {q}: {} against {}",
                    got[q],
                    want[q]
                );
            }
        }
    }
    println!("worst relative error in a rut: {worst:.2e}");
}

/// Passes of one wheel and load over the same soil, each at the steady
/// sinkage that carries the load: the first on virgin soil, each later
/// one in the rut the ones before left.
#[test]
fn each_pass_sinks_on_from_the_rut_and_less_than_the_one_before() {
    let wheel = Wheel::paper();
    let load = 1137.96;
    for (name, soil) in soils() {
        let law = soil.unloading_law(&wheel, SLIP);
        let (mut rut, mut total_before, mut step_before) = (0.0, 0.0, f64::INFINITY);
        let mut compaction_before = f64::INFINITY;
        for pass in 1..=4 {
            let z = sinkage_in_rut(&soil, &wheel, load, rut);
            let total = rut + z;
            let step = total - total_before;
            let r = soil.resultants_in_rut(&wheel, z, SLIP, SideSlip::default(), rut);
            // The rut is the sinkage less the elastic rebound sigma(z) / K_u,
            // sigma on the virgin curve, written here from its definition.
            let sigma = law.modulus * total.powf(law.exponent);
            let left = (total - sigma / soil.unloading_modulus()).max(rut);
            println!(
                "{name} pass {pass}: sinkage {total:.5} m ({z:.5} below the floor), rut left {left:.5} m, compaction {:.1} N",
                r.f_sigma_x
            );
            assert!(step > 0.0, "{name} pass {pass} sinks on: {step}");
            assert!(
                step < step_before,
                "{name} pass {pass} sinks less: {step} after {step_before}"
            );
            assert!(
                r.f_sigma_x < compaction_before,
                "{name} pass {pass} compacts less: {} after {compaction_before}",
                r.f_sigma_x
            );
            assert_eq!(law.plastic_sinkage(total, rut), left);
            (rut, total_before, step_before, compaction_before) = (left, total, step, r.f_sigma_x);
        }
    }
}

/// A heavier wheel in the rut of a lighter one: the soil down to the rut's
/// sinkage reloads elastically, so the heavier wheel sinks on from the rut
/// to more than its virgin sinkage's share below the rut, and in total at
/// least as deep as on virgin soil.
#[test]
fn a_heavier_wheel_in_the_rut_sinks_on_from_its_floor() {
    let wheel = Wheel::paper();
    let (light, heavy) = (800.0, 1600.0);
    for (name, soil) in soils() {
        let virgin_light = sinkage_in_rut(&soil, &wheel, light, 0.0);
        let rut = soil.plastic_sinkage(&wheel, virgin_light, SLIP, 0.0);
        let virgin_heavy = sinkage_in_rut(&soil, &wheel, heavy, 0.0);
        let in_rut = sinkage_in_rut(&soil, &wheel, heavy, rut);
        println!(
            "{name}: light {virgin_light:.5} m leaves {rut:.5} m; heavy {virgin_heavy:.5} m virgin, {:.5} m in the rut",
            rut + in_rut
        );
        assert!(rut + in_rut >= virgin_heavy, "{name}");
        assert!(in_rut > virgin_heavy - virgin_light, "{name}");
    }
}
