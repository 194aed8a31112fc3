//! Units: the system measured in its characteristic length (see
//! [`analyze`](super::analyze()), "Units"), and the bases mapped back.

use crate::error::Error;
use crate::linalg::gram_schmidt::orthonormalise_block;
use crate::linalg::real::Real;
use crate::mat::Mat;
use crate::system::System;

/// The factors that measure the system's lengths in units of its
/// characteristic length L (see [`analyze`](super::analyze()), "Units") into `scale` (one
/// row: n_nu wrench-row factors, l contact-component factors, n_q joint
/// factors). With f = 2^k, L f in [1/2, 1): moment rows of G times f,
/// torsion components times 1 / f, prismatic joints times 1 / f. Returns
/// f ([`System::length_factor`]; 1: nothing is scaled).
pub(super) fn equilibrate<const C: usize, const N: usize, const K: usize, R: Real>(
    sys: &System<C, N, R>,
    scale: &mut Mat<K, R>,
) -> Result<R, Error> {
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    scale.reshape(1, n_nu + l + n_q)?;
    let out = scale.row_mut(0);
    for x in out.iter_mut() {
        *x = R::ONE;
    }
    let f = sys.length_factor();
    if f == R::ONE {
        return Ok(f);
    }
    for a in (0..n_nu).filter(|&a| sys.is_moment_row(a)) {
        put_at(out, a, f);
    }
    for b in sys.blocks() {
        if b.model == crate::contact::ContactModel::SF && b.len == 4 {
            put_at(out, n_nu + b.offset + 3, R::ONE / f);
        }
    }
    for q in 0..n_q {
        if sys.joint_is_prismatic(q) {
            put_at(out, n_nu + l + q, R::ONE / f);
        }
    }
    Ok(f)
}

#[inline]
pub(super) fn at_or_1<R: Real>(s: &[R], i: usize) -> R {
    s.get(i).copied().unwrap_or(R::ONE)
}

#[inline]
fn put_at<R: Real>(s: &mut [R], i: usize, v: R) {
    if let Some(x) = s.get_mut(i) {
        *x = v;
    }
}

/// Scales each row of `m`, then each column, by the power of 2 that brings
/// its largest |entry| into [1/2, 1) (zero rows and columns stay).
pub(super) fn equilibrate_rows_then_cols<const W: usize, R: Real>(m: &mut Mat<W, R>) {
    for a in 0..m.rows() {
        let row = m.row_mut(a);
        let amax = row.iter().fold(R::ZERO, |x, v| x.max((*v).abs()));
        if let Some(f) = crate::mat::pow2_into(amax, (0, 0)) {
            for x in row.iter_mut() {
                *x *= f;
            }
        }
    }
    for q in 0..m.cols() {
        let amax = (0..m.rows()).fold(R::ZERO, |x, a| x.max((m.get(a, q)).abs()));
        if let Some(f) = crate::mat::pow2_into(amax, (0, 0)) {
            for a in 0..m.rows() {
                let v = m.get(a, q);
                m.set(a, q, v * f);
            }
        }
    }
}

/// Maps a basis from the equilibrated coordinates back to the system's:
/// row i of `basis` times `factors[i]` (1 past them), then its columns
/// orthonormalised again by [`orthonormalise_block`] (each column is first
/// divided by its largest entry, so factors up to 2^1000 cannot overflow
/// the norms). The map is diagonal and invertible, so the columns stay
/// independent and span exactly the mapped subspace. Uses `scratch` for
/// the transposed basis.
pub(super) fn unscale_basis<const B: usize, const X: usize, R: Real>(
    basis: &mut Mat<B, R>,
    factors: &[R],
    scratch: &mut Mat<X, R>,
) -> Result<(), Error> {
    basis.transpose_into(scratch)?;
    unscale_columns(scratch, factors);
    scratch.transpose_into(basis)
}

/// [`unscale_basis`] on the transposed basis (one instance for every
/// basis: the factors are data, not a closure per basis).
fn unscale_columns<const X: usize, R: Real>(scratch: &mut Mat<X, R>, factors: &[R]) {
    let k = scratch.rows();
    for c in 0..k {
        let cur = scratch.row_mut(c);
        for (i, x) in cur.iter_mut().enumerate() {
            *x *= at_or_1(factors, i);
        }
        let m = cur.iter().fold(R::ZERO, |a, &x| a.max(x.abs()));
        if m > R::ZERO {
            for x in cur.iter_mut() {
                *x /= m;
            }
        }
    }
    // Independent columns: a tolerance of 0 drops none.
    orthonormalise_block(scratch, 0, k, R::ZERO);
}

/// The factors of the equilibrated G' = R G D and J' = D J Q (see "Units";
/// 1 when nothing is scaled: then every product is exact), from the one-row
/// factor matrix [`equilibrate`] wrote.
#[derive(Clone, Copy)]
pub(super) struct Units<'a, R: Real> {
    /// The factor line.
    pub sc: &'a [R],
    /// Wrench rows.
    pub n_nu: usize,
    /// Contact components.
    pub l: usize,
    /// The length factor f.
    pub f: R,
}

impl<'a, R: Real> Units<'a, R> {
    /// The factors from line `o` on: R's from 0, D's from n_nu, Q's from
    /// n_nu + l (read with [`at_or_1`], as [`Scaled`] reads them).
    pub(super) fn from(&self, o: usize) -> &'a [R] {
        self.sc.get(o..).unwrap_or(&[])
    }
    /// Whether anything is scaled: f != 1 (with f = 1 every factor is 1).
    pub(super) fn scaled(&self) -> bool {
        self.f != R::ONE
    }
    /// The factors a [`Scaled`] reads: none when nothing is scaled
    /// ([`scaled`](Self::scaled)).
    pub(super) fn factors(&self) -> &'a [R] {
        if self.scaled() { self.sc } else { &[] }
    }
    /// G' = R G D.
    pub(super) fn g<'m, const N: usize>(&self, g: &'m Mat<N, R>) -> Scaled<'m, N, R>
    where
        'a: 'm,
    {
        Scaled {
            m: g,
            sc: self.factors(),
            rows_from: 0,
            cols_from: self.n_nu,
            gain: R::ONE,
        }
    }
    /// J' = f D J Q: the factor f (a power of 2) makes its translational
    /// entries dimensionless too, so that the rank rule's max(1, sigma_max)
    /// sees J' at its true size.
    pub(super) fn j<'m, const N: usize>(&self, j: &'m Mat<N, R>) -> Scaled<'m, N, R>
    where
        'a: 'm,
    {
        Scaled {
            m: j,
            sc: self.factors(),
            rows_from: self.n_nu,
            cols_from: self.n_nu + self.l,
            gain: self.f,
        }
    }
}

/// An equilibrated matrix, G' or J' ([`Units`]): entry (r, c) is
/// (gain a_r) M[r, c] b_c, with a and b the units' factors from lines
/// `rows_from` and `cols_from` on (read with [`at_or_1`]); M's own entry
/// when `sc` is empty (nothing scaled: the products by 1 are exact, so
/// skipping them changes no bit). Data rather
/// than a closure, so that G' and J' share one instance of the
/// decompositions that read them.
#[derive(Clone, Copy)]
pub(super) struct Scaled<'a, const N: usize, R: Real> {
    m: &'a Mat<N, R>,
    sc: &'a [R],
    rows_from: usize,
    cols_from: usize,
    gain: R,
}

impl<const N: usize, R: Real> Scaled<'_, N, R> {
    #[inline]
    pub(super) fn entry(&self, r: usize, c: usize) -> R {
        if self.sc.is_empty() {
            return self.m.get(r, c);
        }
        self.gain
            * at_or_1(self.sc, self.rows_from + r)
            * self.m.get(r, c)
            * at_or_1(self.sc, self.cols_from + c)
    }
}
