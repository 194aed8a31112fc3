//! # grasp-host
//!
//! The std harness around `grasp-kernel`: TOML fixtures, the `grasp` command
//! line (analyze, validate, sweep), JSON reports and validation of the
//! chapter's examples.

pub mod builtin;
pub mod fixture;
pub mod measures;
pub mod pipeline;
pub mod quality;
pub mod report;
pub mod stiffness;
pub mod sweep;
pub mod validate;
