//! Scaling by powers of 2, on the sparse rows (the dense simplex's rule, see
//! "Scaling" in [`crate::simplex`]): exact, so the scaled program has the
//! same optimum and its solution is unscaled exactly.

use super::RevisedWorkspace;
use crate::linalg::real::Real;
use crate::mat::{at, pow2_into, put};

/// Row and column maxima with a binary exponent in this band (magnitudes in
/// [2^-10, 2^16)) are left as given; others are scaled to its nearest edge
/// (as the dense simplex).
const SCALE_BAND: (i32, i32) = (-9, 16);

/// Columns whose largest entry lies outside this band (about 1e-12 to
/// 1e12) are scaled before the rows (as the dense simplex).
const EXTREME_BAND: (i32, i32) = (-40, 40);

/// `v * f` stays finite (or `v` was infinite already).
#[inline]
fn finite_after<R: Real>(v: R, f: R) -> bool {
    !v.is_finite() || (v * f).is_finite()
}

impl<const T: usize, const L: usize, R: Real> RevisedWorkspace<T, L, R> {
    /// Equilibrates the stored rows: extreme columns, then rows, then
    /// columns outside [`SCALE_BAND`]; a factor that would overflow a bound,
    /// a right-hand side or a cost is skipped. Sets `unscale` and the scaled
    /// costs `cs`.
    pub(super) fn equilibrate(&mut self) {
        let (n, m) = (self.n, self.m);
        for f in self.unscale.iter_mut().take(n + m) {
            *f = R::ONE;
        }
        self.scale_columns(EXTREME_BAND);
        for i in 0..m {
            let (a, b) = (self.row_start(i), super::ui(&self.end, i));
            let vals = self.pool.get_mut(a..b).unwrap_or(&mut []);
            let amax = vals.iter().fold(R::ZERO, |t, &v| t.max(v.abs()));
            let Some(r) = pow2_into(amax, SCALE_BAND) else {
                continue;
            };
            let v = n + i;
            let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
            if !(finite_after(lo, r) && finite_after(hi, r)) {
                continue;
            }
            for a in vals.iter_mut() {
                *a *= r;
            }
            put(&mut self.lo, v, lo * r);
            put(&mut self.hi, v, hi * r);
            put(&mut self.unscale, v, R::ONE / r);
        }
        self.scale_columns(SCALE_BAND);
        for j in 0..n {
            let c = at(&self.c, j) * at(&self.unscale, j);
            put(&mut self.cs, j, c);
        }
    }

    /// Scales each column whose largest |entry| lies outside `band` to the
    /// band's nearest edge (factors computed into `dx`, then one pass over
    /// the entries).
    fn scale_columns(&mut self, band: (i32, i32)) {
        let n = self.n;
        let (b0, b1) = (self.base, self.row_start(self.m).min(T));
        for v in self.dx.iter_mut().take(n) {
            *v = R::ZERO;
        }
        let cols = self.col.get(b0..b1).unwrap_or(&[]);
        let vals = self.pool.get(b0..b1).unwrap_or(&[]);
        for (&j, &a) in cols.iter().zip(vals) {
            if let Some(c) = self.dx.get_mut(usize::from(j)) {
                *c = c.max(a.abs());
            }
        }
        let mut any = false;
        for j in 0..n {
            let f = match pow2_into(at(&self.dx, j), band) {
                Some(f) => {
                    // Column j times f: x_j = f x'_j, bounds / f, cost * f.
                    let (lo, hi) = (at(&self.lo, j), at(&self.hi, j));
                    let u = at(&self.unscale, j) * f;
                    let g = R::ONE / f;
                    if finite_after(lo, g)
                        && finite_after(hi, g)
                        && (at(&self.c, j) * u).is_finite()
                    {
                        put(&mut self.lo, j, lo * g);
                        put(&mut self.hi, j, hi * g);
                        put(&mut self.unscale, j, u);
                        any = true;
                        f
                    } else {
                        R::ONE
                    }
                }
                None => R::ONE,
            };
            put(&mut self.dx, j, f);
        }
        if any {
            let cols = self.col.get(b0..b1).unwrap_or(&[]);
            let vals = self.pool.get_mut(b0..b1).unwrap_or(&mut []);
            for (&j, a) in cols.iter().zip(vals.iter_mut()) {
                *a *= at(&self.dx, usize::from(j));
            }
        }
    }
}
