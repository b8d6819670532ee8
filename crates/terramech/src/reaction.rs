//! The equivalent force system every model reports.

/// The ground reaction on a wheel as the equivalent force system of the
/// paper's Fig. 1 and eq. (6), in the wheel's contact frame: x along the
/// direction of travel in the terrain plane, z along the terrain normal.
///
/// Acting on the wheel: `normal` along +z at the centre, `traction` along +x
/// at the contact point below the centre, `compaction` along -x at the
/// centre, `residual_torque` against the spin. A braking wheel has negative
/// traction.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GroundReaction {
    /// Normal force F_n \[N\], >= 0.
    pub normal: f64,
    /// Traction force F_t \[N\].
    pub traction: f64,
    /// Compaction resistance F_c \[N\].
    pub compaction: f64,
    /// Residual resistance torque T_rr \[N m\].
    pub residual_torque: f64,
}

impl GroundReaction {
    /// Drawbar pull F_x = F_t - F_c \[N\].
    pub fn pull(&self) -> f64 {
        self.traction - self.compaction
    }

    /// The torque resisting the spin, F_t r + T_rr \[N m\], for a wheel of
    /// `radius` r \[m\]: the drive torque a wheel needs in steady state.
    pub fn spin_resistance(&self, radius: f64) -> f64 {
        self.traction * radius + self.residual_torque
    }

    /// The same reaction for a wheel moving the other way: the model is
    /// evaluated in the direction of travel, and mirroring flips every
    /// longitudinal component.
    pub fn mirrored(&self, direction: f64) -> Self {
        Self {
            normal: self.normal,
            traction: self.traction * direction,
            compaction: self.compaction * direction,
            residual_torque: self.residual_torque * direction,
        }
    }
}
