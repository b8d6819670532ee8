//! Property tests over the valid parameter ranges.

use proptest::prelude::*;
use terramech::{
    ConeIndexParams, ConeIndexSoil, Model, PressureSinkage, SideSlip, SlipSinkage, Support,
    ThetaMLaw, Wheel, WongReeceParams, WongReeceSoil,
};

fn wong_reece_soil() -> impl Strategy<Value = WongReeceSoil> {
    (
        prop_oneof![
            (0.0..1e6, 1e3..1e8).prop_map(|(bekker_kc, bekker_kphi)| PressureSinkage::Bekker {
                bekker_kc,
                bekker_kphi
            }),
            (0.0..1e5, 1e4..1e8)
                .prop_map(|(reece_k1, reece_k2)| PressureSinkage::Reece { reece_k1, reece_k2 }),
        ],
        0.1..2.0f64,
        0.0..1e5f64,
        0.05..1.2f64,
        0.001..0.1f64,
        prop_oneof![
            (0.0..1.0f64, -0.5..0.5f64).prop_map(|(c0, c1)| ThetaMLaw::Absolute { c0, c1 }),
            (0.0..1.0f64, -1.0..1.0f64).prop_map(|(c0, c1)| ThetaMLaw::Ratio { c0, c1 }),
        ],
        prop_oneof![Just(0.0), 0.0..=1.0f64],
    )
        .prop_map(
            |(pressure, n, cohesion, friction_angle, shear_modulus_k, theta_m, rebound_ratio)| {
                WongReeceSoil::new(WongReeceParams {
                    pressure,
                    n,
                    cohesion,
                    friction_angle,
                    shear_modulus_k,
                    theta_m,
                    rebound_ratio,
                    damping_r: None,
                    unloading_modulus: None,
                    shear_modulus_ky: None,
                    bulk_density: None,
                    slip_sinkage: None,
                })
                .unwrap()
            },
        )
}

fn wheel() -> impl Strategy<Value = Wheel> {
    (0.05..2.0f64, 0.02..1.0f64).prop_map(|(r, b)| Wheel::new(r, b).unwrap())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Over the whole valid range the normal-stress part F_sigma_z grows
    /// with sinkage. The shear part F_tau_z = r b int tau sin(theta) is
    /// negative behind the axle (rebound, theta < 0) and when braking
    /// (tau < 0), so with a strongly cohesive soil the total F_z can fall:
    /// F_z is only claimed monotone for a driven wheel without rebound.
    #[test]
    fn wong_reece_forces_are_finite_and_grow_with_sinkage(
        soil in wong_reece_soil(), wheel in wheel(), f1 in 0.0..1.0f64, f2 in 0.0..1.0f64, slip in -1.0..=1.0f64,
    ) {
        let (lo, hi) = (f1.min(f2) * wheel.radius(), f1.max(f2) * wheel.radius());
        let (a, b) = (soil.resultants(&wheel, lo, slip), soil.resultants(&wheel, hi, slip));
        for v in [a.f_sigma_x, a.f_sigma_z, a.f_tau_x, a.f_tau_z, a.t_tau, b.fz()] {
            prop_assert!(v.is_finite());
        }
        let tol = 1e-9 * b.fz().abs().max(1.0);
        prop_assert!(b.f_sigma_z >= a.f_sigma_z - tol, "F_sigma_z({lo}) = {} > F_sigma_z({hi}) = {}", a.f_sigma_z, b.f_sigma_z);
        if slip >= 0.0 && soil.params().rebound_ratio == 0.0 {
            prop_assert!(b.fz() >= a.fz() - tol, "F_z({lo}) = {} > F_z({hi}) = {}", a.fz(), b.fz());
        }
    }

    /// With side slip, a lateral shear modulus, bulldozing and slip-sinkage
    /// (any valid values), every resultant is finite, the lateral force
    /// opposes the side slip and stays within the patch's lateral capacity.
    #[test]
    fn side_slip_forces_are_finite_and_bounded(
        soil in wong_reece_soil(), wheel in wheel(), f in 0.0..1.0f64, slip in -1.0..=1.0f64,
        tan_angle in prop_oneof![Just(0.0), -1e3..1e3f64], gravity in 0.0..30.0f64,
        ky in 0.001..0.1f64, rho in 100.0..3000.0f64, n1 in 0.0..2.0f64,
    ) {
        let params = soil.params();
        let soil = WongReeceSoil::new(WongReeceParams {
            shear_modulus_ky: Some(ky),
            bulk_density: Some(rho),
            slip_sinkage: Some(SlipSinkage::Ding { n1: n1.min(5.0 - params.n) }),
            ..*params
        })
        .unwrap();
        let r = soil.resultants_with_side_slip(&wheel, f * wheel.radius(), slip, SideSlip { tan_angle, gravity });
        for v in [r.f_sigma_x, r.f_sigma_z, r.f_tau_x, r.f_tau_z, r.t_tau, r.f_tau_y, r.f_bulldozing_y, r.bulldozing] {
            prop_assert!(v.is_finite(), "{r:?}");
        }
        prop_assert!(r.fy() * tan_angle <= 0.0, "{r:?}");
        prop_assert!(r.fy().abs() <= r.lateral_capacity() * (1.0 + 1e-9) + 1e-9, "{r:?}");
    }

    #[test]
    fn sinkage_for_load_is_finite_and_in_range(soil in wong_reece_soil(), wheel in wheel(), load in 1.0..1e5f64, slip in -1.0..=1.0f64) {
        if let Ok(z) = Model::WongReece(soil).sinkage_for_load(&wheel, load, slip) {
            prop_assert!(z.is_finite() && (0.0..=wheel.radius()).contains(&z));
        }
    }

    #[test]
    fn cone_index_forces_are_finite(
        ci in 1e3..1e7f64, h in 0.01..1.0f64, d_frac in 0.0..0.99f64, wheel in wheel(), load in 0.0..1e6f64, slip in -1.0..=1.0f64,
    ) {
        let soil = ConeIndexSoil::new(ConeIndexParams {
            cone_index: ci, section_height: h, deflection: d_frac * h, stiffness_kz: 1e5, damping_dz: 0.0,
        }).unwrap();
        let r = soil.evaluate(&wheel, load, slip);
        prop_assert!(r.torque_q.is_finite() && r.resistance_m.is_finite() && r.pull().is_finite());
        let _ = Support::Load(load);
    }
}
