//! Building the program ([`begin`](RevisedWorkspace::begin), bounds,
//! objective, rows stored sparsely) and reading the solution back.

use super::{EMPTY, RevisedWorkspace, put_u, ui};
use crate::error::{Error, Field, Item, Place};
use crate::linalg::real::Real;
use crate::mat::{at, put};
use crate::simplex::{Relation, SimplexResult, Status};

const EDIT_AFTER_SOLVE: Error = Error::BadSetting {
    name: "RevisedWorkspace: call begin() before editing a solved problem",
};

impl<const T: usize, const L: usize, R: Real> RevisedWorkspace<T, L, R> {
    /// Starts a problem of `n_vars` variables, each `0 <= x_j < +inf` with
    /// objective coefficient 0, and no rows. More variables than `L` lines,
    /// or `2 n_vars^2 > T`, is [`Error::Capacity`] ([`Item::LpColumns`]).
    pub fn begin(&mut self, n_vars: usize) -> Result<(), Error> {
        crate::lp::check_revised_columns::<T, L>(n_vars)?;
        self.n = n_vars;
        self.base = 2 * n_vars * n_vars;
        self.m = 0;
        self.solved = false;
        self.result = EMPTY;
        for j in 0..n_vars {
            put(&mut self.lo, j, R::ZERO);
            put(&mut self.hi, j, R::INFINITY);
            put(&mut self.c, j, R::ZERO);
        }
        Ok(())
    }

    /// Number of variables n.
    pub fn n_vars(&self) -> usize {
        self.n
    }

    /// Number of rows m.
    pub fn n_rows(&self) -> usize {
        self.m
    }

    fn check_var(&self, var: usize) -> Result<(), Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        if var >= self.n {
            return Err(Error::Dimension {
                name: 'x',
                expected: self.n,
                found: var,
            });
        }
        Ok(())
    }

    /// Sets `lo <= x_var <= hi`; `lo` may be `-inf`, `hi` may be `+inf`.
    /// NaN is [`Error::NonFinite`]; `lo > hi` makes the problem infeasible.
    pub fn set_bounds(&mut self, var: usize, lo: R, hi: R) -> Result<(), Error> {
        self.check_var(var)?;
        if lo.is_nan() || hi.is_nan() {
            return Err(non_finite('x', var, 0));
        }
        put(&mut self.lo, var, lo);
        put(&mut self.hi, var, hi);
        Ok(())
    }

    /// Sets the objective coefficient of one variable (maximised).
    pub fn set_objective_coef(&mut self, var: usize, c: R) -> Result<(), Error> {
        self.check_var(var)?;
        if !c.is_finite() {
            return Err(non_finite('c', 0, var));
        }
        put(&mut self.c, var, c);
        Ok(())
    }

    /// Sets the whole objective `c` (length n_vars); `c^T x` is maximised.
    pub fn set_objective(&mut self, c: &[R]) -> Result<(), Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        if c.len() != self.n {
            return Err(Error::Dimension {
                name: 'c',
                expected: self.n,
                found: c.len(),
            });
        }
        if let Some(j) = c.iter().position(|v| !v.is_finite()) {
            return Err(non_finite('c', 0, j));
        }
        for (dst, &v) in self.c.iter_mut().zip(c) {
            *dst = v;
        }
        Ok(())
    }

    /// Adds the row `coeffs^T x (rel) rhs` (dense, length n_vars) and
    /// returns its index.
    pub fn add_row(&mut self, coeffs: &[R], rel: Relation, rhs: R) -> Result<usize, Error> {
        if coeffs.len() != self.n {
            return Err(Error::Dimension {
                name: 'A',
                expected: self.n,
                found: coeffs.len(),
            });
        }
        self.add_row_with(rel, rhs, |row| {
            for (d, &s) in row.iter_mut().zip(coeffs) {
                *d = s;
            }
        })
    }

    /// Adds a sparse row `sum_k coef_k x_{var_k} (rel) rhs` from
    /// `(var, coef)` terms (a repeated variable adds up).
    pub fn add_sparse_row(
        &mut self,
        terms: &[(usize, R)],
        rel: Relation,
        rhs: R,
    ) -> Result<usize, Error> {
        if let Some(&(v, _)) = terms.iter().find(|t| t.0 >= self.n) {
            return Err(Error::Dimension {
                name: 'x',
                expected: self.n,
                found: v,
            });
        }
        self.add_row_with(rel, rhs, |row| {
            for &(v, a) in terms {
                if let Some(x) = row.get_mut(v) {
                    *x += a;
                }
            }
        })
    }

    /// Adds a row written in place: `fill` receives a zeroed dense slice
    /// (length n_vars) and writes `a`; the row `a^T x (rel) rhs` is stored
    /// by its non-zeros. Returns its index. A non-finite coefficient is
    /// [`Error::NonFinite`] and the row is not added; a row whose line or
    /// non-zeros do not fit is [`Error::Capacity`] ([`Item::LpRows`]).
    pub fn add_row_with<F: FnOnce(&mut [R])>(
        &mut self,
        rel: Relation,
        rhs: R,
        fill: F,
    ) -> Result<usize, Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        let (n, i) = (self.n, self.m);
        let full = Error::Capacity {
            item: Item::LpRows,
            needed: i + 1,
            capacity: i,
        };
        if n + i + 1 > L {
            return Err(full);
        }
        if !rhs.is_finite() {
            return Err(non_finite('b', i, 0));
        }
        let start = self.row_start(i);
        let Some(row) = self.g.get_mut(..n) else {
            return Err(full);
        };
        for v in row.iter_mut() {
            *v = R::ZERO;
        }
        fill(row);
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(non_finite('A', i, j));
        }
        let nnz = row.iter().filter(|&&a| a != R::ZERO).count();
        if start + nnz > T {
            return Err(full);
        }
        let mut k = start;
        for (j, &a) in row.iter().enumerate() {
            if a != R::ZERO {
                if let Some(c) = self.col.get_mut(k) {
                    *c = u16::try_from(j).unwrap_or(u16::MAX);
                }
                put(&mut self.pool, k, a);
                k += 1;
            }
        }
        put_u(&mut self.end, i, k);
        let (lo, hi) = match rel {
            Relation::Le => (R::NEG_INFINITY, rhs),
            Relation::Ge => (rhs, R::INFINITY),
            Relation::Eq => (rhs, rhs),
        };
        put(&mut self.lo, n + i, lo);
        put(&mut self.hi, n + i, hi);
        self.m = i + 1;
        Ok(i)
    }

    /// Gives row `row` the range `lo <= a^T x <= hi` (`lo` may be `-inf`,
    /// `hi` `+inf`; NaN is [`Error::NonFinite`], `lo > hi` infeasible).
    pub fn set_row_range(&mut self, row: usize, lo: R, hi: R) -> Result<(), Error> {
        if row >= self.m {
            return Err(Error::Dimension {
                name: 'b',
                expected: self.m,
                found: row,
            });
        }
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        if lo.is_nan() || hi.is_nan() {
            return Err(non_finite('b', row, 0));
        }
        put(&mut self.lo, self.n + row, lo);
        put(&mut self.hi, self.n + row, hi);
        Ok(())
    }

    /// The first stored entry of row i.
    #[inline]
    pub(super) fn row_start(&self, i: usize) -> usize {
        if i == 0 {
            self.base
        } else {
            ui(&self.end, i - 1)
        }
    }

    /// Row i's column indices and values.
    #[inline]
    pub(super) fn row(&self, i: usize) -> (&[u16], &[R]) {
        let (a, b) = (self.row_start(i), ui(&self.end, i));
        (
            self.col.get(a..b).unwrap_or(&[]),
            self.pool.get(a..b).unwrap_or(&[]),
        )
    }

    /// `a_i . v` (v indexed by variable).
    #[inline]
    pub(super) fn row_dot(&self, i: usize, v: &[R]) -> R {
        let (c, a) = self.row(i);
        c.iter().zip(a).map(|(&j, &a)| a * at(v, j as usize)).sum()
    }

    /// The values of the n variables after a solve (the optimum when
    /// [`Status::Optimal`], the last point otherwise).
    pub fn solution(&self) -> &[R] {
        self.x.get(..self.n).unwrap_or(&[])
    }

    /// The value of variable `var` after a solve (0 outside the problem).
    pub fn value(&self, var: usize) -> R {
        if var < self.n {
            at(&self.x, var)
        } else {
            R::ZERO
        }
    }

    /// The row activities `a_i^T x` after a solve, one per row.
    pub fn activities(&self) -> &[R] {
        self.x.get(self.n..self.n + self.m).unwrap_or(&[])
    }

    /// The result of the last solve.
    pub fn result(&self) -> SimplexResult {
        self.result
    }

    /// Unscales the point (powers of 2: exact), computes the objective and
    /// records the result.
    pub(super) fn finish(&mut self, status: Status, pivots: usize) -> SimplexResult {
        let lines = self.n + self.m;
        for (x, &f) in self.x.iter_mut().zip(&self.unscale).take(lines) {
            *x *= f;
        }
        let objective = match status {
            Status::Infeasible => R::NEG_INFINITY,
            Status::Unbounded => R::INFINITY,
            Status::Optimal | Status::IterationLimit | Status::Numerical => self
                .c
                .iter()
                .zip(&self.x)
                .take(self.n)
                .map(|(&c, &x)| c * x)
                .sum::<R>(),
        };
        self.solved = true;
        self.result = SimplexResult {
            status,
            objective: objective.to_f64(),
            pivots,
        };
        self.result
    }
}

fn non_finite(name: char, row: usize, col: usize) -> Error {
    Error::NonFinite {
        place: Place::Matrix { name, row, col },
        field: Field::Entry,
    }
}
