//! Property tests of the one-sided Jacobi SVD against its definition and
//! against nalgebra's (std) SVD as an oracle.
//!
//! Epsilons, and why they hold:
//! - Reconstruction `||U S V^T - A||_F <= 1e-12 ||A||_F`. One-sided Jacobi is
//!   backward stable column by column: each rotation changes a column by a
//!   relative O(eps) error, a column takes part in at most `sweeps * (n - 1)`
//!   rotations, so the bound is of order `sweeps * n * eps`; with n <= 64 and
//!   the 5–12 sweeps observed, `12 * 64 * 2.2e-16 = 1.7e-13`, below 1e-12.
//!   The power-of-two pre-scaling is exact and adds nothing.
//! - Orthonormality of V and of the first `rank` columns of U to 1e-12: V is
//!   a product of rotations (same count as above); the columns of U are
//!   orthogonal by the stopping test, `|u_i . u_j| <= m eps`, m <= 64.
//! - Singular values within `1e-10 sigma_max` of nalgebra's: both methods are
//!   backward stable, so each is within `O(n eps) ||A||` of the exact values
//!   (Weyl); 1e-10 leaves room for nalgebra's bidiagonalisation constant.
#![allow(
    clippy::indexing_slicing,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]

use grasp_kernel::svd::{MAX_SWEEPS, SvdWorkspace};
use grasp_kernel::{Mat, Settings};
use proptest::prelude::*;

const CAP: usize = 4096;

fn mat_from(m: usize, n: usize, data: &[f64]) -> Mat<CAP> {
    let mut a = Mat::<CAP>::zeros(m, n).unwrap();
    a.as_mut_slice().copy_from_slice(&data[..m * n]);
    a
}

fn frob(a: &Mat<CAP>) -> f64 {
    a.as_slice().iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// All the checks of one decomposition; `expected_rank` for constructed
/// rank-deficient matrices.
fn check(a: &Mat<CAP>, expected_rank: Option<usize>) -> Result<(), TestCaseError> {
    let (m, n) = (a.rows(), a.cols());
    let settings = Settings::DEFAULT;
    let mut ws = Box::new(SvdWorkspace::<CAP>::new());
    let r = ws.compute(a, &settings).unwrap();
    prop_assert!(r.converged, "not converged in {} sweeps", r.sweeps);
    prop_assert!(r.sweeps <= MAX_SWEEPS);
    prop_assert_eq!((r.rows, r.cols), (m, n));
    prop_assert_eq!(r.rank + r.nullity(), n);
    prop_assert!(r.rank <= m.min(n));
    let s = ws.sigma();
    prop_assert_eq!(s.len(), n);
    for w in s.windows(2) {
        prop_assert!(w[0] >= w[1], "not sorted: {:?}", s);
    }
    let norm = frob(a);
    let smax = r.sigma_max;
    let threshold = settings.rank_tol * smax.max(1.0);
    prop_assert_eq!(r.rank, s.iter().filter(|&&x| x > threshold).count());
    if let Some(k) = expected_rank {
        prop_assert_eq!(r.rank, k);
    }

    // Reconstruction U S V^T = A.
    let mut err2 = 0.0;
    for i in 0..m {
        for j in 0..n {
            let mut x = 0.0;
            for k in 0..n {
                x += ws.u_col(k)[i] * s[k] * ws.v_col(k)[j];
            }
            err2 += (x - a.get(i, j)).powi(2);
        }
    }
    prop_assert!(
        err2.sqrt() <= 1e-12 * norm,
        "reconstruction error {} for ||A|| = {}",
        err2.sqrt(),
        norm
    );

    // V orthonormal (full n x n), U orthonormal on its first `rank` columns.
    for p in 0..n {
        for q in 0..n {
            let d: f64 = ws
                .v_col(p)
                .iter()
                .zip(ws.v_col(q))
                .map(|(x, y)| x * y)
                .sum();
            let e = if p == q { 1.0 } else { 0.0 };
            prop_assert!((d - e).abs() <= 1e-12, "V^T V [{p},{q}] = {d}");
        }
    }
    for p in 0..r.rank {
        for q in 0..r.rank {
            let d: f64 = ws
                .u_col(p)
                .iter()
                .zip(ws.u_col(q))
                .map(|(x, y)| x * y)
                .sum();
            let e = if p == q { 1.0 } else { 0.0 };
            prop_assert!((d - e).abs() <= 1e-12, "U^T U [{p},{q}] = {d}");
        }
    }

    // Null space: n x nullity, A N small. Its columns are v_k with
    // sigma_k <= threshold, so ||A N||_F <= sqrt(nullity) * threshold; a
    // constructed rank-deficient matrix has exact zeros there, so its
    // computed null vectors must annihilate A to rounding.
    let mut nb = Mat::<CAP>::new();
    let k = ws.null_space_into(&mut nb).unwrap();
    prop_assert_eq!((nb.rows(), nb.cols()), (n, k));
    let mut an = Mat::<CAP>::new();
    a.mul_into(&nb, &mut an).unwrap();
    let bound = if expected_rank.is_some() {
        1e-12 * norm
    } else {
        (k as f64).sqrt() * threshold
    };
    prop_assert!(frob(&an) <= bound, "||A N|| = {} > {}", frob(&an), bound);

    // Oracle: nalgebra's singular values.
    let p = m.min(n);
    if p > 0 {
        let na = nalgebra::DMatrix::from_row_slice(m, n, a.as_slice());
        let mut sv: Vec<f64> = na.singular_values().iter().copied().collect();
        sv.sort_by(|x, y| y.partial_cmp(x).unwrap());
        let scale = smax.max(f64::MIN_POSITIVE);
        for (i, (&x, &y)) in s.iter().zip(&sv).enumerate() {
            prop_assert!(
                (x - y).abs() <= 1e-10 * scale,
                "sigma_{i}: {x} vs nalgebra {y} (sigma_max {smax})"
            );
        }
        for &x in &s[p..] {
            prop_assert!(x <= 1e-10 * scale, "extra singular value {x}");
        }
    }
    Ok(())
}

fn entries(len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.0f64..1.0, len)
}

/// A random m x n matrix, m, n in 0..=max.
fn dense(max: usize) -> impl Strategy<Value = Mat<CAP>> {
    (0..=max, 0..=max).prop_flat_map(|(m, n)| entries(m * n).prop_map(move |d| mat_from(m, n, &d)))
}

/// A product X Y of an m x r and an r x n factor, r < min(m, n): rank r.
fn product(max: usize) -> impl Strategy<Value = (Mat<CAP>, usize)> {
    (1..=max, 1..=max)
        .prop_flat_map(|(m, n)| (Just(m), Just(n), 0..m.min(n)))
        .prop_flat_map(|(m, n, r)| {
            (entries(m * r), entries(r * n)).prop_map(move |(x, y)| {
                let x = mat_from(m, r, &x);
                let y = mat_from(r, n, &y);
                let mut a = Mat::<CAP>::new();
                x.mul_into(&y, &mut a).unwrap();
                (a, r)
            })
        })
}

/// Rows scaled by 10^e, e uniform in [-6, 6].
fn row_scaled(max: usize) -> impl Strategy<Value = Mat<CAP>> {
    (1..=max, 1..=max).prop_flat_map(|(m, n)| {
        (entries(m * n), prop::collection::vec(-6.0f64..6.0, m)).prop_map(move |(d, e)| {
            let mut a = mat_from(m, n, &d);
            for (i, &ei) in e.iter().enumerate() {
                for x in a.row_mut(i) {
                    *x *= 10f64.powf(ei);
                }
            }
            a
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn dense_small(a in dense(12)) {
        check(&a, None)?;
    }

    #[test]
    fn rank_deficient_products((a, r) in product(12)) {
        check(&a, Some(r))?;
    }

    #[test]
    fn badly_scaled_rows(a in row_scaled(10)) {
        check(&a, None)?;
    }
}

/// Shapes the subspace analysis meets at the shipped capacities
/// (G 6 x 64, [G; J^T] 38 x 64, J 64 x 32, J^T 32 x 64) and the full
/// 64 x 64; fewer cases, as each is large.
fn capacity_shapes() -> impl Strategy<Value = (Mat<CAP>, Option<usize>)> {
    let shapes = prop::sample::select(vec![(6, 64), (38, 64), (64, 32), (32, 64), (64, 64)]);
    (shapes, 0..3usize).prop_flat_map(|((m, n), kind)| {
        let r = m.min(n) / 2;
        (entries(m * n), entries(m * r), entries(r * n)).prop_map(move |(d, x, y)| {
            if kind == 0 {
                (mat_from(m, n, &d), None)
            } else {
                let x = mat_from(m, r, &x);
                let y = mat_from(r, n, &y);
                let mut a = Mat::<CAP>::new();
                x.mul_into(&y, &mut a).unwrap();
                if kind == 2 {
                    // Badly scaled columns on top of the rank deficiency.
                    for i in 0..m {
                        for (j, v) in a.row_mut(i).iter_mut().enumerate() {
                            *v *= 10f64.powi((j % 7) as i32 - 3);
                        }
                    }
                }
                (a, Some(r))
            }
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(10))]

    #[test]
    fn at_capacity((a, r) in capacity_shapes()) {
        check(&a, r)?;
    }
}

#[test]
fn capacity_is_an_error_not_a_panic() {
    let mut ws = SvdWorkspace::<CAP>::new();
    let a = Mat::<{ 2 * CAP }>::zeros(2, 65).unwrap();
    assert!(matches!(
        ws.compute(&a, &Settings::DEFAULT),
        Err(grasp_kernel::Error::Capacity { needed: 4225, .. })
    ));
}

#[test]
fn exactly_rank_one_outer_product() {
    // u v^T with u = (1, 2, 3), v = (1, -1, 0, 2): sigma = |u| |v|.
    let u = [1.0, 2.0, 3.0];
    let v = [1.0, -1.0, 0.0, 2.0];
    let mut a = Mat::<CAP>::zeros(3, 4).unwrap();
    for (i, &ui) in u.iter().enumerate() {
        for (j, &vj) in v.iter().enumerate() {
            a.set(i, j, ui * vj);
        }
    }
    let mut ws = SvdWorkspace::<CAP>::new();
    let r = ws.compute(&a, &Settings::DEFAULT).unwrap();
    assert_eq!(r.rank, 1);
    assert!((ws.sigma()[0] - 14f64.sqrt() * 6f64.sqrt()).abs() < 1e-14);
    check(&a, Some(1)).unwrap();
}

/// The unit tests of the decomposition, on small matrices with known factors.
mod unit {
    use grasp_kernel::error::{Error, Field, Place};
    use grasp_kernel::svd::{MAX_SWEEPS, SvdWorkspace};
    use grasp_kernel::{Mat, Settings};

    fn settings() -> Settings {
        Settings::DEFAULT
    }

    #[test]
    fn diagonal_sorted() {
        let a =
            Mat::<16>::from_rows(&[&[1.0, 0.0, 0.0], &[0.0, -3.0, 0.0], &[0.0, 0.0, 2.0]]).unwrap();
        let mut ws = SvdWorkspace::<16>::new();
        let r = ws.compute(&a, &settings()).unwrap();
        assert_eq!(r.rank, 3);
        assert!(r.converged);
        assert_eq!(ws.sigma(), &[3.0, 2.0, 1.0]);
        // v_0 = +-e2 and u_0 = -+e2.
        assert_eq!(libm::fabs(ws.v_col(0)[1]), 1.0);
        assert_eq!(ws.v_col(0)[1] * ws.u_col(0)[1], -1.0);
    }

    #[test]
    fn wide_null_space() {
        // [1 1 0; 0 0 1]: null space (1, -1, 0) / sqrt 2.
        let a = Mat::<16>::from_rows(&[&[1.0, 1.0, 0.0], &[0.0, 0.0, 1.0]]).unwrap();
        let mut ws = SvdWorkspace::<16>::new();
        let r = ws.compute(&a, &settings()).unwrap();
        assert_eq!((r.rank, r.nullity()), (2, 1));
        let mut n = Mat::<16>::new();
        assert_eq!(ws.null_space_into(&mut n).unwrap(), 1);
        assert_eq!((n.rows(), n.cols()), (3, 1));
        let h = core::f64::consts::FRAC_1_SQRT_2;
        assert!(libm::fabs(libm::fabs(n.get(0, 0)) - h) < 1e-15);
        assert!(libm::fabs(n.get(0, 0) + n.get(1, 0)) < 1e-15);
        assert_eq!(n.get(2, 0), 0.0);
        let sig = ws.sigma();
        assert!(libm::fabs(sig[0] - core::f64::consts::SQRT_2) < 1e-15);
        assert!(libm::fabs(sig[1] - 1.0) < 1e-15);
        assert!(sig[2] < 1e-16);
        // The null direction's U column is zero.
        assert!(ws.u_col(2).iter().all(|&x| x == 0.0));
    }

    #[test]
    fn transpose_matches() {
        let a = Mat::<16>::from_rows(&[&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]]).unwrap();
        let mut w1 = SvdWorkspace::<16>::new();
        let mut w2 = SvdWorkspace::<16>::new();
        w1.compute(&a, &settings()).unwrap();
        let r2 = w2.compute_transpose(&a, &settings()).unwrap();
        assert_eq!((r2.rows, r2.cols, r2.rank), (3, 2, 2));
        for (x, y) in w1.sigma().iter().zip(w2.sigma()) {
            assert!(libm::fabs(x - y) < 1e-13);
        }
    }

    #[test]
    fn empty_zero_and_tiny() {
        let mut ws = SvdWorkspace::<16>::new();
        let r = ws
            .compute(&Mat::<16>::zeros(0, 0).unwrap(), &settings())
            .unwrap();
        assert_eq!((r.rank, r.nullity(), r.converged), (0, 0, true));
        let r = ws
            .compute(&Mat::<16>::zeros(0, 3).unwrap(), &settings())
            .unwrap();
        assert_eq!((r.rank, r.nullity()), (0, 3));
        assert_eq!(ws.v_col(2), &[0.0, 0.0, 1.0]);
        let r = ws
            .compute(&Mat::<16>::zeros(3, 0).unwrap(), &settings())
            .unwrap();
        assert_eq!((r.rank, r.nullity()), (0, 0));
        let r = ws
            .compute(&Mat::<16>::zeros(3, 3).unwrap(), &settings())
            .unwrap();
        assert_eq!((r.rank, r.sigma_max), (0, 0.0));
        // Entries of 1e-12: sigma = 1e-12 < 1e-9 * max(1, sigma_max), rank 0
        // (the absolute floor of the rank rule, SPEC section 5).
        let a = Mat::<16>::from_rows(&[&[1e-12, 0.0], &[0.0, 1e-12]]).unwrap();
        assert_eq!(ws.compute(&a, &settings()).unwrap().rank, 0);
        // Subnormal entries (about 18 significant bits at 1e-318): finite
        // factors, not NaN (the fuzzer's find), sigma right to their precision.
        let t = 1e-318;
        let a = Mat::<16>::from_rows(&[&[3.0 * t, 0.0], &[0.0, 4.0 * t]]).unwrap();
        ws.compute(&a, &settings()).unwrap();
        assert!(
            ws.sigma()
                .iter()
                .chain(ws.vt().as_slice())
                .all(|x| x.is_finite())
        );
        assert!(libm::fabs(ws.sigma()[0] / (4.0 * t) - 1.0) < 1e-4);
        // Huge and tiny scales survive the squares.
        for scale in [1e300, 1e-300] {
            let a = Mat::<16>::from_rows(&[&[3.0 * scale, 0.0], &[0.0, 4.0 * scale]]).unwrap();
            let r = ws.compute(&a, &settings()).unwrap();
            assert!(libm::fabs(ws.sigma()[0] / scale - 4.0) < 1e-15, "{scale}");
            assert!(libm::fabs(ws.sigma()[1] / scale - 3.0) < 1e-15, "{scale}");
            assert_eq!(r.rank, if scale > 1.0 { 2 } else { 0 });
        }
    }

    #[test]
    fn errors() {
        let mut ws = SvdWorkspace::<4>::new();
        let a = Mat::<16>::zeros(1, 3).unwrap();
        assert!(matches!(
            ws.compute(&a, &settings()),
            Err(Error::Capacity {
                needed: 9,
                capacity: 4,
                ..
            })
        ));
        let mut a = Mat::<16>::zeros(2, 2).unwrap();
        a.set(1, 0, f64::NAN);
        let e = ws.compute(&a, &settings()).unwrap_err();
        assert_eq!(
            e,
            Error::NonFinite {
                place: Place::Matrix {
                    name: 'A',
                    row: 1,
                    col: 0
                },
                field: Field::Entry
            }
        );
        let e = ws.compute_transpose(&a, &settings()).unwrap_err();
        assert_eq!(
            e,
            Error::NonFinite {
                place: Place::Matrix {
                    name: 'A',
                    row: 1,
                    col: 0
                },
                field: Field::Entry
            }
        );
        a.set(1, 0, f64::INFINITY);
        assert!(matches!(
            ws.compute(&a, &settings()),
            Err(Error::NonFinite { .. })
        ));
        let bad = Settings {
            rank_tol: f64::NAN,
            ..Settings::DEFAULT
        };
        assert!(matches!(
            ws.compute(&Mat::<4>::zeros(1, 1).unwrap(), &bad),
            Err(Error::BadSetting { name: "rank_tol" })
        ));
    }

    #[test]
    fn sweep_limit_is_reported() {
        let a = Mat::<16>::from_rows(&[
            &[4.0, 1.0, 2.0, 0.5],
            &[1.0, 3.0, 0.0, 1.0],
            &[2.0, 0.0, 5.0, 2.0],
            &[0.5, 1.0, 2.0, 6.0],
        ])
        .unwrap();
        let mut ws = SvdWorkspace::<16>::new();
        ws.set_max_sweeps(1);
        let r = ws.compute(&a, &settings()).unwrap();
        assert_eq!((r.sweeps, r.converged), (1, false));
        ws.set_max_sweeps(usize::MAX);
        let r = ws.compute(&a, &settings()).unwrap();
        assert!(r.converged && r.sweeps <= MAX_SWEEPS && r.sweeps > 1);
    }

    #[test]
    fn pseudoinverse_solve() {
        // A = [1 1; 1 1]: A^+ b = (b1 + b2) / 4 (1, 1).
        let a = Mat::<16>::from_rows(&[&[1.0, 1.0], &[1.0, 1.0]]).unwrap();
        let mut ws = SvdWorkspace::<16>::new();
        assert_eq!(ws.compute(&a, &settings()).unwrap().rank, 1);
        let mut x = [0.0; 2];
        ws.solve(&[1.0, 3.0], &mut x).unwrap();
        assert!(libm::fabs(x[0] - 1.0) < 1e-15 && libm::fabs(x[1] - 1.0) < 1e-15);
        assert!(ws.solve(&[1.0], &mut x).is_err());
        assert!(ws.solve(&[1.0, f64::NAN], &mut x).is_err());
    }
}
