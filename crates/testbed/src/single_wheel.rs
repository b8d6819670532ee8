//! The paper's single-wheel case study (section 4) as runnable cases: the
//! acceleration test of 4.1 and the steady-state test of 4.2 on the
//! [`Rig`], sampled every step.

use rapier_terramech::{ApplicationMode, ReactionComponent, Regularization, SteppingStrategy};
use terramech::steady::{Actuation, SingleWheelSteadyState, single_wheel_steady_state};
use terramech::{Decomposition, Model, SteadyError, Support, Wheel};

use crate::rig::{LOAD, RADIUS, Rig, cone_index, wong_reece};

/// Section 4.1 (constant motor torque) or 4.2 (the actuation law, eq. 19).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// 4.1: constant torque T_a = t_max.
    Accel,
    /// 4.2: T_a from eq. (19) with T_max = t_max, omega_sat = 30 rad/s,
    /// omega_max = 50 rad/s.
    Steady,
}

/// Which model of the Table 1 soil.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelChoice {
    /// Wong-Reece.
    WongReece,
    /// Cone index, force-equivalent.
    ConeIndexForce,
    /// Cone index, torque-equivalent.
    ConeIndexTorque,
}

impl ModelChoice {
    /// The model on the Table 1 soil.
    pub fn model(self) -> Model {
        match self {
            ModelChoice::WongReece => wong_reece(),
            ModelChoice::ConeIndexForce => cone_index(Decomposition::ForceEquivalent),
            ModelChoice::ConeIndexTorque => cone_index(Decomposition::TorqueEquivalent),
        }
    }

    /// The paper's T_max and F_p for section 4.2 \[N m, N\]: 250 / 250 for
    /// the force-equivalent cone index (Fig. 5), 150 / 150 otherwise
    /// (Fig. 6 and the text for Wong-Reece; Fig. 7's caption says 250).
    pub fn paper_steady_load(self) -> (f32, f32) {
        match self {
            ModelChoice::ConeIndexForce => (250.0, 250.0),
            _ => (150.0, 150.0),
        }
    }

    /// A short name for labels.
    pub fn name(self) -> &'static str {
        match self {
            ModelChoice::WongReece => "Wong-Reece",
            ModelChoice::ConeIndexForce => "cone index (force-equivalent)",
            ModelChoice::ConeIndexTorque => "cone index (torque-equivalent)",
        }
    }
}

/// One case of section 4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// 4.1 or 4.2.
    pub scenario: Scenario,
    /// The model.
    pub model: ModelChoice,
    /// Implicit or explicit (with its damping ratio).
    pub mode: ApplicationMode,
    /// Regularize the traction, compaction and residual-torque rows.
    pub regularized: bool,
    /// Step \[s\], in (0, 0.1].
    pub dt: f32,
    /// The torque of 4.1 or T_max of eq. (19) \[N m\], >= 0.
    pub t_max: f32,
    /// Pull F_p against the motion \[N\].
    pub pull: f32,
    /// Simulated time \[s\], > 0.
    pub duration: f32,
    /// How the plugin steps Rapier.
    pub stepping: SteppingStrategy,
}

impl Case {
    /// The paper's case for `scenario` and `model`: 1 ms, implicit, not
    /// regularized; 4.1 runs 4 s at 150 N m without pull, 4.2 runs with the
    /// paper's T_max and F_p for 20 s (90 s for Wong-Reece, whose spin-up
    /// digs the wheel in at high slip before it climbs back to the steady
    /// sinkage, about 15 s).
    pub fn paper(scenario: Scenario, model: ModelChoice) -> Self {
        let (t_max, pull, duration) = match (scenario, model) {
            (Scenario::Accel, _) => (150.0, 0.0, 4.0),
            (Scenario::Steady, ModelChoice::WongReece) => (150.0, 150.0, 90.0),
            (Scenario::Steady, m) => {
                let (t, p) = m.paper_steady_load();
                (t, p, 20.0)
            }
        };
        Self {
            scenario,
            model,
            mode: ApplicationMode::Implicit,
            regularized: false,
            dt: 0.001,
            t_max,
            pull,
            duration,
            stepping: SteppingStrategy::default(),
        }
    }

    /// A label for legends: step, mode, regularization, and the stepping
    /// when it is not the plugin's default.
    pub fn label(&self) -> String {
        let mode = match self.mode {
            ApplicationMode::Implicit => "implicit".to_owned(),
            ApplicationMode::Explicit { damping_ratio } if damping_ratio > 0.0 => {
                format!("explicit, eta {damping_ratio} s")
            }
            ApplicationMode::Explicit { .. } => "explicit".to_owned(),
        };
        let reg = if self.regularized {
            ", regularized"
        } else {
            ""
        };
        let stepping = match self.stepping {
            s if s == SteppingStrategy::default() => String::new(),
            SteppingStrategy::SplitSteps { steps } => format!(", {steps} split steps"),
            SteppingStrategy::SingleSubstep => ", single substep".to_owned(),
            SteppingStrategy::Unchanged => ", unchanged".to_owned(),
        };
        format!("{:.0} ms, {mode}{reg}{stepping}", self.dt * 1000.0)
    }
}

/// The state after one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample {
    /// Time \[s\].
    pub t: f32,
    /// v_x \[m/s\].
    pub vx: f32,
    /// v_z \[m/s\].
    pub vz: f32,
    /// omega_y \[rad/s\].
    pub omega: f32,
    /// Slip \[-\].
    pub slip: f32,
    /// Sinkage \[m\].
    pub sinkage: f32,
    /// Desired value per [`ReactionComponent`] \[N or N m\].
    pub desired: [f32; 5],
    /// Applied value per [`ReactionComponent`] \[N or N m\].
    pub applied: [f32; 5],
}

/// A run: every step's sample, and whether it stayed stable.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The case.
    pub case: Case,
    /// One sample per step.
    pub samples: Vec<Sample>,
    /// The mobility number of the last step (cone index).
    pub mobility_number: Option<f32>,
    /// False when the run went non-finite, sank past the axle, or its
    /// vertical velocity still swung by more than [`STABLE_VZ_SWING`] over
    /// the last fifth of the run.
    pub stable: bool,
}

/// The largest peak-to-peak vertical velocity \[m/s\] over the last fifth of
/// a run that still counts as settled.
pub const STABLE_VZ_SWING: f32 = 0.05;

/// Runs `case` from rest at the static sinkage under the wheel's load W, as
/// after a slowly applied load. (Dropped onto the surface, a Wong-Reece
/// wheel on Table 1 falls through the 5.6 mm where theta_f < theta_m carries
/// nothing and stops near twice the static sinkage, where the zero-slip
/// traction holds 150 N m and the wheel never starts.)
pub fn run(case: &Case) -> Run {
    let reg = if case.regularized {
        Regularization::ALL
    } else {
        Regularization::default()
    };
    let mode = case.mode;
    let model = case.model.model();
    let static_sinkage = model
        .sinkage_for_load(&Wheel::paper(), LOAD, 0.0)
        .expect("Table 1 carries the paper's load") as f32;
    let mut rig = Rig::new(
        model,
        |w| w.mode(mode).regularization(reg),
        case.dt,
        RADIUS - static_sinkage,
    )
    .strategy(case.stepping);
    rig.pull = case.pull;
    let actuation = Actuation::paper(f64::from(case.t_max)).ok();
    let steps = (case.duration / case.dt).round().max(1.0) as usize;
    let mut samples = Vec::with_capacity(steps);
    let mut finite = true;
    for k in 0..steps {
        rig.torque = match (case.scenario, &actuation) {
            (Scenario::Steady, Some(a)) => a.torque(f64::from(rig.omega())) as f32,
            _ => case.t_max,
        };
        rig.step();
        let t = rig.telemetry();
        let sample = Sample {
            t: (k + 1) as f32 * case.dt,
            vx: rig.vx(),
            vz: rig.vz(),
            omega: rig.omega(),
            slip: t.slip,
            sinkage: t.sinkage,
            desired: ReactionComponent::ALL.map(|c| t.component(c).desired),
            applied: ReactionComponent::ALL.map(|c| t.component(c).applied),
        };
        let values = [sample.vx, sample.vz, sample.omega, rig.height()];
        if !values.iter().all(|v| v.is_finite()) || rig.height() < 0.0 {
            finite = false;
            samples.push(sample);
            break;
        }
        samples.push(sample);
    }
    let tail = &samples[samples.len() - (samples.len() / 5).max(1)..];
    let (lo, hi) = tail
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.vz), hi.max(s.vz))
        });
    Run {
        case: *case,
        stable: finite && hi - lo <= STABLE_VZ_SWING,
        mobility_number: rig.telemetry().mobility_number,
        samples,
    }
}

impl Run {
    /// The last sample.
    pub fn last(&self) -> Sample {
        self.samples.last().copied().unwrap_or_default()
    }

    /// The slip from the final velocities, i = 1 - v / (r omega).
    pub fn final_slip(&self) -> f64 {
        let s = self.last();
        terramech::Slip::new(f64::from(s.vx), f64::from(RADIUS * s.omega), 0.0).ratio
    }

    /// The steady state the foundation predicts for this run's case, at the
    /// sinkage that carries the wheel's load at the steady slip: history
    /// free, whatever sinkage the run went through.
    pub fn prediction(&self) -> Result<SingleWheelSteadyState, SteadyError> {
        let support = Support::Load(LOAD);
        let actuation = Actuation::paper(f64::from(self.case.t_max))?;
        single_wheel_steady_state(
            &self.case.model.model(),
            &Wheel::paper(),
            support,
            f64::from(self.case.pull),
            &actuation,
        )
    }
}
