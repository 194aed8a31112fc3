//! Warm start: the next solve of a program of the same shape (the same
//! numbers of variables and rows; new coefficients, bounds or right-hand
//! sides) starts from the active set the last optimal solve ended with.
//!
//! [`RevisedWorkspace::solve_from`] installs the recorded active lines
//! (each on the bound it sat on), rebuilds `M^-1` from a fresh inverse of the
//! working basis of the new rows, recomputes the point and runs Phase I/II
//! from there; the outcome is certified exactly as a cold solve's. A basis
//! that does not fit (another shape, lines that are not distinct) or whose
//! working basis is singular for the new rows is not used: the solve starts
//! cold.

use super::{RevisedWorkspace, put_u, ui};
use crate::error::Error;
use crate::linalg::real::Real;
use crate::mat::{at, put};
use crate::simplex::{SimplexResult, SimplexSettings, Status};

/// An active set recorded by [`RevisedWorkspace::record_basis`]: the line
/// at each of the n positions and, per line, whether it sat on its upper
/// bound. `const fn new`, so it can live in a `static`.
#[derive(Debug, Clone)]
pub struct Basis<const L: usize> {
    n: usize,
    m: usize,
    line_at: [u32; L],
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
            line_at: [0; L],
            upper: [false; L],
            valid: false,
        }
    }

    /// Whether a basis is recorded.
    pub fn is_valid(&self) -> bool {
        self.valid
    }

    /// Forgets the recorded basis (the next solve_from starts cold).
    pub fn clear(&mut self) {
        self.valid = false;
    }

    /// Whether it was recorded on a program of `n` variables and `m` rows.
    pub fn fits(&self, n: usize, m: usize) -> bool {
        self.valid && self.n == n && self.m == m
    }
}

impl<const T: usize, const L: usize, R: Real> RevisedWorkspace<T, L, R> {
    /// Records the active set of the last solve into `basis` when it ended
    /// [`Status::Optimal`]; otherwise clears it.
    pub fn record_basis(&self, basis: &mut Basis<L>) {
        basis.valid = false;
        if !(self.solved && self.result.status == Status::Optimal) {
            return;
        }
        let n = self.n;
        for p in 0..n {
            let v = ui(&self.line_at, p);
            put_u(&mut basis.line_at, p, v);
            // x is back in the program's units, the bounds still scaled.
            let f = at(&self.unscale, v);
            let (x, lo, hi) = (at(&self.x, v), at(&self.lo, v) * f, at(&self.hi, v) * f);
            let up = hi.is_finite() && (!lo.is_finite() || (x - hi).abs() < (x - lo).abs());
            if let Some(u) = basis.upper.get_mut(v) {
                *u = up;
            }
        }
        basis.n = n;
        basis.m = self.m;
        basis.valid = true;
    }

    /// Solves the problem as [`solve`](Self::solve) does, starting from
    /// `basis` when it fits. Returns the result and whether the basis was
    /// used (false: a cold start).
    pub fn solve_from(
        &mut self,
        basis: &Basis<L>,
        s: &SimplexSettings,
    ) -> Result<(SimplexResult, bool), Error> {
        s.validate()?;
        if self.solved || !basis.fits(self.n, self.m) || !self.install(basis) {
            return self.solve(s).map(|r| (r, false));
        }
        if let Some(r) = self.prepare() {
            return Ok((r, true));
        }
        self.place_active(basis);
        if !self.refactor() {
            // Singular for the new rows: cold, on the rows already scaled.
            self.cold_basis();
            let pivots = self.activate_equalities(s);
            return Ok((self.phases(pivots, s), false));
        }
        self.recompute_point();
        Ok((self.phases(0, s), true))
    }

    /// Sets the positions from `basis`; false when its lines are not n
    /// distinct lines of this problem.
    fn install(&mut self, basis: &Basis<L>) -> bool {
        let (n, m) = (self.n, self.m);
        for v in 0..n + m {
            put_u(&mut self.pos, v, 0);
        }
        for p in 0..n {
            let v = ui(&basis.line_at, p);
            if v >= n + m || ui(&self.pos, v) != 0 {
                return false;
            }
            put_u(&mut self.pos, v, p + 1);
            put_u(&mut self.line_at, p, v);
        }
        true
    }

    /// Puts every active line on the (scaled) bound it was recorded on,
    /// its other finite bound otherwise, 0 when free.
    fn place_active(&mut self, basis: &Basis<L>) {
        for p in 0..self.n {
            let v = ui(&self.line_at, p);
            let (lo, hi) = (at(&self.lo, v), at(&self.hi, v));
            let up = basis.upper.get(v).copied().unwrap_or(false);
            let x = if up && hi.is_finite() {
                hi
            } else if lo.is_finite() {
                lo
            } else if hi.is_finite() {
                hi
            } else {
                R::ZERO
            };
            put(&mut self.x, v, x);
        }
    }
}
