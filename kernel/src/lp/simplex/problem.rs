//! Building the program: [`begin`](SimplexWorkspace::begin), bounds,
//! objective and rows, and reading the solution back.

use super::scaling::out_of_band;
use super::{Relation, SimplexResult, SimplexWorkspace, Status};
use crate::error::{Error, Field, Item, Place};
use crate::linalg::real::Real;
use crate::lp::{check_lp_columns, lp_rows_error, lp_rows_fit};
use crate::mat::{at, copy_into, dot, put};

pub(super) const EDIT_AFTER_SOLVE: Error = Error::BadSetting {
    name: "SimplexWorkspace: call begin() before editing a solved problem",
};

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// Starts a problem of `n_vars` variables, each `0 <= x_j < +inf` with
    /// objective coefficient 0, and no rows. `n_vars > L` is
    /// [`Error::Capacity`] ([`Item::LpColumns`]).
    pub fn begin(&mut self, n_vars: usize) -> Result<(), Error> {
        check_lp_columns::<T, L>(n_vars)?;
        self.prog.n = n_vars;
        self.prog.m = 0;
        self.tab.ncols = 0;
        self.solved = false;
        self.result = SimplexResult::EMPTY;
        for v in self.prog.lo.iter_mut().take(n_vars) {
            *v = R::ZERO;
        }
        for v in self.prog.hi.iter_mut().take(n_vars) {
            *v = R::INFINITY;
        }
        for v in self.prog.c.iter_mut().take(n_vars) {
            *v = R::ZERO;
        }
        for v in self.shared.iter_mut().take(n_vars) {
            *v = R::ZERO;
        }
        self.scale.rows_in_band = true;
        self.cert.reserve = 0;
        self.cert.counted = false;
        Ok(())
    }

    /// Number of variables n.
    pub fn n_vars(&self) -> usize {
        self.prog.n
    }

    /// Number of rows m.
    pub fn n_rows(&self) -> usize {
        self.prog.m
    }

    pub(super) fn check_var(&self, var: usize) -> Result<(), Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        if var >= self.prog.n {
            return Err(Error::Dimension {
                name: 'x',
                expected: self.prog.n,
                found: var,
            });
        }
        Ok(())
    }

    /// Sets `lo <= x_var <= hi`; `lo` may be `-inf`, `hi` may be `+inf`.
    /// NaN is [`Error::NonFinite`]; `lo > hi` is allowed and makes the problem
    /// infeasible.
    pub fn set_bounds(&mut self, var: usize, lo: R, hi: R) -> Result<(), Error> {
        self.check_var(var)?;
        if lo.is_nan() || hi.is_nan() {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'x',
                    row: var,
                    col: 0,
                },
                field: Field::Entry,
            });
        }
        put(&mut self.prog.lo, var, lo);
        put(&mut self.prog.hi, var, hi);
        Ok(())
    }

    /// Sets the objective coefficient of one variable (maximised).
    pub fn set_objective_coef(&mut self, var: usize, c: R) -> Result<(), Error> {
        self.check_var(var)?;
        if !c.is_finite() {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'c',
                    row: 0,
                    col: var,
                },
                field: Field::Entry,
            });
        }
        put(&mut self.prog.c, var, c);
        Ok(())
    }

    /// Sets the whole objective `c` (length n_vars); `c^T x` is maximised.
    pub fn set_objective(&mut self, c: &[R]) -> Result<(), Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        if c.len() != self.prog.n {
            return Err(Error::Dimension {
                name: 'c',
                expected: self.prog.n,
                found: c.len(),
            });
        }
        if let Some(j) = c.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'c',
                    row: 0,
                    col: j,
                },
                field: Field::Entry,
            });
        }
        if let Some(dst) = self.prog.c.get_mut(..self.prog.n) {
            copy_into(dst, c);
        }
        Ok(())
    }

    /// Adds the row `coeffs^T x (rel) rhs` (dense, length n_vars) and returns
    /// its index.
    pub fn add_row(&mut self, coeffs: &[R], rel: Relation, rhs: R) -> Result<usize, Error> {
        if coeffs.len() != self.prog.n {
            return Err(Error::Dimension {
                name: 'A',
                expected: self.prog.n,
                found: coeffs.len(),
            });
        }
        self.add_row_with(rel, rhs, |row| copy_into(row, coeffs))
    }

    /// Moves the lower side of rows `first..` by `by` (`-inf` stays
    /// `-inf`): `a^T x >= rhs + by`. Before a solve.
    pub(crate) fn shift_lower_from(&mut self, first: usize, by: R) {
        let start = self.prog.n.saturating_add(first);
        let end = self.prog.n.saturating_add(self.prog.m);
        for v in self.prog.lo.get_mut(start..end).unwrap_or(&mut []) {
            *v += by;
        }
    }

    /// Adds a sparse row `sum_k coef_k x_{var_k} (rel) rhs` from
    /// `(var, coef)` terms (a repeated variable adds up) and returns its index.
    pub fn add_sparse_row(
        &mut self,
        terms: &[(usize, R)],
        rel: Relation,
        rhs: R,
    ) -> Result<usize, Error> {
        if let Some(&(v, _)) = terms.iter().find(|t| t.0 >= self.prog.n) {
            return Err(Error::Dimension {
                name: 'x',
                expected: self.prog.n,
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

    /// Adds a row written in place: `fill` receives the zeroed coefficient
    /// slice (length n_vars) and writes `a`; the row is `a^T x (rel) rhs`.
    /// Lets a caller write G, F or J^T rows straight into the tableau with no
    /// buffer of its own. Returns the row's index. A non-finite coefficient is
    /// [`Error::NonFinite`], a row whose tableau entries and stored copy do
    /// not fit the buffer (see [`SimplexWorkspace`]) [`Error::Capacity`]
    /// ([`Item::LpRows`]); either way the row is not added.
    pub fn add_row_with<F: FnOnce(&mut [R])>(
        &mut self,
        rel: Relation,
        rhs: R,
        fill: F,
    ) -> Result<usize, Error> {
        fill(self.open_row(rhs)?);
        self.admit_row(rel, rhs)
    }

    /// The checks before row `prog.m` is written (the problem is open, the
    /// row fits, `rhs` is finite), then its tableau entries zeroed and
    /// handed out for [`add_row_with`](Self::add_row_with)'s `fill`. Not
    /// generic over `fill`, nor is [`admit_row`](Self::admit_row), so
    /// each is compiled once per workspace however many callers write rows.
    #[inline(never)]
    fn open_row(&mut self, rhs: R) -> Result<&mut [R], Error> {
        if self.solved {
            return Err(EDIT_AFTER_SOLVE);
        }
        let n = self.prog.n;
        let i = self.prog.m;
        // Row i fits when its line and its n tableau entries do.
        if !lp_rows_fit::<T, L>(n, i + 1) {
            return Err(lp_rows_error::<T, L>(n, i + 1));
        }
        if !rhs.is_finite() {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'b',
                    row: i,
                    col: 0,
                },
                field: Field::Entry,
            });
        }
        let start = i * n;
        let Some(row) = self.tab.cells.get_mut(start..start + n) else {
            return Err(lp_rows_error::<T, L>(n, i + 1));
        };
        for v in row.iter_mut() {
            *v = R::ZERO;
        }
        Ok(row)
    }

    /// Admits row `prog.m` as written in the tableau: finiteness, the row
    /// and column maxima the solve's scaling starts from, its stored copy's
    /// room, and the bounds of its logical from `rel` and `rhs`.
    #[inline(never)]
    fn admit_row(&mut self, rel: Relation, rhs: R) -> Result<usize, Error> {
        let n = self.prog.n;
        let i = self.prog.m;
        let row = self.tab.cells.get(i * n..i * n + n).unwrap_or(&[]);
        // One pass: finiteness, and the row and column maxima the solve's
        // scaling starts from (see `in_band`). NaN fails `a < inf` too.
        let mut rmax = R::ZERO;
        let mut finite = true;
        let Some(cm) = self.shared.get_mut(..n) else {
            return Err(Error::Capacity {
                item: Item::LpColumns,
                needed: n,
                capacity: L,
            });
        };
        for (c, &v) in cm.iter_mut().zip(row.iter()) {
            let a = v.abs();
            finite &= a < R::INFINITY;
            if a > *c {
                *c = a;
            }
            if a > rmax {
                rmax = a;
            }
        }
        if !finite {
            let j = row.iter().position(|v| !v.is_finite()).unwrap_or(0);
            // The maxima may hold this row's entries: the scaling then
            // recomputes them from the tableau.
            self.scale.rows_in_band = false;
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'A',
                    row: i,
                    col: j,
                },
                field: Field::Entry,
            });
        }
        if !self.reserve_store(i) {
            // The maxima hold this row's entries (as above).
            self.scale.rows_in_band = false;
            return Err(Error::Capacity {
                item: Item::LpRows,
                needed: i + 1,
                capacity: i,
            });
        }
        self.scale.rows_in_band &= !out_of_band(rmax);
        let (lo, hi) = match rel {
            Relation::Le => (R::NEG_INFINITY, rhs),
            Relation::Ge => (rhs, R::INFINITY),
            Relation::Eq => (rhs, rhs),
        };
        put(&mut self.prog.lo, n + i, lo);
        put(&mut self.prog.hi, n + i, hi);
        put(&mut self.prog.c, n + i, R::ZERO);
        self.prog.m = i + 1;
        Ok(i)
    }

    /// Reserves the store's entries for row `i` (written in the tableau):
    /// false when the tableau's rows and the stored rows, this one
    /// included, do not fit. The bound of n + 1 entries per row first; once
    /// it no longer fits, the rows' own [`stored_len`](super::stored_len)s,
    /// counted (those of the rows before `i` once).
    fn reserve_store(&mut self, i: usize) -> bool {
        let n = self.prog.n;
        let rows_end = (i + 1) * n;
        let bound = self.cert.reserve + n + 1;
        if !self.cert.counted && rows_end + bound <= T {
            self.cert.reserve = bound;
            return true;
        }
        let cells = &self.tab.cells;
        if !self.cert.counted {
            self.cert.reserve = super::rows::stored_entries(cells, n, i);
            self.cert.counted = true;
        }
        let row = cells.get(i * n..rows_end).unwrap_or(&[]);
        let reserve = self.cert.reserve + super::rows::stored_len(n, super::rows::nonzeros(row));
        if rows_end + reserve > T {
            return false;
        }
        self.cert.reserve = reserve;
        true
    }

    /// The values of the n variables after a solve (at the optimum when the
    /// status is [`Status::Optimal`]; the last point otherwise).
    pub fn solution(&self) -> &[R] {
        self.prog.x.get(..self.prog.n).unwrap_or(&[])
    }

    /// The value of variable `var` after a solve (0 outside the problem).
    pub fn value(&self, var: usize) -> R {
        if var < self.prog.n {
            at(&self.prog.x, var)
        } else {
            R::ZERO
        }
    }

    /// The row activities `a_i^T x` after a solve, one per row (after an
    /// optimal or infeasible outcome, recomputed from the original rows).
    pub fn activities(&self) -> &[R] {
        self.prog
            .x
            .get(self.prog.n..self.prog.n + self.prog.m)
            .unwrap_or(&[])
    }

    /// The result of the last solve.
    pub fn result(&self) -> SimplexResult {
        self.result
    }

    pub(super) fn finish(&mut self, status: Status, pivots: usize) -> SimplexResult {
        // Back to the units of the problem as given (powers of 2: exact).
        let lines = self.prog.n + self.prog.m;
        if !self.scale.unit {
            for (x, &f) in self.prog.x.iter_mut().zip(&self.scale.unscale).take(lines) {
                *x *= f;
            }
        }
        let objective = match status {
            Status::Infeasible => R::NEG_INFINITY,
            Status::Unbounded => R::INFINITY,
            Status::Optimal | Status::IterationLimit | Status::Numerical => {
                let n = self.prog.n;
                dot(
                    self.prog.c.get(..n).unwrap_or(&[]),
                    self.prog.x.get(..n).unwrap_or(&[]),
                )
            }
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
