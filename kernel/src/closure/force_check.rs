//! The independent checks of an LP2 and an LP3 point (section 28.5.2): how
//! far a candidate `(lambda, d)` is from satisfying the printed programs
//!
//! ```text
//! LP2: G lambda = 0,  F lambda - 1 d >= 0,  d >= 0,  e lambda <= n_c
//! LP3: G lambda = 0,  J^T lambda = 0,  E^T lambda - 1 d >= 0,  d >= 0,
//!      e lambda <= n_c
//! ```
//!
//! with the rows rebuilt from G, F (28.45, 28.46) and J, never from a simplex
//! tableau; e (and E^T) select the normal component of each contact, the
//! first of its block in lambda (contact-frame order (n, t, o), see
//! [`crate::cone`]). Each row `a^T x (rel) b` contributes
//! `violation / (1 + sum_k |a_k x_k| + |b|)` and a check returns the largest
//! (NaN counts as infinite). The Approximate Force Closure Test accepts its
//! own LP2 and LP3 points only when this is at most
//! [`crate::lp::verify::tolerance`] ([`crate::lp::verify::accepts`]);
//! [`lp2_violation`] and [`lp3_violation`] offer the same checks for a point
//! from anywhere (another solver, a stored certificate).

use super::force::Lp2Program;
use crate::error::Error;
use crate::linalg::mat::dot_abs;
use crate::linalg::real::Real;
use crate::lp::verify::Violation;
use crate::mat::at;
use crate::simplex::Relation;
use crate::system::System;

/// The largest relative violation of the printed LP2 by `(lambda, d)`.
/// `faces` is the composite face matrix F = Blockdiag(F_1, ..., F_nc)
/// (28.46), row-major, each row of l entries (one row of F per face of a
/// contact's cone, whatever the cone's construction); `lambda` must have l
/// entries and `faces` a multiple of l ([`Error::Dimension`] otherwise).
pub fn lp2_violation<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    faces: &[R],
    lambda: &[R],
    d: R,
) -> Result<f64, Error> {
    check_point(sys, lambda)?;
    let l = sys.l();
    if !faces.len().is_multiple_of(l) {
        return Err(Error::Dimension {
            name: 'F',
            expected: faces.len().div_ceil(l) * l,
            found: faces.len(),
        });
    }
    let program = Lp2Program {
        rhs: &[],
        budget: R::from_f64(sys.n_c() as f64),
        d_lower: R::ZERO,
    };
    let rows = faces.chunks_exact(l).map(|row| (0, row));
    Ok(lp2_point(sys, &program, rows, lambda, d))
}

/// The largest relative violation of the printed LP3 by `(lambda, d)`
/// (J from `sys`); `lambda` must have l entries ([`Error::Dimension`]
/// otherwise).
pub fn lp3_violation<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    lambda: &[R],
    d: R,
) -> Result<f64, Error> {
    check_point(sys, lambda)?;
    Ok(lp3_point(sys, lambda, d))
}

fn check_point<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    lambda: &[R],
) -> Result<(), Error> {
    sys.require_contacts()?;
    if lambda.len() != sys.l() {
        return Err(Error::Dimension {
            name: 'x',
            expected: sys.l(),
            found: lambda.len(),
        });
    }
    Ok(())
}

/// The LP2 check on validated input: the rows of `program` and the face
/// rows `faces`, each `(first column in lambda, entries)`.
pub(crate) fn lp2_point<'f, const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    program: &Lp2Program<'_, R>,
    faces: impl IntoIterator<Item = (usize, &'f [R])>,
    lambda: &[R],
    d: R,
) -> f64 {
    let mut v = Violation(R::ZERO);
    common_rows(sys, program.rhs, program.budget, lambda, &mut v);
    let lower = if program.d_lower.is_finite() {
        program.d_lower
    } else {
        d
    };
    v.row(d, d.abs(), Relation::Ge, lower);
    for (offset, face) in faces {
        let (sum, abs) = dot_abs(face.iter().copied(), lambda.iter().skip(offset).copied());
        v.row(sum - d, abs + d.abs(), Relation::Ge, R::ZERO);
    }
    v.0.to_f64()
}

/// The LP3 check on validated input.
pub(crate) fn lp3_point<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    lambda: &[R],
    d: R,
) -> f64 {
    let mut v = Violation(R::ZERO);
    common_rows(sys, &[], R::from_f64(sys.n_c() as f64), lambda, &mut v);
    v.row(d, d.abs(), Relation::Ge, R::ZERO);
    let l = sys.l();
    for q in 0..sys.n_q() {
        v.dot_row(
            (0..l).map(|k| sys.j.get(k, q)),
            lambda.iter().copied(),
            Relation::Eq,
            R::ZERO,
        );
    }
    for b in sys.blocks() {
        let n = at(lambda, b.offset);
        v.row(n - d, n.abs() + d.abs(), Relation::Ge, R::ZERO);
    }
    v.0.to_f64()
}

/// `G lambda = rhs` (missing entries are 0) and `e lambda <= budget`.
fn common_rows<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    rhs: &[R],
    budget: R,
    lambda: &[R],
    v: &mut Violation<R>,
) {
    for a in 0..sys.n_nu() {
        let b = rhs.get(a).copied().unwrap_or(R::ZERO);
        v.dot_row(
            sys.g.row(a).iter().copied(),
            lambda.iter().copied(),
            Relation::Eq,
            b,
        );
    }
    let (sum, abs) = sys.blocks().iter().fold((R::ZERO, R::ZERO), |(s, t), b| {
        let n = at(lambda, b.offset);
        (s + n, t + n.abs())
    });
    v.row(sum, abs, Relation::Le, budget);
}
