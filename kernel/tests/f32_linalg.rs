//! The single-precision linear algebra (`Mat<N, f32>`, `SvdWorkspace<.., f32>`)
//! against the same routines in `f64` and against mathematics that holds for
//! any backward-stable one-sided Jacobi SVD.
//!
//! Every matrix is generated in `f32`; the `f64` reference decomposes the same
//! matrix widened exactly to `f64`, so the two see identical data and the
//! reference's own error (of order `n eps_f64`) is negligible.
//!
//! Bounds, and why they hold (eps = `f32::EPSILON` = 1.19e-7, S the sweeps
//! the f32 run reports, n the columns, m the rows):
//! - Backward error `||U S V^T - A||_F <= S n eps ||A||_F`: each rotation
//!   changes a column by a relative O(eps), and a column takes part in at
//!   most `S (n - 1)` rotations (the argument of `tests/svd.rs`, there in
//!   f64). The power-of-two pre-scaling is exact.
//! - Singular values: by Weyl's theorem the computed ones are the exact ones
//!   of A + E with E the backward error above, so they are within
//!   `||E||_2 <= ||E||_F <= S n eps ||A||_F` of the f64 reference.
//! - `|(V^T V - I)_ij| <= S n eps`: V is a product of the same rotations.
//! - `|u_i . u_j - delta_ij| <= (2 m + 2) eps` for i, j < rank: a converged
//!   run stopped because every computed `|a_i . a_j|` was at most
//!   `m eps ||a_i|| ||a_j||`, and the computed dot product is itself within
//!   `m eps ||a_i|| ||a_j||` of the exact one; the normalisation of each
//!   column adds one rounding.
//! - Graded columns `A = Q D` (Q orthogonal, D diagonal from 1 to 1e-5):
//!   one-sided Jacobi is accurate *relative to each singular value* for such
//!   matrices (Demmel and Veselić 1992: the error is O(eps kappa(Q)) relative,
//!   kappa(Q) = 1 here), so `|s_k - sigma_k| <= S n eps sigma_k`, a bound an
//!   only norm-wise accurate method (error ~ eps sigma_max) misses by orders
//!   of magnitude for the small ones.
#![allow(
    clippy::indexing_slicing,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]

mod common;

use common::splitmix::SplitMix as Rng;
use grasp_kernel::svd::SvdWorkspace;
use grasp_kernel::{Mat, Settings};

const CAP: usize = 256;
type Ws32 = SvdWorkspace<CAP, CAP, CAP, f32>;
type Ws64 = SvdWorkspace<CAP>;

const EPS: f64 = f32::EPSILON as f64;

/// Rank tolerance of the f32 tests. The noise singular values of an f32
/// decomposition are up to the backward error `S n eps ||A||_F` (about 2e-5
/// for n = 15 and 12 sweeps), so the kernel's default `rank_tol` of 1e-9,
/// chosen for f64, would count them as rank: 1e-4 is above that noise.
const RANK_TOL_F32: f64 = 1e-4;

fn settings32() -> Settings {
    Settings {
        rank_tol: RANK_TOL_F32,
        ..Settings::DEFAULT
    }
}

/// Shapes of the tests: square, tall, wide, and the grasp matrix's 6 x 3k.
const SHAPES: [(usize, usize); 8] = [
    (1, 1),
    (3, 3),
    (6, 4),
    (4, 6),
    (6, 12),
    (12, 6),
    (12, 12),
    (6, 15),
];

/// An m x n f32 matrix of entries uniform in [-1, 1), each at least 1e-3 in
/// magnitude (so scaling by 2^-110 stays in the normal range).
fn random32(m: usize, n: usize, seed: u64) -> Mat<CAP, f32> {
    let mut rng = Rng(seed);
    let mut a = Mat::<CAP, f32>::zeros(m, n).unwrap();
    for x in a.as_mut_slice() {
        let v = rng.next();
        let v = if v.abs() < 1e-3 { 1e-3 } else { v };
        *x = v as f32;
    }
    a
}

/// The same matrix in f64 (exact).
fn widen(a: &Mat<CAP, f32>) -> Mat<CAP> {
    let mut w = Mat::<CAP>::zeros(a.rows(), a.cols()).unwrap();
    for (x, &y) in w.as_mut_slice().iter_mut().zip(a.as_slice()) {
        *x = f64::from(y);
    }
    w
}

fn frob(a: &Mat<CAP>) -> f64 {
    a.as_slice().iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn dot32(a: &[f32], b: &[f32]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(&x, &y)| f64::from(x) * f64::from(y))
        .sum()
}

/// Decomposes `a` in f32 and in f64; panics unless the f32 run converged.
fn both(a32: &Mat<CAP, f32>, settings: &Settings) -> (Box<Ws32>, Box<Ws64>) {
    let mut w32 = Box::new(Ws32::new());
    let mut w64 = Box::new(Ws64::new());
    let r32 = w32.compute(a32, settings).unwrap();
    let r64 = w64.compute(&widen(a32), settings).unwrap();
    assert!(r32.converged && r64.converged, "{r32:?} {r64:?}");
    (w32, w64)
}

#[test]
fn singular_values_within_the_backward_error_of_f64() {
    let settings = Settings::DEFAULT;
    let mut worst: f64 = 0.0;
    for (m, n) in SHAPES {
        for seed in 0..20 {
            let a32 = random32(m, n, 1000 * m as u64 + 10 * n as u64 + seed);
            let (w32, w64) = both(&a32, &settings);
            let s = w32.info().sweeps.max(1) as f64;
            let bound = s * n as f64 * EPS * frob(&widen(&a32));
            for (k, (&x, &y)) in w32.sigma().iter().zip(w64.sigma()).enumerate() {
                let err = (f64::from(x) - y).abs();
                worst = worst.max(err / bound);
                assert!(err <= bound, "{m}x{n} seed {seed}: sigma_{k} {x} vs {y}");
            }
            // The reported sigma_max is the first singular value, in f32.
            assert_eq!(w32.info().sigma_max, w32.sigma()[0]);
        }
    }
    println!("worst |s32 - s64| / (S n eps ||A||_F) = {worst:.3}");
}

#[test]
fn f32_factors_reconstruct_and_are_orthonormal() {
    let settings = settings32();
    let mut worst = [0f64; 3];
    for (m, n) in SHAPES {
        for seed in 0..20 {
            let a32 = random32(m, n, 7 + 31 * seed + 1000 * (m * n) as u64);
            let a = widen(&a32);
            let (w, _) = both(&a32, &settings);
            let info = w.info();
            assert!(
                info.rank <= m.min(n),
                "{m}x{n} seed {seed}: rank {}",
                info.rank
            );
            let sn = info.sweeps.max(1) as f64 * n as f64;
            let s = w.sigma();
            let mut err2 = 0.0;
            for i in 0..m {
                for j in 0..n {
                    let x: f64 = (0..n)
                        .map(|k| {
                            f64::from(w.u_col(k)[i]) * f64::from(s[k]) * f64::from(w.v_col(k)[j])
                        })
                        .sum();
                    err2 += (x - a.get(i, j)).powi(2);
                }
            }
            let tag = format!("{m}x{n} seed {seed}");
            worst[0] = worst[0].max(err2.sqrt() / (sn * EPS * frob(&a)));
            assert!(err2.sqrt() <= sn * EPS * frob(&a), "{tag}: {}", err2.sqrt());
            for i in 0..n {
                for j in 0..n {
                    let e = dot32(w.v_col(i), w.v_col(j)) - if i == j { 1.0 } else { 0.0 };
                    worst[1] = worst[1].max(e.abs() / (sn * EPS));
                    assert!(e.abs() <= sn * EPS, "{tag}: V^T V - I at {i},{j}: {e}");
                }
            }
            let u_bound = (2 * m + 2) as f64 * EPS;
            for i in 0..info.rank {
                for j in 0..info.rank {
                    let e = dot32(w.u_col(i), w.u_col(j)) - if i == j { 1.0 } else { 0.0 };
                    worst[2] = worst[2].max(e.abs() / u_bound);
                    assert!(e.abs() <= u_bound, "{tag}: U^T U - I at {i},{j}: {e}");
                }
            }
        }
    }
    println!("worst fraction of the bound: reconstruction, V, U = {worst:.3?}");
}

/// A = B C with B m x r and C r x n, rounded to f32: its singular values
/// beyond r are rounding noise of order eps ||A||, so with a rank tolerance
/// well above that ([`RANK_TOL_F32`]; the default 1e-9 is below f32's noise) the
/// rank is r and V's trailing columns are a null space to the backward
/// error.
#[test]
fn rank_and_null_space_of_a_rank_deficient_f32_matrix() {
    let settings = settings32();
    for (m, n, r) in [(6, 12, 3), (6, 15, 5), (12, 6, 2), (8, 8, 4)] {
        for seed in 0..10 {
            let b = widen(&random32(m, r, 11 + seed));
            let c = widen(&random32(r, n, 97 + seed));
            let mut p = Mat::<CAP>::new();
            b.mul_into(&c, &mut p).unwrap();
            let mut a32 = Mat::<CAP, f32>::zeros(m, n).unwrap();
            for (x, &y) in a32.as_mut_slice().iter_mut().zip(p.as_slice()) {
                *x = y as f32;
            }
            let (w, _) = both(&a32, &settings);
            let info = w.info();
            assert_eq!(info.rank, r, "{m}x{n} rank {r} seed {seed}");
            let a = widen(&a32);
            let bound = info.sweeps as f64 * n as f64 * EPS * frob(&a);
            let mut null = Mat::<CAP, f32>::new();
            assert_eq!(w.null_space_into(&mut null).unwrap(), n - r);
            for k in 0..n - r {
                let v: Vec<f64> = (0..n).map(|i| f64::from(null.get(i, k))).collect();
                let mut av = vec![0.0; m];
                a.mul_vec(&v, &mut av).unwrap();
                let norm = av.iter().map(|x| x * x).sum::<f64>().sqrt();
                assert!(norm <= bound, "{m}x{n} seed {seed}: ||A v_{k}|| = {norm}");
            }
        }
    }
}

/// The pre-scaling by a power of two is exact, so scaling A by 2^k scales
/// every singular value by exactly 2^k and leaves U and V bit-for-bit alone,
/// even where the squares of the entries would overflow (2^120: entries to
/// 1.3e36, squares to 1.8e72) or leave the normal range (2^-110) in f32.
#[test]
fn power_of_two_scaling_is_exact_in_f32() {
    let settings = Settings::DEFAULT;
    for (m, n) in [(3, 3), (6, 12), (12, 6)] {
        let a = random32(m, n, 5);
        let mut w = Box::new(Ws32::new());
        w.compute(&a, &settings).unwrap();
        for k in [-110, -40, 40, 120] {
            let f = 2f32.powi(k);
            let mut b = a.clone();
            for x in b.as_mut_slice() {
                *x *= f;
            }
            let mut wb = Box::new(Ws32::new());
            let info = wb.compute(&b, &settings).unwrap();
            assert!(info.converged);
            for (x, y) in w.sigma().iter().zip(wb.sigma()) {
                assert_eq!(x * f, *y, "{m}x{n} 2^{k}");
            }
            assert_eq!(w.ut(), wb.ut(), "{m}x{n} 2^{k}");
            assert_eq!(w.vt(), wb.vt(), "{m}x{n} 2^{k}");
        }
    }
}

/// Q D with Q orthogonal (the V of an f64 SVD of a random matrix) and D
/// graded from 1 to 1e-5: each singular value to a relative S n eps.
#[test]
fn graded_columns_keep_relative_accuracy_in_f32() {
    let settings = Settings::DEFAULT;
    for (n, seed) in [(4, 1), (6, 2), (8, 3), (12, 4)] {
        let mut q = Box::new(Ws64::new());
        q.compute(&widen(&random32(n, n, seed)), &settings).unwrap();
        let mut a32 = Mat::<CAP, f32>::zeros(n, n).unwrap();
        for j in 0..n {
            let d = 10f64.powf(-5.0 * j as f64 / (n - 1) as f64);
            for i in 0..n {
                a32.set(i, j, (q.v_col(j)[i] * d) as f32);
            }
        }
        let (w32, w64) = both(&a32, &settings);
        let sn = w32.info().sweeps as f64 * n as f64;
        for (k, (&x, &y)) in w32.sigma().iter().zip(w64.sigma()).enumerate() {
            let rel = (f64::from(x) - y).abs() / y;
            assert!(
                rel <= sn * EPS,
                "n {n}: sigma_{k} {x} vs {y}, relative {rel}"
            );
        }
    }
}

/// A square, well-conditioned system by the f32 pseudoinverse: the solution
/// of A x = A x0 is x0 to kappa(A) times the backward error.
#[test]
fn f32_least_norm_solve_recovers_x() {
    let settings = Settings::DEFAULT;
    for (n, seed) in [(3, 21), (6, 22), (12, 23)] {
        let a32 = random32(n, n, seed);
        let (w, w64) = both(&a32, &settings);
        let s64 = w64.sigma();
        let kappa = s64[0] / s64[n - 1];
        let x0: Vec<f32> = (0..n).map(|i| 1.0 - 0.25 * i as f32).collect();
        let mut b = vec![0f32; n];
        a32.mul_vec(&x0, &mut b).unwrap();
        let mut x = vec![0f32; n];
        w.solve(&b, &mut x).unwrap();
        let norm0 = dot32(&x0, &x0).sqrt();
        let diff: f64 = x
            .iter()
            .zip(&x0)
            .map(|(&p, &q)| (f64::from(p) - f64::from(q)).powi(2))
            .sum::<f64>()
            .sqrt();
        // The product b = A x0 in f32 and the backward error of the SVD each
        // perturb the system by O(n eps) relative; the solution moves by
        // kappa times that.
        let bound = kappa * 2.0 * w.info().sweeps as f64 * n as f64 * EPS;
        assert!(diff <= bound * norm0, "n {n}: kappa {kappa}, error {diff}");
    }
}

static ZERO32: Mat<4, f32> = Mat::new();

#[test]
fn mat_f32_is_const_and_exact_on_small_integers() {
    assert_eq!((ZERO32.rows(), ZERO32.cols()), (0, 0));
    let a = Mat::<6, f32>::from_rows(&[&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]]).unwrap();
    let mut at = Mat::<6, f32>::new();
    a.transpose_into(&mut at).unwrap();
    let mut p = Mat::<4, f32>::new();
    a.mul_into(&at, &mut p).unwrap();
    // [1 2 3; 4 5 6] [1 4; 2 5; 3 6] = [14 32; 32 77]
    assert_eq!(p.as_slice(), &[14.0, 32.0, 32.0, 77.0]);
    assert_eq!(a.max_abs(), 6.0);
    let mut bad = a.clone();
    bad.set(1, 2, f32::NAN);
    assert_eq!(bad.first_non_finite(), Some((1, 2)));
}
