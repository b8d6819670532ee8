//! The rigid wheel's geometry.

use crate::error::{Domain, ParamError, check};

/// A rigid wheel: radius and width.
///
/// Angles on the rim follow the paper (Kovacs et al.): measured from the
/// downward vertical through the axle, positive towards the direction of
/// travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wheel {
    radius: f64,
    width: f64,
}

impl Wheel {
    /// The valid range of the radius \[m\].
    pub const RADIUS_RANGE: Domain = Domain::LeftOpen(0.0, 100.0);
    /// The valid range of the width \[m\].
    pub const WIDTH_RANGE: Domain = Domain::LeftOpen(0.0, 100.0);

    /// A wheel of `radius` \[m\], in (0, 100], and `width` \[m\], in (0, 100].
    ///
    /// ```
    /// let wheel = terramech::Wheel::new(0.2794, 0.25)?;
    /// assert_eq!(wheel.diameter(), 0.5588);
    /// # Ok::<(), terramech::ParamError>(())
    /// ```
    pub fn new(radius: f64, width: f64) -> Result<Self, ParamError> {
        Ok(Self {
            radius: check("radius", radius, "m", Self::RADIUS_RANGE)?,
            width: check("width", width, "m", Self::WIDTH_RANGE)?,
        })
    }

    /// The wheel of the paper's section 4 (Table 1): r = 0.2794 m, b = 0.25 m.
    pub fn paper() -> Self {
        Self {
            radius: 0.2794,
            width: 0.25,
        }
    }

    /// Radius r \[m\].
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Width b \[m\].
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Diameter d = 2 r \[m\], as the cone-index model uses it.
    pub fn diameter(&self) -> f64 {
        2.0 * self.radius
    }

    /// Entry angle theta_f \[rad\] at `sinkage` \[m\]: z = r (1 - cos theta_f).
    /// The sinkage is clamped to [0, r], the range the models cover.
    pub fn entry_angle(&self, sinkage: f64) -> f64 {
        let z = sinkage.clamp(0.0, self.radius);
        (1.0 - z / self.radius).clamp(-1.0, 1.0).acos()
    }

    /// Sinkage z \[m\] at entry angle `theta_f` \[rad\], the inverse of
    /// [`Wheel::entry_angle`].
    pub fn sinkage_at_entry_angle(&self, theta_f: f64) -> f64 {
        self.radius * (1.0 - theta_f.cos())
    }
}
