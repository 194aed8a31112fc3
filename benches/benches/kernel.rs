//! Criterion benches of every kernel stage, with peers in the same group.
//!
//! `cargo bench -p grasp-benches` runs everything; add `-- --quick` for a
//! smoke run. Inputs are the chapter fixtures (deterministic).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use grasp_benches::{dmatrix, grasp, nalgebra_subspaces, system};
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::svd::SvdWorkspace;
use grasp_kernel::{Settings, caps};

const S: Settings = Settings::DEFAULT;

fn geometry(c: &mut Criterion) {
    let mut group = c.benchmark_group("geometry");
    for name in ["example-1-sf-hf", "example-3-hyperstatic"] {
        let g = grasp(name);
        let mut sys = Box::new(caps::System::new());
        group.bench_function(format!("system_into/{name}"), |b| {
            b.iter(|| black_box(&g).system_into(&S, &mut sys).unwrap())
        });
    }
    group.finish();
}

fn svd(c: &mut Criterion) {
    let mut group = c.benchmark_group("svd");
    for name in ["example-1-sf-hf", "example-3-hyperstatic"] {
        let sys = system(name);
        // The largest decomposition of the analysis: [G; J^T].
        let mut stack = Box::new(grasp_kernel::Mat::<{ caps::MAT }>::new());
        stack.reshape(sys.n_nu() + sys.n_q(), sys.l()).unwrap();
        for k in 0..sys.l() {
            for a in 0..sys.n_nu() {
                stack.set(a, k, sys.g.get(a, k));
            }
            for q in 0..sys.n_q() {
                stack.set(sys.n_nu() + q, k, sys.j.get(k, q));
            }
        }
        let mut ws: Box<SvdWorkspace<4096>> = Box::new(SvdWorkspace::new());
        group.bench_function(format!("kernel/{name}"), |b| {
            b.iter(|| ws.compute(black_box(stack.as_ref()), &S).unwrap())
        });
        let d = dmatrix(stack.as_ref());
        group.bench_function(format!("nalgebra/{name}"), |b| {
            b.iter(|| black_box(d.clone()).svd(true, true))
        });
    }
    group.finish();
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

criterion_group!(benches, geometry, svd, subspaces);
criterion_main!(benches);
