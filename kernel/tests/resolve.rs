//! Re-solving with new row ranges (`SimplexWorkspace::resolve_ranges`):
//! hand-worked programs whose basis stays optimal, stops being feasible, or
//! whose new ranges leave nothing feasible; the cases where it does not
//! apply; and thousands of random programs, each re-solved with new
//! right-hand sides and checked against microlp on the changed program
//! (and its point re-verified row by row).

#![allow(clippy::unwrap_used, clippy::indexing_slicing, clippy::panic)]

mod common;

use common::lp::{INF, Lp, random_lp};
use grasp_kernel::Error;
use grasp_kernel::error::Place;
use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
use proptest::prelude::*;

type Ws = SimplexWorkspace<1024, 96>;

const S: SimplexSettings = SimplexSettings::DEFAULT;

/// maximise x + y  s.t.  x + 2y <= b1,  3x + y <= b2,  x, y >= 0.
fn textbook(b1: f64, b2: f64) -> Lp {
    Lp::new(&[1.0, 1.0])
        .row(&[1.0, 2.0], Relation::Le, b1)
        .row(&[3.0, 1.0], Relation::Le, b2)
}

fn solved(lp: &Lp) -> Box<Ws> {
    let mut ws = Box::new(Ws::new());
    lp.write(&mut ws);
    assert_eq!(ws.solve(&S).unwrap().status, Status::Optimal);
    ws
}

/// The ranges of `lp`'s rows as written.
fn ranges(lp: &Lp) -> Vec<(f64, f64)> {
    lp.rows
        .iter()
        .map(|(_, rel, b)| match rel {
            Relation::Le => (-INF, *b),
            Relation::Ge => (*b, INF),
            Relation::Eq => (*b, *b),
        })
        .collect()
}

#[test]
fn a_basis_that_stays_feasible_needs_no_pivot() {
    // Both rows bind at (1.6, 1.2); with b = (4.2, 6.3) they still do:
    // x = (2 * 6.3 - 4.2) / 5 = 1.68, y = (4.2 - 1.68) / 2 = 1.26.
    let mut ws = solved(&textbook(4.0, 6.0));
    let r = ws
        .resolve_ranges(0, &ranges(&textbook(4.2, 6.3)), &S)
        .unwrap()
        .unwrap();
    assert_eq!(r.status, Status::Optimal);
    assert_eq!(r.pivots, 0);
    assert!((r.objective - 2.94).abs() < 1e-12, "{}", r.objective);
    assert!((ws.solution()[0] - 1.68).abs() < 1e-12);
    assert!((ws.solution()[1] - 1.26).abs() < 1e-12);
    textbook(4.2, 6.3).verify(ws.solution(), r.objective);
    // And again from there (the workspace stays re-solvable).
    let r = ws.resolve_ranges(1, &[(-INF, 6.0)], &S).unwrap().unwrap();
    // x + 2y = 4.2, 3x + y = 6: x = 7.8 / 5 = 1.56, y = 1.32.
    assert!((r.objective - 2.88).abs() < 1e-12, "{}", r.objective);
}

#[test]
fn a_basis_made_infeasible_pivots_to_the_new_optimum() {
    // With 3x + y <= 20 the second row no longer binds: the optimum moves
    // to x = 4, y = 0 (x + 2y <= 4 alone), objective 4.
    let mut ws = solved(&textbook(4.0, 6.0));
    let r = ws
        .resolve_ranges(0, &ranges(&textbook(4.0, 20.0)), &S)
        .unwrap()
        .unwrap();
    assert_eq!(r.status, Status::Optimal);
    assert!(r.pivots > 0);
    assert!((r.objective - 4.0).abs() < 1e-12, "{}", r.objective);
    textbook(4.0, 20.0).verify(ws.solution(), r.objective);
}

#[test]
fn new_ranges_can_leave_nothing_feasible() {
    // x + y >= 10 against max x + y = 2.8 under the other two rows.
    let lp = textbook(4.0, 6.0).row(&[1.0, 1.0], Relation::Ge, 1.0);
    let mut ws = solved(&lp);
    let r = ws.resolve_ranges(2, &[(10.0, INF)], &S).unwrap().unwrap();
    assert_eq!(r.status, Status::Infeasible);
    // An empty range is infeasible at once, on a slack row and on a row
    // at its bound (whose logical is non-basic: put on either end of the
    // empty range, the basis would otherwise look feasible).
    for (row, range) in [(2, (3.0, 2.0)), (0, (5.0, 4.0))] {
        let mut ws = solved(&lp);
        let r = ws.resolve_ranges(row, &[range], &S).unwrap().unwrap();
        assert_eq!((r.status, r.pivots), (Status::Infeasible, 0), "row {row}");
    }
}

#[test]
fn only_an_optimal_solve_can_be_resolved() {
    let lp = textbook(4.0, 6.0);
    let mut ws = Box::new(Ws::new());
    lp.write(&mut ws);
    assert!(!ws.can_resolve());
    assert_eq!(ws.resolve_ranges(0, &[(-INF, 1.0)], &S).unwrap(), None);
    // An infeasible solve leaves nothing to start from.
    let bad = textbook(4.0, 6.0).row(&[1.0, 1.0], Relation::Ge, 10.0);
    bad.write(&mut ws);
    assert_eq!(ws.solve(&S).unwrap().status, Status::Infeasible);
    assert!(!ws.can_resolve());
    assert_eq!(ws.resolve_ranges(0, &[(-INF, 1.0)], &S).unwrap(), None);
}

#[test]
fn bad_rows_and_bounds_are_errors() {
    let mut ws = solved(&textbook(4.0, 6.0));
    assert!(matches!(
        ws.resolve_ranges(1, &[(-INF, 1.0), (-INF, 1.0)], &S),
        Err(Error::Dimension {
            name: 'b',
            expected: 2,
            found: 3
        })
    ));
    // The NaN's row is named: range 1 from row 1 is row 2.
    assert!(matches!(
        ws.resolve_ranges(1, &[(f64::NAN, 1.0)], &S),
        Err(Error::NonFinite {
            place: Place::Matrix {
                name: 'b',
                row: 1,
                col: 0
            },
            ..
        })
    ));
    assert!(matches!(
        ws.resolve_ranges(0, &[(-INF, 1.0), (f64::NAN, 1.0)], &S),
        Err(Error::NonFinite {
            place: Place::Matrix { row: 1, .. },
            ..
        })
    ));
    // Neither changed the workspace: it still re-solves.
    assert!(ws.can_resolve());
    let r = ws.resolve_ranges(0, &[(-INF, 4.0)], &S).unwrap().unwrap();
    assert!((r.objective - 2.8).abs() < 1e-12);
}

#[test]
fn scaled_rows_take_their_new_bounds_in_the_given_units() {
    // maximise 2x + y  s.t.  1e20 (x + y) <= 3e20,  x - y <= 1: the columns'
    // entries near 1e20 are scaled down inside, which takes the second
    // row's out of the band and scales it up. x = 2, y = 1; the new bounds,
    // in the program's units, give x + y = 5, x - y = 2: x = 3.5, y = 1.5.
    let lp = Lp::new(&[2.0, 1.0])
        .row(&[1e20, 1e20], Relation::Le, 3e20)
        .row(&[1.0, -1.0], Relation::Le, 1.0);
    let mut ws = solved(&lp);
    assert!((ws.result().objective - 5.0).abs() < 1e-12);
    // The second row is scaled up inside (by 2^26): a bound of 1e308 would
    // overflow there, so nothing is re-solved and nothing changes.
    assert_eq!(
        ws.resolve_ranges(0, &[(-INF, 5e20), (-INF, 1e308)], &S)
            .unwrap(),
        None
    );
    assert!(ws.can_resolve());
    assert!((ws.result().objective - 5.0).abs() < 1e-12);
    let r = ws
        .resolve_ranges(0, &[(-INF, 5e20), (-INF, 2.0)], &S)
        .unwrap()
        .unwrap();
    assert_eq!(r.status, Status::Optimal);
    assert!(
        (ws.solution()[0] - 3.5).abs() < 1e-12,
        "{:?}",
        ws.solution()
    );
    assert!(
        (ws.solution()[1] - 1.5).abs() < 1e-12,
        "{:?}",
        ws.solution()
    );
    assert!((r.objective - 8.5).abs() < 1e-12);
}

/// A program the equilibration scales (entries near 1e20 beside entries
/// near 1, so columns are scaled down and rows up), with a variable resting
/// on its upper bound (z <= 0.25: its scaled value is not its value) and
/// a `>=` row with a finite bound: re-solved with new ranges, each time the
/// point and optimum of a cold solve of the changed program, z still on its
/// bound. At the first optimum z = 0.25, x + y = 2.75, x - y = 1 and
/// y >= 0.5 is slack; the third new ranges make y >= 2 bind (x = 1.75,
/// y = 2, objective 6.25).
#[test]
fn a_scaled_program_resolves_as_the_changed_program_solves_cold() {
    let program = |b: [f64; 3]| {
        Lp::new(&[2.0, 1.0, 3.0])
            .bound(2, 0.0, 0.25)
            .row(&[1e20, 1e20, 1e20], Relation::Le, b[0])
            .row(&[1.0, -1.0, 0.0], Relation::Le, b[1])
            .row(&[0.0, 1.0, 0.0], Relation::Ge, b[2])
    };
    let mut ws = solved(&program([3e20, 1.0, 0.5]));
    let close = |a: f64, e: f64| (a - e).abs() <= 1e-12 * (1.0 + e.abs());
    assert!(close(ws.result().objective, 5.375));
    for b in [[5e20, 2.0, 1.0], [4e20, 0.5, 2.0], [3.5e20, 1.5, 0.75]] {
        let r = ws
            .resolve_ranges(0, &[(-INF, b[0]), (-INF, b[1]), (b[2], INF)], &S)
            .unwrap()
            .unwrap();
        let (status, objective, x, _) = program(b).kernel(&S);
        assert_eq!((r.status, status), (Status::Optimal, Status::Optimal));
        assert!(close(r.objective, objective), "{b:?}: {r:?} vs {objective}");
        assert_eq!(ws.solution().len(), x.len());
        for (a, e) in ws.solution().iter().zip(&x) {
            assert!(close(*a, *e), "{b:?}: {:?} vs {x:?}", ws.solution());
        }
        assert_eq!(ws.solution()[2], 0.25);
        if b[2] == 2.0 {
            assert!(close(ws.solution()[1], 2.0) && close(r.objective, 6.25));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// Solved, then re-solved with every row's right-hand side replaced: the
    /// status and the optimum are microlp's on the changed program (1e-9
    /// relative), and the point passes the changed program's rows.
    #[test]
    fn resolving_agrees_with_microlp_on_the_changed_program(
        lp in random_lp(),
        new_b in prop::collection::vec(-6i32..=8, 6),
    ) {
        let mut ws = Box::new(Ws::new());
        lp.write(&mut ws);
        if ws.solve(&S).unwrap().status != Status::Optimal {
            // Nothing to start from (about 3 in 4 of these programs).
            return Ok(());
        }
        let mut changed = lp.clone();
        for (row, &b) in changed.rows.iter_mut().zip(&new_b) {
            row.2 = f64::from(b);
        }
        let r = ws.resolve_ranges(0, &ranges(&changed), &S).unwrap().unwrap();
        match changed.microlp() {
            Ok(zr) => {
                prop_assert_eq!(r.status, Status::Optimal, "microlp optimum {}", zr);
                prop_assert!((r.objective - zr).abs() <= 1e-9 * (1.0 + zr.abs()),
                    "{} vs {}", r.objective, zr);
                changed.verify(ws.solution(), r.objective);
            }
            Err(microlp::Error::Infeasible) => prop_assert_eq!(r.status, Status::Infeasible),
            Err(e) => prop_assert!(false, "microlp: {:?} (kernel {:?})", e, r.status),
        }
    }
}
