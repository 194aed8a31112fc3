//! LP2 and LP3 in the coordinates of an orthonormal basis of their
//! equalities' null space, for the full analysis, which has that basis.
//!
//! LP2's equalities `G lambda = 0` say that lambda lies in N(G); LP3's
//! `G lambda = 0, J^T lambda = 0` that it lies in N(G) ∩ N(J^T). With N an
//! orthonormal basis of that subspace (l x k, [`crate::subspace`]'s
//! `null_g` or `null_g_jt`) every such lambda is `N y` for one y, so the
//! programs of [`super::force`] are, in exact arithmetic, the same programs
//! (the same feasible lambdas, the same d*) written as
//!
//! ```text
//! LP2: maximise d  s.t.  (F N) y - 1 d >= 0,  d >= 0,  (e N) y <= n_c
//! LP3: maximise d  s.t.  (E^T N) y - 1 d >= 0,  d >= 0,  (e N) y <= n_c
//! ```
//!
//! with k + 1 variables instead of l + 1 and without the n_nu (and n_q)
//! equality rows that the printed form eliminates by pivots (Example 1:
//! rank(G) = n_nu = 6, l = 7, so LP2 has 2 variables instead of 8). The
//! point `lambda = N y` is checked against the program as printed
//! ([`super::force_check`]), as every LP answer is: a basis that did not
//! span the null space would show as an inaccurate outcome, not as a
//! wrong verdict. LP2 is solved only when rank(G) = n_nu (else the grasp
//! is not force-closed before any LP), so then dim N(G) = l - n_nu
//! exactly.
//!
//! A program is reduced when its tableau and stored rows need no more of
//! the simplex's buffer than the printed one's ([`reduces`]): a rule on the
//! grasp's shape alone, so every capacity preset that fits the grasp
//! chooses alike. Otherwise (k large against the face rows' few non-zeros,
//! as at the shipped capacity: k = 58, 256 faces) it is solved as printed.

use crate::cone::{self, ConeSettings};
use crate::error::Error;
use crate::linalg::real::Real;
use crate::lp::verify::LpOutcome;
use crate::mat::{Mat, put};
use crate::simplex::{
    Relation, SimplexResult, SimplexSettings, SimplexWorkspace, dense_entries, program_entries,
};
use crate::system::ContactBlock;
use crate::system::System;

use super::force::{ForceWorkspace, Lp2Program, begin_free};
use super::force_check::{lp2_point, lp3_point};

/// What the reduced programs take from the full analysis: orthonormal
/// bases (as columns, l x k) of N(G) for LP2 and of N(G) ∩ N(J^T) for
/// LP3, and room for lambda (at least l entries).
pub(crate) struct NullBases<'a, const B: usize, R: Real> {
    pub(crate) null_g: &'a Mat<B, R>,
    pub(crate) null_g_jt: &'a Mat<B, R>,
    pub(crate) lambda: &'a mut [R],
}

impl<const B: usize, R: Real> NullBases<'_, B, R> {
    /// Whether `basis` is l x k and lambda has room for l entries.
    pub(crate) fn fits(&self, l: usize, k: usize, basis: &Mat<B, R>) -> bool {
        basis.rows() == l && basis.cols() == k && self.lambda.len() >= l
    }
}

/// Whether a program on a k-dimensional null space, with `rows`
/// inequality rows and the budget (k + 1 entries each, bounded by
/// [`dense_entries`]), needs no more simplex entries than the least the
/// printed program can need: its tableau (l + 1 variables, `dense`
/// equality rows, the same inequality rows and the budget) and its stored
/// rows, the dense ones in full and each other one at least its header.
/// LP2: `dense` = n_nu (G), `rows` the face rows; LP3: `dense` = n_nu +
/// n_q (G, J^T), `rows` = n_c. Only the grasp's shape enters, so every
/// workspace that fits the printed program fits the reduced one.
pub(crate) fn reduces(k: usize, rows: usize, l: usize, dense: usize) -> bool {
    fits((k + 1, rows + 1), (l + 1, dense, rows + 1))
}

/// Whether a program of `reduced` = (variables, rows), all rows dense,
/// needs no more simplex entries than the least a program of `printed` =
/// (variables, dense rows, other rows) can need: its tableau, its dense
/// rows stored in full and each other row at least its header.
pub(crate) fn fits(reduced: (usize, usize), printed: (usize, usize, usize)) -> bool {
    let (vars, dense, other) = printed;
    let least = program_entries(vars, &[(dense, vars), (other, 0)]);
    dense_entries(reduced.1, reduced.0) <= least
}

/// `sum_t a_t n(t)`: a row's entries `a` against a vector's entries from
/// the row's offset (`n(t)`: the entry at offset + t), summed in order.
#[inline]
pub(crate) fn project<R: Real>(a: &[R], n: impl Fn(usize) -> R) -> R {
    a.iter()
        .enumerate()
        .fold(R::ZERO, |s, (t, &f)| s + f * n(t))
}

/// LP2 on the basis `bases.null_g` (see the module documentation), with
/// validated settings; the outcome as [`super::force::lp2`] gives it, its
/// point checked against the printed program.
pub(crate) fn lp2<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const B: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    cone_settings: &ConeSettings,
    lp_settings: &SimplexSettings,
    ws: &mut ForceWorkspace<T, L, F, R>,
    bases: &mut NullBases<'_, B, R>,
) -> Result<LpOutcome, Error> {
    ws.load_faces(sys, cone_settings)?;
    let (lp, table) = ws.split();
    let mut rows = cone::table_rows(sys, cone_settings, table);
    let on = On {
        basis: bases.null_g,
        contacts: sys.blocks(),
        budget: R::from_f64(sys.n_c() as f64),
    };
    let (r, d) = on.solve(&mut rows, table.rows(), lp, lp_settings)?;
    let lambda = on.lambda(lp, bases.lambda, sys.l());
    let program = Lp2Program {
        rhs: &[],
        budget: on.budget,
        d_lower: R::ZERO,
    };
    let faces = cone::table_rows(sys, cone_settings, table);
    let violation = lp2_point(sys, &program, faces, lambda, d);
    Ok(LpOutcome::verified(r, violation, lp_settings))
}

/// LP3 on the basis `bases.null_g_jt`, with validated settings; the
/// outcome as [`super::force::lp3`] gives it, its point checked against
/// the printed program.
pub(crate) fn lp3<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const B: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    lp_settings: &SimplexSettings,
    lp: &mut SimplexWorkspace<T, L, R>,
    bases: &mut NullBases<'_, B, R>,
) -> Result<LpOutcome, Error> {
    let on = On {
        basis: bases.null_g_jt,
        contacts: sys.blocks(),
        budget: R::from_f64(sys.n_c() as f64),
    };
    // E^T lambda - 1 d >= 0: one row per contact, its normal component.
    let one = [R::ONE];
    let mut rows = sys.blocks().iter().map(|b| (b.offset, &one[..]));
    let (r, d) = on.solve(&mut rows, sys.n_c(), lp, lp_settings)?;
    let lambda = on.lambda(lp, bases.lambda, sys.l());
    let violation = lp3_point(sys, lambda, d);
    Ok(LpOutcome::verified(r, violation, lp_settings))
}

/// A program in the coordinates y of `lambda = N y`, N = `basis` (l x k).
struct On<'a, const B: usize, R: Real> {
    basis: &'a Mat<B, R>,
    contacts: &'a [ContactBlock<R>],
    /// The bound on the normal components' sum (n_c).
    budget: R,
}

impl<const B: usize, R: Real> On<'_, B, R> {
    /// Solves `maximise d s.t. (a_i^T N) y - d >= 0, d >= 0, (e N) y <=
    /// budget` for the `count` rows `(offset, a_i)` of `rows` (a_i the
    /// entries of lambda from `offset`); returns the result and d.
    fn solve<const T: usize, const L: usize>(
        &self,
        rows: &mut dyn Iterator<Item = (usize, &[R])>,
        count: usize,
        lp: &mut SimplexWorkspace<T, L, R>,
        lp_settings: &SimplexSettings,
    ) -> Result<(SimplexResult, R), Error> {
        let (basis, k) = (self.basis, self.basis.cols());
        let d = begin_free(k, count + 1, R::ZERO, lp)?;
        for (offset, a) in rows {
            lp.add_row_with(Relation::Ge, R::ZERO, |row| {
                for (j, x) in row.iter_mut().take(k).enumerate() {
                    *x = project(a, |t| basis.get(offset + t, j));
                }
                put(row, d, -R::ONE);
            })?;
        }
        lp.add_row_with(Relation::Le, self.budget, |row| {
            for (j, x) in row.iter_mut().take(k).enumerate() {
                *x = self
                    .contacts
                    .iter()
                    .fold(R::ZERO, |s, b| s + basis.get(b.offset, j));
            }
        })?;
        let r = lp.solve(lp_settings)?;
        Ok((r, lp.value(d)))
    }

    /// `lambda = N y` for the solution y of `lp` (its first k values), into
    /// the first l entries of `out`.
    fn lambda<'o, const T: usize, const L: usize>(
        &self,
        lp: &SimplexWorkspace<T, L, R>,
        out: &'o mut [R],
        l: usize,
    ) -> &'o [R] {
        let y = lp.solution();
        let lambda = out.get_mut(..l).unwrap_or(&mut []);
        for (i, x) in lambda.iter_mut().enumerate() {
            *x = y
                .iter()
                .enumerate()
                .fold(R::ZERO, |s, (j, &v)| s + self.basis.get(i, j) * v);
        }
        lambda
    }
}
