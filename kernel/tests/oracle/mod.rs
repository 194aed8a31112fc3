//! An independent LP2 oracle (section 28.5.2): the friction cones' face
//! matrix F written here from SPEC.md section 5 (not by
//! `cone::friction_constraints`), LP2 solved by microlp (simplex) and by
//! Clarabel (interior point), and a dual certificate built from Clarabel's
//! multipliers that bounds d* from above.
//!
//! LP2: maximise d s.t. G lambda = 0, F lambda - 1 d >= 0, d >= 0,
//! e lambda <= n_c.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]
#![allow(dead_code)]

use core::f64::consts::PI;
use grasp_kernel::cone::{Approximation, ConeSettings};
use grasp_kernel::{ContactModel, Space, System};

pub type Sys = System<16, 3072>;

/// HF generator k (1-based, SPEC.md section 5):
/// (1, r cos(2 pi k / n_g), r sin(2 pi k / n_g)), r = mu (inscribed) or
/// mu / cos(pi / n_g) (circumscribed).
pub fn hf_generator(k: usize, mu: f64, c: &ConeSettings) -> [f64; 3] {
    let n_g = c.generators as f64;
    let r = match c.approximation {
        Approximation::Inscribed => mu,
        Approximation::Circumscribed => mu / (PI / n_g).cos(),
    };
    let a = 2.0 * PI * k as f64 / n_g;
    [1.0, r * a.cos(), r * a.sin()]
}

/// The generators of a spatial SF cone (28.44): the HF generators with
/// m_n = 0, then (1, 0, 0, +b upsilon) and (1, 0, 0, -b upsilon).
pub fn sf_generators(mu: f64, torsion: f64, c: &ConeSettings) -> Vec<[f64; 4]> {
    let bt = c.characteristic_length * torsion;
    let mut out: Vec<[f64; 4]> = (1..=c.generators)
        .map(|k| {
            let s = hf_generator(k, mu, c);
            [s[0], s[1], s[2], 0.0]
        })
        .collect();
    out.push([1.0, 0.0, 0.0, bt]);
    out.push([1.0, 0.0, 0.0, -bt]);
    out
}

fn det3(m: [[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// The normal of the hyperplane through the origin and three 4-vectors
/// (the generalised cross product: cofactors of the 3 x 4 matrix).
fn normal4(p: [[f64; 4]; 3]) -> [f64; 4] {
    let mut n = [0.0; 4];
    for j in 0..4 {
        let cols: Vec<usize> = (0..4).filter(|&c| c != j).collect();
        let minor = [0, 1, 2].map(|r| [0, 1, 2].map(|k| p[r][cols[k]]));
        n[j] = if j % 2 == 0 { 1.0 } else { -1.0 } * det3(minor);
    }
    n
}

/// A face row through `points`, oriented so that the cone axis
/// (1, 0, 0[, 0]) is inside and scaled so that its force part (the first
/// three entries) has unit length.
fn face_row(points: [[f64; 4]; 3], len: usize) -> Vec<f64> {
    let mut n = normal4(points);
    if n[0] < 0.0 {
        n.iter_mut().for_each(|x| *x = -*x);
    }
    let f = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n[..len].iter().map(|x| x / f).collect()
}

/// F_i of one contact (SPEC.md section 5), rows of length l_i. Needs
/// mu > 0; an SF contact with upsilon > 0 is the bipyramid with 2 n_g
/// faces, with upsilon = 0 the HF faces and m_n = 0.
pub fn contact_faces(
    model: ContactModel,
    space: Space,
    mu: f64,
    torsion: f64,
    c: &ConeSettings,
) -> Vec<Vec<f64>> {
    match (model, space) {
        (ContactModel::PwoF, _) => vec![vec![1.0]],
        (_, Space::Planar) => {
            let s = 1.0 / (1.0 + mu * mu).sqrt();
            vec![vec![s * mu, s], vec![s * mu, -s]]
        }
        (ContactModel::HF, Space::Spatial) => {
            assert!(mu > 0.0, "the oracle's cone needs mu > 0");
            let n_g = c.generators;
            (1..=n_g)
                .map(|k| {
                    let s0 = hf_generator(k, mu, c);
                    let s1 = hf_generator(k % n_g + 1, mu, c);
                    // Through the origin, s_k and s_(k+1): the 4th entry of
                    // the normal of (s_k, s_(k+1), e_4) is the m_n part, 0.
                    face_row(
                        [
                            [s0[0], s0[1], s0[2], 0.0],
                            [s1[0], s1[1], s1[2], 0.0],
                            [0.0, 0.0, 0.0, 1.0],
                        ],
                        3,
                    )
                })
                .collect()
        }
        (ContactModel::SF, Space::Spatial) => {
            let g = sf_generators(mu, torsion, c);
            let n_g = c.generators;
            if torsion == 0.0 {
                // No torsion: the HF cone with m_n = 0 (rows +-(0, 0, 0, 1)).
                let mut rows = contact_faces(ContactModel::HF, space, mu, 0.0, c);
                rows.iter_mut().for_each(|r| r.push(0.0));
                rows.push(vec![0.0, 0.0, 0.0, 1.0]);
                rows.push(vec![0.0, 0.0, 0.0, -1.0]);
                return rows;
            }
            assert!(
                mu > 0.0 && g[n_g][3] > 0.0,
                "the oracle's SF cone needs mu, b upsilon > 0"
            );
            let mut rows = Vec::new();
            for apex in [g[n_g], g[n_g + 1]] {
                for k in 0..n_g {
                    rows.push(face_row([g[k], g[(k + 1) % n_g], apex], 4));
                }
            }
            rows
        }
    }
}

/// The composite F = Blockdiag(F_1, ..., F_nc) (28.46) of `sys`, rows of
/// length l.
pub fn friction_matrix(sys: &Sys, c: &ConeSettings) -> Vec<Vec<f64>> {
    let mut rows = Vec::new();
    for b in sys.blocks() {
        for f in contact_faces(b.model, sys.space, b.mu, b.torsion, c) {
            let mut row = vec![0.0; sys.l()];
            row[b.offset..b.offset + f.len()].copy_from_slice(&f);
            rows.push(row);
        }
    }
    rows
}

fn dot(a: &[f64], x: &[f64]) -> f64 {
    a.iter().zip(x).map(|(a, x)| a * x).sum()
}

/// The largest violation of LP2 by (lambda, d): |G lambda|, d - F_r lambda,
/// e lambda - n_c, -d (each positive part), relative to 1 + |terms|.
pub fn lp2_violation(sys: &Sys, f: &[Vec<f64>], lambda: &[f64], d: f64) -> f64 {
    let rel = |v: f64, scale: f64| v.max(0.0) / (1.0 + scale);
    let abs_dot = |a: &[f64]| {
        a.iter()
            .zip(lambda)
            .map(|(a, x)| (a * x).abs())
            .sum::<f64>()
    };
    let mut worst = rel(-d, d.abs());
    for a in 0..sys.n_nu() {
        let row = sys.g.row(a);
        worst = worst.max(rel(dot(row, lambda).abs(), abs_dot(row)));
    }
    for r in f {
        worst = worst.max(rel(d - dot(r, lambda), abs_dot(r) + d.abs()));
    }
    let normals: f64 = sys.blocks().iter().map(|b| lambda[b.offset]).sum();
    let n_c = sys.n_c() as f64;
    worst.max(rel(normals - n_c, n_c + normals.abs()))
}

/// LP2 by microlp at its tightest feasibility tolerance (1e-10; its
/// default 1e-7 leaves points violating these programs by ~1e-7):
/// (d*, lambda).
pub fn microlp_lp2(sys: &Sys, f: &[Vec<f64>]) -> (f64, Vec<f64>) {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let mut p = Problem::new(OptimizationDirection::Maximize);
    let lam: Vec<_> = (0..sys.l())
        .map(|_| p.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    let d = p.add_var(1.0, (0.0, f64::INFINITY));
    for a in 0..sys.n_nu() {
        let terms: Vec<_> = (0..sys.l()).map(|k| (lam[k], sys.g.get(a, k))).collect();
        p.add_constraint(&terms, ComparisonOp::Eq, 0.0);
    }
    for r in f {
        let mut terms: Vec<_> = (0..sys.l()).map(|k| (lam[k], r[k])).collect();
        terms.push((d, -1.0));
        p.add_constraint(&terms, ComparisonOp::Ge, 0.0);
    }
    let e: Vec<_> = sys.blocks().iter().map(|b| (lam[b.offset], 1.0)).collect();
    p.add_constraint(&e, ComparisonOp::Le, sys.n_c() as f64);
    let mut opts = microlp::SolveOptions::default();
    opts.tolerances.feasibility = 1e-10;
    match p.solve_with(opts).expect("LP2 is feasible and bounded") {
        microlp::SolveOutcome::Solution(s) => {
            (s.objective(), lam.iter().map(|&v| s.var_value(v)).collect())
        }
        other => panic!("microlp: {other:?}"),
    }
}

/// Clarabel's answer to LP2: its primal d and an upper bound on d* proved
/// by a dual certificate.
#[derive(Debug, Clone, Copy)]
pub struct Clarabel {
    /// Clarabel's primal objective d.
    pub d: f64,
    /// d* <= `upper`, from Clarabel's multipliers (see [`clarabel_lp2`]).
    pub upper: f64,
}

/// LP2 by Clarabel, and the dual certificate. For multipliers y (free),
/// w >= 0 (faces) and v >= 0 (budget), every feasible (lambda, d) has
/// 0 <= w^T (F lambda - 1 d) + v (n_c - e lambda), and with G lambda = 0,
/// r = G^T y + F^T w - v e:
///   d <= d (1 - 1^T w) + lambda^T r + v n_c.
/// With 1^T w >= 1, d >= 0 and |lambda|_1 <= B (lambda in the cones with
/// e lambda <= n_c: each contact's |components| are at most
/// (1 + 2 r_max + b upsilon_max) f_n), d* <= v n_c + B |r|_inf. Clarabel's
/// multipliers z of `A x + s = b` give y = -z_G, w = z_F, v = z_e (clamped
/// to >= 0); the bound is then recomputed here from G and F, so it holds
/// whatever Clarabel's accuracy (only its tightness depends on it).
pub fn clarabel_lp2(sys: &Sys, f: &[Vec<f64>], c: &ConeSettings) -> Clarabel {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, ZeroConeT,
    };
    let (l, n_nu) = (sys.l(), sys.n_nu());
    let n = l + 1;
    // Rows of A x + s = b, x = (lambda, d): G lambda + s = 0 (s = 0),
    // -F lambda + d + s = 0, -d + s = 0, e lambda + s = n_c (s >= 0).
    let mut a: Vec<Vec<f64>> = Vec::new();
    let mut b = Vec::new();
    for r in 0..n_nu {
        let mut row = sys.g.row(r).to_vec();
        row.push(0.0);
        a.push(row);
        b.push(0.0);
    }
    for fr in f {
        let mut row: Vec<f64> = fr.iter().map(|x| -x).collect();
        row.push(1.0);
        a.push(row);
        b.push(0.0);
    }
    let mut row = vec![0.0; n];
    row[l] = -1.0;
    a.push(row);
    b.push(0.0);
    let mut row = vec![0.0; n];
    for blk in sys.blocks() {
        row[blk.offset] = 1.0;
    }
    a.push(row);
    b.push(sys.n_c() as f64);
    let m = a.len();
    // Dense rows to compressed columns.
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for j in 0..n {
        for (i, r) in a.iter().enumerate() {
            if r[j] != 0.0 {
                rowval.push(i);
                nzval.push(r[j]);
            }
        }
        colptr.push(rowval.len());
    }
    let am = CscMatrix::new(m, n, colptr, rowval, nzval);
    let p = CscMatrix::<f64>::zeros((n, n));
    let mut q = vec![0.0; n];
    q[l] = -1.0;
    let cones = [ZeroConeT(n_nu), NonnegativeConeT(m - n_nu)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-13)
        .tol_gap_rel(1e-13)
        .tol_feas(1e-13)
        .max_iter(200)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &q, &am, &b, &cones, settings).unwrap();
    solver.solve();
    // The bound below holds whatever Clarabel's status: a poor solve shows
    // as a loose bound (a failing check), never as a false pass.
    let sol = &solver.solution;
    let z = &sol.z;
    let y: Vec<f64> = z[..n_nu].iter().map(|x| -x).collect();
    let w: Vec<f64> = z[n_nu..n_nu + f.len()].to_vec();
    let v = z[m - 1];
    let raw = dual_bound(sys, f, c, &y, &w, v);
    // The same certificate with the multipliers refined: the faces Clarabel
    // weighs (its z is ~1e-11 on the others) and exact complementary
    // slackness, solved by least squares. Both bounds are valid; the
    // smaller is kept.
    let refined = [true, false].map(|budget| {
        refine(sys, f, &w, budget)
            .map_or(f64::INFINITY, |(y, w, v)| dual_bound(sys, f, c, &y, &w, v))
    });
    Clarabel {
        d: sol.x[l],
        upper: raw.min(refined[0]).min(refined[1]),
    }
}

/// The certificate's bound v n_c + B |r|_inf for multipliers (y, w, v),
/// after clamping w, v to >= 0 and scaling so that 1^T w >= 1 (see
/// [`clarabel_lp2`]).
fn dual_bound(sys: &Sys, f: &[Vec<f64>], c: &ConeSettings, y: &[f64], w: &[f64], v: f64) -> f64 {
    let n_nu = sys.n_nu();
    let w: Vec<f64> = w.iter().map(|x| x.max(0.0)).collect();
    let v = v.max(0.0);
    let sum_w: f64 = w.iter().sum();
    if sum_w <= 0.0 {
        return f64::INFINITY;
    }
    let s = if sum_w < 1.0 { 1.0 / sum_w } else { 1.0 };
    let mut resid: f64 = 0.0;
    for k in 0..sys.l() {
        let gy: f64 = (0..n_nu).map(|r| sys.g.get(r, k) * y[r]).sum();
        let fw: f64 = f.iter().zip(&w).map(|(fr, wi)| fr[k] * wi).sum();
        let e = if sys.blocks().iter().any(|b| b.offset == k) {
            v
        } else {
            0.0
        };
        resid = resid.max((s * (gy + fw - e)).abs());
    }
    let radius = sys
        .blocks()
        .iter()
        .map(|b| b.mu / (PI / c.generators as f64).cos())
        .fold(0.0, f64::max);
    let twist = sys
        .blocks()
        .iter()
        .map(|b| c.characteristic_length * b.torsion)
        .fold(0.0, f64::max);
    let n_c = sys.n_c() as f64;
    let bound = n_c * (1.0 + 2.0 * radius + twist);
    s * v * n_c + bound * resid
}

/// Multipliers (y, w, v) solving the dual equations G^T y + F_A^T w_A -
/// v e = 0, 1^T w_A = 1 by least squares on the faces A where Clarabel's
/// w is above 1e-6 of its largest entry; without `budget`, v = 0 (the
/// dual of a grasp with d* = 0). None when a refined w_A is negative.
fn refine(sys: &Sys, f: &[Vec<f64>], w: &[f64], budget: bool) -> Option<(Vec<f64>, Vec<f64>, f64)> {
    let (l, n_nu) = (sys.l(), sys.n_nu());
    let top = w.iter().copied().fold(0.0, f64::max);
    let active: Vec<usize> = (0..w.len()).filter(|&r| w[r] > 1e-6 * top).collect();
    let unknowns = n_nu + active.len() + 1;
    let mut a = nalgebra::DMatrix::<f64>::zeros(l + 1, unknowns);
    for k in 0..l {
        for r in 0..n_nu {
            a[(k, r)] = sys.g.get(r, k);
        }
        for (j, &r) in active.iter().enumerate() {
            a[(k, n_nu + j)] = f[r][k];
        }
        if budget && sys.blocks().iter().any(|b| b.offset == k) {
            a[(k, unknowns - 1)] = -1.0;
        }
    }
    for j in 0..active.len() {
        a[(l, n_nu + j)] = 1.0;
    }
    let mut rhs = nalgebra::DVector::<f64>::zeros(l + 1);
    rhs[l] = 1.0;
    let x = a.svd(true, true).solve(&rhs, 1e-14).ok()?;
    let mut wr = vec![0.0; w.len()];
    for (j, &r) in active.iter().enumerate() {
        if x[n_nu + j] < 0.0 {
            return None;
        }
        wr[r] = x[n_nu + j];
    }
    Some(((0..n_nu).map(|r| x[r]).collect(), wr, x[unknowns - 1]))
}

/// The two-sided check of a kernel LP2 answer (d, lambda) against the
/// oracle: the kernel's point satisfies G lambda = 0, F lambda >= d,
/// e lambda <= n_c with F built here (so d <= d* up to `tol`), and d is at
/// least microlp's d* (whose own point is verified the same way) and at
/// least the dual certificate's bound minus `tol` (so d >= d* - tol).
/// Returns (microlp's d*, Clarabel's answer).
pub fn check_lp2(
    sys: &Sys,
    c: &ConeSettings,
    d: f64,
    lambda: &[f64],
    tol: f64,
) -> Result<(f64, Clarabel), String> {
    let f = friction_matrix(sys, c);
    let v = lp2_violation(sys, &f, lambda, d);
    if v > tol {
        return Err(format!(
            "the kernel's point (d = {d}) violates LP2 by {v:e}"
        ));
    }
    let (theirs, point) = microlp_lp2(sys, &f);
    let vm = lp2_violation(sys, &f, &point, theirs);
    if vm > tol {
        return Err(format!(
            "microlp's point (d = {theirs}) violates LP2 by {vm:e}"
        ));
    }
    if d < theirs - tol {
        return Err(format!("kernel d* {d} below microlp's {theirs}"));
    }
    let cl = clarabel_lp2(sys, &f, c);
    if d < cl.upper - tol {
        return Err(format!(
            "kernel d* {d} below the dual bound {} (Clarabel d {})",
            cl.upper, cl.d
        ));
    }
    if d > cl.upper + tol {
        return Err(format!(
            "kernel d* {d} above the dual bound {}: its point cannot be feasible",
            cl.upper
        ));
    }
    Ok((theirs, cl))
}

/// A random contact of the unit sphere: (azimuth, elevation, tilt of the
/// normal about a tangent, mu, upsilon, soft finger).
pub type SphereContact = (f64, f64, f64, f64, f64, bool);

proptest::prop_compose! {
    pub fn contact()(a in 0.0..core::f64::consts::TAU, b in -1.2..1.2f64, tilt in -0.5..0.5f64,
                     mu in 0.05..1.5f64, tor in 0.0..0.5f64, sf in proptest::prelude::any::<bool>())
                     -> SphereContact {
        (a, b, tilt, mu, tor, sf)
    }
}

/// A spatial grasp of the unit sphere from [`contact`] tuples: the normal
/// points into the sphere, tilted by `tilt` about a tangent.
pub fn sphere_grasp(contacts: &[SphereContact]) -> Box<Sys> {
    let mut g = grasp_kernel::Grasp::<16, 32>::new(Space::Spatial);
    for &(a, b, tilt, mu, tor, sf) in contacts {
        let p = [b.cos() * a.cos(), b.cos() * a.sin(), b.sin()];
        let t = [-(a.sin()), a.cos(), 0.0];
        let n = [
            -p[0] * tilt.cos() + t[0] * tilt.sin(),
            -p[1] * tilt.cos() + t[1] * tilt.sin(),
            -p[2] * tilt.cos(),
        ];
        let model = if sf {
            ContactModel::SF
        } else {
            ContactModel::HF
        };
        let mut k = grasp_kernel::Contact::new(p, n, model);
        k.mu = mu;
        k.torsion = tor;
        g.push_contact(k).unwrap();
    }
    let mut sys = Box::new(Sys::new());
    g.system_into(&grasp_kernel::Settings::DEFAULT, &mut sys)
        .unwrap();
    sys
}
