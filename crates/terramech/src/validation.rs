//! Measured single wheels against the Wong-Reece model: the data's format,
//! the model's prediction of each measured point, and the errors.
//!
//! An experiment file is CSV with a header naming at least the columns
//! `source, case_id, wheel_radius_m, wheel_width_m, grouser_height_m,
//! grouser_count, soil, vertical_load_n, slip, drawbar_pull_n, sinkage_m,
//! torque_nm`, in any order (others are ignored): one row per test point,
//! a rigid wheel under a vertical load driven at a fixed slip, with the
//! drawbar pull \[N\], sinkage \[m\] and driving torque \[N m\] measured at
//! steady state. An empty measurement is a quantity that was not measured.
//! A soil file is CSV with the columns `soil, n,
//! bekker_kc_n_per_m_n_plus_1, bekker_kphi_n_per_m_n_plus_2, cohesion_pa,
//! friction_angle_deg, shear_modulus_k_m` and, optionally,
//! `bulk_density_kg_per_m3`; such a soil takes the [`crate::ThetaMLaw`] of the
//! textbook presets (Wong and Reece's ratio law, c0 = 0.4, c1 = 0.15)
//! and no rebound, since experiment reports rarely give them. The files
//! of `assets/validation/` (Ding et al. 2011, Wang and Han 2016) are in
//! this format.
//!
//! A point is predicted as the steady state of [`Model::point`] at the
//! measured load and slip: sinkage from F_z = W, drawbar pull F_x and the
//! torque resisting the spin T_tau.

use std::collections::BTreeMap;
use std::fmt;

use crate::soil::{PressureSinkage, TEXTBOOK_THETA_M, WongReeceParams, WongReeceSoil};
use crate::steady::{Model, SteadyError, Support};
use crate::wheel::{Grousers, Wheel};

/// A measured quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    /// Drawbar pull F_x \[N\].
    DrawbarPull,
    /// Sinkage z \[m\].
    Sinkage,
    /// Driving torque \[N m\].
    Torque,
}

impl Quantity {
    /// Every quantity, in column order.
    pub const ALL: [Quantity; 3] = [Quantity::DrawbarPull, Quantity::Sinkage, Quantity::Torque];

    /// The column name: `drawbar_pull_n`, `sinkage_m`, `torque_nm`.
    pub fn column(self) -> &'static str {
        match self {
            Quantity::DrawbarPull => "drawbar_pull_n",
            Quantity::Sinkage => "sinkage_m",
            Quantity::Torque => "torque_nm",
        }
    }

    /// The quantity's unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::DrawbarPull => "N",
            Quantity::Sinkage => "m",
            Quantity::Torque => "N m",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.column())
    }
}

/// One measured test point.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredPoint {
    /// Where the data comes from (a publication's key).
    pub source: String,
    /// The point's identifier.
    pub case_id: String,
    /// The wheel, with its grousers (at the [`Grousers::DEFAULT_LUG_EFFECT`]).
    pub wheel: Wheel,
    /// The soil's name, a row of the soil file.
    pub soil: String,
    /// Vertical load W \[N\], > 0.
    pub load: f64,
    /// Slip i \[-\], in [-1, 1].
    pub slip: f64,
    /// The measurements, indexed like [`Quantity::ALL`]; None where not
    /// measured.
    pub measured: [Option<f64>; 3],
}

impl MeasuredPoint {
    /// The measured value of `quantity`, if it was measured.
    pub fn measured(&self, quantity: Quantity) -> Option<f64> {
        self.measured[quantity.index()]
    }
}

/// Bad input in a data file: which file, row (1 is the header) and field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: row {row}, field '{field}': {problem}")]
pub struct DataError {
    /// The file's name as given.
    pub file: String,
    /// The row, counting the header as 1.
    pub row: usize,
    /// The column.
    pub field: String,
    /// What is wrong.
    pub problem: String,
}

/// One CSV table: the header and the rows, with quoted fields unquoted.
struct Table<'a> {
    file: &'a str,
    header: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

impl<'a> Table<'a> {
    fn parse(file: &'a str, text: &str) -> Result<Self, DataError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(k, line)| (k + 1, line.trim_end_matches('\r')))
            .filter(|(_, line)| !line.trim().is_empty());
        let error = |row, field: &str, problem: &str| DataError {
            file: file.to_owned(),
            row,
            field: field.to_owned(),
            problem: problem.to_owned(),
        };
        let (_, header) = lines
            .next()
            .ok_or_else(|| error(1, "", "the file is empty"))?;
        let header = split_csv(header).ok_or_else(|| error(1, "", "unterminated quote"))?;
        let rows = lines
            .map(|(row, line)| {
                let fields = split_csv(line).ok_or_else(|| error(row, "", "unterminated quote"))?;
                if fields.len() == header.len() {
                    Ok((row, fields))
                } else {
                    Err(error(
                        row,
                        "",
                        &format!(
                            "{} fields where the header has {}",
                            fields.len(),
                            header.len()
                        ),
                    ))
                }
            })
            .collect::<Result<_, _>>()?;
        Ok(Self { file, header, rows })
    }

    fn error(&self, row: usize, field: &str, problem: impl Into<String>) -> DataError {
        DataError {
            file: self.file.to_owned(),
            row,
            field: field.to_owned(),
            problem: problem.into(),
        }
    }

    /// The index of `column`, an error naming it when the header lacks it.
    fn column(&self, column: &str) -> Result<usize, DataError> {
        self.header
            .iter()
            .position(|h| h.trim() == column)
            .ok_or_else(|| self.error(1, column, "missing column"))
    }

    /// The text of `column` in `fields`.
    fn text<'f>(&self, fields: &'f [String], column: usize) -> &'f str {
        fields[column].trim()
    }

    /// The number in `column`, or None where the cell is empty; an error
    /// when it is not a finite number or outside `range`.
    fn number(
        &self,
        (row, fields): &(usize, Vec<String>),
        column: usize,
        range: (f64, f64),
    ) -> Result<Option<f64>, DataError> {
        let text = self.text(fields, column);
        if text.is_empty() {
            return Ok(None);
        }
        let name = &self.header[column];
        let value: f64 = text
            .parse()
            .map_err(|_| self.error(*row, name, format!("'{text}' is not a number")))?;
        if value.is_finite() && (range.0..=range.1).contains(&value) {
            Ok(Some(value))
        } else {
            Err(self.error(
                *row,
                name,
                format!("{value} is outside [{}, {}]", range.0, range.1),
            ))
        }
    }

    fn required(
        &self,
        row: &(usize, Vec<String>),
        column: usize,
        range: (f64, f64),
    ) -> Result<f64, DataError> {
        self.number(row, column, range)?
            .ok_or_else(|| self.error(row.0, &self.header[column], "empty"))
    }
}

/// Splits one CSV line, with RFC 4180 quotes; None for an unterminated
/// quote.
fn split_csv(line: &str) -> Option<Vec<String>> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        let field = fields.last_mut().expect("fields start with one");
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            _ => field.push(c),
        }
    }
    (!quoted).then_some(fields)
}

/// The measured points of an experiment file's `text`; `file` names it in
/// errors. Every soil named must be in `soils`.
pub fn parse_experiments(
    file: &str,
    text: &str,
    soils: &BTreeMap<String, WongReeceSoil>,
) -> Result<Vec<MeasuredPoint>, DataError> {
    let table = Table::parse(file, text)?;
    let col = |name: &str| table.column(name);
    let (source, case_id, soil) = (col("source")?, col("case_id")?, col("soil")?);
    let (radius, width) = (col("wheel_radius_m")?, col("wheel_width_m")?);
    let (lug_height, lug_count) = (col("grouser_height_m")?, col("grouser_count")?);
    let (load, slip) = (col("vertical_load_n")?, col("slip")?);
    let mut measured = [0; 3];
    for (column, quantity) in measured.iter_mut().zip(Quantity::ALL) {
        *column = col(quantity.column())?;
    }
    let geometry_error = |row: usize, err: crate::ParamError| {
        let field = match err.field {
            "radius" => "wheel_radius_m",
            "width" => "wheel_width_m",
            "grouser_count" => "grouser_count",
            _ => "grouser_height_m",
        };
        table.error(row, field, err.to_string())
    };
    table
        .rows
        .iter()
        .map(|row| {
            let r = table.required(row, radius, (f64::MIN_POSITIVE, 100.0))?;
            let b = table.required(row, width, (f64::MIN_POSITIVE, 100.0))?;
            let mut wheel = Wheel::new(r, b).map_err(|e| geometry_error(row.0, e))?;
            let h = table.number(row, lug_height, (0.0, 100.0))?.unwrap_or(0.0);
            let count = table
                .number(row, lug_count, (0.0, 10_000.0))?
                .unwrap_or(0.0);
            if count.fract() != 0.0 {
                return Err(table.error(row.0, "grouser_count", "not a whole number"));
            }
            match (h > 0.0, count > 0.0) {
                (true, true) => {
                    let grousers =
                        Grousers::new(count as u32, h).map_err(|e| geometry_error(row.0, e))?;
                    wheel = wheel.with_grousers(grousers);
                }
                (false, false) => {}
                _ => {
                    return Err(table.error(
                        row.0,
                        "grouser_count",
                        "grouser count and height must both be 0 or both be > 0",
                    ));
                }
            }
            let soil_name = table.text(&row.1, soil).to_owned();
            if !soils.contains_key(&soil_name) {
                let known: Vec<&str> = soils.keys().map(String::as_str).collect();
                return Err(table.error(
                    row.0,
                    "soil",
                    format!("unknown soil '{soil_name}' (known: {})", known.join(", ")),
                ));
            }
            let mut values = [None; 3];
            for (value, &column) in values.iter_mut().zip(&measured) {
                *value = table.number(row, column, (-1e9, 1e9))?;
            }
            Ok(MeasuredPoint {
                source: table.text(&row.1, source).to_owned(),
                case_id: table.text(&row.1, case_id).to_owned(),
                wheel,
                soil: soil_name,
                load: table.required(row, load, (f64::MIN_POSITIVE, 1e9))?,
                slip: table.required(row, slip, (-1.0, 1.0))?,
                measured: values,
            })
        })
        .collect()
}

/// The soils of a soil file's `text`, by name; `file` names it in errors.
pub fn parse_soils(file: &str, text: &str) -> Result<BTreeMap<String, WongReeceSoil>, DataError> {
    let table = Table::parse(file, text)?;
    let col = |name: &str| table.column(name);
    let name = col("soil")?;
    let n = col("n")?;
    let (kc, kphi) = (
        col("bekker_kc_n_per_m_n_plus_1")?,
        col("bekker_kphi_n_per_m_n_plus_2")?,
    );
    let (cohesion, phi, k) = (
        col("cohesion_pa")?,
        col("friction_angle_deg")?,
        col("shear_modulus_k_m")?,
    );
    let density = table.column("bulk_density_kg_per_m3").ok();
    let mut soils = BTreeMap::new();
    for row in &table.rows {
        let soil_name = table.text(&row.1, name).to_owned();
        if soil_name.is_empty() {
            return Err(table.error(row.0, "soil", "empty"));
        }
        let unbounded = (-f64::MAX, f64::MAX);
        let params = WongReeceParams {
            pressure: PressureSinkage::Bekker {
                bekker_kc: table.required(row, kc, unbounded)?,
                bekker_kphi: table.required(row, kphi, unbounded)?,
            },
            n: table.required(row, n, unbounded)?,
            cohesion: table.required(row, cohesion, unbounded)?,
            friction_angle: table.required(row, phi, unbounded)?.to_radians(),
            shear_modulus_k: table.required(row, k, unbounded)?,
            theta_m: TEXTBOOK_THETA_M,
            rebound_ratio: 0.0,
            damping_r: None,
            unloading_modulus: None,
            shear_modulus_ky: None,
            bulk_density: match density {
                Some(column) => table.number(row, column, unbounded)?,
                None => None,
            },
            slip_sinkage: None,
        };
        let soil = WongReeceSoil::new(params).map_err(|err| {
            let field = match err.field {
                "bekker_kc" => "bekker_kc_n_per_m_n_plus_1",
                "bekker_kphi" => "bekker_kphi_n_per_m_n_plus_2",
                "cohesion" => "cohesion_pa",
                "friction_angle" => "friction_angle_deg",
                "shear_modulus_k" => "shear_modulus_k_m",
                "bulk_density" => "bulk_density_kg_per_m3",
                other => other,
            };
            table.error(row.0, field, err.to_string())
        })?;
        if soils.insert(soil_name.clone(), soil).is_some() {
            return Err(table.error(row.0, "soil", format!("'{soil_name}' appears twice")));
        }
    }
    Ok(soils)
}

/// The model's values of the three quantities, indexed like
/// [`Quantity::ALL`].
pub type Prediction = [f64; 3];

/// The Wong-Reece prediction of `point` on `soil`: the steady state at the
/// point's load and slip.
pub fn predict(soil: &WongReeceSoil, point: &MeasuredPoint) -> Result<Prediction, SteadyError> {
    let steady =
        Model::WongReece(*soil).point(&point.wheel, Support::Load(point.load), point.slip)?;
    Ok([steady.fx, steady.sinkage, steady.torque])
}

/// One experiment: the points measured with one wheel, soil and load in
/// one source.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// The points' common case-id prefix, cut back to a whole `_`-separated
    /// word (`ding2011_smooth` of `ding2011_smooth_s00`..`_s60`), or
    /// `source:case_id` of the first point where they share none.
    pub name: String,
    /// The points, in file order.
    pub points: Vec<MeasuredPoint>,
}

/// The points grouped into experiments, in the order each first appears.
pub fn experiments(points: &[MeasuredPoint]) -> Vec<Experiment> {
    let mut groups: Vec<Vec<MeasuredPoint>> = Vec::new();
    for point in points {
        let same = |p: &MeasuredPoint| {
            p.source == point.source
                && p.wheel == point.wheel
                && p.soil == point.soil
                && p.load == point.load
        };
        match groups.iter_mut().find(|g| same(&g[0])) {
            Some(group) => group.push(point.clone()),
            None => groups.push(vec![point.clone()]),
        }
    }
    groups
        .into_iter()
        .map(|points| {
            let first = points[0].case_id.as_str();
            let common = points.iter().fold(first.len(), |len, p| {
                first
                    .bytes()
                    .zip(p.case_id.bytes())
                    .take(len)
                    .take_while(|(a, b)| a == b)
                    .count()
            });
            // Back to a whole word: "ding2011_smooth" of "..._s00".."_s60".
            let prefix = &first[..common];
            let prefix = match prefix.rfind('_') {
                Some(k) if common < first.len() && !prefix.ends_with('_') => &prefix[..k],
                _ => prefix,
            }
            .trim_end_matches('_');
            let name = if prefix.is_empty() || points.len() == 1 {
                format!("{}:{}", points[0].source, first)
            } else {
                prefix.to_owned()
            };
            Experiment { name, points }
        })
        .collect()
}

/// RMS and worst error of one quantity over one experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorSummary {
    /// How many points measured the quantity.
    pub count: usize,
    /// sqrt(mean((model - measured)^2)), in the quantity's unit.
    pub rms: f64,
    /// The largest |model - measured|, in the quantity's unit.
    pub worst: f64,
}

impl ErrorSummary {
    /// The summary of `errors` (model - measured); None when empty.
    pub fn of(errors: &[f64]) -> Option<Self> {
        (!errors.is_empty()).then(|| Self {
            count: errors.len(),
            rms: (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt(),
            worst: errors.iter().fold(0.0, |w: f64, e| w.max(e.abs())),
        })
    }
}

/// The model against one experiment: each point's prediction and, per
/// quantity, the error summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The predictions, one per point of the experiment.
    pub predictions: Vec<Prediction>,
    /// Per quantity (indexed like [`Quantity::ALL`]), None where no point
    /// measured it.
    pub summaries: [Option<ErrorSummary>; 3],
}

impl Comparison {
    /// `soil` against `experiment`.
    pub fn new(soil: &WongReeceSoil, experiment: &Experiment) -> Result<Self, SteadyError> {
        let predictions = experiment
            .points
            .iter()
            .map(|p| predict(soil, p))
            .collect::<Result<Vec<_>, _>>()?;
        let summaries = Quantity::ALL.map(|q| {
            let errors: Vec<f64> = experiment
                .points
                .iter()
                .zip(&predictions)
                .filter_map(|(p, model)| p.measured(q).map(|m| model[q.index()] - m))
                .collect();
            ErrorSummary::of(&errors)
        });
        Ok(Self {
            predictions,
            summaries,
        })
    }

    /// The summary of `quantity`.
    pub fn summary(&self, quantity: Quantity) -> Option<ErrorSummary> {
        self.summaries[quantity.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_unquote() {
        assert_eq!(
            split_csv(r#"a,"b, c",,"d ""e""""#).unwrap(),
            ["a", "b, c", "", r#"d "e""#]
        );
        assert_eq!(split_csv(r#"a,"b"#), None);
    }

    #[test]
    fn error_summaries_are_rms_and_worst() {
        let s = ErrorSummary::of(&[3.0, -4.0]).unwrap();
        assert_eq!((s.count, s.worst), (2, 4.0));
        assert!((s.rms - 12.5f64.sqrt()).abs() < 1e-15);
        assert_eq!(ErrorSummary::of(&[]), None);
    }
}
