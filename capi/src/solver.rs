//! The per-cycle contact-force solve of a hand controller (the kernel's
//! `ContactForceSolver`): lambda with G lambda = -g deepest inside the
//! linearised friction cones (28.26 with LP2's program), tau = J^T lambda.

use core::ffi::c_void;

use grasp_kernel::caps::{Shipped, Small};
use grasp_kernel::{ContactForceSolver, ContactForces, Error, Real, Resist};

use crate::Scalar;

use crate::analysis::{gk_analyzer, gk_lp, nan_or, outcome_lp, with_analyzer};
use crate::grasp::{GraspRef, gk_grasp, grasp_ref};
use crate::matrices::{gk_matrices, with_matrices};
use crate::object::{self, Kind, gk_preset};
use crate::status::{from_error, gk_error_detail, gk_status};

/// A contact-force solver in caller memory (opaque; see `gk_solver_init`).
pub struct gk_solver {
    _opaque: [u8; 0],
}

/// Whether the grasp resists the wrench. An outcome, not an error.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum gk_resist {
    /// lambda is inside every cone (margin >= -closed_tol).
    GK_RESISTED = 1,
    /// No lambda within the cones and the budget balances g.
    GK_CANNOT_RESIST = 2,
    /// The simplex stopped without an answer (see `lp`).
    GK_RESIST_SOLVER = 3,
    /// The LP's point failed the independent check: no verdict.
    GK_RESIST_INACCURATE = 4,
}

/// One cycle's request: the external wrench and where to write lambda, tau.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct gk_resist_request {
    /// The external wrench g on the object: n_nu doubles, order (f, m).
    pub wrench: *const f64,
    /// Entries of `wrench` (must be n_nu).
    pub wrench_len: usize,
    /// Bound on the sum of the normal forces, in (0, max magnitude].
    pub budget: f64,
    /// Output: l doubles, the wrench intensities lambda.
    pub lambda: *mut f64,
    /// Capacity of `lambda` (at least l).
    pub lambda_len: usize,
    /// Output: n_q doubles, the joint loads tau = J^T lambda.
    pub tau: *mut f64,
    /// Capacity of `tau` (at least n_q; NULL allowed when n_q = 0).
    pub tau_len: usize,
}

/// One cycle's answer (lambda and tau went to the request's arrays).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct gk_forces {
    /// Resisted or not.
    pub resist: gk_resist,
    /// The LP's outcome.
    pub lp: gk_lp,
    /// `margin` was computed (a verified optimum).
    pub has_margin: bool,
    /// d*, the smallest face slack; NaN when not computed.
    pub margin: f64,
    /// Entries written to `lambda` (l).
    pub l: usize,
    /// Entries written to `tau` (n_q).
    pub n_q: usize,
}

fn size_align(preset: u32) -> (usize, usize) {
    match object::preset(preset) {
        Ok(gk_preset::GK_PRESET_SMALL) => {
            object::layout::<ContactForceSolver<Small, crate::Scalar>>()
        }
        Ok(gk_preset::GK_PRESET_SHIPPED) => {
            object::layout::<ContactForceSolver<Shipped, crate::Scalar>>()
        }
        Err(_) => (0, 0),
    }
}

/// Bytes a solver of `preset` needs; 0 for an unknown preset. Equal to
/// `GK_SOLVER_SMALL_SIZE` / `GK_SOLVER_SHIPPED_SIZE`.
#[unsafe(no_mangle)]
pub extern "C" fn gk_solver_size(preset: u32) -> usize {
    size_align(preset).0
}

/// Alignment a solver's memory needs; 0 for an unknown preset.
#[unsafe(no_mangle)]
pub extern "C" fn gk_solver_align(preset: u32) -> usize {
    size_align(preset).1
}

/// Places a solver of `preset` with the default configuration, nothing
/// loaded, into the caller's `mem` of `size` bytes; `*out` is the handle.
/// On error `*detail` (when non-NULL) says why: for a too-small or
/// misaligned `mem`, `expected` is the size or alignment needed.
#[unsafe(no_mangle)]
pub extern "C" fn gk_solver_init(
    mem: *mut c_void,
    size: usize,
    preset: u32,
    out: *mut *mut gk_solver,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::init_zeroed::<
        ContactForceSolver<Small, crate::Scalar>,
        ContactForceSolver<Shipped, crate::Scalar>,
        _,
    >(mem, size, preset, Kind::Solver, out);
    object::finish(r, detail)
}

/// Runs `small` or `shipped` on the solver behind `h` at its preset: a
/// solver's own object, or an analyzer's (a handle from
/// `gk_analyzer_solver` is the analyzer's address).
pub(crate) fn with_solver<R>(
    h: *mut gk_solver,
    small: impl FnOnce(&mut ContactForceSolver<Small, crate::Scalar>) -> Result<R, gk_error_detail>,
    shipped: impl FnOnce(&mut ContactForceSolver<Shipped, crate::Scalar>) -> Result<R, gk_error_detail>,
) -> Result<R, gk_error_detail> {
    if object::tag(h.cast(), Kind::Analyzer).is_ok() {
        return with_analyzer(h.cast(), |a| small(a.solver()), |a| shipped(a.solver()));
    }
    match object::tag(h.cast(), Kind::Solver)? {
        // SAFETY: `tag` checked a solver of this preset is there; the call
        // holds the only reference for its duration.
        gk_preset::GK_PRESET_SMALL => small(unsafe { object::value_mut(h.cast()) }),
        // SAFETY: as above.
        gk_preset::GK_PRESET_SHIPPED => shipped(unsafe { object::value_mut(h.cast()) }),
    }
}

/// The contact-force solver that lives in `analyzer` (the kernel's
/// `Analyzer::solver`), as a handle for every `gk_solver_*` call: the
/// analysis borrows the solver's largest buffers, so a controller that
/// runs both needs the analyzer's memory only (`GK_ANALYZER_*_SIZE`), not a
/// solver's as well. The handle is the analyzer's address, valid as long
/// as the analyzer. The two never run at once: `gk_analyze` unloads the
/// solver (its next cycle is `GK_ERR_NOT_LOADED` until `gk_solver_load`),
/// keeping its last basis and its own configuration (`gk_solver_set_config`
/// on this handle; the analyzer's is apart).
#[unsafe(no_mangle)]
pub extern "C" fn gk_analyzer_solver(
    analyzer: *mut gk_analyzer,
    out: *mut *mut gk_solver,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::tag(analyzer.cast_const().cast(), Kind::Analyzer)
        .and_then(|_| object::write(out, analyzer.cast::<gk_solver>()));
    object::finish(r, detail)
}

fn kernel(r: Result<(), Error>) -> Result<(), gk_error_detail> {
    r.map_err(|e| from_error(&e))
}

/// Loads a grasp given by its geometry (same preset): G, J and every
/// friction face are built here, when the geometry changes. On error
/// nothing stays loaded.
#[unsafe(no_mangle)]
pub extern "C" fn gk_solver_load(
    solver: *mut gk_solver,
    grasp: *const gk_grasp,
    detail: *mut gk_error_detail,
) -> gk_status {
    let mismatch = || gk_error_detail::of(gk_status::GK_ERR_PRESET_MISMATCH);
    let r = grasp_ref(grasp).and_then(|g| {
        with_solver(
            solver,
            |s| match g {
                GraspRef::Small(g) => kernel(s.load(g)),
                GraspRef::Shipped(_) => Err(mismatch()),
            },
            |s| match g {
                GraspRef::Shipped(g) => kernel(s.load(g)),
                GraspRef::Small(_) => Err(mismatch()),
            },
        )
    });
    object::finish(r, detail)
}

/// Loads a grasp given by its matrices G and J (see `gk_matrices`).
#[unsafe(no_mangle)]
pub extern "C" fn gk_solver_load_matrices(
    solver: *mut gk_solver,
    matrices: *const gk_matrices,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = with_matrices(matrices, &mut |m| {
        with_solver(
            solver,
            |s| kernel(s.load_matrices(m)),
            |s| kernel(s.load_matrices(m)),
        )
    });
    object::finish(r, detail)
}

impl gk_resist {
    /// The C value of a kernel status.
    pub(crate) fn of(status: Resist) -> Self {
        match status {
            Resist::Resisted => gk_resist::GK_RESISTED,
            Resist::CannotResist => gk_resist::GK_CANNOT_RESIST,
            Resist::Solver(_) => gk_resist::GK_RESIST_SOLVER,
            Resist::Inaccurate => gk_resist::GK_RESIST_INACCURATE,
        }
    }
}

/// Writes a cycle's lambda and tau to the caller's `(pointer, capacity)`
/// arrays; `GK_ERR_BUFFER_TOO_SMALL` (nothing written) when one is short.
pub(crate) fn write_lambda_tau(
    f: &ContactForces<'_, Scalar>,
    lambda_out: (*mut f64, usize),
    tau_out: (*mut f64, usize),
) -> Result<(), gk_error_detail> {
    let (lambda, tau) = (f.lambda(), f.tau());
    room(lambda.len(), lambda_out.1)?;
    room(tau.len(), tau_out.1)?;
    let out = object::doubles_mut(lambda_out.0, lambda.len())?;
    out.iter_mut()
        .zip(lambda)
        .for_each(|(d, s)| *d = s.to_f64());
    let out = object::doubles_mut(tau_out.0, tau.len())?;
    out.iter_mut().zip(tau).for_each(|(d, s)| *d = s.to_f64());
    Ok(())
}

/// `GK_ERR_BUFFER_TOO_SMALL` (`expected` = `need`, `found` = `have`) when
/// an output array of `have` entries is shorter than `need`.
pub(crate) fn room(need: usize, have: usize) -> Result<(), gk_error_detail> {
    if have < need {
        return Err(gk_error_detail::sizes(
            gk_status::GK_ERR_BUFFER_TOO_SMALL,
            need,
            have,
        ));
    }
    Ok(())
}

/// The request's wrench in the kernel's scalar, and its length: at most 6
/// doubles read (more is `GK_ERR_DIMENSION` on 'g'; the kernel checks the
/// length against n_nu).
pub(crate) fn wrench(p: *const f64, len: usize) -> Result<([Scalar; 6], usize), gk_error_detail> {
    let g = object::doubles(p, len.min(6))?;
    if len > 6 {
        let mut d = gk_error_detail::sizes(gk_status::GK_ERR_DIMENSION, 6, len);
        d.matrix = u32::from('g');
        return Err(d);
    }
    let mut w = [Scalar::ZERO; 6];
    w.iter_mut()
        .zip(g)
        .for_each(|(d, &s)| *d = Scalar::from_f64(s));
    Ok((w, g.len()))
}

fn answer(
    f: Result<ContactForces<'_, Scalar>, Error>,
    req: &gk_resist_request,
) -> Result<gk_forces, gk_error_detail> {
    let f = f.map_err(|e| from_error(&e))?;
    write_lambda_tau(&f, (req.lambda, req.lambda_len), (req.tau, req.tau_len))?;
    let (has_margin, margin) = nan_or(f.margin);
    Ok(gk_forces {
        resist: gk_resist::of(f.status),
        lp: outcome_lp(Some(&f.lp)),
        has_margin,
        margin,
        l: f.lambda().len(),
        n_q: f.tau().len(),
    })
}

/// One controller cycle: the contact forces resisting the request's wrench
/// within its budget, lambda and tau written to the request's arrays and
/// the verdict to `*out`. Not resisting is an outcome (`out->resist`), not
/// an error. `GK_ERR_NOT_LOADED` before `gk_solver_load`.
#[unsafe(no_mangle)]
pub extern "C" fn gk_solver_resist(
    solver: *mut gk_solver,
    request: *const gk_resist_request,
    out: *mut gk_forces,
    detail: *mut gk_error_detail,
) -> gk_status {
    let r = object::check_ptr(out).and_then(|()| {
        let req = object::read(request)?;
        let (w, n) = wrench(req.wrench, req.wrench_len)?;
        let g = w.get(..n).unwrap_or(&[]);
        let v = with_solver(
            solver,
            |s| answer(s.resist(g, req.budget), &req),
            |s| answer(s.resist(g, req.budget), &req),
        )?;
        object::write(out, v)
    });
    object::finish(r, detail)
}
