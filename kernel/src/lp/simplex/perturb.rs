//! Perturbation of the basics' bounds at a degenerate vertex (see
//! "Perturbation" in the module docs).

use super::{SimplexSettings, SimplexWorkspace};
use crate::linalg::real::Real;
use crate::mat::{at, idx, put};

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// Widens the bounds of every basic variable that is not fixed by a
    /// pseudo-random amount between a quarter and a half of its feasibility
    /// tolerance, so that the ratios of a degenerate vertex are no longer
    /// all 0 and Dantzig's rule progresses.
    pub(super) fn perturb(&mut self, s: &SimplexSettings) {
        for v in self.shared.iter_mut().take(self.prog.n + self.prog.m) {
            *v = R::ZERO;
        }
        for i in 0..self.prog.m {
            let v = idx(&self.tab.row_var, i);
            let (lo, hi) = (at(&self.prog.lo, v), at(&self.prog.hi, v));
            if lo == hi {
                continue;
            }
            // Weyl sequence: spread in [0.25, 0.5). `x - floor(x)` is exact
            // (as `fmod(x, 1)` is) and, unlike libm's `fmod`, has no integer
            // division that keeps a panic path linked into a C program.
            let x = R::from_f64(0.618_033_988_749_895) * (R::from_f64(v as f64) + R::ONE);
            let frac = x - x.floor();
            let quarter = R::from_f64(0.25);
            let w = quarter + quarter * frac;
            let d = w * s.ftol(if lo.is_finite() { lo } else { hi });
            put(&mut self.shared, v, d);
            put(&mut self.prog.lo, v, lo - d);
            put(&mut self.prog.hi, v, hi + d);
        }
    }

    /// Restores the bounds [`perturb`](Self::perturb) widened; a non-basic
    /// variable left outside its restored bound moves onto it (the basics
    /// with it).
    pub(super) fn unperturb(&mut self) {
        for v in 0..self.prog.n + self.prog.m {
            let d = at(&self.shared, v);
            if d != R::ZERO {
                let (lo, hi) = (at(&self.prog.lo, v), at(&self.prog.hi, v));
                put(&mut self.prog.lo, v, lo + d);
                put(&mut self.prog.hi, v, hi - d);
                put(&mut self.shared, v, R::ZERO);
            }
        }
        for k in 0..self.tab.ncols {
            let v = idx(&self.tab.col_var, k);
            let (x, lo, hi) = (
                at(&self.prog.x, v),
                at(&self.prog.lo, v),
                at(&self.prog.hi, v),
            );
            let target = if x < lo {
                lo
            } else if x > hi {
                hi
            } else {
                continue;
            };
            self.step(k, target - x);
            put(&mut self.prog.x, v, target);
        }
    }
}
