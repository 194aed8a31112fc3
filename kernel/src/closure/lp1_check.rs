//! The independent check of an LP1 point (section 28.5.1): how far a
//! candidate `(lambda, d)` is from satisfying the printed program
//!
//! ```text
//! G_n lambda = 0          (28.37)
//! lambda - 1 d >= 0       (28.38)
//! 1^T lambda <= n_c       (28.40)   (= n_c for Lp1Variant::Signed)
//! ```
//!
//! with the rows rebuilt from G_n, never from a simplex tableau. Each row
//! `a^T x (rel) b` contributes `violation / (1 + sum_k |a_k x_k| + |b|)` and
//! the check returns the largest (NaN counts as infinite). The Form Closure
//! Test accepts its own LP1 point only when this is at most
//! [`crate::lp::verify::tolerance`]; [`lp1_violation`] offers the same check
//! for a point from anywhere (another solver, a stored certificate).
//! For [`Lp1Variant::Binary`] the rows are `G_n lambda = 0` and
//! `lambda >= 1` (d is not used).

use super::form::{Lp1Variant, RowSet, check_variant, gn};
use crate::error::Error;
use crate::linalg::real::Real;
use crate::lp::verify::Violation;
use crate::mat::at;
use crate::simplex::Relation;
use crate::system::System;

/// The largest relative violation of LP1's rows (or the variant's) by
/// `(lambda, d)`, over the wrench rows `rows` (`None`: all n_nu; 0-based, as
/// in [`super::form_closure`]). `lambda` must have n_c entries
/// ([`Error::Dimension`] otherwise).
pub fn lp1_violation<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    rows: Option<&[usize]>,
    variant: Lp1Variant,
    lambda: &[R],
    d: R,
) -> Result<f64, Error> {
    sys.require_contacts()?;
    check_variant(variant)?;
    let set = RowSet::new(sys.n_nu(), rows)?;
    let n_c = sys.n_c();
    if lambda.len() != n_c {
        return Err(Error::Dimension {
            name: 'x',
            expected: n_c,
            found: lambda.len(),
        });
    }
    let d = match variant {
        Lp1Variant::Binary => R::ONE,
        _ => d,
    };
    Ok(point_violation(sys, &set, variant, |i| at(lambda, i), d).to_f64())
}

/// The check on validated input: `lambda(i)` for i < n_c, and the bound d
/// of the rows (28.38) (1 for the binary variant).
pub(super) fn point_violation<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    set: &RowSet,
    variant: Lp1Variant,
    lambda: impl Fn(usize) -> R,
    d: R,
) -> R {
    let n_c = sys.n_c();
    let mut v = Violation::<R>::default();
    for &a in set.as_slice() {
        v.dot_row(
            (0..n_c).map(|i| gn(sys, a, i)),
            (0..n_c).map(&lambda),
            Relation::Eq,
            R::ZERO,
        );
    }
    let (mut total, mut total_abs) = (R::ZERO, R::ZERO);
    for i in 0..n_c {
        let x = lambda(i);
        v.row(x, x.abs(), Relation::Ge, d);
        total += x;
        total_abs += x.abs();
    }
    let nc = R::from_f64(n_c as f64);
    match variant {
        Lp1Variant::Binary => {}
        Lp1Variant::Standard => v.row(total, total_abs, Relation::Le, nc),
        Lp1Variant::Signed { .. } => v.row(total, total_abs, Relation::Eq, nc),
    }
    v.0
}
