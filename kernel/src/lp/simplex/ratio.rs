//! Pricing (Dantzig's rule, Bland's rule after a degenerate stall) and the
//! ratio test (Harris' two passes, the textbook test under Bland's rule).

use super::{SimplexSettings, SimplexWorkspace, put_bool};
use crate::linalg::real::Real;
use crate::mat::{at, idx, put};

/// A pivot whose objective gain is at most this fraction of the feasibility
/// tolerance counts as degenerate (for the switch to Bland's rule).
pub(super) const DEGENERATE_GAIN: f64 = 1e-3;

/// What pass 1 of the ratio test found.
#[derive(Debug, Clone, Copy)]
pub(super) struct Pass1<R: Real = f64> {
    /// The entering variable's span to its own bound ahead (+inf: none).
    pub span: R,
    /// The step the blocking rows allow (+inf: none blocks).
    pub theta_max: R,
    /// The textbook (exact) ratio: the smallest blocking row's.
    pub theta_min: R,
    /// A row whose entry is too small to block moves.
    pub unblocked_move: bool,
    /// Some row is marked passing (for the long Phase I step).
    pub passing: bool,
}

/// The entering column pricing chose.
#[derive(Debug, Clone, Copy)]
pub(super) struct Entering<R: Real = f64> {
    /// Its live column.
    pub col: usize,
    /// +1: the variable increases; -1: it decreases.
    pub dir: R,
    /// |reduced cost|.
    pub mag: R,
    /// Its variable.
    pub var: usize,
}

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// Phase I costs into `cost1`: the sum of the tableau rows of the
    /// infeasible basics, signed. Returns whether any basic is infeasible.
    #[inline(always)]
    pub(super) fn phase1_costs(&mut self, s: &SimplexSettings) -> bool {
        let (n, nc) = (self.prog.n, self.tab.ncols);
        let mut phase1 = false;
        if let Some(c1) = self.price.cost1.get_mut(..nc) {
            for v in c1.iter_mut() {
                *v = R::ZERO;
            }
        }
        for i in 0..self.prog.m {
            let w = self.infeasibility(i, s);
            if w != R::ZERO {
                phase1 = true;
                let row = self.tab.cells.get(i * n..i * n + nc).unwrap_or(&[]);
                if let Some(c1) = self.price.cost1.get_mut(..nc) {
                    for (c, &a) in c1.iter_mut().zip(row) {
                        *c += w * a;
                    }
                }
            }
        }
        phase1
    }

    /// Pricing: the entering column (Dantzig's largest |reduced cost|, or
    /// Bland's smallest index), and whether an eligible column was skipped
    /// as rejected. `tol` is the optimality tolerance of the scaled program
    /// and, when a line was scaled down, the tolerance in the program's own
    /// units: a line `v` with `unscale_v < 1` then needs only
    /// `|r| > min(tol, own * unscale_v)` (its reduced cost in its own units,
    /// `r / unscale_v`, above `own`), so a column whose cost the scaling
    /// shrank is still priced by what it gains in the program as given.
    #[inline(always)]
    pub(super) fn price_in(
        &self,
        phase1: bool,
        tol: (R, Option<R>),
        bland: bool,
    ) -> (Option<Entering<R>>, bool) {
        match tol {
            (all, Some(own)) => {
                self.price_with(phase1, bland, |v| all.min(own * at(&self.scale.unscale, v)))
            }
            (all, None) => self.price_with(phase1, bland, |_| all),
        }
    }

    /// [`price_in`](Self::price_in) with the tolerance of each line `v`
    /// given by `otol(v)` (one loop per kind of tolerance).
    #[inline(always)]
    fn price_with(
        &self,
        phase1: bool,
        bland: bool,
        otol: impl Fn(usize) -> R,
    ) -> (Option<Entering<R>>, bool) {
        let costs = if phase1 {
            &self.price.cost1
        } else {
            &self.tab.dj
        };
        let mut enter: Option<Entering<R>> = None;
        let mut skipped = false;
        for k in 0..self.tab.ncols {
            let v = idx(&self.tab.col_var, k);
            let r = at(costs, k);
            let xv = at(&self.prog.x, v);
            let otol = otol(v);
            let dir = if r > otol && xv < at(&self.prog.hi, v) {
                R::ONE
            } else if r < -otol && xv > at(&self.prog.lo, v) {
                -R::ONE
            } else {
                continue;
            };
            if self.price.rejected.get(k).copied().unwrap_or(true) {
                skipped = true;
                continue;
            }
            let mag = r.abs();
            if preferred(bland, mag, v, enter.map(|e| (e.mag, e.var))) {
                enter = Some(Entering {
                    col: k,
                    dir,
                    mag,
                    var: v,
                });
            }
        }
        (enter, skipped)
    }

    /// Ratio test, pass 1 (Harris): the largest step with every bound
    /// relaxed by its feasibility tolerance (under Bland's rule the textbook
    /// ratio), each row's exact ratio kept in `ratio` for pass 2. Returns
    /// the entering variable's span to its own bound ahead, that step, and
    /// whether a row too small to block moves.
    ///
    /// In Phase I, except under Bland's rule, an infeasible basic the step
    /// makes feasible does not block here: it is marked `passing`, its
    /// ratio the step at which it gets there, for [`long_step`](Self::long_step).
    #[inline(always)]
    pub(super) fn ratio_pass1(
        &mut self,
        e: &Entering<R>,
        phase1: bool,
        bland: bool,
        s: &SimplexSettings,
    ) -> Pass1<R> {
        // How far the entering variable can move before its own bound
        // ahead (+inf when it has none). A non-basic sits on a bound
        // exactly (the steps land it there), except a free one or
        // one a rebuild left between its bounds: measured from x, not
        // as hi - lo, so it never steps past that bound.
        let xq = at(&self.prog.x, e.var);
        let span = if e.dir > R::ZERO {
            at(&self.prog.hi, e.var) - xq
        } else {
            xq - at(&self.prog.lo, e.var)
        }
        .max(R::ZERO);
        // One loop per kind of step, so Phase II's rows pay for no
        // passing-row test.
        let mut p = if phase1 && !bland {
            self.pass1_rows::<true>(e, span, true, s)
        } else {
            self.pass1_rows::<false>(e, span, phase1, s)
        };
        if bland {
            // Bland's rule terminates with the textbook ratio test only:
            // the rows of the smallest exact ratio.
            p.theta_max = p.theta_min;
        }
        p
    }

    /// Pass 1's loop over the rows (see [`ratio_pass1`](Self::ratio_pass1)),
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
        for i in 0..self.prog.m {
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
                put_bool(&mut self.price.passing, i, passing);
            }
            // Kept for pass 2 (+inf: the row does not block).
            put(&mut self.price.ratio, i, exact);
        }
        p
    }

    /// The long Phase I step (the piecewise-linear ratio test): moving the
    /// entering column `e` at most `limit` (pass 1's step, or the span to
    /// its own bound if shorter), the sum of infeasibilities falls at rate
    /// `e.mag` until the first passing row (see
    /// [`ratio_pass1`](Self::ratio_pass1)) gets feasible, then at `e.mag`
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
    pub(super) fn long_step(&mut self, e: &Entering<R>, limit: R, otol: R) -> Option<(usize, R)> {
        let mut slope = e.mag;
        for _ in 0..self.prog.m {
            // The passing row of the smallest ratio below the limit.
            let mut next: Option<(usize, R)> = None;
            for (i, (&p, &t)) in self
                .price
                .passing
                .iter()
                .zip(&self.price.ratio)
                .enumerate()
                .take(self.prog.m)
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
            put_bool(&mut self.price.passing, k, false);
            put(&mut self.price.ratio, k, R::INFINITY);
        }
        None
    }

    /// The step at which infeasible row k's basic, moving at `rate` towards
    /// the bound it violates, reaches its other bound (+inf: none).
    fn far_bound_ratio(&self, k: usize, rate: R) -> R {
        let v = idx(&self.tab.row_var, k);
        let x = at(&self.prog.x, v);
        if rate > R::ZERO {
            (at(&self.prog.hi, v) - x) / rate
        } else {
            (at(&self.prog.lo, v) - x) / rate
        }
    }

    /// Ratio test, pass 2: among rows whose exact ratio is within
    /// `theta_max` (finite, so a non-blocking row is never admitted), the
    /// largest pivot in column q (Bland: the smallest basic index). Returns
    /// the leaving row and its ratio.
    #[inline(always)]
    pub(super) fn ratio_pass2(&self, q: usize, theta_max: R, bland: bool) -> Option<(usize, R)> {
        let mut leave: Option<(usize, R, R, usize)> = None; // (row, theta, |rate|, var)
        for i in 0..self.prog.m {
            let exact = at(&self.price.ratio, i);
            if exact <= theta_max {
                let mag = (self.t(i, q)).abs();
                let v = idx(&self.tab.row_var, i);
                if preferred(bland, mag, v, leave.map(|(_, _, bm, bv)| (bm, bv))) {
                    leave = Some((i, exact, mag, v));
                }
            }
        }
        leave.map(|(p, theta, _, _)| (p, theta))
    }

    /// -1, 0, +1: basic variable of row i below its lower bound (+1: wants to
    /// increase), feasible (0), above its upper bound (-1).
    #[inline]
    pub(super) fn infeasibility(&self, i: usize, s: &SimplexSettings) -> R {
        let v = idx(&self.tab.row_var, i);
        let (x, lo, hi) = (
            at(&self.prog.x, v),
            at(&self.prog.lo, v),
            at(&self.prog.hi, v),
        );
        if x < lo - s.ftol(lo) {
            R::ONE
        } else if x > hi + s.ftol(hi) {
            -R::ONE
        } else {
            R::ZERO
        }
    }

    pub(super) fn clear_rejected(&mut self) {
        for r in self.price.rejected.iter_mut().take(self.prog.n) {
            *r = false;
        }
    }

    /// The bound row p's basic variable lands on when column q moves it at
    /// `rate` per unit step: the bound it moves towards if it is feasible, the
    /// bound it violates (and now meets) if it is infeasible.
    pub(super) fn leaving_target(&self, p: usize, rate: R, s: &SimplexSettings) -> Option<R> {
        let v = idx(&self.tab.row_var, p);
        let w = self.infeasibility(p, s);
        let (lo, hi) = (at(&self.prog.lo, v), at(&self.prog.hi, v));
        // Below lo (w > 0): lo. Above hi: hi. Feasible: the bound ahead.
        let to_lo = w > R::ZERO || (w == R::ZERO && rate <= R::ZERO);
        let b = if to_lo { lo } else { hi };
        b.is_finite().then_some(b)
    }

    /// Ratio of row i, whose entry in the entering column is `a`, for that
    /// column moving in direction `dir` (`w`: the row's
    /// [`infeasibility`](Self::infeasibility) in Phase I, else 0):
    /// `(exact, relaxed)` steps at which its basic variable blocks, or `None`
    /// when it does not block (too small an entry, or no bound ahead).
    #[inline]
    pub(super) fn row_ratio(
        &self,
        i: usize,
        a: R,
        dir: R,
        w: R,
        s: &SimplexSettings,
    ) -> Option<(R, R)> {
        if a.abs() <= R::from_f64(s.pivot_tol) {
            return None;
        }
        let rate = a * dir;
        let v = idx(&self.tab.row_var, i);
        let (x, lo, hi) = (
            at(&self.prog.x, v),
            at(&self.prog.lo, v),
            at(&self.prog.hi, v),
        );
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

    /// Whether a row the ratio test skipped (its entry at most `pivot_tol`
    /// but above `1e-3 pivot_tol`, more than rounding noise) has a finite
    /// bound ahead of column q moving in `dir`: then "no blocking row" is not
    /// a proof of unboundedness.
    pub(super) fn weakly_blocked(&self, q: usize, dir: R, s: &SimplexSettings) -> bool {
        let noise = R::from_f64(1e-3 * s.pivot_tol);
        (0..self.prog.m).any(|i| {
            let a = self.t(i, q) * dir;
            let a = if a.abs() > noise { a } else { R::ZERO };
            let v = idx(&self.tab.row_var, i);
            (a > R::ZERO && at(&self.prog.hi, v).is_finite())
                || (a < R::ZERO && at(&self.prog.lo, v).is_finite())
        })
    }
}

/// The choice rule of pricing and of the ratio test's second pass: a
/// candidate (its magnitude, its variable's index) beats the best so far
/// when there is none, or, under Bland's rule, when its variable's index is
/// smaller, otherwise when its magnitude is larger.
#[inline]
fn preferred<R: Real>(bland: bool, mag: R, var: usize, best: Option<(R, usize)>) -> bool {
    match best {
        None => true,
        Some((bm, bv)) => {
            if bland {
                var < bv
            } else {
                mag > bm
            }
        }
    }
}
