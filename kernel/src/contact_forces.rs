//! Contact forces for a controller: given an external wrench g on the
//! object, the wrench intensities lambda with G lambda = -g that stay deepest
//! inside the linearised friction cones, and the joint loads tau = J^T lambda.
//!
//! This is (28.26), lambda = -G^+ g + N(G) gamma, with the internal force
//! gamma chosen by the LP2 program with right-hand side -g and a budget on
//! the normal forces:
//!
//! ```text
//! maximise d  s.t.  G lambda = -g,  F lambda - 1 d >= 0,  e lambda <= budget,  d free
//! ```
//!
//! d* >= 0 means every face of every cone holds with margin d*: the grasp
//! resists g with these forces. d* < 0, or no lambda with G lambda = -g at
//! all, is [`Resist::CannotResist`]: a status, not an error.

use crate::cone::ConeSettings;
use crate::error::{Error, Field, Place};
use crate::force::{ForceWorkspace, LpOutcome};
use crate::settings::Settings;
use crate::simplex::{SimplexSettings, Status};
use crate::system::System;

/// Whether the grasp can resist the wrench.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resist {
    /// lambda is inside every cone (margin d* >= -closed_tol).
    Resisted,
    /// No lambda within the cones and the budget balances g.
    CannotResist,
    /// The simplex stopped at its pivot limit.
    Solver(Status),
    /// The simplex reported an optimum whose point fails the independent
    /// check of [`crate::force::LpOutcome::violation`]: no verdict.
    Inaccurate,
}

/// Outcome of [`contact_forces`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForces {
    /// Resisted or not.
    pub status: Resist,
    /// d*, the smallest face slack (None when the LP had no optimum).
    pub margin: Option<f64>,
    /// The LP's outcome.
    pub lp: LpOutcome,
}

/// Solves for lambda (written to `lambda`, length l) and tau = J^T lambda
/// (written to `tau`, length n_q) resisting the external wrench `g`
/// (length n_nu, order (f, m); entries finite and within
/// [`Settings::max_magnitude`]). `budget` bounds the sum of the normal
/// forces (in (0, max_magnitude]); the margin scales with it. When the status is not
/// [`Resist::Resisted`] the outputs hold the LP's last point (or zeros).
#[allow(clippy::too_many_arguments)]
pub fn contact_forces<const C: usize, const N: usize, const T: usize, const L: usize>(
    sys: &System<C, N>,
    g: &[f64],
    budget: f64,
    settings: &Settings,
    cone_settings: &ConeSettings,
    lp_settings: &SimplexSettings,
    ws: &mut ForceWorkspace<T, L>,
    lambda: &mut [f64],
    tau: &mut [f64],
) -> Result<ContactForces, Error> {
    settings.validate()?;
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    if g.len() != n_nu {
        return Err(Error::Dimension {
            name: 'g',
            expected: n_nu,
            found: g.len(),
        });
    }
    if let Some(row) = g.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            place: Place::Matrix {
                name: 'g',
                row,
                col: 0,
            },
            field: Field::Entry,
        });
    }
    if let Some(row) = g
        .iter()
        .position(|x| libm::fabs(*x) > settings.max_magnitude)
    {
        return Err(Error::TooLarge {
            place: Place::Matrix {
                name: 'g',
                row,
                col: 0,
            },
            field: Field::Entry,
            limit: settings.max_magnitude,
        });
    }
    if !(budget.is_finite() && budget > 0.0 && budget <= settings.max_magnitude) {
        return Err(Error::BadSetting { name: "budget" });
    }
    if lambda.len() != l {
        return Err(Error::Dimension {
            name: 'x',
            expected: l,
            found: lambda.len(),
        });
    }
    if tau.len() != n_q {
        return Err(Error::Dimension {
            name: 't',
            expected: n_q,
            found: tau.len(),
        });
    }
    let mut minus_g = [0.0; 6];
    for (m, &x) in minus_g.iter_mut().zip(g) {
        *m = -x;
    }
    let r = crate::force::lp2_with(
        sys,
        minus_g.get(..n_nu).unwrap_or(&[]),
        budget,
        f64::NEG_INFINITY,
        cone_settings,
        lp_settings,
        ws,
    )?;
    for (k, x) in lambda.iter_mut().enumerate() {
        *x = ws.lp.value(k);
    }
    for (q, t) in tau.iter_mut().enumerate() {
        *t = (0..l).map(|k| sys.j.get(k, q) * ws.lp.value(k)).sum();
    }
    let status = match (r.result.status, r.d) {
        _ if r.inaccurate() => Resist::Inaccurate,
        (Status::Optimal, Some(d)) if d >= -settings.closed_tol => Resist::Resisted,
        (Status::Optimal, _) | (Status::Infeasible, _) => Resist::CannotResist,
        (s, _) => Resist::Solver(s),
    };
    Ok(ContactForces {
        status,
        margin: r.d,
        lp: r,
    })
}
