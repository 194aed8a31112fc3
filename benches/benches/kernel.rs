//! Criterion benches of every kernel stage, with peers in the same group.
//!
//! `cargo bench -p grasp-benches --bench kernel` runs every group; add
//! `-- --quick` for a smoke run (about a minute). Inputs are deterministic:
//! the chapter fixtures, the seven-contact box, and seeded random grasps at
//! the shipped capacities (see `grasp_benches::case`).
//!
//! Groups (ids `group/function/case`, read back by `grasp-bench readme`):
//!
//! | group | functions | what is timed |
//! |---|---|---|
//! | `frames` | `kernel` | validation and contact frames R_i (28.4) |
//! | `assembly` | `gt`, `jt` | complete G~^T and J~ (28.14), frames included |
//! | `selection` | `kernel` | G = (H G~^T)^T, J = H J~ from geometry (28.18), frames included |
//! | `svd` | `kernel`, `nalgebra` | the SVD of [G; J^T], with U and V |
//! | `subspaces` | `kernel`, `nalgebra` | ranks, bases, classes; nalgebra: its six SVDs |
//! | `lp1` | `kernel`, `microlp`, `form_closure` | LP1 (28.36–28.40); form_closure adds rank(G_n) |
//! | `lp2` | `kernel`, `microlp` | LP2 (frictional form closure) |
//! | `lp3` | `kernel` | LP3 (internal-force control) |
//! | `contact_forces` | `kernel`, `grip_cold`, `grip_warm` | contact forces resisting a unit weight (margin, cold); the least grip, cold and warm-started with the weight turning 1 degree per call |
//! | `full` | `kernel` | frames, G, J, subspaces, classes, LP1, LP2, LP3 |
//! | `scaling_contacts` | `full`, `lp1`, `lp2` | against n_c = 2..16 (HF, 2 n_c joints) |
//! | `scaling_joints` | `full`, `subspaces` | against n_q (8 HF contacts) |

use core::hint::black_box;
use core::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use grasp_benches::{
    Case, Workspaces, case, clarabel_lp2, dmatrix, face_rows, full_analysis, microlp_lp1,
    microlp_lp2, nalgebra_subspaces, random_name, stack,
};
use grasp_benches::{S, SCALING_CONTACTS, SCALING_JOINTS, SCALING_JOINTS_CONTACTS};
use grasp_benches::{
    SCALING_JOINTS_PER_CONTACT, contact_forces, grip_cold, grip_warm, load_solver, lp1, lp2, lp3,
};
use grasp_kernel::closure::{self, Lp1Variant};
use grasp_kernel::subspace;
use grasp_kernel::svd::SvdWorkspace;
use grasp_kernel::{ContactModel, caps};

/// The chapter examples and the random grasp at the shipped capacities.
const GEOMETRY: &[&str] = &["example-1-sf-hf", "example-3-hyperstatic", "caps-16sf-32q"];

fn built(c: &Case) -> Box<caps::System> {
    let mut sys = Box::new(caps::System::new());
    c.grasp.system_into(&S, &mut sys).expect("valid grasp");
    sys
}

fn frames(c: &mut Criterion) {
    let mut group = c.benchmark_group("frames");
    for name in GEOMETRY {
        let k = case(name);
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| black_box(&k.grasp).frames(&S).expect("valid"))
        });
    }
    group.finish();
}

fn assembly(c: &mut Criterion) {
    let mut group = c.benchmark_group("assembly");
    for name in GEOMETRY {
        let k = case(name);
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("gt", name), |b| {
            b.iter(|| {
                black_box(&k.grasp)
                    .complete_grasp_matrix_t(&S, &mut ws.complete)
                    .expect("valid")
            })
        });
        group.bench_function(BenchmarkId::new("jt", name), |b| {
            b.iter(|| {
                black_box(&k.grasp)
                    .complete_hand_jacobian(&S, &mut ws.complete)
                    .expect("valid")
            })
        });
    }
    group.finish();
}

fn selection(c: &mut Criterion) {
    let mut group = c.benchmark_group("selection");
    for name in GEOMETRY {
        let k = case(name);
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| {
                black_box(&k.grasp)
                    .system_into(&S, &mut ws.sys)
                    .expect("valid")
            })
        });
    }
    group.finish();
}

fn svd(c: &mut Criterion) {
    let mut group = c.benchmark_group("svd");
    for name in GEOMETRY {
        let sys = built(&case(name));
        let m = stack(&sys);
        let mut ws: Box<SvdWorkspace<4096>> = Box::new(SvdWorkspace::new());
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| ws.compute(black_box(m.as_ref()), &S).expect("fits"))
        });
        let d = dmatrix(m.as_ref());
        group.bench_function(BenchmarkId::new("nalgebra", name), |b| {
            b.iter(|| black_box(d.clone()).svd(true, true))
        });
    }
    group.finish();
}

fn subspaces(c: &mut Criterion) {
    let mut group = c.benchmark_group("subspaces");
    for name in GEOMETRY {
        let sys = built(&case(name));
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| subspace::analyze(black_box(sys.as_ref()), &S, &mut ws.sub).expect("fits"))
        });
        group.bench_function(BenchmarkId::new("nalgebra", name), |b| {
            b.iter(|| nalgebra_subspaces(black_box(&sys.g), black_box(&sys.j)))
        });
    }
    group.finish();
}

fn lp1_group(c: &mut Criterion) {
    let mut group = c.benchmark_group("lp1");
    for name in ["box7-pwof", "caps-16pwof"] {
        let k = case(name);
        let sys = built(&k);
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| lp1(black_box(&sys), &mut ws.lp1))
        });
        group.bench_function(BenchmarkId::new("form_closure", name), |b| {
            b.iter(|| {
                closure::form_closure(
                    black_box(sys.as_ref()),
                    None,
                    Lp1Variant::Standard,
                    &S,
                    &grasp_benches::LP,
                    &mut ws.lp1,
                )
                .expect("valid")
            })
        });
        group.bench_function(BenchmarkId::new("microlp", name), |b| {
            b.iter(|| microlp_lp1(black_box(&sys)))
        });
    }
    group.finish();
}

fn lp2_group(c: &mut Criterion) {
    let mut group = c.benchmark_group("lp2");
    for name in ["example-3-hyperstatic", "example-1-sf-hf", "caps-16sf-32q"] {
        let k = case(name);
        let sys = built(&k);
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| lp2(black_box(&sys), &k.cone, &mut ws.force))
        });
        let f = face_rows(&sys, &k.cone);
        group.bench_function(BenchmarkId::new("microlp", name), |b| {
            b.iter(|| microlp_lp2(black_box(&sys), black_box(&f)))
        });
        group.bench_function(BenchmarkId::new("clarabel", name), |b| {
            b.iter(|| clarabel_lp2(black_box(&sys), black_box(&f)))
        });
    }
    group.finish();
}

fn lp3_group(c: &mut Criterion) {
    let mut group = c.benchmark_group("lp3");
    for name in GEOMETRY {
        let sys = built(&case(name));
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| lp3(black_box(&sys), &mut ws.force))
        });
    }
    group.finish();
}

fn contact_forces_group(c: &mut Criterion) {
    let mut group = c.benchmark_group("contact_forces");
    for name in GEOMETRY {
        let k = case(name);
        let sys = built(&k);
        let mut ws = Workspaces::new();
        load_solver(&sys, &k.cone, &mut ws.solver);
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| contact_forces(black_box(&mut ws.solver)))
        });
        group.bench_function(BenchmarkId::new("grip_cold", name), |b| {
            b.iter(|| grip_cold(black_box(&mut ws.solver)))
        });
        let mut k = 0;
        group.bench_function(BenchmarkId::new("grip_warm", name), |b| {
            b.iter(|| {
                k += 1;
                grip_warm(black_box(&mut ws.solver), k)
            })
        });
    }
    group.finish();
}

fn full(c: &mut Criterion) {
    let mut group = c.benchmark_group("full");
    for name in grasp_benches::CASES {
        let k = case(name);
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("kernel", name), |b| {
            b.iter(|| full_analysis(black_box(&k), &mut ws))
        });
    }
    group.finish();
}

fn scaling_contacts(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling_contacts");
    group
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for n in SCALING_CONTACTS {
        let k = case(&random_name(
            n,
            ContactModel::HF,
            SCALING_JOINTS_PER_CONTACT * n,
        ));
        let sys = built(&k);
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("full", n), |b| {
            b.iter(|| full_analysis(black_box(&k), &mut ws))
        });
        group.bench_function(BenchmarkId::new("lp1", n), |b| {
            b.iter(|| lp1(black_box(&sys), &mut ws.lp1))
        });
        group.bench_function(BenchmarkId::new("lp2", n), |b| {
            b.iter(|| lp2(black_box(&sys), &k.cone, &mut ws.force))
        });
    }
    group.finish();
}

fn scaling_joints(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling_joints");
    group
        .sample_size(30)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for &q in SCALING_JOINTS {
        let k = case(&random_name(SCALING_JOINTS_CONTACTS, ContactModel::HF, q));
        let sys = built(&k);
        let mut ws = Workspaces::new();
        group.bench_function(BenchmarkId::new("full", q), |b| {
            b.iter(|| full_analysis(black_box(&k), &mut ws))
        });
        group.bench_function(BenchmarkId::new("subspaces", q), |b| {
            b.iter(|| subspace::analyze(black_box(sys.as_ref()), &S, &mut ws.sub).expect("fits"))
        });
    }
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(4))
}

criterion_group! {
    name = benches;
    config = config();
    targets = frames, assembly, selection, svd, subspaces, lp1_group, lp2_group, lp3_group,
        contact_forces_group, full, scaling_contacts, scaling_joints
}
criterion_main!(benches);
