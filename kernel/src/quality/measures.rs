//! Quality indices of the grasp matrix and of the hand-object map.
//!
//! With the grasp matrix G (n_nu x l) and the hand Jacobian J (l x n_q) of
//! (28.18), the indices SynGrasp 2.2 reports (Malvezzi et al., "SynGrasp: a
//! MATLAB toolbox for underactuated and compliant hands", IEEE RAM 2015;
//! Roa and Suárez, "Grasp quality measures: review and performance",
//! Auton. Robots 38, 2015, sections 3.1 and 3.2):
//!
//! - `sigma_min(G)` (SynGrasp `SGminSVG`): how far the grasp is from losing
//!   the ability to resist some wrench direction (rank(G) < n_nu);
//! - the isotropy `sigma_min(G) / sigma_max(G)` (`SGgraspIsotropyIndex`);
//! - with the hand-object map `H_O = (G G^T)^-1 G J`, which takes joint
//!   velocities q' to the object twist nu through the least-squares inverse
//!   of G^T in `G^T nu = J q'` (28.19), the manipulability-ellipsoid volume
//!   `sqrt(det(H_O H_O^T))` (`SGmanipEllipsoidVolume`), the distance from
//!   singular configurations `sigma_min(H_O)`
//!   (`SGdistSingularConfiguration`) and the uniformity of the
//!   transformation `sigma_max(H_O) / sigma_min(H_O)` (`SGunifTransf`).
//!
//! # Ranks decide, not round-off
//!
//! The ranks are the ones [`crate::subspace::analyze`] decided for the same
//! system (its one rank rule, in the system's length unit), passed in as
//! [`Ranks`]. When rank(G) < n_nu, sigma_min(G) and the isotropy are exactly
//! 0; when rank(GJ) < n_nu (which includes rank(G) < n_nu, as
//! rank(GJ) <= rank(G)) the hand cannot move the object in some direction and
//! the last three are exactly 0, 0 and infinity, whatever round-off the
//! decompositions leave (SynGrasp's `eigs`-based versions return noise
//! there).
//!
//! # Method
//!
//! One SVD of G^T = U S V^T (l x n_nu) gives the singular values of G, and
//! `H_O = V S^-1 U^T J`; as V is orthogonal, H_O has the singular values of
//! the n_nu x n_q matrix `T = S^-1 U^T J`, which is formed and decomposed
//! (the kernel's own SVD, [`crate::svd`]). The volume is the product of
//! those n_nu singular values (= sqrt(det(H_O H_O^T))).

use crate::config::Settings;
use crate::error::Error;
use crate::linalg::real::Real;
use crate::mat::Mat;
use crate::subspace::Ranks;
use crate::svd::SvdWorkspace;
use crate::system::System;

/// Entries a [`QualityWorkspace`] needs for a system with `n_nu`, `l`, `n_q`:
/// the largest of l n_nu (U of G^T), n_q n_nu (T and its decomposition) and
/// n_nu^2 (V).
pub const fn required_entries(n_nu: usize, l: usize, n_q: usize) -> usize {
    const fn max(a: usize, b: usize) -> usize {
        if a > b { a } else { b }
    }
    max(
        max(l.saturating_mul(n_nu), n_q.saturating_mul(n_nu)),
        n_nu.saturating_mul(n_nu),
    )
}

/// Workspace entries for the shipped capacities ([`crate::caps`]).
pub const CAPS_ENTRIES: usize = required_entries(6, crate::caps::L, crate::caps::JOINTS);

/// The workspace type for [`crate::caps::System`].
pub type CapsQualityWorkspace<R = f64> = QualityWorkspace<CAPS_ENTRIES, R>;

/// The quality indices of one grasp (see the module documentation),
/// reported in `f64` whatever the scalar they were computed in (the
/// conversion is exact).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quality {
    /// sigma_min(G); 0 when rank(G) < n_nu.
    pub sigma_min_g: f64,
    /// sigma_min(G) / sigma_max(G); 0 when rank(G) < n_nu.
    pub isotropy_g: f64,
    /// sqrt(det(H_O H_O^T)); 0 when rank(GJ) < n_nu.
    pub ellipsoid_volume: f64,
    /// sigma_min(H_O); 0 when rank(GJ) < n_nu.
    pub sigma_min_ho: f64,
    /// sigma_max(H_O) / sigma_min(H_O); infinity when rank(GJ) < n_nu.
    pub uniformity_ho: f64,
    /// Every decomposition converged within [`crate::svd::MAX_SWEEPS`].
    pub converged: bool,
}

/// Caller-owned buffers of [`quality`], `W` entries per buffer
/// (at least [`required_entries`]), in the scalar `R`.
#[derive(Debug, Clone)]
pub struct QualityWorkspace<const W: usize, R: Real = f64> {
    svd: SvdWorkspace<W, W, W, R>,
    t: Mat<W, R>,
}

impl<const W: usize, R: Real> Default for QualityWorkspace<W, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const W: usize, R: Real> QualityWorkspace<W, R> {
    /// Empty buffers; `const`, so it can live in a `static`.
    pub const fn new() -> Self {
        Self {
            svd: SvdWorkspace::new(),
            t: Mat::new(),
        }
    }
}

/// The quality indices of `sys` (module documentation), with `ranks` the
/// ranks [`crate::subspace::analyze`] found for `sys`.
///
/// Errors: a bad setting, `W` below [`required_entries`]
/// ([`Error::Capacity`]), or a G or J that is not finite.
pub fn quality<const C: usize, const N: usize, const W: usize, R: Real>(
    sys: &System<C, N, R>,
    ranks: &Ranks,
    settings: &Settings,
    ws: &mut QualityWorkspace<W, R>,
) -> Result<Quality, Error> {
    settings.validate()?;
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    let needed = required_entries(n_nu, l, n_q);
    super::check_entries(needed, W)?;
    if sys.j.rows() != l {
        return Err(Error::Dimension {
            name: 'J',
            expected: l,
            found: sys.j.rows(),
        });
    }
    // G^T = U S V^T: n_nu singular values of G.
    let sg = ws.svd.compute_transpose(&sys.g, settings)?;
    let mut q = Quality {
        sigma_min_g: 0.0,
        isotropy_g: 0.0,
        ellipsoid_volume: 0.0,
        sigma_min_ho: 0.0,
        uniformity_ho: f64::INFINITY,
        converged: sg.converged,
    };
    if ranks.g < n_nu || n_nu == 0 {
        return Ok(q);
    }
    let sigma = ws.svd.sigma();
    let (s_max, s_min) = match (sigma.first(), sigma.get(n_nu - 1)) {
        (Some(&a), Some(&b)) if b > R::ZERO => (a, b),
        _ => return Ok(q),
    };
    q.sigma_min_g = s_min.to_f64();
    q.isotropy_g = (s_min / s_max).to_f64();
    if ranks.gj < n_nu || n_q < n_nu {
        return Ok(q);
    }
    // T = S^-1 U^T J (n_nu x n_q): row k is u_k^T J / sigma_k.
    ws.t.reshape(n_nu, n_q)?;
    for k in 0..n_nu {
        let u = ws.svd.u_col(k);
        let s = sigma.get(k).copied().unwrap_or(R::ONE);
        for c in 0..n_q {
            let mut acc = R::ZERO;
            for (i, &ui) in u.iter().enumerate() {
                acc += ui * sys.j.get(i, c);
            }
            ws.t.set(k, c, acc / s);
        }
    }
    // sigma(H_O) = sigma(T); T^T (n_q x n_nu) has n_nu singular values.
    let sh = ws.svd.compute_transpose(&ws.t, settings)?;
    q.converged &= sh.converged;
    let sigma = ws.svd.sigma();
    let (h_max, h_min) = match (sigma.first(), sigma.get(n_nu - 1)) {
        (Some(&a), Some(&b)) if b > R::ZERO => (a, b),
        _ => return Ok(q),
    };
    q.ellipsoid_volume = product(sigma.iter().take(n_nu).copied()).to_f64();
    q.sigma_min_ho = h_min.to_f64();
    q.uniformity_ho = (h_max / h_min).to_f64();
    Ok(q)
}

/// The product of `xs`, from 1, left to right (the order of
/// `Iterator::product` for `f64`).
fn product<R: Real>(xs: impl Iterator<Item = R>) -> R {
    xs.fold(R::ONE, |p, x| p * x)
}
