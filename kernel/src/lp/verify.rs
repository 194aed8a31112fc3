//! The independent check of an LP's answer: every optimal point the
//! simplex returns is re-checked against the printed program (rows rebuilt
//! from G, F, J^T and the right-hand sides, not from the simplex's tableau),
//! and accepted only within a stated relative violation. An answer that
//! fails is `Inaccurate`, never a verdict.

use crate::linalg::mat::dot_abs;
use crate::linalg::real::Real;
use crate::simplex::{Relation, SimplexResult, SimplexSettings, Status};

/// The independent check of an optimal point accepts a relative violation of
/// at most `VERIFY_FACTOR * (feasibility_abs + feasibility_rel)` of the
/// simplex's settings (2e-8 with the defaults).
pub const VERIFY_FACTOR: f64 = 10.0;

/// The largest relative row violation the independent check accepts with
/// these simplex settings: [`VERIFY_FACTOR`] times the feasibility tolerances.
pub fn tolerance(lp: &SimplexSettings) -> f64 {
    VERIFY_FACTOR * (lp.feasibility_abs + lp.feasibility_rel)
}

/// Whether the independent check accepts a point whose largest relative row
/// violation is `violation`: `violation <= tolerance(lp)` (NaN is refused).
pub fn accepts(violation: f64, lp: &SimplexSettings) -> bool {
    violation <= tolerance(lp)
}

/// One LP's outcome: d* when optimal and verified.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LpOutcome {
    /// d*, the optimum: `None` unless [`Status::Optimal`] *and* the point
    /// passed the independent check (see [`LpOutcome::violation`]).
    pub d: Option<f64>,
    /// The simplex's result.
    pub result: SimplexResult,
    /// The largest relative violation of any row of the printed program by
    /// the returned point, recomputed from G, F (or J^T) and the right-hand
    /// sides, not from the simplex's tableau: each row `a^T x (rel) b`
    /// contributes `violation / (1 + sum_k |a_k x_k| + |b|)`.
    pub violation: f64,
}

impl LpOutcome {
    /// The point failed the independent check: the simplex said optimal but
    /// its point violates the program (a numerical failure, reported, never
    /// a wrong verdict).
    pub fn inaccurate(&self) -> bool {
        self.result.status == Status::Optimal && self.d.is_none()
    }

    /// The outcome of `r` whose point has relative violation `violation`.
    pub(crate) fn verified(r: SimplexResult, violation: f64, lp: &SimplexSettings) -> Self {
        let ok = r.status == Status::Optimal && accepts(violation, lp);
        Self {
            d: ok.then_some(r.objective),
            result: r,
            violation,
        }
    }
}

/// Accumulates the largest relative row violation of a point, computed in
/// the scalar `R` of the program (the tolerance it is held to,
/// [`tolerance`], follows the simplex settings of that scalar).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Violation<R: Real = f64>(pub(crate) R);

impl<R: Real> Violation<R> {
    /// Row `sum_k terms (rel) b` with `sum` its value and `abs` the sum of the
    /// absolute values of its terms: `violation / (1 + abs + |b|)`.
    pub(crate) fn row(&mut self, sum: R, abs: R, rel: Relation, b: R) {
        self.add(Self::relative(sum, abs, rel, b));
    }

    /// The relative violation of one row (as [`row`](Self::row) measures
    /// it), NaN as infinite.
    #[inline]
    pub(crate) fn relative(sum: R, abs: R, rel: Relation, b: R) -> R {
        let v = match rel {
            Relation::Eq => (sum - b).abs(),
            Relation::Le => (sum - b).max(R::ZERO),
            Relation::Ge => (b - sum).max(R::ZERO),
        };
        let r = v / (R::ONE + abs + b.abs());
        // A NaN violation counts as infinite.
        if r.is_nan() { R::INFINITY } else { r }
    }

    /// Takes in a relative violation from [`relative`](Self::relative).
    #[inline]
    pub(crate) fn add(&mut self, r: R) {
        self.0 = self.0.max(r);
    }

    /// Row `a . x (rel) b`.
    pub(crate) fn dot_row(
        &mut self,
        a: impl IntoIterator<Item = R>,
        x: impl IntoIterator<Item = R>,
        rel: Relation,
        b: R,
    ) {
        let (sum, abs) = dot_abs(a, x);
        self.row(sum, abs, rel, b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(status: Status, objective: f64) -> SimplexResult {
        SimplexResult {
            status,
            objective,
            pivots: 3,
        }
    }

    #[test]
    fn only_a_checked_optimum_has_a_value() {
        let lp = SimplexSettings::DEFAULT;
        let ok = LpOutcome::verified(result(Status::Optimal, 0.25), 0.0, &lp);
        assert_eq!(ok.d, Some(0.25));
        assert!(!ok.inaccurate());
        // The simplex said optimal, the check refused the point: inaccurate.
        let bad = LpOutcome::verified(result(Status::Optimal, 0.25), 1.0, &lp);
        assert_eq!(bad.d, None);
        assert!(bad.inaccurate());
        // Another outcome has no value and is not an inaccurate optimum,
        // however small the violation.
        for s in [
            Status::Infeasible,
            Status::Unbounded,
            Status::IterationLimit,
        ] {
            let o = LpOutcome::verified(result(s, f64::NEG_INFINITY), 0.0, &lp);
            assert_eq!(o.d, None);
            assert!(!o.inaccurate(), "{s:?}");
        }
    }
}
