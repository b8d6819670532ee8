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
    for preset in [Preset::Table1, Preset::LeteSand, Preset::HeavyClay] {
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

/// The four-wheel rover driving straight across the loose sand at 120 N m
/// a wheel: with the soil's records on, its rear wheels run in the front
/// wheels' ruts and meet less compaction resistance per newton of load
/// than the front wheels (the law in a rut starts its arc at the rut's
/// floor); without records they meet more (they carry more of the load
/// and sink deeper). Forces are what the solver applied, over the run's
/// second 4 s.
#[test]
fn the_rovers_rear_wheels_in_the_front_ruts_meet_less_compaction() {
    use rapier_terramech::{ApplicationMode, ReactionComponent, RecordSettings, Regularization};
    use rapier3d::prelude::*;
    use testbed::rover::Rover;
    use testbed::terrain::{Heightmap, assets_dir};
    use testbed::world::SoilWorld;

    const TORQUE: f32 = 120.0;
    let heightmap = Heightmap::load(&assets_dir().join("terrain/heightmap.png")).unwrap();
    let compaction = |ruts: bool| {
        let record = ruts.then_some(RecordSettings::default());
        let (mut world, _) = SoilWorld::on_demo_terrain(&heightmap, record).unwrap();
        let (x, y) = (-60.0, -15.0);
        let ground = heightmap.height_at_z_up(x, y) + 0.05;
        let rover = Rover::spawn_in(
            &mut world,
            Pose::from_translation(Vector::new(x, y, ground)),
            ApplicationMode::Implicit,
            Regularization::default(),
        );
        let (mut front, mut rear, mut moved) = ((0.0f64, 0.0f64), (0.0f64, 0.0f64), 0.0f32);
        for step in 0..480 {
            rover.drive(&mut world.physics.bodies, [TORQUE; 4]);
            world.step();
            if step < 240 {
                continue;
            }
            let plugin = world.plugin.as_ref().unwrap();
            for (k, wheel) in rover.wheels.unwrap().into_iter().enumerate() {
                let t = plugin.wheels.get(wheel).unwrap().telemetry();
                let c = f64::from(t.component(ReactionComponent::Compaction).applied.abs());
                let n = f64::from(t.component(ReactionComponent::Normal).applied);
                let sums = if k < 2 { &mut front } else { &mut rear };
                sums.0 += c;
                sums.1 += n;
            }
            moved = world.physics.bodies[rover.chassis].translation().x - x;
        }
        let (front, rear) = (front.0 / front.1, rear.0 / rear.1);
        println!(
            "ruts {ruts}: compaction per load front {front:.3}, rear {rear:.3}, moved {moved:.1} m"
        );
        assert!(moved > 3.0, "the rover drove: {moved} m");
        (front, rear)
    };
    let (front, rear) = compaction(true);
    assert!(
        rear < 0.8 * front,
        "in the ruts, per newton of load: rear {rear} against front {front}"
    );
    let (front, rear) = compaction(false);
    assert!(
        rear > front,
        "without ruts, per newton of load: rear {rear} against front {front}"
    );
}

/// A record lies in its collider's frame: a wheel resting on a trimesh
/// soil carried by a moving body (both at 1 m/s) keeps pressing the same
/// cells of it while both travel 2 m, so its rut stays one footprint.
#[test]
fn a_record_moves_with_its_collider() {
    use rapier_terramech::{RecordAxis, RecordSettings, WheelBuilder};
    use rapier3d::prelude::*;
    use testbed::world::SoilWorld;

    let mut world = SoilWorld::new(1.0 / 60.0, true);
    let platform = world
        .physics
        .bodies
        .insert(RigidBodyBuilder::kinematic_velocity_based().linvel(Vector::new(0.0, 1.0, 0.0)));
    // Two triangles of the plane z = 0, 20 m square.
    let vertices = vec![
        Vector::new(-10.0, -10.0, 0.0),
        Vector::new(10.0, -10.0, 0.0),
        Vector::new(10.0, 10.0, 0.0),
        Vector::new(-10.0, 10.0, 0.0),
    ];
    let soil = world.physics.colliders.insert_with_parent(
        ColliderBuilder::trimesh(vertices, vec![[0, 1, 2], [0, 2, 3]]).unwrap(),
        platform,
        &mut world.physics.bodies,
    );
    let wheel_body = world.physics.bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, 0.3))
            .linvel(Vector::new(0.0, 1.0, 0.0))
            .additional_mass(40.0)
            .can_sleep(false),
    );
    let collider = world.physics.colliders.insert_with_parent(
        ColliderBuilder::ball(0.3).density(0.0),
        wheel_body,
        &mut world.physics.bodies,
    );
    let plugin = world.plugin.as_mut().unwrap();
    plugin.soils.insert(
        soil,
        Model::WongReece(Preset::LeteSand.soil().wong_reece.unwrap()),
    );
    let settings = RecordSettings {
        up: RecordAxis::Z,
        ..RecordSettings::default()
    };
    plugin.soils.keep_record(soil, settings).unwrap();
    let spec = WheelBuilder::new(collider, 0.3, 0.2)
        .axle(Vector::X)
        .build()
        .unwrap();
    plugin.wheels.insert(
        spec,
        &mut world.physics.colliders,
        &mut world.physics.bodies,
    );
    for _ in 0..120 {
        world.step();
    }
    let travelled = world.physics.bodies[platform].translation().y;
    let wheel_y = world.physics.bodies[wheel_body].translation().y;
    let record = world.plugin.as_ref().unwrap().soils.record(soil).unwrap();
    println!(
        "platform {travelled:.2} m, wheel {wheel_y:.2} m, rut {:.4} m over {:.4} m^2",
        record.depth_at(0.0, 0.0),
        record.rut_area()
    );
    assert!(
        travelled > 1.9 && (wheel_y - travelled).abs() < 0.05,
        "the wheel rode along"
    );
    assert!(
        record.depth_at(0.0, 0.0) > 0.0,
        "a rut under the wheel, in the platform's frame"
    );
    // The footprint: a patch of 0.2 m by a few cells, not a 2 m track.
    assert!(record.rut_area() < 0.1, "{} m^2", record.rut_area());
}
