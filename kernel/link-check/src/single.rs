//! The single-precision paths (`Mat<N, f32>`, `SvdWorkspace<.., f32>`,
//! `SimplexWorkspace<.., f32>`, and the front doors `Analyzer<Small, f32>`
//! and `ContactForceSolver<Small, f32>` on Example 1) linked into the
//! check, so a panic reachable only in f32 fails to link as well. Their results are kept from the
//! optimiser with `black_box`, not folded into the checksum, so the f64
//! output of the check is unchanged.

use core::hint::black_box;

use grasp_kernel::caps::{GraspOf, Small};
use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
use grasp_kernel::svd::SvdWorkspace;
use grasp_kernel::{
    Analyzer, ContactForceSolver, ContactModel, Grasp, Mat, Resist, Settings, Space,
};

use crate::Global;

/// The f32 front doors and their grasp.
pub static ANALYZER32: Global<Analyzer<Small, f32>> = Global::new(Analyzer::new());
/// The f32 contact-force solver.
pub static SOLVER32: Global<ContactForceSolver<Small, f32>> =
    Global::new(ContactForceSolver::new());
/// Example 1 in f32.
pub static GRASP32: Global<GraspOf<Small, f32>> = Global::new(Grasp::new(Space::Spatial));

/// `Analyzer<Small, f32>` (with the exact cones) and
/// `ContactForceSolver<Small, f32>` on Example 1 with their f32 defaults:
/// the number of calls that failed, gave an uncertified answer, or an
/// analysis other than the chapter's (rank(G) = 6, frictional form closure).
fn front_door() -> u32 {
    let mut failures = 0;
    let g = GRASP32.get();
    crate::example_1(g, [ContactModel::SF, ContactModel::HF]);
    let a = ANALYZER32.get();
    a.set_exact(black_box(true));
    match a.analyze(g) {
        Ok(r) if r.subspaces.rank.g == 6 && r.force_closure.frictional_form_closure => {
            black_box(r.marginal());
        }
        _ => failures += 1,
    }
    let s = SOLVER32.get();
    let w = black_box([0.0f32, 0.0, -9.81, 0.0, 0.1, 0.0]);
    let ok = s.load(g).is_ok()
        && s.resist(&w, black_box(20.0)).is_ok_and(|f| {
            black_box(f.lambda());
            f.status != Resist::Inaccurate
        });
    if !ok {
        failures += 1;
    }
    failures
}

/// f32 buffers for a 6 x 12 decomposition (the grasp matrix's shape at four
/// contacts).
pub static SVD32: Global<SvdWorkspace<72, 144, 12, f32>> = Global::new(SvdWorkspace::new());
/// An f32 matrix for it and for the null space.
pub static MAT32: Global<Mat<144, f32>> = Global::new(Mat::new());
/// An f32 dense simplex.
pub static DENSE32: Global<SimplexWorkspace<256, 32, f32>> = Global::new(SimplexWorkspace::new());

/// The f32 SVD (with its null space and least-norm solve) and an f32 LP:
/// the number of calls that failed.
pub fn stage(settings: &Settings) -> u32 {
    let mut failures = 0;
    let (ws, a) = (SVD32.get(), MAT32.get());
    if a.reshape(6, 12).is_err() {
        failures += 1;
    }
    for (k, x) in a.as_mut_slice().iter_mut().enumerate() {
        *x = black_box(((k * 7 + 3) % 11) as f32 * 0.25 - 1.0);
    }
    match ws.compute(a, settings) {
        Ok(r) => {
            black_box(r.rank);
            let mut x = [0f32; 12];
            let b = black_box([0.5f32; 6]);
            if ws.solve(&b, &mut x).is_err() {
                failures += 1;
            }
            black_box(x);
            if ws.null_space_into(a).is_err() {
                failures += 1;
            }
        }
        Err(_) => failures += 1,
    }
    let s = black_box(SimplexSettings {
        feasibility_abs: 1e-5,
        feasibility_rel: 1e-5,
        optimality_abs: 1e-5,
        optimality_rel: 1e-5,
        pivot_tol: 1e-5,
        ..SimplexSettings::DEFAULT
    });
    let lp = DENSE32.get();
    let built = lp.begin(2).is_ok()
        && lp.set_objective(&black_box([1.0f32, 1.0])).is_ok()
        && lp
            .add_row(&black_box([1.0f32, 2.0]), Relation::Le, 4.0)
            .is_ok()
        && lp
            .add_row(&black_box([3.0f32, 1.0]), Relation::Le, 6.0)
            .is_ok();
    match lp.solve(&s) {
        Ok(r) if built && r.status == Status::Optimal => {
            black_box(lp.solution());
        }
        _ => failures += 1,
    }
    failures + front_door()
}
