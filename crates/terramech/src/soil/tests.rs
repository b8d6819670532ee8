use std::f64::consts::FRAC_PI_2;

use super::*;
use crate::wheel::Wheel;

fn table1() -> WongReeceParams {
    *Preset::Table1.soil().wong_reece.unwrap().params()
}

#[test]
fn every_preset_is_valid_and_named_uniquely() {
    for p in Preset::ALL {
        assert_eq!(Preset::from_name(p.name()), Some(p));
        assert!(p.soil().wong_reece.is_some());
    }
    assert_eq!(Preset::from_name("quicksand"), None);
}

/// The paper's wheel is carried from its first millimetre, F_n growing
/// with sinkage, where the law as written carries nothing above
/// r (1 - cos 0.2) = 5.6 mm; at the paper's load theta_m stays below
/// the bound at every slip, so the law is as written there.
#[test]
fn the_absolute_law_carries_a_shallow_wheel() {
    let soil = Preset::Table1.soil().wong_reece.unwrap();
    let wheel = Wheel::paper();
    let mut last = 0.0;
    for m in 1..=60 {
        let z = 1e-4 * f64::from(m);
        let fz = soil.resultants(&wheel, z, 0.0).fz();
        assert!(fz > last, "z {z}: {fz} after {last}");
        last = fz;
    }
    // Within a factor 4 of the z^1.5 growth a Bekker soil's bearing
    // follows, scaled from the 1138 N at the static 31.3 mm.
    let scaled = 1137.96 * (1.0f64 / 31.3).powf(1.5);
    let fz = soil.resultants(&wheel, 1e-3, 0.0).fz();
    assert!(fz > 0.25 * scaled && fz < 4.0 * scaled, "{fz} vs {scaled}");
    for slip in [0.0, 0.5, 1.0] {
        let model = crate::Model::WongReece(soil);
        let z = model.sinkage_for_load(&wheel, 1137.96, slip).unwrap();
        let theta_f = wheel.entry_angle(z);
        assert!(
            0.2 + 0.1 * slip < ABSOLUTE_THETA_M_MAX_RATIO * theta_f,
            "{slip}"
        );
    }
}

/// Ding's law: the sinkage under a load grows with slip, and at each
/// slip the soil is the fixed-exponent soil of n + n1 |i|.
#[test]
fn slip_sinkage_digs_a_slipping_wheel_in() {
    let base = *Preset::LeteSand.soil().wong_reece.unwrap().params();
    let ding = WongReeceSoil::new(WongReeceParams {
        slip_sinkage: Some(SlipSinkage::Ding { n1: 0.4 }),
        ..base
    })
    .unwrap();
    let wheel = Wheel::paper();
    for slip in [-0.5, 0.0, 0.3, 0.8] {
        let fixed = WongReeceSoil::new(WongReeceParams {
            n: base.n + 0.4 * f64::abs(slip),
            ..base
        })
        .unwrap();
        assert_eq!(
            ding.resultants(&wheel, 0.03, slip),
            fixed.resultants(&wheel, 0.03, slip)
        );
    }
    let sinkage = |soil: WongReeceSoil, slip| {
        crate::Model::WongReece(soil)
            .sinkage_for_load(&wheel, 1500.0, slip)
            .unwrap()
    };
    let plain = WongReeceSoil::new(base).unwrap();
    let grown = sinkage(ding, 0.6) / sinkage(ding, 0.0);
    let plain_grown = sinkage(plain, 0.6) / sinkage(plain, 0.0);
    assert!(grown > 1.3 * plain_grown, "{grown} vs {plain_grown}");
}

#[test]
fn bekker_and_reece_agree_for_n_one() {
    let bekker = PressureSinkage::Bekker {
        bekker_kc: 5.7e3,
        bekker_kphi: 2293.2e3,
    };
    let reece = PressureSinkage::Reece {
        reece_k1: 5.7e3,
        reece_k2: 2293.2e3,
    };
    let (kb, kr) = (bekker.modulus(0.25, 1.0), reece.modulus(0.25, 1.0));
    assert!((kb - kr).abs() < 1e-9 * kb);
    assert!((kb - (5.7e3 / 0.25 + 2293.2e3)).abs() < 1e-6);
}

#[test]
fn invalid_parameters_name_their_field() {
    let cases: [(WongReeceParams, &str); 10] = [
        (WongReeceParams { n: 0.0, ..table1() }, "n"),
        (
            WongReeceParams {
                n: f64::NAN,
                ..table1()
            },
            "n",
        ),
        (
            WongReeceParams {
                cohesion: -1.0,
                ..table1()
            },
            "cohesion",
        ),
        (
            WongReeceParams {
                friction_angle: 0.0,
                ..table1()
            },
            "friction_angle",
        ),
        (
            WongReeceParams {
                friction_angle: FRAC_PI_2,
                ..table1()
            },
            "friction_angle",
        ),
        (
            WongReeceParams {
                shear_modulus_k: f64::INFINITY,
                ..table1()
            },
            "shear_modulus_k",
        ),
        (
            WongReeceParams {
                rebound_ratio: 1.5,
                ..table1()
            },
            "rebound_ratio",
        ),
        (
            WongReeceParams {
                damping_r: Some(-1.0),
                ..table1()
            },
            "damping_r",
        ),
        (
            WongReeceParams {
                unloading_modulus: Some(0.0),
                ..table1()
            },
            "unloading_modulus",
        ),
        (
            WongReeceParams {
                pressure: PressureSinkage::Reece {
                    reece_k1: -5.0,
                    reece_k2: 1.0,
                },
                ..table1()
            },
            "reece_k1",
        ),
    ];
    for (params, field) in cases {
        assert_eq!(WongReeceSoil::new(params).unwrap_err().field, field);
    }
    let zero = WongReeceParams {
        pressure: PressureSinkage::Bekker {
            bekker_kc: 0.0,
            bekker_kphi: 0.0,
        },
        ..table1()
    };
    assert_eq!(WongReeceSoil::new(zero).unwrap_err().field, "bekker_kphi");
}

#[test]
fn invalid_cone_index_parameters_name_their_field() {
    let ok = *Preset::Table1.soil().cone_index.unwrap().params();
    let cases = [
        (
            ConeIndexParams {
                cone_index: 0.0,
                ..ok
            },
            "cone_index",
        ),
        (
            ConeIndexParams {
                deflection: 0.2,
                ..ok
            },
            "deflection",
        ),
        (
            ConeIndexParams {
                deflection: -0.01,
                ..ok
            },
            "deflection",
        ),
        (
            ConeIndexParams {
                stiffness_kz: f64::NAN,
                ..ok
            },
            "stiffness_kz",
        ),
        (
            ConeIndexParams {
                damping_dz: -1.0,
                ..ok
            },
            "damping_dz",
        ),
        (
            ConeIndexParams {
                section_height: -0.1,
                ..ok
            },
            "section_height",
        ),
    ];
    for (params, field) in cases {
        assert_eq!(ConeIndexSoil::new(params).unwrap_err().field, field);
    }
}

#[test]
fn theta_m_laws_and_clamping() {
    let abs = ThetaMLaw::Absolute { c0: 0.2, c1: 0.1 };
    assert!((abs.theta_m(0.5, 1.0, 0.0) - 0.25).abs() < 1e-15);
    assert_eq!(abs.theta_m(0.5, 0.1, 0.0), ABSOLUTE_THETA_M_MAX_RATIO * 0.1);
    let ratio = ThetaMLaw::Ratio { c0: 0.4, c1: 0.15 };
    assert!((ratio.theta_m(1.0, 0.5, 0.0) - 0.275).abs() < 1e-15);
    assert_eq!(ratio.theta_m(-1.0, 0.5, 0.2), 0.2);
}

/// The default rate resistance damps the reference wheel critically:
/// its static sinkage by bisection, the bearing stiffness by a
/// five-point stencil and the patch length from the rim geometry, all
/// here.
#[test]
fn the_reference_damping_is_critical_for_the_reference_wheel() {
    let ReferenceWheel {
        radius,
        width,
        mass,
        gravity,
    } = REFERENCE_WHEEL;
    let wheel = Wheel::new(radius, width).unwrap();
    for preset in [
        Preset::Table1,
        Preset::DrySand,
        Preset::LeteSand,
        Preset::HeavyClay,
    ] {
        let soil = preset.soil().wong_reece.unwrap();
        let fz = |z: f64| soil.resultants(&wheel, z, 0.0).fz();
        let (mut lo, mut hi) = (0.0, radius);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if fz(mid) < mass * gravity {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let z = 0.5 * (lo + hi);
        let d = 1e-3 * z;
        let k =
            (fz(z - 2.0 * d) - 8.0 * fz(z - d) + 8.0 * fz(z + d) - fz(z + 2.0 * d)) / (12.0 * d);
        // theta_r = 0 for these presets: the patch runs from the lowest
        // point to the entry, r sin(acos(1 - z / r)).
        let length = radius * (1.0 - (1.0 - z / radius).powi(2)).sqrt();
        let critical = 2.0 * (mass * k).sqrt();
        let damping = soil.damping_r() * width * length;
        assert!(
            (damping - critical).abs() < 1e-3 * critical,
            "{}: c {damping} N s/m, critical {critical} N s/m",
            preset.name()
        );
    }
}

/// The overshoots the damping's doc quotes: a rigid-plastic bearing
/// F = k' z^1.5 with a rate term c u, the load released at rest,
/// integrated until the wheel stops.
#[test]
fn the_quoted_set_down_overshoots_follow_from_the_damping_ratio() {
    let overshoot = |zeta: f64| {
        let (m, w, exponent) = (1.0f64, 1.0f64, 1.5f64);
        let k = w * exponent; // dF/dz at the static sinkage z = 1
        let c = zeta * 2.0 * (m * k).sqrt();
        let (mut z, mut u, h) = (0.0f64, 0.0f64, 1e-4);
        for _ in 0..10_000_000 {
            let a = (w - z.powf(exponent) - c * u) / m;
            u += a * h;
            if u <= 0.0 {
                break;
            }
            z += u * h;
            if z > 1.0 && a.abs() < 1e-9 {
                break;
            }
        }
        z - 1.0
    };
    for (zeta, quoted) in [(0.1, 0.6), (0.5, 0.12), (0.7, 0.03)] {
        let got = overshoot(zeta);
        assert!(
            (got - quoted).abs() < 0.02,
            "zeta {zeta}: {got} vs {quoted}"
        );
    }
    assert!(overshoot(1.0) < 0.005);
}
