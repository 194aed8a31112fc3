//! The chapter's friction thresholds for the exact cones, by bisection on
//! the exact verdict (`grasp_host::threshold`), checked against Clarabel's
//! second-order-cone program (`kernel/tests/socp/mod.rs`) and, where the
//! chapter states one, the chapter's value; and the exact verdict in the
//! JSON, the text report, `validate` and `sweep`.
// Tests may index, unwrap and panic: a failure is the point.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod common;
#[path = "../../kernel/tests/socp/mod.rs"]
mod socp;

use common::{fixtures_dir, grasp};
use grasp_host::fixture::Fixture;
use grasp_host::sweep::{Key, analyze_at};
use grasp_host::threshold::{Verdict, bisect, exact_ffc, linear_ffc};
use grasp_kernel::Settings;

fn fixture(name: &str) -> Fixture {
    Fixture::load(&fixtures_dir().join(format!("{name}.toml"))).unwrap()
}

/// Clarabel's exact verdict on the fixture's system.
fn clarabel(r: &grasp_host::report::Report) -> Option<bool> {
    let b = 1.0;
    Some(socp::exact_margin(r.system.as_ref(), b).closed())
}

/// The interval of contact 1's mu over [lo, hi] where `verdict` flips.
fn interval(fx: &Fixture, (lo, hi): (f64, f64), verdict: Verdict) -> (f64, f64) {
    let s = Settings::DEFAULT;
    bisect(fx, &[Key::Mu(0)], (lo, hi), &s, verdict)
        .unwrap()
        .unwrap_or_else(|| panic!("{}: no flip in [{lo}, {hi}]", fx.name))
}

/// The flip of a verdict that is never undecided, to 1e-12.
fn threshold(fx: &Fixture, range: (f64, f64), verdict: Verdict) -> f64 {
    let (a, b) = interval(fx, range, verdict);
    assert!(
        b - a <= 1e-12,
        "{}: bisection stopped at [{a}, {b}]",
        fx.name
    );
    0.5 * (a + b)
}

/// The exact cones' flip interval: it holds the true threshold `want` and
/// Clarabel's, and is at most the bracket's width at n_g = 64 (mu times
/// 1 / cos(pi / 64) - 1 = 1.2e-3) wide. "Closed" needs d* > closed_tol
/// (1e-9), which moves the flip above `want` by a few 1e-9 (the margin
/// grows like mu - want): 1e-8 is allowed for it.
fn check_exact(fx: &Fixture, want: f64) -> (f64, f64) {
    let (a, b) = interval(fx, (0.5, 1.0), exact_ffc);
    let oracle = threshold(fx, (0.5, 1.0), clarabel);
    eprintln!(
        "{}: exact in [{a:.9}, {b:.9}], Clarabel {oracle:.9}",
        fx.name
    );
    let width = want * (1.0 / (core::f64::consts::PI / 64.0).cos() - 1.0);
    assert!(
        a - 1e-8 <= want && want <= b + 1e-8 && b - a <= width,
        "{}: [{a}, {b}] vs {want}",
        fx.name
    );
    assert!(
        a - 1e-6 <= oracle && oracle <= b + 1e-6,
        "{}: [{a}, {b}] vs Clarabel {oracle}",
        fx.name
    );
    (a, b)
}

/// mu_1 of Example 2's internal force: |t_1| / n_1 of N(G) (G is 3 x 4 of
/// rank 3), from nalgebra's SVD of the fixture's G.
fn sliding_ratio(fx: &Fixture) -> f64 {
    let r = analyze_at(fx, &[], 0.0, &Settings::DEFAULT).unwrap();
    let g = &r.system.g;
    let m = nalgebra::DMatrix::from_row_slice(g.rows(), g.cols(), g.as_slice());
    let svd = nalgebra::SVD::new(m.transpose() * &m, true, true);
    let (k, _) = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    let v = svd.u.unwrap().column(k).into_owned();
    (v[1] / v[0]).abs()
}

/// Example 2 (planar, so the cone (28.47) is already exact): the exact
/// threshold is the linearised one, |t_1| / n_1 of the internal force, 0.7497
/// with l6 = 0.975 (the text's 0.75) and 0.7602 with l6 = 1.0 (0.76).
#[test]
fn example_2_thresholds() {
    for (name, chapter) in [("example-2-friction-mu-076", 0.75), ("example-2-hf", 0.76)] {
        let fx = fixture(name);
        let exact = threshold(&fx, (0.5, 1.0), exact_ffc);
        let linear = threshold(&fx, (0.5, 1.0), linear_ffc);
        let oracle = threshold(&fx, (0.5, 1.0), clarabel);
        let ratio = sliding_ratio(&fx);
        eprintln!(
            "{name}: exact {exact:.9}, n_g = 8 {linear:.9}, Clarabel {oracle:.9}, |t1|/n1 {ratio:.9}"
        );
        assert!(
            (exact - ratio).abs() <= 1e-8 * ratio,
            "{name}: {exact} vs {ratio}"
        );
        assert!(
            (exact - linear).abs() <= 1e-8,
            "{name}: {exact} vs {linear}"
        );
        assert!(
            (exact - oracle).abs() <= 1e-6,
            "{name}: {exact} vs Clarabel {oracle}"
        );
        assert!(
            (exact - chapter).abs() < 0.005,
            "{name}: {exact} vs the chapter's {chapter}"
        );
    }
}

/// Fig. 28.13 (Example 1 Part 6, mu_2 = 2): the exact cones close iff
/// mu_1 > 0.75 = tan of the angle between n_1 and the line c_1 c_2; the
/// internal force's tangential part lies on the t_1 axis, a generator direction for even n_g,
/// so n_g = 8 has the same threshold; Clarabel agrees.
#[test]
fn figure_28_13_threshold() {
    let fx = fixture("example-1-fig-28-13");
    let (a, b) = check_exact(&fx, 0.75);
    let linear = threshold(&fx, (0.5, 1.0), linear_ffc);
    eprintln!("fig-28-13: exact in [{a:.9}, {b:.9}], n_g = 8 {linear:.9}");
    assert!((linear - 0.75).abs() <= 1e-8, "{linear}");
}

/// With the tangent frame turned by pi / 8 (half a generator step) about
/// n_1, the needed tangential force falls between two n_g = 8 generators:
/// the inscribed cone's threshold rises to 0.75 / cos(pi / 8) = 0.8118,
/// the exact one stays at 0.75 and is pinned to a few 1e-9 (the
/// circumscribed cone at n_g = 8 touches the exact one in that direction,
/// the inscribed one at n_g = 64 too).
#[test]
fn figure_28_13_turned_frame() {
    let mut fx = fixture("example-1-fig-28-13");
    let c = fixture_contact(&mut fx);
    let t = c.tangent.unwrap();
    let n = c.normal;
    let o = [
        n[1] * t[2] - n[2] * t[1],
        n[2] * t[0] - n[0] * t[2],
        n[0] * t[1] - n[1] * t[0],
    ];
    let (cs, sn) = (
        (core::f64::consts::PI / 8.0).cos(),
        (core::f64::consts::PI / 8.0).sin(),
    );
    c.tangent = Some([0, 1, 2].map(|k| cs * t[k] + sn * o[k]));
    let (a, b) = check_exact(&fx, 0.75);
    let linear = threshold(&fx, (0.5, 1.0), linear_ffc);
    let inscribed = 0.75 / (core::f64::consts::PI / 8.0).cos();
    eprintln!("fig-28-13 turned: exact in [{a:.9}, {b:.9}], n_g = 8 {linear:.9}");
    assert!(
        (linear - inscribed).abs() <= 1e-8,
        "{linear} vs {inscribed}"
    );
}

fn fixture_contact(fx: &mut Fixture) -> &mut grasp_kernel::Contact {
    match &mut fx.source {
        grasp_host::fixture::Source::Geometry(g) => &mut g.contacts_mut()[0],
        _ => panic!("a geometry fixture"),
    }
}

/// `force_closure.exact` in the JSON (every fixture decided), its lines in
/// the text report and `validate`, and the sweep's columns.
#[test]
fn exact_verdict_is_reported() {
    for e in std::fs::read_dir(fixtures_dir()).unwrap() {
        let p = e.unwrap().path();
        let out = grasp(&["analyze", p.to_str().unwrap(), "--json"]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let x = &v["force_closure"]["exact"];
        assert_ne!(x["verdict"], "undecided", "{}: {x}", p.display());
        // A decided verdict agrees with LP2 wherever LP2's own verdict holds
        // for both bracket cones.
        if x["verdict"] == "closed" {
            assert!(x["d_inscribed"].as_f64().unwrap() > 1e-9, "{x}");
        }
        let text = grasp(&["analyze", p.to_str().unwrap()]);
        assert!(
            String::from_utf8_lossy(&text.stdout).contains("exact cones: frictional form closure")
        );
    }
    let out = grasp(&["validate"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("exact") && text.contains("decided"), "{text}");
    let f = fixtures_dir().join("example-1-fig-28-13.toml");
    let out = grasp(&[
        "sweep",
        f.to_str().unwrap(),
        "--set",
        "contact.1.mu",
        "--from",
        "0.7",
        "--to",
        "0.8",
        "--steps",
        "3",
    ]);
    let csv = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows[0][6], "not_closed", "{csv}");
    assert_eq!(rows[2][6], "closed", "{csv}");
}
