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
use crate::simplex::{Relation, SimplexWorkspace};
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
    Ok(point_violation(sys, &set, variant, |i| at(lambda, i), d).to_f64())
}

/// Where LP1's point lies in a workspace that solved `variant`: n_c and
/// the d to add to each of the first n_c variables to get lambda (the
/// variables are mu = lambda - 1 d, then d; for the binary variant they
/// are lambda itself, d 0).
pub(super) fn point_in<const T: usize, const L: usize, R: Real>(
    ws: &SimplexWorkspace<T, L, R>,
    variant: Lp1Variant,
) -> (usize, R) {
    match variant {
        Lp1Variant::Binary => (ws.n_vars(), R::ZERO),
        _ => {
            let n_c = ws.n_vars().saturating_sub(1);
            (n_c, ws.value(n_c))
        }
    }
}

/// The check of the point `ws` holds after solving LP1 (`variant`) for
/// `sys` over `set`: lambda and d read as [`point_in`] says.
pub(super) fn workspace_violation<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    set: &RowSet,
    variant: Lp1Variant,
    ws: &SimplexWorkspace<T, L, R>,
) -> f64 {
    let (_, d) = point_in(ws, variant);
    point_violation(sys, set, variant, |i| ws.value(i) + d, d).to_f64()
}

/// The check on validated input: `lambda(i)` for i < n_c, and the bound d
/// of the rows (28.38) (not used by the binary variant, whose bound is 1).
pub(super) fn point_violation<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    set: &RowSet,
    variant: Lp1Variant,
    lambda: impl Fn(usize) -> R,
    d: R,
) -> R {
    let n_c = sys.n_c();
    let d = match variant {
        Lp1Variant::Binary => R::ONE,
        _ => d,
    };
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

#[cfg(test)]
mod tests {
    use super::{RowSet, workspace_violation};
    use crate::closure::{Lp1Variant, lp1_lambda};
    use crate::simplex::{SimplexSettings, SimplexWorkspace, Status};
    use crate::system::System;
    use crate::{Contact, ContactModel, Grasp, Settings, Space};

    /// The square of four frictionless planar contacts (left (-1, 0) and
    /// right (1, 1) along x, bottom (0, -1) and top (1, 1) along y): G_n
    /// lambda = 0 exactly for lambda = (a, a, a, a).
    fn square() -> System<4, 64> {
        let mut g = Grasp::<4, 1>::new(Space::Planar);
        for (p, n) in [
            ([-1.0, 0.0], [1.0, 0.0]),
            ([1.0, 1.0], [-1.0, 0.0]),
            ([0.0, -1.0], [0.0, 1.0]),
            ([1.0, 1.0], [0.0, -1.0]),
        ] {
            let c = Contact::new([p[0], p[1], 0.0], [n[0], n[1], 0.0], ContactModel::PwoF);
            let _ = g.push_contact(c);
        }
        let mut sys = System::new();
        let _ = g.system_into(&Settings::DEFAULT, &mut sys);
        sys
    }

    /// A workspace holding the point `x` (each variable fixed to its value).
    fn holding(x: &[f64]) -> SimplexWorkspace<16, 16> {
        let mut ws = SimplexWorkspace::new();
        let _ = ws.begin(x.len());
        for (j, &v) in x.iter().enumerate() {
            let _ = ws.set_bounds(j, v, v);
        }
        let r = ws.solve(&SimplexSettings::DEFAULT);
        assert_eq!(r.map(|r| r.status), Ok(Status::Optimal));
        ws
    }

    #[test]
    fn the_point_a_workspace_holds_is_checked_as_lambda() {
        let sys = square();
        let set = RowSet::new(3, None).unwrap();
        let std = Lp1Variant::Standard;
        // Standard: variables mu = lambda - d, then d. mu = 0, d = 1 is
        // lambda = (1, 1, 1, 1): every row holds, 1^T lambda = 4 = n_c.
        let v = workspace_violation(&sys, &set, std, &holding(&[0.0, 0.0, 0.0, 0.0, 1.0]));
        assert_eq!(v, 0.0);
        // mu_1 = 0.5: lambda = (1.5, 1, 1, 1) breaks the fx row of G_n
        // lambda = 0 by 0.5 over 1 + 1.5 + 1 and 1^T lambda <= 4 by 0.5
        // over 1 + 4.5 + 4: the larger, 0.5 / 3.5, is the violation.
        let v = workspace_violation(&sys, &set, std, &holding(&[0.5, 0.0, 0.0, 0.0, 1.0]));
        assert!((v - 0.5 / 3.5).abs() < 1e-15, "{v}");
        // Binary: lambda is x itself, with lambda >= 1: (1, 1, 1, 1) holds,
        // (0.5, 0.5, 0.5, 0.5) balances (G_n lambda = 0) but breaks
        // lambda >= 1 by 0.5 over 1 + 0.5 + 1.
        let bin = Lp1Variant::Binary;
        assert_eq!(
            workspace_violation(&sys, &set, bin, &holding(&[1.0; 4])),
            0.0
        );
        let v = workspace_violation(&sys, &set, bin, &holding(&[0.5; 4]));
        assert!((v - 0.5 / 2.5).abs() < 1e-15, "{v}");
        // The same reading gives lp1_lambda's lambda.
        let mut lambda = [0.0; 4];
        let ws = holding(&[0.5, 0.0, 0.0, 0.0, 1.0]);
        assert_eq!(lp1_lambda(&ws, std, &mut lambda), Ok(4));
        assert_eq!(lambda, [1.5, 1.0, 1.0, 1.0]);
        assert_eq!(lp1_lambda(&holding(&[0.5; 4]), bin, &mut lambda), Ok(4));
        assert_eq!(lambda, [0.5; 4]);
    }
}
