//! A dense, row-major matrix whose shape is chosen at run time inside a
//! capacity fixed at compile time.
//!
//! "Values live at runtime, shapes live in types": `Mat<N>` holds at most `N`
//! entries, any `rows x cols <= N`. Every access goes through checked methods:
//! reading outside the shape gives 0.0 and writing outside it is ignored, so no
//! access can panic; every routine that builds a matrix validates the shape it
//! needs first and returns [`Error::Capacity`] when it does not fit.

use super::real::Real;
use crate::error::{Error, Item};

/// A dense `rows x cols` matrix stored row-major in a buffer of `N` entries
/// of the scalar `R` (`f64` unless chosen: `Mat<N, f32>`).
#[derive(Clone, Debug, PartialEq)]
pub struct Mat<const N: usize, R: Real = f64> {
    data: [R; N],
    rows: usize,
    cols: usize,
}

impl<const N: usize, R: Real> Default for Mat<N, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, R: Real> Mat<N, R> {
    /// An empty (0 x 0) matrix; `const`, so it can initialise a `static`.
    pub const fn new() -> Self {
        Self {
            data: [R::ZERO; N],
            rows: 0,
            cols: 0,
        }
    }

    /// Capacity in entries.
    pub const CAPACITY: usize = N;

    /// A zero matrix of the given shape.
    pub fn zeros(rows: usize, cols: usize) -> Result<Self, Error> {
        let mut m = Self::new();
        m.reshape(rows, cols)?;
        Ok(m)
    }

    /// Builds a matrix from row slices (every row must have `cols` entries).
    pub fn from_rows(rows: &[&[R]]) -> Result<Self, Error> {
        let cols = rows.first().map_or(0, |r| r.len());
        let mut m = Self::zeros(rows.len(), cols)?;
        for (i, r) in rows.iter().enumerate() {
            if r.len() != cols {
                return Err(Error::Dimension {
                    name: 'A',
                    expected: cols,
                    found: r.len(),
                });
            }
            copy_into(m.row_mut(i), r);
        }
        Ok(m)
    }

    /// Sets the shape to `rows x cols` and fills it with zeros.
    pub fn reshape(&mut self, rows: usize, cols: usize) -> Result<(), Error> {
        self.reshape_to_overwrite(rows, cols)?;
        for x in self.as_mut_slice() {
            *x = R::ZERO;
        }
        Ok(())
    }

    /// Sets the shape to `rows x cols` and leaves the entries as they are
    /// (whatever the buffer held): for a caller that writes every entry
    /// next, so the zeros of [`Mat::reshape`] would all be overwritten.
    pub(crate) fn reshape_to_overwrite(&mut self, rows: usize, cols: usize) -> Result<(), Error> {
        let needed = rows.checked_mul(cols).ok_or(Error::Capacity {
            item: Item::MatrixEntries,
            needed: usize::MAX,
            capacity: N,
        })?;
        if needed > N {
            return Err(Error::Capacity {
                item: Item::MatrixEntries,
                needed,
                capacity: N,
            });
        }
        self.rows = rows;
        self.cols = cols;
        Ok(())
    }

    /// Keeps the first `rows` rows (no-op when there are not more), their
    /// entries unchanged: the storage is row-major, so they stay in place.
    pub(crate) fn truncate_rows(&mut self, rows: usize) {
        self.rows = self.rows.min(rows);
    }

    /// Number of rows.
    #[inline]
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns.
    #[inline]
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Entry (i, j); 0.0 outside the shape.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> R {
        if i < self.rows && j < self.cols {
            self.data.get(i * self.cols + j).copied().unwrap_or(R::ZERO)
        } else {
            R::ZERO
        }
    }

    /// Sets entry (i, j); ignored outside the shape.
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, v: R) {
        if i < self.rows
            && j < self.cols
            && let Some(x) = self.data.get_mut(i * self.cols + j)
        {
            *x = v;
        }
    }

    /// Row i as a slice (empty outside the shape).
    #[inline]
    pub fn row(&self, i: usize) -> &[R] {
        if i >= self.rows {
            return &[];
        }
        let s = i * self.cols;
        self.data.get(s..s + self.cols).unwrap_or(&[])
    }

    /// Row i as a mutable slice (empty outside the shape).
    #[inline]
    pub fn row_mut(&mut self, i: usize) -> &mut [R] {
        if i >= self.rows {
            return &mut [];
        }
        let s = i * self.cols;
        let c = self.cols;
        self.data.get_mut(s..s + c).unwrap_or(&mut [])
    }

    /// All entries in row-major order.
    #[inline]
    pub fn as_slice(&self) -> &[R] {
        self.data.get(..self.rows * self.cols).unwrap_or(&[])
    }

    /// All entries in row-major order, mutable.
    #[inline]
    pub fn as_mut_slice(&mut self) -> &mut [R] {
        let n = self.rows * self.cols;
        self.data.get_mut(..n).unwrap_or(&mut [])
    }

    /// Copies `other` (any capacity) into `self`.
    pub fn copy_from<const M: usize>(&mut self, other: &Mat<M, R>) -> Result<(), Error> {
        self.reshape(other.rows(), other.cols())?;
        copy_into(self.as_mut_slice(), other.as_slice());
        Ok(())
    }

    /// Copies `other` (any capacity, any scalar) into `self`, each entry
    /// rounded to nearest in `R` (exact when `S` is `R`, or `f32` into
    /// `f64`).
    pub fn convert_from<const M: usize, S: Real>(
        &mut self,
        other: &Mat<M, S>,
    ) -> Result<(), Error> {
        self.reshape(other.rows(), other.cols())?;
        for (d, s) in self.as_mut_slice().iter_mut().zip(other.as_slice()) {
            *d = R::from_f64(s.to_f64());
        }
        Ok(())
    }

    /// Writes the transpose of `self` into `out`.
    pub fn transpose_into<const M: usize>(&self, out: &mut Mat<M, R>) -> Result<(), Error> {
        // Every entry is written below.
        out.reshape_to_overwrite(self.cols, self.rows)?;
        transpose_slice(self.as_slice(), (self.rows, self.cols), out.as_mut_slice());
        Ok(())
    }

    /// `out = self * b`.
    pub fn mul_into<const B: usize, const M: usize>(
        &self,
        b: &Mat<B, R>,
        out: &mut Mat<M, R>,
    ) -> Result<(), Error> {
        if self.cols != b.rows() {
            return Err(Error::Dimension {
                name: 'A',
                expected: self.cols,
                found: b.rows(),
            });
        }
        out.reshape(self.rows, b.cols())?;
        for i in 0..self.rows {
            let orow = out.row_mut(i);
            for (k, &a) in self.row(i).iter().enumerate() {
                if a == R::ZERO {
                    continue;
                }
                for (o, &bv) in orow.iter_mut().zip(b.row(k)) {
                    *o += a * bv;
                }
            }
        }
        Ok(())
    }

    /// `y = self * x` for a slice `x` of length `cols`; `y` gets `rows` entries.
    pub fn mul_vec(&self, x: &[R], y: &mut [R]) -> Result<(), Error> {
        if x.len() != self.cols || y.len() != self.rows {
            return Err(Error::Dimension {
                name: 'x',
                expected: self.cols,
                found: x.len(),
            });
        }
        for (i, yi) in y.iter_mut().enumerate() {
            *yi = dot(self.row(i), x);
        }
        Ok(())
    }

    /// Largest absolute entry (0 for an empty matrix).
    pub fn max_abs(&self) -> R {
        self.as_slice().iter().fold(R::ZERO, |m, &x| m.max(x.abs()))
    }

    /// True when every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.as_slice().iter().all(|x| x.is_finite())
    }

    /// The first non-finite entry, as (row, col).
    pub fn first_non_finite(&self) -> Option<(usize, usize)> {
        let c = self.cols.max(1);
        self.as_slice()
            .iter()
            .position(|x| !x.is_finite())
            .map(|k| (k / c, k % c))
    }
}

/// Copies `src` into `dst` over their common length. Unlike
/// `copy_from_slice` it has no length-mismatch panic for the optimiser to
/// keep.
#[inline]
pub fn copy_into<T: Copy>(dst: &mut [T], src: &[T]) {
    for (d, &s) in dst.iter_mut().zip(src) {
        *d = s;
    }
}

/// Dot product of two slices over their common length.
#[inline]
pub fn dot<R: Real>(a: &[R], b: &[R]) -> R {
    a.iter().zip(b).map(|(&x, &y)| x * y).sum()
}

/// Length from which [`dot_lanes`] and the SVD's column products sum in
/// four interleaved partial sums. Below it they sum in order, as [`dot`]:
/// on short vectors (the chapter's grasps, l <= 13) the partial sums cost
/// more instructions than they save, most on a Cortex-M's scalar FPU.
pub(crate) const LANES_FROM: usize = 16;

/// Writes the transpose of the row-major `r x c` matrix `src` into `out`
/// (row-major, `c x r`); one instance for every pair of matrix sizes.
fn transpose_slice<R: Real>(src: &[R], (r, c): (usize, usize), out: &mut [R]) {
    if r == 0 || c == 0 {
        return;
    }
    // Row j of the transpose is column j: every c-th entry from j.
    for (j, orow) in out.chunks_exact_mut(r).enumerate() {
        let col = src.get(j..).unwrap_or(&[]).iter().step_by(c);
        for (o, &v) in orow.iter_mut().zip(col) {
            *o = v;
        }
    }
}

/// Dot product over the common length; from [`LANES_FROM`] entries in
/// four interleaved partial sums (entries 4i + k into sum k, then (s0 +
/// s2) + (s1 + s3), then the tail in order): a fixed order, so the same
/// numbers on every run and target, which the compiler can keep in vector
/// registers where one running sum is a chain of dependent additions.
#[inline]
pub(crate) fn dot_lanes<R: Real>(a: &[R], b: &[R]) -> R {
    if a.len().min(b.len()) < LANES_FROM {
        dot(a, b)
    } else {
        dot_in_lanes(a, b)
    }
}

/// [`dot_lanes`] from [`LANES_FROM`] entries, out of line so that the short
/// products keep the code they had.
#[inline(never)]
fn dot_in_lanes<R: Real>(a: &[R], b: &[R]) -> R {
    let n = a.len().min(b.len());
    let (Some(a), Some(b)) = (a.get(..n), b.get(..n)) else {
        return R::ZERO;
    };
    let ((ac, at), (bc, bt)) = (a.as_chunks::<4>(), b.as_chunks::<4>());
    let mut s = [R::ZERO; 4];
    for (x, y) in ac.iter().zip(bc) {
        for ((s, &x), &y) in s.iter_mut().zip(x).zip(y) {
            *s += x * y;
        }
    }
    let [s0, s1, s2, s3] = s;
    let mut t = (s0 + s2) + (s1 + s3);
    for (&x, &y) in at.iter().zip(bt) {
        t += x * y;
    }
    t
}

/// `(sum, sum of |terms|)` of the dot product `a . x` over the common
/// length: the sum and the scale a residual of it is measured against.
#[inline]
pub(crate) fn dot_abs<R: Real>(
    a: impl IntoIterator<Item = R>,
    x: impl IntoIterator<Item = R>,
) -> (R, R) {
    dot_abs_pairs(a.into_iter().zip(x))
}

/// [`dot_abs`] over the pairs `(a_j, x_j)`, in order.
#[inline]
pub(crate) fn dot_abs_pairs<R: Real>(pairs: impl Iterator<Item = (R, R)>) -> (R, R) {
    pairs.fold((R::ZERO, R::ZERO), |(s, t), (a, x)| {
        let p = a * x;
        (s + p, t + p.abs())
    })
}

/// Entry i of `s`, 0 outside it.
#[inline]
pub(crate) fn at<R: Real>(s: &[R], i: usize) -> R {
    s.get(i).copied().unwrap_or(R::ZERO)
}

/// Sets entry i of `s` (nothing outside it).
#[inline]
pub(crate) fn put<T>(s: &mut [T], i: usize, v: T) {
    if let Some(x) = s.get_mut(i) {
        *x = v;
    }
}

/// Index entry i of `s`, 0 outside it.
#[inline]
pub(crate) fn idx(s: &[usize], i: usize) -> usize {
    s.get(i).copied().unwrap_or(0)
}

/// Rows i < j of `m`, both mutable. `None` when i >= j or out of shape.
pub(crate) fn two_rows<const N: usize, R: Real>(
    m: &mut Mat<N, R>,
    i: usize,
    j: usize,
) -> Option<(&mut [R], &mut [R])> {
    if i >= j || j >= m.rows() {
        return None;
    }
    let c = m.cols();
    let (head, tail) = m.as_mut_slice().split_at_mut_checked(j * c)?;
    let a = head.get_mut(i * c..i * c + c)?;
    let b = tail.get_mut(..c)?;
    Some((a, b))
}

/// Swaps rows i and j of `m` (no-op when equal or out of shape).
pub(crate) fn swap_rows<const N: usize, R: Real>(m: &mut Mat<N, R>, i: usize, j: usize) {
    let (lo, hi) = if i < j { (i, j) } else { (j, i) };
    if let Some((a, b)) = two_rows(m, lo, hi) {
        for (x, y) in a.iter_mut().zip(b.iter_mut()) {
            core::mem::swap(x, y);
        }
    }
}

/// The band's edges as magnitudes: [2^(lo-1), 2^hi) (normal exponents, from
/// their bits).
#[inline]
pub(crate) fn band_edges<R: Real>(band: (i32, i32)) -> (R, R) {
    (R::pow2(band.0 - 1), R::pow2(band.1))
}

/// A power of 2 moving `amax` in [2^(e-1), 2^e) into [2^(lo-1), 2^hi);
/// `None` when it is already there (or 0, or not finite).
#[inline]
pub(crate) fn pow2_into<R: Real>(amax: R, band: (i32, i32)) -> Option<R> {
    if !(amax > R::ZERO && amax.is_finite()) {
        return None;
    }
    // The common case, inside the band, without frexp.
    let (lo_edge, hi_edge) = band_edges::<R>(band);
    if amax >= lo_edge && amax < hi_edge {
        return None;
    }
    let (_, e) = amax.frexp();
    let e = e.clamp(-1000, 1000);
    let shift = e.clamp(band.0, band.1) - e;
    (shift != 0).then(|| R::ONE.ldexp(shift))
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::vec;
    use std::vec::Vec;

    #[test]
    fn shape_and_capacity() {
        let m = Mat::<6>::zeros(2, 3).unwrap();
        assert_eq!((m.rows(), m.cols()), (2, 3));
        assert!(matches!(
            Mat::<6>::zeros(3, 3),
            Err(Error::Capacity {
                needed: 9,
                capacity: 6,
                ..
            })
        ));
        assert!(Mat::<6>::zeros(usize::MAX, 2).is_err());
    }

    #[test]
    fn out_of_shape_access_is_inert() {
        let mut m = Mat::<4>::zeros(2, 2).unwrap();
        m.set(5, 0, 1.0);
        assert_eq!(m.get(5, 0), 0.0);
        assert!(m.row(2).is_empty());
        assert_eq!(m.as_slice(), &[0.0; 4]);
    }

    #[test]
    fn product_and_transpose() {
        let a = Mat::<6>::from_rows(&[&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]]).unwrap();
        let mut at = Mat::<6>::new();
        a.transpose_into(&mut at).unwrap();
        let mut p = Mat::<4>::new();
        a.mul_into(&at, &mut p).unwrap();
        // [1 2 3; 4 5 6] [1 4; 2 5; 3 6] = [14 32; 32 77]
        assert_eq!(p.as_slice(), &[14.0, 32.0, 32.0, 77.0]);
        assert!(a.mul_into(&a, &mut p).is_err());
    }

    /// A transpose into a buffer that held other numbers overwrites every
    /// entry (it is not zero-filled first), for tall, wide and empty shapes.
    #[test]
    fn transpose_overwrites_stale_entries() {
        for (r, c) in [(3, 5), (5, 3), (1, 4), (4, 1), (0, 3)] {
            let mut a = Mat::<20>::zeros(r, c).unwrap();
            for i in 0..r {
                for j in 0..c {
                    a.set(i, j, (10 * i + j) as f64);
                }
            }
            let mut t = Mat::<20>::from_rows(&[&[f64::NAN; 20]]).unwrap();
            a.transpose_into(&mut t).unwrap();
            assert_eq!((t.rows(), t.cols()), (c, r));
            for j in 0..c {
                for i in 0..r {
                    assert_eq!(t.get(j, i), (10 * i + j) as f64, "{r}x{c} ({j}, {i})");
                }
            }
        }
    }

    /// `dot_lanes` sums in the documented order: in sequence below
    /// LANES_FROM, from it in four partial sums (entry i into sum i mod 4).
    /// With a = (2^60, 1, 1, 1, -2^60, 1, 1, ...) and b = 1 the sequence
    /// loses the three ones after 2^60 (its ulp is 256) and gives n - 5,
    /// the partial sums cancel 2^60 in sum 0 first and give n - 2, exactly.
    #[test]
    fn dot_lanes_sums_in_its_documented_order() {
        let big = 2f64.powi(60);
        for n in [5, 9, LANES_FROM - 1, LANES_FROM, LANES_FROM + 3, 37] {
            let a: Vec<f64> = (0..n)
                .map(|i| match i {
                    0 => big,
                    4 => -big,
                    _ => 1.0,
                })
                .collect();
            let b = vec![1.0; n];
            let lost = if n < LANES_FROM { 5.0 } else { 2.0 };
            assert_eq!(dot_lanes(&a, &b), n as f64 - lost, "n = {n}");
            assert_eq!(dot_lanes(&b, &a), n as f64 - lost, "n = {n}");
        }
    }
}
