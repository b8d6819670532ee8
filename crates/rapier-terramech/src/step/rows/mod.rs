//! Stage 4, the rows: the bounded velocity constraints of the implicit form
//! (the paper's eqs. 13-17), from the evaluation and the wheel's kinematics
//! alone, so that this stage is tested with plain numbers: the [`Row`]
//! type, the [`normal`] row with its yield, and the [`tangential`] rows.

mod normal;
mod row;
mod tangential;

pub(crate) use normal::{PreviousStep, YieldMemory};
pub(crate) use row::Row;

use normal::normal_row;
use tangential::tangential_rows;

use super::evaluate::Evaluation;
use super::state::Kinematics;
use crate::settings::TerramechSettings;
use crate::telemetry::ReactionComponent;
use crate::wheel::Regularization;

/// Stage 4's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rows {
    /// Indexed by [`ReactionComponent`], each along its joint axis.
    pub rows: [Row; 5],
    /// The lateral force the shear law gives \[N\], along normal x heading.
    pub lateral_desired: f32,
    /// What the soil has yielded to, for the next step.
    pub memory: YieldMemory,
}

/// The rows of one wheel.
pub(crate) fn rows(
    e: &Evaluation,
    k: &Kinematics,
    reg: Regularization,
    settings: &TerramechSettings,
    substep_dt: f32,
    previous: &PreviousStep,
) -> Rows {
    let (normal, memory) = normal_row(e, k, substep_dt, previous);
    // Touching down, nothing has carried the wheel yet.
    let carried = if previous.sinkage > 0.0 {
        carried(e, previous.law_normal, previous.normal)
    } else {
        1.0
    };
    let mut rows = tangential_rows(e, k, reg, settings, carried);
    rows[ReactionComponent::Normal as usize] = normal;
    Rows {
        rows,
        lateral_desired: e.soil.lateral as f32,
        memory,
    }
}

/// The part of its law's normal stress that carried a wheel in the step
/// before, where the law gave `law_normal` \[N\] and the soil pushed with
/// `normal` \[N\]: in [0, 1], which the compaction resistance of `e`, this
/// step's law, follows. The step before's own pair, so that a law that
/// jumps between steps (a wheel crossing the cells of a rut) is not read
/// against a force that lags it.
///
/// A plastic law's stresses are those of soil yielding under the front
/// arc. A wheel deeper than where they would carry it (rolling out of a
/// rut or loose soil onto firmer ground) is carried by part of them, the
/// soil below yield, and that part meets its advance, so that the wheel
/// climbs onto the firmer soil as over a kerb. With the full yield stress
/// the firmer soil would be a wall, which the wheel does not roll into and
/// so never climbs out of (`tests/rolling.rs`). An elastic law's reaction
/// is already the load's: 1.
pub(crate) fn carried(e: &Evaluation, law_normal: f32, normal: f32) -> f64 {
    match e.soil.bearing {
        terramech::Bearing::Plastic(_) if law_normal > 0.0 => {
            f64::from(normal / law_normal).clamp(0.0, 1.0)
        }
        _ => 1.0,
    }
}

#[cfg(test)]
pub(crate) mod tests;
