//! Scaling by powers of 2 (see "Scaling" in the module docs): exact, so the
//! scaled program has the same optimum and its solution is unscaled exactly.

use super::SimplexWorkspace;
use crate::linalg::real::Real;
use crate::mat::{at, band_edges, copy_into, pow2_into, put};

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// The objective coefficient of line `v` in the scaled problem.
    #[inline]
    pub(super) fn cost(&self, v: usize) -> R {
        if v < self.prog.n {
            at(&self.prog.c, v) * at(&self.scale.unscale, v)
        } else {
            R::ZERO
        }
    }

    /// Equilibrates the problem by powers of 2 (exact, so the optimum of the
    /// program as given is unchanged): columns with extreme entries (see
    /// [`EXTREME_BAND`]) first, then each row whose largest entry is outside
    /// [2^-10, 2^16) is scaled to bring it to the nearest edge, then each
    /// column likewise (rows and columns already in the band keep
    /// their scale, and the pivoting order its meaning). A factor that would
    /// make a bound, right-hand side or cost overflow is left at 1. Stores
    /// the scaled rows after the tableau (see [`rows`](super::rows)).
    /// Records whether a line was scaled down (its reduced costs shrink
    /// with it: see `price_in`).
    pub(super) fn equilibrate(&mut self) {
        let (n, m) = (self.prog.n, self.prog.m);
        for f in self.scale.unscale.iter_mut().take(n + m) {
            *f = R::ONE;
        }
        self.scale.scaled_down = false;
        self.scale.unit = true;
        if n > 0 && !self.in_band() {
            let mut changed = self.col_maxima_scale(EXTREME_BAND, false);
            let finite_after = |v: R, f: R| !v.is_finite() || (v * f).is_finite();
            for (i, row) in self.tab.cells.chunks_exact_mut(n).take(m).enumerate() {
                let amax = row.iter().fold(R::ZERO, |a, &x| a.max(x.abs()));
                let Some(r) = pow2_into(amax, SCALE_BAND) else {
                    continue;
                };
                let v = n + i;
                let (lo, hi) = (at(&self.prog.lo, v), at(&self.prog.hi, v));
                if !(finite_after(lo, r) && finite_after(hi, r)) {
                    continue;
                }
                for a in row.iter_mut() {
                    *a *= r;
                }
                put(&mut self.prog.lo, v, lo * r);
                put(&mut self.prog.hi, v, hi * r);
                put(&mut self.scale.unscale, v, R::ONE / r);
                changed = true;
            }
            self.col_maxima_scale(SCALE_BAND, !changed);
            let unscale = self.scale.unscale.iter().take(n + m);
            self.scale.scaled_down = unscale.clone().any(|&u| u < R::ONE);
            self.scale.unit = unscale.clone().all(|&u| u == R::ONE);
        }
        // The scaled rows into the store, after the tableau: a plain copy
        // when the rows were admitted by n + 1 entries each, else encoded
        // (they fit: see `reserve_store`; a store that did not would fail
        // every check).
        let mn = (m * n).min(T);
        self.cert.store_at = mn;
        self.cert.stored = match self.tab.cells.split_at_mut_checked(mn) {
            Some((src, dst)) if self.cert.plain() => match dst.get_mut(..mn) {
                Some(copy) => {
                    copy_into(copy, src);
                    m
                }
                None => 0,
            },
            Some((src, dst)) => super::rows::encode(src, n, m, dst),
            None => 0,
        };
    }

    /// Whether every row's and every column's largest entry lies in
    /// [`SCALE_BAND`] already (the common case: nothing to scale), from the
    /// maxima [`add_row_with`](Self::add_row_with) kept.
    pub(super) fn in_band(&self) -> bool {
        self.scale.rows_in_band
            && !self
                .shared
                .get(..self.prog.n)
                .unwrap_or(&[])
                .iter()
                .any(|&c| out_of_band(c))
    }

    /// Scales each column whose largest entry lies outside `band` (binary
    /// exponents) to the band's nearest edge; the column maxima are computed
    /// in one pass into `scratch[..n]` (or reused from the last call when
    /// `reuse`). Returns whether a column was scaled.
    pub(super) fn col_maxima_scale(&mut self, band: (i32, i32), reuse: bool) -> bool {
        let (n, m) = (self.prog.n, self.prog.m);
        if n == 0 {
            return false;
        }
        if !reuse && let Some(cm) = self.tab.scratch.get_mut(..n) {
            for v in cm.iter_mut() {
                *v = R::ZERO;
            }
            for row in self.tab.cells.chunks_exact(n).take(m) {
                for (c, &a) in cm.iter_mut().zip(row) {
                    *c = c.max(a.abs());
                }
            }
        }
        let finite_after = |v: R, f: R| !v.is_finite() || (v * f).is_finite();
        let mut any = false;
        for j in 0..n {
            let Some(f) = pow2_into(at(&self.tab.scratch, j), band) else {
                continue;
            };
            // Column j times f: x_j = f x'_j, so x'_j's bounds are lo / f
            // and its cost c f.
            let (lo, hi) = (at(&self.prog.lo, j), at(&self.prog.hi, j));
            let u = at(&self.scale.unscale, j) * f;
            let g = R::ONE / f;
            if !(finite_after(lo, g)
                && finite_after(hi, g)
                && (at(&self.prog.c, j) * u).is_finite())
            {
                continue;
            }
            for row in self.tab.cells.chunks_exact_mut(n).take(m) {
                if let Some(a) = row.get_mut(j) {
                    *a *= f;
                }
            }
            put(&mut self.prog.lo, j, lo * g);
            put(&mut self.prog.hi, j, hi * g);
            put(&mut self.scale.unscale, j, u);
            any = true;
        }
        any
    }
}

/// A row or column whose largest |entry| is `amax` needs scaling: outside
/// [`SCALE_BAND`] (a zero row or column is left alone, as [`pow2_into`]
/// leaves it). The band test of `pow2_into` without its other cases: this
/// runs once per added row.
#[inline]
pub(super) fn out_of_band<R: Real>(amax: R) -> bool {
    let (lo_edge, hi_edge) = band_edges::<R>(SCALE_BAND);
    amax >= hi_edge || (amax > R::ZERO && amax < lo_edge)
}

/// Row and column maxima with a binary exponent in this band (magnitudes in
/// [2^-10, 2^16)) are left as given; others are scaled to its nearest edge.
const SCALE_BAND: (i32, i32) = (-9, 16);

/// Columns with a largest entry outside this band (magnitudes in [2^-41,
/// 2^40), about 1e-12 to 1e12) are scaled before the rows: a variable with
/// huge coefficients (a torsion over a tiny patch) is rescaled itself, rather
/// than the rows it appears in, which would drown every other entry.
const EXTREME_BAND: (i32, i32) = (-40, 40);
