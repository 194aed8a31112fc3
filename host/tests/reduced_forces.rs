//! Cold contact-force cycles solve their program in the coordinates of
//! N(G) (`lambda = lambda_p + N y`, the kernel's `controller::reduced`);
//! warm cycles solve it as printed. They are the same program, so over
//! seeded random grasps, wrenches and requests (both objectives, a safety
//! factor, normal-force bounds, joint-torque limits) a cold solver and a
//! warm one whose basis is forgotten before every cycle must give the same
//! status and the same optimum (margin or grip) to 1e-9 (1 + |x|); each
//! point is verified against the printed rows to the simplex's feasibility
//! tolerance (1e-9 relative), and a reduced program built wrong (a face
//! row's right-hand side, the safety factor, a bound or torque row, the
//! map back to lambda) moves the optimum or fails that verification by far
//! more. The cold solver must also have used the null space on most of
//! the cycles (else this compares the printed program with itself).
//!
//! lambda itself is compared only through what is unique: G lambda = -g,
//! tau = J^T lambda and the optimum (where the optimum is not unique the
//! two programs may end at different optimal lambdas).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use grasp_host::random::random_grasp;
use grasp_kernel::controller::{ForceRequest, Objective};
use grasp_kernel::{ContactForceSolver, ContactModel, Resist, caps};

/// Grasps per family, wrenches per grasp.
const GRASPS: u64 = 60;
const WRENCHES: usize = 3;

/// A deterministic wrench of magnitude about 1 for (seed, w).
fn wrench(seed: u64, w: usize) -> [f64; 6] {
    let mut g = [0.0; 6];
    for (i, x) in g.iter_mut().enumerate() {
        let h = (seed * 131 + w as u64 * 17 + i as u64 * 7) % 97;
        *x = (h as f64 / 48.5 - 1.0) * if i < 3 { 1.0 } else { 0.3 };
    }
    g
}

/// What both solvers must agree on.
fn close(what: &str, a: Option<f64>, b: Option<f64>) {
    match (a, b) {
        (Some(a), Some(b)) => assert!(
            (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
            "{what}: {a} vs {b}"
        ),
        (a, b) => assert_eq!(a.is_some(), b.is_some(), "{what}: {a:?} vs {b:?}"),
    }
}

#[test]
fn cold_cycles_on_the_null_space_agree_with_the_printed_program() {
    let mut cold: Box<ContactForceSolver<caps::Shipped>> = Box::default();
    let mut printed: Box<ContactForceSolver<caps::Shipped>> = Box::default();
    cold.set_warm_start(false);
    let (mut cycles, mut reduced, mut resisted, mut refused) = (0usize, 0usize, 0usize, 0usize);
    // Limits low enough to bind on some cycles: 1 on every normal force,
    // 0.4 on every joint.
    let (f_max, tau_max) = ([1.0; 4], [0.4; 8]);
    let mut bound = 0usize;
    // Metres and millimetres: in millimetres the moment rows of G are
    // scaled by the length factor before G is factored.
    for unit in [1.0, 1000.0] {
        for model in [ContactModel::HF, ContactModel::SF] {
            for n_c in 2..=4 {
                for seed in 0..GRASPS {
                    let n_q = 2 * n_c;
                    let per = if model == ContactModel::HF { 3 } else { 4 };
                    let eligible = (1..=6).contains(&(per * n_c - 6));
                    let mut grasp = random_grasp(n_c, n_q, model, seed);
                    for c in grasp.contacts_mut() {
                        c.point = c.point.map(|x| x * unit);
                        c.torsion *= unit;
                    }
                    for j in grasp.joints_mut() {
                        j.origin = j.origin.map(|x| x * unit);
                    }
                    // Default tangents on both (a load keeps the frames of
                    // the last one, and the printed solver forgets them).
                    cold.forget();
                    printed.forget();
                    cold.load(&grasp).unwrap();
                    printed.load(&grasp).unwrap();
                    let budget = n_c as f64;
                    let requests = [
                        ForceRequest::GRIP,
                        ForceRequest::margin(budget),
                        ForceRequest {
                            safety: 1.5,
                            f_max: &f_max[..n_c],
                            tau_max: &tau_max[..n_q],
                            ..ForceRequest::GRIP
                        },
                        ForceRequest {
                            objective: Objective::Margin { budget },
                            f_min: &[0.05; 4][..n_c],
                            ..ForceRequest::GRIP
                        },
                    ];
                    for w in 0..WRENCHES {
                        let mut g = wrench(seed, w);
                        for m in &mut g[3..] {
                            *m *= unit;
                        }
                        for (r, req) in requests.iter().enumerate() {
                            let what =
                                format!("{unit} {model:?} n_c {n_c} seed {seed} g {w} request {r}");
                            // Whether the factor and the shape rule allow
                            // the null space for this grasp and request: a
                            // cycle of g = 0 says (in millimetres some
                            // grasps' G fails the condition bound).
                            let usable = cold.forces(&[0.0; 6], req).unwrap().null_space;
                            let a = cold.forces(&g, req).unwrap();
                            let (status, margin, grip, null_space, reason) =
                                (a.status, a.margin, a.grip, a.null_space, a.reason);
                            let (lam, tau) = (a.lambda().to_vec(), a.tau().to_vec());
                            bound += usize::from(
                                null_space && a.joint_limits().iter().any(|j| j.is_some()),
                            );
                            printed.forget();
                            let b = printed.forces(&g, req).unwrap();
                            assert!(!b.null_space, "{what}: a warm cycle on the null space");
                            assert_eq!(status, b.status, "{what}");
                            close(&format!("{what}: margin"), margin, b.margin);
                            if matches!(req.objective, Objective::Grip) {
                                close(&format!("{what}: grip"), grip, b.grip);
                            } else {
                                // (The margin's lambda, and so its grip, need
                                // not be unique.)
                                assert_eq!(grip.is_some(), b.grip.is_some(), "{what}");
                            }
                            cycles += 1;
                            reduced += usize::from(null_space);
                            // k = l - 6 between 1 and 6: a resisted cycle is a
                            // verified optimum of the reduced program (HF n_c = 2:
                            // k = 0, SF n_c = 4: k = 10, always printed).
                            assert!(
                                eligible || !(null_space || usable),
                                "{what}: on the null space"
                            );
                            // A verdict either way is the reduced program's
                            // there: an infeasible one is read at its last
                            // point, where G lambda = -g holds too and some
                            // family of limits is violated or at its bound.
                            let verdict = matches!(status, Resist::Resisted | Resist::CannotResist);
                            if eligible && status == Resist::Resisted {
                                assert!(null_space, "{what}: resisted, not on the null space");
                            }
                            if usable && verdict {
                                assert!(null_space, "{what}: {status:?}, not on the null space");
                            }
                            if status == Resist::Resisted {
                                resisted += 1;
                                check_equilibrium(&what, cold.system(), &g, &lam, &tau);
                            }
                            if null_space && status == Resist::CannotResist {
                                refused += 1;
                                check_equilibrium(&what, cold.system(), &g, &lam, &tau);
                                let r = reason.expect("a reason");
                                assert!(
                                    r.friction || r.force_limits || r.torque_limits || r.budget,
                                    "{what}: {r:?}"
                                );
                                assert!(!r.equilibrium, "{what}: {r:?}");
                            }
                        }
                    }
                }
            }
        }
    }
    // The null space was used on a third of the cycles or more (two of
    // the six families are printed; cycles not resisted by the grip
    // objective are solved again as printed), and enough were resisted.
    assert!(
        reduced * 3 > cycles,
        "{reduced} of {cycles} on the null space"
    );
    assert!(resisted * 5 > cycles, "{resisted} of {cycles} resisted");
    // And enough were refused on the null space for its infeasible
    // outcomes to be checked.
    assert!(
        refused * 10 > cycles,
        "{refused} of {cycles} refused on the null space"
    );
    // A torque limit bound the optimum on the null space often enough for
    // its rows to matter.
    assert!(
        bound >= 10,
        "{bound} cycles with a torque limit at its bound"
    );
}

/// G lambda = -g and tau = J^T lambda at the cold cycle's lambda.
fn check_equilibrium<const C: usize, const N: usize>(
    what: &str,
    sys: &grasp_kernel::System<C, N>,
    g: &[f64],
    lam: &[f64],
    tau: &[f64],
) {
    let scale = 1.0 + lam.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (a, &ga) in g.iter().enumerate().take(sys.n_nu()) {
        let s: f64 = (0..sys.l()).map(|k| sys.g.get(a, k) * lam[k]).sum();
        assert!(
            (s + ga).abs() <= 1e-9 * scale,
            "{what}: (G lambda + g)[{a}] = {}",
            s + ga
        );
    }
    for (q, &t) in tau.iter().enumerate() {
        let s: f64 = (0..sys.l()).map(|k| sys.j.get(k, q) * lam[k]).sum();
        assert!((s - t).abs() <= 1e-9 * scale, "{what}: tau[{q}]");
    }
}
