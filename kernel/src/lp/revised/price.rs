//! Pricing (Dantzig's rule, Bland's rule after a degenerate stall) on the
//! duals `y = w^T M^-1`, and the ratio test (Harris' two passes, the
//! textbook test under Bland's rule) over the sparse rows.

use super::{RevisedWorkspace, cu, ftol, ui};
use crate::mat::{at, put};
use crate::simplex::SimplexSettings;

/// A pivot whose objective gain is at most this fraction of the feasibility
/// tolerance counts as degenerate (for the switch to Bland's rule).
pub(super) const DEGENERATE_GAIN: f64 = 1e-3;

/// The active line pricing chose to release.
#[derive(Debug, Clone, Copy)]
pub(super) struct Entering {
    /// Its position in `M`.
    pub pos: usize,
    /// Its line.
    pub line: usize,
    /// +1: its value increases; -1: it decreases.
    pub dir: f64,
    /// |reduced cost|.
    pub mag: f64,
}

impl<const T: usize, const L: usize> RevisedWorkspace<T, L> {
    /// -1, 0, +1: line v below its lower bound (+1: wants to increase),
    /// feasible, above its upper bound.
    #[inline]
    pub(super) fn infeasibility(&self, v: usize, s: &SimplexSettings) -> f64 {
        let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v), at(&self.hi, v));
        if x < lo - ftol(s, lo) {
            1.0
        } else if x > hi + ftol(s, hi) {
            -1.0
        } else {
            0.0
        }
    }

    /// The Phase I gradient over the variables into `g`: the signed sum of
    /// the infeasible basics (a structural's unit vector, a logical's row).
    /// Returns whether any basic is infeasible.
    pub(super) fn phase1_gradient(&mut self, s: &SimplexSettings) -> bool {
        let n = self.n;
        for v in self.g.iter_mut().take(n) {
            *v = 0.0;
        }
        let mut any = false;
        for v in 0..n + self.m {
            if ui(&self.pos, v) != 0 {
                continue;
            }
            let w = self.infeasibility(v, s);
            if w == 0.0 {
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
            *v = 0.0;
        }
        for j in 0..n {
            let w = if phase1 {
                at(&self.g, j)
            } else {
                at(&self.cs, j)
            };
            if w == 0.0 {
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
    pub(super) fn price(&self, otol: f64, bland: bool) -> (Option<Entering>, bool) {
        let mut enter: Option<Entering> = None;
        let mut skipped = false;
        for p in 0..self.n {
            let v = ui(&self.line_at, p);
            let r = at(&self.y, p);
            let xv = at(&self.x, v);
            let dir = if r > otol && xv < at(&self.hi, v) {
                1.0
            } else if r < -otol && xv > at(&self.lo, v) {
                -1.0
            } else {
                continue;
            };
            if self.rejected.get(p).copied().unwrap_or(true) {
                skipped = true;
                continue;
            }
            let mag = libm::fabs(r);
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
    pub(super) fn direction(&mut self, e: &Entering) {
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
                0.0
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
                0.0
            } else {
                let cols = self.col.get(start..end).unwrap_or(&[]);
                let vals = self.pool.get(start..end).unwrap_or(&[]);
                cols.iter()
                    .zip(vals)
                    .map(|(&j, &a)| a * dx.get(usize::from(j)).copied().unwrap_or(0.0))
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
        e: &Entering,
        phase1: bool,
        bland: bool,
        s: &SimplexSettings,
    ) -> (f64, f64, bool) {
        let xq = at(&self.x, e.line);
        let span = if e.dir > 0.0 {
            at(&self.hi, e.line) - xq
        } else {
            xq - at(&self.lo, e.line)
        }
        .max(0.0);
        let mut theta_max = span;
        let mut theta_min = span;
        let mut unblocked_move = false;
        for v in 0..self.n + self.m {
            if ui(&self.pos, v) != 0 {
                continue;
            }
            let a = at(&self.rate, v);
            unblocked_move |= a != 0.0 && libm::fabs(a) <= s.pivot_tol;
            let exact = match self.line_ratio(v, a, phase1, s) {
                Some((exact, relaxed)) => {
                    theta_max = theta_max.min(relaxed);
                    theta_min = theta_min.min(exact);
                    exact
                }
                None => f64::INFINITY,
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
    pub(super) fn ratio_pass2(&self, theta_max: f64, bland: bool) -> Option<(usize, f64)> {
        let mut leave: Option<(usize, f64, f64)> = None; // (line, theta, |rate|)
        for v in 0..self.n + self.m {
            if ui(&self.pos, v) != 0 {
                continue;
            }
            let exact = at(&self.ratio, v);
            if exact <= theta_max {
                let mag = libm::fabs(at(&self.rate, v));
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
    fn line_ratio(
        &self,
        v: usize,
        rate: f64,
        phase1: bool,
        s: &SimplexSettings,
    ) -> Option<(f64, f64)> {
        if libm::fabs(rate) <= s.pivot_tol {
            return None;
        }
        let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v), at(&self.hi, v));
        let w = if phase1 {
            self.infeasibility(v, s)
        } else {
            0.0
        };
        if w > 0.0 {
            return (rate > 0.0).then(|| {
                let t = (lo - x) / rate;
                (t, t)
            });
        }
        if w < 0.0 {
            return (rate < 0.0).then(|| {
                let t = (x - hi) / -rate;
                (t, t)
            });
        }
        if rate > 0.0 {
            hi.is_finite().then(|| {
                let inv = 1.0 / rate;
                let t = ((hi - x) * inv).max(0.0);
                let r = ((hi + ftol(s, hi) - x) * inv).max(0.0);
                (t, r)
            })
        } else {
            lo.is_finite().then(|| {
                let inv = -1.0 / rate;
                let t = ((x - lo) * inv).max(0.0);
                let r = ((x - lo + ftol(s, lo)) * inv).max(0.0);
                (t, r)
            })
        }
    }

    /// The bound basic line v lands on when it leaves at `rate`: the bound
    /// it moves towards if feasible, the bound it violated (and now meets)
    /// if infeasible.
    pub(super) fn leaving_target(&self, v: usize, rate: f64, s: &SimplexSettings) -> Option<f64> {
        let w = self.infeasibility(v, s);
        let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
        let to_lo = w > 0.0 || (w == 0.0 && rate <= 0.0);
        let b = if to_lo { lo } else { hi };
        b.is_finite().then_some(b)
    }

    /// Moves the point by `theta` along the direction of `e`.
    pub(super) fn step(&mut self, e: &Entering, theta: f64) {
        if theta == 0.0 {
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
        let noise = 1e-3 * s.pivot_tol;
        (0..self.n + self.m).any(|v| {
            if ui(&self.pos, v) != 0 {
                return false;
            }
            let a = at(&self.rate, v);
            let a = if libm::fabs(a) > noise { a } else { 0.0 };
            (a > 0.0 && at(&self.hi, v).is_finite()) || (a < 0.0 && at(&self.lo, v).is_finite())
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
            put(&mut self.shift, v, 0.0);
            let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
            if ui(&self.pos, v) != 0 || lo == hi {
                continue;
            }
            let t = 0.618_033_988_749_895 * (v as f64 + 1.0);
            let w = 0.25 + 0.25 * (t - libm::floor(t));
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
            if d != 0.0 {
                let (lo, hi) = (at(&self.lo, v) + d, at(&self.hi, v) - d);
                put(&mut self.lo, v, lo);
                put(&mut self.hi, v, hi);
                put(&mut self.shift, v, 0.0);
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
