//! Quality indices and grasp stiffness ([`grasp_kernel::quality`]) against a
//! dense nalgebra reference computed here (SVD, inverse, determinant), under
//! rigid motion, contact reordering and changes of units, on the chapter's
//! rank-deficient examples, and on bad input.
//!
//! Tolerance: both SVDs are backward stable, so a singular value is off by
//! at most a small multiple of eps * sigma_max; the hands here have
//! sigma_max / sigma_min below 1e4, so 1e-9 relative leaves a margin of
//! about 1e3 over eps * 1e4 * (a few).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]

mod common;

use common::hand::{Hand, HandRng as Rng, MODELS, Motion};

use grasp_kernel::quality::{
    CapsQualityWorkspace, CapsStiffnessWorkspace, Diagonal, Quality, StiffnessInput,
    StiffnessWorkspace, Synergies, grasp_stiffness, quality, synergy_jacobian_into,
    synergy_system_into,
};
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::{ContactModel, Error, Mat, Settings, caps};
use nalgebra::DMatrix;

const TOL: f64 = 1e-9;

fn dense<const N: usize>(m: &Mat<N>) -> DMatrix<f64> {
    DMatrix::from_fn(m.rows(), m.cols(), |i, j| m.get(i, j))
}

fn measures(sys: &caps::System) -> Quality {
    let s = Settings::DEFAULT;
    let mut sws = Box::new(CapsWorkspace::new());
    let sub = subspace::analyze(sys, &s, &mut sws).unwrap();
    let mut ws = Box::new(CapsQualityWorkspace::new());
    quality(sys, &sub.rank, &s, &mut ws).unwrap()
}

/// The five indices from nalgebra: SVD of G, H_O = (G G^T)^-1 G J by a
/// dense inverse, its SVD and sqrt(det(H_O H_O^T)).
fn reference(sys: &caps::System) -> [f64; 5] {
    let (g, j) = (dense(&sys.g), dense(&sys.j));
    let sg = g.singular_values();
    let (gmax, gmin) = (sg.max(), sg.min());
    let ho = (&g * g.transpose()).try_inverse().unwrap() * &g * &j;
    let sh = ho.singular_values();
    let vol = (&ho * ho.transpose()).determinant().sqrt();
    [gmin, gmin / gmax, vol, sh.min(), sh.max() / sh.min()]
}

fn as_array(q: &Quality) -> [f64; 5] {
    [
        q.sigma_min_g,
        q.isotropy_g,
        q.ellipsoid_volume,
        q.sigma_min_ho,
        q.uniformity_ho,
    ]
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

fn assert_close5(a: [f64; 5], b: [f64; 5], what: &str) {
    for k in 0..5 {
        assert!(
            close(a[k], b[k], TOL),
            "{what}: index {k}: {} vs {}",
            a[k],
            b[k]
        );
    }
}

#[test]
fn indices_match_dense_reference() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for round in 0..12 {
        let models = MODELS[round % MODELS.len()];
        let hand = Hand::random(&mut rng, models);
        let order: Vec<usize> = (0..models.len()).collect();
        let sys = hand.system(&Motion::IDENTITY, &order);
        let q = measures(&sys);
        assert!(q.converged);
        assert!(q.uniformity_ho.is_finite(), "round {round}: rank(GJ) < 6");
        assert_close5(as_array(&q), reference(&sys), &format!("round {round}"));
    }
}

#[test]
fn invariant_under_rigid_motion_and_contact_order() {
    let mut rng = Rng(0x1234_5678_9ABC_DEF1);
    for round in 0..6 {
        let models = MODELS[round % MODELS.len()];
        let hand = Hand::random(&mut rng, models);
        let order: Vec<usize> = (0..models.len()).collect();
        let base = as_array(&measures(&hand.system(&Motion::IDENTITY, &order)));
        let moved = as_array(&measures(&hand.system(&Motion::random(&mut rng), &order)));
        assert_close5(base, moved, "rigid motion");
        let reversed: Vec<usize> = order.iter().rev().copied().collect();
        let permuted = as_array(&measures(&hand.system(&Motion::IDENTITY, &reversed)));
        assert_close5(base, permuted, "contact order");
        let k0 = stiffness(&hand.system(&Motion::IDENTITY, &order), 1.0, 1.0);
        let k1 = stiffness(&hand.system(&Motion::IDENTITY, &reversed), 1.0, 1.0);
        assert!((&k0 - &k1).abs().max() <= TOL * k0.abs().max());
    }
}

/// Lengths measured in a unit 1/s as large: G's moment rows and J scale by
/// s, so H_O' = s D^-1 H_O with D = diag(I, s I), and
/// sqrt(det(H_O' H_O'^T)) = s^6 s^-3 sqrt(det(H_O H_O^T)) = s^3 vol.
#[test]
fn ellipsoid_volume_scales_as_length_cubed() {
    let mut rng = Rng(42);
    let hand = Hand::random(&mut rng, MODELS[0]);
    let order = [0, 1, 2];
    let v = measures(&hand.system(&Motion::IDENTITY, &order)).ellipsoid_volume;
    for s in [1e-3, 0.1, 25.0, 1e3] {
        let m = Motion {
            scale: s,
            ..Motion::IDENTITY
        };
        let vs = measures(&hand.system(&m, &order)).ellipsoid_volume;
        assert!(
            close(vs, s * s * s * v, TOL),
            "s = {s}: {vs} vs {}",
            s * s * s * v
        );
    }
}

fn stiffness(sys: &caps::System, kc: f64, kq: f64) -> DMatrix<f64> {
    let input = StiffnessInput {
        contact: Diagonal::Scalar(kc),
        joint: Diagonal::Scalar(kq),
        synergies: None,
    };
    let mut ws = Box::new(CapsStiffnessWorkspace::new());
    let mut k: Mat<36> = Mat::new();
    let r = grasp_stiffness(sys, &input, &Settings::DEFAULT, &mut ws, &mut k).unwrap();
    assert!(r.complete && r.converged);
    dense(&k)
}

/// In a length unit 1/s as large, a contact stiffness (force / length)
/// reads K_c / s and a revolute joint stiffness (moment / angle) K_q s; then
/// C' = s C and K' = D K D / s with D = diag(I, s I): the force block
/// scales by 1/s, the coupling blocks stay, the moment block scales by s.
#[test]
fn stiffness_scales_with_units() {
    let mut rng = Rng(7);
    let hand = Hand::random(&mut rng, MODELS[0]);
    let order = [0, 1, 2];
    let k = stiffness(&hand.system(&Motion::IDENTITY, &order), 3.0, 0.5);
    for s in [1e-2, 4.0, 1e3] {
        let m = Motion {
            scale: s,
            ..Motion::IDENTITY
        };
        let ks = stiffness(&hand.system(&m, &order), 3.0 / s, 0.5 * s);
        for a in 0..6 {
            for b in 0..6 {
                let f = |i: usize| if i < 3 { 1.0 } else { s };
                let want = k[(a, b)] * f(a) * f(b) / s;
                let scale = (k[(a, a)] * k[(b, b)]).sqrt() * f(a) * f(b) / s;
                assert!(
                    (ks[(a, b)] - want).abs() <= TOL * scale,
                    "s = {s}, K[{a},{b}] = {} vs {want}",
                    ks[(a, b)]
                );
            }
        }
    }
}

/// K = G (K_c^-1 + J K_q^-1 J^T + J S K_z^-1 S^T J^T)^-1 G^T by dense
/// inverses, with per-contact, per-joint and per-synergy stiffnesses.
#[test]
fn stiffness_matches_dense_reference() {
    let mut rng = Rng(99);
    for (round, models) in MODELS.iter().enumerate() {
        let hand = Hand::random(&mut rng, models);
        let order: Vec<usize> = (0..models.len()).collect();
        let sys = hand.system(&Motion::IDENTITY, &order);
        let (l, n_q, n_z) = (sys.l(), sys.n_q(), 2);
        let kc: Vec<f64> = (0..sys.n_c()).map(|_| 2.0 + rng.next()).collect();
        let kq: Vec<f64> = (0..n_q).map(|_| 1.5 + rng.next()).collect();
        let kz = [0.7, 3.0];
        let s: Vec<f64> = (0..n_q * n_z).map(|_| rng.next()).collect();
        let input = StiffnessInput {
            contact: Diagonal::Each(&kc),
            joint: Diagonal::Each(&kq),
            synergies: Some(Synergies {
                s: &s,
                n_z,
                stiffness: Diagonal::Each(&kz),
            }),
        };
        let mut ws = Box::new(CapsStiffnessWorkspace::new());
        let mut k: Mat<36> = Mat::new();
        grasp_stiffness(&sys, &input, &Settings::DEFAULT, &mut ws, &mut k).unwrap();

        let (g, j) = (dense(&sys.g), dense(&sys.j));
        let mut kc_inv = DMatrix::zeros(l, l);
        for (i, b) in sys.blocks().iter().enumerate() {
            for r in b.offset..b.offset + b.len {
                kc_inv[(r, r)] = 1.0 / kc[i];
            }
        }
        let kq_inv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            n_q,
            kq.iter().map(|x| 1.0 / x),
        ));
        let kz_inv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            n_z,
            kz.iter().map(|x| 1.0 / x),
        ));
        let sm = DMatrix::from_row_slice(n_q, n_z, &s);
        let c = kc_inv
            + &j * kq_inv * j.transpose()
            + &j * &sm * kz_inv * sm.transpose() * j.transpose();
        let want = &g * c.try_inverse().unwrap() * g.transpose();
        let got = dense(&k);
        assert!(
            (&got - &want).abs().max() <= TOL * want.abs().max(),
            "round {round}: {got} vs {want}"
        );

        let mut js: Mat<{ caps::MAT }> = Mat::new();
        synergy_jacobian_into(&sys, &s, n_z, &mut js).unwrap();
        let jsr = &j * &sm;
        assert!((dense(&js) - &jsr).abs().max() <= 1e-14 * jsr.abs().max());
    }
}

/// The synergy-actuated system (G, J S): G, the contact blocks and the
/// characteristic length are the hand's, J S is the dense product, its
/// n_z columns count as dimensionless inputs; with S selecting a subset of
/// the joints, rank(J S) is the rank of those columns of J (nalgebra's SVD
/// here). The output system starts out holding another grasp, so every
/// part must be overwritten.
#[test]
fn synergy_system_is_g_and_j_s() {
    let mut rng = Rng(7);
    let hand = Hand::random(
        &mut rng,
        &[ContactModel::SF, ContactModel::HF, ContactModel::SF],
    );
    let sys = hand.system(&Motion::IDENTITY, &[0, 1, 2]);
    let stale = Hand::random(&mut rng, &[ContactModel::PwoF, ContactModel::PwoF]);
    let mut out = stale.system(&Motion::IDENTITY, &[1, 0]);
    let (l, n_q, n_z) = (sys.l(), sys.n_q(), 3);
    // S: synergy 1 moves joint 1, synergy 2 joints 2 and 3 together,
    // synergy 3 the wrist (joint 1) again: rank 2 of J's columns 1..3.
    let mut s = vec![0.0; n_q * n_z];
    s[0] = 1.0;
    s[n_z + 1] = 1.0;
    s[2 * n_z + 1] = 1.0;
    s[2] = 2.0;
    synergy_system_into(&sys, &s, n_z, &mut out).unwrap();
    assert_eq!((out.l(), out.n_q(), out.n_c()), (l, n_z, sys.n_c()));
    assert_eq!(out.blocks(), sys.blocks());
    assert_eq!(out.characteristic_length(), sys.characteristic_length());
    assert_eq!(dense(&out.g), dense(&sys.g));
    let js = dense(&sys.j) * DMatrix::from_row_slice(n_q, n_z, &s);
    assert!((dense(&out.j) - &js).abs().max() <= 1e-14 * js.abs().max());
    let want = js.clone().svd(false, false).rank(1e-9 * js.norm());
    assert_eq!(want, 2);
    let mut ws = Box::new(CapsWorkspace::new());
    let sub = subspace::analyze(&out, &Settings::DEFAULT, &mut ws).unwrap();
    assert_eq!(sub.rank.j, want);
}

/// Where rank(GJ) < n_nu (Example 1: n_q = 5 < 6; Example 3: n_q = 3)
/// the H_O indices are exactly 0, 0, infinity; where rank(G) < n_nu
/// (Example 1 with two hard fingers, rank(G) = 5) sigma_min(G) and the
/// isotropy are exactly 0.
#[test]
fn rank_deficient_indices_are_exact() {
    use ContactModel::{HF, SF};
    for (name, g, rank_g_full) in [
        ("example 1 SF-HF", common::example_1([SF, HF]), true),
        ("example 1 HF-HF", common::example_1([HF, HF]), false),
        ("example 3", common::example_3(), true),
    ] {
        let mut sys = Box::new(caps::System::new());
        g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
        let q = measures(&sys);
        assert_eq!(q.ellipsoid_volume, 0.0, "{name}");
        assert_eq!(q.sigma_min_ho, 0.0, "{name}");
        assert_eq!(q.uniformity_ho, f64::INFINITY, "{name}");
        if rank_g_full {
            let sg = dense(&sys.g).singular_values();
            assert!(close(q.sigma_min_g, sg.min(), TOL), "{name}");
        } else {
            assert_eq!((q.sigma_min_g, q.isotropy_g), (0.0, 0.0), "{name}");
        }
    }
}

#[test]
fn bad_stiffness_is_named() {
    let mut rng = Rng(5);
    let hand = Hand::random(&mut rng, MODELS[0]);
    let sys = hand.system(&Motion::IDENTITY, &[0, 1, 2]);
    let kq: Vec<f64> = (0..sys.n_q())
        .map(|q| if q == 4 { -1.0 } else { 1.0 })
        .collect();
    let kc = [1.0, 0.0, 1.0];
    let mut ws = Box::new(CapsStiffnessWorkspace::new());
    let mut k: Mat<36> = Mat::new();
    let run = |input: StiffnessInput<'_>, ws: &mut CapsStiffnessWorkspace, k: &mut Mat<36>| {
        grasp_stiffness(&sys, &input, &Settings::DEFAULT, ws, k)
    };
    let e = run(
        StiffnessInput {
            contact: Diagonal::Scalar(1.0),
            joint: Diagonal::Each(&kq),
            synergies: None,
        },
        &mut ws,
        &mut k,
    );
    assert_eq!(
        e,
        Err(Error::NotPositive {
            item: "joint",
            index: 4
        })
    );
    assert_eq!(
        e.unwrap_err().to_string(),
        "joint 5: stiffness must be positive and finite"
    );
    let e = run(
        StiffnessInput {
            contact: Diagonal::Each(&kc),
            joint: Diagonal::Scalar(1.0),
            synergies: None,
        },
        &mut ws,
        &mut k,
    );
    assert_eq!(
        e,
        Err(Error::NotPositive {
            item: "contact",
            index: 1
        })
    );
    let e = run(
        StiffnessInput {
            contact: Diagonal::Scalar(f64::NAN),
            joint: Diagonal::Scalar(1.0),
            synergies: None,
        },
        &mut ws,
        &mut k,
    );
    assert!(matches!(
        e,
        Err(Error::NotPositive {
            item: "contact",
            ..
        })
    ));
    let s = [1.0; 5];
    let e = run(
        StiffnessInput {
            contact: Diagonal::Scalar(1.0),
            joint: Diagonal::Scalar(1.0),
            synergies: Some(Synergies {
                s: &s,
                n_z: 1,
                stiffness: Diagonal::Scalar(1.0),
            }),
        },
        &mut ws,
        &mut k,
    );
    assert!(
        matches!(e, Err(Error::Dimension { name: 'S', .. })),
        "{e:?}"
    );
    // A workspace too small is a capacity error, not a panic.
    let mut small: Box<StiffnessWorkspace<64>> = Box::new(StiffnessWorkspace::new());
    let input = StiffnessInput {
        contact: Diagonal::Scalar(1.0),
        joint: Diagonal::Scalar(1.0),
        synergies: None,
    };
    let e = grasp_stiffness(&sys, &input, &Settings::DEFAULT, &mut small, &mut k);
    assert!(matches!(e, Err(Error::Capacity { .. })), "{e:?}");
}
