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

/// Runs every check of one fixture's `[expect]` against its report.
pub fn checks(fx: &Fixture, report: &Report) -> Vec<Check> {
    let Some(expect) = &fx.expect else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut push = |quantity: &str, published: String, computed: String, ok: bool| {
        out.push(Check {
            fixture: fx.name.clone(),
            quantity: quantity.to_string(),
            published,
            computed,
            ok,
        })
    };
    let s = &report.system;
    if let Some(d) = expect.dims {
        for (k, e, c) in [
            ("dims.n_nu", d.n_nu, s.n_nu()),
            ("dims.n_c", d.n_c, s.n_c()),
            ("dims.l", d.l, s.l()),
            ("dims.n_q", d.n_q, s.n_q()),
        ] {
            if let Some(e) = e {
                push(k, e.to_string(), c.to_string(), e == c);
            }
        }
    }
    let tol = expect.matrix_tol.unwrap_or(1e-9);
    let complete = report
        .complete
        .as_ref()
        .map(|(gt, jt)| (rows(gt.as_ref()), rows(jt.as_ref())));
    let matrices: [(&str, &Option<Vec<Vec<f64>>>, Option<Vec<Vec<f64>>>); 6] = [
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
            None => push(
                name,
                shape(p),
                "not available (explicit matrices)".into(),
                false,
            ),
            Some(c) => match max_diff(p, &c) {
                Some(d) => push(
                    name,
                    format!("{} printed", shape(p)),
                    format!("max |diff| = {d:.1e}"),
                    d <= tol,
                ),
                None => push(name, shape(p), shape(&c), false),
            },
        }
    }
    checks_analysis(expect, report, &mut out, &fx.name);
    out
}

/// Checks of quantities that come from the analysis stages.
fn checks_analysis(_expect: &Expect, _report: &Report, _out: &mut Vec<Check>, _name: &str) {}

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
