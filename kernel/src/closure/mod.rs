//! Closure (chapter section 28.5): the Form Closure Test, friction cones,
//! the Approximate Force Closure Test, its exact-cone verdict and Nguyen's
//! planar test.

pub mod cone;
pub mod exact;
pub mod force;
pub mod form;
pub mod nguyen;

pub use form::*;
