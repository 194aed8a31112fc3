//! Robustness (issue 6): every class of bad input the README's table lists,
//! degenerate geometry handled on purpose, the worst-case bounds (SVD sweeps,
//! simplex pivots), and the full analysis on thousands of random valid grasps
//! at the shipped capacity, each answer checked for finiteness and
//! consistency with an independent recomputation.
//!
//! Tolerances used in the checks, and why:
//! - `1e-9 * (1 + |G| |x|)` for residuals of equalities the simplex enforces
//!   (its feasibility tolerance is 1e-9 absolute + 1e-9 relative, and the
//!   equality elimination pivots on the largest entry, so rounding stays a
//!   few ulps times the size of the terms);
//! - `1e-7` on face slacks (`F lambda - d >= -1e-7`): the ratio test is
//!   Harris', which may overshoot a bound by the feasibility tolerance, and
//!   the slack is a combination of up to 4 such values.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::too_many_arguments
)]

mod common;

use grasp_kernel::Resist;
use grasp_kernel::closure::{self, Lp1Variant, Lp1Workspace, NotComputed};
use grasp_kernel::cone::{self, ConeSettings};
use grasp_kernel::error::{Field, Item, Place};
use grasp_kernel::force::{self, CapsForceWorkspace, NotForceClosed};
use grasp_kernel::nguyen::{self, NguyenSettings};
use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
use grasp_kernel::subspace::{self, CapsWorkspace, SubspaceWorkspace};
use grasp_kernel::svd::{MAX_SWEEPS, SvdWorkspace};
use grasp_kernel::{Contact, ContactModel, Error, Grasp, Joint, Mat, Settings, Space, caps};

const S: Settings = Settings::DEFAULT;
const LP: SimplexSettings = SimplexSettings::DEFAULT;
const CONE: ConeSettings = ConeSettings::DEFAULT;

type G16 = caps::Grasp;
type Sys = caps::System;

// ---------------------------------------------------------------- helpers

/// xorshift64*: deterministic, dependency-free.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn dir(&mut self) -> [f64; 3] {
        loop {
            let v = [
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            ];
            let n = norm(&v);
            if n > 0.1 && n <= 1.0 {
                return v.map(|x| x / n);
            }
        }
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = norm(&v);
    v.map(|x| x / n)
}

fn sys_of<const C: usize, const Q: usize>(g: &Grasp<C, Q>) -> Box<Sys> {
    let mut sys = Box::new(Sys::new());
    g.system_into(&S, &mut sys).unwrap();
    sys
}

fn build_err<const C: usize, const Q: usize>(g: &Grasp<C, Q>) -> Error {
    let mut sys = Box::new(Sys::new());
    g.system_into(&S, &mut sys).unwrap_err()
}

/// A valid spatial base grasp: two HF contacts on a unit sphere, one joint.
fn base() -> G16 {
    let mut g = G16::new(Space::Spatial);
    let mut c1 = Contact::new([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], ContactModel::HF);
    c1.tangent = Some([0.0, 1.0, 0.0]);
    c1.mu = 0.5;
    let mut c2 = Contact::new([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], ContactModel::SF);
    c2.mu = 0.5;
    c2.torsion = 0.1;
    g.push_contact(c1).unwrap();
    g.push_contact(c2).unwrap();
    g.push_joint(Joint::revolute([-2.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0b01))
        .unwrap();
    g.push_joint(Joint::prismatic([1.0, 0.0, 0.0], 0b10))
        .unwrap();
    g
}

/// Everything the analysis reports, for comparisons between variants of one grasp.
#[derive(Debug, Clone, Copy)]
struct Verdict {
    rank_g: usize,
    rank_j: usize,
    g_jt: usize,
    form_closed: bool,
    lp1_d: Option<f64>,
    ffc: bool,
    lp2_d: Option<f64>,
    force_closed: bool,
}

/// Observed maxima over many analyses.
#[derive(Debug, Default, Clone, Copy)]
struct Worst {
    sweeps: usize,
    /// Largest pivots / (rows + variables) of any LP solved.
    pivot_ratio: f64,
    pivots: usize,
}

fn check_lp(r: &grasp_kernel::simplex::SimplexResult, lines: usize, worst: &mut Worst) {
    assert_ne!(r.status, Status::IterationLimit, "pivot limit reached");
    let limit = LP.pivot_limit_factor * lines;
    assert!(r.pivots < limit);
    worst.pivots = worst.pivots.max(r.pivots);
    worst.pivot_ratio = worst.pivot_ratio.max(r.pivots as f64 / lines as f64);
}

/// max |A x| / (1 + max|A| |x|_1) over the rows: a scale-free residual.
fn rel_residual<const N: usize>(a: &Mat<N>, x: &[f64], rhs: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..a.rows() {
        let row = a.row(i);
        let s: f64 = row.iter().zip(x).map(|(p, q)| p * q).sum();
        let scale: f64 = row.iter().zip(x).map(|(p, q)| (p * q).abs()).sum();
        let b = rhs.get(i).copied().unwrap_or(0.0);
        worst = worst.max((s - b).abs() / (1.0 + scale + b.abs()));
    }
    worst
}

/// The full analysis of one system with every consistency check of the
/// issue: finite answers, rank + nullity = columns, closed implies d* > 0,
/// lambda inside the cones, and the relations between LP1, LP2, LP3 and the
/// subspaces that hold in exact arithmetic.
fn full_analysis(sys: &Sys, cone: &ConeSettings, rng: &mut Rng, worst: &mut Worst) -> Verdict {
    let (n_nu, l, n_q, n_c) = (sys.n_nu(), sys.l(), sys.n_q(), sys.n_c());
    let mut sws = Box::new(CapsWorkspace::new());
    let sub = subspace::analyze(sys, &S, &mut sws).unwrap();
    assert!(sub.converged, "SVD sweep limit reached");
    worst.sweeps = worst.sweeps.max(sub.sweeps);
    // rank + nullity = columns, for every matrix.
    assert_eq!(sub.rank.g + sub.nullity.g, l);
    assert_eq!(sub.rank.g + sub.nullity.gt, n_nu);
    assert_eq!(sub.rank.j + sub.nullity.j, n_q);
    assert_eq!(sub.rank.j + sub.nullity.jt, l);
    assert!(sub.rank.gj <= sub.rank.g.min(sub.rank.j));
    assert!(sub.nullity.g_jt <= sub.nullity.g.min(sub.nullity.jt));
    // The bases are what they claim: orthonormal columns that G / J^T annihilate.
    let gscale = sys.g.max_abs().max(1.0);
    let jscale = sys.j.max_abs().max(1.0);
    for (basis, dim) in [
        (sws.null_g(), sub.nullity.g),
        (sws.null_g_jt(), sub.nullity.g_jt),
    ] {
        assert_eq!(basis.cols(), dim);
        for k in 0..dim {
            let v: Vec<f64> = (0..l).map(|i| basis.get(i, k)).collect();
            assert!((norm(&v) - 1.0).abs() < 1e-9);
            for a in 0..n_nu {
                let r: f64 = (0..l).map(|i| sys.g.get(a, i) * v[i]).sum();
                assert!(r.abs() < 1e-8 * gscale, "G N(G) = {r}");
            }
        }
    }
    for k in 0..sub.nullity.g_jt {
        for q in 0..n_q {
            let r: f64 = (0..l)
                .map(|i| sys.j.get(i, q) * sws.null_g_jt().get(i, k))
                .sum();
            assert!(r.abs() < 1e-8 * jscale, "J^T N(G, J^T) = {r}");
        }
    }

    // Least-norm solves: finite, and exact when the right-hand side is in the range.
    let mut q_dot = vec![0.0; n_q];
    let x: Vec<f64> = (0..n_q).map(|_| rng.range(-1.0, 1.0)).collect();
    let nu_cc: Vec<f64> = (0..l)
        .map(|i| (0..n_q).map(|q| sys.j.get(i, q) * x[q]).sum())
        .collect();
    let r = subspace::joint_velocity(sys, &S, &nu_cc, &mut q_dot, &mut sws).unwrap();
    assert!(q_dot.iter().all(|v| v.is_finite()));
    assert!(r.residual <= 1e-8 * (1.0 + norm(&nu_cc)), "{r:?}");
    let wrench: Vec<f64> = (0..n_nu).map(|_| rng.range(-1.0, 1.0)).collect();
    let mut lam = vec![0.0; l];
    let r = subspace::contact_force_for_wrench(sys, &S, &wrench, &mut lam, &mut sws).unwrap();
    assert!(lam.iter().all(|v| v.is_finite()) && r.residual.is_finite());
    if sub.rank.g == n_nu {
        assert!(r.residual <= 1e-8 * (1.0 + norm(&wrench) * gscale), "{r:?}");
    }

    // Form closure, three variants.
    let mut cws = Box::new(Lp1Workspace::new());
    let fc = closure::form_closure(sys, None, Lp1Variant::Standard, &S, &LP, &mut cws).unwrap();
    assert!(fc.rank_gn <= sub.rank.g);
    if let Some(lp) = fc.lp {
        check_lp(&lp, (n_c + 1) + (n_nu + 1), worst);
    }
    if fc.rank_gn == n_nu {
        let d = fc.d.expect("LP1 is feasible and bounded");
        assert!(
            d.is_finite() && (-1e-9..=1.0 + 1e-9).contains(&d),
            "d = {d}"
        );
        assert_eq!(fc.closed, d > S.closed_tol);
        // Re-verify LP1's lambda: G_n lambda = 0, lambda >= d, 1^T lambda <= n_c.
        let mut lambda = vec![0.0; n_c];
        closure::lp1_lambda(&cws.lp, Lp1Variant::Standard, &mut lambda).unwrap();
        let mut gn = Box::new(Mat::<96>::new());
        sys.normal_grasp_matrix(&mut gn).unwrap();
        assert!(rel_residual(&gn, &lambda, &[]) < 1e-9);
        assert!(lambda.iter().all(|&x| x >= d - 1e-7));
        assert!(lambda.iter().sum::<f64>() <= n_c as f64 + 1e-7);
    } else {
        assert!(!fc.closed && fc.d.is_none());
        assert!(matches!(fc.reason, Some(NotComputed::RankDeficient { .. })));
    }
    if fc.closed {
        assert!(fc.d.unwrap() > 0.0);
        assert_eq!(sub.rank.g, n_nu, "form closed implies rank(G) = n_nu");
    }
    let bin = closure::form_closure(sys, None, Lp1Variant::Binary, &S, &LP, &mut cws).unwrap();
    if let Some(lp) = bin.lp {
        check_lp(&lp, n_c + n_nu, worst);
    }
    // Binary and Standard agree away from the threshold.
    if fc.d.is_none_or(|d| !(1e-12..1e-6).contains(&d)) {
        assert_eq!(bin.closed, fc.closed, "binary {bin:?} vs standard {fc:?}");
    }
    let signed = Lp1Variant::Signed { big: 1e3 };
    let sg = closure::form_closure(sys, None, signed, &S, &LP, &mut cws).unwrap();
    if let Some(lp) = sg.lp {
        check_lp(&lp, (n_c + 1) + (n_nu + 1), worst);
    }
    if fc.closed {
        let (a, b) = (fc.d.unwrap(), sg.d.unwrap());
        assert!((a - b).abs() < 1e-7, "signed {b} vs standard {a}");
    } else if let Some(b) = sg.d {
        assert!(b <= 1e-6, "signed d* = {b} for a grasp LP1 calls open");
    }

    // Force closure: LP2, LP3, and LP2's lambda re-verified.
    let mut fws = Box::new(CapsForceWorkspace::new());
    let faces = cone::friction_rows(sys, cone);
    let lp2_lines = (l + 1) + (n_nu + faces + 1);
    let f2 = force::lp2(sys, cone, &LP, &mut fws).unwrap();
    check_lp(&f2.result, lp2_lines, worst);
    let d2 = f2.d.unwrap_or_else(|| {
        panic!(
            "LP2 not optimal: {:?} (n_c {n_c}, l {l}, |G| {})",
            f2.result,
            sys.g.max_abs()
        )
    });
    assert!(d2.is_finite() && d2 >= -1e-9, "LP2 d* = {d2}");
    let sol = fws.lp.solution().to_vec();
    let (lambda, d_sol) = (&sol[..l], sol[l]);
    assert!((d_sol - d2).abs() <= 1e-12 * (1.0 + d2.abs()));
    let res = rel_residual(&sys.g, lambda, &[]);
    assert!(res < 1e-9, "LP2's lambda: |G lambda| = {res:e} (relative)");
    let mut f = Box::new(Mat::<{ 64 * 256 }>::new());
    cone::friction_constraints(sys, cone, &mut f).unwrap();
    for r in 0..f.rows() {
        let s: f64 = f.row(r).iter().zip(lambda).map(|(a, b)| a * b).sum();
        assert!(s - d2 >= -1e-7, "lambda leaves cone face {r}: {s} < {d2}");
    }
    let e_sum: f64 = sys.blocks().iter().map(|b| lambda[b.offset]).sum();
    assert!(e_sum <= n_c as f64 + 1e-7);

    let fcl = force::force_closure(sys, &sub, &S, cone, &LP, &mut fws).unwrap();
    assert_eq!(fcl.rank_g, sub.rank.g);
    if fcl.frictional_form_closure {
        assert!(fcl.lp2.unwrap().d.unwrap() > S.closed_tol);
        assert_eq!(sub.rank.g, n_nu);
        // LP3's lambda lies in N(G) ∩ N(J^T): with that space {0}, d* = 0
        // and LP3 is skipped; otherwise it is solved.
        assert_eq!(fcl.lp3_skipped, sub.nullity.g_jt == 0);
        if fcl.lp3_skipped {
            assert!(fcl.lp3.is_none());
            assert_eq!(fcl.d_lp3, Some(0.0));
            // The skip prints what the LP gives: solved anyway, d* = 0.
            let l3 = force::lp3(sys, &LP, &mut fws).unwrap();
            check_lp(&l3.result, (l + 1) + (n_nu + n_q + n_c + 1), worst);
            let d3 = l3.d.unwrap();
            assert!(d3.abs() < 1e-6, "LP3 d* = {d3} with N(G) ∩ N(J^T) = 0");
        } else {
            let l3 = fcl.lp3.unwrap();
            check_lp(&l3.result, (l + 1) + (n_nu + n_q + n_c + 1), worst);
            let d3 = l3.d.unwrap();
            assert!(d3.is_finite() && d3 >= -1e-9);
            assert_eq!(fcl.d_lp3, Some(d3));
        }
    }
    if fcl.closed {
        assert!(fcl.frictional_form_closure && fcl.internal_forces_controllable);
        assert_eq!(sub.nullity.g_jt, 0);
    }

    // Contact forces for a random wrench: when resisted, G lambda = -g and
    // lambda inside every cone; tau = J^T lambda.
    let budget = n_c as f64 * norm(&wrench).max(1.0);
    let cf = common::resist(sys, &wrench, budget, &common::config(&S, cone, &LP)).unwrap();
    check_lp(&cf.lp.result, lp2_lines, worst);
    let (lam, tau) = (&cf.lambda, &cf.tau);
    assert!(lam.iter().chain(tau).all(|v| v.is_finite()));
    if cf.status == Resist::Resisted {
        let m = cf.margin.unwrap();
        let minus: Vec<f64> = wrench.iter().map(|x| -x).collect();
        assert!(rel_residual(&sys.g, lam, &minus) < 1e-9);
        for r in 0..f.rows() {
            let s: f64 = f.row(r).iter().zip(lam).map(|(a, b)| a * b).sum();
            assert!(s >= m - 1e-7 && s >= -1e-7, "face {r}: {s}");
        }
        for q in 0..n_q {
            let t: f64 = (0..l).map(|i| sys.j.get(i, q) * lam[i]).sum();
            assert!((t - tau[q]).abs() <= 1e-9 * (1.0 + t.abs()));
        }
    }
    Verdict {
        rank_g: sub.rank.g,
        rank_j: sub.rank.j,
        g_jt: sub.nullity.g_jt,
        form_closed: fc.closed,
        lp1_d: fc.d,
        ffc: fcl.frictional_form_closure,
        lp2_d: f2.d,
        force_closed: fcl.closed,
    }
}

/// A random valid grasp at the shipped capacity: 16 contacts near a sphere
/// of radius `scale`, normals roughly inward, random models, mu in
/// [0.1, 1.5], torsion in [0.01, 0.5] (times `scale`), 32 joints.
fn random_grasp(rng: &mut Rng, space: Space, scale: f64) -> G16 {
    let mut g = G16::new(space);
    let planar = space == Space::Planar;
    for _ in 0..caps::CONTACTS {
        let mut d = rng.dir();
        if planar {
            d[2] = 0.0;
            d = unit(d);
        }
        let r = scale * rng.range(0.5, 1.5);
        let point = d.map(|x| x * r);
        let mut n = rng.dir().map(|x| x * 0.6);
        n = [
            n[0] - d[0],
            n[1] - d[1],
            if planar { 0.0 } else { n[2] - d[2] },
        ];
        let n = unit(n);
        let model = match (rng.below(3), planar) {
            (0, _) => ContactModel::PwoF,
            (1, _) | (2, true) => ContactModel::HF,
            _ => ContactModel::SF,
        };
        let mut c = Contact::new(point, n, model);
        c.mu = rng.range(0.1, 1.5);
        c.torsion = scale * rng.range(0.01, 0.5);
        if !planar && rng.below(2) == 0 {
            c.tangent = Some(unit(cross(n, rng.dir())));
        }
        g.push_contact(c).unwrap();
    }
    for _ in 0..caps::JOINTS {
        let mask = rng.next() & 0xFFFF;
        let origin = rng.dir().map(|x| x * 2.0 * scale);
        let mut j = if rng.below(4) == 0 {
            let mut a = rng.dir();
            if planar {
                a[2] = 0.0;
                a = unit(a);
            }
            Joint::prismatic(a, mask)
        } else if planar {
            Joint::revolute([origin[0], origin[1], 0.0], [0.0, 0.0, 1.0], mask)
        } else {
            Joint::revolute(origin, rng.dir(), mask)
        };
        j.locked = rng.below(8) == 0;
        g.push_joint(j).unwrap();
    }
    g
}

// ------------------------------------------------- random full-capacity runs

/// The full analysis on 2000 random valid grasps at full capacity (16
/// contacts, 32 joints; spatial and planar, contacts' models mixed), every
/// answer finite and consistent, and no SVD or simplex ever at its limit.
/// Also: form closure with all mu > 0 (and SF torsion > 0) implies
/// frictional form closure with LP2's d* >= c d*_LP1, c = min_i mu_i
/// cos(pi / n_g) / sqrt(1 + (mu_i cos(pi / n_g))^2) (LP1's lambda, with zero
/// tangential components, is feasible for LP2 at that margin).
#[test]
fn random_full_capacity_grasps_are_finite_consistent_and_within_limits() {
    random_grasps(200);
}

/// The "few thousand": 3000 grasps. (Some once failed the
/// independent re-check of LP2's lambda, |G lambda| above 1e-9 relative, and
/// grasp 322 reached the pivot limit; the simplex now re-solves its point
/// from the original rows and perturbs degenerate vertices.)
#[test]
fn random_3000_full_capacity_grasps() {
    random_grasps(3000);
}

fn random_grasps(default: usize) {
    let n: usize = std::env::var("GRASP_RANDOM_GRASPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    let threads = std::thread::available_parallelism().map_or(2, |p| p.get().min(4));
    let worst = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                scope.spawn(move || {
                    let mut worst = Worst::default();
                    let mut stats = [0usize; 3];
                    for k in (t..n).step_by(threads) {
                        let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ (k as u64 + 1));
                        let space = if k % 4 == 3 {
                            Space::Planar
                        } else {
                            Space::Spatial
                        };
                        let g = random_grasp(&mut rng, space, 1.0);
                        let sys = sys_of(&g);
                        assert_eq!(sys.n_c(), caps::CONTACTS);
                        let v = full_analysis(&sys, &CONE, &mut rng, &mut worst);
                        if v.form_closed {
                            let c = sys
                                .blocks()
                                .iter()
                                .filter(|b| b.model != ContactModel::PwoF)
                                .map(|b| {
                                    let m = b.mu * (core::f64::consts::PI / 8.0).cos();
                                    m / (1.0 + m * m).sqrt()
                                })
                                .fold(1.0f64, f64::min);
                            let (d1, d2) = (v.lp1_d.unwrap(), v.lp2_d.unwrap());
                            assert!(v.ffc, "grasp {k}: form closed but not FFC");
                            assert!(d2 >= 0.999 * c * d1 - 1e-9, "grasp {k}: {d2} < {c} * {d1}");
                        }
                        stats[0] += usize::from(v.form_closed);
                        stats[1] += usize::from(v.ffc);
                        stats[2] += usize::from(v.force_closed);
                    }
                    (worst, stats)
                })
            })
            .collect();
        let mut all = Worst::default();
        let mut stats = [0usize; 3];
        for h in handles {
            let (w, s) = h.join().unwrap();
            all.sweeps = all.sweeps.max(w.sweeps);
            all.pivots = all.pivots.max(w.pivots);
            all.pivot_ratio = all.pivot_ratio.max(w.pivot_ratio);
            for (a, b) in stats.iter_mut().zip(s) {
                *a += b;
            }
        }
        println!(
            "{n} grasps: form closed {}, frictional form closed {}, force closed {}",
            stats[0], stats[1], stats[2]
        );
        all
    });
    println!(
        "worst: {} SVD sweeps (limit {MAX_SWEEPS}), {} pivots, {:.2} pivots per line \
         (limit {} per line)",
        worst.sweeps, worst.pivots, worst.pivot_ratio, LP.pivot_limit_factor
    );
    assert!(worst.sweeps <= MAX_SWEEPS / 3, "{worst:?}");
    assert!(
        worst.pivot_ratio < LP.pivot_limit_factor as f64 / 4.0,
        "{worst:?}"
    );
}

// ------------------------------------------------------- the bad-input table

/// Replaces one value of the base grasp and expects `want` from system_into.
fn rejects(mut edit: impl FnMut(&mut G16), want: Error, msg: &str) {
    let mut g = base();
    edit(&mut g);
    let e = build_err(&g);
    assert_eq!(e, want);
    assert_eq!(e.to_string(), msg);
}

#[test]
fn row_01_nan_and_infinity_anywhere() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let nf = |place, field| Error::NonFinite { place, field };
        let c = |i| Place::Contact(i);
        rejects(
            |g| g.contacts_mut()[0].point[1] = bad,
            nf(c(0), Field::Point),
            "contact 1: point is not finite",
        );
        rejects(
            |g| g.contacts_mut()[1].normal[0] = bad,
            nf(c(1), Field::Normal),
            "contact 2: normal is not finite",
        );
        rejects(
            |g| g.contacts_mut()[0].tangent = Some([0.0, bad, 0.0]),
            nf(c(0), Field::Tangent),
            "contact 1: tangent is not finite",
        );
        rejects(
            |g| g.contacts_mut()[0].mu = bad,
            nf(c(0), Field::Mu),
            "contact 1: mu is not finite",
        );
        rejects(
            |g| g.contacts_mut()[1].torsion = bad,
            nf(c(1), Field::Torsion),
            "contact 2: torsion is not finite",
        );
        rejects(
            |g| g.joints_mut()[0].origin[2] = bad,
            nf(Place::Joint(0), Field::Origin),
            "joint 1: origin is not finite",
        );
        rejects(
            |g| g.joints_mut()[1].axis[0] = bad,
            nf(Place::Joint(1), Field::Axis),
            "joint 2: axis is not finite",
        );
        rejects(
            |g| g.object_origin[0] = bad,
            nf(Place::Object, Field::ObjectOrigin),
            "object: object origin is not finite",
        );
        // Explicit matrices.
        let mut sys = Box::new(Sys::new());
        let hf = (ContactModel::HF, 0.5, 0.0);
        let e = sys
            .from_matrices(
                &grasp_kernel::Matrices {
                    space: Space::Planar,
                    g: &[&[1.0, 0.0], &[0.0, bad], &[0.0, 0.0]],
                    j: &[],
                    contacts: &[hf],
                },
                &grasp_kernel::Settings::DEFAULT,
            )
            .unwrap_err();
        assert_eq!(
            e,
            nf(
                Place::Matrix {
                    name: 'G',
                    row: 1,
                    col: 1
                },
                Field::Entry
            )
        );
        assert_eq!(e.to_string(), "G[2, 2]: matrix entry is not finite");
        let e = sys
            .from_matrices(
                &grasp_kernel::Matrices {
                    space: Space::Planar,
                    g: &[&[1.0, 0.0], &[0.0, 1.0], &[0.0, 0.0]],
                    j: &[&[bad], &[0.0]],
                    contacts: &[hf],
                },
                &grasp_kernel::Settings::DEFAULT,
            )
            .unwrap_err();
        assert_eq!(
            e,
            nf(
                Place::Matrix {
                    name: 'J',
                    row: 0,
                    col: 0
                },
                Field::Entry
            )
        );
        // Right-hand sides, wrenches, settings.
        let sys = sys_of(&base());
        let mut ws = Box::new(CapsWorkspace::new());
        let mut x = vec![0.0; sys.n_q()];
        let mut b = vec![0.0; sys.l()];
        b[2] = bad;
        let e = subspace::joint_velocity(&*sys, &S, &b, &mut x, &mut ws).unwrap_err();
        assert_eq!(
            e,
            nf(
                Place::Matrix {
                    name: 'b',
                    row: 2,
                    col: 0
                },
                Field::Entry
            )
        );
        let mut fws = Box::new(CapsForceWorkspace::new());
        let w = [0.0, 0.0, bad, 0.0, 0.0, 0.0];
        let e = common::resist(&*sys, &w, 2.0, &common::config(&S, &CONE, &LP)).unwrap_err();
        assert_eq!(
            e,
            nf(
                Place::Matrix {
                    name: 'g',
                    row: 2,
                    col: 0
                },
                Field::Entry
            )
        );
        let e = common::resist(&*sys, &[0.0; 6], bad, &common::config(&S, &CONE, &LP)).unwrap_err();
        assert_eq!(e, Error::BadArgument { name: "budget" });
        let bad_s = Settings { rank_tol: bad, ..S };
        assert_eq!(
            subspace::analyze(&*sys, &bad_s, &mut ws).unwrap_err(),
            Error::BadSetting { name: "rank_tol" }
        );
        let bad_c = ConeSettings {
            characteristic_length: bad,
            ..CONE
        };
        assert!(matches!(
            force::lp2(&*sys, &bad_c, &LP, &mut fws),
            Err(Error::BadSetting { .. })
        ));
        let mut cws = Box::new(Lp1Workspace::new());
        let v = Lp1Variant::Signed { big: bad };
        assert_eq!(
            closure::form_closure(&*sys, None, v, &S, &LP, &mut cws).unwrap_err(),
            Error::BadSetting { name: "big" }
        );
        let mut lp = Box::new(SimplexWorkspace::<64, 16>::new());
        lp.begin(2).unwrap();
        assert!(matches!(
            lp.add_row(&[1.0, bad], Relation::Le, 1.0),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            lp.add_row(&[1.0, 1.0], Relation::Le, bad),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            lp.set_objective(&[bad, 1.0]),
            Err(Error::NonFinite { .. })
        ));
        let pts = [[0.0, 0.0], [1.0, bad], [0.0, 1.0], [1.0, 1.0]];
        let nrm = [[1.0, 0.0]; 4];
        assert!(matches!(
            nguyen::nguyen_four(&pts, &nrm, &S, &NguyenSettings::DEFAULT),
            Err(Error::NonFinite {
                place: Place::Contact(1),
                field: Field::Point
            })
        ));
        let mut svd = Box::new(SvdWorkspace::<16>::new());
        let m = Mat::<16>::from_rows(&[&[1.0, bad], &[0.0, 1.0]]).unwrap();
        assert!(matches!(
            svd.compute(&m, &S),
            Err(Error::NonFinite {
                place: Place::Matrix { row: 0, col: 1, .. },
                ..
            })
        ));
    }
}

#[test]
fn row_02_zero_and_non_unit_normals() {
    let c0 = Place::Contact(0);
    rejects(
        |g| g.contacts_mut()[0].normal = [0.0; 3],
        Error::ZeroVector {
            place: c0,
            field: Field::Normal,
        },
        "contact 1: normal has zero length",
    );
    rejects(
        |g| g.contacts_mut()[0].normal = [1.1, 0.0, 0.0],
        Error::NotUnit {
            place: c0,
            field: Field::Normal,
            norm: 1.1,
        },
        "contact 1: normal is not unit (length 1.10000e0)",
    );
    let mut g = base();
    g.contacts_mut()[1].normal = [-(1.0 - 2e-6), 0.0, 0.0];
    assert!(matches!(
        build_err(&g),
        Error::NotUnit {
            place: Place::Contact(1),
            ..
        }
    ));
    // Within the tolerance: accepted as given (never normalised).
    g.contacts_mut()[1].normal = [-(1.0 + 5e-7), 0.0, 0.0];
    let sys = sys_of(&g);
    assert_eq!(sys.g.get(0, 3), -(1.0 + 5e-7));
    // 1e-300-scaled normals are zero-length to no one: their norm is 1e-300.
    let mut g = base();
    g.contacts_mut()[0].normal = [1e-300, 0.0, 0.0];
    assert!(matches!(
        build_err(&g),
        Error::NotUnit { .. } | Error::ZeroVector { .. }
    ));
    // Planar normals out of the plane: refused when pushed, naming the contact.
    let mut p = Grasp::<4, 4>::new(Space::Planar);
    assert_eq!(
        p.push_contact(Contact::new([0.0; 3], [0.0, 0.6, 0.8], ContactModel::HF)),
        Err(Error::NotInPlane {
            place: c0,
            field: Field::Normal
        })
    );
    assert!(p.contacts().is_empty(), "a refused contact is not added");
}

#[test]
fn row_03_tangents_not_orthogonal() {
    let mut g = base();
    g.contacts_mut()[0].tangent = Some([0.6, 0.8, 0.0]);
    let e = build_err(&g);
    assert!(matches!(e, Error::NotOrthogonal { contact: 0, dot } if (dot - 0.6).abs() < 1e-15));
    assert_eq!(
        e.to_string(),
        "contact 1: tangent is not orthogonal to the normal (|n.t| = 6.00000e-1)"
    );
    // Just inside / outside the 1e-6 orthogonality tolerance.
    let a: f64 = 5e-7;
    g.contacts_mut()[0].tangent = Some([a.sin(), a.cos(), 0.0]);
    sys_of(&g);
    let a: f64 = 2e-6;
    g.contacts_mut()[0].tangent = Some([a.sin(), a.cos(), 0.0]);
    assert!(matches!(
        build_err(&g),
        Error::NotOrthogonal { contact: 0, .. }
    ));
    g.contacts_mut()[0].tangent = Some([0.0; 3]);
    assert_eq!(
        build_err(&g),
        Error::ZeroVector {
            place: Place::Contact(0),
            field: Field::Tangent
        }
    );
}

#[test]
fn row_04_negative_or_nan_friction() {
    let c = |i| Place::Contact(i);
    rejects(
        |g| g.contacts_mut()[0].mu = -0.1,
        Error::Negative {
            place: c(0),
            field: Field::Mu,
        },
        "contact 1: mu is negative",
    );
    rejects(
        |g| g.contacts_mut()[1].torsion = -1e-300,
        Error::Negative {
            place: c(1),
            field: Field::Torsion,
        },
        "contact 2: torsion is negative",
    );
    rejects(
        |g| g.contacts_mut()[1].mu = f64::NAN,
        Error::NonFinite {
            place: c(1),
            field: Field::Mu,
        },
        "contact 2: mu is not finite",
    );
    // -0.0 is zero, not negative.
    let mut g = base();
    g.contacts_mut()[0].mu = -0.0;
    sys_of(&g);
    // The same checks on explicit matrices and on the cones.
    let mut sys = Box::new(Sys::new());
    let e = sys
        .from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &[&[1.0, 0.0], &[0.0, 1.0], &[0.0, 0.0]],
                j: &[],
                contacts: &[(ContactModel::HF, -1.0, 0.0)],
            },
            &grasp_kernel::Settings::DEFAULT,
        )
        .unwrap_err();
    assert_eq!(
        e,
        Error::Negative {
            place: c(0),
            field: Field::Mu
        }
    );
    let mut f = Mat::<64>::new();
    let e = cone::faces(
        3,
        ContactModel::SF,
        Space::Spatial,
        0.5,
        f64::NAN,
        &CONE,
        &mut f,
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::NonFinite {
            place: c(3),
            field: Field::Torsion
        }
    );
}

#[test]
fn row_05_joints_naming_missing_contacts() {
    rejects(
        |g| g.joints_mut()[0].contacts = 0b101,
        Error::MissingContact {
            joint: 0,
            contact: 2,
        },
        "joint 1: moves contact 3, which the grasp does not have",
    );
    rejects(
        |g| g.joints_mut()[1].contacts = 1 << 63,
        Error::MissingContact {
            joint: 1,
            contact: 63,
        },
        "joint 2: moves contact 64, which the grasp does not have",
    );
    // A locked joint is checked too: its mask still names contacts.
    rejects(
        |g| {
            g.joints_mut()[0].locked = true;
            g.joints_mut()[0].contacts = 0b100;
        },
        Error::MissingContact {
            joint: 0,
            contact: 2,
        },
        "joint 1: moves contact 3, which the grasp does not have",
    );
}

#[test]
fn row_06_zero_axes() {
    let j = Place::Joint(1);
    rejects(
        |g| g.joints_mut()[1].axis = [0.0; 3],
        Error::ZeroVector {
            place: j,
            field: Field::Axis,
        },
        "joint 2: axis has zero length",
    );
    rejects(
        |g| g.joints_mut()[1].axis = [2.0, 0.0, 0.0],
        Error::NotUnit {
            place: j,
            field: Field::Axis,
            norm: 2.0,
        },
        "joint 2: axis is not unit (length 2.00000e0)",
    );
}

#[test]
fn row_07_capacities_exceeded() {
    let mut g = G16::new(Space::Spatial);
    let c = Contact::new([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], ContactModel::SF);
    for _ in 0..caps::CONTACTS {
        g.push_contact(c).unwrap();
    }
    let e = g.push_contact(c).unwrap_err();
    assert_eq!(
        e,
        Error::Capacity {
            item: Item::Contacts,
            needed: 17,
            capacity: 16
        }
    );
    assert_eq!(e.to_string(), "too many contacts: 17 needed, capacity 16");
    assert_eq!(g.contacts().len(), 16, "nothing truncated or overwritten");
    for _ in 0..caps::JOINTS {
        g.push_joint(Joint::prismatic([1.0, 0.0, 0.0], 1)).unwrap();
    }
    assert_eq!(
        g.push_joint(Joint::prismatic([1.0, 0.0, 0.0], 1))
            .unwrap_err(),
        Error::Capacity {
            item: Item::Joints,
            needed: 33,
            capacity: 32
        }
    );
    // A system or workspace smaller than the grasp.
    let mut small = Box::new(grasp_kernel::System::<16, 100>::new());
    assert!(matches!(
        g.system_into(&S, &mut small),
        Err(Error::Capacity {
            item: Item::MatrixEntries,
            ..
        })
    ));
    let mut few = Box::new(grasp_kernel::System::<2, 4096>::new());
    assert!(matches!(
        g.system_into(&S, &mut few),
        Err(Error::Capacity {
            item: Item::Contacts,
            ..
        })
    ));
    let sys = sys_of(&g);
    let mut ws = Box::new(SubspaceWorkspace::<1000>::new());
    assert!(matches!(
        subspace::analyze(&*sys, &S, &mut ws),
        Err(Error::Capacity { .. })
    ));
    let mut fws = Box::new(force::ForceWorkspace::<1000, 100, 1000>::new());
    assert!(matches!(
        force::lp2(&*sys, &CONE, &LP, &mut fws),
        Err(Error::Capacity { .. })
    ));
    let mut cws = Box::new(closure::ClosureWorkspace::<50, 10, 50>::new());
    assert!(matches!(
        closure::form_closure(&*sys, None, Lp1Variant::Standard, &S, &LP, &mut cws),
        Err(Error::Capacity { .. })
    ));
    // Explicit matrices with too many contacts; cones with too many generators.
    let mut s2 = Box::new(grasp_kernel::System::<1, 64>::new());
    let p = (ContactModel::PwoF, 0.0, 0.0);
    let e = s2
        .from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &[&[1.0, 0.0], &[0.0, 1.0], &[0.0, 0.0]],
                j: &[],
                contacts: &[p, p],
            },
            &grasp_kernel::Settings::DEFAULT,
        )
        .unwrap_err();
    assert_eq!(
        e,
        Error::Capacity {
            item: Item::Contacts,
            needed: 2,
            capacity: 1
        }
    );
    let many = ConeSettings {
        generators: 65,
        ..CONE
    };
    assert_eq!(
        many.validate().unwrap_err(),
        Error::Capacity {
            item: Item::ConeGenerators,
            needed: 65,
            capacity: 64
        }
    );
    // The shipped LP2 workspace is sized for n_g = 8: 16 SF contacts at n_g = 64 do not fit.
    let big = ConeSettings {
        generators: 64,
        ..CONE
    };
    let mut fws = Box::new(CapsForceWorkspace::new());
    assert!(matches!(
        force::lp2(&*sys, &big, &LP, &mut fws),
        Err(Error::Capacity { .. })
    ));
}

#[test]
fn row_08_explicit_matrices_of_inconsistent_sizes() {
    let mut sys = Box::new(Sys::new());
    let hf = (ContactModel::HF, 0.5, 0.0);
    let g3: [&[f64]; 3] = [
        &[1.0, 0.0, 1.0, 0.0],
        &[0.0, 1.0, 0.0, 1.0],
        &[0.0, 0.0, 1.0, -1.0],
    ];
    let dim = |name, expected, found| Error::Dimension {
        name,
        expected,
        found,
    };
    // G must have n_nu rows, each of l = sum l_i entries.
    assert_eq!(
        sys.from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &g3[..2],
                j: &[],
                contacts: &[hf, hf]
            },
            &grasp_kernel::Settings::DEFAULT
        )
        .unwrap_err(),
        dim('G', 3, 2)
    );
    assert_eq!(
        sys.from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Spatial,
                g: &g3,
                j: &[],
                contacts: &[hf, hf]
            },
            &grasp_kernel::Settings::DEFAULT
        )
        .unwrap_err(),
        dim('G', 6, 3)
    );
    let short: [&[f64]; 3] = [
        &[1.0, 0.0, 1.0, 0.0],
        &[0.0, 1.0, 0.0],
        &[0.0, 0.0, 1.0, -1.0],
    ];
    let e = sys
        .from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &short,
                j: &[],
                contacts: &[hf, hf],
            },
            &grasp_kernel::Settings::DEFAULT,
        )
        .unwrap_err();
    assert_eq!(e, dim('G', 4, 3));
    assert_eq!(e.to_string(), "G: size 3, expected 4");
    let pw = (ContactModel::PwoF, 0.0, 0.0);
    assert_eq!(
        sys.from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &g3,
                j: &[],
                contacts: &[hf, pw]
            },
            &grasp_kernel::Settings::DEFAULT
        )
        .unwrap_err(),
        dim('G', 3, 4)
    );
    // J must have l rows, all of one length.
    let j: [&[f64]; 3] = [&[1.0], &[0.0], &[1.0]];
    assert_eq!(
        sys.from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &g3,
                j: &j,
                contacts: &[hf, hf]
            },
            &grasp_kernel::Settings::DEFAULT
        )
        .unwrap_err(),
        dim('J', 4, 3)
    );
    let ragged: [&[f64]; 4] = [&[1.0, 0.0], &[0.0], &[1.0, 1.0], &[0.0, 1.0]];
    assert_eq!(
        sys.from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &g3,
                j: &ragged,
                contacts: &[hf, hf]
            },
            &grasp_kernel::Settings::DEFAULT
        )
        .unwrap_err(),
        dim('J', 2, 1)
    );
    // A system analysed with a stale shape is refused, not misread.
    let mut ws = Box::new(CapsWorkspace::new());
    let empty = Box::new(Sys::new());
    assert_eq!(
        subspace::analyze(&*empty, &S, &mut ws).unwrap_err(),
        dim('G', 6, 0)
    );
    let s1 = sys_of(&base());
    let mut other = sys_of(&base());
    other.g.reshape(6, 3).unwrap();
    let sub = subspace::analyze(&*s1, &S, &mut ws).unwrap();
    let mut fws = Box::new(CapsForceWorkspace::new());
    assert!(matches!(
        force::force_closure(&*other, &sub, &S, &CONE, &LP, &mut fws),
        Err(Error::Dimension { .. })
    ));
}

#[test]
fn row_09_empty_grasps() {
    let g = G16::new(Space::Spatial);
    assert_eq!(build_err(&g), Error::EmptyGrasp);
    assert_eq!(Error::EmptyGrasp.to_string(), "the grasp has no contacts");
    let mut m = Box::new(Mat::<{ caps::MAT }>::new());
    assert_eq!(
        g.complete_grasp_matrix_t(&S, &mut m).unwrap_err(),
        Error::EmptyGrasp
    );
    assert_eq!(
        g.complete_hand_jacobian(&S, &mut m).unwrap_err(),
        Error::EmptyGrasp
    );
    let mut sys = Box::new(Sys::new());
    assert_eq!(
        sys.from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &[&[], &[], &[]],
                j: &[],
                contacts: &[]
            },
            &grasp_kernel::Settings::DEFAULT
        )
        .unwrap_err(),
        Error::EmptyGrasp
    );
    let mut cws = Box::new(Lp1Workspace::new());
    assert_eq!(
        closure::form_closure(&*sys, None, Lp1Variant::Standard, &S, &LP, &mut cws).unwrap_err(),
        Error::EmptyGrasp
    );
    let mut fws = Box::new(CapsForceWorkspace::new());
    assert_eq!(
        force::lp2(&*sys, &CONE, &LP, &mut fws).unwrap_err(),
        Error::EmptyGrasp
    );
    assert_eq!(
        force::lp3(&*sys, &LP, &mut fws).unwrap_err(),
        Error::EmptyGrasp
    );
    // Partial closure on no rows.
    let s1 = sys_of(&base());
    assert!(matches!(
        closure::form_closure(&*s1, Some(&[]), Lp1Variant::Standard, &S, &LP, &mut cws),
        Err(Error::Capacity {
            item: Item::SelectedRows,
            ..
        })
    ));
    assert_eq!(
        closure::form_closure(&*s1, Some(&[0, 0]), Lp1Variant::Standard, &S, &LP, &mut cws)
            .unwrap_err(),
        Error::BadRow { row: 0 }
    );
    assert_eq!(
        closure::form_closure(&*s1, Some(&[6]), Lp1Variant::Standard, &S, &LP, &mut cws)
            .unwrap_err(),
        Error::BadRow { row: 6 }
    );
}

/// Row 10 (TOML syntax errors) is host-only: `host/tests/bad_input.rs`.
/// Row 11: wrong vector lengths at the kernel's slice interfaces.
#[test]
fn row_11_wrong_vector_lengths() {
    let sys = sys_of(&base());
    let (l, n_q) = (sys.l(), sys.n_q());
    let mut ws = Box::new(CapsWorkspace::new());
    let dim = |name, expected, found| Error::Dimension {
        name,
        expected,
        found,
    };
    let mut x = vec![0.0; n_q];
    assert_eq!(
        subspace::joint_velocity(&*sys, &S, &vec![0.0; l + 1], &mut x, &mut ws).unwrap_err(),
        dim('b', l, l + 1)
    );
    assert_eq!(
        subspace::joint_velocity(&*sys, &S, &vec![0.0; l], &mut [0.0; 1], &mut ws).unwrap_err(),
        dim('x', n_q, 1)
    );
    let mut nu = [0.0; 3];
    assert_eq!(
        subspace::object_twist(&*sys, &S, &vec![0.0; l], &mut nu, &mut ws).unwrap_err(),
        dim('x', 6, 3)
    );
    let mut lam = vec![0.0; l];
    assert_eq!(
        subspace::contact_force_for_wrench(&*sys, &S, &[0.0; 3], &mut lam, &mut ws).unwrap_err(),
        dim('g', 6, 3)
    );
    assert_eq!(
        subspace::contact_force_for_torque(&*sys, &S, &[0.0; 5], &mut lam, &mut ws).unwrap_err(),
        dim('b', n_q, 5)
    );
    assert_eq!(
        common::resist(&*sys, &[0.0; 5], 1.0, &common::config(&S, &CONE, &LP)).unwrap_err(),
        dim('g', 6, 5)
    );
    let mut lp = Box::new(SimplexWorkspace::<64, 16>::new());
    lp.begin(2).unwrap();
    assert_eq!(
        lp.add_row(&[1.0], Relation::Le, 1.0).unwrap_err(),
        dim('A', 2, 1)
    );
    assert_eq!(lp.set_objective(&[1.0; 3]).unwrap_err(), dim('c', 2, 3));
    let mut out = [0.0; 1];
    let mut cws = Box::new(Lp1Workspace::new());
    closure::lp1(&*sys, None, Lp1Variant::Standard, &LP, &mut cws.lp).unwrap();
    assert!(matches!(
        closure::lp1_lambda(&cws.lp, Lp1Variant::Standard, &mut out),
        Err(Error::Dimension { .. })
    ));
}

/// Row 12 (unknown model names) is host-only: the kernel's models are an enum.
/// Row 13: huge (1e300) and tiny (1e-300) numbers.
#[test]
fn row_13_huge_and_tiny_numbers() {
    let limit = S.max_magnitude;
    let big = |place, field| Error::TooLarge {
        place,
        field,
        limit,
    };
    rejects(
        |g| g.contacts_mut()[1].point[2] = 1e300,
        big(Place::Contact(1), Field::Point),
        "contact 2: point exceeds the magnitude limit 1.00000e50",
    );
    rejects(
        |g| g.joints_mut()[0].origin[0] = -1e51,
        big(Place::Joint(0), Field::Origin),
        "joint 1: origin exceeds the magnitude limit 1.00000e50",
    );
    rejects(
        |g| g.object_origin[1] = f64::MAX,
        big(Place::Object, Field::ObjectOrigin),
        "object: object origin exceeds the magnitude limit 1.00000e50",
    );
    let mut sys = Box::new(Sys::new());
    let e = sys
        .from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Planar,
                g: &[&[1.0, 0.0], &[0.0, 1e300], &[0.0, 0.0]],
                j: &[],
                contacts: &[(ContactModel::HF, 0.5, 0.0)],
            },
            &grasp_kernel::Settings::DEFAULT,
        )
        .unwrap_err();
    assert_eq!(
        e,
        big(
            Place::Matrix {
                name: 'G',
                row: 1,
                col: 1
            },
            Field::Entry
        )
    );
    let s1 = sys_of(&base());
    let e = common::resist(
        &*s1,
        &[1e300, 0.0, 0.0, 0.0, 0.0, 0.0],
        1.0,
        &common::config(&S, &CONE, &LP),
    )
    .unwrap_err();
    assert_eq!(
        e,
        big(
            Place::Matrix {
                name: 'g',
                row: 0,
                col: 0
            },
            Field::Entry
        )
    );
    assert!(common::resist(&*s1, &[0.0; 6], 1e300, &common::config(&S, &CONE, &LP)).is_err());
    // At the limit: accepted, finite answers.
    let mut g = base();
    g.contacts_mut()[0].point = [-1e50, 0.0, 0.0];
    g.joints_mut()[0].origin = [-1e50, 1e50, 0.0];
    let mut rng = Rng(3);
    let s_lim = sys_of(&g);
    assert!(s_lim.g.is_finite() && s_lim.j.is_finite());
    let sub = subspace::analyze(&*s_lim, &S, &mut Box::new(CapsWorkspace::new())).unwrap();
    assert_eq!(sub.rank.g + sub.nullity.g, s_lim.l());
    // Tiny numbers are numbers: a 1e-300 offset changes nothing visible.
    let mut g = base();
    g.contacts_mut()[0].point[1] = 1e-300;
    g.joints_mut()[0].origin[2] = -1e-300;
    g.object_origin = [1e-300, 0.0, 5e-324];
    let a = full_analysis(&sys_of(&g), &CONE, &mut rng, &mut Worst::default());
    let b = full_analysis(&sys_of(&base()), &CONE, &mut rng, &mut Worst::default());
    assert_eq!(
        (a.rank_g, a.rank_j, a.g_jt, a.ffc),
        (b.rank_g, b.rank_j, b.g_jt, b.ffc)
    );
    // Planar cone at huge mu (28.47): rows -> (1, +-1)/sqrt(2)... scaled: (1, 0) inside.
    let mut f = Mat::<4>::new();
    cone::faces(
        0,
        ContactModel::HF,
        Space::Planar,
        1e300,
        0.0,
        &CONE,
        &mut f,
    )
    .unwrap();
    assert!(f.is_finite() && (f.get(0, 0) - 1.0).abs() < 1e-15, "{f:?}");
    for mu in [1e300, f64::MAX] {
        for a in [
            cone::Approximation::Inscribed,
            cone::Approximation::Circumscribed,
        ] {
            let c = ConeSettings {
                approximation: a,
                ..CONE
            };
            let mut f = Mat::<64>::new();
            cone::faces(0, ContactModel::HF, Space::Spatial, mu, 0.0, &c, &mut f).unwrap();
            assert!(f.is_finite() && (0..8).all(|r| f.get(r, 0) > 0.99), "{f:?}");
        }
    }
    // Denormal torsion: the SF cone is the zero-torsion cone (finite rows),
    // and the counted faces are the written ones.
    for t in [5e-324, 1e-310] {
        let mut f = Mat::<128>::new();
        cone::faces(0, ContactModel::SF, Space::Spatial, 0.5, t, &CONE, &mut f).unwrap();
        assert!(f.is_finite());
        assert_eq!(
            f.rows(),
            cone::face_count(ContactModel::SF, Space::Spatial, 0.5, t, &CONE)
        );
        assert!(
            (0..f.rows()).all(|r| f.row(r).iter().any(|&x| x != 0.0)),
            "no empty face row"
        );
    }
    // b * upsilon underflowing to 0 with both positive: rows counted = rows written.
    let tiny_b = ConeSettings {
        characteristic_length: 1e-200,
        ..CONE
    };
    let mut f = Mat::<128>::new();
    cone::faces(
        0,
        ContactModel::SF,
        Space::Spatial,
        0.5,
        1e-200,
        &tiny_b,
        &mut f,
    )
    .unwrap();
    assert!(
        (0..f.rows()).all(|r| f.row(r).iter().any(|&x| x != 0.0)),
        "no empty face row"
    );
}

// ------------------------------------------------------ degenerate geometry

/// HF contacts with inward normals, mu, no joints.
fn grasp_of(points: &[[f64; 3]], normals: &[[f64; 3]], model: ContactModel, mu: f64) -> G16 {
    let mut g = G16::new(Space::Spatial);
    for (p, n) in points.iter().zip(normals) {
        let mut c = Contact::new(*p, unit(*n), model);
        c.mu = mu;
        c.torsion = 0.1;
        g.push_contact(c).unwrap();
    }
    g
}

/// Six contacts on the faces of a cube, offset so that the moments close:
/// a form-closed frictionless grasp needs 7; with friction 6 suffice.
fn cube(model: ContactModel, mu: f64) -> G16 {
    let pts = [
        [1.0, 0.3, 0.0],
        [-1.0, -0.3, 0.0],
        [0.0, 1.0, 0.3],
        [0.0, -1.0, -0.3],
        [0.3, 0.0, 1.0],
        [-0.3, 0.0, -1.0],
        [1.0, -0.4, 0.5],
    ];
    let nrm = [
        [-1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, -1.0],
        [0.0, 0.0, 1.0],
        [-1.0, 0.0, 0.0],
    ];
    grasp_of(&pts, &nrm, model, mu)
}

fn analyse(g: &G16) -> Verdict {
    full_analysis(&sys_of(g), &CONE, &mut Rng(5), &mut Worst::default())
}

#[test]
fn degenerate_coincident_contacts() {
    let g = cube(ContactModel::HF, 0.5);
    let mut twin = g.clone();
    let c = twin.contacts()[0];
    twin.push_contact(c).unwrap();
    let (a, b) = (analyse(&g), analyse(&twin));
    // The duplicate adds l_i = 3 columns and no rank: N(G) grows by 3.
    assert_eq!(a.rank_g, b.rank_g);
    assert!(a.ffc && b.ffc);
    // Two contacts at one point with opposite normals squeeze nothing away:
    // rank(G_n) = 1, never form closed, every answer finite.
    let one = grasp_of(
        &[[0.0; 3], [0.0; 3]],
        &[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]],
        ContactModel::PwoF,
        0.0,
    );
    let v = analyse(&one);
    assert!(!v.form_closed && v.lp1_d.is_none() && v.rank_g == 1);
}

#[test]
fn degenerate_collinear_contacts() {
    // Four contacts on the x axis: the moment about x is never resisted
    // by normal forces through the axis, rank(G_n) <= 5.
    let pts = [
        [-1.0, 0.0, 0.0],
        [-0.5, 0.0, 0.0],
        [0.5, 0.0, 0.0],
        [1.0, 0.0, 0.0],
    ];
    let nrm = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [-1.0, 0.0, 0.0],
    ];
    let v = analyse(&grasp_of(&pts, &nrm, ContactModel::HF, 0.8));
    assert!(!v.form_closed && v.lp1_d.is_none());
    // HF contacts on a line: no moment about the line (rank(G) = 5), so not force closed.
    assert_eq!(v.rank_g, 5);
    assert!(!v.ffc && !v.force_closed);
}

#[test]
fn degenerate_all_normals_parallel() {
    let pts = [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 1.0],
        [0.0, 1.0, 1.0],
        [1.0, 1.0, 1.0],
        [0.5, 0.5, 1.0],
    ];
    let nrm = [[0.0, 0.0, -1.0]; 5];
    for model in [ContactModel::PwoF, ContactModel::HF, ContactModel::SF] {
        let v = analyse(&grasp_of(&pts, &nrm, model, 0.5));
        // Normal forces all along -z: rank(G_n) = 3 (fz, mx, my), and no
        // lambda in the cones balances with positive normal forces.
        assert!(!v.form_closed && v.lp1_d.is_none(), "{model:?}");
        assert!(!v.ffc && v.lp2_d.unwrap().abs() < 1e-9, "{model:?}: {v:?}");
    }
}

#[test]
fn degenerate_contact_at_the_object_origin() {
    let mut g = cube(ContactModel::HF, 0.5);
    g.contacts_mut()[0].point = [0.0; 3];
    let sys = sys_of(&g);
    // Its moment block is exactly zero; the analysis still runs, consistently.
    for a in 3..6 {
        assert_eq!(sys.g.get(a, 0), 0.0);
    }
    analyse(&g);
    // Every contact at the origin: rank(G) = 3 (forces only), nothing closed.
    let pts = [[0.0; 3]; 4];
    let nrm = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let v = analyse(&grasp_of(&pts, &nrm, ContactModel::HF, 1.0));
    assert_eq!(v.rank_g, 3);
    assert!(!v.form_closed && !v.ffc && !v.force_closed);
}

#[test]
fn degenerate_near_singular_g_contacts_1e_9_apart() {
    // Two PwoF contacts 1e-9 apart with the same normal are, to the rank
    // tolerance (1e-9 relative), one contact: the columns differ by 1e-9 in
    // the moment rows, at the threshold, so rank(G) is that of the
    // coincident pair (1) at 1e-10 and of distinct contacts (2) at 1e-6.
    let rank = |eps: f64| {
        let g = grasp_of(
            &[[1.0, 0.0, 0.0], [1.0, eps, 0.0]],
            &[[-1.0, 0.0, 0.0]; 2],
            ContactModel::PwoF,
            0.0,
        );
        analyse(&g).rank_g
    };
    assert_eq!(rank(0.0), 1);
    assert_eq!(rank(1e-10), 1);
    assert_eq!(rank(1e-6), 2);
    // The columns are (-1, 0, 0, 0, 0, 0) and (-1, 0, 0, 0, 0, eps) (moment
    // p x n = (0, 0, eps)), lengths ~1 so the moment rows are not rescaled:
    // G^T G = [[1, 1], [1, 1 + eps^2]], sigma_max ~ sqrt(2) and sigma_min =
    // eps / (sigma_max) ~ eps / sqrt(2) (sigma_min sigma_max = |det| = eps).
    // The rank rule counts sigma > rank_tol max(1, sigma_max) = 1e-9 sqrt(2):
    // eps = 1e-9 gives sigma_min ~ 7.1e-10 (rank 1), eps = 4e-9 gives ~2.8e-9
    // (rank 2), each a factor 2 from the threshold.
    assert_eq!(rank(1e-9), 1);
    assert_eq!(rank(4e-9), 2);
    // A full grasp with one contact doubled 1e-9 away: same verdicts as doubled exactly.
    let g = cube(ContactModel::HF, 0.5);
    let (mut a, mut b) = (g.clone(), g.clone());
    let mut c = g.contacts()[2];
    a.push_contact(c).unwrap();
    c.point[0] += 1e-9;
    b.push_contact(c).unwrap();
    let (va, vb) = (analyse(&a), analyse(&b));
    assert_eq!(
        (va.rank_g, va.ffc, va.form_closed),
        (vb.rank_g, vb.ffc, vb.form_closed)
    );
    assert!((va.lp2_d.unwrap() - vb.lp2_d.unwrap()).abs() < 1e-6);
}

#[test]
fn degenerate_badly_scaled_units_mm_vs_m() {
    same_verdicts_at_scales(&[1e3, 1e-3]);
}

/// Lengths in um or in units of 1e6 m: same ranks, classes and verdicts.
/// Grasp 8 of this set in units of 1e6 once lost rank(J) (29 -> 28): its
/// revolute columns grow with the unit and its prismatic ones do not, so
/// sigma_min / sigma_max fell from 2e-3 to 7e-15, below the relative rank
/// tolerance. The analysis now measures lengths in units of the grasp's
/// characteristic length (`System::length_factor`); 1e9 and 1e-9 too.
#[test]
fn degenerate_badly_scaled_units_um_and_1e6() {
    same_verdicts_at_scales(&[1e6, 1e-6]);
}

fn same_verdicts_at_scales(scales: &[f64]) {
    // d* of LP1 and LP2 is unit-free (G lambda = 0 is homogeneous; the
    // cones and the budget have no lengths): the same grasp in m, mm, um
    // and km gives the same ranks, classes and verdicts, and d* to 1e-7.
    for k in 0..50 {
        let mut rng = Rng(1000 + k);
        let space = if k % 3 == 0 {
            Space::Planar
        } else {
            Space::Spatial
        };
        let g = random_grasp(&mut rng, space, 1.0);
        let m = analyse(&g);
        for s in scales.iter().copied() {
            let v = analyse(&scaled(&g, s));
            assert_eq!(
                (v.rank_g, v.rank_j, v.g_jt),
                (m.rank_g, m.rank_j, m.g_jt),
                "grasp {k}, scale {s:e}"
            );
            assert_eq!(
                (v.form_closed, v.ffc, v.force_closed),
                (m.form_closed, m.ffc, m.force_closed)
            );
            let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
                (Some(a), Some(b)) => (a - b).abs() < 1e-7,
                (None, None) => true,
                _ => false,
            };
            assert!(
                close(v.lp1_d, m.lp1_d) && close(v.lp2_d, m.lp2_d),
                "grasp {k}, scale {s:e}: {v:?} vs {m:?}"
            );
        }
    }
}

fn scaled(g: &G16, s: f64) -> G16 {
    let mut h = g.clone();
    for c in h.contacts_mut() {
        c.point = c.point.map(|x| x * s);
        c.torsion *= s;
    }
    for j in h.joints_mut() {
        j.origin = j.origin.map(|x| x * s);
    }
    h.object_origin = h.object_origin.map(|x| x * s);
    h
}

#[test]
fn degenerate_mu_zero() {
    // HF with mu = 0 transmits normal forces only, but its friction cone is
    // a ray with no interior: Definition 9 (lambda in int FC) fails, LP2's
    // d* = 0 exactly, not frictional form closed -- while LP1, which takes
    // every contact as PwoF, says form closed. Both by the book.
    let g = cube(ContactModel::HF, 0.0);
    let v = analyse(&g);
    assert!(v.lp1_d.is_some());
    assert!(!v.ffc && v.lp2_d.unwrap().abs() < 1e-12, "{v:?}");
    let pw = analyse(&cube(ContactModel::PwoF, 0.0));
    assert_eq!((pw.form_closed, pw.lp1_d), (v.form_closed, v.lp1_d));
    let mut f = Mat::<64>::new();
    cone::faces(0, ContactModel::HF, Space::Spatial, 0.0, 0.0, &CONE, &mut f).unwrap();
    assert!(f.is_finite() && (0..8).all(|r| f.get(r, 0) == 0.0));
}

#[test]
fn degenerate_very_large_mu() {
    // Two antipodal HF contacts: frictional form closure for any mu > 0
    // about the line (no: the torque about the line needs SF) -- with SF
    // contacts and large mu, LP2's d* tends to 1 (every face's force part
    // tends to (1, 0, 0)), and stays finite up to f64::MAX.
    let pts = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    let nrm = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]];
    let mut last = 0.0;
    for mu in [0.5, 10.0, 1e6, 1e12, 1e100, 1e300, f64::MAX] {
        let v = analyse(&grasp_of(&pts, &nrm, ContactModel::SF, mu));
        let d = v.lp2_d.unwrap();
        assert!(
            v.ffc && d.is_finite() && d >= last - 1e-9 && d <= 1.0 + 1e-9,
            "mu {mu:e}: {d}"
        );
        last = d;
    }
    assert!(last > 0.99);
}

// -------------------------------------------------------- worst-case bounds

/// Klee and Minty's cube (1972): maximise sum 2^(n-j) x_j s.t.
/// 2 sum_{j<i} 2^(i-j) x_j + x_i <= 5^i, x >= 0. Dantzig's rule visits all
/// 2^n vertices. With n = 14 that is 16383 pivots, far over the limit of
/// 20 (m + n) = 560: the solve must stop there and say so. (The workspace
/// holds the 14 x 14 tableau and the stored rows: 196 + 168 entries.)
fn klee_minty(n: usize) -> Box<SimplexWorkspace<512, 32>> {
    let mut ws = Box::new(SimplexWorkspace::<512, 32>::new());
    ws.begin(n).unwrap();
    let c: Vec<f64> = (0..n).map(|j| 2f64.powi((n - 1 - j) as i32)).collect();
    ws.set_objective(&c).unwrap();
    for i in 0..n {
        let mut row = vec![0.0; n];
        for j in 0..i {
            row[j] = 2f64.powi((i - j + 1) as i32);
        }
        row[i] = 1.0;
        ws.add_row(&row, Relation::Le, 5f64.powi(i as i32 + 1))
            .unwrap();
    }
    ws
}

#[test]
fn adversarial_lp_reports_the_pivot_limit_instead_of_hanging() {
    let n = 14;
    let t = std::time::Instant::now();
    let mut ws = klee_minty(n);
    let r = ws.solve(&LP).unwrap();
    let limit = LP.pivot_limit_factor * 2 * n;
    assert!(r.pivots <= limit, "{r:?}");
    if r.status == Status::Optimal {
        // Harris / bound handling may shortcut the cube; then the answer must be right.
        assert!(
            (r.objective - 5f64.powi(n as i32)).abs() < 1e-6 * 5f64.powi(n as i32),
            "{r:?}"
        );
    }
    // With the limit at one pivot per line the cube cannot be finished.
    let tight = SimplexSettings {
        pivot_limit_factor: 1,
        bland_after: usize::MAX,
        ..LP
    };
    let mut ws = klee_minty(n);
    let r = ws.solve(&tight).unwrap();
    println!(
        "Klee-Minty n = {n}: default {:?}; limit 1 per line: {r:?}",
        ws.result()
    );
    assert_eq!(r.status, Status::IterationLimit, "{r:?}");
    assert_eq!(r.pivots, 2 * n);
    assert!(r.objective.is_finite());
    // The same outcome through the closure API: an LP1 stopped at its limit
    // is reported as the solver's status, with no verdict.
    let g = cube(ContactModel::PwoF, 0.0);
    let sys = sys_of(&g);
    let mut cws = Box::new(Lp1Workspace::new());
    let one = SimplexSettings {
        pivot_limit_factor: 1,
        ..LP
    };
    let f = closure::form_closure(&*sys, None, Lp1Variant::Standard, &S, &one, &mut cws).unwrap();
    if f.lp.is_some_and(|l| l.status == Status::IterationLimit) {
        assert!(!f.closed && f.d.is_none());
        assert_eq!(f.reason, Some(NotComputed::Solver(Status::IterationLimit)));
    }
    let mut fws = Box::new(CapsForceWorkspace::new());
    let sub = subspace::analyze(&*sys, &S, &mut Box::new(CapsWorkspace::new())).unwrap();
    let fc = force::force_closure(
        &*sys,
        &sub,
        &S,
        &CONE,
        &SimplexSettings {
            pivot_limit_factor: 1,
            ..LP
        },
        &mut fws,
    )
    .unwrap();
    if fc
        .lp2
        .is_some_and(|l| l.result.status == Status::IterationLimit)
    {
        assert!(!fc.closed && fc.reason == Some(NotForceClosed::Solver(Status::IterationLimit)));
    }
    assert!(t.elapsed().as_secs() < 5);
}

#[test]
fn svd_sweep_limit_is_reported_not_looped_on() {
    // A full-capacity G^T-like matrix with the sweep limit lowered to 1:
    // the decomposition stops, says `converged == false`, and the subspace
    // analysis passes that on.
    let g = random_grasp(&mut Rng(99), Space::Spatial, 1.0);
    let sys = sys_of(&g);
    let mut svd = Box::new(SvdWorkspace::<{ subspace::CAPS_ENTRIES }>::new());
    svd.set_max_sweeps(1);
    let r = svd.compute(&sys.j, &S).unwrap();
    assert!(!r.converged && r.sweeps == 1);
    assert!(svd.sigma().iter().all(|s| s.is_finite()));
    svd.set_max_sweeps(MAX_SWEEPS);
    let r = svd.compute(&sys.j, &S).unwrap();
    assert!(r.converged && r.sweeps < MAX_SWEEPS / 3, "{r:?}");
}

/// Regression for a simplex finding (issue 6): on a random full-capacity
/// grasp with every mu huge (the cones themselves are finite and right, see
/// row 13), the simplex reported LP2 Unbounded (it is bounded).
#[test]
fn huge_mu_lp2_is_finite_and_monotone() {
    let mut rng = Rng(3);
    // Huge and tiny friction: finite, monotone, and at the limits right.
    let mut last = -1.0;
    for mu in [0.0, 1e-300, 1e-9, 0.5, 1e9, 1e150, 1e300, f64::MAX] {
        let mut g = random_grasp(&mut Rng(11), Space::Spatial, 1.0);
        for c in g.contacts_mut() {
            c.mu = mu;
            c.torsion = 0.1;
        }
        let v = full_analysis(&sys_of(&g), &CONE, &mut rng, &mut Worst::default());
        let d = v.lp2_d.unwrap();
        assert!(
            d.is_finite() && d >= last - 1e-9,
            "mu = {mu:e}: LP2 d* = {d} after {last}"
        );
        last = d;
    }
}

/// Regression for the fuzzer's first find (`fuzz/regressions/analysis`): a
/// least-norm solve with a right-hand side of 1e300 returned residual = inf
/// (the squares in `subspace::residual` overflowed). Row 13 for the least-norm solves: a right-hand side beyond
/// `max_magnitude` is `TooLarge`; at the limit (1e50 per entry) the residual
/// and the solution stay finite (the residual is computed scaled).
#[test]
fn least_norm_residual_is_finite_for_huge_rhs() {
    let sys = sys_of(&base());
    let mut ws = Box::new(CapsWorkspace::new());
    let mut q_dot = vec![0.0; sys.n_q()];
    let nu_cc = vec![1e300; sys.l()];
    assert!(matches!(
        subspace::joint_velocity(&*sys, &S, &nu_cc, &mut q_dot, &mut ws),
        Err(grasp_kernel::Error::TooLarge { .. })
    ));
    let nu_cc = vec![S.max_magnitude; sys.l()];
    let r = subspace::joint_velocity(&*sys, &S, &nu_cc, &mut q_dot, &mut ws).unwrap();
    assert!(
        r.residual.is_finite() && q_dot.iter().all(|x| x.is_finite()),
        "{r:?}"
    );
}

/// The five bases after the units equilibration (lengths far from 1, so it
/// is active) are orthonormal and annihilated by their matrix: |a_r . v| <=
/// 1e-9 |a_r| for every row a_r and unit basis vector v (a basis left in the
/// equilibrated coordinates fails this by orders of magnitude: its torsion
/// and prismatic components are off by the factor 2^20).
#[test]
fn bases_in_any_units_are_orthonormal_null_spaces() {
    fn check<const B: usize>(
        name: &str,
        basis: &Mat<B>,
        dim: usize,
        rows: usize,
        a: impl Fn(usize, usize) -> f64,
        n: usize,
    ) {
        assert_eq!((basis.rows(), basis.cols()), (n, dim), "{name}");
        for k in 0..dim {
            for p in 0..=k {
                let d: f64 = (0..n).map(|i| basis.get(i, k) * basis.get(i, p)).sum();
                let want = if p == k { 1.0 } else { 0.0 };
                assert!((d - want).abs() < 1e-10, "{name}: <v{k}, v{p}> = {d}");
            }
            for r in 0..rows {
                let sum: f64 = (0..n).map(|i| a(r, i) * basis.get(i, k)).sum();
                let row = (0..n).map(|i| a(r, i) * a(r, i)).sum::<f64>().sqrt();
                assert!(
                    sum.abs() <= 1e-9 * row,
                    "{name}: row {r}: {sum}, |row| {row}"
                );
            }
        }
    }
    for k in 0..20 {
        let space = if k % 3 == 0 {
            Space::Planar
        } else {
            Space::Spatial
        };
        for s in [1e6, 1e-6] {
            let mut rng = Rng(2000 + k);
            let g = scaled(&random_grasp(&mut rng, space, 1.0), s);
            let sys = sys_of(&g);
            assert_ne!(sys.length_factor(), 1.0, "the equilibration is active");
            let mut ws = Box::new(CapsWorkspace::new());
            let sub = subspace::analyze(&*sys, &S, &mut ws).unwrap();
            let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
            let (gm, jm) = (&sys.g, &sys.j);
            check(
                "N(G)",
                ws.null_g(),
                sub.nullity.g,
                n_nu,
                |r, i| gm.get(r, i),
                l,
            );
            check(
                "N(G^T)",
                ws.null_gt(),
                sub.nullity.gt,
                l,
                |r, i| gm.get(i, r),
                n_nu,
            );
            check(
                "N(J)",
                ws.null_j(),
                sub.nullity.j,
                l,
                |r, i| jm.get(r, i),
                n_q,
            );
            check(
                "N(J^T)",
                ws.null_jt(),
                sub.nullity.jt,
                n_q,
                |r, i| jm.get(i, r),
                l,
            );
            check(
                "N(G) & N(J^T)",
                ws.null_g_jt(),
                sub.nullity.g_jt,
                n_nu,
                |r, i| gm.get(r, i),
                l,
            );
            check(
                "N(G) & N(J^T)",
                ws.null_g_jt(),
                sub.nullity.g_jt,
                n_q,
                |r, i| jm.get(i, r),
                l,
            );
        }
    }
}

/// The characteristic length is the farthest contact point or revolute
/// joint origin from the object origin; prismatic and locked joints do not
/// count, and a length in [2^-4, 2^4) leaves the analysis in the units given.
#[test]
fn characteristic_length_and_its_factor() {
    let mut g = G16::new(Space::Spatial);
    g.object_origin = [1.0, 0.0, 0.0];
    g.push_contact(Contact::new(
        [4.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        ContactModel::HF,
    ))
    .unwrap();
    g.push_contact(Contact::new(
        [1.0, 2.0, 0.0],
        [0.0, -1.0, 0.0],
        ContactModel::HF,
    ))
    .unwrap();
    g.push_joint(Joint::revolute([1.0, 0.0, 5.0], [0.0, 0.0, 1.0], 1))
        .unwrap();
    g.push_joint(Joint::prismatic([1.0, 0.0, 0.0], 2)).unwrap();
    let mut locked = Joint::revolute([100.0, 0.0, 0.0], [0.0, 0.0, 1.0], 1);
    locked.locked = true;
    g.push_joint(locked).unwrap();
    assert_eq!(g.characteristic_length(), 5.0);
    let sys = sys_of(&g);
    assert_eq!(sys.characteristic_length(), 5.0);
    assert_eq!(sys.length_factor(), 1.0);
    assert!(!sys.joint_is_prismatic(0) && sys.joint_is_prismatic(1));
    // In mm: 5000 in [2^12, 2^13), brought to [1/2, 1) by 2^-13.
    let sys = sys_of(&scaled(&g, 1e3));
    assert_eq!(sys.length_factor(), 2f64.powi(-13));
    assert!((0.5..1.0).contains(&(sys.characteristic_length() * sys.length_factor())));
}

/// Lengths far from 1: L ~ 1e-200 makes the
/// length factor 2^664, whose square overflows. Every product the analysis
/// forms stays finite (each factor meets the length it cancels), and the
/// ranks are those of the same grasp in units of 1 (1e40: near the default
/// magnitude limit 1e50).
#[test]
fn units_near_the_exponent_limits_stay_finite() {
    for k in 0..10 {
        let space = if k % 3 == 0 {
            Space::Planar
        } else {
            Space::Spatial
        };
        let mut rng = Rng(3000 + k);
        let g = random_grasp(&mut rng, space, 1.0);
        let mut w1 = Box::new(CapsWorkspace::new());
        let a = subspace::analyze(&*sys_of(&g), &S, &mut w1).unwrap();
        for s in [1e-200, 1e-100, 1e40] {
            let sys = sys_of(&scaled(&g, s));
            let mut ws = Box::new(CapsWorkspace::new());
            let b = subspace::analyze(&*sys, &S, &mut ws).unwrap();
            assert_eq!(
                (b.rank, b.nullity),
                (a.rank, a.nullity),
                "grasp {k}, scale {s:e}"
            );
            for finite in [
                ws.null_g().is_finite(),
                ws.null_gt().is_finite(),
                ws.null_j().is_finite(),
                ws.null_jt().is_finite(),
                ws.null_g_jt().is_finite(),
            ] {
                assert!(finite, "grasp {k}, scale {s:e}");
            }
        }
    }
}
