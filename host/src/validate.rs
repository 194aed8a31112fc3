//! `grasp validate`: every fixture's `[expect]` table, computed vs published.

use crate::fixture::{Expect, Fixture};
use crate::report::{Report, rows, rows_t};

/// One published value checked against the computed one.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Fixture name.
    pub fixture: String,
    /// What is compared (`rank.G`, `G^T`, `classes`...).
    pub quantity: String,
    /// Published value, as text.
    pub published: String,
    /// Computed value, as text.
    pub computed: String,
    /// Agreement.
    pub ok: bool,
}

/// A matrix as rows.
type Rows = Vec<Vec<f64>>;

/// Largest entry-wise difference, or None when shapes differ.
fn max_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> Option<f64> {
    if a.len() != b.len() || a.iter().zip(b).any(|(x, y)| x.len() != y.len()) {
        return None;
    }
    Some(
        a.iter()
            .zip(b)
            .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
            .fold(0.0, f64::max),
    )
}

fn shape(m: &[Vec<f64>]) -> String {
    format!("{} x {}", m.len(), m.first().map_or(0, |r| r.len()))
}

/// The checks of one fixture, as they are made.
struct Sink {
    fixture: String,
    out: Vec<Check>,
}

impl Sink {
    fn push(&mut self, quantity: impl Into<String>, published: String, computed: String, ok: bool) {
        self.out.push(Check {
            fixture: self.fixture.clone(),
            quantity: quantity.into(),
            published,
            computed,
            ok,
        });
    }

    /// One check per published `prefix.KEY`: the computed value `lookup(KEY)`
    /// (an unknown key fails).
    fn keyed<T: PartialEq + Copy + std::fmt::Display>(
        &mut self,
        prefix: &str,
        published: &std::collections::BTreeMap<String, T>,
        lookup: impl Fn(&str) -> Option<T>,
    ) {
        for (k, &v) in published {
            let (computed, ok) =
                lookup(k).map_or(("unknown key".into(), false), |c| (c.to_string(), c == v));
            self.push(format!("{prefix}.{k}"), v.to_string(), computed, ok);
        }
    }
}

/// Runs every check of one fixture's `[expect]` against its report.
pub fn checks(fx: &Fixture, report: &Report) -> Vec<Check> {
    let Some(expect) = &fx.expect else {
        return Vec::new();
    };
    let mut sink = Sink {
        fixture: fx.name.clone(),
        out: Vec::new(),
    };
    checks_matrices(expect, report, &mut sink);
    checks_subspaces(expect, report, &mut sink);
    checks_closure(expect, report, &mut sink);
    checks_bases(expect, report, &mut sink);
    sink.out
}

/// Dimensions and the matrices G, J, G~^T, J~ (and transposes).
fn checks_matrices(expect: &Expect, report: &Report, sink: &mut Sink) {
    let s = &report.system;
    if let Some(d) = expect.dims {
        for (k, e, c) in [
            ("dims.n_nu", d.n_nu, s.n_nu()),
            ("dims.n_c", d.n_c, s.n_c()),
            ("dims.l", d.l, s.l()),
            ("dims.n_q", d.n_q, s.n_q()),
        ] {
            if let Some(e) = e {
                sink.push(k, e.to_string(), c.to_string(), e == c);
            }
        }
    }
    let tol = expect.matrix_tol.unwrap_or(1e-9);
    let complete = report
        .complete
        .as_ref()
        .map(|(gt, jt)| (rows(gt.as_ref()), rows(jt.as_ref())));
    let matrices: [(&str, &Option<Rows>, Option<Rows>); 6] = [
        ("G", &expect.G, Some(rows(&s.g))),
        ("G^T", &expect.GT, Some(rows_t(&s.g))),
        ("J", &expect.J, Some(rows(&s.j))),
        ("J^T", &expect.JT, Some(rows_t(&s.j))),
        (
            "G~^T",
            &expect.G_tilde_T,
            complete.as_ref().map(|c| c.0.clone()),
        ),
        (
            "J~",
            &expect.J_tilde,
            complete.as_ref().map(|c| c.1.clone()),
        ),
    ];
    for (name, published, computed) in matrices {
        let Some(p) = published else { continue };
        match computed {
            None => sink.push(
                name,
                shape(p),
                "not available (explicit matrices)".into(),
                false,
            ),
            Some(c) => match max_diff(p, &c) {
                Some(d) => sink.push(
                    name,
                    format!("{} printed", shape(p)),
                    format!("max |diff| = {d:.1e}"),
                    d <= tol,
                ),
                None => sink.push(name, shape(p), shape(&c), false),
            },
        }
    }
}

/// Ranks, nullities, classes and properties (section 28.4).
fn checks_subspaces(expect: &Expect, report: &Report, sink: &mut Sink) {
    let sub = &report.subspaces;
    if let Some(r) = &expect.rank {
        sink.keyed("rank", r, |k| match k {
            "G" => Some(sub.rank.g),
            "J" => Some(sub.rank.j),
            "GJ" => Some(sub.rank.gj),
            _ => None,
        });
    }
    if let Some(r) = &expect.nullity {
        let n = sub.nullity;
        sink.keyed("nullity", r, |k| match k {
            "J" => Some(n.j),
            "GT" => Some(n.gt),
            "G" => Some(n.g),
            "JT" => Some(n.jt),
            "G_JT" => Some(n.g_jt),
            _ => None,
        });
    }
    if let Some(cl) = &expect.classes {
        let mut published: Vec<String> = cl.clone();
        published.sort();
        let mut computed: Vec<String> =
            report.class_names().iter().map(|s| s.to_string()).collect();
        computed.sort();
        let ok = published == computed;
        let show = |v: &[String]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                v.join(", ")
            }
        };
        sink.push("classes", show(&published), show(&computed), ok);
    }
    if let Some(p) = &expect.properties {
        let q = sub.properties;
        sink.keyed("properties", p, |k| match k {
            "all_wrenches_possible" => Some(q.all_wrenches_possible),
            "control_all_wrenches" => Some(q.control_all_wrenches),
            "control_internal_forces" => Some(q.control_internal_forces),
            _ => None,
        });
    }
}

/// The closure verdicts, the exact cones' decision and LP1's d*.
fn checks_closure(expect: &Expect, report: &Report, sink: &mut Sink) {
    for (k, published, computed) in [
        ("form_closure", expect.form_closure, report.form.closed),
        (
            "frictional_form_closure",
            expect.frictional_form_closure,
            report.force.frictional_form_closure,
        ),
        ("force_closure", expect.force_closure, report.force.closed),
    ] {
        if let Some(p) = published {
            sink.push(k, p.to_string(), computed.to_string(), p == computed);
        }
    }
    let closure_expected =
        expect.frictional_form_closure.is_some() || expect.force_closure.is_some();
    if let Some(e) = report.exact.as_ref().filter(|_| closure_expected) {
        // Where a closure verdict is published, the exact cones' must be
        // decided (the bracket's target).
        let n_g = e
            .generators
            .map_or("no LP".to_string(), |n| format!("n_g = {n}"));
        sink.push(
            "exact",
            "decided".into(),
            format!("{} ({n_g})", e.frictional_form_closure),
            e.frictional_form_closure != grasp_kernel::exact::ExactVerdict::Undecided,
        );
    }
    if let Some(e) = expect.form_closure_d {
        let (computed, ok) = match report.form.d {
            Some(d) => (format!("{d:.12}"), (d - e).abs() <= 1e-9),
            None => ("not computed".to_string(), false),
        };
        sink.push("form_closure.d", format!("{e}"), computed, ok);
    }
}

/// The published null-space bases, compared as subspaces.
fn checks_bases(expect: &Expect, report: &Report, sink: &mut Sink) {
    let Some(b) = &expect.basis else { return };
    for (k, basis) in b {
        let computed = report.bases.iter().find(|(n, _)| n == k).map(|(_, v)| v);
        let Some(computed) = computed else {
            sink.push(
                format!("N({k})"),
                "basis".into(),
                "unknown key".into(),
                false,
            );
            continue;
        };
        let tol = basis.tol.unwrap_or(0.01);
        match basis_distance(&basis.vectors, computed) {
            Ok(d) => {
                // Each published entry is within `tol` of the exact one, so the
                // published vectors are within tol * sqrt(len) of the subspace.
                let len = basis.vectors.first().map_or(0, |v| v.len()) as f64;
                let bound = tol * len.sqrt();
                sink.push(
                    format!("N({k}) subspace"),
                    format!("{} vector(s) ±{tol:e}", basis.vectors.len()),
                    format!("distance {d:.1e} (bound {bound:.1e})"),
                    d <= bound,
                )
            }
            Err(e) => sink.push(format!("N({k}) subspace"), "basis".into(), e, false),
        }
    }
}

/// The longest basis vector `validate` compares: a contact-force vector in
/// R^{6 n_c} at the shipped capacity (the joint space R^{n_q} is shorter).
const BASIS_LEN: usize = {
    let forces = 6 * grasp_kernel::caps::CONTACTS;
    if forces > grasp_kernel::caps::JOINTS {
        forces
    } else {
        grasp_kernel::caps::JOINTS
    }
};
/// Entries of the largest basis: BASIS_LEN vectors of length BASIS_LEN.
const BASIS_ENTRIES: usize = BASIS_LEN * BASIS_LEN;
/// `subspace_distance`'s scratch for two such bases: (k_a + k_b + 1) rows
/// of the vectors' length.
const SCRATCH_ENTRIES: usize = (2 * BASIS_LEN + 1) * BASIS_LEN;

/// Subspace distance (sin of the largest principal angle, see
/// `grasp_kernel::subspace::subspace_distance`) between published vectors
/// and computed basis vectors. Sized for any basis of a grasp at the shipped
/// capacity (a complete basis of R^{6 n_c}); larger input is an error.
fn basis_distance(published: &[Vec<f64>], computed: &[Vec<f64>]) -> Result<f64, String> {
    let len = published.first().map_or(0, |v| v.len());
    let to_mat = |vs: &[Vec<f64>]| -> Result<Box<grasp_kernel::Mat<BASIS_ENTRIES>>, String> {
        let mut m = Box::new(grasp_kernel::Mat::<BASIS_ENTRIES>::new());
        m.reshape(len, vs.len()).map_err(|e| e.to_string())?;
        for (c, v) in vs.iter().enumerate() {
            if v.len() != len {
                return Err(format!("vector of length {}, expected {len}", v.len()));
            }
            for (r, &x) in v.iter().enumerate() {
                m.set(r, c, x);
            }
        }
        Ok(m)
    };
    let a = to_mat(published)?;
    let b = to_mat(computed)?;
    let mut scratch = Box::new(grasp_kernel::Mat::<SCRATCH_ENTRIES>::new());
    grasp_kernel::subspace::subspace_distance(
        a.as_ref(),
        b.as_ref(),
        &grasp_kernel::Settings::DEFAULT,
        scratch.as_mut(),
    )
    .map_err(|e| e.to_string())
}

/// Text table of checks.
pub fn table(checks: &[Check]) -> String {
    let w0 = checks
        .iter()
        .map(|c| c.fixture.len())
        .max()
        .unwrap_or(7)
        .max(7);
    let w1 = checks
        .iter()
        .map(|c| c.quantity.len())
        .max()
        .unwrap_or(8)
        .max(8);
    let w2 = checks
        .iter()
        .map(|c| c.published.len())
        .max()
        .unwrap_or(9)
        .max(9);
    let w3 = checks
        .iter()
        .map(|c| c.computed.len())
        .max()
        .unwrap_or(8)
        .max(8);
    let mut out = format!(
        "{:w0$}  {:w1$}  {:w2$}  {:w3$}  result\n",
        "fixture", "quantity", "published", "computed"
    );
    for c in checks {
        out.push_str(&format!(
            "{:w0$}  {:w1$}  {:w2$}  {:w3$}  {}\n",
            c.fixture,
            c.quantity,
            c.published,
            c.computed,
            if c.ok { "ok" } else { "MISMATCH" }
        ));
    }
    out
}

/// Markdown table of checks, one row per fixture: what was compared and the
/// result (`cargo run --release -p grasp-host -- validate --markdown`).
pub fn markdown(checks: &[Check]) -> String {
    let mut out =
        String::from("| fixture | checks | quantities compared | result |\n|---|---|---|---|\n");
    let mut names: Vec<&str> = checks.iter().map(|c| c.fixture.as_str()).collect();
    names.dedup();
    for name in names {
        let mine: Vec<&Check> = checks.iter().filter(|c| c.fixture == name).collect();
        let bad = mine.iter().filter(|c| !c.ok).count();
        let mut kinds: Vec<String> = Vec::new();
        for c in &mine {
            let k = c
                .quantity
                .split('.')
                .next()
                .unwrap_or("")
                .replace(" subspace", "");
            if !kinds.contains(&k) {
                kinds.push(k);
            }
        }
        out.push_str(&format!(
            "| {name} | {} | {} | {} |\n",
            mine.len(),
            kinds.join(", "),
            if bad == 0 {
                "all agree".to_string()
            } else {
                format!("{bad} MISMATCH")
            }
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{BASIS_LEN, basis_distance};

    /// The n x n identity's columns, or a rotation of them in the (0, 1)
    /// plane by `angle` (the same span: all of R^n).
    fn full_basis(n: usize, angle: f64) -> Vec<Vec<f64>> {
        let (s, c) = angle.sin_cos();
        (0..n)
            .map(|j| {
                let mut v = vec![0.0; n];
                match j {
                    0 => (v[0], v[1]) = (c, s),
                    1 => (v[0], v[1]) = (-s, c),
                    _ => v[j] = 1.0,
                }
                v
            })
            .collect()
    }

    #[test]
    fn the_largest_bases_of_a_grasp_at_capacity_compare() {
        // 6 n_c = 96 at the shipped capacity: two complete bases of R^96
        // span the same space (distance 0 up to rounding); one vector fewer
        // is another dimension (distance 1, the rule for unequal ranks).
        assert_eq!(BASIS_LEN, 96);
        let a = full_basis(BASIS_LEN, 0.3);
        let b = full_basis(BASIS_LEN, -1.1);
        let d = basis_distance(&a, &b).unwrap();
        assert!(d < 1e-12, "{d}");
        let d = basis_distance(&a, &b[1..]).unwrap();
        assert_eq!(d, 1.0);
    }

    #[test]
    fn subspaces_at_an_angle_have_its_sine_as_distance() {
        // span(e1) and span(cos t e1 + sin t e2) in R^3: sin t.
        let t = 0.25_f64;
        let a = vec![vec![1.0, 0.0, 0.0]];
        let b = vec![vec![t.cos(), t.sin(), 0.0]];
        let d = basis_distance(&a, &b).unwrap();
        assert!((d - t.sin()).abs() < 1e-15, "{d}");
    }

    #[test]
    fn a_basis_longer_than_the_capacity_is_an_error() {
        let a = full_basis(BASIS_LEN + 1, 0.0);
        assert!(basis_distance(&a, &a).is_err());
    }
}
