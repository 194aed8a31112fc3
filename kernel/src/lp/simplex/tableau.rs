//! The condensed tableau: the start basis, the exchange pivot, steps along a
//! column, column deletion and the reduced costs.

use super::ratio::Entering;
use super::{SimplexSettings, SimplexWorkspace};
use crate::linalg::real::Real;
use crate::mat::{at, dot, idx, put};

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// The start basis: structurals non-basic at a finite bound (0 when
    /// free), logicals basic at `s_i = a_i^T x`.
    pub(super) fn start_basis(&mut self) {
        let (n, m) = (self.prog.n, self.prog.m);
        for j in 0..n {
            let (lo, hi) = (at(&self.prog.lo, j), at(&self.prog.hi, j));
            let v = if lo.is_finite() {
                lo
            } else if hi.is_finite() {
                hi
            } else {
                R::ZERO
            };
            put(&mut self.prog.x, j, v);
            if let Some(cv) = self.tab.col_var.get_mut(j) {
                *cv = j;
            }
            let c = self.cost(j);
            put(&mut self.tab.dj, j, c);
        }
        self.tab.ncols = n;
        for i in 0..m {
            let a = if n == 0 {
                R::ZERO
            } else {
                dot(
                    self.tab.cells.get(i * n..i * n + n).unwrap_or(&[]),
                    self.prog.x.get(..n).unwrap_or(&[]),
                )
            };
            put(&mut self.prog.x, n + i, a);
            if let Some(rv) = self.tab.row_var.get_mut(i) {
                *rv = n + i;
            }
        }
    }

    /// Equality elimination: pivots each fixed logical out on its row's
    /// largest entry, moving the point onto the equality, and deletes its
    /// column. Returns the pivots done.
    pub(super) fn eliminate_equalities(&mut self, s: &SimplexSettings) -> usize {
        let (n, m) = (self.prog.n, self.prog.m);
        let mut pivots = 0usize;
        for i in 0..m {
            let v = idx(&self.tab.row_var, i);
            let target = at(&self.prog.lo, v);
            if v < n || target != at(&self.prog.hi, v) {
                continue;
            }
            let row = self
                .tab
                .cells
                .get(i * n..i * n + self.tab.ncols)
                .unwrap_or(&[])
                .iter();
            let mut best: Option<(usize, R)> = None;
            for (k, &a) in row.enumerate() {
                let mag = a.abs();
                if mag > R::from_f64(s.pivot_tol) && best.is_none_or(|(_, b)| mag > b) {
                    best = Some((k, mag));
                }
            }
            let Some((q, _)) = best else {
                continue;
            };
            let delta = (target - at(&self.prog.x, v)) / self.t(i, q);
            self.step(q, delta);
            self.pivot(i, q);
            // Land exactly on the equality, moving the basics consistently.
            let rest = target - at(&self.prog.x, v);
            self.step(q, rest);
            put(&mut self.prog.x, v, target);
            self.delete_col(q);
            pivots += 1;
        }
        pivots
    }

    /// Moves the entering column `e` by `theta` and exchanges it with row p's
    /// basic, which lands on the bound it moves towards (or, infeasible, on
    /// the bound it violated); a fixed leaving variable's column is deleted.
    #[inline(always)]
    pub(super) fn exchange(&mut self, p: usize, e: &Entering<R>, theta: R, s: &SimplexSettings) {
        let q = e.col;
        let pv = idx(&self.tab.row_var, p);
        let rate = self.t(p, q) * e.dir;
        let target = self.leaving_target(p, rate, s);
        self.step(q, e.dir * theta);
        self.pivot(p, q);
        if let Some(b) = target {
            // Now non-basic in column q: move it onto the bound exactly,
            // the basics with it, so the point stays on s = A x.
            let rest = b - at(&self.prog.x, pv);
            self.step(q, rest);
            put(&mut self.prog.x, pv, b);
        }
        if at(&self.prog.lo, pv) == at(&self.prog.hi, pv) {
            self.delete_col(q);
        }
    }

    /// Deletes live column `k` (its variable is non-basic and fixed): the last
    /// live column moves into its place.
    pub(super) fn delete_col(&mut self, k: usize) {
        let Some(last) = self.tab.ncols.checked_sub(1) else {
            return;
        };
        let n = self.prog.n;
        if n > 0 {
            for row in self.tab.cells.chunks_exact_mut(n).take(self.prog.m) {
                let v = at(row, last);
                put(row, k, v);
            }
        }
        let v = at(&self.tab.dj, last);
        put(&mut self.tab.dj, k, v);
        let cv = idx(&self.tab.col_var, last);
        if let Some(x) = self.tab.col_var.get_mut(k) {
            *x = cv;
        }
        self.tab.ncols = last;
    }

    /// Exchange pivot on (row p, live column q): the basic variable of row p
    /// and the non-basic variable of column q trade places.
    pub(super) fn pivot(&mut self, p: usize, q: usize) {
        let n = self.prog.n;
        let nc = self.tab.ncols;
        if n == 0 {
            return;
        }
        let start = p * n;
        let Some(prow) = self.tab.cells.get_mut(start..start + nc) else {
            return;
        };
        let piv = at(prow, q);
        let inv = R::ONE / piv;
        let Some(scr) = self.tab.scratch.get_mut(..nc) else {
            return;
        };
        for (s, t) in scr.iter_mut().zip(prow.iter_mut()) {
            let r = -*t * inv;
            *s = r;
            *t = r;
        }
        put(scr, q, inv);
        put(prow, q, inv);
        let scr = &*scr;
        for (i, row) in self
            .tab
            .cells
            .chunks_exact_mut(n)
            .take(self.prog.m)
            .enumerate()
        {
            if i == p {
                continue;
            }
            if let Some(row) = row.get_mut(..nc) {
                let f = at(row, q);
                if f != R::ZERO {
                    for (t, &s) in row.iter_mut().zip(scr) {
                        *t += f * s;
                    }
                    put(row, q, f * inv);
                }
            }
        }
        if let Some(dj) = self.tab.dj.get_mut(..nc) {
            let f = at(dj, q);
            if f != R::ZERO {
                for (t, &s) in dj.iter_mut().zip(scr) {
                    *t += f * s;
                }
                put(dj, q, f * inv);
            }
        }
        let bv = idx(&self.tab.row_var, p);
        let nv = idx(&self.tab.col_var, q);
        if let Some(x) = self.tab.row_var.get_mut(p) {
            *x = nv;
        }
        if let Some(x) = self.tab.col_var.get_mut(q) {
            *x = bv;
        }
    }

    /// Moves the non-basic variable of column q by `delta`, updating every basic value.
    pub(super) fn step(&mut self, q: usize, delta: R) {
        let n = self.prog.n;
        if n == 0 || delta == R::ZERO {
            return;
        }
        for (i, row) in self.tab.cells.chunks_exact(n).take(self.prog.m).enumerate() {
            let v = idx(&self.tab.row_var, i);
            if let Some(x) = self.prog.x.get_mut(v) {
                *x += at(row, q) * delta;
            }
        }
        let v = idx(&self.tab.col_var, q);
        if let Some(x) = self.prog.x.get_mut(v) {
            *x += delta;
        }
    }

    /// Column q's entry in row i.
    #[inline]
    pub(super) fn t(&self, i: usize, q: usize) -> R {
        at(&self.tab.cells, i * self.prog.n + q)
    }

    /// Deletes the live columns of fixed non-basic variables.
    pub(super) fn delete_fixed_cols(&mut self) {
        let mut k = 0;
        for _ in 0..self.prog.n {
            if k >= self.tab.ncols {
                break;
            }
            let v = idx(&self.tab.col_var, k);
            if at(&self.prog.lo, v) == at(&self.prog.hi, v) {
                self.delete_col(k);
            } else {
                k += 1;
            }
        }
    }

    /// The reduced costs of the live columns from the tableau:
    /// `d_k = c_{N_k} + sum_i c_{B_i} T_ik`.
    pub(super) fn recompute_dj(&mut self) {
        let (n, nc) = (self.prog.n, self.tab.ncols);
        for k in 0..nc {
            let c = self.cost(idx(&self.tab.col_var, k));
            put(&mut self.tab.dj, k, c);
        }
        for i in 0..self.prog.m {
            let cb = self.cost(idx(&self.tab.row_var, i));
            if cb == R::ZERO {
                continue;
            }
            let row = self.tab.cells.get(i * n..i * n + nc).unwrap_or(&[]);
            if let Some(dj) = self.tab.dj.get_mut(..nc) {
                for (d, &a) in dj.iter_mut().zip(row) {
                    *d += cb * a;
                }
            }
        }
    }
}
