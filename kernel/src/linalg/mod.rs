//! Dense linear algebra on fixed-capacity buffers: the matrix type and the
//! kernel's own panic-free SVD.

pub mod mat;
pub mod svd;
