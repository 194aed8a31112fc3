//! The three closure verdicts of the text report, each with what it means
//! and, beside every "no", the reason.
//!
//! - form closure (section 28.5.1, LP1 (28.36)): frictionless contacts, normal
//!   forces alone, resist every external wrench;
//! - frictional form closure (Definition 9, LP2): the contacts with their
//!   friction cones resist every external wrench — what much of the grasping
//!   literature calls force closure; it involves the object only;
//! - force closure (Definition 10, LP3): frictional form closure and
//!   N(G) ∩ N(J^T) = 0, so the joints can also control every internal force;
//!   a grasp with no joints never has it.

use grasp_kernel::exact::ExactClosure;
use grasp_kernel::force::NotForceClosed;

use crate::report::Report;

/// "yes" or "no".
pub fn yn(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

fn d_text(d: Option<f64>) -> String {
    d.map_or("not computed".into(), |d| format!("{d:.6}"))
}

/// Why frictional form closure fails (the first failing step of the
/// Approximate Force Closure Test), when it does.
fn ffc_reason(r: &Report) -> Option<String> {
    let c = &r.force;
    if c.frictional_form_closure {
        return None;
    }
    Some(match c.reason {
        Some(NotForceClosed::NoFrictionalFormClosure) => {
            "LP2's d* is 0: some external wrench cannot be resisted by contact forces \
             inside the friction cones"
                .to_string()
        }
        Some(reason) => reason.to_string(),
        None => "not computed".to_string(),
    })
}

/// Why force closure (Definition 10) fails, when it does.
fn fc_reason(r: &Report) -> Option<String> {
    let c = &r.force;
    if c.closed {
        return None;
    }
    if !c.frictional_form_closure {
        return Some("no frictional form closure (above)".to_string());
    }
    let mut why = c
        .reason
        .map_or("not computed".to_string(), |x| x.to_string());
    if r.system.n_q() == 0 {
        why.push_str(" (the grasp has no joints, so N(J^T) is the whole space)");
    }
    Some(why)
}

/// The closure section of the text report.
pub fn text(r: &Report) -> String {
    let f = &r.form;
    let what = match &r.rows {
        Some(rows) => format!("partial form closure on rows {rows:?}"),
        None => "form closure".to_string(),
    };
    let form_why = match (f.closed, f.reason) {
        (true, _) => String::new(),
        (false, Some(reason)) => format!("; no: {reason}"),
        (false, None) => "; no: LP1's d* is 0, some external wrench cannot be resisted \
                          by normal forces alone"
            .to_string(),
    };
    let c = &r.force;
    let why = |w: Option<String>| w.map_or(String::new(), |w| format!("; no: {w}"));
    let mut out = format!(
        "\n{what}: {} (rank G_n = {}, LP1 d* = {}{form_why})\n\
         \x20 meaning: frictionless contacts, normal forces alone, resist every external wrench (LP1, 28.36)\n",
        yn(f.closed),
        f.rank_gn,
        d_text(f.d),
    );
    out.push_str(&format!(
        "frictional form closure: {} (LP2 d* = {}{})\n\
         \x20 meaning: the contacts with friction resist every external wrench (Definition 9, LP2); \
         the classical, object-only force closure\n",
        yn(c.frictional_form_closure),
        d_text(c.lp2.and_then(|o| o.d)),
        why(ffc_reason(r)),
    ));
    out.push_str(&format!(
        "force closure: {} (LP3 d* = {}; N(G) ∩ N(J^T) = 0: {}{})\n\
         \x20 meaning: frictional form closure and N(G) ∩ N(J^T) = 0, so the joints can control \
         every internal force (Definition 10, LP3); a grasp without joints never has it\n",
        yn(c.closed),
        d_text(c.d_lp3),
        yn(c.internal_forces_controllable),
        why(fc_reason(r)),
    ));
    if let Some(e) = &r.exact {
        out.push_str(&exact_text(e));
    }
    out
}

/// The exact-cone lines of the text report.
fn exact_text(e: &ExactClosure) -> String {
    let bracket = match e.generators {
        Some(n_g) => format!(
            "n_g = {n_g}: LP2 d* inscribed = {}, circumscribed = {}",
            d_text(e.d_inscribed),
            d_text(e.d_circumscribed)
        ),
        None => "no bracket solved: rank G < n_nu, or n_g = 8 exceeds the capacity".to_string(),
    };
    format!(
        "exact cones: frictional form closure {}, force closure {} ({bracket})\n\
         \x20 meaning: the same tests for Coulomb's quadratic cones, proved by LP2 with the \
         inscribed cone (closed) or the circumscribed cone (not closed), n_g refined 8, 16, 32, 64\n",
        e.frictional_form_closure, e.force_closure,
    )
}
