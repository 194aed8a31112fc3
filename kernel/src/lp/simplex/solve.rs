//! The solve: the start basis and the equality elimination, then the
//! Phase I/II loop as a small state machine. An iteration either pivots (or
//! flips a bound) or returns one [`Recovery`] step, which [`recover`] carries
//! out: the "rebuild, or give up as [`Status::Numerical`]" logic exists there
//! once.
//!
//! [`recover`]: SimplexWorkspace::recover

use super::ratio::{DEGENERATE_GAIN, Entering};
use super::{SimplexResult, SimplexSettings, SimplexWorkspace, Status, put_bool};
use crate::error::Error;
use crate::linalg::real::Real;
use crate::mat::{at, put};

/// Rebuilds of the tableau from the original rows allowed per solve.
const MAX_REBUILDS: usize = 4;

/// What an iteration of the Phase I/II loop does instead of a pivot.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Recovery {
    /// The tableau passed the check against the original rows: recompute the
    /// reduced costs from it and price again (now certified).
    Recertify,
    /// Rebuild the tableau from the original rows (a drift, a failed
    /// refinement, a column rejected for its pivots), or give up as
    /// [`Status::Numerical`] once [`MAX_REBUILDS`] are used.
    Rebuild,
    /// A degenerate stall in Phase II: widen the basics' bounds (once per solve).
    Perturb,
    /// Back to the true bounds, then price again from there.
    Unperturb,
    /// Skip live column q until the next pivot.
    Reject(usize),
    /// Check every basic's bounds again (Phase I if one is violated).
    Recheck,
    /// The outcome, certified.
    Finish(Status),
}

/// The state of one solve's Phase I/II loop.
struct Run {
    /// Pivots and bound flips, the equality elimination included.
    pivots: usize,
    /// Pivots and bound flips of the loop, against `limit`.
    done: usize,
    limit: usize,
    rebuilds: usize,
    /// Consecutive degenerate pivots.
    degenerate: usize,
    /// The current basis passed `consistent` and its reduced costs were
    /// recomputed since the last pivot.
    certified: bool,
    /// The basics' bounds are widened now.
    perturbed: bool,
    /// The bounds were widened once this solve.
    perturb_used: bool,
    /// Every basic is within its bounds (see Phase I).
    feasible: bool,
    /// Phase II's optimality tolerance (as `f64`, converted where used).
    otol: f64,
    /// The same tolerance in the program's own units, `Some` when a line
    /// was scaled down (see [`SimplexWorkspace::price_in`]).
    otol_own: Option<f64>,
}

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// Solves the problem (maximises `c^T x`). Bad settings are
    /// [`Error::BadSetting`], checked first; every other outcome is a
    /// [`Status`]. A second call without `begin` returns the first result.
    pub fn solve(&mut self, s: &SimplexSettings) -> Result<SimplexResult, Error> {
        s.validate()?;
        if self.solved {
            return Ok(self.result);
        }
        if let Some(r) = self.prepare() {
            return Ok(r);
        }
        self.start_basis();
        // Fixed structurals never move: delete their columns.
        self.delete_fixed_cols();
        let pivots = self.eliminate_equalities(s);
        Ok(self.phases(pivots, s))
    }

    /// The start of every solve: the scaling reset, the empty-bounds check
    /// (`Some` with the infeasible result) and the equilibration.
    pub(super) fn prepare(&mut self) -> Option<SimplexResult> {
        let nv = self.prog.n + self.prog.m;
        self.cert.lu_k = 0;
        for f in self.scale.unscale.iter_mut().take(nv) {
            *f = R::ONE;
        }
        // Empty bounds: the feasible set is empty.
        if self.bounds_empty() {
            return Some(self.finish(Status::Infeasible, 0));
        }
        self.equilibrate();
        None
    }

    /// Whether some line's bounds are empty (`lo > hi`, or a bound that
    /// excludes every finite value).
    pub(super) fn bounds_empty(&self) -> bool {
        (0..self.prog.n + self.prog.m)
            .any(|v| empty_range(at(&self.prog.lo, v), at(&self.prog.hi, v)))
    }

    /// The Phase I/II loop from the current basis (`pivots` done so far)
    /// to a certified outcome.
    pub(super) fn phases(&mut self, pivots: usize, s: &SimplexSettings) -> SimplexResult {
        let (n, m) = (self.prog.n, self.prog.m);
        let nv = n + m;
        let cmax = (0..n).fold(R::ZERO, |a, j| a.max((self.cost(j)).abs()));
        // A line scaled down (unscale < 1) has its reduced cost scaled down
        // with it: priced against `otol` alone, a column whose cost the
        // scaling shrank far below the largest scaled cost would never enter.
        let own = self.scale.scaled_down.then(|| {
            let c = (0..n).fold(R::ZERO, |a, j| a.max(at(&self.prog.c, j).abs()));
            s.optimality_abs + s.optimality_rel * c.to_f64()
        });
        let mut run = Run {
            pivots,
            done: 0,
            limit: s.pivot_limit_factor.saturating_mul(nv.max(1)),
            rebuilds: 0,
            degenerate: 0,
            certified: false,
            perturbed: false,
            perturb_used: false,
            feasible: false,
            otol: s.optimality_abs + s.optimality_rel * cmax.to_f64(),
            otol_own: own,
        };
        self.clear_rejected();
        // The loop also prices without pivoting (a certification, rejected
        // columns, a rebuild): fewer than n + 3 such passes follow each
        // pivot or rebuild. `limit` counts pivots and bound flips.
        let passes = run
            .limit
            .saturating_add(1 + MAX_REBUILDS)
            .saturating_mul(n + 3);
        for _ in 0..passes {
            if let Some(step) = self.iterate(&mut run, s)
                && let Some(status) = self.recover(step, &mut run, s)
            {
                return self.finish(status, run.pivots);
            }
        }
        self.finish(Status::IterationLimit, run.pivots)
    }

    /// One iteration: Phase I costs, pricing, the ratio test and the pivot
    /// or bound flip; `None` when it moved, else the step to take instead.
    #[inline(always)]
    fn iterate(&mut self, run: &mut Run, s: &SimplexSettings) -> Option<Recovery> {
        let bland = run.degenerate >= s.bland_after;
        // Phase I costs, skipped while a feasible basis is known: Phase II's
        // ratio test keeps every basic within its bound plus tolerance, so
        // only a rebuild or restored bounds can make it infeasible again (and
        // the certification re-checks every bound before an outcome).
        // While perturbed, `shared` holds the widened bounds: an infeasible
        // basic restores them before any Phase I cost is written there.
        let phase1 = !run.feasible
            && if run.perturbed {
                self.any_infeasible(s)
            } else {
                self.phase1_costs(s)
            };
        run.feasible = !phase1;
        if phase1 && run.perturbed {
            // The widened bounds are for Phase II's degenerate vertices.
            return Some(Recovery::Unperturb);
        }
        if !phase1 && bland && !run.perturb_used && s.bland_after > 0 {
            // A degenerate stall in Phase II: widen the basics' bounds a
            // little before Bland's rule takes over.
            return Some(Recovery::Perturb);
        }
        let (otol, own) = if phase1 {
            (s.optimality_abs, None)
        } else {
            (run.otol, run.otol_own.map(R::from_f64))
        };
        let (enter, skipped) = self.price_in(phase1, (R::from_f64(otol), own), bland);
        let Some(e) = enter else {
            return Some(self.no_entering(run, skipped, phase1, s));
        };
        let r = self.ratio_pass1(&e, phase1, bland, s);
        let (span, theta_max) = (r.span, r.theta_max);
        // In Phase I, the infeasible rows the step makes feasible block only
        // where the sum of infeasibilities stops falling.
        let stop = if r.passing {
            self.ratio_rows()
                .long_step(&e, theta_max.min(span), R::from_f64(otol))
        } else {
            None
        };
        if stop.is_none() && theta_max == R::INFINITY {
            return Some(self.no_blocking_row(run, &e, phase1, s));
        }
        if run.done >= run.limit {
            return Some(Recovery::Finish(Status::IterationLimit));
        }
        run.done += 1;
        run.pivots += 1;
        run.certified = false;
        if r.unblocked_move {
            run.feasible = false;
        }
        if let Some((p, theta)) = stop {
            self.exchange(p, &e, theta, s);
            self.progress(run, theta * e.mag, s);
            return None;
        }
        if span <= theta_max {
            // Bound flip: the entering variable crosses to its other bound.
            let b = if e.dir > R::ZERO {
                at(&self.prog.hi, e.var)
            } else {
                at(&self.prog.lo, e.var)
            };
            let delta = b - at(&self.prog.x, e.var);
            self.step(e.col, delta);
            // x + (b - x) may round off b: land on it exactly.
            put(&mut self.prog.x, e.var, b);
            run.degenerate = 0;
            self.clear_rejected();
            return None;
        }
        let Some((p, theta)) = self.ratio_pass2(e.col, theta_max, bland) else {
            return Some(Recovery::Reject(e.col));
        };
        self.exchange(p, &e, theta, s);
        self.progress(run, theta * e.mag, s);
        None
    }

    /// After a pivot that gained `gain` on the (Phase I or II) objective
    /// (at most): a gain above rounding is progress; a rounding-sized one
    /// counts as degenerate, or Dantzig's rule could cycle on it without
    /// Bland taking over.
    fn progress(&mut self, run: &mut Run, gain: R, s: &SimplexSettings) {
        if gain > R::from_f64(DEGENERATE_GAIN * (s.feasibility_abs + s.feasibility_rel)) {
            run.degenerate = 0;
        } else {
            run.degenerate = run.degenerate.saturating_add(1);
        }
        self.clear_rejected();
    }

    /// No improving column: certify before claiming an outcome.
    fn no_entering(
        &mut self,
        run: &Run,
        skipped: bool,
        phase1: bool,
        s: &SimplexSettings,
    ) -> Recovery {
        if skipped {
            // An improving column was rejected for its pivots.
            return Recovery::Rebuild;
        }
        if !run.certified {
            return self.check_tableau(s);
        }
        if run.perturbed {
            return Recovery::Unperturb;
        }
        // Recompute the point from the original rows; claim the outcome only
        // if it still holds there (else the tableau's storage holds the LU:
        // rebuild it).
        if self.refine(s) && self.basics_feasible(s) != phase1 {
            let status = if phase1 {
                Status::Infeasible
            } else {
                Status::Optimal
            };
            return Recovery::Finish(status);
        }
        Recovery::Rebuild
    }

    /// An improving column with no blocking row: unboundedness only from a
    /// certified tableau, a feasible point and a column no skipped row blocks.
    fn no_blocking_row(
        &mut self,
        run: &Run,
        e: &Entering<R>,
        phase1: bool,
        s: &SimplexSettings,
    ) -> Recovery {
        if phase1 {
            // Cannot happen in exact arithmetic (an infeasible row moving
            // towards feasibility blocks); skip this column.
            return Recovery::Reject(e.col);
        }
        if !run.certified {
            return self.check_tableau(s);
        }
        if self.weakly_blocked(e.col, e.dir, s) {
            return Recovery::Reject(e.col);
        }
        if !self.basics_feasible(s) {
            // A ray from an infeasible point proves nothing: Phase I.
            return Recovery::Recheck;
        }
        Recovery::Finish(Status::Unbounded)
    }

    /// The tableau checked against the original rows: certify it, or rebuild
    /// it when it drifted.
    fn check_tableau(&mut self, s: &SimplexSettings) -> Recovery {
        if self.consistent(s) {
            Recovery::Recertify
        } else {
            Recovery::Rebuild
        }
    }

    /// Carries out a recovery step; `Some` with the outcome to finish with.
    #[inline(always)]
    fn recover(&mut self, step: Recovery, run: &mut Run, s: &SimplexSettings) -> Option<Status> {
        match step {
            Recovery::Recertify => {
                self.recompute_dj();
                run.certified = true;
            }
            Recovery::Rebuild => {
                if run.rebuilds >= MAX_REBUILDS {
                    return Some(Status::Numerical);
                }
                run.rebuilds += 1;
                self.reinvert(s);
                run.feasible = false;
                run.certified = false;
                run.degenerate = 0;
            }
            Recovery::Perturb => {
                self.perturb(s);
                run.perturbed = true;
                run.perturb_used = true;
                run.degenerate = 0;
            }
            Recovery::Unperturb => {
                self.unperturb();
                run.feasible = false;
                run.perturbed = false;
                run.certified = false;
            }
            Recovery::Reject(q) => put_bool(&mut self.price.rejected, q, true),
            Recovery::Recheck => run.feasible = false,
            Recovery::Finish(status) => return Some(status),
        }
        None
    }
}

/// Whether the bounds `lo..=hi` admit no finite value (`lo > hi`, or a bound
/// that excludes every finite value).
#[inline]
pub(super) fn empty_range<R: Real>(lo: R, hi: R) -> bool {
    lo > hi || lo == R::INFINITY || hi == R::NEG_INFINITY
}
