//! Orthogonal complements by Householder reflections: for r orthonormal
//! vectors u_0..u_{r-1} in R^m, the QR factorisation `H_0 .. H_{r-1} U =
//! [R; 0]` of U = [u_0 .. u_{r-1}] (m x r) gives Q = H_0 .. H_{r-1}, whose
//! last m - r columns are an orthonormal basis of the complement of span(U)
//! (Golub and Van Loan, "Matrix Computations", section 5.2). It costs about
//! 4 m r (m - r) flops, where completing the span by Gram–Schmidt against
//! unit vectors costs about 4 m (m - r) m.

use super::real::Real;
use crate::error::Error;
use crate::mat::{Mat, copy_into, dot, dot_lanes, two_rows};

/// Orthonormal rows spanning the orthogonal complement in R^m of the first
/// `r` rows of `basis` (orthonormal, m entries each), written as the rows of
/// `rows` ((m - r) x m): the columns r..m of the Householder Q of the
/// columns u_0..u_{r-1}. `rows` needs room for m x m entries while it works
/// (the reflectors are kept in its last r rows). Returns m - r.
pub(crate) fn complement_rows<const N: usize, const S: usize, R: Real>(
    basis: &Mat<N, R>,
    r: usize,
    m: usize,
    rows: &mut Mat<S, R>,
) -> Result<usize, Error> {
    let r = r.min(m);
    let k = m - r;
    // Rows 0..k zero (the unit vectors are set below); rows k..m are
    // overwritten by the u_j next when they have m entries.
    rows.reshape_to_overwrite(m, m)?;
    let zeros = if basis.cols() >= m { k * m } else { m * m };
    for x in rows.as_mut_slice().get_mut(..zeros).unwrap_or(&mut []) {
        *x = R::ZERO;
    }
    // Rows k..m: the u_j, turned one by one into the unit reflectors v_j
    // (zero before entry j), H_j = I - 2 v_j v_j^T.
    for j in 0..r {
        copy_into(rows.row_mut(k + j), basis.row(j));
    }
    // v_j is zero before entry j, so H_j reads and changes entries j.. only
    // (`reflect_from`: the same numbers as over the whole row).
    for j in 0..r {
        reflector(rows.row_mut(k + j), j);
        for q in j + 1..r {
            if let Some((v, a)) = two_rows(rows, k + j, k + q) {
                reflect_from(a, v, j);
            }
        }
    }
    // Q e_c = H_0 (H_1 (.. H_{r-1} e_c)) for c = r..m, into row c - r.
    for c in 0..k {
        if let Some(x) = rows.row_mut(c).get_mut(r + c) {
            *x = R::ONE;
        }
        for j in (0..r).rev() {
            if let Some((y, v)) = two_rows(rows, c, k + j) {
                reflect_from(y, v, j);
            }
        }
    }
    rows.truncate_rows(k);
    Ok(k)
}

/// Turns `x` into the unit Householder vector v that maps its entries j..
/// onto a multiple of e_j (entries before j set to 0): v = (x - alpha e_j)
/// / |x - alpha e_j|, alpha = -sign(x_j) |x_j..|, the sign that avoids
/// cancellation. A zero tail gives v = 0 (H = I). Returns alpha (H x =
/// alpha e_j for the x given; 0 when j is past the end).
pub(crate) fn reflector<R: Real>(x: &mut [R], j: usize) -> R {
    let Some((head, tail)) = x.split_at_mut_checked(j) else {
        return R::ZERO;
    };
    for h in head.iter_mut() {
        *h = R::ZERO;
    }
    let norm = dot(tail, tail).sqrt();
    let Some(x0) = tail.first_mut() else {
        return R::ZERO;
    };
    let alpha = if *x0 >= R::ZERO { -norm } else { norm };
    *x0 -= alpha;
    let vnorm = dot(tail, tail).sqrt();
    if vnorm > R::ZERO {
        for t in tail.iter_mut() {
            *t /= vnorm;
        }
    }
    alpha
}

/// `y = (I - 2 v v^T) y` for a `v` zero before entry `j`: entries j.. of
/// `y` only (the terms left out are exact zeros).
#[inline]
pub(crate) fn reflect_from<R: Real>(y: &mut [R], v: &[R], j: usize) {
    if let (Some(y), Some(v)) = (y.get_mut(j..), v.get(j..)) {
        reflect(y, v);
    }
}

/// `y = (I - 2 v v^T) y`.
#[inline]
fn reflect<R: Real>(y: &mut [R], v: &[R]) {
    let d = (R::ONE + R::ONE) * dot_lanes(v, y);
    for (a, &b) in y.iter_mut().zip(v) {
        *a -= d * b;
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::linalg::gram_schmidt::orthonormalise_block;

    /// A buffer's old contents never reach the answer: the complement
    /// computed in a buffer full of NaN is the one computed in a fresh
    /// buffer, bit for bit, also for rows given with fewer than m entries
    /// (the missing ones are zeros); and it is the complement (unit rows,
    /// orthogonal to each other and to the given rows).
    #[test]
    fn a_dirty_buffer_gives_the_same_complement() {
        let short = Mat::<16, f64>::from_rows(&[&[0.6, 0.8, 0.0], &[0.0, 0.0, 1.0]]).unwrap();
        let full =
            Mat::<16, f64>::from_rows(&[&[0.6, 0.8, 0.0, 0.0], &[0.0, 0.0, 0.6, 0.8]]).unwrap();
        let cases = [
            (&short, 3, 2),
            (&short, 4, 2),
            (&short, 3, 1),
            (&short, 4, 1),
        ];
        for (basis, m, r) in cases.into_iter().chain([(&full, 4, 1), (&full, 4, 2)]) {
            let mut fresh = Mat::<16, f64>::new();
            let k = complement_rows(basis, r, m, &mut fresh).unwrap();
            assert_eq!(k, m - r);
            let mut dirty = Mat::<16, f64>::from_rows(&[&[f64::NAN; 16]]).unwrap();
            assert_eq!(complement_rows(basis, r, m, &mut dirty).unwrap(), k);
            let bits = |a: &Mat<16, f64>| {
                a.as_slice()
                    .iter()
                    .map(|x| x.to_bits())
                    .collect::<std::vec::Vec<_>>()
            };
            assert_eq!(bits(&dirty), bits(&fresh), "m = {m}, r = {r}");
            let given = |i: usize, e: usize| basis.row(i).get(e).copied().unwrap_or(0.0);
            for c in 0..k {
                let row = fresh.row(c);
                assert_eq!(row.len(), m);
                for d in 0..k {
                    let x: f64 = row.iter().zip(fresh.row(d)).map(|(a, b)| a * b).sum();
                    let want = if c == d { 1.0 } else { 0.0 };
                    assert!((x - want).abs() < 1e-15, "m = {m}, rows {c}, {d}: {x}");
                }
                for i in 0..r {
                    let x: f64 = (0..m).map(|e| row[e] * given(i, e)).sum();
                    assert!(x.abs() < 1e-15, "m = {m}, row {c} . u_{i} = {x}");
                }
            }
        }
    }

    /// In f32: the complement of three orthonormalised rows in R^6, with
    /// them, is an orthogonal 6 x 6 matrix to 2 m r eps_f32 (the computed Q
    /// of r Householder reflectors is orthogonal to O(m r eps), Higham,
    /// "Accuracy and Stability of Numerical Algorithms", section 19.3; the
    /// Gram–Schmidt basis itself is orthonormal to O(m eps), within it).
    #[test]
    fn f32_complement_is_orthonormal() {
        let (m, r) = (6, 3);
        let mut basis = Mat::<36, f32>::from_rows(&[
            &[0.3, -1.2, 0.7, 2.0, 0.1, -0.4],
            &[1.1, 0.2, -0.9, 0.5, -1.7, 0.6],
            &[-0.8, 0.4, 0.3, -0.2, 0.9, 1.5],
        ])
        .unwrap();
        assert_eq!(orthonormalise_block(&mut basis, 0, r, 1e-4), r);
        let mut rows = Mat::<36, f32>::new();
        assert_eq!(complement_rows(&basis, r, m, &mut rows).unwrap(), m - r);
        let all = |k: usize| if k < r { basis.row(k) } else { rows.row(k - r) };
        let bound = 2.0 * (m * r) as f64 * f64::from(f32::EPSILON);
        for i in 0..m {
            for j in 0..m {
                let d: f64 = all(i)
                    .iter()
                    .zip(all(j))
                    .map(|(&x, &y)| f64::from(x) * f64::from(y))
                    .sum();
                let e = d - if i == j { 1.0 } else { 0.0 };
                assert!(e.abs() <= bound, "{i},{j}: {e}");
            }
        }
    }
}
