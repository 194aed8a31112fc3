//! Gram–Schmidt orthonormalisation of the rows of a [`Mat`]: modified
//! Gram–Schmidt applied twice ("twice is enough", Giraud et al. 2005).

use crate::error::Error;
use crate::mat::{Mat, dot, swap_rows, two_rows};

/// Orthonormalises rows `start..start + count` of `q` among themselves by
/// modified Gram–Schmidt, applied twice ("twice is enough", Giraud et al.
/// 2005). A row whose norm falls to `rank_tol` times its original norm or
/// below is dependent and dropped; the kept rows are moved to the front of
/// the block. Returns how many were kept.
pub(crate) fn orthonormalise_block<const S: usize>(
    q: &mut Mat<S>,
    start: usize,
    count: usize,
    rank_tol: f64,
) -> usize {
    let mut kept = 0;
    for r in start..start + count {
        let row = q.row(r);
        let n0 = libm::sqrt(dot(row, row));
        for _pass in 0..2 {
            for p in start..start + kept {
                if let Some((qp, qr)) = two_rows(q, p, r) {
                    let c = dot(qp, qr);
                    for (x, &y) in qr.iter_mut().zip(qp.iter()) {
                        *x -= c * y;
                    }
                }
            }
        }
        let row = q.row_mut(r);
        let n1 = libm::sqrt(dot(row, row));
        if n0 > 0.0 && n1 > rank_tol * n0 {
            for x in row.iter_mut() {
                *x /= n1;
            }
            swap_rows(q, start + kept, r);
            kept += 1;
        }
    }
    kept
}

/// Orthonormal rows spanning the orthogonal complement in R^m of the first
/// `r` rows of `basis` (orthonormal, m entries each), written as the rows of
/// `rows` ((m - r) x m). Gram–Schmidt against unit vectors: each new row
/// starts from the e_i with the largest component outside the span so far
/// (at least `sqrt(remaining / m)`, so never a cancellation), and is
/// orthogonalised twice. Returns m - r.
pub(crate) fn complement_rows<const N: usize, const S: usize>(
    basis: &Mat<N>,
    r: usize,
    m: usize,
    rows: &mut Mat<S>,
) -> Result<usize, Error> {
    let r = r.min(m);
    let k = m - r;
    rows.reshape(k, m)?;
    let Some(last) = k.checked_sub(1) else {
        return Ok(0);
    };
    // The last row, free until the last step, holds the squared norm of
    // every e_i outside the span so far: 1 - sum over the span's basis
    // of the squared i-th entries.
    {
        let res = rows.row_mut(last);
        for x in res.iter_mut() {
            *x = 1.0;
        }
        for q in 0..r {
            for (x, &u) in res.iter_mut().zip(basis.row(q)) {
                *x -= u * u;
            }
        }
    }
    for c in 0..k {
        let res = rows.row(last);
        let mut best = 0;
        let mut best_val = f64::NEG_INFINITY;
        for (i, &x) in res.iter().enumerate() {
            if x > best_val {
                best = i;
                best_val = x;
            }
        }
        // First pass from e_best: the projection coefficients are the
        // best-th entries, no dot products needed.
        {
            let cur = rows.row_mut(c);
            for (i, x) in cur.iter_mut().enumerate() {
                *x = if i == best { 1.0 } else { 0.0 };
            }
            for q in 0..r {
                let u = basis.row(q);
                let d = u.get(best).copied().unwrap_or(0.0);
                for (x, &y) in cur.iter_mut().zip(u) {
                    *x -= d * y;
                }
            }
        }
        for p in 0..c {
            if let Some((prev, cur)) = two_rows(rows, p, c) {
                let d = prev.get(best).copied().unwrap_or(0.0);
                for (x, &y) in cur.iter_mut().zip(prev.iter()) {
                    *x -= d * y;
                }
            }
        }
        // Second pass with dot products (the re-orthogonalisation).
        {
            let cur = rows.row_mut(c);
            for q in 0..r {
                let u = basis.row(q);
                let d = dot(u, cur);
                for (x, &y) in cur.iter_mut().zip(u) {
                    *x -= d * y;
                }
            }
        }
        for p in 0..c {
            if let Some((prev, cur)) = two_rows(rows, p, c) {
                let d = dot(prev, cur);
                for (x, &y) in cur.iter_mut().zip(prev.iter()) {
                    *x -= d * y;
                }
            }
        }
        let cur = rows.row_mut(c);
        let norm = libm::sqrt(dot(cur, cur));
        if norm > 0.0 {
            for x in cur.iter_mut() {
                *x /= norm;
            }
        }
        if c < last
            && let Some((cur, res)) = two_rows(rows, c, last)
        {
            for (x, &u) in res.iter_mut().zip(cur.iter()) {
                *x -= u * u;
            }
        }
    }
    Ok(k)
}
