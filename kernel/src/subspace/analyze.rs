//! The ranks, null spaces, classes and properties of a grasping system
//! (section 28.4, Definitions 1–5, Tables 28.4 and 28.5).

use super::units::{Scaled, Units, equilibrate, equilibrate_rows_then_cols, unscale_basis};
use super::workspace::{Sizes, SubspaceBases, SubspaceScratch, capacity};
use super::{
    Classes, Nullities, Properties, Ranks, SubspaceWorkspace, Subspaces, check_shapes, fill_col,
    fill_row,
};
use crate::config::Settings;
use crate::error::Error;
use crate::linalg::real::Real;
use crate::mat::{Mat, dot_lanes};
use crate::svd::{Factors, Svd, SvdWorkspace};
use crate::system::System;

/// Writes, from a decomposition of `A` (m x n) held in `svd`, orthonormal
/// bases of N(A) (n x (n - rank), the trailing columns of V) into `null_a`
/// and of N(A^T) (m x (m - rank), the complement of the left singular
/// vectors) into `null_at`, using `scratch` for the rows of the latter.
fn both_null_spaces<
    const U: usize,
    const V: usize,
    const K: usize,
    const A: usize,
    const B: usize,
    const X: usize,
    R: Real,
>(
    svd: &SvdWorkspace<U, V, K, R>,
    null_a: &mut Mat<A, R>,
    null_at: &mut Mat<B, R>,
    scratch: &mut Mat<X, R>,
) -> Result<(), Error> {
    svd.null_space_into(null_a)?;
    svd.left_null_rows_into(scratch)?;
    scratch.transpose_into(null_at)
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
/// 4. N(G) ∩ N(J^T), from one side's null-space basis and the other side's
///    matrix, whichever decomposition is smaller (about cols^2 rows, the
///    orientation with fewer columns): N_JT null(G N_JT), G N_JT an n_nu x
///    dim N(J^T) matrix (at most n_nu = 6 columns decomposed whatever the
///    grasp's size; the choice at capacity), or N_G null(J^T N_G), J^T N_G
///    an n_q x dim N(G) matrix (the choice when dim N(G) or n_q is small, as
///    in Example 1). Either way its singular values count with
///    **sigma_max = max(sigma_max(G), sigma_max(J))**: both restrictions
///    have orthonormal bases on the right, so their sigma_max is at most
///    that of G or J, and the stacked [G; J^T], which has the same null
///    space, has its sigma_max between this and sqrt(2) times it. The
///    decision does not depend on which side is decomposed.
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
/// l - rank(G), l - rank(J), and dim N(J^T) - rank(G N_JT) or
/// dim N(G) - rank(J^T N_G)), so rank + nullity always
/// adds up and every basis has exactly that many columns. Errors: a bad
/// setting, a G or J of the wrong shape or not finite, or a buffer of `ws`
/// too small ([`Error::Capacity`] with the first buffer of
/// [`Sizes::analysis`] that does not fit, before any work).
pub fn analyze<
    const C: usize,
    const N: usize,
    const W: usize,
    const Q2: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    settings: &Settings,
    ws: &mut SubspaceWorkspace<W, Q2, X, U, V, K, R>,
) -> Result<Subspaces, Error> {
    analyze_into(sys, settings, &mut ws.bases, &mut ws.work)
}

/// [`analyze`] with the bases and the working buffers apart, so that the
/// front door can share the latter with other stages.
pub(crate) fn analyze_into<
    const C: usize,
    const N: usize,
    const L2: usize,
    const Q2: usize,
    const X: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    settings: &Settings,
    bases: &mut SubspaceBases<L2, Q2, R>,
    work: &mut SubspaceScratch<X, U, V, K, R>,
) -> Result<Subspaces, Error> {
    settings.validate()?;
    check_shapes(sys)?;
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    Sizes::analysis(n_nu, l, n_q).fits(&capacity(bases, work))?;
    let ws = bases;
    let (svd, scratch) = (&mut work.svd, &mut work.scratch);
    let (g, j) = (&sys.g, &sys.j);
    let f = equilibrate(sys, &mut work.scale)?;
    let u = Units {
        sc: work.scale.row(0),
        n_nu,
        l,
        f,
    };
    let scaled = u.scaled();
    let mut sweeps = 0;
    let mut converged = true;
    let mut marginal = false;
    let mut note = |s: &Svd<R>| {
        sweeps = sweeps.max(s.sweeps);
        converged &= s.converged;
        marginal |= s.marginal;
    };

    // 1. G: rank(G), N(G) (Definition 3) and N(G^T) (Definition 2); G^T
    // (l x n_nu) when n_nu <= l: V gives N(G^T), U's complement N(G).
    let shape_g = Shape {
        rows: n_nu,
        cols: l,
        name: 'G',
        transpose: n_nu <= l,
    };
    let sg = null_spaces(
        svd,
        shape_g,
        settings,
        u.g(g),
        (&mut ws.null_g, &mut ws.null_gt),
        scratch,
    )?;
    note(&sg);

    // 2. J: rank(J), N(J) (Definition 1) and N(J^T) (Definition 4); J^T
    // (n_q x l) when n_q > l: V gives N(J^T), U's complement N(J).
    let shape_j = Shape {
        rows: l,
        cols: n_q,
        name: 'J',
        transpose: n_q > l,
    };
    let sj = null_spaces(
        svd,
        shape_j,
        settings,
        u.j(j),
        (&mut ws.null_j, &mut ws.null_jt),
        scratch,
    )?;
    note(&sj);

    // 3. GJ: rank(GJ) (Table 28.5), singular values only.
    let sgj = rank_gj(sys, scaled, settings, svd, scratch)?;
    note(&sgj);

    // 4. N(G') ∩ N(J'^T) (Definition 5), in the equilibrated contact
    // components.
    let floor = sg.sigma_max.max(sj.sigma_max);
    let bufs = Buffers {
        null_g: &ws.null_g,
        null_jt: &ws.null_jt,
        svd,
        out: &mut ws.null_g_jt,
        scratch,
    };
    let (g_jt, s4) = hyperstatic(sys, u, settings, floor, bufs)?;
    note(&s4);

    // Back to the system's coordinates: N(G) = D N(G'), N(G^T) = R N(G'^T),
    // N(J) = Q N(J'), N(J^T) = D N(J'^T), and the intersection is D times
    // the equilibrated one.
    if scaled {
        let (rg, dl, dq) = (u.from(0), u.from(u.n_nu), u.from(u.n_nu + u.l));
        unscale_basis(&mut ws.null_g, dl, scratch)?;
        unscale_basis(&mut ws.null_jt, dl, scratch)?;
        unscale_basis(&mut ws.null_g_jt, dl, scratch)?;
        unscale_basis(&mut ws.null_gt, rg, scratch)?;
        unscale_basis(&mut ws.null_j, dq, scratch)?;
    }
    let rank = Ranks {
        g: sg.rank,
        j: sj.rank,
        gj: sgj.rank,
    };
    Ok(Subspaces::from_ranks(
        (n_nu, l, n_q),
        rank,
        g_jt,
        (sweeps, converged, marginal),
    ))
}

/// A matrix A of `rows x cols` named `name`, decomposed as A^T when
/// `transpose` (the orientation with fewer columns).
#[derive(Clone, Copy)]
struct Shape {
    rows: usize,
    cols: usize,
    name: char,
    transpose: bool,
}

/// Decomposes the matrix `a` of `shape` and writes orthonormal bases of
/// N(A) and N(A^T) into `bases` (in that order), both from the one
/// decomposition.
fn null_spaces<
    const U: usize,
    const V: usize,
    const K: usize,
    const N: usize,
    const A: usize,
    const B: usize,
    const X: usize,
    R: Real,
>(
    svd: &mut SvdWorkspace<U, V, K, R>,
    shape: Shape,
    settings: &Settings,
    a: Scaled<'_, N, R>,
    bases: (&mut Mat<A, R>, &mut Mat<B, R>),
    scratch: &mut Mat<X, R>,
) -> Result<Svd<R>, Error> {
    let (null_a, null_at) = bases;
    let s = decompose_shape(svd, shape, settings, a)?;
    if shape.transpose {
        both_null_spaces(svd, null_at, null_a, scratch)?;
    } else {
        both_null_spaces(svd, null_a, null_at, scratch)?;
    }
    Ok(s)
}

/// The decomposition of [`null_spaces`]: A of `shape`, or A^T when
/// `shape.transpose`, with U and V.
fn decompose_shape<const U: usize, const V: usize, const K: usize, const N: usize, R: Real>(
    svd: &mut SvdWorkspace<U, V, K, R>,
    shape: Shape,
    settings: &Settings,
    a: Scaled<'_, N, R>,
) -> Result<Svd<R>, Error> {
    let Shape {
        rows,
        cols,
        name,
        transpose,
    } = shape;
    if transpose {
        svd.compute_columns(cols, rows, name, settings, |r, col| {
            for (c, x) in col.iter_mut().enumerate() {
                *x = a.entry(r, c);
            }
        })
    } else {
        svd.compute_columns(rows, cols, name, settings, |c, col| {
            for (r, x) in col.iter_mut().enumerate() {
                *x = a.entry(r, c);
            }
        })
    }
}

/// rank(GJ): the product is formed once in `scratch` (row-major,
/// contiguous updates) and decomposed without V. With SF contacts GJ is not
/// a change of units of anything (its moment rows mix torsion terms of
/// order 1 with terms of order L^2), so when lengths are rescaled its rows
/// and then its columns are equilibrated by powers of 2 instead
/// (rank-preserving, and finite for any L).
fn rank_gj<
    const C: usize,
    const N: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    const X: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    scaled: bool,
    settings: &Settings,
    svd: &mut SvdWorkspace<U, V, K, R>,
    scratch: &mut Mat<X, R>,
) -> Result<Svd<R>, Error> {
    let (n_nu, n_q) = (sys.n_nu(), sys.n_q());
    sys.g.mul_into(&sys.j, scratch)?;
    if scaled {
        equilibrate_rows_then_cols(scratch);
    }
    let gj = &*scratch;
    if n_q <= n_nu {
        svd.decompose(n_nu, n_q, 'G', settings, Factors::WITHOUT_V, |k, c| {
            fill_col(gj, k, c)
        })
    } else {
        svd.decompose(n_q, n_nu, 'G', settings, Factors::WITHOUT_V, |a, c| {
            fill_row(gj, a, c)
        })
    }
}

/// The workspace parts [`hyperstatic`] reads (the bases of N(G') and
/// N(J'^T)) and writes (the SVD, the intersection's basis, scratch).
struct Buffers<
    'a,
    const L2: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    const X: usize,
    R: Real,
> {
    null_g: &'a Mat<L2, R>,
    null_jt: &'a Mat<L2, R>,
    svd: &'a mut SvdWorkspace<U, V, K, R>,
    out: &'a mut Mat<L2, R>,
    scratch: &'a mut Mat<X, R>,
}

/// N(G') ∩ N(J'^T) into `b.out`, from the bases of N(G') and N(J'^T) in
/// `b`: N_JT' null(G' N_JT') or N_G' null(J'^T N_G'),
/// whichever decomposition is smaller, its rank counted against
/// `floor` = max(sigma_max(G'), sigma_max(J')). Returns its dimension and
/// the decomposition's report.
fn hyperstatic<
    const C: usize,
    const N: usize,
    const L2: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    const X: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    u: Units<'_, R>,
    settings: &Settings,
    floor: R,
    b: Buffers<'_, L2, U, V, K, X, R>,
) -> Result<(usize, Svd<R>), Error> {
    let on_jt = Restriction {
        rows: sys.n_nu(),
        a: u.g(&sys.g),
        transposed: false,
        basis: b.null_jt,
        name: 'G',
    };
    let on_g = Restriction {
        rows: sys.n_q(),
        a: u.j(&sys.j),
        transposed: true,
        basis: b.null_g,
        name: 'J',
    };
    let r = if on_jt.cost() <= on_g.cost() {
        on_jt
    } else {
        on_g
    };
    intersection(r, settings, floor, b.svd, b.out, b.scratch)
}

/// One side of N(G') ∩ N(J'^T): the matrix A' (`rows` x l: `a`, or its
/// transpose when `transposed`) restricted to the null space of the other
/// side's, whose basis N (l x k) is `basis`: N(G') ∩ N(J'^T) = N null(A' N).
/// G' on N(J'^T), or J'^T on N(G').
#[derive(Clone, Copy)]
struct Restriction<'a, const N: usize, const W: usize, R: Real> {
    rows: usize,
    a: Scaled<'a, N, R>,
    transposed: bool,
    basis: &'a Mat<W, R>,
    name: char,
}

impl<const N: usize, const W: usize, R: Real> Restriction<'_, N, W, R> {
    /// Entry (r, i) of A'.
    #[inline]
    fn entry(&self, r: usize, i: usize) -> R {
        if self.transposed {
            self.a.entry(i, r)
        } else {
            self.a.entry(r, i)
        }
    }

    /// The work of its decomposition: about cols^2 rows for the orientation
    /// with fewer columns.
    fn cost(&self) -> usize {
        let (a, b) = (self.rows, self.basis.cols());
        let (small, large) = if a < b { (a, b) } else { (b, a) };
        small.saturating_mul(small).saturating_mul(large)
    }
}

/// N(G') ∩ N(J'^T) = N null(A' N) into `out` (l x k'), for the
/// [`Restriction`] `r`; the singular values of A' N (`rows` x k, or its
/// transpose when that has fewer columns) count against `sigma_floor`.
/// Returns k' and the decomposition's report.
fn intersection<
    const N: usize,
    const L2: usize,
    const U: usize,
    const V: usize,
    const K: usize,
    const X: usize,
    R: Real,
>(
    r: Restriction<'_, N, L2, R>,
    settings: &Settings,
    sigma_floor: R,
    svd: &mut SvdWorkspace<U, V, K, R>,
    out: &mut Mat<L2, R>,
    scratch: &mut Mat<X, R>,
) -> Result<(usize, Svd<R>), Error> {
    let Restriction {
        rows, basis, name, ..
    } = r;
    let (l, k) = (basis.rows(), basis.cols());
    let floor = Factors {
        v: true,
        sigma_floor: sigma_floor.to_f64(),
    };
    let res = if k <= rows {
        // A' N (rows x k): the trailing columns of V (k x k) give its null
        // space y, and N y the intersection.
        let s = svd.decompose(rows, k, name, settings, floor, |c, col| {
            for i in 0..l {
                let w = basis.get(i, c);
                for (a, x) in col.iter_mut().enumerate() {
                    *x += r.entry(a, i) * w;
                }
            }
        })?;
        let kk = s.nullity();
        scratch.reshape(kk, k)?;
        for c in 0..kk {
            crate::mat::copy_into(scratch.row_mut(c), svd.v_col(k - kk + c));
        }
        (kk, s)
    } else {
        // (A' N)^T = N^T A'^T (k x rows, fewer columns): the complement of
        // its left singular vectors in R^k is the null space of A' N.
        let s = svd.decompose(
            k,
            rows,
            name,
            settings,
            Factors { v: false, ..floor },
            |a, col| {
                // Column a of N^T A'^T is sum_i A'[a, i] (row i of N).
                for i in 0..l {
                    let w = r.entry(a, i);
                    for (x, &v) in col.iter_mut().zip(basis.row(i)) {
                        *x += w * v;
                    }
                }
            },
        )?;
        (svd.left_null_rows_into(scratch)?, s)
    };
    // The rows of `scratch` are the null vectors y: out = N [y_1 ... y_k'].
    out.reshape(l, res.0)?;
    for i in 0..l {
        let row = basis.row(i);
        for (c, x) in out.row_mut(i).iter_mut().enumerate() {
            *x = dot_lanes(row, scratch.row(c));
        }
    }
    Ok(res)
}

impl Subspaces {
    /// The nullities, classes (Table 28.4) and properties (Table 28.5) that
    /// follow from the dimensions `(n_nu, l, n_q)`, the ranks and
    /// dim N(G) ∩ N(J^T); `report` is `(sweeps, converged, marginal)`.
    fn from_ranks(
        dims: (usize, usize, usize),
        rank: Ranks,
        g_jt: usize,
        report: (usize, bool, bool),
    ) -> Subspaces {
        let (n_nu, l, n_q) = dims;
        let nullity = Nullities {
            j: n_q.saturating_sub(rank.j),
            gt: n_nu.saturating_sub(rank.g),
            g: l.saturating_sub(rank.g),
            jt: l.saturating_sub(rank.j),
            g_jt,
        };
        Subspaces {
            n_nu,
            l,
            n_q,
            rank,
            nullity,
            classes: Classes {
                redundant: nullity.j > 0,
                indeterminate: nullity.gt > 0,
                graspable: nullity.g > 0,
                defective: nullity.jt > 0,
                hyperstatic: nullity.g_jt > 0,
            },
            properties: Properties {
                all_wrenches_possible: rank.g == n_nu,
                control_all_wrenches: rank.g == n_nu && rank.gj == n_nu,
                control_internal_forces: nullity.g_jt == 0,
            },
            sweeps: report.0,
            converged: report.1,
            marginal: report.2,
        }
    }
}
