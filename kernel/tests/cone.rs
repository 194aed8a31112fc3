//! Friction cones: faces against generators, inscribed inside circumscribed.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]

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
