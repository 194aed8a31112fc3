//! The revised bounded simplex (`lp::revised`), per LP class (feasible,
//! infeasible, unbounded, degenerate, Beale's cycling example, free
//! variables, equality rows, bound flips) against values derived by hand,
//! and against microlp and the dense simplex on thousands of seeded random
//! LPs, including tall sparse ones shaped like LP2 (many rows of at most
//! five non-zeros, few variables). Every returned optimum is re-verified
//! here from the rows as written (bounds, rows, objective), never from the
//! solver's own bookkeeping.

#![allow(
    clippy::unwrap_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::needless_range_loop
)]

use grasp_kernel::Error;
use grasp_kernel::lp::revised::RevisedWorkspace;
use grasp_kernel::simplex::{Relation, SimplexSettings, SimplexWorkspace, Status};
use proptest::prelude::*;

const INF: f64 = f64::INFINITY;

/// Stated tolerance of the property tests: optimal objectives agree with
/// microlp's (and the dense simplex's) to 1e-9 relative, and every row and
/// bound of a claimed optimum holds to 1e-7 relative.
const OBJ_TOL: f64 = 1e-9;
const ROW_TOL: f64 = 1e-7;

type Ws = RevisedWorkspace<8192, 512>;

#[derive(Debug, Clone)]
struct Lp {
    c: Vec<f64>,
    bounds: Vec<(f64, f64)>,
    rows: Vec<(Vec<f64>, Relation, f64)>,
}

struct Out {
    status: Status,
    z: f64,
    x: Vec<f64>,
    pivots: usize,
}

impl Lp {
    fn new(c: &[f64]) -> Self {
        Lp {
            c: c.to_vec(),
            bounds: vec![(0.0, INF); c.len()],
            rows: vec![],
        }
    }
    fn row(mut self, a: &[f64], rel: Relation, b: f64) -> Self {
        self.rows.push((a.to_vec(), rel, b));
        self
    }
    fn bound(mut self, j: usize, lo: f64, hi: f64) -> Self {
        self.bounds[j] = (lo, hi);
        self
    }

    fn revised(&self, s: &SimplexSettings) -> Out {
        let mut ws = Box::new(Ws::new());
        ws.begin(self.c.len()).unwrap();
        ws.set_objective(&self.c).unwrap();
        for (j, &(lo, hi)) in self.bounds.iter().enumerate() {
            ws.set_bounds(j, lo, hi).unwrap();
        }
        for (a, rel, b) in &self.rows {
            ws.add_row(a, *rel, *b).unwrap();
        }
        let r = ws.solve(s).unwrap();
        let x = ws.solution().to_vec();
        if r.status == Status::Optimal {
            self.verify(&x, r.objective);
        }
        Out {
            status: r.status,
            z: r.objective,
            x,
            pivots: r.pivots,
        }
    }

    fn dense(&self) -> (Status, f64) {
        let mut ws = Box::new(SimplexWorkspace::<{ 64 * 512 }, 600>::new());
        ws.begin(self.c.len()).unwrap();
        ws.set_objective(&self.c).unwrap();
        for (j, &(lo, hi)) in self.bounds.iter().enumerate() {
            ws.set_bounds(j, lo, hi).unwrap();
        }
        for (a, rel, b) in &self.rows {
            ws.add_row(a, *rel, *b).unwrap();
        }
        let r = ws.solve(&d()).unwrap();
        (r.status, r.objective)
    }

    fn verify(&self, x: &[f64], objective: f64) {
        for (j, (&(lo, hi), &v)) in self.bounds.iter().zip(x).enumerate() {
            let t = ROW_TOL * (1.0 + v.abs());
            assert!(
                v >= lo - t && v <= hi + t,
                "x{j} = {v} outside [{lo}, {hi}]"
            );
        }
        for (i, (a, rel, b)) in self.rows.iter().enumerate() {
            let s: f64 = a.iter().zip(x).map(|(a, x)| a * x).sum();
            let scale: f64 =
                1.0 + b.abs() + a.iter().zip(x).map(|(a, x)| (a * x).abs()).sum::<f64>();
            let tol = ROW_TOL * scale;
            let ok = match rel {
                Relation::Le => s <= b + tol,
                Relation::Ge => s >= b - tol,
                Relation::Eq => (s - b).abs() <= tol,
            };
            assert!(ok, "row {i}: {s} {rel:?} {b} fails at x = {x:?}");
        }
        let z: f64 = self.c.iter().zip(x).map(|(c, x)| c * x).sum();
        assert!((z - objective).abs() <= 1e-12 * (1.0 + z.abs()));
    }

    fn microlp(&self) -> Result<f64, microlp::Error> {
        use microlp::{ComparisonOp, OptimizationDirection, Problem};
        let mut p = Problem::new(OptimizationDirection::Maximize);
        let vars: Vec<_> = self
            .c
            .iter()
            .zip(&self.bounds)
            .map(|(&c, &b)| p.add_var(c, b))
            .collect();
        for (a, rel, b) in &self.rows {
            let terms: Vec<_> = vars
                .iter()
                .copied()
                .zip(a.iter().copied())
                .filter(|t| t.1 != 0.0)
                .collect();
            let op = match rel {
                Relation::Le => ComparisonOp::Le,
                Relation::Ge => ComparisonOp::Ge,
                Relation::Eq => ComparisonOp::Eq,
            };
            p.add_constraint(terms.as_slice(), op, *b);
        }
        let mut opts = microlp::SolveOptions::default();
        opts.tolerances.feasibility = 1e-10;
        let out = p.solve_with(opts)?;
        Ok(out.solution().map(|s| s.objective()).unwrap_or(f64::NAN))
    }

    /// Status and objective agree with microlp (the reference).
    fn check_against_microlp(&self) -> Result<(), TestCaseError> {
        let out = self.revised(&d());
        match self.microlp() {
            Ok(zr) => {
                prop_assert_eq!(out.status, Status::Optimal, "microlp optimum {}", zr);
                prop_assert!(
                    (out.z - zr).abs() <= OBJ_TOL * (1.0 + zr.abs()),
                    "{} vs {}",
                    out.z,
                    zr
                );
            }
            Err(microlp::Error::Infeasible) => prop_assert_eq!(out.status, Status::Infeasible),
            Err(microlp::Error::Unbounded) => prop_assert_eq!(out.status, Status::Unbounded),
            Err(e) => prop_assert!(false, "microlp failed: {:?}", e),
        }
        Ok(())
    }
}

fn d() -> SimplexSettings {
    SimplexSettings::DEFAULT
}

use Relation::{Eq, Ge, Le};

#[test]
fn feasible_textbook() {
    // max 3x + 5y, x <= 4, 2y <= 12, 3x + 2y <= 18: (2, 6), 36.
    let o = Lp::new(&[3.0, 5.0])
        .row(&[1.0, 0.0], Le, 4.0)
        .row(&[0.0, 2.0], Le, 12.0)
        .row(&[3.0, 2.0], Le, 18.0)
        .revised(&d());
    assert_eq!(o.status, Status::Optimal);
    assert!((o.z - 36.0).abs() < 1e-12);
    assert!((o.x[0] - 2.0).abs() < 1e-12 && (o.x[1] - 6.0).abs() < 1e-12);
}

#[test]
fn rows_and_columns_in_any_units() {
    for u in [1e-12, 2f64.powi(-11), 1.0, 1e12] {
        let o = Lp::new(&[1.0, 1.0])
            .row(&[u, 2.0 * u], Le, 4.0 * u)
            .row(&[3.0 * u, u], Le, 6.0 * u)
            .revised(&d());
        assert_eq!(o.status, Status::Optimal, "unit {u:e}");
        assert!((o.z - 2.8).abs() < 1e-12, "unit {u:e}: {}", o.z);
        assert!((o.x[0] - 1.6).abs() < 1e-12 && (o.x[1] - 1.2).abs() < 1e-12);
    }
    let o = Lp::new(&[1e-12, 1.0])
        .row(&[1e-12, 2.0], Le, 4.0)
        .row(&[3e-12, 1.0], Le, 6.0)
        .revised(&d());
    assert_eq!(o.status, Status::Optimal);
    assert!((o.z - 2.8).abs() < 1e-12, "{}", o.z);
    assert!((o.x[0] / 1.6e12 - 1.0).abs() < 1e-12 && (o.x[1] - 1.2).abs() < 1e-12);
}

#[test]
fn feasible_needs_phase_one() {
    // min x + y s.t. x + 2y >= 4, 3x + y >= 6: (8/5, 6/5), -14/5.
    let o = Lp::new(&[-1.0, -1.0])
        .row(&[1.0, 2.0], Ge, 4.0)
        .row(&[3.0, 1.0], Ge, 6.0)
        .revised(&d());
    assert_eq!(o.status, Status::Optimal);
    assert!((o.z + 2.8).abs() < 1e-12, "{}", o.z);
    assert!((o.x[0] - 1.6).abs() < 1e-12 && (o.x[1] - 1.2).abs() < 1e-12);
}

#[test]
fn equalities_free_and_bounded_variables() {
    // x free, y in [-1, 2], z <= 3; x + y + z = 1, x - y = 0.5; max y + 2z
    // = 1 - 3y: y = -1, z = 2.5, x = -0.5; objective 4.
    let o = Lp::new(&[0.0, 1.0, 2.0])
        .bound(0, -INF, INF)
        .bound(1, -1.0, 2.0)
        .bound(2, -INF, 3.0)
        .row(&[1.0, 1.0, 1.0], Eq, 1.0)
        .row(&[1.0, -1.0, 0.0], Eq, 0.5)
        .revised(&d());
    assert_eq!(o.status, Status::Optimal);
    assert!((o.z - 4.0).abs() < 1e-12, "{}", o.z);
    assert!((o.x[0] + 0.5).abs() < 1e-12 && (o.x[1] + 1.0).abs() < 1e-12);
    assert!((o.x[2] - 2.5).abs() < 1e-12);
}

#[test]
fn bound_flip_only() {
    // No rows: max x - y, x in [-2, 3], y in [1, 5]: 3 - 1 = 2, one flip.
    let o = Lp::new(&[1.0, -1.0])
        .bound(0, -2.0, 3.0)
        .bound(1, 1.0, 5.0)
        .revised(&d());
    assert_eq!(o.status, Status::Optimal);
    assert!((o.z - 2.0).abs() < 1e-15);
    assert_eq!(o.pivots, 1);
}

#[test]
fn infeasible() {
    let o = Lp::new(&[1.0, 1.0])
        .row(&[1.0, 1.0], Le, 1.0)
        .row(&[1.0, 1.0], Ge, 2.0)
        .revised(&d());
    assert_eq!(o.status, Status::Infeasible);
    assert_eq!(o.z, f64::NEG_INFINITY);
    let o = Lp::new(&[0.0, 0.0])
        .bound(0, -INF, INF)
        .bound(1, -INF, INF)
        .row(&[1.0, 1.0], Eq, 1.0)
        .row(&[2.0, 2.0], Eq, 3.0)
        .revised(&d());
    assert_eq!(o.status, Status::Infeasible);
    let o = Lp::new(&[1.0]).bound(0, 2.0, 1.0).revised(&d());
    assert_eq!(o.status, Status::Infeasible);
}

#[test]
fn unbounded() {
    let o = Lp::new(&[1.0, 0.0])
        .row(&[1.0, -1.0], Le, 1.0)
        .revised(&d());
    assert_eq!(o.status, Status::Unbounded);
    assert_eq!(o.z, INF);
    let o = Lp::new(&[-1.0]).bound(0, -INF, INF).revised(&d());
    assert_eq!(o.status, Status::Unbounded);
}

#[test]
fn degenerate() {
    // x = y forced by the first two rows, x + y <= 2: x = y = 1, objective 2.
    let o = Lp::new(&[1.0, 1.0])
        .row(&[1.0, -1.0], Le, 0.0)
        .row(&[-1.0, 1.0], Le, 0.0)
        .row(&[1.0, -2.0], Le, 0.0)
        .row(&[1.0, 1.0], Le, 2.0)
        .revised(&d());
    assert_eq!(o.status, Status::Optimal);
    assert!((o.z - 2.0).abs() < 1e-12);
    assert!((o.x[0] - 1.0).abs() < 1e-12 && (o.x[1] - 1.0).abs() < 1e-12);
}

/// Beale (1955), the cycling example; optimum 5/4 at x4 = 1, x6 = 1.
fn beale() -> Lp {
    Lp::new(&[0.75, -20.0, 0.5, -6.0])
        .row(&[0.25, -8.0, -1.0, 9.0], Le, 0.0)
        .row(&[0.5, -12.0, -0.5, 3.0], Le, 0.0)
        .row(&[0.0, 0.0, 1.0, 0.0], Le, 1.0)
}

#[test]
fn beale_cycling_example_terminates() {
    for bland_after in [0, 1, 8, SimplexSettings::DEFAULT.bland_after, 1000] {
        let s = SimplexSettings {
            bland_after,
            ..SimplexSettings::DEFAULT
        };
        let o = beale().revised(&s);
        assert_eq!(o.status, Status::Optimal, "bland_after = {bland_after}");
        assert!((o.z - 1.25).abs() < 1e-12, "{}", o.z);
        assert!((o.x[0] - 1.0).abs() < 1e-12 && (o.x[2] - 1.0).abs() < 1e-12);
        assert!(o.pivots < 40, "{}", o.pivots);
    }
}

#[test]
fn iteration_limit_is_a_status() {
    let s = SimplexSettings {
        pivot_limit_factor: 1,
        bland_after: 0,
        ..SimplexSettings::DEFAULT
    };
    let lp = Lp::new(&[1.0; 6])
        .row(&[1.0, 1.0, 0.0, 0.0, 0.0, 0.0], Le, 1.0)
        .row(&[0.0, 1.0, 1.0, 0.0, 0.0, 0.0], Le, 1.0)
        .row(&[0.0, 0.0, 1.0, 1.0, 0.0, 0.0], Le, 1.0)
        .row(&[0.0, 0.0, 0.0, 1.0, 1.0, 0.0], Le, 1.0)
        .row(&[0.0, 0.0, 0.0, 0.0, 1.0, 1.0], Le, 1.0)
        .row(&[1.0, 0.0, 0.0, 0.0, 0.0, 1.0], Le, 1.0);
    let o = lp.revised(&s);
    assert!(o.pivots <= 12);
    if o.status == Status::Optimal {
        assert!((o.z - 3.0).abs() < 1e-12);
    } else {
        assert_eq!(o.status, Status::IterationLimit);
    }
    // A limit of 0 pivots cannot be asked for; a limit below what Beale
    // needs under Bland's rule is the status, not a wrong answer.
    let o = beale().revised(&SimplexSettings {
        pivot_limit_factor: 1,
        bland_after: 0,
        ..SimplexSettings::DEFAULT
    });
    assert!(matches!(o.status, Status::Optimal | Status::IterationLimit));
}

#[test]
fn malformed_input_is_an_error() {
    // 26 entries: 2 x 3^2 = 18 for three variables' inverse and LU, 8
    // non-zeros; four variables need 32.
    let mut ws = RevisedWorkspace::<26, 8>::new();
    assert!(matches!(ws.begin(4), Err(Error::Capacity { .. })));
    ws.begin(3).unwrap();
    assert!(matches!(
        ws.add_row(&[1.0, 2.0], Le, 1.0),
        Err(Error::Dimension { .. })
    ));
    assert!(matches!(
        ws.add_row(&[1.0, f64::NAN, 0.0], Le, 1.0),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        ws.add_row(&[1.0, 1.0, 0.0], Le, f64::INFINITY),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        ws.set_bounds(3, 0.0, 1.0),
        Err(Error::Dimension { .. })
    ));
    assert!(matches!(
        ws.set_bounds(0, f64::NAN, 1.0),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        ws.set_objective(&[1.0, f64::INFINITY, 0.0]),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        ws.add_sparse_row(&[(5, 1.0)], Le, 1.0),
        Err(Error::Dimension { .. })
    ));
    // 8 entries: two full rows and a third of two non-zeros fit.
    ws.add_row(&[1.0, 1.0, 1.0], Le, 1.0).unwrap();
    ws.add_row(&[1.0, 1.0, 1.0], Le, 1.0).unwrap();
    assert!(matches!(
        ws.add_row(&[1.0, 1.0, 1.0], Le, 1.0),
        Err(Error::Capacity { .. })
    ));
    ws.add_row(&[1.0, 0.0, 1.0], Le, 1.0).unwrap();
    assert_eq!(ws.n_rows(), 3);
    let bad = SimplexSettings {
        pivot_tol: 0.0,
        ..SimplexSettings::DEFAULT
    };
    assert!(matches!(ws.solve(&bad), Err(Error::BadSetting { .. })));
    assert_eq!(ws.solve(&d()).unwrap().status, Status::Optimal);
    assert!(matches!(
        ws.set_bounds(0, 0.0, 1.0),
        Err(Error::BadSetting { .. })
    ));
}

#[test]
fn sparse_and_in_place_rows_match_dense() {
    let mut a = Ws::new();
    let mut b = Ws::new();
    for ws in [&mut a, &mut b] {
        ws.begin(3).unwrap();
        ws.set_objective(&[1.0, 2.0, -1.0]).unwrap();
    }
    a.add_row(&[1.0, 1.0, 1.0], Le, 4.0).unwrap();
    a.add_row(&[0.0, 1.0, -1.0], Le, 1.0).unwrap();
    b.add_sparse_row(&[(0, 1.0), (1, 0.5), (1, 0.5), (2, 1.0)], Le, 4.0)
        .unwrap();
    b.add_row_with(Le, 1.0, |r| {
        r[1] = 1.0;
        r[2] = -1.0;
    })
    .unwrap();
    let ra = a.solve(&d()).unwrap();
    let rb = b.solve(&d()).unwrap();
    assert_eq!(ra.status, Status::Optimal);
    // x + 2y - z with y = 1 + z, x = 3 - 2z: 5 - z, so z = 0: 5.
    assert!((ra.objective - 5.0).abs() < 1e-12);
    assert_eq!(ra, rb);
    assert_eq!(a.solution(), b.solution());
    assert!((a.activities()[0] - 4.0).abs() < 1e-12);
}

// ---------------------------------------------------------------------------
// Random LPs against microlp and the dense simplex.

fn rel_strategy() -> impl Strategy<Value = Relation> {
    prop_oneof![Just(Le), Just(Ge), Just(Eq)]
}

fn bound_strategy() -> impl Strategy<Value = (f64, f64)> {
    prop_oneof![
        4 => Just((0.0, INF)),
        1 => Just((-INF, INF)),
        1 => (-3i32..=0).prop_map(|l| (l as f64, INF)),
        1 => (0i32..=4).prop_map(|h| (-INF, h as f64)),
        2 => (-3i32..=1, 0i32..=4).prop_map(|(l, w)| (l as f64, (l + w) as f64)),
    ]
}

prop_compose! {
    fn random_lp()(n in 1usize..=5, m in 0usize..=6)
        (c in prop::collection::vec(-5i32..=5, n),
         bounds in prop::collection::vec(bound_strategy(), n),
         rows in prop::collection::vec(
             (prop::collection::vec(-4i32..=4, n), rel_strategy(), -6i32..=8), m))
        -> Lp {
        Lp {
            c: c.iter().map(|&v| v as f64).collect(),
            bounds,
            rows: rows
                .into_iter()
                .map(|(a, r, b)| (a.iter().map(|&v| v as f64).collect(), r, b as f64))
                .collect(),
        }
    }
}

prop_compose! {
    /// LP2-shaped: n variables (the last, "d", maximised and >= 0, the
    /// others free), a few dense equality rows through 0, many sparse
    /// ">= 0" rows of at most 5 non-zeros (the last one -1 on d), and a
    /// budget row, and |lambda_j| <= 1 as rows: feasible (x = 0), bounded,
    /// degenerate at the start like LP2.
    fn lp2_like()(n in 4usize..=12, m in 8usize..=120, eq in 0usize..=3)
        (seed in prop::collection::vec(-1.0f64..1.0, (m + eq) * 5 + 16),
         cols in prop::collection::vec(0usize..64, (m + eq) * 4),
         n in Just(n), m in Just(m), eq in Just(eq))
        -> Lp {
        let l = n - 1;
        let mut c = vec![0.0; n];
        c[l] = 1.0;
        let mut lp = Lp::new(&c);
        for j in 0..l {
            lp = lp.bound(j, -INF, INF);
        }
        for e in 0..eq {
            let a: Vec<f64> = (0..n).map(|j| if j < l { seed[(e * 5 + j) % seed.len()] } else { 0.0 }).collect();
            lp = lp.row(&a, Eq, 0.0);
        }
        for i in 0..m {
            let mut a = vec![0.0; n];
            for k in 0..4 {
                let j = cols[i * 4 + k] % l;
                a[j] += seed[(eq * 5 + i * 5 + k) % seed.len()];
            }
            a[l] = -1.0;
            lp = lp.row(&a, Ge, 0.0);
        }
        let budget: Vec<f64> = (0..n).map(|j| if j < l { 1.0 + seed[j % seed.len()].abs() } else { 1.0 }).collect();
        lp = lp.row(&budget, Le, 1.0);
        // |lambda_j| <= 1 as rows (one non-zero): bounded.
        for j in 0..l {
            let mut a = vec![0.0; n];
            a[j] = 1.0;
            lp = lp.row(&a, Le, 1.0).row(&a, Ge, -1.0);
        }
        lp
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// Status agrees with microlp; optimal objectives to 1e-9 relative.
    #[test]
    fn agrees_with_microlp(lp in random_lp()) {
        lp.check_against_microlp()?;
    }

    /// The same programs: status and objective agree with the dense simplex.
    #[test]
    fn agrees_with_dense(lp in random_lp()) {
        let o = lp.revised(&d());
        let (st, z) = lp.dense();
        prop_assert_eq!(o.status, st);
        if st == Status::Optimal {
            prop_assert!((o.z - z).abs() <= OBJ_TOL * (1.0 + z.abs()), "{} vs {}", o.z, z);
        }
    }

    /// Real-valued data, feasible and bounded.
    #[test]
    fn agrees_with_microlp_real_data(
        n in 2usize..=7,
        seed in prop::collection::vec(-1.0f64..1.0, 7 * 9 + 7),
        m in 1usize..=8,
    ) {
        let c: Vec<f64> = seed[..n].to_vec();
        let mut lp = Lp::new(&c);
        for j in 0..n {
            lp = lp.bound(j, -1.0 - seed[j].abs(), 1.0 + seed[(j + 3) % n].abs());
        }
        for i in 0..m {
            let a: Vec<f64> = (0..n).map(|j| seed[7 + (i * 7 + j) % 63]).collect();
            let (rel, b) = if i % 3 == 2 { (Eq, 0.0) } else { (Le, seed[i].abs()) };
            lp = lp.row(&a, rel, b);
        }
        let o = lp.revised(&d());
        let zr = lp.microlp().unwrap();
        prop_assert_eq!(o.status, Status::Optimal);
        prop_assert!((o.z - zr).abs() <= OBJ_TOL * (1.0 + zr.abs()), "{} vs {}", o.z, zr);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

    /// Tall sparse LP2-shaped programs against microlp.
    #[test]
    fn lp2_shaped_agrees_with_microlp(lp in lp2_like()) {
        lp.check_against_microlp()?;
        // Feasible (x = 0) and bounded (|lambda_j| <= 1): always optimal.
        prop_assert_eq!(lp.revised(&d()).status, Status::Optimal);
    }
}
