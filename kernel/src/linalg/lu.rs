//! Dense LU factorisation with partial pivoting on a flat, row-major
//! `k x k` slice, panic-free: the simplex's certification solves its square
//! system of basic structural columns with it (one step of iterative
//! refinement follows in the caller).

use super::mat::{at, idx, put};
use super::real::Real;

/// Relative pivot floor, in units of the scalar's epsilon: a column whose
/// largest candidate pivot is at most `SINGULAR_EPS * EPSILON` times the
/// largest |entry| of the matrix is singular to working precision. The
/// value is `1e-14 / f64::EPSILON` (about 45.04), so in `f64` the floor is
/// exactly the 1e-14 it always was (epsilon is a power of two: dividing and
/// multiplying by it is exact); in `f32` it is about 5.4e-6.
const SINGULAR_EPS: f64 = 1e-14 / f64::EPSILON;

/// The relative pivot floor `SINGULAR_EPS * EPSILON` in the scalar `R`.
#[inline]
pub(crate) fn singular<R: Real>() -> R {
    R::from_f64(SINGULAR_EPS) * R::EPSILON
}

/// Factors the row-major `k x k` matrix in `lu[..k * k]` in place, `P A = L U`
/// (L unit lower triangular below the diagonal, U on and above it), the row
/// interchange of step `c` in `piv[c]`. False when an entry is infinite,
/// when a column's largest candidate pivot is at most [`singular`] times the
/// largest |entry| (singular to working precision), or when `lu` is shorter
/// than `k * k`. A NaN entry is not detected here: it reaches the solution,
/// which the caller checks.
pub(crate) fn factor<R: Real>(lu: &mut [R], k: usize, piv: &mut [usize]) -> bool {
    let Some(lu) = lu.get_mut(..k * k) else {
        return false;
    };
    let amax = lu.iter().fold(R::ZERO, |a, &v| a.max(v.abs()));
    if !amax.is_finite() {
        return false;
    }
    let tiny = amax * singular::<R>();
    for c in 0..k {
        let mut p = c;
        let mut best = R::ZERO;
        for (r, row) in lu.chunks_exact(k).enumerate().skip(c) {
            let a = at(row, c).abs();
            if a > best {
                best = a;
                p = r;
            }
        }
        if best <= tiny {
            return false;
        }
        if let Some(x) = piv.get_mut(c) {
            *x = p;
        }
        let Some((upper, lower)) = lu.split_at_mut_checked((c + 1) * k) else {
            return false;
        };
        let Some(prow) = upper.get_mut(c * k..) else {
            return false;
        };
        if p != c {
            let start = p.saturating_sub(c + 1) * k;
            if let Some(other) = lower.get_mut(start..start + k) {
                for (x, y) in prow.iter_mut().zip(other.iter_mut()) {
                    core::mem::swap(x, y);
                }
            }
        }
        let d = at(prow, c);
        let prest = prow.get(c + 1..).unwrap_or(&[]);
        for row in lower.chunks_exact_mut(k) {
            let f = at(row, c) / d;
            put(row, c, f);
            if f != R::ZERO
                && let Some(rest) = row.get_mut(c + 1..)
            {
                for (x, &u) in rest.iter_mut().zip(prest) {
                    *x -= f * u;
                }
            }
        }
    }
    true
}

/// Solves `A x = b` in place on `b[..k]` with the factors [`factor`] left in
/// `lu` and `piv` (nothing when a slice is too short).
pub(crate) fn solve<R: Real>(lu: &[R], k: usize, piv: &[usize], b: &mut [R]) {
    if k == 0 {
        return;
    }
    let (Some(lu), Some(b)) = (lu.get(..k * k), b.get_mut(..k)) else {
        return;
    };
    // The interchanges first (the factors hold them in final positions).
    for c in 0..k {
        let p = idx(piv, c);
        if p != c && p < k {
            swap_at(b, c, p);
        }
    }
    for (c, row) in lu.chunks_exact(k).enumerate() {
        // Row c of L (below the diagonal) times the solved part b[..c].
        let Some((done, rest)) = b.split_at_mut_checked(c) else {
            break;
        };
        let Some(bc) = rest.first_mut() else {
            break;
        };
        let sum: R = row.iter().zip(done.iter()).map(|(&l, &y)| l * y).sum();
        *bc -= sum;
    }
    for (c, row) in lu.chunks_exact(k).enumerate().rev() {
        // Row c of U (right of the diagonal) times the solved part b[c + 1..].
        let Some((head, done)) = b.split_at_mut_checked(c + 1) else {
            continue;
        };
        let Some(bc) = head.last_mut() else {
            continue;
        };
        let upper = row.get(c + 1..).unwrap_or(&[]);
        let sum: R = upper.iter().zip(done.iter()).map(|(&u, &x)| u * x).sum();
        *bc = (*bc - sum) / at(row, c);
    }
}

/// Swaps entries i and j (nothing when either is outside the slice).
#[inline]
fn swap_at<R: Real>(s: &mut [R], i: usize, j: usize) {
    let (a, b) = (at(s, i), at(s, j));
    if i < s.len() && j < s.len() {
        put(s, i, b);
        put(s, j, a);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_with_interchanges() {
        // A = [[0, 2, 1], [1, 1, 0], [3, 0, 1]] needs row interchanges;
        // x = (1, -1, 2) gives b = A x = (0, 0, 5).
        let mut lu = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let mut piv = [0usize; 3];
        assert!(factor(&mut lu, 3, &mut piv));
        let mut b = [0.0, 0.0, 5.0];
        solve(&lu, 3, &piv, &mut b);
        for (x, e) in b.iter().zip([1.0, -1.0, 2.0]) {
            assert!((x - e).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn singular_and_short_inputs_are_refused() {
        // Rank 1: the second column has no pivot left.
        let mut lu = [1.0, 2.0, 2.0, 4.0];
        assert!(!factor(&mut lu, 2, &mut [0; 2]));
        assert_eq!(singular::<f64>(), 1e-14);
        assert!(!factor(&mut [1.0, f64::INFINITY, 0.0, 1.0], 2, &mut [0; 2]));
        assert!(!factor(&mut [1.0; 3], 2, &mut [0; 2]));
    }
    /// The pivot floor follows the scalar: a pivot of 2.5e-6 relative to
    /// the largest entry is below f32's floor (45 eps_f32 = 5.4e-6) and
    /// far above f64's (1e-14).
    #[test]
    fn pivot_floor_is_relative_to_the_scalar() {
        let near = |d: f64| [1.0, 2.0, 2.0, 4.0 + d];
        // The rows are interchanged (|2| > |1|) and the second pivot is
        // 2 - (4 + d) / 2 = -d / 2: 5e-6 for d = 1e-5, against a floor of
        // 5.4e-6 * 4 in f32 and 4e-14 in f64.
        let mut a64 = near(1e-5);
        assert!(factor(&mut a64, 2, &mut [0; 2]));
        let mut a32 = near(1e-5).map(|x| x as f32);
        assert!(!factor(&mut a32, 2, &mut [0; 2]));
        // d = 1e-3: a pivot of 5e-4, well above the f32 floor.
        let mut a32 = near(1e-3).map(|x| x as f32);
        assert!(factor(&mut a32, 2, &mut [0; 2]));
        assert!((singular::<f32>() - 45.035_996 * f32::EPSILON).abs() < 1e-12);
    }

    /// An f32 solve of a diagonally dominant system (kappa below 3) against
    /// the exact x: the error is at most kappa * n * eps_f32 * |x| per
    /// entry for a backward-stable LU, with a factor 4 for the f32 rounding
    /// of b.
    #[test]
    fn f32_solve_is_backward_stable() {
        let n = 5;
        let mut a = [0f32; 25];
        for (k, x) in a.iter_mut().enumerate() {
            let (i, j) = (k / n, k % n);
            *x = if i == j {
                8.0
            } else {
                ((i * 7 + j * 3) % 5) as f32 * 0.25 - 0.5
            };
        }
        let xs = [1.0f32, -2.0, 0.5, 3.0, -1.25];
        let mut b = [0f32; 5];
        for (i, bi) in b.iter_mut().enumerate() {
            let s: f64 = (0..n)
                .map(|j| f64::from(at(&a, i * n + j)) * f64::from(at(&xs, j)))
                .sum();
            *bi = s as f32;
        }
        let mut piv = [0usize; 5];
        assert!(factor(&mut a, n, &mut piv));
        solve(&a, n, &piv, &mut b);
        for (x, e) in b.iter().zip(xs) {
            let tol = 4.0 * 3.0 * n as f32 * f32::EPSILON * 3.0;
            assert!((x - e).abs() <= tol, "{b:?}");
        }
    }
}
