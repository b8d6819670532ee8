//! Plugin-wide settings: how Rapier is stepped, and the speed floors.

use std::time::Duration;

use rapier3d::prelude::IntegrationParameters;
use terramech::Domain;

use crate::TerramechError;

/// The fewest internal PGS iterations a single-substep solve gets (Rapier's
/// default is 1): with one substep at 16.7 ms, 4 held a four-wheel chassis
/// on revolute joints within 0.35-0.47 mm of its joints (8: 0.03-0.11 mm),
/// as measured on a prototype before this plugin was written.
pub const SINGLE_SUBSTEP_MIN_PGS_ITERATIONS: usize = 4;

/// The most Rapier steps [`SteppingStrategy::SplitSteps`] may split one
/// step into: every split step runs collision detection again, so more is
/// only cost.
pub const MAX_SPLIT_STEPS: u32 = 64;

/// How [`Terramech::step`](crate::Terramech::step) steps Rapier so that the
/// traction row's Jacobian is that of the wheel point at the contact for the
/// whole step.
///
/// A joint's anchor rides with the wheel through Rapier's solver substeps,
/// so with Rapier's default 4 substeps at 16 ms a fast-spinning wheel's
/// traction row turns with the rim and the traction is wrong (it can flip
/// sign). Each strategy below keeps the row at the step-start pose.
///
/// The strategy is for body wheels: a world without any (ray-cast vehicles
/// only, whose rows are not joints) takes one Rapier step at the caller's
/// parameters whatever the strategy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteppingStrategy {
    /// Step Rapier `steps` times at dt / `steps` with one solver substep
    /// each (`num_internal_pgs_iterations` raised to at least
    /// [`SINGLE_SUBSTEP_MIN_PGS_ITERATIONS`]: with one, the offset of a
    /// nearly rigid soil's normal row leaked into the chassis through its
    /// wheel joints and bounced the rover), rebuilding the rows before each.
    /// The rest of the world is
    /// solved as with Rapier's default `steps` substeps; collision detection
    /// runs `steps` times, so with 4 a step costs from about one rigid-contact
    /// step (a fleet on a heightfield, whose wheel contacts are the costly
    /// part of a rigid step, `rover_bench`) to 3.4 (one rover on a box,
    /// the `rover_step` benchmark), and event handlers see `steps` steps.
    /// The default, with 4: at 16 ms it reproduces the paper's single-wheel
    /// claims (`tests/paper_section4.rs`), Fig. 4's 1 ms and 16 ms runs
    /// agreeing within 0.3%.
    SplitSteps {
        /// Rapier steps per call, in [1, [`MAX_SPLIT_STEPS`]].
        steps: u32,
    },
    /// One Rapier step with a single solver substep for the whole world
    /// (`num_solver_iterations` = 1, `num_internal_pgs_iterations` raised to
    /// at least [`SINGLE_SUBSTEP_MIN_PGS_ITERATIONS`]): the paper's eq. (14)
    /// at the full step. The choice for large fleets: it costs a third of a
    /// rigid-contact Rapier step where `SplitSteps { steps: 4 }` costs about
    /// one (the `rover_bench` example), but articulated chains with large
    /// mass ratios (a 10-link pendulum with a 100:1 tip mass) may lose
    /// stability. At 16 ms it reproduces the paper's steady states, but
    /// Fig. 4's 16 ms run differs from the 1 ms one by up to 1.2% in speed
    /// and 3.8% in spin (the first step's traction bound is taken at rest).
    SingleSubstep,
    /// The caller's integration parameters, rows built once per step: exact
    /// at small steps (1 ms), wrong for fast spin at large ones.
    Unchanged,
}

impl Default for SteppingStrategy {
    fn default() -> Self {
        SteppingStrategy::SplitSteps { steps: 4 }
    }
}

impl SteppingStrategy {
    /// How many Rapier steps one call of `step` makes.
    pub fn steps_per_call(&self) -> u32 {
        match *self {
            SteppingStrategy::SplitSteps { steps } => steps.max(1),
            SteppingStrategy::SingleSubstep | SteppingStrategy::Unchanged => 1,
        }
    }

    /// The integration parameters of each of the [`Self::steps_per_call`]
    /// Rapier steps that make up one step of the caller's `params`: the one
    /// place where a strategy changes Rapier's parameters, for the Rapier
    /// layer and for engines that step Rapier themselves (Bevy).
    pub fn rapier_parameters(&self, params: &IntegrationParameters) -> IntegrationParameters {
        let mut params = *params;
        match *self {
            SteppingStrategy::SplitSteps { .. } => {
                params.dt /= self.steps_per_call() as f32;
                params.num_solver_iterations = 1;
                params.num_internal_pgs_iterations = params
                    .num_internal_pgs_iterations
                    .max(SINGLE_SUBSTEP_MIN_PGS_ITERATIONS);
            }
            SteppingStrategy::SingleSubstep => {
                params.num_solver_iterations = 1;
                params.num_internal_pgs_iterations = params
                    .num_internal_pgs_iterations
                    .max(SINGLE_SUBSTEP_MIN_PGS_ITERATIONS);
            }
            SteppingStrategy::Unchanged => {}
        }
        params
    }
}

/// Plugin-wide settings; [`TerramechSettings::validate`] checks them, and
/// the plugin only accepts valid ones.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerramechSettings {
    /// How [`Terramech::step`](crate::Terramech::step) steps Rapier.
    pub stepping: SteppingStrategy,
    /// Speed \[m/s\] below which slip stops dividing by the speed (so a
    /// wheel at rest has zero slip); finite, > 0. Default 0.05 m/s.
    pub slip_speed_floor: f32,
    /// Speed \[m/s\] below which a regularized row's damping
    /// lambda_D / |u^k| stops growing; finite, > 0. Default 0.01 m/s.
    pub regularization_speed_floor: f32,
}

impl Default for TerramechSettings {
    fn default() -> Self {
        Self {
            stepping: SteppingStrategy::default(),
            slip_speed_floor: 0.05,
            regularization_speed_floor: 0.01,
        }
    }
}

impl TerramechSettings {
    /// These settings, or the first field out of its range.
    ///
    /// ```
    /// use rapier_terramech::{SteppingStrategy, TerramechSettings};
    /// let zero_floor = TerramechSettings { slip_speed_floor: 0.0, ..Default::default() };
    /// let err = zero_floor.validate().unwrap_err();
    /// assert!(err.to_string().contains("slip_speed_floor = 0 m/s"));
    /// let no_steps = TerramechSettings {
    ///     stepping: SteppingStrategy::SplitSteps { steps: 0 },
    ///     ..Default::default()
    /// };
    /// assert!(no_steps.validate().unwrap_err().to_string().contains("steps = 0"));
    /// ```
    pub fn validate(self) -> Result<Self, TerramechError> {
        let check = |field, value: f32, unit, expected| {
            terramech::error::check(field, f64::from(value), unit, expected).map(|_| ())
        };
        check(
            "slip_speed_floor",
            self.slip_speed_floor,
            "m/s",
            Domain::Positive,
        )?;
        check(
            "regularization_speed_floor",
            self.regularization_speed_floor,
            "m/s",
            Domain::Positive,
        )?;
        if let SteppingStrategy::SplitSteps { steps } = self.stepping {
            check(
                "steps",
                steps as f32,
                "",
                Domain::Closed(1.0, f64::from(MAX_SPLIT_STEPS)),
            )?;
        }
        Ok(self)
    }
}

/// Wall-clock times of the last [`Terramech::step`](crate::Terramech::step),
/// summed over its Rapier steps: the plugin's own work against Rapier's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepTimings {
    /// In [`Terramech::pre_step`](crate::Terramech::pre_step).
    pub pre_step: Duration,
    /// In Rapier's `PhysicsPipeline::step`.
    pub rapier: Duration,
    /// In [`Terramech::post_step`](crate::Terramech::post_step).
    pub post_step: Duration,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_steps_divide_dt_and_keep_one_substep() {
        let params = IntegrationParameters {
            dt: 0.016,
            ..IntegrationParameters::default()
        };
        let split = SteppingStrategy::SplitSteps { steps: 4 }.rapier_parameters(&params);
        assert_eq!(split.dt, 0.004);
        assert_eq!(split.num_solver_iterations, 1);
        assert!(split.num_internal_pgs_iterations >= SINGLE_SUBSTEP_MIN_PGS_ITERATIONS);
        let single = SteppingStrategy::SingleSubstep.rapier_parameters(&params);
        assert_eq!((single.dt, single.num_solver_iterations), (0.016, 1));
        assert!(single.num_internal_pgs_iterations >= SINGLE_SUBSTEP_MIN_PGS_ITERATIONS);
        let unchanged = SteppingStrategy::Unchanged.rapier_parameters(&params);
        assert_eq!(
            unchanged.num_solver_iterations,
            params.num_solver_iterations
        );
    }

    #[test]
    fn invalid_settings_name_the_field() {
        for (settings, needle) in [
            (
                TerramechSettings {
                    slip_speed_floor: f32::NAN,
                    ..TerramechSettings::default()
                },
                "slip_speed_floor",
            ),
            (
                TerramechSettings {
                    regularization_speed_floor: -1.0,
                    ..TerramechSettings::default()
                },
                "regularization_speed_floor = -1 m/s",
            ),
            (
                TerramechSettings {
                    stepping: SteppingStrategy::SplitSteps { steps: 65 },
                    ..TerramechSettings::default()
                },
                "steps = 65",
            ),
        ] {
            let message = settings.validate().unwrap_err().to_string();
            assert!(message.contains(needle), "{message}");
        }
        assert!(TerramechSettings::default().validate().is_ok());
    }
}
