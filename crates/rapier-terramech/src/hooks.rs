//! The physics hooks that take wheel-soil pairs out of the rigid solver.

use rapier3d::prelude::{
    ColliderHandle, ContactModificationContext, PairFilterContext, PhysicsHooks, SolverFlags,
};

use crate::soil::SoilSet;
use crate::wheel::WheelSet;

/// Physics hooks wrapping the user's: a pair of a wheel collider and a soil
/// collider is filtered out of contact computation (the plugin finds the
/// contact itself with a direct query; the pair stays in the narrow phase
/// as a candidate, without manifolds, solver response or contact events);
/// every other pair is forwarded to `user`.
///
/// Wheel colliders are given `ActiveHooks::FILTER_CONTACT_PAIRS` when they
/// are added to a [`WheelSet`], so Rapier asks these hooks about every pair
/// with a wheel; those pairs reach the user's `filter_contact_pair` like any
/// other hooked pair.
pub struct TerramechHooks<'a, H: ?Sized> {
    pub(crate) soils: &'a SoilSet,
    pub(crate) wheels: &'a WheelSet,
    pub(crate) user: &'a H,
}

impl<'a, H: PhysicsHooks + ?Sized> TerramechHooks<'a, H> {
    /// Hooks for `soils` and `wheels` that forward every other pair to
    /// `user` (use `&()` for none).
    pub fn new(soils: &'a SoilSet, wheels: &'a WheelSet, user: &'a H) -> Self {
        Self {
            soils,
            wheels,
            user,
        }
    }
}

/// Whether the pair (`a`, `b`) is a wheel and a soil, in either order.
pub(crate) fn is_wheel_soil_pair(
    soils: &SoilSet,
    wheels: &WheelSet,
    a: ColliderHandle,
    b: ColliderHandle,
) -> bool {
    (wheels.is_wheel_collider(a) && soils.contains(b))
        || (wheels.is_wheel_collider(b) && soils.contains(a))
}

impl<H: PhysicsHooks + ?Sized> PhysicsHooks for TerramechHooks<'_, H> {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        if is_wheel_soil_pair(
            self.soils,
            self.wheels,
            context.collider1,
            context.collider2,
        ) {
            // None rather than an empty solver mask: the narrow phase then
            // skips the pair's manifolds, the costliest part of a wheel on a
            // heightfield, which the plugin never reads.
            None
        } else {
            self.user.filter_contact_pair(context)
        }
    }

    fn filter_intersection_pair(&self, context: &PairFilterContext) -> bool {
        self.user.filter_intersection_pair(context)
    }

    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        self.user.modify_solver_contacts(context)
    }
}
