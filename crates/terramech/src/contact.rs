//! The contact law for one wheel and step, free of any engine: the
//! model's reaction at the wheel's sinkage, slip and side slip, its
//! reaction at full slip, the soil's normal law at that sinkage and the
//! patch's lateral capacity. An engine maps the answer to its own
//! constraints or forces (the Rapier layer to bounded rows), as a physics
//! engine leaves geometry to its geometry library.

use crate::cone_index::Decomposition;
use crate::reaction::GroundReaction;
use crate::slip::Slip;
use crate::soil::{ConeIndexSoil, WongReeceSoil};
use crate::steady::Model;
use crate::wheel::Wheel;
use crate::wong_reece::{ContactAngles, SideSlip, WongReeceResultants};

/// One wheel's state against the soil, as the contact law reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactState {
    /// Sinkage of the lowest rim point \[m\], in [0, r] (deeper is held
    /// at r).
    pub sinkage: f64,
    /// The plastic sinkage the soil under the front arc kept from wheels
    /// before \[m\], >= 0 (0 on virgin soil): `sinkage` is measured from
    /// the surface it left ([`WongReeceSoil::resultants_in_rut`]). An
    /// elastic soil (cone index) keeps none and ignores it.
    pub rut_depth: f64,
    /// The slip, its speeds referred to the wheel's shearing radius.
    pub slip: Slip,
    /// The side slip, and the gravity the sidewall's soil weighs under.
    pub side: SideSlip,
    /// The wheel centre's speed along the soil's normal, away from the
    /// soil \[m/s\]: an elastic soil's damping acts on it.
    pub normal_speed: f64,
    /// The time step \[s\], > 0, over which an engine integrates an
    /// elastic soil's spring implicitly.
    pub step: f64,
    /// Whether to evaluate the reaction at full slip (an engine that
    /// bounds regularized rows by it); if not, it is the reaction at the
    /// slip.
    pub full_slip: bool,
    /// Whether to evaluate the bearing's tangent stiffness dF_n/dz (an
    /// explicit engine's vertical damping); if not, it is 0 for a
    /// Wong-Reece soil (the cone-index model's is its k_z at no cost).
    pub tangent_stiffness: bool,
}

/// The contact law's answer for one wheel and step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactAnswer {
    /// The reaction at the wheel's slip, mirrored into its direction.
    pub desired: GroundReaction,
    /// The reaction at full slip (i = +1 for a driven wheel, -1 for a
    /// braked one) in the wheel's direction, or `desired` when not asked
    /// for.
    pub full_slip: GroundReaction,
    /// The soil's normal law at the wheel's sinkage.
    pub bearing: Bearing,
    /// The lateral force at the wheel's side slip \[N\], along normal x
    /// heading.
    pub lateral: f64,
    /// The largest lateral force the patch can take \[N\], that of a wheel
    /// sliding sideways.
    pub lateral_capacity: f64,
    /// The mobility number Bn (cone-index soils), when finite.
    pub mobility_number: Option<f64>,
    /// dF_n/dz \[N/m\], when asked for (see [`ContactState`]).
    pub tangent_stiffness: f64,
}

/// A soil's normal law at a wheel's sinkage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bearing {
    /// A spring-damper soil (the cone-index model's k_z and d_z), its
    /// spring integrated implicitly over the step: F = D (u_R - u_n) with
    /// F in [0, `upper`]; the wheel rises where the spring pushes.
    Elastic(ElasticBearing),
    /// A plastic soil (Wong-Reece): it holds a wheel at rest with up to
    /// F_n and yields under more.
    Plastic(PlasticBearing),
}

impl Bearing {
    /// The sum of the law's magnitudes: finite exactly when every value of
    /// the law is, for an engine of lower precision to check.
    pub fn magnitude(&self) -> f64 {
        match self {
            Bearing::Elastic(e) => e.upper.abs() + e.damping + e.rest_speed.abs(),
            Bearing::Plastic(p) => {
                p.force.abs() + p.stiffness.abs() + p.rate_damping.abs() + p.relaxation_length
            }
        }
    }
}

/// An elastic soil's normal law over one step of length h: with
/// z' = z - h u_n at the step's end, F = k_z z' - d_z u_n is
/// F = D (u_R - u_n) with D = k_z h + d_z and u_R = k_z z / D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticBearing {
    /// The largest force \[N\]: the spring at the axle and the damper at
    /// the wheel's normal speed.
    pub upper: f64,
    /// D \[N s/m\].
    pub damping: f64,
    /// u_R \[m/s\], the normal speed at which the soil pushes nothing.
    pub rest_speed: f64,
}

/// A plastic soil's normal law: it holds a wheel at rest with up to F_n
/// and yields under more, with the rate resistance on top while it yields;
/// a rolling wheel's front arc meets soil it has not yet compacted, so a
/// rolling wheel deeper than the sinkage that carries its load rises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasticBearing {
    /// F_n at the wheel's sinkage and slip \[N\].
    pub force: f64,
    /// An upper estimate of dF_n/dz \[N/m\].
    pub stiffness: f64,
    /// The exponent of F_n's growth with sinkage at shallow sinkage, n +
    /// 1/2 (pressure as z^n over an arc whose length grows as sqrt z).
    pub exponent: f64,
    /// The rate resistance R b l \[N s/m\] of the patch.
    pub rate_damping: f64,
    /// The distance \[m\] over which a rolling wheel leaves its rut for
    /// fresh soil: the front arc's length along the heading.
    pub relaxation_length: f64,
}

impl Model {
    /// The contact law of this soil for `wheel` in `state`.
    pub fn contact(&self, wheel: &Wheel, state: &ContactState) -> ContactAnswer {
        match self {
            Model::WongReece(soil) => {
                wong_reece_answer(soil, wheel, state, |sinkage, slip, side| {
                    // f32 lanes: an engine's constraints are f32 at best,
                    // and the integrals then cost about half.
                    let resultants =
                        soil.resultants_in_rut_f32(wheel, sinkage, slip, side, state.rut_depth);
                    (resultants, ArcSines::of(&resultants.angles))
                })
            }
            Model::ConeIndex(soil, decomposition) => cone_index(soil, *decomposition, wheel, state),
        }
    }
}

/// The slip ratio of full slip on the side of zero `slip` is on: +1 for a
/// driven wheel, -1 for a braked one, whichever way it travels (the
/// reaction is mirrored into the direction of travel afterwards).
fn full_slip_ratio(slip: Slip) -> f64 {
    if slip.ratio < 0.0 { -1.0 } else { 1.0 }
}

/// The sines of a contact arc's entry and exit angles.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ArcSines {
    pub sin_f: f64,
    pub sin_r: f64,
}

impl ArcSines {
    pub(crate) fn of(angles: &ContactAngles) -> Self {
        Self {
            sin_f: angles.theta_f.sin(),
            sin_r: angles.theta_r.sin(),
        }
    }

    /// The patch's length along the heading, r (sin theta_f - sin
    /// theta_r) \[m\], for a wheel of `radius` \[m\].
    pub(crate) fn patch_length(&self, radius: f64) -> f64 {
        radius * (self.sin_f - self.sin_r)
    }
}

/// The Wong-Reece law in `state` from `resultants_at` a a sinkage \[m\],
/// slip and side slip, with the arc's sines: the quadrature's, or a
/// [`crate::ContactTable`]'s (which tabulates the sines with the arc, where
/// three sines cost as much as its lookup).
pub(crate) fn wong_reece_answer(
    soil: &WongReeceSoil,
    wheel: &Wheel,
    state: &ContactState,
    mut resultants_at: impl FnMut(f64, f64, SideSlip) -> (WongReeceResultants, ArcSines),
) -> ContactAnswer {
    let r = wheel.radius();
    let (sinkage, slip) = (state.sinkage, state.slip);
    let (resultants, sines) = resultants_at(sinkage, slip.ratio, state.side);
    let desired = resultants.equivalent(r).mirrored(slip.direction);
    let full_slip = if state.full_slip {
        let straight = SideSlip {
            tan_angle: 0.0,
            ..state.side
        };
        resultants_at(sinkage, full_slip_ratio(slip), straight)
            .0
            .equivalent(r)
            .mirrored(slip.direction)
    } else {
        desired
    };
    let normal = desired.normal.max(0.0);
    let tangent_stiffness = if state.tangent_stiffness {
        soil.bearing_stiffness(wheel, sinkage, slip.ratio)
    } else {
        0.0
    };
    // F_n grows as z^(n + 1/2) at shallow sinkage and more slowly deeper
    // down; in a rut the reloading line is linear (n = 1) where it is
    // stiffer than the virgin curve.
    let n = soil.params().n;
    let exponent = if state.rut_depth > 0.0 { n.max(1.0) } else { n } + 0.5;
    let stiffness = if sinkage > 0.0 {
        (exponent + 0.5) * normal / sinkage
    } else {
        0.0
    };
    ContactAnswer {
        desired,
        full_slip,
        bearing: Bearing::Plastic(PlasticBearing {
            force: normal,
            stiffness,
            exponent,
            rate_damping: soil.damping_r() * wheel.width() * sines.patch_length(r),
            relaxation_length: r * sines.sin_f,
        }),
        lateral: resultants.fy(),
        lateral_capacity: resultants.lateral_capacity(),
        mobility_number: None,
        tangent_stiffness,
    }
}

fn cone_index(
    soil: &ConeIndexSoil,
    decomposition: Decomposition,
    wheel: &Wheel,
    state: &ContactState,
) -> ContactAnswer {
    let r = wheel.radius();
    let (sinkage, slip, u_normal) = (state.sinkage, state.slip, state.normal_speed);
    let p = soil.params();
    let (k_z, d_z) = (p.stiffness_kz, p.damping_dz);
    let d = k_z * state.step + d_z;
    let upper = k_z * (sinkage + r) + d_z * u_normal.abs();
    let load = (k_z * sinkage - d_z * u_normal).max(0.0);
    let evaluate = |i: f64| {
        soil.evaluate(wheel, load, i)
            .reaction(decomposition, r, load)
            .mirrored(slip.direction)
    };
    let desired = evaluate(slip.ratio);
    let full_slip = if state.full_slip {
        evaluate(full_slip_ratio(slip))
    } else {
        desired
    };
    let bn = soil.mobility_number(wheel, load);
    let lateral_capacity = soil.lateral_capacity(wheel, load);
    ContactAnswer {
        desired,
        full_slip,
        bearing: Bearing::Elastic(ElasticBearing {
            upper,
            damping: d,
            rest_speed: k_z * sinkage / d,
        }),
        lateral: lateral_capacity
            * ConeIndexSoil::lateral_shear_fraction(wheel, sinkage, slip.ratio, state.side),
        lateral_capacity,
        mobility_number: bn.is_finite().then_some(bn),
        tangent_stiffness: k_z,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CONE_INDEX_LATERAL_SHEAR_K, Preset};

    /// Rolling at 1 m/s with the rim at `rim` \[m/s\], sideways at
    /// tan(beta) = 0.1, 20 mm deep, implicit.
    fn rolling(rim: f64) -> ContactState {
        ContactState {
            sinkage: 0.02,
            rut_depth: 0.0,
            slip: Slip::new(1.0, rim, 0.01),
            side: SideSlip {
                tan_angle: 0.1,
                gravity: 9.81,
            },
            normal_speed: 0.0,
            step: 0.004,
            full_slip: true,
            tangent_stiffness: false,
        }
    }

    #[test]
    fn both_cone_index_decompositions_have_one_lateral_capacity() {
        let soil = Preset::Table1.soil().cone_index.unwrap();
        let wheel = Wheel::paper();
        let answer = |d| Model::ConeIndex(soil, d).contact(&wheel, &rolling(1.2));
        let (force, torque) = (
            answer(Decomposition::ForceEquivalent),
            answer(Decomposition::TorqueEquivalent),
        );
        assert_eq!(force.lateral_capacity, torque.lateral_capacity);
        assert_eq!(force.lateral, torque.lateral);
        // The gross thrust at full slip, Q / r at i = 1 (Brixius' eq. 8).
        let load = soil.params().stiffness_kz * 0.02;
        let bn = soil.mobility_number(&wheel, load);
        let thrust = load * (0.88 * (1.0 - (-0.1 * bn).exp()) * (1.0 - (-7.5f64).exp()) + 0.04);
        assert!((force.lateral_capacity - thrust).abs() < 1e-9 * thrust);
    }

    #[test]
    fn the_cone_index_lateral_force_averages_the_shear_over_the_arc() {
        let soil = Preset::Table1.soil().cone_index.unwrap();
        let model = Model::ConeIndex(soil, Decomposition::ForceEquivalent);
        let wheel = Wheel::paper();
        // Slip 0.2 (rim 1.25 m/s, centre 1 m/s), sideways at 0.1 m/s.
        let e = model.contact(&wheel, &rolling(1.25));
        // j grows linearly from 0 to arc (1 - i) tan(beta) over the arc;
        // the mean of 1 - exp(-j / K) by the midpoint rule.
        let arc = 0.2794 * wheel.entry_angle(0.02);
        let j_max = arc * 0.8 * 0.1;
        let n = 100_000;
        let mean: f64 = (0..n)
            .map(|m| {
                1.0 - (-(m as f64 + 0.5) / n as f64 * j_max / CONE_INDEX_LATERAL_SHEAR_K).exp()
            })
            .sum::<f64>()
            / n as f64;
        let want = -e.lateral_capacity * mean;
        assert!(
            (e.lateral - want).abs() < 1e-6 * want.abs(),
            "{} vs {want}",
            e.lateral
        );
    }

    /// The elastic law over a step of h: F = k_z (z - h u_n) - d_z u_n,
    /// whatever the normal speed.
    #[test]
    fn the_cone_index_bearing_is_the_spring_damper_at_the_steps_end() {
        let soil = Preset::Table1.soil().cone_index.unwrap();
        let p = *soil.params();
        let model = Model::ConeIndex(soil, Decomposition::ForceEquivalent);
        let wheel = Wheel::paper();
        let h = 0.004;
        for u_n in [-0.3, 0.0, 0.05] {
            let state = ContactState {
                normal_speed: u_n,
                step: h,
                ..rolling(1.2)
            };
            let Bearing::Elastic(e) = model.contact(&wheel, &state).bearing else {
                panic!("a cone-index soil is elastic");
            };
            for u in [-0.2, 0.0, 0.1] {
                let law = e.damping * (e.rest_speed - u);
                let spring = p.stiffness_kz * (0.02 - h * u) - p.damping_dz * u;
                assert!(
                    (law - spring).abs() < 1e-9 * spring.abs(),
                    "{law} vs {spring}"
                );
            }
        }
    }

    /// The plastic law's tangent stiffness is F_n's slope, and the patch
    /// length is the chord of the arc.
    #[test]
    fn the_wong_reece_bearing_follows_f_n() {
        let soil = Preset::LeteSand.soil().wong_reece.unwrap();
        let wheel = Wheel::paper();
        let state = ContactState {
            tangent_stiffness: true,
            ..rolling(1.2)
        };
        let answer = Model::WongReece(soil).contact(&wheel, &state);
        let fz = |z: f64| soil.resultants(&wheel, z, state.slip.ratio).fz();
        let slope = (fz(0.0201) - fz(0.0199)) / 0.0002;
        assert!((answer.tangent_stiffness - slope).abs() < 1e-3 * slope);
        let Bearing::Plastic(p) = answer.bearing else {
            panic!("a Wong-Reece soil is plastic");
        };
        let angles = soil.contact_angles(&wheel, 0.02, state.slip.ratio);
        let chord = 0.2794 * (angles.theta_f.sin() - angles.theta_r.sin());
        assert!((p.rate_damping - soil.damping_r() * wheel.width() * chord).abs() < 1e-9);
        assert!(p.force > 0.0 && p.stiffness > p.force / 0.02);
    }
}
