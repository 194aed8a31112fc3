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
//!
//! # A controller cycle
//!
//! Build the grasp from the contact geometry, select G and J, and ask for the
//! contact forces that resist the current external wrench (the shipped
//! capacities: 16 contacts, 32 joints; every buffer is caller-owned):
//!
//! ```
//! use grasp_kernel::contact_forces::{contact_forces, Resist};
//! use grasp_kernel::cone::ConeSettings;
//! use grasp_kernel::force::CapsForceWorkspace;
//! use grasp_kernel::simplex::SimplexSettings;
//! use grasp_kernel::{caps, Contact, ContactModel, Joint, Settings, Space};
//!
//! // Example 1 of the chapter: a unit sphere, contact 1 soft finger, contact 2 hard finger.
//! let mut grasp = caps::Grasp::new(Space::Spatial);
//! for (c, s, model) in [(-0.8, -0.6, ContactModel::SF), (0.8, -0.6, ContactModel::HF)] {
//!     let mut k = Contact::new([c, s, 0.0], [-c, -s, 0.0], model);
//!     k.mu = 1.0;
//!     k.torsion = 0.5;
//!     grasp.push_contact(k)?;
//! }
//! grasp.push_joint(Joint::revolute([-0.6, -1.7, 0.0], [0.0, 0.0, 1.0], 0b01))?;
//! grasp.push_joint(Joint::revolute([1.44, -1.08, 0.0], [0.0, 0.0, 1.0], 0b10))?;
//!
//! // In a controller these live in `static`s; here on the heap of the test.
//! let mut sys = Box::new(caps::System::new());
//! let mut ws = Box::new(CapsForceWorkspace::new());
//! let settings = Settings::DEFAULT;
//! grasp.system_into(&settings, &mut sys)?; // G (6 x 7) and J (7 x 2), (28.18)
//!
//! let gravity = [0.0, -0.5, 0.0, 0.0, 0.0, 0.0]; // external wrench g
//! let (mut lambda, mut tau) = ([0.0; 7], [0.0; 2]);
//! let r = contact_forces(&sys, &gravity, 2.0, &settings, &ConeSettings::DEFAULT,
//!                        &SimplexSettings::DEFAULT, &mut ws, &mut lambda, &mut tau)?;
//! assert_eq!(r.status, Resist::Resisted); // G lambda = -g, lambda inside the cones
//! # Ok::<(), grasp_kernel::Error>(())
//! ```
#![no_std]
#![warn(missing_docs)]

pub mod caps;
pub mod closure;
pub mod contact_forces;
pub mod error;
pub mod linalg;
pub mod lp;
pub mod model;
pub mod quality;
pub mod settings;
pub mod subspace;

pub use closure::{cone, force, nguyen};
pub use linalg::{mat, svd};
pub use lp::simplex;
pub use model::{contact, frame, grasp, hand, system};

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
