//! The solve: the start (all variables active), the equality rows made
//! active, then the Phase I/II loop with its certification.

use super::price::{DEGENERATE_GAIN, Entering};
use super::{MAX_REBUILDS, REFACTOR_EVERY, RevisedWorkspace, cu, put_u, ui};
use crate::error::Error;
use crate::linalg::real::Real;
use crate::mat::{at, put};
use crate::simplex::{SimplexResult, SimplexSettings, Status};

/// The state of one solve's Phase I/II loop.
struct Run {
    /// Pivots and bound flips, the equality rows included.
    pivots: usize,
    /// Pivots and bound flips of the loop, against `limit`.
    done: usize,
    limit: usize,
    rebuilds: usize,
    /// Consecutive degenerate pivots.
    degenerate: usize,
    /// The point and `M^-1` were recomputed from the stored rows since the
    /// last move (an outcome found now is certified).
    fresh: bool,
    perturbed: bool,
    perturb_used: bool,
    /// Every basic is within its bounds.
    feasible: bool,
    /// Phase II's optimality tolerance (as `f64`, converted where used).
    otol: f64,
}

impl<const T: usize, const L: usize, R: Real> RevisedWorkspace<T, L, R> {
    /// Solves the problem (maximises `c^T x`). Bad settings are
    /// [`Error::BadSetting`]; every other outcome is a [`Status`]. A second
    /// call without `begin` returns the first result.
    pub fn solve(&mut self, s: &SimplexSettings) -> Result<SimplexResult, Error> {
        s.validate()?;
        if self.solved {
            return Ok(self.result);
        }
        if let Some(r) = self.prepare() {
            return Ok(r);
        }
        self.cold_basis();
        let pivots = self.activate_equalities(s);
        Ok(self.phases(pivots, s))
    }

    /// The empty-bounds check (`Some` with the infeasible result) and the
    /// scaling.
    pub(super) fn prepare(&mut self) -> Option<SimplexResult> {
        let lines = self.n + self.m;
        for f in self.unscale.iter_mut().take(lines) {
            *f = R::ONE;
        }
        for v in 0..lines {
            let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
            if lo > hi || lo == R::INFINITY || hi == R::NEG_INFINITY {
                return Some(self.finish(Status::Infeasible, 0));
            }
        }
        self.equilibrate();
        None
    }

    /// Every variable active at a finite bound (0 when free), `M = I`,
    /// every logical basic at its row's activity.
    pub(super) fn cold_basis(&mut self) {
        let n = self.n;
        for j in 0..n {
            let (lo, hi) = (at(&self.lo, j), at(&self.hi, j));
            let v = if lo.is_finite() {
                lo
            } else if hi.is_finite() {
                hi
            } else {
                R::ZERO
            };
            put(&mut self.x, j, v);
            put_u(&mut self.pos, j, j + 1);
            put_u(&mut self.line_at, j, j);
        }
        for v in self.pool.iter_mut().take(n * n) {
            *v = R::ZERO;
        }
        for j in 0..n {
            put(&mut self.pool, j * n + j, R::ONE);
        }
        self.updates = 0;
        for i in 0..self.m {
            put_u(&mut self.pos, n + i, 0);
            let a = self.row_dot(i, &self.x);
            put(&mut self.x, n + i, a);
        }
    }

    /// Makes each equality row active: it replaces the active line (not
    /// fixed) whose release moves it fastest (partial pivoting), the point
    /// moving onto the equality. Returns the pivots done.
    pub(super) fn activate_equalities(&mut self, s: &SimplexSettings) -> usize {
        let n = self.n;
        let mut pivots = 0usize;
        for i in 0..self.m {
            let v = n + i;
            let target = at(&self.lo, v);
            if target != at(&self.hi, v) || ui(&self.pos, v) != 0 {
                continue;
            }
            // The row's rate along each position's release: a_i^T M^-1.
            for t in self.z.iter_mut().take(n) {
                *t = R::ZERO;
            }
            let (a0, a1) = (self.row_start(i), ui(&self.end, i));
            for e in a0..a1 {
                let j = cu(&self.col, e);
                let a = at(&self.pool, e);
                let row = self.pool.get(j * n..j * n + n).unwrap_or(&[]);
                for (d, &r) in self.z.iter_mut().zip(row) {
                    *d += a * r;
                }
            }
            let mut best: Option<(usize, R)> = None;
            for p in 0..n {
                let w = ui(&self.line_at, p);
                if at(&self.lo, w) == at(&self.hi, w) {
                    continue;
                }
                let mag = (at(&self.z, p)).abs();
                if mag > R::from_f64(s.pivot_tol) && best.is_none_or(|(_, b)| mag > b) {
                    best = Some((p, mag));
                }
            }
            let Some((q, _)) = best else {
                continue;
            };
            let w = ui(&self.line_at, q);
            let zq = at(&self.z, q);
            let sv = self.row_dot(i, &self.x);
            // Along column q of M^-1 (w, a structural, moves by 1): the
            // structurals only; the basic logicals are recomputed once below.
            let t = (target - sv) / zq;
            for j in 0..n {
                let v = at(&self.x, j) + t * at(&self.pool, j * n + q);
                put(&mut self.x, j, v);
            }
            if w >= n {
                let v = at(&self.x, w) + t;
                put(&mut self.x, w, v);
            }
            if !self.replace_row(q, v, zq) {
                continue;
            }
            put(&mut self.x, v, target);
            put_u(&mut self.pos, w, 0);
            put_u(&mut self.pos, v, q + 1);
            put_u(&mut self.line_at, q, v);
            pivots += 1;
        }
        if pivots > 0 {
            for i in 0..self.m {
                if ui(&self.pos, n + i) == 0 {
                    let a = self.row_dot(i, &self.x);
                    put(&mut self.x, n + i, a);
                }
            }
        }
        pivots
    }

    /// The Phase I/II loop from the current basis to a certified outcome.
    pub(super) fn phases(&mut self, pivots: usize, s: &SimplexSettings) -> SimplexResult {
        let (n, m) = (self.n, self.m);
        let cmax = (0..n).fold(R::ZERO, |a, j| a.max((at(&self.cs, j)).abs()));
        let mut run = Run {
            pivots,
            done: 0,
            limit: s.pivot_limit_factor.saturating_mul((n + m).max(1)),
            rebuilds: 0,
            degenerate: 0,
            fresh: false,
            perturbed: false,
            perturb_used: false,
            feasible: false,
            otol: s.optimality_abs + s.optimality_rel * cmax.to_f64(),
        };
        self.clear_rejected();
        let passes = run
            .limit
            .saturating_add(1 + MAX_REBUILDS)
            .saturating_mul(n + 3);
        for _ in 0..passes {
            if let Some(status) = self.iterate(&mut run, s) {
                return self.finish(status, run.pivots);
            }
        }
        self.finish(Status::IterationLimit, run.pivots)
    }

    /// Rebuilds `M^-1` from a fresh inverse and recomputes the point from it
    /// (the true bounds restored first); `Some(Numerical)` when the rebuilds
    /// are used up or the working basis is singular.
    fn rebuild(&mut self, run: &mut Run) -> Option<Status> {
        if run.rebuilds >= MAX_REBUILDS {
            return Some(Status::Numerical);
        }
        run.rebuilds += 1;
        self.fresh_point(run)
    }

    /// The fresh factor and point of [`rebuild`](Self::rebuild), not
    /// counted against [`MAX_REBUILDS`] (the periodic refactorisation).
    fn fresh_point(&mut self, run: &mut Run) -> Option<Status> {
        if run.perturbed {
            self.unperturb();
            run.perturbed = false;
        }
        if !self.refactor() {
            return Some(Status::Numerical);
        }
        self.recompute_point();
        self.clear_rejected();
        run.fresh = true;
        run.feasible = false;
        run.degenerate = 0;
        None
    }

    /// One iteration: a pivot or bound flip (`None`), a recovery step
    /// (`None`), or the certified outcome.
    fn iterate(&mut self, run: &mut Run, s: &SimplexSettings) -> Option<Status> {
        let bland = run.degenerate >= s.bland_after;
        let phase1 = !run.feasible && self.phase1_gradient(s);
        run.feasible = !phase1;
        if phase1 && run.perturbed {
            // The widened bounds are for Phase II's degenerate vertices.
            self.unperturb();
            self.recompute_point();
            run.perturbed = false;
            run.feasible = false;
            run.fresh = false;
            return None;
        }
        if !phase1 && bland && !run.perturb_used && s.bland_after > 0 {
            self.perturb(s);
            run.perturbed = true;
            run.perturb_used = true;
            run.degenerate = 0;
            run.fresh = false;
            return None;
        }
        self.duals(phase1);
        let otol = if phase1 { s.optimality_abs } else { run.otol };
        let (enter, skipped) = self.price(R::from_f64(otol), bland);
        let Some(e) = enter else {
            if skipped || !run.fresh || run.perturbed {
                return self.rebuild(run);
            }
            return Some(if phase1 {
                Status::Infeasible
            } else {
                Status::Optimal
            });
        };
        self.direction(&e);
        let (span, theta_max, unblocked) = self.ratio_pass1(&e, phase1, bland, s);
        if theta_max == R::INFINITY {
            if phase1 {
                // Cannot happen in exact arithmetic: skip this line.
                put_bool(&mut self.rejected, e.pos);
                return None;
            }
            if !run.fresh || run.perturbed {
                return self.rebuild(run);
            }
            if self.weakly_blocked(s) {
                put_bool(&mut self.rejected, e.pos);
                return None;
            }
            return Some(Status::Unbounded);
        }
        if run.done >= run.limit {
            return Some(Status::IterationLimit);
        }
        run.done += 1;
        run.pivots += 1;
        run.fresh = false;
        if unblocked {
            run.feasible = false;
        }
        if span <= theta_max {
            // Bound flip: the released line crosses to its other bound.
            let b = if e.dir > R::ZERO {
                at(&self.hi, e.line)
            } else {
                at(&self.lo, e.line)
            };
            self.step(&e, span);
            put(&mut self.x, e.line, b);
            run.degenerate = 0;
            self.clear_rejected();
            return None;
        }
        let Some((w, theta)) = self.ratio_pass2(theta_max, bland) else {
            put_bool(&mut self.rejected, e.pos);
            return None;
        };
        if !self.exchange(w, &e, theta, s) {
            return self.rebuild(run);
        }
        if theta * e.mag > R::from_f64(DEGENERATE_GAIN * (s.feasibility_abs + s.feasibility_rel)) {
            run.degenerate = 0;
        } else {
            run.degenerate = run.degenerate.saturating_add(1);
        }
        self.clear_rejected();
        if self.updates >= REFACTOR_EVERY {
            return self.fresh_point(run);
        }
        None
    }

    /// Moves by `theta` along `e` and makes basic line w active at `e`'s
    /// position (landing on the bound it reached), `e`'s line basic. False
    /// when the update's pivot disagrees with the ratio test (the point has
    /// moved; the caller rebuilds).
    fn exchange(&mut self, w: usize, e: &Entering<R>, theta: R, s: &SimplexSettings) -> bool {
        let rate = at(&self.rate, w);
        let target = self.leaving_target(w, rate, s);
        self.step(e, theta);
        if !self.replace_row(e.pos, w, rate * e.dir) {
            return false;
        }
        if let Some(b) = target {
            put(&mut self.x, w, b);
        }
        put_u(&mut self.pos, e.line, 0);
        put_u(&mut self.pos, w, e.pos + 1);
        put_u(&mut self.line_at, e.pos, w);
        true
    }
}

#[inline]
fn put_bool(s: &mut [bool], i: usize) {
    if let Some(x) = s.get_mut(i) {
        *x = true;
    }
}
