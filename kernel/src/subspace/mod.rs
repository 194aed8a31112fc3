//! The subspaces of a grasping system (section 28.4, Fig. 28.3): ranks of G,
//! J and GJ; orthonormal bases of N(J), N(G^T), N(G), N(J^T) and
//! N(G) ∩ N(J^T); the five grasp classes (Definitions 1–5, Table 28.4); the
//! desirable properties of Table 28.5; and the least-norm solutions with
//! their null-space parametrisations (28.24)–(28.27).
//!
//! Every rank comes from the kernel's own SVD ([`crate::svd`]) with the one
//! rank tolerance [`Settings::rank_tol`](crate::config::Settings::rank_tol). Null-space bases are orthonormal
//! but not unique: compare them with [`subspace_distance`] /
//! [`same_subspace`], never entry by entry.

mod analyze;
mod distance;
mod least_norm;
mod units;
mod workspace;

pub use analyze::analyze;
pub(crate) use analyze::analyze_into;
pub use distance::{same_subspace, subspace_distance};
pub use least_norm::{
    contact_force_for_torque, contact_force_for_wrench, joint_velocity, object_twist,
};
pub use workspace::{GT_ENTRIES, Sizes, SubspaceBases, SubspaceScratch, SubspaceWorkspace};

#[cfg(test)]
use crate::config::Settings;
use crate::error::{Error, Field, Place};
use crate::linalg::real::Real;
use crate::mat::Mat;
use crate::system::System;

/// Entries a [`SubspaceWorkspace<W>`] with every buffer alike needs for a
/// system with `n_nu`, `l`, `n_q`, [`analyze`](analyze()) and the least-norm solves:
/// the largest of [`Sizes::solves`], max(l, n_q, n_nu)^2 (an l x l basis of
/// N(G), the n_q x n_q basis of N(J), the l x l factor V of G in
/// [`contact_force_for_wrench`], the m x m complement of a decomposition's
/// left singular vectors).
pub const fn required_entries(n_nu: usize, l: usize, n_q: usize) -> usize {
    Sizes::solves(n_nu, l, n_q).largest()
}

/// Entries of a workspace with every buffer alike for the shipped
/// capacities ([`crate::caps`]): l <= 64, n_q <= 32, so l^2 = 4096.
pub const CAPS_ENTRIES: usize = required_entries(6, crate::caps::L, crate::caps::JOINTS);

/// The buffer sizes of [`CapsWorkspace`]: [`Sizes::solves`] of the shipped
/// capacity.
pub const CAPS_SIZES: Sizes = Sizes::solves(6, crate::caps::L, crate::caps::JOINTS);

/// The workspace type for [`crate::caps::System`], each buffer sized by
/// [`CAPS_SIZES`], in the scalar `R`.
pub type CapsWorkspace<R = f64> = SubspaceWorkspace<
    { CAPS_SIZES.bases_l },
    { CAPS_SIZES.bases_q },
    { CAPS_SIZES.scratch },
    { CAPS_SIZES.svd_u },
    { CAPS_SIZES.svd_v },
    { CAPS_SIZES.small },
    R,
>;

/// Ranks of G, J and GJ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Ranks {
    /// rank(G).
    pub g: usize,
    /// rank(J).
    pub j: usize,
    /// rank(GJ).
    pub gj: usize,
}

/// Dimensions of the null spaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Nullities {
    /// dim N(J) = n_q - rank(J), internal hand velocities.
    pub j: usize,
    /// dim N(G^T) = n_nu - rank(G), internal object twists.
    pub gt: usize,
    /// dim N(G) = l - rank(G), internal object forces.
    pub g: usize,
    /// dim N(J^T) = l - rank(J), internal hand forces.
    pub jt: usize,
    /// dim N(G) ∩ N(J^T) = l - rank([G; J^T]), hyperstatic forces.
    pub g_jt: usize,
}

/// The five basic grasp classes (Table 28.4, Definitions 1–5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Classes {
    /// N(J) != 0 (Definition 1).
    pub redundant: bool,
    /// N(G^T) != 0 (Definition 2).
    pub indeterminate: bool,
    /// N(G) != 0 (Definition 3).
    pub graspable: bool,
    /// N(J^T) != 0 (Definition 4).
    pub defective: bool,
    /// N(G) ∩ N(J^T) != 0 (Definition 5).
    pub hyperstatic: bool,
}

/// The desirable properties of Table 28.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Properties {
    /// All wrenches (and all twists) possible: rank(G) = n_nu.
    pub all_wrenches_possible: bool,
    /// Control all wrenches (and all twists): rank(G) = rank(GJ) = n_nu.
    pub control_all_wrenches: bool,
    /// Control all internal forces: N(G) ∩ N(J^T) = 0.
    pub control_internal_forces: bool,
}

/// Result of [`analyze`](analyze()); the bases stay in the [`SubspaceWorkspace`]
/// ([`SubspaceBases`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Subspaces {
    /// n_nu (6 spatial, 3 planar).
    pub n_nu: usize,
    /// l, transmitted contact components.
    pub l: usize,
    /// n_q, unlocked joints.
    pub n_q: usize,
    /// Ranks of G, J, GJ.
    pub rank: Ranks,
    /// Null-space dimensions.
    pub nullity: Nullities,
    /// Grasp classes.
    pub classes: Classes,
    /// Desirable properties.
    pub properties: Properties,
    /// Most Jacobi sweeps any of the decompositions used.
    pub sweeps: usize,
    /// Every decomposition converged within [`crate::svd::MAX_SWEEPS`].
    pub converged: bool,
    /// A singular value deciding one of the ranks lies within the verdict
    /// band of the rank threshold ([`crate::Real::in_band`]): a rank, and
    /// the classes and properties that follow from it, are not resolved at
    /// the precision of the analysis (never in `f64`).
    pub marginal: bool,
}

/// Outcome of a least-norm solve (28.24)–(28.27): `x = A^+ b`, and the
/// general solution is `x + N(A) alpha` with the basis left in the workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeastNorm {
    /// rank(A).
    pub rank: usize,
    /// dim N(A), columns of the basis to add.
    pub nullity: usize,
    /// ||A x - b||_2, recomputed from the system's own G and J (not from the
    /// SVD): 0 to rounding when b is in R(A), that is, when the equation has
    /// a solution, as (28.24)–(28.27) assume; otherwise x is the
    /// least-squares solution of least norm.
    pub residual: f64,
    /// The decomposition converged.
    pub converged: bool,
}

/// Checks G is n_nu x l, J is l x n_q, and both are finite.
pub(super) fn check_shapes<const C: usize, const N: usize, R: Real>(
    sys: &System<C, N, R>,
) -> Result<(), Error> {
    if sys.g.rows() != sys.n_nu() {
        return Err(Error::Dimension {
            name: 'G',
            expected: sys.n_nu(),
            found: sys.g.rows(),
        });
    }
    if sys.j.rows() != sys.l() {
        return Err(Error::Dimension {
            name: 'J',
            expected: sys.l(),
            found: sys.j.rows(),
        });
    }
    for (name, m) in [('G', &sys.g), ('J', &sys.j)] {
        if let Some((row, col)) = m.first_non_finite() {
            return Err(Error::NonFinite {
                place: Place::Matrix { name, row, col },
                field: Field::Entry,
            });
        }
    }
    Ok(())
}

/// Column k of a matrix into `col`.
pub(super) fn fill_col<const N: usize, R: Real>(g: &Mat<N, R>, k: usize, col: &mut [R]) {
    for (a, x) in col.iter_mut().enumerate() {
        *x = g.get(a, k);
    }
}

/// Copies a row of a matrix into `col`.
pub(super) fn fill_row<const N: usize, R: Real>(m: &Mat<N, R>, k: usize, col: &mut [R]) {
    for (x, &v) in col.iter_mut().zip(m.row(k)) {
        *x = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_basics() {
        let s = Settings::DEFAULT;
        let mut scratch = Mat::<64>::new();
        let a = Mat::<16>::from_rows(&[&[1.0, 0.0], &[0.0, 1.0], &[0.0, 0.0]]).unwrap();
        // Same plane, another basis (with a redundant third column).
        let b =
            Mat::<16>::from_rows(&[&[1.0, 1.0, 2.0], &[1.0, -1.0, 0.0], &[0.0, 0.0, 0.0]]).unwrap();
        assert!(subspace_distance(&a, &b, &s, &mut scratch).unwrap() < 1e-15);
        assert!(subspace_distance(&b, &a, &s, &mut scratch).unwrap() < 1e-15);
        // A tilted plane: distance sin(theta).
        let t = 0.01_f64;
        let c = Mat::<16>::from_rows(&[&[1.0, 0.0], &[0.0, libm::cos(t)], &[0.0, libm::sin(t)]])
            .unwrap();
        let d = subspace_distance(&a, &c, &s, &mut scratch).unwrap();
        assert!(libm::fabs(d - libm::sin(t)) < 1e-15, "{d}");
        // Different dimensions.
        let e = Mat::<16>::from_rows(&[&[1.0], &[0.0], &[0.0]]).unwrap();
        assert_eq!(subspace_distance(&a, &e, &s, &mut scratch).unwrap(), 1.0);
        // Empty spans.
        let z = Mat::<16>::zeros(3, 0).unwrap();
        let zc = Mat::<16>::zeros(3, 1).unwrap();
        assert_eq!(subspace_distance(&z, &zc, &s, &mut scratch).unwrap(), 0.0);
        assert!(same_subspace(&z, &z, 0.0, &s, &mut scratch).unwrap());
        assert!(subspace_distance(&a, &Mat::<16>::zeros(2, 1).unwrap(), &s, &mut scratch).is_err());
        let mut tiny = Mat::<4>::new();
        assert!(matches!(
            subspace_distance(&a, &b, &s, &mut tiny),
            Err(Error::Capacity { .. })
        ));
    }

    #[test]
    fn required_entries_for_caps() {
        assert_eq!(CAPS_ENTRIES, 64 * 64);
        assert_eq!(required_entries(3, 4, 7), 7 * 7);
        // n_nu > l: G (6 x 5) is decomposed as it is, and N(G^T) is the
        // complement of its left singular vectors in R^6 (6 x 6 scratch).
        assert_eq!(required_entries(6, 5, 4), 6 * 6);
        let s = CAPS_SIZES;
        assert_eq!(
            (s.bases_l, s.bases_q, s.scratch),
            (64 * 64, 32 * 32, 64 * 64)
        );
        // U of J (64 x 32, thin: 32 x 64); V of G in the least-norm solve.
        assert_eq!((s.svd_u, s.svd_v, s.small), (32 * 64, 64 * 64, 6 + 64 + 32));
        // The analysis alone: V of J (32 x 32) is the largest right factor.
        assert_eq!(Sizes::analysis(6, 64, 32).svd_v, 32 * 32);
    }
}
