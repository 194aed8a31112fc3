//! Dense linear algebra on fixed-capacity buffers: the matrix type, the
//! kernel's own panic-free SVD, a dense LU and the Gram–Schmidt
//! orthonormalisation.

pub(crate) mod gram_schmidt;
pub(crate) mod lu;
pub mod mat;
pub mod svd;
