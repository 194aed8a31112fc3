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
//! 1: 1 instead of 7, 6 rows fewer). The margin is written d = d_0 + d'
//! with d_0 = min_i F_i D_s lambda_p, the margin of lambda_p itself: the
//! variable is d' (free, like d), the face rows read
//! `(F_i D_s N) y - d' >= d_0 - F_i D_s lambda_p` (every right-hand side
//! <= 0), so the start y = 0, d' = 0 meets them all and the simplex's
//! Phase I has nothing to do unless lambda_p breaks a normal-force, torque
//! or budget limit. The same program with the same optimum; only the
//! rounding of d (and so of the point's last digits) moves. The
//! normal-force bounds, variable bounds in the printed program, are rows
//! here. The point lambda is checked against the printed program
//! ([`Program::violation_at`]) like every cycle's, and the objective
//! reported is the printed one's (d, or minus the sum of lambda's normal
//! components).
//!
//! Used by cold cycles ([`crate::ContactForceSolver::resist`], and
//! [`crate::ContactForceSolver::forces`] with the warm start off) when the
//! factor is usable and the program needs no more of the simplex's buffer
//! than the printed one (a rule on the grasp's and the request's shape,
//! [`Program::reduces`]). A verified optimum is the cycle's answer, and so
//! is [`Status::Infeasible`] when its last point (lambda = lambda_p + N y
//! at Phase I's point of least total violation, where G lambda = -g holds)
//! violates the printed rows by more than the check's tolerance: the
//! blocking limits are read there ([`Program::violation_at`]). The two
//! programs have the same feasible lambdas in exact arithmetic; N and
//! lambda_p are accurate to about eps kappa (kappa <= 1 / sqrt(rank_tol),
//! the factor's condition bound): in `f64` 2.2e-16 x 3.2e4 = 7.1e-12
//! relative at the default rank_tol, far inside the simplex's feasibility
//! tolerance (1e-9 relative), so this program's certified infeasibility
//! (see the simplex's "Certification") is the printed one's; in `f32`
//! 1.2e-7 x 91 = 1.1e-5 against 1.53e-5, the order of the printed
//! program's own rounding there. Any other outcome, or an error,
//! is not reported: the cycle is solved again as printed, so an inaccurate
//! or iteration-limited outcome is the printed program's. Warm cycles keep
//! the printed program, whose tableau the next cycle re-solves in place.

use crate::cone;
use crate::error::Error;
use crate::linalg::real::Real;
use crate::lp::verify::{LpOutcome, accepts};
use crate::mat::at;
use crate::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};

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
    /// the limits at their bounds into `marks`, with the pivots it took.
    /// `None` when it does not apply or gives no verified optimum (then
    /// solve the printed program, and count these pivots with its own).
    pub(crate) fn solve_reduced<const T: usize, const L: usize, const LAMBDA: usize>(
        &self,
        eq: &Equilibrium<LAMBDA, R>,
        lp: &mut SimplexWorkspace<T, L, R>,
        lp_settings: &SimplexSettings,
        lambda: &mut [R],
        marks: &mut Marks<'_>,
    ) -> Result<(Option<LpOutcome>, usize), Error> {
        let k = eq.k();
        if k == 0 || lambda.len() != self.sys.l() || !self.reduces(k) {
            return Ok((None, 0));
        }
        eq.particular(self.sys, self.rhs, lambda);
        let shift = self.write_reduced(eq, lambda, lp)?;
        let mut r = lp.solve(lp_settings)?;
        let infeasible = r.status == Status::Infeasible;
        if r.status != Status::Optimal && !infeasible {
            return Ok((None, r.pivots));
        }
        let y = lp.solution();
        for (t, x) in lambda.iter_mut().enumerate() {
            *x += y
                .iter()
                .take(k)
                .enumerate()
                .fold(R::ZERO, |s, (c, &v)| s + eq.basis(c, t) * v);
        }
        let d = self.d().map_or(R::ZERO, |_| lp.value(k) + shift);
        // The printed objective at an optimum (an infeasible one's stays
        // -inf).
        if !infeasible {
            let objective = match self.d() {
                Some(_) => d,
                None => -self
                    .sys
                    .blocks()
                    .iter()
                    .fold(R::ZERO, |s, b| s + at(lambda, b.offset)),
            };
            r.objective = objective.to_f64();
        }
        let out = self.verify_at(r, (lambda, d), lp_settings, marks);
        // A verified optimum, or an infeasibility whose last point violates
        // the printed rows too.
        let kept = out.d.is_some() || (infeasible && !accepts(out.violation, lp_settings));
        Ok((kept.then_some(out), r.pivots))
    }

    /// Writes the program on `eq` with lambda_p = `lambda_p` into `lp`
    /// (begun afresh): y free (k), then d (margin) shifted by the margin
    /// d_0 = min_i F_i D_s lambda_p of lambda_p itself, which it returns
    /// (0 for the grip). The variable is d - d_0, so y = 0, d - d_0 = 0
    /// meets every face row, and the simplex's Phase I has nothing to do
    /// unless lambda_p breaks a normal-force, torque or budget limit.
    fn write_reduced<const T: usize, const L: usize, const LAMBDA: usize>(
        &self,
        eq: &Equilibrium<LAMBDA, R>,
        lambda_p: &[R],
        lp: &mut SimplexWorkspace<T, L, R>,
    ) -> Result<R, Error> {
        let (sys, req) = (self.sys, self.req);
        let k = eq.k();
        let (vars, rows) = self.reduced_shape(k);
        crate::lp::check_lp_capacity::<T, L>(vars, rows)?;
        lp.begin(vars)?;
        for c in 0..vars {
            lp.set_bounds(c, R::NEG_INFINITY, R::INFINITY)?;
        }
        // e N: the normal components of each basis vector, summed.
        let normal_sum = |c: usize| {
            sys.blocks()
                .iter()
                .fold(R::ZERO, |s, b| s + eq.basis(c, b.offset))
        };
        let d = self.d().map(|_| k);
        match d {
            Some(d) => lp.set_objective_coef(d, R::ONE)?,
            None => {
                for c in 0..k {
                    lp.set_objective_coef(c, -normal_sum(c))?;
                }
            }
        }
        let s = req.safety::<R>();
        let mut shift = R::INFINITY;
        for (offset, face) in cone::table_rows(sys, self.cone, self.faces) {
            let mut scaled = [R::ZERO; cone::TABLE_COLS];
            for (t, (x, &f)) in scaled.iter_mut().zip(face).enumerate() {
                *x = if t == 0 { f } else { f * s };
            }
            let a = scaled.get(..face.len()).unwrap_or(&[]);
            let rhs = -project(a, |t| at(lambda_p, offset + t));
            shift = shift.min(-rhs);
            lp.add_row_with(Relation::Ge, rhs, |row| {
                for (c, x) in row.iter_mut().take(k).enumerate() {
                    *x = project(a, |t| eq.basis(c, offset + t));
                }
                if let Some(x) = d.and_then(|d| row.get_mut(d)) {
                    *x = -R::ONE;
                }
            })?;
        }
        // d_0 + (d - d_0) for d in the face rows, the only rows so far.
        let shift = if d.is_some() && shift.is_finite() {
            lp.shift_lower_from(0, shift);
            shift
        } else {
            R::ZERO
        };
        if let Some(budget) = req.budget::<R>() {
            let used = sys
                .blocks()
                .iter()
                .fold(R::ZERO, |s, b| s + at(lambda_p, b.offset));
            lp.add_row_with(Relation::Le, budget - used, |row| {
                for (c, x) in row.iter_mut().take(k).enumerate() {
                    *x = normal_sum(c);
                }
            })?;
        }
        for (i, b) in sys.blocks().iter().enumerate() {
            let (lo, hi) = req.normal_bounds::<R>(i);
            if lo.is_finite() || hi.is_finite() {
                let n = at(lambda_p, b.offset);
                ranged(lp, (lo - n, hi - n), |row| {
                    for (c, x) in row.iter_mut().take(k).enumerate() {
                        *x = eq.basis(c, b.offset);
                    }
                })?;
            }
        }
        // (A joint past the request's list has no limit.)
        let l = sys.l();
        let jt = |q: usize, v: &dyn Fn(usize) -> R| {
            (0..l).fold(R::ZERO, |s, r| s + sys.j.get(r, q) * v(r))
        };
        for q in 0..sys.n_q().min(req.tau_max.len()) {
            if let Some(t) = req.torque_limit::<R>(q) {
                let p = jt(q, &|r| at(lambda_p, r));
                ranged(lp, (-t - p, t - p), |row| {
                    for (c, x) in row.iter_mut().take(k).enumerate() {
                        *x = jt(q, &|r| eq.basis(c, r));
                    }
                })?;
            }
        }
        Ok(shift)
    }
}

/// Adds the row `lo <= a^T y <= hi` (`fill` writes a), one side infinite
/// or both finite.
fn ranged<const T: usize, const L: usize, R: Real>(
    lp: &mut SimplexWorkspace<T, L, R>,
    (lo, hi): (R, R),
    fill: impl FnOnce(&mut [R]),
) -> Result<(), Error> {
    if !hi.is_finite() {
        lp.add_row_with(Relation::Ge, lo, fill)?;
        return Ok(());
    }
    let r = lp.add_row_with(Relation::Le, hi, fill)?;
    if lo.is_finite() {
        lp.set_row_range(r, lo, hi)?;
    }
    Ok(())
}
