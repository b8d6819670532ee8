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
/// the radius, below the floor of ruts `ruts` deep, none at (0, 0)), every
/// slip and slip angles up to 60 degrees either way; the contact angles
/// are checked within 1e-4 rad on the way.
fn worst(preset: Preset, gravity: f64, depths: (f64, f64), ruts: (f64, f64)) -> f64 {
    let wheel = Wheel::paper();
    let r = wheel.radius();
    let soil = preset.soil().wong_reece.unwrap();
    let mut table = ContactTable::new(soil, wheel);
    // Virgin soil's three axes are swept finer than a rut's four.
    let ([ruts_n, sinkages, slips, sides], rut_at) = if ruts == (0.0, 0.0) {
        ([1, 12, 41, 5], 0.0)
    } else {
        ([7, 8, 21, 3], 1.0)
    };
    let mut worst = 0.0f64;
    // Offsets that keep the states off the nodes.
    let at = |range: (f64, f64), k: usize, n: usize, offset: f64| {
        range.0 + (range.1 - range.0) * (k as f64 + offset) / n as f64
    };
    for d in 0..ruts_n {
        let rut = rut_at * r * at(ruts, d, ruts_n, 0.41);
        for a in 0..sinkages {
            let z = r * at(depths, a, sinkages, 0.37);
            for b in 0..slips {
                let slip = at((-1.0, 1.0), b, slips, 0.29);
                let sides = sides as i32;
                for c in -sides..=sides {
                    let t = (f64::from(c) * 0.965 / f64::from(sides)).powi(3);
                    let side = SideSlip {
                        tan_angle: (60f64.to_radians() * t).tan(),
                        gravity,
                    };
                    let exact = soil.resultants_in_rut(&wheel, z, slip, side, rut);
                    let got = table.resultants_in_rut(z, slip, side, rut);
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
                    for (g, e) in forces(&got, r).iter().zip(forces(&exact, r)) {
                        worst = worst.max((g - e).abs() / scale);
                    }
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
            let deep = worst(preset, gravity, (0.1, 0.6), (0.0, 0.0));
            assert!(
                deep < ContactTable::TOLERANCE,
                "{preset:?} at g = {gravity}: {deep:.2e} of the load, 10-60% of the radius deep"
            );
            let shallow = worst(preset, gravity, (0.03, 0.1), (0.0, 0.0));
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

/// In ruts of 1% to 50% of the radius the documented tolerance holds at
/// sinkages below the floor of 0.3% to 60% of the radius. Shallower ruts
/// sit between the rut axis' first nodes (0 and 0.2% of the radius),
/// coarse against a sinkage of that order: there the measured worst is
/// held as it stands, 0.11 of the load on every preset but snow and 0.51
/// on snow, whose n = 1.6, the steepest of the presets, changes its law
/// in a rut most between those nodes (the table's documentation says so).
#[test]
fn in_a_rut_the_table_keeps_to_the_quadrature() {
    for preset in Preset::ALL {
        if preset.soil().wong_reece.is_none() {
            continue;
        }
        for gravity in [9.81, 1.62] {
            for depths in [(0.1, 0.6), (0.03, 0.1), (0.003, 0.03)] {
                let w = worst(preset, gravity, depths, (0.01, 0.5));
                assert!(
                    w < ContactTable::RUT_TOLERANCE,
                    "{preset:?} at g = {gravity}: {w:.2e} of the load at {depths:?} of the radius below a rut's floor"
                );
            }
            let shallow = worst(preset, gravity, (0.003, 0.03), (0.001, 0.01));
            let bound = if preset == Preset::Snow { 0.6 } else { 0.12 };
            assert!(
                shallow < bound,
                "{preset:?} at g = {gravity}: {shallow:.2e} of the load in ruts 0.1-1% of the radius deep"
            );
        }
    }
}
