//! Grasp subspaces, classes and properties against the chapter's examples
//! (Tables 28.4, 28.5, 28.8, 28.9; bases (28.63)–(28.67), (28.74)–(28.77),
//! Example 3), built from geometry through the `Grasp` API or, where the
//! chapter gives matrices, through `System::from_matrices`.
//!
//! Bases are compared as subspaces ([`subspace_distance`]), never as vectors.
//! A published decimal basis B~ = B + E differs from an exact basis B of the
//! true subspace by its rounding E, |E_ij| <= 0.005 for two decimals; then
//! `||(I - P_true) Q_{B~}||_F <= ||E||_F / sigma_min(B~)`, which is the
//! tolerance used (`rounding_tol`). Published integer bases are exact.
#![allow(
    clippy::indexing_slicing,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]

use grasp_kernel::subspace::{
    self, CapsWorkspace, Classes, Nullities, SubspaceBases, SubspaceWorkspace, Subspaces, analyze,
    subspace_distance,
};
use grasp_kernel::svd::SvdWorkspace;
use grasp_kernel::{Contact, ContactModel, Error, Grasp, Joint, Mat, Settings, Space, System};

const W: usize = 256;
type Sys = System<4, 256>;
type Ws = SubspaceWorkspace<W>;

const S: Settings = Settings::DEFAULT;

fn ws() -> Box<Ws> {
    Box::new(SubspaceWorkspace::new())
}

/// Matrix whose columns are the given vectors.
fn cols(v: &[&[f64]]) -> Mat<W> {
    let rows = v.first().map_or(0, |c| c.len());
    let mut m = Mat::<W>::zeros(rows, v.len()).unwrap();
    for (j, c) in v.iter().enumerate() {
        for (i, &x) in c.iter().enumerate() {
            m.set(i, j, x);
        }
    }
    m
}

fn dist<const A: usize, const B: usize>(a: &Mat<A>, b: &Mat<B>) -> f64 {
    let mut scratch = Mat::<1024>::new();
    subspace_distance(a, b, &S, &mut scratch).unwrap()
}

/// ||E||_F / sigma_min(B~) for every entry rounded to +-0.005.
fn rounding_tol(published: &Mat<W>) -> f64 {
    let mut svd = SvdWorkspace::<W>::new();
    let r = svd.compute(published, &S).unwrap();
    assert_eq!(
        r.rank,
        published.cols(),
        "published basis is rank deficient"
    );
    let smin = svd.sigma()[published.cols() - 1];
    0.005 * ((published.rows() * published.cols()) as f64).sqrt() / smin
}

/// Asserts span(computed) = span(published) to within the rounding of a
/// two-decimal published basis.
fn assert_rounded_span<const M: usize>(computed: &Mat<M>, published: &Mat<W>, what: &str) {
    let d = dist(computed, published);
    let tol = rounding_tol(published);
    assert!(d <= tol, "{what}: distance {d} > rounding tolerance {tol}");
}

/// Asserts span(computed) = span(exact) to rounding error.
fn assert_exact_span<const M: usize>(computed: &Mat<M>, exact: &Mat<W>, what: &str) {
    let d = dist(computed, exact);
    assert!(d <= 1e-12, "{what}: distance {d}");
}

/// || v - N N^T v || for an orthonormal basis N: 0 when v is in span(N).
fn out_of_span<const M: usize>(n: &Mat<M>, v: &[f64]) -> f64 {
    let mut r = v.to_vec();
    for c in 0..n.cols() {
        let d: f64 = (0..n.rows()).map(|i| n.get(i, c) * v[i]).sum();
        for (i, x) in r.iter_mut().enumerate() {
            *x -= d * n.get(i, c);
        }
    }
    r.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn frob<const N: usize>(a: &Mat<N>) -> f64 {
    a.as_slice().iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Every basis in the workspace is orthonormal, has the reported number of
/// columns, and is annihilated by its matrix.
fn check_bases<const C: usize, const N: usize, const WW: usize, const Q2: usize>(
    sys: &System<C, N>,
    s: &Subspaces,
    ws: &SubspaceBases<WW, Q2>,
) {
    let mut gt = Mat::<WW>::new();
    let mut jt = Mat::<WW>::new();
    sys.g.transpose_into(&mut gt).unwrap();
    sys.j.transpose_into(&mut jt).unwrap();
    let scale = 1e-12 * (1.0 + frob(&sys.g) + frob(&sys.j));
    fn orthonormal<const M: usize>(name: &str, b: &Mat<M>, rows: usize, k: usize) {
        assert_eq!((b.rows(), b.cols()), (rows, k), "{name} shape");
        let mut btb = Mat::<M>::new();
        let mut bt = Mat::<M>::new();
        b.transpose_into(&mut bt).unwrap();
        bt.mul_into(b, &mut btb).unwrap();
        for p in 0..k {
            for q in 0..k {
                let e = if p == q { 1.0 } else { 0.0 };
                assert!((btb.get(p, q) - e).abs() < 1e-12, "{name} not orthonormal");
            }
        }
    }
    orthonormal("N(J)", ws.null_j(), s.n_q, s.nullity.j);
    orthonormal("N(G^T)", ws.null_gt(), s.n_nu, s.nullity.gt);
    orthonormal("N(G)", ws.null_g(), s.l, s.nullity.g);
    orthonormal("N(J^T)", ws.null_jt(), s.l, s.nullity.jt);
    orthonormal("N(G)∩N(J^T)", ws.null_g_jt(), s.l, s.nullity.g_jt);
    let mut prod = Mat::<WW>::new();
    sys.j.mul_into(ws.null_j(), &mut prod).unwrap();
    assert!(frob(&prod) < scale, "J N(J) = {}", frob(&prod));
    gt.mul_into(ws.null_gt(), &mut prod).unwrap();
    assert!(frob(&prod) < scale, "G^T N(G^T) = {}", frob(&prod));
    let annihilate: [(&str, &Mat<WW>, &Mat<WW>); 2] = [
        ("J^T N(J^T)", &jt, ws.null_jt()),
        ("J^T N(G)∩N(J^T)", &jt, ws.null_g_jt()),
    ];
    for (name, a, b) in annihilate {
        a.mul_into(b, &mut prod).unwrap();
        assert!(frob(&prod) < scale, "{name} = {}", frob(&prod));
    }
    for (name, b) in [("G N(G)", ws.null_g()), ("G N(G)∩N(J^T)", ws.null_g_jt())] {
        sys.g.mul_into(b, &mut prod).unwrap();
        assert!(frob(&prod) < scale, "{name} = {}", frob(&prod));
    }
    // Rank-nullity and the class/property definitions.
    assert_eq!(s.rank.g + s.nullity.g, s.l);
    assert_eq!(s.rank.g + s.nullity.gt, s.n_nu);
    assert_eq!(s.rank.j + s.nullity.j, s.n_q);
    assert_eq!(s.rank.j + s.nullity.jt, s.l);
    assert!(s.nullity.g_jt <= s.nullity.g.min(s.nullity.jt));
    assert!(s.rank.gj <= s.rank.g.min(s.rank.j));
    assert_eq!(s.classes.redundant, s.nullity.j > 0);
    assert_eq!(s.classes.indeterminate, s.nullity.gt > 0);
    assert_eq!(s.classes.graspable, s.nullity.g > 0);
    assert_eq!(s.classes.defective, s.nullity.jt > 0);
    assert_eq!(s.classes.hyperstatic, s.nullity.g_jt > 0);
    assert_eq!(s.properties.all_wrenches_possible, s.rank.g == s.n_nu);
    assert_eq!(
        s.properties.control_all_wrenches,
        s.rank.g == s.n_nu && s.rank.gj == s.n_nu
    );
    assert_eq!(s.properties.control_internal_forces, s.nullity.g_jt == 0);
    assert!(s.converged);
}

fn classes(list: &[&str]) -> Classes {
    let has = |n: &str| list.contains(&n);
    Classes {
        redundant: has("redundant"),
        indeterminate: has("indeterminate"),
        graspable: has("graspable"),
        defective: has("defective"),
        hyperstatic: has("hyperstatic"),
    }
}

// ---------------------------------------------------------------- Example 1

const L1: f64 = 1.0;
const L2: f64 = 0.5;
const L3: f64 = 1.5;
const L4: f64 = 1.0;
const L5: f64 = 0.5 * L4; // required: the published N(J) fixes l5 = l4 / 2
const L6: f64 = 0.8;
const L7: f64 = 0.0;

/// {C}_i of Example 1 (28.48): (c_i, n_i, t_i, o_i).
fn ex1_frame(c: f64, s: f64) -> ([f64; 3], [f64; 3], [f64; 3], [f64; 3]) {
    ([c, s, 0.0], [-c, -s, 0.0], [s, -c, 0.0], [0.0, 0.0, 1.0])
}

/// A vector given in {C}_i, expressed in {N}: v_n n + v_t t + v_o o.
fn to_n(f: &([f64; 3], [f64; 3], [f64; 3], [f64; 3]), v: [f64; 3]) -> [f64; 3] {
    let (_, n, t, o) = f;
    [0, 1, 2].map(|k| v[0] * n[k] + v[1] * t[k] + v[2] * o[k])
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Example 1 (Figs. 28.11–28.12): sphere r = 1, cos/sin theta_1 = -0.8/-0.6,
/// cos/sin theta_2 = 0.8/-0.6; joint data (28.51)–(28.58) converted from the
/// contact frames to {N}.
fn ex1_grasp(m1: ContactModel, m2: ContactModel) -> Grasp<2, 5> {
    let f1 = ex1_frame(-0.8, -0.6);
    let f2 = ex1_frame(0.8, -0.6);
    let mut g = Grasp::<2, 5>::new(Space::Spatial);
    for (f, m) in [(&f1, m1), (&f2, m2)] {
        g.push_contact(Contact {
            point: f.0,
            normal: f.1,
            tangent: Some(f.2),
            model: m,
            mu: 1.0,
            torsion: 0.5,
        })
        .unwrap();
    }
    let h = core::f64::consts::FRAC_1_SQRT_2;
    let joints: [(&_, [f64; 3], [f64; 3], u64); 5] = [
        (&f1, [L2, L1, 0.0], [0.0, 0.0, 1.0], 0b01),
        (&f1, [L7, L3, 0.0], [0.0, 0.0, 1.0], 0b01),
        (&f2, [L4, -L5, 0.0], [0.0, -1.0, 0.0], 0b10),
        (&f2, [L4, -L5, 0.0], [-h, -h, 0.0], 0b10),
        (&f2, [L6, 0.0, 0.0], [0.0, 0.0, 1.0], 0b10),
    ];
    for (f, c_minus_zeta, z, mask) in joints {
        let origin = sub(f.0, to_n(f, c_minus_zeta));
        g.push_joint(Joint::revolute(origin, to_n(f, z), mask))
            .unwrap();
    }
    g
}

fn ex1(m1: ContactModel, m2: ContactModel) -> Sys {
    let mut sys = Sys::new();
    ex1_grasp(m1, m2).system_into(&S, &mut sys).unwrap();
    sys
}

use ContactModel::{HF, PwoF, SF};

// The printed J~ of Example 1 and G~^T, J~ of Example 3 are checked entry
// by entry in tests/geometry.rs.

/// Table 28.8: nullities and classes of the four model combinations.
#[test]
fn example_1_table_28_8() {
    let table: [(ContactModel, ContactModel, Nullities, &[&str]); 4] = [
        (
            HF,
            HF,
            Nullities {
                j: 1,
                gt: 1,
                g: 1,
                jt: 2,
                g_jt: 0,
            },
            &["redundant", "indeterminate", "graspable", "defective"],
        ),
        (
            SF,
            HF,
            Nullities {
                j: 1,
                gt: 0,
                g: 1,
                jt: 3,
                g_jt: 0,
            },
            &["redundant", "graspable", "defective"],
        ),
        (
            HF,
            SF,
            Nullities {
                j: 0,
                gt: 0,
                g: 1,
                jt: 2,
                g_jt: 0,
            },
            &["graspable", "defective"],
        ),
        (
            SF,
            SF,
            Nullities {
                j: 0,
                gt: 0,
                g: 2,
                jt: 3,
                g_jt: 0,
            },
            &["graspable", "defective"],
        ),
    ];
    for (m1, m2, nullity, cls) in table {
        let sys = ex1(m1, m2);
        let mut w = ws();
        let s = analyze(&sys, &S, &mut w).unwrap();
        assert_eq!(s.nullity, nullity, "{m1:?}, {m2:?}");
        assert_eq!(s.classes, classes(cls), "{m1:?}, {m2:?}");
        check_bases(&sys, &s, w.bases());
    }
}

/// Bases (28.63)–(28.64) for HF, HF.
#[test]
fn example_1_hf_hf_bases() {
    let sys = ex1(HF, HF);
    let mut w = ws();
    analyze(&sys, &S, &mut w).unwrap();
    assert_rounded_span(w.null_j(), &cols(&[&[0.0, 0.0, -0.73, 0.69, 0.0]]), "N(J)");
    assert_rounded_span(
        w.null_gt(),
        &cols(&[&[0.0, 0.0, 0.51, 0.86, 0.0, 0.0]]),
        "N(G^T)",
    );
    assert_rounded_span(
        w.null_g(),
        &cols(&[&[0.57, -0.42, 0.0, 0.57, 0.42, 0.0]]),
        "N(G)",
    );
    // (28.64): e4 and -e3 (the o_1 and n_2 directions), exact.
    assert_exact_span(
        w.null_jt(),
        &cols(&[
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            &[0.0, 0.0, -1.0, 0.0, 0.0, 0.0],
        ]),
        "N(J^T)",
    );
    // The exact vectors behind the decimals: N(J) ~ (-(3/2)/sqrt2, 1) in
    // (q3, q4) since l5 = l4 / 2; N(G^T) = rotation about the line c1 c2,
    // nu = (0, 0, 0.6, 1, 0, 0); N(G) = squeezing along c1 c2.
    assert_exact_span(
        w.null_j(),
        &cols(&[&[0.0, 0.0, -1.5 * core::f64::consts::FRAC_1_SQRT_2, 1.0, 0.0]]),
        "N(J) exact",
    );
    assert_exact_span(
        w.null_gt(),
        &cols(&[&[0.0, 0.0, 0.6, 1.0, 0.0, 0.0]]),
        "N(G^T) exact",
    );
    assert_exact_span(
        w.null_g(),
        &cols(&[&[0.8, -0.6, 0.0, 0.8, 0.6, 0.0]]),
        "N(G) exact",
    );
}

/// Bases (28.66)–(28.67) and Part 5 (Table 28.5) for SF, HF.
#[test]
fn example_1_sf_hf_bases_and_part_5() {
    let sys = ex1(SF, HF);
    assert_eq!((sys.g.rows(), sys.g.cols(), sys.j.cols()), (6, 7, 5));
    let mut w = ws();
    let s = analyze(&sys, &S, &mut w).unwrap();
    assert_exact_span(
        w.null_jt(),
        &cols(&[
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            &[0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0],
            &[0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0],
        ]),
        "N(J^T) (28.66)",
    );
    assert_rounded_span(
        w.null_j(),
        &cols(&[&[0.0, 0.0, -0.73, 0.69, 0.0]]),
        "N(J) (28.67)",
    );
    assert_rounded_span(
        w.null_g(),
        &cols(&[&[0.57, -0.42, 0.0, 0.0, 0.57, 0.42, 0.0]]),
        "N(G) (28.67)",
    );

    // Part 5: rank(G) = 6, rank(GJ) < 6 (= 4 = rank J, SPEC's example),
    // N(G) ∩ N(J^T) = 0.
    assert_eq!((s.rank.g, s.rank.j, s.rank.gj), (6, 4, 4));
    assert_eq!(s.nullity.g_jt, 0);
    assert!(s.properties.all_wrenches_possible);
    assert!(!s.properties.control_all_wrenches);
    assert!(s.properties.control_internal_forces);

    // nu = (0, 0, 0.6, 1, 0, 0): G^T nu = (0, 0, 0, 0.8, 0, 0, 0), in N(J^T).
    let nu = [0.0, 0.0, 0.6, 1.0, 0.0, 0.0];
    let gt_nu: Vec<f64> = (0..7)
        .map(|i| (0..6).map(|a| sys.g.get(a, i) * nu[a]).sum())
        .collect();
    let expected = [0.0, 0.0, 0.0, 0.8, 0.0, 0.0, 0.0];
    for (x, y) in gt_nu.iter().zip(expected) {
        assert!((x - y).abs() < 1e-15, "G^T nu = {gt_nu:?}");
    }
    assert!(out_of_span(w.null_jt(), &gt_nu) < 1e-15);
    // ... so no joint motion produces it: the least-norm q' is 0 and the
    // whole of nu_cc is residual; and nu is recovered uniquely from nu_cc.
    let mut q = [1.0; 5];
    let r = subspace::joint_velocity(&sys, &S, &gt_nu, &mut q, &mut w).unwrap();
    assert!(q.iter().all(|x| x.abs() < 1e-15), "{q:?}");
    assert!((r.residual - 0.8).abs() < 1e-15);
    assert_eq!((r.rank, r.nullity), (4, 1));
    let mut nu2 = [0.0; 6];
    let r = subspace::object_twist(&sys, &S, &gt_nu, &mut nu2, &mut w).unwrap();
    assert_eq!((r.rank, r.nullity), (6, 0));
    assert!(r.residual < 1e-14);
    for (x, y) in nu2.iter().zip(nu) {
        assert!((x - y).abs() < 1e-14, "{nu2:?}");
    }
    // nu is orthogonal to R(GJ): nu^T G J = 0.
    for k in 0..5 {
        let v: f64 = (0..7).map(|i| gt_nu[i] * sys.j.get(i, k)).sum();
        assert!(v.abs() < 1e-15);
    }
}

// ---------------------------------------------------------------- Example 2

const E2_L: [f64; 8] = [2.7, 1.0, 1.7, 1.0, 1.0, 1.0, 1.3, 1.5];

/// G (28.69) with the given l6.
fn ex2_g(l6: f64) -> [[f64; 4]; 3] {
    let [_, _, _, _, _, _, l7, l8] = E2_L;
    [
        [-0.8, -0.6, 1.0, 0.0],
        [0.6, -0.8, 0.0, 1.0],
        [l6, -l7, 0.0, -l8],
    ]
}

/// J^T (28.70), rows = joints 1..7.
fn ex2_jt() -> [[f64; 4]; 7] {
    let [l1, l2, l3, l4, l5, ..] = E2_L;
    [
        [0.8 * l1, 0.6 * l1, 0.0, 0.0],
        [-0.6 * l2, 0.8 * l2, 0.0, 0.0],
        [0.0, 0.0, -l1, 0.0],
        [0.0, 0.0, -l3, 0.0],
        [0.0, 0.0, -l3, l5],
        [0.0, 0.0, -l3 + l4, l5],
        [0.0, 0.0, -l3 + l4, 0.0],
    ]
}

/// A planar system from G's columns `gcols`, J^T's rows `joints` (J = (J^T)^T
/// restricted to the columns of G kept) and the contacts' models.
fn ex2(l6: f64, gcols: &[usize], joints: &[usize], models: &[ContactModel]) -> Sys {
    let g = ex2_g(l6);
    let jt = ex2_jt();
    let grows: Vec<Vec<f64>> = g
        .iter()
        .map(|r| gcols.iter().map(|&c| r[c]).collect())
        .collect();
    let jrows: Vec<Vec<f64>> = gcols
        .iter()
        .map(|&c| joints.iter().map(|&q| jt[q][c]).collect())
        .collect();
    let gref: Vec<&[f64]> = grows.iter().map(|r| r.as_slice()).collect();
    let jref: Vec<&[f64]> = jrows.iter().map(|r| r.as_slice()).collect();
    let contacts: Vec<(ContactModel, f64, f64)> = models.iter().map(|&m| (m, 1.0, 0.0)).collect();
    let mut sys = Sys::new();
    sys.from_matrices(
        &grasp_kernel::Matrices {
            space: Space::Planar,
            g: &gref,
            j: &jref,
            contacts: &contacts,
        },
        &grasp_kernel::Settings::DEFAULT,
    )
    .unwrap();
    sys
}

const ALL_JOINTS: [usize; 7] = [0, 1, 2, 3, 4, 5, 6];

#[test]
fn example_2_redundant_and_not_defective() {
    let sys = ex2(1.0, &[0, 1, 2, 3], &ALL_JOINTS, &[HF, HF]);
    assert_eq!((sys.j.rows(), sys.j.cols()), (4, 7));
    let mut w = ws();
    let s = analyze(&sys, &S, &mut w).unwrap();
    check_bases(&sys, &s, w.bases());
    assert_eq!((s.rank.j, s.nullity.j, s.nullity.jt), (4, 3, 0));
    assert!(s.classes.redundant && !s.classes.defective);
    // The parallelogram (0, 0, 0, -1, 1, -1, 1) is in N(J).
    let par = [0.0, 0.0, 0.0, -1.0, 1.0, -1.0, 1.0];
    assert!(out_of_span(w.null_j(), &par) < 1e-14);
    // (28.74), two decimals.
    let published = cols(&[
        &[0.0, 0.0, -0.50, 0.53, 0.48, -0.48, -0.02],
        &[0.0, 0.0, -0.24, 0.67, -0.49, 0.49, 0.01],
        &[0.0, 0.0, -0.18, -0.10, -0.02, 0.02, 0.98],
    ]);
    assert_rounded_span(w.null_j(), &published, "N(J) (28.74)");
}

#[test]
fn example_2_pwof_indeterminate() {
    // PwoF at both contacts keeps columns 1 and 3 of G (rows 1 and 3 of J).
    let sys = ex2(1.0, &[0, 2], &ALL_JOINTS, &[PwoF, PwoF]);
    let mut w = ws();
    let s = analyze(&sys, &S, &mut w).unwrap();
    check_bases(&sys, &s, w.bases());
    assert_eq!(s.nullity.gt, 1);
    assert!(s.classes.indeterminate);
    assert_rounded_span(
        w.null_gt(),
        &cols(&[&[0.0, -0.86, 0.51]]),
        "N(G_(1,3)^T) (28.75)",
    );
    // Exact: orthogonal to (-0.8, 0.6, l6) and (1, 0, 0): (0, -l6, 0.6).
    assert_exact_span(
        w.null_gt(),
        &cols(&[&[0.0, -1.0, 0.6]]),
        "N(G_(1,3)^T) exact",
    );
}

#[test]
fn example_2_graspable() {
    // The text's N(G) (28.76) matches l6 = 0.975 (the x-axis through both
    // contacts); with (28.72)'s l6 = 1.0 the exact vector differs by 0.007.
    let published = cols(&[&[0.57, 0.42, 0.71, 0.0]]);
    let sys = ex2(0.975, &[0, 1, 2, 3], &ALL_JOINTS, &[HF, HF]);
    let mut w = ws();
    let s = analyze(&sys, &S, &mut w).unwrap();
    check_bases(&sys, &s, w.bases());
    assert_eq!((s.rank.g, s.nullity.g), (3, 1));
    assert!(s.classes.graspable);
    assert_rounded_span(w.null_g(), &published, "N(G) (28.76), l6 = 0.975");
    assert_exact_span(
        w.null_g(),
        &cols(&[&[1.0, 0.75, 1.25, 0.0]]),
        "N(G) exact, l6 = 0.975",
    );

    let sys = ex2(1.0, &[0, 1, 2, 3], &ALL_JOINTS, &[HF, HF]);
    let s = analyze(&sys, &S, &mut w).unwrap();
    assert_eq!((s.rank.g, s.nullity.g), (3, 1));
    // chapter-examples.md: (0.563, 0.428, 0.707, 0.0045) for l6 = 1.0,
    // within +-0.01 of the published vector.
    let d = dist(w.null_g(), &published);
    assert!(d < 0.015, "{d}");
    let three = cols(&[&[0.563, 0.428, 0.707, 0.0045]]);
    let d = dist(w.null_g(), &three);
    assert!(d < 0.0005 * 2.0 / 1.0, "{d}");
}

#[test]
fn example_2_defective_when_joints_4_to_7_locked() {
    let sys = ex2(1.0, &[0, 1, 2, 3], &[0, 1, 2], &[HF, HF]);
    assert_eq!((sys.j.rows(), sys.j.cols()), (4, 3));
    let mut w = ws();
    let s = analyze(&sys, &S, &mut w).unwrap();
    check_bases(&sys, &s, w.bases());
    assert_eq!(s.nullity.jt, 1);
    assert!(s.classes.defective);
    assert_exact_span(
        w.null_jt(),
        &cols(&[&[0.0, 0.0, 0.0, 1.0]]),
        "N(J^T_(1,2,3)) (28.77)",
    );
    // Contact 2 PwoF: its t2 row goes, and the grasp is no longer defective.
    let sys = ex2(1.0, &[0, 1, 2], &[0, 1, 2], &[HF, PwoF]);
    let s = analyze(&sys, &S, &mut w).unwrap();
    check_bases(&sys, &s, w.bases());
    assert_eq!(s.nullity.jt, 0);
    assert!(!s.classes.defective);
}

// ---------------------------------------------------------------- Example 3

/// Example 3 (Fig. 28.15): sphere of radius `l`, one finger, three HF
/// contacts, joints at (-l, -l), (-l, l), (l, l) about z.
fn ex3_grasp(l: f64) -> Grasp<3, 3> {
    let mut g = Grasp::<3, 3>::new(Space::Spatial);
    let contacts = [
        ([-l, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, l, 0.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]),
        ([l, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]),
    ];
    for (point, normal, tangent) in contacts {
        g.push_contact(Contact {
            point,
            normal,
            tangent: Some(tangent),
            model: HF,
            mu: 0.5,
            torsion: 0.0,
        })
        .unwrap();
    }
    let z = [0.0, 0.0, 1.0];
    for (origin, mask) in [
        ([-l, -l, 0.0], 0b111),
        ([-l, l, 0.0], 0b110),
        ([l, l, 0.0], 0b100),
    ] {
        g.push_joint(Joint::revolute(origin, z, mask)).unwrap();
    }
    g
}

/// Table 28.9 and the published bases of Example 3, Part 3.
#[test]
fn example_3_table_28_9_hyperstatic() {
    for l in [1.0, 0.5] {
        let mut sys = Sys::new();
        ex3_grasp(l).system_into(&S, &mut sys).unwrap();
        let mut w = ws();
        let s = analyze(&sys, &S, &mut w).unwrap();
        check_bases(&sys, &s, w.bases());
        assert_eq!(
            s.nullity,
            Nullities {
                j: 0,
                gt: 0,
                g: 3,
                jt: 6,
                g_jt: 1
            },
            "l = {l}"
        );
        assert_eq!(s.rank.g, 6);
        assert_eq!(
            s.classes,
            classes(&["graspable", "defective", "hyperstatic"])
        );
        assert!(!s.properties.control_internal_forces);
        let h = cols(&[&[0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 0.0, -1.0, 0.0]]);
        assert_exact_span(w.null_g_jt(), &h, "N(G) ∩ N(J^T)");
        let e = |k: usize| {
            let mut v = [0.0; 9];
            v[k] = 1.0;
            v
        };
        let c5 = [-2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let c6 = [0.0, 0.0, 0.0, -2.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        let njt = cols(&[&e(8), &e(5), &e(2), &e(1), &c5, &c6]);
        assert_exact_span(w.null_jt(), &njt, "N(J^T)");
        let ng = cols(&[
            &[1.0, 1.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0],
            &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            &[0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 0.0, -1.0, 0.0],
        ]);
        assert_exact_span(w.null_g(), &ng, "N(G)");
    }
}

// ------------------------------------------------------- other statements

/// Three non-collinear HF contacts, or two distinct SF contacts, give
/// rank(G) = 6; Salisbury: three HF contacts, G 6 x 9, dim N(G) = 3.
#[test]
fn full_rank_grasps() {
    let mut g = Grasp::<3, 1>::new(Space::Spatial);
    for (p, n) in [
        ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ([0.0, 1.0, 0.0], [0.0, -1.0, 0.0]),
        ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]),
    ] {
        g.push_contact(Contact::new(p, n, HF)).unwrap();
    }
    let mut sys = Sys::new();
    g.system_into(&S, &mut sys).unwrap();
    let mut w = ws();
    let s = analyze(&sys, &S, &mut w).unwrap();
    assert_eq!((s.l, s.rank.g, s.nullity.g, s.n_q), (9, 6, 3, 0));
    assert!(s.properties.all_wrenches_possible);
    // No hand: J is 9 x 0, everything is an internal hand force.
    assert_eq!(
        (s.rank.j, s.nullity.jt, s.nullity.g_jt, s.rank.gj),
        (0, 9, 3, 0)
    );
    assert!(!s.properties.control_all_wrenches);
    check_bases(&sys, &s, w.bases());

    let mut g = Grasp::<2, 1>::new(Space::Spatial);
    for (p, n) in [
        ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ] {
        g.push_contact(Contact::new(p, n, SF)).unwrap();
    }
    g.system_into(&S, &mut sys).unwrap();
    let s = analyze(&sys, &S, &mut w).unwrap();
    assert_eq!((s.rank.g, s.nullity.g), (6, 2));
    // Two HF contacts cannot resist rotation about their line.
    for c in g.contacts_mut() {
        c.model = HF;
    }
    g.system_into(&S, &mut sys).unwrap();
    let s = analyze(&sys, &S, &mut w).unwrap();
    assert_eq!((s.rank.g, s.nullity.gt), (5, 1));
    assert_exact_span(
        w.null_gt(),
        &cols(&[&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]]),
        "N(G^T)",
    );
}

// ------------------------------------------------------- least-norm solves

#[test]
fn least_norm_solutions_28_24_to_28_27() {
    let sys = ex1(SF, HF);
    let mut w = ws();
    // (28.26): lambda = -G^+ g balances any wrench (rank G = 6) and is
    // orthogonal to the internal forces N(G).
    let wrench = [0.3, -1.0, 2.0, 0.1, 0.5, -0.7];
    let mut lambda = [0.0; 7];
    let r = subspace::contact_force_for_wrench(&sys, &S, &wrench, &mut lambda, &mut w).unwrap();
    assert_eq!((r.rank, r.nullity), (6, 1));
    assert!(r.residual < 1e-13, "{}", r.residual);
    for a in 0..6 {
        let ga: f64 = (0..7).map(|i| sys.g.get(a, i) * lambda[i]).sum();
        assert!((ga + wrench[a]).abs() < 1e-13);
    }
    assert_eq!(w.null_g().cols(), 1);
    let d: f64 = (0..7).map(|i| w.null_g().get(i, 0) * lambda[i]).sum();
    assert!(d.abs() < 1e-13, "not least norm: {d}");

    // (28.27): tau = J^T lambda0 is reproduced; lambda is orthogonal to
    // N(J^T), and lambda0 - lambda lies in N(J^T).
    let lambda0 = [1.0, -0.5, 0.25, 2.0, 0.3, 0.7, -1.1];
    let tau: Vec<f64> = (0..5)
        .map(|k| (0..7).map(|i| sys.j.get(i, k) * lambda0[i]).sum())
        .collect();
    let mut lam = [0.0; 7];
    let r = subspace::contact_force_for_torque(&sys, &S, &tau, &mut lam, &mut w).unwrap();
    assert_eq!((r.rank, r.nullity), (4, 3));
    assert!(r.residual < 1e-13);
    let diff: Vec<f64> = lambda0.iter().zip(&lam).map(|(a, b)| a - b).collect();
    assert!(out_of_span(w.null_jt(), &diff) < 1e-13);
    for c in 0..3 {
        let d: f64 = (0..7).map(|i| w.null_jt().get(i, c) * lam[i]).sum();
        assert!(d.abs() < 1e-13);
    }

    // (28.24): nu_cc = J q0 gives q' with J q' = nu_cc, q0 - q' in N(J).
    let q0 = [0.4, -0.2, 1.0, 0.5, -0.3];
    let nu_cc: Vec<f64> = (0..7)
        .map(|i| (0..5).map(|k| sys.j.get(i, k) * q0[k]).sum())
        .collect();
    let mut q = [0.0; 5];
    let r = subspace::joint_velocity(&sys, &S, &nu_cc, &mut q, &mut w).unwrap();
    assert!(r.residual < 1e-13);
    let diff: Vec<f64> = q0.iter().zip(&q).map(|(a, b)| a - b).collect();
    assert!(out_of_span(w.null_j(), &diff) < 1e-13);

    // (28.25) with an indeterminate grasp (HF, HF): nu + N(G^T) beta.
    let sys = ex1(HF, HF);
    let nu0 = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    let nu_cc: Vec<f64> = (0..6)
        .map(|i| (0..6).map(|a| sys.g.get(a, i) * nu0[a]).sum())
        .collect();
    let mut nu = [0.0; 6];
    let r = subspace::object_twist(&sys, &S, &nu_cc, &mut nu, &mut w).unwrap();
    assert_eq!((r.rank, r.nullity), (5, 1));
    assert!(r.residual < 1e-13);
    let diff: Vec<f64> = nu0.iter().zip(&nu).map(|(a, b)| a - b).collect();
    assert!(out_of_span(w.null_gt(), &diff) < 1e-13);

    // Wrong lengths and non-finite input are errors.
    assert!(matches!(
        subspace::object_twist(&sys, &S, &nu_cc[..5], &mut nu, &mut w),
        Err(Error::Dimension { name: 'b', .. })
    ));
    let mut bad = nu_cc.clone();
    bad[2] = f64::NAN;
    assert!(matches!(
        subspace::object_twist(&sys, &S, &bad, &mut nu, &mut w),
        Err(Error::NonFinite { .. })
    ));
}

// ------------------------------------------------------- capacity, errors

#[test]
fn shipped_capacity_16_soft_fingers_32_joints() {
    use grasp_kernel::caps;
    let mut g = Box::new(caps::Grasp::new(Space::Spatial));
    // 16 SF contacts on a unit sphere, tangents horizontal (orthogonal to n).
    for i in 0..16 {
        let th = 0.4 * i as f64 + 0.1;
        let ph = 0.3 * (i % 5) as f64 - 0.6;
        let p = [ph.cos() * th.cos(), ph.cos() * th.sin(), ph.sin()];
        let n = [-p[0], -p[1], -p[2]];
        let t = [-th.sin(), th.cos(), 0.0];
        g.push_contact(Contact {
            point: p,
            normal: n,
            tangent: Some(t),
            model: SF,
            mu: 0.5,
            torsion: 0.1,
        })
        .unwrap();
    }
    // 32 joints, each moving two or three contacts.
    for j in 0..32u32 {
        let a = 0.7 * j as f64;
        let axis = [a.cos() * 0.6, a.sin() * 0.6, 0.8];
        let origin = [1.5 * a.sin(), 1.5 * a.cos(), 0.1 * j as f64 - 1.0];
        let mask = (1u64 << (j % 16)) | (1u64 << ((j * 7 + 3) % 16)) | (1u64 << ((j * 5 + 1) % 16));
        g.push_joint(Joint::revolute(origin, axis, mask)).unwrap();
    }
    let mut sys = Box::new(caps::System::new());
    g.system_into(&S, &mut sys).unwrap();
    assert_eq!((sys.l(), sys.n_q()), (64, 32));
    let mut w = Box::new(CapsWorkspace::new());
    let s = analyze(&*sys, &S, &mut w).unwrap();
    check_bases(&*sys, &s, w.bases());
    assert_eq!(s.rank.g, 6);
    assert_eq!(s.rank.j, 32);
    assert_eq!(s.nullity.g_jt, 64 - 38);
    assert!(s.classes.hyperstatic);

    // A workspace too small for l^2 is a capacity error, not a panic.
    let mut small = Box::new(SubspaceWorkspace::<2048>::new());
    assert!(matches!(
        analyze(&*sys, &S, &mut small),
        Err(Error::Capacity {
            needed: 4096,
            capacity: 2048,
            ..
        })
    ));
}

#[test]
fn malformed_systems_are_errors() {
    let mut w = ws();
    let mut sys = ex1(HF, HF);
    sys.g.set(2, 3, f64::INFINITY);
    assert_eq!(
        analyze(&sys, &S, &mut w),
        Err(Error::NonFinite {
            place: grasp_kernel::error::Place::Matrix {
                name: 'G',
                row: 2,
                col: 3
            },
            field: grasp_kernel::error::Field::Entry,
        })
    );
    let mut sys = ex1(HF, HF);
    sys.j.reshape(5, 5).unwrap();
    assert!(matches!(
        analyze(&sys, &S, &mut w),
        Err(Error::Dimension {
            name: 'J',
            expected: 6,
            found: 5
        })
    ));
    let bad = Settings {
        rank_tol: -1.0,
        ..S
    };
    assert!(matches!(
        analyze(&ex1(HF, HF), &bad, &mut w),
        Err(Error::BadSetting { name: "rank_tol" })
    ));
}

/// The rank tolerance is the one setting: a looser one sees a nearly
/// dependent column as dependent.
#[test]
fn rank_tolerance_is_honoured() {
    let mut sys = Sys::new();
    let eps = 1e-7;
    sys.from_matrices(
        &grasp_kernel::Matrices {
            space: Space::Planar,
            g: &[
                &[1.0, 0.0, 1.0, 0.0],
                &[0.0, 1.0, 0.0, 1.0],
                &[0.0, 0.0, eps, 0.0],
            ],
            j: &[],
            contacts: &[(HF, 0.0, 0.0), (HF, 0.0, 0.0)],
        },
        &grasp_kernel::Settings::DEFAULT,
    )
    .unwrap();
    let mut w = ws();
    assert_eq!(analyze(&sys, &S, &mut w).unwrap().rank.g, 3);
    let loose = Settings {
        rank_tol: 1e-6,
        ..S
    };
    assert_eq!(analyze(&sys, &loose, &mut w).unwrap().rank.g, 2);
}

// ------------------------------------------------------- random systems

use proptest::prelude::*;

type BigSys = System<16, 256>;

/// Rank by the kernel's rule, from nalgebra's singular values (the oracle).
fn nalgebra_rank(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f64) -> usize {
    if rows == 0 || cols == 0 {
        return 0;
    }
    let sv = nalgebra::DMatrix::from_fn(rows, cols, f).singular_values();
    let smax = sv.iter().copied().fold(0.0, f64::max);
    sv.iter()
        .filter(|&&s| s > S.rank_tol * smax.max(1.0))
        .count()
}

/// `m x n` product of random `m x r` and `r x n` factors, as rows.
fn product_rows(x: &[f64], y: &[f64], m: usize, r: usize, n: usize) -> Vec<Vec<f64>> {
    (0..m)
        .map(|i| {
            (0..n)
                .map(|j| (0..r).map(|k| x[i * r + k] * y[k * n + j]).sum())
                .collect()
        })
        .collect()
}

/// A random planar or spatial system of l PwoF contacts (l_i = 1, so any l
/// works) whose G and J are products of random thin factors, so every rank
/// from 0 up occurs. Returns the system and the factor ranks.
fn random_system() -> impl Strategy<Value = (BigSys, usize, usize)> {
    (any::<bool>(), 1..=12usize, 0..=8usize)
        .prop_flat_map(|(planar, l, n_q)| {
            let n_nu = if planar { 3 } else { 6 };
            (Just((planar, l, n_q)), 0..=n_nu.min(l), 0..=l.min(n_q))
        })
        .prop_flat_map(|((planar, l, n_q), rg, rj)| {
            let n_nu = if planar { 3 } else { 6 };
            let v = |k: usize| prop::collection::vec(-1.0f64..1.0, k);
            (
                Just((planar, l, n_q, rg, rj)),
                v(n_nu * rg),
                v(rg * l),
                v(l * rj),
                v(rj * n_q),
            )
        })
        .prop_map(|((planar, l, n_q, rg, rj), gx, gy, jx, jy)| {
            let n_nu = if planar { 3 } else { 6 };
            let g = product_rows(&gx, &gy, n_nu, rg, l);
            let j = product_rows(&jx, &jy, l, rj, n_q);
            let gref: Vec<&[f64]> = g.iter().map(|r| r.as_slice()).collect();
            let jref: Vec<&[f64]> = if n_q == 0 {
                vec![]
            } else {
                j.iter().map(|r| r.as_slice()).collect()
            };
            let space = if planar {
                Space::Planar
            } else {
                Space::Spatial
            };
            let mut sys = BigSys::new();
            sys.from_matrices(
                &grasp_kernel::Matrices {
                    space,
                    g: &gref,
                    j: &jref,
                    contacts: &vec![(PwoF, 0.0, 0.0); l],
                },
                &grasp_kernel::Settings::DEFAULT,
            )
            .unwrap();
            (sys, rg, rj)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Ranks agree with nalgebra's and with the factor ranks; every basis is
    /// orthonormal and annihilated; the definitions of Tables 28.4–28.5 hold.
    #[test]
    fn random_systems_against_nalgebra((sys, rg, rj) in random_system()) {
        let mut w = ws();
        let s = analyze(&sys, &S, &mut w).unwrap();
        check_bases(&sys, &s, w.bases());
        let (n_nu, l, n_q) = (s.n_nu, s.l, s.n_q);
        let (g, j) = (&sys.g, &sys.j);
        prop_assert_eq!(s.rank.g, rg);
        prop_assert_eq!(s.rank.j, rj);
        prop_assert_eq!(s.rank.g, nalgebra_rank(n_nu, l, |a, b| g.get(a, b)));
        prop_assert_eq!(s.rank.j, nalgebra_rank(l, n_q, |a, b| j.get(a, b)));
        let gj = |a: usize, k: usize| (0..l).map(|b| g.get(a, b) * j.get(b, k)).sum::<f64>();
        prop_assert_eq!(s.rank.gj, nalgebra_rank(n_nu, n_q, gj));
        let stacked = |r: usize, c: usize| if r < n_nu { g.get(r, c) } else { j.get(c, r - n_nu) };
        prop_assert_eq!(s.nullity.g_jt, l - nalgebra_rank(n_nu + n_q, l, stacked));
    }
}
