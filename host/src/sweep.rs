//! `grasp sweep`: re-run the analysis while one value varies (Fig. 28.13 is
//! `--set contact.1.mu` on Example 1 Part 6), as CSV and an SVG line plot.

use std::fmt::Write as _;

use grasp_kernel::exact::ExactVerdict;
use grasp_kernel::{ContactModel, Settings};

use crate::fixture::{Fixture, FixtureError, Source};

/// One step of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The value set.
    pub value: f64,
    /// LP1's d*, when computed.
    pub lp1_d: Option<f64>,
    /// LP2's d*, when computed.
    pub lp2_d: Option<f64>,
    /// Form closure.
    pub form_closure: bool,
    /// Frictional form closure.
    pub frictional_form_closure: bool,
    /// Force closure.
    pub force_closure: bool,
    /// Frictional form closure for the exact cones ([`grasp_kernel::exact`]).
    pub exact: Option<ExactVerdict>,
    /// n_g of the exact verdict's bracket.
    pub exact_generators: Option<usize>,
    /// LP2's d* with the inscribed cone at that n_g.
    pub d_inscribed: Option<f64>,
    /// LP2's d* with the circumscribed cone at that n_g.
    pub d_circumscribed: Option<f64>,
    /// Every quality measure, in the order of [`crate::measures::NAMES`].
    pub measures: Vec<Option<f64>>,
}

/// What `--set` can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    /// `contact.N.mu` (0-based index here).
    Mu(usize),
    /// `contact.N.torsion`.
    Torsion(usize),
    /// `cone.generators` (an integer; any other value is an error).
    Generators,
    /// `cone.characteristic_length`.
    CharacteristicLength,
}

impl Key {
    /// Parses `contact.N.mu`, `contact.N.torsion`, `cone.generators`,
    /// `cone.characteristic_length` (N is 1-based).
    pub fn parse(s: &str) -> Result<Key, String> {
        let parts: Vec<&str> = s.split('.').collect();
        match parts.as_slice() {
            ["contact", n, field] => {
                let i: usize = n
                    .parse()
                    .ok()
                    .filter(|&i| i >= 1)
                    .ok_or_else(|| format!("`{n}` is not a 1-based contact index"))?;
                match *field {
                    "mu" => Ok(Key::Mu(i - 1)),
                    "torsion" => Ok(Key::Torsion(i - 1)),
                    f => Err(format!("contact field `{f}` cannot be swept (mu, torsion)")),
                }
            }
            ["cone", "generators"] => Ok(Key::Generators),
            ["cone", "characteristic_length"] => Ok(Key::CharacteristicLength),
            _ => Err(format!(
                "unknown key `{s}` (contact.N.mu, contact.N.torsion, cone.generators, cone.characteristic_length)"
            )),
        }
    }
}

/// Sets `key` to `value` in a copy of `fx`.
pub fn with_value(fx: &Fixture, key: Key, value: f64) -> Result<Fixture, String> {
    let mut f = fx.clone();
    let n_c = match &f.source {
        Source::Geometry(g) => g.contacts().len(),
        Source::Matrices { contacts, .. } => contacts.len(),
    };
    match key {
        Key::Mu(i) | Key::Torsion(i) if i >= n_c => {
            return Err(format!("contact {} does not exist (n_c = {n_c})", i + 1));
        }
        Key::Mu(i) | Key::Torsion(i) => {
            let mu = matches!(key, Key::Mu(_));
            match &mut f.source {
                Source::Geometry(g) => {
                    let c = &mut g.contacts_mut()[i];
                    if mu { c.mu = value } else { c.torsion = value }
                }
                Source::Matrices { contacts, .. } => {
                    let c = &mut contacts[i];
                    if mu { c.1 = value } else { c.2 = value }
                }
            }
        }
        Key::Generators => {
            if !(value.is_finite() && value >= 3.0) {
                return Err(format!("cone.generators = {value}: must be at least 3"));
            }
            if value.fract() != 0.0 {
                return Err(format!(
                    "cone.generators = {value}: not an integer (choose --from, --to and --steps so every step is a whole number of generators)"
                ));
            }
            f.cone.generators = value as usize;
        }
        Key::CharacteristicLength => f.cone.characteristic_length = value,
    }
    Ok(f)
}

/// A warning for each key whose value cannot change the result: the mu of a
/// frictionless (PwoF) contact, the torsion of a contact that is not SF.
pub fn ineffective(fx: &Fixture, keys: &[Key]) -> Vec<String> {
    let models: Vec<ContactModel> = match &fx.source {
        Source::Geometry(g) => g.contacts().iter().map(|c| c.model).collect(),
        Source::Matrices { contacts, .. } => contacts.iter().map(|c| c.0).collect(),
    };
    let mut out = Vec::new();
    for &k in keys {
        let (i, field, useless) = match k {
            Key::Mu(i) => (i, "mu", models.get(i) == Some(&ContactModel::PwoF)),
            Key::Torsion(i) => (
                i,
                "torsion",
                models.get(i).is_some_and(|&m| m != ContactModel::SF),
            ),
            _ => continue,
        };
        if useless {
            let model = models.get(i).map_or("", |m| m.name());
            out.push(format!(
                "--set contact.{}.{field}: contact {} is {model}, whose {field} cannot change the result; every row will be the same",
                i + 1,
                i + 1
            ));
        }
    }
    out
}

/// The values of a sweep: `steps` points from `from` to `to`, both ends
/// included (`steps = 1`: `from` only).
pub fn values(from: f64, to: f64, steps: usize) -> Vec<f64> {
    match steps {
        0 => Vec::new(),
        1 => vec![from],
        n => (0..n)
            .map(|k| from + (to - from) * k as f64 / (n - 1) as f64)
            .collect(),
    }
}

/// The full analysis of `fx` with every key in `keys` set to `value`.
pub fn analyze_at(
    fx: &Fixture,
    keys: &[Key],
    value: f64,
    settings: &Settings,
) -> Result<crate::report::Report, FixtureError> {
    let mut f = fx.clone();
    for &key in keys {
        f = with_value(&f, key, value).map_err(|m| FixtureError {
            file: fx.file.clone(),
            key: "--set".into(),
            line: None,
            message: m,
        })?;
    }
    crate::pipeline::analyze(&f, settings)
}

/// Runs the sweep, every key in `keys` set to each value in turn.
pub fn run(
    fx: &Fixture,
    keys: &[Key],
    values: &[f64],
    settings: &Settings,
) -> Result<Vec<Row>, FixtureError> {
    let mut rows = Vec::with_capacity(values.len());
    for &v in values {
        let r = analyze_at(fx, keys, v, settings)?;
        let e = r.exact;
        rows.push(Row {
            value: v,
            lp1_d: r.form.d,
            lp2_d: r.force.d_lp2,
            form_closure: r.form.closed,
            frictional_form_closure: r.force.frictional_form_closure,
            force_closure: r.force.closed,
            exact: e.map(|e| e.frictional_form_closure),
            exact_generators: e.and_then(|e| e.generators),
            d_inscribed: e.and_then(|e| e.d_inscribed),
            d_circumscribed: e.and_then(|e| e.d_circumscribed),
            measures: crate::measures::NAMES.map(|n| r.measures.value(n)).to_vec(),
        });
    }
    Ok(rows)
}

/// CSV with the columns documented in docs/fixtures.md ("Sweeps"), then one
/// column per measure in `measures` (names of [`crate::measures::NAMES`]).
pub fn csv(rows: &[Row], measures: &[usize]) -> String {
    let mut out = String::from(
        "value,lp1_d,lp2_d,form_closure,frictional_form_closure,force_closure,\
         exact,exact_generators,d_inscribed,d_circumscribed",
    );
    for &m in measures {
        out.push(',');
        out.push_str(crate::measures::NAMES.get(m).copied().unwrap_or(""));
    }
    out.push('\n');
    let opt = |d: Option<f64>| d.map_or(String::new(), |d| format!("{d}"));
    for r in rows {
        let _ = write!(
            out,
            "{},{},{},{},{},{},{},{},{},{}",
            r.value,
            opt(r.lp1_d),
            opt(r.lp2_d),
            r.form_closure,
            r.frictional_form_closure,
            r.force_closure,
            r.exact.map_or("", |v| v.name()),
            r.exact_generators.map_or(String::new(), |n| n.to_string()),
            opt(r.d_inscribed),
            opt(r.d_circumscribed),
        );
        for &m in measures {
            let _ = write!(out, ",{}", opt(r.measures.get(m).copied().flatten()));
        }
        out.push('\n');
    }
    out
}

/// An SVG line plot of LP1's and LP2's d* against the swept value, and of
/// the quality measures `measures` (indices into [`crate::measures::NAMES`]);
/// each value of `marks` is drawn as a dashed vertical line (the exact-cone
/// thresholds of [`crate::threshold::sweep_thresholds`]).
pub fn svg(
    rows: &[Row],
    key: &str,
    title: &str,
    measures: &[usize],
    marks: &[f64],
) -> Result<String, String> {
    use plotters::prelude::*;
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (720, 440)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (x0, x1) = rows
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
                (a.min(r.value), b.max(r.value))
            });
        let (x0, x1) = if x0 < x1 {
            (x0, x1)
        } else {
            (x0 - 1.0, x0 + 1.0)
        };
        let ymax = rows
            .iter()
            .flat_map(|r| {
                let m = measures
                    .iter()
                    .map(|&k| r.measures.get(k).copied().flatten());
                [r.lp1_d, r.lp2_d].into_iter().chain(m)
            })
            .flatten()
            .filter(|y| y.is_finite())
            .fold(0.0f64, f64::max);
        let ymax = if ymax > 0.0 { ymax * 1.1 } else { 1.0 };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0..ymax)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(key)
            .y_desc(if measures.is_empty() {
                "d*"
            } else {
                "d*, measures"
            })
            .draw()
            .map_err(|e| e.to_string())?;
        let lp2: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| r.lp2_d.map(|d| (r.value, d)))
            .collect();
        if !lp2.is_empty() {
            chart
                .draw_series(LineSeries::new(lp2, BLUE.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label("LP2 d* (frictional form closure)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        }
        let lp1: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| r.lp1_d.map(|d| (r.value, d)))
            .collect();
        if !lp1.is_empty() {
            chart
                .draw_series(LineSeries::new(lp1, RED.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label("LP1 d* (form closure)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        }
        crate::measures::plot_measures(&mut chart, rows, measures)?;
        for (k, &x) in marks.iter().enumerate() {
            let dashes = (0..40).map(|i| {
                let (a, b) = (ymax * i as f64 / 40.0, ymax * (i as f64 + 0.5) / 40.0);
                PathElement::new(vec![(x, a), (x, b)], BLACK.stroke_width(1))
            });
            let series = chart.draw_series(dashes).map_err(|e| e.to_string())?;
            if k == 0 {
                series
                    .label("exact-cone threshold (frictional form closure)")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(buf)
}
