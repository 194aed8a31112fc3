//! Closure (chapter section 28.5): the Form Closure Test, friction cones,
//! the Approximate Force Closure Test, its exact-cone verdict and Nguyen's
//! planar test.

pub mod cone;
pub mod exact;
pub mod force;
pub mod force_check;
mod force_verdict;
pub mod form;
pub mod lp1_check;
pub mod nguyen;
pub(crate) mod reduced;
pub(crate) use reduced::NullBases;

pub use force_check::{lp2_violation, lp3_violation};
pub use form::*;
pub use lp1_check::lp1_violation;
