//! Grasp stiffness of a compliant grasp, and the synergy Jacobian.
//!
//! The chapter notes (section 28.6.3) that rigid-body models leave the
//! contact forces of hyperstatic grasps indeterminate and that visco-elastic
//! contact models resolve them. With a contact stiffness K_c (l x l), a joint
//! stiffness K_q (n_q x n_q) and, optionally, postural synergies S
//! (n_q x n_z, q = S z) with their stiffness K_z (n_z x n_z), the object's
//! stiffness (SynGrasp 2.2 `SGgraspStiffness`; Malvezzi et al., "SynGrasp",
//! IEEE RAM 2015, eq. 12; Prattichizzo, Malvezzi, Gabiccini and Bicchi,
//! "On motion and force controllability of precision grasps with hands
//! actuated by soft synergies", IEEE T-RO 29, 2013) is
//!
//! ```text
//! K = G (K_c^-1 + J K_q^-1 J^T + J S K_z^-1 S^T J^T)^-1 G^T     (n_nu x n_nu)
//! ```
//!
//! (without synergies the last term is absent). The stiffnesses here are
//! diagonal: a scalar, or one value per contact (times the identity of its
//! l_i components), per contact component, per joint, per synergy.
//!
//! # Method
//!
//! The compliance C = K_c^-1 + J K_q^-1 J^T + J S K_z^-1 S^T J^T is B B^T
//! with B = [K_c^-1/2, J K_q^-1/2, J S K_z^-1/2] (l x (l + n_q + n_z)), so one
//! SVD of B^T = U S V^T (the kernel's own, [`crate::svd`]) gives
//! C^-1 = V S^-2 V^T without forming C (whose condition number is the
//! square of B's), and K = M M^T with M = G V S^-1. K_c^-1 is positive
//! definite, so every singular value of B is positive; one that underflows
//! to 0 is left out (the pseudoinverse), which the module reports through
//! [`Stiffness::complete`].
//!
//! The synergy Jacobian J_S = J S (l x n_z) maps synergy rates z' to contact
//! twists; [`synergy_system_into`] puts it in a [`System`] beside G, so that
//! [`crate::subspace::analyze`] gives its subspaces (what the hand controls
//! through its n_z synergy inputs).

use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::linalg::real::Real;
use crate::mat::Mat;
use crate::svd::SvdWorkspace;
use crate::system::System;

/// A diagonal stiffness: one value for every entry, or one per entry, in
/// the scalar `R` of the system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Diagonal<'a, R: Real = f64> {
    /// The same value everywhere (a scalar times the identity).
    Scalar(R),
    /// One value per contact, per contact component, per joint or per
    /// synergy (see [`StiffnessInput`]).
    Each(&'a [R]),
}

/// Postural synergies q = S z and their stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synergies<'a, R: Real = f64> {
    /// S, n_q x n_z, row-major (`n_q * n_z` entries).
    pub s: &'a [R],
    /// n_z, the number of synergies (columns of S).
    pub n_z: usize,
    /// K_z: a scalar or one value per synergy.
    pub stiffness: Diagonal<'a, R>,
}

/// The stiffnesses of [`grasp_stiffness`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessInput<'a, R: Real = f64> {
    /// K_c: a scalar, one value per contact (n_c), or one per contact
    /// component (l).
    pub contact: Diagonal<'a, R>,
    /// K_q: a scalar or one value per unlocked joint (n_q).
    pub joint: Diagonal<'a, R>,
    /// S and K_z, when the hand is driven through synergies.
    pub synergies: Option<Synergies<'a, R>>,
}

/// Summary of [`grasp_stiffness`]; K is written to the caller's matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stiffness {
    /// Every singular value of B was positive (C^-1 is the true inverse).
    pub complete: bool,
    /// The decomposition converged within [`crate::svd::MAX_SWEEPS`].
    pub converged: bool,
}

/// Entries a [`StiffnessWorkspace`] needs: l (l + n_q + n_z) (B^T and U),
/// at least l^2 (V) and n_nu l (M).
pub const fn required_entries(n_nu: usize, l: usize, n_q: usize, n_z: usize) -> usize {
    let b = l.saturating_mul(l.saturating_add(n_q).saturating_add(n_z));
    let m = n_nu.saturating_mul(l);
    if b > m { b } else { m }
}

/// Workspace entries for the shipped capacities ([`crate::caps`]), with up
/// to n_z = n_q synergies.
pub const CAPS_ENTRIES: usize =
    required_entries(6, crate::caps::L, crate::caps::JOINTS, crate::caps::JOINTS);

/// The workspace type for [`crate::caps::System`].
pub type CapsStiffnessWorkspace<R = f64> = StiffnessWorkspace<CAPS_ENTRIES, R>;

/// Caller-owned buffers of [`grasp_stiffness`], in the scalar `R`.
#[derive(Debug, Clone)]
pub struct StiffnessWorkspace<const W: usize, R: Real = f64> {
    svd: SvdWorkspace<W, W, W, R>,
    b: Mat<W, R>,
}

impl<const W: usize, R: Real> Default for StiffnessWorkspace<W, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const W: usize, R: Real> StiffnessWorkspace<W, R> {
    /// Empty buffers; `const`, so it can live in a `static`.
    pub const fn new() -> Self {
        Self {
            svd: SvdWorkspace::new(),
            b: Mat::new(),
        }
    }
}

/// Entry `k` of a diagonal stiffness, checked positive and finite (a
/// missing entry is an error too); errors name `item` `k`.
fn diagonal_at<R: Real>(d: &Diagonal<'_, R>, k: usize, item: &'static str) -> Result<R, Error> {
    let (v, index) = match *d {
        Diagonal::Scalar(v) => (v, 0),
        Diagonal::Each(vs) => (vs.get(k).copied().unwrap_or(R::INFINITY), k),
    };
    if v.is_finite() && v > R::ZERO {
        Ok(v)
    } else {
        Err(Error::NotPositive { item, index })
    }
}

/// Checks that an [`Diagonal::Each`] has one of the lengths `allowed`.
fn check_len<R: Real>(d: &Diagonal<'_, R>, name: char, allowed: [usize; 2]) -> Result<(), Error> {
    match *d {
        Diagonal::Each(vs) if !allowed.contains(&vs.len()) => Err(Error::Dimension {
            name,
            expected: allowed[0],
            found: vs.len(),
        }),
        _ => Ok(()),
    }
}

/// The inverse square root of the contact stiffness of component `i`.
fn contact_compliance<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    d: &Diagonal<'_, R>,
    i: usize,
) -> Result<R, Error> {
    let per_component = matches!(d, Diagonal::Each(vs) if vs.len() == sys.l());
    let k = if per_component {
        i
    } else {
        // The contact whose block holds component i.
        sys.blocks()
            .iter()
            .position(|b| (b.offset..b.offset + b.len).contains(&i))
            .unwrap_or(0)
    };
    let item = if per_component {
        "contact component"
    } else {
        "contact"
    };
    Ok(R::ONE / diagonal_at(d, k, item)?.sqrt())
}

/// Checks S (n_q x n_z, finite) and K_z.
fn check_synergies<R: Real>(sy: &Synergies<'_, R>, n_q: usize) -> Result<(), Error> {
    let entries = n_q.saturating_mul(sy.n_z);
    if sy.n_z == 0 || sy.s.len() != entries {
        return Err(Error::Dimension {
            name: 'S',
            expected: entries.max(n_q),
            found: sy.s.len(),
        });
    }
    if let Some(p) = sy.s.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            place: Place::Matrix {
                name: 'S',
                row: p / sy.n_z,
                col: p % sy.n_z,
            },
            field: Field::Entry,
        });
    }
    check_len(&sy.stiffness, 'z', [sy.n_z, sy.n_z])?;
    for k in 0..sy.n_z {
        diagonal_at(&sy.stiffness, k, "synergy")?;
    }
    Ok(())
}

/// Entry (i, c) of J S, S row-major n_q x n_z.
fn js_entry<const N: usize, R: Real>(j: &Mat<N, R>, s: &[R], n_z: usize, i: usize, c: usize) -> R {
    let mut acc = R::ZERO;
    for (q, &jq) in j.row(i).iter().enumerate() {
        acc += jq * s.get(q * n_z + c).copied().unwrap_or(R::ZERO);
    }
    acc
}

/// The grasp stiffness K (module documentation) of `sys`, written to `k`
/// (n_nu x n_nu, symmetric positive semi-definite).
///
/// Errors: a stiffness that is not positive and finite
/// ([`Error::NotPositive`], naming the contact, joint or synergy), a list
/// of the wrong length or an S of the wrong shape ([`Error::Dimension`],
/// `'c'`, `'q'`, `'z'`, `'S'`), a non-finite S entry, or `W` below
/// [`required_entries`].
pub fn grasp_stiffness<const C: usize, const N: usize, const W: usize, const K: usize, R: Real>(
    sys: &System<C, N, R>,
    input: &StiffnessInput<'_, R>,
    settings: &Settings,
    ws: &mut StiffnessWorkspace<W, R>,
    k: &mut Mat<K, R>,
) -> Result<Stiffness, Error> {
    settings.validate()?;
    let (n_nu, l, n_q) = (sys.n_nu(), sys.l(), sys.n_q());
    let n_z = input.synergies.map_or(0, |s| s.n_z);
    let needed = required_entries(n_nu, l, n_q, n_z);
    super::check_entries(needed, W)?;
    check_len(&input.contact, 'c', [sys.n_c(), l])?;
    check_len(&input.joint, 'q', [n_q, n_q])?;
    for q in 0..n_q {
        diagonal_at(&input.joint, q, "joint")?;
    }
    if let Some(sy) = &input.synergies {
        check_synergies(sy, n_q)?;
    }
    // B^T ((l + n_q + n_z) x l): rows K_c^-1/2, K_q^-1/2 J^T, K_z^-1/2 S^T J^T.
    ws.b.reshape(l + n_q + n_z, l)?;
    for i in 0..l {
        ws.b.set(i, i, contact_compliance(sys, &input.contact, i)?);
        for q in 0..n_q {
            let w = R::ONE / diagonal_at(&input.joint, q, "joint")?.sqrt();
            ws.b.set(l + q, i, w * sys.j.get(i, q));
        }
        if let Some(sy) = &input.synergies {
            for z in 0..n_z {
                let w = R::ONE / diagonal_at(&sy.stiffness, z, "synergy")?.sqrt();
                ws.b.set(l + n_q + z, i, w * js_entry(&sys.j, sy.s, n_z, i, z));
            }
        }
    }
    let sb = ws.svd.compute(&ws.b, settings)?;
    // M = G V S^-1 (n_nu x l), reusing the B buffer; K = M M^T.
    ws.b.reshape(n_nu, l)?;
    let mut complete = true;
    for (c, &s) in ws.svd.sigma().iter().enumerate().take(l) {
        let v = ws.svd.v_col(c);
        for a in 0..n_nu {
            let m = if s > R::ZERO {
                crate::mat::dot(sys.g.row(a), v) / s
            } else {
                complete = false;
                R::ZERO
            };
            ws.b.set(a, c, m);
        }
    }
    k.reshape(n_nu, n_nu)?;
    for a in 0..n_nu {
        for b in 0..=a {
            let x = crate::mat::dot(ws.b.row(a), ws.b.row(b));
            k.set(a, b, x);
            k.set(b, a, x);
        }
    }
    Ok(Stiffness {
        complete,
        converged: sb.converged,
    })
}

/// J_S = J S (l x n_z), S row-major n_q x n_z, written to `out`.
pub fn synergy_jacobian_into<const C: usize, const N: usize, const M: usize, R: Real>(
    sys: &System<C, N, R>,
    s: &[R],
    n_z: usize,
    out: &mut Mat<M, R>,
) -> Result<(), Error> {
    let sy = Synergies {
        s,
        n_z,
        stiffness: Diagonal::Scalar(R::ONE),
    };
    check_synergies(&sy, sys.n_q())?;
    out.reshape(sys.l(), n_z)?;
    for i in 0..sys.l() {
        for c in 0..n_z {
            out.set(i, c, js_entry(&sys.j, s, n_z, i, c));
        }
    }
    Ok(())
}

/// The system (G, J_S) of a hand driven through synergies: `out` is `sys`
/// with J replaced by J_S = J S, its columns counted as dimensionless
/// inputs (not prismatic). [`crate::subspace::analyze`] on it gives rank(J_S),
/// rank(G J_S), N(J_S) and the other subspaces of the synergy-actuated hand.
pub fn synergy_system_into<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
    s: &[R],
    n_z: usize,
    out: &mut System<C, N, R>,
) -> Result<(), Error> {
    // Copied in place: `clone_from` on the derived `Clone` builds the whole
    // system as a stack temporary first (49 KB at the shipped capacity, in
    // some builds), which a small controller stack cannot hold.
    out.copy_from(sys)?;
    synergy_jacobian_into(sys, s, n_z, &mut out.j)?;
    out.set_units(
        sys.characteristic_length(),
        core::iter::repeat_n(false, n_z),
    )
}
