//! The contact-force solve a hand controller runs every cycle, with its
//! whole request (the kernel's `ContactForceSolver::forces`): the least
//! grip or the margin for a budget, a safety factor s on friction, and
//! optional normal-force and joint-torque limits. `gk_solver_resist` is the
//! margin objective of this call with s = 1 and no limits.

use grasp_kernel::controller::{Blocking, ForceRequest, Objective};
use grasp_kernel::{ContactForces, Error, Real};

use crate::Scalar;

use crate::analysis::{gk_lp, nan_or, outcome_lp};
use crate::object;
use crate::solver::{gk_resist, gk_solver, room, with_solver, write_lambda_tau};
use crate::status::{from_error, gk_error_detail, gk_status};

/// Which contact forces among those that hold the object.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_objective {
    /// The least grip: minimise the sum of the normal forces.
    GK_OBJECTIVE_GRIP = 1,
    /// The deepest inside the cones: maximise the smallest face slack d
    /// with the normal forces summing to at most `budget`.
    GK_OBJECTIVE_MARGIN = 2,
}

/// The families of limits that block a cycle that is not resisted
/// (`gk_force_answer::blocked_by` is a bitwise OR of these).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_blocking {
    /// `G lambda = -g` itself: g is outside the range of G.
    GK_BLOCKED_EQUILIBRIUM = 1,
    /// A cone face: friction (with mu / s) cannot hold the load.
    GK_BLOCKED_FRICTION = 2,
    /// `f_min` or `f_max`.
    GK_BLOCKED_FORCE_LIMITS = 4,
    /// A joint torque limit.
    GK_BLOCKED_TORQUE_LIMITS = 8,
    /// The budget on the normal forces (margin objective).
    GK_BLOCKED_BUDGET = 16,
}

/// One cycle's request: the external wrench, the objective, the safety
/// factor and the limits, and where to write lambda, tau and the friction
/// use. `gk_force_request_default` fills the least grip with s = 1, no
/// limits and no arrays. A limit array is NULL with length 0 (no limit) or
/// has one entry per contact (`f_min`, `f_max`) or per joint (`tau_max`);
/// an entry of +INFINITY in `f_max` or `tau_max` is no limit there.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct gk_force_request {
    /// The external wrench g on the object: n_nu doubles, order (f, m).
    pub wrench: *const f64,
    /// Entries of `wrench` (must be n_nu).
    pub wrench_len: usize,
    /// A `gk_objective` value.
    pub objective: u32,
    /// Margin objective only: bound on the sum of the normal forces, in
    /// (0, max magnitude]. Ignored for the grip.
    pub budget: f64,
    /// s >= 1: every cone's mu (and, soft fingers, b upsilon) is divided by
    /// s, so the forces found would still hold with friction s times
    /// smaller. The default is 1.
    pub safety: f64,
    /// Lower bounds on the normal forces (finite, >= 0); none: 0 for the
    /// grip, no bound for the margin.
    pub f_min: *const f64,
    /// Entries of `f_min` (0 or n_c).
    pub f_min_len: usize,
    /// Upper bounds on the normal forces (> 0).
    pub f_max: *const f64,
    /// Entries of `f_max` (0 or n_c).
    pub f_max_len: usize,
    /// Bounds on the joint loads, |(J^T lambda)_j| <= tau_max_j (> 0).
    pub tau_max: *const f64,
    /// Entries of `tau_max` (0 or n_q).
    pub tau_max_len: usize,
    /// Output: l doubles, the wrench intensities lambda.
    pub lambda: *mut f64,
    /// Capacity of `lambda` (at least l).
    pub lambda_len: usize,
    /// Output: n_q doubles, the joint loads tau = J^T lambda.
    pub tau: *mut f64,
    /// Capacity of `tau` (at least n_q; NULL allowed when n_q = 0).
    pub tau_len: usize,
    /// Optional output (NULL: not written): n_c doubles, each contact's
    /// friction use |lambda_t| / (mu lambda_n) on its exact Coulomb cone
    /// (the true mu, not mu / s; at most 1 / s inside the program's cones);
    /// NaN for a frictionless contact or where mu lambda_n is not positive.
    pub friction_use: *mut f64,
    /// Capacity of `friction_use` (at least n_c when it is not NULL).
    pub friction_use_len: usize,
}

/// One cycle's answer of `gk_solver_forces` (the arrays went to the
/// request's).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct gk_force_answer {
    /// Resisted or not.
    pub resist: gk_resist,
    /// The LP's outcome.
    pub lp: gk_lp,
    /// `margin` was computed (margin objective, a verified optimum).
    pub has_margin: bool,
    /// d*, the smallest face slack; NaN when not computed.
    pub margin: f64,
    /// `grip` was computed (a verified optimum).
    pub has_grip: bool,
    /// The sum of the normal forces of lambda (the least grip for the grip
    /// objective); NaN when not computed.
    pub grip: f64,
    /// When not resisted: the `gk_blocking` families of limits that block,
    /// OR-ed; 0 when resisted and for the simplex's own outcomes.
    pub blocked_by: u32,
    /// The solve started from the last cycle's basis.
    pub warm: bool,
    /// The program was solved in the coordinates of N(G) (a cold cycle;
    /// its point checked against the printed program like every other).
    pub null_space: bool,
    /// Entries written to `lambda` (l).
    pub l: usize,
    /// Entries written to `tau` (n_q).
    pub n_q: usize,
    /// Entries written to `friction_use` (n_c; 0 when it is NULL).
    pub n_c: usize,
}

/// Fills `*request` with the least grip, s = 1, no limits and no arrays
/// (every pointer NULL, every length 0): set the wrench and the output
/// arrays, then call `gk_solver_forces`.
#[unsafe(no_mangle)]
pub extern "C" fn gk_force_request_default(
    request: *mut gk_force_request,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::write(
        request,
        gk_force_request {
            wrench: core::ptr::null(),
            wrench_len: 0,
            objective: gk_objective::GK_OBJECTIVE_GRIP as u32,
            budget: 0.0,
            safety: 1.0,
            f_min: core::ptr::null(),
            f_min_len: 0,
            f_max: core::ptr::null(),
            f_max_len: 0,
            tau_max: core::ptr::null(),
            tau_max_len: 0,
            lambda: core::ptr::null_mut(),
            lambda_len: 0,
            tau: core::ptr::null_mut(),
            tau_len: 0,
            friction_use: core::ptr::null_mut(),
            friction_use_len: 0,
        },
    );
    object::finish(r, detail)
}

/// The kernel objective of a C value (`GK_ERR_BAD_ENUM` otherwise).
fn objective(o: u32, budget: f64) -> Result<Objective, gk_error_detail> {
    match o {
        1 => Ok(Objective::Grip),
        2 => Ok(Objective::Margin { budget }),
        _ => Err(gk_error_detail::of(gk_status::GK_ERR_BAD_ENUM).named("objective")),
    }
}

/// `blocked_by` of a kernel `Blocking`.
fn blocked_by(b: Option<Blocking>) -> u32 {
    let Some(b) = b else { return 0 };
    [
        (b.equilibrium, gk_blocking::GK_BLOCKED_EQUILIBRIUM),
        (b.friction, gk_blocking::GK_BLOCKED_FRICTION),
        (b.force_limits, gk_blocking::GK_BLOCKED_FORCE_LIMITS),
        (b.torque_limits, gk_blocking::GK_BLOCKED_TORQUE_LIMITS),
        (b.budget, gk_blocking::GK_BLOCKED_BUDGET),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .fold(0, |bits, (_, flag)| bits | *flag as u32)
}

fn answer(
    f: Result<ContactForces<'_, Scalar>, Error>,
    req: &gk_force_request,
) -> Result<gk_force_answer, gk_error_detail> {
    let f = f.map_err(|e| from_error(&e))?;
    let use_ = f.friction_use();
    let n_c = if req.friction_use.is_null() {
        0
    } else {
        room(use_.len(), req.friction_use_len)?;
        use_.len()
    };
    write_lambda_tau(&f, (req.lambda, req.lambda_len), (req.tau, req.tau_len))?;
    let out = object::doubles_mut(req.friction_use, n_c)?;
    out.iter_mut()
        .zip(use_)
        .for_each(|(d, s)| *d = s.map_or(f64::NAN, Scalar::to_f64));
    let ((has_margin, margin), (has_grip, grip)) = (nan_or(f.margin), nan_or(f.grip));
    Ok(gk_force_answer {
        resist: gk_resist::of(f.status),
        lp: outcome_lp(Some(&f.lp)),
        has_margin,
        margin,
        has_grip,
        grip,
        // The kernel gives a reason only for a cycle it cannot resist.
        blocked_by: blocked_by(f.reason),
        warm: f.warm,
        null_space: f.null_space,
        l: f.lambda().len(),
        n_q: f.tau().len(),
        n_c,
    })
}

/// One controller cycle with the whole request: the contact forces holding
/// the object against the request's wrench as it asks (objective, safety
/// factor, limits), lambda, tau and the friction use written to its arrays
/// and the verdict to `*out`. Starts from the last cycle's basis when the
/// program has the same shape and the warm start is on (the answer is
/// certified as a cold solve's). Not resisting is an outcome
/// (`out->resist`, `out->blocked_by`), not an error. Errors:
/// `GK_ERR_NOT_LOADED` before `gk_solver_load`; `GK_ERR_BAD_ENUM` for an
/// unknown objective; `GK_ERR_BAD_LIMIT` for a safety factor or limit out
/// of range (`detail->contact` or `detail->joint` names it, `setting` says
/// which); `GK_ERR_BAD_ARGUMENT` for the budget; `GK_ERR_DIMENSION` for an
/// array of the wrong length.
#[unsafe(no_mangle)]
pub extern "C" fn gk_solver_forces(
    solver: *mut gk_solver,
    request: *const gk_force_request,
    out: *mut gk_force_answer,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::check_ptr(out).and_then(|()| {
        let req = object::read(request)?;
        let (w, n) = crate::solver::wrench(req.wrench, req.wrench_len)?;
        let g = w.get(..n).unwrap_or(&[]);
        // Limit arrays of more entries than any capacity has are refused
        // before they are read (a dimension error follows for any other
        // wrong length).
        let cap = grasp_kernel::caps::CONTACTS.max(grasp_kernel::caps::JOINTS);
        let list = |p: *const f64, n: usize, name: u32| {
            if n > cap {
                let mut d = gk_error_detail::sizes(gk_status::GK_ERR_DIMENSION, cap, n);
                d.matrix = name;
                return Err(d);
            }
            object::doubles(p, n)
        };
        let request = ForceRequest {
            objective: objective(req.objective, req.budget)?,
            safety: req.safety,
            f_min: list(req.f_min, req.f_min_len, u32::from('l'))?,
            f_max: list(req.f_max, req.f_max_len, u32::from('u'))?,
            tau_max: list(req.tau_max, req.tau_max_len, u32::from('t'))?,
        };
        let v = with_solver(
            solver,
            |s| answer(s.forces(g, &request), &req),
            |s| answer(s.forces(g, &request), &req),
        )?;
        object::write(out, v)
    });
    object::finish(r, detail)
}
