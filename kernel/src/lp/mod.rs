//! Linear programming: the kernel's bounded, certified simplex.

pub mod simplex;
