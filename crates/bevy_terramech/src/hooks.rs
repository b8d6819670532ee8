//! The physics hooks, composed with the user's.

use bevy::ecs::system::{StaticSystemParam, SystemParam};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

use crate::plugin::TerramechState;

/// bevy_rapier3d physics hooks: wheel-soil pairs are filtered out as by
/// `rapier_terramech::TerramechHooks`; every other pair goes to the user's hooks `U`
/// (`()` by default, which keeps Rapier's default response). Use it as
/// `RapierPhysicsPlugin::<BevyTerramechHooks<YourHooks>>`.
#[derive(SystemParam)]
pub struct BevyTerramechHooks<'w, 's, U: SystemParam + 'static = ()> {
    state: Option<Res<'w, TerramechState>>,
    user: StaticSystemParam<'w, 's, U>,
}

impl<U> BevyPhysicsHooks for BevyTerramechHooks<'_, '_, U>
where
    U: SystemParam + 'static,
    for<'w, 's> bevy::ecs::system::SystemParamItem<'w, 's, U>: BevyPhysicsHooks,
{
    fn filter_contact_pair(&self, context: PairFilterContextView) -> Option<SolverFlags> {
        let (a, b) = (context.raw.collider1, context.raw.collider2);
        if self
            .state
            .as_ref()
            .is_some_and(|s| s.plugin.is_wheel_soil_pair(a, b))
        {
            return None;
        }
        self.user.filter_contact_pair(context)
    }

    fn filter_intersection_pair(&self, context: PairFilterContextView) -> bool {
        self.user.filter_intersection_pair(context)
    }

    fn modify_solver_contacts(&self, context: ContactModificationContextView) {
        self.user.modify_solver_contacts(context)
    }
}
