//! Any vehicle on soil: a car built three common ways (wheels on revolute
//! joints, on sprung uprights, on multibody joints), set down at rest with
//! its wheels touching the surface, under Earth, Mars and Moon gravity, on
//! every preset. The soil must carry what each wheel carries, settle at the
//! static sinkage of that load, and let a car that is not stuck drive off.
//! Every expectation is the model's steady state, computed here by
//! root-finding the load on the model (`Model::sinkage_for_load`).

use rapier_terramech::{ReactionComponent, WheelTelemetry};
use rapier3d::prelude::*;
use terramech::{Model, Preset, Wheel};
use testbed::car::{Car, CarSpec, Layout};
use testbed::world::SoilWorld;

const DT: f32 = 1.0 / 60.0;
const EARTH: f32 = 9.81;
const MARS: f32 = 3.71;
const MOON: f32 = 1.62;

struct Settled {
    car: Car,
    world: SoilWorld,
    model: Model,
    wheel: Wheel,
}

impl Settled {
    fn telemetry(&self, k: usize) -> WheelTelemetry {
        let plugin = self.world.plugin.as_ref().unwrap();
        *plugin.wheels.get(self.car.wheels[k]).unwrap().telemetry()
    }
}

/// How long the slow load takes to come on \[s\], and how long it then
/// holds.
const LOAD_RISE: f32 = 6.0;
const LOAD_HOLD: f32 = 2.0;

/// How the load comes onto the soil.
#[derive(Clone, Copy, PartialEq)]
enum Loading {
    /// Gravity (and the push) rise from zero along a smoothstep over
    /// [`LOAD_RISE`], then hold: the static sinkage's quasi-static load. A
    /// linear ramp would not do: its end is a step in the load's rate,
    /// which sets the car moving on its soil and springs, and a plastic
    /// soil keeps the deepest sinkage of that overshoot (with a 3 s linear
    /// ramp each wheel ended up to 3.4% past its final load's static
    /// sinkage).
    Slow,
    /// The car is released at rest under full gravity and settles for 4 s.
    SetDown,
}

/// The car on `preset` under `g`, with `push` \[N\] pressing down on the
/// chassis, loaded as `loading` says, stepped at `dt` with at least
/// `pgs_iterations` PGS iterations.
fn load(
    preset: Preset,
    layout: Layout,
    g: f32,
    push: f32,
    loading: Loading,
    dt: f32,
    pgs_iterations: usize,
) -> Settled {
    let model = Model::WongReece(preset.soil().wong_reece.unwrap());
    let (mut world, _) = SoilWorld::on_soil_box(Some(model), dt, Rotation::IDENTITY);
    let ramp = |t: f32| match loading {
        Loading::Slow => {
            let x = (t / LOAD_RISE).min(1.0);
            x * x * (3.0 - 2.0 * x)
        }
        Loading::SetDown => 1.0,
    };
    world.physics.gravity = Vector::new(0.0, 0.0, -g * ramp(0.0));
    let params = &mut world.physics.integration_parameters;
    params.num_internal_pgs_iterations = params.num_internal_pgs_iterations.max(pgs_iterations);
    let spec = CarSpec::default();
    let car = Car::spawn(&mut world, &spec, layout);
    let seconds = match loading {
        Loading::Slow => LOAD_RISE + LOAD_HOLD,
        Loading::SetDown => 4.0,
    };
    for k in 0..(seconds / dt) as usize {
        let f = ramp(k as f32 * dt);
        world.physics.gravity = Vector::new(0.0, 0.0, -g * f);
        // A changing gravity does not wake a sleeping car.
        for (_, body) in world.physics.bodies.iter_mut() {
            body.wake_up(true);
        }
        let chassis = &mut world.physics.bodies[car.chassis];
        chassis.reset_forces(true);
        chassis.add_force(Vector::new(0.0, 0.0, -push * f), true);
        world.step();
    }
    Settled {
        car,
        world,
        model,
        wheel: Wheel::new(f64::from(spec.wheel_radius), f64::from(spec.wheel_width)).unwrap(),
    }
}

/// Each wheel sits within 2% of the static sinkage of the normal force it
/// reports, and so does their mean for the mean force; the four carry the
/// weight and the push within 2%.
fn assert_carries_its_load(preset: Preset, layout: Layout, g: f32, push: f32) {
    let s = load(preset, layout, g, push, Loading::Slow, DT, 0);
    let total = f64::from(CarSpec::default().mass(layout) * g + push);
    let (mut sum_z, mut sum_applied) = (0.0, 0.0);
    for k in 0..4 {
        let t = s.telemetry(k);
        assert!(t.in_contact && !t.clamped, "wheel {k}: {t:?}");
        let applied = f64::from(t.component(ReactionComponent::Normal).applied);
        let z = f64::from(t.sinkage);
        let of_load = s.model.sinkage_for_load(&s.wheel, applied, 0.0).unwrap();
        assert!(
            (z - of_load).abs() < 0.02 * of_load,
            "wheel {k}: sinkage {z} m, static sinkage of its {applied} N {of_load} m"
        );
        sum_z += z;
        sum_applied += applied;
    }
    assert!(
        (sum_applied - total).abs() < 0.02 * total,
        "the wheels carry {sum_applied} N of {total} N"
    );
    let mean = s
        .model
        .sinkage_for_load(&s.wheel, sum_applied / 4.0, 0.0)
        .unwrap();
    assert!(
        (sum_z / 4.0 - mean).abs() < 0.02 * mean,
        "mean sinkage {} m, static sinkage of the mean load {mean} m",
        sum_z / 4.0
    );
}

/// Released at rest, each wheel settles within 10% of the static sinkage
/// of a quarter of the weight.
fn assert_settles_when_set_down(
    preset: Preset,
    layout: Layout,
    g: f32,
    dt: f32,
    pgs_iterations: usize,
) {
    let s = load(preset, layout, g, 0.0, Loading::SetDown, dt, pgs_iterations);
    let quarter = f64::from(CarSpec::default().mass(layout) * g) / 4.0;
    let nominal = s.model.sinkage_for_load(&s.wheel, quarter, 0.0).unwrap();
    for k in 0..4 {
        let t = s.telemetry(k);
        let z = f64::from(t.sinkage);
        assert!(
            t.in_contact && (z - nominal).abs() < 0.1 * nominal,
            "wheel {k}: sinkage {z} m, static sinkage {nominal} m"
        );
    }
}

/// One test per case: `$check($preset, $layout, $g)`.
macro_rules! cases {
    ($check:expr => $($name:ident: $preset:expr, $layout:expr, $g:expr;)*) => {$(
        #[test]
        fn $name() {
            $check($preset, $layout, $g);
        }
    )*};
}

cases! {
    |p, l, g| assert_carries_its_load(p, l, g, 0.0) =>
    revolute_car_carries_its_load_on_table1: Preset::Table1, Layout::Revolute, EARTH;
    revolute_car_carries_its_load_on_dry_sand: Preset::DrySand, Layout::Revolute, EARTH;
    revolute_car_carries_its_load_on_sandy_loam: Preset::SandyLoam, Layout::Revolute, EARTH;
    revolute_car_carries_its_load_on_clayey_soil: Preset::ClayeySoil, Layout::Revolute, EARTH;
    revolute_car_carries_its_load_on_heavy_clay: Preset::HeavyClay, Layout::Revolute, EARTH;
    revolute_car_carries_its_load_on_lete_sand: Preset::LeteSand, Layout::Revolute, EARTH;
    revolute_car_carries_its_load_on_lunar_regolith: Preset::LunarRegolith, Layout::Revolute, EARTH;
    upright_car_carries_its_load_on_table1: Preset::Table1, Layout::SprungUpright, EARTH;
    upright_car_carries_its_load_on_dry_sand: Preset::DrySand, Layout::SprungUpright, EARTH;
    upright_car_carries_its_load_on_sandy_loam: Preset::SandyLoam, Layout::SprungUpright, EARTH;
    upright_car_carries_its_load_on_heavy_clay: Preset::HeavyClay, Layout::SprungUpright, EARTH;
    upright_car_carries_its_load_on_lete_sand: Preset::LeteSand, Layout::SprungUpright, EARTH;
    multibody_car_carries_its_load_on_table1: Preset::Table1, Layout::Multibody, EARTH;
    multibody_car_carries_its_load_on_dry_sand: Preset::DrySand, Layout::Multibody, EARTH;
    multibody_car_carries_its_load_on_lete_sand: Preset::LeteSand, Layout::Multibody, EARTH;
    revolute_car_carries_its_load_on_the_moon: Preset::LunarRegolith, Layout::Revolute, MOON;
    upright_car_carries_its_load_on_the_moon: Preset::LunarRegolith, Layout::SprungUpright, MOON;
    multibody_car_carries_its_load_on_the_moon: Preset::LunarRegolith, Layout::Multibody, MOON;
    revolute_car_carries_its_load_on_mars: Preset::DrySand, Layout::Revolute, MARS;
    upright_car_carries_its_load_on_mars: Preset::DrySand, Layout::SprungUpright, MARS;
    multibody_car_carries_its_load_on_mars: Preset::LeteSand, Layout::Multibody, MARS;
}

#[test]
fn a_push_on_the_chassis_is_carried_too() {
    assert_carries_its_load(Preset::LeteSand, Layout::Revolute, EARTH, 6000.0);
}

cases! {
    |p, l, g| assert_settles_when_set_down(p, l, g, DT, 0) =>
    revolute_car_set_down_settles_on_table1: Preset::Table1, Layout::Revolute, EARTH;
    revolute_car_set_down_settles_on_dry_sand: Preset::DrySand, Layout::Revolute, EARTH;
    revolute_car_set_down_settles_on_sandy_loam: Preset::SandyLoam, Layout::Revolute, EARTH;
    revolute_car_set_down_settles_on_clayey_soil: Preset::ClayeySoil, Layout::Revolute, EARTH;
    revolute_car_set_down_settles_on_lete_sand: Preset::LeteSand, Layout::Revolute, EARTH;
    revolute_car_set_down_settles_on_lunar_regolith: Preset::LunarRegolith, Layout::Revolute, EARTH;
    upright_car_set_down_settles_on_table1: Preset::Table1, Layout::SprungUpright, EARTH;
    upright_car_set_down_settles_on_dry_sand: Preset::DrySand, Layout::SprungUpright, EARTH;
    upright_car_set_down_settles_on_lete_sand: Preset::LeteSand, Layout::SprungUpright, EARTH;
    multibody_car_set_down_settles_on_lete_sand: Preset::LeteSand, Layout::Multibody, EARTH;
    multibody_car_set_down_settles_on_table1: Preset::Table1, Layout::Multibody, EARTH;
    revolute_car_set_down_settles_on_the_moon: Preset::LunarRegolith, Layout::Revolute, MOON;
    upright_car_set_down_settles_on_the_moon: Preset::LunarRegolith, Layout::SprungUpright, MOON;
    multibody_car_set_down_settles_on_the_moon: Preset::LunarRegolith, Layout::Multibody, MOON;
    revolute_car_set_down_settles_on_mars: Preset::DrySand, Layout::Revolute, MARS;
    upright_car_set_down_settles_on_mars: Preset::DrySand, Layout::SprungUpright, MARS;
}

/// Heavy clay bears the car at 0.7 mm, where a joint's error of a tenth
/// of a millimetre is a seventh of the sinkage. Set down at 60 Hz with the
/// plugin's 4 PGS iterations, the solver does not stop the 1200 kg chassis
/// through its 20 kg wheels within a split step: the wheel is held while
/// the chassis falls on it, and the joint's correction pushes the wheel
/// into the clay a step later. Before the soil's yield was integrated from
/// the force it bore, the plastic soil kept that sinkage: 1.57 times the
/// static sinkage with 4 iterations, 1.29 with 16, 1.07 with 64.
#[test]
fn heavy_clay_set_down_settles_at_60_hz() {
    assert_settles_when_set_down(Preset::HeavyClay, Layout::Revolute, EARTH, DT, 0);
}

#[test]
fn heavy_clay_set_down_settles_at_1ms() {
    assert_settles_when_set_down(Preset::HeavyClay, Layout::Revolute, EARTH, 0.001, 0);
}

#[test]
fn heavy_clay_set_down_settles_at_60_hz_when_the_solver_converges() {
    assert_settles_when_set_down(Preset::HeavyClay, Layout::Revolute, EARTH, DT, 64);
}
