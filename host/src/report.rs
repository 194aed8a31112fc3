//! The analysis of one fixture, as JSON (the keys of docs/report.md) and
//! as readable text. [`crate::pipeline`] computes it; this module only renders.

use grasp_kernel::closure::FormClosure;
use grasp_kernel::exact::ExactClosure;
use grasp_kernel::force::ForceClosure;
use grasp_kernel::subspace::Subspaces;
use grasp_kernel::{Mat, Real, Resist, Space, caps};
use serde_json::{Value, json};

/// Contact forces resisting an external wrench.
pub struct WrenchReport {
    /// The wrench g.
    pub wrench: Vec<f64>,
    /// The normal-force budget used.
    pub budget: f64,
    /// Resisted or not.
    pub status: Resist,
    /// d*, the smallest face slack.
    pub margin: Option<f64>,
    /// Wrench intensities lambda (l).
    pub lambda: Vec<f64>,
    /// Joint loads tau = J^T lambda (n_q).
    pub tau: Vec<f64>,
}

/// Everything computed for one fixture.
pub struct Report {
    /// The fixture.
    pub name: String,
    /// The kernel's scalar: "f64", or "f32" for `grasp analyze --f32` (then
    /// the JSON has the key `precision` and the text a line saying so).
    pub scalar: &'static str,
    /// Spatial or planar.
    pub space: Space,
    /// G, J and the contact blocks.
    pub system: Box<caps::System>,
    /// Complete G~^T and J~ (geometry fixtures only).
    pub complete: Option<(Box<Mat<{ caps::MAT }>>, Box<Mat<{ caps::MAT }>>)>,
    /// Contacts whose tangent was defaulted (1-based).
    pub defaulted_tangents: Vec<usize>,
    /// Ranks, nullities, classes, properties (section 28.4).
    pub subspaces: Subspaces,
    /// Orthonormal bases, each as a list of basis vectors:
    /// (key, vectors) for J, GT, G, JT, G_JT.
    pub bases: Vec<(&'static str, Vec<Vec<f64>>)>,
    /// The Form Closure Test (section 28.5.1), on the fixture's rows.
    pub form: FormClosure,
    /// Wrench rows tested for form closure (1-based), when partial.
    pub rows: Option<Vec<usize>>,
    /// The Approximate Force Closure Test (section 28.5.2).
    pub force: ForceClosure,
    /// Frictional form and force closure for the exact friction cones.
    pub exact: Option<ExactClosure>,
    /// Contact forces for `--wrench`.
    pub wrench: Option<WrenchReport>,
    /// Contact forces of `grasp forces` (the JSON object `forces`).
    pub forces: Option<crate::forces::ForcesReport>,
    /// Grasp quality and stiffness ([`crate::measures`]).
    pub measures: crate::measures::Measures,
    /// The fixture's warnings (legal but suspicious input), each naming the
    /// contact.
    pub warnings: Vec<String>,
}

/// Basis vectors (the columns of `m`).
pub fn columns<const N: usize, R: Real>(m: &Mat<N, R>) -> Vec<Vec<f64>> {
    rows_t(m)
}

/// Rows of a kernel matrix as nested vectors.
pub fn rows<const N: usize>(m: &Mat<N>) -> Vec<Vec<f64>> {
    (0..m.rows()).map(|i| m.row(i).to_vec()).collect()
}

/// Transpose of a kernel matrix as nested vectors.
pub fn rows_t<const N: usize, R: Real>(m: &Mat<N, R>) -> Vec<Vec<f64>> {
    (0..m.cols())
        .map(|j| (0..m.rows()).map(|i| m.get(i, j).to_f64()).collect())
        .collect()
}

impl Report {
    /// The line of a report made by a kernel other than `f64`'s: its scalar
    /// and which decisions are marginal (within the verdict band).
    fn precision_text(&self) -> String {
        let flags = [
            ("ranks", self.subspaces.marginal),
            ("form closure", self.form.marginal),
            ("force closure", self.force.marginal),
        ];
        let marginal: Vec<&str> = flags.iter().filter(|f| f.1).map(|f| f.0).collect();
        let what = if marginal.is_empty() {
            "none".to_string()
        } else {
            marginal.join(", ")
        };
        format!(
            "  scalar: {} kernel (values as computed); marginal (within a factor 16 of the threshold, not resolved at this precision): {}\n",
            self.scalar, what
        )
    }

    /// The form-closure JSON object.
    fn form_json(&self) -> Value {
        let f = &self.form;
        let mut v = json!({
            "closed": f.closed,
            "d": f.d,
            "rank_Gn": f.rank_gn,
            "rows_tested": f.rows,
        });
        if let (Some(r), Some(o)) = (&self.rows, v.as_object_mut()) {
            o.insert("rows".into(), json!(r));
        }
        if let (Some(r), Some(o)) = (f.reason, v.as_object_mut()) {
            o.insert("reason".into(), json!(r.to_string()));
        }
        if let (Some(lp), Some(o)) = (f.lp, v.as_object_mut()) {
            o.insert("pivots".into(), json!(lp.pivots));
        }
        v
    }

    /// The force-closure JSON object.
    fn force_json(&self) -> Value {
        let f = &self.force;
        let mut v = json!({
            "frictional_form_closure": f.frictional_form_closure,
            "d_lp2": f.d_lp2,
            "lp3_d": f.d_lp3,
            "lp3_skipped": f.lp3_skipped,
            "internal_forces_controllable": f.internal_forces_controllable,
            "closed": f.closed,
        });
        if let (Some(r), Some(o)) = (f.reason, v.as_object_mut()) {
            o.insert("reason".into(), json!(r.to_string()));
        }
        if let (Some(e), Some(o)) = (&self.exact, v.as_object_mut()) {
            o.insert(
                "exact".into(),
                json!({
                    "verdict": e.frictional_form_closure.name(),
                    "closed": e.force_closure.name(),
                    "generators": e.generators,
                    "d_inscribed": e.d_inscribed,
                    "d_circumscribed": e.d_circumscribed,
                }),
            );
        }
        v
    }

    /// The JSON object of docs/report.md; `bases` adds the null-space bases.
    pub fn to_json(&self, bases: bool) -> Value {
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
        let sub = &self.subspaces;
        if let Some(obj) = v.as_object_mut() {
            if let Some((gt, jt)) = &self.complete {
                obj.insert("G_tilde_T".into(), json!(rows(gt.as_ref())));
                obj.insert("J_tilde".into(), json!(rows(jt.as_ref())));
            }
            obj.insert(
                "rank".into(),
                json!({ "G": sub.rank.g, "J": sub.rank.j, "GJ": sub.rank.gj, "Gn": self.form.rank_gn }),
            );
            obj.insert(
                "nullity".into(),
                json!({ "J": sub.nullity.j, "GT": sub.nullity.gt, "G": sub.nullity.g,
                        "JT": sub.nullity.jt, "G_JT": sub.nullity.g_jt }),
            );
            let c = sub.classes;
            obj.insert(
                "classes".into(),
                json!({ "redundant": c.redundant, "indeterminate": c.indeterminate,
                        "graspable": c.graspable, "defective": c.defective,
                        "hyperstatic": c.hyperstatic }),
            );
            let p = sub.properties;
            obj.insert(
                "properties".into(),
                json!({ "all_wrenches_possible": p.all_wrenches_possible,
                        "control_all_wrenches": p.control_all_wrenches,
                        "control_internal_forces": p.control_internal_forces }),
            );
            obj.insert(
                "svd".into(),
                json!({ "sweeps": sub.sweeps, "converged": sub.converged }),
            );
            if self.scalar != "f64" {
                obj.insert(
                    "precision".into(),
                    json!({ "scalar": self.scalar, "marginal": {
                        "rank": sub.marginal,
                        "form_closure": self.form.marginal,
                        "force_closure": self.force.marginal } }),
                );
            }
            obj.insert("form_closure".into(), self.form_json());
            obj.insert("force_closure".into(), self.force_json());
            self.measures.insert_json(obj);
            if let Some(w) = &self.wrench {
                obj.insert(
                    "wrench".into(),
                    json!({
                        "g": w.wrench,
                        "budget": w.budget,
                        "status": resist_name(w.status),
                        "margin": w.margin,
                        "lambda": w.lambda,
                        "tau": w.tau,
                    }),
                );
            }
            if let Some(f) = &self.forces {
                obj.insert("forces".into(), f.to_json());
            }
            if !self.warnings.is_empty() {
                obj.insert("warnings".into(), json!(self.warnings));
            }
            if bases {
                let b: serde_json::Map<String, Value> = self
                    .bases
                    .iter()
                    .map(|(k, v)| (k.to_string(), json!(v)))
                    .collect();
                obj.insert("bases".into(), Value::Object(b));
            }
        }
        v
    }

    /// Names of the classes that hold.
    pub fn class_names(&self) -> Vec<&'static str> {
        let c = self.subspaces.classes;
        [
            ("redundant", c.redundant),
            ("indeterminate", c.indeterminate),
            ("graspable", c.graspable),
            ("defective", c.defective),
            ("hyperstatic", c.hyperstatic),
        ]
        .into_iter()
        .filter(|(_, b)| *b)
        .map(|(n, _)| n)
        .collect()
    }

    /// A readable report; `bases` adds the null-space bases.
    pub fn to_text(&self, bases: bool) -> String {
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
        if self.scalar != "f64" {
            out.push_str(&self.precision_text());
        }
        if !self.defaulted_tangents.is_empty() {
            out.push_str(&format!(
                "  tangent defaulted at contacts {:?} (t = e_k x n, e_k the axis least aligned with n)\n",
                self.defaulted_tangents
            ));
        }
        out.push_str("\nG =\n");
        out.push_str(&matrix_text(&rows(&s.g)));
        out.push_str("\nJ =\n");
        if s.n_q() == 0 {
            out.push_str("  (no joints)\n");
        } else {
            out.push_str(&matrix_text(&rows(&s.j)));
        }
        let sub = &self.subspaces;
        out.push_str(&format!(
            "\nrank: G = {}, J = {}, GJ = {}\n",
            sub.rank.g, sub.rank.j, sub.rank.gj
        ));
        out.push_str(&format!(
            "dim N(J) = {}, N(G^T) = {}, N(G) = {}, N(J^T) = {}, N(G) ∩ N(J^T) = {}\n",
            sub.nullity.j, sub.nullity.gt, sub.nullity.g, sub.nullity.jt, sub.nullity.g_jt
        ));
        let names = self.class_names();
        out.push_str(&format!(
            "classes: {}\n",
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        ));
        let p = sub.properties;
        out.push_str(&format!(
            "all wrenches possible (rank G = n_nu): {}\ncontrol all wrenches (rank GJ = n_nu): {}\ncontrol all internal forces (N(G) ∩ N(J^T) = 0): {}\n",
            crate::verdicts::yn(p.all_wrenches_possible),
            crate::verdicts::yn(p.control_all_wrenches),
            crate::verdicts::yn(p.control_internal_forces)
        ));
        out.push_str(&crate::verdicts::text(self));
        out.push_str(&self.measures.to_text());
        if let Some(w) = &self.wrench {
            out.push_str(&format!(
                "\nexternal wrench g = {:?}, normal-force budget {}\n  {} (margin d* = {})\n",
                w.wrench,
                w.budget,
                resist_name(w.status),
                w.margin.map_or("none".into(), |d| format!("{d:.6}"))
            ));
            out.push_str(&format!(
                "  lambda = {:?}\n  tau = J^T lambda = {:?}\n",
                round(&w.lambda),
                round(&w.tau)
            ));
        }
        if bases {
            for (k, v) in &self.bases {
                out.push_str(&format!(
                    "\nbasis of N({k}) ({} vectors, as rows):\n",
                    v.len()
                ));
                out.push_str(&matrix_text(v));
            }
        }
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

/// Name of a resist status.
pub fn resist_name(r: Resist) -> String {
    match r {
        Resist::Resisted => "resisted".into(),
        Resist::CannotResist => "cannot resist".into(),
        Resist::Solver(s) => format!("solver stopped: {s}"),
        Resist::Inaccurate => "no verdict: the LP's point failed the independent check".into(),
    }
}

/// Rounded to 6 decimals for text (and -0 shown as 0).
pub(crate) fn round(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| (x * 1e6).round() / 1e6 + 0.0).collect()
}
