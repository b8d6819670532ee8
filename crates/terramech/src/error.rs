//! Typed validation errors.

use std::fmt;

/// The set of values a parameter may take, as printed in error messages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Domain {
    /// Finite and strictly positive.
    Positive,
    /// Finite and zero or positive.
    NonNegative,
    /// Finite, in the closed interval `[min, max]`.
    Closed(f64, f64),
    /// Finite, in the open interval `(min, max)`.
    Open(f64, f64),
    /// Finite, in `(min, max]`.
    LeftOpen(f64, f64),
}

impl Domain {
    /// Whether `value` lies in this domain (NaN and infinities never do).
    pub fn contains(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Domain::Positive => value > 0.0,
                Domain::NonNegative => value >= 0.0,
                Domain::Closed(lo, hi) => (lo..=hi).contains(&value),
                Domain::Open(lo, hi) => value > lo && value < hi,
                Domain::LeftOpen(lo, hi) => value > lo && value <= hi,
            }
    }
}

impl fmt::Display for Domain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Domain::Positive => write!(f, "a finite value > 0"),
            Domain::NonNegative => write!(f, "a finite value >= 0"),
            Domain::Closed(lo, hi) => write!(f, "a finite value in [{lo}, {hi}]"),
            Domain::Open(lo, hi) => write!(f, "a finite value in ({lo}, {hi})"),
            Domain::LeftOpen(lo, hi) => write!(f, "a finite value in ({lo}, {hi}]"),
        }
    }
}

/// A parameter outside its valid range: names the field, the value, its unit
/// and the range it must lie in.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}{} is out of range: expected {expected}", unit_suffix(.unit))]
pub struct ParamError {
    /// The parameter's field name, e.g. `friction_angle`.
    pub field: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The unit the value is expressed in (empty when dimensionless).
    pub unit: &'static str,
    /// The valid range.
    pub expected: Domain,
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// Returns `value` when it lies in `expected`, a [`ParamError`] naming
/// `field` and `unit` otherwise: the one validation every crate of the
/// workspace uses.
pub fn check(
    field: &'static str,
    value: f64,
    unit: &'static str,
    expected: Domain,
) -> Result<f64, ParamError> {
    if expected.contains(value) {
        Ok(value)
    } else {
        Err(ParamError {
            field,
            value,
            unit,
            expected,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_names_field_value_unit_and_range() {
        let err = check("friction_angle", 2.0, "rad", Domain::Open(0.0, 1.5)).unwrap_err();
        assert_eq!(
            err.to_string(),
            "friction_angle = 2 rad is out of range: expected a finite value in (0, 1.5)"
        );
    }

    #[test]
    fn non_finite_values_are_never_in_range() {
        for d in [
            Domain::Positive,
            Domain::NonNegative,
            Domain::Closed(-1e300, 1e300),
            Domain::Open(-1e300, 1e300),
            Domain::LeftOpen(-1e300, 1e300),
        ] {
            assert!(!d.contains(f64::NAN));
            assert!(!d.contains(f64::INFINITY));
            assert!(!d.contains(f64::NEG_INFINITY));
        }
    }
}
