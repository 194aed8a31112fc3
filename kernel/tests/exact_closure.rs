//! The exact-cone verdict of `grasp_kernel::exact` against Clarabel's
//! second-order-cone program of `socp/mod.rs` (an independent exact
//! solver): on seeded random sphere grasps, both with mu drawn uniformly
//! and with mu scaled to within 10% .. 0.01% of the value where Clarabel's
//! verdict flips, every decided verdict must agree with Clarabel's
//! `t* > 1e-9`, and `undecided` must stay rare.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod exact_common;
mod oracle;
mod socp;

use exact_common::{Rng, Tally, check, kernel, random_contacts, scaled};
use grasp_kernel::exact::ExactVerdict;
use grasp_kernel::{ContactModel, Settings};
use oracle::{SphereContact, Sys};

/// mu drawn uniformly: agreement on every decided grasp, and at most 1% of
/// them undecided (the 10,000-grasp count is `cargo run --release
/// --example exact_rate`, README).
#[test]
fn uniform_mu_agrees_with_clarabel() {
    let mut rng = Rng(17);
    let mut t = Tally::default();
    let n = 400;
    for i in 0..n {
        let contacts = random_contacts(&mut rng);
        check(&scaled(&contacts, 1.0), &mut t, &format!("grasp {i}"));
    }
    eprintln!("uniform mu, {n} grasps: {t:?}");
    assert!(t.closed > n / 10 && t.not_closed > n / 10, "{t:?}");
    assert!(t.undecided * 100 <= n, "{t:?}");
}

/// The scale s* of every contact's mu at which Clarabel's verdict flips,
/// by bisection (t* grows with every mu), when it flips in (0, 16].
fn clarabel_threshold(contacts: &[SphereContact]) -> Option<f64> {
    let closed = |s: f64| socp::exact_margin(&scaled(contacts, s), 1.0).closed();
    let (mut lo, mut hi) = (0.0, 16.0);
    if !closed(hi) {
        return None;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if closed(mid) { hi = mid } else { lo = mid }
    }
    Some(0.5 * (lo + hi))
}

/// Grasps concentrated near the threshold: mu scaled to s* (1 + delta),
/// |delta| from 1e-1 to 1e-4. Every decided verdict must agree; undecided
/// is expected only once |delta| is below the bracket's width at n_g = 64
/// (1 / cos(pi / 64) - 1 = 1.2e-3 of mu), or when n_g = 64 exceeds the
/// shipped face capacity (256 faces: at most 2 SF contacts at n_g = 64).
#[test]
fn near_the_threshold_agrees_with_clarabel() {
    let mut rng = Rng(2017);
    let deltas = [1e-1, 1e-2, 1e-3, 1e-4];
    let mut t: Vec<Tally> = deltas.iter().map(|_| Tally::default()).collect();
    let mut grasps = 0;
    while grasps < 60 {
        let contacts = random_contacts(&mut rng);
        // PwoF-free grasps of 3 or more HF / SF contacts close for a large
        // enough mu unless G is rank deficient.
        // A flip below s = 1e-3 is not the geometry's: such a grasp closes
        // for every mu > 0 and t* (at most mu f_n) crosses 1e-9 only because
        // mu itself is that small, where LP2's d* and t*, normalised
        // differently, cross it at different mu.
        let Some(s) = clarabel_threshold(&contacts).filter(|&s| s > 1e-3) else {
            continue;
        };
        grasps += 1;
        for (k, &d) in deltas.iter().enumerate() {
            for side in [1.0 - d, 1.0 + d] {
                let what = format!("grasp {grasps}, mu scale {s} x {side}");
                check(&scaled(&contacts, s * side), &mut t[k], &what);
            }
        }
    }
    for (d, t) in deltas.iter().zip(&t) {
        eprintln!("near the threshold, delta {d:e}: {t:?}");
    }
    // Beyond the bracket's width every verdict is decided, unless the
    // capacity stopped the refinement first.
    assert_eq!(t[0].undecided, 0, "{t:?}");
    assert_eq!(t[1].undecided, t[1].capped, "{t:?}");
}

/// Example 1 Part 6 (SF at contact 1, HF at contact 2 with mu_2 = 2): the
/// exact cones close iff mu_1 > 0.75, the tangent of the angle between n_1
/// and the line c_1 c_2 (chapter-examples.md). The tangential force needed
/// lies on the t_1 axis, a generator direction for even n_g, so the
/// inscribed cone at n_g = 8 already proves 0.751 closed; proving 0.749 not closed takes the
/// circumscribed cone at n_g = 64 (0.749 / cos(pi / 64) < 0.75 only from
/// n_g = 61).
#[test]
fn example_1_part_6_threshold_is_three_quarters() {
    let sys_at = |mu1: f64| {
        let mut sys = Box::new(Sys::new());
        example_1::<16, 32>(mu1, 2.0)
            .system_into(&Settings::DEFAULT, &mut sys)
            .unwrap();
        sys
    };
    for (mu1, closed) in [(0.76, true), (0.751, true), (0.749, false), (0.74, false)] {
        let sys = sys_at(mu1);
        let k = kernel(&sys);
        let want = if closed {
            ExactVerdict::Closed
        } else {
            ExactVerdict::NotClosed
        };
        assert_eq!(k.frictional_form_closure, want, "mu_1 = {mu1}: {k:?}");
        assert_eq!(
            socp::exact_margin(&sys, 1.0).closed(),
            closed,
            "Clarabel, mu_1 = {mu1}"
        );
        if mu1 == 0.749 {
            assert_eq!(k.generators, Some(64), "mu_1 = {mu1}: {k:?}");
        }
    }
}

/// Example 1 Part 6 geometry (SF at contact 1 with `mu1`, HF at contact 2
/// with `mu2`), as a grasp of `C` contacts and `Q` joints.
fn example_1<const C: usize, const Q: usize>(mu1: f64, mu2: f64) -> grasp_kernel::Grasp<C, Q> {
    use grasp_kernel::{Contact, Grasp, Space};
    let mut g = Grasp::<C, Q>::new(Space::Spatial);
    for (c, s, model, mu) in [
        (-0.8, -0.6, ContactModel::SF, mu1),
        (0.8, -0.6, ContactModel::HF, mu2),
    ] {
        let mut k = Contact::new([c, s, 0.0], [-c, -s, 0.0], model);
        k.tangent = Some([s, -c, 0.0]);
        k.mu = mu;
        k.torsion = 0.5;
        g.push_contact(k).unwrap();
    }
    g
}

/// The system of [`example_1`] (no hand) at the shipped capacity.
fn example_1_system(mu1: f64, mu2: f64) -> Box<Sys> {
    let mut sys = Box::new(Sys::new());
    example_1::<16, 32>(mu1, mu2)
        .system_into(&Settings::DEFAULT, &mut sys)
        .unwrap();
    sys
}

/// The analyzer's exact verdict (which reuses its own LP2) is the
/// stand-alone one; it is computed only when switched on (the default is
/// off, so a controller does not pay for it). The analyzer solves LP2 in
/// the coordinates of its N(G) basis, the stand-alone verdict as printed:
/// the same program, so the same verdicts and bracket, and d* equal to
/// rounding (5.6e-16 apart on the fixtures; held to 1e-12 (1 + |d|), far
/// inside the verdict's `closed_tol` of 1e-9 and far below what a wrong
/// program would give).
#[test]
fn the_analyzer_reuses_its_lp2_and_agrees() {
    use grasp_kernel::Analyzer;
    use grasp_kernel::caps::Shipped;
    for mu1 in [1.0, 0.76, 0.749, 0.7499, 0.5] {
        let g = example_1::<16, 32>(mu1, 1.0);
        let mut a = Box::new(Analyzer::<Shipped>::new());
        assert_eq!(a.analyze(&g).unwrap().exact, None);
        a.set_exact(true);
        let got = a.analyze(&g).unwrap().exact.unwrap();
        let mut sys = Box::new(Sys::new());
        g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
        let want = kernel(&sys);
        let verdicts = |e: &grasp_kernel::exact::ExactClosure| {
            (e.frictional_form_closure, e.force_closure, e.generators)
        };
        assert_eq!(verdicts(&got), verdicts(&want), "mu_1 = {mu1}");
        for (a, b) in [
            (got.d_inscribed, want.d_inscribed),
            (got.d_circumscribed, want.d_circumscribed),
        ] {
            match (a, b) {
                (Some(a), Some(b)) => {
                    assert!(
                        (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                        "mu_1 = {mu1}: {a} vs {b}"
                    )
                }
                _ => assert_eq!(a, b, "mu_1 = {mu1}"),
            }
        }
        a.set_exact(false);
        assert_eq!(a.analyze(&g).unwrap().exact, None);
    }
}

/// At `caps::Small` (64 faces in all) Example 1's SF + HF contacts have
/// 3 n_g faces: n_g = 16 fits (48), 32 does not (96), so the last step is
/// n_g = 21 (63 faces; 22 would need 66). The tangential force that closes
/// the grasp points along -t_1, angle pi, a face's mid angle for odd n_g,
/// where the circumscribed cone touches the exact one: mu_1 = 0.749 is
/// proved not closed at n_g = 21 (at Shipped, n_g = 64). For even n_g angle
/// pi is a generator, where the inscribed cone touches: mu_1 = 0.7501 is
/// proved closed at n_g = 8.
#[test]
fn the_face_capacity_bounds_the_refinement() {
    use grasp_kernel::Analyzer;
    use grasp_kernel::caps::Small;
    let mut a = Box::new(Analyzer::<Small>::new());
    a.set_exact(true);
    for (mu1, want, n_g) in [
        (0.749, ExactVerdict::NotClosed, 21),
        (0.7501, ExactVerdict::Closed, 8),
    ] {
        let g = example_1::<4, 12>(mu1, 1.0);
        let e = a.analyze(&g).unwrap().exact.unwrap();
        assert_eq!(e.frictional_form_closure, want, "mu_1 = {mu1}: {e:?}");
        assert_eq!(e.generators, Some(n_g), "mu_1 = {mu1}: {e:?}");
        let mut sys = Box::new(Sys::new());
        g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
        assert_eq!(socp::exact_margin(&sys, 1.0).closed(), mu1 > 0.75);
    }
}

/// The verdicts' names (the JSON and CSV values) and their display.
#[test]
fn exact_verdicts_have_their_names() {
    for (v, name) in [
        (ExactVerdict::Closed, "closed"),
        (ExactVerdict::NotClosed, "not_closed"),
        (ExactVerdict::Undecided, "undecided"),
    ] {
        assert_eq!(v.name(), name);
        assert_eq!(v.to_string(), name);
    }
}

/// Subspaces analysed for another system are refused, whether the number
/// of wrench components or of force components differs: Example 1 with
/// both contacts HF (l = 6) against its subspaces with contact 1 SF
/// (l = 7; n_nu = 6 for both), and a planar grasp (n_nu = 3).
#[test]
fn subspaces_of_another_system_are_refused() {
    use grasp_kernel::cone::ConeSettings;
    use grasp_kernel::force::CapsForceWorkspace;
    use grasp_kernel::subspace::{self, CapsWorkspace};
    use grasp_kernel::{Contact, Grasp, SimplexSettings, Space};
    let s = Settings::DEFAULT;
    let mut sys = Box::new(Sys::new());
    example_1::<16, 32>(1.0, 1.0)
        .system_into(&s, &mut sys)
        .unwrap();
    let mut sws = Box::new(CapsWorkspace::new());
    let sub = subspace::analyze(&*sys, &s, &mut sws).unwrap();
    let mut hf = example_1::<16, 32>(1.0, 1.0);
    hf.contacts_mut()[0].model = ContactModel::HF;
    let mut planar = Grasp::<16, 32>::new(Space::Planar);
    for x in [-1.0, 1.0] {
        planar
            .push_contact(Contact::new(
                [x, 0.0, 0.0],
                [-x, 0.0, 0.0],
                ContactModel::HF,
            ))
            .unwrap();
    }
    let mut fws = Box::new(CapsForceWorkspace::new());
    for other in [hf, planar] {
        let mut o = Box::new(Sys::new());
        other.system_into(&s, &mut o).unwrap();
        assert!(o.l() != sys.l());
        let e = grasp_kernel::exact::exact_closure(
            &*o,
            &sub,
            &s,
            &ConeSettings::DEFAULT,
            &SimplexSettings::DEFAULT,
            &mut fws,
        );
        assert_eq!(
            e,
            Err(grasp_kernel::Error::Dimension {
                name: 'G',
                expected: o.l(),
                found: sub.l
            })
        );
    }
}

/// The exact verdicts of `sys` with `settings` (default cones and simplex)
/// in the force workspace `ws`.
fn exact_run<const T: usize, const L: usize, const F: usize>(
    sys: &Sys,
    settings: &Settings,
    ws: &mut grasp_kernel::force::ForceWorkspace<T, L, F>,
) -> Result<grasp_kernel::exact::ExactClosure, grasp_kernel::Error> {
    use grasp_kernel::subspace::{self, CapsWorkspace};
    let mut sub_ws = Box::new(CapsWorkspace::new());
    let sub = subspace::analyze(sys, settings, &mut sub_ws).unwrap();
    grasp_kernel::exact::exact_closure(
        sys,
        &sub,
        settings,
        &grasp_kernel::cone::ConeSettings::DEFAULT,
        &grasp_kernel::SimplexSettings::DEFAULT,
        ws,
    )
}

/// [`exact_run`] at the shipped capacity.
fn exact_with(sys: &Sys, settings: &Settings) -> grasp_kernel::exact::ExactClosure {
    let mut ws = Box::new(grasp_kernel::force::CapsForceWorkspace::new());
    exact_run(sys, settings, &mut ws).unwrap()
}

/// Two hard fingers facing each other on the x axis: G has rank 5 (no
/// moment about their common line), so no cone closes the grasp; the
/// verdict is given before any LP (no n_g, no d*).
#[test]
fn a_rank_deficient_grasp_is_not_closed_without_a_bracket() {
    use grasp_kernel::{Contact, Grasp, Space};
    let mut g = Grasp::<16, 32>::new(Space::Spatial);
    for x in [-1.0, 1.0] {
        let mut k = Contact::new([x, 0.0, 0.0], [-x, 0.0, 0.0], ContactModel::HF);
        k.mu = 1.0;
        g.push_contact(k).unwrap();
    }
    let mut sys = Box::new(Sys::new());
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    let k = exact_with(&sys, &Settings::DEFAULT);
    assert_eq!(
        (k.frictional_form_closure, k.force_closure),
        (ExactVerdict::NotClosed, ExactVerdict::NotClosed)
    );
    assert_eq!(
        (k.generators, k.d_inscribed, k.d_circumscribed),
        (None, None, None)
    );
}

/// Closed means d* > closed_tol (SPEC.md section 5): with closed_tol set to
/// Example 1's inscribed d* at n_g = 8 exactly, that bracket proves
/// nothing (nor does the circumscribed one, above it) and closure is proved
/// at n_g = 16, whose inscribed cone is larger.
#[test]
fn an_inscribed_d_at_closed_tol_does_not_prove_closure() {
    let sys = example_1_system(1.0, 1.0);
    let k = exact_with(&sys, &Settings::DEFAULT);
    assert_eq!(
        (k.frictional_form_closure, k.generators),
        (ExactVerdict::Closed, Some(8))
    );
    let d8 = k.d_inscribed.unwrap();
    let at = Settings {
        closed_tol: d8,
        ..Settings::DEFAULT
    };
    let k = exact_with(&sys, &at);
    assert_eq!(
        (k.frictional_form_closure, k.generators),
        (ExactVerdict::Closed, Some(16)),
        "{k:?}"
    );
    assert!(k.d_inscribed.unwrap() > d8);
}

/// Force closure for the exact cones is frictional form closure and
/// N(G) ∩ N(J^T) = 0: Example 1's contacts with no hand (N(J^T) is all of
/// R^l) are not force closed, and with a hand that can press every
/// component (three prismatic joints at each contact and a revolute one
/// about contact 1's normal for its torsion: J has rank l = 7) they are.
#[test]
fn exact_force_closure_needs_the_hand() {
    use grasp_kernel::Joint;
    let bare = example_1_system(1.0, 1.0);
    let k = exact_with(&bare, &Settings::DEFAULT);
    assert_eq!(
        (k.frictional_form_closure, k.force_closure),
        (ExactVerdict::Closed, ExactVerdict::NotClosed)
    );
    let mut g = example_1::<16, 32>(1.0, 1.0);
    for mask in [0b01, 0b10] {
        for axis in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
            g.push_joint(Joint::prismatic(axis, mask)).unwrap();
        }
    }
    g.push_joint(Joint::revolute([-0.8, -0.6, 0.0], [0.8, 0.6, 0.0], 0b01))
        .unwrap();
    let mut sys = Box::new(Sys::new());
    g.system_into(&Settings::DEFAULT, &mut sys).unwrap();
    let k = exact_with(&sys, &Settings::DEFAULT);
    assert_eq!(
        (k.frictional_form_closure, k.force_closure),
        (ExactVerdict::Closed, ExactVerdict::Closed),
        "{k:?}"
    );
}

/// The exact verdicts of `sys` in a force workspace of `T` tableau
/// entries, `L` lines and `F` face entries.
fn exact_in<const T: usize, const L: usize, const F: usize>(
    sys: &Sys,
) -> Result<grasp_kernel::exact::ExactClosure, grasp_kernel::Error> {
    let mut ws = Box::new(grasp_kernel::force::ForceWorkspace::<T, L, F>::new());
    exact_run(sys, &Settings::DEFAULT, &mut ws)
}

/// The refinement stops at the largest n_g whose LP2 fits the workspace.
/// Example 1 (SF + HF: 3 n_g face rows) has LP2 with l + 1 = 8 variables
/// and 6 + 3 n_g + 1 rows: 15 + 3 n_g lines. With 32 lines n_g = 5 fits
/// (30) and 6 does not (33): the verdict is proved at n_g = 5 (mu = 1:
/// the inscribed pentagon's mu cos(pi / 5) = 0.81 > 0.75). With 40 face
/// entries (4 per row) only n_g = 3 fits (36; 4 needs 48), where neither
/// bracket decides (mu cos(pi / 3) = 0.5 < 0.75 < mu / cos(pi / 3)).
#[test]
fn the_refinement_stops_where_the_workspace_ends() {
    let sys = example_1_system(1.0, 1.0);
    let k = exact_in::<4096, 32, 128>(&sys).unwrap();
    assert_eq!(
        (k.frictional_form_closure, k.generators),
        (ExactVerdict::Closed, Some(5)),
        "{k:?}"
    );
    let k = exact_in::<4096, 64, 40>(&sys).unwrap();
    assert_eq!(
        (k.frictional_form_closure, k.generators),
        (ExactVerdict::Undecided, Some(3)),
        "{k:?}"
    );
}
