//! One cycle's answer: the status (kept apart from errors), lambda, tau,
//! the grip, each contact's friction use on the exact Coulomb cone, the
//! limits at their bounds and, when the wrench cannot be resisted, which
//! family of limits the simplex's last point violates.

use crate::force::LpOutcome;
use crate::linalg::real::Real;
use crate::simplex::Status;

use super::request::Objective;

/// Whether the grasp can resist the wrench.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resist {
    /// lambda satisfies every row of the program (margin objective: and
    /// d* >= -closed_tol, inside every cone).
    Resisted,
    /// No lambda within the cones and limits balances g.
    CannotResist,
    /// The simplex stopped at its pivot limit (or could not certify).
    Solver(Status),
    /// The simplex reported an optimum whose point fails the independent
    /// check of [`crate::force::LpOutcome::violation`]: no verdict.
    Inaccurate,
}

impl Resist {
    /// The status of a solve whose checked LP outcome is `out`: `Inaccurate`
    /// when the simplex's optimum failed the independent check; `Resisted`
    /// at a checked optimum (for the margin objective only when d* >=
    /// -closed_tol: inside every cone); `CannotResist` at any other optimum
    /// or when Phase I proved the program infeasible; otherwise the
    /// simplex's own outcome.
    pub(crate) fn of(out: &LpOutcome, margin_objective: bool, closed_tol: f64) -> Resist {
        match (out.result.status, out.d) {
            _ if out.inaccurate() => Resist::Inaccurate,
            (Status::Optimal, Some(d)) if !margin_objective || d >= -closed_tol => Resist::Resisted,
            (Status::Optimal, _) | (Status::Infeasible, _) => Resist::CannotResist,
            (s, _) => Resist::Solver(s),
        }
    }

    /// "resisted", "cannot_resist", "inaccurate", or the simplex's status
    /// name with `_` for spaces ("iteration_limit", "numerical_trouble").
    pub fn key(self) -> &'static str {
        match self {
            Resist::Resisted => "resisted",
            Resist::CannotResist => "cannot_resist",
            Resist::Inaccurate => "inaccurate",
            Resist::Solver(Status::Optimal) => "optimal",
            Resist::Solver(Status::Infeasible) => "infeasible",
            Resist::Solver(Status::Unbounded) => "unbounded",
            Resist::Solver(Status::IterationLimit) => "iteration_limit",
            Resist::Solver(Status::Numerical) => "numerical_trouble",
        }
    }
}

/// Which limits of one contact are at their bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ContactLimits {
    /// A face of its linearised cone (with mu / s) holds with equality: the
    /// contact is at its friction limit.
    pub friction: bool,
    /// lambda_n = f_min.
    pub f_min: bool,
    /// lambda_n = f_max.
    pub f_max: bool,
}

impl ContactLimits {
    /// No limit active.
    pub const NONE: ContactLimits = ContactLimits {
        friction: false,
        f_min: false,
        f_max: false,
    };
}

/// A joint load at one of its limits.
///
/// The discriminants start at 1 so that `None: Option<TorqueBound>` is the
/// byte 0 and the solver's buffers stay all-zero at construction (checked by
/// the link check's `zero` module).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum TorqueBound {
    /// (J^T lambda)_j = -tau_max_j.
    Lower = 1,
    /// (J^T lambda)_j = +tau_max_j.
    Upper = 2,
}

/// The families of limits that block when the wrench cannot be resisted:
/// those with a row violated, or at its bound, at the simplex's last point
/// (Phase I's point of least total violation, or for the margin objective
/// the optimum with d* < 0). The equilibrium rows block when violated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Blocking {
    /// `G lambda = -g` itself: g is outside the range of G.
    pub equilibrium: bool,
    /// A cone face: friction (with mu / s) cannot hold the load.
    pub friction: bool,
    /// f_min or f_max.
    pub force_limits: bool,
    /// A joint torque limit.
    pub torque_limits: bool,
    /// The budget on the normal forces (margin objective, at its bound).
    pub budget: bool,
}

/// One cycle's answer of [`crate::ContactForceSolver::forces`] (and of
/// [`crate::ContactForceSolver::resist`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForces<'a, R: Real = f64> {
    /// Resisted or not.
    pub status: Resist,
    /// The objective solved.
    pub objective: Objective,
    /// Margin objective: d*, the smallest face slack (`None` when the LP had
    /// no verified optimum, and for the grip objective).
    pub margin: Option<f64>,
    /// The sum of the normal components of lambda, when the LP had a
    /// verified optimum (grip objective: the least grip).
    pub grip: Option<f64>,
    /// When not resisted: which families of limits block (`None`
    /// for the simplex's own outcomes and when resisted).
    pub reason: Option<Blocking>,
    /// The LP's outcome (its `d` is the LP's optimum: d* for the margin
    /// objective, minus the grip for the grip objective). Its pivots are
    /// the cycle's: when a cold cycle's program on N(G) gave neither a
    /// verified optimum nor an infeasibility and the printed program
    /// answered (`null_space` false), the pivots of both solves.
    pub lp: LpOutcome,
    /// The solve started from the last cycle's basis.
    pub warm: bool,
    /// The program was solved in the coordinates of N(G), lambda =
    /// lambda_p + N y (a cold cycle on a well-conditioned G; see
    /// [`crate::controller::program`], "Cold cycles"); its point was
    /// checked against the printed program like every other.
    pub null_space: bool,
    pub(crate) lambda: &'a [R],
    pub(crate) tau: &'a [R],
    pub(crate) friction_use: &'a [Option<R>],
    pub(crate) contact_limits: &'a [ContactLimits],
    pub(crate) joint_limits: &'a [Option<TorqueBound>],
}

impl<R: Real> ContactForces<'_, R> {
    /// Wrench intensities lambda (l entries, each contact's (n, t, o[, m_n])
    /// in its frame); when the status is not [`Resist::Resisted`], the LP's
    /// last point (or zeros).
    pub fn lambda(&self) -> &[R] {
        self.lambda
    }

    /// Joint loads tau = J^T lambda (n_q entries).
    pub fn tau(&self) -> &[R] {
        self.tau
    }

    /// Per contact: its friction use `|lambda_t| / (mu_i lambda_n)` on the
    /// exact Coulomb cone (|lambda_t| the Euclidean norm of the tangential
    /// components, with the true mu_i, not mu_i / s): 1 on the Coulomb cone,
    /// at most 1 / s inside the inscribed cones of the program. `None` for a
    /// frictionless (PwoF) contact and where mu_i lambda_n is not positive.
    pub fn friction_use(&self) -> &[Option<R>] {
        self.friction_use
    }

    /// Per contact: the limits at their bounds.
    pub fn contact_limits(&self) -> &[ContactLimits] {
        self.contact_limits
    }

    /// Per joint: the torque limit its load is at, if any.
    pub fn joint_limits(&self) -> &[Option<TorqueBound>] {
        self.joint_limits
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplex::{SimplexResult, SimplexSettings};

    /// The program's outcome with status `status`, objective `d` and the
    /// point's relative violation `violation`, checked as the solver checks
    /// it (tolerance 2e-8 with the default settings).
    fn outcome(status: Status, d: f64, violation: f64) -> LpOutcome {
        let r = SimplexResult {
            status,
            objective: d,
            pivots: 2,
        };
        LpOutcome::verified(r, violation, &SimplexSettings::DEFAULT)
    }

    /// An optimum whose point fails the independent check (violation 1e-3)
    /// is `Inaccurate` for both objectives, never resisted or not; a checked
    /// optimum is resisted for the grip objective whatever its value, and
    /// for the margin objective only at d* >= -closed_tol.
    #[test]
    fn each_outcome_has_its_status() {
        let tol = 1e-9;
        let bad = outcome(Status::Optimal, 0.5, 1e-3);
        assert_eq!(Resist::of(&bad, false, tol), Resist::Inaccurate);
        assert_eq!(Resist::of(&bad, true, tol), Resist::Inaccurate);
        let low = outcome(Status::Optimal, -2e-9, 0.0);
        assert_eq!(Resist::of(&low, false, tol), Resist::Resisted);
        assert_eq!(Resist::of(&low, true, tol), Resist::CannotResist);
        let edge = outcome(Status::Optimal, -1e-9, 0.0);
        assert_eq!(Resist::of(&edge, true, tol), Resist::Resisted);
        let none = outcome(Status::Infeasible, f64::NEG_INFINITY, 0.0);
        assert_eq!(Resist::of(&none, false, tol), Resist::CannotResist);
        let stop = outcome(Status::IterationLimit, 0.0, 0.0);
        assert_eq!(
            Resist::of(&stop, true, tol),
            Resist::Solver(Status::IterationLimit)
        );
    }

    /// The JSON `status` values of `grasp forces` (issue text and SPEC:
    /// `resisted`, `cannot_resist`, or the simplex's outcome), distinct.
    #[test]
    fn each_status_has_its_json_key() {
        let all = [
            (Resist::Resisted, "resisted"),
            (Resist::CannotResist, "cannot_resist"),
            (Resist::Inaccurate, "inaccurate"),
            (Resist::Solver(Status::Optimal), "optimal"),
            (Resist::Solver(Status::Infeasible), "infeasible"),
            (Resist::Solver(Status::Unbounded), "unbounded"),
            (Resist::Solver(Status::IterationLimit), "iteration_limit"),
            (Resist::Solver(Status::Numerical), "numerical_trouble"),
        ];
        for (r, key) in all {
            assert_eq!(r.key(), key);
        }
    }
}
