//! Soil colliders.

use std::collections::HashMap;

use foldhash::fast::FixedState;
use rapier3d::prelude::ColliderHandle;
use terramech::Model;

/// The colliders that are soil, each with its terramechanics model.
///
/// Any collider shape works (heightfield, trimesh, cuboid, ...), on a
/// fixed body, a moving body, or no body at all. Several soils may share a
/// world; a wheel touching several uses the one it sinks deepest into.
#[derive(Debug, Clone, Default)]
pub struct SoilSet {
    soils: HashMap<ColliderHandle, Model, FixedState>,
}

impl SoilSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Makes `collider` soil with `model`, replacing any model it had.
    /// The model takes effect at the next step.
    pub fn insert(&mut self, collider: ColliderHandle, model: Model) -> Option<Model> {
        self.soils.insert(collider, model)
    }

    /// Makes `collider` rigid again.
    pub fn remove(&mut self, collider: ColliderHandle) -> Option<Model> {
        self.soils.remove(&collider)
    }

    /// The model of `collider`, if it is soil.
    pub fn get(&self, collider: ColliderHandle) -> Option<&Model> {
        self.soils.get(&collider)
    }

    /// Whether `collider` is soil.
    pub fn contains(&self, collider: ColliderHandle) -> bool {
        self.soils.contains_key(&collider)
    }

    /// The soil colliders and their models, in no particular order.
    pub fn iter(&self) -> impl Iterator<Item = (ColliderHandle, &Model)> {
        self.soils.iter().map(|(handle, model)| (*handle, model))
    }

    /// Number of soil colliders.
    pub fn len(&self) -> usize {
        self.soils.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.soils.is_empty()
    }
}
