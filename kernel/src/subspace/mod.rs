//! The subspaces of a grasping system (section 28.4, Fig. 28.3): ranks of G,
//! J and GJ; orthonormal bases of N(J), N(G^T), N(G), N(J^T) and
//! N(G) ∩ N(J^T); the five grasp classes (Definitions 1–5, Table 28.4); the
//! desirable properties of Table 28.5; and the least-norm solutions with
//! their null-space parametrisations (28.24)–(28.27).
//!
//! Every rank comes from the kernel's own SVD ([`crate::svd`]) with the one
//! rank tolerance [`Settings::rank_tol`]. Null-space bases are orthonormal
//! but not unique: compare them with [`subspace_distance`] /
//! [`same_subspace`], never entry by entry.

use crate::config::Settings;
use crate::error::{Error, Field, Item, Place};
use crate::mat::{Mat, dot};
use crate::svd::{Factors, Svd, SvdWorkspace, swap_rows, two_rows};
use crate::system::System;

/// Entries a [`SubspaceWorkspace`] needs for a system with `n_nu`, `l`, `n_q`:
/// the largest of l^2 (V of G and of J^T in the least-norm solves, the
/// complement bases of [`analyze`]), n_q^2, n_nu^2, l n_q (the working
/// copies) and (n_nu + n_q) l. The last term is the stacked [G; J^T] that
/// [`analyze`] no longer decomposes; it is kept so that this bound, which
/// callers size their `static`s by, does not change (it never exceeds l^2
/// for a spatial grasp with n_q <= l - 6).
pub const fn required_entries(n_nu: usize, l: usize, n_q: usize) -> usize {
    const fn max(a: usize, b: usize) -> usize {
        if a > b { a } else { b }
    }
    let square = max(
        l.saturating_mul(l),
        max(n_q.saturating_mul(n_q), n_nu.saturating_mul(n_nu)),
    );
    let copies = max(
        l.saturating_mul(n_q),
        n_nu.saturating_add(n_q).saturating_mul(l),
    );
    // The scale factors of the units equilibration (one per row and column
    // of [G; J^T]); never the largest term for l >= 2.
    max(
        max(square, copies),
        n_nu.saturating_add(l).saturating_add(n_q),
    )
}

/// Workspace entries for the shipped capacities ([`crate::caps`]): l <= 64,
/// n_q <= 32, so l^2 = 4096 dominates.
pub const CAPS_ENTRIES: usize = required_entries(6, crate::caps::L, crate::caps::JOINTS);

/// The workspace type for [`crate::caps::System`].
pub type CapsWorkspace = SubspaceWorkspace<CAPS_ENTRIES>;

/// Ranks of G, J and GJ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Ranks {
    /// rank(G).
    pub g: usize,
    /// rank(J).
    pub j: usize,
    /// rank(GJ).
    pub gj: usize,
}

/// Dimensions of the null spaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Nullities {
    /// dim N(J) = n_q - rank(J), internal hand velocities.
    pub j: usize,
    /// dim N(G^T) = n_nu - rank(G), internal object twists.
    pub gt: usize,
    /// dim N(G) = l - rank(G), internal object forces.
    pub g: usize,
    /// dim N(J^T) = l - rank(J), internal hand forces.
    pub jt: usize,
    /// dim N(G) ∩ N(J^T) = l - rank([G; J^T]), hyperstatic forces.
    pub g_jt: usize,
}

/// The five basic grasp classes (Table 28.4, Definitions 1–5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Classes {
    /// N(J) != 0 (Definition 1).
    pub redundant: bool,
    /// N(G^T) != 0 (Definition 2).
    pub indeterminate: bool,
    /// N(G) != 0 (Definition 3).
    pub graspable: bool,
    /// N(J^T) != 0 (Definition 4).
    pub defective: bool,
    /// N(G) ∩ N(J^T) != 0 (Definition 5).
    pub hyperstatic: bool,
}

/// The desirable properties of Table 28.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Properties {
    /// All wrenches (and all twists) possible: rank(G) = n_nu.
    pub all_wrenches_possible: bool,
    /// Control all wrenches (and all twists): rank(G) = rank(GJ) = n_nu.
    pub control_all_wrenches: bool,
    /// Control all internal forces: N(G) ∩ N(J^T) = 0.
    pub control_internal_forces: bool,
}

/// Result of [`analyze`]; the bases stay in the [`SubspaceWorkspace`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Subspaces {
    /// n_nu (6 spatial, 3 planar).
    pub n_nu: usize,
    /// l, transmitted contact components.
    pub l: usize,
    /// n_q, unlocked joints.
    pub n_q: usize,
    /// Ranks of G, J, GJ.
    pub rank: Ranks,
    /// Null-space dimensions.
    pub nullity: Nullities,
    /// Grasp classes.
    pub classes: Classes,
    /// Desirable properties.
    pub properties: Properties,
    /// Most Jacobi sweeps any of the decompositions used.
    pub sweeps: usize,
    /// Every decomposition converged within [`crate::svd::MAX_SWEEPS`].
    pub converged: bool,
}

/// Outcome of a least-norm solve (28.24)–(28.27): `x = A^+ b`, and the
/// general solution is `x + N(A) alpha` with the basis left in the workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeastNorm {
    /// rank(A).
    pub rank: usize,
    /// dim N(A), columns of the basis to add.
    pub nullity: usize,
    /// ||A x - b||_2, recomputed from the system's own G and J (not from the
    /// SVD): 0 to rounding when b is in R(A), that is, when the equation has
    /// a solution, as (28.24)–(28.27) assume; otherwise x is the
    /// least-squares solution of least norm.
    pub residual: f64,
    /// The decomposition converged.
    pub converged: bool,
}

/// Caller-owned buffers for [`analyze`] and the least-norm solves, `W`
/// entries per matrix (see [`required_entries`]; [`CapsWorkspace`] fits the
/// shipped capacities). About `9 * W * 8` bytes: keep it in a `static` or a
/// box, not on a small stack.
#[derive(Debug, Clone)]
pub struct SubspaceWorkspace<const W: usize> {
    svd: SvdWorkspace<W>,
    null_j: Mat<W>,
    null_gt: Mat<W>,
    null_g: Mat<W>,
    null_jt: Mat<W>,
    null_g_jt: Mat<W>,
    /// Rows of a complement basis before they are transposed.
    scratch: Mat<W>,
    /// The units equilibration of [`analyze`]: one row, the factors of the
    /// n_nu wrench rows, then the l contact components, then the n_q joints.
    scale: Mat<W>,
}

impl<const W: usize> Default for SubspaceWorkspace<W> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const W: usize> SubspaceWorkspace<W> {
    /// Empty buffers; `const`, so it can initialise a `static`.
    pub const fn new() -> Self {
        Self {
            svd: SvdWorkspace::new(),
            null_j: Mat::new(),
            null_gt: Mat::new(),
            null_g: Mat::new(),
            null_jt: Mat::new(),
            null_g_jt: Mat::new(),
            scratch: Mat::new(),
            scale: Mat::new(),
        }
    }

    /// Orthonormal basis of N(J) (n_q x nullity): internal hand velocities,
    /// the alpha term of (28.24).
    pub fn null_j(&self) -> &Mat<W> {
        &self.null_j
    }
    /// Orthonormal basis of N(G^T) (n_nu x nullity): internal object twists,
    /// the beta term of (28.25).
    pub fn null_gt(&self) -> &Mat<W> {
        &self.null_gt
    }
    /// Orthonormal basis of N(G) (l x nullity): internal object forces, the
    /// gamma term of (28.26).
    pub fn null_g(&self) -> &Mat<W> {
        &self.null_g
    }
    /// Orthonormal basis of N(J^T) (l x nullity): internal hand forces, the
    /// eta term of (28.27).
    pub fn null_jt(&self) -> &Mat<W> {
        &self.null_jt
    }
    /// Orthonormal basis of N(G) ∩ N(J^T) (l x nullity), the null space of
    /// the stacked [G; J^T], computed as N_G null(J^T N_G): hyperstatic
    /// forces (Definition 5).
    pub fn null_g_jt(&self) -> &Mat<W> {
        &self.null_g_jt
    }
    /// The SVD buffers of the last decomposition (J^T N_G or its transpose
    /// after [`analyze`], see there; V may be absent).
    pub fn svd(&self) -> &SvdWorkspace<W> {
        &self.svd
    }
}

/// Checks G is n_nu x l, J is l x n_q, and both are finite.
fn check_system<const C: usize, const N: usize>(sys: &System<C, N>) -> Result<(), Error> {
    if sys.g.rows() != sys.n_nu() {
        return Err(Error::Dimension {
            name: 'G',
            expected: sys.n_nu(),
            found: sys.g.rows(),
        });
    }
    if sys.j.rows() != sys.l() {
        return Err(Error::Dimension {
            name: 'J',
            expected: sys.l(),
            found: sys.j.rows(),
        });
    }
    for (name, m) in [('G', &sys.g), ('J', &sys.j)] {
        if let Some((row, col)) = m.first_non_finite() {
            return Err(Error::NonFinite {
                place: Place::Matrix { name, row, col },
                field: Field::Entry,
            });
        }
    }
    Ok(())
}

/// Column k of a matrix into `col`.
fn fill_col<const N: usize>(g: &Mat<N>, k: usize, col: &mut [f64]) {
    for (a, x) in col.iter_mut().enumerate() {
        *x = g.get(a, k);
    }
}

/// Copies a row of a matrix into `col`.
fn fill_row<const N: usize>(m: &Mat<N>, k: usize, col: &mut [f64]) {
    for (x, &v) in col.iter_mut().zip(m.row(k)) {
        *x = v;
    }
}

/// Writes, from a decomposition of `A` (m x n) held in `svd`, orthonormal
/// bases of N(A) (n x (n - rank), the trailing columns of V) into `null_a`
/// and of N(A^T) (m x (m - rank), the complement of the left singular
/// vectors) into `null_at`, using `scratch` for the rows of the latter.
fn both_null_spaces<const W: usize>(
    svd: &SvdWorkspace<W>,
    null_a: &mut Mat<W>,
    null_at: &mut Mat<W>,
    scratch: &mut Mat<W>,
) -> Result<(), Error> {
    svd.null_space_into(null_a)?;
    svd.left_null_rows_into(scratch)?;
    scratch.transpose_into(null_at)
}

/// The factors that measure the system's lengths in units of its
/// characteristic length L (see [`analyze`], "Units") into `scale` (one
/// row: n_nu wrench-row factors, l contact-component factors, n_q joint
/// factors). With f = 2^k, L f in [1/2, 1): moment rows of G times f,
/// torsion components times 1 / f, prismatic joints times 1 / f. Returns
/// f ([`System::length_factor`]; 1: nothing is scaled).
fn equilibrate<const C: usize, const N: usize, const W: usize>(
    sys: &System<C, N>,
    scale: &mut Mat<W>,
) -> Result<f64, Error> {
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    scale.reshape(1, n_nu + l + n_q)?;
    let out = scale.row_mut(0);
    for x in out.iter_mut() {
        *x = 1.0;
    }
    let f = sys.length_factor();
    if f == 1.0 {
        return Ok(f);
    }
    for a in (0..n_nu).filter(|&a| sys.is_moment_row(a)) {
        put_at(out, a, f);
    }
    for b in sys.blocks() {
        if b.model == crate::contact::ContactModel::SF && b.len == 4 {
            put_at(out, n_nu + b.offset + 3, 1.0 / f);
        }
    }
    for q in 0..n_q {
        if sys.joint_is_prismatic(q) {
            put_at(out, n_nu + l + q, 1.0 / f);
        }
    }
    Ok(f)
}

#[inline]
fn at_or_1(s: &[f64], i: usize) -> f64 {
    s.get(i).copied().unwrap_or(1.0)
}

#[inline]
fn put_at(s: &mut [f64], i: usize, v: f64) {
    if let Some(x) = s.get_mut(i) {
        *x = v;
    }
}

/// Scales each row of `m`, then each column, by the power of 2 that brings
/// its largest |entry| into [1/2, 1) (zero rows and columns stay).
fn equilibrate_rows_then_cols<const W: usize>(m: &mut Mat<W>) {
    for a in 0..m.rows() {
        let row = m.row_mut(a);
        let amax = row.iter().fold(0.0f64, |x, v| x.max(libm::fabs(*v)));
        if let Some(f) = crate::mat::pow2_into(amax, (0, 0)) {
            for x in row.iter_mut() {
                *x *= f;
            }
        }
    }
    for q in 0..m.cols() {
        let amax = (0..m.rows()).fold(0.0f64, |x, a| x.max(libm::fabs(m.get(a, q))));
        if let Some(f) = crate::mat::pow2_into(amax, (0, 0)) {
            for a in 0..m.rows() {
                let v = m.get(a, q);
                m.set(a, q, v * f);
            }
        }
    }
}

/// Maps a basis from the equilibrated coordinates back to the system's:
/// row i of `basis` times `factor(i)`, then its columns orthonormalised
/// again by [`orthonormalise_block`] (each column is first divided by its
/// largest entry, so factors up to 2^1000 cannot overflow the norms). The
/// map is diagonal and invertible, so the columns stay independent and span
/// exactly the mapped subspace. Uses `scratch` for the transposed basis.
fn unscale_basis<const W: usize>(
    basis: &mut Mat<W>,
    factor: impl Fn(usize) -> f64,
    scratch: &mut Mat<W>,
) -> Result<(), Error> {
    basis.transpose_into(scratch)?;
    let k = scratch.rows();
    for c in 0..k {
        let cur = scratch.row_mut(c);
        for (i, x) in cur.iter_mut().enumerate() {
            *x *= factor(i);
        }
        let m = cur.iter().fold(0.0f64, |a, &x| a.max(libm::fabs(x)));
        if m > 0.0 {
            for x in cur.iter_mut() {
                *x /= m;
            }
        }
    }
    // Independent columns: a tolerance of 0 drops none.
    orthonormalise_block(scratch, 0, k, 0.0);
    scratch.transpose_into(basis)
}

/// Ranks, null spaces, classes and properties of `sys` (section 28.4).
///
/// Four one-sided Jacobi decompositions, each of whichever orientation has
/// fewer columns (a sweep costs about cols^2 rows), all with the one rank
/// rule of [`crate::svd`], `sigma > settings.rank_tol * max(1, sigma_max)`:
///
/// 1. G or G^T (fewer columns; G^T when n_nu <= l): rank(G), with
///    sigma_max = sigma_max(G). N(G) and N(G^T) both come from this one
///    decomposition: one is the trailing columns of V, the other the
///    orthogonal complement of the left singular vectors with
///    `sigma > tol` (they span R(G) or R(G^T)), completed by Gram–Schmidt
///    ([`SvdWorkspace`]'s `left_null_rows_into`).
/// 2. J or J^T likewise (J when n_q <= l): rank(J) with sigma_max(J), N(J)
///    and N(J^T).
/// 3. GJ or (GJ)^T, singular values only (no V): rank(GJ) with
///    sigma_max(GJ).
/// 4. N(G) ∩ N(J^T) = N_G null(J^T N_G), N_G the orthonormal basis of N(G)
///    from step 1 (k = dim N(G) columns): the n_q x k matrix J^T N_G (or its
///    transpose, fewer columns) is decomposed, and its singular values count
///    with **sigma_max = sigma_max(J)**, the scale of J^T of which it is the
///    restriction to N(G) (sigma_max(J^T N_G) <= sigma_max(J) because N_G
///    has orthonormal columns). The stacked [G; J^T] has the same null
///    space; its sigma_max lies between max(sigma_max(G), sigma_max(J)) and
///    their root sum of squares.
///
/// # Units
///
/// The rank rule compares singular values, and G and J mix lengths with
/// pure numbers (moment rows, revolute against prismatic joints), so the
/// same grasp written in micrometres or in megametres would have its ranks
/// decided on differently conditioned matrices. The decompositions above are
/// therefore of the system with its lengths measured in units of its
/// characteristic length L ([`System::characteristic_length`], as the
/// chapter takes non-dimensional values with "l4 the unit length"): with the
/// exact power of 2 f of [`System::length_factor`], the moment rows of G are
/// multiplied by f, the torsion components of SF contacts by 1 / f, the
/// prismatic joints by 1 / f and J by f. This is a change of units, so the
/// ranks, the null spaces and the classes of the exact system are unchanged;
/// the bases are mapped back to the system's units and orthonormalised
/// again. When L lies in [2^-4, 2^4) (every chapter example), f = 1 and
/// nothing is scaled. A system from explicit matrices has L = 1.
///
/// Nullities follow from the ranks (n_q - rank(J), n_nu - rank(G),
/// l - rank(G), l - rank(J), k - rank(J^T N_G)), so rank + nullity always
/// adds up and every basis has exactly that many columns. Errors: a bad
/// setting, a G or J of the wrong shape or not finite, or `W` too small
/// ([`Error::Capacity`] with `needed` = [`required_entries`]).
pub fn analyze<const C: usize, const N: usize, const W: usize>(
    sys: &System<C, N>,
    settings: &Settings,
    ws: &mut SubspaceWorkspace<W>,
) -> Result<Subspaces, Error> {
    settings.validate()?;
    check_system(sys)?;
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    let needed = required_entries(n_nu, l, n_q);
    if needed > W {
        return Err(Error::Capacity {
            item: Item::MatrixEntries,
            needed,
            capacity: W,
        });
    }
    let (g, j) = (&sys.g, &sys.j);
    let f = equilibrate(sys, &mut ws.scale)?;
    let scaled = f != 1.0;
    let sc = ws.scale.row(0);
    // The factors of the equilibrated G' = R G D and J' = D J Q (1 when
    // nothing is scaled: then every product below is exact).
    let rg = |a: usize| at_or_1(sc, a);
    let dl = |k: usize| at_or_1(sc, n_nu + k);
    let dq = |q: usize| at_or_1(sc, n_nu + l + q);
    // J' = f D J Q: the factor f (a power of 2) makes its translational
    // entries dimensionless too, so that the rank rule's max(1, sigma_max)
    // sees J' at its true size.
    let dj = |k: usize| f * at_or_1(sc, n_nu + k);
    let mut sweeps = 0;
    let mut converged = true;
    let mut note = |s: &Svd| {
        sweeps = sweeps.max(s.sweeps);
        converged &= s.converged;
    };

    // 1. G: rank(G), N(G) (Definition 3) and N(G^T) (Definition 2).
    let sg = if n_nu <= l {
        // G^T (l x n_nu): V gives N(G^T), U's complement N(G).
        let s = ws.svd.compute_columns(l, n_nu, 'G', settings, |a, c| {
            for (k, x) in c.iter_mut().enumerate() {
                *x = rg(a) * g.get(a, k) * dl(k);
            }
        })?;
        both_null_spaces(&ws.svd, &mut ws.null_gt, &mut ws.null_g, &mut ws.scratch)?;
        s
    } else {
        let s = ws.svd.compute_columns(n_nu, l, 'G', settings, |k, c| {
            for (a, x) in c.iter_mut().enumerate() {
                *x = rg(a) * g.get(a, k) * dl(k);
            }
        })?;
        both_null_spaces(&ws.svd, &mut ws.null_g, &mut ws.null_gt, &mut ws.scratch)?;
        s
    };
    note(&sg);
    let rank_g = sg.rank;

    // 2. J: rank(J), N(J) (Definition 1) and N(J^T) (Definition 4).
    let sj = if n_q <= l {
        let s = ws.svd.compute_columns(l, n_q, 'J', settings, |q, c| {
            for (i, x) in c.iter_mut().enumerate() {
                *x = dj(i) * j.get(i, q) * dq(q);
            }
        })?;
        both_null_spaces(&ws.svd, &mut ws.null_j, &mut ws.null_jt, &mut ws.scratch)?;
        s
    } else {
        // J^T (n_q x l): V gives N(J^T), U's complement N(J).
        let s = ws.svd.compute_columns(n_q, l, 'J', settings, |i, c| {
            for (q, x) in c.iter_mut().enumerate() {
                *x = dj(i) * j.get(i, q) * dq(q);
            }
        })?;
        both_null_spaces(&ws.svd, &mut ws.null_jt, &mut ws.null_j, &mut ws.scratch)?;
        s
    };
    note(&sj);
    let rank_j = sj.rank;

    // 3. GJ: rank(GJ) (Table 28.5), singular values only. The product is
    // formed once in the scratch buffer (row-major, contiguous updates).
    // With SF contacts GJ is not a change of units of anything (its moment
    // rows mix torsion terms of order 1 with terms of order L^2), so when
    // lengths are rescaled its rows and then its columns are equilibrated
    // by powers of 2 instead (rank-preserving, and finite for any L).
    g.mul_into(j, &mut ws.scratch)?;
    if scaled {
        equilibrate_rows_then_cols(&mut ws.scratch);
    }
    let gj = &ws.scratch;
    let sgj = if n_q <= n_nu {
        ws.svd
            .decompose(n_nu, n_q, 'G', settings, Factors::WITHOUT_V, |k, c| {
                fill_col(gj, k, c)
            })?
    } else {
        ws.svd
            .decompose(n_q, n_nu, 'G', settings, Factors::WITHOUT_V, |a, c| {
                fill_row(gj, a, c)
            })?
    };
    note(&sgj);
    let rank_gj = sgj.rank;

    // 4. N(G') ∩ N(J'^T) (Definition 5) = N_G' null(J'^T N_G'), in the
    // equilibrated contact components.
    let k = ws.null_g.cols();
    let by_j = Factors {
        v: true,
        sigma_floor: sj.sigma_max,
    };
    let null_g = &ws.null_g;
    let g_jt = if k <= n_q {
        // J'^T N_G' (n_q x k): the trailing columns of V (k x k) give its
        // null space y, and N_G' y the intersection.
        // Column c of J'^T N_G' is sum_i N_G'[i, c] (row i of J').
        let s = ws.svd.decompose(n_q, k, 'J', settings, by_j, |c, col| {
            for i in 0..l {
                let w = null_g.get(i, c) * dj(i);
                for (q, (x, &v)) in col.iter_mut().zip(j.row(i)).enumerate() {
                    *x += w * v * dq(q);
                }
            }
        })?;
        note(&s);
        let kk = s.nullity();
        ws.null_g_jt.reshape(l, kk)?;
        let first = k - kk;
        for i in 0..l {
            let row = null_g.row(i);
            for (c, x) in ws.null_g_jt.row_mut(i).iter_mut().enumerate() {
                *x = dot(row, ws.svd.v_col(first + c));
            }
        }
        kk
    } else {
        // (J'^T N_G')^T = N_G'^T J' (k x n_q, fewer columns): the complement
        // of its left singular vectors in R^k is the null space of J'^T N_G'.
        let s = ws.svd.decompose(
            k,
            n_q,
            'J',
            settings,
            Factors { v: false, ..by_j },
            // Column q of N_G'^T J' is sum_i J'[i, q] (row i of N_G').
            |q, col| {
                for i in 0..l {
                    let w = dj(i) * j.get(i, q) * dq(q);
                    for (x, &v) in col.iter_mut().zip(null_g.row(i)) {
                        *x += w * v;
                    }
                }
            },
        )?;
        note(&s);
        let kk = ws.svd.left_null_rows_into(&mut ws.scratch)?;
        ws.null_g_jt.reshape(l, kk)?;
        for i in 0..l {
            let row = null_g.row(i);
            for (c, x) in ws.null_g_jt.row_mut(i).iter_mut().enumerate() {
                *x = dot(row, ws.scratch.row(c));
            }
        }
        kk
    };

    // Back to the system's coordinates: N(G) = D N(G'), N(G^T) = R N(G'^T),
    // N(J) = Q N(J'), N(J^T) = D N(J'^T), and the intersection is D times
    // the equilibrated one.
    if scaled {
        unscale_basis(&mut ws.null_g, dl, &mut ws.scratch)?;
        unscale_basis(&mut ws.null_jt, dl, &mut ws.scratch)?;
        unscale_basis(&mut ws.null_g_jt, dl, &mut ws.scratch)?;
        unscale_basis(&mut ws.null_gt, rg, &mut ws.scratch)?;
        unscale_basis(&mut ws.null_j, dq, &mut ws.scratch)?;
    }

    let nullity = Nullities {
        j: n_q.saturating_sub(rank_j),
        gt: n_nu.saturating_sub(rank_g),
        g: l.saturating_sub(rank_g),
        jt: l.saturating_sub(rank_j),
        g_jt,
    };
    Ok(Subspaces {
        n_nu,
        l,
        n_q,
        rank: Ranks {
            g: rank_g,
            j: rank_j,
            gj: rank_gj,
        },
        nullity,
        classes: Classes {
            redundant: nullity.j > 0,
            indeterminate: nullity.gt > 0,
            graspable: nullity.g > 0,
            defective: nullity.jt > 0,
            hyperstatic: nullity.g_jt > 0,
        },
        properties: Properties {
            all_wrenches_possible: rank_g == n_nu,
            control_all_wrenches: rank_g == n_nu && rank_gj == n_nu,
            control_internal_forces: nullity.g_jt == 0,
        },
        sweeps,
        converged,
    })
}

/// Checks a vector's length and finiteness.
fn check_vec(v: &[f64], name: char, len: usize) -> Result<(), Error> {
    if v.len() != len {
        return Err(Error::Dimension {
            name,
            expected: len,
            found: v.len(),
        });
    }
    if let Some(row) = v.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            place: Place::Matrix { name, row, col: 0 },
            field: Field::Entry,
        });
    }
    Ok(())
}

/// Checks a right-hand side: length, finite, and within
/// [`Settings::max_magnitude`] ([`Error::TooLarge`]).
fn check_rhs(v: &[f64], name: char, len: usize, settings: &Settings) -> Result<(), Error> {
    check_vec(v, name, len)?;
    if let Some(row) = v
        .iter()
        .position(|x| libm::fabs(*x) > settings.max_magnitude)
    {
        return Err(Error::TooLarge {
            place: Place::Matrix { name, row, col: 0 },
            field: Field::Entry,
            limit: settings.max_magnitude,
        });
    }
    Ok(())
}

/// `sqrt(sum_i (f(i) - b_i)^2)` over the entries of `b`, scaled by the
/// largest |f(i) - b_i| first so the squares cannot overflow.
fn residual(b: &[f64], f: impl Fn(usize) -> f64) -> f64 {
    let scale = b
        .iter()
        .enumerate()
        .fold(0.0f64, |m, (i, &bi)| m.max(libm::fabs(f(i) - bi)));
    if scale == 0.0 || !scale.is_finite() {
        return scale;
    }
    let sum: f64 = b
        .iter()
        .enumerate()
        .map(|(i, &bi)| {
            let r = (f(i) - bi) / scale;
            r * r
        })
        .sum();
    scale * libm::sqrt(sum)
}

/// Least-norm joint velocities (28.24): `q' = J^+ nu_cc`; every solution is
/// `q' + N(J) alpha`, with N(J) left in [`SubspaceWorkspace::null_j`].
/// `nu_cc` has l entries, `q_dot` n_q.
pub fn joint_velocity<const C: usize, const N: usize, const W: usize>(
    sys: &System<C, N>,
    settings: &Settings,
    nu_cc: &[f64],
    q_dot: &mut [f64],
    ws: &mut SubspaceWorkspace<W>,
) -> Result<LeastNorm, Error> {
    settings.validate()?;
    check_system(sys)?;
    let (l, n_q, j) = (sys.l(), sys.n_q(), &sys.j);
    check_rhs(nu_cc, 'b', l, settings)?;
    check_vec(q_dot, 'x', n_q)?;
    let s = ws
        .svd
        .compute_columns(l, n_q, 'J', settings, |k, c| fill_col(j, k, c))?;
    ws.svd.null_space_into(&mut ws.null_j)?;
    ws.svd.solve(nu_cc, q_dot)?;
    Ok(LeastNorm {
        rank: s.rank,
        nullity: s.nullity(),
        residual: residual(nu_cc, |i| dot(j.row(i), q_dot)),
        converged: s.converged,
    })
}

/// Least-norm object twist (28.25): `nu = (G^T)^+ nu_cc`; every solution is
/// `nu + N(G^T) beta`, with N(G^T) left in [`SubspaceWorkspace::null_gt`].
/// `nu_cc` has l entries, `nu` n_nu.
pub fn object_twist<const C: usize, const N: usize, const W: usize>(
    sys: &System<C, N>,
    settings: &Settings,
    nu_cc: &[f64],
    nu: &mut [f64],
    ws: &mut SubspaceWorkspace<W>,
) -> Result<LeastNorm, Error> {
    settings.validate()?;
    check_system(sys)?;
    let (n_nu, l, g) = (sys.n_nu(), sys.l(), &sys.g);
    check_rhs(nu_cc, 'b', l, settings)?;
    check_vec(nu, 'x', n_nu)?;
    let s = ws
        .svd
        .compute_columns(l, n_nu, 'G', settings, |k, c| fill_row(g, k, c))?;
    ws.svd.null_space_into(&mut ws.null_gt)?;
    ws.svd.solve(nu_cc, nu)?;
    let gt_nu = |i: usize| -> f64 { nu.iter().enumerate().map(|(a, &v)| g.get(a, i) * v).sum() };
    Ok(LeastNorm {
        rank: s.rank,
        nullity: s.nullity(),
        residual: residual(nu_cc, gt_nu),
        converged: s.converged,
    })
}

/// Least-norm contact forces that balance an external wrench (28.26):
/// `lambda = -G^+ g`; every solution is `lambda + N(G) gamma`, with N(G)
/// (the internal forces) left in [`SubspaceWorkspace::null_g`]. `wrench` (g)
/// has n_nu entries, `lambda` l. The residual is ||G lambda + g||.
pub fn contact_force_for_wrench<const C: usize, const N: usize, const W: usize>(
    sys: &System<C, N>,
    settings: &Settings,
    wrench: &[f64],
    lambda: &mut [f64],
    ws: &mut SubspaceWorkspace<W>,
) -> Result<LeastNorm, Error> {
    settings.validate()?;
    check_system(sys)?;
    let (n_nu, l, g) = (sys.n_nu(), sys.l(), &sys.g);
    check_rhs(wrench, 'g', n_nu, settings)?;
    check_vec(lambda, 'x', l)?;
    let s = ws
        .svd
        .compute_columns(n_nu, l, 'G', settings, |k, c| fill_col(g, k, c))?;
    ws.svd.null_space_into(&mut ws.null_g)?;
    ws.svd.solve(wrench, lambda)?;
    for x in lambda.iter_mut() {
        *x = -*x;
    }
    // G lambda - (-g)
    let res = libm::sqrt(
        wrench
            .iter()
            .enumerate()
            .map(|(a, &ga)| {
                let r = dot(g.row(a), lambda) + ga;
                r * r
            })
            .sum(),
    );
    Ok(LeastNorm {
        rank: s.rank,
        nullity: s.nullity(),
        residual: res,
        converged: s.converged,
    })
}

/// Least-norm contact forces that produce joint loads `tau` (28.27):
/// `lambda = (J^T)^+ tau`; every solution is `lambda + N(J^T) eta`, with
/// N(J^T) left in [`SubspaceWorkspace::null_jt`]. `tau` has n_q entries,
/// `lambda` l. The residual is ||J^T lambda - tau||.
pub fn contact_force_for_torque<const C: usize, const N: usize, const W: usize>(
    sys: &System<C, N>,
    settings: &Settings,
    tau: &[f64],
    lambda: &mut [f64],
    ws: &mut SubspaceWorkspace<W>,
) -> Result<LeastNorm, Error> {
    settings.validate()?;
    check_system(sys)?;
    let (l, n_q, j) = (sys.l(), sys.n_q(), &sys.j);
    check_rhs(tau, 'b', n_q, settings)?;
    check_vec(lambda, 'x', l)?;
    let s = ws
        .svd
        .compute_columns(n_q, l, 'J', settings, |k, c| fill_row(j, k, c))?;
    ws.svd.null_space_into(&mut ws.null_jt)?;
    ws.svd.solve(tau, lambda)?;
    let jt_lambda = |k: usize| -> f64 {
        lambda
            .iter()
            .enumerate()
            .map(|(i, &v)| j.get(i, k) * v)
            .sum()
    };
    Ok(LeastNorm {
        rank: s.rank,
        nullity: s.nullity(),
        residual: residual(tau, jt_lambda),
        converged: s.converged,
    })
}

/// Orthonormalises rows `start..start + count` of `q` among themselves by
/// modified Gram–Schmidt, applied twice ("twice is enough", Giraud et al.
/// 2005). A row whose norm falls to `rank_tol` times its original norm or
/// below is dependent and dropped; the kept rows are moved to the front of
/// the block. Returns how many were kept.
fn orthonormalise_block<const S: usize>(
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
/// `scratch` needs `(a.cols() + b.cols() + 1) * rows` entries.
pub fn subspace_distance<const A: usize, const B: usize, const S: usize>(
    a: &Mat<A>,
    b: &Mat<B>,
    settings: &Settings,
    scratch: &mut Mat<S>,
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
    let ra = orthonormalise_block(scratch, 0, ka, settings.rank_tol);
    let rb = orthonormalise_block(scratch, ka, kb, settings.rank_tol);
    if ra != rb {
        return Ok(1.0);
    }
    let spare = ka + kb;
    let mut sum = 0.0;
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
    Ok(libm::sqrt(sum))
}

/// True when span(a) = span(b) to within `tol` in the distance of
/// [`subspace_distance`] (which see for `scratch`).
pub fn same_subspace<const A: usize, const B: usize, const S: usize>(
    a: &Mat<A>,
    b: &Mat<B>,
    tol: f64,
    settings: &Settings,
    scratch: &mut Mat<S>,
) -> Result<bool, Error> {
    Ok(subspace_distance(a, b, settings, scratch)? <= tol)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_basics() {
        let s = Settings::DEFAULT;
        let mut scratch = Mat::<64>::new();
        let a = Mat::<16>::from_rows(&[&[1.0, 0.0], &[0.0, 1.0], &[0.0, 0.0]]).unwrap();
        // Same plane, another basis (with a redundant third column).
        let b =
            Mat::<16>::from_rows(&[&[1.0, 1.0, 2.0], &[1.0, -1.0, 0.0], &[0.0, 0.0, 0.0]]).unwrap();
        assert!(subspace_distance(&a, &b, &s, &mut scratch).unwrap() < 1e-15);
        assert!(subspace_distance(&b, &a, &s, &mut scratch).unwrap() < 1e-15);
        // A tilted plane: distance sin(theta).
        let t = 0.01_f64;
        let c = Mat::<16>::from_rows(&[&[1.0, 0.0], &[0.0, libm::cos(t)], &[0.0, libm::sin(t)]])
            .unwrap();
        let d = subspace_distance(&a, &c, &s, &mut scratch).unwrap();
        assert!(libm::fabs(d - libm::sin(t)) < 1e-15, "{d}");
        // Different dimensions.
        let e = Mat::<16>::from_rows(&[&[1.0], &[0.0], &[0.0]]).unwrap();
        assert_eq!(subspace_distance(&a, &e, &s, &mut scratch).unwrap(), 1.0);
        // Empty spans.
        let z = Mat::<16>::zeros(3, 0).unwrap();
        let zc = Mat::<16>::zeros(3, 1).unwrap();
        assert_eq!(subspace_distance(&z, &zc, &s, &mut scratch).unwrap(), 0.0);
        assert!(same_subspace(&z, &z, 0.0, &s, &mut scratch).unwrap());
        assert!(subspace_distance(&a, &Mat::<16>::zeros(2, 1).unwrap(), &s, &mut scratch).is_err());
        let mut tiny = Mat::<4>::new();
        assert!(matches!(
            subspace_distance(&a, &b, &s, &mut tiny),
            Err(Error::Capacity { .. })
        ));
    }

    #[test]
    fn required_entries_for_caps() {
        assert_eq!(CAPS_ENTRIES, 64 * 64);
        assert_eq!(required_entries(3, 4, 7), 7 * 7);
        assert_eq!(required_entries(6, 5, 4), 10 * 5);
    }
}
