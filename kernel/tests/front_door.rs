//! The front door: `Analyzer` and `ContactForceSolver` sized by one capacity
//! type, at several capacities (1, 2, 3, 5 contacts and the two presets),
//! each filled to the brim; one configuration validated once; the chapter's
//! Example 1 through both types.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod common;

use grasp_kernel::caps::{self, Capacity, Shipped, Small};
use grasp_kernel::controller::ForceRequest;
use grasp_kernel::error::Item;
use grasp_kernel::force::ForceClosure;
use grasp_kernel::{
    Analyzer, Config, Contact, ContactForceSolver, ContactModel, Error, Grasp, Joint, Resist,
    Settings, Space,
};

grasp_kernel::capacity!(One {
    contacts: 1,
    joints: 3,
    generators: 8
});
grasp_kernel::capacity!(Two {
    contacts: 2,
    joints: 4,
    generators: 8
});
grasp_kernel::capacity!(Three {
    contacts: 3,
    joints: 9,
    generators: 8
});
grasp_kernel::capacity!(Five {
    contacts: 5,
    joints: 15,
    generators: 8
});
grasp_kernel::capacity!(FewJoints {
    contacts: 6,
    joints: 1,
    generators: 4
});

/// A grasp with exactly `C` soft-finger contacts on the unit sphere (the
/// largest l = 4 C) and `Q` joints, each moving one contact: every buffer at
/// its largest.
fn full<const C: usize, const Q: usize>() -> Grasp<C, Q> {
    let mut g = Grasp::new(Space::Spatial);
    for i in 0..C {
        let a = 2.0 * core::f64::consts::PI * i as f64 / C as f64 + 0.3;
        let (c, s) = (a.cos() * 0.8, a.sin() * 0.8);
        let z = if i % 2 == 0 { 0.6 } else { -0.6 };
        let mut k = Contact::new([c, s, z], [-c, -s, -z], ContactModel::SF);
        k.mu = 0.7;
        k.torsion = 0.3;
        g.push_contact(k).unwrap();
    }
    for j in 0..Q {
        let axis = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]][j % 3];
        let origin = [j as f64 * 0.1 - 1.0, -1.5, 0.2 * (j % 3) as f64];
        g.push_joint(Joint::revolute(origin, axis, 1 << (j % C)))
            .unwrap();
    }
    g
}

/// The analyzer's force closure against the stage function's on the same
/// system. The analyzer solves LP2 and LP3 in the coordinates of its
/// null-space bases where that is no larger (`closure::reduced`), the
/// stage function as printed: the same programs, so every verdict, reason
/// and status is the same and d* agrees to rounding (held to 1e-12 (1 +
/// |d|), far inside `closed_tol` = 1e-9); the pivots and the point's
/// violation are the two programs' own.
fn same_verdict(got: &ForceClosure, want: &ForceClosure) {
    let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
        (a, b) => a == b,
    };
    for (a, b) in [(got.lp2, want.lp2), (got.lp3, want.lp3)] {
        assert_eq!(a.map(|o| o.result.status), b.map(|o| o.result.status));
        assert!(
            close(a.and_then(|o| o.d), b.and_then(|o| o.d)),
            "{a:?} vs {b:?}"
        );
    }
    assert!(close(got.d_lp2, want.d_lp2) && close(got.d_lp3, want.d_lp3));
    let outcomes = ForceClosure {
        lp2: want.lp2,
        lp3: want.lp3,
        d_lp2: want.d_lp2,
        d_lp3: want.d_lp3,
        ..*got
    };
    assert_eq!(&outcomes, want);
}

/// Analysis and contact forces at capacity `K`, with the grasp filled to
/// `C` contacts and `Q` joints: no capacity error anywhere, and the verdicts
/// of the stage functions run on the same system.
fn at_capacity<K: Capacity<Grasp<f64> = Grasp<C, Q>>, const C: usize, const Q: usize>() {
    assert_eq!((K::CONTACTS, K::JOINTS), (C, Q));
    let g = full::<C, Q>();
    let mut config = Config::DEFAULT;
    config.cone.generators = K::GENERATORS;
    let mut a: Box<Analyzer<K>> = Box::default();
    a.set_config(config).unwrap();
    let r = *a
        .analyze(&g)
        .unwrap_or_else(|e| panic!("{C} contacts, {Q} joints: {e}"));
    assert_eq!((r.dims.n_c, r.dims.l, r.dims.n_q), (C, 4 * C, Q));
    // Rank-nullity on both sides: a mis-sized buffer that truncated a
    // matrix would break it.
    let s = r.subspaces;
    assert_eq!(s.rank.g + s.nullity.g, 4 * C);
    assert_eq!(s.rank.j + s.nullity.j, Q);
    assert_eq!(s.rank.g + s.nullity.gt, 6);
    // The same system through the stage functions at the shipped capacity.
    let mut sys = Box::new(caps::System::new());
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    // Every buffer alike at the shipped l^2 (CapsWorkspace is sized for at
    // most 32 joints; ManyJoints has 40, and n_q^2 = 1600 <= 64^2).
    let mut sws = Box::new(grasp_kernel::subspace::SubspaceWorkspace::<
        { grasp_kernel::subspace::CAPS_ENTRIES },
    >::new());
    let sub = grasp_kernel::subspace::analyze(&*sys, &Settings::DEFAULT, &mut sws).unwrap();
    assert_eq!(sub, s);
    let mut fws = Box::new(grasp_kernel::force::CapsForceWorkspace::new());
    let fc = grasp_kernel::force::force_closure(
        &*sys,
        &sub,
        &Settings::DEFAULT,
        &config.cone,
        &grasp_kernel::SimplexSettings::DEFAULT,
        &mut fws,
    )
    .unwrap();
    same_verdict(&r.force_closure, &fc);
    // Two soft fingers or more span every wrench: LP2 ran on every face.
    assert_eq!(r.force_closure.lp2.is_some(), C >= 2);
    let mut solver: Box<ContactForceSolver<K>> = Box::default();
    solver.set_config(config).unwrap();
    solver.load(&g).unwrap();
    let f = solver
        .resist(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], 10.0)
        .unwrap();
    assert_eq!((f.lambda().len(), f.tau().len()), (4 * C, Q));
    // The largest program the solver writes: the margin objective (d and
    // the budget row) with a torque limit on every joint (n_nu + faces + 1
    // + n_q rows, l + 1 variables) fits its workspace.
    let tau_max = [1e3; Q];
    let request = ForceRequest {
        tau_max: &tau_max,
        ..ForceRequest::margin(10.0)
    };
    let f = solver
        .forces(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], &request)
        .unwrap_or_else(|e| panic!("{C} contacts, {Q} joints: {e}"));
    assert_eq!((f.lambda().len(), f.tau().len()), (4 * C, Q));
    // One contact more than the capacity is an error naming contacts.
    let mut over = g.clone();
    let k = Contact::new([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], ContactModel::HF);
    assert_eq!(
        over.push_contact(k),
        Err(Error::Capacity {
            item: Item::Contacts,
            needed: C + 1,
            capacity: C
        })
    );
}

#[test]
fn every_buffer_fits_at_every_capacity() {
    at_capacity::<One, 1, 3>();
    at_capacity::<Two, 2, 4>();
    at_capacity::<Three, 3, 9>();
    at_capacity::<Five, 5, 15>();
    at_capacity::<Small, 4, 12>();
    at_capacity::<Shipped, 16, 32>();
}

/// LP3 has more rows than LP2 when joints outnumber faces; with few joints
/// and n_g = 4 the sizes come from LP2. Both fill at their capacity.
#[test]
fn lp3_and_lp2_sizes_both_fit() {
    grasp_kernel::capacity!(ManyJoints {
        contacts: 2,
        joints: 40,
        generators: 3
    });
    at_capacity::<ManyJoints, 2, 40>();
    let g = full::<6, 1>();
    let mut a: Box<Analyzer<FewJoints>> = Box::default();
    let mut c = Config::DEFAULT;
    c.cone.generators = 4;
    a.set_config(c).unwrap();
    a.analyze(&g).unwrap();
    // More generators than the capacity was sized for, on every contact:
    // an error before any work, never a truncated LP.
    c.cone.generators = 8;
    a.set_config(c).unwrap();
    assert_eq!(
        a.analyze(&g).unwrap_err(),
        Error::Capacity {
            item: Item::ConeFaces,
            needed: 6 * 16,
            capacity: 6 * 8
        }
    );
    assert!(a.analysis().is_none(), "a failed analysis leaves no result");
}

/// Example 1, Part 5 (SF at contact 1, HF at contact 2, five joints): the
/// chapter's ranks, nullities, classes and verdicts (chapter-examples.md).
#[test]
fn example_1_through_the_front_door() {
    let g = common::example_1([ContactModel::SF, ContactModel::HF]);
    let mut a: Box<Analyzer<Shipped>> = Box::default();
    let r = a.analyze(&g).unwrap();
    let s = r.subspaces;
    assert_eq!((s.rank.g, s.rank.j, s.rank.gj), (6, 4, 4));
    assert_eq!(
        (
            s.nullity.j,
            s.nullity.gt,
            s.nullity.g,
            s.nullity.jt,
            s.nullity.g_jt
        ),
        (1, 0, 1, 3, 0)
    );
    assert!(s.classes.redundant && s.classes.graspable && s.classes.defective);
    assert!(!s.classes.indeterminate && !s.classes.hyperstatic);
    assert!(!r.form_closure.closed);
    assert_eq!(r.form_closure.rank_gn, 2);
    assert!(r.force_closure.frictional_form_closure && r.force_closure.closed);
    assert_eq!(r.force_closure.d_lp2, r.force_closure.lp2.and_then(|o| o.d));
    // The bases are the analyzer's: N(G) has one column, N(J^T) three.
    assert_eq!(a.bases().null_g().cols(), 1);
    assert_eq!(a.bases().null_jt().cols(), 3);
    assert_eq!(a.system().l(), 7);
}

/// A configuration is validated when it is set; a bad one is refused and the
/// previous one stays.
#[test]
fn config_is_validated_once_when_set() {
    let mut a: Box<Analyzer<Small>> = Box::default();
    let mut bad = Config::DEFAULT;
    bad.tolerances.rank_tol = f64::NAN;
    assert_eq!(
        a.set_config(bad),
        Err(Error::BadSetting { name: "rank_tol" })
    );
    bad = Config::DEFAULT;
    bad.cone.generators = 2;
    assert!(a.set_config(bad).is_err());
    bad = Config::DEFAULT;
    bad.lp.pivot_limit_factor = 0;
    assert!(a.set_config(bad).is_err());
    assert_eq!(*a.config(), Config::DEFAULT);
    let mut s: Box<ContactForceSolver<Small>> = Box::default();
    assert!(s.set_config(bad).is_err());
    assert_eq!(*s.config(), Config::DEFAULT);
}

#[test]
fn solver_states_and_arguments() {
    let mut s: Box<ContactForceSolver<Small>> = Box::default();
    assert_eq!(s.resist(&[0.0; 6], 1.0).unwrap_err(), Error::NotLoaded);
    let g = common::example_1([ContactModel::SF, ContactModel::HF]);
    let mut small = <Small as Capacity>::Grasp::<f64>::new(Space::Spatial);
    for c in g.contacts() {
        small.push_contact(*c).unwrap();
    }
    for j in g.joints() {
        small.push_joint(*j).unwrap();
    }
    s.load(&small).unwrap();
    assert_eq!(
        s.resist(&[0.0; 6], 0.0).unwrap_err(),
        Error::BadArgument { name: "budget" }
    );
    assert!(matches!(
        s.resist(&[0.0; 5], 1.0),
        Err(Error::Dimension { name: 'g', .. })
    ));
    // Example 1 holds a light weight with a budget of 2 (chapter Part 6:
    // frictional form closure with mu = 1).
    let w = [0.0, -0.5, 0.0, 0.0, 0.0, 0.0];
    let f = s.resist(&w, 2.0).unwrap();
    assert_eq!(f.status, Resist::Resisted);
    let (lam, tau, inscribed) = (f.lambda().to_vec(), f.tau().to_vec(), f.margin.unwrap());
    // G lambda = -g, recomputed from the solver's own G.
    let sys = s.system();
    for (a, wa) in w.iter().enumerate() {
        let v: f64 = (0..7).map(|k| sys.g.get(a, k) * lam[k]).sum();
        assert!((v + wa).abs() < 1e-9, "row {a}: {v}");
    }
    for (q, t) in tau.iter().enumerate() {
        let v: f64 = (0..7).map(|k| sys.j.get(k, q) * lam[k]).sum();
        assert!((v - t).abs() < 1e-12);
    }
    // A new configuration rebuilds the faces of the loaded grasp: the
    // circumscribed cone is larger, so the margin can only grow.
    let mut c = Config::DEFAULT;
    c.cone.approximation = grasp_kernel::cone::Approximation::Circumscribed;
    s.set_config(c).unwrap();
    let wider = s.resist(&w, 2.0).unwrap().margin.unwrap();
    assert!(wider > inscribed + 1e-6, "{wider} vs {inscribed}");
}

/// A grasp loaded by its matrices is the grasp loaded by its geometry: the
/// solver given Example 1's G and J (read back from a solver that loaded
/// the geometry) and the same contact models resists the same wrench with
/// the same contact forces, and has nothing loaded before.
#[test]
fn solver_loads_a_grasp_by_its_matrices() {
    let g = common::example_1([ContactModel::SF, ContactModel::HF]);
    let mut by_geometry: Box<ContactForceSolver<Shipped>> = Box::default();
    by_geometry.load(&g).unwrap();
    let sys = by_geometry.system();
    let (l, n_q) = (sys.l(), g.joints().len());
    assert_eq!((l, n_q), (7, 5)); // rank J = 4, nullity 1 (chapter-examples.md)
    let g_rows: Vec<Vec<f64>> = (0..6)
        .map(|a| (0..l).map(|k| sys.g.get(a, k)).collect())
        .collect();
    let j_rows: Vec<Vec<f64>> = (0..l)
        .map(|k| (0..n_q).map(|q| sys.j.get(k, q)).collect())
        .collect();
    let contacts: Vec<(ContactModel, f64, f64)> = g
        .contacts()
        .iter()
        .map(|c| (c.model, c.mu, c.torsion))
        .collect();
    let g_refs: Vec<&[f64]> = g_rows.iter().map(Vec::as_slice).collect();
    let j_refs: Vec<&[f64]> = j_rows.iter().map(Vec::as_slice).collect();

    let mut by_matrices: Box<ContactForceSolver<Shipped>> = Box::default();
    let w = [0.0, -0.5, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(by_matrices.resist(&w, 2.0).unwrap_err(), Error::NotLoaded);
    by_matrices
        .load_matrices(&grasp_kernel::Matrices {
            space: Space::Spatial,
            g: &g_refs,
            j: &j_refs,
            contacts: &contacts,
        })
        .unwrap();
    assert_eq!(by_matrices.system().l(), 7);
    let expected = by_geometry.resist(&w, 2.0).unwrap();
    assert_eq!(expected.status, Resist::Resisted);
    let (lam, tau) = (expected.lambda().to_vec(), expected.tau().to_vec());
    let got = by_matrices.resist(&w, 2.0).unwrap();
    assert_eq!(got.status, Resist::Resisted);
    for (k, (a, b)) in got.lambda().iter().zip(&lam).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "lambda {}: {a} vs {b}",
            k + 1
        );
    }
    assert_eq!(got.tau().len(), n_q);
    for (q, (a, b)) in got.tau().iter().zip(&tau).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "tau {}: {a} vs {b}",
            q + 1
        );
    }

    // An analyzer given the same matrices analyses them, not the system its
    // solver held before (frictionless contacts, l = 2): the geometry's
    // ranks (6, 4, 4), classes and LP2's d*.
    let mut a: Box<Analyzer<Shipped>> = Box::default();
    let from_geometry = *a.analyze(&g).unwrap();
    let mut b: Box<Analyzer<Shipped>> = Box::default();
    let pwof = common::example_1([ContactModel::PwoF, ContactModel::PwoF]);
    b.solver().load(&pwof).unwrap();
    assert_eq!(b.system().l(), 2);
    let from_matrices = *b
        .analyze_matrices(&grasp_kernel::Matrices {
            space: Space::Spatial,
            g: &g_refs,
            j: &j_refs,
            contacts: &contacts,
        })
        .unwrap();
    let (r, s) = (from_matrices.subspaces, from_geometry.subspaces);
    assert_eq!((r.rank.g, r.rank.j, r.rank.gj), (6, 4, 4));
    assert_eq!(r.classes, s.classes);
    let (dm, dg) = (
        from_matrices.force_closure.d_lp2.unwrap(),
        from_geometry.force_closure.d_lp2.unwrap(),
    );
    assert!((dm - dg).abs() <= 1e-12 * (1.0 + dg.abs()), "{dm} vs {dg}");
    assert_eq!(b.solver().resist(&w, 2.0).unwrap_err(), Error::NotLoaded);
}

/// Example 1 (16-contact capacity grasp) copied into the Small capacity.
fn small_example_1(models: [ContactModel; 2]) -> <Small as Capacity>::Grasp<f64> {
    let g = common::example_1(models);
    let mut small = <Small as Capacity>::Grasp::<f64>::new(Space::Spatial);
    for c in g.contacts() {
        small.push_contact(*c).unwrap();
    }
    for j in g.joints() {
        small.push_joint(*j).unwrap();
    }
    small
}

/// The analyzer's own solver (`Analyzer::solver`) borrows the analyzer's
/// system and force workspace: an analysis unloads it, a load makes it the
/// solver it would be on its own (the same forces, cold and warm, as a
/// stand-alone `ContactForceSolver`), and its cycles leave the analyses
/// unchanged.
#[test]
fn the_analyzers_solver_shares_its_buffers_and_an_analysis_unloads_it() {
    let sf_hf = small_example_1([ContactModel::SF, ContactModel::HF]);
    // Another grasp for the analysis in between: frictionless contacts
    // (l = 2, other faces), so a solver left running on the analysis'
    // system or faces would answer for the wrong program.
    let pwof = small_example_1([ContactModel::PwoF, ContactModel::PwoF]);
    let w = [0.0, -0.5, 0.0, 0.0, 0.0, 0.0];
    let grip = ForceRequest {
        safety: 1.5,
        ..ForceRequest::GRIP
    };

    let mut alone: Box<ContactForceSolver<Small>> = Box::default();
    alone.load(&sf_hf).unwrap();
    let margin = alone.resist(&w, 2.0).unwrap();
    let (margin_lambda, margin_d) = (margin.lambda().to_vec(), margin.margin.unwrap());
    let cold = alone.forces(&w, &grip).unwrap().lambda().to_vec();
    let w2 = [0.1, -0.5, 0.05, 0.0, 0.0, 0.0];
    let warm = alone.forces(&w2, &grip).unwrap();
    assert!(warm.warm);
    let warm = warm.lambda().to_vec();

    let mut a: Box<Analyzer<Small>> = Box::default();
    let mut fresh: Box<Analyzer<Small>> = Box::default();
    let first = *a.analyze(&sf_hf).unwrap();
    assert_eq!(first, *fresh.analyze(&sf_hf).unwrap());
    assert_eq!(a.solver().resist(&w, 2.0).unwrap_err(), Error::NotLoaded);

    a.solver().load(&sf_hf).unwrap();
    let f = a.solver().resist(&w, 2.0).unwrap();
    assert_eq!(
        (f.lambda(), f.margin.unwrap()),
        (&margin_lambda[..], margin_d)
    );
    assert_eq!(a.solver().forces(&w, &grip).unwrap().lambda(), &cold[..]);

    // An analysis of another grasp between two cycles: the solver is
    // unloaded, and the analysis is what a fresh analyzer reports.
    let other = *a.analyze(&pwof).unwrap();
    assert_eq!(other, *fresh.analyze(&pwof).unwrap());
    assert_eq!(a.system().l(), 2);
    assert_eq!(a.solver().forces(&w2, &grip).unwrap_err(), Error::NotLoaded);
    // Loaded again, it starts warm from the basis it kept (the stand-alone
    // solver's second cycle) and gives that cycle's forces.
    a.solver().load(&sf_hf).unwrap();
    assert_eq!(a.system().l(), 7);
    let f = a.solver().forces(&w2, &grip).unwrap();
    assert!(f.warm);
    assert_eq!(f.lambda(), &warm[..]);
    // And the solver's cycles leave the next analysis as it was.
    assert_eq!(*a.analyze(&sf_hf).unwrap(), first);
}
