//! The ratio test's loops over the rows, on slices of the workspace (a
//! [`RatioRows`] view): their code exists once per scalar type, not once per
//! workspace capacity (each `SimplexWorkspace<T, L>` a firmware build holds
//! would otherwise carry its own copy).

use super::SimplexSettings;
use super::ratio::{Entering, Pass1};
use crate::linalg::real::Real;
use crate::mat::{at, idx, put};

/// The rows of a workspace as the ratio test reads them: the tableau, the
/// basis, the point and the bounds, and the per-row results it writes.
pub(super) struct RatioRows<'a, R: Real> {
    /// The tableau's entries, row i at `i * n`.
    pub cells: &'a [R],
    /// Structural variables (the tableau's row stride).
    pub n: usize,
    /// Rows.
    pub m: usize,
    /// Per row: its basic variable.
    pub row_var: &'a [usize],
    /// The point and the bounds, per variable.
    pub x: &'a [R],
    /// Lower bounds.
    pub lo: &'a [R],
    /// Upper bounds.
    pub hi: &'a [R],
    /// Per row: its exact ratio in the current ratio test (+inf: no block).
    pub ratio: &'a mut [R],
    /// Per row: an infeasible basic the current Phase I step makes feasible.
    pub passing: &'a mut [bool],
}

impl<R: Real> RatioRows<'_, R> {
    /// Column q's entry in row i.
    #[inline]
    fn t(&self, i: usize, q: usize) -> R {
        at(self.cells, i * self.n + q)
    }

    /// Row i's [`basic_violation`].
    #[inline]
    fn infeasibility(&self, i: usize, s: &SimplexSettings) -> R {
        basic_violation(i, self.row_var, [self.x, self.lo, self.hi], s)
    }

    /// Pass 1's loop for a Phase II step or a textbook Phase I step (out of
    /// line: one call per iteration, one copy per scalar type).
    #[inline(never)]
    pub fn pass1(
        &mut self,
        e: &Entering<R>,
        span: R,
        phase1: bool,
        s: &SimplexSettings,
    ) -> Pass1<R> {
        self.pass1_rows::<false>(e, span, phase1, s)
    }

    /// Pass 1's loop for a long Phase I step, out of line (one call per
    /// Phase I iteration, one copy per scalar type).
    #[inline(never)]
    pub fn pass1_long(&mut self, e: &Entering<R>, span: R, s: &SimplexSettings) -> Pass1<R> {
        self.pass1_rows::<true>(e, span, true, s)
    }

    /// Pass 1's loop over the rows (see `SimplexWorkspace::ratio_pass1`),
    /// from the entering variable's span; `LONG`: a Phase I step whose
    /// infeasible rows getting feasible are marked passing instead of
    /// blocking (with `phase1` true).
    #[inline(always)]
    fn pass1_rows<const LONG: bool>(
        &mut self,
        e: &Entering<R>,
        span: R,
        phase1: bool,
        s: &SimplexSettings,
    ) -> Pass1<R> {
        let (q, dir) = (e.col, e.dir);
        let mut p = Pass1 {
            span,
            theta_max: span, // +inf unless both bounds are finite
            theta_min: span, // the textbook (exact) ratio
            // A row whose entry is too small to pivot on does not block,
            // but its basic still moves: then feasibility must be
            // re-checked.
            unblocked_move: false,
            passing: false,
        };
        for i in 0..self.m {
            let a = self.t(i, q);
            p.unblocked_move |= a != R::ZERO && a.abs() <= R::from_f64(s.pivot_tol);
            let w = if phase1 {
                self.infeasibility(i, s)
            } else {
                R::ZERO
            };
            let mut passing = false;
            let exact = match self.row_ratio(i, a, dir, w, s) {
                // Infeasible, getting feasible: the long step decides.
                Some((exact, _)) if LONG && w != R::ZERO => {
                    passing = true;
                    exact
                }
                Some((exact, relaxed)) => {
                    p.theta_max = p.theta_max.min(relaxed);
                    p.theta_min = p.theta_min.min(exact);
                    exact
                }
                None => R::INFINITY,
            };
            if LONG {
                p.passing |= passing;
                put(self.passing, i, passing);
            }
            // Kept for pass 2 (+inf: the row does not block).
            put(self.ratio, i, exact);
        }
        p
    }

    /// The long Phase I step (the piecewise-linear ratio test): moving the
    /// entering column `e` at most `limit` (pass 1's step, or the span to
    /// its own bound if shorter), the sum of infeasibilities falls at rate
    /// `e.mag` until the first passing row (see
    /// `ratio_pass1`) gets feasible, then at `e.mag`
    /// minus that row's `|T_iq|`, and so on. The passing rows are visited in
    /// order of their ratios; the step stops at the row where the rate
    /// falls to `otol` or below, or at a row that would cross its other
    /// bound within `limit` (so no row passes a bound it is not meant to):
    /// `Some` with that row and its ratio, the row to pivot on, landing on
    /// the bound it violated. `None` when every passing row within `limit`
    /// was passed: the step is pass 1's, and the rows passed have ratio
    /// `+inf`, so pass 2 does not pick them. Each stop lowers the sum of
    /// infeasibilities by at least as much as the textbook step, which
    /// stops at the first of those rows, so Phase I needs fewer pivots.
    #[inline(never)]
    pub fn long_step(&mut self, e: &Entering<R>, limit: R, otol: R) -> Option<(usize, R)> {
        let mut slope = e.mag;
        for _ in 0..self.m {
            // The passing row of the smallest ratio below the limit.
            let mut next: Option<(usize, R)> = None;
            for (i, (&p, &t)) in self
                .passing
                .iter()
                .zip(self.ratio.iter())
                .enumerate()
                .take(self.m)
            {
                if p && t <= limit && next.is_none_or(|(_, b)| t < b) {
                    next = Some((i, t));
                }
            }
            let (k, t) = next?;
            let rate = self.t(k, e.col) * e.dir;
            slope -= rate.abs();
            if slope <= otol || self.far_bound_ratio(k, rate) < limit {
                return Some((k, t));
            }
            // Passed: feasible from here on, and no longer a pivot row.
            put(self.passing, k, false);
            put(self.ratio, k, R::INFINITY);
        }
        None
    }

    /// The step at which infeasible row k's basic, moving at `rate` towards
    /// the bound it violates, reaches its other bound (+inf: none).
    fn far_bound_ratio(&self, k: usize, rate: R) -> R {
        let v = idx(self.row_var, k);
        let x = at(self.x, v);
        if rate > R::ZERO {
            (at(self.hi, v) - x) / rate
        } else {
            (at(self.lo, v) - x) / rate
        }
    }

    /// Ratio of row i, whose entry in the entering column is `a`, for that
    /// column moving in direction `dir` (`w`: the row's
    /// [`basic_violation`] in Phase I, else 0):
    /// `(exact, relaxed)` steps at which its basic variable blocks, or `None`
    /// when it does not block (too small an entry, or no bound ahead).
    #[inline]
    fn row_ratio(&self, i: usize, a: R, dir: R, w: R, s: &SimplexSettings) -> Option<(R, R)> {
        if a.abs() <= R::from_f64(s.pivot_tol) {
            return None;
        }
        let rate = a * dir;
        let v = idx(self.row_var, i);
        let (x, lo, hi) = (at(self.x, v), at(self.lo, v), at(self.hi, v));
        if w > R::ZERO {
            // Below lo: blocks when it becomes feasible.
            return (rate > R::ZERO).then(|| {
                let t = (lo - x) / rate;
                (t, t)
            });
        }
        if w < R::ZERO {
            return (rate < R::ZERO).then(|| {
                let t = (x - hi) / -rate;
                (t, t)
            });
        }
        // One division per blocking row: both ratios share 1 / |rate|.
        if rate > R::ZERO {
            hi.is_finite().then(|| {
                let inv = R::ONE / rate;
                let t = ((hi - x) * inv).max(R::ZERO);
                let r = ((hi + s.ftol(hi) - x) * inv).max(R::ZERO);
                (t, r)
            })
        } else {
            lo.is_finite().then(|| {
                let inv = -R::ONE / rate;
                let t = ((x - lo) * inv).max(R::ZERO);
                let r = ((x - lo + s.ftol(lo)) * inv).max(R::ZERO);
                (t, r)
            })
        }
    }
}

/// -1, 0, +1: the basic variable of row i (`row_var`) below its lower bound
/// (+1: it wants to increase), within its bounds to the feasibility
/// tolerance (0), above its upper bound (-1); `[x, lo, hi]` per variable.
#[inline]
pub(super) fn basic_violation<R: Real>(
    i: usize,
    row_var: &[usize],
    [x, lo, hi]: [&[R]; 3],
    s: &SimplexSettings,
) -> R {
    let v = idx(row_var, i);
    let (x, lo, hi) = (at(x, v), at(lo, v), at(hi, v));
    if x < lo - s.ftol(lo) {
        R::ONE
    } else if x > hi + s.ftol(hi) {
        -R::ONE
    } else {
        R::ZERO
    }
}
