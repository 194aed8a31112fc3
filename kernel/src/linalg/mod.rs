//! Dense linear algebra on fixed-capacity buffers: the matrix type, the
//! kernel's own panic-free SVD, a dense LU, the Gram–Schmidt
//! orthonormalisation and orthogonal complements by Householder reflections, over the
//! scalar [`real::Real`] (`f64` by default, or `f32`).

pub(crate) mod gram_schmidt;
pub(crate) mod householder;
pub(crate) mod lu;
pub mod mat;
pub mod real;
pub mod svd;
pub(crate) mod trig;
