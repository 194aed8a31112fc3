//! The bounded simplex, per LP class (feasible, infeasible, unbounded,
//! degenerate, cycling) against values derived by hand, and against microlp
//! on thousands of random LPs. Every returned solution is re-verified here:
//! the objective is recomputed from x and every row and bound re-checked,
//! never trusting the solver's own bookkeeping.

// Test helpers outside #[test] functions may unwrap and index (clippy.toml
// allows it only inside them).
#![allow(
    clippy::unwrap_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::needless_borrows_for_generic_args
)]

mod common;

use grasp_kernel::Error;
use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
use proptest::prelude::*;

use common::lp::{INF, Lp, random_lp};

fn d() -> SimplexSettings {
    SimplexSettings::DEFAULT
}

use Relation::{Eq, Ge, Le};

#[test]
fn feasible_textbook() {
    // max 3x + 5y, x <= 4, 2y <= 12, 3x + 2y <= 18: (2, 6), 36 (Hillier-Lieberman).
    let lp = Lp::new(&[3.0, 5.0])
        .row(&[1.0, 0.0], Le, 4.0)
        .row(&[0.0, 2.0], Le, 12.0)
        .row(&[3.0, 2.0], Le, 18.0);
    let (st, z, x, _) = lp.kernel(&d());
    assert_eq!(st, Status::Optimal);
    assert!((z - 36.0).abs() < 1e-12);
    assert!((x[0] - 2.0).abs() < 1e-12 && (x[1] - 6.0).abs() < 1e-12);
}

/// Equilibration: the same program with its rows written in units of
/// 1e-12 or 1e12 (entries far below the pivot tolerance 1e-9, or far
/// above one) has the same optimum, x = (1.6, 1.2), objective 2.8; so does a
/// variable measured in units of 1e-12 (its column tiny, its optimum
/// 1.6e12). Without the scaling the 1e-12 rows offer no pivot at all.
#[test]
fn rows_and_columns_in_any_units() {
    for u in [1e-12, 2f64.powi(-11), 1.0, 1e12] {
        let lp =
            Lp::new(&[1.0, 1.0])
                .row(&[u, 2.0 * u], Le, 4.0 * u)
                .row(&[3.0 * u, u], Le, 6.0 * u);
        let (st, z, x, _) = lp.kernel(&d());
        assert_eq!(st, Status::Optimal, "unit {u:e}");
        assert!((z - 2.8).abs() < 1e-12, "unit {u:e}: {z}");
        assert!((x[0] - 1.6).abs() < 1e-12 && (x[1] - 1.2).abs() < 1e-12);
    }
    let lp = Lp::new(&[1e-12, 1.0])
        .row(&[1e-12, 2.0], Le, 4.0)
        .row(&[3e-12, 1.0], Le, 6.0);
    let (st, z, x, _) = lp.kernel(&d());
    assert_eq!(st, Status::Optimal);
    assert!((z - 2.8).abs() < 1e-12, "{z}");
    assert!((x[0] / 1.6e12 - 1.0).abs() < 1e-12 && (x[1] - 1.2).abs() < 1e-12);
}

/// Columns scaled by very different powers of 2 keep their costs' weight:
/// max x + y with 1e20 x <= 3e20 and 1e-20 y <= 2e-20 is 5 at (3, 2) (each
/// variable bounded by its own row). The scaling brings x's column down by
/// about 2^-50 and y's up by about 2^56, and so their costs; priced against
/// one tolerance relative to the largest scaled cost, x's reduced cost
/// (2^-50) looked like zero and the solve stopped at 2. The same with the
/// roles of x and y exchanged, and with a third variable in units near 1
/// sharing a row with x.
#[test]
fn columns_in_extreme_units_keep_their_costs() {
    for (big, small) in [
        (1e20, 1e-20),
        (1e-20, 1e20),
        (1e15, 1e-18),
        (2f64.powi(70), 2f64.powi(-70)),
    ] {
        let lp = Lp::new(&[1.0, 1.0]).row(&[big, 0.0], Le, 3.0 * big).row(
            &[0.0, small],
            Le,
            2.0 * small,
        );
        let (st, z, x, _) = lp.kernel(&d());
        assert_eq!(st, Status::Optimal, "{big:e} {small:e}");
        assert!((z - 5.0).abs() < 1e-12, "{big:e} {small:e}: {z}");
        assert!(
            (x[0] - 3.0).abs() < 1e-12 && (x[1] - 2.0).abs() < 1e-12,
            "{x:?}"
        );
        let lp = Lp::new(&[1.0, 1.0, 1.0])
            .row(&[big, 0.0, 0.0], Le, 3.0 * big)
            .row(&[0.0, small, 0.0], Le, 2.0 * small)
            .row(&[0.0, 0.0, 1.0], Le, 0.5)
            .row(&[1.0, 0.0, 1.0], Le, 3.25);
        let (st, z, x, _) = lp.kernel(&d());
        assert_eq!(st, Status::Optimal, "{big:e} {small:e}");
        // x + w <= 3.25 with x <= 3, w <= 0.5: x + w = 3.25, y = 2.
        assert!((z - 5.25).abs() < 1e-12, "{big:e} {small:e}: {z} {x:?}");
    }
}

/// A row rejected for a NaN leaves no trace in the scaling: its 1 in
/// column 0 would make that column look well scaled, while the rows that
/// follow have only 1e-12 there (x in units of 1e-12; optimum x = 1.6e12).
#[test]
fn rejected_row_does_not_skew_the_scaling() {
    let mut ws = Box::new(SimplexWorkspace::<64, 16>::new());
    ws.begin(2).unwrap();
    ws.set_objective(&[1e-12, 1.0]).unwrap();
    assert!(ws.add_row(&[1.0, f64::NAN], Le, 1.0).is_err());
    ws.add_row(&[1e-12, 2.0], Le, 4.0).unwrap();
    ws.add_row(&[3e-12, 1.0], Le, 6.0).unwrap();
    let r = ws.solve(&d()).unwrap();
    assert_eq!(r.status, Status::Optimal);
    assert!((r.objective - 2.8).abs() < 1e-12, "{}", r.objective);
    assert!((ws.solution()[0] / 1.6e12 - 1.0).abs() < 1e-12);
}

#[test]
fn feasible_needs_phase_one() {
    // min x + y (max -x - y) s.t. x + 2y >= 4, 3x + y >= 6: vertex (8/5, 6/5), 14/5.
    let lp = Lp::new(&[-1.0, -1.0])
        .row(&[1.0, 2.0], Ge, 4.0)
        .row(&[3.0, 1.0], Ge, 6.0);
    let (st, z, x, _) = lp.kernel(&d());
    assert_eq!(st, Status::Optimal);
    assert!((z + 2.8).abs() < 1e-12, "{z}");
    assert!((x[0] - 1.6).abs() < 1e-12 && (x[1] - 1.2).abs() < 1e-12);
}

#[test]
fn equalities_free_and_bounded_variables() {
    // x free, y in [-1, 2], z in (-inf, 3]; x + y + z = 1, x - y = 0.5;
    // max  y + 2 z.  x = y + 0.5, so 2y + z = 0.5 and the objective is
    // y + 2 (0.5 - 2y) = 1 - 3y: y at its lower bound -1, z = 2.5 <= 3,
    // x = -0.5; objective 4.
    let lp = Lp::new(&[0.0, 1.0, 2.0])
        .bound(0, -INF, INF)
        .bound(1, -1.0, 2.0)
        .bound(2, -INF, 3.0)
        .row(&[1.0, 1.0, 1.0], Eq, 1.0)
        .row(&[1.0, -1.0, 0.0], Eq, 0.5);
    let (st, z, x, _) = lp.kernel(&d());
    assert_eq!(st, Status::Optimal);
    assert!((z - 4.0).abs() < 1e-12, "{z}");
    assert!((x[0] + 0.5).abs() < 1e-12 && (x[1] + 1.0).abs() < 1e-12);
    assert!((x[2] - 2.5).abs() < 1e-12);
}

#[test]
fn bound_flip_only() {
    // No rows at all: max x - y with x in [-2, 3], y in [1, 5]: 3 - 1 = 2.
    let lp = Lp::new(&[1.0, -1.0]).bound(0, -2.0, 3.0).bound(1, 1.0, 5.0);
    let (st, z, _, pivots) = lp.kernel(&d());
    assert_eq!(st, Status::Optimal);
    assert!((z - 2.0).abs() < 1e-15);
    assert_eq!(pivots, 1, "one bound flip (x), y already at its best bound");
}

/// The long Phase I step: min x s.t. x >= 1, x >= 2, ..., x >= 10, x in
/// [0, 20]. From x = 0 all ten rows are violated; moving x up, the sum of
/// violations falls at rate 10, then 9 once x passes 1, and so on, so the
/// step goes straight to x = 10, where the rate reaches 0: one pivot. (The
/// textbook ratio test stops at each row as it gets feasible: ten pivots.)
#[test]
fn a_phase_one_step_passes_the_rows_it_makes_feasible() {
    let mut lp = Lp::new(&[-1.0]).bound(0, 0.0, 20.0);
    for b in 1..=10 {
        lp = lp.row(&[1.0], Ge, f64::from(b));
    }
    let (st, z, x, pivots) = lp.kernel(&d());
    assert_eq!(st, Status::Optimal);
    assert!(
        (x[0] - 10.0).abs() < 1e-12 && (z + 10.0).abs() < 1e-12,
        "{x:?}"
    );
    assert_eq!(pivots, 1);
    // The rows in the other order: the step visits them by their ratios,
    // not their indices (by index it would stop at x >= 1, where the rate
    // reaches 0 after the other nine, and need more steps).
    let mut rev = Lp::new(&[-1.0]).bound(0, 0.0, 20.0);
    for b in (1..=10).rev() {
        rev = rev.row(&[1.0], Ge, f64::from(b));
    }
    let (st, _, x, pivots) = rev.kernel(&d());
    assert_eq!((st, pivots), (Status::Optimal, 1));
    assert!((x[0] - 10.0).abs() < 1e-12, "{x:?}");
    // Under Bland's rule (here from the start) the textbook test: one
    // pivot per row.
    let bland = SimplexSettings {
        bland_after: 0,
        ..d()
    };
    let (st, _, x, pivots) = lp.kernel(&bland);
    assert_eq!((st, pivots), (Status::Optimal, 10));
    assert!((x[0] - 10.0).abs() < 1e-12, "{x:?}");
}

/// The long step never carries a basic past its other bound. min x s.t.
/// 2y - x = 0, x >= 1, x >= 7, x >= 0, y in [3, 4]: the equality makes y =
/// x / 2 basic at 0, below 3. Moving x up, x >= 1 is passed at x = 1, then
/// y gets feasible at x = 6 with the sum of violations still falling; y
/// would leave [3, 4] at x = 8, so the step stops at x = 6 (y leaves the
/// basis at 3) and a second step (y up to 3.5) meets x >= 7: optimum x = 7,
/// y = 3.5, after the elimination and two Phase I pivots. With x >= 10 the
/// program is infeasible (x = 2y <= 8).
#[test]
fn a_phase_one_step_stops_before_a_basic_crosses_its_other_bound() {
    let lp = |xmin: f64| {
        Lp::new(&[-1.0, 0.0])
            .bound(1, 3.0, 4.0)
            .row(&[-1.0, 2.0], Eq, 0.0)
            .row(&[1.0, 0.0], Ge, 1.0)
            .row(&[1.0, 0.0], Ge, xmin)
    };
    let (st, z, x, pivots) = lp(7.0).kernel(&d());
    assert_eq!(st, Status::Optimal);
    assert!(
        (x[0] - 7.0).abs() < 1e-12 && (x[1] - 3.5).abs() < 1e-12,
        "{x:?}"
    );
    assert!((z + 7.0).abs() < 1e-12);
    assert_eq!(pivots, 3, "the elimination and two Phase I steps");
    assert_eq!(lp(10.0).kernel(&d()).0, Status::Infeasible);
}

/// Where the long step measures a basic's other bound: min x s.t.
/// 2y - sign x = c, x >= 1, x >= 7, x in [0, 9], y in [lo, hi]. The
/// equality makes y = (c + sign x) / 2 basic at c / 2, outside its bounds,
/// and x enters with all three rows violated, so the step is limited by x's
/// own bound 9 alone. y gets feasible at x = 5 in each case below; the step
/// passes it when y would reach its other bound beyond x = 9, and stops
/// there (one pivot more) when before.
#[test]
fn a_phase_one_step_measures_the_other_bound_from_the_basic_value() {
    let lp = |sign: f64, c: f64, lo: f64, hi: f64| {
        Lp::new(&[-1.0, 0.0])
            .bound(0, 0.0, 9.0)
            .bound(1, lo, hi)
            .row(&[-sign, 2.0], Eq, c)
            .row(&[1.0, 0.0], Ge, 1.0)
            .row(&[1.0, 0.0], Ge, 7.0)
    };
    // (sign, c, lo, hi, y at the optimum x = 7, pivots): y rising from 0.5
    // with its upper bound 8 reached at x = 15 (passed) or 4.5 at x = 8
    // (stopped at); y falling from 8.5 with its lower bound 1 reached at
    // x = 15 (passed).
    for (sign, c, lo, hi, y, pivots) in [
        (1.0, 1.0, 3.0, 8.0, 4.0, 2),
        (1.0, 1.0, 3.0, 4.5, 4.0, 3),
        (-1.0, 17.0, 1.0, 6.0, 5.0, 2),
    ] {
        let (st, _, x, n) = lp(sign, c, lo, hi).kernel(&d());
        assert_eq!(st, Status::Optimal);
        assert!(
            (x[0] - 7.0).abs() < 1e-12 && (x[1] - y).abs() < 1e-12,
            "{x:?}"
        );
        assert_eq!(n, pivots, "sign {sign}, y in [{lo}, {hi}]");
    }
}

#[test]
fn infeasible() {
    let lp = Lp::new(&[1.0, 1.0])
        .row(&[1.0, 1.0], Le, 1.0)
        .row(&[1.0, 1.0], Ge, 2.0);
    let (st, z, _, _) = lp.kernel(&d());
    assert_eq!(st, Status::Infeasible);
    assert_eq!(z, f64::NEG_INFINITY);
    // Inconsistent equalities, and an empty bound interval.
    let lp = Lp::new(&[0.0, 0.0])
        .bound(0, -INF, INF)
        .bound(1, -INF, INF)
        .row(&[1.0, 1.0], Eq, 1.0)
        .row(&[2.0, 2.0], Eq, 3.0);
    assert_eq!(lp.kernel(&d()).0, Status::Infeasible);
    let lp = Lp::new(&[1.0]).bound(0, 2.0, 1.0);
    assert_eq!(lp.kernel(&d()).0, Status::Infeasible);
}

#[test]
fn unbounded() {
    let lp = Lp::new(&[1.0, 0.0]).row(&[1.0, -1.0], Le, 1.0);
    let (st, z, _, _) = lp.kernel(&d());
    assert_eq!(st, Status::Unbounded);
    assert_eq!(z, INF);
    // A free variable unbounded below, objective pushes it down.
    let lp = Lp::new(&[-1.0]).bound(0, -INF, INF);
    assert_eq!(lp.kernel(&d()).0, Status::Unbounded);
}

#[test]
fn degenerate() {
    // Degenerate vertex at the origin: three constraints through (0, 0) in
    // the plane; max x + y with x + y <= 2 as well: optimum 2 on an edge.
    let lp = Lp::new(&[1.0, 1.0])
        .row(&[1.0, -1.0], Le, 0.0)
        .row(&[-1.0, 1.0], Le, 0.0)
        .row(&[1.0, -2.0], Le, 0.0)
        .row(&[1.0, 1.0], Le, 2.0);
    // x = y is forced by the first two rows; then -x <= 0; so x = y = 1.
    let (st, z, x, _) = lp.kernel(&d());
    assert_eq!(st, Status::Optimal);
    assert!((z - 2.0).abs() < 1e-12);
    assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12);
}

/// Beale (1955): Dantzig's rule with the lowest-index tie-break cycles here.
/// max 3/4 x4 - 20 x5 + 1/2 x6 - 6 x7
/// s.t. 1/4 x4 - 8 x5 - x6 + 9 x7 <= 0
///      1/2 x4 - 12 x5 - 1/2 x6 + 3 x7 <= 0
///      x6 <= 1,  x >= 0.
/// Optimum 5/4 at x4 = 1, x6 = 1 (x5 = x7 = 0): with x6 = 1, the rows give
/// x4 <= 4 + 32 x5 - 36 x7 and x4 <= 1 + 24 x5 - 6 x7; raising x5 by t adds
/// 24 t * 3/4 = 18 t to the objective through x4 but costs 20 t.
fn beale() -> Lp {
    Lp::new(&[0.75, -20.0, 0.5, -6.0])
        .row(&[0.25, -8.0, -1.0, 9.0], Le, 0.0)
        .row(&[0.5, -12.0, -0.5, 3.0], Le, 0.0)
        .row(&[0.0, 0.0, 1.0, 0.0], Le, 1.0)
}

#[test]
fn beale_cycling_example_terminates() {
    for bland_after in [0, 1, 8, SimplexSettings::DEFAULT.bland_after, 1000] {
        let s = SimplexSettings {
            bland_after,
            ..SimplexSettings::DEFAULT
        };
        let (st, z, x, pivots) = beale().kernel(&s);
        assert_eq!(st, Status::Optimal, "bland_after = {bland_after}");
        assert!((z - 1.25).abs() < 1e-12, "{z}");
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[2] - 1.0).abs() < 1e-12);
        assert!(pivots < 40, "{pivots}");
    }
}

#[test]
fn iteration_limit_is_a_status() {
    // A limit of 1 x (m + n) = 7 iterations; Beale with Bland's rule needs more.
    let s = SimplexSettings {
        pivot_limit_factor: 1,
        bland_after: 0,
        ..SimplexSettings::DEFAULT
    };
    let lp = Lp::new(&[1.0; 6])
        .row(&[1.0, 1.0, 0.0, 0.0, 0.0, 0.0], Le, 1.0)
        .row(&[0.0, 1.0, 1.0, 0.0, 0.0, 0.0], Le, 1.0)
        .row(&[0.0, 0.0, 1.0, 1.0, 0.0, 0.0], Le, 1.0)
        .row(&[0.0, 0.0, 0.0, 1.0, 1.0, 0.0], Le, 1.0)
        .row(&[0.0, 0.0, 0.0, 0.0, 1.0, 1.0], Le, 1.0)
        .row(&[1.0, 0.0, 0.0, 0.0, 0.0, 1.0], Le, 1.0);
    let (st, _, _, pivots) = lp.kernel(&s);
    // Either it finishes within the limit of 12 or it says it did not.
    assert!(pivots <= 12);
    if st == Status::Optimal {
        let (_, z, _, _) = lp.kernel(&d());
        assert!((z - 3.0).abs() < 1e-12);
    } else {
        assert_eq!(st, Status::IterationLimit);
    }
    let tiny = SimplexSettings {
        pivot_limit_factor: 1,
        ..SimplexSettings::DEFAULT
    };
    // One variable, one row: limit 2; needs 1 pivot.
    let (st, z, _, _) = Lp::new(&[1.0]).row(&[2.0], Le, 3.0).kernel(&tiny);
    assert_eq!(st, Status::Optimal);
    assert!((z - 1.5).abs() < 1e-15);
}

#[test]
fn malformed_input_is_an_error() {
    let mut ws = SimplexWorkspace::<35, 8>::new();
    assert!(matches!(ws.begin(9), Err(Error::Capacity { .. })));
    ws.begin(3).unwrap();
    assert!(matches!(
        ws.add_row(&[1.0, 2.0], Le, 1.0),
        Err(Error::Dimension { .. })
    ));
    assert!(matches!(
        ws.add_row(&[1.0, f64::NAN, 0.0], Le, 1.0),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        ws.add_row(&[1.0, 1.0, 0.0], Le, f64::INFINITY),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        ws.set_bounds(3, 0.0, 1.0),
        Err(Error::Dimension { .. })
    ));
    assert!(matches!(
        ws.set_bounds(0, f64::NAN, 1.0),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        ws.set_objective(&[1.0, f64::INFINITY, 0.0]),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        ws.add_sparse_row(&[(5, 1.0)], Le, 1.0),
        Err(Error::Dimension { .. })
    ));
    // Capacity: 35 entries / (3 tableau + 1 + 3 stored) = 5 rows, 8 lines -
    // 3 vars = 5 rows.
    for _ in 0..5 {
        ws.add_row(&[1.0, 1.0, 1.0], Le, 1.0).unwrap();
    }
    assert!(matches!(
        ws.add_row(&[1.0, 1.0, 1.0], Le, 1.0),
        Err(Error::Capacity { .. })
    ));
    assert_eq!(ws.n_rows(), 5);
    let bad = SimplexSettings {
        pivot_tol: 0.0,
        ..SimplexSettings::DEFAULT
    };
    assert!(matches!(ws.solve(&bad), Err(Error::BadSetting { .. })));
    let r = ws.solve(&d()).unwrap();
    assert_eq!(r.status, Status::Optimal); // objective 0: x = 0 is optimal
}

#[test]
fn sparse_and_in_place_rows_match_dense() {
    let mut a = SimplexWorkspace::<64, 16>::new();
    let mut b = SimplexWorkspace::<64, 16>::new();
    for ws in [&mut a, &mut b] {
        ws.begin(3).unwrap();
        ws.set_objective(&[1.0, 2.0, -1.0]).unwrap();
    }
    a.add_row(&[1.0, 1.0, 1.0], Le, 4.0).unwrap();
    a.add_row(&[0.0, 1.0, -1.0], Le, 1.0).unwrap();
    b.add_sparse_row(&[(0, 1.0), (1, 0.5), (1, 0.5), (2, 1.0)], Le, 4.0)
        .unwrap();
    b.add_row_with(Le, 1.0, |r| {
        r[1] = 1.0;
        r[2] = -1.0;
    })
    .unwrap();
    let ra = a.solve(&d()).unwrap();
    let rb = b.solve(&d()).unwrap();
    assert_eq!(ra.status, Status::Optimal);
    // y - z <= 1 and x + y + z <= 4: y = 1 + z, x = 3 - 2z... objective
    // x + 2y - z = 3 - 2z + 2 + 2z - z = 5 - z: z = 0, x = 3, y = 1: 5.
    assert!((ra.objective - 5.0).abs() < 1e-12);
    assert_eq!(ra, rb);
    assert_eq!(a.solution(), b.solution());
    assert!((a.activities()[0] - 4.0).abs() < 1e-12);
}

// ---------------------------------------------------------------------------
// Random LPs against microlp.

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// Status agrees with microlp; optimal objectives agree to 1e-9 relative.
    /// Integer data keep both solvers away from tolerance-sized ambiguities,
    /// and produce plenty of degenerate vertices and redundant equalities.
    #[test]
    fn agrees_with_microlp(lp in random_lp()) {
        let (st, z, _, _) = lp.kernel(&d());
        let reference = lp.microlp();
        match reference {
            Ok(zr) => {
                prop_assert_eq!(st, Status::Optimal, "microlp optimum {}", zr);
                prop_assert!((z - zr).abs() <= 1e-9 * (1.0 + zr.abs()), "{} vs {}", z, zr);
            }
            Err(microlp::Error::Infeasible) => prop_assert_eq!(st, Status::Infeasible),
            Err(microlp::Error::Unbounded) => prop_assert_eq!(st, Status::Unbounded),
            Err(e) => prop_assert!(false, "microlp failed: {:?}", e),
        }
    }

    /// A fractional knapsack beside variables in extreme units: max
    /// sum c_j y_j where each free-standing item is bounded by a row of its
    /// own, 2^k_j y_j <= 2^k_j u_j (|k_j| <= 70), and the others by
    /// 0 <= y_j <= u_j and together by sum y_j <= S. The optimum is the sum
    /// of c_j u_j over the free-standing items plus the greedy knapsack of
    /// the others (filled in order of decreasing c_j, each up to u_j, until
    /// S is used), computed here. The kernel's scaling moves the
    /// free-standing columns, and so their costs, by up to 2^70 each way
    /// (see `columns_in_extreme_units_keep_their_costs`). (A variable with
    /// entries 1 and 2^70 in one column cannot be equilibrated by any
    /// diagonal scaling, so no item is in both.)
    #[test]
    fn knapsack_beside_variables_in_any_units(
        items in prop::collection::vec((1i32..=5, 1i32..=4, -70i32..=70, any::<bool>()), 1..=7),
        budget in 1i32..=12,
    ) {
        let n = items.len();
        let c: Vec<f64> = items.iter().map(|&(c, ..)| c as f64).collect();
        let coupled: Vec<f64> = items.iter().map(|&(.., k)| if k { 1.0 } else { 0.0 }).collect();
        let mut lp = Lp::new(&c).row(&coupled, Le, budget as f64);
        let mut best = 0.0;
        for (j, &(cj, u, k, cpl)) in items.iter().enumerate() {
            if cpl {
                lp = lp.bound(j, 0.0, u as f64);
            } else {
                let f = 2f64.powi(k);
                let mut a = vec![0.0; n];
                a[j] = f;
                lp = lp.row(&a, Le, f * u as f64);
                best += (cj * u) as f64;
            }
        }
        let mut order: Vec<usize> = (0..n).filter(|&j| items[j].3).collect();
        order.sort_by_key(|&j| -items[j].0);
        let mut left = budget as f64;
        for j in order {
            let take = (items[j].1 as f64).min(left);
            best += take * c[j];
            left -= take;
        }
        let (st, z, _, _) = lp.kernel(&d());
        prop_assert_eq!(st, Status::Optimal);
        prop_assert!((z - best).abs() <= 1e-9 * (1.0 + best), "{} vs {}", z, best);
    }

    /// Real-valued data, always feasible (x = 0 satisfies every row, as b >= 0
    /// for <= rows and equalities are homogeneous) and bounded (box bounds).
    #[test]
    fn agrees_with_microlp_real_data(
        n in 2usize..=7,
        seed in prop::collection::vec(-1.0f64..1.0, 7 * 9 + 7),
        m in 1usize..=8,
    ) {
        let c: Vec<f64> = seed[..n].to_vec();
        let mut lp = Lp::new(&c);
        for j in 0..n {
            lp = lp.bound(j, -1.0 - seed[j].abs(), 1.0 + seed[(j + 3) % n].abs());
        }
        for i in 0..m {
            let a: Vec<f64> = (0..n).map(|j| seed[7 + (i * 7 + j) % 63]).collect();
            let (rel, b) = if i % 3 == 2 { (Eq, 0.0) } else { (Le, seed[i].abs()) };
            lp = lp.row(&a, rel, b);
        }
        let (st, z, _, _) = lp.kernel(&d());
        let zr = lp.microlp().unwrap();
        prop_assert_eq!(st, Status::Optimal);
        prop_assert!((z - zr).abs() <= 1e-9 * (1.0 + zr.abs()), "{} vs {}", z, zr);
    }
}

// ---------------------------------------------------------------------------
// Regressions from the grasp LPs (LP2 and the contact-force LP).

mod grasp_lps {
    use grasp_kernel::Resist;
    use grasp_kernel::cone::{self, Approximation, ConeSettings};
    use grasp_kernel::force::{self, CapsForceWorkspace};
    use grasp_kernel::simplex::{SimplexSettings, Status};
    use grasp_kernel::{Contact, ContactModel, Joint, JointKind, Mat, Settings, Space, caps};

    const LP: SimplexSettings = SimplexSettings::DEFAULT;

    /// 12 contacts on a sphere of radius `r` (normals tilted inwards), HF
    /// and SF mixed, torsion proportional to `r`.
    fn sphere(r: f64) -> Box<caps::System> {
        let mut g = Box::new(caps::Grasp::new(Space::Spatial));
        for k in 0..12 {
            let a = 2.399_963 * k as f64;
            let z = 1.0 - (2 * k + 1) as f64 / 12.0;
            let s = (1.0 - z * z).sqrt();
            let p = [s * a.cos(), s * a.sin(), z];
            let t = [-(a.sin()), a.cos(), 0.0];
            let tilt = 0.3 * ((k % 3) as f64 - 1.0);
            let n = [
                -p[0] * tilt.cos() + t[0] * tilt.sin(),
                -p[1] * tilt.cos() + t[1] * tilt.sin(),
                -p[2] * tilt.cos(),
            ];
            let model = if k % 2 == 0 {
                ContactModel::HF
            } else {
                ContactModel::SF
            };
            let mut c = Contact::new(p.map(|x| x * r), n, model);
            c.mu = 0.2 + 0.1 * (k % 5) as f64;
            c.torsion = 0.1 * r;
            g.push_contact(c).unwrap();
        }
        let mut sys = Box::new(caps::System::new());
        g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
        sys
    }

    fn lp2_d(sys: &caps::System) -> (Status, Option<f64>) {
        let mut ws = Box::new(CapsForceWorkspace::new());
        let o = force::lp2(sys, &ConeSettings::DEFAULT, &LP, &mut ws).unwrap();
        (o.result.status, o.d)
    }

    /// Issue 1: lengths in um or in units of 1e6 m used to make LP2 look
    /// unbounded (an absolute pivot tolerance dropped every blocking row of
    /// 1e-6-sized entries). d* is unit-free.
    #[test]
    fn lp2_is_unit_free() {
        let (st, d) = lp2_d(&sphere(1.0));
        assert_eq!(st, Status::Optimal);
        let d = d.unwrap();
        assert!(d > 0.0);
        for r in [1e-6, 1e-3, 1e3, 1e6] {
            let (st, ds) = lp2_d(&sphere(r));
            assert_eq!(st, Status::Optimal, "scale {r:e}");
            let ds = ds.unwrap();
            assert!((ds - d).abs() < 1e-7, "scale {r:e}: {ds} vs {d}");
        }
    }

    /// Issue 3: fuzz/regressions/analysis/crash-69b6720f (decoded with
    /// grasp_fuzz::decode): an SF contact with torsion 2.6e-48 (face entries
    /// near 1e48) made the contact-force LP report Resisted with a face
    /// slack of -2e32. Whatever the verdict, a Resisted lambda is inside
    /// every cone.
    #[test]
    fn fuzz_crash_69b6720f_resisted_means_inside_the_cones() {
        let mut g = Box::new(caps::Grasp::new(Space::Spatial));
        g.object_origin = [0.28125, -2.239013671875, 0.7236328125];
        let contacts = [
            (
                [-0.00362939453125, -0.0010908203125, 0.000141845703125],
                [0.0, 0.0, 1.0],
                Some([-0.9277350720185639, 0.3732393818271462, 0.0]),
                ContactModel::HF,
                2.4595947265625,
                1.4127197265625,
            ),
            (
                [-0.0035845947265625002, 0.00153369140625, -0.0034677734375],
                [0.0, 0.0, 1.0],
                None,
                ContactModel::SF,
                2.290283203125,
                2.290283203125,
            ),
            (
                [-0.002290283203125, -0.002290283203125, -0.002290283203125],
                [
                    -0.5773502691896257,
                    -0.5773502691896257,
                    -0.5773502691896257,
                ],
                None,
                ContactModel::SF,
                2.290283203125,
                2.5658541216885078e-48,
            ),
            (
                [-0.002290283203125, -0.0022012939453125, -0.0013680419921875],
                [0.0, 0.0, 1.0],
                None,
                ContactModel::PwoF,
                3.2686767578125,
                1e300,
            ),
        ];
        for (p, n, t, model, mu, torsion) in contacts {
            let mut c = Contact::new(p, n, model);
            c.tangent = t;
            c.mu = mu;
            c.torsion = torsion;
            g.push_contact(c).unwrap();
        }
        let mut j = Joint::revolute(
            [-0.0014537353515625, 0.0023665771484375, -0.0004493408203125],
            [-0.5505298703686701, -0.620788197972493, 0.5581566761133654],
            2,
        );
        j.kind = JointKind::Prismatic;
        j.locked = true;
        g.push_joint(j).unwrap();
        let s = Settings::DEFAULT;
        let mut sys = Box::new(caps::System::new());
        g.system_into(&s, &mut sys).unwrap();
        let cone = ConeSettings {
            generators: 7,
            approximation: Approximation::Circumscribed,
            characteristic_length: 1.0,
        };
        let wrench = [
            -0.4158935546875,
            -3.010009765625,
            3.3990478515625,
            -0.472900390625,
            3.005615234375,
            0.6754150390625,
        ];
        let budget = 1.0 + sys.n_c() as f64;
        let c = crate::common::resist(
            &*sys,
            &wrench,
            budget,
            &crate::common::config(&s, &cone, &LP),
        )
        .unwrap();
        let lam = &c.lambda;
        // The simplex's own claim is checked too: an optimal point that
        // fails force.rs' independent check would be a simplex lie.
        assert!(!c.lp.inaccurate(), "{c:?}");
        if c.status == Resist::Resisted {
            let mut f = Box::new(Mat::<{ 64 * 2 * 64 * 4 }>::new());
            cone::friction_constraints(&*sys, &cone, &mut f).unwrap();
            let scale = lam.iter().fold(1.0f64, |a, x| a.max(x.abs()));
            for r in 0..f.rows() {
                let v: f64 = f.row(r).iter().zip(lam).map(|(a, b)| a * b).sum();
                assert!(v >= -1e-6 * scale, "resisted lambda outside face {r}: {v}");
            }
            for a in 0..sys.n_nu() {
                let w: f64 = (0..sys.l()).map(|k| sys.g.get(a, k) * lam[k]).sum();
                assert!((w + wrench[a]).abs() < 1e-9 * (1.0 + scale), "row {a}");
            }
        }
    }
}

/// Regression (found by `agrees_with_microlp_real_data`): a bound flip left
/// x_3 two ulps below its upper bound, so pricing let it increase again
/// with a step limit of the whole hi - lo; it entered the basis far above
/// its bound. Steps now land on bounds exactly and the entering variable's
/// limit is measured from its value. The optimum is microlp's, 7.5399077...
#[test]
fn entering_variable_never_passes_its_own_bound() {
    let c = [
        0.7296526499602829,
        -0.8512704013969226,
        0.9155638557019724,
        0.7413435765335104,
        -0.44528913660442787,
        0.6541555043910134,
    ];
    let mut lp = Lp::new(&c);
    for j in 0..6 {
        lp = lp.bound(j, -1.0 - c[j].abs(), 1.0 + c[(j + 3) % 6].abs());
    }
    let lp = lp
        .row(
            &[
                -0.26413312471337047,
                0.7612870439791016,
                0.05810115146139974,
                0.8944840922728745,
                0.6085233796213778,
                -0.020082651681698843,
            ],
            Le,
            c[0].abs(),
        )
        .row(
            &[
                -0.930603452771915,
                0.0,
                -0.9584004523922484,
                -0.2837251543725483,
                0.0,
                -0.9078661318746764,
            ],
            Le,
            c[1].abs(),
        );
    let (st, z, x, _) = lp.kernel(&d());
    assert_eq!(st, Status::Optimal);
    let zr = lp.microlp().unwrap();
    assert!((z - zr).abs() <= 1e-12 * (1.0 + zr.abs()), "{z} vs {zr}");
    for (j, (&v, &(lo, hi))) in x.iter().zip(&lp.bounds).enumerate() {
        assert!(lo <= v && v <= hi, "x_{j} = {v} outside [{lo}, {hi}]");
    }
}
