//! # grasp-kernel
//!
//! Grasp analysis after the Handbook of Robotics, chapter 28 "Grasping"
//! (Prattichizzo and Trinkle): contact frames, the grasp matrix G and hand
//! Jacobian J, their null spaces and the grasp classes, and the form- and
//! force-closure linear programs.
//!
//! The crate is `#![no_std]`, never allocates, and has no reachable panic: a
//! link check (`kernel/link-check`) proves it on every build of CI. Every
//! capacity is a const generic; exceeding one is an [`Error`]. Every loop has
//! a bound derived from the capacities. Large buffers live in caller-owned
//! workspaces so a controller can keep them in a `static`.
//!
//! Equation numbers (28.x) refer to the chapter.
#![no_std]
#![warn(missing_docs)]

pub mod closure;
pub mod cone;
pub mod contact;
pub mod contact_forces;
pub mod error;
pub mod force;
pub mod frame;
pub mod grasp;
pub mod hand;
pub mod mat;
pub mod nguyen;
pub mod settings;
pub mod simplex;
pub mod subspace;
pub mod svd;
pub mod system;

pub use closure::{FormClosure, Lp1Variant, form_closure};
pub use contact::{Contact, ContactModel};
pub use error::Error;
pub use frame::Space;
pub use grasp::Grasp;
pub use hand::{Joint, JointKind};
pub use mat::Mat;
pub use settings::Settings;
pub use simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
pub use system::System;

/// The capacities the project ships (the CLI's, and the link check's).
pub mod caps {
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
}
