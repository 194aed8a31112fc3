//! The contact-force program of one controller cycle, written into the
//! simplex and checked against its printed form.
//!
//! Variables lambda (l, free; each contact's (n, t, o[, m_n]) in its frame)
//! and, for the margin objective, d (free). With s >= 1 the safety factor:
//!
//! ```text
//! grip:    minimise  sum_i lambda_i,n
//! margin:  maximise  d
//! s.t.     G lambda = -g                                        (28.26)
//!          F_i(mu_i / s, upsilon_i / s) lambda_i  (- d)  >= 0   (28.45, 28.46)
//!          f_min_i <= lambda_i,n <= f_max_i
//!          -tau_max_j <= (J^T lambda)_j <= tau_max_j            (28.23)
//!          e lambda <= budget                                   (margin only)
//! ```
//!
//! The cone with mu / s and b upsilon / s is the cone of [`crate::cone`]
//! with the tangential and torsional components scaled: lambda_i lies in
//! the linearised cone of (mu / s, upsilon / s) exactly when
//! D_s lambda_i = (lambda_n, s lambda_t, s lambda_o, s m_n) lies in that of
//! (mu, upsilon) (D_s maps each generator of the first, (1, (mu / s) cos,
//! (mu / s) sin, 0) and (1, 0, 0, +-b upsilon / s), onto the matching
//! generator of the second). So the face rows are F_i D_s: the rows already
//! built for (mu, upsilon) at load, their entries after the first times s.
//! With s = 1 and no limits, the margin program is, row for row and bit for
//! bit, the one [`crate::ContactForceSolver::resist`] always solved.
//!
//! PwoF contacts have the face row `lambda_n >= 0`. The bounds on lambda_n
//! are variable bounds (no rows); each torque limit is one ranged row.
//!
//! # Cold cycles
//!
//! A cycle solved cold ([`crate::ContactForceSolver::resist`], or
//! [`crate::ContactForceSolver::forces`] with the warm start off) solves
//! this program in the coordinates y of `lambda = lambda_p + N y`, N an
//! orthonormal basis of N(G) and lambda_p the least-norm solution of
//! `G lambda = -g`, both from a Householder QR of G^T made at load: k =
//! l - n_nu variables (+ d) and no equality rows, the normal-force bounds
//! as rows. It does so when G has full row rank with `|R|_F |R^-1|_F <=
//! 1 / sqrt(rank_tol)`, k <= 6, and the program needs no more of the
//! simplex's buffer than this one (a rule on the shapes alone); the point
//! lambda is checked against the rows above like every cycle's. A verified
//! optimum is the cycle's answer, and so is an infeasible outcome whose
//! last point violates the rows above (its blocking limits are read at that
//! point, where G lambda = -g holds; see `controller/reduced.rs`); any other
//! outcome is solved again as printed. A cold and a warm cycle can then
//! name different blocking limits for the same load, each read at a point
//! of least total violation of its own Phase I (the warm cycle's, when its
//! start ends in anything but an optimum, is the printed program's solved
//! cold); they agree on the status. The
//! optimum is the same; where it is not unique the lambda reported may be
//! another optimal one. [`ContactForces::null_space`](super::ContactForces::null_space)
//! says which program a cycle solved. Warm cycles solve this program,
//! whose tableau the next cycle re-solves in place.

use crate::cone::{self, ConeSettings};
use crate::error::Error;
use crate::force::{self, LpOutcome};
use crate::linalg::mat::{at, dot_abs};
use crate::linalg::real::Real;
use crate::lp::verify::Violation;
use crate::mat::Mat;
use crate::simplex::{Relation, SimplexResult, SimplexSettings, SimplexWorkspace};
use crate::system::System;

pub(crate) use super::marks::Marks;
use super::request::{ForceRequest, Objective};

/// The family of limits a row of the program belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Family {
    /// `G lambda = -g`.
    Equilibrium,
    /// A face of contact i's cone.
    Friction(usize),
    /// `lambda_i,n >= f_min_i`.
    ForceMin(usize),
    /// `lambda_i,n <= f_max_i`.
    ForceMax(usize),
    /// `(J^T lambda)_j <= tau_max_j` (`true`) or `>= -tau_max_j`.
    Torque(usize, bool),
    /// `e lambda <= budget`.
    Budget,
}

/// One row of the printed program at a point: `sum (rel) b`, `abs` the sum
/// of the absolute values of its terms (face rows without the `- d`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RowValue<R: Real> {
    pub(crate) family: Family,
    pub(crate) sum: R,
    pub(crate) abs: R,
    pub(crate) rel: Relation,
    pub(crate) b: R,
}

impl<R: Real> RowValue<R> {
    /// Whether the row holds with equality, to `tol` relative to its terms.
    #[cfg(test)]
    pub(crate) fn at_bound(&self, tol: f64) -> bool {
        self.check(R::from_f64(tol)).at
    }

    /// Whether the row is violated by more than `tol` relative to its terms.
    #[cfg(test)]
    pub(crate) fn violated(&self, tol: f64) -> bool {
        self.check(R::from_f64(tol)).bad
    }

    /// The row's relative violation ([`Violation::relative`]) and whether
    /// it is at its bound and violated, to `tol` relative to its terms.
    #[inline]
    fn check(&self, tol: R) -> RowCheck<R> {
        let scale = R::ONE + self.abs + self.b.abs();
        let viol = Violation::relative(self.sum, self.abs, self.rel, self.b);
        RowCheck {
            viol,
            at: (self.sum - self.b).abs() <= tol * scale,
            bad: viol > tol,
        }
    }
}

/// What [`RowValue::check`] finds.
pub(crate) struct RowCheck<R> {
    pub(crate) viol: R,
    pub(crate) at: bool,
    pub(crate) bad: bool,
}

/// The data of one cycle's program: the system with its face rows, the
/// cone they were built with, the request and -g.
pub(crate) struct Program<'a, const C: usize, const N: usize, const F: usize, R: Real> {
    pub(crate) sys: &'a System<C, N, R>,
    /// The face rows built at load ([`crate::force::ForceWorkspace`]).
    pub(crate) faces: &'a Mat<F, R>,
    pub(crate) cone: &'a ConeSettings,
    pub(crate) req: &'a ForceRequest<'a>,
    pub(crate) rhs: &'a [R],
}

impl<const C: usize, const N: usize, const F: usize, R: Real> Program<'_, C, N, F, R> {
    /// Index of d among the variables, for the margin objective.
    pub(crate) fn d(&self) -> Option<usize> {
        matches!(self.req.objective, Objective::Margin { .. }).then(|| self.sys.l())
    }

    /// Variables and rows of the program.
    pub(crate) fn shape(&self) -> (usize, usize) {
        let sys = self.sys;
        let margin = usize::from(self.d().is_some());
        (
            sys.l() + margin,
            sys.n_nu() + self.faces.rows() + margin + self.torque_rows(),
        )
    }

    /// Torque-limit rows: one per joint with a limit.
    pub(crate) fn torque_rows(&self) -> usize {
        (0..self.sys.n_q())
            .filter(|&q| self.req.torque_limit::<R>(q).is_some())
            .count()
    }

    /// Writes the program into `lp` (begun afresh).
    pub(crate) fn write<const T: usize, const L: usize>(
        &self,
        lp: &mut SimplexWorkspace<T, L, R>,
    ) -> Result<(), Error> {
        let (sys, req) = (self.sys, self.req);
        sys.require_contacts()?;
        let (vars, rows) = self.shape();
        crate::lp::check_lp_capacity::<T, L>(vars, rows)?;
        lp.begin(vars)?;
        for k in 0..sys.l() {
            lp.set_bounds(k, R::NEG_INFINITY, R::INFINITY)?;
        }
        let d = self.d();
        if let Some(d) = d {
            lp.set_bounds(d, R::NEG_INFINITY, R::INFINITY)?;
            lp.set_objective_coef(d, R::ONE)?;
        }
        for (i, b) in sys.blocks().iter().enumerate() {
            let (lo, hi) = req.normal_bounds::<R>(i);
            if lo.is_finite() || hi.is_finite() {
                lp.set_bounds(b.offset, lo, hi)?;
            }
            if d.is_none() {
                lp.set_objective_coef(b.offset, -R::ONE)?;
            }
        }
        force::add_equilibrium(sys, self.rhs, lp)?;
        let s = req.safety::<R>();
        for (offset, face) in cone::table_rows(sys, self.cone, self.faces) {
            lp.add_row_with(Relation::Ge, R::ZERO, |row| {
                if let Some(dst) = row.get_mut(offset..) {
                    for (k, (x, &f)) in dst.iter_mut().zip(face).enumerate() {
                        *x = if k == 0 { f } else { f * s };
                    }
                }
                if let Some(x) = d.and_then(|d| row.get_mut(d)) {
                    *x = -R::ONE;
                }
            })?;
        }
        if let Some(budget) = req.budget() {
            force::add_budget(sys, budget, lp)?;
        }
        // (A joint past the request's list has no limit.)
        for q in 0..sys.n_q().min(req.tau_max.len()) {
            if let Some(t) = req.torque_limit(q) {
                let r = lp.add_row_with(Relation::Le, t, |row| {
                    for (k, x) in row.iter_mut().take(sys.l()).enumerate() {
                        *x = sys.j.get(k, q);
                    }
                })?;
                lp.set_row_range(r, -t, t)?;
            }
        }
        Ok(())
    }

    /// Every row of the printed program (and every finite bound on a normal
    /// component) at the point `x` (lambda, l entries; anything after them
    /// is not read), recomputed from G, the face rows, J and the limits, not
    /// from the simplex's tableau.
    pub(crate) fn rows_at(&self, x: &[R], mut f: impl FnMut(RowValue<R>)) {
        let (sys, req) = (self.sys, self.req);
        let l = sys.l();
        for a in 0..sys.n_nu() {
            let (sum, abs) = dot_abs(sys.g.row(a).iter().copied(), x.iter().copied());
            let b = self.rhs.get(a).copied().unwrap_or(R::ZERO);
            f(RowValue {
                family: Family::Equilibrium,
                sum,
                abs,
                rel: Relation::Eq,
                b,
            });
        }
        let s = req.safety::<R>();
        let blocks = cone::table_blocks(sys, self.cone, self.faces);
        for (contact, (b, rows)) in blocks.enumerate() {
            let xs = x.get(b.offset..b.offset + b.len).unwrap_or(&[]);
            for face in rows.chunks_exact(cone::TABLE_COLS) {
                let (sum, abs) = face_dot(face, s, xs);
                f(RowValue {
                    family: Family::Friction(contact),
                    sum,
                    abs,
                    rel: Relation::Ge,
                    b: R::ZERO,
                });
            }
        }
        let mut normal_sum = (R::ZERO, R::ZERO);
        for (i, b) in sys.blocks().iter().enumerate() {
            let n = at(x, b.offset);
            normal_sum = (normal_sum.0 + n, normal_sum.1 + n.abs());
            let (lo, hi) = req.normal_bounds::<R>(i);
            for (bound, family, rel) in [
                (lo, Family::ForceMin(i), Relation::Ge),
                (hi, Family::ForceMax(i), Relation::Le),
            ] {
                if bound.is_finite() {
                    f(RowValue {
                        family,
                        sum: n,
                        abs: n.abs(),
                        rel,
                        b: bound,
                    });
                }
            }
        }
        if let Some(budget) = req.budget() {
            f(RowValue {
                family: Family::Budget,
                sum: normal_sum.0,
                abs: normal_sum.1,
                rel: Relation::Le,
                b: budget,
            });
        }
        // (A joint past the request's list has no limit.)
        for q in 0..sys.n_q().min(req.tau_max.len()) {
            if let Some(t) = req.torque_limit::<R>(q) {
                let (sum, abs) = dot_abs((0..l).map(|k| sys.j.get(k, q)), x.iter().copied());
                for (upper, rel, b) in [(true, Relation::Le, t), (false, Relation::Ge, -t)] {
                    f(RowValue {
                        family: Family::Torque(q, upper),
                        sum,
                        abs,
                        rel,
                        b,
                    });
                }
            }
        }
    }

    /// The outcome of the solve in `lp`, its point checked against the
    /// printed program ([`Self::rows_at`]; face rows with their `- d`), and
    /// at the same point the limits at their bounds and the families
    /// violated, into `marks`.
    pub(crate) fn verify<const T: usize, const L: usize>(
        &self,
        lp: &SimplexWorkspace<T, L, R>,
        lp_settings: &SimplexSettings,
        marks: &mut Marks<'_>,
    ) -> LpOutcome {
        let d = self.d().map_or(R::ZERO, |d| lp.value(d));
        self.verify_at(lp.result(), (lp.solution(), d), lp_settings, marks)
    }

    /// The outcome `r` of a solve whose point is `x` (lambda first) with
    /// the margin variable at `d`, checked against the printed program as
    /// in [`Self::verify`]: the one check of the printed and the reduced
    /// (null-space) solves.
    pub(crate) fn verify_at(
        &self,
        r: SimplexResult,
        (x, d): (&[R], R),
        lp_settings: &SimplexSettings,
        marks: &mut Marks<'_>,
    ) -> LpOutcome {
        let tol = crate::lp::verify::tolerance(lp_settings);
        let v = self.violation_at(x, d, tol, marks);
        LpOutcome::verified(r, v.to_f64(), lp_settings)
    }

    /// The largest relative violation ([`Violation`]) of the printed program
    /// at the point `x` (lambda first) with the margin variable at `d` (0
    /// for the grip objective; each face row is then `F_i lambda - d >= 0`),
    /// and at that point the limits at their bounds and the families
    /// violated, into `marks` (relative tolerance `tol`).
    pub(crate) fn violation_at(&self, x: &[R], d: R, tol: f64, marks: &mut Marks<'_>) -> R {
        let mut v = Violation(R::ZERO);
        let tol_r = R::from_f64(tol);
        marks.clear();
        self.rows_at(x, |r| {
            let c = r.check(tol_r);
            if d != R::ZERO && matches!(r.family, Family::Friction(_)) {
                v.row(r.sum - d, r.abs + d.abs(), r.rel, r.b);
            } else {
                v.add(c.viol);
            }
            marks.mark(&r, &c);
        });
        v.0
    }
}

/// `(sum, sum of |terms|)` of a face row of the printed program at the
/// contact's `xs`: the row's tangential entries scaled by the safety factor
/// `s` (its normal entry as it is), over the contact's l_i entries, summed
/// in order as [`dot_abs`] does.
#[inline]
fn face_dot<R: Real>(face: &[R], s: R, xs: &[R]) -> (R, R) {
    let mut terms = face.iter().zip(xs);
    let Some((&f0, &x0)) = terms.next() else {
        return (R::ZERO, R::ZERO);
    };
    let p0 = f0 * x0;
    terms.fold(
        (R::ZERO + p0, R::ZERO + p0.abs()),
        |(sum, abs), (&f, &x)| {
            let p = f * s * x;
            (sum + p, abs + p.abs())
        },
    )
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::{Family, Marks, Program, RowValue};
    use crate::cone::{self, ConeSettings};
    use crate::controller::outcome::{Blocking, ContactLimits};
    use crate::controller::request::{ForceRequest, Objective};
    use crate::force::ForceWorkspace;
    use crate::simplex::Relation;
    use crate::system::{Matrices, System};
    use crate::{ContactModel, Settings, Space};
    use std::{boxed::Box, vec::Vec};

    fn row(sum: f64, abs: f64, rel: Relation, b: f64) -> RowValue<f64> {
        RowValue {
            family: Family::Budget,
            sum,
            abs,
            rel,
            b,
        }
    }

    #[test]
    fn a_row_is_at_its_bound_to_a_tolerance_relative_to_its_terms() {
        // The scale is 1 + abs + |b| = 1 + 1e6 + 1e3 = 1,001,001; a row off
        // its bound by 0.9995 tol times that is at it, by 1.001 times is
        // not (abs - |b| or abs * |b| in the scale would decide otherwise).
        let tol = 1e-9;
        let (abs, b) = (1e6, -1e3);
        let scale = 1.0 + abs + 1e3;
        for rel in [Relation::Le, Relation::Ge, Relation::Eq] {
            assert!(row(b + 0.9995 * tol * scale, abs, rel, b).at_bound(tol));
            assert!(row(b - 0.9995 * tol * scale, abs, rel, b).at_bound(tol));
            assert!(!row(b + 1.001 * tol * scale, abs, rel, b).at_bound(tol));
            assert!(!row(b - 1.001 * tol * scale, abs, rel, b).at_bound(tol));
        }
        // With no terms and b = 0 the scale is 1: half the tolerance is at
        // the bound, twice it is not.
        assert!(row(0.5 * tol, 0.0, Relation::Le, 0.0).at_bound(tol));
        assert!(!row(2.0 * tol, 0.0, Relation::Le, 0.0).at_bound(tol));
    }

    #[test]
    fn a_row_is_violated_by_more_than_the_tolerance_only() {
        // Ge 0 at sum -0.5 with no terms: violation 0.5 / (1 + 0 + 0) = 0.5
        // exactly, which is not more than a tolerance of 0.5.
        assert!(!row(-0.5, 0.0, Relation::Ge, 0.0).violated(0.5));
        assert!(row(-0.5, 0.0, Relation::Ge, 0.0).violated(0.25));
        // On the feasible side of a one-sided row nothing is violated; an
        // equality is violated on both sides.
        assert!(!row(0.5, 0.0, Relation::Ge, 0.0).violated(0.0));
        assert!(!row(-0.5, 0.0, Relation::Le, 0.0).violated(0.0));
        assert!(row(0.5, 0.0, Relation::Eq, 0.0).violated(0.25));
        assert!(row(-0.5, 0.0, Relation::Eq, 0.0).violated(0.25));
    }

    /// (sum, sum of |terms|) of a . x, written out.
    fn terms(a: &[f64], x: &[f64]) -> (f64, f64) {
        let sum = a.iter().zip(x).map(|(a, x)| a * x).sum();
        let abs = a.iter().zip(x).map(|(a, x)| (a * x).abs()).sum();
        (sum, abs)
    }

    /// One row as the test writes it: family, sum, sum of |terms|, relation, b.
    type Row = (Family, f64, f64, Relation, f64);

    #[test]
    fn every_row_of_the_printed_program_at_a_point() {
        // Two hard fingers (l = 6), any G and J: rows_at reads them as
        // numbers. The point x has a negative normal component, so sums and
        // sums of |terms| differ everywhere; at y, G y = -g and every limit
        // holds, so only the face rows (with d) can be violated.
        let g: [[f64; 6]; 6] = core::array::from_fn(|a| {
            core::array::from_fn(|k| ((a * 6 + k) % 7) as f64 - 3.0 + 0.25 * a as f64)
        });
        let j: [[f64; 2]; 6] = core::array::from_fn(|k| [k as f64 - 2.5, 0.5 * k as f64 + 1.0]);
        let g_rows: [&[f64]; 6] = core::array::from_fn(|a| &g[a][..]);
        let j_rows: [&[f64]; 6] = core::array::from_fn(|k| &j[k][..]);
        let contacts = [(ContactModel::HF, 0.5, 0.0), (ContactModel::HF, 0.8, 0.0)];
        let m = Matrices {
            space: Space::Spatial,
            g: &g_rows,
            j: &j_rows,
            contacts: &contacts,
        };
        let mut sys: Box<System<2, 64>> = Box::default();
        sys.from_matrices(&m, &Settings::DEFAULT).unwrap();
        let cone = ConeSettings {
            generators: 4,
            ..ConeSettings::DEFAULT
        };
        let mut fw: Box<ForceWorkspace<400, 40, 64>> = Box::default();
        fw.load_faces(&sys, &cone).unwrap();
        let (_, faces) = fw.split();
        let req = ForceRequest {
            objective: Objective::Margin { budget: 10.0 },
            safety: 2.0,
            f_min: &[0.5, 0.25],
            f_max: &[4.0, f64::INFINITY],
            tau_max: &[f64::INFINITY, 10.0],
        };
        let x = [1.0, 0.2, -0.3, -2.0, -0.1, 0.4];
        let y = [1.0, 0.2, -0.3, 2.0, -0.1, 0.4];
        let rhs: [f64; 6] = core::array::from_fn(|a| terms(&g[a], &y).0);
        let program = Program {
            sys: &sys,
            faces,
            cone: &cone,
            req: &req,
            rhs: &rhs,
        };
        // The face rows built at load for (mu, upsilon), each entry after
        // the normal one times s = 2 (the cone of mu / s: see the module).
        let face_rows: Vec<(usize, Vec<f64>)> = cone::table_rows(&*sys, &cone, faces)
            .map(|(o, f)| {
                let scaled = f
                    .iter()
                    .enumerate()
                    .map(|(k, &v)| if k == 0 { v } else { 2.0 * v })
                    .collect();
                (o, scaled)
            })
            .collect();
        assert_eq!(face_rows.len(), 2 * 4);
        let want = |p: &[f64; 6]| -> Vec<Row> {
            let mut w = Vec::new();
            for a in 0..6 {
                let (sum, abs) = terms(&g[a], p);
                w.push((Family::Equilibrium, sum, abs, Relation::Eq, rhs[a]));
            }
            for (o, f) in &face_rows {
                let (sum, abs) = terms(f, &p[*o..*o + 3]);
                w.push((Family::Friction(o / 3), sum, abs, Relation::Ge, 0.0));
            }
            let (n1, n2) = (p[0], p[3]);
            w.push((Family::ForceMin(0), n1, n1.abs(), Relation::Ge, 0.5));
            w.push((Family::ForceMax(0), n1, n1.abs(), Relation::Le, 4.0));
            w.push((Family::ForceMin(1), n2, n2.abs(), Relation::Ge, 0.25));
            // The budget row: the normal components' sum and |terms|.
            w.push((
                Family::Budget,
                n1 + n2,
                n1.abs() + n2.abs(),
                Relation::Le,
                10.0,
            ));
            let jt: Vec<f64> = (0..6).map(|k| j[k][1]).collect();
            let (sum, abs) = terms(&jt, p);
            w.push((Family::Torque(1, true), sum, abs, Relation::Le, 10.0));
            w.push((Family::Torque(1, false), sum, abs, Relation::Ge, -10.0));
            w
        };
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        let mut rows = Vec::new();
        program.rows_at(&x, |r| rows.push(r));
        let want_x = want(&x);
        // At x: sum -1, |terms| 3 in the budget row.
        assert_eq!((want_x[17].1, want_x[17].2), (-1.0, 3.0));
        assert_eq!(rows.len(), want_x.len());
        for (k, (r, w)) in rows.iter().zip(&want_x).enumerate() {
            assert_eq!((r.family, r.rel), (w.0, w.3), "row {k}");
            assert!(
                close(r.sum, w.1) && close(r.abs, w.2),
                "row {k}: {r:?} vs {w:?}"
            );
            assert_eq!(r.b, w.4, "row {k}");
        }
        // The violation at y with d = 2: each row's violation over
        // 1 + |terms| + |b|, the face rows F_i lambda - d >= 0 with d a
        // term of their own; only face rows are violated there.
        let d = 2.0;
        let (mut expected, mut others) = (0.0f64, 0.0f64);
        for (family, sum, abs, rel, b) in want(&y) {
            let friction = matches!(family, Family::Friction(_));
            let (sum, abs) = if friction {
                (sum - d, abs + d)
            } else {
                (sum, abs)
            };
            let v = match rel {
                Relation::Eq => (sum - b).abs(),
                Relation::Le => (sum - b).max(0.0),
                Relation::Ge => (b - sum).max(0.0),
            } / (1.0 + abs + b.abs());
            if friction {
                expected = expected.max(v);
            } else {
                others = others.max(v);
            }
        }
        assert!(expected > 0.1 && others < 1e-15, "{expected} {others}");
        let mut contacts = [ContactLimits::NONE; 2];
        let mut joints = [None; 2];
        let mut marks = Marks {
            contacts: &mut contacts,
            joints: &mut joints,
            blocking: Blocking::default(),
        };
        let v = program.violation_at(&y, d, 1e-9, &mut marks);
        assert!(close(v, expected), "{v} vs {expected}");
        assert!(marks.blocking.friction && !marks.blocking.force_limits);
    }
}
