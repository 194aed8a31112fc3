//! The capacities the project ships (the CLI's, and the link check's).

/// Contacts per grasp.
pub const CONTACTS: usize = 16;
/// Joints per hand.
pub const JOINTS: usize = 32;
/// Largest l: every contact soft-finger.
pub const L: usize = 4 * CONTACTS;
/// Entries of a G or J buffer: max(n_nu * L, L * JOINTS, 6 n_c * JOINTS).
pub const MAT: usize = 6 * CONTACTS * JOINTS;
/// The shipped grasp type.
pub type Grasp = crate::Grasp<CONTACTS, JOINTS>;
/// The shipped system type.
pub type System = crate::System<CONTACTS, MAT>;
