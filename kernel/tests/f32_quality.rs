//! The generic modules outside the front door in single precision: the
//! quality indices, the grasp stiffness, Nguyen's test, the least-norm
//! solutions and the subspace distance, `f32` against `f64`, on Example 1 of
//! the chapter (Part 5: SF and HF contacts, five joints) and on seeded
//! random hands (`common::hand`, the hands of `tests/quality.rs`).
//!
//! The `f64` kernel runs on the `f64` data, the `f32` kernel on the same
//! data rounded to `f32` (`System::copy_from`). Rounding the data is a
//! relative perturbation of eps/2 per entry (eps = `f32::EPSILON` =
//! 1.19e-7), the same size as the backward error of one `f32` operation, so
//! it is counted in the backward error below. The `f64` answers are the
//! reference: their own error is smaller by eps_f64 / eps_f32 = 2^-29.
//!
//! Bounds, and why they hold (the quantities of the conditions come from a
//! dense nalgebra SVD of the `f64` data):
//! - A one-sided Jacobi SVD of an m x n matrix A in `f32` is the exact SVD
//!   of A + E with `||E||_F <= S n eps ||A||_F`, S the sweeps (see
//!   `tests/f32_linalg.rs`); with S <= 12 (the `f32` runs here take fewer)
//!   and the rounding of the data, `c(n) = 16 n` bounds the constant:
//!   `e(A) = c(n) eps ||A||_F`.
//! - Singular values (Weyl): `|s32_k - s64_k| <= e(A)`. So sigma_min(G) is
//!   within `e(G)`, and the isotropy sigma_min / sigma_max within `2 e(G) /
//!   sigma_min(G)` relative.
//! - H_O = (G^T)^+ J = A^+ J, A = G^T full rank: a perturbation E of A
//!   moves it, to first order, by `-A^+ E H_O + (A^T A)^-1 E^T (I - P) J`
//!   (P = A A^+, the projector on R(G^T)), so by at most
//!   `||E|| / sigma_min(G) (||H_O|| + ||(I - P) J|| / sigma_min(G))`; the
//!   rows of `T = S^-1 U^T J` are formed with `l eps` relative error per
//!   entry, and T's own SVD adds its backward error: each sigma_k(H_O) is
//!   within `e(H) = 2 e(G) / sigma_min(G) (||H_O||_2 + ||(I - P) J||_2 /
//!   sigma_min(G)) + c(n_q) eps ||H_O||_F` (2-norms, the factor 2 for the
//!   second order and the forming of T).
//!   sigma_min(H_O) is within `e(H)`, the uniformity within
//!   `2 e(H) / sigma_min(H_O)` relative, the volume (a product of six
//!   singular values) within `6 e(H) / sigma_min(H_O)` relative.
//! - Stiffness K = G C^-1 G^T, C = B B^T with B = [K_c^-1/2, J K_q^-1/2,
//!   J S K_z^-1/2]: the SVD of B^T is exact for B + E, `||E|| <= e(B)`, so
//!   C moves by `2 ||B|| e(B)` and K, to first order, by
//!   `G C^-1 (Delta C) C^-1 G^T`: at most `2 ||G C^-1||_2^2 ||B||_2 e(B)`
//!   (times 2 for the second order), plus the rounding of G and the
//!   forming of M = G V S^-1, `2 c(l) eps ||G||_2 ||G C^-1||_2`, on every
//!   entry of K.
//! - Least norm `x = A^+ b` with b in R(A), the rank r kept: the
//!   perturbation of the pseudoinverse (Wedin) gives
//!   `||x32 - x64|| <= 2 c(n) eps kappa_r ||x64||` with
//!   `kappa_r = sigma_1 / sigma_r` (b's own rounding, eps ||b||, is inside
//!   it: `||b|| <= sigma_1 ||x||`). The null-space bases of the same solve
//!   are within `2 c(n) eps kappa_r` in the distance of
//!   `subspace_distance` (the sin theta theorem, gap sigma_r).
//! - Nguyen: a pairing's vertices V = p + k n come from `k = ((p_b - p_a) x
//!   n_b) / (n_a x n_b)`, off by about `eps R / |den|` (R the size of the
//!   points and vertices, den the smaller of the two cross products of the
//!   pairing); u = (V2 - V1) / |V2 - V1| by that over w = |V2 - V1|; the
//!   coefficients of u in the cone's edges by `eps / |den|` more, divided
//!   by |den|: `|margin32 - margin64| <= 64 eps (1 + R / (den w)) / den`,
//!   the largest over the pairings (the margin is a maximum of minima, which
//!   moves no more than its terms).
//!
//! Ranks and exact zeros: where the `f64` decision has a clear margin (the
//! `f32` analysis reports no marginal rank), the `f32` ranks, nullities and
//! the exact 0, 0, infinity of the H_O indices at rank(GJ) < 6 are the
//! `f64` ones exactly; a Nguyen verdict is the `f64` one whenever the `f64`
//! margin is farther from 0 than the bound.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]

mod common;

use common::hand::{Hand, HandRng, MODELS, Motion};
use grasp_kernel::nguyen::{Nguyen, NguyenSettings, nguyen_four, nguyen_two_cones};
use grasp_kernel::quality::{
    CapsQualityWorkspace, CapsStiffnessWorkspace, Diagonal, Quality, StiffnessInput, Synergies,
    grasp_stiffness, quality,
};
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::{ContactModel, Mat, Real, Settings, caps};
use nalgebra::DMatrix;

const EPS: f64 = f32::EPSILON as f64;

/// The constant of the backward error of an SVD with n columns (module
/// documentation).
fn c(n: usize) -> f64 {
    16.0 * n as f64
}

type Sys<R> = grasp_kernel::System<{ caps::CONTACTS }, { caps::MAT }, R>;

fn settings<R: Real>() -> Settings {
    R::CONFIG.tolerances
}

/// The largest ratio difference / bound seen, per quantity.
#[derive(Default, Debug)]
struct Worst(Vec<(&'static str, f64, f64, f64)>);

impl Worst {
    /// Checks `|a - b| <= bound` and records the ratio.
    fn check(&mut self, what: &'static str, a: f64, b: f64, bound: f64, case: &str) {
        let d = (a - b).abs();
        assert!(
            d <= bound,
            "{case}: {what}: f32 {a} vs f64 {b}, difference {d:e} > bound {bound:e}"
        );
        let ratio = if bound > 0.0 { d / bound } else { 0.0 };
        match self.0.iter_mut().find(|w| w.0 == what) {
            Some(w) if ratio > w.1 => *w = (what, ratio, d, bound),
            Some(_) => {}
            None => self.0.push((what, ratio, d, bound)),
        }
    }

    fn report(&self, test: &str) {
        for (what, ratio, d, bound) in &self.0 {
            eprintln!(
                "{test}: {what}: worst difference {d:.3e} = {ratio:.2e} of its bound {bound:.3e}"
            );
        }
    }
}

fn dense<const N: usize>(m: &Mat<N>) -> DMatrix<f64> {
    DMatrix::from_fn(m.rows(), m.cols(), |i, j| m.get(i, j))
}

/// The test systems: Example 1 (Part 5) and seeded random hands, in f64.
fn systems() -> Vec<(String, Box<caps::System>)> {
    let mut out = Vec::new();
    let g = common::example_1([ContactModel::SF, ContactModel::HF]);
    let mut sys = Box::new(caps::System::new());
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    out.push(("Example 1".to_string(), sys));
    let mut rng = HandRng(0x5EED_F32A_0000_0001);
    for round in 0..9 {
        let m = MODELS[round % MODELS.len()];
        let hand = Hand::random(&mut rng, m);
        let order: Vec<usize> = (0..m.len()).collect();
        let motion = if round % 2 == 0 {
            Motion::IDENTITY
        } else {
            Motion::random(&mut rng)
        };
        out.push((format!("random hand {round}"), hand.system(&motion, &order)));
    }
    out
}

/// The f64 system rounded to f32.
fn rounded(sys: &caps::System) -> Box<Sys<f32>> {
    let mut s = Box::new(Sys::<f32>::new());
    s.copy_from(sys).unwrap();
    s
}

/// Ranks in the scalar of `sys`, and whether one of them is marginal.
fn analyze<R: Real>(sys: &Sys<R>) -> grasp_kernel::subspace::Subspaces {
    let mut ws = Box::new(CapsWorkspace::<R>::new());
    subspace::analyze(sys, &settings::<R>(), &mut ws).unwrap()
}

/// Every singular value of `a` (f64) lies outside the f32 verdict band of
/// the f32 rank threshold, `rank_tol_f32 max(1, sigma_max)` (times or over
/// 16): the f32 rank decision has a clear margin.
fn clear(a: &DMatrix<f64>) -> bool {
    let sv = a.singular_values();
    let tol = settings::<f32>().rank_tol * sv.max().max(1.0);
    let band = <f32 as Real>::VERDICT_BAND;
    sv.iter().all(|&s| s > tol * band || s <= tol / band)
}

fn indices<R: Real>(sys: &Sys<R>) -> (grasp_kernel::subspace::Subspaces, Quality) {
    let sub = analyze(sys);
    let mut ws = Box::new(CapsQualityWorkspace::<R>::new());
    let q = quality(sys, &sub.rank, &settings::<R>(), &mut ws).unwrap();
    (sub, q)
}

#[test]
fn f32_quality_indices_agree_with_f64() {
    let mut worst = Worst::default();
    let (mut full, mut marginal) = (0, 0);
    for (name, s64) in systems() {
        let s32 = rounded(&s64);
        let (sub64, q64) = indices(&*s64);
        let (sub32, q32) = indices(&*s32);
        assert!(q64.converged && q32.converged, "{name}");
        if sub32.marginal {
            marginal += 1;
        } else {
            assert_eq!(sub32.rank, sub64.rank, "{name}");
            assert_eq!(sub32.nullity, sub64.nullity, "{name}");
            assert_eq!(sub32.classes, sub64.classes, "{name}");
        }
        let (g, j) = (dense(&s64.g), dense(&s64.j));
        // The ranks the indices depend on, rank(G) and rank(GJ), have a
        // clear f64 margin: each is then the f64 one in f32.
        assert!(
            clear(&g) && clear(&(&g * &j)),
            "{name}: a rank of G or GJ in the f32 band"
        );
        assert_eq!(
            (sub32.rank.g, sub32.rank.gj),
            (sub64.rank.g, sub64.rank.gj),
            "{name}"
        );
        let sg = g.singular_values();
        let (gmax, gmin) = (sg.max(), sg.min());
        let eg = c(6) * EPS * g.norm();
        worst.check("sigma_min(G)", q32.sigma_min_g, q64.sigma_min_g, eg, &name);
        let iso = 2.0 * eg / gmin * q64.isotropy_g;
        worst.check("isotropy(G)", q32.isotropy_g, q64.isotropy_g, iso, &name);
        assert!(gmax > 0.0);
        if sub64.rank.gj < 6 {
            // rank(GJ) < n_nu: exactly 0, 0, infinity in both.
            for q in [&q32, &q64] {
                assert_eq!(q.ellipsoid_volume, 0.0, "{name}");
                assert_eq!(q.sigma_min_ho, 0.0, "{name}");
                assert_eq!(q.uniformity_ho, f64::INFINITY, "{name}");
            }
            continue;
        }
        full += 1;
        let ggt_inv = (&g * g.transpose()).try_inverse().unwrap();
        let ho = &ggt_inv * &g * &j;
        let sh = ho.singular_values();
        let hmin = sh.min();
        // (I - P) J, P = G^T (G G^T)^-1 G the projector on R(G^T).
        let p = g.transpose() * &ggt_inv * &g;
        let l = s64.l();
        let rest = (DMatrix::identity(l, l) - p) * &j;
        let two_norm = |m: &DMatrix<f64>| m.singular_values().max();
        let eh = 2.0 * eg / gmin * (two_norm(&ho) + two_norm(&rest) / gmin)
            + c(s64.n_q()) * EPS * ho.norm();
        worst.check(
            "sigma_min(H_O)",
            q32.sigma_min_ho,
            q64.sigma_min_ho,
            eh,
            &name,
        );
        let (u, v) = (q64.uniformity_ho, q64.ellipsoid_volume);
        worst.check(
            "uniformity(H_O)",
            q32.uniformity_ho,
            u,
            2.0 * eh / hmin * u,
            &name,
        );
        worst.check(
            "ellipsoid volume",
            q32.ellipsoid_volume,
            v,
            6.0 * eh / hmin * v,
            &name,
        );
    }
    assert!(full >= 6, "too few hands with rank(GJ) = 6: {full}");
    assert!(marginal <= 2, "{marginal} systems with a marginal f32 rank");
    eprintln!("quality: {full} systems with rank(GJ) = 6, {marginal} with a marginal f32 analysis");
    worst.report("quality");
}

/// Synergies of a hand with `n_q` joints: two columns, S_ij = sin(i + 2 j).
fn synergy_matrix(n_q: usize) -> Vec<f64> {
    (0..n_q * 2)
        .map(|k| ((k / 2) as f64 + 2.0 * (k % 2) as f64 + 0.5).sin())
        .collect()
}

/// K in the scalar of `sys`, with K_c = 2, K_q = 0.5 + 0.1 q and, when
/// `synergies`, two synergies of stiffness 3 (all given in f64, rounded).
fn stiffness<R: Real>(sys: &Sys<R>, synergies: bool) -> DMatrix<f64> {
    let n_q = sys.n_q();
    let kq: Vec<R> = (0..n_q)
        .map(|q| R::from_f64(0.5 + 0.1 * q as f64))
        .collect();
    let s: Vec<R> = synergy_matrix(n_q).into_iter().map(R::from_f64).collect();
    let input = StiffnessInput {
        contact: Diagonal::Scalar(R::from_f64(2.0)),
        joint: Diagonal::Each(&kq),
        synergies: synergies.then(|| Synergies {
            s: &s,
            n_z: 2,
            stiffness: Diagonal::Scalar(R::from_f64(3.0)),
        }),
    };
    let mut ws = Box::new(CapsStiffnessWorkspace::<R>::new());
    let mut k: Mat<36, R> = Mat::new();
    let r = grasp_stiffness(sys, &input, &settings::<R>(), &mut ws, &mut k).unwrap();
    assert!(r.complete && r.converged);
    DMatrix::from_fn(6, 6, |a, b| k.get(a, b).to_f64())
}

/// B = [K_c^-1/2 I, J K_q^-1/2, J S K_z^-1/2] of [`stiffness`], in f64.
fn b_matrix(sys: &caps::System, synergies: bool) -> DMatrix<f64> {
    let (l, n_q) = (sys.l(), sys.n_q());
    let j = dense(&sys.j);
    let mut cols = vec![DMatrix::identity(l, l) / 2f64.sqrt()];
    let kq = DMatrix::from_fn(n_q, n_q, |a, b| {
        if a == b {
            1.0 / (0.5 + 0.1 * a as f64).sqrt()
        } else {
            0.0
        }
    });
    cols.push(&j * kq);
    if synergies {
        let s = DMatrix::from_row_slice(n_q, 2, &synergy_matrix(n_q));
        cols.push(&j * s / 3f64.sqrt());
    }
    let n: usize = cols.iter().map(|m| m.ncols()).sum();
    let mut b = DMatrix::zeros(l, n);
    let mut at = 0;
    for m in cols {
        b.columns_mut(at, m.ncols()).copy_from(&m);
        at += m.ncols();
    }
    b
}

#[test]
fn f32_grasp_stiffness_agrees_with_f64() {
    let mut worst = Worst::default();
    for (name, s64) in systems() {
        let s32 = rounded(&s64);
        for synergies in [false, true] {
            let (k64, k32) = (stiffness(&*s64, synergies), stiffness(&*s32, synergies));
            let b = b_matrix(&s64, synergies);
            let g = dense(&s64.g);
            let two_norm = |m: &DMatrix<f64>| m.singular_values().max();
            let gc = &g * (&b * b.transpose()).try_inverse().unwrap();
            let (gc2, b2, g2) = (two_norm(&gc), two_norm(&b), two_norm(&g));
            let l = s64.l();
            let eb = c(l) * EPS * b.norm();
            let bound = 4.0 * gc2 * gc2 * b2 * eb + 2.0 * c(l) * EPS * g2 * gc2;
            let what = if synergies { "K (synergies)" } else { "K" };
            for a in 0..6 {
                for bb in 0..6 {
                    worst.check(what, k32[(a, bb)], k64[(a, bb)], bound, &name);
                }
            }
        }
    }
    worst.report("stiffness");
}

/// A least-norm solve in the scalar of `sys`: which (0 J^+, 1 (G^T)^+,
/// 2 -G^+, 3 (J^T)^+), its right-hand side given in f64 (rounded), the
/// solution and the null-space basis widened to f64, the rank.
fn solve<R: Real>(sys: &Sys<R>, which: usize, rhs: &[f64]) -> (Vec<f64>, Mat<4096>, usize) {
    let s = settings::<R>();
    let mut ws = Box::new(CapsWorkspace::<R>::new());
    let b: Vec<R> = rhs.iter().map(|&x| R::from_f64(x)).collect();
    let n = [sys.n_q(), sys.n_nu(), sys.l(), sys.l()][which];
    let mut x = vec![R::ZERO; n];
    let r = match which {
        0 => subspace::joint_velocity(sys, &s, &b, &mut x, &mut ws),
        1 => subspace::object_twist(sys, &s, &b, &mut x, &mut ws),
        2 => subspace::contact_force_for_wrench(sys, &s, &b, &mut x, &mut ws),
        _ => subspace::contact_force_for_torque(sys, &s, &b, &mut x, &mut ws),
    }
    .unwrap();
    assert!(r.converged);
    let mut null = Mat::<4096>::new();
    match which {
        0 => null.convert_from(ws.null_j()),
        1 => null.convert_from(ws.null_gt()),
        2 => null.convert_from(ws.null_g()),
        _ => null.convert_from(ws.null_jt()),
    }
    .unwrap();
    // The f32 basis spans the same space as itself in the f32 distance.
    let mut scratch = Box::new(Mat::<8192, R>::new());
    let mut own = Mat::<4096, R>::new();
    own.convert_from(&null).unwrap();
    let d = subspace::subspace_distance(&own, &own, &s, &mut scratch).unwrap();
    assert!(d <= 64.0 * R::EPSILON.to_f64(), "{d}");
    assert!(
        subspace::same_subspace(&own, &own, 64.0 * R::EPSILON.to_f64(), &s, &mut scratch).unwrap()
    );
    (x.iter().map(|v| v.to_f64()).collect(), null, r.rank)
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[test]
fn f32_least_norm_solutions_agree_with_f64() {
    let mut worst = Worst::default();
    let names = ["J^+ nu_cc", "(G^T)^+ nu_cc", "-G^+ g", "(J^T)^+ tau"];
    let dnames = ["N(J)", "N(G^T)", "N(G)", "N(J^T)"];
    for (name, s64) in systems() {
        let s32 = rounded(&s64);
        let (g, j) = (dense(&s64.g), dense(&s64.j));
        let (l, n_q) = (s64.l(), s64.n_q());
        let wave = |n: usize, f: f64| DMatrix::from_fn(n, 1, |i, _| (f * (i as f64 + 1.0)).cos());
        // Right-hand sides in the range of each operator.
        let ops = [
            (j.clone(), &j * wave(n_q, 0.7)),
            (g.transpose(), g.transpose() * wave(6, 1.3)),
            (g.clone(), &g * wave(l, 0.4)),
            (j.transpose(), j.transpose() * wave(l, 0.9)),
        ];
        for (which, (a, b)) in ops.iter().enumerate() {
            let rhs: Vec<f64> = b.iter().copied().collect();
            let (x64, n64, r64) = solve(&*s64, which, &rhs);
            let (x32, n32, r32) = solve(&*s32, which, &rhs);
            assert_eq!(r32, r64, "{name}: {}", names[which]);
            let sv = a.singular_values();
            let mut sv: Vec<f64> = sv.iter().copied().collect();
            sv.sort_by(|p, q| q.total_cmp(p));
            let kappa = sv[0] / sv[r64 - 1];
            let bound = 2.0 * c(a.ncols()) * EPS * kappa;
            let diff: Vec<f64> = x32.iter().zip(&x64).map(|(p, q)| p - q).collect();
            worst.check(names[which], norm(&diff), 0.0, bound * norm(&x64), &name);
            let mut scratch = Box::new(Mat::<8192>::new());
            let d =
                subspace::subspace_distance(&n32, &n64, &Settings::DEFAULT, &mut scratch).unwrap();
            assert_eq!(n32.cols(), n64.cols());
            worst.check(dnames[which], d, 0.0, bound, &name);
        }
    }
    worst.report("least norm");
}

/// The cone edges of two hard fingers, as the kernel forms them, in f64.
fn cone_edges(
    p: &[[f64; 2]; 2],
    n: &[[f64; 2]; 2],
    mu: &[f64; 2],
) -> ([[f64; 2]; 4], [[f64; 2]; 4]) {
    let mut pts = [[0.0; 2]; 4];
    let mut e = [[0.0; 2]; 4];
    for i in 0..2 {
        let t = [-n[i][1], n[i][0]];
        let s = 1.0 / (1.0 + mu[i] * mu[i]).sqrt();
        for (k, sign) in [(2 * i, 1.0), (2 * i + 1, -1.0)] {
            e[k] = [
                (n[i][0] + sign * mu[i] * t[0]) * s,
                (n[i][1] + sign * mu[i] * t[1]) * s,
            ];
            pts[k] = p[i];
        }
    }
    (pts, e)
}

fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The bound on |margin32 - margin64| (module documentation), or `None`
/// when a pairing is too close to parallel or concurrent lines for the
/// bound to mean anything (those configurations are drawn again).
fn nguyen_bound(p: &[[f64; 2]; 4], n: &[[f64; 2]; 4]) -> Option<f64> {
    let vertex = |a: usize, b: usize| {
        let den = cross2(n[a], n[b]);
        let d = [p[b][0] - p[a][0], p[b][1] - p[a][1]];
        let k = cross2(d, n[b]) / den;
        ([p[a][0] + k * n[a][0], p[a][1] + k * n[a][1]], den.abs())
    };
    let r0 = p.iter().map(|q| q[0].hypot(q[1])).fold(0.0, f64::max);
    let mut bound: f64 = 0.0;
    for [a, b, cc, d] in [[0, 1, 2, 3], [0, 2, 1, 3], [0, 3, 1, 2]] {
        let ((v1, d1), (v2, d2)) = (vertex(a, b), vertex(cc, d));
        let den = d1.min(d2);
        let w = (v2[0] - v1[0]).hypot(v2[1] - v1[1]);
        if den < 0.05 || w < 0.05 {
            return None;
        }
        let r = 1.0 + r0 + v1[0].hypot(v1[1]) + v2[0].hypot(v2[1]);
        bound = bound.max(64.0 * EPS * (1.0 + r / (den * w)) / den);
    }
    Some(bound)
}

fn unit(a: f64) -> [f64; 2] {
    [a.cos(), a.sin()]
}

fn to32<const K: usize>(v: &[[f64; 2]; K]) -> [[f32; 2]; K] {
    v.map(|x| x.map(|y| y as f32))
}

fn to64<const K: usize>(v: &[[f32; 2]; K]) -> [[f64; 2]; K] {
    v.map(|x| x.map(f64::from))
}

fn compare_nguyen(
    r32: &Nguyen,
    r64: &Nguyen,
    bound: f64,
    case: &str,
    worst: &mut Worst,
    what: &'static str,
) {
    worst.check(what, r32.margin, r64.margin, bound, case);
    if r64.margin.abs() > bound {
        assert_eq!(r32.closed, r64.closed, "{case}");
    }
}

#[test]
fn f32_nguyen_agrees_with_f64() {
    let mut worst = Worst::default();
    let mut rng = common::Rng(0xF32_A6E5);
    let (mut four, mut two, mut closed) = (0, 0, 0);
    let s32 = settings::<f32>();
    let ns32 = NguyenSettings::for_scalar::<f32>();
    assert_eq!(ns32, NguyenSettings::F32);
    assert_eq!(NguyenSettings::for_scalar::<f64>(), NguyenSettings::DEFAULT);
    for case in 0..400 {
        // Four contacts around a unit circle, normals within 0.7 rad of
        // inward: about half the draws are form closed.
        let mut p = [[0.0; 2]; 4];
        let mut n = [[0.0; 2]; 4];
        for i in 0..4 {
            let phi = rng.range(0.0, core::f64::consts::TAU);
            let r = rng.range(0.5, 1.5);
            p[i] = [r * phi.cos(), r * phi.sin()];
            n[i] = unit(phi + core::f64::consts::PI + rng.range(-0.7, 0.7));
        }
        let (p32, n32) = (to32(&p), to32(&n));
        let (p, n) = (to64(&p32), to64(&n32));
        let Some(bound) = nguyen_bound(&p, &n) else {
            continue;
        };
        four += 1;
        let r64 = nguyen_four(&p, &n, &Settings::DEFAULT, &NguyenSettings::DEFAULT).unwrap();
        let r32 = nguyen_four(&p32, &n32, &s32, &ns32).unwrap();
        closed += usize::from(r64.closed);
        compare_nguyen(
            &r32,
            &r64,
            bound,
            &format!("four contacts {case}"),
            &mut worst,
            "margin (four)",
        );
        // Two hard fingers at the first two points.
        let (q, m) = ([p[0], p[1]], [n[0], n[1]]);
        let mu = [rng.range(0.1, 1.0), rng.range(0.1, 1.0)].map(|x| f64::from(x as f32));
        let (pe, ne) = cone_edges(&q, &m, &mu);
        let Some(bound) = nguyen_bound(&pe, &ne) else {
            continue;
        };
        two += 1;
        let r64 =
            nguyen_two_cones(&q, &m, &mu, &Settings::DEFAULT, &NguyenSettings::DEFAULT).unwrap();
        let r32 =
            nguyen_two_cones(&to32(&q), &to32(&m), &mu.map(|x| x as f32), &s32, &ns32).unwrap();
        closed += usize::from(r64.closed);
        compare_nguyen(
            &r32,
            &r64,
            bound,
            &format!("two cones {case}"),
            &mut worst,
            "margin (two cones)",
        );
    }
    assert!(
        four >= 100 && two >= 50 && closed >= 40,
        "{four} {two} {closed}"
    );
    eprintln!("nguyen: {four} four-contact and {two} two-cone cases, {closed} closed");
    worst.report("nguyen");
}
