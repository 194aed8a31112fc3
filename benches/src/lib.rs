//! Shared inputs for the criterion benches: the chapter fixtures as kernel
//! systems, and the peers measured beside the kernel.

use grasp_host::builtin;
use grasp_kernel::caps;

/// The built-in fixture `name` as a kernel system (G, J, contact blocks).
pub fn system(name: &str) -> Box<caps::System> {
    let fx = builtin::fixtures()
        .expect("built-in fixtures parse")
        .into_iter()
        .find(|f| f.name == name)
        .unwrap_or_else(|| panic!("no built-in fixture {name}"));
    fx.system(&grasp_kernel::Settings::DEFAULT).expect("fixture builds")
}

/// The built-in fixture `name`'s geometry.
pub fn grasp(name: &str) -> Box<caps::Grasp> {
    let fx = builtin::fixtures()
        .expect("built-in fixtures parse")
        .into_iter()
        .find(|f| f.name == name)
        .unwrap_or_else(|| panic!("no built-in fixture {name}"));
    match fx.source {
        grasp_host::fixture::Source::Geometry(g) => g,
        _ => panic!("{name} is given as matrices"),
    }
}

/// Row-major copy of a kernel matrix as an nalgebra DMatrix.
pub fn dmatrix<const N: usize>(m: &grasp_kernel::Mat<N>) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_row_slice(m.rows(), m.cols(), m.as_slice())
}

/// The peer of the kernel's subspace analysis: nalgebra's (std) SVD, with U
/// and V, of the six matrices the kernel decomposes (G, G^T, J, J^T, GJ,
/// [G; J^T]); returns the ranks with the same tolerance rule.
pub fn nalgebra_subspaces<const N: usize>(g: &grasp_kernel::Mat<N>, j: &grasp_kernel::Mat<N>) -> [usize; 6] {
    let g = dmatrix(g);
    let j = dmatrix(j);
    let gj = &g * &j;
    let mut stack = nalgebra::DMatrix::zeros(g.nrows() + j.ncols(), g.ncols());
    stack.rows_mut(0, g.nrows()).copy_from(&g);
    stack.rows_mut(g.nrows(), j.ncols()).copy_from(&j.transpose());
    let rank = |m: nalgebra::DMatrix<f64>| {
        let s = m.svd(true, true);
        let max = s.singular_values.max().max(1.0);
        s.singular_values.iter().filter(|&&x| x > 1e-9 * max).count()
    };
    [
        rank(g.clone()),
        rank(g.transpose()),
        rank(j.clone()),
        rank(j.transpose()),
        rank(gj),
        rank(stack),
    ]
}
