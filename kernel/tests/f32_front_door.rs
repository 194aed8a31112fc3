//! The front-door types in single precision: `Analyzer<K, f32>` and
//! `ContactForceSolver<K, f32>` on Example 1 of the chapter, against the
//! `f64` kernel (the reference) and the chapter's published values.

use grasp_kernel::{
    Analyzer, Config, Contact, ContactForceSolver, ContactModel, Joint, Real, Resist, Space, caps,
};

/// Example 1, Part 5 (SF at contact 1, HF at contact 2, mu = 1, five
/// joints), in the scalar `R`: the inputs are the f64 values rounded.
#[allow(clippy::unwrap_used)] // a test helper: a failure is the test failing
fn example_1<R: Real>() -> caps::GraspOf<caps::Small, R> {
    let r = R::from_f64;
    let mut grasp = caps::GraspOf::<caps::Small, R>::new(Space::Spatial);
    for (c, s, model) in [
        (-0.8, -0.6, ContactModel::SF),
        (0.8, -0.6, ContactModel::HF),
    ] {
        let mut k = Contact::new([r(c), r(s), r(0.0)], [r(-c), r(-s), r(0.0)], model);
        k.tangent = Some([r(s), r(-c), r(0.0)]);
        k.mu = r(1.0);
        k.torsion = r(0.5);
        grasp.push_contact(k).unwrap();
    }
    let z = [r(0.0), r(0.0), r(1.0)];
    let joints = [
        ([-0.6, -1.7, 0.0], None, 0b01),
        ([0.1, -1.8, 0.0], None, 0b01),
        ([1.3, -1.6, 0.0], Some([0.6, 0.8, 0.0]), 0b10),
        ([1.3, -1.6, 0.0], Some([0.98994949, 0.14142136, 0.0]), 0b10),
        ([1.44, -1.08, 0.0], None, 0b10),
    ];
    for (o, axis, mask) in joints {
        let axis = axis.map_or(z, |a: [f64; 3]| a.map(r));
        grasp
            .push_joint(Joint::revolute(o.map(r), axis, mask))
            .unwrap();
    }
    grasp
}

#[test]
fn f32_analyzer_gives_the_f64_answers_on_example_1() {
    let mut a64 = Box::new(Analyzer::<caps::Small>::new());
    let mut a32 = Box::new(Analyzer::<caps::Small, f32>::new());
    assert_eq!(*a32.config(), Config::F32);
    assert_eq!(*a64.config(), Config::DEFAULT);
    a64.set_exact(true);
    a32.set_exact(true);
    let r64 = *a64.analyze(&example_1::<f64>()).unwrap();
    let r32 = *a32.analyze(&example_1::<f32>()).unwrap();
    // The chapter's ranks (28.49-28.50) and Part 6's verdicts.
    assert_eq!(
        (
            r64.subspaces.rank.g,
            r64.subspaces.rank.j,
            r64.subspaces.rank.gj
        ),
        (6, 4, 4)
    );
    // Everything but the sweep count (f32 converges in fewer sweeps).
    let (s32, s64) = (r32.subspaces, r64.subspaces);
    assert_eq!((s32.rank, s32.nullity), (s64.rank, s64.nullity));
    assert_eq!((s32.classes, s32.properties), (s64.classes, s64.properties));
    assert!(s32.converged && s64.converged);
    assert_eq!(r32.form_closure.closed, r64.form_closure.closed);
    assert_eq!(r32.form_closure.rank_gn, r64.form_closure.rank_gn);
    let (f32c, f64c) = (r32.force_closure, r64.force_closure);
    assert_eq!(f32c.frictional_form_closure, f64c.frictional_form_closure);
    assert_eq!(f32c.closed, f64c.closed);
    let (d32, d64) = (f32c.d_lp2.unwrap(), f64c.d_lp2.unwrap());
    // The LP2 optimum agrees to the f32 simplex's tolerances (2^7 eps,
    // certified to 10 (abs + rel) = 3.1e-4 relative).
    assert!(
        (d32 - d64).abs() <= 3.1e-4 * (1.0 + d64.abs()),
        "{d32} vs {d64}"
    );
    assert_eq!(
        r32.exact.map(|e| e.force_closure),
        r64.exact.map(|e| e.force_closure)
    );
    // The bases have the f64 dimensions.
    assert_eq!(a32.bases().null_g().cols(), a64.bases().null_g().cols());
    assert_eq!(a32.bases().null_j().cols(), a64.bases().null_j().cols());
}

#[test]
fn f32_solver_resists_as_the_f64_one() {
    let mut s64 = Box::new(ContactForceSolver::<caps::Small>::new());
    let mut s32 = Box::new(ContactForceSolver::<caps::Small, f32>::new());
    s64.load(&example_1::<f64>()).unwrap();
    s32.load(&example_1::<f32>()).unwrap();
    let g64 = [0.0, -0.5, 0.0, 0.0, 0.0, 0.0];
    let g32 = g64.map(|x| x as f32);
    let f64r = s64.resist(&g64, 2.0).unwrap();
    let (st64, m64, l64) = (f64r.status, f64r.margin.unwrap(), f64r.lambda().to_vec());
    let f32r = s32.resist(&g32, 2.0).unwrap();
    assert_eq!(st64, Resist::Resisted);
    assert_eq!(f32r.status, st64);
    let m32 = f32r.margin.unwrap();
    assert!(
        (m32 - m64).abs() <= 3.1e-4 * (1.0 + m64.abs()),
        "{m32} vs {m64}"
    );
    assert_eq!(f32r.lambda().len(), l64.len());
    // tau = J^T lambda in f32 is J^T of its own lambda.
    assert_eq!(f32r.tau().len(), 5);
    let grip = s32
        .forces(&g32, &grasp_kernel::controller::ForceRequest::GRIP)
        .unwrap();
    assert_eq!(grip.status, Resist::Resisted);
}

/// Certification in f32 is the f64 one: an optimum whose point fails a
/// check is never a verdict. With the tolerances set below f32's rounding
/// of the rows (feasibility 1e-12, so the independent check's 10 (abs +
/// rel) = 2e-11, while an f32 row activity is rounded to about 1e-7), no
/// f32 optimum of LP2 can be certified: the simplex's own certification
/// refuses it (`Numerical`) or the independent check does (`Inaccurate`),
/// and the analysis reports that, with no d* and no closure.
#[test]
fn an_uncertified_f32_optimum_is_never_a_verdict() {
    let mut a32 = Box::new(Analyzer::<caps::Small, f32>::new());
    let mut config = Config::F32;
    config.lp.feasibility_abs = 1e-12;
    config.lp.feasibility_rel = 1e-12;
    a32.set_config(config).unwrap();
    let r = *a32.analyze(&example_1::<f32>()).unwrap();
    let lp2 = r.force_closure.lp2.expect("rank(G) = 6: LP2 is solved");
    use grasp_kernel::Status;
    use grasp_kernel::force::NotForceClosed;
    match lp2.result.status {
        Status::Optimal => {
            assert!(lp2.violation > grasp_kernel::lp::verify::tolerance(&config.lp));
            assert!(lp2.inaccurate());
            assert!(matches!(
                r.force_closure.reason,
                Some(NotForceClosed::Inaccurate { .. })
            ));
        }
        s => {
            assert_eq!(s, Status::Numerical);
            assert_eq!(
                r.force_closure.reason,
                Some(NotForceClosed::Solver(Status::Numerical))
            );
        }
    }
    assert_eq!(r.force_closure.d_lp2, None);
    assert!(!r.force_closure.frictional_form_closure && !r.force_closure.closed);
    // With the f32 defaults the same program is certified and decided.
    let mut a32 = Box::new(Analyzer::<caps::Small, f32>::new());
    let r = *a32.analyze(&example_1::<f32>()).unwrap();
    assert!(r.force_closure.lp2.is_some_and(|o| !o.inaccurate()));
    assert!(r.force_closure.frictional_form_closure);
}

/// A verdict inside the f32 band stays flagged whatever LP3 finds: two
/// opposed planar hard fingers with no hand (N(G) ∩ N(J^T) = N(G) != 0, so
/// LP3 is solved) and the mu that puts LP2's exact d* = mu / sqrt(1 + mu^2)
/// at 4 `closed_tol` (inside (closed_tol / 16, 16 closed_tol]): frictional
/// form closure, not force closure, and the analysis is marginal.
#[test]
fn an_lp2_verdict_in_the_band_stays_marginal_after_lp3() {
    let tol = Config::F32.tolerances.closed_tol;
    let d = 4.0 * tol;
    let mu = (d / (1.0 - d * d).sqrt()) as f32;
    let mut g = caps::GraspOf::<caps::Small, f32>::new(Space::Planar);
    for (p, n) in [
        ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
    ] {
        let mut k = Contact::new(p, n, ContactModel::HF);
        k.mu = mu;
        g.push_contact(k).unwrap();
    }
    let mut a = Box::new(Analyzer::<caps::Small, f32>::new());
    let r = *a.analyze(&g).unwrap();
    let fc = r.force_closure;
    assert!(
        fc.frictional_form_closure && !fc.closed && !fc.lp3_skipped,
        "{fc:?}"
    );
    let d_lp2 = fc.d_lp2.unwrap();
    assert!((d_lp2 - d).abs() <= 1e-2 * d, "d* {d_lp2} vs {d}");
    assert!(fc.marginal && r.marginal(), "{fc:?}");
}

/// An LP1 verdict inside the f32 band is flagged: the four frictionless
/// contacts of `thresholds.rs`'s `lp1_grasp` (left (-1, 0) and right
/// (1, eps) along x, bottom (0, -1) and top (1, 1) along y), whose exact
/// LP1 d* is 2 eps / (1 + eps), with eps putting d* at 4 `closed_tol`:
/// form closed, d* within 1 % of 4 `closed_tol`, marginal, while the rank
/// decision itself is clear (rank(G_n) = 3 and not marginal at that eps:
/// the flag is LP1's).
#[test]
fn an_lp1_verdict_in_the_band_is_marginal() {
    let tol = Config::F32.tolerances.closed_tol;
    let d = 4.0 * tol;
    let eps = (d / (2.0 - d)) as f32;
    let mut g = caps::GraspOf::<caps::Small, f32>::new(Space::Planar);
    for (p, n) in [
        ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ([1.0, eps, 0.0], [-1.0, 0.0, 0.0]),
        ([0.0, -1.0, 0.0], [0.0, 1.0, 0.0]),
        ([1.0, 1.0, 0.0], [0.0, -1.0, 0.0]),
    ] {
        g.push_contact(Contact::new(p, n, ContactModel::PwoF))
            .unwrap();
    }
    let mut a = Box::new(Analyzer::<caps::Small, f32>::new());
    let r = *a.analyze(&g).unwrap();
    let fc = r.form_closure;
    assert!(fc.closed && fc.rank_gn == 3, "{fc:?}");
    let d_lp1 = fc.d.unwrap();
    assert!((d_lp1 - d).abs() <= 1e-2 * d, "d* {d_lp1} vs {d}");
    assert!(fc.marginal && r.marginal(), "{fc:?}");
}
