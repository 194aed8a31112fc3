//! # grasp-host
//!
//! The std harness around `grasp-kernel`: TOML fixtures, the `grasp` command
//! line (analyze, forces, validate, sweep), JSON reports and validation of the
//! chapter's examples.

pub mod builtin;
pub mod draw;
pub mod expect;
pub mod fixture;
pub mod forces;
mod geometry;
pub mod measures;
pub mod pipeline;
pub mod quality;
pub mod random;
pub mod report;
mod source;
pub mod stiffness;
pub mod sweep;
pub mod threshold;
pub mod validate;
pub mod verdicts;
pub mod worst_case;
