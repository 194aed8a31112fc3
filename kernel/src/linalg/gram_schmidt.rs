//! Gram–Schmidt orthonormalisation of the rows of a [`Mat`]: modified
//! Gram–Schmidt applied twice ("twice is enough", Giraud et al. 2005).

use super::real::Real;
use crate::mat::{Mat, dot, swap_rows, two_rows};

/// Orthonormalises rows `start..start + count` of `q` among themselves by
/// modified Gram–Schmidt, applied twice ("twice is enough", Giraud et al.
/// 2005). A row whose norm falls to `rank_tol` times its original norm or
/// below is dependent and dropped; the kept rows are moved to the front of
/// the block. Returns how many were kept.
pub(crate) fn orthonormalise_block<const S: usize, R: Real>(
    q: &mut Mat<S, R>,
    start: usize,
    count: usize,
    rank_tol: R,
) -> usize {
    let mut kept = 0;
    for r in start..start + count {
        let row = q.row(r);
        let n0 = dot(row, row).sqrt();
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
        let n1 = dot(row, row).sqrt();
        if n0 > R::ZERO && n1 > rank_tol * n0 {
            for x in row.iter_mut() {
                *x /= n1;
            }
            swap_rows(q, start + kept, r);
            kept += 1;
        }
    }
    kept
}
