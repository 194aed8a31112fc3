//! The targets under the stage table: each goal, what was measured, whether
//! it is met, and for a missed one what bounds it (numbers from the run).

use std::fmt::Write as _;

use super::readme::Data;
use super::rows::{BOX7, EX1, EX3};
use super::{count, ratio_text, time};

struct Target {
    what: &'static str,
    goal: f64,
    higher_is_better: bool,
    measured: Option<f64>,
    unit: &'static str,
}

/// The targets of issue 7, measured in `data`.
fn targets(data: &Data) -> [Target; 6] {
    let med = |g: &str, f: &str, c: &str| data.med(g, f, c);
    let full1 = med("full", "kernel", EX1);
    let lp1_7 = med("lp1", "kernel", BOX7);
    let lp2_3 = med("lp2", "kernel", EX3);
    let ratio = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => Some(a / b),
        _ => None,
    };
    [
        Target {
            what: "full analysis of Example 1 (SF + HF), median",
            goal: 20_000.0,
            higher_is_better: false,
            measured: full1,
            unit: "ns",
        },
        Target {
            what: "LP1, seven contacts, median",
            goal: 1_000.0,
            higher_is_better: false,
            measured: lp1_7,
            unit: "ns",
        },
        Target {
            what: "LP2, three HF, n_g = 8, median",
            goal: 5_000.0,
            higher_is_better: false,
            measured: lp2_3,
            unit: "ns",
        },
        Target {
            what: "LP1 vs microlp (seven contacts)",
            goal: 30.0,
            higher_is_better: true,
            measured: ratio(med("lp1", "microlp", BOX7), lp1_7),
            unit: "x",
        },
        Target {
            what: "LP2 vs microlp (three HF)",
            goal: 20.0,
            higher_is_better: true,
            measured: ratio(med("lp2", "microlp", EX3), lp2_3),
            unit: "x",
        },
        Target {
            what: "full analysis vs numpy/scipy (Example 1)",
            goal: 1000.0,
            higher_is_better: true,
            measured: ratio(data.peer("full", EX1), full1),
            unit: "x",
        },
    ]
}

/// The targets' paragraph and table, the medians of every run, and what
/// bounds each missed target.
pub(super) fn section(data: &Data, s: &mut String) {
    s.push_str(
        "\nThe full analysis is what `grasp analyze` computes: frames, G, J, the subspaces and classes, the Form \
         Closure Test and the Approximate Force Closure Test. In Example 1 the Form Closure Test stops at \
         rank(G_n) = 2 < 6, as the chapter's does, so LP1 is not solved there, and N(G) ∩ N(J^T) = 0 \
         makes LP3's d* = 0 without solving it (LP2 is solved); the `box7-pwof` row solves all three LPs.\n",
    );
    s.push_str("\n| target | goal | measured | met |\n|---|---:|---:|---|\n");
    let mut missed = Vec::new();
    for t in &targets(data) {
        if !table_row(t, s) {
            missed.push(t.what);
        }
    }
    if data.run_count() > 1 {
        s.push_str("\nThe medians of every run, in run order:\n\n");
        for (what, g, f, c) in [
            ("full analysis, Example 1", "full", "kernel", EX1),
            ("LP1, seven contacts", "lp1", "kernel", BOX7),
            ("LP1, microlp", "lp1", "microlp", BOX7),
            ("LP2, three HF", "lp2", "kernel", EX3),
            ("LP2, microlp", "lp2", "microlp", EX3),
        ] {
            let all: Vec<String> = data.spread(g, f, c).into_iter().map(time).collect();
            let _ = writeln!(s, "- {what}: {}", all.join(", "));
        }
    }
    if !missed.is_empty() {
        s.push_str("\nWhere a target is missed, what bounds it (from the same run):\n\n");
        for what in &missed {
            let _ = writeln!(s, "- {what}: {}", bound(what, data));
        }
    }
}

/// One line of the targets table; whether the target is met.
fn table_row(t: &Target, s: &mut String) -> bool {
    let fmt = |x: f64| {
        if t.unit == "ns" {
            time(x)
        } else {
            ratio_text(x)
        }
    };
    let (m, ok) = match t.measured {
        Some(m) => (
            fmt(m),
            if t.higher_is_better {
                m >= t.goal
            } else {
                m <= t.goal
            },
        ),
        None => ("not measured".into(), false),
    };
    let goal = if t.higher_is_better {
        format!(">= {}", fmt(t.goal))
    } else {
        format!("< {}", fmt(t.goal))
    };
    let _ = writeln!(
        s,
        "| {} | {goal} | {m} | {} |",
        t.what,
        if ok { "yes" } else { "**no**" }
    );
    ok
}

/// What bounds a missed target, in numbers from the run.
fn bound(what: &str, data: &Data) -> String {
    let med = |g: &str, f: &str, c: &str| data.med(g, f, c);
    let ic = |s: &str, c: &str| data.ic(s, c);
    let t = |x: Option<f64>| x.map_or("n/a".into(), time);
    let c = |x: Option<f64>| x.map_or("n/a".into(), count);
    let p = |stage: &str| data.peer(stage, EX1);
    let (peer_full, peer_lp2, peer_lp3) = (p("full"), p("lp2"), p("lp3"));
    if what.starts_with("full analysis vs") {
        let subs = med("subspaces", "kernel", EX1);
        return format!(
            "the peer's full analysis of Example 1 takes {peer} and is bounded below by scipy's per-call cost \
             of `linprog` (LP2 alone {lp2}, LP3 {lp3}: HiGHS set-up and scipy's input checks, on programs of \
             8 to 10 variables); 1000x would need the kernel's full analysis ({full}, {ins} instructions) \
             under {need}, about what its subspace analysis alone takes ({subs}: its one-sided Jacobi SVDs).",
            peer = t(peer_full),
            lp2 = t(peer_lp2),
            lp3 = t(peer_lp3),
            full = t(med("full", "kernel", EX1)),
            ins = c(ic("full", EX1)),
            need = t(peer_full.map(|p| p / 1000.0)),
            subs = t(subs),
        );
    }
    if what.starts_with("full analysis of") {
        let parts = [
            ("selection", med("selection", "kernel", EX1)),
            ("subspaces", med("subspaces", "kernel", EX1)),
            ("LP2", med("lp2", "kernel", EX1)),
            ("LP3", med("lp3", "kernel", EX1)),
        ];
        let list: Vec<String> = parts
            .iter()
            .map(|(n, x)| format!("{n} {}", t(*x)))
            .collect();
        format!(
            "the full analysis ({}, {} instructions) is the sum of its stages: {}; the subspace analysis (its \
             one-sided Jacobi SVDs) and LP2 (the simplex on {} rows) dominate.",
            t(med("full", "kernel", EX1)),
            c(ic("full", EX1)),
            list.join(", "),
            "6 + 24 face + 1"
        )
    } else if what.starts_with("LP1") {
        format!(
            "LP1 on the seven-contact box takes {} ({} instructions): the tableau is 7 x 8 after the substitution, \
             and the time is the simplex's pivots plus building the rows.",
            t(med("lp1", "kernel", BOX7)),
            c(ic("lp1", BOX7))
        )
    } else {
        format!(
            "LP2 on three HF contacts takes {} ({} instructions): 10 variables, 31 rows (6 equalities, 24 cone \
             faces, the budget); the cost is the dense tableau's pivots.",
            t(med("lp2", "kernel", EX3)),
            c(ic("lp2", EX3))
        )
    }
}
