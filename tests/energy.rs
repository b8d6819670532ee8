//! Soil only takes energy: an undriven wheel or rover on level soil never
//! gains kinetic energy, whatever its start (implicit rows, with and
//! without regularization, at 60 and 240 Hz). The explicit form is not
//! claimed: the paper shows it going unstable without damping.

use proptest::prelude::*;
use rapier_terramech::{ApplicationMode, Regularization};
use rapier3d::prelude::*;
use terramech::{Decomposition, Model, Preset};
use testbed::rig::{INERTIA, MASS, RADIUS, Rig};
use testbed::rover::Rover;
use testbed::world::SoilWorld;

fn model(index: usize) -> Model {
    const WONG_REECE: [Preset; 5] = [
        Preset::Table1,
        Preset::DrySand,
        Preset::LeteSand,
        Preset::ClayeySoil,
        Preset::LunarRegolith,
    ];
    match index {
        k if k < WONG_REECE.len() => Model::WongReece(WONG_REECE[k].soil().wong_reece.unwrap()),
        k => Model::ConeIndex(
            Preset::Table1.soil().cone_index.unwrap(),
            if k % 2 == 0 {
                Decomposition::ForceEquivalent
            } else {
                Decomposition::TorqueEquivalent
            },
        ),
    }
}

fn regularization(on: bool) -> Regularization {
    if on {
        Regularization::ALL
    } else {
        Regularization::default()
    }
}

fn kinetic_energy(world: &SoilWorld) -> f32 {
    world
        .physics
        .bodies
        .iter()
        .filter(|(_, b)| b.is_dynamic())
        .map(|(_, b)| b.kinetic_energy())
        .sum()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn undriven_wheel_never_gains_kinetic_energy(
        soil in 0usize..7,
        vx in -4.0f32..4.0,
        omega in -20.0f32..20.0,
        regularized in any::<bool>(),
        fast in any::<bool>(),
    ) {
        let dt = if fast { 1.0 / 240.0 } else { 1.0 / 60.0 };
        let model = model(soil);
        let z0 = model
            .sinkage_for_load(&terramech::Wheel::paper(), testbed::rig::LOAD, 0.0)
            .unwrap_or(0.01) as f32;
        let mut rig = Rig::new(model, |w| w.regularization(regularization(regularized)), dt, RADIUS - z0);
        for _ in 0..(1.0 / dt) as usize {
            rig.step();
        }
        let body = &mut rig.world.physics.bodies[rig.body];
        body.set_linvel(Vector::new(vx, 0.0, 0.0), true);
        body.set_angvel(Vector::new(0.0, omega, 0.0), true);
        let energy = |rig: &Rig| {
            0.5 * MASS * rig.vx().powi(2)
                + 0.5 * MASS * rig.world.physics.bodies[rig.body].linvel().z.powi(2)
                + 0.5 * INERTIA * rig.omega().powi(2)
        };
        let start = energy(&rig);
        let mut most = start;
        for _ in 0..(2.0 / dt) as usize {
            rig.step();
            most = most.max(energy(&rig));
        }
        prop_assert!(
            most <= start * 1.001 + 0.05,
            "kinetic energy rose from {start} J to {most} J"
        );
    }

    #[test]
    fn undriven_rover_never_gains_kinetic_energy(
        soil in 0usize..5,
        vx in -3.0f32..3.0,
        vy in -1.0f32..1.0,
        yaw_rate in -1.0f32..1.0,
        regularized in any::<bool>(),
    ) {
        let (mut world, _) = SoilWorld::on_soil_box(Some(model(soil)), 1.0 / 60.0, Rotation::IDENTITY);
        let rover = Rover::spawn_in(
            &mut world,
            Pose::IDENTITY,
            ApplicationMode::Implicit,
            regularization(regularized),
        );
        for _ in 0..90 {
            world.step();
        }
        let centre = world.physics.bodies[rover.chassis].translation();
        for body in std::iter::once(rover.chassis).chain(rover.wheel_bodies) {
            let b = &mut world.physics.bodies[body];
            let r = b.translation() - centre;
            let omega = Vector::new(0.0, 0.0, yaw_rate);
            b.set_linvel(Vector::new(vx, vy, 0.0) + omega.cross(r), true);
            b.set_angvel(omega, true);
        }
        let start = kinetic_energy(&world);
        let mut most = start;
        for _ in 0..120 {
            world.step();
            most = most.max(kinetic_energy(&world));
        }
        prop_assert!(
            most <= start * 1.001 + 0.5,
            "kinetic energy rose from {start} J to {most} J"
        );
    }
}
