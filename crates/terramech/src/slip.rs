//! Longitudinal slip.

/// Slip of a wheel and the direction the model is evaluated in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slip {
    /// Slip ratio i \[-\] in [-1, 1]: positive when driving, negative when
    /// braking, relative to `direction`.
    pub ratio: f64,
    /// +1 or -1: the sign of the dominant motion (v + r omega); a reaction
    /// computed for forward motion is mirrored by it.
    pub direction: f64,
}

impl Slip {
    /// The slip of a wheel whose centre moves at `v` \[m/s\] along its
    /// heading and whose rim moves at `rim_speed` = r omega \[m/s\].
    ///
    /// i = (r omega - v) / max(|r omega|, |v|, `speed_floor`) in the
    /// direction of motion: i = 1 - v / (r omega) when driving,
    /// i = r omega / v - 1 when braking, clamped to [-1, 1]. Below
    /// `speed_floor` \[m/s\] (>= 0) the denominator stops shrinking, so the
    /// slip of a wheel at rest is 0 and stays continuous through rest
    /// instead of dividing by zero.
    ///
    /// ```
    /// use terramech::Slip;
    /// assert_eq!(Slip::new(0.5, 1.0, 0.01).ratio, 0.5);
    /// assert_eq!(Slip::new(1.0, 0.5, 0.01).ratio, -0.5);
    /// let reverse = Slip::new(-0.5, -1.0, 0.01);
    /// assert_eq!((reverse.ratio, reverse.direction), (0.5, -1.0));
    /// assert_eq!(Slip::new(0.0, 0.0, 0.01).ratio, 0.0);
    /// ```
    pub fn new(v: f64, rim_speed: f64, speed_floor: f64) -> Self {
        let direction = if v + rim_speed < 0.0 { -1.0 } else { 1.0 };
        let denominator = rim_speed.abs().max(v.abs()).max(speed_floor);
        let ratio = if denominator > 0.0 {
            (direction * (rim_speed - v) / denominator).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        Self { ratio, direction }
    }

    /// The centre speed v \[m/s\] at which a wheel with `rim_speed` = r omega
    /// \[m/s\] runs at slip ratio `ratio`: v = r omega (1 - i) when driving,
    /// r omega / (1 + i) when braking (the inverse of [`Slip::new`] above the
    /// speed floor).
    pub fn speed(ratio: f64, rim_speed: f64) -> f64 {
        if ratio >= 0.0 {
            rim_speed * (1.0 - ratio)
        } else {
            rim_speed / (1.0 + ratio)
        }
    }
}
