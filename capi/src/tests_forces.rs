//! `gk_solver_forces` called as C calls it, on the parallel-jaw gripper of
//! `fixtures/newcomer-parallel-jaw-cube.toml`: two SF pads (mu = 0.5,
//! torsion 0.2) at x = -1 and x = +1 with normals facing each other and
//! tangents along +y, each moved along its normal by one prismatic joint.
//!
//! The expected values are the statics of that grasp. Holding the weight
//! g = (0, -W, 0, 0, 0, 0) with W = 4.905 takes W / 2 of tangential force
//! along y at each pad; the linearised cone (n_g = 8) has a generator on
//! the tangent t = y, so it allows the full mu / s there, and the least
//! grip is f_n = (W / 2) s / mu on each pad: with s = 1.5, 7.3575 each,
//! 14.715 in all, and each pad's friction use (W / 2) / (mu f_n) = 1 / s.
//! Each joint's load is its pad's normal force (J has a 1 in each normal
//! row), so tau = (7.3575, 7.3575), and tau_max = 7 cannot hold it.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

extern crate std;

use core::ptr::{null, null_mut};

use crate::forces::*;
use crate::grasp::*;
use crate::object::gk_preset::*;
use crate::solver::*;
use crate::status::gk_status::*;
use crate::status::*;
use crate::tests::{TOL, memory, solver};
use crate::tests_config::setting;

const W: f64 = 4.905;

/// The gripper in `mem`, loaded into a new solver in `sm`.
fn gripper(gm: &mut [u64], sm: &mut [u64]) -> *mut gk_solver {
    let preset = GK_PRESET_SMALL as u32;
    let mut g = null_mut();
    let s = gk_grasp_init(
        gm.as_mut_ptr().cast(),
        gm.len() * 8,
        preset,
        1,
        &mut g,
        null_mut(),
    );
    assert_eq!(s, GK_OK);
    for x in [-1.0, 1.0] {
        let c = gk_contact {
            point: [x, 0.0, 0.0],
            normal: [-x, 0.0, 0.0],
            tangent: [0.0, 1.0, 0.0],
            has_tangent: 1,
            model: 3,
            mu: 0.5,
            torsion: 0.2,
        };
        assert_eq!(gk_grasp_add_contact(g, &c, null_mut()), GK_OK);
    }
    for (x, bit) in [(1.0, 1), (-1.0, 2)] {
        let j = gk_joint {
            kind: 2,
            locked: 0,
            origin: [0.0; 3],
            axis: [x, 0.0, 0.0],
            contacts: bit,
        };
        assert_eq!(gk_grasp_add_joint(g, &j, null_mut()), GK_OK);
    }
    let solver = solver(sm, preset);
    assert_eq!(gk_solver_load(solver, g, null_mut()), GK_OK);
    solver
}

/// Output arrays of one cycle: lambda (l = 8), tau (n_q = 2), friction use
/// (n_c = 2).
struct Out {
    lambda: [f64; 8],
    tau: [f64; 2],
    usage: [f64; 2],
}

impl Out {
    fn new() -> Self {
        Self {
            lambda: [f64::NAN; 8],
            tau: [f64::NAN; 2],
            usage: [f64::NAN; 2],
        }
    }

    /// The default request with the weight and these arrays.
    fn request(&mut self, wrench: &[f64; 6]) -> gk_force_request {
        let mut r = core::mem::MaybeUninit::<gk_force_request>::uninit();
        assert_eq!(gk_force_request_default(r.as_mut_ptr(), null_mut()), GK_OK);
        // SAFETY: GK_OK: `r` was written.
        let mut r = unsafe { r.assume_init() };
        r.wrench = wrench.as_ptr();
        r.wrench_len = 6;
        r.lambda = self.lambda.as_mut_ptr();
        r.lambda_len = 8;
        r.tau = self.tau.as_mut_ptr();
        r.tau_len = 2;
        r.friction_use = self.usage.as_mut_ptr();
        r.friction_use_len = 2;
        r
    }
}

/// One cycle: the status, the answer on GK_OK, and the detail.
fn cycle(
    s: *mut gk_solver,
    r: &gk_force_request,
) -> (gk_status, Option<gk_force_answer>, gk_error_detail) {
    let mut a = core::mem::MaybeUninit::<gk_force_answer>::uninit();
    let mut d = gk_error_detail::of(GK_OK);
    let st = gk_solver_forces(s, r, a.as_mut_ptr(), &mut d);
    // SAFETY: read only on GK_OK, when `a` was written.
    (st, (st == GK_OK).then(|| unsafe { a.assume_init() }), d)
}

fn close(a: f64, b: f64) -> bool {
    // 1e-9 in f64; in f32, TOL (1e-5).
    (a - b).abs() <= TOL.max(1e-9) * (1.0 + b.abs())
}

#[test]
fn the_least_grip_with_a_safety_factor_and_a_torque_limit() {
    let (mut gm, mut sm) = (memory(gk_grasp_size(1)), memory(gk_solver_size(1)));
    let s = gripper(&mut gm, &mut sm);
    let wrench = [0.0, -W, 0.0, 0.0, 0.0, 0.0];
    let mut out = Out::new();
    let mut r = out.request(&wrench);
    r.safety = 1.5;
    let (st, a, _) = cycle(s, &r);
    assert_eq!(st, GK_OK);
    let a = a.unwrap();
    assert_eq!(
        (a.resist, a.lp),
        (
            gk_resist::GK_RESISTED,
            crate::analysis::gk_lp::GK_LP_OPTIMAL
        )
    );
    assert_eq!((a.l, a.n_q, a.n_c, a.blocked_by), (8, 2, 2, 0));
    let f_n = W / 2.0 * 1.5 / 0.5;
    assert!(a.has_grip && close(a.grip, 2.0 * f_n), "grip {}", a.grip);
    assert!(!a.has_margin && a.margin.is_nan());
    for (i, &want) in [f_n, W / 2.0, 0.0, 0.0, f_n, W / 2.0, 0.0, 0.0]
        .iter()
        .enumerate()
    {
        assert!(close(out.lambda[i], want), "lambda {i}: {}", out.lambda[i]);
    }
    for k in 0..2 {
        assert!(close(out.tau[k], f_n), "tau {k}: {}", out.tau[k]);
        assert!(
            close(out.usage[k], 1.0 / 1.5),
            "friction use {k}: {}",
            out.usage[k]
        );
    }

    // |tau_j| <= 7 < 7.3575: not resisted, blocked by friction and the
    // torque limits (an outcome, not an error).
    let tau_max = [7.0, 7.0];
    r.tau_max = tau_max.as_ptr();
    r.tau_max_len = 2;
    let (st, a, _) = cycle(s, &r);
    assert_eq!(st, GK_OK);
    let a = a.unwrap();
    assert_eq!(a.resist, gk_resist::GK_CANNOT_RESIST);
    let want =
        gk_blocking::GK_BLOCKED_FRICTION as u32 | gk_blocking::GK_BLOCKED_TORQUE_LIMITS as u32;
    assert_eq!(a.blocked_by, want);
    assert!(!a.has_grip);

    // Without the friction-use array, nothing is written there.
    let mut r2 = out.request(&wrench);
    r2.friction_use = null_mut();
    r2.friction_use_len = 0;
    out.usage = [f64::NAN; 2];
    let (st, a, _) = cycle(s, &r2);
    assert_eq!((st, a.unwrap().n_c), (GK_OK, 0));
    assert!(out.usage.iter().all(|u| u.is_nan()));
}

/// The margin objective: with a budget of 2 the normal forces cannot hold
/// W = 4.905 at mu = 0.5 (that takes 2 W / mu = 19.62 in all), so the
/// verified optimum has d* < 0, blocked by friction and the budget. With
/// s = 1 and no limits it is `gk_solver_resist`'s program: the same
/// outcome and d* (to rounding: `resist` is always cold and solves on the
/// null space of G, a cycle with the warm start on solves the program as
/// printed).
#[test]
fn the_margin_objective_is_resists_program() {
    let wrench = [0.0, -W, 0.0, 0.0, 0.0, 0.0];
    let mut out = Out::new();
    let (mut gm, mut sm) = (memory(gk_grasp_size(1)), memory(gk_solver_size(1)));
    let s = gripper(&mut gm, &mut sm);
    let mut r = out.request(&wrench);
    r.objective = gk_objective::GK_OBJECTIVE_MARGIN as u32;
    r.budget = 2.0;
    let (st, a, _) = cycle(s, &r);
    assert_eq!(st, GK_OK);
    let a = a.unwrap();
    assert_eq!(a.resist, gk_resist::GK_CANNOT_RESIST);
    assert!(a.has_margin && a.margin < 0.0, "margin {}", a.margin);
    let want = gk_blocking::GK_BLOCKED_FRICTION as u32 | gk_blocking::GK_BLOCKED_BUDGET as u32;
    assert_eq!(a.blocked_by, want);
    let lambda = out.lambda;

    let (mut gm2, mut sm2) = (memory(gk_grasp_size(1)), memory(gk_solver_size(1)));
    let s2 = gripper(&mut gm2, &mut sm2);
    let (mut l2, mut t2) = ([f64::NAN; 8], [f64::NAN; 2]);
    let req = gk_resist_request {
        wrench: wrench.as_ptr(),
        wrench_len: 6,
        budget: 2.0,
        lambda: l2.as_mut_ptr(),
        lambda_len: 8,
        tau: t2.as_mut_ptr(),
        tau_len: 2,
    };
    let mut f = core::mem::MaybeUninit::<gk_forces>::uninit();
    assert_eq!(
        gk_solver_resist(s2, &req, f.as_mut_ptr(), null_mut()),
        GK_OK
    );
    // SAFETY: GK_OK: `f` was written.
    let f = unsafe { f.assume_init() };
    assert!(!a.null_space && !a.warm);
    assert_eq!(f.resist, a.resist);
    assert!(
        close(f.margin, a.margin),
        "{} against {}",
        f.margin,
        a.margin
    );
    // Both points spend the whole budget (it blocks) and carry W along y
    // (equilibrium: both tangents are +y).
    for x in [l2, lambda] {
        assert!(close(x[0] + x[4], 2.0), "{x:?}");
        assert!(close(x[1] + x[5], W), "{x:?}");
    }
}

#[test]
fn bad_requests_are_codes() {
    let (mut gm, mut sm) = (memory(gk_grasp_size(1)), memory(gk_solver_size(1)));
    let s = gripper(&mut gm, &mut sm);
    let wrench = [0.0, -W, 0.0, 0.0, 0.0, 0.0];
    let mut out = Out::new();
    let base = out.request(&wrench);

    let r = gk_force_request {
        safety: 0.5,
        ..base
    };
    let (st, _, d) = cycle(s, &r);
    assert_eq!((st, setting(&d).as_str()), (GK_ERR_BAD_LIMIT, "safety"));

    let f_max = [8.0, -1.0];
    let r = gk_force_request {
        f_max: f_max.as_ptr(),
        f_max_len: 2,
        ..base
    };
    let (st, _, d) = cycle(s, &r);
    assert_eq!(
        (st, d.contact, setting(&d).as_str()),
        (GK_ERR_BAD_LIMIT, 2, "f_max")
    );

    let tau_max = [1.0, f64::NAN];
    let r = gk_force_request {
        tau_max: tau_max.as_ptr(),
        tau_max_len: 2,
        ..base
    };
    let (st, _, d) = cycle(s, &r);
    assert_eq!(
        (st, d.joint, setting(&d).as_str()),
        (GK_ERR_BAD_LIMIT, 2, "tau_max")
    );

    let f_min = [1.0, 1.0, 1.0];
    let r = gk_force_request {
        f_min: f_min.as_ptr(),
        f_min_len: 3,
        ..base
    };
    let (st, _, d) = cycle(s, &r);
    assert_eq!(
        (st, d.matrix, d.expected, d.found),
        (GK_ERR_DIMENSION, u32::from('l'), 2, 3)
    );

    let r = gk_force_request {
        objective: 7,
        ..base
    };
    assert_eq!(cycle(s, &r).0, GK_ERR_BAD_ENUM);

    let r = gk_force_request {
        objective: 2,
        budget: -1.0,
        ..base
    };
    let (st, _, d) = cycle(s, &r);
    assert_eq!((st, setting(&d).as_str()), (GK_ERR_BAD_ARGUMENT, "budget"));

    let r = gk_force_request {
        friction_use_len: 1,
        ..base
    };
    let (st, _, d) = cycle(s, &r);
    assert_eq!((st, d.expected, d.found), (GK_ERR_BUFFER_TOO_SMALL, 2, 1));

    let r = gk_force_request {
        wrench_len: 5,
        ..base
    };
    assert_eq!(cycle(s, &r).0, GK_ERR_DIMENSION);

    let mut a = core::mem::MaybeUninit::<gk_force_answer>::uninit();
    assert_eq!(
        gk_solver_forces(s, null(), a.as_mut_ptr(), null_mut()),
        GK_ERR_NULL_POINTER
    );
    assert_eq!(
        gk_solver_forces(s, &base, null_mut(), null_mut()),
        GK_ERR_NULL_POINTER
    );
    assert_eq!(
        gk_force_request_default(null_mut(), null_mut()),
        GK_ERR_NULL_POINTER
    );

    // Before a load.
    let mut sm2 = memory(gk_solver_size(1));
    let fresh = solver(&mut sm2, 1);
    assert_eq!(cycle(fresh, &base).0, GK_ERR_NOT_LOADED);

    // The new status has its message.
    // SAFETY: gk_status_str returns a static NUL-terminated string.
    let msg = unsafe { core::ffi::CStr::from_ptr(gk_status_str(26)) };
    assert!(msg.to_bytes().starts_with(b"a safety factor"));
}
