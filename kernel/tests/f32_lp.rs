//! The simplex in single precision (`SimplexWorkspace<T, L, f32>`) against
//! the same solver in `f64` on the same (f32-representable) programs, and against optima that
//! can be stated by hand.
//!
//! Settings: the f64 defaults (1e-9) are below f32's resolution (eps_f32 =
//! 1.19e-7), so the f32 runs use [`SETTINGS32`], every tolerance 1e-5 (84
//! eps_f32): above the rounding of a row activity of the programs below
//! (`n eps sum |a_ij x_j|`, about 1e-5 for n = 8, |a| <= 1, |x| <= 10 in the
//! worst case, far less in the typical one).
//!
//! What must hold for any f32 answer, and why:
//! - A claimed `Optimal` point satisfies every row to the feasibility
//!   tolerance plus the rounding of the row's activity in f32 (the solver
//!   certifies on its own f32 activities), checked here in f64.
//! - Its objective is within 1e-3 (relative to max(1, |f64 optimum|)) of
//!   the f64 optimum: it is the exact optimum of a program whose rows and
//!   reduced costs moved by at most the tolerances (1e-5 relative, 1e-4
//!   absolute at |b| <= 10), and the dual multipliers of these well-posed
//!   random programs are O(1) to O(10).
//! - Clear-cut infeasibility and unboundedness are reported as such.
//! - No outcome other than the f64 one or `Numerical`.
#![allow(
    clippy::indexing_slicing,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    missing_docs
)]

mod common;

use common::splitmix::SplitMix as Rng;
use grasp_kernel::Error;
use grasp_kernel::Real;
use grasp_kernel::simplex::{Relation, SimplexResult, SimplexSettings, SimplexWorkspace, Status};

/// The building and solving API of the simplex, over its scalar.
trait Lp<R> {
    fn begin(&mut self, n: usize) -> Result<(), Error>;
    fn set_bounds(&mut self, j: usize, lo: R, hi: R) -> Result<(), Error>;
    fn set_objective(&mut self, c: &[R]) -> Result<(), Error>;
    fn add_row(&mut self, a: &[R], rel: Relation, b: R) -> Result<usize, Error>;
    fn solve(&mut self, s: &SimplexSettings) -> Result<SimplexResult, Error>;
    fn solution(&self) -> &[R];
}

macro_rules! impl_lp {
    ($ws:ident) => {
        impl<const T: usize, const L: usize, R: Real> Lp<R> for $ws<T, L, R> {
            fn begin(&mut self, n: usize) -> Result<(), Error> {
                $ws::begin(self, n)
            }
            fn set_bounds(&mut self, j: usize, lo: R, hi: R) -> Result<(), Error> {
                $ws::set_bounds(self, j, lo, hi)
            }
            fn set_objective(&mut self, c: &[R]) -> Result<(), Error> {
                $ws::set_objective(self, c)
            }
            fn add_row(&mut self, a: &[R], rel: Relation, b: R) -> Result<usize, Error> {
                $ws::add_row(self, a, rel, b)
            }
            fn solve(&mut self, s: &SimplexSettings) -> Result<SimplexResult, Error> {
                $ws::solve(self, s)
            }
            fn solution(&self) -> &[R] {
                $ws::solution(self)
            }
        }
    };
}
impl_lp!(SimplexWorkspace);

/// The solver in f32 (boxed: the dense tableau is large).
fn solvers32() -> [Box<dyn Lp<f32>>; 1] {
    [Box::new(SimplexWorkspace::<8192, 128, f32>::new())]
}

/// The solver in f64.
fn solvers64() -> [Box<dyn Lp<f64>>; 1] {
    [Box::new(SimplexWorkspace::<8192, 128>::new())]
}

const NAMES: [&str; 1] = ["dense"];

const EPS: f64 = f32::EPSILON as f64;

const SETTINGS32: SimplexSettings = SimplexSettings {
    feasibility_abs: 1e-5,
    feasibility_rel: 1e-5,
    optimality_abs: 1e-5,
    optimality_rel: 1e-5,
    pivot_tol: 1e-5,
    ..SimplexSettings::DEFAULT
};

/// maximise x + y  s.t.  x + 2y <= 4,  3x + y <= 6,  x, y >= 0: the vertex
/// (1.6, 1.2), objective 2.8. The vertex solves M x = b with M = [[1, 2],
/// [3, 1]], kappa(M) = 2.618 (singular values 3.618 and 1.382), so a
/// backward-stable solve errs by at most a few kappa eps |x|: 4 kappa eps 2.
#[test]
fn the_doc_example_in_f32() {
    for (mut ws, name) in solvers32().into_iter().zip(NAMES) {
        doc_example(ws.as_mut(), name);
    }
}

fn doc_example(ws: &mut dyn Lp<f32>, name: &str) {
    ws.begin(2).unwrap();
    ws.set_objective(&[1.0, 1.0]).unwrap();
    ws.add_row(&[1.0, 2.0], Relation::Le, 4.0).unwrap();
    ws.add_row(&[3.0, 1.0], Relation::Le, 6.0).unwrap();
    let r = ws.solve(&SETTINGS32).unwrap();
    assert_eq!(r.status, Status::Optimal, "{name}");
    let tol = 4.0 * 2.618 * EPS * 2.0;
    let x = ws.solution();
    assert!((f64::from(x[0]) - 1.6).abs() <= tol, "{name}: {x:?}");
    assert!((f64::from(x[1]) - 1.2).abs() <= tol, "{name}: {x:?}");
    assert!(
        (r.objective - 2.8).abs() <= 2.0 * tol,
        "{name}: {}",
        r.objective
    );
}

/// A random program with a strictly feasible point x0 (every row has slack
/// 0.1 to 1 there) and bounds [-10, 10]: feasible and bounded.
struct Program {
    n: usize,
    a: Vec<Vec<f32>>,
    b: Vec<f32>,
    c: Vec<f32>,
}

fn program(n: usize, m: usize, seed: u64) -> Program {
    let mut rng = Rng(seed);
    let x0: Vec<f32> = (0..n).map(|_| rng.f32()).collect();
    let a: Vec<Vec<f32>> = (0..m)
        .map(|_| (0..n).map(|_| rng.f32()).collect())
        .collect();
    let b = a
        .iter()
        .map(|row| {
            let ax: f64 = row
                .iter()
                .zip(&x0)
                .map(|(&p, &q)| f64::from(p) * f64::from(q))
                .sum();
            (ax + 0.55 + 0.45 * rng.next()) as f32
        })
        .collect();
    let c = (0..n).map(|_| rng.f32()).collect();
    Program { n, a, b, c }
}

fn load<R: Real>(ws: &mut dyn Lp<R>, p: &Program) {
    let r = |x: f32| R::from_f64(f64::from(x));
    ws.begin(p.n).unwrap();
    for j in 0..p.n {
        ws.set_bounds(j, r(-10.0), r(10.0)).unwrap();
    }
    let c: Vec<R> = p.c.iter().map(|&x| r(x)).collect();
    ws.set_objective(&c).unwrap();
    for (row, &b) in p.a.iter().zip(&p.b) {
        let row: Vec<R> = row.iter().map(|&x| r(x)).collect();
        ws.add_row(&row, Relation::Le, r(b)).unwrap();
    }
}

#[test]
fn random_programs_f32_against_f64() {
    for k in 0..NAMES.len() {
        random_programs(k);
    }
}

fn random_programs(k: usize) {
    let name = NAMES[k];
    let mut optimal = 0;
    let mut total = 0;
    let mut worst: f64 = 0.0;
    for (n, m) in [(4, 12), (4, 24), (8, 24), (8, 48)] {
        for seed in 0..25 {
            let p = program(n, m, 100 * n as u64 + m as u64 * 7 + seed);
            let mut w64 = solvers64().into_iter().nth(k).unwrap();
            load(w64.as_mut(), &p);
            let r64 = w64.solve(&SimplexSettings::DEFAULT).unwrap();
            assert_eq!(
                r64.status,
                Status::Optimal,
                "{name} f64 {n}x{m} seed {seed}"
            );
            let mut w32 = solvers32().into_iter().nth(k).unwrap();
            load(w32.as_mut(), &p);
            let r32 = w32.solve(&SETTINGS32).unwrap();
            total += 1;
            let tag = format!("{name}: {n} vars, {m} rows, seed {seed}");
            match r32.status {
                Status::Numerical => continue,
                Status::Optimal => optimal += 1,
                other => panic!("{tag}: f32 {other:?}"),
            }
            let x: Vec<f64> = w32.solution().iter().map(|&v| f64::from(v)).collect();
            for (i, (row, &b)) in p.a.iter().zip(&p.b).enumerate() {
                let terms = row.iter().zip(&x).map(|(&a, &x)| f64::from(a) * x);
                let (ax, scale) = terms.fold((0.0, 0.0), |(s, t), v| (s + v, t + v.abs()));
                let b = f64::from(b);
                let tol = 1e-5 + 1e-5 * b.abs() + n as f64 * EPS * scale;
                assert!(ax - b <= tol, "{tag}: row {i} violated by {}", ax - b);
            }
            for &v in &x {
                assert!(v.abs() <= 10.0 + 1e-5 + 1e-5 * 10.0, "{tag}: bound, {v}");
            }
            let gap = (r32.objective - r64.objective).abs() / r64.objective.abs().max(1.0);
            worst = worst.max(gap);
            assert!(gap <= 1e-3, "{tag}: {} vs {}", r32.objective, r64.objective);
        }
    }
    println!("{name}: f32 optimal {optimal} of {total}; worst relative objective gap {worst:.2e}");
    // Numerical is allowed, but on these well-posed programs it is the rare
    // exception: at least 9 in 10 must be certified.
    assert!(
        10 * optimal >= 9 * total,
        "{name}: only {optimal} of {total} optimal"
    );
}

#[test]
fn infeasible_and_unbounded_in_f32() {
    for (mut ws, name) in solvers32().into_iter().zip(NAMES) {
        infeasible_and_unbounded(ws.as_mut(), name);
    }
}

fn infeasible_and_unbounded(ws: &mut dyn Lp<f32>, name: &str) {
    // x >= 1 and x <= 0 (a row), margin 1 against tolerances of 1e-5.
    ws.begin(1).unwrap();
    ws.set_objective(&[1.0]).unwrap();
    ws.set_bounds(0, 1.0, f32::INFINITY).unwrap();
    ws.add_row(&[1.0], Relation::Le, 0.0).unwrap();
    let r = ws.solve(&SETTINGS32).unwrap();
    assert_eq!(r.status, Status::Infeasible, "{name}");
    // maximise x  s.t.  x - y <= 1,  x, y >= 0: the ray (1, 1) is unblocked.
    ws.begin(2).unwrap();
    ws.set_objective(&[1.0, 0.0]).unwrap();
    ws.add_row(&[1.0, -1.0], Relation::Le, 1.0).unwrap();
    let r = ws.solve(&SETTINGS32).unwrap();
    assert_eq!(r.status, Status::Unbounded, "{name}");
}
