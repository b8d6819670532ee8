//! The tabulated Wong-Reece law against the quadrature it tabulates, at
//! states off the table's nodes, for every Wong-Reece preset, on the Earth
//! and the Moon (the bulldozing's soil weighs under the gravity).

use terramech::{ContactTable, Preset, SideSlip, Wheel, WongReeceResultants};

/// The forces an engine uses \[N\], the shear torque over the radius.
fn forces(r: &WongReeceResultants, radius: f64) -> [f64; 7] {
    [
        r.fz(),
        r.f_tau_x,
        r.f_sigma_x,
        r.t_tau / radius,
        r.fy(),
        r.lateral_capacity(),
        r.shear_strength,
    ]
}

/// The largest difference of a force, over the normal stress's vertical
/// resultant (the load scale), across sinkages in `depths` (fractions of
/// the radius), every slip and slip angles up to 60 degrees either way;
/// the contact angles are checked within 1e-4 rad on the way.
fn worst(preset: Preset, gravity: f64, depths: (f64, f64)) -> f64 {
    let wheel = Wheel::paper();
    let soil = preset.soil().wong_reece.unwrap();
    let mut table = ContactTable::new(soil, wheel);
    let mut worst = 0.0f64;
    // Offsets that keep the states off the nodes.
    for a in 0..12 {
        let z = wheel.radius() * (depths.0 + (depths.1 - depths.0) * (a as f64 + 0.37) / 12.0);
        for b in 0..41 {
            let slip = -1.0 + 2.0 * (b as f64 + 0.29) / 41.0;
            for c in -5..=5 {
                let beta = 60f64.to_radians() * (c as f64 * 0.193).powi(3).clamp(-1.0, 1.0);
                let side = SideSlip {
                    tan_angle: beta.tan(),
                    gravity,
                };
                let exact = soil.resultants_with_side_slip(&wheel, z, slip, side);
                let got = table.resultants(z, slip, side);
                let scale = exact.f_sigma_z;
                let (a, b) = (got.angles, exact.angles);
                let angle = (a.theta_f - b.theta_f)
                    .abs()
                    .max((a.theta_m - b.theta_m).abs())
                    .max((a.theta_r - b.theta_r).abs());
                assert!(
                    angle < 1e-4,
                    "{preset:?}: the arc's angles {a:?} against {b:?}"
                );
                for (g, e) in forces(&got, wheel.radius())
                    .iter()
                    .zip(forces(&exact, wheel.radius()))
                {
                    worst = worst.max((g - e).abs() / scale);
                }
            }
        }
    }
    worst
}

#[test]
fn the_table_keeps_to_the_quadrature_within_its_documented_tolerance() {
    for preset in Preset::ALL {
        if preset.soil().wong_reece.is_none() {
            continue;
        }
        for gravity in [9.81, 1.62] {
            let deep = worst(preset, gravity, (0.1, 0.6));
            assert!(
                deep < ContactTable::TOLERANCE,
                "{preset:?} at g = {gravity}: {deep:.2e} of the load, 10-60% of the radius deep"
            );
            let shallow = worst(preset, gravity, (0.03, 0.1));
            assert!(
                shallow < ContactTable::SHALLOW_TOLERANCE,
                "{preset:?} at g = {gravity}: {shallow:.2e} of the load, 3-10% of the radius deep"
            );
        }
    }
}

/// A table is a cache of a pure function: a clone, and a table that
/// filled its blocks in another order, answer bit for bit alike.
#[test]
fn a_table_answers_alike_whatever_it_filled_before() {
    let wheel = Wheel::paper();
    let soil = Preset::LunarRegolith.soil().wong_reece.unwrap();
    let side = SideSlip {
        tan_angle: -0.07,
        gravity: 1.62,
    };
    let mut first = ContactTable::new(soil, wheel);
    let a = first.resultants(0.04, 0.3, side);
    let mut second = ContactTable::new(soil, wheel);
    second.resultants(0.01, -0.8, side);
    let mut clone = second.clone();
    assert_eq!(second.resultants(0.04, 0.3, side), a);
    assert_eq!(clone.resultants(0.04, 0.3, side), a);
    assert!(first.memory_bytes() < second.memory_bytes());
    // Odd in the slip angle.
    let mirrored = first.resultants(
        0.04,
        0.3,
        SideSlip {
            tan_angle: 0.07,
            ..side
        },
    );
    assert_eq!(mirrored.fy(), -a.fy());
    assert_eq!(mirrored.fx(), a.fx());
}
