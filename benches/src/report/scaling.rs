//! The scaling sweeps: criterion's medians over contacts and joints, their
//! power-law fits, `scaling.csv` and the plot.

use std::fmt::Write as _;

use super::{median, time};
use crate::{
    SCALING_CONTACTS, SCALING_JOINTS, SCALING_JOINTS_CONTACTS, SCALING_JOINTS_PER_CONTACT,
};

/// A power-law fit t = a n^b of one scaling series.
#[derive(Debug, Clone)]
pub struct Fit {
    /// `contacts` or `joints`.
    pub sweep: &'static str,
    /// Stage (`full`, `lp1`, `lp2`, `subspaces`).
    pub stage: &'static str,
    /// Exponent b over the whole sweep.
    pub exponent: f64,
    /// Exponent over the upper half of the sweep (n >= the middle value).
    pub exponent_upper: f64,
    /// (n, median ns) points.
    pub points: Vec<(f64, f64)>,
}

impl Fit {
    /// One sentence for the README.
    pub fn sentence(&self) -> String {
        let (lo, hi) = (
            self.points.first().map_or(0.0, |p| p.0),
            self.points.last().map_or(0.0, |p| p.0),
        );
        let (t0, t1) = (
            self.points.first().map_or(0.0, |p| p.1),
            self.points.last().map_or(0.0, |p| p.1),
        );
        let var = if self.sweep == "contacts" {
            "n_c"
        } else {
            "n_q"
        };
        format!(
            "{} vs {var}: t ~ {var}^{:.2} over {lo}..{hi} (^{:.2} over the upper half); {} at {lo}, {} at {hi}",
            self.stage,
            self.exponent,
            self.exponent_upper,
            time(t0),
            time(t1)
        )
    }
}

/// Least-squares slope of ln t against ln n.
pub fn exponent(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    if points.len() < 2 {
        return f64::NAN;
    }
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0.ln(), b + p.1.ln()));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), p| {
        let dx = p.0.ln() - mx;
        (a + dx * (p.1.ln() - my), b + dx * dx)
    });
    num / den
}

const SWEEPS: &[(&str, &str, &[&str])] = &[
    ("contacts", "scaling_contacts", &["full", "lp1", "lp2"]),
    ("joints", "scaling_joints", &["full", "subspaces"]),
];

fn sweep_values(sweep: &str) -> Vec<usize> {
    if sweep == "contacts" {
        SCALING_CONTACTS.collect()
    } else {
        SCALING_JOINTS.to_vec()
    }
}

/// Reads the scaling medians, writes `OUT/scaling.csv` and `OUT/scaling.svg`,
/// and returns the fits.
pub fn scaling(target: &str, out: &str) -> Result<Vec<Fit>, String> {
    let mut csv = String::from("sweep,stage,n_c,n_q,median_ns\n");
    let mut fits = Vec::new();
    for &(sweep, group, stages) in SWEEPS {
        for &stage in stages {
            let mut points = Vec::new();
            for n in sweep_values(sweep) {
                let Some(t) = median(target, group, stage, &n.to_string()) else {
                    continue;
                };
                let (n_c, n_q) = if sweep == "contacts" {
                    (n, SCALING_JOINTS_PER_CONTACT * n)
                } else {
                    (SCALING_JOINTS_CONTACTS, n)
                };
                let _ = writeln!(csv, "{sweep},{stage},{n_c},{n_q},{t:.1}");
                points.push((n as f64, t));
            }
            if points.is_empty() {
                return Err(format!(
                    "no criterion results for {group}/{stage} under {target}/criterion: run `cargo bench -p grasp-benches --bench kernel` first"
                ));
            }
            let mid = points.get(points.len() / 2).map_or(0.0, |p| p.0);
            let upper: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.0 >= mid).collect();
            fits.push(Fit {
                sweep,
                stage,
                exponent: exponent(&points),
                exponent_upper: exponent(&upper),
                points,
            });
        }
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{out}: {e}"))?;
    let write = |name: &str, text: &str| {
        std::fs::write(format!("{out}/{name}"), text).map_err(|e| format!("{out}/{name}: {e}"))
    };
    write("scaling.csv", &csv)?;
    write("scaling.svg", &svg(&fits)?)?;
    Ok(fits)
}

fn svg(fits: &[Fit]) -> Result<String, String> {
    use plotters::prelude::*;
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (1100, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let panels = root.split_evenly((1, 2));
        let colours = [RED, BLUE, RGBColor(0, 150, 0)];
        for (panel, &(sweep, _, _)) in panels.iter().zip(SWEEPS) {
            let series: Vec<&Fit> = fits.iter().filter(|f| f.sweep == sweep).collect();
            let all = series.iter().flat_map(|f| f.points.iter());
            let (x0, x1, y0, y1) = all.fold(
                (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64),
                |(a, b, c, d), p| (a.min(p.0), b.max(p.0), c.min(p.1), d.max(p.1)),
            );
            let (y0, y1) = (y0 / 1e3 * 0.8, y1 / 1e3 * 1.25);
            let title = if sweep == "contacts" {
                format!("median time vs contacts (HF, n_q = {SCALING_JOINTS_PER_CONTACT} n_c)")
            } else {
                format!("median time vs joints ({SCALING_JOINTS_CONTACTS} HF contacts)")
            };
            let mut chart = ChartBuilder::on(panel)
                .caption(title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(64)
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(if sweep == "contacts" { "n_c" } else { "n_q" })
                .y_desc("median, microseconds")
                .draw()
                .map_err(|e| err(&e))?;
            for (f, colour) in series.iter().zip(colours.iter().cycle()) {
                let pts: Vec<(f64, f64)> = f.points.iter().map(|p| (p.0, p.1 / 1e3)).collect();
                let c = *colour;
                chart
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                    .map_err(|e| err(&e))?
                    .label(format!("{} (slope {:.2})", f.stage, f.exponent))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                    .map_err(|e| err(&e))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(buf)
}
