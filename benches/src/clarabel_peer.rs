//! Clarabel (an interior-point conic solver) on LP2, the peer the LP2 groups
//! measure beside microlp: the same program, built from G and the face rows
//! inside the timed call, as the kernel builds its own.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use grasp_kernel::caps;

/// LP2 exactly as printed (maximise d: G lambda = 0, F lambda >= d 1,
/// d >= 0, e lambda <= n_c), solved by Clarabel at its default settings
/// (gap and feasibility tolerances 1e-8: what a user of it gets); returns
/// d*, or NaN when Clarabel does not report it solved.
///
/// Clarabel's form is `A x + s = b`, s in a product cone, x = (lambda, d):
/// G lambda + s = 0 (s in the zero cone), then -F lambda + d + s = 0,
/// -d + s = 0 and e lambda + s = n_c (s >= 0).
pub fn clarabel_lp2(sys: &caps::System, f: &[Vec<f64>]) -> f64 {
    let (l, n_nu) = (sys.l(), sys.n_nu());
    let n = l + 1;
    let m = n_nu + f.len() + 2;
    // Columns of A: lambda_k (G's column k, then -F's column k, then the
    // budget's 1 at a contact's normal component), then d.
    let normal: Vec<bool> = (0..l)
        .map(|k| sys.blocks().iter().any(|b| b.offset == k))
        .collect();
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for k in 0..l {
        for a in 0..n_nu {
            let v = sys.g.get(a, k);
            if v != 0.0 {
                rowval.push(a);
                nzval.push(v);
            }
        }
        for (i, row) in f.iter().enumerate() {
            let v = row.get(k).copied().unwrap_or(0.0);
            if v != 0.0 {
                rowval.push(n_nu + i);
                nzval.push(-v);
            }
        }
        if normal.get(k).copied().unwrap_or(false) {
            rowval.push(m - 1);
            nzval.push(1.0);
        }
        colptr.push(rowval.len());
    }
    for i in 0..f.len() {
        rowval.push(n_nu + i);
        nzval.push(1.0);
    }
    rowval.push(m - 2);
    nzval.push(-1.0);
    colptr.push(rowval.len());
    let a = CscMatrix::new(m, n, colptr, rowval, nzval);
    let p = CscMatrix::<f64>::zeros((n, n));
    let mut q = vec![0.0; n];
    q[l] = -1.0;
    let mut b = vec![0.0; m];
    b[m - 1] = sys.n_c() as f64;
    let cones = [ZeroConeT(n_nu), NonnegativeConeT(m - n_nu)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .expect("Clarabel's default settings");
    let Ok(mut solver) = DefaultSolver::new(&p, &q, &a, &b, &cones, settings) else {
        return f64::NAN;
    };
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved => solver.solution.x[l],
        _ => f64::NAN,
    }
}
