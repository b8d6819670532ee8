//! Ray-cast vehicles on soil: a chassis body whose wheels are not bodies,
//! each with its own spin and suspension, in the vocabulary of Rapier's
//! `DynamicRayCastVehicleController` (chassis connection point,
//! suspension direction, axle, rest length, travel, stiffness, damping).
//!
//! Each wheel finds its ground as its [`GroundQuery`] says: by default the
//! ray along its suspension, as Rapier's controller does, whose hit's plane
//! the wheel's cylinder meets; or the cylinder's own contact against the
//! colliders around it (the body wheels' query), which rests on a ridge or
//! a kerb's edge where a ray drops into the gap beside it. On a soil
//! collider the wheel sinks by the model and meets the soil's reaction; on
//! any other collider it is a rigid wheel with that collider's friction.
//! The wheel is massless along its suspension, so the suspension carries
//! what the soil bears at the wheel's sinkage.
//!
//! Before each Rapier step the wheels meet the chassis in the paper's
//! bounded rows, solved by projected Gauss-Seidel over all the vehicle's
//! wheels against the chassis' effective mass at each contact:
//! - the normal row is the suspension (spring and damper) in series with
//!   the soil's yield, taken at the step's end as the chassis closes on
//!   the ground, so a stiff, well-damped suspension does not set a rocking
//!   chassis bouncing at 1/60 s;
//! - the traction row between the spin and the chassis is the model's
//!   traction linearised in the slip velocity, taken at the step's end, so
//!   a motor whose torque falls with speed does not set the spin swinging
//!   and a steady wheel's traction is exactly the model's;
//! - the lateral row of a moving wheel is the paper's regularized row (eq.
//!   17, the body wheels' default): a damper that gives the model's force
//!   at the wheel's slip angle, up to the patch's capacity; at rest a row
//!   that holds up to the capacity, so a car parks on a side slope;
//! - the brake, the residual torque and the compaction are rows that stop
//!   the motion they act on up to their bounds and never reverse it.
//!
//! The forces on the chassis are applied for the Rapier step, as Rapier's
//! controller applies its impulses. A world whose only soil wheels are
//! ray-cast takes one Rapier step per step (the stepping strategy is for
//! body wheels).

use rapier3d::data::{Arena, Index};
use rapier3d::prelude::*;

use crate::TerramechError;
use crate::telemetry::WheelTelemetry;

/// A wheel's suspension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    /// Rest length \[m\], in (0, 100]: the hub's distance from the
    /// chassis connection point along the suspension direction when the
    /// spring is relaxed.
    pub rest_length: f32,
    /// Travel either side of the rest length \[m\], in [0, rest_length].
    pub travel: f32,
    /// Spring stiffness \[N/m\], in (0, 1e9].
    pub stiffness: f32,
    /// Damping \[N s/m\], in [0, 1e9], on the suspension's rate.
    pub damping: f32,
    /// The largest force it carries \[N\], in (0, 1e12].
    pub max_force: f32,
}

impl Suspension {
    /// A suspension of `rest_length` \[m\], `stiffness` \[N/m\] and
    /// `damping` \[N s/m\]; its travel is half the rest length and its
    /// largest force 1e12 N (unbounded in practice).
    pub fn new(rest_length: f32, stiffness: f32, damping: f32) -> Self {
        Self {
            rest_length,
            travel: 0.5 * rest_length,
            stiffness,
            damping,
            max_force: 1e12,
        }
    }

    fn validate(&self) -> Result<(), TerramechError> {
        use terramech::Domain;
        let check = |field, value: f32, unit, domain| {
            terramech::error::check(field, f64::from(value), unit, domain).map(|_| ())
        };
        check(
            "rest_length",
            self.rest_length,
            "m",
            Domain::LeftOpen(0.0, 100.0),
        )?;
        check(
            "travel",
            self.travel,
            "m",
            Domain::Closed(0.0, f64::from(self.rest_length)),
        )?;
        check(
            "stiffness",
            self.stiffness,
            "N/m",
            Domain::LeftOpen(0.0, 1e9),
        )?;
        check("damping", self.damping, "N s/m", Domain::Closed(0.0, 1e9))?;
        check(
            "max_force",
            self.max_force,
            "N",
            Domain::LeftOpen(0.0, 1e12),
        )?;
        Ok(())
    }
}

/// How a ray-cast wheel finds the ground it stands on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum GroundQuery {
    /// The first collider the ray along the suspension meets, within the
    /// suspension's travel and the wheel's reach: the wheel's cylinder
    /// meets the plane of the hit. The cheapest, and exact on any ground
    /// flat across the wheel; a wheel over a gap narrower than itself drops
    /// to the gap's floor. Where the ray meets nothing, starts inside a
    /// collider or meets a plane the wheel does not reach (a wheel in the
    /// air), the wheel falls back to [`GroundQuery::Cylinder`].
    #[default]
    Ray,
    /// The surface nearest the hub among the colliders within the wheel's
    /// reach, as a body wheel finds it: the wheel rests on the edges of a
    /// gap narrower than itself and climbs a kerb's edge. It costs a point
    /// projection onto every collider near the wheel (on a heightfield,
    /// every triangle within reach).
    Cylinder,
}

/// Builds a [`RaycastWheel`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct RaycastWheelBuilder {
    connection_point_cs: Vector,
    direction_cs: Vector,
    axle_cs: Vector,
    suspension: Suspension,
    radius: f32,
    width: f32,
    inertia: f32,
    grousers: Option<terramech::Grousers>,
    tabulated: bool,
    ground_query: GroundQuery,
}

impl RaycastWheelBuilder {
    /// A wheel hung at `connection_point_cs` (chassis frame \[m\]) on
    /// `suspension`, of `radius` and `width` \[m\], each in (0, 100], and
    /// spin `inertia` \[kg m^2\], in (0, 1e6]. The suspension points down
    /// the chassis' -Y and the axle along its -Z (x forward, y up), unless
    /// set.
    pub fn new(
        connection_point_cs: Vector,
        suspension: Suspension,
        radius: f32,
        width: f32,
        inertia: f32,
    ) -> Self {
        Self {
            connection_point_cs,
            direction_cs: -Vector::Y,
            axle_cs: -Vector::Z,
            suspension,
            radius,
            width,
            inertia,
            grousers: None,
            tabulated: true,
            ground_query: GroundQuery::Ray,
        }
    }

    /// The suspension direction in the chassis frame, from the connection
    /// point towards the wheel (any non-zero length).
    pub fn direction(mut self, direction_cs: Vector) -> Self {
        self.direction_cs = direction_cs;
        self
    }

    /// The axle in the chassis frame (any non-zero length); a positive
    /// spin about it rolls the wheel forward.
    pub fn axle(mut self, axle_cs: Vector) -> Self {
        self.axle_cs = axle_cs;
        self
    }

    /// Lugs on the rim (see [`terramech::Grousers`]).
    pub fn grousers(mut self, grousers: terramech::Grousers) -> Self {
        self.grousers = Some(grousers);
        self
    }

    /// Whether the wheel reads a Wong-Reece soil's law from a
    /// [`terramech::ContactTable`] (the default), which the plugin keeps one
    /// of per soil and wheel size met, within
    /// [`terramech::ContactTable::TOLERANCE`] of the quadrature at a
    /// fraction of its cost (in a rut, within
    /// [`terramech::ContactTable::RUT_TOLERANCE`]), or integrates the law
    /// every step, as body wheels do. Cone-index soils are closed-form and
    /// need no table.
    pub fn tabulated(mut self, tabulated: bool) -> Self {
        self.tabulated = tabulated;
        self
    }

    /// How the wheel finds its ground (default [`GroundQuery::Ray`]).
    pub fn ground_query(mut self, ground_query: GroundQuery) -> Self {
        self.ground_query = ground_query;
        self
    }

    /// Validates the wheel.
    pub fn build(self) -> Result<RaycastWheel, TerramechError> {
        self.suspension.validate()?;
        let mut geometry = terramech::Wheel::new(f64::from(self.radius), f64::from(self.width))?;
        if let Some(grousers) = self.grousers {
            geometry = geometry.with_grousers(grousers);
        }
        terramech::error::check(
            "inertia",
            f64::from(self.inertia),
            "kg m^2",
            terramech::Domain::LeftOpen(0.0, 1e6),
        )?;
        let unit = |field, v: Vector| {
            let length = v.length();
            (length.is_finite() && length > 1e-6)
                .then(|| v / length)
                .ok_or(TerramechError::Vector(
                    field,
                    v.x,
                    v.y,
                    v.z,
                    ", non-zero direction",
                ))
        };
        let direction_cs = unit("direction", self.direction_cs)?;
        let axle_cs = unit("axle", self.axle_cs)?;
        let p = self.connection_point_cs;
        if !p.is_finite() {
            return Err(TerramechError::Vector(
                "connection_point",
                p.x,
                p.y,
                p.z,
                " point",
            ));
        }
        Ok(RaycastWheel {
            connection_point_cs: self.connection_point_cs,
            direction_cs,
            axle_cs,
            suspension: self.suspension,
            geometry,
            inertia: self.inertia,
            engine_torque: 0.0,
            brake: 0.0,
            steering: 0.0,
            spin: 0.0,
            suspension_length: self.suspension.rest_length,
            sinkage: None,
            travel: 1.0,
            traction_slope: None,
            held: None,
            normal_before: None,
            floor_before: None,
            tabulated: self.tabulated,
            ground_query: self.ground_query,
            table: None,
            telemetry: RaycastWheelTelemetry::default(),
        })
    }
}

/// What a ray-cast wheel reports after each step: the body wheels'
/// telemetry (the applied components are what its rows applied), and its
/// suspension and spin.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RaycastWheelTelemetry {
    /// As a body wheel's.
    pub wheel: WheelTelemetry,
    /// The hub's distance from the connection point \[m\].
    pub suspension_length: f32,
    /// The force the suspension carries \[N\].
    pub suspension_force: f32,
    /// The spin \[rad/s\], positive rolling forward.
    pub spin: f32,
    /// The hub in world space \[m\], where to draw the wheel.
    pub hub_ws: Vector,
    /// The axle in world space (unit, steered).
    pub axle_ws: Vector,
}

/// A wheel of a [`SoilVehicle`]: its geometry, the controls the user sets
/// before each step, and its state.
#[derive(Debug, Clone, PartialEq)]
pub struct RaycastWheel {
    pub(crate) connection_point_cs: Vector,
    pub(crate) direction_cs: Vector,
    pub(crate) axle_cs: Vector,
    pub(crate) suspension: Suspension,
    pub(crate) geometry: terramech::Wheel,
    pub(crate) inertia: f32,
    /// Drive torque about the axle \[N m\], positive forward.
    pub engine_torque: f32,
    /// Brake torque \[N m\], >= 0: it slows the spin and never reverses it.
    pub brake: f32,
    /// Steering angle \[rad\] about the suspension direction.
    pub steering: f32,
    pub(crate) spin: f32,
    pub(crate) suspension_length: f32,
    /// The sinkage the soil under it has yielded to \[m\], below the
    /// collider's own surface, None off the soil: a plastic soil's memory,
    /// never read back from the telemetry.
    pub(crate) sinkage: Option<f32>,
    /// The direction it last travelled along its heading, +-1.
    pub(crate) travel: f32,
    /// The traction's slope the step last evaluated, reused while the
    /// wheel stays near where it was taken.
    pub(crate) traction_slope: Option<crate::step::TractionSlope>,
    /// What its rows along the ground held at the last step's end, the
    /// next step's first guess; None after a step off the ground.
    pub(crate) held: Option<crate::step::HeldRows>,
    /// The soil law's normal force and the one the soil applied at the
    /// last step \[N\], None off the soil: what carried the wheel
    /// (`rows::carried`).
    pub(crate) normal_before: Option<[f32; 2]>,
    /// The rut depth it stood on at the last step \[m\], None off the
    /// soil.
    pub(crate) floor_before: Option<f32>,
    pub(crate) tabulated: bool,
    pub(crate) ground_query: GroundQuery,
    /// The index of the table of the soil it last touched among the
    /// plugin's, when tabulated.
    pub(crate) table: Option<usize>,
    pub(crate) telemetry: RaycastWheelTelemetry,
}

impl RaycastWheel {
    /// The spin \[rad/s\], positive rolling forward.
    pub fn spin(&self) -> f32 {
        self.spin
    }

    /// Sets the spin \[rad/s\] (a vehicle set rolling).
    pub fn set_spin(&mut self, spin: f32) {
        if spin.is_finite() {
            self.spin = spin;
        }
    }

    /// The wheel's geometry.
    pub fn geometry(&self) -> &terramech::Wheel {
        &self.geometry
    }

    /// The last step's telemetry.
    pub fn telemetry(&self) -> &RaycastWheelTelemetry {
        &self.telemetry
    }
}

/// A chassis body and its ray-cast wheels.
#[derive(Debug, Clone, PartialEq)]
pub struct SoilVehicle {
    /// The chassis.
    pub chassis: RigidBodyHandle,
    /// The wheels.
    pub wheels: Vec<RaycastWheel>,
}

impl SoilVehicle {
    /// A vehicle of `chassis` (a dynamic body) with `wheels`.
    pub fn new(chassis: RigidBodyHandle, wheels: Vec<RaycastWheel>) -> Self {
        Self { chassis, wheels }
    }
}

/// The handle of a vehicle in a [`SoilVehicleSet`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SoilVehicleHandle(pub Index);

/// The ray-cast vehicles.
#[derive(Debug, Clone, Default)]
pub struct SoilVehicleSet {
    pub(crate) vehicles: Arena<SoilVehicle>,
}

impl SoilVehicleSet {
    /// Registers `vehicle`.
    pub fn insert(&mut self, vehicle: SoilVehicle) -> SoilVehicleHandle {
        SoilVehicleHandle(self.vehicles.insert(vehicle))
    }

    /// Unregisters a vehicle.
    pub fn remove(&mut self, handle: SoilVehicleHandle) -> Option<SoilVehicle> {
        self.vehicles.remove(handle.0)
    }

    /// The vehicle of `handle`.
    pub fn get(&self, handle: SoilVehicleHandle) -> Option<&SoilVehicle> {
        self.vehicles.get(handle.0)
    }

    /// The vehicle of `handle`, mutably (to set its controls).
    pub fn get_mut(&mut self, handle: SoilVehicleHandle) -> Option<&mut SoilVehicle> {
        self.vehicles.get_mut(handle.0)
    }

    /// Number of vehicles.
    pub fn len(&self) -> usize {
        self.vehicles.len()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.vehicles.is_empty()
    }
}
