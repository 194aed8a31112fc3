//! The independent check of an LP1 point (section 28.5.1, (28.37)–(28.40)),
//! on points whose violations are worked out by hand: four frictionless
//! contacts on the unit circle at 0, 90, 180 and 270 degrees, normals
//! pointing at the centre, so G_n's force rows are the normals, its torque
//! row is 0, and lambda = (1, 1, 1, 1), d = 1 satisfies every row exactly.
//! Each row `a^T x (rel) b` contributes `violation / (1 + sum |a_k x_k| + |b|)`.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use grasp_kernel::closure::{Lp1Variant, lp1_violation};
use grasp_kernel::lp::verify::{VERIFY_FACTOR, accepts, tolerance};
use grasp_kernel::{Contact, ContactModel, Error, Grasp, Settings, SimplexSettings, Space, System};

type Sys = System<4, 64>;

fn square() -> Sys {
    let mut g = Grasp::<4, 1>::new(Space::Planar);
    for (p, n) in [
        ([1.0, 0.0], [-1.0, 0.0]),
        ([-1.0, 0.0], [1.0, 0.0]),
        ([0.0, 1.0], [0.0, -1.0]),
        ([0.0, -1.0], [0.0, 1.0]),
    ] {
        let c = Contact::new([p[0], p[1], 0.0], [n[0], n[1], 0.0], ContactModel::PwoF);
        g.push_contact(c).unwrap();
    }
    let mut sys = Sys::new();
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    sys
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-15, "{a} != {b}");
}

#[test]
fn the_balanced_point_satisfies_every_row() {
    let sys = square();
    let v = lp1_violation(&sys, None, Lp1Variant::Standard, &[1.0; 4], 1.0).unwrap();
    assert_eq!(v, 0.0);
    let v = lp1_violation(&sys, None, Lp1Variant::Binary, &[1.0; 4], 0.0).unwrap();
    assert_eq!(v, 0.0);
}

#[test]
fn an_unbalanced_point_violates_the_force_row() {
    let sys = square();
    let lambda = [1.5, 1.0, 1.0, 1.0];
    // f_x row: -1.5 + 1 = -0.5, |terms| 2.5: 0.5 / 3.5 = 1/7. The sum row
    // 4.5 <= 4 is violated by 0.5 / (1 + 4.5 + 4) = 1/19, less.
    let v = lp1_violation(&sys, None, Lp1Variant::Standard, &lambda, 1.0).unwrap();
    close(v, 1.0 / 7.0);
    // Only the f_y row (0-based 1) tested: it balances; the sum row remains.
    let v = lp1_violation(&sys, Some(&[1]), Lp1Variant::Standard, &lambda, 1.0).unwrap();
    close(v, 1.0 / 19.0);
}

#[test]
fn a_margin_above_the_intensities_violates_the_bound_rows() {
    let sys = square();
    // lambda_i >= d with d = 1.5: 0.5 / (1 + 1 + 1.5) = 1/7 for every contact.
    let v = lp1_violation(&sys, None, Lp1Variant::Standard, &[1.0; 4], 1.5).unwrap();
    close(v, 1.0 / 7.0);
    // The binary variant's rows are lambda >= 1, whatever d is given.
    let v = lp1_violation(&sys, None, Lp1Variant::Binary, &[0.5; 4], 0.0).unwrap();
    close(v, 0.5 / 2.5);
}

#[test]
fn the_signed_variant_needs_the_sum_equal_to_n_c() {
    let sys = square();
    let signed = Lp1Variant::Signed { big: 10.0 };
    // 1^T lambda = 2 against = 4: 2 / (1 + 2 + 4) = 2/7; the Standard
    // variant's <= 4 holds.
    let v = lp1_violation(&sys, None, signed, &[0.5; 4], 0.25).unwrap();
    close(v, 2.0 / 7.0);
    let v = lp1_violation(&sys, None, Lp1Variant::Standard, &[0.5; 4], 0.25).unwrap();
    assert_eq!(v, 0.0);
}

#[test]
fn a_nan_is_an_infinite_violation_and_a_short_point_an_error() {
    let sys = square();
    let v = lp1_violation(
        &sys,
        None,
        Lp1Variant::Standard,
        &[f64::NAN, 1.0, 1.0, 1.0],
        1.0,
    );
    assert_eq!(v.unwrap(), f64::INFINITY);
    let e = lp1_violation(&sys, None, Lp1Variant::Standard, &[1.0; 3], 1.0).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Dimension {
                expected: 4,
                found: 3,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn the_check_accepts_up_to_its_tolerance() {
    let mut lp = SimplexSettings::DEFAULT;
    lp.feasibility_abs = 1e-6;
    lp.feasibility_rel = 1e-7;
    // VERIFY_FACTOR (10) times the sum of the two feasibility tolerances.
    assert_eq!(VERIFY_FACTOR, 10.0);
    close(tolerance(&lp), 1.1e-5);
    let t = tolerance(&lp);
    assert!(accepts(t, &lp) && accepts(0.0, &lp));
    assert!(!accepts(t * (1.0 + f64::EPSILON), &lp));
    assert!(!accepts(f64::NAN, &lp) && !accepts(f64::INFINITY, &lp));
}

/// LP1's own point, read back with `lp1_lambda`, passes the check for each
/// variant: n_c intensities, lambda >= 1 for the binary variant (its
/// variables are lambda itself) and lambda = mu + d otherwise.
#[test]
fn each_variants_point_is_read_back_and_passes() {
    use grasp_kernel::closure::{lp1, lp1_lambda};
    use grasp_kernel::simplex::{SimplexWorkspace, Status};
    let sys = square();
    let lp = SimplexSettings::DEFAULT;
    let mut ws = Box::new(SimplexWorkspace::<256, 32>::new());
    for (variant, d_of) in [
        (Lp1Variant::Binary, None),
        (Lp1Variant::Standard, Some(1.0)),
        (Lp1Variant::Signed { big: 10.0 }, Some(1.0)),
    ] {
        let r = lp1(&sys, None, variant, &lp, &mut ws).unwrap();
        assert_eq!(r.status, Status::Optimal, "{variant:?}");
        let mut lambda = [f64::NAN; 4];
        assert_eq!(
            lp1_lambda(&ws, variant, &mut lambda).unwrap(),
            4,
            "{variant:?}"
        );
        // d* = 1 for the square (lambda = 1 balances it and 1^T lambda <= 4).
        if let Some(d) = d_of {
            close(r.objective, d);
        }
        let d = d_of.unwrap_or(0.0);
        let v = lp1_violation(&sys, None, variant, &lambda, d).unwrap();
        assert!(accepts(v, &lp), "{variant:?}: {v}");
        assert!(
            lambda.iter().all(|&x| x >= d - 1e-12),
            "{variant:?}: {lambda:?}"
        );
        if variant == Lp1Variant::Binary {
            assert!(lambda.iter().all(|&x| x >= 1.0 - 1e-9), "{lambda:?}");
        }
    }
}
