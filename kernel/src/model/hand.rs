//! Hand joints and their Plücker columns d_ij, l_ij of Z_i (28.7–28.8).

use nalgebra::Vector3;

use crate::linalg::real::Real;

/// Joint kinds of (28.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis z_j through zeta_j.
    Revolute,
    /// Translation along z_j.
    Prismatic,
}

/// One joint of the hand, vectors in {N}, in the scalar `R` of the analysis
/// (`f64` unless chosen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint<R: Real = f64> {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Origin zeta_j of the joint frame.
    pub origin: [R; 3],
    /// Unit axis z_j (rotation axis or direction of travel). Planar revolute
    /// joints have axis +z or -z.
    pub axis: [R; 3],
    /// Bit i set: the joint moves the link touching contact i (0-based), that
    /// is, contact force i affects joint j (28.8). At most 64 contacts.
    pub contacts: u64,
    /// A locked joint drops its column from J.
    pub locked: bool,
}

impl<R: Real> Joint<R> {
    /// A revolute joint at `origin` about `axis` moving the contacts in `contacts`.
    pub const fn revolute(origin: [R; 3], axis: [R; 3], contacts: u64) -> Self {
        Self {
            kind: JointKind::Revolute,
            origin,
            axis,
            contacts,
            locked: false,
        }
    }

    /// A prismatic joint along `axis` moving the contacts in `contacts`.
    pub const fn prismatic(axis: [R; 3], contacts: u64) -> Self {
        Self {
            kind: JointKind::Prismatic,
            origin: [R::ZERO; 3],
            axis,
            contacts,
            locked: false,
        }
    }

    /// True when this joint moves contact `i`.
    pub fn moves(&self, i: usize) -> bool {
        i < 64 && (self.contacts >> i) & 1 == 1
    }

    /// The twist (v, omega) the joint gives the hand point at `c` per unit
    /// joint rate: (d_ij, l_ij) of (28.8), without the "affects" test.
    pub fn twist_at(&self, c: &Vector3<R>) -> (Vector3<R>, Vector3<R>) {
        let z = Vector3::new(self.axis[0], self.axis[1], self.axis[2]);
        match self.kind {
            JointKind::Prismatic => (z, Vector3::zeros()),
            JointKind::Revolute => {
                let zeta = Vector3::new(self.origin[0], self.origin[1], self.origin[2]);
                // S(c - zeta)^T z = z x (c - zeta)
                (z.cross(&(c - zeta)), z)
            }
        }
    }
}
