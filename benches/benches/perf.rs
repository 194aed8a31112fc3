//! Performance targets of the subspace analysis and the LPs, kernel beside
//! its peer in the same group (nalgebra's std SVD; microlp at its tightest
//! feasibility tolerance, 1e-10, as in the kernel's oracle tests).
//!
//! `cargo bench -p grasp-benches --bench perf -- --quick` for a smoke run.
//! Groups:
//! - `subspaces`: [`subspace::analyze`] vs six nalgebra SVDs, on
//!   example-1-sf-hf (n_nu = 6, l = 7, n_q = 5) and example-3-hyperstatic
//!   (l = 9, n_q = 3).
//! - `lp1_box7`: LP1 (28.36–28.40) of the seven-contact spatial box
//!   (fixture box-seven-contacts, d* = 0.875): [`closure::lp1`] vs microlp on
//!   the printed program, each building its problem inside the timed loop.
//! - `lp2_hf3`: LP2 of three HF contacts with n_g = 8 (example-3-hyperstatic:
//!   10 variables, 6 + 24 + 1 rows): [`force::lp2`] vs microlp on the printed
//!   program.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use grasp_benches::{nalgebra_subspaces, system};
use grasp_kernel::closure::{self, Lp1Variant, Lp1Workspace};
use grasp_kernel::cone::{self, ConeSettings};
use grasp_kernel::force::{self, CapsForceWorkspace};
use grasp_kernel::simplex::SimplexSettings;
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::{Mat, Settings, caps};
use microlp::{ComparisonOp, OptimizationDirection, Problem};

const S: Settings = Settings::DEFAULT;
const LP: SimplexSettings = SimplexSettings::DEFAULT;

/// microlp's tightest feasibility tolerance (its default is 1e-7).
fn microlp_options() -> microlp::SolveOptions {
    let mut opts = microlp::SolveOptions::default();
    opts.tolerances.feasibility = 1e-10;
    opts
}

/// LP1 as printed (lambda free, d >= 0), by microlp: d*.
fn microlp_lp1(sys: &caps::System) -> f64 {
    let nc = sys.n_c();
    let blocks = sys.blocks();
    let mut pb = Problem::new(OptimizationDirection::Maximize);
    let lam: Vec<_> = (0..nc)
        .map(|_| pb.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    let d = pb.add_var(1.0, (0.0, f64::INFINITY));
    for a in 0..sys.n_nu() {
        let terms: Vec<_> = lam
            .iter()
            .zip(blocks)
            .map(|(&v, b)| (v, sys.g.get(a, b.offset)))
            .collect();
        pb.add_constraint(terms.as_slice(), ComparisonOp::Eq, 0.0);
    }
    for &l in &lam {
        pb.add_constraint([(l, 1.0), (d, -1.0)], ComparisonOp::Ge, 0.0);
    }
    let ones: Vec<_> = lam.iter().map(|&l| (l, 1.0)).collect();
    pb.add_constraint(ones.as_slice(), ComparisonOp::Le, nc as f64);
    pb.solve_with(microlp_options())
        .expect("LP1 solves")
        .solution()
        .expect("LP1 is feasible and bounded")
        .objective()
}

/// LP2 as printed (lambda free, d >= 0), by microlp: d*. `f` is the
/// composite face matrix F.
fn microlp_lp2<const M: usize>(sys: &caps::System, f: &Mat<M>) -> f64 {
    let l = sys.l();
    let mut p = Problem::new(OptimizationDirection::Maximize);
    let lam: Vec<_> = (0..l)
        .map(|_| p.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    let d = p.add_var(1.0, (0.0, f64::INFINITY));
    for a in 0..sys.n_nu() {
        let terms: Vec<_> = lam
            .iter()
            .zip(sys.g.row(a))
            .map(|(&v, &g)| (v, g))
            .collect();
        p.add_constraint(&terms, ComparisonOp::Eq, 0.0);
    }
    for r in 0..f.rows() {
        let mut terms: Vec<_> = lam.iter().zip(f.row(r)).map(|(&v, &x)| (v, x)).collect();
        terms.push((d, -1.0));
        p.add_constraint(&terms, ComparisonOp::Ge, 0.0);
    }
    let e: Vec<_> = sys.blocks().iter().map(|b| (lam[b.offset], 1.0)).collect();
    p.add_constraint(&e, ComparisonOp::Le, sys.n_c() as f64);
    p.solve_with(microlp_options())
        .expect("LP2 solves")
        .solution()
        .expect("LP2 is feasible and bounded")
        .objective()
}

fn subspaces(c: &mut Criterion) {
    let mut group = c.benchmark_group("subspaces");
    for name in ["example-1-sf-hf", "example-3-hyperstatic"] {
        let sys = system(name);
        let mut ws: Box<CapsWorkspace> = Box::new(CapsWorkspace::new());
        group.bench_function(format!("kernel/{name}"), |b| {
            b.iter(|| subspace::analyze(black_box(sys.as_ref()), &S, &mut ws).unwrap())
        });
        group.bench_function(format!("nalgebra/{name}"), |b| {
            b.iter(|| nalgebra_subspaces(black_box(&sys.g), black_box(&sys.j)))
        });
    }
    group.finish();
}

fn lp1_box7(c: &mut Criterion) {
    let sys = system("box-seven-contacts");
    let mut ws = Box::new(Lp1Workspace::new());
    // Same program, same answer (checked once, outside the timing).
    let ours = closure::lp1(&sys, None, Lp1Variant::Standard, &LP, &mut ws.lp)
        .unwrap()
        .objective;
    let theirs = microlp_lp1(&sys);
    assert!((ours - 0.875).abs() < 1e-12 && (theirs - 0.875).abs() < 1e-9);
    let mut group = c.benchmark_group("lp1_box7");
    group.bench_function("kernel", |b| {
        b.iter(|| {
            closure::lp1(
                black_box(sys.as_ref()),
                None,
                Lp1Variant::Standard,
                &LP,
                &mut ws.lp,
            )
            .unwrap()
        })
    });
    group.bench_function("microlp", |b| b.iter(|| microlp_lp1(black_box(&sys))));
    group.finish();
}

fn lp2_hf3(c: &mut Criterion) {
    let sys = system("example-3-hyperstatic");
    let cs = ConeSettings::DEFAULT;
    assert_eq!(cs.generators, 8);
    let mut ws: Box<CapsForceWorkspace> = Box::new(CapsForceWorkspace::new());
    let mut f = Box::new(Mat::<8192>::new());
    cone::friction_constraints(&sys, &cs, &mut f).unwrap();
    assert_eq!((sys.l(), f.rows()), (9, 24));
    let ours = force::lp2(&sys, &cs, &LP, &mut ws).unwrap().d.unwrap();
    let theirs = microlp_lp2(&sys, &f);
    assert!((ours - theirs).abs() <= 1e-9 * (1.0 + theirs.abs()));
    let mut group = c.benchmark_group("lp2_hf3");
    group.bench_function("kernel", |b| {
        b.iter(|| force::lp2(black_box(sys.as_ref()), &cs, &LP, &mut ws).unwrap())
    });
    // microlp gets F precomputed: only the LP is timed.
    group.bench_function("microlp", |b| {
        b.iter(|| microlp_lp2(black_box(&sys), black_box(f.as_ref())))
    });
    group.finish();
}

criterion_group!(benches, subspaces, lp1_box7, lp2_hf3);
criterion_main!(benches);
