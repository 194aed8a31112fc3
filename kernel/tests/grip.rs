//! The grip-force program of `ContactForceSolver::forces`: a worked example
//! checked by hand, the optimum against microlp on the same program (face
//! rows written by the oracle from SPEC.md section 5 with mu / s and
//! upsilon / s, not by the kernel), the limits and the reasons, the warm
//! start against cold solves, and the continuity of the contact frames.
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

use common::Rng;
use grasp_kernel::caps::{self, Shipped};
use grasp_kernel::cone::ConeSettings;
use grasp_kernel::controller::{ForceRequest, Objective};
use grasp_kernel::{Contact, ContactForceSolver, ContactModel, Joint, Resist, Space};
use oracle::{Sys, contact_faces};

type Solver = ContactForceSolver<Shipped>;

fn solver() -> Box<Solver> {
    Box::new(ContactForceSolver::new())
}

/// The parallel jaw of README "Holding an object" (and
/// `fixtures/newcomer-parallel-jaw-cube.toml`): soft pads (mu = 0.5,
/// upsilon = 0.2) at x = -1 and x = +1 with normals +-x and tangents +y,
/// each jaw one prismatic joint along its pad's normal.
fn parallel_jaw() -> caps::Grasp {
    let mut g = caps::Grasp::new(Space::Spatial);
    for x in [-1.0, 1.0] {
        let mut c = Contact::new([x, 0.0, 0.0], [-x, 0.0, 0.0], ContactModel::SF);
        c.tangent = Some([0.0, 1.0, 0.0]);
        c.mu = 0.5;
        c.torsion = 0.2;
        g.push_contact(c).unwrap();
    }
    g.push_joint(Joint::prismatic([1.0, 0.0, 0.0], 0b01))
        .unwrap();
    g.push_joint(Joint::prismatic([-1.0, 0.0, 0.0], 0b10))
        .unwrap();
    g
}

/// Gravity on a 0.5 kg object, y up: (0, -0.5 * 9.81, 0, 0, 0, 0).
const WEIGHT: f64 = 0.5 * 9.81;
const GRAVITY: [f64; 6] = [0.0, -WEIGHT, 0.0, 0.0, 0.0, 0.0];

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// By hand: each pad carries half the weight tangentially (the fy row of G
/// gives lambda_t1 + lambda_t2 = W, the mz row lambda_t2 - lambda_t1 = 0),
/// the fx row gives lambda_n1 = lambda_n2, and the inscribed octagon has a
/// generator along t, so the least lambda_n with |lambda_t| <= (mu / s)
/// lambda_n is s (W / 2) / mu = 1.5 * 2.4525 / 0.5 = 7.3575 N per pad. Grip
/// 14.715 N; each prismatic joint carries its pad's normal force; friction
/// use on the true cone 1 / s; both pads at their (reduced) friction limit.
#[test]
fn parallel_jaw_by_hand() {
    let mut s = solver();
    s.load(&parallel_jaw()).unwrap();
    let req = ForceRequest {
        safety: 1.5,
        ..ForceRequest::GRIP
    };
    let f = s.forces(&GRAVITY, &req).unwrap();
    assert_eq!(f.status, Resist::Resisted);
    let (n, t) = (1.5 * (WEIGHT / 2.0) / 0.5, WEIGHT / 2.0);
    assert!((n - 7.3575).abs() < 1e-12 && (t - 2.4525).abs() < 1e-12);
    let expect = [n, t, 0.0, 0.0, n, t, 0.0, 0.0];
    for (k, (&x, &e)) in f.lambda().iter().zip(&expect).enumerate() {
        assert!((x - e).abs() < 1e-9, "lambda[{k}] = {x}, by hand {e}");
    }
    assert!(close(f.grip.unwrap(), 2.0 * n, 1e-12));
    for &tau in f.tau() {
        assert!(close(tau, n, 1e-12), "tau {tau}");
    }
    for u in f.friction_use() {
        assert!(close(u.unwrap(), 1.0 / 1.5, 1e-9), "friction use {u:?}");
    }
    assert!(f.contact_limits().iter().all(|c| c.friction && !c.f_max));
    assert!(f.joint_limits().iter().all(Option::is_none));
    assert_eq!(f.reason, None);
}

/// The jaw's two infeasible cases above with the warm start off: the cold
/// cycle solves the program on the null space of G (k = 8 - 6 = 2), whose
/// infeasible outcome is the cycle's (`ContactForces::null_space`), read
/// at its last point: G lambda = -g there, and the reason names the same
/// family as the printed program's (f_max: the force limits; tau_max: the
/// torque limits), never the equilibrium.
#[test]
fn parallel_jaw_limits_cold_are_answered_on_the_null_space() {
    let n = 1.5 * (WEIGHT / 2.0) / 0.5;
    let inf = f64::INFINITY;
    let (low_f, low_tau) = ([n * 0.9, inf], [inf, n * 0.9]);
    for (f_max, tau_max, force) in [(&low_f[..], &[][..], true), (&[][..], &low_tau[..], false)] {
        let f = jaw(&[], f_max, tau_max, false);
        assert_eq!(f.status, Resist::CannotResist);
        assert!(f.null_space, "not on the null space");
        let r = f.reason.unwrap();
        assert!(
            !r.equilibrium && r.force_limits == force && r.torque_limits != force,
            "{r:?}"
        );
        assert!(f.residual < 1e-12, "|G lambda + g| = {}", f.residual);
    }
}

/// The parallel jaw's answer at s = 1.5 with limits (f_min, f_max per
/// contact, tau_max per joint; empty: none), copied out.
struct JawAnswer {
    status: Resist,
    grip: Option<f64>,
    reason: Option<grasp_kernel::controller::Blocking>,
    contacts: Vec<grasp_kernel::controller::ContactLimits>,
    joints: Vec<Option<grasp_kernel::controller::TorqueBound>>,
    /// Solved on the null space of G.
    null_space: bool,
    /// The largest |(G lambda + g)_a|.
    residual: f64,
}

fn jaw_with(f_min: &[f64], f_max: &[f64], tau_max: &[f64]) -> JawAnswer {
    jaw(f_min, f_max, tau_max, true)
}

/// [`jaw_with`], with the warm start on or off.
fn jaw(f_min: &[f64], f_max: &[f64], tau_max: &[f64], warm: bool) -> JawAnswer {
    let mut s = solver();
    s.load(&parallel_jaw()).unwrap();
    s.set_warm_start(warm);
    let req = ForceRequest {
        safety: 1.5,
        f_min,
        f_max,
        tau_max,
        ..ForceRequest::GRIP
    };
    let f = s.forces(&GRAVITY, &req).unwrap();
    let lambda = f.lambda().to_vec();
    let mut answer = JawAnswer {
        status: f.status,
        grip: f.grip,
        reason: f.reason,
        contacts: f.contact_limits().to_vec(),
        joints: f.joint_limits().to_vec(),
        null_space: f.null_space,
        residual: 0.0,
    };
    let sys = s.system();
    answer.residual = (0..6)
        .map(|a| {
            let sum: f64 = (0..sys.l()).map(|k| sys.g.get(a, k) * lambda[k]).sum();
            (sum + GRAVITY[a]).abs()
        })
        .fold(0.0, f64::max);
    answer
}

#[test]
fn parallel_jaw_limits() {
    let n = 1.5 * (WEIGHT / 2.0) / 0.5;
    let inf = f64::INFINITY;
    // f_min above the least grip: both pads at f_min, inside the cones.
    let f = jaw_with(&[10.0, 10.0], &[], &[]);
    assert_eq!(f.status, Resist::Resisted);
    assert!(close(f.grip.unwrap(), 20.0, 1e-12));
    assert!(f.contacts.iter().all(|c| c.f_min && !c.friction));
    // f_max, or a torque limit, below the least grip: cannot resist, and
    // the reason names that family.
    let f = jaw_with(&[], &[n * 0.9, inf], &[]);
    assert_eq!(f.status, Resist::CannotResist);
    let r = f.reason.unwrap();
    assert!(
        !r.equilibrium && !r.torque_limits && r.force_limits,
        "{r:?}"
    );
    let f = jaw_with(&[], &[], &[inf, n * 0.9]);
    assert_eq!(f.status, Resist::CannotResist);
    let r = f.reason.unwrap();
    assert!(
        !r.equilibrium && !r.force_limits && r.torque_limits,
        "{r:?}"
    );
    // A torque limit just above the load: resisted, not active; exactly the
    // load: met at its upper bound.
    let f = jaw_with(&[], &[], &[n * 1.01, n * 1.01]);
    assert_eq!(f.status, Resist::Resisted);
    assert!(f.joints.iter().all(Option::is_none));
    let f = jaw_with(&[], &[], &[n, n]);
    assert_eq!(f.status, Resist::Resisted);
    assert!(f.joints.iter().all(Option::is_some));
    // Bad limits are errors naming the contact or joint.
    let mut s = solver();
    s.load(&parallel_jaw()).unwrap();
    let req = ForceRequest {
        f_max: &[1.0, -1.0],
        ..ForceRequest::GRIP
    };
    let e = s.forces(&GRAVITY, &req).unwrap_err();
    assert_eq!(e.to_string(), "contact 2: f_max is out of range");
    let req = ForceRequest {
        tau_max: &[1.0, 0.0],
        ..ForceRequest::GRIP
    };
    let e = s.forces(&GRAVITY, &req).unwrap_err();
    assert_eq!(e.to_string(), "joint 2: tau_max is out of range");
    let req = ForceRequest {
        safety: 0.5,
        ..ForceRequest::GRIP
    };
    assert!(s.forces(&GRAVITY, &req).is_err());
}

/// Each cycle reports its own limits: f_max exactly at the least grip is
/// met (and each pad is at its friction limit), and a cycle after one with
/// f_min active, asking for the plain least grip, has no f_min flag left.
/// (With f_min = 10 N the optimum is not unique: the torsion moments are
/// free inside the cones, so the friction flags of that cycle depend on the
/// vertex reached and are not checked.)
#[test]
fn the_limits_reported_are_the_cycles_own() {
    let n = 1.5 * (WEIGHT / 2.0) / 0.5;
    let f = jaw_with(&[], &[n, n], &[]);
    assert_eq!(f.status, Resist::Resisted);
    assert!(
        f.contacts.iter().all(|c| c.f_max && c.friction && !c.f_min),
        "{:?}",
        f.contacts
    );
    let mut s = solver();
    s.load(&parallel_jaw()).unwrap();
    let limited = ForceRequest {
        safety: 1.5,
        f_min: &[10.0, 10.0],
        ..ForceRequest::GRIP
    };
    let plain = ForceRequest {
        safety: 1.5,
        ..ForceRequest::GRIP
    };
    for k in 0..2 {
        let f = s.forces(&GRAVITY, &limited).unwrap();
        assert!(
            f.contact_limits().iter().all(|c| c.f_min),
            "cycle {k}: {:?}",
            f.contact_limits()
        );
        let f = s.forces(&GRAVITY, &plain).unwrap();
        assert!(close(f.grip.unwrap(), 2.0 * n, 1e-12));
        assert!(
            f.contact_limits().iter().all(|c| !c.f_min && c.friction),
            "{:?}",
            f.contact_limits()
        );
    }
}

/// One hard finger pushed along its tangent by a force through the contact
/// point: G lambda = -g has the one solution lambda = (0, 1, 0) (no normal
/// force), outside the cone: cannot resist, for friction, with g in the
/// range of G.
#[test]
fn a_tangential_push_on_one_finger_is_blocked_by_friction() {
    let mut g = caps::Grasp::new(Space::Spatial);
    let mut c = Contact::new([0.0, 0.0, 0.0], [0.0, 1.0, 0.0], ContactModel::HF);
    c.tangent = Some([1.0, 0.0, 0.0]);
    g.push_contact(c).unwrap();
    let mut s = solver();
    s.load(&g).unwrap();
    let f = s
        .forces(&[-1.0, 0.0, 0.0, 0.0, 0.0, 0.0], &ForceRequest::GRIP)
        .unwrap();
    assert_eq!(f.status, Resist::CannotResist);
    let r = f.reason.unwrap();
    // (f_min = 0 is the grip objective's default: lambda_n = 0 is at it.)
    assert!(r.friction && !r.equilibrium && !r.torque_limits, "{r:?}");
}

/// The margin objective with a budget below the jaw's least grip at s = 1
/// (W / mu = 9.81 N): the deepest point has d* < 0 with the whole budget
/// used, so it cannot resist and the budget blocks; with budget 30 it
/// resists and the budget is no reason.
#[test]
fn a_budget_below_the_least_grip_blocks() {
    let mut s = solver();
    s.load(&parallel_jaw()).unwrap();
    let f = s.forces(&GRAVITY, &ForceRequest::margin(5.0)).unwrap();
    assert_eq!(f.status, Resist::CannotResist);
    assert!(f.margin.unwrap() < 0.0);
    assert!(close(f.grip.unwrap(), 5.0, 1e-12));
    let r = f.reason.unwrap();
    assert!(r.budget && !r.equilibrium && !r.torque_limits, "{r:?}");
    let f = s.forces(&GRAVITY, &ForceRequest::margin(30.0)).unwrap();
    assert_eq!(f.status, Resist::Resisted);
    assert!(f.reason.is_none());
}

/// Two frictionless contacts on the x axis: G's range is the x force only,
/// so gravity has no balancing lambda at all.
#[test]
fn wrench_outside_the_range_of_g() {
    let mut g = caps::Grasp::new(Space::Spatial);
    for x in [-1.0, 1.0] {
        g.push_contact(Contact::new(
            [x, 0.0, 0.0],
            [-x, 0.0, 0.0],
            ContactModel::PwoF,
        ))
        .unwrap();
    }
    let mut s = solver();
    s.load(&g).unwrap();
    let f = s.forces(&GRAVITY, &ForceRequest::GRIP).unwrap();
    assert_eq!(f.status, Resist::CannotResist);
    assert!(f.reason.unwrap().equilibrium);
}

/// Example 1 (Part 5) of the chapter: contact 1 SF, contact 2 HF, five joints.
fn example_1() -> caps::Grasp {
    common::example_1([ContactModel::SF, ContactModel::HF])
}

/// The margin objective through `forces` is `resist`, bit for bit.
#[test]
fn margin_objective_is_resist() {
    let (mut a, mut b) = (solver(), solver());
    a.load(&example_1()).unwrap();
    b.load(&example_1()).unwrap();
    a.set_warm_start(false);
    for (k, budget) in [(0, 2.0), (1, 0.5), (2, 3.0)] {
        let th = k as f64;
        let g = [th.cos(), -1.0, th.sin(), 0.1, 0.0, -0.2];
        let fa = a.forces(&g, &ForceRequest::margin(budget)).unwrap();
        let (la, ta) = (fa.lambda().to_vec(), fa.tau().to_vec());
        let fb = b.resist(&g, budget).unwrap();
        assert_eq!(fa.status, fb.status);
        assert_eq!(fa.margin.map(f64::to_bits), fb.margin.map(f64::to_bits));
        assert_eq!(la, fb.lambda());
        assert_eq!(ta, fb.tau());
        assert_eq!(fb.objective, Objective::Margin { budget });
    }
}

/// The grip program solved by microlp, with the face rows of the oracle
/// for (mu / s, upsilon / s): `Some(least grip)`, `None` when infeasible.
fn microlp_grip(sys: &Sys, g: &[f64], req: &ForceRequest<'_>) -> Option<f64> {
    let (s, f_min, f_max, tau_max) = (req.safety, req.f_min, req.f_max, req.tau_max);
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let c = ConeSettings::DEFAULT;
    let mut p = Problem::new(OptimizationDirection::Minimize);
    let normal: Vec<usize> = sys.blocks().iter().map(|b| b.offset).collect();
    let lam: Vec<_> = (0..sys.l())
        .map(|k| match normal.iter().position(|&o| o == k) {
            Some(i) => p.add_var(
                1.0,
                (
                    f_min.get(i).copied().unwrap_or(0.0),
                    f_max.get(i).copied().unwrap_or(f64::INFINITY),
                ),
            ),
            None => p.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)),
        })
        .collect();
    for a in 0..sys.n_nu() {
        let terms: Vec<_> = (0..sys.l()).map(|k| (lam[k], sys.g.get(a, k))).collect();
        p.add_constraint(&terms, ComparisonOp::Eq, -g[a]);
    }
    for b in sys.blocks() {
        for f in contact_faces(b.model, sys.space, b.mu / s, b.torsion / s, &c) {
            let terms: Vec<_> = f
                .iter()
                .enumerate()
                .map(|(k, &v)| (lam[b.offset + k], v))
                .collect();
            p.add_constraint(&terms, ComparisonOp::Ge, 0.0);
        }
    }
    for (q, &t) in tau_max.iter().enumerate() {
        let terms: Vec<_> = (0..sys.l()).map(|k| (lam[k], sys.j.get(k, q))).collect();
        p.add_constraint(&terms, ComparisonOp::Le, t);
        p.add_constraint(&terms, ComparisonOp::Ge, -t);
    }
    let mut opts = microlp::SolveOptions::default();
    opts.tolerances.feasibility = 1e-10;
    match p.solve_with(opts) {
        Ok(microlp::SolveOutcome::Solution(sol)) => {
            // A point balancing g only to rounding of its own huge terms
            // (|G lambda + g| not small against |g|) is no solution of the
            // program at the wrench's scale: microlp's relative tolerance
            // accepts such points on nearly infeasible grasps (one case
            // here: a grip of 1.2e17 for |g| < 1).
            let x: Vec<f64> = lam.iter().map(|&v| sol.var_value(v)).collect();
            let g_norm = g.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let residual = (0..sys.n_nu())
                .map(|a| ((0..sys.l()).map(|k| sys.g.get(a, k) * x[k]).sum::<f64>() + g[a]).abs())
                .fold(0.0f64, f64::max);
            (residual <= 1e-6 * (1.0 + g_norm)).then(|| sol.objective())
        }
        Err(microlp::Error::Infeasible) => None,
        other => panic!("microlp: {other:?}"),
    }
}

/// The agreement asked of the least grip: 1e-7 relative to 1 + grip (the
/// two solvers' feasibility tolerances are 1e-9 and 1e-10 of the row
/// scale; microlp has been seen to stop 3.5e-9 short of an optimum).
const GRIP_TOL: f64 = 1e-7;

/// Seeded random sphere grasps (2 to 4 contacts, HF or SF), a random
/// wrench, safety factor, f_min, f_max and torque limits on a random J: the
/// kernel's status and least grip against microlp's on the same program.
#[test]
fn grip_matches_microlp() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut resisted, mut infeasible) = (0, 0);
    for case in 0..300 {
        let n_c = 2 + (rng.next() * 3.0) as usize;
        let contacts: Vec<oracle::SphereContact> = (0..n_c)
            .map(|_| {
                (
                    rng.range(0.0, core::f64::consts::TAU),
                    rng.range(-1.2, 1.2),
                    rng.range(-0.5, 0.5),
                    rng.range(0.05, 1.5),
                    rng.range(0.0, 0.5),
                    rng.next() < 0.5,
                )
            })
            .collect();
        let base = oracle::sphere_grasp(&contacts);
        // A random hand: 2 joints, J with entries in [-1, 1].
        let n_q = 2;
        let j: Vec<Vec<f64>> = (0..base.l())
            .map(|_| (0..n_q).map(|_| rng.range(-1.0, 1.0)).collect())
            .collect();
        let g_rows: Vec<&[f64]> = (0..6).map(|a| base.g.row(a)).collect();
        let j_rows: Vec<&[f64]> = j.iter().map(Vec::as_slice).collect();
        let cs: Vec<_> = base
            .blocks()
            .iter()
            .map(|b| (b.model, b.mu, b.torsion))
            .collect();
        let mut sys = Box::new(Sys::new());
        sys.from_matrices(
            &grasp_kernel::Matrices {
                space: Space::Spatial,
                g: &g_rows,
                j: &j_rows,
                contacts: &cs,
            },
            &grasp_kernel::Settings::DEFAULT,
        )
        .unwrap();
        let wrench: Vec<f64> = (0..6).map(|_| rng.range(-1.0, 1.0)).collect();
        let safety = rng.range(1.0, 2.0);
        let f_min: Vec<f64> = if rng.next() < 0.3 {
            (0..n_c).map(|_| rng.range(0.0, 1.0)).collect()
        } else {
            vec![]
        };
        let f_max: Vec<f64> = if rng.next() < 0.3 {
            (0..n_c)
                .map(|i| f_min.get(i).copied().unwrap_or(0.0) + rng.range(0.5, 5.0))
                .collect()
        } else {
            vec![]
        };
        let tau_max: Vec<f64> = if rng.next() < 0.3 {
            (0..n_q).map(|_| rng.range(0.5, 5.0)).collect()
        } else {
            vec![]
        };
        let req = ForceRequest {
            safety,
            f_min: &f_min,
            f_max: &f_max,
            tau_max: &tau_max,
            ..ForceRequest::GRIP
        };
        let oracle = microlp_grip(&sys, &wrench, &req);
        let mut s = solver();
        s.load_system(sys.as_ref()).unwrap();
        let f = s.forces(&wrench, &req).unwrap();
        match oracle {
            Some(grip) => {
                resisted += 1;
                assert_eq!(
                    f.status,
                    Resist::Resisted,
                    "case {case}: microlp grip {grip}"
                );
                let k = f.grip.unwrap();
                assert!(
                    close(k, grip, GRIP_TOL),
                    "case {case}: kernel grip {k}, microlp {grip}"
                );
            }
            None => {
                infeasible += 1;
                assert_eq!(
                    f.status,
                    Resist::CannotResist,
                    "case {case}: microlp infeasible"
                );
                assert!(f.reason.is_some());
            }
        }
    }
    // Both outcomes are exercised.
    assert!(
        resisted > 30 && infeasible > 30,
        "{resisted} resisted, {infeasible} infeasible"
    );
}

/// Cycle `k` on a warm-started and a cold solver: the same status and the
/// same least grip (1e-9 relative); returns whether the warm start was used.
fn warm_equals_cold(
    k: usize,
    warm: &mut Solver,
    cold: &mut Solver,
    g: &[f64],
    req: &ForceRequest<'_>,
) -> bool {
    let c = cold.forces(g, req).unwrap();
    assert!(!c.warm);
    let (status, grip) = (c.status, c.grip);
    let w = warm.forces(g, req).unwrap();
    assert_eq!(w.status, status, "cycle {k}");
    match (w.grip, grip) {
        (Some(a), Some(b)) => assert!(close(a, b, 1e-9), "cycle {k}: warm {a}, cold {b}"),
        (a, b) => assert_eq!(a.is_some(), b.is_some(), "cycle {k}"),
    }
    w.warm
}

/// 1,000 cycles of a wrench rotating by 1 degree per cycle: every warm
/// cycle has the cold solve's status and least grip, and most cycles do use
/// the last basis.
#[test]
fn warm_start_matches_cold_over_1000_cycles() {
    let (mut warm, mut cold) = (solver(), solver());
    warm.load(&example_1()).unwrap();
    cold.load(&example_1()).unwrap();
    cold.set_warm_start(false);
    let req = ForceRequest {
        safety: 1.2,
        ..ForceRequest::GRIP
    };
    let mut used = 0;
    for k in 0..1000 {
        let th = (k as f64).to_radians();
        let g = [0.6 * th.cos(), -1.0, 0.6 * th.sin(), 0.0, 0.0, 0.0];
        used += usize::from(warm_equals_cold(k, &mut warm, &mut cold, &g, &req));
    }
    assert!(
        used >= 990,
        "the warm start was used on {used} of 1000 cycles"
    );
}

/// Requests changing between cycles (the safety factor, a force limit, a
/// torque limit, the objective) while the wrench turns: each cycle is
/// checked against a cold solve, so a cycle that re-solved the last
/// cycle's program in place (only g changed) with another request's rows
/// would fail here.
#[test]
fn a_changed_request_is_a_new_program() {
    let (mut warm, mut cold) = (solver(), solver());
    warm.load(&example_1()).unwrap();
    cold.load(&example_1()).unwrap();
    cold.set_warm_start(false);
    let n_q = warm.system().n_q();
    // Example 1 holds this wrench with |tau_2| about 0.29 unlimited.
    let tau = vec![0.2; n_q];
    // Every other request is the plain grip, so that each change (to and
    // back) differs from the last request in one field only.
    let g0 = ForceRequest::GRIP;
    let requests = [
        g0,
        ForceRequest { safety: 1.5, ..g0 },
        g0,
        ForceRequest {
            f_max: &[1.0, 1.0],
            ..g0
        },
        g0,
        ForceRequest {
            f_min: &[0.5, 0.0],
            ..g0
        },
        g0,
        ForceRequest {
            tau_max: &tau,
            ..g0
        },
        g0,
        ForceRequest::margin(2.0),
    ];
    for k in 0..200usize {
        let th = (k as f64).to_radians();
        let g = [0.6 * th.cos(), -1.0, 0.6 * th.sin(), 0.0, 0.0, 0.0];
        // Each request for 3 cycles, then the next.
        let req = &requests[(k / 3) % requests.len()];
        warm_equals_cold(k, &mut warm, &mut cold, &g, req);
    }
}

/// A warm cycle starts from the basis the last printed cycle ended in: the
/// plain grip (warm), the torque-limited grip cold (solved on the null
/// space of G, so it leaves neither a printed tableau nor a basis), the
/// same request warm (written afresh; the first cycle's basis does not fit
/// its shape, a row per limited joint more, so it starts cold), again
/// (re-solved in place, no pivot), then other limits of the same shape (a
/// new program): it starts from the fourth cycle's basis.
#[test]
fn a_warm_cycle_starts_from_the_last_printed_cycles_basis() {
    let mut s = solver();
    s.load(&example_1()).unwrap();
    let n_q = s.system().n_q();
    let (loose, looser) = (vec![50.0; n_q], vec![60.0; n_q]);
    let limited = |tau_max| ForceRequest {
        tau_max,
        ..ForceRequest::GRIP
    };
    let g = |k: f64| [0.0, -1.0, 0.01 * k, 0.0, 0.0, 0.0];
    let w = s.forces(&g(0.0), &ForceRequest::GRIP).unwrap();
    assert!(!w.warm && !w.null_space, "{w:?}");
    s.set_warm_start(false);
    let c = s.forces(&g(1.0), &limited(&loose)).unwrap();
    assert!(!c.warm && c.null_space, "{c:?}");
    s.set_warm_start(true);
    let w = s.forces(&g(2.0), &limited(&loose)).unwrap();
    assert!(!w.warm && !w.null_space, "{w:?}");
    let w = s.forces(&g(3.0), &limited(&loose)).unwrap();
    assert!(w.warm && w.lp.result.pivots == 0, "{w:?}");
    let w = s.forces(&g(4.0), &limited(&looser)).unwrap();
    assert!(w.warm, "{w:?}");
    assert_eq!(w.status, Resist::Resisted);
}

/// A request is checked every cycle it is not the kept one: after a grip
/// cycle, the margin objective with budget 0 (whose budget reads like the
/// grip's) is refused, not re-solved in place as the grip program.
#[test]
fn a_margin_request_with_no_budget_is_refused_after_a_grip_cycle() {
    let mut s = solver();
    s.load(&example_1()).unwrap();
    let g = [0.0, -1.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(
        s.forces(&g, &ForceRequest::GRIP).unwrap().status,
        Resist::Resisted
    );
    let e = s.forces(&g, &ForceRequest::margin(0.0)).unwrap_err();
    assert_eq!(e, grasp_kernel::Error::BadArgument { name: "budget" });
    // The grip program is still the kept one.
    assert!(s.forces(&g, &ForceRequest::GRIP).unwrap().warm);
}

/// The same on the parallel jaw, whose internal squeeze is free: with the
/// margin objective and a budget of 30 N the pads share it, 15 N each; a
/// force limit of 10 N or a torque limit of 10 N per jaw caps both at 10
/// (the pads' normal forces balance), so each limit changes the answer.
/// Each limited request follows the unlimited one and is followed by it: a
/// limit list left out of the kept request would let the unlimited request
/// re-solve the limited program in place.
#[test]
fn a_changed_limit_is_a_new_program_on_a_jaw() {
    let (mut warm, mut cold) = (solver(), solver());
    warm.load(&parallel_jaw()).unwrap();
    cold.load(&parallel_jaw()).unwrap();
    cold.set_warm_start(false);
    let free = ForceRequest::margin(30.0);
    let requests = [
        free,
        ForceRequest {
            f_max: &[10.0, 10.0],
            ..free
        },
        free,
        ForceRequest {
            tau_max: &[10.0, 10.0],
            ..free
        },
    ];
    for k in 0..40usize {
        let w = 4.905 * (1.0 + 0.01 * k as f64);
        let g = [0.0, -w, 0.0, 0.0, 0.0, 0.0];
        let req = &requests[(k / 2) % requests.len()];
        let limited = !req.f_max.is_empty() || !req.tau_max.is_empty();
        let grip = cold.forces(&g, req).unwrap().grip.unwrap();
        let expected = if limited { 20.0 } else { 30.0 };
        assert!(close(grip, expected, 1e-9), "cycle {k}: grip {grip}");
        warm_equals_cold(k, &mut warm, &mut cold, &g, req);
    }
}

/// The geometry moving a little between cycles (contact 1 sliding along the
/// sphere by 0.2 degree per cycle, reloaded every cycle): the warm start
/// keeps the last basis across loads, with the cold solve's answers.
#[test]
fn warm_start_across_small_geometry_moves() {
    let (mut warm, mut cold) = (solver(), solver());
    cold.set_warm_start(false);
    let g = [0.2, -1.0, 0.3, 0.0, 0.0, 0.0];
    let mut used = 0;
    for k in 0..100usize {
        let mut grasp = example_1();
        let th = (-143.13 + 0.2 * k as f64).to_radians();
        let c = &mut grasp.contacts_mut()[0];
        c.point = [th.cos(), th.sin(), 0.0];
        c.normal = [-th.cos(), -th.sin(), 0.0];
        c.tangent = Some([th.sin(), -th.cos(), 0.0]);
        warm.load(&grasp).unwrap();
        cold.load(&grasp).unwrap();
        used += usize::from(warm_equals_cold(
            k,
            &mut warm,
            &mut cold,
            &g,
            &ForceRequest::GRIP,
        ));
    }
    assert!(
        used >= 95,
        "the warm start was used on {used} of 100 cycles"
    );
}

/// A contact whose normal turns through (0, -1, 0) in steps of 1e-3 rad
/// (exactly through it at step 0), given no tangent: with the frame
/// transported between loads, lambda changes by at most 10 max|lambda| per
/// radian of turn between steps; with a fresh frame per load (the default
/// tangent jumps at (0, -1, 0)) it jumps.
#[test]
fn frames_move_continuously() {
    let grasp_at = |th: f64| {
        let mut g = caps::Grasp::new(Space::Spatial);
        let mut top = Contact::new(
            [0.0, 1.0, 0.0],
            [th.sin(), -th.cos(), 0.0],
            ContactModel::HF,
        );
        top.mu = 0.8;
        g.push_contact(top).unwrap();
        // Three frictionless supports below: only the top contact's
        // friction can balance the horizontal force.
        for (x, z) in [(-0.8, 0.0), (0.4, 0.69), (0.4, -0.69)] {
            let c = Contact::new([x, -1.0, z], [0.0, 1.0, 0.0], ContactModel::PwoF);
            g.push_contact(c).unwrap();
        }
        g
    };
    let wrench = [0.3, -1.0, 0.2, 0.0, 0.0, 0.0];
    let h = 1e-3;
    let run = |forget: bool| {
        let mut s = solver();
        let mut prev: Option<Vec<f64>> = None;
        let mut worst = 0.0f64;
        for k in -5i32..=5 {
            let th = f64::from(k) * h;
            if forget {
                s.forget();
            }
            s.load(&grasp_at(th)).unwrap();
            let f = s.forces(&wrench, &ForceRequest::GRIP).unwrap();
            assert_eq!(f.status, Resist::Resisted);
            let lam = f.lambda().to_vec();
            if let Some(p) = &prev {
                let scale = lam.iter().chain(p).fold(0.0f64, |a, x| a.max(x.abs()));
                let step = lam
                    .iter()
                    .zip(p)
                    .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                worst = worst.max(step / (scale * h));
            }
            prev = Some(lam);
        }
        worst
    };
    let kept = run(false);
    assert!(kept <= 10.0, "lambda moved {kept} max|lambda| per radian");
    let fresh = run(true);
    assert!(fresh > 100.0, "the default tangent should jump: {fresh}");
}
