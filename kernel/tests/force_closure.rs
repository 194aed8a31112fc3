//! Force closure: Example 1 Part 6, Fig. 28.13, Example 2 with friction,
//! the contact-force solve and LP2's properties (LP2 against the
//! independent oracles: lp2_oracle.rs).
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]

mod common;
mod oracle;

use common::*;
use grasp_kernel::Resist;
use grasp_kernel::cone::{self, Approximation, ConeSettings};
use grasp_kernel::force::{self, CapsForceWorkspace, NotForceClosed};
use grasp_kernel::simplex::SimplexSettings;
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::{ContactModel, Mat, Settings, Space, System};
use oracle::{contact, sphere_grasp};
use proptest::prelude::*;

type Sys = System<16, 3072>;
const S: Settings = Settings::DEFAULT;
const LP: SimplexSettings = SimplexSettings::DEFAULT;

fn example_1_part_6(mu1: f64, mu2: f64) -> Box<Sys> {
    let mut g = example_1([ContactModel::SF, ContactModel::HF]);
    g.contacts_mut()[0].mu = mu1;
    g.contacts_mut()[1].mu = mu2;
    let mut sys = Box::new(Sys::new());
    g.system_into(&S, &mut sys).unwrap();
    sys
}

fn closure(sys: &Sys, c: &ConeSettings) -> force::ForceClosure {
    let mut sws = Box::new(CapsWorkspace::new());
    let sub = subspace::analyze(sys, &S, &mut sws).unwrap();
    let mut fws = Box::new(CapsForceWorkspace::new());
    force::force_closure(sys, &sub, &S, c, &LP, &mut fws).unwrap()
}

#[test]
fn example_1_part_6_threshold_is_0_75() {
    let c = ConeSettings::DEFAULT;
    let yes = closure(&example_1_part_6(0.76, 0.76), &c);
    assert!(yes.closed && yes.frictional_form_closure, "{yes:?}");
    assert!(yes.internal_forces_controllable);
    assert!(yes.lp2.unwrap().d.unwrap() > 1e-3);
    for (m1, m2) in [(0.74, 0.76), (0.76, 0.74), (0.74, 0.74)] {
        let no = closure(&example_1_part_6(m1, m2), &c);
        assert!(
            !no.closed && !no.frictional_form_closure,
            "{m1} {m2}: {no:?}"
        );
        assert_eq!(no.reason, Some(NotForceClosed::NoFrictionalFormClosure));
        assert!(no.lp2.unwrap().d.unwrap().abs() < 1e-9);
    }
}

/// Fig. 28.13: mu_2 = 2.0, mu_1 from 0 to 3: d* = 0 below 0.75, positive
/// above, non-decreasing, constant from mu_1 = mu_2 on.
#[test]
fn figure_28_13_sweep() {
    let c = ConeSettings::DEFAULT;
    let mut last = 0.0;
    let mut at_2 = None;
    for k in 0..=60 {
        let mu1 = 3.0 * k as f64 / 60.0;
        let mut ws = Box::new(CapsForceWorkspace::new());
        let d = force::lp2(&*example_1_part_6(mu1, 2.0), &c, &LP, &mut ws)
            .unwrap()
            .d
            .unwrap();
        if mu1 < 0.75 - 1e-12 {
            assert!(d.abs() < 1e-9, "mu1 = {mu1}: d = {d}");
        } else if mu1 > 0.75 + 1e-12 {
            assert!(d > 1e-6, "mu1 = {mu1}: d = {d}");
        }
        assert!(d >= last - 1e-9, "non-decreasing at mu1 = {mu1}");
        if (mu1 - 2.0).abs() < 1e-12 {
            at_2 = Some(d);
        }
        if mu1 > 2.0 {
            assert!(
                (d - at_2.unwrap()).abs() < 1e-9,
                "constant from 2.0: {mu1} {d}"
            );
        }
        last = d;
    }
}

/// Example 2 with friction: contact 1 slides unless mu_1 exceeds
/// ft_1 / fn_1 of the internal force in N(G) (chapter-examples.md):
/// 0.75 with l6 = 0.975, 0.76 with l6 = 1.0.
#[test]
fn example_2_friction_threshold() {
    let (l1, l2, l3, l4, l5, l7, l8) = (2.7, 1.0, 1.7, 1.0, 1.0, 1.3, 1.5);
    for (l6, lo, hi) in [(0.975, 0.745, 0.755), (1.0, 0.755, 0.765)] {
        let g: [&[f64]; 3] = [
            &[-0.8, -0.6, 1.0, 0.0],
            &[0.6, -0.8, 0.0, 1.0],
            &[l6, -l7, 0.0, -l8],
        ];
        let jt = [
            [0.8 * l1, 0.6 * l1, 0.0, 0.0],
            [-0.6 * l2, 0.8 * l2, 0.0, 0.0],
            [0.0, 0.0, -l1, 0.0],
            [0.0, 0.0, -l3, 0.0],
            [0.0, 0.0, -l3, l5],
            [0.0, 0.0, -l3 + l4, l5],
            [0.0, 0.0, -l3 + l4, 0.0],
        ];
        let j: Vec<Vec<f64>> = (0..4)
            .map(|r| jt.iter().map(|row| row[r]).collect())
            .collect();
        let jr: Vec<&[f64]> = j.iter().map(|r| r.as_slice()).collect();
        for (mu1, expect) in [(lo, false), (hi, true)] {
            let mut sys = Box::new(Sys::new());
            sys.from_matrices(
                &grasp_kernel::Matrices {
                    space: Space::Planar,
                    g: &g,
                    j: &jr,
                    contacts: &[(ContactModel::HF, mu1, 0.0), (ContactModel::HF, 1.0, 0.0)],
                },
                &grasp_kernel::Settings::DEFAULT,
            )
            .unwrap();
            let fc = closure(&sys, &ConeSettings::DEFAULT);
            assert_eq!(
                fc.frictional_form_closure, expect,
                "l6 = {l6}, mu1 = {mu1}: {fc:?}"
            );
            assert_eq!(fc.closed, expect);
        }
    }
}

#[test]
fn hyperstatic_grasp_is_not_force_closed() {
    let mut g = example_3();
    for c in g.contacts_mut() {
        c.mu = 1.0;
    }
    let mut sys = Box::new(Sys::new());
    g.system_into(&S, &mut sys).unwrap();
    let fc = closure(&sys, &ConeSettings::DEFAULT);
    assert!(fc.frictional_form_closure);
    assert!(!fc.closed);
    assert_eq!(
        fc.reason,
        Some(NotForceClosed::UncontrollableInternalForces { dim: 1 })
    );
    // The hyperstatic force (0, 1, 0, 2, 0, 0, 0, -1, 0) has zero normal
    // components at contacts 1 and 3, so LP3 finds no positive one: d* = 0.
    // N(G) ∩ N(J^T) != 0, so LP3 is solved, not skipped.
    assert!(!fc.lp3_skipped);
    assert!(fc.lp3.unwrap().d.unwrap().abs() < 1e-9);
}

/// Example 1 (mu = 0.76 on both contacts) is force closed with
/// N(G) ∩ N(J^T) = 0 (Table 28.8): LP3 is skipped and its d* = 0 reported,
/// which is what LP3 itself returns when solved.
#[test]
fn lp3_is_skipped_when_internal_forces_are_controllable() {
    let sys = example_1_part_6(0.76, 0.76);
    let fc = closure(&sys, &ConeSettings::DEFAULT);
    assert!(fc.closed && fc.internal_forces_controllable);
    assert!(fc.lp3_skipped && fc.lp3.is_none());
    assert_eq!(fc.d_lp3, Some(0.0));
    let mut fws = Box::new(CapsForceWorkspace::new());
    let solved = force::lp3(&*sys, &LP, &mut fws).unwrap().d.unwrap();
    assert!(solved.abs() < 1e-12, "LP3 solved: d* = {solved}");
}

#[test]
fn contact_forces_resist_gravity() {
    let sys = example_1_part_6(1.0, 1.0);
    let g = [0.0, -9.81 * 0.1, 0.0, 0.0, 0.0, 0.0];
    let c = ConeSettings::DEFAULT;
    let r = common::resist(&*sys, &g, 10.0, &common::config(&S, &c, &LP)).unwrap();
    assert_eq!(r.status, Resist::Resisted);
    check_forces(&sys, &g, &r.lambda, &r.tau, &c);
    // A wrench far beyond what a normal-force budget of 1 can balance (the
    // cones bound every force component by (1 + mu) times the budget).
    let big = [0.0, 0.0, 1e3, 0.0, 0.0, 0.0];
    let r = common::resist(&*sys, &big, 1.0, &common::config(&S, &c, &LP)).unwrap();
    assert_eq!(r.status, Resist::CannotResist);
    // Bad input is an error, not a status.
    assert!(common::resist(&*sys, &g[..5], 1.0, &common::config(&S, &c, &LP)).is_err());
    assert!(common::resist(&*sys, &[f64::NAN; 6], 1.0, &common::config(&S, &c, &LP)).is_err());
    assert!(common::resist(&*sys, &g, 0.0, &common::config(&S, &c, &LP)).is_err());
}

/// G lambda = -g to 1e-9, F lambda >= 0, tau = J^T lambda: recomputed here.
fn check_forces(sys: &Sys, g: &[f64], lambda: &[f64], tau: &[f64], c: &ConeSettings) {
    for a in 0..sys.n_nu() {
        let w: f64 = (0..sys.l()).map(|k| sys.g.get(a, k) * lambda[k]).sum();
        assert!((w + g[a]).abs() < 1e-9, "row {a}: {w} vs {}", -g[a]);
    }
    let mut f = Mat::<8192>::new();
    cone::friction_constraints(sys, c, &mut f).unwrap();
    for r in 0..f.rows() {
        let v: f64 = (0..sys.l()).map(|k| f.get(r, k) * lambda[k]).sum();
        assert!(v >= -1e-9, "face {r}: {v}");
    }
    for q in 0..sys.n_q() {
        let t: f64 = (0..sys.l()).map(|k| sys.j.get(k, q) * lambda[k]).sum();
        assert!((t - tau[q]).abs() < 1e-12);
    }
}

fn lp2_d(sys: &Sys, c: &ConeSettings) -> f64 {
    let mut ws = Box::new(CapsForceWorkspace::new());
    let o = force::lp2(sys, c, &LP, &mut ws).unwrap();
    o.d.unwrap_or_else(|| panic!("LP2 not verified: {o:?}"))
}

const INSCRIBED: ConeSettings = ConeSettings::DEFAULT;
const CIRCUMSCRIBED: ConeSettings = ConeSettings {
    approximation: Approximation::Circumscribed,
    ..ConeSettings::DEFAULT
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Form closure implies frictional form closure for the same contacts
    /// with any mu > 0: a strictly positive lambda_n in N(G_n) is an interior
    /// point of every friction cone with zero tangential force. Planar
    /// grasps of four to six contacts; the form-closed ones are kept.
    #[test]
    fn form_closure_implies_frictional_form_closure(
        contacts in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64, 0.0..core::f64::consts::TAU), 4..7),
        mu in 0.01..2.0f64,
    ) {
        use grasp_kernel::closure::{self, Lp1Variant, Lp1Workspace};
        let build = |model: ContactModel| {
            let mut g = G16::new(Space::Planar);
            for &(x, y, th) in &contacts {
                let mut k = grasp_kernel::Contact::new([x, y, 0.0], [th.cos(), th.sin(), 0.0], model);
                k.mu = mu;
                g.push_contact(k).unwrap();
            }
            let mut sys = Box::new(Sys::new());
            g.system_into(&S, &mut sys).unwrap();
            sys
        };
        let frictionless = build(ContactModel::PwoF);
        let mut ws = Box::new(Lp1Workspace::new());
        let fc = closure::form_closure(&*frictionless, None, Lp1Variant::Standard, &S, &LP, &mut ws).unwrap();
        prop_assume!(fc.closed);
        let d = lp2_d(&build(ContactModel::HF), &INSCRIBED);
        prop_assert!(d > S.closed_tol, "form closed (LP1 d* = {:?}) but LP2 d* = {d}", fc.d);
    }

    /// The circumscribed cone contains the inscribed one, so a grasp that is
    /// frictionally form closed with the inscribed cone is with the
    /// circumscribed one.
    #[test]
    fn inscribed_closure_implies_circumscribed(contacts in prop::collection::vec(contact(), 2..6)) {
        let sys = sphere_grasp(&contacts);
        let inner = lp2_d(&sys, &INSCRIBED);
        let outer = lp2_d(&sys, &CIRCUMSCRIBED);
        if inner > S.closed_tol {
            prop_assert!(outer > S.closed_tol, "inscribed d* = {inner}, circumscribed d* = {outer}");
        }
    }

    /// The controller's lambda satisfies G lambda = -g to 1e-9 and
    /// F lambda >= 0 whenever it reports Resisted; and it finds forces
    /// whenever they provably exist within the budget. With frictional form
    /// closure, lambda_int from LP2 (margin d > 0, e lambda_int <= n_c) and
    /// lambda_p = -G^+ g (G lambda_p = -g), lambda = lambda_p + t lambda_int
    /// with t = budget / (2 n_c) balances g and has face slack at least
    /// t d - max_r |F_r| |lambda_p|, and normal sum at most
    /// budget / 2 + sqrt(n_c) |lambda_p|. When both bounds show it feasible
    /// with margin >= 0, the solve must say Resisted.
    #[test]
    fn contact_forces_balance_and_stay_in_the_cones(
        contacts in prop::collection::vec(contact(), 2..6),
        g in prop::collection::vec(-2.0..2.0f64, 6),
    ) {
        use grasp_kernel::subspace::contact_force_for_wrench;
        let sys = sphere_grasp(&contacts);
        let fc = closure(&sys, &INSCRIBED);
        let d_int = fc.lp2.and_then(|o| o.d).unwrap_or(0.0);
        let budget = 1e4;
        let r = common::resist(&*sys, &g, budget, &common::config(&S, &INSCRIBED, &LP)).unwrap();
        let lambda = &r.lambda;
        if r.status == Resist::Resisted {
            check_forces(&sys, &g, lambda, &r.tau, &INSCRIBED);
            let normals: f64 = sys.blocks().iter().map(|b| lambda[b.offset]).sum();
            prop_assert!(normals <= budget * (1.0 + 1e-9));
        }
        if fc.frictional_form_closure {
            let mut sws = Box::new(CapsWorkspace::new());
            let mut lp = vec![0.0; sys.l()];
            let ln = contact_force_for_wrench(&*sys, &S, &g, &mut lp, &mut sws).unwrap();
            prop_assume!(ln.residual < 1e-9);
            let norm_p = lp.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut f = Mat::<8192>::new();
            cone::friction_constraints(&*sys, &INSCRIBED, &mut f).unwrap();
            let fmax = (0..f.rows())
                .map(|i| f.row(i).iter().map(|x| x * x).sum::<f64>().sqrt())
                .fold(0.0, f64::max);
            let n_c = sys.n_c() as f64;
            let t = budget / (2.0 * n_c);
            let provable = t * d_int > fmax * norm_p * (1.0 + 1e-6)
                && n_c.sqrt() * norm_p <= budget / 2.0;
            if provable {
                prop_assert_eq!(r.status, Resist::Resisted);
            }
        }
    }
}

/// Step 1 of the Approximate Force Closure Test: two frictionless contacts
/// give G two columns, rank(G) = 2 < n_nu = 6, so LP2 is never solved and
/// the reason says so.
#[test]
fn a_rank_deficient_grasp_stops_before_lp2() {
    let g = example_1([ContactModel::PwoF, ContactModel::PwoF]);
    let mut sys = Box::new(Sys::new());
    g.system_into(&S, &mut sys).unwrap();
    let r = closure(&sys, &ConeSettings::DEFAULT);
    assert_eq!(r.rank_g, 2);
    assert_eq!(
        r.reason,
        Some(NotForceClosed::RankDeficient { rank: 2, n_nu: 6 })
    );
    assert!(r.lp2.is_none() && r.d_lp2.is_none() && !r.closed && !r.frictional_form_closure);
}

/// The subspace result must be of the same system: one with other
/// contacts (l differs, n_nu and n_q agree) or without the joints (n_q
/// differs, n_nu and l agree) is a dimension error, not a verdict.
#[test]
fn subspaces_of_another_system_are_refused() {
    let mut sws = Box::new(CapsWorkspace::new());
    let mut fws = Box::new(CapsForceWorkspace::new());
    let sys = example_1_part_6(1.0, 1.0);
    let sub = subspace::analyze(&*sys, &S, &mut sws).unwrap();
    let pwof = example_1([ContactModel::PwoF, ContactModel::PwoF]);
    let mut bare = example_1([ContactModel::SF, ContactModel::HF]);
    let contacts: Vec<_> = bare.contacts().to_vec();
    bare = grasp_kernel::Grasp::new(Space::Spatial);
    for c in contacts {
        bare.push_contact(c).unwrap();
    }
    for other in [pwof, bare] {
        let mut o = Box::new(Sys::new());
        other.system_into(&S, &mut o).unwrap();
        assert!(o.l() != sys.l() || o.n_q() != sys.n_q());
        let e = force::force_closure(&*o, &sub, &S, &ConeSettings::DEFAULT, &LP, &mut fws);
        assert!(
            matches!(e, Err(grasp_kernel::Error::Dimension { .. })),
            "{e:?}"
        );
    }
}
