//! The physics hooks: the user's, seen by Rapier through the plugin's.

use bevy::ecs::system::{StaticSystemParam, SystemParam, SystemParamItem};
use bevy_rapier3d::prelude::*;
use bevy_rapier3d::rapier::pipeline::{ContactModificationContext, PairFilterContext};
use bevy_rapier3d::rapier::prelude::PhysicsHooks;

/// The hooks type `RapierPhysicsPlugin` is given, so that
/// [`TerramechPlugin`](crate::TerramechPlugin) can take its step over:
/// `RapierPhysicsPlugin::<BevyTerramechHooks>` with
/// `TerramechPlugin::default()`, or, to keep hooks of your own,
/// `RapierPhysicsPlugin::<BevyTerramechHooks<YourHooks>>` with
/// `TerramechPlugin::default().with_user_hooks::<YourHooks>()`. Rapier
/// sees the wheel-soil pairs filtered out (as by
/// `rapier_terramech::TerramechHooks`) and every other pair goes to your
/// hooks (`()` by default, Rapier's default response).
#[derive(SystemParam)]
pub struct BevyTerramechHooks<'w, 's, U: SystemParam + 'static = ()> {
    user: StaticSystemParam<'w, 's, U>,
}

impl<U> BevyPhysicsHooks for BevyTerramechHooks<'_, '_, U>
where
    U: SystemParam + 'static,
    for<'w, 's> SystemParamItem<'w, 's, U>: BevyPhysicsHooks,
{
    fn filter_contact_pair(&self, context: PairFilterContextView) -> Option<SolverFlags> {
        self.user.filter_contact_pair(context)
    }

    fn filter_intersection_pair(&self, context: PairFilterContextView) -> bool {
        self.user.filter_intersection_pair(context)
    }

    fn modify_solver_contacts(&self, context: ContactModificationContextView) {
        self.user.modify_solver_contacts(context)
    }
}

/// Bevy hooks as Rapier's, for the Rapier layer to wrap (bevy_rapier3d's
/// own adapter is private to it).
pub(crate) struct RapierHooks<'a, H>(pub(crate) &'a H);

impl<H: BevyPhysicsHooks> PhysicsHooks for RapierHooks<'_, H> {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        self.0
            .filter_contact_pair(PairFilterContextView { raw: context })
    }

    fn filter_intersection_pair(&self, context: &PairFilterContext) -> bool {
        self.0
            .filter_intersection_pair(PairFilterContextView { raw: context })
    }

    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        self.0
            .modify_solver_contacts(ContactModificationContextView { raw: context })
    }
}
