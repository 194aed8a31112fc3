//! Friction cones: faces against generators, inscribed inside circumscribed.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]

mod common;

use grasp_kernel::cone::{self, Approximation, ConeSettings};
use grasp_kernel::{ContactModel, Mat, Space};
use proptest::prelude::*;

fn settings(n_g: usize, circ: bool) -> ConeSettings {
    ConeSettings {
        generators: n_g,
        approximation: if circ {
            Approximation::Circumscribed
        } else {
            Approximation::Inscribed
        },
        characteristic_length: 0.7,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Every face row is >= 0 on every generator of its own cone and = 0 on
    /// exactly the two (HF) or three (SF) generators it passes through.
    #[test]
    fn faces_support_their_generators(
        sf in any::<bool>(), n_g in 3usize..20, circ in any::<bool>(),
        mu in 0.05..3.0f64, torsion in 0.05..2.0f64,
    ) {
        let model = if sf { ContactModel::SF } else { ContactModel::HF };
        let c = settings(n_g, circ);
        let mut s = Mat::<2048>::new();
        let mut f = Mat::<2048>::new();
        cone::generators(0, model, Space::Spatial, mu, torsion, &c, &mut s).unwrap();
        cone::faces(0, model, Space::Spatial, mu, torsion, &c, &mut f).unwrap();
        prop_assert_eq!(f.cols(), s.rows());
        prop_assert_eq!(f.rows(), if sf { 2 * n_g } else { n_g });
        let scale = 1.0 + mu + torsion;
        for r in 0..f.rows() {
            let force = (0..3).map(|a| f.get(r, a).powi(2)).sum::<f64>().sqrt();
            prop_assert!((force - 1.0).abs() < 1e-12, "force part unit");
            let mut zeros = 0;
            for g in 0..s.cols() {
                let v: f64 = (0..s.rows()).map(|a| f.get(r, a) * s.get(a, g)).sum();
                prop_assert!(v > -1e-12 * scale, "face {r} negative on generator {g}: {v}");
                if v.abs() <= 1e-12 * scale { zeros += 1; }
            }
            prop_assert_eq!(zeros, if sf { 3 } else { 2 });
            // The cone's axis is strictly inside.
            prop_assert!(f.get(r, 0) > 0.0);
        }
    }

    /// The inscribed cone lies inside the circumscribed one: every inscribed
    /// generator satisfies the circumscribed faces, and the circumscribed
    /// faces touch the Coulomb circle (distance from the axis equals mu).
    #[test]
    fn inscribed_inside_circumscribed(n_g in 3usize..20, mu in 0.05..3.0f64) {
        let mut s = Mat::<256>::new();
        let mut f = Mat::<256>::new();
        cone::generators(0, ContactModel::HF, Space::Spatial, mu, 0.0, &settings(n_g, false), &mut s).unwrap();
        cone::faces(0, ContactModel::HF, Space::Spatial, mu, 0.0, &settings(n_g, true), &mut f).unwrap();
        for r in 0..f.rows() {
            for g in 0..s.cols() {
                let v: f64 = (0..3).map(|a| f.get(r, a) * s.get(a, g)).sum();
                prop_assert!(v >= -1e-12);
            }
            // Face r: a fn + b ft + c fo = 0 at fn = 1 is a line at distance
            // |a| / sqrt(b^2 + c^2) from the axis: mu for a circumscribed face.
            let (a, b, c) = (f.get(r, 0), f.get(r, 1), f.get(r, 2));
            prop_assert!((a / (b * b + c * c).sqrt() - mu).abs() < 1e-9 * (1.0 + mu));
        }
    }
}

#[test]
fn zero_torsion_soft_finger_forces_zero_moment() {
    let mut f = Mat::<256>::new();
    cone::faces(
        0,
        ContactModel::SF,
        Space::Spatial,
        1.0,
        0.0,
        &ConeSettings::DEFAULT,
        &mut f,
    )
    .unwrap();
    assert_eq!(f.rows(), 8 + 2);
    assert_eq!(f.row(8), &[0.0, 0.0, 0.0, 1.0]);
    assert_eq!(f.row(9), &[0.0, 0.0, 0.0, -1.0]);
}

/// `ConeSettings::validate` at the edges of what it accepts: n_g from 3 to
/// `MAX_GENERATORS` (fewer is a bad setting naming `cone.generators`, more a
/// capacity error naming the limit), b finite and positive (0, negative, NaN
/// and infinite are bad settings naming `cone.characteristic_length`; the
/// smallest positive normal number is accepted).
#[test]
fn cone_settings_are_checked_at_their_edges() {
    use grasp_kernel::Error;
    use grasp_kernel::cone::MAX_GENERATORS;
    let with = |n_g: usize, b: f64| ConeSettings {
        generators: n_g,
        characteristic_length: b,
        ..ConeSettings::DEFAULT
    };
    for n_g in [3, 4, MAX_GENERATORS] {
        assert_eq!(with(n_g, 1.0).validate(), Ok(()), "n_g = {n_g}");
    }
    for n_g in [0, 2] {
        assert_eq!(
            with(n_g, 1.0).validate(),
            Err(Error::BadSetting {
                name: "cone.generators"
            }),
            "n_g = {n_g}"
        );
    }
    match with(MAX_GENERATORS + 1, 1.0).validate() {
        Err(Error::Capacity {
            needed, capacity, ..
        }) => assert_eq!((needed, capacity), (MAX_GENERATORS + 1, MAX_GENERATORS)),
        other => panic!("n_g = MAX_GENERATORS + 1: {other:?}"),
    }
    for b in [f64::MIN_POSITIVE, 1e-3, 1.0, 1e300] {
        assert_eq!(with(8, b).validate(), Ok(()), "b = {b:e}");
    }
    for b in [0.0, -0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            with(8, b).validate(),
            Err(Error::BadSetting {
                name: "cone.characteristic_length"
            }),
            "b = {b:e}"
        );
    }
}

/// A torsion coefficient so small that b upsilon is denormal (1e-310: its
/// reciprocal overflows) is no torsion at all: the SF cone gets the
/// zero-torsion faces, n_g + 2 rows with the two moment rows fo = 0, every
/// entry finite. Treating it as a bipyramid would give 2 n_g rows with
/// infinite moment coefficients 1 / (b upsilon).
#[test]
fn a_denormal_torsion_is_no_torsion() {
    let upsilon = 1e-310;
    assert!(upsilon < f64::MIN_POSITIVE && (1.0 / upsilon).is_infinite());
    let cone = ConeSettings::DEFAULT;
    assert_eq!(
        cone::face_count(ContactModel::SF, Space::Spatial, 1.0, upsilon, &cone),
        cone.generators + 2
    );
    let mut f = Mat::<256>::new();
    cone::faces(
        0,
        ContactModel::SF,
        Space::Spatial,
        1.0,
        upsilon,
        &cone,
        &mut f,
    )
    .unwrap();
    assert_eq!(f.rows(), cone.generators + 2);
    let n_g = cone.generators;
    assert_eq!(f.row(n_g), &[0.0, 0.0, 0.0, 1.0]);
    assert_eq!(f.row(n_g + 1), &[0.0, 0.0, 0.0, -1.0]);
    for r in 0..f.rows() {
        assert!(
            f.row(r).iter().all(|v| v.is_finite()),
            "row {r}: {:?}",
            f.row(r)
        );
    }
}

/// The planar generators (28.43 in the plane): a hard finger's two edges of
/// the friction cone, (1, mu) and (1, -mu), one per column.
#[test]
fn planar_generators_are_one_and_plus_minus_mu() {
    let mut s = Mat::<16>::new();
    cone::generators(
        0,
        ContactModel::HF,
        Space::Planar,
        0.3,
        0.0,
        &ConeSettings::DEFAULT,
        &mut s,
    )
    .unwrap();
    assert_eq!((s.rows(), s.cols()), (2, 2));
    assert_eq!([s.get(0, 0), s.get(1, 0)], [1.0, 0.3]);
    assert_eq!([s.get(0, 1), s.get(1, 1)], [1.0, -0.3]);
}

/// A frictionless soft finger (mu = 0, upsilon > 0) has no friction
/// polygon to build a bipyramid on: its cone is fn >= 0 with ft = fo = 0
/// and |m| <= b upsilon fn, written as the n_g + 2 rows of the
/// non-bipyramid form (n_g rows (0, -cos, -sin, 0) and the two torsion
/// rows), and counted as such.
#[test]
fn a_frictionless_soft_finger_is_not_a_bipyramid() {
    let c = ConeSettings::DEFAULT;
    let n_g = c.generators;
    assert_eq!(
        cone::face_count(ContactModel::SF, Space::Spatial, 0.0, 0.5, &c),
        n_g + 2
    );
    let mut f = Mat::<256>::new();
    cone::faces(0, ContactModel::SF, Space::Spatial, 0.0, 0.5, &c, &mut f).unwrap();
    assert_eq!(f.rows(), n_g + 2);
    for r in 0..n_g {
        let row = f.row(r);
        assert_eq!((row[0], row[3]), (0.0, 0.0), "row {r}: {row:?}");
        assert!(
            (row[1].hypot(row[2]) - 1.0).abs() < 1e-12,
            "row {r}: {row:?}"
        );
    }
    // |m| <= b upsilon fn with b = 1: (0.5, 0, 0, -1) and (0.5, 0, 0, 1),
    // up to a positive scale of each row.
    for (r, sign) in [(n_g, -1.0), (n_g + 1, 1.0)] {
        let row = f.row(r);
        assert!(
            row[0] > 0.0 && row[1] == 0.0 && row[2] == 0.0,
            "row {r}: {row:?}"
        );
        assert!(
            (row[3] / row[0] - sign * 2.0).abs() < 1e-12,
            "row {r}: {row:?}"
        );
    }
}

/// `FaceAngles` holds the n_g it was made for (clamped to
/// `MAX_GENERATORS`) and follows `set`.
#[test]
fn face_angles_know_their_generator_count() {
    use grasp_kernel::cone::{FaceAngles, MAX_GENERATORS};
    let mut a = FaceAngles::<f64>::new(8);
    assert_eq!(a.generators(), 8);
    a.set(5);
    assert_eq!(a.generators(), 5);
    assert_eq!(
        FaceAngles::<f64>::new(MAX_GENERATORS + 3).generators(),
        MAX_GENERATORS
    );
}

/// The composite F (28.46) stacks each contact's F_i at its row and column
/// offsets: Example 1 with a frictionless soft finger first (n_g + 2 rows,
/// columns 1-4) and a hard finger second (n_g rows, columns 5-7), each
/// block equal to that contact's own `faces`, zero elsewhere.
#[test]
fn the_composite_f_stacks_each_contacts_faces() {
    let mut g = common::example_1([ContactModel::SF, ContactModel::HF]);
    g.contacts_mut()[0].mu = 0.0;
    let mut sys = grasp_kernel::System::<16, 4096>::new();
    g.system_into(&grasp_kernel::Settings::DEFAULT, &mut sys)
        .unwrap();
    let c = ConeSettings::DEFAULT;
    let n_g = c.generators;
    assert_eq!(cone::friction_rows(&sys, &c), (n_g + 2) + n_g);
    let mut f = Mat::<512>::new();
    cone::friction_constraints(&sys, &c, &mut f).unwrap();
    assert_eq!((f.rows(), f.cols()), (2 * n_g + 2, 7));
    let mut f1 = Mat::<256>::new();
    cone::faces(0, ContactModel::SF, Space::Spatial, 0.0, 0.5, &c, &mut f1).unwrap();
    let mut f2 = Mat::<256>::new();
    cone::faces(1, ContactModel::HF, Space::Spatial, 1.0, 0.5, &c, &mut f2).unwrap();
    for r in 0..f.rows() {
        for k in 0..7 {
            let want = match (r < n_g + 2, k < 4) {
                (true, true) => f1.get(r, k),
                (false, false) => f2.get(r - (n_g + 2), k - 4),
                _ => 0.0,
            };
            assert_eq!(f.get(r, k), want, "F row {} column {}", r + 1, k + 1);
        }
    }
}

/// e (LP2, LP3) selects each contact's normal component: Example 1 (SF
/// columns 1-4, HF columns 5-7) gives e = (1, 0, 0, 0, 1, 0, 0); a longer
/// buffer is zero past l, a shorter one is a dimension error naming e.
#[test]
fn the_normal_selector_picks_each_contacts_normal_column() {
    use grasp_kernel::Error;
    let g = common::example_1([ContactModel::SF, ContactModel::HF]);
    let mut sys = grasp_kernel::System::<16, 4096>::new();
    g.system_into(&grasp_kernel::Settings::DEFAULT, &mut sys)
        .unwrap();
    let mut e = [7.0; 9];
    cone::normal_selector(&sys, &mut e).unwrap();
    assert_eq!(e, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
    let mut exact = [7.0; 7];
    cone::normal_selector(&sys, &mut exact).unwrap();
    assert_eq!(exact, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    assert_eq!(
        cone::normal_selector(&sys, &mut [0.0; 6]),
        Err(Error::Dimension {
            name: 'e',
            expected: 7,
            found: 6
        })
    );
}
