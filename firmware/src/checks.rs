//! The checks of each answer against the chapter, and the controller cycles.

use core::fmt::Write;
use core::hint::black_box;

use grasp_kernel::{Analysis, ContactForceSolver, ContactModel, Real, Resist, System};

use crate::expected::Case;
use crate::{K, R, rt};

/// Controller cycles run after the analyses.
pub const CYCLES: usize = 100;
/// Agreement asked of d*, relative to 1 + |d*|; of the cycles' equilibrium
/// and joint loads, relative to the load's scale: 1e-9 in `f64`.
#[cfg(not(feature = "f32"))]
const TOL: f64 = 1e-9;
/// Agreement asked of d*, relative to 1 + |d*|; of the cycles' equilibrium
/// and joint loads, relative to the load's scale. In `f32` it is the
/// tolerance to which the kernel certifies an optimum
/// ([`grasp_kernel::lp::verify::tolerance`] of [`grasp_kernel::Config::F32`],
/// ten times the sum of the simplex's feasibility tolerances, 2^7 eps_f32
/// each: 3.05e-4; the table of the kernel's `linalg/real.rs`). Every row of
/// a point the `f32` kernel accepts holds to it relative to 1 plus the row's
/// magnitude; the cycles' checks ask it relative to the load's scale (|g|,
/// about 1 here), no looser. d* is such a point's optimum: asked to the same
/// tolerance relative to 1 + |d*| as in `kernel/tests/f32_front_door.rs`
/// (the f32 - f64 differences of d* over 3,000 random grasps stay below
/// 1.3e-5, `host/tests/f32_accuracy.rs`).
#[cfg(feature = "f32")]
const TOL: f64 = grasp_kernel::lp::verify::VERIFY_FACTOR
    * (grasp_kernel::Config::F32.lp.feasibility_abs + grasp_kernel::Config::F32.lp.feasibility_rel);

/// Mismatches of one analysis (reported on `out`).
pub fn analysis(out: &mut rt::Out, case: &Case, r: &Analysis) -> u32 {
    let s = &r.subspaces;
    let n = s.nullity;
    let c = s.classes;
    // l_i = 3 for a hard finger, 4 for a soft finger (Table 28.2).
    let l: usize = case
        .models
        .iter()
        .map(|m| if *m == ContactModel::SF { 4 } else { 3 })
        .sum();
    let mut bad = 0;
    let mut check = |what: &str, ok: bool| {
        if !ok {
            let _ = writeln!(out, "FAIL {}: {what}", case.name);
            bad += 1;
        }
    };
    // Ranks follow from the nullities: rank G = n_nu - dim N(G^T), rank J
    // = n_q - dim N(J), and l - rank for the other two.
    let [nj, ngt, ng, njt] = case.nullity;
    check("dims", s.n_nu == 6 && s.l == l && s.n_q == 5);
    check("rank(G)", s.rank.g == 6 - ngt && s.rank.g == l - ng);
    check("rank(J)", s.rank.j == 5 - nj && s.rank.j == l - njt);
    check("nullities", [n.j, n.gt, n.g, n.jt] == case.nullity);
    check(
        "classes",
        [c.redundant, c.indeterminate, c.graspable, c.defective] == case.classes && !c.hyperstatic,
    );
    if let Some(p) = case.properties {
        let q = s.properties;
        check(
            "properties",
            [
                q.all_wrenches_possible,
                q.control_all_wrenches,
                q.control_internal_forces,
            ] == p,
        );
    }
    // No decision of Example 1 lies in the verdict band (the positive d*
    // are 0.17 and 0.0076, above 16 closed_tol = 1.95e-3 in f32; no
    // singular value lies near rank_tol): a flag would itself be a wrong
    // answer here (and f64 never sets it).
    check("not marginal", !r.marginal());
    // Two contacts never form-close a spatial object (at least 7 are needed).
    check("form closure", !r.form_closure.closed);
    let f = &r.force_closure;
    if let Some([ffc, fc]) = case.closure {
        check("frictional form closure", f.frictional_form_closure == ffc);
        check("force closure", f.closed == fc);
    }
    if let Some(d) = case.d_lp2 {
        let got = f.d_lp2.unwrap_or(f64::NAN);
        check("LP2 d*", (got - d).abs() <= TOL * (1.0 + d.abs()));
    }
    if bad == 0 {
        let _ = writeln!(out, "ok   {}", case.name);
    }
    bad
}

/// 100 cycles on the loaded solver: the weight of Example 1's sphere, its
/// direction tilted from -y by up to +-0.5 in x, resisted with normal forces
/// of at most 4 |g|. Every cycle must be resisted with G lambda = -g and
/// tau = J^T lambda. Returns the mismatches and the ticks of all cycles.
pub fn cycles(out: &mut rt::Out, s: &mut ContactForceSolver<K, R>) -> (u32, u32) {
    const W: f64 = 0.1 * 9.81;
    let mut bad = 0;
    let mut ticks = 0u32;
    for k in 0..CYCLES {
        // The load is formed in f64 and rounded to R, as a sensor's reading.
        let x = (k as f64 - 49.5) / 99.0;
        let g = black_box([W * x, -W, 0.0, 0.0, 0.0, 0.0].map(R::from_f64));
        let (mut lambda, mut tau) = ([R::ZERO; MAX_L], [R::ZERO; MAX_Q]);
        let t0 = rt::ticks();
        let r = s.resist(&g, 4.0 * W);
        ticks = ticks.wrapping_add(rt::ticks().wrapping_sub(t0));
        let ok = match r {
            Ok(f) => {
                lambda.iter_mut().zip(f.lambda()).for_each(|(d, v)| *d = *v);
                tau.iter_mut().zip(f.tau()).for_each(|(d, v)| *d = *v);
                f.status == Resist::Resisted && f.margin.is_some_and(|m| m >= 0.0)
            }
            Err(_) => false,
        };
        if !(ok && balanced(s.system(), &g, &lambda, &tau)) {
            let _ = writeln!(out, "FAIL cycle {k}");
            bad += 1;
        }
    }
    if bad == 0 {
        let _ = writeln!(out, "ok   {CYCLES} controller cycles");
    }
    (bad, ticks)
}

/// Largest l and n_q of the presets, for the cycles' copies.
const MAX_L: usize = grasp_kernel::caps::L;
const MAX_Q: usize = grasp_kernel::caps::JOINTS;

/// G lambda = -g and tau = J^T lambda, to TOL of the load's scale (|g|
/// and the largest |J_ij lambda_i| term). The sums are formed in f64 from
/// the kernel's values (converted exactly), so in `f32` the check adds only
/// f64's rounding to what it measures.
fn balanced<const C: usize, const N: usize>(
    sys: &System<C, N, R>,
    g: &[R; 6],
    lambda: &[R],
    tau: &[R],
) -> bool {
    let scale = g.iter().fold(0.0f64, |m, x| m.max(x.to_f64().abs()));
    let mut ok = sys.l() > 0 && sys.n_q() > 0;
    for (a, ga) in g.iter().enumerate() {
        let row: f64 = lambda
            .iter()
            .take(sys.l())
            .enumerate()
            .map(|(i, x)| sys.g.get(a, i).to_f64() * x.to_f64())
            .sum();
        ok &= (row + ga.to_f64()).abs() <= TOL * scale;
    }
    for (q, t) in tau.iter().take(sys.n_q()).enumerate() {
        let (mut sum, mut big) = (0.0, scale);
        for (i, x) in lambda.iter().take(sys.l()).enumerate() {
            let term = sys.j.get(i, q).to_f64() * x.to_f64();
            sum += term;
            big = big.max(term.abs());
        }
        ok &= (sum - t.to_f64()).abs() <= TOL * big;
    }
    ok
}
