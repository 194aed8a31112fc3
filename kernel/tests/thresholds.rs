//! The closure verdicts at their threshold: grasps whose exact LP1 or LP2
//! d* lies just below, at and just above `Settings::closed_tol` (SPEC.md
//! section 5: closed means d* > closed_tol), built by moving a closed grasp
//! toward its degenerate limit, with d* derived in closed form here.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod common;

use grasp_kernel::closure::{Lp1Variant, Lp1Workspace, form_closure};
use grasp_kernel::cone::ConeSettings;
use grasp_kernel::force::{self, CapsForceWorkspace, NotForceClosed};
use grasp_kernel::simplex::SimplexSettings;
use grasp_kernel::subspace::{self, CapsWorkspace};
use grasp_kernel::{Contact, ContactModel, Grasp, Settings, Space, System};

type Sys = System<16, 3072>;
const LP: SimplexSettings = SimplexSettings::DEFAULT;

/// Simplex tolerances well below the default closed_tol. With the defaults
/// (1e-9 feasibility, optimality and pivot tolerances) the simplex cannot
/// resolve d* of the order of closed_tol: it reports d* = 0 for these
/// grasps up to an exact d* of 2e-9 (measured), so the verdict at the default
/// threshold is tested with the simplex resolving d* to ~1e-16.
const TIGHT: SimplexSettings = SimplexSettings {
    feasibility_abs: 1e-14,
    feasibility_rel: 1e-14,
    optimality_abs: 1e-14,
    optimality_rel: 1e-14,
    pivot_tol: 1e-13,
    ..SimplexSettings::DEFAULT
};

fn system(contacts: &[([f64; 2], [f64; 2], ContactModel, f64)]) -> Box<Sys> {
    let mut g = Grasp::<16, 32>::new(Space::Planar);
    for &(p, n, model, mu) in contacts {
        let mut k = Contact::new([p[0], p[1], 0.0], [n[0], n[1], 0.0], model);
        k.mu = mu;
        g.push_contact(k).unwrap();
    }
    let mut sys = Box::new(Sys::new());
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    sys
}

/// Four frictionless contacts on the square [-1, 1]^2: left (-1, 0) and
/// right (1, eps) pushing along x, bottom (0, -1) and top (1, 1) along y.
/// Their wrenches (fx, fy, mz = p x n) are (1, 0, 0), (-1, 0, eps),
/// (0, 1, 0), (0, -1, -1): rank 3 for every eps, and G_n lambda = 0 gives
/// lambda_1 = lambda_2 = a, lambda_3 = lambda_4 = eps a. LP1 maximises
/// min(lambda) = eps a subject to 1^T lambda = 2 a (1 + eps) <= 4, so
/// d* = 2 eps / (1 + eps) (eps in [0, 1]); eps = 0 is the degenerate limit
/// (the right contact on the left one's line of action: d* = 0).
fn lp1_grasp(eps: f64) -> Box<Sys> {
    let p = ContactModel::PwoF;
    system(&[
        ([-1.0, 0.0], [1.0, 0.0], p, 0.0),
        ([1.0, eps], [-1.0, 0.0], p, 0.0),
        ([0.0, -1.0], [0.0, 1.0], p, 0.0),
        ([1.0, 1.0], [0.0, -1.0], p, 0.0),
    ])
}

/// The eps of [`lp1_grasp`] with LP1's d* = d: eps = d / (2 - d).
fn lp1_eps(d: f64) -> f64 {
    d / (2.0 - d)
}

fn lp1(sys: &Sys, s: &Settings) -> grasp_kernel::FormClosure {
    lp1_with(sys, s, &LP)
}

fn lp1_with(sys: &Sys, s: &Settings, lp: &SimplexSettings) -> grasp_kernel::FormClosure {
    let mut ws = Box::new(Lp1Workspace::new());
    form_closure(sys, None, Lp1Variant::Standard, s, lp, &mut ws).unwrap()
}

/// Two opposed hard-finger contacts on the square, (-1, 0) and (1, 0),
/// friction mu, with the exact planar cone (28.47): F_i = (mu, +-1) /
/// sqrt(1 + mu^2). Equilibrium forces equal normals f and zero tangential
/// forces (the y force and the moment are f_t1 - f_t2 and -f_t1 - f_t2 up to
/// signs, both 0), so each face gives mu f / sqrt(1 + mu^2), and
/// e lambda = 2 f <= 2: LP2's d* = mu / sqrt(1 + mu^2). mu = 0 is the
/// degenerate limit (d* = 0).
fn lp2_grasp(mu: f64) -> Box<Sys> {
    let h = ContactModel::HF;
    system(&[
        ([-1.0, 0.0], [1.0, 0.0], h, mu),
        ([1.0, 0.0], [-1.0, 0.0], h, mu),
    ])
}

/// The mu of [`lp2_grasp`] with LP2's d* = d: mu = d / sqrt(1 - d^2).
fn lp2_mu(d: f64) -> f64 {
    d / (1.0 - d * d).sqrt()
}

fn lp2(sys: &Sys, s: &Settings) -> force::ForceClosure {
    lp2_with(sys, s, &LP)
}

fn lp2_with(sys: &Sys, s: &Settings, lp: &SimplexSettings) -> force::ForceClosure {
    let mut sws = Box::new(CapsWorkspace::new());
    let sub = subspace::analyze(sys, s, &mut sws).unwrap();
    let mut fws = Box::new(CapsForceWorkspace::new());
    force::force_closure(sys, &sub, s, &ConeSettings::DEFAULT, lp, &mut fws).unwrap()
}

/// d* agrees with the closed form to a relative 1e-9: tight enough that
/// the verdicts below, a relative 1e-6 from the threshold, follow from the
/// exact d*, not from rounding.
fn assert_close(d: f64, exact: f64, what: &str) {
    assert!(
        (d - exact).abs() <= 1e-9 * exact + 1e-18,
        "{what}: d* = {d:e}, exact {exact:e}"
    );
}

#[test]
fn lp1_closed_form_holds_away_from_the_threshold() {
    for eps in [1.0, 0.5, 0.3, 1e-3] {
        let fc = lp1(&lp1_grasp(eps), &Settings::DEFAULT);
        assert_eq!(fc.rank_gn, 3);
        assert_close(fc.d.unwrap(), 2.0 * eps / (1.0 + eps), "LP1");
        assert!(fc.closed, "eps = {eps}: {fc:?}");
    }
    // The degenerate limit: full rank, d* = 0, not closed.
    let fc = lp1(&lp1_grasp(0.0), &Settings::DEFAULT);
    assert_eq!(fc.rank_gn, 3);
    assert_eq!(fc.d.unwrap().abs(), 0.0, "{fc:?}");
    assert!(!fc.closed);
}

/// The default closed_tol (1e-9): d* = 0.5e-9 and 1e-9 (1 - 1e-6) are not
/// closed, 1e-9 (1 + 1e-6) and 2e-9 are (simplex at [`TIGHT`]).
#[test]
fn lp1_verdict_at_the_default_closed_tol() {
    let s = Settings::DEFAULT;
    let t = s.closed_tol;
    for (d, closed) in [
        (0.5 * t, false),
        (t * (1.0 - 1e-6), false),
        (t * (1.0 + 1e-6), true),
        (2.0 * t, true),
    ] {
        let fc = lp1_with(&lp1_grasp(lp1_eps(d)), &s, &TIGHT);
        assert_close(fc.d.unwrap(), d, "LP1");
        assert_eq!(fc.closed, closed, "exact d* = {d:e}: {fc:?}");
    }
}

/// A user's closed_tol (0.25): the verdict follows it on either side, and
/// at closed_tol = d* exactly the grasp is not closed (the test is strict).
#[test]
fn lp1_verdict_follows_a_chosen_closed_tol() {
    let s = Settings {
        closed_tol: 0.25,
        ..Settings::DEFAULT
    };
    for (d, closed) in [(0.25 * (1.0 - 1e-6), false), (0.25 * (1.0 + 1e-6), true)] {
        let fc = lp1(&lp1_grasp(lp1_eps(d)), &s);
        assert_close(fc.d.unwrap(), d, "LP1");
        assert_eq!(fc.closed, closed, "exact d* = {d}: {fc:?}");
        // The same grasp is closed at the default tolerance.
        assert!(lp1(&lp1_grasp(lp1_eps(d)), &Settings::DEFAULT).closed);
    }
    let sys = lp1_grasp(lp1_eps(0.25));
    let d = lp1(&sys, &Settings::DEFAULT).d.unwrap();
    assert_close(d, 0.25, "LP1");
    let at = Settings {
        closed_tol: d,
        ..Settings::DEFAULT
    };
    assert!(
        !lp1(&sys, &at).closed,
        "d* = closed_tol = {d} is not closed"
    );
}

#[test]
fn lp2_closed_form_holds_away_from_the_threshold() {
    for mu in [2.0, 0.75, 0.1, 1e-3] {
        let fc = lp2(&lp2_grasp(mu), &Settings::DEFAULT);
        assert_eq!(fc.rank_g, 3);
        assert_close(
            fc.lp2.unwrap().d.unwrap(),
            mu / (1.0 + mu * mu).sqrt(),
            "LP2",
        );
        assert!(fc.frictional_form_closure, "mu = {mu}: {fc:?}");
    }
    let fc = lp2(&lp2_grasp(0.0), &Settings::DEFAULT);
    assert_eq!(fc.lp2.unwrap().d.unwrap().abs(), 0.0, "{fc:?}");
    assert!(!fc.frictional_form_closure);
    assert_eq!(fc.reason, Some(NotForceClosed::NoFrictionalFormClosure));
}

/// LP2 at the default closed_tol: frictional form closure flips between
/// d* = 1e-9 (1 -+ 1e-6) (simplex at [`TIGHT`]). No joints, so N(G) ∩ N(J^T) = N(G) != 0 and the
/// grasp is never force closed; the frictional form closure verdict is
/// LP2's.
#[test]
fn lp2_verdict_at_the_default_closed_tol() {
    let s = Settings::DEFAULT;
    let t = s.closed_tol;
    for (d, ffc) in [
        (0.5 * t, false),
        (t * (1.0 - 1e-6), false),
        (t * (1.0 + 1e-6), true),
        (2.0 * t, true),
    ] {
        let fc = lp2_with(&lp2_grasp(lp2_mu(d)), &s, &TIGHT);
        assert_close(fc.lp2.unwrap().d.unwrap(), d, "LP2");
        assert_eq!(fc.frictional_form_closure, ffc, "exact d* = {d:e}: {fc:?}");
        let reason = if ffc {
            NotForceClosed::UncontrollableInternalForces { dim: 1 }
        } else {
            NotForceClosed::NoFrictionalFormClosure
        };
        assert_eq!(fc.reason, Some(reason), "exact d* = {d:e}");
        assert!(!fc.closed);
    }
}

#[test]
fn lp2_verdict_follows_a_chosen_closed_tol() {
    let s = Settings {
        closed_tol: 0.25,
        ..Settings::DEFAULT
    };
    for (d, ffc) in [(0.25 * (1.0 - 1e-6), false), (0.25 * (1.0 + 1e-6), true)] {
        let sys = lp2_grasp(lp2_mu(d));
        let fc = lp2(&sys, &s);
        assert_close(fc.lp2.unwrap().d.unwrap(), d, "LP2");
        assert_eq!(fc.frictional_form_closure, ffc, "exact d* = {d}: {fc:?}");
        assert!(lp2(&sys, &Settings::DEFAULT).frictional_form_closure);
    }
    let sys = lp2_grasp(lp2_mu(0.25));
    let d = lp2(&sys, &Settings::DEFAULT).lp2.unwrap().d.unwrap();
    assert_close(d, 0.25, "LP2");
    let at = Settings {
        closed_tol: d,
        ..Settings::DEFAULT
    };
    assert!(
        !lp2(&sys, &at).frictional_form_closure,
        "d* = closed_tol = {d} is not closed"
    );
}

/// With the default simplex settings the verdicts hold a factor 5 from the
/// threshold: d* = 0.5e-9 not closed, 5e-9 closed (and within the
/// simplex's 2e-9 feasibility tolerance of the exact value).
#[test]
fn verdicts_with_the_default_simplex_settings() {
    let s = Settings::DEFAULT;
    for (d, closed) in [(0.5e-9, false), (5e-9, true)] {
        let fc = lp1(&lp1_grasp(lp1_eps(d)), &s);
        assert!((fc.d.unwrap() - d).abs() <= 2e-9, "{fc:?}");
        assert_eq!(fc.closed, closed, "LP1 exact d* = {d:e}: {fc:?}");
        let fc = lp2(&lp2_grasp(lp2_mu(d)), &s);
        assert!((fc.lp2.unwrap().d.unwrap() - d).abs() <= 2e-9, "{fc:?}");
        assert_eq!(
            fc.frictional_form_closure, closed,
            "LP2 exact d* = {d:e}: {fc:?}"
        );
    }
}

/// The contact-force solve's verdict at its threshold (Resisted when the
/// margin d* >= -closed_tol). The two opposed contacts of [`lp2_grasp`]
/// with mu = 1 hold a weight w (g = (0, -w, 0)): the x and moment rows give
/// equal normal forces f and tangential forces w / 2 at each contact, the
/// budget 2 f <= 2 binds, and the margin is d* = (mu f - w / 2) /
/// sqrt(1 + mu^2) = (1 - w / 2) / sqrt(2), so w = 2 (1 - sqrt(2) d*).
#[test]
fn contact_forces_verdict_at_minus_closed_tol() {
    use grasp_kernel::Resist;
    let s = Settings {
        closed_tol: 0.25,
        ..Settings::DEFAULT
    };
    let sys = lp2_grasp(1.0);
    let solve = |d: f64, s: &Settings| {
        let w = 2.0 * (1.0 - 2f64.sqrt() * d);
        let g = [0.0, -w, 0.0];
        common::resist(
            &*sys,
            &g,
            2.0,
            &common::config(s, &ConeSettings::DEFAULT, &LP),
        )
        .unwrap()
    };
    for (d, status) in [
        (0.1, Resist::Resisted),
        (-0.25 * (1.0 - 1e-6), Resist::Resisted),
        (-0.25 * (1.0 + 1e-6), Resist::CannotResist),
        (-0.5, Resist::CannotResist),
    ] {
        let r = solve(d, &s);
        let m = r.margin.unwrap();
        assert!(
            (m - d).abs() <= 1e-9 * (1.0 + d.abs()),
            "margin {m}, exact {d}"
        );
        assert_eq!(r.status, status, "exact margin {d}: {r:?}");
    }
    // At closed_tol = -d* exactly: resisted (the bound is inclusive).
    let r = solve(-0.25, &s);
    let at = Settings {
        closed_tol: -r.margin.unwrap(),
        ..Settings::DEFAULT
    };
    assert_eq!(solve(-0.25, &at).status, Resist::Resisted);
    // With the default closed_tol the margin -0.25 is not resisted.
    assert_eq!(
        solve(-0.25, &Settings::DEFAULT).status,
        Resist::CannotResist
    );
}

/// The contact-force solve's magnitude bound on the wrench (SPEC.md's
/// `max_magnitude`, 1e50): an entry at the limit is accepted, one beyond it
/// is `TooLarge` naming the entry.
#[test]
fn contact_forces_wrench_at_the_magnitude_limit() {
    let s = Settings::DEFAULT;
    let sys = lp2_grasp(1.0);
    let config = common::config(&s, &ConeSettings::DEFAULT, &LP);
    let run = |g: [f64; 3]| common::resist(&*sys, &g, 1.0, &config);
    assert!(run([0.0, s.max_magnitude, 0.0]).is_ok());
    assert!(run([0.0, -s.max_magnitude, 0.0]).is_ok());
    let e = run([0.0, 0.0, 1.5 * s.max_magnitude]).unwrap_err();
    assert!(
        matches!(
            e,
            grasp_kernel::Error::TooLarge {
                place: grasp_kernel::error::Place::Matrix {
                    name: 'g',
                    row: 2,
                    col: 0
                },
                ..
            }
        ),
        "{e:?}"
    );
}

/// Step 1 of the Form Closure Test on its own: rank(G_n) of the grasp of
/// [`lp1_grasp`] is 3 for every eps (the wrenches (1, 0, 0), (0, 1, 0) and
/// (0, -1, -1) are independent), and 2 on the force rows alone (partial
/// closure, rows fx, fy).
#[test]
fn normal_rank_of_the_threshold_grasp() {
    use grasp_kernel::closure::normal_rank;
    use grasp_kernel::svd::SvdWorkspace;
    let mut svd = Box::new(SvdWorkspace::<96>::new());
    for eps in [0.0, 1e-9, 0.5] {
        let sys = lp1_grasp(eps);
        let s = Settings::DEFAULT;
        assert_eq!(normal_rank(&*sys, None, &s, &mut svd).unwrap(), 3);
        assert_eq!(normal_rank(&*sys, Some(&[0, 1]), &s, &mut svd).unwrap(), 2);
        assert_eq!(normal_rank(&*sys, Some(&[2]), &s, &mut svd).unwrap(), 1);
    }
}
