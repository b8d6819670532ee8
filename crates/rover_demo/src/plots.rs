//! The soil's state in pictures: per wheel, its steady-state drawbar pull
//! against slip for its soil and load (the steady-state solver,
//! `terramech::Model::curve`), with the wheel's present operating point on
//! it, drawn into an RGB image the demo shows beside the rover.

use terramech::{Model, Support, Wheel};
use testbed::plot::{Panel, Series, draw_rgb};

/// A plot's size \[pixels\].
pub const PLOT_SIZE: (u32, u32) = (260, 170);

/// The slips a curve is drawn at, in steps of 1/20 from braking at -0.2
/// to full slip (zero slip among them).
const SLIP_STEPS: std::ops::RangeInclusive<i32> = -4..=20;

/// How far \[-\] (relative) a wheel's load may move from its curve's before
/// the curve is recomputed.
const LOAD_BAND: f64 = 0.15;

/// Where a wheel is on its soil, from its telemetry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// The soil's model under the wheel.
    pub model: Model,
    /// The wheel's geometry.
    pub wheel: Wheel,
    /// The normal force the soil applied \[N\].
    pub load: f64,
    /// The slip ratio \[-\].
    pub slip: f64,
    /// The drawbar pull the soil applied: traction less compaction
    /// resistance \[N\].
    pub pull: f64,
}

/// One wheel's steady-state curve, kept while its soil and load band stay.
#[derive(Debug, Clone, Default)]
pub struct SlipCurve {
    /// The model and wheel it was computed for.
    key: Option<(Model, Wheel)>,
    /// The load it was computed at \[N\].
    load: f64,
    /// (slip, drawbar pull \[N\]) along the curve.
    points: Vec<(f64, f64)>,
    /// Why there is none (the soil does not carry the load).
    failed: Option<String>,
}

impl SlipCurve {
    /// Whether the curve is for another soil or wheel than `point`'s, or
    /// for a load more than 15% from its.
    pub fn is_stale(&self, point: &OperatingPoint) -> bool {
        self.key != Some((point.model, point.wheel))
            || (point.load - self.load).abs() > LOAD_BAND * self.load
    }

    /// Recomputes the curve for `point`'s soil, wheel and load (at least
    /// 1 N).
    pub fn compute(&mut self, point: &OperatingPoint) {
        let load = point.load.max(1.0);
        let slips: Vec<f64> = SLIP_STEPS.map(|k| f64::from(k) / 20.0).collect();
        match point.model.curve(&point.wheel, Support::Load(load), &slips) {
            Ok(curve) => {
                self.points = curve.iter().map(|p| (p.slip, p.fx)).collect();
                self.failed = None;
            }
            Err(e) => {
                self.points.clear();
                self.failed = Some(e.to_string());
            }
        }
        self.key = Some((point.model, point.wheel));
        self.load = load;
    }

    /// Draws the curve titled `name`, with `point` on it if the wheel is
    /// on the soil, into `rgb` ([`PLOT_SIZE`] RGB pixels).
    pub fn draw(
        &self,
        name: &str,
        point: Option<&OperatingPoint>,
        rgb: &mut [u8],
    ) -> Result<(), String> {
        let title = match (point, &self.failed, self.key) {
            (None, _, _) => format!("{name}: off the soil"),
            (Some(_), Some(_), _) => format!("{name}: the soil gives way"),
            (Some(_), None, None) => name.to_owned(),
            (Some(_), None, Some(_)) => format!("{name} at {:.2} kN", self.load / 1e3),
        };
        let mut series = Vec::with_capacity(2);
        if point.is_some() && self.failed.is_none() && !self.points.is_empty() {
            series.push(Series::line("steady", self.points.clone()));
        }
        if let Some(p) = point {
            series.push(Series::markers("now", vec![(p.slip, p.pull)]));
        }
        let panel = Panel {
            title,
            x_label: "slip".to_owned(),
            y_label: "pull [N]".to_owned(),
            series,
        };
        draw_rgb(rgb, PLOT_SIZE, &panel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use terramech::Preset;

    fn point(load: f64) -> OperatingPoint {
        OperatingPoint {
            model: Model::from(Preset::LeteSand),
            wheel: Wheel::paper(),
            load,
            slip: 0.2,
            pull: 100.0,
        }
    }

    /// The curve is the steady state's at the point's load: its pull at
    /// zero slip is the solver's at that load, and a load within the band
    /// keeps it.
    #[test]
    fn a_curve_is_the_steady_state_of_its_load_band() {
        let p = point(1137.96);
        let mut curve = SlipCurve::default();
        assert!(curve.is_stale(&p));
        curve.compute(&p);
        assert!(!curve.is_stale(&p));
        assert_eq!(curve.load, p.load);
        let zero = p
            .model
            .point(&p.wheel, Support::Load(curve.load), 0.0)
            .unwrap();
        let at_zero = curve.points.iter().find(|(slip, _)| *slip == 0.0).unwrap();
        assert_eq!(at_zero.1, zero.fx);
        assert!(!curve.is_stale(&point(1.01 * p.load)));
        assert!(curve.is_stale(&point(1.3 * p.load)));
    }

    #[test]
    fn it_draws_into_its_image() {
        let p = point(1137.96);
        let mut curve = SlipCurve::default();
        curve.compute(&p);
        let (w, h) = PLOT_SIZE;
        let mut rgb = vec![0u8; 3 * (w * h) as usize];
        curve.draw("FL", Some(&p), &mut rgb).unwrap();
        // White paper with ink on it.
        assert!(rgb.iter().filter(|&&v| v == 255).count() > rgb.len() / 2);
        assert!(rgb.iter().any(|&v| v < 128));
        assert!(curve.draw("FL", None, &mut [0u8; 3]).is_err());
    }
}
