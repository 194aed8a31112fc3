//! The scaled rows the certification keeps (see "Certification" in the
//! module docs), stored in the workspace's buffer right after the tableau.
//!
//! Each row is one entry holding its number k of non-zero entries, then,
//! when `2 k < n`, its k non-zeros as (column, value) pairs in column order
//! (the column written as a number: exact, columns being far below 2^24),
//! else its n entries. The face rows of LP2 and of the contact-force
//! programs have at most five non-zeros in `l + 1` columns, so at the
//! shipped capacity (295 rows of 65 variables) the rows take 5,357 entries
//! instead of the tableau's 19,175 again.
//!
//! The checks that read a row over its non-zeros only ([`Row::dot_abs`])
//! give the same numbers as over all its entries: a zero entry adds a
//! signed zero to sums started at +0, which changes none of them. Where the
//! sign of a zero result could differ (the recomputed values and right-hand
//! sides), the row is read entry by entry ([`Row::values`]), as before.

use crate::linalg::mat::dot_abs;
use crate::linalg::real::Real;

/// Entries a row of `n` columns with `nnz` non-zeros takes in the store.
pub const fn stored_len(n: usize, nnz: usize) -> usize {
    1 + if is_sparse(n, nnz) { 2 * nnz } else { n }
}

/// A row of `n` columns with `nnz` non-zeros is stored as pairs: `2 nnz < n`.
const fn is_sparse(n: usize, nnz: usize) -> bool {
    nnz < n.div_ceil(2)
}

/// Buffer entries (`T` of [`SimplexWorkspace`](super::SimplexWorkspace))
/// that a program of `vars` variables needs when its rows come in groups
/// of `(count, nnz)`: `count` rows with at most `nnz` non-zeros each. The
/// tableau (rows x vars) and the stored rows.
pub const fn program_entries(vars: usize, groups: &[(usize, usize)]) -> usize {
    let (mut rows, mut store) = (0usize, 0usize);
    let mut rest = groups;
    while let [(count, nnz), tail @ ..] = rest {
        rows = rows.saturating_add(*count);
        store = store.saturating_add(count.saturating_mul(stored_len(vars, *nnz)));
        rest = tail;
    }
    rows.saturating_mul(vars).saturating_add(store)
}

/// Buffer entries that any program of `rows` rows of `vars` variables fits
/// in, dense rows included: `rows (2 vars + 1)`.
pub const fn dense_entries(rows: usize, vars: usize) -> usize {
    program_entries(vars, &[(rows, vars)])
}

/// Writes the `m` rows of `n` entries in `src` (row-major) into `dst` in
/// the store's encoding; returns how many rows fit (all of them when `dst`
/// holds at least the sum of their [`stored_len`]s).
pub(super) fn encode<R: Real>(src: &[R], n: usize, m: usize, dst: &mut [R]) -> usize {
    let mut at = 0usize;
    for i in 0..m {
        let Some(row) = src.get(i * n..i * n + n) else {
            return i;
        };
        let k = row.iter().filter(|&&a| a != R::ZERO).count();
        let len = stored_len(n, k);
        let Some(out) = dst.get_mut(at..at + len) else {
            return i;
        };
        let Some((head, body)) = out.split_first_mut() else {
            return i;
        };
        *head = R::from_f64(k as f64);
        if is_sparse(n, k) {
            let nz = row.iter().enumerate().filter(|(_, a)| **a != R::ZERO);
            for ((j, &a), pair) in nz.zip(body.chunks_exact_mut(2)) {
                if let [c, v] = pair {
                    *c = R::from_f64(j as f64);
                    *v = a;
                }
            }
        } else {
            crate::mat::copy_into(body, row);
        }
        at += len;
    }
    m
}

/// The stored rows in order, read from the start of the store.
pub(super) struct Rows<'a, R> {
    data: &'a [R],
    n: usize,
}

impl<'a, R: Real> Rows<'a, R> {
    /// The rows of `n` columns stored at the start of `data`.
    pub(super) fn new(data: &'a [R], n: usize) -> Self {
        Self { data, n }
    }
}

impl<'a, R: Real> Iterator for Rows<'a, R> {
    type Item = Row<'a, R>;

    fn next(&mut self) -> Option<Row<'a, R>> {
        let (&head, rest) = self.data.split_first()?;
        let k = head.to_f64() as usize;
        let sparse = is_sparse(self.n, k);
        let len = if sparse { 2 * k } else { self.n };
        let (body, tail) = rest.split_at_checked(len)?;
        self.data = tail;
        Some(Row {
            body,
            n: self.n,
            sparse,
        })
    }
}

/// One stored row.
#[derive(Clone, Copy)]
pub(super) struct Row<'a, R> {
    /// Its (column, value) pairs when `sparse`, else its n entries.
    body: &'a [R],
    n: usize,
    sparse: bool,
}

impl<'a, R: Real> Row<'a, R> {
    /// `(sum_j a_j x_j, sum_j |a_j x_j|)` in column order, over the
    /// non-zeros (the same sums as over every entry; `x` shorter than the
    /// row: the terms past it are left out).
    pub(super) fn dot_abs(&self, x: &[R]) -> (R, R) {
        if self.sparse {
            let terms = self.body.chunks_exact(2).filter_map(|pair| match pair {
                [c, a] => x.get(c.to_f64() as usize).map(|&xj| (*a, xj)),
                _ => None,
            });
            dot_abs(terms.clone().map(|t| t.0), terms.map(|t| t.1))
        } else {
            dot_abs(self.body.iter().copied(), x.iter().copied())
        }
    }

    /// Its n entries in column order.
    pub(super) fn values(&self) -> Values<'a, R> {
        Values {
            row: *self,
            j: 0,
            k: 0,
        }
    }
}

/// The entries of a [`Row`], zeros included.
pub(super) struct Values<'a, R> {
    row: Row<'a, R>,
    /// The next column.
    j: usize,
    /// The next pair (sparse) or entry (dense).
    k: usize,
}

impl<R: Real> Iterator for Values<'_, R> {
    type Item = R;

    #[inline]
    fn next(&mut self) -> Option<R> {
        if self.j >= self.row.n {
            return None;
        }
        self.j += 1;
        let body = self.row.body;
        if !self.row.sparse {
            let a = body.get(self.k).copied();
            self.k += 1;
            return a;
        }
        match body.get(2 * self.k..2 * self.k + 2) {
            Some(&[c, a]) if c.to_f64() as usize == self.j - 1 => {
                self.k += 1;
                Some(a)
            }
            _ => Some(R::ZERO),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three rows of five entries: one sparse (one non-zero: 1 + 2 < 5
    /// entries), one dense (three non-zeros: 6 >= 5), one of zeros.
    const SRC: [f64; 15] = [
        0.0, 0.0, -2.5, 0.0, 0.0, //
        1.0, 0.0, 3.0, 0.0, -4.0, //
        0.0, 0.0, 0.0, 0.0, 0.0,
    ];

    #[test]
    fn rows_come_back_entry_for_entry() {
        let mut dst = [f64::NAN; 16];
        assert_eq!(encode(&SRC, 5, 3, &mut dst), 3);
        // Headers: 1, 3, 0; the first row as the pair (2, -2.5).
        assert_eq!(&dst[..3], &[1.0, 2.0, -2.5]);
        assert_eq!(&dst[3..9], &[3.0, 1.0, 0.0, 3.0, 0.0, -4.0]);
        assert_eq!(dst[9], 0.0);
        let mut rows = Rows::new(&dst, 5);
        for i in 0..3 {
            let row = rows.next().unwrap();
            assert!(row.values().eq(SRC[5 * i..5 * i + 5].iter().copied()));
            assert_eq!(row.values().count(), 5);
        }
        // The NaN tail read as a header: no fourth row past the data.
        assert!(Rows::new(&dst[..10], 5).nth(3).is_none());
        assert_eq!(
            stored_len(5, 1) + stored_len(5, 3) + stored_len(5, 0),
            3 + 6 + 1
        );
    }

    #[test]
    fn a_store_too_short_keeps_the_rows_that_fit() {
        let mut dst = [0.0; 8];
        assert_eq!(encode(&SRC, 5, 3, &mut dst), 1);
    }

    #[test]
    fn sparse_products_equal_the_dense_ones() {
        let mut dst = [0.0; 10];
        encode(&SRC, 5, 3, &mut dst);
        let x = [0.5, -7.0, 2.0, 1e300, -3.0];
        for (i, row) in Rows::new(&dst, 5).take(3).enumerate() {
            let dense = SRC[5 * i..5 * i + 5]
                .iter()
                .zip(&x)
                .fold((0.0, 0.0), |(s, t), (a, b)| (s + a * b, t + (a * b).abs()));
            assert_eq!(row.dot_abs(&x), dense);
        }
        // -2.5 * 2 and 0.5 + 6 + 12 (all |terms|).
        let mut rows = Rows::new(&dst, 5);
        assert_eq!(rows.next().map(|r| r.dot_abs(&x)), Some((-5.0, 5.0)));
        assert_eq!(rows.next().map(|r| r.dot_abs(&x)), Some((18.5, 18.5)));
    }

    #[test]
    fn program_entries_add_the_tableau_and_the_store() {
        // The solver's largest program at the shipped capacity: 65
        // variables; 38 dense rows (G and J^T), 256 face rows of 5
        // non-zeros, the budget row of 16.
        let t = program_entries(65, &[(38, 65), (256, 5), (1, 16)]);
        assert_eq!(t, 295 * 65 + 38 * 66 + 256 * 11 + 33);
        assert_eq!(dense_entries(7, 4), 7 * 4 + 7 * 5);
    }
}
