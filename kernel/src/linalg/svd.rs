//! Singular value decomposition by one-sided Jacobi rotations (Hestenes'
//! method), without allocation and without a reachable panic.
//!
//! Every rank, null space and pseudoinverse of the kernel (section 28.4,
//! (28.24)–(28.27), Table 28.4) comes from here, with the one rank tolerance
//! [`Settings::rank_tol`]: a singular value counts when it exceeds
//! `rank_tol * max(1, sigma_max)`.
//!
//! # Method
//!
//! For `A` (m x n, any shape) the columns of `A` are rotated in pairs,
//! `A <- A Q_ij`, `V <- V Q_ij`, until every pair of columns is orthogonal to
//! working precision. Then `A V = U S` with orthogonal columns: `sigma_k` is
//! the norm of column k and `u_k` its direction. `V` starts as the identity
//! and stays orthogonal, so it is the *full* n x n right factor even when
//! m < n: its trailing columns span the null space of a wide matrix such as
//! the grasp matrix G (n_nu x l). This is why the kernel uses the one-sided
//! method rather than bidiagonalisation: the null space comes out directly,
//! and the relative orthogonality test keeps small singular values accurate.
//!
//! The working copy of `A` is stored transposed (`ut`, n x m), so that every
//! column of `A` and of `V` is a contiguous row: a rotation is two slices
//! zipped together, with no index arithmetic that could go out of bounds.
//!
//! Before the sweeps, `A` is scaled by the power of two nearest its largest
//! entry (exact in floating point, so it costs no accuracy) and the singular
//! values are scaled back afterwards; input between 1e-300 and 1e300 neither
//! overflows nor underflows (in `f64`; in `f32`, between 1e-30 and 1e30).
//!
//! # Scalar
//!
//! The workspace is generic over the scalar [`Real`] (`f64` by default):
//! both tolerances below are multiples of `R::EPSILON`, so the `f64`
//! decomposition is bit-for-bit the one before the kernel was generic and
//! the `f32` one meets the same relative tests in single precision.
//!
//! # Bounded time
//!
//! At most [`MAX_SWEEPS`] sweeps of n (n - 1) / 2 rotations are done. Jacobi
//! methods converge quadratically once the columns are nearly orthogonal
//! (Demmel and Veselić, SIAM J. Matrix Anal. Appl. 13, 1992; Drmač 1997);
//! in practice 5–12 sweeps suffice for n <= 100, so 60 leaves a margin of
//! five. A run that reaches the limit is reported (`converged == false` in
//! [`Svd`]), never looped on; its factors are still orthogonal and its
//! reconstruction exact to rounding, only the columns of `U` may be less
//! orthogonal than the test below.

use super::real::{Real, scale_by_pow2};
use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::mat::{LANES_FROM, Mat, dot_lanes, put, swap_rows, two_rows};

mod factors;

/// Sweep limit of the Jacobi iteration (see the module documentation for why
/// it suffices).
pub const MAX_SWEEPS: usize = 60;

/// Orthogonality test of a column pair: the pair is left alone when
/// `|a_i . a_j| <= ORTHOGONALITY_EPS * m * ||a_i|| ||a_j||`, m the number of
/// rows. `m * eps` is the rounding error of an m-term dot product, so a
/// smaller threshold could never be met; a larger one would cost accuracy in
/// the left singular vectors. This is the `f64` value; a workspace over the
/// scalar `R` uses `R::EPSILON` (one epsilon of its own precision).
pub const ORTHOGONALITY_EPS: f64 = f64::EPSILON;

/// Columns whose norm is at most `NEGLIGIBLE_COLUMN * ||A||_F` are treated as
/// zero and not rotated further: they are rounding noise (a wide matrix has
/// at least n - m of them). Their singular values are at most
/// `eps * sqrt(rank) * sigma_max`, far below any rank threshold the kernel
/// uses (the default `rank_tol` is 1e-9); their `u_k` are unit vectors but
/// need not be orthogonal to the others. This is the `f64` value; a
/// workspace over the scalar `R` uses `R::EPSILON`.
pub const NEGLIGIBLE_COLUMN: f64 = f64::EPSILON;

/// [`ORTHOGONALITY_EPS`] and [`NEGLIGIBLE_COLUMN`] in the scalar `R`: one
/// epsilon of it (`f64::EPSILON` exactly for `f64`).
#[inline]
fn eps<R: Real>() -> R {
    R::EPSILON
}

/// Summary of one decomposition (the factors stay in the [`SvdWorkspace`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Svd<R: Real = f64> {
    /// m, rows of A.
    pub rows: usize,
    /// n, columns of A (and the number of singular values reported).
    pub cols: usize,
    /// Numerical rank: singular values above `rank_tol * max(1, sigma_max)`.
    pub rank: usize,
    /// Largest singular value (0 for an empty or zero matrix).
    pub sigma_max: R,
    /// A singular value lies within the verdict band of the rank threshold
    /// ([`Real::in_band`]): the rank is not resolved at this precision
    /// (never for `f64`).
    pub marginal: bool,
    /// Sweeps performed, the last one being the sweep that found every pair
    /// orthogonal when `converged`.
    pub sweeps: usize,
    /// True when a sweep found every column pair orthogonal within the sweep
    /// limit.
    pub converged: bool,
}

impl<R: Real> Svd<R> {
    /// Nullity n - rank: the dimension of N(A).
    pub fn nullity(&self) -> usize {
        self.cols.saturating_sub(self.rank)
    }

    const EMPTY: Svd<R> = Svd {
        rows: 0,
        cols: 0,
        rank: 0,
        sigma_max: R::ZERO,
        marginal: false,
        sweeps: 0,
        converged: true,
    };

    /// A workspace's summary before its first decomposition: all-zero
    /// bytes (`converged` false: nothing was decomposed), so an empty
    /// workspace can land in `.bss`.
    const UNSET: Svd<R> = Svd {
        converged: false,
        ..Svd::EMPTY
    };
}

/// What a decomposition keeps, for callers inside the kernel that need less
/// than the full factorisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Factors {
    /// Accumulate V (the n x n right factor). Without it a sweep costs
    /// `m / (m + n)` as much and V is left 0 x 0.
    pub v: bool,
    /// Floor under sigma_max in the rank rule: a singular value counts when
    /// it exceeds `rank_tol * max(1, sigma_max, sigma_floor)`. 0 gives the
    /// kernel's rule on this matrix alone; a caller decomposing a restriction
    /// `A Q` (Q with orthonormal columns) passes sigma_max(A), so the rule is
    /// measured against the scale of A.
    pub sigma_floor: f64,
}

impl Factors {
    /// U, S and V; the rank rule on the matrix itself.
    pub const WITH_V: Factors = Factors {
        v: true,
        sigma_floor: 0.0,
    };
    /// U and S only; the rank rule on the matrix itself.
    pub const WITHOUT_V: Factors = Factors {
        v: false,
        sigma_floor: 0.0,
    };
}

/// Caller-owned buffers of the SVD `A = U S V^T` of an m x n matrix A:
/// `N` entries for U (thin, n x m), `V` for V (n x n) and `S` for the n
/// singular values; `SvdWorkspace<N>` gives every factor `N`.
///
/// Needs `n * m <= N`, `n * n <= V` (checked even when V is not kept) and
/// `n <= S`. After [`SvdWorkspace::compute`]:
/// - `U` is m x n (thin): column k is `A v_k / sigma_k` when `sigma_k > 0`,
///   and zero when `sigma_k == 0`. Columns `k < rank` are orthonormal.
///   (For m < n, at most m of the n singular values are non-zero.)
/// - `S` holds n singular values, in descending order.
/// - `V` is the full n x n orthogonal matrix; columns `rank..n` are an
///   orthonormal basis of N(A).
///
/// `const fn new`, so a controller can keep one in a `static`. The scalar is
/// `R` (`f64` unless chosen: `SvdWorkspace<N, N, N, f32>`).
#[derive(Debug, Clone)]
pub struct SvdWorkspace<const N: usize, const V: usize = N, const S: usize = N, R: Real = f64> {
    /// U^T, n x m: row k is the left singular vector u_k.
    ut: Mat<N, R>,
    /// V^T, n x n: row k is the right singular vector v_k.
    vt: Mat<V, R>,
    /// 1 x n: the singular values, descending.
    s: Mat<S, R>,
    info: Svd<R>,
    /// MAX_SWEEPS minus the sweep limit (0: the limit is MAX_SWEEPS), so an
    /// empty workspace is all-zero bytes.
    sweeps_below_max: usize,
}

impl<const N: usize, const V: usize, const S: usize, R: Real> Default for SvdWorkspace<N, V, S, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const V: usize, const S: usize, R: Real> SvdWorkspace<N, V, S, R> {
    /// Empty buffers; the sweep limit is [`MAX_SWEEPS`].
    pub const fn new() -> Self {
        Self {
            ut: Mat::new(),
            vt: Mat::new(),
            s: Mat::new(),
            info: Svd::UNSET,
            sweeps_below_max: 0,
        }
    }

    /// Lowers the sweep limit (clamped to `0..=MAX_SWEEPS`), for tests of the
    /// limit and for callers that must bound time more tightly.
    pub fn set_max_sweeps(&mut self, sweeps: usize) {
        self.sweeps_below_max = MAX_SWEEPS - sweeps.min(MAX_SWEEPS);
    }

    /// SVD of `a` (m x n). Errors: [`Error::BadSetting`] for a bad
    /// `rank_tol`, [`Error::Capacity`] when `n * m` exceeds `N`, `n * n`
    /// exceeds `V` or `n` exceeds `S`,
    /// [`Error::NonFinite`] (at `Place::Matrix { name: 'A', .. }`) for a NaN
    /// or infinite entry.
    pub fn compute<const M: usize>(
        &mut self,
        a: &Mat<M, R>,
        settings: &Settings,
    ) -> Result<Svd<R>, Error> {
        self.compute_columns(a.rows(), a.cols(), 'A', settings, |k, col| {
            for (i, x) in col.iter_mut().enumerate() {
                *x = a.get(i, k);
            }
        })
    }

    /// SVD of `a^T` (n x m for `a` m x n), without forming the transpose.
    /// Non-finite entries are reported at their place in `a`.
    pub fn compute_transpose<const M: usize>(
        &mut self,
        a: &Mat<M, R>,
        settings: &Settings,
    ) -> Result<Svd<R>, Error> {
        let r = self.compute_columns(a.cols(), a.rows(), 'A', settings, |k, col| {
            for (x, &v) in col.iter_mut().zip(a.row(k)) {
                *x = v;
            }
        });
        match r {
            Err(Error::NonFinite {
                place: Place::Matrix { name, row, col },
                field,
            }) => Err(Error::NonFinite {
                place: Place::Matrix {
                    name,
                    row: col,
                    col: row,
                },
                field,
            }),
            other => other,
        }
    }

    /// SVD of the m x n matrix whose column k is written by `fill(k, col)`
    /// (`col` has m entries, zeroed). This builds stacked or product matrices
    /// without a buffer of their own. `name` labels a non-finite entry in
    /// the error. Errors as [`SvdWorkspace::compute`].
    pub fn compute_columns<F>(
        &mut self,
        m: usize,
        n: usize,
        name: char,
        settings: &Settings,
        fill: F,
    ) -> Result<Svd<R>, Error>
    where
        F: FnMut(usize, &mut [R]),
    {
        self.decompose(m, n, name, settings, Factors::WITH_V, fill)
    }

    /// [`compute_columns`](Self::compute_columns) with the choices of
    /// [`Factors`]: without accumulating V (then V is 0 x 0 and
    /// [`trailing_v_into`](Self::trailing_v_into) is an error), and with a
    /// floor under the sigma_max of the rank rule.
    /// Only the column fill is generic over `fill`: the decomposition
    /// ([`decompose_filled`](Self::decompose_filled)) is compiled once.
    pub(crate) fn decompose<F>(
        &mut self,
        m: usize,
        n: usize,
        name: char,
        settings: &Settings,
        factors: Factors,
        mut fill: F,
    ) -> Result<Svd<R>, Error>
    where
        F: FnMut(usize, &mut [R]),
    {
        settings.validate()?;
        self.info = Svd::EMPTY;
        self.shape_for(m, n, factors)?;
        for k in 0..n {
            fill(k, self.ut.row_mut(k));
        }
        self.decompose_filled(m, n, name, settings, factors)
    }

    /// Shapes U^T (n x m, zeroed), sigma and V^T for an m x n decomposition.
    fn shape_for(&mut self, m: usize, n: usize, factors: Factors) -> Result<(), Error> {
        if factors.v {
            self.vt.reshape(n, n)?;
        } else {
            // Checked as if V were kept, so the capacity contract (n * n <= V)
            // does not depend on the choice.
            if n.saturating_mul(n) > V {
                self.vt.reshape(n, n)?;
            }
            self.vt.reshape(0, 0)?;
        }
        self.ut.reshape(n, m)?;
        self.s.reshape(1, n)
    }

    /// The decomposition of the m x n matrix whose columns are the rows of
    /// U^T, filled by [`decompose`](Self::decompose) (settings validated);
    /// never inlined: one copy per workspace size, not one per closure.
    #[inline(never)]
    fn decompose_filled(
        &mut self,
        m: usize,
        n: usize,
        name: char,
        settings: &Settings,
        factors: Factors,
    ) -> Result<Svd<R>, Error> {
        if let Some((k, i)) = self.ut.first_non_finite() {
            self.ut.reshape(0, 0)?;
            self.vt.reshape(0, 0)?;
            self.s.reshape(0, 0)?;
            return Err(Error::NonFinite {
                place: Place::Matrix {
                    name,
                    row: i,
                    col: k,
                },
                field: Field::Entry,
            });
        }

        // Exact power-of-two scaling: largest entry in [0.5, 1).
        let amax = self.ut.max_abs();
        let exp = if amax > R::ZERO { amax.frexp().1 } else { 0 };
        if exp != 0 {
            // By the factor 2^-exp only where it is a normal number: for a
            // subnormal amax it would overflow to inf (and 0 * inf is NaN),
            // so then entry by entry (`scale_by_pow2`).
            scale_by_pow2(self.ut.as_mut_slice(), -exp);
        }
        if factors.v {
            for k in 0..n {
                self.vt.set(k, k, R::ONE);
            }
        }

        let (sweeps, converged) = self.sweep(m, n);
        self.sort_and_normalise(n);
        if exp != 0 {
            scale_by_pow2(self.s.as_mut_slice(), exp);
        }

        let sigma_max = self.s.get(0, 0);
        let threshold = R::from_f64(settings.rank_tol)
            * sigma_max.max(R::from_f64(factors.sigma_floor)).max(R::ONE);
        let rank = self.sigma().iter().filter(|&&s| s > threshold).count();
        let marginal = self.sigma().iter().any(|&s| R::in_band(s, threshold));
        self.info = Svd {
            rows: m,
            cols: n,
            rank,
            sigma_max,
            marginal,
            sweeps,
            converged,
        };
        Ok(self.info)
    }

    /// The one-sided Jacobi sweeps on the rows of U^T (and V^T when kept)
    /// until no pair needs a rotation or the sweep limit: `(sweeps,
    /// converged)`.
    ///
    /// The squared norm of every column is kept in the sigma buffer (free
    /// until [`sort_and_normalise`](Self::sort_and_normalise)) and
    /// recomputed only when a rotation changes the column, so a visit
    /// computes only the pair's product. The norms are summed over the same
    /// entries in the same order as when each visit summed all three, so
    /// every test and rotation is bit for bit the one of that method.
    fn sweep(&mut self, m: usize, n: usize) -> (usize, bool) {
        let frob2 = dot_lanes(self.ut.as_slice(), self.ut.as_slice());
        let floor = eps::<R>() * eps::<R>() * frob2;
        let tol = eps::<R>() * R::from_f64(m.max(1) as f64);
        let tol2 = tol * tol;
        let (ut, vt) = (&mut self.ut, &mut self.vt);
        let norms = self.s.as_mut_slice();
        for (k, a) in norms.iter_mut().enumerate() {
            *a = sq_norm(ut.row(k));
        }
        let mut sweeps = 0;
        let mut converged = n < 2;
        let max_sweeps = MAX_SWEEPS.saturating_sub(self.sweeps_below_max);
        while !converged && sweeps < max_sweeps {
            sweeps += 1;
            let mut rotated = false;
            for i in 0..n {
                for j in (i + 1)..n {
                    let (Some(&alpha), Some(&beta)) = (norms.get(i), norms.get(j)) else {
                        continue;
                    };
                    let Some((a, b)) = two_rows(ut, i, j) else {
                        continue;
                    };
                    let Some((c, s)) = pair_rotation(a, b, (alpha, beta), tol2, floor) else {
                        continue;
                    };
                    let (na, nb) = rotate_with_norms(a, b, c, s);
                    put(norms, i, na);
                    put(norms, j, nb);
                    // A no-op when V is not kept (0 x 0).
                    if let Some((vi, vj)) = two_rows(vt, i, j) {
                        rotate(vi, vj, c, s);
                    }
                    rotated = true;
                }
            }
            converged = !rotated;
        }
        (sweeps, converged)
    }

    /// The singular values from the row norms of U^T (scaled), sorted
    /// descending with U and V, and U's rows normalised.
    fn sort_and_normalise(&mut self, n: usize) {
        for (k, s) in self.s.as_mut_slice().iter_mut().enumerate() {
            let r = self.ut.row(k);
            *s = dot_lanes(r, r).sqrt();
        }
        for k in 0..n {
            let mut best = k;
            let mut best_val = self.s.get(0, k);
            for p in (k + 1)..n {
                let v = self.s.get(0, p);
                if v > best_val {
                    best = p;
                    best_val = v;
                }
            }
            if best != k {
                let sk = self.s.get(0, k);
                self.s.set(0, k, best_val);
                self.s.set(0, best, sk);
                swap_rows(&mut self.ut, k, best);
                swap_rows(&mut self.vt, k, best);
            }
        }
        for k in 0..n {
            let s = self.s.get(0, k);
            if s > R::ZERO {
                for x in self.ut.row_mut(k) {
                    *x /= s;
                }
            }
        }
    }
}

/// The rotation (c, s) that makes columns `a` and `b` of the working matrix
/// orthogonal, `None` when they already are or one is negligible.
/// `(alpha, beta)` are the columns' squared norms ([`sq_norm`]). `tol2` is
/// the square of the orthogonality threshold: the pair is left alone when
/// `gamma^2 <= tol2 * alpha * beta`, the same test as `|gamma| <= tol
/// sqrt(alpha) sqrt(beta)` without the two square roots (no overflow or
/// underflow: the entries are scaled into [0.5, 1) and both norms exceed
/// the negligible-column floor).
#[inline]
fn pair_rotation<R: Real>(
    a: &[R],
    b: &[R],
    (alpha, beta): (R, R),
    tol2: R,
    floor: R,
) -> Option<(R, R)> {
    if alpha <= floor || beta <= floor {
        return None;
    }
    let gamma = pair_dot(a, b);
    if gamma * gamma <= tol2 * alpha * beta {
        return None;
    }
    // Zero the off-diagonal of [[alpha, gamma], [gamma, beta]]: t is the
    // smaller root of t^2 + 2 zeta t - 1 = 0 (|t| <= 1, an inner rotation).
    // |zeta| < sqrt(max(alpha, beta) / min(alpha, beta)) / (2 tol) <=
    // 1 / (2 tol eps) ~ 1e31 in f64, 1e13 in f32 (both norms above the
    // floor, the test above), far below the overflow of zeta^2; the guard
    // ([`Real::SQUARE_SAFE`]) is kept for safety.
    let one = R::ONE;
    let zeta = (beta - alpha) / ((one + one) * gamma);
    let sign = if zeta >= R::ZERO { one } else { -one };
    let az = zeta.abs();
    let root = if az < R::SQUARE_SAFE {
        (one + zeta * zeta).sqrt()
    } else {
        az
    };
    let t = sign / (az + root);
    let c = one / (one + t * t).sqrt();
    Some((c, c * t))
}

/// The squared norm `a . a` of a column, summed as [`pair_dot`] sums.
#[inline]
fn sq_norm<R: Real>(a: &[R]) -> R {
    pair_dot(a, a)
}

/// `a . b` over two columns (equal lengths): from [`LANES_FROM`] entries
/// in four interleaved partial sums, as [`crate::mat::dot_lanes`] (a fixed
/// order, the same numbers on every run), in order from +0 below it.
#[inline]
fn pair_dot<R: Real>(a: &[R], b: &[R]) -> R {
    if a.len().min(b.len()) >= LANES_FROM {
        return dot_lanes(a, b);
    }
    let mut sum = R::ZERO;
    for (&x, &y) in a.iter().zip(b.iter()) {
        sum += x * y;
    }
    sum
}

/// [`rotate`] of two columns of the working matrix (equal lengths),
/// returning their new squared norms as [`sq_norm`] sums them: in order
/// from +0 in the rotation's own loop below [`LANES_FROM`] entries, else
/// by [`sq_norm`] after it.
#[inline]
fn rotate_with_norms<R: Real>(x: &mut [R], y: &mut [R], c: R, s: R) -> (R, R) {
    if x.len().min(y.len()) >= LANES_FROM {
        rotate(x, y, c, s);
        return (sq_norm(x), sq_norm(y));
    }
    let (mut nx, mut ny) = (R::ZERO, R::ZERO);
    for (p, q) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*p, *q);
        let (u, v) = (c * a - s * b, s * a + c * b);
        *p = u;
        *q = v;
        nx += u * u;
        ny += v * v;
    }
    (nx, ny)
}

/// `(x, y) <- (c x - s y, s x + c y)`.
#[inline]
fn rotate<R: Real>(x: &mut [R], y: &mut [R], c: R, s: R) {
    for (p, q) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*p, *q);
        *p = c * a - s * b;
        *q = s * a + c * b;
    }
}
