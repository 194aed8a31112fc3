//! The scaled rows the certification keeps (see "Certification" in the
//! module docs), stored in the workspace's buffer right after the tableau.
//!
//! Each row is one entry holding its number k of non-zero entries, then,
//! when `2 k < n`, its k non-zeros as (column, value) pairs in column order
//! (the column and the count stored as bit patterns: [`Real::from_index`]),
//! else its n entries. The face rows of LP2 and of the contact-force
//! programs have at most five non-zeros in `l + 1` columns, so at the
//! shipped capacity (295 rows of 65 variables) the rows take 5,357 entries
//! instead of the tableau's 19,175 again.
//!
//! When the rows were admitted by the bound of n + 1 entries each (see
//! `reserve_store`), the buffer has room for their plain copy (m x n
//! entries after the tableau): they are copied as they are, with no
//! header, and read as dense rows. Otherwise the certification reads a
//! row over its non-zeros only ([`Row::terms`]). Its checks
//! ([`Row::dot_abs`]) give the same numbers as over all the entries: a
//! zero entry adds a signed zero to sums started at +0, which changes none
//! of them. The recomputed values and right-hand
//! sides leave out terms that are exactly zero, so at most the sign of a
//! zero result can differ from a sum over every entry.

use crate::linalg::mat::{copy_into, dot_abs_pairs};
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

/// Non-zero entries of `row`.
pub(super) fn nonzeros<R: Real>(row: &[R]) -> usize {
    row.iter().filter(|&&a| a != R::ZERO).count()
}

/// The store's entries for the `m` rows of `n` entries in `src`
/// (row-major): the sum of their [`stored_len`]s.
pub(super) fn stored_entries<R: Real>(src: &[R], n: usize, m: usize) -> usize {
    (0..m)
        .map(|i| {
            src.get(i * n..i * n + n)
                .map_or(0, |row| stored_len(n, nonzeros(row)))
        })
        .sum()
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
        let k = nonzeros(row);
        let len = stored_len(n, k);
        let Some((head, body)) = dst
            .get_mut(at..at + len)
            .and_then(|out| out.split_first_mut())
        else {
            return i;
        };
        *head = R::from_index(k);
        if is_sparse(n, k) {
            let nz = row.iter().enumerate().filter(|(_, a)| **a != R::ZERO);
            for ((j, &a), pair) in nz.zip(body.chunks_exact_mut(2)) {
                if let [c, v] = pair {
                    *c = R::from_index(j);
                    *v = a;
                }
            }
        } else {
            copy_into(body, row);
        }
        at += len;
    }
    m
}

/// The stored rows in order, read from the start of the store.
pub(super) struct Rows<'a, R> {
    data: &'a [R],
    n: usize,
    /// The store is the rows' plain copy: n entries each, no header.
    plain: bool,
}

impl<'a, R: Real> Rows<'a, R> {
    /// The rows of `n` columns stored at the start of `data`, encoded or
    /// (`plain`) as a plain copy.
    pub(super) fn new(data: &'a [R], n: usize, plain: bool) -> Self {
        Self { data, n, plain }
    }
}

impl<'a, R: Real> Iterator for Rows<'a, R> {
    type Item = Row<'a, R>;

    fn next(&mut self) -> Option<Row<'a, R>> {
        let (sparse, len, rest) = if self.plain {
            (false, self.n, self.data)
        } else {
            let (&head, rest) = self.data.split_first()?;
            let k = head.to_index();
            let sparse = is_sparse(self.n, k);
            (
                sparse,
                if sparse { k.saturating_mul(2) } else { self.n },
                rest,
            )
        };
        let (body, tail) = rest.split_at_checked(len)?;
        self.data = tail;
        Some(Row { body, sparse })
    }
}

/// One stored row.
#[derive(Clone, Copy)]
pub(super) struct Row<'a, R> {
    /// Its (column, value) pairs when `sparse`, else its n entries.
    body: &'a [R],
    sparse: bool,
}

impl<'a, R: Real> Row<'a, R> {
    /// Its n entries, when it is stored dense.
    #[inline]
    pub(super) fn dense(&self) -> Option<&'a [R]> {
        (!self.sparse).then_some(self.body)
    }

    /// `(j, a_j, x_j)` for its non-zeros in column order (a row stored
    /// dense: every entry, zeros included), columns past `x` left out.
    /// Folded (`fold`, `sum`, `for_each`), it runs the loop of its kind
    /// with no test per entry.
    #[inline]
    pub(super) fn terms<'b>(
        &self,
        x: &'b [R],
    ) -> impl Iterator<Item = (usize, R, R)> + use<'a, 'b, R> {
        if self.sparse {
            Either::Sparse(
                self.body
                    .chunks_exact(2)
                    .filter_map(move |pair| match pair {
                        [c, a] => {
                            let j = c.to_index();
                            x.get(j).map(|&xj| (j, *a, xj))
                        }
                        _ => None,
                    }),
            )
        } else {
            Either::Dense(
                self.body
                    .iter()
                    .zip(x)
                    .enumerate()
                    .map(|(j, (&a, &xj))| (j, a, xj)),
            )
        }
    }

    /// `(sum_j a_j x_j, sum_j |a_j x_j|)` in column order over its
    /// non-zeros: the same sums as over every entry, a zero term adding a
    /// signed zero to sums started at +0. Columns past `x` are left out.
    pub(super) fn dot_abs(&self, x: &[R]) -> (R, R) {
        dot_abs_pairs(self.terms(x).map(|(_, a, xj)| (a, xj)))
    }

    /// Writes its entries into `dst`, entry j at `dst[place(j)]` when that
    /// is inside `dst`; the rest of `dst` is zeroed.
    pub(super) fn scatter(&self, dst: &mut [R], place: impl Fn(usize) -> usize) {
        for d in dst.iter_mut() {
            *d = R::ZERO;
        }
        self.entries().for_each(|(j, a)| {
            if let Some(d) = dst.get_mut(place(j)) {
                *d = a;
            }
        });
    }

    /// `(j, a_j)` for its non-zeros in column order (a row stored dense:
    /// every entry); folded, the loop of its kind, as [`terms`](Self::terms).
    #[inline]
    fn entries(&self) -> impl Iterator<Item = (usize, R)> + use<'a, R> {
        if self.sparse {
            Either::Sparse(self.body.chunks_exact(2).filter_map(|pair| match pair {
                [c, a] => Some((c.to_index(), *a)),
                _ => None,
            }))
        } else {
            Either::Dense(self.body.iter().copied().enumerate())
        }
    }
}

/// One of two iterators, chosen once: folding it runs the chosen one's
/// own fold.
enum Either<D, S> {
    Dense(D),
    Sparse(S),
}

impl<T, D: Iterator<Item = T>, S: Iterator<Item = T>> Iterator for Either<D, S> {
    type Item = T;

    #[inline]
    fn next(&mut self) -> Option<T> {
        match self {
            Either::Dense(d) => d.next(),
            Either::Sparse(s) => s.next(),
        }
    }

    #[inline]
    fn fold<B, F: FnMut(B, T) -> B>(self, init: B, f: F) -> B {
        match self {
            Either::Dense(d) => d.fold(init, f),
            Either::Sparse(s) => s.fold(init, f),
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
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
        let ix = f64::from_index;
        assert_eq!(&dst[..3], &[ix(1), ix(2), -2.5]);
        assert_eq!(&dst[3..9], &[ix(3), 1.0, 0.0, 3.0, 0.0, -4.0]);
        assert_eq!(dst[9], ix(0));
        let mut rows = Rows::new(&dst, 5, false);
        for i in 0..3 {
            let row = rows.next().unwrap();
            let mut entries = [f64::NAN; 5];
            row.scatter(&mut entries, |j| j);
            assert_eq!(entries, SRC[5 * i..5 * i + 5]);
        }
        // The sparse row's one term, the dense row's five.
        let terms = |row: Row<'_, f64>| row.entries().collect::<std::vec::Vec<_>>();
        let mut rows = Rows::new(&dst, 5, false);
        assert_eq!(terms(rows.next().unwrap()), [(2, -2.5)]);
        let dense: std::vec::Vec<_> = SRC[5..10].iter().copied().enumerate().collect();
        assert_eq!(terms(rows.next().unwrap()), dense);
        // No fourth row past the data.
        assert!(Rows::new(&dst[..10], 5, false).nth(3).is_none());
        assert_eq!(stored_entries(&SRC, 5, 3), 10);
        // A plain copy: rows of n entries.
        let plain = Rows::new(&SRC, 5, true).map(|r| r.dense().map(|d| d[2]));
        assert!(plain.eq([Some(-2.5), Some(3.0), Some(0.0)]));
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
        for (i, row) in Rows::new(&dst, 5, false).take(3).enumerate() {
            let dense = SRC[5 * i..5 * i + 5]
                .iter()
                .zip(&x)
                .fold((0.0, 0.0), |(s, t), (a, b)| (s + a * b, t + (a * b).abs()));
            assert_eq!(row.dot_abs(&x), dense);
        }
        // -2.5 * 2 and 0.5 + 6 + 12 (all |terms|).
        let mut rows = Rows::new(&dst, 5, false);
        assert_eq!(rows.next().map(|r| r.dot_abs(&x)), Some((-5.0, 5.0)));
        assert_eq!(rows.next().map(|r| r.dot_abs(&x)), Some((18.5, 18.5)));
    }

    /// max sum x_j over five variables with x_j <= j + 1 (rows of one
    /// entry: stored as pairs) and sum x_j <= 10 (dense): the optimum is
    /// 10, every x_j within its row. With 51 entries (the tableau's 30, the
    /// rows' 5 x 3 + 6) the rows are stored encoded; with 66 (room for a
    /// plain copy, 30 more) as a plain copy; the same optimum either way.
    #[test]
    fn encoded_and_plain_stores_certify_the_same_optimum() {
        fn solve<const T: usize>() -> (bool, f64, [f64; 5]) {
            let mut ws = super::super::SimplexWorkspace::<T, 16>::new();
            ws.begin(5).unwrap();
            ws.set_objective(&[1.0; 5]).unwrap();
            for j in 0..5 {
                ws.add_sparse_row(&[(j, 1.0)], super::super::Relation::Le, j as f64 + 1.0)
                    .unwrap();
            }
            ws.add_row(&[1.0; 5], super::super::Relation::Le, 10.0)
                .unwrap();
            let r = ws.solve(&super::super::SimplexSettings::DEFAULT).unwrap();
            assert_eq!(r.status, super::super::Status::Optimal);
            let mut x = [0.0; 5];
            x.copy_from_slice(ws.solution());
            (ws.cert.plain(), r.objective, x)
        }
        for (_, objective, x) in [solve::<51>(), solve::<66>()] {
            assert!((objective - 10.0).abs() < 1e-12, "{objective}");
            assert!((x.iter().sum::<f64>() - 10.0).abs() < 1e-12, "{x:?}");
            for (j, &v) in x.iter().enumerate() {
                assert!(v >= -1e-12 && v <= j as f64 + 1.0 + 1e-12, "{x:?}");
            }
        }
        assert!(!solve::<51>().0, "51 entries: the rows are encoded");
        assert!(solve::<66>().0, "66 entries: a plain copy");
        // One entry fewer than the encoded rows need: the last row is refused.
        let mut ws = super::super::SimplexWorkspace::<50, 16>::new();
        ws.begin(5).unwrap();
        for j in 0..5 {
            ws.add_sparse_row(&[(j, 1.0)], super::super::Relation::Le, 1.0)
                .unwrap();
        }
        assert!(
            ws.add_row(&[1.0; 5], super::super::Relation::Le, 10.0)
                .is_err()
        );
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
