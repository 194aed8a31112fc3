//! Pricing (Dantzig's rule, Bland's rule after a degenerate stall) and the
//! ratio test (Harris' two passes, the textbook test under Bland's rule).

use super::ratio_rows::{RatioRows, basic_violation};
use super::{SimplexSettings, SimplexWorkspace};
use crate::linalg::real::Real;
use crate::mat::{at, idx};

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
    /// Phase I costs into `shared`: the sum of the tableau rows of the
    /// infeasible basics, signed. Returns whether any basic is infeasible.
    #[inline(always)]
    pub(super) fn phase1_costs(&mut self, s: &SimplexSettings) -> bool {
        let (n, nc) = (self.prog.n, self.tab.ncols);
        let mut phase1 = false;
        if let Some(c1) = self.shared.get_mut(..nc) {
            for v in c1.iter_mut() {
                *v = R::ZERO;
            }
        }
        for i in 0..self.prog.m {
            let w = self.infeasibility(i, s);
            if w != R::ZERO {
                phase1 = true;
                let row = self.tab.cells.get(i * n..i * n + nc).unwrap_or(&[]);
                if let Some(c1) = self.shared.get_mut(..nc) {
                    for (c, &a) in c1.iter_mut().zip(row) {
                        *c += w * a;
                    }
                }
            }
        }
        phase1
    }

    /// Whether any basic is infeasible (the test of
    /// [`phase1_costs`](Self::phase1_costs) without its costs, for a
    /// perturbed Phase II, whose widened bounds `shared` holds).
    pub(super) fn any_infeasible(&self, s: &SimplexSettings) -> bool {
        (0..self.prog.m).any(|i| self.infeasibility(i, s) != R::ZERO)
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
        let costs = if phase1 { &self.shared } else { &self.tab.dj };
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
    /// the entering variable's span to its own bound ahead, that step,
    /// whether a row too small to block moves and whether a row is passing
    /// (a [`Pass1`]).
    ///
    /// In Phase I, except under Bland's rule, an infeasible basic the step
    /// makes feasible does not block here: it is marked `passing`, its
    /// ratio the step at which it gets there, for the long step
    /// ([`RatioRows::long_step`]).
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
        let mut rows = self.ratio_rows();
        let mut p = if phase1 && !bland {
            rows.pass1_long(e, span, s)
        } else {
            rows.pass1(e, span, phase1, s)
        };
        if bland {
            // Bland's rule terminates with the textbook ratio test only:
            // the rows of the smallest exact ratio.
            p.theta_max = p.theta_min;
        }
        p
    }

    /// Ratio test, pass 2: among rows whose exact ratio is within
    /// `theta_max` (finite, so a non-blocking row is never admitted), the
    /// largest pivot in column q (Bland: the smallest basic index). Returns
    /// the leaving row and its ratio.
    ///
    /// Rows whose pivots are equal in magnitude go by the pivot relative to
    /// its row: the row of smaller 1-norm over the live columns (the first
    /// of equal ones). Such ties are exact at a degenerate vertex where the
    /// entering column has the same entry in many rows (d's -1 in every
    /// face row of LP2 at its start, y = 0, d = 0); there the first row in
    /// order left before, and the tail of LP2's pivot counts was longer
    /// (README, "Worst case over random grasps").
    #[inline(always)]
    pub(super) fn ratio_pass2(&self, q: usize, theta_max: R, bland: bool) -> Option<(usize, R)> {
        // (row, theta, |rate|, var), and the row's norm once computed.
        let mut leave: Option<(usize, R, R, usize)> = None;
        let mut leave_norm: Option<R> = None;
        let ratio = self.tab.dj.get(self.prog.n..).unwrap_or(&[]);
        for i in 0..self.prog.m {
            let exact = at(ratio, i);
            if exact <= theta_max {
                let mag = (self.t(i, q)).abs();
                let v = idx(&self.tab.row_var, i);
                match leave {
                    Some((b, _, bm, _)) if !bland && mag == bm => {
                        let best = leave_norm.unwrap_or_else(|| self.row_norm(b));
                        let mine = self.row_norm(i);
                        if mine < best {
                            leave = Some((i, exact, mag, v));
                            leave_norm = Some(mine);
                        } else {
                            leave_norm = Some(best);
                        }
                    }
                    _ => {
                        if preferred(bland, mag, v, leave.map(|(_, _, bm, bv)| (bm, bv))) {
                            leave = Some((i, exact, mag, v));
                            leave_norm = None;
                        }
                    }
                }
            }
        }
        leave.map(|(p, theta, _, _)| (p, theta))
    }

    /// The 1-norm of row i of the tableau over the live columns (for ties
    /// only: out of line).
    #[inline(never)]
    fn row_norm(&self, i: usize) -> R {
        let (n, nc) = (self.prog.n, self.tab.ncols);
        let row = self.tab.cells.get(i * n..i * n + nc).unwrap_or(&[]);
        row.iter().fold(R::ZERO, |a, &x| a + x.abs())
    }

    /// -1, 0, +1: basic variable of row i below its lower bound (+1: wants to
    /// increase), feasible (0), above its upper bound (-1).
    #[inline]
    pub(super) fn infeasibility(&self, i: usize, s: &SimplexSettings) -> R {
        basic_violation(
            i,
            &self.tab.row_var,
            [&self.prog.x, &self.prog.lo, &self.prog.hi],
            s,
        )
    }

    /// The rows as the ratio test's loops read them (see [`RatioRows`]).
    #[inline]
    pub(super) fn ratio_rows(&mut self) -> RatioRows<'_, R> {
        let n = self.prog.n;
        RatioRows {
            cells: &self.tab.cells,
            n,
            m: self.prog.m,
            row_var: &self.tab.row_var,
            x: &self.prog.x,
            lo: &self.prog.lo,
            hi: &self.prog.hi,
            ratio: self.tab.dj.get_mut(n..).unwrap_or(&mut []),
            passing: self.price.rejected.get_mut(n..).unwrap_or(&mut []),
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

#[cfg(test)]
mod tests {
    use super::super::{Relation, SimplexSettings, SimplexWorkspace};

    /// maximise d s.t. -d + 0.9 y >= 0, -d + 0.3 y >= 0 (d >= 0, y free):
    /// at the start, y = d = 0, d enters and both rows block at once with
    /// the same entry -1 (both rows' largest entry is 1, so the scaling
    /// keeps them equal). The leaving row of the tie is the one of smaller
    /// 1-norm, the second (1.3 against 1.9); under Bland's rule the
    /// smallest basic index, the first.
    fn tied_start() -> SimplexWorkspace<64, 16> {
        let mut ws = SimplexWorkspace::<64, 16>::new();
        ws.begin(2).unwrap();
        ws.set_bounds(0, 0.0, f64::INFINITY).unwrap();
        ws.set_bounds(1, f64::NEG_INFINITY, f64::INFINITY).unwrap();
        ws.set_objective(&[1.0, 0.0]).unwrap();
        ws.add_row(&[-1.0, 0.9], Relation::Ge, 0.0).unwrap();
        ws.add_row(&[-1.0, 0.3], Relation::Ge, 0.0).unwrap();
        assert!(ws.prepare().is_none());
        ws.start_basis();
        ws
    }

    fn leaving(bland: bool) -> (usize, f64) {
        let s = SimplexSettings::DEFAULT;
        let mut ws = tied_start();
        let (e, _) = ws.price_in(false, (1e-9, None), bland);
        let e = e.unwrap();
        assert_eq!((e.col, e.var), (0, 0), "d enters");
        let p1 = ws.ratio_pass1(&e, false, bland, &s);
        // Both rows' entries in d's column are equal after the scaling.
        assert_eq!(ws.t(0, 0), ws.t(1, 0));
        ws.ratio_pass2(e.col, p1.theta_max, bland).unwrap()
    }

    #[test]
    fn an_exact_tie_leaves_by_the_smaller_row_norm() {
        assert_eq!(leaving(false), (1, 0.0));
    }

    #[test]
    fn an_exact_tie_under_blands_rule_leaves_by_the_smallest_index() {
        assert_eq!(leaving(true), (0, 0.0));
    }
}
