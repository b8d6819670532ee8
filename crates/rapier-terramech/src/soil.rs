//! Soil colliders.

use std::collections::HashMap;

use foldhash::fast::FixedState;
use rapier3d::prelude::ColliderHandle;
use terramech::Model;

use crate::TerramechError;
use crate::record::{DeformationRecord, Press, RecordSettings};

/// The colliders that are soil, each with its terramechanics model and,
/// opted into per soil, a [`DeformationRecord`] of the ruts wheels leave.
///
/// Any collider shape works (heightfield, trimesh, cuboid, ...), on a
/// fixed body, a moving body, or no body at all. Several soils may share a
/// world; a wheel touching several uses the one it sinks deepest into.
#[derive(Debug, Clone, Default)]
pub struct SoilSet {
    soils: HashMap<ColliderHandle, Model, FixedState>,
    records: HashMap<ColliderHandle, DeformationRecord, FixedState>,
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

    /// Makes `collider` rigid again, forgetting its record.
    pub fn remove(&mut self, collider: ColliderHandle) -> Option<Model> {
        self.records.remove(&collider);
        self.soils.remove(&collider)
    }

    /// Makes soil `collider` remember the ruts wheels leave in it, with an
    /// empty record kept as `settings` say (replacing any record it had);
    /// an error for a setting out of range, or for a collider that is not
    /// soil.
    ///
    /// Body wheels and ray-cast wheels then measure their sinkage from the
    /// rut's floor and leave their plastic sinkage behind them
    /// ([`DeformationRecord`]). Other bodies keep colliding with the
    /// collider's own shape: the record changes what wheels meet, not the
    /// collider.
    pub fn keep_record(
        &mut self,
        collider: ColliderHandle,
        settings: RecordSettings,
    ) -> Result<(), TerramechError> {
        let record = DeformationRecord::new(settings)?;
        self.set_record(collider, record)
    }

    /// Gives soil `collider` `record` (one restored with
    /// [`DeformationRecord::from_bytes`], say); an error for a collider
    /// that is not soil.
    pub fn set_record(
        &mut self,
        collider: ColliderHandle,
        record: DeformationRecord,
    ) -> Result<(), TerramechError> {
        if !self.soils.contains_key(&collider) {
            return Err(TerramechError::NotSoil(collider));
        }
        self.records.insert(collider, record);
        Ok(())
    }

    /// Makes `collider` forget its ruts and stop recording them.
    pub fn remove_record(&mut self, collider: ColliderHandle) -> Option<DeformationRecord> {
        self.records.remove(&collider)
    }

    /// The record of `collider`, if it keeps one.
    pub fn record(&self, collider: ColliderHandle) -> Option<&DeformationRecord> {
        self.records.get(&collider)
    }

    /// The record of `collider`, to clear it, say.
    pub fn record_mut(&mut self, collider: ColliderHandle) -> Option<&mut DeformationRecord> {
        self.records.get_mut(&collider)
    }

    /// The soils' records, in no particular order.
    pub fn records(&self) -> impl Iterator<Item = (ColliderHandle, &DeformationRecord)> {
        self.records
            .iter()
            .map(|(handle, record)| (*handle, record))
    }

    /// Applies a step's presses, in order.
    pub(crate) fn press(&mut self, presses: &[(ColliderHandle, Press)]) {
        for (collider, record) in self.records.iter_mut() {
            record.apply(
                presses
                    .iter()
                    .filter(|(c, _)| c == collider)
                    .map(|(_, p)| p),
            );
        }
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
