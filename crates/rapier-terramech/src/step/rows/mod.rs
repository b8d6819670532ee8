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
    let mut rows = tangential_rows(e, k, reg, settings);
    rows[ReactionComponent::Normal as usize] = normal;
    Rows {
        rows,
        lateral_desired: e.soil.lateral as f32,
        memory,
    }
}

#[cfg(test)]
pub(crate) mod tests;
