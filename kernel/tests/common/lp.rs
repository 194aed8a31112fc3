//! A linear program written once, solvable by the kernel's simplex and by
//! microlp, with an independent check of a claimed optimum.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
use proptest::prelude::*;

pub const INF: f64 = f64::INFINITY;

/// An LP written once, solvable by both solvers.
#[derive(Debug, Clone)]
pub struct Lp {
    pub c: Vec<f64>,
    pub bounds: Vec<(f64, f64)>,
    pub rows: Vec<(Vec<f64>, Relation, f64)>,
}

impl Lp {
    pub fn new(c: &[f64]) -> Self {
        Lp {
            c: c.to_vec(),
            bounds: vec![(0.0, INF); c.len()],
            rows: vec![],
        }
    }
    pub fn row(mut self, a: &[f64], rel: Relation, b: f64) -> Self {
        self.rows.push((a.to_vec(), rel, b));
        self
    }
    pub fn bound(mut self, j: usize, lo: f64, hi: f64) -> Self {
        self.bounds[j] = (lo, hi);
        self
    }

    pub fn kernel(&self, s: &SimplexSettings) -> (Status, f64, Vec<f64>, usize) {
        let mut ws = Box::new(SimplexWorkspace::<1024, 96>::new());
        self.write(&mut ws);
        let r = ws.solve(s).unwrap();
        let x = ws.solution().to_vec();
        if r.status == Status::Optimal {
            self.verify(&x, r.objective);
        }
        (r.status, r.objective, x, r.pivots)
    }

    /// Writes the program into `ws` (begun afresh).
    pub fn write<const T: usize, const L: usize>(&self, ws: &mut SimplexWorkspace<T, L>) {
        ws.begin(self.c.len()).unwrap();
        ws.set_objective(&self.c).unwrap();
        for (j, &(lo, hi)) in self.bounds.iter().enumerate() {
            ws.set_bounds(j, lo, hi).unwrap();
        }
        for (a, rel, b) in &self.rows {
            ws.add_row(a, *rel, *b).unwrap();
        }
    }

    /// Independent check of a claimed optimum: bounds, rows, objective.
    pub fn verify(&self, x: &[f64], objective: f64) {
        let tol = 1e-7;
        for (j, (&(lo, hi), &v)) in self.bounds.iter().zip(x).enumerate() {
            assert!(
                v >= lo - tol && v <= hi + tol,
                "x{j} = {v} outside [{lo}, {hi}]"
            );
        }
        for (i, (a, rel, b)) in self.rows.iter().enumerate() {
            let s: f64 = a.iter().zip(x).map(|(a, x)| a * x).sum();
            let scale = 1.0 + b.abs();
            let ok = match rel {
                Relation::Le => s <= b + tol * scale,
                Relation::Ge => s >= b - tol * scale,
                Relation::Eq => (s - b).abs() <= tol * scale,
            };
            assert!(ok, "row {i}: {s} {rel:?} {b} fails at x = {x:?}");
        }
        let z: f64 = self.c.iter().zip(x).map(|(c, x)| c * x).sum();
        assert!((z - objective).abs() <= 1e-12 * (1.0 + z.abs()));
    }

    pub fn microlp(&self) -> Result<f64, microlp::Error> {
        use microlp::{ComparisonOp, OptimizationDirection, Problem};
        let mut p = Problem::new(OptimizationDirection::Maximize);
        let vars: Vec<_> = self
            .c
            .iter()
            .zip(&self.bounds)
            .map(|(&c, &b)| p.add_var(c, b))
            .collect();
        for (a, rel, b) in &self.rows {
            let terms: Vec<_> = vars.iter().copied().zip(a.iter().copied()).collect();
            let op = match rel {
                Relation::Le => ComparisonOp::Le,
                Relation::Ge => ComparisonOp::Ge,
                Relation::Eq => ComparisonOp::Eq,
            };
            p.add_constraint(terms.as_slice(), op, *b);
        }
        // microlp's tightest feasibility tolerance (its default, 1e-7, leaves
        // its own optimum off by ~1e-9 on some of these integer programs).
        let mut opts = microlp::SolveOptions::default();
        opts.tolerances.feasibility = 1e-10;
        let out = p.solve_with(opts)?;
        Ok(out.solution().map(|s| s.objective()).unwrap_or(f64::NAN))
    }
}

// Random LPs: small integer data, every relation and kind of bound.

pub fn rel_strategy() -> impl Strategy<Value = Relation> {
    prop_oneof![Just(Relation::Le), Just(Relation::Ge), Just(Relation::Eq)]
}

pub fn bound_strategy() -> impl Strategy<Value = (f64, f64)> {
    prop_oneof![
        4 => Just((0.0, INF)),
        1 => Just((-INF, INF)),
        1 => (-3i32..=0).prop_map(|l| (l as f64, INF)),
        1 => (0i32..=4).prop_map(|h| (-INF, h as f64)),
        2 => (-3i32..=1, 0i32..=4).prop_map(|(l, w)| (l as f64, (l + w) as f64)),
    ]
}

prop_compose! {
    pub fn random_lp()(n in 1usize..=5, m in 0usize..=6)
        (c in prop::collection::vec(-5i32..=5, n),
         bounds in prop::collection::vec(bound_strategy(), n),
         rows in prop::collection::vec(
             (prop::collection::vec(-4i32..=4, n), rel_strategy(), -6i32..=8), m))
        -> Lp {
        Lp {
            c: c.iter().map(|&v| v as f64).collect(),
            bounds,
            rows: rows
                .into_iter()
                .map(|(a, r, b)| (a.iter().map(|&v| v as f64).collect(), r, b as f64))
                .collect(),
        }
    }
}
