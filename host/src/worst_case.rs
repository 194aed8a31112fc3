//! The simplex's worst case over seeded random grasps: every LP of the full
//! analysis (LP1, LP2, LP3) and the contact-force programs (the margin
//! objective of `resist`, then the least grip of `forces`, cold), run on the
//! grasps of [`random_grasp`] at the shipped capacity (16 SF contacts, 32
//! joints) and at the chapter's sizes (2 to 4 HF or SF contacts, two joints
//! per contact), with the pivot count and the outcome of each.
//!
//! Shared by the test `host/tests/worst_case.rs` (zero `IterationLimit`, the
//! largest pivot count at most 3x the median) and the `worst_case` binary of
//! the benches (the table in the README).

use grasp_kernel::caps::Shipped;
use grasp_kernel::controller::ForceRequest;
use grasp_kernel::force::LpOutcome;
use grasp_kernel::simplex::{SimplexResult, SimplexSettings, Status};
use grasp_kernel::{Analysis, Analyzer, Config, ContactForceSolver, ContactModel, caps};

use crate::random::random_grasp;

/// The LPs a grasp's analysis solves, in report order.
pub const STAGES: [&str; 5] = ["lp1", "lp2", "lp3", "contact_forces", "grip"];

/// The wrench the contact-force program resists: unit weight along -z.
pub const WEIGHT: [f64; 6] = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];

/// A family of random grasps: `n_c` contacts of `model`, `n_q` joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shape {
    /// Contacts.
    pub n_c: usize,
    /// Contact model of every contact.
    pub model: ContactModel,
    /// Joints.
    pub n_q: usize,
}

impl Shape {
    /// `16sf-32q`: contacts, model, joints.
    pub fn name(&self) -> String {
        format!(
            "{}{}-{}q",
            self.n_c,
            self.model.name().to_lowercase(),
            self.n_q
        )
    }

    /// Grasp `k` of the family.
    pub fn grasp(&self, k: usize) -> Box<caps::Grasp> {
        random_grasp(self.n_c, self.n_q, self.model, seed(self, k))
    }
}

/// Every family: the capacity, then the chapter's sizes.
pub fn shapes() -> impl Iterator<Item = Shape> {
    core::iter::once(CAPACITY).chain(CHAPTER)
}

/// The shipped capacity: 16 SF contacts, 32 joints.
pub const CAPACITY: Shape = Shape {
    n_c: caps::CONTACTS,
    model: ContactModel::SF,
    n_q: caps::JOINTS,
};

/// The chapter's sizes: 2, 3, 4 contacts, HF and SF, two joints per contact.
pub const CHAPTER: [Shape; 6] = [
    chapter(2, ContactModel::HF),
    chapter(3, ContactModel::HF),
    chapter(4, ContactModel::HF),
    chapter(2, ContactModel::SF),
    chapter(3, ContactModel::SF),
    chapter(4, ContactModel::SF),
];

const fn chapter(n_c: usize, model: ContactModel) -> Shape {
    Shape {
        n_c,
        model,
        n_q: 2 * n_c,
    }
}

/// The seed of grasp `k` of a shape: distinct per shape and per k.
pub fn seed(shape: &Shape, k: usize) -> u64 {
    let model = match shape.model {
        ContactModel::PwoF => 1,
        ContactModel::HF => 2,
        ContactModel::SF => 3,
    };
    ((shape.n_c as u64 * 8 + model) * 1000 + shape.n_q as u64) << 32 | k as u64
}

/// One LP's outcome in a grasp's run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solve {
    /// Which LP ([`STAGES`]).
    pub stage: usize,
    /// The simplex's result.
    pub result: SimplexResult,
    /// d*, when optimal and verified.
    pub d: Option<f64>,
}

/// The buffers of a run (boxed: hundreds of kilobytes).
pub struct Runner {
    analyzer: Box<Analyzer<Shipped>>,
    solver: Box<ContactForceSolver<Shipped>>,
}

impl Default for Runner {
    fn default() -> Self {
        Self::new()
    }
}

impl Runner {
    /// Fresh buffers, default configuration.
    pub fn new() -> Self {
        let mut solver = Box::new(ContactForceSolver::new());
        // Each grip solve cold: its pivots are the program's own, not a
        // warm start's from the margin program before it.
        solver.set_warm_start(false);
        Self {
            analyzer: Box::new(Analyzer::new()),
            solver,
        }
    }

    /// The simplex settings of every LP (default [`SimplexSettings::DEFAULT`]).
    pub fn set_lp(&mut self, lp: SimplexSettings) -> Result<(), String> {
        let config = Config {
            lp,
            ..Config::DEFAULT
        };
        self.analyzer
            .set_config(config)
            .and_then(|()| self.solver.set_config(config))
            .map_err(|e| e.to_string())
    }

    /// The full analysis and the contact-force program of `grasp`; every LP
    /// solved, with its outcome.
    pub fn run(&mut self, grasp: &caps::Grasp) -> Result<Vec<Solve>, String> {
        // The four calls back to back, their results kept for after them:
        // under `scripts/worst-case-icount.sh` each call's count is the
        // work since the last call's end, so `stage_begin` takes what came
        // before (the grasp's generation, the last run's results) and the
        // work between two calls is a few moves.
        // Each grasp on its own: the solver keeps contact frames between
        // loads (a controller's continuity), which would carry a tangent
        // from the last, unrelated grasp onto this one's normals and make
        // its programs depend on the order they run in (`worst_case one
        // FAMILY K` must reproduce grasp K's row).
        self.solver.forget();
        self.stage_begin();
        let a = self.stage_analyze(grasp)?;
        let (form, lp2, lp3) = (
            a.form_closure.lp.map(|r| (r, a.form_closure.d)),
            a.force_closure.lp2,
            a.force_closure.lp3,
        );
        self.stage_load(grasp)?;
        let margin = self.stage_resist(grasp)?;
        let grip = self.stage_grip()?;
        let mut out = Vec::with_capacity(STAGES.len());
        if let Some((result, d)) = form {
            out.push(Solve {
                stage: 0,
                result,
                d,
            });
        }
        let lp = |stage, o: Option<LpOutcome>| {
            o.map(|o| Solve {
                stage,
                result: o.result,
                d: o.d,
            })
        };
        out.extend(lp(1, lp2));
        out.extend(lp(2, lp3));
        out.extend(lp(3, Some(margin)));
        out.extend(lp(4, Some(grip)));
        Ok(out)
    }

    // The four calls of a run, each out of line so that callgrind can
    // count one alone (`scripts/worst-case-icount.sh`).

    /// Nothing: the mark where a run's counted calls begin.
    #[inline(never)]
    pub fn stage_begin(&mut self) {
        std::hint::black_box(&mut *self);
    }

    /// The full analysis of `grasp`.
    #[inline(never)]
    pub fn stage_analyze(&mut self, grasp: &caps::Grasp) -> Result<&Analysis, String> {
        self.analyzer.analyze(grasp).map_err(|e| e.to_string())
    }

    /// Loads `grasp` into the contact-force solver.
    #[inline(never)]
    pub fn stage_load(&mut self, grasp: &caps::Grasp) -> Result<(), String> {
        self.solver.load(grasp).map_err(|e| e.to_string())
    }

    /// The margin program (`resist`, unit weight, budget n_c) of the loaded
    /// `grasp`.
    #[inline(never)]
    pub fn stage_resist(&mut self, grasp: &caps::Grasp) -> Result<LpOutcome, String> {
        let n_nu = self.solver.system().n_nu();
        let budget = grasp.contacts().len() as f64;
        self.solver
            .resist(&WEIGHT[..n_nu], budget)
            .map(|f| f.lp)
            .map_err(|e| e.to_string())
    }

    /// The least grip (`forces` with [`ForceRequest::GRIP`], cold) of the
    /// loaded grasp.
    #[inline(never)]
    pub fn stage_grip(&mut self) -> Result<LpOutcome, String> {
        let n_nu = self.solver.system().n_nu();
        self.solver
            .forces(&WEIGHT[..n_nu], &ForceRequest::GRIP)
            .map(|g| g.lp)
            .map_err(|e| e.to_string())
    }
}

/// The solves of grasps `0..count` of `shape`, each with its grasp's index.
pub fn solves(
    shape: &Shape,
    count: usize,
    runner: &mut Runner,
) -> Result<Vec<(usize, Solve)>, String> {
    let mut all = Vec::new();
    for k in 0..count {
        let run = runner
            .run(&shape.grasp(k))
            .map_err(|e| format!("{} grasp {k}: {e}", shape.name()))?;
        all.extend(run.into_iter().map(|s| (k, s)));
    }
    Ok(all)
}

/// Median, 99th percentile and maximum of a sample (nearest rank; zeros
/// for an empty one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Spread {
    /// Solves in the sample.
    pub count: usize,
    /// Median.
    pub median: u64,
    /// 99th percentile.
    pub p99: u64,
    /// Maximum.
    pub max: u64,
}

impl Spread {
    /// The spread of `values`.
    pub fn of(mut values: Vec<u64>) -> Self {
        values.sort_unstable();
        let rank = |p: f64| {
            let n = values.len();
            let i = ((p * n as f64).ceil() as usize).clamp(1, n.max(1)) - 1;
            values.get(i).copied().unwrap_or(0)
        };
        Self {
            count: values.len(),
            median: rank(0.5),
            p99: rank(0.99),
            max: values.last().copied().unwrap_or(0),
        }
    }
}

/// One stage's summary over a family's solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StageSummary {
    /// The pivot counts.
    pub pivots: Spread,
    /// Solves that ended at the pivot limit.
    pub iteration_limit: usize,
    /// Solves that ended unbounded or in numerical trouble: never a correct
    /// outcome here (every program is bounded: by its budget row, the grip
    /// below by its non-negative normal components). Infeasible is not
    /// counted: the contact-force programs are infeasible when G lambda = -g
    /// has no solution (rank(G) < n_nu), LP1–LP3 never are.
    pub other: usize,
    /// The grasp with the most pivots.
    pub worst: usize,
}

/// The summary of `stage` over `solves` (from [`solves`]).
pub fn summary(solves: &[(usize, Solve)], stage: usize) -> StageSummary {
    let mine: Vec<&(usize, Solve)> = solves.iter().filter(|(_, s)| s.stage == stage).collect();
    let status = |st: Status| mine.iter().filter(|(_, s)| s.result.status == st).count();
    let limit = status(Status::IterationLimit);
    StageSummary {
        pivots: Spread::of(mine.iter().map(|(_, s)| s.result.pivots as u64).collect()),
        iteration_limit: limit,
        other: status(Status::Unbounded) + status(Status::Numerical),
        worst: mine
            .iter()
            .max_by_key(|(_, s)| s.result.pivots)
            .map_or(0, |(k, _)| *k),
    }
}
