//! Wheels: registration, settings and telemetry.

use std::collections::HashMap;

use foldhash::fast::FixedState;
use rapier3d::data::{Arena, Index};
use rapier3d::prelude::*;

use crate::TerramechError;
use crate::step::{ExplicitWheel, Row, StepMemory, WheelJoints};
use crate::telemetry::WheelTelemetry;

/// How the soil's reaction is applied to a wheel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ApplicationMode {
    /// Bounded velocity constraints solved with the rest of the system (the
    /// paper's eqs. 13-17). The default.
    Implicit,
    /// Forces computed from the state at the step's start (the paper's
    /// eq. 11), for comparison. `damping_ratio` eta = d_z / k_z \[s\], >= 0,
    /// adds vertical damping eta k (-v_n), with k the soil's tangent
    /// stiffness dF_n/dz at the current sinkage.
    Explicit {
        /// Vertical damping ratio eta \[s\], >= 0 (the paper uses 0.1 s).
        damping_ratio: f32,
    },
}

/// Which rows are regularized (the paper's eq. 17): bounds at the model's
/// full-slip force and an adaptive damping d = lambda_D / |u^k|, instead of
/// bounds at the desired force |lambda_D| with a hard row. The normal row is
/// never regularized (a regularized normal lets the wheel creep down).
///
/// The default is the paper's: hard longitudinal rows. The lateral row,
/// which the paper's planar wheel has not, is regularized by default: hard,
/// its bound is the force at the step-start slip angle, which collapses
/// once the row grips, and the force chatters from step to step on a side
/// slope.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Regularization {
    /// The traction row F_t.
    pub traction: bool,
    /// The compaction row F_c.
    pub compaction: bool,
    /// The residual torque row T_rr.
    pub residual_torque: bool,
    /// The lateral row F_y (bounded by the patch's lateral capacity; a
    /// wheel at rest holds it with a hard row either way).
    pub lateral: bool,
}

impl Default for Regularization {
    fn default() -> Self {
        Self {
            traction: false,
            compaction: false,
            residual_torque: false,
            lateral: true,
        }
    }
}

impl Regularization {
    /// Every regularizable row regularized.
    pub const ALL: Self = Self {
        traction: true,
        compaction: true,
        residual_torque: true,
        lateral: true,
    };

    /// No row regularized: the paper's hard rows, and a hard lateral row.
    pub const NONE: Self = Self {
        traction: false,
        compaction: false,
        residual_torque: false,
        lateral: false,
    };
}

/// Builds a wheel for [`WheelSet::insert`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct WheelBuilder {
    collider: ColliderHandle,
    radius: f32,
    width: Option<f32>,
    axle: Vector,
    grousers: Option<terramech::Grousers>,
    mode: ApplicationMode,
    regularization: Regularization,
}

impl WheelBuilder {
    /// A wheel for `collider` (on a dynamic body, centred on the wheel) of
    /// `radius` \[m\], in (0, 100], and `width` \[m\], in (0, 100]; axle
    /// along the body's local Y axis, implicit, `Regularization::default()`.
    pub fn new(collider: ColliderHandle, radius: f32, width: f32) -> Self {
        Self {
            collider,
            radius,
            width: Some(width),
            axle: Vector::Y,
            grousers: None,
            mode: ApplicationMode::Implicit,
            regularization: Regularization::default(),
        }
    }

    /// A wheel for `collider` read from its shape, so that it cannot
    /// disagree with it: a cylinder or a rounded cylinder gives the radius,
    /// the width (its height) and the axle (its axis, in the body's frame
    /// through the collider's position on it); a ball gives the radius,
    /// with the axle along the body's Y, and needs [`Self::width`]. Other
    /// shapes are a [`TerramechError::WheelShape`]; use [`Self::new`].
    ///
    /// ```
    /// use rapier3d::prelude::*;
    /// use rapier_terramech::WheelBuilder;
    /// let mut bodies = RigidBodySet::new();
    /// let mut colliders = ColliderSet::new();
    /// let body = bodies.insert(RigidBodyBuilder::dynamic());
    /// let tyre = ColliderBuilder::cylinder(0.1, 0.3)
    ///     .rotation(Vector::X * std::f32::consts::FRAC_PI_2);
    /// let handle = colliders.insert_with_parent(tyre, body, &mut bodies);
    /// let wheel = WheelBuilder::from_collider(handle, &colliders)?.build()?;
    /// assert_eq!((wheel.radius(), wheel.width()), (0.3, 0.2));
    /// # Ok::<(), rapier_terramech::TerramechError>(())
    /// ```
    pub fn from_collider(
        collider: ColliderHandle,
        colliders: &ColliderSet,
    ) -> Result<Self, TerramechError> {
        let c = colliders
            .get(collider)
            .ok_or(TerramechError::UnknownCollider(collider))?;
        let axis = c
            .position_wrt_parent()
            .map_or(Vector::Y, |pose| pose.rotation * Vector::Y);
        let shape = c.shape();
        let (radius, width, axle) = if let Some(cylinder) = shape.as_cylinder() {
            (cylinder.radius, Some(2.0 * cylinder.half_height), axis)
        } else if let Some(round) = shape.as_round_cylinder() {
            let (inner, border) = (&round.inner_shape, round.border_radius);
            (
                inner.radius + border,
                Some(2.0 * (inner.half_height + border)),
                axis,
            )
        } else if let Some(ball) = shape.as_ball() {
            (ball.radius, None, Vector::Y)
        } else {
            return Err(TerramechError::WheelShape(
                collider,
                format!("{:?}", shape.shape_type()),
            ));
        };
        Ok(Self {
            width,
            axle,
            ..Self::new(collider, radius, 0.0)
        })
    }

    /// The wheel's radius \[m\], in (0, 100]: to override the collider's.
    pub fn radius(mut self, radius: f32) -> Self {
        self.radius = radius;
        self
    }

    /// The wheel's width \[m\], in (0, 100]: for a ball collider, which
    /// has none, or to override the collider's.
    pub fn width(mut self, width: f32) -> Self {
        self.width = Some(width);
        self
    }

    /// The axle direction in the body's frame (any non-zero length). A
    /// positive spin about it rolls the wheel forward.
    pub fn axle(mut self, axle: Vector) -> Self {
        self.axle = axle;
        self
    }

    /// Lugs on the rim (default: none, a smooth wheel); see
    /// [`terramech::Grousers`] for how they shear the soil. The collider
    /// stays the rim's: the lugs add shear, not a shape.
    pub fn grousers(mut self, grousers: terramech::Grousers) -> Self {
        self.grousers = Some(grousers);
        self
    }

    /// Implicit (default) or explicit application.
    pub fn mode(mut self, mode: ApplicationMode) -> Self {
        self.mode = mode;
        self
    }

    /// Which rows are regularized (default: [`Regularization::default()`],
    /// the paper's hard longitudinal rows and a regularized lateral row).
    pub fn regularization(mut self, regularization: Regularization) -> Self {
        self.regularization = regularization;
        self
    }

    /// Validates the wheel.
    pub fn build(self) -> Result<Wheel, TerramechError> {
        let width = self.width.ok_or(TerramechError::MissingWidth)?;
        let mut geometry = terramech::Wheel::new(f64::from(self.radius), f64::from(width))?;
        if let Some(grousers) = self.grousers {
            geometry = geometry.with_grousers(grousers);
        }
        let length = self.axle.length();
        if !length.is_finite() || length < 1e-6 {
            return Err(TerramechError::Axle(self.axle.x, self.axle.y, self.axle.z));
        }
        if let ApplicationMode::Explicit { damping_ratio } = self.mode {
            terramech::error::check(
                "damping_ratio",
                f64::from(damping_ratio),
                "s",
                terramech::Domain::NonNegative,
            )?;
        }
        Ok(Wheel {
            collider: self.collider,
            geometry,
            axle_local: self.axle / length,
            mode: self.mode,
            regularization: self.regularization,
            telemetry: WheelTelemetry::default(),
            joints: None,
            rows: [Row::default(); 5],
            memory: StepMemory::default(),
            explicit: None,
            user_fast_rotation: false,
        })
    }
}

/// A registered wheel: its geometry, how its reaction is applied, and the
/// last step's telemetry. [`WheelBuilder::build`] makes one,
/// [`WheelSet::insert`] registers it.
#[derive(Debug, Clone, PartialEq)]
pub struct Wheel {
    pub(crate) collider: ColliderHandle,
    pub(crate) geometry: terramech::Wheel,
    pub(crate) axle_local: Vector,
    pub(crate) mode: ApplicationMode,
    pub(crate) regularization: Regularization,
    pub(crate) telemetry: WheelTelemetry,
    pub(crate) joints: Option<WheelJoints>,
    /// The rows of the last pre-step, indexed by `ReactionComponent`.
    pub(crate) rows: [Row; 5],
    /// What its stages carry to the next step.
    pub(crate) memory: StepMemory,
    /// An explicit wheel's forces since the start of the last call of
    /// `Terramech::step`.
    pub(crate) explicit: Option<ExplicitWheel>,
    /// Whether its body was allowed fast rotation before it was
    /// registered, put back when it is removed.
    pub(crate) user_fast_rotation: bool,
}

impl Wheel {
    /// The wheel's collider.
    pub fn collider(&self) -> ColliderHandle {
        self.collider
    }

    /// Radius r \[m\].
    pub fn radius(&self) -> f32 {
        self.geometry.radius() as f32
    }

    /// Width b \[m\].
    pub fn width(&self) -> f32 {
        self.geometry.width() as f32
    }

    /// The wheel's geometry (its model input).
    pub fn geometry(&self) -> &terramech::Wheel {
        &self.geometry
    }

    /// The unit axle direction in the body's frame.
    pub fn axle(&self) -> Vector {
        self.axle_local
    }

    /// The last step's telemetry.
    pub fn telemetry(&self) -> &WheelTelemetry {
        &self.telemetry
    }

    /// How the reaction is applied.
    pub fn mode(&self) -> ApplicationMode {
        self.mode
    }

    /// Which rows are regularized.
    pub fn regularization(&self) -> Regularization {
        self.regularization
    }

    /// Switches implicit/explicit application from the next step on.
    pub fn set_mode(&mut self, mode: ApplicationMode) {
        self.mode = mode;
    }

    /// Changes which rows are regularized from the next step on.
    pub fn set_regularization(&mut self, regularization: Regularization) {
        self.regularization = regularization;
    }
}

/// The handle of a wheel in a [`WheelSet`], an index into Rapier's
/// generational arena as its body and collider handles are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct WheelHandle(pub Index);

/// The set of wheels.
#[derive(Debug, Clone, Default)]
pub struct WheelSet {
    wheels: Arena<Wheel>,
    by_collider: HashMap<ColliderHandle, WheelHandle, FixedState>,
}

impl WheelSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers `wheel`. Its collider gets `ActiveHooks::FILTER_CONTACT_PAIRS`
    /// (so the plugin's hooks see its pairs) and its body may rotate faster
    /// than Rapier's default cap of (pi/4)/dt, which would otherwise stop a
    /// wheel at 47 rad/s at 60 Hz; the body is woken up. A collider already
    /// registered is replaced.
    pub fn insert(
        &mut self,
        mut wheel: Wheel,
        colliders: &mut ColliderSet,
        bodies: &mut RigidBodySet,
    ) -> WheelHandle {
        if let Some(collider) = colliders.get_mut(wheel.collider) {
            let hooks = collider.active_hooks() | ActiveHooks::FILTER_CONTACT_PAIRS;
            collider.set_active_hooks(hooks);
            if let Some(body) = collider.parent().and_then(|b| bodies.get_mut(b)) {
                wheel.user_fast_rotation = body.is_fast_rotation_allowed();
                body.set_allow_fast_rotation(true);
                // A sleeping wheel keeps its rows until it wakes; a new
                // registration must take effect now.
                body.wake_up(true);
            }
        }
        if let Some(old) = self.by_collider.get(&wheel.collider).copied() {
            self.take(old);
        }
        let collider = wheel.collider;
        let handle = WheelHandle(self.wheels.insert(wheel));
        self.by_collider.insert(collider, handle);
        handle
    }

    /// Unregisters a wheel and removes its joints; its collider contacts
    /// soil rigidly again, and its body's speed cap is as it was before
    /// [`WheelSet::insert`] lifted it (a rigid contact under a wheel that
    /// may spin without a cap sank into the ground at Rapier's default
    /// parameters).
    pub fn remove(
        &mut self,
        handle: WheelHandle,
        colliders: &ColliderSet,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
    ) -> Option<Wheel> {
        let mut wheel = self.take(handle)?;
        if let Some(body) = colliders
            .get(wheel.collider)
            .and_then(|c| c.parent())
            .and_then(|b| bodies.get_mut(b))
        {
            body.set_allow_fast_rotation(wheel.user_fast_rotation);
        }
        if let Some(joints) = wheel.joints.take() {
            impulse_joints.remove(joints.centre, true);
            impulse_joints.remove(joints.rim, true);
        }
        Some(wheel)
    }

    fn take(&mut self, handle: WheelHandle) -> Option<Wheel> {
        let wheel = self.wheels.remove(handle.0)?;
        self.by_collider.remove(&wheel.collider);
        Some(wheel)
    }

    /// The wheel of `handle`.
    pub fn get(&self, handle: WheelHandle) -> Option<&Wheel> {
        self.wheels.get(handle.0)
    }

    /// The wheel of `handle`, mutably.
    pub fn get_mut(&mut self, handle: WheelHandle) -> Option<&mut Wheel> {
        self.wheels.get_mut(handle.0)
    }

    /// The wheel registered for `collider`.
    pub fn handle_of(&self, collider: ColliderHandle) -> Option<WheelHandle> {
        self.by_collider.get(&collider).copied()
    }

    /// Whether `collider` is a wheel.
    pub fn is_wheel_collider(&self, collider: ColliderHandle) -> bool {
        self.by_collider.contains_key(&collider)
    }

    /// Every wheel with its handle.
    pub fn iter(&self) -> impl Iterator<Item = (WheelHandle, &Wheel)> {
        self.wheels.iter().map(|(i, w)| (WheelHandle(i), w))
    }

    pub(crate) fn iter_mut(&mut self) -> impl Iterator<Item = &mut Wheel> {
        self.wheels.iter_mut().map(|(_, w)| w)
    }

    /// Number of wheels.
    pub fn len(&self) -> usize {
        self.wheels.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.wheels.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shapes a wheel is read from, each against the numbers it was
    /// built with.
    #[test]
    fn a_wheel_is_read_from_its_collider() {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let body = bodies.insert(RigidBodyBuilder::dynamic());
        let mut attach = |c: ColliderBuilder| colliders.insert_with_parent(c, body, &mut bodies);
        let tilted = attach(
            ColliderBuilder::cylinder(0.1, 0.3).rotation(Vector::X * std::f32::consts::FRAC_PI_2),
        );
        let round = attach(ColliderBuilder::round_cylinder(0.08, 0.25, 0.02));
        let ball = attach(ColliderBuilder::ball(0.4));
        let cuboid = attach(ColliderBuilder::cuboid(0.1, 0.1, 0.1));
        let read = |h| WheelBuilder::from_collider(h, &colliders);
        let wheel = read(tilted).unwrap().build().unwrap();
        assert_eq!((wheel.radius(), wheel.width()), (0.3, 0.2));
        assert!(
            (wheel.axle() - Vector::Z).length() < 1e-6,
            "{:?}",
            wheel.axle()
        );
        let wheel = read(round).unwrap().build().unwrap();
        assert!((wheel.radius() - 0.27).abs() < 1e-6 && (wheel.width() - 0.2).abs() < 1e-6);
        assert_eq!(wheel.axle(), Vector::Y);
        assert_eq!(
            read(ball).unwrap().build().unwrap_err(),
            TerramechError::MissingWidth
        );
        let wheel = read(ball).unwrap().width(0.15).build().unwrap();
        assert_eq!((wheel.radius(), wheel.width()), (0.4, 0.15));
        assert!(matches!(
            read(cuboid).unwrap_err(),
            TerramechError::WheelShape(h, _) if h == cuboid
        ));
        colliders.remove(cuboid, &mut IslandManager::new(), &mut bodies, false);
        assert_eq!(
            WheelBuilder::from_collider(cuboid, &colliders).unwrap_err(),
            TerramechError::UnknownCollider(cuboid)
        );
    }
}
