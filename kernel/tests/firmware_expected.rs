//! The numbers the firmware program (firmware/src/expected.rs) checks the
//! kernel against on Cortex-M: LP2's d* of Example 1 recomputed here by
//! microlp (its point verified against LP2 built from G and the cones in
//! the test), and bounded above by the dual certificate from Clarabel's
//! multipliers; the cases the chapter says are not closed have d* = 0.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

#[path = "../../firmware/src/expected.rs"]
#[allow(dead_code)]
mod expected;
mod oracle;

use grasp_kernel::cone::ConeSettings;
use grasp_kernel::{Contact, Grasp, Settings, Space};
use oracle::{Sys, clarabel_lp2, friction_matrix, lp2_violation, microlp_lp2};

/// The agreement asked of d*: 1e-9, relative to 1 + |d*|.
const TOL: f64 = 1e-9;

/// Example 1's contacts (chapter-examples.md: c_i = (cos, sin, 0), n_i =
/// -c_i, t_i = (sin, -cos, 0)); LP2 does not involve the joints.
fn example_1(case: &expected::Case) -> Box<Sys> {
    let mut g = Grasp::<16, 32>::new(Space::Spatial);
    for (i, (c, s)) in [(-0.8f64, -0.6f64), (0.8, -0.6)].into_iter().enumerate() {
        let mut k = Contact::new([c, s, 0.0], [-c, -s, 0.0], case.models[i]);
        k.tangent = Some([s, -c, 0.0]);
        k.mu = case.mu[i];
        k.torsion = 0.5;
        g.push_contact(k).unwrap();
    }
    let mut sys = Box::new(Sys::new());
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    sys
}

#[test]
fn lp2_d_star_of_every_firmware_case_matches_the_oracle() {
    let cone = ConeSettings::DEFAULT;
    let mut checked = 0;
    for case in expected::TABLE_28_8.iter().chain(&expected::PART_6) {
        let sys = example_1(case);
        if sys.n_c() != 2 || case.nullity[1] != 0 {
            continue; // rank(G) < 6 (HF, HF): LP2 is not run.
        }
        let f = friction_matrix(&sys, &cone);
        let (d, lambda) = microlp_lp2(&sys, &f);
        let v = lp2_violation(&sys, &f, &lambda, d);
        assert!(
            v <= TOL,
            "{}: microlp's point violates LP2 by {v:e}",
            case.name
        );
        let upper = clarabel_lp2(&sys, &f, &cone).upper;
        let want = case.d_lp2.unwrap_or(0.0);
        assert!(
            (d - want).abs() <= TOL * (1.0 + want.abs()),
            "{}: microlp's d* = {d}, the firmware expects {want}",
            case.name
        );
        assert!(
            want <= upper + TOL * (1.0 + upper.abs()),
            "{}: the firmware's d* {want} is above the dual bound {upper}",
            case.name
        );
        checked += 1;
    }
    assert_eq!(checked, 6);
}
