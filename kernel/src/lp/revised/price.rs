//! Pricing (Dantzig's rule, Bland's rule after a degenerate stall) on the
//! duals `y = w^T M^-1`, and the ratio test (Harris' two passes, the
//! textbook test under Bland's rule) over the sparse rows.

use super::{RevisedWorkspace, cu, ftol, ui};
use crate::linalg::real::Real;
use crate::mat::{at, put};
use crate::simplex::SimplexSettings;

/// A pivot whose objective gain is at most this fraction of the feasibility
/// tolerance counts as degenerate (for the switch to Bland's rule).
pub(super) const DEGENERATE_GAIN: f64 = 1e-3;

/// The active line pricing chose to release.
#[derive(Debug, Clone, Copy)]
pub(super) struct Entering<R: Real = f64> {
    /// Its position in `M`.
    pub pos: usize,
    /// Its line.
    pub line: usize,
    /// +1: its value increases; -1: it decreases.
    pub dir: R,
    /// |reduced cost|.
    pub mag: R,
}

impl<const T: usize, const L: usize, R: Real> RevisedWorkspace<T, L, R> {
    /// -1, 0, +1: line v below its lower bound (+1: wants to increase),
    /// feasible, above its upper bound.
    #[inline]
    pub(super) fn infeasibility(&self, v: usize, s: &SimplexSettings) -> R {
        let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v), at(&self.hi, v));
        if x < lo - ftol(s, lo) {
            R::ONE
        } else if x > hi + ftol(s, hi) {
            -R::ONE
        } else {
            R::ZERO
        }
    }

    /// The Phase I gradient over the variables into `g`: the signed sum of
    /// the infeasible basics (a structural's unit vector, a logical's row).
    /// Returns whether any basic is infeasible.
    pub(super) fn phase1_gradient(&mut self, s: &SimplexSettings) -> bool {
        let n = self.n;
        for v in self.g.iter_mut().take(n) {
            *v = R::ZERO;
        }
        let mut any = false;
        for v in 0..n + self.m {
            if ui(&self.pos, v) != 0 {
                continue;
            }
            let w = self.infeasibility(v, s);
            if w == R::ZERO {
                continue;
            }
            any = true;
            if v < n {
                let t = at(&self.g, v) + w;
                put(&mut self.g, v, t);
            } else {
                let (a0, a1) = (self.row_start(v - n), ui(&self.end, v - n));
                for e in a0..a1 {
                    let j = cu(&self.col, e);
                    let t = at(&self.g, j) + w * at(&self.pool, e);
                    put(&mut self.g, j, t);
                }
            }
        }
        any
    }

    /// The reduced cost of every position, `y = w^T M^-1` with `w` the
    /// Phase I gradient or the scaled costs.
    pub(super) fn duals(&mut self, phase1: bool) {
        let n = self.n;
        for v in self.y.iter_mut().take(n) {
            *v = R::ZERO;
        }
        for j in 0..n {
            let w = if phase1 {
                at(&self.g, j)
            } else {
                at(&self.cs, j)
            };
            if w == R::ZERO {
                continue;
            }
            let row = self.pool.get(j * n..j * n + n).unwrap_or(&[]);
            for (y, &a) in self.y.iter_mut().zip(row) {
                *y += w * a;
            }
        }
    }

    /// Pricing: the active line to release (Dantzig's largest |y_p|, or
    /// Bland's smallest line index), and whether an eligible one was
    /// skipped as rejected.
    pub(super) fn price(&self, otol: R, bland: bool) -> (Option<Entering<R>>, bool) {
        let mut enter: Option<Entering<R>> = None;
        let mut skipped = false;
        for p in 0..self.n {
            let v = ui(&self.line_at, p);
            let r = at(&self.y, p);
            let xv = at(&self.x, v);
            let dir = if r > otol && xv < at(&self.hi, v) {
                R::ONE
            } else if r < -otol && xv > at(&self.lo, v) {
                -R::ONE
            } else {
                continue;
            };
            if self.rejected.get(p).copied().unwrap_or(true) {
                skipped = true;
                continue;
            }
            let mag = r.abs();
            let better = match enter {
                None => true,
                Some(b) => {
                    if bland {
                        v < b.line
                    } else {
                        mag > b.mag
                    }
                }
            };
            if better {
                enter = Some(Entering {
                    pos: p,
                    line: v,
                    dir,
                    mag,
                });
            }
        }
        (enter, skipped)
    }

    /// The direction of releasing `e` into `dx` (`dir` times column p of
    /// `M^-1`) and every basic line's rate along it into `rate` (a basic
    /// structural's entry, a basic logical's sparse row dot).
    pub(super) fn direction(&mut self, e: &Entering<R>) {
        let (n, m) = (self.n, self.m);
        if let (Some(dx), Some(inv)) = (self.dx.get_mut(..n), self.pool.get(..n * n)) {
            // Row i of M^-1 starts at i n (indexed, not zipped with
            // chunks_exact: an outlined zip keeps a division by the chunk
            // size, a reachable panic at opt-level z).
            for (i, d) in dx.iter_mut().enumerate() {
                *d = e.dir * at(inv, i * n + e.pos);
            }
        }
        // Basic structurals: their entry; active lines: 0.
        for j in 0..n {
            let r = if ui(&self.pos, j) == 0 {
                at(&self.dx, j)
            } else {
                R::ZERO
            };
            put(&mut self.rate, j, r);
        }
        // Logicals: one pass over the stored rows (CSR), no per-row lookups.
        let (Some(ends), Some(pos), Some(rate)) = (
            self.end.get(..m),
            self.pos.get(n..n + m),
            self.rate.get_mut(n..n + m),
        ) else {
            return;
        };
        let dx = self.dx.get(..n).unwrap_or(&[]);
        let mut start = self.base;
        for ((&end, &p), r) in ends.iter().zip(pos).zip(rate.iter_mut()) {
            let end = end as usize;
            *r = if p != 0 {
                R::ZERO
            } else {
                let cols = self.col.get(start..end).unwrap_or(&[]);
                let vals = self.pool.get(start..end).unwrap_or(&[]);
                cols.iter()
                    .zip(vals)
                    .map(|(&j, &a)| a * dx.get(usize::from(j)).copied().unwrap_or(R::ZERO))
                    .sum()
            };
            start = end;
        }
    }

    /// Ratio test, pass 1 (Harris): the largest step with every bound
    /// relaxed by its feasibility tolerance (under Bland's rule the textbook
    /// ratio), each basic's exact ratio kept in `ratio` for pass 2. Returns
    /// the entering line's span to its own bound ahead, that step, and
    /// whether a line too small to block moves.
    pub(super) fn ratio_pass1(
        &mut self,
        e: &Entering<R>,
        phase1: bool,
        bland: bool,
        s: &SimplexSettings,
    ) -> (R, R, bool) {
        let xq = at(&self.x, e.line);
        let span = if e.dir > R::ZERO {
            at(&self.hi, e.line) - xq
        } else {
            xq - at(&self.lo, e.line)
        }
        .max(R::ZERO);
        let mut theta_max = span;
        let mut theta_min = span;
        let mut unblocked_move = false;
        for v in 0..self.n + self.m {
            if ui(&self.pos, v) != 0 {
                continue;
            }
            let a = at(&self.rate, v);
            unblocked_move |= a != R::ZERO && a.abs() <= R::from_f64(s.pivot_tol);
            let exact = match self.line_ratio(v, a, phase1, s) {
                Some((exact, relaxed)) => {
                    theta_max = theta_max.min(relaxed);
                    theta_min = theta_min.min(exact);
                    exact
                }
                None => R::INFINITY,
            };
            put(&mut self.ratio, v, exact);
        }
        if bland {
            theta_max = theta_min;
        }
        (span, theta_max, unblocked_move)
    }

    /// Ratio test, pass 2: among basics whose exact ratio is within
    /// `theta_max`, the largest |rate| (Bland: the smallest line index).
    /// Returns the leaving line and its ratio.
    pub(super) fn ratio_pass2(&self, theta_max: R, bland: bool) -> Option<(usize, R)> {
        let mut leave: Option<(usize, R, R)> = None; // (line, theta, |rate|)
        for v in 0..self.n + self.m {
            if ui(&self.pos, v) != 0 {
                continue;
            }
            let exact = at(&self.ratio, v);
            if exact <= theta_max {
                let mag = (at(&self.rate, v)).abs();
                let better = match leave {
                    None => true,
                    Some((bv, _, bm)) => {
                        if bland {
                            v < bv
                        } else {
                            mag > bm
                        }
                    }
                };
                if better {
                    leave = Some((v, exact, mag));
                }
            }
        }
        leave.map(|(v, t, _)| (v, t))
    }

    /// `(exact, relaxed)` steps at which basic line v, moving at `rate` per
    /// unit step, blocks; `None` when it does not (too small a rate, or no
    /// bound ahead).
    #[inline]
    fn line_ratio(&self, v: usize, rate: R, phase1: bool, s: &SimplexSettings) -> Option<(R, R)> {
        if rate.abs() <= R::from_f64(s.pivot_tol) {
            return None;
        }
        let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v), at(&self.hi, v));
        let w = if phase1 {
            self.infeasibility(v, s)
        } else {
            R::ZERO
        };
        if w > R::ZERO {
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
        if rate > R::ZERO {
            hi.is_finite().then(|| {
                let inv = R::ONE / rate;
                let t = ((hi - x) * inv).max(R::ZERO);
                let r = ((hi + ftol(s, hi) - x) * inv).max(R::ZERO);
                (t, r)
            })
        } else {
            lo.is_finite().then(|| {
                let inv = -R::ONE / rate;
                let t = ((x - lo) * inv).max(R::ZERO);
                let r = ((x - lo + ftol(s, lo)) * inv).max(R::ZERO);
                (t, r)
            })
        }
    }

    /// The bound basic line v lands on when it leaves at `rate`: the bound
    /// it moves towards if feasible, the bound it violated (and now meets)
    /// if infeasible.
    pub(super) fn leaving_target(&self, v: usize, rate: R, s: &SimplexSettings) -> Option<R> {
        let w = self.infeasibility(v, s);
        let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
        let to_lo = w > R::ZERO || (w == R::ZERO && rate <= R::ZERO);
        let b = if to_lo { lo } else { hi };
        b.is_finite().then_some(b)
    }

    /// Moves the point by `theta` along the direction of `e`.
    pub(super) fn step(&mut self, e: &Entering<R>, theta: R) {
        if theta == R::ZERO {
            return;
        }
        let n = self.n;
        for j in 0..n {
            let v = at(&self.x, j) + theta * at(&self.dx, j);
            put(&mut self.x, j, v);
        }
        for v in n..n + self.m {
            if ui(&self.pos, v) == 0 {
                let t = at(&self.x, v) + theta * at(&self.rate, v);
                put(&mut self.x, v, t);
            }
        }
        if e.line >= n {
            let t = at(&self.x, e.line) + e.dir * theta;
            put(&mut self.x, e.line, t);
        }
    }

    /// Whether a basic the ratio test skipped (|rate| at most `pivot_tol`
    /// but above `1e-3 pivot_tol`) has a finite bound ahead: then "no
    /// blocking line" is not a proof of unboundedness.
    pub(super) fn weakly_blocked(&self, s: &SimplexSettings) -> bool {
        let noise = R::from_f64(1e-3 * s.pivot_tol);
        (0..self.n + self.m).any(|v| {
            if ui(&self.pos, v) != 0 {
                return false;
            }
            let a = at(&self.rate, v);
            let a = if a.abs() > noise { a } else { R::ZERO };
            (a > R::ZERO && at(&self.hi, v).is_finite())
                || (a < R::ZERO && at(&self.lo, v).is_finite())
        })
    }

    /// Clears every position's rejection.
    pub(super) fn clear_rejected(&mut self) {
        for r in self.rejected.iter_mut().take(self.n) {
            *r = false;
        }
    }

    /// Widens the bounds of every basic line that is not fixed by a
    /// pseudo-random quarter to half of its feasibility tolerance (the
    /// dense simplex's perturbation).
    pub(super) fn perturb(&mut self, s: &SimplexSettings) {
        for v in 0..self.n + self.m {
            put(&mut self.shift, v, R::ZERO);
            let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
            if ui(&self.pos, v) != 0 || lo == hi {
                continue;
            }
            let t = R::from_f64(0.618_033_988_749_895) * (R::from_f64(v as f64) + R::ONE);
            let quarter = R::from_f64(0.25);
            let w = quarter + quarter * (t - t.floor());
            let d = w * ftol(s, if lo.is_finite() { lo } else { hi });
            put(&mut self.shift, v, d);
            put(&mut self.lo, v, lo - d);
            put(&mut self.hi, v, hi + d);
        }
    }

    /// Restores the bounds [`perturb`](Self::perturb) widened; active lines
    /// left outside their restored bounds move onto them (the caller then
    /// recomputes the point).
    pub(super) fn unperturb(&mut self) {
        for v in 0..self.n + self.m {
            let d = at(&self.shift, v);
            if d != R::ZERO {
                let (lo, hi) = (at(&self.lo, v) + d, at(&self.hi, v) - d);
                put(&mut self.lo, v, lo);
                put(&mut self.hi, v, hi);
                put(&mut self.shift, v, R::ZERO);
            }
            if ui(&self.pos, v) != 0 {
                let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v), at(&self.hi, v));
                let x = if x < lo {
                    lo
                } else if x > hi {
                    hi
                } else {
                    x
                };
                put(&mut self.x, v, x);
            }
        }
    }
}
