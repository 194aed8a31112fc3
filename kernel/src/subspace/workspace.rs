//! The buffers of the subspace analysis, each sized by what its stage needs:
//! the null-space bases, which outlive [`analyze`](super::analyze()) (the
//! front door keeps them for [`crate::Analyzer::bases`]), and the working
//! buffers (SVD, scratch, units scale), which are free again when it returns
//! and which the analyzer shares with the Form Closure Test's SVD of G_n.

use crate::error::{Error, Item};
use crate::linalg::real::Real;
use crate::mat::Mat;
use crate::svd::SvdWorkspace;

/// Entries of the basis of N(G^T): n_nu x dim N(G^T), at most 6 x 6.
pub const GT_ENTRIES: usize = 36;

const fn max(a: usize, b: usize) -> usize {
    if a > b { a } else { b }
}

const fn min(a: usize, b: usize) -> usize {
    if a < b { a } else { b }
}

const fn sq(a: usize) -> usize {
    a.saturating_mul(a)
}

/// Entries of each buffer of a subspace workspace (see [`Sizes::analysis`]
/// and [`Sizes::solves`] for what each one holds).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sizes {
    /// N(G), N(J^T) and N(G) ∩ N(J^T): l x (at most l) each, l^2.
    pub bases_l: usize,
    /// N(J): n_q x (at most n_q), n_q^2.
    pub bases_q: usize,
    /// Scratch: the m x m complement of [`SvdWorkspace`]'s left singular
    /// vectors in R^m (m = l, n_nu or n_q), a basis's transpose, the product
    /// GJ (n_nu x n_q), the null vectors of the intersection (at most l x l):
    /// max(l, n_q, n_nu)^2.
    pub scratch: usize,
    /// U of the SVD (n x m for an m x n decomposition).
    pub svd_u: usize,
    /// V of the SVD (n x n).
    pub svd_v: usize,
    /// The singular values (n) and the units scale (n_nu + l + n_q): both
    /// n_nu + l + n_q.
    pub small: usize,
}

impl Sizes {
    /// What [`analyze`](super::analyze()) needs for a system with `n_nu`, `l`,
    /// `n_q`. Its decompositions (see there), each of the orientation with
    /// fewer columns: G (U: n_nu l; V: min(n_nu, l)^2), J (U: l n_q; V:
    /// min(l, n_q)^2), GJ (U: n_nu n_q; V checked as min(n_nu, n_q)^2) and
    /// the restriction of one side to the other's null space, an
    /// r x k matrix with r = n_nu or n_q and k <= l (U: r k <= r l; V:
    /// min(r, k)^2 <= min(r, l)^2).
    pub const fn analysis(n_nu: usize, l: usize, n_q: usize) -> Sizes {
        let widest = max(max(min(n_nu, l), min(l, n_q)), min(n_nu, n_q));
        Sizes {
            bases_l: sq(l),
            bases_q: sq(n_q),
            scratch: sq(max(max(l, n_q), n_nu)),
            svd_u: max(
                max(n_nu.saturating_mul(l), l.saturating_mul(n_q)),
                n_nu.saturating_mul(n_q),
            ),
            svd_v: sq(widest),
            small: n_nu.saturating_add(l).saturating_add(n_q),
        }
    }

    /// What [`analyze`](super::analyze()) and the least-norm solves
    /// (28.24)–(28.27) need: the solves decompose G (n_nu x l) and J^T
    /// (n_q x l) with their full l x l factor V, whose trailing columns are
    /// N(G) and N(J^T), so V takes max(l, n_q, n_nu)^2 entries.
    pub const fn solves(n_nu: usize, l: usize, n_q: usize) -> Sizes {
        let a = Sizes::analysis(n_nu, l, n_q);
        Sizes {
            svd_v: max(a.svd_v, a.scratch),
            ..a
        }
    }

    /// The largest entry: the `W` of a [`SubspaceWorkspace<W>`] with every
    /// buffer alike.
    pub const fn largest(&self) -> usize {
        max(
            max(
                max(self.bases_l, self.bases_q),
                max(self.scratch, self.svd_u),
            ),
            max(self.svd_v, self.small),
        )
    }

    /// Each entry the larger of the two.
    pub const fn join(self, o: Sizes) -> Sizes {
        Sizes {
            bases_l: max(self.bases_l, o.bases_l),
            bases_q: max(self.bases_q, o.bases_q),
            scratch: max(self.scratch, o.scratch),
            svd_u: max(self.svd_u, o.svd_u),
            svd_v: max(self.svd_v, o.svd_v),
            small: max(self.small, o.small),
        }
    }

    /// `Ok` when every entry of `self` (needed) fits `capacity`; otherwise
    /// [`Error::Capacity`] of [`Item::MatrixEntries`] for the first buffer
    /// that does not (in the order of the fields).
    pub fn fits(&self, capacity: &Sizes) -> Result<(), Error> {
        let pairs = [
            (self.bases_l, capacity.bases_l),
            (self.bases_q, capacity.bases_q),
            (self.scratch, capacity.scratch),
            (self.svd_u, capacity.svd_u),
            (self.svd_v, capacity.svd_v),
            (self.small, capacity.small),
        ];
        match pairs.into_iter().find(|&(needed, cap)| needed > cap) {
            Some((needed, capacity)) => Err(Error::Capacity {
                item: Item::MatrixEntries,
                needed,
                capacity,
            }),
            None => Ok(()),
        }
    }
}

/// The null-space bases of the last [`analyze`](super::analyze()): `L2`
/// entries for N(G), N(J^T) and N(G) ∩ N(J^T), `Q2` for N(J),
/// [`GT_ENTRIES`] for N(G^T).
#[derive(Debug, Clone)]
pub struct SubspaceBases<const L2: usize, const Q2: usize, R: Real = f64> {
    pub(super) null_j: Mat<Q2, R>,
    pub(super) null_gt: Mat<GT_ENTRIES, R>,
    pub(super) null_g: Mat<L2, R>,
    pub(super) null_jt: Mat<L2, R>,
    pub(super) null_g_jt: Mat<L2, R>,
}

impl<const L2: usize, const Q2: usize, R: Real> Default for SubspaceBases<L2, Q2, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const L2: usize, const Q2: usize, R: Real> SubspaceBases<L2, Q2, R> {
    /// Empty bases; `const`, all-zero bytes.
    pub const fn new() -> Self {
        Self {
            null_j: Mat::new(),
            null_gt: Mat::new(),
            null_g: Mat::new(),
            null_jt: Mat::new(),
            null_g_jt: Mat::new(),
        }
    }

    /// Orthonormal basis of N(J) (n_q x nullity): internal hand velocities,
    /// the alpha term of (28.24).
    pub fn null_j(&self) -> &Mat<Q2, R> {
        &self.null_j
    }
    /// Orthonormal basis of N(G^T) (n_nu x nullity): internal object twists,
    /// the beta term of (28.25).
    pub fn null_gt(&self) -> &Mat<GT_ENTRIES, R> {
        &self.null_gt
    }
    /// Orthonormal basis of N(G) (l x nullity): internal object forces, the
    /// gamma term of (28.26).
    pub fn null_g(&self) -> &Mat<L2, R> {
        &self.null_g
    }
    /// Orthonormal basis of N(J^T) (l x nullity): internal hand forces, the
    /// eta term of (28.27).
    pub fn null_jt(&self) -> &Mat<L2, R> {
        &self.null_jt
    }
    /// Orthonormal basis of N(G) ∩ N(J^T) (l x nullity), the null space of
    /// the stacked [G; J^T], computed as N_JT null(G N_JT) or
    /// N_G null(J^T N_G) (see [`analyze`](super::analyze())): hyperstatic
    /// forces (Definition 5).
    pub fn null_g_jt(&self) -> &Mat<L2, R> {
        &self.null_g_jt
    }
}

/// The working buffers of [`analyze`](super::analyze()) and the least-norm
/// solves: the SVD (`U` entries for U, `V` for V, `K` for the singular
/// values), `X` entries of scratch and `K` for the units scale. Nothing in
/// them is needed once a call returns.
#[derive(Debug, Clone)]
pub struct SubspaceScratch<
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real = f64,
> {
    pub(crate) svd: SvdWorkspace<U, V, K, R>,
    /// Rows of a complement basis before they are transposed, GJ, the null
    /// vectors of the intersection.
    pub(super) scratch: Mat<X, R>,
    /// The units equilibration of [`analyze`](super::analyze()): one row, the
    /// factors of the n_nu wrench rows, then the l contact components, then
    /// the n_q joints.
    pub(super) scale: Mat<K, R>,
}

impl<const X: usize, const U: usize, const V: usize, const K: usize, R: Real>
    SubspaceScratch<X, U, V, K, R>
{
    /// The scratch buffer as `len` free entries (fewer when it holds
    /// fewer), for a stage after the analysis that needs room for a vector.
    pub(crate) fn spare(&mut self, len: usize) -> &mut [R] {
        if self.scratch.reshape(1, len.min(X)).is_err() {
            return &mut [];
        }
        self.scratch.as_mut_slice()
    }
}

impl<const X: usize, const U: usize, const V: usize, const K: usize, R: Real> Default
    for SubspaceScratch<X, U, V, K, R>
{
    fn default() -> Self {
        Self::new()
    }
}

impl<const X: usize, const U: usize, const V: usize, const K: usize, R: Real>
    SubspaceScratch<X, U, V, K, R>
{
    /// Empty buffers; `const`, all-zero bytes.
    pub const fn new() -> Self {
        Self {
            svd: SvdWorkspace::new(),
            scratch: Mat::new(),
            scale: Mat::new(),
        }
    }

    /// The SVD buffers of the last decomposition.
    pub fn svd(&self) -> &SvdWorkspace<U, V, K, R> {
        &self.svd
    }
}

/// Caller-owned buffers for [`analyze`](super::analyze()) and the least-norm
/// solves: the bases ([`SubspaceBases`]) and the working buffers
/// ([`SubspaceScratch`]). `SubspaceWorkspace<W>` gives every buffer `W`
/// entries (see [`required_entries`](super::required_entries));
/// [`CapsWorkspace`](super::CapsWorkspace) is sized buffer by buffer for
/// the shipped capacity ([`Sizes::solves`]). Keep it in a `static` or a
/// box, not on a small stack.
#[derive(Debug, Clone)]
pub struct SubspaceWorkspace<
    const W: usize,
    const Q2: usize = W,
    const X: usize = W,
    const U: usize = W,
    const V: usize = W,
    const K: usize = W,
    R: Real = f64,
> {
    pub(super) bases: SubspaceBases<W, Q2, R>,
    pub(super) work: SubspaceScratch<X, U, V, K, R>,
}

impl<
    const W: usize,
    const Q2: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real,
> Default for SubspaceWorkspace<W, Q2, X, U, V, K, R>
{
    fn default() -> Self {
        Self::new()
    }
}

impl<
    const W: usize,
    const Q2: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real,
> SubspaceWorkspace<W, Q2, X, U, V, K, R>
{
    /// Empty buffers; `const`, so it can initialise a `static`.
    pub const fn new() -> Self {
        Self {
            bases: SubspaceBases::new(),
            work: SubspaceScratch::new(),
        }
    }

    /// The bases of the last analysis.
    pub fn bases(&self) -> &SubspaceBases<W, Q2, R> {
        &self.bases
    }
    /// See [`SubspaceBases::null_j`].
    pub fn null_j(&self) -> &Mat<Q2, R> {
        self.bases.null_j()
    }
    /// See [`SubspaceBases::null_gt`].
    pub fn null_gt(&self) -> &Mat<GT_ENTRIES, R> {
        self.bases.null_gt()
    }
    /// See [`SubspaceBases::null_g`].
    pub fn null_g(&self) -> &Mat<W, R> {
        self.bases.null_g()
    }
    /// See [`SubspaceBases::null_jt`].
    pub fn null_jt(&self) -> &Mat<W, R> {
        self.bases.null_jt()
    }
    /// See [`SubspaceBases::null_g_jt`].
    pub fn null_g_jt(&self) -> &Mat<W, R> {
        self.bases.null_g_jt()
    }
    /// The SVD buffers of the last decomposition (G N_JT, J^T N_G or a
    /// transpose after [`analyze`](super::analyze()), see there; V may be
    /// absent).
    pub fn svd(&self) -> &SvdWorkspace<U, V, K, R> {
        self.work.svd()
    }
}

/// The capacities of `bases` and `work` as [`Sizes`].
pub(super) const fn capacity<
    const L2: usize,
    const Q2: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real,
>(
    _bases: &SubspaceBases<L2, Q2, R>,
    _work: &SubspaceScratch<X, U, V, K, R>,
) -> Sizes {
    Sizes {
        bases_l: L2,
        bases_q: Q2,
        scratch: X,
        svd_u: U,
        svd_v: V,
        small: K,
    }
}
