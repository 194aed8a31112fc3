//! The Form Closure Test (section 28.5.1): rank(G_n) then LP1 (28.36–28.40),
//! its variations, Table 28.6, Example 4, Nguyen's test (Fig. 28.9) and the
//! invariances of d*. Expected values come from the mathematics (null
//! vectors worked out by hand, stated beside each test) or from independent
//! computations here: microlp on LP1 as printed, and the sign pattern of the
//! cofactor null vector of a 3 x 4 G_n.

// Test helpers outside #[test] functions may unwrap and index (clippy.toml
// allows it only inside them).
#![allow(
    clippy::unwrap_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::needless_borrows_for_generic_args
)]

use grasp_kernel::closure::{self, Lp1Variant, Lp1Workspace, NotComputed, form_closure};
use grasp_kernel::nguyen::{self, NguyenSettings};
use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
use grasp_kernel::{Contact, ContactModel, Error, Grasp, Settings, Space, System};
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;

type Sys = System<16, 512>;
const S: Settings = Settings::DEFAULT;
const LP: SimplexSettings = SimplexSettings::DEFAULT;

fn unit3(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

fn spatial(points: &[[f64; 3]], normals: &[[f64; 3]]) -> Sys {
    let mut g = Grasp::<16, 1>::new(Space::Spatial);
    for (p, n) in points.iter().zip(normals) {
        g.push_contact(Contact::new(*p, unit3(*n), ContactModel::PwoF))
            .unwrap();
    }
    let mut sys = Sys::new();
    g.system_into(&S, &mut sys).unwrap();
    sys
}

fn planar(points: &[[f64; 2]], normals: &[[f64; 2]]) -> Sys {
    let mut g = Grasp::<16, 1>::new(Space::Planar);
    for (p, n) in points.iter().zip(normals) {
        let u = unit3([n[0], n[1], 0.0]);
        g.push_contact(Contact::new([p[0], p[1], 0.0], u, ContactModel::PwoF))
            .unwrap();
    }
    let mut sys = Sys::new();
    g.system_into(&S, &mut sys).unwrap();
    sys
}

fn test(sys: &Sys, rows: Option<&[usize]>, v: Lp1Variant) -> closure::FormClosure {
    let mut ws = Box::new(Lp1Workspace::new());
    let r = form_closure(sys, rows, v, &S, &LP, &mut ws).unwrap();
    // Re-verify any LP1 solution independently: G_n lambda = 0, lambda >= d,
    // the sum bound, and d itself.
    if let (Some(d), Lp1Variant::Standard | Lp1Variant::Signed { .. }) = (r.d, v) {
        let mut lambda = vec![0.0; sys.n_c()];
        closure::lp1_lambda(&ws.lp, v, &mut lambda).unwrap();
        let all: Vec<usize> = (0..sys.n_nu()).collect();
        for &a in rows.unwrap_or(&all) {
            let s: f64 = (0..sys.n_c())
                .map(|i| sys.g.get(a, sys.blocks()[i].offset) * lambda[i])
                .sum();
            assert!(s.abs() < 1e-9, "G_n lambda row {a} = {s}");
        }
        for &l in &lambda {
            assert!(l >= d - 1e-9, "lambda {l} < d {d}");
        }
        let sum: f64 = lambda.iter().sum();
        let nc = sys.n_c() as f64;
        match v {
            Lp1Variant::Standard => assert!(sum <= nc + 1e-9 && d >= -1e-12),
            _ => assert!((sum - nc).abs() < 1e-9),
        }
        // d is the smallest lambda at the optimum (otherwise d could grow).
        let min = lambda.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!((min - d).abs() < 1e-9 || d.abs() < 1e-12, "min {min} d {d}");
    }
    r
}

fn d_star(sys: &Sys) -> Option<f64> {
    test(sys, None, Lp1Variant::Standard).d
}

// ---- planar four contacts on the square [-1, 1]^2 ------------------------

/// Wrenches (n, c x n): (1, 0, -0.5), (-1, 0, -0.5), (0, 1, 0.5), (0, -1, 0.5).
/// They sum to zero, rank 3, so N(G_n) = span(1, 1, 1, 1): lambda = t 1 with
/// 4 t <= 4 gives d* = 1 exactly.
fn square_closed() -> Sys {
    planar(
        &[[-1.0, 0.5], [1.0, -0.5], [0.5, -1.0], [-0.5, 1.0]],
        &[[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]],
    )
}

#[test]
fn planar_four_contact_form_closure() {
    let r = test(&square_closed(), None, Lp1Variant::Standard);
    assert!(r.closed);
    assert_eq!(r.rank_gn, 3);
    assert!((r.d.unwrap() - 1.0).abs() < 1e-12, "{:?}", r.d);
}

#[test]
fn planar_four_contacts_full_rank_but_not_closed() {
    // Wrenches (1, 0, -0.5), (-1, 0, 0.5), (0, 1, 0.5), (0, -1, 0.5): rank 3,
    // and force balance forces lambda_3 = lambda_4 = 0 (moment 0.5
    // (lambda_3 + lambda_4) = 0 once lambda_1 = lambda_2): N(G_n) = span(1, 1, 0, 0).
    let sys = planar(
        &[[-1.0, 0.5], [1.0, 0.5], [0.5, -1.0], [-0.5, 1.0]],
        &[[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]],
    );
    let r = test(&sys, None, Lp1Variant::Standard);
    assert_eq!(r.rank_gn, 3);
    assert!(!r.closed);
    assert!(r.d.unwrap().abs() < 1e-12);
    // Signed variant: sum = 4 gives lambda = (2, 2, 0, 0), d* = 0.
    let s = test(&sys, None, Lp1Variant::Signed { big: 1e6 });
    assert!(s.d.unwrap().abs() < 1e-12);
    assert!(!test(&sys, None, Lp1Variant::Binary).closed);
}

#[test]
fn planar_face_centres_are_rank_deficient() {
    // Every normal through the centre: no moment, rank(G_n) = 2 < 3.
    let sys = planar(
        &[[-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]],
        &[[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]],
    );
    let r = test(&sys, None, Lp1Variant::Standard);
    assert!(!r.closed);
    assert_eq!(r.d, None);
    assert_eq!(r.rank_gn, 2);
    assert_eq!(
        r.reason,
        Some(NotComputed::RankDeficient { rank: 2, n_nu: 3 })
    );
    assert_eq!(r.reason.unwrap().to_string(), "rank(G_n) = 2 < n_nu = 3");
    assert_eq!(r.lp, None);
}

#[test]
fn signed_variant_measures_distance_from_closure() {
    // w1 = (1, 0, 0), w2 = (0, 1, 0), w3 = (-1, 0, 1), w4 = w1 + w2 + w3 =
    // (0, 1, 1) (force +y at (1, 0)): rank 3, N(G_n) = span(1, 1, 1, -1).
    // Standard: only lambda = 0 has lambda >= d >= 0, d* = 0. Signed: sum
    // 2 t = 4, lambda = (2, 2, 2, -2), d* = -2.
    let sys = planar(
        &[[0.0, 0.0], [0.0, 0.0], [0.0, 1.0], [1.0, 0.0]],
        &[[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, 1.0]],
    );
    let r = test(&sys, None, Lp1Variant::Standard);
    assert_eq!(r.rank_gn, 3);
    assert!(!r.closed && r.d.unwrap().abs() < 1e-12);
    let s = test(&sys, None, Lp1Variant::Signed { big: 1e6 });
    assert!(!s.closed);
    assert!((s.d.unwrap() + 2.0).abs() < 1e-12, "{:?}", s.d);
    // The bound binds when big < 2: the program becomes infeasible.
    let s = test(&sys, None, Lp1Variant::Signed { big: 1.0 });
    assert_eq!(s.d, None);
    assert_eq!(s.reason, Some(NotComputed::NoNormalisedNullVector));
    // On a closed grasp the variant agrees with LP1.
    let c = test(&square_closed(), None, Lp1Variant::Signed { big: 1e6 });
    assert!(c.closed && (c.d.unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn signed_variant_without_normalised_null_vector() {
    // Contacts 1 and 2 identical: N(G_n) = span(1, -1, 0, 0), whose sum is 0.
    let sys = planar(
        &[[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 1.0]],
        &[[1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]],
    );
    let s = test(&sys, None, Lp1Variant::Signed { big: 1e6 });
    assert_eq!(s.rank_gn, 3);
    assert_eq!(s.reason, Some(NotComputed::NoNormalisedNullVector));
    assert!(!s.closed);
}

#[test]
fn binary_variant() {
    let r = test(&square_closed(), None, Lp1Variant::Binary);
    assert!(r.closed);
    assert_eq!(r.d, None);
    assert_eq!(r.reason, Some(NotComputed::BinaryTest));
    assert_eq!(r.lp.unwrap().status, Status::Optimal);
}

// ---- Example 4: a translation-only disc, rows fx, fy ---------------------

fn disc(angles: &[f64]) -> Sys {
    let pts: Vec<[f64; 2]> = angles.iter().map(|a| [a.cos(), a.sin()]).collect();
    let nrm: Vec<[f64; 2]> = angles.iter().map(|a| [-a.cos(), -a.sin()]).collect();
    planar(&pts, &nrm)
}

#[test]
fn example_4_partial_form_closure_of_a_translating_disc() {
    use core::f64::consts::PI;
    let rows: &[usize] = &[0, 1];
    // One contact: rank 1 < 2.
    let r = test(&disc(&[0.3]), Some(rows), Lp1Variant::Standard);
    assert!(!r.closed);
    assert_eq!(
        r.reason,
        Some(NotComputed::RankDeficient { rank: 1, n_nu: 2 })
    );
    // Two opposite contacts: rank 1. Two at right angles: rank 2, N(G_n) = 0.
    let r = test(&disc(&[0.0, PI]), Some(rows), Lp1Variant::Standard);
    assert!(!r.closed && r.rank_gn == 1);
    let r = test(&disc(&[0.0, PI / 2.0]), Some(rows), Lp1Variant::Standard);
    assert!(!r.closed && r.rank_gn == 2 && r.d.unwrap().abs() < 1e-12);
    // Three normals 120 degrees apart positively span the plane:
    // N(G_n) = span(1, 1, 1), lambda = 1, d* = 1.
    let r = test(
        &disc(&[0.1, 0.1 + 2.0 * PI / 3.0, 0.1 + 4.0 * PI / 3.0]),
        Some(rows),
        Lp1Variant::Standard,
    );
    assert!(r.closed && r.rows == 2);
    assert!((r.d.unwrap() - 1.0).abs() < 1e-12);
    // Three normals within a half plane do not.
    let r = test(&disc(&[0.0, 0.5, 1.0]), Some(rows), Lp1Variant::Standard);
    assert!(!r.closed);
    // Without the partial selection the disc can spin: rank(G_n) = 2 < 3.
    let r = test(&disc(&[0.1, 2.2, 4.2]), None, Lp1Variant::Standard);
    assert_eq!(
        r.reason,
        Some(NotComputed::RankDeficient { rank: 2, n_nu: 3 })
    );
}

#[test]
fn bad_rows_and_inputs_are_errors() {
    let sys = square_closed();
    let mut ws = Box::new(Lp1Workspace::new());
    let e = |rows: &[usize]| {
        form_closure(
            &sys,
            Some(rows),
            Lp1Variant::Standard,
            &S,
            &LP,
            &mut ws.clone(),
        )
    };
    assert_eq!(e(&[0, 3]).unwrap_err(), Error::BadRow { row: 3 });
    assert_eq!(e(&[1, 1]).unwrap_err(), Error::BadRow { row: 1 });
    assert!(matches!(e(&[]), Err(Error::Capacity { .. })));
    let empty = Sys::new();
    assert_eq!(
        form_closure(&empty, None, Lp1Variant::Standard, &S, &LP, &mut ws).unwrap_err(),
        Error::EmptyGrasp
    );
    for big in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            form_closure(&sys, None, Lp1Variant::Signed { big }, &S, &LP, &mut ws),
            Err(Error::BadSetting { .. })
        ));
    }
    // Too small a workspace is a capacity error, before any work.
    let mut small = Box::new(closure::ClosureWorkspace::<8, 8, 64>::new());
    assert!(matches!(
        form_closure(&sys, None, Lp1Variant::Standard, &S, &LP, &mut small),
        Err(Error::Capacity { .. })
    ));
}

// ---- Table 28.6 and the cube / sphere statements --------------------------

/// Seven contacts on the cube [-1, 1]^3 (wrench = (n, c x n)):
///  1 (-1, -0.5, 0.2)  n +x: (1, 0, 0,  0, 0.2, 0.5)
///  2 (1, 0.5, -0.2)   n -x: (-1, 0, 0, 0, 0.2, 0.5)
///  3 (-0.5, -1, -0.2) n +y: (0, 1, 0,  0.2, 0, -0.5)
///  4 (0.5, 1, 0.2)    n -y: (0, -1, 0, 0.2, 0, -0.5)
///  5 (0.2, -0.4, -1)  n +z: (0, 0, 1,  -0.4, -0.2, 0)
///  6 (0, 0, 1)        n -z: (0, 0, -1, 0, 0, 0)
///  7 (0.2, 0, -1)     n +z: (0, 0, 1,  0, -0.2, 0)
/// Force balance forces lambda_1 = lambda_2 = a, lambda_3 = lambda_4 = b,
/// lambda_6 = c + e (c = lambda_5, e = lambda_7); the moments then read
/// mx: 0.4 b - 0.4 c = 0, my: 0.4 a - 0.2 c - 0.2 e = 0, mz: a - b = 0,
/// three independent equations in (a, b, c, e). So rank(G_n) = 6 and
/// N(G_n) = span(1, 1, 1, 1, 1, 2, 1) > 0: form closed by (28.34), and LP1's
/// optimum scales that vector to sum 7: d* = 7 * 1 / 8 = 0.875.
fn box_seven() -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    (
        vec![
            [-1.0, -0.5, 0.2],
            [1.0, 0.5, -0.2],
            [-0.5, -1.0, -0.2],
            [0.5, 1.0, 0.2],
            [0.2, -0.4, -1.0],
            [0.0, 0.0, 1.0],
            [0.2, 0.0, -1.0],
        ],
        vec![
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [0.0, 0.0, 1.0],
        ],
    )
}

fn det6(mut a: [[f64; 6]; 6]) -> f64 {
    let mut det = 1.0;
    for k in 0..6 {
        let p = (k..6)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        if a[p][k] == 0.0 {
            return 0.0;
        }
        if p != k {
            a.swap(p, k);
            det = -det;
        }
        det *= a[k][k];
        for i in k + 1..6 {
            let f = a[i][k] / a[k][k];
            for j in k..6 {
                a[i][j] -= f * a[k][j];
            }
        }
    }
    det
}

/// The box grasp at 2^-17 m (7.6 um: a micro-gripper) and at 2^17 m: the
/// positions scale exactly (powers of 2), so G_n's moment rows scale by the
/// same factor, N(G_n) and rank(G_n) = 6 are those of the metre-sized grasp
/// and LP1's d* is 0.875 again. Unscaled, the moment rows would be 2^17
/// times smaller (or larger) than the force rows, beyond the rank
/// tolerance's 1e-9 of sigma_max: the rank test must use the grasp's
/// characteristic length, as the subspace analysis does.
#[test]
fn box_grasp_at_micro_and_mega_scale_is_form_closed() {
    let (p, n) = box_seven();
    for s in [2f64.powi(-17), 2f64.powi(17)] {
        let q: Vec<[f64; 3]> = p.iter().map(|c| [c[0] * s, c[1] * s, c[2] * s]).collect();
        let r = test(&spatial(&q, &n), None, Lp1Variant::Standard);
        assert_eq!(r.rank_gn, 6, "scale {s:e}");
        assert!(r.closed, "scale {s:e}");
        assert!(
            (r.d.unwrap() - 0.875).abs() < 1e-12,
            "scale {s:e}: {:?}",
            r.d
        );
    }
}

#[test]
fn spatial_seven_contact_box_grasp_is_form_closed() {
    let (p, n) = box_seven();
    // Independent check of the construction: wrenches by hand, balance, rank.
    let w: Vec<[f64; 6]> = p
        .iter()
        .zip(&n)
        .map(|(c, n)| {
            let m = Vector3::from(*c).cross(&Vector3::from(*n));
            [n[0], n[1], n[2], m.x, m.y, m.z]
        })
        .collect();
    let lambda = [1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 1.0];
    for a in 0..6 {
        let s: f64 = w.iter().zip(lambda).map(|(w, l)| w[a] * l).sum();
        assert_eq!(s, 0.0);
    }
    let first6: [[f64; 6]; 6] = core::array::from_fn(|i| w[i]);
    assert!(det6(first6).abs() > 1e-3);
    let r = test(&spatial(&p, &n), None, Lp1Variant::Standard);
    assert_eq!(r.rank_gn, 6);
    assert!(r.closed);
    assert!((r.d.unwrap() - 0.875).abs() < 1e-12, "{:?}", r.d);
    assert!(test(&spatial(&p, &n), None, Lp1Variant::Binary).closed);
}

#[test]
fn seven_contacts_on_one_cube_face_are_not_form_closed() {
    let p: Vec<[f64; 3]> = (0..7)
        .map(|k| {
            let t = k as f64;
            [0.9 * (1.3 * t).sin(), 0.9 * (0.7 * t + 1.0).cos(), 1.0]
        })
        .collect();
    let n = vec![[0.0, 0.0, -1.0]; 7];
    let r = test(&spatial(&p, &n), None, Lp1Variant::Standard);
    assert!(!r.closed);
    // Parallel forces: fx = fy = mz = 0 for every contact, rank 3.
    assert_eq!(
        r.reason,
        Some(NotComputed::RankDeficient { rank: 3, n_nu: 6 })
    );
}

fn angle() -> impl Strategy<Value = f64> {
    -core::f64::consts::PI..core::f64::consts::PI
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Table 28.6: n_nu + 1 contacts are necessary, so n_nu or fewer never
    /// form close (spatial, up to 6 random contacts).
    #[test]
    fn at_most_six_spatial_contacts_never_close(
        k in 1usize..=6,
        p in prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), 6),
        n in prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), 6),
    ) {
        prop_assume!(n[..k].iter().all(|v| v.iter().map(|x| x * x).sum::<f64>() > 0.01));
        let r = test(&spatial(&p[..k], &n[..k]), None, Lp1Variant::Standard);
        prop_assert!(!r.closed, "{:?}", r);
    }

    /// Planar: 3 or fewer contacts never form close.
    #[test]
    fn at_most_three_planar_contacts_never_close(
        k in 1usize..=3,
        p in prop::collection::vec(prop::array::uniform2(-1.0f64..1.0), 3),
        a in prop::collection::vec(angle(), 3),
    ) {
        let n: Vec<[f64; 2]> = a.iter().map(|a| [a.cos(), a.sin()]).collect();
        let r = test(&planar(&p[..k], &n[..k]), None, Lp1Variant::Standard);
        prop_assert!(!r.closed, "{:?}", r);
    }

    /// Frictionless contacts on a sphere never form close: every normal
    /// passes through the centre, so the moments about it vanish and
    /// rank(G_n) <= 3 (surfaces of revolution, Table 28.6 discussion).
    #[test]
    fn sphere_is_never_form_closed(
        k in 1usize..=16,
        dirs in prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), 16),
        centre in prop::array::uniform3(-2.0f64..2.0),
    ) {
        let dirs: Vec<[f64; 3]> = dirs[..k]
            .iter()
            .filter(|v| v.iter().map(|x| x * x).sum::<f64>() > 0.01)
            .map(|v| unit3(*v))
            .collect();
        prop_assume!(!dirs.is_empty());
        let p: Vec<[f64; 3]> = dirs
            .iter()
            .map(|d| [centre[0] + 0.7 * d[0], centre[1] + 0.7 * d[1], centre[2] + 0.7 * d[2]])
            .collect();
        let n: Vec<[f64; 3]> = dirs.iter().map(|d| [-d[0], -d[1], -d[2]]).collect();
        let r = test(&spatial(&p, &n), None, Lp1Variant::Standard);
        prop_assert!(!r.closed);
        prop_assert!(r.rank_gn <= 3);
    }
}

// ---- invariance -------------------------------------------------------

fn perturbed_box(eps: &[f64]) -> (Vec<[f64; 3]>, Vec<[f64; 3]>) {
    let (mut p, mut n) = box_seven();
    for (k, (pk, nk)) in p.iter_mut().zip(n.iter_mut()).enumerate() {
        for j in 0..3 {
            // Move along the face and tilt the normal a little.
            if nk[j] == 0.0 {
                pk[j] += 0.2 * eps[(6 * k + j) % eps.len()];
            }
            nk[j] += 0.3 * eps[(6 * k + j + 3) % eps.len()];
        }
        *nk = unit3(*nk);
    }
    (p, n)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// d* is unchanged by a rigid motion of the whole grasp (G_n -> Ad G_n,
    /// Ad invertible, N(G_n) unchanged), by reordering the contacts (a
    /// permutation of lambda) and by a change of length unit (the moment rows
    /// scale by s; (28.37) is homogeneous, so N(G_n) is unchanged). Equal to
    /// 1e-9: the LPs are identical in exact arithmetic, and the only
    /// difference is rounding in G_n and in the pivots, ~1e-14 here.
    #[test]
    fn lp1_invariances(
        eps in prop::collection::vec(-1.0f64..1.0, 42),
        axis in prop::array::uniform3(-1.0f64..1.0),
        ang in angle(),
        shift in prop::array::uniform3(-5.0f64..5.0),
        perm in Just((0usize..7).collect::<Vec<_>>()).prop_shuffle(),
        scale in prop_oneof![Just(1e-3), Just(0.5), Just(25.0), Just(1e3)],
    ) {
        let (p, n) = perturbed_box(&eps);
        let d0 = d_star(&spatial(&p, &n));
        let rot = Rotation3::from_scaled_axis(Vector3::from(axis).normalize() * ang);
        let mv = |v: [f64; 3]| -> [f64; 3] { (rot * Vector3::from(v)).into() };
        let p1: Vec<[f64; 3]> = p
            .iter()
            .map(|c| { let r = mv(*c); [r[0] + shift[0], r[1] + shift[1], r[2] + shift[2]] })
            .collect();
        let n1: Vec<[f64; 3]> = n.iter().map(|v| mv(*v)).collect();
        let d1 = d_star(&spatial(&p1, &n1));
        let p2: Vec<[f64; 3]> = perm.iter().map(|&i| p[i]).collect();
        let n2: Vec<[f64; 3]> = perm.iter().map(|&i| n[i]).collect();
        let d2 = d_star(&spatial(&p2, &n2));
        let p3: Vec<[f64; 3]> = p.iter().map(|c| [c[0] * scale, c[1] * scale, c[2] * scale]).collect();
        let d3 = d_star(&spatial(&p3, &n));
        match d0 {
            Some(d0) => {
                for d in [d1, d2, d3] {
                    let d = d.unwrap();
                    prop_assert!((d - d0).abs() <= 1e-9, "{} vs {}", d, d0);
                }
            }
            None => prop_assert!(d1.is_none() && d2.is_none() && d3.is_none()),
        }
    }
}

// ---- LP1 against microlp on the program as printed -------------------------

/// LP1 (28.36–28.40) as printed, in lambda and d, by microlp: its d* and
/// the largest violation of a printed constraint by its solution
/// (recomputed here).
fn microlp_lp1(sys: &Sys) -> (f64, f64) {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let nc = sys.n_c();
    let g = |a: usize, i: usize| sys.g.get(a, sys.blocks()[i].offset);
    let mut pb = Problem::new(OptimizationDirection::Maximize);
    let lam: Vec<_> = (0..nc)
        .map(|_| pb.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    let d = pb.add_var(1.0, (0.0, f64::INFINITY)); // (28.39)
    for a in 0..sys.n_nu() {
        let terms: Vec<_> = (0..nc).map(|i| (lam[i], g(a, i))).collect();
        pb.add_constraint(terms.as_slice(), ComparisonOp::Eq, 0.0); // (28.37)
    }
    for &l in &lam {
        pb.add_constraint(&[(l, 1.0), (d, -1.0)], ComparisonOp::Ge, 0.0); // (28.38)
    }
    let ones: Vec<_> = lam.iter().map(|&l| (l, 1.0)).collect();
    pb.add_constraint(ones.as_slice(), ComparisonOp::Le, nc as f64); // (28.40)
    // microlp's tightest feasibility tolerance (its default is 1e-7).
    let mut opts = microlp::SolveOptions::default();
    opts.tolerances.feasibility = 1e-10;
    let out = pb.solve_with(opts).unwrap();
    let sol = out.solution().unwrap();
    let x: Vec<f64> = lam.iter().map(|&l| sol.var_value(l)).collect();
    let dv = sol.var_value(d);
    let mut viol = (-dv).max(0.0);
    for a in 0..sys.n_nu() {
        let s: f64 = (0..nc).map(|i| g(a, i) * x[i]).sum();
        viol = viol.max(s.abs());
    }
    for &l in &x {
        viol = viol.max(dv - l);
    }
    viol = viol.max(x.iter().sum::<f64>() - nc as f64);
    (sol.objective(), viol)
}

/// Kernel and microlp agree to 1e-9 relative. microlp runs at its tightest
/// feasibility tolerance, 1e-10: at its default, 1e-7, its solutions violate
/// the printed LP1 by up to ~1e-7 and its d* is only that good. Its solution
/// must also satisfy the printed program to 1e-9 (recomputed here).
fn agrees(kernel: f64, (reference, viol): (f64, f64)) -> bool {
    viol <= 1e-9 && (kernel - reference).abs() <= 1e-9 * (1.0 + reference.abs())
}

/// Re-verifies the kernel's LP1 solution in lambda (G_n lambda = 0,
/// lambda >= d >= 0, 1^T lambda <= n_c) and returns d.
fn verified_d(sys: &Sys, ws: &SimplexWorkspace<256, 32>, d: f64) -> f64 {
    let nc = sys.n_c();
    let mut lambda = vec![0.0; nc];
    closure::lp1_lambda(ws, Lp1Variant::Standard, &mut lambda).unwrap();
    for a in 0..sys.n_nu() {
        let s: f64 = (0..nc)
            .map(|i| sys.g.get(a, sys.blocks()[i].offset) * lambda[i])
            .sum();
        assert!(s.abs() <= 1e-9, "row {a}: {s}");
    }
    assert!(d >= 0.0 && lambda.iter().all(|&l| l >= d - 1e-9));
    assert!(lambda.iter().sum::<f64>() <= nc as f64 + 1e-9);
    d
}

/// The same printed program through the kernel's own simplex (no substitution).
fn kernel_printed_lp1(sys: &Sys) -> f64 {
    let nc = sys.n_c();
    let mut ws = Box::new(SimplexWorkspace::<1024, 64>::new());
    ws.begin(nc + 1).unwrap();
    for i in 0..nc {
        ws.set_bounds(i, f64::NEG_INFINITY, f64::INFINITY).unwrap();
    }
    ws.set_objective_coef(nc, 1.0).unwrap();
    for a in 0..sys.n_nu() {
        ws.add_row_with(Relation::Eq, 0.0, |r| {
            for i in 0..nc {
                r[i] = sys.g.get(a, sys.blocks()[i].offset);
            }
        })
        .unwrap();
    }
    for i in 0..nc {
        ws.add_sparse_row(&[(i, 1.0), (nc, -1.0)], Relation::Ge, 0.0)
            .unwrap();
    }
    ws.add_row_with(Relation::Le, nc as f64, |r| r[..nc].fill(1.0))
        .unwrap();
    let r = ws.solve(&LP).unwrap();
    assert_eq!(r.status, Status::Optimal);
    r.objective
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    /// LP1's d* from the kernel equals microlp's on the printed LP1, for
    /// random spatial grasps near the box grasp (closed and not) and random
    /// planar grasps, to 1e-9 relative (see `agrees`); and the kernel's
    /// simplex on the printed form (no substitution) agrees with its
    /// substituted form to 1e-9.
    #[test]
    fn lp1_matches_microlp_spatial(
        eps in prop::collection::vec(-1.0f64..1.0, 42),
        amp in prop_oneof![Just(0.3), Just(1.0), Just(3.0)],
    ) {
        let e: Vec<f64> = eps.iter().map(|x| x * amp).collect();
        let (p, n) = perturbed_box(&e);
        let sys = spatial(&p, &n);
        let mut ws = Box::new(SimplexWorkspace::<256, 32>::new());
        let r = closure::lp1(&sys, None, Lp1Variant::Standard, &LP, &mut ws).unwrap();
        prop_assert_eq!(r.status, Status::Optimal);
        verified_d(&sys, &ws, r.objective);
        let reference = microlp_lp1(&sys);
        prop_assert!(agrees(r.objective, reference), "kernel {} microlp {:?}", r.objective, reference);
        let printed = kernel_printed_lp1(&sys);
        prop_assert!((printed - r.objective).abs() <= 1e-9, "printed {} substituted {}", printed, r.objective);
    }

    #[test]
    fn lp1_matches_microlp_planar(
        k in 4usize..=8,
        p in prop::collection::vec(prop::array::uniform2(-1.0f64..1.0), 8),
        a in prop::collection::vec(angle(), 8),
    ) {
        let n: Vec<[f64; 2]> = a.iter().map(|a| [a.cos(), a.sin()]).collect();
        let sys = planar(&p[..k], &n[..k]);
        let mut ws = Box::new(SimplexWorkspace::<256, 32>::new());
        let r = closure::lp1(&sys, None, Lp1Variant::Standard, &LP, &mut ws).unwrap();
        prop_assert_eq!(r.status, Status::Optimal);
        verified_d(&sys, &ws, r.objective);
        let reference = microlp_lp1(&sys);
        prop_assert!(agrees(r.objective, reference), "kernel {} microlp {:?}", r.objective, reference);
        let printed = kernel_printed_lp1(&sys);
        prop_assert!((printed - r.objective).abs() <= 1e-9, "printed {} substituted {}", printed, r.objective);
    }
}

// ---- Nguyen's test (Fig. 28.9) ------------------------------------------

fn nguyen4(p: &[[f64; 2]; 4], n: &[[f64; 2]; 4]) -> nguyen::Nguyen {
    nguyen::nguyen_four(p, n, &S, &NguyenSettings::DEFAULT).unwrap()
}

/// Independent oracle: for 4 planar wrenches of rank 3 the null space is
/// spanned by the cofactor vector lambda_i = (-1)^i det(G_n without column
/// i); form closure iff all its entries have one strict sign. Returns
/// (closed, distance): distance = min |lambda_i| / max |lambda_i|, and 0 at
/// rank < 3.
fn cofactor_oracle(p: &[[f64; 2]; 4], n: &[[f64; 2]; 4]) -> (bool, f64) {
    let w: Vec<[f64; 3]> = (0..4)
        .map(|i| [n[i][0], n[i][1], p[i][0] * n[i][1] - p[i][1] * n[i][0]])
        .collect();
    let det3 = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0])
    };
    let l = [
        det3(w[1], w[2], w[3]),
        -det3(w[0], w[2], w[3]),
        det3(w[0], w[1], w[3]),
        -det3(w[0], w[1], w[2]),
    ];
    let max = l.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let min = l.iter().fold(f64::INFINITY, |m, x| m.min(x.abs()));
    if max < 1e-6 {
        return (false, 0.0);
    }
    let closed = l.iter().all(|&x| x > 0.0) || l.iter().all(|&x| x < 0.0);
    (closed, min / max)
}

#[test]
fn nguyen_on_the_square() {
    let p = [[-1.0, 0.5], [1.0, -0.5], [0.5, -1.0], [-0.5, 1.0]];
    let n = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];
    let v = nguyen4(&p, &n);
    assert!(v.closed && v.margin > 0.1, "{v:?}");
    // The pair (+x, -x) is parallel: a crossed pairing decided.
    assert_ne!(v.pairing, Some([0, 1, 2, 3]));
    let p = [[-1.0, 0.5], [1.0, 0.5], [0.5, -1.0], [-0.5, 1.0]];
    assert!(!nguyen4(&p, &n).closed);
    // Concurrent normals (face centres).
    let p = [[-1.0, 0.0], [1.0, 0.0], [0.0, -1.0], [0.0, 1.0]];
    assert!(!nguyen4(&p, &n).closed);
    assert!(matches!(
        nguyen::nguyen_four(
            &p,
            &[[1.0, 0.0], [2.0, 0.0], [0.0, 1.0], [0.0, -1.0]],
            &S,
            &NguyenSettings::DEFAULT
        ),
        Err(Error::NotUnit { .. })
    ));
}

/// Nguyen's tolerances are checked (each finite and in [0, 1)), and the
/// f32 defaults are the f64 ones times eps_f32 / eps_f64 = 2^29 exactly
/// (1e-12 * 2^29 = 5.37e-4), chosen by `for_scalar`.
#[test]
fn nguyen_settings_are_checked_and_scaled_for_f32() {
    let p = [[-1.0, 0.5], [1.0, -0.5], [0.5, -1.0], [-0.5, 1.0]];
    let n = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];
    let run = |ns: NguyenSettings| nguyen::nguyen_four(&p, &n, &S, &ns).map(|v| v.closed);
    for name in ["parallel_tol", "coincide_tol", "interior_tol"] {
        let with = |x: f64| {
            let mut ns = NguyenSettings::DEFAULT;
            match name {
                "parallel_tol" => ns.parallel_tol = x,
                "coincide_tol" => ns.coincide_tol = x,
                _ => ns.interior_tol = x,
            }
            ns
        };
        for bad in [-1e-3, 1.0, 2.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(
                run(with(bad)),
                Err(Error::BadSetting { name }),
                "{name} = {bad}"
            );
        }
        for good in [0.0, 1e-9, 0.5] {
            assert_eq!(run(with(good)), Ok(true), "{name} = {good}");
        }
    }
    let f32_tol = 1e-12 * 2f64.powi(29);
    assert!((f32_tol - 5.3687e-4).abs() < 1e-8);
    let f = NguyenSettings::F32;
    assert_eq!(
        (f.parallel_tol, f.coincide_tol, f.interior_tol),
        (f32_tol, f32_tol, 0.0)
    );
    let d = NguyenSettings::DEFAULT;
    assert_eq!(
        (d.parallel_tol, d.coincide_tol, d.interior_tol),
        (1e-12, 1e-12, 0.0)
    );
    assert_eq!(NguyenSettings::for_scalar::<f32>(), f);
    assert_eq!(NguyenSettings::for_scalar::<f64>(), d);
    assert_eq!(NguyenSettings::default(), d);
}

/// A contact point with either coordinate not finite is an error naming
/// the contact, for both tests.
#[test]
fn nguyen_refuses_points_that_are_not_finite() {
    let n = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];
    for bad in [[f64::NAN, 0.5], [1.0, f64::INFINITY]] {
        let mut p = [[-1.0, 0.5], [1.0, -0.5], [0.5, -1.0], [-0.5, 1.0]];
        p[2] = bad;
        let e = nguyen::nguyen_four(&p, &n, &S, &NguyenSettings::DEFAULT);
        assert!(
            matches!(
                e,
                Err(Error::NonFinite {
                    place: grasp_kernel::error::Place::Contact(2),
                    ..
                })
            ),
            "{e:?}"
        );
        let p2 = [[-0.8, -0.6], bad];
        let n2 = [[0.8, 0.6], [-0.8, 0.6]];
        let e = nguyen::nguyen_two_cones(&p2, &n2, &[1.0, 1.0], &S, &NguyenSettings::DEFAULT);
        assert!(
            matches!(
                e,
                Err(Error::NonFinite {
                    place: grasp_kernel::error::Place::Contact(1),
                    ..
                })
            ),
            "{e:?}"
        );
    }
}

/// Four lines of action through one point far from the origin (all
/// concurrent: rank(G_n) <= 2, never form closed, margin -f64::MAX): the
/// vertices computed for each pairing differ by rounding, about eps times
/// their distance from the origin, which the coincidence test
/// `|V2 - V1| <= coincide_tol (1 + |V1| + |V2|)` absorbs at every scale.
#[test]
fn nguyen_concurrent_lines_far_from_the_origin() {
    for scale in [1.0, 1e3, 1e6] {
        let p0 = [0.312_345_678 * scale, 0.456_789_123 * scale];
        let angles: [f64; 4] = [0.1, 1.9, 3.6, 5.2];
        let n: [[f64; 2]; 4] = angles.map(|a| [a.cos(), a.sin()]);
        let reach = [0.37, 0.81, 0.55, 0.93];
        let p: [[f64; 2]; 4] = core::array::from_fn(|i| {
            let s = reach[i] * scale;
            [p0[0] - s * n[i][0], p0[1] - s * n[i][1]]
        });
        let v = nguyen4(&p, &n);
        assert!(!v.closed, "scale {scale}: {v:?}");
        assert_eq!(v.margin, -f64::MAX, "scale {scale}: {v:?}");
        assert!(v.pairing.is_some());
    }
    // At the rule's edge: lines a and b along x through P = (0.3, 0.4)
    // (|P| = 0.5), c through P at 45 degrees, d vertical through
    // P + (delta, 0). The pairing (a, b) is parallel; the other two have
    // vertices P and P + (delta, 0), |V1| + |V2| = 1 to 1e-12, so the
    // rule's bound is 2e-12: delta = 1.6e-12 coincides (a bound of
    // 1 + |V1| |V2| = 1.25 would not), delta = 2.4e-12 does not.
    let pc = [0.3, 0.4];
    let h = core::f64::consts::FRAC_1_SQRT_2;
    let n = [[1.0, 0.0], [-1.0, 0.0], [h, h], [0.0, 1.0]];
    for (delta, concurrent) in [(1.6e-12, true), (2.4e-12, false)] {
        let p = [
            [pc[0] - 0.3, pc[1]],
            [pc[0] + 0.4, pc[1]],
            [pc[0] - 0.5 * h, pc[1] - 0.5 * h],
            [pc[0] + delta, pc[1] - 0.6],
        ];
        let v = nguyen4(&p, &n);
        assert_eq!(v.margin == -f64::MAX, concurrent, "delta {delta:e}: {v:?}");
    }
}

/// The margins worked by hand. The square of `nguyen_on_the_square`: the
/// pairing (+x, +y), (-x, -y) has vertices (0.5, 0.5) and (-0.5, -0.5),
/// and u = (1, 1) / sqrt 2 decomposes with coefficients 1 / sqrt 2 in both
/// cones; the pairing (+x, -y), (-x, +y) ties with it exactly, and the
/// first in order ([0, 2, 1, 3]) is reported. Two fingers facing each
/// other on the x axis at mu = 1/2: the cone edges are (n +- mu t) /
/// sqrt(1 + mu^2); pairing each finger's own edges gives vertices at the
/// fingers and coefficients sqrt(1 + mu^2) / 2, but the crossed pairing
/// [0, 3, 1, 2] has vertices (0, +-1/2) and u = (0, -1), whose coefficients
/// are sqrt(1 + mu^2) = 1.118 (the largest).
#[test]
fn nguyen_margins_by_hand() {
    let p = [[-1.0, 0.5], [1.0, -0.5], [0.5, -1.0], [-0.5, 1.0]];
    let n = [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]];
    let v = nguyen4(&p, &n);
    assert!(v.closed);
    assert!(
        (v.margin - core::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15,
        "{v:?}"
    );
    assert_eq!(v.pairing, Some([0, 2, 1, 3]));
    let p = [[-1.0, 0.0], [1.0, 0.0]];
    let n = [[1.0, 0.0], [-1.0, 0.0]];
    let v = nguyen::nguyen_two_cones(&p, &n, &[0.5, 0.5], &S, &NguyenSettings::DEFAULT).unwrap();
    assert!(v.closed);
    assert!((v.margin - 1.25f64.sqrt()).abs() < 1e-15, "{v:?}");
    assert_eq!(v.pairing, Some([0, 3, 1, 2]));
}

#[test]
fn nguyen_two_cones_on_a_disc() {
    // c1 = (-0.8, -0.6), c2 = (0.8, -0.6) on the unit circle with inward
    // normals: the segment c1 c2 makes an angle with tan = 0.75 with each
    // normal, so both cones see each other iff mu_1 > 0.75 and mu_2 > 0.75
    // (the planar version of Example 1, Part 6).
    let p = [[-0.8, -0.6], [0.8, -0.6]];
    let n = [[0.8, 0.6], [-0.8, 0.6]];
    let t = |m1: f64, m2: f64| {
        nguyen::nguyen_two_cones(&p, &n, &[m1, m2], &S, &NguyenSettings::DEFAULT)
            .unwrap()
            .closed
    };
    assert!(t(0.8, 0.8));
    assert!(t(0.76, 2.0));
    assert!(!t(0.74, 2.0));
    assert!(!t(2.0, 0.7));
    assert!(!t(0.0, 0.0));
    assert!(matches!(
        nguyen::nguyen_two_cones(&p, &n, &[-0.1, 1.0], &S, &NguyenSettings::DEFAULT),
        Err(Error::Negative { .. })
    ));
}

fn random_four() -> impl Strategy<Value = ([[f64; 2]; 4], [[f64; 2]; 4])> {
    // Half: points on a circle with normals inward up to +-40 degrees off
    // (often closed); half: anything.
    prop_oneof![
        (
            prop::array::uniform4(angle()),
            prop::array::uniform4(-0.7f64..0.7)
        )
            .prop_map(|(th, off)| {
                let p = th.map(|t| [t.cos(), t.sin()]);
                let n: [[f64; 2]; 4] = core::array::from_fn(|i| {
                    let a = th[i] + core::f64::consts::PI + off[i];
                    [a.cos(), a.sin()]
                });
                (p, n)
            }),
        (
            prop::array::uniform4(prop::array::uniform2(-1.0f64..1.0)),
            prop::array::uniform4(angle())
        )
            .prop_map(|(p, a)| (p, a.map(|t| [t.cos(), t.sin()]))),
        // The closed square grasp, points moved along their faces and normals
        // tilted: closed, not closed, and everything near the boundary.
        (
            prop::array::uniform4(-1.0f64..1.0),
            prop::array::uniform4(-0.8f64..0.8)
        )
            .prop_map(|(s, t)| {
                let base = [[-1.0, 0.5], [1.0, -0.5], [0.5, -1.0], [-0.5, 1.0]];
                let ang = [
                    0.0,
                    core::f64::consts::PI,
                    core::f64::consts::FRAC_PI_2,
                    -core::f64::consts::FRAC_PI_2,
                ];
                let p: [[f64; 2]; 4] = core::array::from_fn(|i| {
                    let along = if i < 2 { [0.0, s[i]] } else { [s[i], 0.0] };
                    [base[i][0] + along[0], base[i][1] + along[1]]
                });
                let n: [[f64; 2]; 4] =
                    core::array::from_fn(|i| [(ang[i] + t[i]).cos(), (ang[i] + t[i]).sin()]);
                (p, n)
            }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// LP1's verdict equals Nguyen's on random planar four-contact
    /// frictionless grasps, and both equal the cofactor oracle. Excluded:
    /// grasps within 1e-6 of the boundary, measured by the normalised
    /// null vector (min |lambda_i| / max |lambda_i| < 1e-6), or with
    /// ||cofactors|| < 1e-6 (rank(G_n) within rounding of 2).
    #[test]
    fn lp1_agrees_with_nguyen((p, n) in random_four()) {
        let (oracle, dist) = cofactor_oracle(&p, &n);
        prop_assume!(dist >= 1e-6);
        let sys = planar(&p, &n);
        let lp1 = test(&sys, None, Lp1Variant::Standard).closed;
        let ng = nguyen4(&p, &n).closed;
        prop_assert_eq!(lp1, oracle, "LP1 vs oracle");
        prop_assert_eq!(ng, oracle, "Nguyen vs oracle: {:?}", nguyen4(&p, &n));
    }

    /// The two-cone variant equals LP1 on the four cone edges taken as
    /// frictionless contacts (their non-negative span is the exact planar
    /// HF cone (28.47), so this is frictional form closure).
    #[test]
    fn nguyen_two_cones_agrees_with_lp1_on_edges(
        th in prop::array::uniform2(angle()),
        off in prop::array::uniform2(-1.0f64..1.0),
        mu in prop::array::uniform2(0.0f64..1.5),
    ) {
        let p = th.map(|t| [t.cos(), t.sin()]);
        let n: [[f64; 2]; 2] = core::array::from_fn(|i| {
            let a = th[i] + core::f64::consts::PI + off[i];
            [a.cos(), a.sin()]
        });
        let mut pts = [[0.0; 2]; 4];
        let mut edges = [[0.0; 2]; 4];
        for i in 0..2 {
            let t = [-n[i][1], n[i][0]];
            for (k, s) in [(2 * i, 1.0), (2 * i + 1, -1.0)] {
                pts[k] = p[i];
                edges[k] = [n[i][0] + s * mu[i] * t[0], n[i][1] + s * mu[i] * t[1]];
            }
        }
        let (oracle, dist) = cofactor_oracle(&pts, &edges.map(|e| {
            let l = (e[0] * e[0] + e[1] * e[1]).sqrt();
            [e[0] / l, e[1] / l]
        }));
        prop_assume!(dist >= 1e-6);
        let sys = planar(&pts, &edges);
        let lp1 = test(&sys, None, Lp1Variant::Standard).closed;
        let ng = nguyen::nguyen_two_cones(&p, &n, &mu, &S, &NguyenSettings::DEFAULT).unwrap().closed;
        prop_assert_eq!(lp1, oracle);
        prop_assert_eq!(ng, oracle);
    }
}
