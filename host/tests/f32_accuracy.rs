//! The single-precision kernel against the double-precision one (issue 16):
//! on every chapter fixture and on 3,000 seeded random grasps (2 to 16
//! contacts, mixed contact models, planar and spatial), `Analyzer<_, f32>`
//! must give the ranks, classes, properties and verdicts of
//! `Analyzer<_, f64>`, except where an f64 value deciding them lies within
//! the stated band.
//!
//! The band. The f32 kernel decides with its own tolerances
//! (`Config::F32`: rank_tol = closed_tol = tau32 = 2^10 eps_f32 = 1.22e-4)
//! and reports as *marginal* any singular value or d* within a factor
//! `f32::VERDICT_BAND` = 16 of its threshold. The f64 kernel decides at
//! tau64 = 1e-9. An f64 value in (tau64, 16 tau32] is one the two kernels
//! may legitimately decide differently (f32 cannot resolve anything below
//! its noise, about tau32 / 16); a value outside it must be decided alike.
//! Whether some f64 value of a grasp lies in the band is found without
//! reading singular values: the f64 analysis is run again with rank_tol =
//! closed_tol = 16 tau32; every rank counts singular values above
//! `tol * max(1, sigma_max)` and every verdict compares d* with
//! `closed_tol`, so the two f64 runs decide differently exactly when a
//! deciding value lies in the band.
//!
//! The expected values are the f64 kernel's (and, for the fixtures, the
//! chapter's published values checked by `validate`), never the f32 output.

use grasp_host::builtin;
use grasp_host::pipeline;
use grasp_host::random::{Rng, TILT, unit};
use grasp_kernel::caps::{self, Shipped};
use grasp_kernel::exact::ExactVerdict;
use grasp_kernel::subspace::{Classes, Properties, Ranks};
use grasp_kernel::{
    Analysis, Analyzer, Config, Contact, ContactModel, Joint, Real, Settings, Space,
};

/// Everything the comparison requires to agree: ranks (and dim N(G) ∩
/// N(J^T)), classes, properties, rank(G_n), and the verdicts.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Decisions {
    rank: Ranks,
    g_jt: usize,
    classes: Classes,
    properties: Properties,
    rank_gn: usize,
    form_closure: bool,
    frictional_form_closure: bool,
    force_closure: bool,
    exact: Option<(ExactVerdict, ExactVerdict)>,
}

fn decisions(a: &Analysis) -> Decisions {
    Decisions {
        rank: a.subspaces.rank,
        g_jt: a.subspaces.nullity.g_jt,
        classes: a.subspaces.classes,
        properties: a.subspaces.properties,
        rank_gn: a.form_closure.rank_gn,
        form_closure: a.form_closure.closed,
        frictional_form_closure: a.force_closure.frictional_form_closure,
        force_closure: a.force_closure.closed,
        exact: a
            .exact
            .map(|e| (e.frictional_form_closure, e.force_closure)),
    }
}

/// The upper edge of the band, 16 tau32, as f64 tolerances.
fn band_edge() -> Settings {
    let top = f32::VERDICT_BAND * Config::F32.tolerances.rank_tol;
    Settings {
        rank_tol: top,
        closed_tol: f32::VERDICT_BAND * Config::F32.tolerances.closed_tol,
        ..Settings::DEFAULT
    }
}

/// An f32 LP answer that was not certified (Inaccurate): no verdict.
fn inaccurate(a: &Analysis) -> bool {
    let lp2 = a.force_closure.lp2.is_some_and(|o| o.inaccurate());
    let lp3 = a.force_closure.lp3.is_some_and(|o| o.inaccurate());
    let lp1 = matches!(
        a.form_closure.reason,
        Some(grasp_kernel::closure::NotComputed::Inaccurate { .. })
    );
    lp1 || lp2 || lp3
}

/// The largest |d*_f32 - d*_f64| of LP1 and LP2 where both were computed.
fn d_difference(a32: &Analysis, a64: &Analysis) -> f64 {
    let diff = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => (x - y).abs(),
        _ => 0.0,
    };
    diff(a32.form_closure.d, a64.form_closure.d)
        .max(diff(a32.force_closure.d_lp2, a64.force_closure.d_lp2))
}

/// What a study counts.
#[derive(Debug, Default)]
struct Tally {
    grasps: usize,
    /// Some f64 value lies in the band (the two f64 runs differ).
    f64_in_band: usize,
    /// The f32 analysis flags a decision as marginal.
    f32_marginal: usize,
    /// f32 and f64 decide differently, f64 in the band (allowed).
    differ_in_band: usize,
    /// f32 reported an LP as Inaccurate (no verdict).
    inaccurate: usize,
    max_d_difference: f64,
    /// Decided differently with every f64 value outside the band, or
    /// decided differently without the f32 analysis flagging it marginal
    /// (the f32 user sees only the f32 answer: a verdict that may differ
    /// must say so).
    failures: Vec<String>,
}

impl Tally {
    fn add(&mut self, name: &str, a64: &Analysis, a64_edge: &Analysis, a32: &Analysis) {
        self.grasps += 1;
        let in_band = decisions(a64) != decisions(a64_edge);
        self.f64_in_band += usize::from(in_band);
        self.f32_marginal += usize::from(a32.marginal());
        let no_verdict = inaccurate(a32);
        self.inaccurate += usize::from(no_verdict);
        self.max_d_difference = self.max_d_difference.max(d_difference(a32, a64));
        if decisions(a32) != decisions(a64) {
            if !(a32.marginal() || no_verdict) {
                self.failures.push(format!(
                    "{name}: decided differently, f32 not marginal: f64 {:?}\n  f32 {:?}",
                    decisions(a64),
                    decisions(a32)
                ));
            } else if in_band {
                self.differ_in_band += 1;
            } else if !no_verdict {
                self.failures.push(format!(
                    "{name}: f64 {:?}\n  f32 {:?}",
                    decisions(a64),
                    decisions(a32)
                ));
            }
        }
    }

    fn print(&self, what: &str) {
        println!(
            "{what}: {} grasps; f64 value in the band (tau64, 16 tau32]: {}; f32 marginal: {}; \
             decided differently within the band: {}; f32 Inaccurate: {}; \
             largest |d*_f32 - d*_f64|: {:.3e}; decided differently outside the band: {}",
            self.grasps,
            self.f64_in_band,
            self.f32_marginal,
            self.differ_in_band,
            self.inaccurate,
            self.max_d_difference,
            self.failures.len()
        );
    }
}

#[test]
fn every_fixture_decides_alike_in_f32_and_f64() {
    let settings = Settings::DEFAULT;
    let edge = band_edge();
    let mut a64: Box<Analyzer<Shipped>> = Box::new(Analyzer::new());
    let mut a32: Box<Analyzer<Shipped, f32>> = Box::new(Analyzer::new());
    let mut tally = Tally::default();
    for fx in builtin::fixtures().expect("the built-in fixtures parse") {
        let r64 = pipeline::run(&fx, &settings, &mut a64).expect("f64 analysis");
        let r64_edge = pipeline::run(&fx, &edge, &mut a64).expect("f64 analysis at the band edge");
        let r32 = pipeline::run(&fx, &settings, &mut a32).expect("f32 analysis");
        tally.add(&fx.name, &r64, &r64_edge, &r32);
        // The f32 d* are the f64 ones to within the f32 simplex's
        // certification (10 (abs + rel) = 3.1e-4, relative).
        assert!(
            d_difference(&r32, &r64) <= 3.1e-4,
            "{}: d* {:?} {:?} vs {:?} {:?}",
            fx.name,
            r32.form_closure.d,
            r32.force_closure.d_lp2,
            r64.form_closure.d,
            r64.force_closure.d_lp2
        );
    }
    tally.print("chapter fixtures");
    assert!(tally.grasps >= 28, "{} fixtures", tally.grasps);
    assert!(tally.failures.is_empty(), "{}", tally.failures.join("\n"));
}

/// The study's grasps: 2 to 16 contacts, each PwoF, HF or SF (planar: PwoF
/// or HF), planar with probability 0.35; a third of the spatial grasps has
/// its points squashed towards the plane z = 0 by 10^-k (k = 1..4), so that
/// near-rank-deficient G and G_n occur and the band is exercised; mu in
/// [0.05, 1.2), torsion in [0, 0.5); 0 to min(32, 2 n_c) revolute joints,
/// each moving one contact.
fn random_case(rng: &mut Rng) -> Box<caps::Grasp> {
    let planar = rng.unit() < 0.35;
    let n_c = 2 + (rng.next_u64() % 15) as usize;
    let squash = if !planar && rng.unit() < 1.0 / 3.0 {
        10f64.powi(-(1 + (rng.next_u64() % 4) as i32))
    } else {
        1.0
    };
    let space = if planar {
        Space::Planar
    } else {
        Space::Spatial
    };
    let mut g = Box::new(caps::Grasp::new(space));
    let mut points = Vec::new();
    for _ in 0..n_c {
        let (p, t) = if planar {
            let tau = std::f64::consts::TAU;
            let (a, b) = (rng.range(0.0, tau), rng.range(0.0, tau));
            ([a.cos(), a.sin(), 0.0], [b.cos(), b.sin(), 0.0])
        } else {
            let d = rng.direction();
            (unit([d[0], d[1], d[2] * squash]), rng.direction())
        };
        let n = unit([
            -p[0] + TILT * t[0],
            -p[1] + TILT * t[1],
            -p[2] + TILT * t[2],
        ]);
        let n = if planar { [n[0], n[1], 0.0] } else { n };
        let model = match (planar, rng.next_u64() % 3) {
            (_, 0) => ContactModel::PwoF,
            (true, _) | (false, 1) => ContactModel::HF,
            (false, _) => ContactModel::SF,
        };
        let mut c = Contact::new(p, n, model);
        c.mu = rng.range(0.05, 1.2);
        c.torsion = rng.range(0.0, 0.5);
        g.push_contact(c).expect("a valid contact");
        points.push(p);
    }
    let n_q = (rng.next_u64() % (2 * n_c as u64 + 1)) as usize;
    for q in 0..n_q.min(caps::JOINTS) {
        let f = q % n_c;
        let p = points[f];
        let out = rng.range(1.0, 2.0);
        let j = rng.direction();
        let (origin, axis) = if planar {
            (
                [
                    p[0] * (1.0 + out) + 0.3 * j[0],
                    p[1] * (1.0 + out) + 0.3 * j[1],
                    0.0,
                ],
                [0.0, 0.0, 1.0],
            )
        } else {
            let o = [
                p[0] * (1.0 + out) + 0.3 * j[0],
                p[1] * (1.0 + out) + 0.3 * j[1],
                p[2] * (1.0 + out) + 0.3 * j[2],
            ];
            (o, rng.direction())
        };
        g.push_joint(Joint::revolute(origin, axis, 1u64 << f))
            .expect("within capacity");
    }
    g
}

/// Grasps of the study.
const GRASPS: usize = 3_000;

#[test]
fn random_grasps_decide_alike_outside_the_band() {
    let mut rng = Rng::new(0x16_f32);
    let mut a64: Box<Analyzer<Shipped>> = Box::new(Analyzer::new());
    let mut edge: Box<Analyzer<Shipped>> = Box::new(Analyzer::new());
    let mut a32: Box<Analyzer<Shipped, f32>> = Box::new(Analyzer::new());
    edge.set_config(Config {
        tolerances: band_edge(),
        ..Config::DEFAULT
    })
    .expect("valid tolerances");
    let mut tally = Tally::default();
    for k in 0..GRASPS {
        let g = random_case(&mut rng);
        let g32 = g.convert::<f32>().expect("f32-representable");
        let r64 = *a64.analyze(&g).expect("f64 analysis");
        let r64_edge = *edge.analyze(&g).expect("f64 analysis at the band edge");
        let r32 = *a32.analyze(&g32).expect("f32 analysis");
        tally.add(&format!("grasp {k}"), &r64, &r64_edge, &r32);
    }
    tally.print("random study");
    assert!(tally.failures.is_empty(), "{}", tally.failures.join("\n"));
}
