//! The row type: one bounded velocity constraint along a joint axis.

/// One bounded velocity row along its joint axis: the force on the wheel
/// along the axis is -damping (u - target) clamped to [lower, upper], or a
/// hard u = target when damping is 0.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Row {
    pub lower: f32,
    pub upper: f32,
    pub damping: f32,
    pub target: f32,
}

/// A force within this fraction of a bound's magnitude (and at least this
/// many newtons) sits at the bound: the solver's few iterations leave a
/// residual of that order.
pub(super) const AT_BOUND_TOLERANCE: f32 = 1e-3;

impl Row {
    /// Whether `force` (along the row's axis, as the solver applied it)
    /// sits at one of the row's bounds.
    pub fn at_bound(&self, force: f32) -> bool {
        let tol = AT_BOUND_TOLERANCE
            * self
                .upper
                .abs()
                .max(self.lower.abs())
                .max(AT_BOUND_TOLERANCE);
        (force - self.upper).abs() <= tol || (force - self.lower).abs() <= tol
    }

    /// A hard row bounded by +-|bound| (the paper's non-regularized row).
    pub fn hard_symmetric(bound: f32) -> Self {
        Self {
            lower: -bound.abs(),
            upper: bound.abs(),
            ..Self::default()
        }
    }

    /// A force of exactly `force` along the axis (bounds [force, force]),
    /// which the solver applies whatever the motion.
    pub fn fixed(force: f32) -> Self {
        Self {
            lower: force,
            upper: force,
            ..Self::default()
        }
    }

    /// The paper's regularized row: bounds at the full-slip force, damping
    /// lambda_D / |u^k|, with |u^k| held at `speed_floor` or above.
    pub fn regularized(desired: f32, full_slip: f32, u: f32, speed_floor: f32) -> Self {
        let bound = full_slip.abs().max(desired.abs());
        Self {
            lower: -bound,
            upper: bound,
            damping: desired.abs() / u.abs().max(speed_floor),
            target: 0.0,
        }
    }

    /// Symmetric motor half-range and the offset force that makes
    /// [lower, upper] exact: joint warm-starting is off by default, so each
    /// substep starts the motor at zero and the offset is the mid-point.
    pub fn split(&self) -> (f32, f32) {
        (
            0.5 * (self.lower + self.upper),
            0.5 * (self.upper - self.lower),
        )
    }
}
