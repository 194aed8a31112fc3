//! What users compare grasps by: the quality indices of G and of the
//! hand-object map H_O = (G G^T)^-1 G J ([`measures`]), and the stiffness of
//! a compliant grasp with its synergy Jacobian ([`stiffness`]), as SynGrasp
//! 2.2 defines them. The Ferrari–Canny measures, which need a convex hull,
//! are the host's (`grasp-host`, module `quality`).

pub mod measures;
pub mod stiffness;

pub use measures::{CapsQualityWorkspace, Quality, QualityWorkspace, quality};
pub use stiffness::{
    CapsStiffnessWorkspace, Diagonal, Stiffness, StiffnessInput, StiffnessWorkspace, Synergies,
    grasp_stiffness, synergy_jacobian_into, synergy_system_into,
};

/// `Err(Capacity)` when a workspace of `capacity` entries cannot hold the
/// `needed` ones.
pub(crate) fn check_entries(needed: usize, capacity: usize) -> Result<(), crate::Error> {
    if needed > capacity {
        return Err(crate::Error::Capacity {
            item: crate::error::Item::MatrixEntries,
            needed,
            capacity,
        });
    }
    Ok(())
}
