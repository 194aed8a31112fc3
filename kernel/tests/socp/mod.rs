//! An independent exact-cone oracle: the frictional form closure margin of
//! a grasp for Coulomb's quadratic cones, solved by Clarabel (interior
//! point, second-order cones), written here from the cones' definitions
//! (not from the kernel's bracket):
//!
//! ```text
//! maximise t  s.t.  G lambda = 0,  e lambda <= n_c,  and per contact
//!   HF spatial: |(f_t, f_o)| + t <= mu f_n
//!   HF planar:  |f_t| + t <= mu f_n
//!   SF:         |(f_t, f_o)| / mu + |m_n| / (b upsilon) + t <= f_n
//!   PwoF:       t <= f_n
//! ```
//!
//! A positive t* is a lambda with G lambda = 0 strictly inside every cone:
//! frictional form closure (Definition 9, exact cones) iff t* > 1e-9 (the
//! kernel's closed_tol).
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]
#![allow(dead_code)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT,
    SolverStatus, SupportedConeT, ZeroConeT,
};
use grasp_kernel::{ContactModel, Space, System};

/// The threshold on t* (the kernel's default closed_tol).
pub const CLOSED_TOL: f64 = 1e-9;

/// Clarabel's answer: t* and its status.
#[derive(Debug, Clone, Copy)]
pub struct Margin {
    /// The optimal margin t*.
    pub t: f64,
    /// Clarabel's status.
    pub status: SolverStatus,
}

impl Margin {
    /// Frictional form closure for the exact cones: t* > 1e-9.
    pub fn closed(&self) -> bool {
        self.t > CLOSED_TOL
    }
}

/// Rows of `A x + s = b` of one cone block, built densely.
struct Program {
    n: usize,
    rows: Vec<(Vec<(usize, f64)>, f64)>,
    cones: Vec<SupportedConeT<f64>>,
}

impl Program {
    /// Appends a cone of `rows.len()` rows: s = b - A x in the cone.
    fn push(&mut self, cone: SupportedConeT<f64>, rows: Vec<(Vec<(usize, f64)>, f64)>) {
        self.rows.extend(rows);
        self.cones.push(cone);
    }
}

/// The exact-cone margin t* of `sys` with characteristic length `b`
/// (the SF cones need mu > 0 and b upsilon > 0).
pub fn exact_margin<const C: usize, const N: usize>(sys: &System<C, N>, b: f64) -> Margin {
    let l = sys.l();
    // Variables: lambda (l), t (index l), then per SF contact u, w.
    let sf = sys
        .blocks()
        .iter()
        .filter(|k| k.model == ContactModel::SF)
        .count();
    let t = l;
    let mut p = Program {
        n: l + 1 + 2 * sf,
        rows: Vec::new(),
        cones: Vec::new(),
    };
    // G lambda = 0: s = -G lambda = 0.
    let g: Vec<_> = (0..sys.n_nu())
        .map(|a| ((0..l).map(|k| (k, sys.g.get(a, k))).collect(), 0.0))
        .collect();
    p.push(ZeroConeT(sys.n_nu()), g);
    // e lambda <= n_c: s = n_c - e lambda >= 0.
    let e = sys.blocks().iter().map(|k| (k.offset, 1.0)).collect();
    p.push(NonnegativeConeT(1), vec![(e, sys.n_c() as f64)]);
    let mut aux = l + 1;
    for k in sys.blocks() {
        let (o, mu) = (k.offset, k.mu);
        match (k.model, sys.space) {
            (ContactModel::PwoF, _) => {
                // s = f_n - t >= 0.
                p.push(NonnegativeConeT(1), vec![(vec![(o, -1.0), (t, 1.0)], 0.0)]);
            }
            (_, Space::Planar) => {
                // s = mu f_n -+ f_t - t >= 0.
                let rows = [1.0, -1.0]
                    .map(|sg| (vec![(o, -mu), (o + 1, sg), (t, 1.0)], 0.0))
                    .to_vec();
                p.push(NonnegativeConeT(2), rows);
            }
            (ContactModel::HF, Space::Spatial) => {
                // (mu f_n - t, f_t, f_o) in the second-order cone.
                let rows = vec![
                    (vec![(o, -mu), (t, 1.0)], 0.0),
                    (vec![(o + 1, -1.0)], 0.0),
                    (vec![(o + 2, -1.0)], 0.0),
                ];
                p.push(SecondOrderConeT(3), rows);
            }
            (ContactModel::SF, Space::Spatial) => {
                let bt = b * k.torsion;
                assert!(
                    mu > 0.0 && bt > 0.0,
                    "the oracle's SF cone needs mu, b upsilon > 0"
                );
                let (u, w) = (aux, aux + 1);
                aux += 2;
                // (u, f_t, f_o) in the second-order cone: u >= |(f_t, f_o)|.
                let soc = vec![
                    (vec![(u, -1.0)], 0.0),
                    (vec![(o + 1, -1.0)], 0.0),
                    (vec![(o + 2, -1.0)], 0.0),
                ];
                p.push(SecondOrderConeT(3), soc);
                // w -+ m_n >= 0, and f_n - u / mu - w / bt - t >= 0.
                let lin = vec![
                    (vec![(w, -1.0), (o + 3, 1.0)], 0.0),
                    (vec![(w, -1.0), (o + 3, -1.0)], 0.0),
                    (vec![(o, -1.0), (u, 1.0 / mu), (w, 1.0 / bt), (t, 1.0)], 0.0),
                ];
                p.push(NonnegativeConeT(3), lin);
            }
        }
    }
    solve(&p, t)
}

fn solve(p: &Program, t: usize) -> Margin {
    let (m, n) = (p.rows.len(), p.n);
    let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
    for j in 0..n {
        for (i, (row, _)) in p.rows.iter().enumerate() {
            let v: f64 = row.iter().filter(|(k, _)| *k == j).map(|(_, v)| v).sum();
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(m, n, colptr, rowval, nzval);
    let b: Vec<f64> = p.rows.iter().map(|(_, b)| *b).collect();
    let pm = CscMatrix::<f64>::zeros((n, n));
    let mut q = vec![0.0; n];
    q[t] = -1.0;
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .max_iter(200)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&pm, &q, &a, &b, &p.cones, settings).unwrap();
    solver.solve();
    Margin {
        t: solver.solution.x[t],
        status: solver.solution.status,
    }
}
