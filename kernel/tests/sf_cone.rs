//! The soft-finger cone at b != 1 and upsilon != 1, against generators and
//! faces written here from SPEC.md section 5 (oracle/mod.rs): S_i (28.44)
//! is (1, mu cos(2 pi k / n_g), mu sin(2 pi k / n_g), 0), k = 1..n_g, and
//! (1, 0, 0, +-b upsilon); F_i's 2 n_g rows are the facets through
//! (s_k, s_(k+1), apex+-). And LP2 at b != 1 against the oracle whose F is
//! built in the test.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]

mod oracle;

use grasp_kernel::cone::{self, Approximation, ConeSettings};
use grasp_kernel::force::{self, CapsForceWorkspace};
use grasp_kernel::simplex::SimplexSettings;
use grasp_kernel::{ContactModel, Mat, Space};
use oracle::{SphereContact, check_lp2, contact_faces, sf_generators, sphere_grasp};

/// (b, upsilon) pairs with b upsilon away from 1 and b, upsilon != 1.
const CASES: [(f64, f64); 4] = [(0.5, 0.3), (2.0, 1.7), (0.05, 4.0), (3.0, 0.2)];

fn cones() -> Vec<ConeSettings> {
    let mut out = Vec::new();
    for &(b, _) in &CASES {
        for n_g in [3, 5, 8] {
            for approximation in [Approximation::Inscribed, Approximation::Circumscribed] {
                out.push(ConeSettings {
                    generators: n_g,
                    approximation,
                    characteristic_length: b,
                });
            }
        }
    }
    out
}

/// Every row of `expected` equals some row of `got` to `tol` (and the counts
/// agree): the same set, in any order.
fn same_rows(got: &[Vec<f64>], expected: &[Vec<f64>], tol: f64, what: &str) {
    assert_eq!(got.len(), expected.len(), "{what}: row count");
    for e in expected {
        assert!(
            got.iter()
                .any(|g| g.len() == e.len() && g.iter().zip(e).all(|(a, b)| (a - b).abs() <= tol)),
            "{what}: {e:?} not among {got:?}"
        );
    }
}

#[test]
fn sf_generators_follow_spec_at_b_and_torsion_not_1() {
    for c in cones() {
        for &(_, torsion) in &CASES {
            let mu = 0.6;
            let mut s = Mat::<512>::new();
            cone::generators(0, ContactModel::SF, Space::Spatial, mu, torsion, &c, &mut s).unwrap();
            let got: Vec<Vec<f64>> = (0..s.cols())
                .map(|k| (0..s.rows()).map(|a| s.get(a, k)).collect())
                .collect();
            let expected: Vec<Vec<f64>> = sf_generators(mu, torsion, &c)
                .iter()
                .map(|g| g.to_vec())
                .collect();
            same_rows(
                &got,
                &expected,
                1e-14,
                &format!("S_i, {c:?}, upsilon = {torsion}"),
            );
        }
    }
}

#[test]
fn sf_faces_follow_spec_at_b_and_torsion_not_1() {
    for c in cones() {
        for &(_, torsion) in &CASES {
            let mu = 0.6;
            let mut f = Mat::<512>::new();
            cone::faces(0, ContactModel::SF, Space::Spatial, mu, torsion, &c, &mut f).unwrap();
            let got: Vec<Vec<f64>> = (0..f.rows()).map(|r| f.row(r).to_vec()).collect();
            let expected = contact_faces(ContactModel::SF, Space::Spatial, mu, torsion, &c);
            // The m_n entries are up to 1 / (b upsilon) = 100 here.
            same_rows(
                &got,
                &expected,
                1e-12,
                &format!("F_i, {c:?}, upsilon = {torsion}"),
            );
        }
    }
}

/// Three SF contacts where the torsion bound binds: LP2 at b = 0.5 and b = 2
/// agrees with the oracle, d* depends on b upsilon only (b = 2, upsilon =
/// 0.1 is b = 0.5, upsilon = 0.4), and a longer b (a wider torsion
/// interval) never lowers d*.
#[test]
fn lp2_at_b_not_1_matches_the_oracle() {
    let grasp = |torsion: f64| -> Box<oracle::Sys> {
        let contacts: [SphereContact; 3] = [
            (2.74, 0.33, -0.03, 0.43, torsion, true),
            (4.84, -0.77, 0.28, 0.63, torsion, true),
            (0.66, 0.13, -0.21, 0.33, torsion, true),
        ];
        sphere_grasp(&contacts)
    };
    let lp2 = |sys: &oracle::Sys, c: &ConeSettings| {
        let mut ws = Box::new(CapsForceWorkspace::new());
        let o = force::lp2(sys, c, &SimplexSettings::DEFAULT, &mut ws).unwrap();
        let d = o.d.unwrap();
        let lambda: Vec<f64> = (0..sys.l()).map(|k| ws.lp.value(k)).collect();
        check_lp2(sys, c, d, &lambda, 1e-9 * (1.0 + d)).unwrap();
        d
    };
    let c = |b: f64| ConeSettings {
        characteristic_length: b,
        ..ConeSettings::DEFAULT
    };
    let mut last = 0.0;
    for b in [0.05, 0.5, 2.0, 8.0] {
        let d = lp2(&grasp(0.1), &c(b));
        assert!(d >= last - 1e-12, "b = {b}: d* {d} below {last}");
        last = d;
    }
    let a = lp2(&grasp(0.1), &c(2.0));
    let b = lp2(&grasp(0.4), &c(0.5));
    assert!((a - b).abs() <= 1e-12, "b upsilon = 0.2 twice: {a} vs {b}");
    let (narrow, wide) = (lp2(&grasp(0.1), &c(0.05)), lp2(&grasp(0.1), &c(8.0)));
    assert!(
        wide > narrow + 1e-2,
        "the torsion bound should bind: {narrow} vs {wide}"
    );
}
