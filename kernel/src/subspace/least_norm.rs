//! Least-norm solutions and their null-space parametrisations
//! (28.24)–(28.27), from the kernel's SVD pseudoinverse.

use super::{LeastNorm, SubspaceWorkspace, check_system, fill_col, fill_row};
use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::mat::dot;
use crate::system::System;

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
