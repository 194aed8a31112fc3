//! The analysis of one fixture, as JSON (the keys of SPEC.md section 4) and
//! as readable text.

use grasp_kernel::{Mat, Settings, Space, caps};
use serde_json::{Value, json};

use crate::fixture::{Fixture, FixtureError, Source};

/// Everything computed for one fixture.
pub struct Report {
    /// The fixture.
    pub name: String,
    /// Spatial or planar.
    pub space: Space,
    /// G, J and the contact blocks.
    pub system: Box<caps::System>,
    /// Complete G~^T and J~ (geometry fixtures only).
    pub complete: Option<(Box<Mat<{ caps::MAT }>>, Box<Mat<{ caps::MAT }>>)>,
    /// Contacts whose tangent was defaulted (1-based).
    pub defaulted_tangents: Vec<usize>,
}

/// Rows of a kernel matrix as nested vectors.
pub fn rows<const N: usize>(m: &Mat<N>) -> Vec<Vec<f64>> {
    (0..m.rows()).map(|i| m.row(i).to_vec()).collect()
}

/// Transpose of a kernel matrix as nested vectors.
pub fn rows_t<const N: usize>(m: &Mat<N>) -> Vec<Vec<f64>> {
    (0..m.cols())
        .map(|j| (0..m.rows()).map(|i| m.get(i, j)).collect())
        .collect()
}

impl Report {
    /// Runs every analysis the kernel offers on `fx`.
    pub fn analyze(fx: &Fixture, settings: &Settings) -> Result<Report, FixtureError> {
        let system = fx.system(settings)?;
        let complete = match &fx.source {
            Source::Geometry(g) => {
                let mut gt = Box::new(Mat::new());
                let mut jt = Box::new(Mat::new());
                g.complete_grasp_matrix_t(settings, &mut gt)
                    .map_err(|e| fx.kernel_error(&e))?;
                g.complete_hand_jacobian(settings, &mut jt)
                    .map_err(|e| fx.kernel_error(&e))?;
                Some((gt, jt))
            }
            Source::Matrices { .. } => None,
        };
        let defaulted_tangents = system
            .blocks()
            .iter()
            .enumerate()
            .filter(|(_, b)| b.tangent_defaulted && fx.space == Space::Spatial && b.len > 1)
            .map(|(i, _)| i + 1)
            .collect();
        Ok(Report {
            name: fx.name.clone(),
            space: fx.space,
            system,
            complete,
            defaulted_tangents,
        })
    }

    /// The JSON object of SPEC.md section 4 (keys not yet computed are omitted).
    pub fn to_json(&self) -> Value {
        let s = &self.system;
        let mut v = json!({
            "name": self.name,
            "space": match self.space { Space::Spatial => "spatial", Space::Planar => "planar" },
            "dims": { "n_nu": s.n_nu(), "n_c": s.n_c(), "l": s.l(), "n_q": s.n_q() },
            "G": rows(&s.g),
            "J": rows(&s.j),
            "contacts": s.blocks().iter().enumerate().map(|(i, b)| json!({
                "index": i + 1,
                "model": b.model.name(),
                "mu": b.mu,
                "torsion": b.torsion,
                "columns": [b.offset + 1, b.offset + b.len],
                "tangent_defaulted": self.defaulted_tangents.contains(&(i + 1)),
            })).collect::<Vec<_>>(),
        });
        if let (Some((gt, jt)), Some(obj)) = (&self.complete, v.as_object_mut()) {
            obj.insert("G_tilde_T".into(), json!(rows(gt.as_ref())));
            obj.insert("J_tilde".into(), json!(rows(jt.as_ref())));
        }
        v
    }

    /// A readable report.
    pub fn to_text(&self) -> String {
        let s = &self.system;
        let mut out = String::new();
        out.push_str(&format!(
            "{} ({})\n  n_nu = {}, n_c = {}, l = {}, n_q = {}\n",
            self.name,
            match self.space {
                Space::Spatial => "spatial",
                Space::Planar => "planar",
            },
            s.n_nu(),
            s.n_c(),
            s.l(),
            s.n_q()
        ));
        let models: Vec<&str> = s.blocks().iter().map(|b| b.model.name()).collect();
        out.push_str(&format!("  contact models: {}\n", models.join(", ")));
        if !self.defaulted_tangents.is_empty() {
            out.push_str(&format!(
                "  tangent defaulted at contacts {:?} (t = e_k x n, e_k the axis least aligned with n)\n",
                self.defaulted_tangents
            ));
        }
        out.push_str("\nG =\n");
        out.push_str(&matrix_text(&rows(&s.g)));
        out.push_str("\nJ =\n");
        out.push_str(&matrix_text(&rows(&s.j)));
        out
    }
}

/// Fixed-width text of a matrix.
pub fn matrix_text(m: &[Vec<f64>]) -> String {
    let mut out = String::new();
    for r in m {
        out.push_str("  [");
        for (k, x) in r.iter().enumerate() {
            if k > 0 {
                out.push(' ');
            }
            let x = if x.abs() < 5e-13 { 0.0 } else { *x };
            out.push_str(&format!("{x:8.4}"));
        }
        out.push_str(" ]\n");
    }
    if m.is_empty() {
        out.push_str("  (empty)\n");
    }
    out
}
