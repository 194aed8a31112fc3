//! The full analysis solves LP2 and LP3 in the coordinates of its
//! null-space bases (`lambda = N y`, N an orthonormal basis of N(G) or of
//! N(G) ∩ N(J^T); the kernel's `closure::reduced`) where that needs no
//! more of the simplex's buffer; the stage functions `force::lp2` and
//! `force::lp3` solve them as printed. They are the same programs, so over
//! seeded random grasps at the chapter's sizes both must give the same
//! status and d* to 1e-9 (1 + |d|): each point is verified against the
//! printed rows to the simplex's feasibility tolerance (1e-9 relative),
//! and a reduced program built wrong (a face row, the budget, the map back
//! to lambda) moves d* or fails that verification by far more.
//!
//! The families: HF and SF contacts, 2 to 5 of them, two joints per
//! contact (LP3 runs when N(G) ∩ N(J^T) != 0) and no joints at all (then
//! N(J^T) is everything, N(G) ∩ N(J^T) = N(G), and LP3 runs on every
//! grasp with rank(G) = 6).

use grasp_host::random::random_grasp;
use grasp_kernel::force::{self, CapsForceWorkspace};
use grasp_kernel::lp::verify::LpOutcome;
use grasp_kernel::{Analyzer, Config, ContactModel, SimplexSettings, caps};

/// Grasps per family.
const GRASPS: u64 = 300;

fn agree(what: &str, got: Option<LpOutcome>, want: LpOutcome) {
    let got = got.unwrap_or_else(|| panic!("{what}: the analysis did not solve it"));
    assert_eq!(got.result.status, want.result.status, "{what}");
    match (got.d, want.d) {
        (Some(a), Some(b)) => assert!(
            (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
            "{what}: d* {a} vs {b}"
        ),
        (a, b) => panic!("{what}: d* {a:?} vs {b:?} (both should be verified)"),
    }
}

#[test]
fn the_analysis_and_the_printed_programs_agree() {
    let mut analyzer: Box<Analyzer<caps::Shipped>> = Box::default();
    let mut sys = Box::new(caps::System::new());
    let mut ws = Box::new(CapsForceWorkspace::new());
    let config = Config::DEFAULT;
    let lp = SimplexSettings::DEFAULT;
    let (mut lp2s, mut lp3s) = (0, 0);
    for model in [ContactModel::HF, ContactModel::SF] {
        for n_c in 2..=5 {
            for joints_per_contact in [2, 0] {
                for seed in 0..GRASPS {
                    let g = random_grasp(n_c, joints_per_contact * n_c, model, seed);
                    let what = format!(
                        "{model:?} n_c {n_c} n_q {} seed {seed}",
                        joints_per_contact * n_c
                    );
                    let a = analyzer
                        .analyze(&g)
                        .unwrap_or_else(|e| panic!("{what}: {e}"));
                    g.system_into(&config.tolerances, &mut sys).unwrap();
                    let fc = a.force_closure;
                    if fc.lp2.is_none() {
                        continue; // rank(G) < 6: no LP.
                    }
                    let want = force::lp2(&*sys, &config.cone, &lp, &mut ws).unwrap();
                    agree(&format!("{what}: LP2"), fc.lp2, want);
                    lp2s += 1;
                    if fc.lp3_skipped || fc.lp3.is_none() {
                        continue;
                    }
                    let want = force::lp3(&*sys, &lp, &mut ws).unwrap();
                    agree(&format!("{what}: LP3"), fc.lp3, want);
                    lp3s += 1;
                }
            }
        }
    }
    // Enough of both programs were compared for the test to mean something
    // (SF pairs span every wrench; with no joints every LP2 that closes
    // runs LP3).
    assert!(lp2s > 2_000, "{lp2s} LP2 compared");
    assert!(lp3s > 500, "{lp3s} LP3 compared");
}
