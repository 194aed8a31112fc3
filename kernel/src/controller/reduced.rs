//! A cold cycle's contact-force program in the coordinates y of
//! `lambda = lambda_p + N y` ([`super::equilibrium`]): every lambda with
//! `G lambda = -g` is one such point, so the program of [`super::program`]
//! is, in exact arithmetic, the same program (the same feasible lambdas,
//! the same optimum) written as
//!
//! ```text
//! grip:    maximise  -(e N) y                       (the constant -e lambda_p left out)
//! margin:  maximise  d
//! s.t.     (F_i D_s N) y  (- d)  >= -F_i D_s lambda_p
//!          f_min_i - lambda_p,i,n <= (N y)_i,n <= f_max_i - lambda_p,i,n
//!          -tau_max_j - (J^T lambda_p)_j <= (J^T N y)_j <= tau_max_j - (J^T lambda_p)_j
//!          (e N) y <= budget - e lambda_p                (margin only)
//! ```
//!
//! with k (+ 1) variables instead of l (+ 1) and no equality rows (Example
//! 1: 1 instead of 7, 6 rows fewer). The normal-force bounds, variable
//! bounds in the printed program, are rows here. The point lambda is
//! checked against the printed program ([`Program::violation_at`]) like
//! every cycle's, and the objective reported is the printed one's (d, or
//! minus the sum of lambda's normal components).
//!
//! Used by cold cycles ([`crate::ContactForceSolver::resist`], and
//! [`crate::ContactForceSolver::forces`] with the warm start off) when the
//! factor is usable and the program needs no more of the simplex's buffer
//! than the printed one (a rule on the grasp's and the request's shape,
//! [`Program::reduces`]). An outcome other than a verified optimum is not
//! reported: the cycle is solved again as printed, so an infeasible or
//! inaccurate outcome, and the blocking limits it reports, are the printed
//! program's. Warm cycles keep the printed program, whose tableau the next
//! cycle re-solves in place.

use crate::cone;
use crate::error::Error;
use crate::linalg::real::Real;
use crate::lp::verify::LpOutcome;
use crate::mat::at;
use crate::simplex::{Relation, SimplexResult, SimplexSettings, SimplexWorkspace, Status};

use crate::closure::reduced::project;

use super::equilibrium::Equilibrium;
use super::program::{Marks, Program};

impl<const C: usize, const N: usize, const F: usize, R: Real> Program<'_, C, N, F, R> {
    /// Variables and rows of the program on a k-dimensional null space.
    fn reduced_shape(&self, k: usize) -> (usize, usize) {
        let margin = usize::from(self.d().is_some());
        let bounded = (0..self.sys.n_c())
            .filter(|&i| {
                let (lo, hi) = self.req.normal_bounds::<R>(i);
                lo.is_finite() || hi.is_finite()
            })
            .count();
        (
            k + margin,
            self.faces.rows() + margin + bounded + self.torque_rows(),
        )
    }

    /// Whether the program on a k-dimensional null space needs no more
    /// lines and simplex entries than the least the printed one can need
    /// (its n_nu + torque rows dense, every other row at least its header):
    /// only shapes enter, so every workspace that fits the printed program
    /// fits this one.
    pub(crate) fn reduces(&self, k: usize) -> bool {
        let (vars, rows) = self.shape();
        let dense = self.sys.n_nu() + self.torque_rows();
        let (r_vars, r_rows) = self.reduced_shape(k);
        r_vars + r_rows <= vars + rows
            && crate::closure::reduced::fits((r_vars, r_rows), (vars, dense, rows - dense))
    }

    /// Solves the program on the factor `eq` (usable, see the module
    /// documentation) cold in `lp`, lambda into `lambda` (l entries) and
    /// the limits at their bounds into `marks`. `None` when it does not
    /// apply or gives no verified optimum (then solve the printed program).
    pub(crate) fn solve_reduced<const T: usize, const L: usize, const LAMBDA: usize>(
        &self,
        eq: &Equilibrium<LAMBDA, R>,
        lp: &mut SimplexWorkspace<T, L, R>,
        lp_settings: &SimplexSettings,
        lambda: &mut [R],
        marks: &mut Marks<'_>,
    ) -> Result<Option<LpOutcome>, Error> {
        let k = eq.k();
        if k == 0 || lambda.len() != self.sys.l() || !self.reduces(k) {
            return Ok(None);
        }
        eq.particular(self.sys, self.rhs, lambda);
        self.write_reduced(eq, lambda, lp)?;
        let r = lp.solve(lp_settings)?;
        if r.status != Status::Optimal {
            return Ok(None);
        }
        let y = lp.solution();
        for (t, x) in lambda.iter_mut().enumerate() {
            *x += y
                .iter()
                .take(k)
                .enumerate()
                .fold(R::ZERO, |s, (c, &v)| s + eq.basis(c, t) * v);
        }
        let d = self.d().map_or(R::ZERO, |_| lp.value(k));
        let objective = match self.d() {
            Some(_) => d,
            None => -self
                .sys
                .blocks()
                .iter()
                .fold(R::ZERO, |s, b| s + at(lambda, b.offset)),
        };
        let r = SimplexResult {
            objective: objective.to_f64(),
            ..r
        };
        let tol = crate::lp::verify::tolerance(lp_settings);
        let v = self.violation_at(lambda, d, tol, marks);
        let out = LpOutcome::verified(r, v.to_f64(), lp_settings);
        Ok(out.d.is_some().then_some(out))
    }

    /// Writes the program on `eq` with lambda_p = `lambda_p` into `lp`
    /// (begun afresh): y free (k), then d (margin).
    fn write_reduced<const T: usize, const L: usize, const LAMBDA: usize>(
        &self,
        eq: &Equilibrium<LAMBDA, R>,
        lambda_p: &[R],
        lp: &mut SimplexWorkspace<T, L, R>,
    ) -> Result<(), Error> {
        let (sys, req) = (self.sys, self.req);
        let k = eq.k();
        let (vars, rows) = self.reduced_shape(k);
        crate::lp::check_lp_capacity::<T, L>(vars, rows)?;
        lp.begin(vars)?;
        for c in 0..vars {
            lp.set_bounds(c, R::NEG_INFINITY, R::INFINITY)?;
        }
        // The sum of the normal components (e lambda) of a vector.
        let e = |v: &dyn Fn(usize) -> R| sys.blocks().iter().fold(R::ZERO, |s, b| s + v(b.offset));
        let d = self.d().map(|_| k);
        match d {
            Some(d) => lp.set_objective_coef(d, R::ONE)?,
            None => {
                for c in 0..k {
                    lp.set_objective_coef(c, -e(&|t| eq.basis(c, t)))?;
                }
            }
        }
        let on = On { eq, lambda_p, d };
        let s = req.safety::<R>();
        for (offset, face) in cone::table_rows(sys, self.cone, self.faces) {
            let mut scaled = [R::ZERO; cone::TABLE_COLS];
            for (t, (x, &f)) in scaled.iter_mut().zip(face).enumerate() {
                *x = if t == 0 { f } else { f * s };
            }
            let a = scaled.get(..face.len()).unwrap_or(&[]);
            let face = |v: &dyn Fn(usize) -> R| project(a, |t| v(offset + t));
            on.add_row(lp, &face, (R::ZERO, R::INFINITY), true)?;
        }
        if let Some(budget) = req.budget::<R>() {
            on.add_row(lp, &e, (R::NEG_INFINITY, budget), false)?;
        }
        for (i, b) in sys.blocks().iter().enumerate() {
            let bounds = req.normal_bounds::<R>(i);
            if bounds.0.is_finite() || bounds.1.is_finite() {
                on.add_row(lp, &|v| v(b.offset), bounds, false)?;
            }
        }
        // (A joint past the request's list has no limit.)
        for q in 0..sys.n_q().min(req.tau_max.len()) {
            if let Some(t) = req.torque_limit::<R>(q) {
                let jt = |v: &dyn Fn(usize) -> R| {
                    (0..sys.l()).fold(R::ZERO, |s, r| s + sys.j.get(r, q) * v(r))
                };
                on.add_row(lp, &jt, (-t, t), false)?;
            }
        }
        Ok(())
    }
}

/// A row of the printed program as the linear function it is: `w(v)` =
/// w^T v for the vector whose entries `v` gives.
type RowOf<'a, R> = &'a dyn Fn(&dyn Fn(usize) -> R) -> R;

/// The program's rows on the factor `eq` at lambda_p, d's index.
struct On<'a, const LAMBDA: usize, R: Real> {
    eq: &'a Equilibrium<LAMBDA, R>,
    lambda_p: &'a [R],
    d: Option<usize>,
}

impl<const LAMBDA: usize, R: Real> On<'_, LAMBDA, R> {
    /// Adds the printed row `lo <= w^T lambda (- d) <= hi` (one side
    /// infinite or both finite; `- d` when `minus_d` and d is a variable)
    /// as `lo - w^T lambda_p <= (w^T N) y (- d) <= hi - w^T lambda_p`.
    fn add_row<const T: usize, const L: usize>(
        &self,
        lp: &mut SimplexWorkspace<T, L, R>,
        w: RowOf<'_, R>,
        (lo, hi): (R, R),
        minus_d: bool,
    ) -> Result<(), Error> {
        let (eq, k) = (self.eq, self.eq.k());
        let p = w(&|t| at(self.lambda_p, t));
        let d = self.d.filter(|_| minus_d);
        let fill = |row: &mut [R]| {
            for (c, x) in row.iter_mut().take(k).enumerate() {
                *x = w(&|t| eq.basis(c, t));
            }
            if let Some(x) = d.and_then(|d| row.get_mut(d)) {
                *x = -R::ONE;
            }
        };
        if !hi.is_finite() {
            lp.add_row_with(Relation::Ge, lo - p, fill)?;
            return Ok(());
        }
        let r = lp.add_row_with(Relation::Le, hi - p, fill)?;
        if lo.is_finite() {
            lp.set_row_range(r, lo - p, hi - p)?;
        }
        Ok(())
    }
}
