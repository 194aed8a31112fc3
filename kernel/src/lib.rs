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
//! a bound derived from the capacities.
//!
//! Equation numbers (28.x) refer to the chapter.
//!
//! # The front door
//!
//! Two types own every buffer, sized by one capacity type chosen once
//! ([`caps::Shipped`]: 16 contacts, 32 joints; [`caps::Small`]: 4 contacts,
//! 12 joints; or your own with [`capacity!`]), validate one [`Config`] once,
//! and are `const`-constructible so a controller can keep them in a
//! `static`:
//!
//! - [`Analyzer`]: the full analysis of a grasp in one call
//!   ([`analysis`]: G and J, subspaces, classes, properties, form closure,
//!   force closure), from geometry or from explicit matrices.
//! - [`ContactForceSolver`]: configured once, loaded when the geometry
//!   changes, then [`ContactForceSolver::forces`] every cycle
//!   ([`controller`]: the least grip with a safety factor and limits, or
//!   the margin objective of [`ContactForceSolver::resist`]; lambda, tau =
//!   J^T lambda and a status).
//!
//! The stage functions they call ([`subspace::analyze`],
//! [`closure::form_closure`], [`force::force_closure`], ...) stay public
//! for callers who want one stage alone.
//!
//! Indices in the Rust API are 0-based (contact `i`, joint `j`, wrench row
//! `a`, bit `i` of a joint's contact mask); messages print them 1-based, as
//! the chapter and the fixtures number them (`contact 1` is index 0).
//!
//! ```
//! use grasp_kernel::{Analyzer, ContactForceSolver, Resist, caps};
//! # use grasp_kernel::{Contact, ContactModel, Joint, Space};
//! # let mut grasp = caps::GraspOf::<caps::Small>::new(Space::Spatial);
//! # for (c, s, model) in [(-0.8, -0.6, ContactModel::SF), (0.8, -0.6, ContactModel::HF)] {
//! #     let mut k = Contact::new([c, s, 0.0], [-c, -s, 0.0], model);
//! #     k.mu = 1.0;
//! #     k.torsion = 0.5;
//! #     grasp.push_contact(k)?;
//! # }
//! # grasp.push_joint(Joint::revolute([-0.6, -1.7, 0.0], [0.0, 0.0, 1.0], 0b01))?;
//! # grasp.push_joint(Joint::revolute([1.44, -1.08, 0.0], [0.0, 0.0, 1.0], 0b10))?;
//! static SOLVER_INIT: ContactForceSolver<caps::Small> = ContactForceSolver::new();
//! let mut analyzer = Box::new(Analyzer::<caps::Small>::new());
//! let a = analyzer.analyze(&grasp)?; // Example 1, Part 5
//! assert!(a.force_closure.frictional_form_closure);
//!
//! let mut solver = Box::new(ContactForceSolver::<caps::Small>::new());
//! solver.load(&grasp)?;
//! let f = solver.resist(&[0.0, -0.5, 0.0, 0.0, 0.0, 0.0], 2.0)?;
//! assert_eq!(f.status, Resist::Resisted);
//! # let _ = &SOLVER_INIT;
//! # Ok::<(), grasp_kernel::Error>(())
//! ```
//!
//! `kernel/examples/controller.rs` keeps the solver in a `static` behind a
//! mutex, as an embedded controller would.
#![no_std]
#![warn(missing_docs)]

pub mod analysis;
pub mod caps;
pub mod closure;
pub mod config;
pub mod controller;
pub mod error;
pub mod linalg;
pub mod lp;
pub mod model;
pub mod quality;
pub mod subspace;

/// The integration tests' seeded generator (`splitmix64`), for the unit
/// tests too.
#[cfg(test)]
#[allow(dead_code)]
#[path = "../tests/common/splitmix.rs"]
mod splitmix;

pub use closure::{cone, exact, force, nguyen};
pub use linalg::{mat, svd};
pub use lp::simplex;
pub use model::{contact, frame, grasp, hand, system};

pub use analysis::{Analysis, Analyzer};
pub use closure::{FormClosure, Lp1Variant};
pub use config::{Config, Settings};
pub use contact::{Contact, ContactModel};
pub use controller::{ContactForceSolver, ContactForces, Resist};
pub use error::Error;
pub use frame::Space;
pub use grasp::Grasp;
pub use hand::{Joint, JointKind};
pub use linalg::real::Real;
pub use mat::Mat;
pub use simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
pub use system::{Matrices, System};

/// The README's Rust examples, compiled and run as doc-tests.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct ReadmeDoctests;
