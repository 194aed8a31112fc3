//! Force closure (section 28.5.2): LP2 (frictional form closure, metric d*),
//! LP3 (control of internal forces) and the three-step Approximate Force
//! Closure Test, with the exact N(G) ∩ N(J^T) = 0 check of Definition 10.
//!
//! Both programs are solved here exactly as printed, with lambda free (its
//! tangential components have either sign; the cone rows bound it); the
//! full analysis solves the same programs in the coordinates of its own
//! null-space bases where that is no larger (the crate-private
//! `closure::reduced`):
//!
//! ```text
//! LP2: maximise d  s.t.  G lambda = 0,  F lambda - 1 d >= 0,  d >= 0,  e lambda <= n_c
//! LP3: maximise d  s.t.  G lambda = 0,  J^T lambda = 0,  E^T lambda - 1 d >= 0,
//!                        d >= 0,  e lambda <= n_c
//! ```
//!
//! (The chapter prints LP3's cone row as `E lambda - 1 d >= 0`; E is l x n_c,
//! so the row that type-checks is E^T lambda, the normal components.)
//! F is the composite face matrix of [`crate::cone`] and e selects the normal
//! components. Both are bounded (every face row has a positive normal part, so
//! `e lambda <= n_c` bounds d) and feasible (lambda = 0, d = 0), so an
//! outcome other than optimal can only be the pivot limit.

use crate::cone::{self, ConeSettings};
use crate::config::Settings;
use crate::error::Error;
use crate::linalg::real::Real;
pub use crate::lp::verify::{LpOutcome, VERIFY_FACTOR};
use crate::mat::Mat;
use crate::simplex::{Relation, SimplexSettings, SimplexWorkspace};
use crate::subspace::Subspaces;
use crate::system::System;

use super::force_verdict::lp2_verdict;
pub use super::force_verdict::{ForceClosure, NotForceClosed};
use super::reduced::{self, NullBases};

/// Buffers of LP2, LP3 and the contact-force programs: the simplex tableau
/// (`T` entries, `L` lines) and every contact's face rows at once (`F`
/// entries, at most 4 per face row), built once per program (or once per
/// [`crate::ContactForceSolver::load`]). `const fn new`, so it can be a
/// `static`.
#[derive(Debug, Clone)]
pub struct ForceWorkspace<const T: usize, const L: usize, const F: usize, R: Real = f64> {
    /// The simplex; after a solve it holds the solution (lambda first, then d).
    pub lp: SimplexWorkspace<T, L, R>,
    /// Face rows of every contact in order, each row's first l_i entries used.
    faces: Mat<F, R>,
    angles: cone::FaceAngles<R>,
}

impl<const T: usize, const L: usize, const F: usize, R: Real> Default
    for ForceWorkspace<T, L, F, R>
{
    fn default() -> Self {
        Self::new()
    }
}

impl<const T: usize, const L: usize, const F: usize, R: Real> ForceWorkspace<T, L, F, R> {
    /// Empty buffers.
    pub const fn new() -> Self {
        Self {
            lp: SimplexWorkspace::new(),
            faces: Mat::new(),
            angles: cone::FaceAngles::EMPTY,
        }
    }

    /// Builds the face rows F_i of every contact of `sys` (28.45, 28.46)
    /// into the workspace; `cone` must be valid.
    pub(crate) fn load_faces<const C: usize, const N: usize>(
        &mut self,
        sys: &System<C, N, R>,
        cone: &ConeSettings,
    ) -> Result<(), Error> {
        self.angles.set(cone.generators);
        cone::face_table(sys, cone, &self.angles, &mut self.faces)
    }

    /// The simplex and the face rows [`load_faces`](Self::load_faces)
    /// built (read them with [`cone::table_rows`]), borrowed apart.
    pub(crate) fn split(&mut self) -> (&mut SimplexWorkspace<T, L, R>, &Mat<F, R>) {
        (&mut self.lp, &self.faces)
    }
}

/// Faces at the shipped capacity: 16 SF contacts with n_g = 8 (2 n_g faces each).
pub const CAPS_FACES: usize = crate::caps::faces(crate::caps::CONTACTS, 8);
/// The force workspace at the shipped capacity (n_g = 8 on every contact;
/// larger n_g on fewer contacts fits while the faces add up to at most
/// [`CAPS_FACES`], else [`Error::Capacity`]).
pub type CapsForceWorkspace = ForceWorkspace<
    { crate::caps::force_entries(crate::caps::CONTACTS, crate::caps::JOINTS, 8) },
    { crate::caps::force_lines(crate::caps::CONTACTS, crate::caps::JOINTS, 8) },
    { crate::caps::face_entries(crate::caps::CONTACTS, 8) },
>;

/// The right-hand sides of an LP2-shaped program: `G lambda = rhs` (missing
/// entries are 0), `e lambda <= budget`, `d >= d_lower` (`-inf`: d free).
/// LP2 is `rhs = 0, budget = n_c, d_lower = 0`; the contact-force solve of
/// [`crate::ContactForceSolver`] is `rhs = -g`, d free.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lp2Program<'a, R: Real> {
    pub(crate) rhs: &'a [R],
    pub(crate) budget: R,
    pub(crate) d_lower: R,
}

/// Adds the rows `F_i lambda_i - d >= 0` of every contact (28.45, 28.46)
/// from the face rows in the workspace.
fn add_cone_rows<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    cone_settings: &ConeSettings,
    d: usize,
    ws: &mut ForceWorkspace<T, L, F, R>,
) -> Result<(), Error> {
    for (offset, face) in cone::table_rows(sys, cone_settings, &ws.faces) {
        ws.lp.add_row_with(Relation::Ge, R::ZERO, |row| {
            if let Some(dst) = row.get_mut(offset..) {
                crate::mat::copy_into(dst, face);
            }
            if let Some(x) = row.get_mut(d) {
                *x = -R::ONE;
            }
        })?;
    }
    Ok(())
}

/// Adds `G lambda = rhs` (rhs of length n_nu).
pub(crate) fn add_equilibrium<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    rhs: &[R],
    lp: &mut SimplexWorkspace<T, L, R>,
) -> Result<(), Error> {
    for a in 0..sys.n_nu() {
        let b = rhs.get(a).copied().unwrap_or(R::ZERO);
        lp.add_row_with(Relation::Eq, b, |row| {
            for (x, &g) in row.iter_mut().zip(sys.g.row(a)) {
                *x = g;
            }
        })?;
    }
    Ok(())
}

/// Adds `e lambda <= budget` (the sum of the normal components).
pub(crate) fn add_budget<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    budget: R,
    lp: &mut SimplexWorkspace<T, L, R>,
) -> Result<(), Error> {
    lp.add_row_with(Relation::Le, budget, |row| {
        for b in sys.blocks() {
            if let Some(x) = row.get_mut(b.offset) {
                *x = R::ONE;
            }
        }
    })?;
    Ok(())
}

/// Starts an LP in lambda (l free variables) and d (index l, objective 1).
fn begin<const C: usize, const N: usize, const T: usize, const L: usize, R: Real>(
    sys: &System<C, N, R>,
    rows: usize,
    d_lower: R,
    lp: &mut SimplexWorkspace<T, L, R>,
) -> Result<usize, Error> {
    sys.require_contacts()?;
    begin_free(sys.l(), rows, d_lower, lp)
}

/// Starts an LP in `free` free variables and d (index `free`, objective 1,
/// `d >= d_lower`) with room for `rows` rows; returns d's index.
pub(super) fn begin_free<const T: usize, const L: usize, R: Real>(
    free: usize,
    rows: usize,
    d_lower: R,
    lp: &mut SimplexWorkspace<T, L, R>,
) -> Result<usize, Error> {
    crate::lp::check_lp_capacity::<T, L>(free + 1, rows)?;
    lp.begin(free + 1)?;
    for k in 0..free {
        lp.set_bounds(k, R::NEG_INFINITY, R::INFINITY)?;
    }
    lp.set_bounds(free, d_lower, R::INFINITY)?;
    lp.set_objective_coef(free, R::ONE)?;
    Ok(free)
}

/// LP2: the frictional form closure metric d* (Definition 9).
pub fn lp2<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    cone_settings: &ConeSettings,
    lp_settings: &SimplexSettings,
    ws: &mut ForceWorkspace<T, L, F, R>,
) -> Result<LpOutcome, Error> {
    cone_settings.validate()?;
    lp_settings.validate()?;
    lp2_checked(sys, cone_settings, lp_settings, ws)
}

/// [`lp2`] with settings already validated.
fn lp2_checked<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    cone_settings: &ConeSettings,
    lp_settings: &SimplexSettings,
    ws: &mut ForceWorkspace<T, L, F, R>,
) -> Result<LpOutcome, Error> {
    ws.load_faces(sys, cone_settings)?;
    let program = Lp2Program {
        rhs: &[],
        budget: R::from_f64(sys.n_c() as f64),
        d_lower: R::ZERO,
    };
    solve_lp2(sys, &program, cone_settings, lp_settings, ws)
}

/// Solves an LP2-shaped program on the face rows already in `ws`
/// ([`ForceWorkspace::load_faces`] of the same `sys` and cone), with
/// validated settings, and checks the point against the printed program.
pub(crate) fn solve_lp2<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    program: &Lp2Program<'_, R>,
    cone_settings: &ConeSettings,
    lp_settings: &SimplexSettings,
    ws: &mut ForceWorkspace<T, L, F, R>,
) -> Result<LpOutcome, Error> {
    let faces = ws.faces.rows();
    let Lp2Program {
        rhs,
        budget,
        d_lower,
    } = *program;
    let d = begin(sys, sys.n_nu() + faces + 1, d_lower, &mut ws.lp)?;
    add_equilibrium(sys, rhs, &mut ws.lp)?;
    add_cone_rows(sys, cone_settings, d, ws)?;
    add_budget(sys, budget, &mut ws.lp)?;
    let r = ws.lp.solve(lp_settings)?;
    // Independent check of the point against the printed program.
    let x = ws.lp.solution();
    let violation = super::force_check::lp2_point(
        sys,
        program,
        cone::table_rows(sys, cone_settings, &ws.faces),
        x.get(..d).unwrap_or(x),
        ws.lp.value(d),
    );
    Ok(LpOutcome::verified(r, violation, lp_settings))
}

/// LP3: d* > 0 when an internal force with positive normal components
/// lies in N(G) ∩ N(J^T), that is, cannot be controlled by the joints.
pub fn lp3<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    lp_settings: &SimplexSettings,
    ws: &mut ForceWorkspace<T, L, F, R>,
) -> Result<LpOutcome, Error> {
    lp_settings.validate()?;
    lp3_checked(sys, lp_settings, &mut ws.lp)
}

/// [`lp3`] with settings already validated.
fn lp3_checked<const C: usize, const N: usize, const T: usize, const L: usize, R: Real>(
    sys: &System<C, N, R>,
    lp_settings: &SimplexSettings,
    lp: &mut SimplexWorkspace<T, L, R>,
) -> Result<LpOutcome, Error> {
    let (n_nu, n_q, n_c) = (sys.n_nu(), sys.n_q(), sys.n_c());
    let d = begin(sys, n_nu + n_q + n_c + 1, R::ZERO, lp)?;
    add_equilibrium(sys, &[], lp)?;
    for q in 0..n_q {
        lp.add_row_with(Relation::Eq, R::ZERO, |row| {
            for (k, x) in row.iter_mut().take(d).enumerate() {
                *x = sys.j.get(k, q);
            }
        })?;
    }
    for b in sys.blocks() {
        lp.add_row_with(Relation::Ge, R::ZERO, |row| {
            if let Some(x) = row.get_mut(b.offset) {
                *x = R::ONE;
            }
            if let Some(x) = row.get_mut(d) {
                *x = -R::ONE;
            }
        })?;
    }
    add_budget(sys, R::from_f64(n_c as f64), lp)?;
    let r = lp.solve(lp_settings)?;
    // Independent check of the point against the printed program.
    let x = lp.solution();
    let violation = super::force_check::lp3_point(sys, x.get(..d).unwrap_or(x), lp.value(d));
    Ok(LpOutcome::verified(r, violation, lp_settings))
}

/// The Approximate Force Closure Test: rank(G) (from `sub`), LP2, LP3, and
/// the exact N(G) ∩ N(J^T) = 0 check (from `sub`). LP3 is solved only when
/// N(G) ∩ N(J^T) != 0; otherwise its d* = 0 is implied and it is skipped
/// ([`ForceClosure::lp3_skipped`]). `sub` must be the
/// [`crate::subspace::analyze`] result of the same `sys`.
pub fn force_closure<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    sub: &Subspaces,
    settings: &Settings,
    cone_settings: &ConeSettings,
    lp_settings: &SimplexSettings,
    ws: &mut ForceWorkspace<T, L, F, R>,
) -> Result<ForceClosure, Error> {
    settings.validate()?;
    cone_settings.validate()?;
    lp_settings.validate()?;
    let config = crate::Config {
        tolerances: *settings,
        cone: *cone_settings,
        lp: *lp_settings,
    };
    force_closure_checked(sys, sub, &config, ws, None::<&mut NullBases<'_, 0, R>>)
}

/// [`force_closure`] with a validated configuration; with `bases` (the
/// null-space bases of the same analysis) LP2 and LP3 are solved in their
/// coordinates where that needs no more of the simplex's buffer
/// ([`super::reduced`]).
pub(crate) fn force_closure_checked<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    const B: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    sub: &Subspaces,
    config: &crate::Config,
    ws: &mut ForceWorkspace<T, L, F, R>,
    mut bases: Option<&mut NullBases<'_, B, R>>,
) -> Result<ForceClosure, Error> {
    if sub.n_nu != sys.n_nu() || sub.l != sys.l() || sub.n_q != sys.n_q() {
        return Err(Error::Dimension {
            name: 'G',
            expected: sys.l(),
            found: sub.l,
        });
    }
    let n_nu = sys.n_nu();
    let controllable = sub.nullity.g_jt == 0;
    let mut out = ForceClosure {
        rank_g: sub.rank.g,
        lp2: None,
        d_lp2: None,
        frictional_form_closure: false,
        lp3: None,
        d_lp3: None,
        lp3_skipped: false,
        internal_forces_controllable: controllable,
        closed: false,
        reason: None,
        marginal: false,
    };
    let band = |d: Option<f64>| {
        d.is_some_and(|d| R::in_band(R::from_f64(d), R::from_f64(config.tolerances.closed_tol)))
    };
    if sub.rank.g < n_nu {
        out.reason = Some(NotForceClosed::RankDeficient {
            rank: sub.rank.g,
            n_nu,
        });
        return Ok(out);
    }
    let (l, n_c) = (sys.l(), sys.n_c());
    let r2 = match bases.as_deref_mut() {
        Some(b)
            if b.fits(l, l.saturating_sub(sub.rank.g), b.null_g)
                && reduced::reduces(
                    b.null_g.cols(),
                    cone::friction_rows(sys, &config.cone),
                    l,
                    n_nu,
                ) =>
        {
            reduced::lp2(sys, &config.cone, &config.lp, ws, b)?
        }
        _ => lp2_checked(sys, &config.cone, &config.lp, ws)?,
    };
    out.lp2 = Some(r2);
    out.d_lp2 = r2.d;
    out.marginal = band(r2.d);
    if let Err(reason) = lp2_verdict(&r2, config.tolerances.closed_tol) {
        out.reason = Some(reason);
        return Ok(out);
    }
    out.frictional_form_closure = true;
    if controllable {
        // N(G) ∩ N(J^T) = 0: LP3's only feasible lambda is 0, d* = 0.
        out.lp3_skipped = true;
        out.d_lp3 = Some(0.0);
    } else {
        let k = sub.nullity.g_jt;
        let r3 = match bases {
            Some(b)
                if b.fits(l, k, b.null_g_jt) && reduced::reduces(k, n_c, l, n_nu + sys.n_q()) =>
            {
                reduced::lp3(sys, &config.lp, &mut ws.lp, b)?
            }
            _ => lp3_checked(sys, &config.lp, &mut ws.lp)?,
        };
        out.lp3 = Some(r3);
        out.d_lp3 = r3.d;
        out.marginal |= band(r3.d);
    }
    if controllable {
        out.closed = true;
    } else {
        out.reason = Some(NotForceClosed::UncontrollableInternalForces {
            dim: sub.nullity.g_jt,
        });
    }
    Ok(out)
}
