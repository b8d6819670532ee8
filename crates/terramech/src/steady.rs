//! Steady-state solvers: the sinkage that carries a load, the pull-slip and
//! torque-slip curves, the slip for a given pull, and the steady state of
//! the paper's single-wheel test under its actuation law, eq. (19).

use crate::cone_index::Decomposition;
use crate::error::{Domain, ParamError, check};
use crate::reaction::GroundReaction;
use crate::roots::brent;
use crate::slip::Slip;
use crate::soil::{ConeIndexSoil, WongReeceSoil};
use crate::wheel::Wheel;
use crate::wong_reece::{SideSlip, WongReeceResultants};

/// The Wong-Reece resultants with or without side slip.
fn wong_reece_at(
    soil: &WongReeceSoil,
    wheel: &Wheel,
    sinkage: f64,
    slip: f64,
    side: Option<SideSlip>,
) -> WongReeceResultants {
    match side {
        Some(side) => soil.resultants_with_side_slip(wheel, sinkage, slip, side),
        None => soil.resultants(wheel, sinkage, slip),
    }
}

/// A terramechanics model with its soil.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Model {
    /// The Wong-Reece model.
    WongReece(WongReeceSoil),
    /// The cone-index model in one of its decompositions.
    ConeIndex(ConeIndexSoil, Decomposition),
}

impl From<crate::soil::Preset> for Model {
    /// The preset's Wong-Reece soil (every preset has one; the Table 1
    /// preset's cone-index soil is `Preset::Table1.soil().cone_index`).
    ///
    /// ```
    /// let model = terramech::Model::from(terramech::Preset::LeteSand);
    /// assert!(matches!(model, terramech::Model::WongReece(_)));
    /// ```
    fn from(preset: crate::soil::Preset) -> Self {
        Model::WongReece(
            preset
                .soil()
                .wong_reece
                .expect("every preset has Wong-Reece parameters"),
        )
    }
}

/// What holds the wheel up in a steady state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Support {
    /// The wheel carries this load W \[N\], > 0; the sinkage follows.
    Load(f64),
    /// The wheel is held at this sinkage \[m\], in [0, r]; for the
    /// cone-index model the load is then k_z z.
    Sinkage(f64),
}

/// One steady state of a wheel at a given slip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyPoint {
    /// Slip ratio i \[-\].
    pub slip: f64,
    /// Sinkage z \[m\].
    pub sinkage: f64,
    /// Drawbar pull F_x \[N\].
    pub fx: f64,
    /// Vertical force F_z \[N\] the soil carries.
    pub fz: f64,
    /// Torque resisting the spin \[N m\]: the drive torque needed.
    pub torque: f64,
    /// The equivalent force system.
    pub reaction: GroundReaction,
    /// The mobility number Bn \[-\] used (cone-index model only).
    pub mobility_number: Option<f64>,
    /// The lateral force F_y \[N\] along +y (normal x heading), against
    /// the side slip; 0 without one ([`Model::point_with_side_slip`]).
    pub fy: f64,
}

/// Why a steady state does not exist or could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteadyError {
    /// An input out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The soil gives way before it carries the load.
    #[error(
        "the soil cannot carry a load of {load} N: sunk to the axle (sinkage {radius} m) it carries only {max_load} N"
    )]
    CannotCarryLoad {
        /// The load asked for \[N\].
        load: f64,
        /// The load carried at sinkage r \[N\].
        max_load: f64,
        /// The wheel radius \[m\].
        radius: f64,
    },
    /// No slip gives the pull asked for.
    #[error("no slip in [-1, 1] gives a pull of {pull} N: the pull ranges over [{min}, {max}] N")]
    PullUnreachable {
        /// The pull asked for \[N\].
        pull: f64,
        /// The smallest pull found \[N\].
        min: f64,
        /// The largest pull found \[N\].
        max: f64,
    },
    /// The actuation cannot hold the torque the steady state needs.
    #[error(
        "the steady state needs {torque} N m at slip {slip}, outside the actuation's declining branch (0, {t_max}) N m"
    )]
    TorqueUnreachable {
        /// The torque needed \[N m\].
        torque: f64,
        /// The slip of the steady state \[-\].
        slip: f64,
        /// The actuation's T_max \[N m\].
        t_max: f64,
    },
}

/// The slip grid on which [`Model::slip_for_pull`] looks for a bracket.
const SLIP_SAMPLES: usize = 40;

impl Model {
    /// The plastic sinkage \[m\] the soil keeps after `wheel` at `slip`
    /// pressed it to `sinkage` \[m\] below its original surface, where it
    /// had kept `rut_depth` \[m\]: [`WongReeceSoil::plastic_sinkage`]; a
    /// cone-index soil is elastic (its k_z spring) and keeps none.
    ///
    /// [`WongReeceSoil::plastic_sinkage`]: crate::WongReeceSoil::plastic_sinkage
    pub fn plastic_sinkage(&self, wheel: &Wheel, sinkage: f64, slip: f64, rut_depth: f64) -> f64 {
        self.unloading_law(wheel, slip)
            .map_or(0.0, |law| law.plastic_sinkage(sinkage, rut_depth))
    }

    /// [`WongReeceSoil::unloading_law`]; None for a cone-index soil, which
    /// keeps no plastic sinkage.
    ///
    /// [`WongReeceSoil::unloading_law`]: crate::WongReeceSoil::unloading_law
    pub fn unloading_law(&self, wheel: &Wheel, slip: f64) -> Option<crate::UnloadingLaw> {
        match self {
            Model::WongReece(soil) => Some(soil.unloading_law(wheel, slip)),
            Model::ConeIndex(..) => None,
        }
    }

    /// The sinkage \[m\] at which the wheel carries `load` \[N\] at `slip`.
    /// Wong-Reece: the root of F_z(z, i) = W on [0, r] by Brent's method;
    /// cone index: W / k_z. Errors when the load is not finite and > 0, or
    /// when the soil cannot carry it before the wheel sinks to its axle.
    ///
    /// ```
    /// use terramech::{Model, Preset, Wheel};
    /// let model = Model::WongReece(Preset::Table1.soil().wong_reece.unwrap());
    /// let wheel = Wheel::paper();
    /// let z = model.sinkage_for_load(&wheel, 1137.96, 0.1)?;
    /// let fz = model.point(&wheel, terramech::Support::Sinkage(z), 0.1)?.fz;
    /// assert!((fz - 1137.96).abs() < 1e-6);
    /// # Ok::<(), terramech::SteadyError>(())
    /// ```
    pub fn sinkage_for_load(
        &self,
        wheel: &Wheel,
        load: f64,
        slip: f64,
    ) -> Result<f64, SteadyError> {
        self.sinkage_for_load_at(wheel, load, slip, None)
    }

    fn sinkage_for_load_at(
        &self,
        wheel: &Wheel,
        load: f64,
        slip: f64,
        side: Option<SideSlip>,
    ) -> Result<f64, SteadyError> {
        check("load", load, "N", Domain::Positive)?;
        check_slip(slip)?;
        match self {
            Model::WongReece(soil) => {
                let r = wheel.radius();
                let fz = |z: f64| wong_reece_at(soil, wheel, z, slip, side).fz() - load;
                let at_axle = fz(r);
                if at_axle < 0.0 {
                    return Err(SteadyError::CannotCarryLoad {
                        load,
                        max_load: at_axle + load,
                        radius: r,
                    });
                }
                Ok(brent(fz, 0.0, r, 1e-12 * r))
            }
            Model::ConeIndex(soil, _) => {
                let z = soil.static_sinkage(load);
                if z > wheel.radius() {
                    return Err(SteadyError::CannotCarryLoad {
                        load,
                        max_load: soil.params().stiffness_kz * wheel.radius(),
                        radius: wheel.radius(),
                    });
                }
                Ok(z)
            }
        }
    }

    /// The steady state at `slip` \[-\], in [-1, 1], with the wheel held up
    /// by `support`.
    pub fn point(
        &self,
        wheel: &Wheel,
        support: Support,
        slip: f64,
    ) -> Result<SteadyPoint, SteadyError> {
        self.point_at(wheel, support, slip, None)
    }

    /// The steady state at `slip` \[-\] and side slip `side`, with the
    /// wheel held up by `support`: with a load, the sinkage is the one that
    /// carries it at that slip and slip angle (combined slip changes F_z).
    ///
    /// ```
    /// use terramech::{Model, Preset, SideSlip, Support, Wheel};
    /// let model = Model::WongReece(Preset::LeteSand.soil().wong_reece.unwrap());
    /// let side = SideSlip { tan_angle: 5f64.to_radians().tan(), gravity: 9.81 };
    /// let p = model.point_with_side_slip(&Wheel::paper(), Support::Load(1500.0), 0.2, side)?;
    /// assert!(p.fy < 0.0 && (p.fz - 1500.0).abs() < 1e-6);
    /// # Ok::<(), terramech::SteadyError>(())
    /// ```
    pub fn point_with_side_slip(
        &self,
        wheel: &Wheel,
        support: Support,
        slip: f64,
        side: SideSlip,
    ) -> Result<SteadyPoint, SteadyError> {
        check("tan_angle", side.tan_angle, "", Domain::Closed(-1e12, 1e12))?;
        check("gravity", side.gravity, "m/s^2", Domain::Closed(0.0, 1e6))?;
        self.point_at(wheel, support, slip, Some(side))
    }

    fn point_at(
        &self,
        wheel: &Wheel,
        support: Support,
        slip: f64,
        side: Option<SideSlip>,
    ) -> Result<SteadyPoint, SteadyError> {
        check_slip(slip)?;
        let sinkage = match support {
            Support::Load(load) => self.sinkage_for_load_at(wheel, load, slip, side)?,
            Support::Sinkage(z) => check("sinkage", z, "m", Domain::Closed(0.0, wheel.radius()))?,
        };
        let r = wheel.radius();
        Ok(match self {
            Model::WongReece(soil) => {
                let res = wong_reece_at(soil, wheel, sinkage, slip, side);
                SteadyPoint {
                    slip,
                    sinkage,
                    fx: res.fx(),
                    fz: res.fz(),
                    torque: res.t_tau,
                    reaction: res.equivalent(r),
                    mobility_number: None,
                    fy: res.fy(),
                }
            }
            Model::ConeIndex(soil, decomposition) => {
                let load = soil.params().stiffness_kz * sinkage;
                let ci = soil.evaluate(wheel, load, slip);
                SteadyPoint {
                    slip,
                    sinkage,
                    fx: ci.pull(),
                    fz: load,
                    torque: ci.torque_q,
                    reaction: ci.reaction(*decomposition, r, load),
                    mobility_number: Some(ci.mobility_number),
                    fy: side.map_or(0.0, |side| {
                        soil.lateral_force(wheel, sinkage, load, slip, side)
                    }),
                }
            }
        })
    }

    /// The pull-slip and torque-slip curve: one steady state per slip.
    pub fn curve(
        &self,
        wheel: &Wheel,
        support: Support,
        slips: &[f64],
    ) -> Result<Vec<SteadyPoint>, SteadyError> {
        slips
            .iter()
            .map(|&i| self.point(wheel, support, i))
            .collect()
    }

    /// The steady state whose drawbar pull is `pull` \[N\]: the slip nearest
    /// to 0 (searched towards +1 for a pull above the pull at zero slip,
    /// towards -1 below it) where F_x(i) = pull, refined by Brent's method.
    ///
    /// ```
    /// use terramech::{Decomposition, Model, Preset, Support, Wheel};
    /// let soil = Preset::Table1.soil().cone_index.unwrap();
    /// let model = Model::ConeIndex(soil, Decomposition::ForceEquivalent);
    /// let p = model.slip_for_pull(&Wheel::paper(), Support::Load(1137.96), 250.0)?;
    /// assert!((p.fx - 250.0).abs() < 1e-6 && p.slip > 0.0);
    /// # Ok::<(), terramech::SteadyError>(())
    /// ```
    pub fn slip_for_pull(
        &self,
        wheel: &Wheel,
        support: Support,
        pull: f64,
    ) -> Result<SteadyPoint, SteadyError> {
        check("pull", pull, "N", Domain::Closed(-1e12, 1e12))?;
        let excess = |i: f64| self.point(wheel, support, i).map(|p| p.fx - pull);
        let at_zero = excess(0.0)?;
        let end = if at_zero < 0.0 { 1.0 } else { -1.0 };
        let (mut lo, mut f_lo) = (0.0, at_zero);
        let (mut min, mut max) = (at_zero, at_zero);
        for k in 1..=SLIP_SAMPLES {
            let hi = end * k as f64 / SLIP_SAMPLES as f64;
            let f_hi = excess(hi)?;
            min = min.min(f_hi);
            max = max.max(f_hi);
            if f_lo == 0.0 || f_lo.signum() != f_hi.signum() {
                // Every point inside the bracket succeeded at its ends and the
                // sinkage search only fails at the axle, which the ends passed.
                let slip = brent(|i| excess(i).unwrap_or(f64::NAN), lo, hi, 1e-13);
                return self.point(wheel, support, slip);
            }
            (lo, f_lo) = (hi, f_hi);
        }
        Err(SteadyError::PullUnreachable {
            pull,
            min: min + pull,
            max: max + pull,
        })
    }
}

fn check_slip(slip: f64) -> Result<f64, ParamError> {
    check("slip", slip, "", Domain::Closed(-1.0, 1.0))
}

/// The motor law of the paper's eq. (19): full torque T_max up to
/// omega_sat, falling linearly to zero at omega_max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuation {
    t_max: f64,
    omega_sat: f64,
    omega_max: f64,
}

impl Actuation {
    /// `t_max` \[N m\] >= 0, `omega_sat` \[rad/s\] >= 0 and `omega_max`
    /// \[rad/s\] > omega_sat.
    pub fn new(t_max: f64, omega_sat: f64, omega_max: f64) -> Result<Self, ParamError> {
        check("t_max", t_max, "N m", Domain::NonNegative)?;
        check("omega_sat", omega_sat, "rad/s", Domain::NonNegative)?;
        check(
            "omega_max",
            omega_max,
            "rad/s",
            Domain::Open(omega_sat, f64::MAX),
        )?;
        Ok(Self {
            t_max,
            omega_sat,
            omega_max,
        })
    }

    /// The paper's section 4.2 law: omega_sat = 30 rad/s, omega_max = 50
    /// rad/s, with `t_max` \[N m\] >= 0.
    pub fn paper(t_max: f64) -> Result<Self, ParamError> {
        Self::new(t_max, 30.0, 50.0)
    }

    /// T_max \[N m\].
    pub fn t_max(&self) -> f64 {
        self.t_max
    }

    /// The motor torque T_a \[N m\] at spin `omega` \[rad/s\] (eq. 19).
    pub fn torque(&self, omega: f64) -> f64 {
        if omega <= self.omega_sat {
            self.t_max
        } else if omega >= self.omega_max {
            0.0
        } else {
            self.t_max * (self.omega_max - omega) / (self.omega_max - self.omega_sat)
        }
    }

    /// The spin \[rad/s\] at which the motor gives `torque` \[N m\] on its
    /// declining branch, None outside (0, T_max).
    pub fn omega_for_torque(&self, torque: f64) -> Option<f64> {
        (torque > 0.0 && torque < self.t_max)
            .then(|| self.omega_max - torque / self.t_max * (self.omega_max - self.omega_sat))
    }
}

/// The steady state of the paper's single-wheel test (section 4.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleWheelSteadyState {
    /// The wheel's steady state (slip, sinkage, forces).
    pub point: SteadyPoint,
    /// Spin omega \[rad/s\].
    pub omega: f64,
    /// Forward speed v_x \[m/s\].
    pub vx: f64,
}

/// Predicts the steady state of the single-wheel test without simulating:
/// the pull F_p (`pull` \[N\]) fixes the slip through the model's pull-slip
/// relation, the model's torque at that slip fixes omega through the
/// actuation law, and v = r omega (1 - i) (r omega / (1 + i) when braking),
/// r the [`Wheel::shearing_radius`].
///
/// For a Wong-Reece soil, which only yields, hold the sinkage the run
/// reached with [`Support::Sinkage`]; [`Support::Load`] predicts a history
/// that never sank deeper than the static sinkage.
///
/// ```
/// use terramech::{steady::{single_wheel_steady_state, Actuation}, Decomposition, Model, Preset, Support, Wheel};
/// let soil = Preset::Table1.soil().cone_index.unwrap();
/// let model = Model::ConeIndex(soil, Decomposition::ForceEquivalent);
/// let s = single_wheel_steady_state(&model, &Wheel::paper(), Support::Load(1137.96),
///     250.0, &Actuation::paper(250.0)?)?;
/// assert!(s.omega > 30.0 && s.omega < 50.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn single_wheel_steady_state(
    model: &Model,
    wheel: &Wheel,
    support: Support,
    pull: f64,
    actuation: &Actuation,
) -> Result<SingleWheelSteadyState, SteadyError> {
    let point = model.slip_for_pull(wheel, support, pull)?;
    let omega = actuation
        .omega_for_torque(point.torque)
        .ok_or(SteadyError::TorqueUnreachable {
            torque: point.torque,
            slip: point.slip,
            t_max: actuation.t_max(),
        })?;
    Ok(SingleWheelSteadyState {
        point,
        omega,
        vx: Slip::speed(point.slip, wheel.shearing_radius() * omega),
    })
}
