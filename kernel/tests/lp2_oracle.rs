//! LP2's d* against the two-sided oracle of `oracle/mod.rs`: the kernel's
//! point is feasible for LP2 with F built in the test (d <= d*), and d is
//! not below microlp's d* nor below the upper bound of a dual certificate
//! from Clarabel's multipliers (d >= d* - 1e-9).
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod oracle;

use grasp_kernel::caps;
use grasp_kernel::cone::{Approximation, ConeSettings};
use grasp_kernel::force::{self, CapsForceWorkspace, ForceWorkspace};
use grasp_kernel::simplex::SimplexSettings;
use oracle::{SphereContact, Sys, check_lp2, contact, sphere_grasp};
use proptest::prelude::*;

/// The agreement asked of d*: 1e-9, relative to 1 + |d*|.
const TOL: f64 = 1e-9;

/// The kernel's LP2 (d*, lambda).
fn kernel_lp2(sys: &Sys, c: &ConeSettings) -> (f64, Vec<f64>) {
    kernel_lp2_in(sys, c, &mut Box::new(CapsForceWorkspace::new()))
}

/// A workspace sized by `caps` for the largest grasps below (five
/// soft-finger contacts, n_g = 9): its simplex buffer holds their LP2's
/// tableau and its rows encoded (face rows as their non-zeros), not a
/// plain copy of them (lp/simplex/rows.rs), so the certification of the
/// larger grasps runs on the encoded rows, where `CapsForceWorkspace`'s
/// room always gives a plain copy.
type TightWorkspace = ForceWorkspace<
    { caps::force_entries(5, 0, 9) },
    { caps::force_lines(5, 0, 9) },
    { caps::face_entries(5, 9) },
>;

/// The kernel's LP2 (d*, lambda) in `ws`.
fn kernel_lp2_in<const T: usize, const L: usize, const F: usize>(
    sys: &Sys,
    c: &ConeSettings,
    ws: &mut ForceWorkspace<T, L, F>,
) -> (f64, Vec<f64>) {
    let o = force::lp2(sys, c, &SimplexSettings::DEFAULT, ws).unwrap();
    let d = o.d.unwrap_or_else(|| panic!("LP2 not verified: {o:?}"));
    (d, (0..sys.l()).map(|k| ws.lp.value(k)).collect())
}

fn cone(n_g: usize, circ: bool, b: f64) -> ConeSettings {
    ConeSettings {
        generators: n_g,
        approximation: if circ {
            Approximation::Circumscribed
        } else {
            Approximation::Inscribed
        },
        characteristic_length: b,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Random spatial grasps of a sphere (2 to 5 contacts, HF or SF,
    /// inscribed or circumscribed cones, b = 0.5 or 2).
    #[test]
    fn lp2_matches_the_oracle(
        contacts in prop::collection::vec(contact(), 2..6),
        n_g in 3usize..10,
        circ in any::<bool>(),
        long in any::<bool>(),
    ) {
        let sys = sphere_grasp(&contacts);
        let c = cone(n_g, circ, if long { 2.0 } else { 0.5 });
        let (d, lambda) = kernel_lp2(&sys, &c);
        let tol = TOL * (1.0 + d.abs());
        if let Err(e) = check_lp2(&sys, &c, d, &lambda, tol) {
            prop_assert!(false, "{}", e);
        }
        let (d, lambda) = kernel_lp2_in(&sys, &c, &mut Box::new(TightWorkspace::new()));
        if let Err(e) = check_lp2(&sys, &c, d, &lambda, tol) {
            prop_assert!(false, "tight workspace: {}", e);
        }
    }
}

/// A grasp on which microlp's d* (0.54151317548) is 3.5e-9 below the
/// optimum (found by the property test above when it compared with microlp
/// alone): the kernel's d* must still pass, confirmed by the dual
/// certificate, whatever microlp answers.
#[test]
fn a_grasp_where_microlp_stops_short() {
    let contacts: [SphereContact; 2] = [
        (
            4.971159003780481,
            0.46812621855812686,
            -0.06330788390995203,
            1.4506330483275882,
            0.0,
            false,
        ),
        (
            1.7669775444035087,
            -0.35145762745187026,
            0.03307612373663441,
            0.9265911795181871,
            0.010585776274750831,
            true,
        ),
    ];
    let sys = sphere_grasp(&contacts);
    let c = cone(5, false, 0.5);
    let (d, lambda) = kernel_lp2(&sys, &c);
    let (microlp, cl) = check_lp2(&sys, &c, d, &lambda, TOL * (1.0 + d)).unwrap();
    println!(
        "kernel {d}, microlp {microlp}, Clarabel {} (dual bound {})",
        cl.d, cl.upper
    );
}
