//! Least-norm solutions and their null-space parametrisations
//! (28.24)–(28.27), from the kernel's SVD pseudoinverse.

use super::{LeastNorm, SubspaceWorkspace, check_shapes, fill_col, fill_row};
use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::linalg::real::Real;
use crate::mat::{Mat, dot};
use crate::svd::{Svd, SvdWorkspace};
use crate::system::System;

/// Checks a vector's length and finiteness.
fn check_vec<R: Real>(v: &[R], name: char, len: usize) -> Result<(), Error> {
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
fn check_rhs<R: Real>(v: &[R], name: char, len: usize, settings: &Settings) -> Result<(), Error> {
    check_vec(v, name, len)?;
    let limit = R::from_f64(settings.max_magnitude);
    if let Some(row) = v.iter().position(|x| x.abs() > limit) {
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
fn residual<R: Real>(b: &[R], f: impl Fn(usize) -> R) -> R {
    let scale = b
        .iter()
        .enumerate()
        .fold(R::ZERO, |m, (i, &bi)| m.max((f(i) - bi).abs()));
    if scale == R::ZERO || !scale.is_finite() {
        return scale;
    }
    let sum: R = b
        .iter()
        .enumerate()
        .map(|(i, &bi)| {
            let r = (f(i) - bi) / scale;
            r * r
        })
        .sum();
    scale * sum.sqrt()
}

/// The operator A of a least-norm solve: `m x n`, named `name` in errors,
/// its right-hand side named `rhs`.
#[derive(Clone, Copy)]
struct Operator {
    m: usize,
    n: usize,
    name: char,
    rhs: char,
}

/// What every least-norm solve shares: checks `b` (m entries) and `x` (n),
/// decomposes A (column k written by `fill`), leaves N(A) in `null` and the
/// least-norm solution `A^+ b` in `x`.
fn decompose_and_solve<const U: usize, const V: usize, const K: usize, const B: usize, R: Real>(
    svd: &mut SvdWorkspace<U, V, K, R>,
    null: &mut Mat<B, R>,
    a: Operator,
    settings: &Settings,
    fill: impl FnMut(usize, &mut [R]),
    (b, x): (&[R], &mut [R]),
) -> Result<Svd<R>, Error> {
    check_rhs(b, a.rhs, a.m, settings)?;
    check_vec(x, 'x', a.n)?;
    let s = svd.compute_columns(a.m, a.n, a.name, settings, fill)?;
    svd.null_space_into(null)?;
    svd.solve(b, x)?;
    Ok(s)
}

impl LeastNorm {
    /// The report of a solve decomposed as `s`, with its residual (reported
    /// in `f64`, exactly).
    fn from_svd<R: Real>(s: &Svd<R>, residual: R) -> LeastNorm {
        LeastNorm {
            rank: s.rank,
            nullity: s.nullity(),
            residual: residual.to_f64(),
            converged: s.converged,
        }
    }
}

/// Least-norm joint velocities (28.24): `q' = J^+ nu_cc`; every solution is
/// `q' + N(J) alpha`, with N(J) left in [`SubspaceWorkspace::null_j`].
/// `nu_cc` has l entries, `q_dot` n_q.
pub fn joint_velocity<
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
    nu_cc: &[R],
    q_dot: &mut [R],
    ws: &mut SubspaceWorkspace<W, Q2, X, U, V, K, R>,
) -> Result<LeastNorm, Error> {
    settings.validate()?;
    check_shapes(sys)?;
    let (l, n_q, j) = (sys.l(), sys.n_q(), &sys.j);
    let a = Operator {
        m: l,
        n: n_q,
        name: 'J',
        rhs: 'b',
    };
    let fill = |k, c: &mut [R]| fill_col(j, k, c);
    let s = decompose_and_solve(
        &mut ws.work.svd,
        &mut ws.bases.null_j,
        a,
        settings,
        fill,
        (nu_cc, q_dot),
    )?;
    let res = residual(nu_cc, |i| dot(j.row(i), q_dot));
    Ok(LeastNorm::from_svd(&s, res))
}

/// Least-norm object twist (28.25): `nu = (G^T)^+ nu_cc`; every solution is
/// `nu + N(G^T) beta`, with N(G^T) left in [`SubspaceWorkspace::null_gt`].
/// `nu_cc` has l entries, `nu` n_nu.
pub fn object_twist<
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
    nu_cc: &[R],
    nu: &mut [R],
    ws: &mut SubspaceWorkspace<W, Q2, X, U, V, K, R>,
) -> Result<LeastNorm, Error> {
    settings.validate()?;
    check_shapes(sys)?;
    let (n_nu, l, g) = (sys.n_nu(), sys.l(), &sys.g);
    let a = Operator {
        m: l,
        n: n_nu,
        name: 'G',
        rhs: 'b',
    };
    let fill = |k, c: &mut [R]| fill_row(g, k, c);
    let s = decompose_and_solve(
        &mut ws.work.svd,
        &mut ws.bases.null_gt,
        a,
        settings,
        fill,
        (nu_cc, nu),
    )?;
    let gt_nu = |i: usize| -> R { nu.iter().enumerate().map(|(a, &v)| g.get(a, i) * v).sum() };
    Ok(LeastNorm::from_svd(&s, residual(nu_cc, gt_nu)))
}

/// Least-norm contact forces that balance an external wrench (28.26):
/// `lambda = -G^+ g`; every solution is `lambda + N(G) gamma`, with N(G)
/// (the internal forces) left in [`SubspaceWorkspace::null_g`]. `wrench` (g)
/// has n_nu entries, `lambda` l. The residual is ||G lambda + g||.
pub fn contact_force_for_wrench<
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
    wrench: &[R],
    lambda: &mut [R],
    ws: &mut SubspaceWorkspace<W, Q2, X, U, V, K, R>,
) -> Result<LeastNorm, Error> {
    settings.validate()?;
    check_shapes(sys)?;
    let (n_nu, l, g) = (sys.n_nu(), sys.l(), &sys.g);
    let a = Operator {
        m: n_nu,
        n: l,
        name: 'G',
        rhs: 'g',
    };
    let fill = |k, c: &mut [R]| fill_col(g, k, c);
    let s = decompose_and_solve(
        &mut ws.work.svd,
        &mut ws.bases.null_g,
        a,
        settings,
        fill,
        (wrench, lambda),
    )?;
    for x in lambda.iter_mut() {
        *x = -*x;
    }
    // G lambda - (-g)
    let res = wrench
        .iter()
        .enumerate()
        .map(|(a, &ga)| {
            let r = dot(g.row(a), lambda) + ga;
            r * r
        })
        .sum::<R>()
        .sqrt();
    Ok(LeastNorm::from_svd(&s, res))
}

/// Least-norm contact forces that produce joint loads `tau` (28.27):
/// `lambda = (J^T)^+ tau`; every solution is `lambda + N(J^T) eta`, with
/// N(J^T) left in [`SubspaceWorkspace::null_jt`]. `tau` has n_q entries,
/// `lambda` l. The residual is ||J^T lambda - tau||.
pub fn contact_force_for_torque<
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
    tau: &[R],
    lambda: &mut [R],
    ws: &mut SubspaceWorkspace<W, Q2, X, U, V, K, R>,
) -> Result<LeastNorm, Error> {
    settings.validate()?;
    check_shapes(sys)?;
    let (l, n_q, j) = (sys.l(), sys.n_q(), &sys.j);
    let a = Operator {
        m: n_q,
        n: l,
        name: 'J',
        rhs: 'b',
    };
    let fill = |k, c: &mut [R]| fill_row(j, k, c);
    let s = decompose_and_solve(
        &mut ws.work.svd,
        &mut ws.bases.null_jt,
        a,
        settings,
        fill,
        (tau, lambda),
    )?;
    let jt_lambda = |k: usize| -> R {
        lambda
            .iter()
            .enumerate()
            .map(|(i, &v)| j.get(i, k) * v)
            .sum()
    };
    Ok(LeastNorm::from_svd(&s, residual(tau, jt_lambda)))
}
