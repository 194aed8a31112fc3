//! Reading a decomposition held in a [`SvdWorkspace`]: the singular values,
//! U and V, the null spaces, and the least-norm solve `A^+ b` of
//! (28.24)–(28.27).

use super::Svd;
use super::SvdWorkspace;
use crate::error::{Error, Field, Place};
use crate::linalg::householder::complement_rows;
use crate::linalg::real::Real;
use crate::mat::{Mat, dot};

impl<const N: usize, const V: usize, const S: usize, R: Real> SvdWorkspace<N, V, S, R> {
    /// The summary of the last decomposition.
    pub fn info(&self) -> Svd<R> {
        self.info
    }

    /// The n singular values, descending.
    pub fn sigma(&self) -> &[R] {
        self.s.row(0)
    }

    /// Column k of U (m entries; empty for k >= n).
    pub fn u_col(&self, k: usize) -> &[R] {
        self.ut.row(k)
    }

    /// Column k of V (n entries; empty for k >= n).
    pub fn v_col(&self, k: usize) -> &[R] {
        self.vt.row(k)
    }

    /// U^T (n x m): row k is u_k.
    pub fn ut(&self) -> &Mat<N, R> {
        &self.ut
    }

    /// V^T (n x n): row k is v_k.
    pub fn vt(&self) -> &Mat<V, R> {
        &self.vt
    }

    /// Writes U (m x n) into `out`.
    pub fn u_into<const M: usize>(&self, out: &mut Mat<M, R>) -> Result<(), Error> {
        self.ut.transpose_into(out)
    }

    /// Writes V (n x n) into `out`.
    pub fn v_into<const M: usize>(&self, out: &mut Mat<M, R>) -> Result<(), Error> {
        self.vt.transpose_into(out)
    }

    /// Writes the last `count` columns of V as the columns of `out`
    /// (n x count). With `count = nullity` this is an orthonormal basis of
    /// N(A); `count` above n is [`Error::Dimension`].
    pub fn trailing_v_into<const M: usize>(
        &self,
        count: usize,
        out: &mut Mat<M, R>,
    ) -> Result<(), Error> {
        let n = self.info.cols;
        if count > n || self.vt.rows() != n {
            return Err(Error::Dimension {
                name: 'V',
                expected: n,
                found: if count > n { count } else { self.vt.rows() },
            });
        }
        out.reshape(n, count)?;
        let first = n - count;
        for c in 0..count {
            for (i, &v) in self.vt.row(first + c).iter().enumerate() {
                out.set(i, c, v);
            }
        }
        Ok(())
    }

    /// Orthonormal basis of N(A) (n x nullity), the columns `rank..n` of V.
    pub fn null_space_into<const M: usize>(&self, out: &mut Mat<M, R>) -> Result<usize, Error> {
        let k = self.info.nullity();
        self.trailing_v_into(k, out)?;
        Ok(k)
    }

    /// Orthonormal basis of N(A^T), the orthogonal complement of R(A) in
    /// R^m, written as the **rows** of `rows` ((m - rank) x m; use
    /// [`Mat::transpose_into`] for the columns; `rows` needs room for m x m
    /// entries while it works). It completes the left singular vectors
    /// u_0..u_{rank-1} (orthonormal, spanning R(A)) by the Householder QR
    /// factorisation of [u_0 .. u_{rank-1}]: the last m - rank columns of
    /// its Q. This is how the kernel
    /// gets N(G^T) from the decomposition that gives N(G), and N(J^T) from
    /// the one that gives N(J), without decomposing the transpose.
    /// Returns m - rank.
    pub(crate) fn left_null_rows_into<const L: usize>(
        &self,
        rows: &mut Mat<L, R>,
    ) -> Result<usize, Error> {
        complement_rows(&self.ut, self.info.rank, self.info.rows, rows)
    }

    /// Least-norm least-squares solution `x = A^+ b = V S^+ U^T b`, summing
    /// over the `rank` singular values that count (the pseudoinverse of
    /// (28.24)–(28.27)). `b` has m entries, `x` n.
    pub fn solve(&self, b: &[R], x: &mut [R]) -> Result<(), Error> {
        let (m, n) = (self.info.rows, self.info.cols);
        if b.len() != m {
            return Err(Error::Dimension {
                name: 'b',
                expected: m,
                found: b.len(),
            });
        }
        if x.len() != n {
            return Err(Error::Dimension {
                name: 'x',
                expected: n,
                found: x.len(),
            });
        }
        if let Some(i) = b.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name: 'b',
                    row: i,
                    col: 0,
                },
                field: Field::Entry,
            });
        }
        for v in x.iter_mut() {
            *v = R::ZERO;
        }
        for (k, &s) in self.sigma().iter().enumerate().take(self.info.rank) {
            let c = dot(self.ut.row(k), b) / s;
            for (xi, &vi) in x.iter_mut().zip(self.vt.row(k)) {
                *xi += c * vi;
            }
        }
        Ok(())
    }
}
