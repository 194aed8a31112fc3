//! The verdict of the Approximate Force Closure Test (section 28.5.2,
//! Definitions 9 and 10): the result of [`crate::force::force_closure`],
//! why a grasp is not force closed, and step 2's reading of LP2's checked
//! outcome.

use crate::lp::verify::LpOutcome;
use crate::simplex::Status;

/// Why a grasp is not force closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NotForceClosed {
    /// Step 1: rank(G) < n_nu.
    RankDeficient {
        /// rank(G).
        rank: usize,
        /// n_nu.
        n_nu: usize,
    },
    /// Step 2: LP2's d* = 0, no frictional form closure.
    NoFrictionalFormClosure,
    /// N(G) ∩ N(J^T) != 0 (Definition 10): some internal forces cannot be
    /// controlled by the joints.
    UncontrollableInternalForces {
        /// dim N(G) ∩ N(J^T).
        dim: usize,
    },
    /// An LP ended without an optimum (pivot limit).
    Solver(Status),
    /// The simplex reported an optimum whose point fails the independent
    /// check (a numerical failure; the verdict is withheld).
    Inaccurate {
        /// The largest relative violation found ([`LpOutcome::violation`]).
        violation: f64,
    },
}

impl core::fmt::Display for NotForceClosed {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            NotForceClosed::RankDeficient { rank, n_nu } => {
                write!(f, "rank(G) = {rank} < n_nu = {n_nu}")
            }
            NotForceClosed::NoFrictionalFormClosure => {
                f.write_str("LP2: d* = 0, no frictional form closure")
            }
            NotForceClosed::UncontrollableInternalForces { dim } => {
                write!(
                    f,
                    "dim N(G) ∩ N(J^T) = {dim} > 0: internal forces not controllable"
                )
            }
            NotForceClosed::Solver(s) => write!(f, "LP solver stopped: {s}"),
            NotForceClosed::Inaccurate { violation } => write!(
                f,
                "the LP's optimal point fails the independent check (relative violation {})",
                crate::error::Num(violation)
            ),
        }
    }
}

/// The verdict of the Approximate Force Closure Test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceClosure {
    /// rank(G) (step 1).
    pub rank_g: usize,
    /// LP2 (step 2), when the rank test passed.
    pub lp2: Option<LpOutcome>,
    /// LP2's d* (the JSON key `d_lp2`): `None` when LP2 was not solved or
    /// had no verified optimum.
    pub d_lp2: Option<f64>,
    /// rank(G) = n_nu and LP2's d* > closed_tol (Definition 9).
    pub frictional_form_closure: bool,
    /// LP3 (step 3), when frictional form closure holds and LP3 was solved
    /// (not [`lp3_skipped`](Self::lp3_skipped)).
    pub lp3: Option<LpOutcome>,
    /// LP3's d*: when solved and verified, or 0 when skipped.
    pub d_lp3: Option<f64>,
    /// LP3 was not solved because its d* is implied: with N(G) ∩ N(J^T) = 0
    /// its constraints G lambda = 0, J^T lambda = 0 leave lambda = 0 alone,
    /// so the normal components are 0 and d* = 0 exactly (`d_lp3` is
    /// `Some(0.0)`, what the LP returns).
    pub lp3_skipped: bool,
    /// The exact condition N(G) ∩ N(J^T) = 0.
    pub internal_forces_controllable: bool,
    /// Definition 10: frictional form closure and N(G) ∩ N(J^T) = 0.
    pub closed: bool,
    /// Why not closed (the first step that failed).
    pub reason: Option<NotForceClosed>,
    /// LP2's or LP3's d* lies within the verdict band of `closed_tol`
    /// ([`crate::Real::in_band`]): the verdict is not resolved at the
    /// precision of the analysis (never in `f64`; the ranks it starts from
    /// have their own flag, [`crate::subspace::Subspaces::marginal`]).
    pub marginal: bool,
}

/// Step 2 of the test on LP2's checked outcome: frictional form closure when
/// d* > `closed_tol`; otherwise why not (an optimum that failed the
/// independent check is `Inaccurate`, an LP without optimum the simplex's
/// outcome, d* <= `closed_tol` no frictional form closure).
pub(super) fn lp2_verdict(r2: &LpOutcome, closed_tol: f64) -> Result<(), NotForceClosed> {
    match r2.d {
        None if r2.inaccurate() => Err(NotForceClosed::Inaccurate {
            violation: r2.violation,
        }),
        None => Err(NotForceClosed::Solver(r2.result.status)),
        Some(d) if d <= closed_tol => Err(NotForceClosed::NoFrictionalFormClosure),
        Some(_) => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::simplex::{SimplexResult, SimplexSettings};
    use std::format;

    /// LP2's outcome with status `status`, objective `d` and the point's
    /// relative violation `violation`, checked as the force program checks
    /// it (`LpOutcome::verified`, tolerance 2e-8 with the default settings).
    fn outcome(status: Status, d: f64, violation: f64) -> LpOutcome {
        let r = SimplexResult {
            status,
            objective: d,
            pivots: 3,
        };
        LpOutcome::verified(r, violation, &SimplexSettings::DEFAULT)
    }

    /// The optimum that fails the independent check (violation 1e-3, far
    /// above the 2e-8 the check accepts) is no verdict, and says by how much
    /// it failed; the simplex's outcome, not "optimal", is kept for the
    /// other failures. Mutating either guard changes the reason.
    #[test]
    fn lp2_outcomes_map_to_their_reasons() {
        let tol = 1e-9;
        assert_eq!(
            lp2_verdict(&outcome(Status::Optimal, 0.5, 1e-3), tol),
            Err(NotForceClosed::Inaccurate { violation: 1e-3 })
        );
        assert_eq!(
            lp2_verdict(&outcome(Status::IterationLimit, 0.5, 0.0), tol),
            Err(NotForceClosed::Solver(Status::IterationLimit))
        );
        assert_eq!(
            lp2_verdict(&outcome(Status::Optimal, 1e-9, 0.0), tol),
            Err(NotForceClosed::NoFrictionalFormClosure)
        );
        assert_eq!(
            lp2_verdict(&outcome(Status::Optimal, 2e-9, 0.0), tol),
            Ok(())
        );
    }

    /// Each reason prints its own text (the report and the CLI show it).
    #[test]
    fn reasons_print_what_failed() {
        let cases = [
            (
                NotForceClosed::RankDeficient { rank: 5, n_nu: 6 },
                "rank(G) = 5 < n_nu = 6",
            ),
            (
                NotForceClosed::NoFrictionalFormClosure,
                "LP2: d* = 0, no frictional form closure",
            ),
            (
                NotForceClosed::UncontrollableInternalForces { dim: 2 },
                "dim N(G) ∩ N(J^T) = 2 > 0: internal forces not controllable",
            ),
            (
                NotForceClosed::Inaccurate { violation: 1e-3 },
                "the LP's optimal point fails the independent check (relative violation 1.00000e-3)",
            ),
        ];
        for (reason, text) in cases {
            assert_eq!(format!("{reason}"), text);
        }
        let stop = format!("{}", NotForceClosed::Solver(Status::IterationLimit));
        assert!(stop.starts_with("LP solver stopped: "), "{stop}");
        assert!(stop.len() > "LP solver stopped: ".len(), "{stop}");
    }
}
