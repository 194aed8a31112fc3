//! The explicit inverse `M^-1` of the active-constraint matrix: its rebuild
//! from a fresh inverse of the working basis `A[R, S]`, the rank-1 update of a
//! pivot (one row of `M` replaced), and the point recomputed from it.

use super::{RevisedWorkspace, cu, ui};
use crate::linalg::lu::singular;
use crate::linalg::real::Real;
use crate::mat::{at, put};

/// A pivot whose recomputed value differs from the ratio test's rate by
/// more than `PIVOT_AGREEMENT_SQRT_EPS * sqrt(EPSILON)` (relative) means
/// `M^-1` drifted: rebuild instead. The value is `1e-7 / sqrt(f64::EPSILON)`
/// (about 6.7), so in `f64` the agreement is exactly the 1e-7 it always was
/// (`sqrt(f64::EPSILON)` is 2^-26: dividing and multiplying by it is exact);
/// in `f32` it is about 2.3e-3.
const PIVOT_AGREEMENT_SQRT_EPS: f64 = 1e-7 / 1.490_116_119_384_765_6e-8;

/// `PIVOT_AGREEMENT_SQRT_EPS * sqrt(EPSILON)` in the scalar `R`.
#[inline]
fn pivot_agreement<R: Real>() -> R {
    R::from_f64(PIVOT_AGREEMENT_SQRT_EPS) * R::EPSILON.sqrt()
}

impl<const T: usize, const L: usize, R: Real> RevisedWorkspace<T, L, R> {
    /// Row j of `M^-1`.
    #[inline]
    pub(super) fn inv_row(&self, j: usize) -> &[R] {
        let n = self.n;
        self.pool.get(j * n..j * n + n).unwrap_or(&[])
    }

    /// Rebuilds `M^-1` from the stored rows: the inverse of the working
    /// basis `B = A[R, S]` (rows whose logical is active, basic
    /// structurals) by Gauss-Jordan elimination with partial pivoting, then,
    /// with `M` ordered (S, N),
    /// `M^-1 = [[B^-1, -B^-1 A[R, N]], [0, I]]`. False when `B` is singular
    /// to working precision or the basis bookkeeping is inconsistent.
    pub(super) fn refactor(&mut self) -> bool {
        let n = self.n;
        self.updates = 0;
        let mut k = 0usize;
        for j in 0..n {
            let basic = ui(&self.pos, j) == 0;
            if let Some(s) = self.map.get_mut(j) {
                *s = if basic { k } else { usize::MAX };
            }
            k += usize::from(basic);
        }
        let active_rows = (0..n).filter(|&p| ui(&self.line_at, p) >= n).count();
        let nn = n * n;
        if active_rows != k || nn + k * k > T {
            return false;
        }
        for v in self.pool.iter_mut().skip(nn).take(k * k) {
            *v = R::ZERO;
        }
        let mut rho = 0usize;
        for p in 0..n {
            let line = ui(&self.line_at, p);
            if line < n {
                continue;
            }
            let (a0, a1) = (self.row_start(line - n), ui(&self.end, line - n));
            for e in a0..a1 {
                let (j, a) = (cu(&self.col, e), at(&self.pool, e));
                let s = self.map.get(j).copied().unwrap_or(usize::MAX);
                if s < k
                    && let Some(w) = self.pool.get_mut(nn + rho * k + s)
                {
                    *w = a;
                }
            }
            rho += 1;
        }
        // B^-1 in place (Gauss-Jordan), then scattered into M^-1.
        let inverted = match self.pool.get_mut(nn..nn + k * k) {
            Some(work) => invert_in_place(work, k, &mut self.piv, &mut self.z),
            None => false,
        };
        if !inverted {
            return false;
        }
        for v in self.pool.iter_mut().take(nn) {
            *v = R::ZERO;
        }
        // Non-basic structurals: their unit rows.
        for j in 0..n {
            let p = ui(&self.pos, j);
            if p > 0 {
                put(&mut self.pool, j * n + p - 1, R::ONE);
            }
        }
        // Columns of active rows: B^-1 e_rho on the basic structurals.
        let mut rho = 0usize;
        for p in 0..n {
            if ui(&self.line_at, p) < n {
                continue;
            }
            for j in 0..n {
                let s = self.map.get(j).copied().unwrap_or(usize::MAX);
                if s < k {
                    let v = at(&self.pool, nn + s * k + rho);
                    put(&mut self.pool, j * n + p, v);
                }
            }
            rho += 1;
        }
        // Columns of unit rows: -B^-1 A[R, N].
        for p in 0..n {
            let line = ui(&self.line_at, p);
            if line < n {
                continue;
            }
            let (a0, a1) = (self.row_start(line - n), ui(&self.end, line - n));
            for e in a0..a1 {
                let i = cu(&self.col, e);
                let a = at(&self.pool, e);
                let pi = ui(&self.pos, i);
                if pi == 0 || a == R::ZERO {
                    continue;
                }
                for j in 0..n {
                    if self.map.get(j).copied().unwrap_or(usize::MAX) < k {
                        let v = at(&self.pool, j * n + pi - 1) - a * at(&self.pool, j * n + p);
                        put(&mut self.pool, j * n + pi - 1, v);
                    }
                }
            }
        }
        self.pool.iter().take(n * n).all(|v| v.is_finite())
    }

    /// Replaces the row of `M` at position q by line `w`'s (`e_w` or
    /// `a_{w-n}`): the product-form update of `M^-1`, with `z = row^T M^-1`
    /// and pivot `z_q`, which must agree with `expected` (the ratio test's
    /// rate over the entering direction). False (nothing changed) when the
    /// pivot is zero or disagrees.
    pub(super) fn replace_row(&mut self, q: usize, w: usize, expected: R) -> bool {
        let n = self.n;
        for v in self.z.iter_mut().take(n) {
            *v = R::ZERO;
        }
        if w < n {
            let row = self.pool.get(w * n..w * n + n).unwrap_or(&[]);
            for (d, &s) in self.z.iter_mut().zip(row) {
                *d = s;
            }
        } else {
            let (a0, a1) = (self.row_start(w - n), ui(&self.end, w - n));
            for e in a0..a1 {
                let j = cu(&self.col, e);
                let a = at(&self.pool, e);
                let row = self.pool.get(j * n..j * n + n).unwrap_or(&[]);
                for (d, &s) in self.z.iter_mut().zip(row) {
                    *d += a * s;
                }
            }
        }
        let pv = at(&self.z, q);
        // 1e-300 keeps a zero pivot from agreeing with a zero rate; it is 0 in
        // f32, where `pv == 0` is refused by the next test anyway.
        let agree =
            (pv - expected).abs() <= pivot_agreement::<R>() * (pv.abs() + R::from_f64(1e-300));
        if pv == R::ZERO || !pv.is_finite() || !agree {
            return false;
        }
        let inv_pv = R::ONE / pv;
        let z = self.z.get(..n).unwrap_or(&[]);
        for row in self.pool.chunks_exact_mut(n.max(1)).take(n) {
            let f = at(row, q) * inv_pv;
            if f != R::ZERO {
                for (r, &zk) in row.iter_mut().zip(z) {
                    *r -= f * zk;
                }
            }
            put(row, q, f);
        }
        self.updates += 1;
        true
    }

    /// Recomputes the point from the active lines' values: `x = M^-1 b`,
    /// one step of iterative refinement on the active rows' residuals, then
    /// every basic logical as its row's activity.
    pub(super) fn recompute_point(&mut self) {
        let n = self.n;
        for p in 0..n {
            let v = at(&self.x, ui(&self.line_at, p));
            put(&mut self.y, p, v);
        }
        for pass in 0..2 {
            if pass == 1 {
                // Residuals b_p - m_p . x of the active rows (unit rows: 0).
                for p in 0..n {
                    let line = ui(&self.line_at, p);
                    let r = if line < n {
                        R::ZERO
                    } else {
                        at(&self.x, line) - self.row_dot(line - n, &self.x)
                    };
                    put(&mut self.y, p, r);
                }
            }
            for j in 0..n {
                if ui(&self.pos, j) != 0 {
                    continue;
                }
                let d: R = self
                    .inv_row(j)
                    .iter()
                    .zip(&self.y)
                    .map(|(&a, &b)| a * b)
                    .sum();
                let x = if pass == 0 { d } else { at(&self.x, j) + d };
                put(&mut self.x, j, x);
            }
        }
        for i in 0..self.m {
            if ui(&self.pos, n + i) == 0 {
                let a = self.row_dot(i, &self.x);
                put(&mut self.x, n + i, a);
            }
        }
    }
}

/// Inverts the row-major `k x k` matrix `a[..k * k]` in place by
/// Gauss-Jordan elimination with partial (row) pivoting, the interchanges
/// in `perm` and a pivot row in `scratch` (each at least k long). False
/// when a pivot is at most [`singular`] times the largest |entry| (the
/// relative pivot floor of [`crate::linalg::lu`], 1e-14 in `f64`), an entry
/// is not finite, or a slice is too short.
fn invert_in_place<R: Real>(a: &mut [R], k: usize, perm: &mut [usize], scratch: &mut [R]) -> bool {
    let (Some(a), Some(perm), Some(prow)) =
        (a.get_mut(..k * k), perm.get_mut(..k), scratch.get_mut(..k))
    else {
        return false;
    };
    if k == 0 {
        return true;
    }
    let amax = a.iter().fold(R::ZERO, |t, &v| t.max(v.abs()));
    if !amax.is_finite() {
        return false;
    }
    let tiny = amax * singular::<R>();
    for c in 0..k {
        let mut p = c;
        let mut best = R::ZERO;
        for (r, row) in a.chunks_exact(k).enumerate().skip(c) {
            let v = (at(row, c)).abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        if best <= tiny {
            return false;
        }
        if let Some(x) = perm.get_mut(c) {
            *x = p;
        }
        if p != c {
            for t in 0..k {
                let (u, v) = (at(a, c * k + t), at(a, p * k + t));
                put(a, c * k + t, v);
                put(a, p * k + t, u);
            }
        }
        // Row c scaled by 1 / pivot, its pivot entry replaced by 1 / pivot.
        let inv_d = R::ONE / at(a, c * k + c);
        for (d, &v) in prow.iter_mut().zip(a.get(c * k..c * k + k).unwrap_or(&[])) {
            *d = v * inv_d;
        }
        put(prow, c, inv_d);
        for (r, row) in a.chunks_exact_mut(k).enumerate() {
            if r == c {
                for (x, &v) in row.iter_mut().zip(prow.iter()) {
                    *x = v;
                }
                continue;
            }
            let f = at(row, c);
            if f != R::ZERO {
                put(row, c, R::ZERO);
                for (x, &v) in row.iter_mut().zip(prow.iter()) {
                    *x -= f * v;
                }
            }
        }
    }
    // Undo the interchanges on the columns, last first.
    for c in (0..k).rev() {
        let p = perm.get(c).copied().unwrap_or(c);
        if p != c && p < k {
            for row in a.chunks_exact_mut(k) {
                let (u, v) = (at(row, c), at(row, p));
                put(row, c, v);
                put(row, p, u);
            }
        }
    }
    a.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// In f64 the epsilon-relative constants are exactly the ones of the
    /// kernel before it was generic.
    #[test]
    fn f64_constants_are_unchanged() {
        assert_eq!(pivot_agreement::<f64>(), 1e-7);
        assert_eq!(singular::<f64>(), 1e-14);
        let f32_agreement = f64::from(pivot_agreement::<f32>());
        assert!((f32_agreement - 2.317e-3).abs() < 1e-6, "{f32_agreement}");
    }
}
