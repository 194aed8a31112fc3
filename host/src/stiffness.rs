//! The `[stiffness]` table of a fixture and the grasp stiffness it gives
//! (the kernel's [`grasp_kernel::quality::stiffness`]).
//!
//! ```toml
//! [stiffness]
//! contact = 1.0              # K_c: a scalar, one value per contact, or one per
//!                            # contact component (l values); default 1
//! joint = [10.0, 10.0, 5.0]  # K_q: a scalar or one value per unlocked joint; default 1
//! synergies = [[1.0], [0.5], [0.2]]  # S, n_q rows of n_z entries (optional)
//! synergy = 2.0              # K_z: a scalar or one value per synergy; default 1
//! ```
//!
//! Without synergies the J S K_z^-1 S^T J^T term is absent. A fixture with
//! no `[stiffness]` table gets SynGrasp 2.2's defaults of
//! `SGgraspStiffness`: K_c = I, K_q = I, S = I (n_z = n_q) and K_z = I, so
//! K = G (I + 2 J J^T)^-1 G^T.

use grasp_kernel::quality::{
    CapsStiffnessWorkspace, Diagonal, StiffnessInput, Synergies, grasp_stiffness,
    synergy_system_into,
};
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::{Error, Mat, Settings, caps};
use serde::Deserialize;

use crate::fixture::FixtureError;

/// A scalar or one value per item.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Values {
    /// The same value for every item.
    One(f64),
    /// One value per item.
    Each(Vec<f64>),
}

impl Values {
    fn diagonal(&self) -> Diagonal<'_> {
        match self {
            Values::One(v) => Diagonal::Scalar(*v),
            Values::Each(v) => Diagonal::Each(v),
        }
    }
}

/// The `[stiffness]` table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessSpec {
    /// K_c (default 1).
    pub contact: Option<Values>,
    /// K_q (default 1).
    pub joint: Option<Values>,
    /// S, n_q rows of n_z entries.
    pub synergies: Option<Vec<Vec<f64>>>,
    /// K_z (default 1); only with `synergies`.
    pub synergy: Option<Values>,
}

/// The grasp stiffness of one fixture.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessReport {
    /// K, n_nu rows.
    pub k: Vec<Vec<f64>>,
    /// Where the stiffnesses came from.
    pub source: &'static str,
    /// J_S = J S (l rows), when the fixture gives synergies.
    pub j_s: Option<Vec<Vec<f64>>>,
    /// rank(J_S) and rank(G J_S), with the kernel's rank rule.
    pub synergy_ranks: Option<(usize, usize)>,
}

const ONE: Values = Values::One(1.0);

/// Computes K for `sys` from `spec` (SynGrasp's defaults when `None`).
pub fn stiffness(
    spec: Option<&StiffnessSpec>,
    sys: &caps::System,
    settings: &Settings,
) -> Result<StiffnessReport, Error> {
    let n_q = sys.n_q();
    let identity: Vec<f64> = (0..n_q * n_q)
        .map(|k| if k % (n_q + 1) == 0 { 1.0 } else { 0.0 })
        .collect();
    let (s, n_z): (Vec<f64>, usize) = match spec {
        None => (identity, n_q),
        Some(sp) => match &sp.synergies {
            Some(rows) => (
                rows.iter().flatten().copied().collect(),
                rows.first().map_or(0, Vec::len),
            ),
            None => (Vec::new(), 0),
        },
    };
    if let Some(rows) = spec.and_then(|sp| sp.synergies.as_ref())
        && (rows.len() != n_q || rows.iter().any(|r| r.len() != n_z))
    {
        return Err(Error::Dimension {
            name: 'S',
            expected: n_q,
            found: rows.len(),
        });
    }
    let pick = |f: fn(&StiffnessSpec) -> &Option<Values>| spec.and_then(|sp| f(sp).as_ref());
    let contact = pick(|sp| &sp.contact).unwrap_or(&ONE);
    let joint = pick(|sp| &sp.joint).unwrap_or(&ONE);
    let synergy = pick(|sp| &sp.synergy).unwrap_or(&ONE);
    if spec.is_some_and(|sp| sp.synergy.is_some() && sp.synergies.is_none()) {
        return Err(Error::BadSetting {
            name: "synergy (needs synergies)",
        });
    }
    let synergies = (n_z > 0).then(|| Synergies {
        s: &s,
        n_z,
        stiffness: synergy.diagonal(),
    });
    let input = StiffnessInput {
        contact: contact.diagonal(),
        joint: joint.diagonal(),
        synergies,
    };
    let mut ws = Box::new(CapsStiffnessWorkspace::new());
    let mut k: Mat<36> = Mat::new();
    grasp_stiffness(sys, &input, settings, &mut ws, &mut k)?;
    let explicit = spec.is_some_and(|sp| sp.synergies.is_some());
    let (j_s, synergy_ranks) = if explicit {
        let mut syn = Box::new(caps::System::new());
        synergy_system_into(sys, &s, n_z, &mut syn)?;
        let mut sws = Box::new(CapsWorkspace::new());
        let sub = subspace::analyze(&syn, settings, &mut sws)?;
        (
            Some(crate::report::rows(&syn.j)),
            Some((sub.rank.j, sub.rank.gj)),
        )
    } else {
        (None, None)
    };
    Ok(StiffnessReport {
        k: crate::report::rows(&k),
        source: if spec.is_some() {
            "fixture [stiffness]"
        } else {
            "SynGrasp defaults: K_c = I, K_q = I, S = I, K_z = I"
        },
        j_s,
        synergy_ranks,
    })
}

/// The fixture key a stiffness error is about.
fn key_of(e: &Error) -> &'static str {
    match e {
        Error::NotPositive { item: "joint", .. } | Error::Dimension { name: 'q', .. } => {
            "stiffness.joint"
        }
        Error::NotPositive {
            item: "synergy", ..
        }
        | Error::Dimension { name: 'z', .. }
        | Error::BadSetting { .. } => "stiffness.synergy",
        Error::Dimension { name: 'S', .. } | Error::NonFinite { .. } => "stiffness.synergies",
        _ => "stiffness.contact",
    }
}

/// Checks a fixture's `[stiffness]` table against its system at load time:
/// an error names the file, the key and the line of the table.
pub fn check(
    file: &str,
    text: &str,
    spec: Option<&StiffnessSpec>,
    sys: &caps::System,
) -> Result<(), FixtureError> {
    let Some(spec) = spec else { return Ok(()) };
    stiffness(Some(spec), sys, &Settings::DEFAULT)
        .map(|_| ())
        .map_err(|e| FixtureError {
            file: file.to_string(),
            key: key_of(&e).to_string(),
            line: text
                .lines()
                .position(|l| l.trim_start().starts_with("[stiffness]"))
                .map(|i| i + 1),
            message: e.to_string(),
        })
}
