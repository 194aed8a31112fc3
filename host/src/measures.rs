//! The grasp-quality part of a report: the kernel's indices of G and H_O
//! ([`grasp_kernel::quality::measures`]), the Ferrari–Canny measures
//! ([`crate::quality`]) and the grasp stiffness ([`crate::stiffness`]), as
//! the JSON keys `quality` and `stiffness` and as text.

use grasp_kernel::cone::ConeSettings;
use grasp_kernel::quality::{CapsQualityWorkspace, Quality, quality};
use grasp_kernel::subspace::Ranks;
use grasp_kernel::{Error, Settings, caps};
use serde_json::{Map, Value, json};

use crate::quality::{FerrariCanny, ferrari_canny};
use crate::stiffness::{StiffnessReport, StiffnessSpec, stiffness};

/// Every quality measure of one grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct Measures {
    /// sigma_min(G), isotropy, ellipsoid volume, sigma_min(H_O), uniformity.
    pub indices: Quality,
    /// epsilon_l1, epsilon_linf, gws_volume.
    pub ferrari_canny: FerrariCanny,
    /// K (and J_S with synergies).
    pub stiffness: StiffnessReport,
}

/// The names of the measures, in the order of the JSON `quality` object;
/// `sweep --measure` accepts these.
pub const NAMES: [&str; 8] = [
    "sigma_min_G",
    "isotropy_G",
    "ellipsoid_volume",
    "sigma_min_HO",
    "uniformity_HO",
    "epsilon_l1",
    "epsilon_linf",
    "gws_volume",
];

impl Measures {
    /// Computes every measure of `sys`, with `ranks` from the subspace
    /// analysis of the same system.
    pub fn compute(
        sys: &caps::System,
        ranks: &Ranks,
        cone: &ConeSettings,
        spec: Option<&StiffnessSpec>,
        settings: &Settings,
    ) -> Result<Measures, Error> {
        let mut ws = Box::new(CapsQualityWorkspace::new());
        Ok(Measures {
            indices: quality(sys, ranks, settings, &mut ws)?,
            ferrari_canny: ferrari_canny(sys, cone)?,
            stiffness: stiffness(spec, sys, settings)?,
        })
    }

    /// The value of measure `name` (one of [`NAMES`]); None when it was
    /// not computed or the name is unknown. Infinity is returned as is.
    pub fn value(&self, name: &str) -> Option<f64> {
        let q = &self.indices;
        let fc = &self.ferrari_canny;
        match name {
            "sigma_min_G" => Some(q.sigma_min_g),
            "isotropy_G" => Some(q.isotropy_g),
            "ellipsoid_volume" => Some(q.ellipsoid_volume),
            "sigma_min_HO" => Some(q.sigma_min_ho),
            "uniformity_HO" => Some(q.uniformity_ho),
            "epsilon_l1" => fc.epsilon_l1,
            "epsilon_linf" => fc.epsilon_linf,
            "gws_volume" => fc.gws_volume,
            _ => None,
        }
    }

    /// Why a measure is 0, infinite or not computed: (key, reason).
    pub fn reasons(&self) -> Vec<(&'static str, String)> {
        let mut r = Vec::new();
        if self.indices.uniformity_ho.is_infinite() {
            r.push((
                "uniformity_HO",
                "infinite: rank(GJ) < n_nu, so ellipsoid_volume = sigma_min_HO = 0".to_string(),
            ));
        }
        r.extend(self.ferrari_canny.reasons.iter().cloned());
        r
    }

    /// Adds the `quality` and `stiffness` keys to a report's JSON object.
    /// JSON has no infinity: an infinite uniformity (rank(GJ) < n_nu) is
    /// null, as is a value not computed, each with its reason in
    /// `quality.reasons`.
    pub fn insert_json(&self, obj: &mut Map<String, Value>) {
        let mut q = Map::new();
        for name in NAMES {
            let v = match self.value(name) {
                Some(x) if x.is_finite() => json!(x),
                _ => Value::Null,
            };
            q.insert(name.to_string(), v);
        }
        let reasons = self.reasons();
        if !reasons.is_empty() {
            let r: Map<String, Value> = reasons
                .into_iter()
                .map(|(k, v)| (k.to_string(), json!(v)))
                .collect();
            q.insert("reasons".into(), Value::Object(r));
        }
        obj.insert("quality".into(), Value::Object(q));
        let s = &self.stiffness;
        let mut st = Map::new();
        st.insert("K".into(), json!(s.k));
        st.insert("source".into(), json!(s.source));
        if let Some(js) = &s.j_s {
            st.insert("J_S".into(), json!(js));
        }
        if let Some((rj, rgj)) = s.synergy_ranks {
            st.insert("rank".into(), json!({ "J_S": rj, "GJ_S": rgj }));
        }
        obj.insert("stiffness".into(), Value::Object(st));
    }

    /// The measures as report text.
    pub fn to_text(&self) -> String {
        let mut out = String::from("\ngrasp quality:\n");
        for name in NAMES {
            let v = self
                .value(name)
                .map_or("not computed".to_string(), |x| format!("{x:.6e}"));
            out.push_str(&format!("  {name:<17} {v}\n"));
        }
        for (k, r) in &self.reasons() {
            out.push_str(&format!("  ({k}: {r})\n"));
        }
        out.push_str(&format!(
            "grasp stiffness K ({}):\n{}",
            self.stiffness.source,
            crate::report::matrix_text(&self.stiffness.k)
        ));
        if let Some((rj, rgj)) = self.stiffness.synergy_ranks {
            out.push_str(&format!(
                "synergy Jacobian J_S = J S: rank(J_S) = {rj}, rank(G J_S) = {rgj}\n"
            ));
        }
        out
    }
}

/// The positions in [`NAMES`] of `names` (for `sweep --measure`).
pub fn indices(names: &[String]) -> Result<Vec<usize>, String> {
    names
        .iter()
        .map(|n| {
            NAMES
                .iter()
                .position(|m| m == n)
                .ok_or_else(|| format!("unknown measure `{n}` ({})", NAMES.join(", ")))
        })
        .collect()
}

/// Draws one line per measure in `measures` on a sweep's chart (finite
/// values only: an infinite uniformity or a value not computed leaves a gap).
pub fn plot_measures<DB: plotters::prelude::DrawingBackend>(
    chart: &mut plotters::prelude::ChartContext<
        '_,
        DB,
        plotters::prelude::Cartesian2d<
            plotters::coord::types::RangedCoordf64,
            plotters::coord::types::RangedCoordf64,
        >,
    >,
    rows: &[crate::sweep::Row],
    measures: &[usize],
) -> Result<(), String> {
    use plotters::prelude::*;
    let colours = [GREEN, MAGENTA, CYAN, BLACK, RGBColor(230, 140, 0)];
    for (n, &m) in measures.iter().enumerate() {
        let colour = colours.get(n % colours.len()).copied().unwrap_or(BLACK);
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| {
                r.measures
                    .get(m)
                    .copied()
                    .flatten()
                    .filter(|y| y.is_finite())
                    .map(|y| (r.value, y))
            })
            .collect();
        let name = NAMES.get(m).copied().unwrap_or("");
        chart
            .draw_series(LineSeries::new(points, colour.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    Ok(())
}

/// A measure as a table cell: 4 significant digits, `inf`, or `–` when not
/// computed.
fn cell(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(x) if x.is_infinite() => "inf".into(),
        Some(0.0) => "0".into(),
        Some(x) if (1e-3..1e4).contains(&x.abs()) => format!("{x:.4}"),
        Some(x) => format!("{x:.3e}"),
    }
}

/// `grasp quality`: one Markdown row of the eight measures per fixture.
pub fn markdown(
    fixtures: &[crate::fixture::Fixture],
    settings: &Settings,
) -> Result<String, crate::fixture::FixtureError> {
    let mut out = format!("| fixture | {} |\n|---|", NAMES.join(" | "));
    out.push_str(&"---|".repeat(NAMES.len()));
    out.push('\n');
    for fx in fixtures {
        let r = crate::pipeline::analyze(fx, settings)?;
        let cells: Vec<String> = NAMES.iter().map(|n| cell(r.measures.value(n))).collect();
        out.push_str(&format!("| {} | {} |\n", fx.name, cells.join(" | ")));
    }
    Ok(out)
}
