//! Stage 3, the model evaluation: slip, the model's reaction at the wheel's
//! sinkage and slip, and what the rows need from the soil (its normal law,
//! lateral capacity and shear modulus).

use terramech::{ConeIndexSoil, Decomposition, GroundReaction, Model, Slip, WongReeceSoil};

use super::rows::{Bearing, Plastic, Row};
use super::state::Kinematics;
use crate::wheel::{ApplicationMode, Regularization};

/// The relative half-width of the central difference that gives an
/// explicit wheel's tangent stiffness dF_n/dz: small against any sinkage
/// the model resolves, large against f64 rounding of F_n.
const STIFFNESS_STEP: f64 = 1e-4;

/// Shear deformation modulus K \[m\] assumed for the lateral shear of a
/// cone-index soil, which has none: 10 mm, the value public simulation code
/// assumes for dry sand (gz-terramechanics).
const CONE_INDEX_LATERAL_SHEAR_K: f64 = 0.01;

/// What one wheel needs from the model this step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Inputs<'a> {
    pub model: &'a Model,
    pub geometry: &'a terramech::Wheel,
    pub mode: ApplicationMode,
    pub regularization: Regularization,
    /// Sinkage of the lowest rim point \[m\].
    pub sinkage: f32,
    pub kinematics: Kinematics,
    /// [`TerramechSettings::slip_speed_floor`](crate::TerramechSettings) \[m/s\].
    pub slip_speed_floor: f32,
    /// The solver substep \[s\].
    pub substep_dt: f32,
}

/// The model's answer for one wheel and step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Evaluation {
    /// The sinkage it was evaluated at \[m\].
    pub sinkage: f32,
    pub slip: Slip,
    /// atan of lateral over longitudinal centre speed \[rad\].
    pub slip_angle: f32,
    /// Whether the sinkage passed the axle.
    pub clamped: bool,
    /// What the soil's model gives at that slip and sinkage.
    pub soil: SoilAnswer,
}

/// The part of an [`Evaluation`] that depends on the soil's model.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SoilAnswer {
    /// The reaction at the wheel's slip, mirrored into its direction.
    pub desired: GroundReaction,
    /// The reaction at full slip in the wheel's direction (bounds of the
    /// regularized rows); `desired` when no row is regularized.
    pub full_slip: GroundReaction,
    /// The soil's normal law at the wheel's sinkage.
    pub bearing: Bearing,
    /// The largest lateral force the patch can take \[N\].
    pub lateral_capacity: f64,
    /// The mobility number Bn (cone-index soils).
    pub mobility_number: Option<f32>,
    /// dF_n/dz \[N/m\], for an explicit wheel's vertical damping.
    pub tangent_stiffness: f64,
    /// The contact arc's length r (theta_f - theta_r) \[m\].
    pub arc: f64,
    /// The shear deformation modulus of the lateral shear \[m\].
    pub shear_k: f64,
}

/// Evaluates the model for `inputs`; None when a value the rows use would
/// not be finite in f32.
pub(crate) fn evaluate(inputs: &Inputs<'_>) -> Option<Evaluation> {
    let k = &inputs.kinematics;
    let r = inputs.geometry.radius();
    let rim_speed = f64::from(k.rim_speed());
    let slip = Slip::new(
        f64::from(k.u_forward),
        rim_speed,
        f64::from(inputs.slip_speed_floor),
    );
    let slip_angle = k
        .u_lateral
        .atan2(k.u_forward.abs().max(inputs.slip_speed_floor));
    let soil = match inputs.model {
        Model::WongReece(soil) => wong_reece(soil, inputs, slip),
        Model::ConeIndex(soil, decomposition) => cone_index(soil, *decomposition, inputs, slip),
    };
    let values = [
        soil.desired.normal,
        soil.desired.traction,
        soil.desired.compaction,
        soil.desired.residual_torque,
        soil.full_slip.traction,
        soil.full_slip.compaction,
        soil.full_slip.residual_torque,
        soil.lateral_capacity,
        soil.bearing.magnitude(),
        soil.tangent_stiffness,
    ];
    // The rows are f32: a force finite in f64 can still overflow there.
    values
        .iter()
        .all(|&v| (v as f32).is_finite())
        .then_some(Evaluation {
            sinkage: inputs.sinkage,
            slip,
            slip_angle,
            clamped: f64::from(inputs.sinkage) > r,
            soil,
        })
}

/// Full-slip values bound the regularized rows and nothing else.
fn needs_full_slip(regularization: Regularization) -> bool {
    regularization.traction || regularization.compaction || regularization.residual_torque
}

fn wong_reece(soil: &WongReeceSoil, inputs: &Inputs<'_>, slip: Slip) -> SoilAnswer {
    let geometry = inputs.geometry;
    let r = geometry.radius();
    let sinkage = f64::from(inputs.sinkage);
    let resultants = soil.resultants(geometry, sinkage, slip.ratio);
    let desired = resultants.equivalent(r).mirrored(slip.direction);
    let full_slip = if needs_full_slip(inputs.regularization) {
        soil.reaction(geometry, sinkage, slip.direction.signum())
            .mirrored(slip.direction)
    } else {
        desired
    };
    let normal = desired.normal.max(0.0);
    let damped = matches!(
        inputs.mode,
        ApplicationMode::Explicit { damping_ratio } if damping_ratio > 0.0
    );
    let tangent_stiffness = if damped {
        let above = (sinkage + STIFFNESS_STEP * r).min(r);
        let below = (sinkage - STIFFNESS_STEP * r).max(0.0);
        let normal = |z| soil.reaction(geometry, z, slip.ratio).normal;
        (normal(above) - normal(below)) / (above - below)
    } else {
        0.0
    };
    let angles = resultants.angles;
    let params = soil.params();
    // F_n grows as z^(n + 1/2) at shallow sinkage (pressure as z^n over an
    // arc whose length grows as sqrt z) and more slowly deeper down.
    let stiffness = if sinkage > 0.0 {
        (params.n + 1.0) * normal / sinkage
    } else {
        0.0
    };
    let patch_length = r * (angles.theta_f.sin() - angles.theta_r.sin());
    SoilAnswer {
        desired,
        full_slip,
        bearing: Bearing::Plastic(Plastic {
            force: normal,
            stiffness,
            rate_damping: soil.damping_r() * geometry.width() * patch_length,
            relaxation_length: r * angles.theta_f.sin(),
        }),
        lateral_capacity: resultants.shear_strength,
        mobility_number: None,
        tangent_stiffness,
        arc: r * (angles.theta_f - angles.theta_r),
        shear_k: soil.params().shear_modulus_k,
    }
}

fn cone_index(
    soil: &ConeIndexSoil,
    decomposition: Decomposition,
    inputs: &Inputs<'_>,
    slip: Slip,
) -> SoilAnswer {
    let geometry = inputs.geometry;
    let r = geometry.radius();
    let sinkage = f64::from(inputs.sinkage);
    let u_normal = f64::from(inputs.kinematics.u_normal);
    let p = soil.params();
    let (k_z, d_z) = (p.stiffness_kz, p.damping_dz);
    // Implicit spring-damper: F = k_z z^(k+1) - d_z u_n with
    // z^(k+1) = z^k - h u_n is the regularized row
    // F = -D (u_n - u_R), D = k_z h + d_z, u_R = k_z z^k / D.
    let h = f64::from(inputs.substep_dt);
    let d = k_z * h + d_z;
    let upper = k_z * (sinkage + r) + d_z * u_normal.abs();
    let load = (k_z * sinkage - d_z * u_normal).max(0.0);
    let evaluate = |i: f64| {
        soil.evaluate(geometry, load, i)
            .reaction(decomposition, r, load)
            .mirrored(slip.direction)
    };
    let desired = evaluate(slip.ratio);
    // The model has no stress distribution: its full-slip traction stands
    // for the shear strength (cheap here).
    let full_slip = evaluate(slip.direction.signum());
    let bn = soil.mobility_number(geometry, load);
    SoilAnswer {
        desired,
        full_slip,
        bearing: Bearing::Elastic(Row {
            lower: 0.0,
            upper: upper as f32,
            damping: d as f32,
            target: (k_z * sinkage / d) as f32,
        }),
        lateral_capacity: full_slip.traction.abs(),
        mobility_number: bn.is_finite().then_some(bn as f32),
        tangent_stiffness: k_z,
        arc: r * geometry.entry_angle(sinkage),
        shear_k: CONE_INDEX_LATERAL_SHEAR_K,
    }
}
