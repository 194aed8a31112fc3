//! The simplex's worst case is bounded: over seeded random grasps at the
//! shipped capacity (16 SF contacts, 32 joints) and at the chapter's sizes
//! (2 to 4 HF or SF contacts), no LP of the analysis (LP1, LP2, LP3) and no
//! contact-force program (margin or grip objective) ends at the pivot limit,
//! unbounded or in numerical trouble (the contact-force programs may be
//! infeasible: G lambda = -g has no solution when rank(G) < n_nu), and in
//! every family the largest pivot count of each LP is at most 3x its median.
//!
//! Why these must hold: LP1–LP3 are feasible (lambda = 0, d = 0) and every
//! program is bounded (the budget row bounds d; the grip, a sum of normal
//! components, is at least 0), so "optimal" (or, for the contact forces,
//! "infeasible") is the only correct outcome; a pivot rule that
//! stalls at a degenerate vertex shows up as a long tail (before the rule was
//! fixed, 6 of 10,000 capacity grasps ran LP2 into the 6,566-pivot limit).
//! The README's worst-case table is the same run with 10,000 grasps per
//! family (`cargo run --release -p grasp-benches --bin worst_case`).

use grasp_host::worst_case::{CAPACITY, Runner, STAGES, StageSummary, shapes, solves, summary};

/// Grasps per family: about 10 s in release for all seven families.
const GRASPS: usize = 2_000;

#[test]
fn no_iteration_limit_and_max_pivots_within_3x_median() {
    let mut runner = Runner::new();
    let mut failures = Vec::new();
    for shape in shapes() {
        let all = solves(&shape, GRASPS, &mut runner).expect("every grasp analyses");
        for (stage, label) in STAGES.iter().enumerate() {
            let s = summary(&all, stage);
            let p = s.pivots;
            let name = shape.name();
            if shape == CAPACITY && (stage == 1 || stage >= 3) {
                // rank(G) = 6 with 16 SF contacts: LP2 runs on every grasp
                // (a summary of no solves would pass vacuously).
                assert_eq!(p.count, GRASPS, "{name} {label}");
            }
            if s.iteration_limit > 0 || s.other > 0 {
                failures.push(format!(
                    "{name} {label}: {} at the pivot limit, {} unbounded or numerical (worst grasp {})",
                    s.iteration_limit, s.other, s.worst
                ));
            }
            failures.extend(over_3x_median(&name, label, &s));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The failure when an LP's largest pivot count is over 3x its median.
fn over_3x_median(name: &str, label: &str, s: &StageSummary) -> Option<String> {
    let p = s.pivots;
    (p.max > 3 * p.median).then(|| {
        format!(
            "{name} {label}: max {} pivots > 3 x median {} (grasp {})",
            p.max, p.median, s.worst
        )
    })
}

/// Grasps per family of the README's table.
const TABLE_GRASPS: usize = 10_000;

/// LP2 and the cold least grip at the chapter's sizes over the README
/// table's 10,000 grasps per family: the largest pivot count at most 3x
/// the median. LP2 failed in `3hf-6q` (13 against 4) and `3sf-6q` (29
/// against 9) while the ratio test's ties went to the first row in order
/// (see the simplex's `ratio_pass2`); the grip failed in `4hf-8q` (47
/// against 13) while a load the program on N(G) found infeasible was
/// solved again as printed (the kernel's `controller::reduced`). 2,000 grasps
/// (above) do not reach those grasps. The capacity family is left to the
/// test above (10,000 full analyses there take about 25 s).
#[test]
fn lp2_and_grip_within_3x_median_on_the_tables_grasps_at_the_chapters_sizes() {
    let mut runner = Runner::new();
    let mut failures = Vec::new();
    for shape in shapes().filter(|s| *s != CAPACITY) {
        let all = solves(&shape, TABLE_GRASPS, &mut runner).expect("every grasp analyses");
        for stage in [1, 4] {
            failures.extend(over_3x_median(
                &shape.name(),
                STAGES[stage],
                &summary(&all, stage),
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
