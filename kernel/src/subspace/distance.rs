//! Comparing subspaces, not basis vectors: the distance between two column
//! spans and the test of equality built on it.

use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::linalg::gram_schmidt::orthonormalise_block;
use crate::linalg::real::Real;
use crate::mat::{Mat, dot, two_rows};

/// Distance between the column spans of `a` and `b` (both with the same
/// number of rows): the Frobenius norm of `(I - P_a) Q_b`, where `Q_b` is an
/// orthonormal basis of span(b) and `P_a` the orthogonal projector on
/// span(a). For subspaces of equal dimension this is symmetric and lies
/// between sin(theta_max) (the gap ||P_a - P_b||_2, theta_max the largest
/// principal angle) and sqrt(dim) sin(theta_max); for different dimensions
/// it is 1.0 (the gap of subspaces of different dimension). Columns that
/// depend on the earlier ones, by the rank tolerance `settings.rank_tol`,
/// are dropped, so bases with redundant columns compare by span. Two empty
/// spans (no columns, or only zero columns) are at distance 0.
///
/// `scratch` needs `(a.cols() + b.cols() + 1) * rows` entries. The distance
/// is computed in the scalar `R` of the matrices and reported in `f64`
/// (exactly).
pub fn subspace_distance<const A: usize, const B: usize, const S: usize, R: Real>(
    a: &Mat<A, R>,
    b: &Mat<B, R>,
    settings: &Settings,
    scratch: &mut Mat<S, R>,
) -> Result<f64, Error> {
    settings.validate()?;
    let rows = a.rows();
    if b.rows() != rows {
        return Err(Error::Dimension {
            name: 'B',
            expected: rows,
            found: b.rows(),
        });
    }
    for (name, m) in [('A', a.as_slice()), ('B', b.as_slice())] {
        if let Some(k) = m.iter().position(|x| !x.is_finite()) {
            let c = if name == 'A' { a.cols() } else { b.cols() }.max(1);
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name,
                    row: k / c,
                    col: k % c,
                },
                field: Field::Entry,
            });
        }
    }
    let (ka, kb) = (a.cols(), b.cols());
    scratch.reshape(ka + kb + 1, rows)?;
    for c in 0..ka {
        for (i, x) in scratch.row_mut(c).iter_mut().enumerate() {
            *x = a.get(i, c);
        }
    }
    for c in 0..kb {
        for (i, x) in scratch.row_mut(ka + c).iter_mut().enumerate() {
            *x = b.get(i, c);
        }
    }
    let rank_tol = R::from_f64(settings.rank_tol);
    let ra = orthonormalise_block(scratch, 0, ka, rank_tol);
    let rb = orthonormalise_block(scratch, ka, kb, rank_tol);
    if ra != rb {
        return Ok(1.0);
    }
    let spare = ka + kb;
    let mut sum = R::ZERO;
    for c in 0..rb {
        // spare <- q_b,c, then project out q_a,0..ra (modified Gram–Schmidt).
        if let Some((qb, r)) = two_rows(scratch, ka + c, spare) {
            for (x, &y) in r.iter_mut().zip(qb.iter()) {
                *x = y;
            }
        }
        for _pass in 0..2 {
            for p in 0..ra {
                if let Some((qa, r)) = two_rows(scratch, p, spare) {
                    let d = dot(qa, r);
                    for (x, &y) in r.iter_mut().zip(qa.iter()) {
                        *x -= d * y;
                    }
                }
            }
        }
        let r = scratch.row(spare);
        sum += dot(r, r);
    }
    Ok(sum.sqrt().to_f64())
}

/// True when span(a) = span(b) to within `tol` in the distance of
/// [`subspace_distance`] (which see for `scratch`).
pub fn same_subspace<const A: usize, const B: usize, const S: usize, R: Real>(
    a: &Mat<A, R>,
    b: &Mat<B, R>,
    tol: f64,
    settings: &Settings,
    scratch: &mut Mat<S, R>,
) -> Result<bool, Error> {
    Ok(subspace_distance(a, b, settings, scratch)? <= tol)
}
