//! The independent checks of LP2 and LP3 points (section 28.5.2), on points
//! whose violations are worked out by hand. Each row `a^T x (rel) b`
//! contributes `violation / (1 + sum |a_k x_k| + |b|)`; the check returns
//! the largest. The face matrix F is written here from SPEC.md section 5
//! (planar HF: F_i = (1 / sqrt(1 + mu^2)) [[mu, 1], [mu, -1]], (28.47)),
//! not by the kernel's cone code.
//!
//! LP2's grasp (given by its matrices): two planar HF contacts, contact 1
//! at (1, 1) with normal (-1, 0) and tangent (0, -1), contact 2 at (-1, -1)
//! with normal (1, 0) and tangent (0, 1); wrench rows (fx, fy, mz), columns
//! (n1, t1, n2, t2), mz = p x (column's force):
//!
//! ```text
//! G = [[-1,  0,  1,  0],
//!      [ 0, -1,  0,  1],
//!      [ 1, -1,  1, -1]]
//! ```
//!
//! rank 3, N(G) = span (1, 1, 1, 1): the squeeze along the diagonal, with
//! tangential components. At mu = 4/3, sqrt(1 + mu^2) = 5/3 and
//! F_i = [[0.8, 0.6], [0.8, -0.6]], so lambda = s (1, 1, 1, 1) meets the
//! faces with 1.4 s and 0.2 s: LP2's d* = 0.2 (s = 1, where e lambda = 2 s
//! reaches n_c = 2).
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

mod common;

use grasp_kernel::closure::{lp2_violation, lp3_violation};
use grasp_kernel::cone::ConeSettings;
use grasp_kernel::force::{self, ForceWorkspace};
use grasp_kernel::lp::verify::accepts;
use grasp_kernel::{Error, SimplexSettings, System};

type Sys = System<4, 64>;

/// LP2's grasp above with friction mu1, mu2.
fn lp2_system(mu1: f64, mu2: f64) -> Sys {
    common::diagonal_squeeze(mu1, mu2)
}

/// SPEC.md section 5, planar HF: (1 / sqrt(1 + mu^2)) [[mu, 1], [mu, -1]].
fn planar_hf_faces(mu: f64) -> [[f64; 2]; 2] {
    let s = 1.0 / (1.0 + mu * mu).sqrt();
    [[s * mu, s], [s * mu, -s]]
}

/// F = Blockdiag(F_1, F_2) (28.46), 4 rows of l = 4 entries, row-major.
fn composite(mu1: f64, mu2: f64) -> [f64; 16] {
    let (a, b) = (planar_hf_faces(mu1), planar_hf_faces(mu2));
    [
        a[0][0], a[0][1], 0.0, 0.0, //
        a[1][0], a[1][1], 0.0, 0.0, //
        0.0, 0.0, b[0][0], b[0][1], //
        0.0, 0.0, b[1][0], b[1][1],
    ]
}

const MU: f64 = 4.0 / 3.0;

fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-15, "{a} != {b}");
}

#[test]
fn the_faces_are_the_ones_worked_out() {
    // mu = 4/3: 1 / sqrt(1 + 16/9) = 3/5, so 0.8 and 0.6; mu = 3/4: 0.6, 0.8.
    let f = planar_hf_faces(MU);
    close(f[0][0], 0.8);
    close(f[0][1], 0.6);
    close(f[1][1], -0.6);
    let f = planar_hf_faces(0.75);
    close(f[0][0], 0.6);
    close(f[0][1], 0.8);
}

#[test]
fn lp2_a_point_of_the_squeeze_satisfies_every_row() {
    let sys = lp2_system(MU, MU);
    let f = composite(MU, MU);
    // G (1, 1, 1, 1) = 0; faces 1.4 and 0.2 >= 0.1; e lambda = 2 <= 2
    // (only the normals count: all four components sum to 4); d >= 0.
    assert_eq!(lp2_violation(&sys, &f, &[1.0; 4], 0.1).unwrap(), 0.0);
    assert_eq!(lp2_violation(&sys, &f, &[0.0; 4], 0.0).unwrap(), 0.0);
}

#[test]
fn lp2_a_point_off_the_null_space_violates_g() {
    let sys = lp2_system(MU, MU);
    let f = composite(MU, MU);
    // lambda = (0.5, 0.5, 1, 0.5): fx = -0.5 + 1 = 0.5, terms 1.5: 0.5 / 2.5
    // = 0.2; fy = -0.5 + 0.5 = 0; mz = 0.5 - 0.5 + 1 - 0.5 = 0.5, terms 2.5:
    // 0.5 / 3.5. Faces 0.7, 0.1, 1.1, 0.5 >= d = 0.05; e lambda = 1.5 <= 2.
    let v = lp2_violation(&sys, &f, &[0.5, 0.5, 1.0, 0.5], 0.05).unwrap();
    close(v, 0.2);
}

#[test]
fn lp2_a_point_over_the_budget_violates_e_lambda() {
    let sys = lp2_system(MU, MU);
    let f = composite(MU, MU);
    // 1.5 (1, 1, 1, 1) is in N(G), meets the faces with 2.1 and 0.3 >= 0.1;
    // e lambda = 3 <= 2 fails by 1: 1 / (1 + 3 + 2) = 1/6.
    let v = lp2_violation(&sys, &f, &[1.5; 4], 0.1).unwrap();
    close(v, 1.0 / 6.0);
}

#[test]
fn lp2_a_margin_above_a_face_violates_it() {
    let sys = lp2_system(MU, MU);
    let f = composite(MU, MU);
    // d = 0.5 above the face rows 0.8 - 0.6 = 0.2 of both contacts:
    // 0.2 - 0.5 = -0.3, terms 0.8 + 0.6 + 0.5: 0.3 / 2.9. (The other rows
    // hold: 1.4 >= 0.5, G lambda = 0, e lambda = 2.)
    let v = lp2_violation(&sys, &f, &[1.0; 4], 0.5).unwrap();
    close(v, 0.3 / 2.9);
    // At d = 0.2 (the optimum) every row holds up to rounding.
    let v = lp2_violation(&sys, &f, &[1.0; 4], 0.2).unwrap();
    assert!(v <= 1e-16, "{v}");
}

#[test]
fn lp2_the_second_contacts_faces_are_checked_at_its_columns() {
    // Contact 2 at mu = 3/4: F_2 = [[0.6, 0.8], [0.6, -0.8]], whose second
    // row gives 0.6 - 0.8 = -0.2 at (1, 1): -0.2 - 0.1 = -0.3, terms
    // 0.6 + 0.8 + 0.1: 0.3 / 2.5 = 0.12. Contact 1's rows (1.4, 0.2) hold.
    let sys = lp2_system(MU, 0.75);
    let f = composite(MU, 0.75);
    let v = lp2_violation(&sys, &f, &[1.0; 4], 0.1).unwrap();
    close(v, 0.12);
    // The same point against contact 1 at mu = 3/4 and contact 2 at 4/3.
    let f = composite(0.75, MU);
    let v = lp2_violation(&sys, &f, &[1.0; 4], 0.1).unwrap();
    close(v, 0.12);
}

#[test]
fn lp2_a_negative_margin_violates_d_at_least_0() {
    let sys = lp2_system(MU, MU);
    let f = composite(MU, MU);
    // d = -0.5: the faces hold (0.2 + 0.5), d >= 0 fails: 0.5 / (1 + 0.5).
    let v = lp2_violation(&sys, &f, &[1.0; 4], -0.5).unwrap();
    close(v, 1.0 / 3.0);
}

#[test]
fn lp2_bad_input() {
    let sys = lp2_system(MU, MU);
    let f = composite(MU, MU);
    let v = lp2_violation(&sys, &f, &[1.0, f64::NAN, 1.0, 1.0], 0.1).unwrap();
    assert_eq!(v, f64::INFINITY);
    let e = lp2_violation(&sys, &f, &[1.0; 3], 0.1).unwrap_err();
    assert_eq!(
        e,
        Error::Dimension {
            name: 'x',
            expected: 4,
            found: 3
        }
    );
    // 7 entries are not rows of l = 4: the next multiple is 8.
    let e = lp2_violation(&sys, &f[..7], &[1.0; 4], 0.1).unwrap_err();
    assert_eq!(
        e,
        Error::Dimension {
            name: 'F',
            expected: 8,
            found: 7
        }
    );
    // No face rows at all: only G, e lambda and d >= 0 are checked.
    assert_eq!(lp2_violation(&sys, &[], &[1.0; 4], 5.0).unwrap(), 0.0);
}

/// The kernel's own LP2 on this grasp: d* = 0.2 as worked out above, and
/// its point passes the check with the F written here.
#[test]
fn lp2_the_kernels_point_passes_with_the_faces_written_here() {
    let sys = lp2_system(MU, MU);
    let lp = SimplexSettings::DEFAULT;
    let mut ws = Box::new(ForceWorkspace::<256, 32, 64>::new());
    let r = force::lp2(&sys, &ConeSettings::DEFAULT, &lp, &mut ws).unwrap();
    let d = r.d.unwrap();
    assert!((d - 0.2).abs() <= 1e-12, "{d}");
    let x = ws.lp.solution();
    let v = lp2_violation(&sys, &composite(MU, MU), &x[..4], x[4]).unwrap();
    assert!(accepts(v, &lp), "{v}");
    // The point is the squeeze (1, 1, 1, 1).
    for &xi in &x[..4] {
        assert!((xi - 1.0).abs() <= 1e-9, "{x:?}");
    }
}

// ------------------------------------------------------------------- LP3

/// Two planar frictionless contacts pushing against each other along x
/// (G's force rows (-1, 1), (0, 0); moment row 0) and one joint whose
/// column of J is `j` (l = 2 rows, n_q = 1), or no joint.
fn lp3_system(j: Option<[f64; 2]>) -> Sys {
    common::pwof_squeeze(j)
}

#[test]
fn lp3_the_uncontrollable_squeeze_satisfies_every_row() {
    // J^T lambda = lambda_1 - lambda_2: the squeeze (1, 1) is in N(G) and
    // N(J^T); normals 1 >= d = 1; e lambda = 2 <= 2.
    let sys = lp3_system(Some([1.0, -1.0]));
    assert_eq!(lp3_violation(&sys, &[1.0, 1.0], 1.0).unwrap(), 0.0);
}

#[test]
fn lp3_a_force_the_joint_feels_violates_j_t() {
    // J^T lambda = lambda_1 + lambda_2 = 2 at (1, 1): 2 / (1 + 2) = 2/3;
    // G lambda = 0, normals 1 >= 0.5, e lambda = 2 hold.
    let sys = lp3_system(Some([1.0, 1.0]));
    close(lp3_violation(&sys, &[1.0, 1.0], 0.5).unwrap(), 2.0 / 3.0);
}

#[test]
fn lp3_a_margin_above_the_normals_violates_them() {
    // Normals 1 below d = 1.5: 0.5 / (1 + 1 + 1.5) = 1/7.
    let sys = lp3_system(Some([1.0, -1.0]));
    close(lp3_violation(&sys, &[1.0, 1.0], 1.5).unwrap(), 1.0 / 7.0);
}

#[test]
fn lp3_over_the_budget_and_off_the_null_space() {
    let sys = lp3_system(Some([1.0, -1.0]));
    // (2, 2): e lambda = 4 <= 2 fails by 2: 2 / (1 + 4 + 2) = 2/7.
    close(lp3_violation(&sys, &[2.0, 2.0], 1.0).unwrap(), 2.0 / 7.0);
    // d = -0.5: 0.5 / (1 + 0.5) = 1/3 (the normals hold).
    close(lp3_violation(&sys, &[1.0, 1.0], -0.5).unwrap(), 1.0 / 3.0);
    // No joint: (1, 0.5) has fx = -0.5, terms 1.5: 0.5 / 2.5 = 0.2;
    // normals 1, 0.5 >= 0.25, e lambda = 1.5 <= 2.
    let sys = lp3_system(None);
    close(lp3_violation(&sys, &[1.0, 0.5], 0.25).unwrap(), 0.2);
    assert_eq!(lp3_violation(&sys, &[1.0, 1.0], 1.0).unwrap(), 0.0);
    let e = lp3_violation(&sys, &[1.0; 3], 1.0).unwrap_err();
    assert_eq!(
        e,
        Error::Dimension {
            name: 'x',
            expected: 2,
            found: 3
        }
    );
    assert_eq!(
        lp3_violation(&sys, &[f64::NAN, 1.0], 1.0).unwrap(),
        f64::INFINITY
    );
}

/// The kernel's own LP3 on the uncontrollable squeeze: d* = 1 (lambda =
/// (1, 1) and e lambda <= 2), and its point passes the check.
#[test]
fn lp3_the_kernels_point_passes() {
    let sys = lp3_system(Some([1.0, -1.0]));
    let lp = SimplexSettings::DEFAULT;
    let mut ws = Box::new(ForceWorkspace::<256, 32, 64>::new());
    let r = force::lp3(&sys, &lp, &mut ws).unwrap();
    let d = r.d.unwrap();
    assert!((d - 1.0).abs() <= 1e-12, "{d}");
    let x = ws.lp.solution();
    let v = lp3_violation(&sys, &x[..2], x[2]).unwrap();
    assert!(accepts(v, &lp), "{v}");
}
