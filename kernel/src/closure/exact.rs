//! Frictional form closure and force closure for the exact (quadratic)
//! friction cones, decided by bracketing them between polyhedral cones
//! (section 28.5.2; the chapter gives only the linearised test and notes
//! that exact nonlinear tests exist, reference \[30\]).
//!
//! The exact cones of a contact, for lambda_i = (f_n, f_t, f_o[, m_n]):
//! - HF: `|(f_t, f_o)| <= mu f_n` (Coulomb's law; planar: `|f_t| <= mu f_n`,
//!   which the planar cone (28.47) already is);
//! - SF, the chapter's decoupled soft-finger model with a quadratic
//!   tangential part: `|(f_t, f_o)| / mu + |m_n| / (b upsilon) <= f_n`;
//! - PwoF: `f_n >= 0`.
//!
//! Every n_g-generator inscribed cone (28.43, 28.44) lies inside the exact
//! one, and every circumscribed cone (generators scaled by 1 / cos(pi / n_g))
//! contains it: for SF both bipyramids are the convex hull of a polygon
//! inside / around the friction disc and the torsion apexes. So LP2 on the
//! inscribed cone with d* > closed_tol proves the exact cone closed (its
//! point is strictly inside every exact cone), and LP2 on the circumscribed
//! cone with d* <= closed_tol proves it not closed (a point strictly inside
//! every exact cone would be strictly inside every circumscribed one). n_g
//! runs through [`REFINEMENT`] until one of the two decides. When the faces
//! of the next n_g exceed the workspace (its face capacity is a total over
//! contacts, so fewer contacts refine further), the largest n_g between the
//! last one and it that fits is the last step. When that or n_g = 64 does
//! not decide, the verdict is [`ExactVerdict::Undecided`] with the last
//! bracket.
//!
//! A verdict rests only on an LP outcome that passed the independent check
//! of [`crate::lp::verify`] (its optimal point re-checked against the
//! printed program); an unverified outcome decides nothing.

use crate::cone::{self, Approximation, ConeSettings};
use crate::config::{Config, Settings};
use crate::error::Error;
use crate::force::{self, ForceClosure, ForceWorkspace, LpOutcome};
use crate::linalg::real::Real;
use crate::simplex::SimplexSettings;
use crate::subspace::Subspaces;
use crate::system::System;

/// The n_g of the bracket, in the order tried.
pub const REFINEMENT: [usize; 4] = [8, 16, 32, 64];

/// A verdict for the exact cones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExactVerdict {
    /// Proved closed.
    Closed,
    /// Proved not closed.
    NotClosed,
    /// Neither bracket decided at the largest n_g that fits.
    Undecided,
}

impl ExactVerdict {
    /// The JSON / CSV name: `closed`, `not_closed`, `undecided`.
    pub fn name(self) -> &'static str {
        match self {
            ExactVerdict::Closed => "closed",
            ExactVerdict::NotClosed => "not_closed",
            ExactVerdict::Undecided => "undecided",
        }
    }
}

impl core::fmt::Display for ExactVerdict {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The exact-cone verdicts of one grasp and the bracket they rest on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactClosure {
    /// Frictional form closure (Definition 9) for the exact cones.
    pub frictional_form_closure: ExactVerdict,
    /// Force closure (Definition 10) for the exact cones: frictional form
    /// closure and the exact N(G) ∩ N(J^T) = 0 check (not closed when that
    /// check fails, whatever the cones).
    pub force_closure: ExactVerdict,
    /// n_g of the last bracket solved (the one that decided); `None` when
    /// none was solved (rank(G) < n_nu decides, or n_g = 8 does not fit).
    pub generators: Option<usize>,
    /// LP2's verified d* with the inscribed cone at `generators`.
    pub d_inscribed: Option<f64>,
    /// LP2's verified d* with the circumscribed cone at `generators`.
    pub d_circumscribed: Option<f64>,
}

impl ExactClosure {
    /// rank(G) < n_nu: not closed for any cone, no LP solved.
    const RANK_DEFICIENT: ExactClosure = ExactClosure {
        frictional_form_closure: ExactVerdict::NotClosed,
        force_closure: ExactVerdict::NotClosed,
        generators: None,
        d_inscribed: None,
        d_circumscribed: None,
    };
}

/// The exact-cone verdicts of `sys` (see the module docs). `sub` must be
/// the [`crate::subspace::analyze`] result of the same `sys`; the cone
/// settings give b (their n_g and approximation are not used).
pub fn exact_closure<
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
) -> Result<ExactClosure, Error> {
    let config = Config {
        tolerances: *settings,
        cone: *cone_settings,
        lp: *lp_settings,
    };
    config.validate()?;
    exact_closure_checked(sys, sub, &config, None, ws)
}

/// [`exact_closure`] with a validated configuration. `known`, the
/// Approximate Force Closure Test of the same `sys` and `config`, lends its
/// LP2 outcome to the bracket at `config.cone`'s n_g and approximation.
pub(crate) fn exact_closure_checked<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    sub: &Subspaces,
    config: &Config,
    known: Option<&ForceClosure>,
    ws: &mut ForceWorkspace<T, L, F, R>,
) -> Result<ExactClosure, Error> {
    if sub.n_nu != sys.n_nu() || sub.l != sys.l() {
        return Err(Error::Dimension {
            name: 'G',
            expected: sys.l(),
            found: sub.l,
        });
    }
    if sub.rank.g < sys.n_nu() {
        return Ok(ExactClosure::RANK_DEFICIENT);
    }
    let tol = config.tolerances.closed_tol;
    let mut out = ExactClosure {
        frictional_form_closure: ExactVerdict::Undecided,
        force_closure: ExactVerdict::Undecided,
        generators: None,
        d_inscribed: None,
        d_circumscribed: None,
    };
    let mut last = 0;
    for step in REFINEMENT {
        // The next n_g, or when its faces do not fit the largest between
        // the last one and it that does (then the last step).
        let Some(n_g) = (last + 1..=step).rev().find(|&g| fits(sys, g, config, ws)) else {
            break;
        };
        let bracket = |approximation| ConeSettings {
            generators: n_g,
            approximation,
            characteristic_length: config.cone.characteristic_length,
        };
        let (inner, outer) = (
            bracket(Approximation::Inscribed),
            bracket(Approximation::Circumscribed),
        );
        last = n_g;
        let d_in = solve(sys, &inner, config, known, ws)?.d;
        let d_out = solve(sys, &outer, config, known, ws)?.d;
        out.generators = Some(n_g);
        out.d_inscribed = d_in;
        out.d_circumscribed = d_out;
        let closed = d_in.is_some_and(|d| d > tol);
        let open = d_out.is_some_and(|d| d <= tol);
        // Both at once would contradict inscribed ⊂ circumscribed: a
        // numerical failure, which decides nothing.
        if closed != open {
            out.frictional_form_closure = if closed {
                ExactVerdict::Closed
            } else {
                ExactVerdict::NotClosed
            };
            break;
        }
        if n_g < step {
            break;
        }
    }
    out.force_closure = match out.frictional_form_closure {
        _ if sub.nullity.g_jt > 0 => ExactVerdict::NotClosed,
        v => v,
    };
    Ok(out)
}

/// The faces of the n_g-generator cones (both approximations count the
/// same; n_g >= 3) fit the face table and the LP2 tableau of `ws` with
/// its stored rows.
fn fits<const C: usize, const N: usize, const T: usize, const L: usize, const F: usize, R: Real>(
    sys: &System<C, N, R>,
    n_g: usize,
    config: &Config,
    _ws: &ForceWorkspace<T, L, F, R>,
) -> bool {
    let cone = ConeSettings {
        generators: n_g,
        ..config.cone
    };
    if n_g < 3 {
        return false;
    }
    let faces = cone::friction_rows(sys, &cone);
    let vars = sys.l() + 1;
    faces.saturating_mul(4) <= F
        && vars <= L
        && crate::lp::lp_rows_fit::<T, L>(vars, sys.n_nu() + faces + 1)
        && crate::caps::lp2_program(vars, sys.n_nu(), faces, sys.n_c()) <= T
}

/// LP2 on `cone`: the outcome `known` already holds when it was solved with
/// the same cone, else a fresh solve.
fn solve<
    const C: usize,
    const N: usize,
    const T: usize,
    const L: usize,
    const F: usize,
    R: Real,
>(
    sys: &System<C, N, R>,
    cone: &ConeSettings,
    config: &Config,
    known: Option<&ForceClosure>,
    ws: &mut ForceWorkspace<T, L, F, R>,
) -> Result<LpOutcome, Error> {
    if let Some(r) = known.and_then(|k| k.lp2).filter(|_| config.cone == *cone) {
        return Ok(r);
    }
    force::lp2(sys, cone, &config.lp, ws)
}
