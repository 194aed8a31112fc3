//! Certification (see "Certification" in the module docs): the consistency
//! check of the tableau against the original rows, the recomputation of the
//! basic values (refinement) and the rebuild of the tableau (re-inversion).

use super::rows::Rows;
use super::{SimplexSettings, SimplexWorkspace, put_bool};
use crate::linalg::lu;
use crate::linalg::real::Real;
use crate::mat::{at, copy_into, dot, idx, put};

impl<const T: usize, const L: usize, R: Real> SimplexWorkspace<T, L, R> {
    /// Checks the tableau against the original rows: its live columns,
    /// summed (a checksum), must be a direction along which `A x - s` stays
    /// 0, to a tolerance relative to the terms. A tableau that drifted fails.
    pub(super) fn consistent(&mut self, s: &SimplexSettings) -> bool {
        let (n, m, nc) = (self.prog.n, self.prog.m, self.tab.ncols);
        let ttol = R::from_f64((s.feasibility_abs + s.feasibility_rel).max(1e-12));
        if self.cert.stored < m {
            return false;
        }
        // Tableau checksum: every live non-basic moves by 1, the basics by
        // the row sums of the tableau.
        let lines = n + m;
        if let Some(dx) = self.tab.scratch.get_mut(..lines) {
            for v in dx.iter_mut() {
                *v = R::ZERO;
            }
        }
        for k in 0..nc {
            let v = idx(&self.tab.col_var, k);
            put(&mut self.tab.scratch, v, R::ONE);
        }
        for i in 0..m {
            let u: R = self
                .tab
                .cells
                .get(i * n..i * n + nc)
                .unwrap_or(&[])
                .iter()
                .copied()
                .sum();
            let v = idx(&self.tab.row_var, i);
            put(&mut self.tab.scratch, v, u);
        }
        let dx = self.tab.scratch.get(..n).unwrap_or(&[]);
        for (i, row) in self.stored_rows().take(m).enumerate() {
            let (sum, abs) = row.dot_abs(dx);
            let ds = at(&self.tab.scratch, n + i);
            let r = (sum - ds).abs();
            // A NaN fails too.
            if r.is_nan() || r > ttol * (R::ONE + abs + ds.abs()) {
                return false;
            }
        }
        true
    }

    /// The stored rows (see [`rows`](super::rows)), from the first.
    fn stored_rows(&self) -> Rows<'_, R> {
        Rows::new(
            self.tab.cells.get(self.cert.store_at..).unwrap_or(&[]),
            self.prog.n,
            self.cert.plain(),
        )
    }

    /// Rebuilds the tableau of the current basis from the original rows
    /// (Gauss-Jordan from the all-logical basis, each basic structural
    /// pivoted in on its column's largest eligible entry), then recomputes
    /// the basic values from the non-basic ones and the reduced costs. A
    /// structural whose column has no usable pivot left stays non-basic at
    /// its current value (its logical stays basic).
    pub(super) fn reinvert(&mut self, s: &SimplexSettings) {
        let (n, m) = (self.prog.n, self.prog.m);
        let lines = n + m;
        self.cert.lu_k = 0;
        for b in self.cert.mark.iter_mut().take(lines) {
            *b = false;
        }
        for i in 0..m {
            let v = idx(&self.tab.row_var, i);
            put_bool(&mut self.cert.mark, v, true);
        }
        if n > 0
            && let Some((dst, store)) = self.tab.cells.split_at_mut_checked(self.cert.store_at)
        {
            if self.cert.plain() {
                copy_into(dst, store.get(..m * n).unwrap_or(&[]));
            } else {
                let rows = Rows::new(store, n, false);
                for (out, row) in dst.chunks_exact_mut(n).zip(rows).take(m) {
                    row.scatter(out, |j| j);
                }
            }
        }
        self.tab.ncols = n;
        for (k, cv) in self.tab.col_var.iter_mut().enumerate().take(n) {
            *cv = k;
        }
        for (i, rv) in self.tab.row_var.iter_mut().enumerate().take(m) {
            *rv = n + i;
        }
        let floor = R::from_f64(1e-3 * s.pivot_tol);
        for j in 0..n {
            if !self.cert.mark.get(j).copied().unwrap_or(false) {
                continue;
            }
            let mut best: Option<(usize, R)> = None;
            for i in 0..m {
                let v = idx(&self.tab.row_var, i);
                if v < n || self.cert.mark.get(v).copied().unwrap_or(true) {
                    continue;
                }
                let a = (self.t(i, j)).abs();
                if a > floor && best.is_none_or(|(_, b)| a > b) {
                    best = Some((i, a));
                }
            }
            if let Some((p, _)) = best {
                self.pivot(p, j);
            }
        }
        // x_B = T x_N: the relation s = A x is homogeneous and so is every
        // exchange of it.
        for i in 0..m {
            let row = self.tab.cells.get(i * n..i * n + n).unwrap_or(&[]);
            let mut sum = R::ZERO;
            for (k, &a) in row.iter().enumerate() {
                sum += a * at(&self.prog.x, idx(&self.tab.col_var, k));
            }
            let v = idx(&self.tab.row_var, i);
            put(&mut self.prog.x, v, sum);
        }
        self.delete_fixed_cols();
        self.recompute_dj();
        self.clear_rejected();
    }

    /// Recomputes the basic values from the non-basic ones and the original
    /// rows: the basic structurals solve the square system of the rows whose
    /// logical is non-basic (dense LU with partial pivoting, one step of
    /// iterative refinement), then each basic logical is its row's activity.
    /// Overwrites the tableau (its storage holds the LU): afterwards either
    /// finish or [`reinvert`](Self::reinvert). False when the system is
    /// singular to working precision (the point is left as it was).
    ///
    /// The re-solve is skipped when every row with a non-basic logical
    /// already has a residual below `REFINE_TOL_EPS * EPSILON` relative to
    /// its terms and below half its feasibility tolerance (`s`): the second
    /// bound is what makes the skip safe in `f32`, where the first is about
    /// 5.4e-5 and so above the tolerances of [`SimplexSettings::F32`] (a
    /// residual of that size is a row violated by it, which the check of the
    /// basics' bounds does not see, the row's logical being non-basic).
    pub(super) fn refine(&mut self, s: &SimplexSettings) -> bool {
        let (n, m) = (self.prog.n, self.prog.m);
        // A kept LU is of this basis: its marks are still in place.
        let k = if self.cert.lu_k > 0 {
            self.cert.lu_k
        } else {
            self.mark_basics()
        };
        // The residuals of the rows with a non-basic logical first: when
        // they are at rounding level the point is already the solution of
        // the system (to working precision) and the LU is skipped.
        let mut exact = self.cert.stored >= m;
        let xs = self.prog.x.get(..n).unwrap_or(&[]);
        for (i, row) in self.stored_rows().take(m).enumerate() {
            if !exact {
                break;
            }
            if self.cert.mark.get(n + i).copied().unwrap_or(true) {
                continue;
            }
            let (sum, abs) = row.dot_abs(xs);
            let sv = at(&self.prog.x, n + i);
            let r = (sv - sum).abs();
            let tol =
                (refine_tol::<R>() * (R::ONE + abs + sv.abs())).min(R::from_f64(0.5) * s.ftol(sv));
            if r.is_nan() || r > tol {
                exact = false;
                break;
            }
        }
        if k > 0 && !exact {
            if k * k > T || 2 * k > L {
                return false;
            }
            if !self.factor_and_solve(k) {
                return false;
            }
        }
        // Basic logicals: their rows' activities.
        let marks = self.cert.mark.get(n..).unwrap_or(&[]);
        let store = self.tab.cells.get(self.cert.store_at..).unwrap_or(&[]);
        if n > 0
            && let Some((xs, xl)) = self.prog.x.split_at_mut_checked(n)
        {
            let rows = Rows::new(store, n, self.cert.plain());
            for ((x, &basic), row) in xl.iter_mut().zip(marks).zip(rows).take(m) {
                if basic {
                    *x = match row.dense() {
                        Some(row) => dot(row, xs),
                        None => row.terms(xs).map(|(_, a, xj)| a * xj).sum(),
                    };
                }
            }
        }
        self.prog.x.iter().take(n + m).all(|x| !x.is_nan())
    }

    /// Marks the basic lines (`mark`) and gives each basic structural its
    /// column in the refinement system (`pos`, in row order; the others
    /// `usize::MAX`); returns their number k.
    pub(super) fn mark_basics(&mut self) -> usize {
        let (n, m) = (self.prog.n, self.prog.m);
        for b in self.cert.mark.iter_mut().take(n + m) {
            *b = false;
        }
        for p in self.cert.pos.iter_mut().take(n) {
            *p = usize::MAX;
        }
        let mut k = 0usize;
        for &v in self.tab.row_var.iter().take(m) {
            put_bool(&mut self.cert.mark, v, true);
            if v < n {
                if let Some(p) = self.cert.pos.get_mut(v) {
                    *p = k;
                }
                k += 1;
            }
        }
        k
    }

    /// Residual `s_i - a_i^T x` of each row with a non-basic logical, in
    /// order, into `scratch[..k]`, over the non-basic structurals only when
    /// `nonbasic_only` (the right-hand side of the refinement system), else
    /// over all of x; writes the system's matrix into `tab[..k*k]` when
    /// `matrix`.
    pub(super) fn refine_rhs(&mut self, k: usize, nonbasic_only: bool, matrix: bool) {
        let (n, m) = (self.prog.n, self.prog.m);
        let pos = self.cert.pos.get(..n).unwrap_or(&[]);
        let Some((xs, xl)) = self.prog.x.split_at_checked(n) else {
            return;
        };
        let marks = self.cert.mark.get(n..).unwrap_or(&[]);
        if n == 0 {
            return;
        }
        let mut r = 0usize;
        // (The LU's k x k entries lie inside the tableau's m x n, before
        // the store.)
        let Some((cells, store)) = self.tab.cells.split_at_mut_checked(self.cert.store_at) else {
            return;
        };
        let rows = Rows::new(store, n, self.cert.plain());
        for ((&basic, &s), row) in marks.iter().zip(xl).zip(rows).take(m) {
            if basic {
                continue;
            }
            if matrix && let Some(dst) = cells.get_mut(r * k..r * k + k) {
                row.scatter(dst, |j| pos.get(j).copied().unwrap_or(usize::MAX));
            }
            // The terms subtracted one by one, in column order (over the
            // non-basic structurals only when `nonbasic_only`: nothing to
            // subtract when every structural is basic).
            let mut sum = s;
            if !nonbasic_only || k < n {
                // A basic structural has its column c < k, the others
                // usize::MAX.
                sum = row.terms(xs).fold(sum, |sum, (j, a, xj)| {
                    if !nonbasic_only || pos.get(j).is_some_and(|&c| c >= k) {
                        sum - a * xj
                    } else {
                        sum
                    }
                });
            }
            put(&mut self.tab.scratch, r, sum);
            r += 1;
        }
    }

    /// LU with partial pivoting of the refinement system (see
    /// [`refine`](Self::refine)), its solution into the basic structurals,
    /// then one step of iterative refinement.
    pub(super) fn factor_and_solve(&mut self, k: usize) -> bool {
        if k == 0 {
            return true;
        }
        if self.cert.lu_k == k {
            // The factors of this basis's system are still in place.
            self.refine_rhs(k, true, false);
        } else {
            self.refine_rhs(k, true, true);
            // Factor in place: cells[r * k + c]; row interchanges in piv.
            if !lu::factor(&mut self.tab.cells, k, &mut self.cert.piv) {
                return false;
            }
            self.cert.lu_k = k;
        }
        // Solve, set the basics, then correct once with the residual.
        for pass in 0..2 {
            if pass == 1 {
                self.refine_rhs(k, false, false);
            }
            lu::solve(&self.tab.cells, k, &self.cert.piv, &mut self.tab.scratch);
            // Each basic structural has its column c < k (the others
            // usize::MAX).
            let n = self.prog.n;
            for (x, &c) in self.prog.x.iter_mut().zip(&self.cert.pos).take(n) {
                if c < k {
                    let dx = at(&self.tab.scratch, c);
                    *x = if pass == 0 { dx } else { *x + dx };
                }
            }
        }
        true
    }

    /// Whether every basic variable is within its bounds (to the feasibility
    /// tolerance).
    pub(super) fn basics_feasible(&self, s: &SimplexSettings) -> bool {
        (0..self.prog.m).all(|i| {
            let v = idx(&self.tab.row_var, i);
            self.infeasibility(i, s) == R::ZERO && !at(&self.prog.x, v).is_nan()
        })
    }
}

/// A row residual below `REFINE_TOL_EPS * EPSILON` (relative to the row's
/// terms) needs no re-solve of the basic values. The value is
/// `1e-13 / f64::EPSILON` (about 450), so the `f64` threshold is exactly the
/// 1e-13 it always was; in `f32` it is about 5.4e-5.
const REFINE_TOL_EPS: f64 = 1e-13 / f64::EPSILON;

/// `REFINE_TOL_EPS * EPSILON` in the scalar `R`.
#[inline]
fn refine_tol<R: Real>() -> R {
    R::from_f64(REFINE_TOL_EPS) * R::EPSILON
}

#[cfg(test)]
mod tests {
    use super::super::{Relation, SimplexSettings, SimplexWorkspace, Status};

    const S: SimplexSettings = SimplexSettings::DEFAULT;

    /// max x + y on x + 2y <= 4, 3x + y <= 6: the optimum (1.6, 1.2) has
    /// both structurals basic, so its certification factors a 2 x 2 system.
    fn two_basic(ws: &mut SimplexWorkspace<64, 16>, c: [f64; 2]) {
        ws.begin(2).unwrap();
        ws.set_objective(&c).unwrap();
        ws.add_row(&[1.0, 2.0], Relation::Le, 4.0).unwrap();
        ws.add_row(&[3.0, 1.0], Relation::Le, 6.0).unwrap();
    }

    /// Solved, then re-solved with the first row's bound 4.2: the optimum
    /// moves to (1.56, 1.32), and the re-solve's refinement (not a rounding-
    /// level residual now) factors the basis and keeps the factors.
    fn resolved(ws: &mut SimplexWorkspace<64, 16>) {
        two_basic(ws, [1.0, 1.0]);
        assert_eq!(ws.solve(&S).unwrap().status, Status::Optimal);
        assert!(close(ws.solution(), &[1.6, 1.2]), "{:?}", ws.solution());
        let r = ws
            .resolve_ranges(0, &[(f64::NEG_INFINITY, 4.2)], &S)
            .unwrap();
        assert_eq!(r.map(|r| (r.status, r.pivots)), Some((Status::Optimal, 0)));
        assert!(close(ws.solution(), &[1.56, 1.32]), "{:?}", ws.solution());
        assert_eq!(ws.cert.lu_k, 2);
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn a_reinversion_drops_the_kept_factors() {
        let mut ws = SimplexWorkspace::<64, 16>::new();
        resolved(&mut ws);
        // The rows are in the scaling band: the point is in scaled units.
        assert!(ws.scale.unscale.iter().take(4).all(|&f| f == 1.0));
        // Rebuilding the tableau overwrites the factors' storage; with x moved
        // off the solution (so the rows' residuals are not at rounding
        // level) the next refinement must factor again to find the point.
        ws.reinvert(&S);
        assert_eq!(ws.cert.lu_k, 0);
        ws.prog.x[0] += 0.25;
        assert!(ws.refine(&S));
        assert!(close(ws.solution(), &[1.56, 1.32]), "{:?}", ws.solution());
        assert_eq!(ws.cert.lu_k, 2);
    }

    #[test]
    fn a_new_program_does_not_inherit_the_kept_factors() {
        let mut ws = SimplexWorkspace::<64, 16>::new();
        resolved(&mut ws);
        // Same rows, x and y at most 1: the optimum (1, 1) is reached by two
        // bound flips from the all-logical basis, with no pivot, so nothing
        // but the solve's start drops the last program's factors (and marks
        // of its basis, x and y basic). Here the final point is exact in
        // those rows, so its certification would not read the stale
        // factors; elsewhere it would, and rebuild. The start must drop them.
        two_basic(&mut ws, [1.0, 1.0]);
        ws.set_bounds(0, 0.0, 1.0).unwrap();
        ws.set_bounds(1, 0.0, 1.0).unwrap();
        let mut started = ws.clone();
        assert!(started.prepare().is_none());
        assert_eq!(started.cert.lu_k, 0);
        let r = ws.solve(&S).unwrap();
        assert_eq!((r.status, r.pivots), (Status::Optimal, 2));
        assert!(close(ws.solution(), &[1.0, 1.0]), "{:?}", ws.solution());
        assert!((r.objective - 2.0).abs() < 1e-12);
    }

    /// max sum x_j over five variables, x_j <= j + 1 (one-entry rows) and
    /// sum x_j <= 10: with 51 entries the rows are stored encoded, with 66
    /// as a plain copy (see `rows`).
    fn five<const T: usize>() -> SimplexWorkspace<T, 16> {
        let mut ws = SimplexWorkspace::<T, 16>::new();
        ws.begin(5).unwrap();
        ws.set_objective(&[1.0; 5]).unwrap();
        for j in 0..5 {
            ws.add_sparse_row(&[(j, 1.0)], Relation::Le, j as f64 + 1.0)
                .unwrap();
        }
        ws.add_row(&[1.0; 5], Relation::Le, 10.0).unwrap();
        assert_eq!(ws.solve(&S).unwrap().status, Status::Optimal);
        ws
    }

    /// A tableau rebuilt from the stored rows passes the check against
    /// them; one entry moved by 1 (a drift far past the tolerance) fails
    /// it, with the rows stored encoded and as a plain copy.
    fn drift_is_caught<const T: usize>(mut ws: SimplexWorkspace<T, 16>, plain: bool) {
        assert_eq!(ws.cert.plain(), plain);
        ws.reinvert(&S);
        assert!(ws.consistent(&S));
        let (n, m, nc) = (ws.prog.n, ws.prog.m, ws.tab.ncols);
        assert!(nc > 0 && m > 0);
        // Every live entry of the last row: moved by 1, the row sum of its
        // basic variable moves by 1, so either that logical's own row or,
        // for a structural x_j, every row with x_j in it (its one-entry
        // row) misses the checksum by 1.
        for k in 0..nc {
            let mut drifted = ws.clone();
            drifted.tab.cells[(m - 1) * n + k] += 1.0;
            assert!(!drifted.consistent(&S), "entry ({}, {k})", m - 1);
            // Moved by 1e-10 instead, the checksum misses by 1e-10, inside
            // the tolerance (feasibility_abs + feasibility_rel = 2e-9, times
            // 1 + the terms' sizes): rounding-level drift is not a rebuild.
            let mut rounded = ws.clone();
            rounded.tab.cells[(m - 1) * n + k] += 1e-10;
            assert!(rounded.consistent(&S), "entry ({}, {k})", m - 1);
        }
    }

    #[test]
    fn a_drifted_tableau_fails_the_check_against_the_stored_rows() {
        drift_is_caught(five::<51>(), false);
        drift_is_caught(five::<66>(), true);
    }

    /// In `f32`, 450 eps (the residual that needs no re-solve in `f64`'s
    /// terms) is 5.4e-5 relative to a row's terms: above
    /// [`SimplexSettings::F32`]'s tolerances, so a point off by that much
    /// in a row with a non-basic logical would be certified while violating
    /// the row. Moved off the optimum (1.6, 1.2) by 1e-4 in x, the rows'
    /// residuals (1e-4 and 3e-4) are below 5.4e-5 times their terms (9 and
    /// 13) but above half the rows' tolerances (1.53e-5 (1 + |b|) / 2 = 3.8e-5
    /// and 5.4e-5): the refinement must re-solve and land on the optimum.
    #[test]
    fn an_f32_residual_above_half_the_tolerance_is_resolved() {
        let s = SimplexSettings::F32;
        let mut ws = SimplexWorkspace::<64, 16, f32>::new();
        ws.begin(2).unwrap();
        ws.set_objective(&[1.0, 1.0]).unwrap();
        ws.add_row(&[1.0, 2.0], Relation::Le, 4.0).unwrap();
        ws.add_row(&[3.0, 1.0], Relation::Le, 6.0).unwrap();
        assert_eq!(ws.solve(&s).unwrap().status, Status::Optimal);
        ws.prog.x[0] += 1e-4;
        assert!(ws.refine(&s));
        let x = ws.solution();
        assert!(
            (x[0] - 1.6).abs() < 1e-6 && (x[1] - 1.2).abs() < 1e-6,
            "{x:?}"
        );
    }
}
