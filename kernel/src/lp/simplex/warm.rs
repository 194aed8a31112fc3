//! Warm start: the next solve of a program of the same shape (the same
//! numbers of variables and rows, new coefficients, bounds or right-hand
//! sides) starts from the basis the last optimal solve ended in, instead of
//! the all-logical basis.
//!
//! A controller solving the same program every cycle with a slowly changing
//! wrench (or limits, or geometry) usually finds the last optimal basis
//! still optimal, or a pivot or two away: [`SimplexWorkspace::solve_from`]
//! rebuilds the tableau of that basis from the new rows (the re-inversion
//! the certification uses, one pivot per basic structural), puts every
//! non-basic variable on the bound it was on, and runs Phase I/II from
//! there. The outcome is certified exactly as a cold solve's (see
//! "Certification" in the module docs): the start changes the work, never
//! the answer's checks. A basis that no longer fits (another shape, a
//! recorded basis that is not a basis) is not used: the solve starts cold.
//! A basis that has become singular for the new rows is repaired by the
//! re-inversion (a structural with no pivot left stays non-basic), and
//! infeasible basic values send the loop through Phase I.

use super::{SimplexResult, SimplexSettings, SimplexWorkspace, put_bool};
use crate::error::{Error, Field, Place};
use crate::linalg::real::Real;
use crate::mat::{at, idx, put};

/// A basis recorded by [`SimplexWorkspace::record_basis`]: which line is
/// basic in each row, and for every non-basic line whether it sat on its
/// upper bound. `const fn new`, so it can live in a `static`.
#[derive(Debug, Clone)]
pub struct Basis<const L: usize> {
    n: usize,
    m: usize,
    row_var: [usize; L],
    upper: [bool; L],
    valid: bool,
}

impl<const L: usize> Default for Basis<L> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const L: usize> Basis<L> {
    /// No basis recorded.
    pub const fn new() -> Self {
        Self {
            n: 0,
            m: 0,
            row_var: [0; L],
            upper: [false; L],
            valid: false,
        }
    }

    /// Whether a basis is recorded.
    pub fn is_valid(&self) -> bool {
        self.valid
    }

    /// Forgets the recorded basis (the next [`SimplexWorkspace::solve_from`]
    /// starts cold).
    pub fn clear(&mut self) {
        self.valid = false;
    }

    /// Whether it was recorded on a program of `n` variables and `m` rows.
    pub fn fits(&self, n: usize, m: usize) -> bool {
        self.valid && self.n == n && self.m == m
    }
}

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// Records the basis of the last solve into `basis` when it ended
    /// [`Status::Optimal`](super::Status::Optimal); otherwise clears it.
    pub fn record_basis(&self, basis: &mut Basis<L>) {
        basis.valid = false;
        if !(self.solved && self.result.status == super::Status::Optimal) {
            return;
        }
        let (n, m) = (self.prog.n, self.prog.m);
        for (dst, &v) in basis.row_var.iter_mut().zip(&self.tab.row_var).take(m) {
            *dst = v;
        }
        for v in 0..n + m {
            // x is back in the program's units, the bounds still scaled.
            let f = at(&self.scale.unscale, v);
            let (x, lo, hi) = (
                at(&self.prog.x, v),
                at(&self.prog.lo, v) * f,
                at(&self.prog.hi, v) * f,
            );
            put_bool(&mut basis.upper, v, on_upper(x, lo, hi));
        }
        basis.n = n;
        basis.m = m;
        basis.valid = true;
    }

    /// Solves the problem as [`solve`](Self::solve) does, starting from
    /// `basis` when it fits the problem (recorded on one with as many
    /// variables and rows). Returns the result and whether the basis was
    /// used (false: a cold start).
    pub fn solve_from(
        &mut self,
        basis: &Basis<L>,
        s: &SimplexSettings,
    ) -> Result<(SimplexResult, bool), Error> {
        s.validate()?;
        if self.solved || !basis.fits(self.prog.n, self.prog.m) || !self.install(basis) {
            return self.solve(s).map(|r| (r, false));
        }
        if let Some(r) = self.prepare() {
            return Ok((r, true));
        }
        self.place_nonbasics(basis);
        self.reinvert(s);
        Ok((self.phases(0, s), true))
    }

    /// Sets each row's basic line from `basis`; false when the recorded
    /// rows do not name distinct lines of this problem.
    fn install(&mut self, basis: &Basis<L>) -> bool {
        let (n, m) = (self.prog.n, self.prog.m);
        for b in self.cert.mark.iter_mut().take(n + m) {
            *b = false;
        }
        for i in 0..m {
            let v = idx(&basis.row_var, i);
            if v >= n + m || self.cert.mark.get(v).copied().unwrap_or(true) {
                return false;
            }
            put_bool(&mut self.cert.mark, v, true);
        }
        for i in 0..m {
            if let Some(rv) = self.tab.row_var.get_mut(i) {
                *rv = idx(&basis.row_var, i);
            }
        }
        true
    }

    /// Every line on a finite bound (the recorded one when non-basic; the
    /// lower, else the upper, else 0 for a basic one, whose value the
    /// re-inversion recomputes), after the scaling.
    fn place_nonbasics(&mut self, basis: &Basis<L>) {
        let (n, m) = (self.prog.n, self.prog.m);
        for v in 0..n + m {
            let (lo, hi) = (at(&self.prog.lo, v), at(&self.prog.hi, v));
            let basic = self.cert.mark.get(v).copied().unwrap_or(true);
            let up = !basic && basis.upper.get(v).copied().unwrap_or(false);
            put(&mut self.prog.x, v, bound_for(up, lo, hi, R::ZERO));
        }
    }

    /// Gives row `row` the range `lo <= a^T x <= hi` (a ranged row, one
    /// logical for both sides); `lo` may be `-inf`, `hi` `+inf`. NaN is
    /// [`Error::NonFinite`]; `lo > hi` makes the problem infeasible.
    pub fn set_row_range(&mut self, row: usize, lo: R, hi: R) -> Result<(), Error> {
        let n = self.prog.n;
        if row >= self.prog.m {
            return Err(Error::Dimension {
                name: 'b',
                expected: self.prog.m,
                found: row,
            });
        }
        if self.solved {
            return Err(super::problem::EDIT_AFTER_SOLVE);
        }
        if lo.is_nan() || hi.is_nan() {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'b',
                    row,
                    col: 0,
                },
                field: Field::Entry,
            });
        }
        put(&mut self.prog.lo, n + row, lo);
        put(&mut self.prog.hi, n + row, hi);
        Ok(())
    }
}

/// Whether a line at `x` sits on its upper bound: the upper is finite and,
/// when the lower is too, nearer.
pub(super) fn on_upper<R: Real>(x: R, lo: R, hi: R) -> bool {
    hi.is_finite() && (!lo.is_finite() || (x - hi).abs() < (x - lo).abs())
}

/// The value of a non-basic line with bounds `lo..=hi`: the upper bound when
/// `up` and finite, else the lower, else the upper; `free` when neither is
/// finite.
pub(super) fn bound_for<R: Real>(up: bool, lo: R, hi: R, free: R) -> R {
    if up && hi.is_finite() {
        hi
    } else if lo.is_finite() {
        lo
    } else if hi.is_finite() {
        hi
    } else {
        free
    }
}
