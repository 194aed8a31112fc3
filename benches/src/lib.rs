//! Shared inputs for the benches, the instruction counter and the report:
//! the chapter fixtures and seeded random grasps as kernel systems, the
//! pipeline stages as plain functions (so criterion, callgrind and the
//! Python peer's exporter run exactly the same code), and the peers measured
//! beside the kernel (microlp on the same LPs, nalgebra's std SVD on the
//! same matrices).
//!
//! Every input is deterministic: the random grasps come from a SplitMix64
//! generator with a fixed seed per case, so every run, every machine and the
//! Python peer see the same numbers.

use grasp_host::builtin;
use grasp_host::fixture::Source;
use grasp_kernel::caps::Shipped;
use grasp_kernel::closure::{self, FormClosure, Lp1Variant, Lp1Workspace};
use grasp_kernel::cone::{self, ConeSettings};
use grasp_kernel::force::{self, CapsForceWorkspace, ForceClosure};
use grasp_kernel::simplex::SimplexSettings;
use grasp_kernel::subspace::{CapsWorkspace, Subspaces};
use grasp_kernel::{
    Analyzer, Config, Contact, ContactForceSolver, ContactModel, Joint, Mat, Settings, Space, caps,
};

mod clarabel_peer;
pub mod report;

pub use clarabel_peer::clarabel_lp2;

/// The kernel's geometric and rank settings used by every bench.
pub const S: Settings = Settings::DEFAULT;
/// The kernel's simplex settings used by every bench.
pub const LP: SimplexSettings = SimplexSettings::DEFAULT;

/// The built-in fixture `name` as a kernel system (G, J, contact blocks).
pub fn system(name: &str) -> Box<caps::System> {
    let mut sys = Box::new(caps::System::new());
    case(name)
        .grasp
        .system_into(&S, &mut sys)
        .expect("fixture builds");
    sys
}

/// The built-in fixture `name`'s geometry.
pub fn grasp(name: &str) -> Box<caps::Grasp> {
    case(name).grasp
}

/// Row-major copy of a kernel matrix as an nalgebra DMatrix.
pub fn dmatrix<const N: usize>(m: &grasp_kernel::Mat<N>) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_row_slice(m.rows(), m.cols(), m.as_slice())
}

/// The peer of the kernel's subspace analysis: nalgebra's (std) SVD, with U
/// and V, of the six matrices the kernel decomposes (G, G^T, J, J^T, GJ,
/// [G; J^T]); returns the ranks with the same tolerance rule.
pub fn nalgebra_subspaces<const N: usize>(
    g: &grasp_kernel::Mat<N>,
    j: &grasp_kernel::Mat<N>,
) -> [usize; 6] {
    let g = dmatrix(g);
    let j = dmatrix(j);
    let gj = &g * &j;
    let rank = |m: nalgebra::DMatrix<f64>| {
        let s = m.svd(true, true);
        let max = s.singular_values.max().max(1.0);
        s.singular_values
            .iter()
            .filter(|&&x| x > 1e-9 * max)
            .count()
    };
    [
        rank(g.clone()),
        rank(g.transpose()),
        rank(j.clone()),
        rank(j.transpose()),
        rank(gj),
        rank(stack_matrix(&g, &j)),
    ]
}

fn stack_matrix(g: &nalgebra::DMatrix<f64>, j: &nalgebra::DMatrix<f64>) -> nalgebra::DMatrix<f64> {
    let mut stack = nalgebra::DMatrix::zeros(g.nrows() + j.ncols(), g.ncols());
    stack.rows_mut(0, g.nrows()).copy_from(g);
    stack
        .rows_mut(g.nrows(), j.ncols())
        .copy_from(&j.transpose());
    stack
}

/// The largest decomposition of the subspace analysis, [G; J^T]
/// ((n_nu + n_q) x l), as a kernel matrix.
pub fn stack(sys: &caps::System) -> Box<Mat<{ caps::MAT }>> {
    let mut m = Box::new(Mat::<{ caps::MAT }>::new());
    m.reshape(sys.n_nu() + sys.n_q(), sys.l()).expect("fits");
    for k in 0..sys.l() {
        for a in 0..sys.n_nu() {
            m.set(a, k, sys.g.get(a, k));
        }
        for q in 0..sys.n_q() {
            m.set(sys.n_nu() + q, k, sys.j.get(k, q));
        }
    }
    m
}

// ---- seeded inputs -----------------------------------------------------

pub use grasp_host::random::{Rng, TILT, random_grasp, unit};

/// The seven-contact PwoF box grasp of the form-closure tests (form closed,
/// rank(G_n) = 6): LP1's seven-contact case. No joints.
pub fn box_seven() -> Box<caps::Grasp> {
    let p = [
        [-1.0, -0.5, 0.2],
        [1.0, 0.5, -0.2],
        [-0.5, -1.0, -0.2],
        [0.5, 1.0, 0.2],
        [0.2, -0.4, -1.0],
        [0.0, 0.0, 1.0],
        [0.2, 0.0, -1.0],
    ];
    let n = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [0.0, 0.0, 1.0],
    ];
    let mut g = Box::new(caps::Grasp::new(Space::Spatial));
    for (p, n) in p.iter().zip(n) {
        g.push_contact(Contact::new(*p, n, ContactModel::PwoF))
            .expect("within capacity");
    }
    g
}

/// Three HF contacts (mu = 0.5) on the equator of a unit sphere, 120 degrees
/// apart, normals to the centre, each moved by a two-joint planar finger
/// (six joints): LP2's three-HF case (n_g = 8 gives 24 face rows).
pub fn three_hf() -> Box<caps::Grasp> {
    let mut g = Box::new(caps::Grasp::new(Space::Spatial));
    for i in 0..3 {
        let a = core::f64::consts::TAU * i as f64 / 3.0 + 0.3;
        let p = [a.cos(), a.sin(), 0.0];
        let mut c = Contact::new(p, [-p[0], -p[1], 0.0], ContactModel::HF);
        c.mu = 0.5;
        g.push_contact(c).expect("within capacity");
        for (k, r) in [2.5, 1.7].into_iter().enumerate() {
            let axis = if k == 0 {
                [0.0, 0.0, 1.0]
            } else {
                [-p[1], p[0], 0.0]
            };
            g.push_joint(Joint::revolute([r * p[0], r * p[1], 0.0], axis, 1 << i))
                .expect("within capacity");
        }
    }
    g
}

/// One benchmark input: a grasp, its cone settings and partial rows.
pub struct Case {
    /// Name used in bench ids and the report.
    pub name: String,
    /// The geometry.
    pub grasp: Box<caps::Grasp>,
    /// Friction cone linearisation.
    pub cone: ConeSettings,
    /// Partial form closure rows (0-based), if any.
    pub rows: Option<Vec<usize>>,
}

/// Names of the cases every stage runs on: two chapter examples, the
/// seven-contact box, three HF contacts, and random grasps at the shipped
/// capacities (16 SF contacts with 32 joints; 16 PwoF contacts for LP1).
pub const CASES: &[&str] = &[
    "example-1-sf-hf",
    "example-3-hyperstatic",
    "box7-pwof",
    "hf3",
    "caps-16sf-32q",
];

/// The case `name`: a built-in fixture, `box7-pwof`, `hf3`,
/// `caps-16sf-32q`, `caps-16pwof`, or `random-{n_c}{hf|sf|pwof}-{n_q}q`
/// (seeded by its shape).
pub fn case(name: &str) -> Case {
    let simple = |grasp| Case {
        name: name.to_string(),
        grasp,
        cone: ConeSettings::DEFAULT,
        rows: None,
    };
    if let Some((base, mu)) = name.split_once("@mu1=") {
        let mut c = case(base);
        c.grasp.contacts_mut()[0].mu = mu.parse().unwrap_or_else(|_| panic!("bad case {name}"));
        c.name = name.to_string();
        return c;
    }
    match name {
        "box7-pwof" => return simple(box_seven()),
        "hf3" => return simple(three_hf()),
        "caps-16sf-32q" => return simple(random_grasp(16, 32, ContactModel::SF, 1632)),
        "caps-16pwof" => return simple(random_grasp(16, 0, ContactModel::PwoF, 16)),
        _ => {}
    }
    if let Some(rest) = name.strip_prefix("random-") {
        let (n_c, n_q, model) = parse_random(rest).unwrap_or_else(|| panic!("bad case {name}"));
        let seed = 1000 * n_c as u64 + n_q as u64;
        return simple(random_grasp(n_c, n_q, model, seed));
    }
    let fx = builtin::fixtures()
        .expect("built-in fixtures parse")
        .into_iter()
        .find(|f| f.name == name)
        .unwrap_or_else(|| panic!("no case {name}"));
    let cone = fx.cone;
    match fx.source {
        Source::Geometry(grasp) => Case {
            name: name.to_string(),
            grasp,
            cone,
            rows: fx.rows.clone(),
        },
        _ => panic!("{name} is given as matrices"),
    }
}

fn parse_random(s: &str) -> Option<(usize, usize, ContactModel)> {
    let (c, q) = s.split_once('-')?;
    let q: usize = q.strip_suffix('q')?.parse().ok()?;
    let digits = c.find(|ch: char| !ch.is_ascii_digit())?;
    let n_c: usize = c[..digits].parse().ok()?;
    let model = match &c[digits..] {
        "hf" => ContactModel::HF,
        "sf" => ContactModel::SF,
        "pwof" => ContactModel::PwoF,
        _ => return None,
    };
    Some((n_c, q, model))
}

/// The name of the random case with `n_c` contacts of `model` and `n_q` joints.
pub fn random_name(n_c: usize, model: ContactModel, n_q: usize) -> String {
    format!("random-{n_c}{}-{n_q}q", model.name().to_lowercase())
}

// ---- the pipeline, stage by stage ------------------------------------------

/// Every buffer of the pipeline, allocated once (boxed: the shipped
/// workspaces are tens to hundreds of kilobytes).
pub struct Workspaces {
    /// G, J and the contact blocks.
    pub sys: Box<caps::System>,
    /// SVDs and null-space bases.
    pub sub: Box<CapsWorkspace>,
    /// rank(G_n) and LP1.
    pub lp1: Box<Lp1Workspace>,
    /// LP2, LP3, contact forces.
    pub force: Box<CapsForceWorkspace>,
    /// G~^T or J~.
    pub complete: Box<Mat<{ caps::MAT }>>,
    /// The full analysis, through the kernel's front door.
    pub analyzer: Box<Analyzer<Shipped>>,
    /// The per-cycle contact-force solve, through the kernel's front door.
    pub solver: Box<ContactForceSolver<Shipped>>,
}

impl Default for Workspaces {
    fn default() -> Self {
        Self::new()
    }
}

impl Workspaces {
    /// Fresh buffers.
    pub fn new() -> Self {
        Self {
            sys: Box::new(caps::System::new()),
            sub: Box::new(CapsWorkspace::new()),
            lp1: Box::new(Lp1Workspace::new()),
            force: Box::new(CapsForceWorkspace::new()),
            complete: Box::new(Mat::new()),
            analyzer: Box::new(Analyzer::new()),
            solver: Box::new(ContactForceSolver::new()),
        }
    }
}

/// The outcome of the full analysis.
#[derive(Debug, Clone, Copy)]
pub struct Analysis {
    /// Ranks, nullities, classes, properties.
    pub subspaces: Subspaces,
    /// rank(G_n) and LP1.
    pub form: FormClosure,
    /// rank(G), LP2, LP3, N(G) ∩ N(J^T).
    pub force: ForceClosure,
}

/// The full analysis the CLI's report runs, from geometry: frames, G, J
/// (selection), the subspaces and classes, the Form Closure Test (rank(G_n),
/// LP1) and the Approximate Force Closure Test (rank(G), LP2, LP3).
pub fn full_analysis(c: &Case, ws: &mut Workspaces) -> Analysis {
    let a = &mut ws.analyzer;
    a.set_config(config(&c.cone)).expect("valid config");
    a.set_form_rows(c.rows.as_deref()).expect("valid rows");
    let r = a.analyze(&c.grasp).expect("analysis");
    Analysis {
        subspaces: r.subspaces,
        form: r.form_closure,
        force: r.force_closure,
    }
}

/// The benches' configuration with the case's cone.
pub fn config(cone: &ConeSettings) -> Config {
    Config {
        tolerances: S,
        cone: *cone,
        lp: LP,
    }
}

/// LP1 (28.36–28.40) on all rows, without the rank test; returns d*.
pub fn lp1(sys: &caps::System, ws: &mut Lp1Workspace) -> f64 {
    closure::lp1(sys, None, Lp1Variant::Standard, &LP, &mut ws.lp)
        .expect("LP1")
        .objective
}

/// LP2's d* (None unless optimal).
pub fn lp2(sys: &caps::System, cone: &ConeSettings, ws: &mut CapsForceWorkspace) -> Option<f64> {
    force::lp2(sys, cone, &LP, ws).expect("LP2").d
}

/// LP3's d* (None unless optimal).
pub fn lp3(sys: &caps::System, ws: &mut CapsForceWorkspace) -> Option<f64> {
    force::lp3(sys, &LP, ws).expect("LP3").d
}

/// The wrench the contact-force benches resist: unit weight along -z.
pub const WEIGHT: [f64; 6] = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0];

/// Loads `sys` into the solver (the geometry step of a controller, done
/// once), with the case's cone.
pub fn load_solver(
    sys: &caps::System,
    cone: &ConeSettings,
    solver: &mut ContactForceSolver<Shipped>,
) {
    solver.set_config(config(cone)).expect("valid config");
    solver.load_system(sys).expect("system fits");
}

/// One controller cycle: the contact forces resisting [`WEIGHT`] with budget
/// `n_c` on the loaded system; returns the margin.
pub fn contact_forces(solver: &mut ContactForceSolver<Shipped>) -> Option<f64> {
    let (n_nu, n_c) = (solver.system().n_nu(), solver.system().n_c());
    solver
        .resist(&WEIGHT[..n_nu], n_c as f64)
        .expect("contact forces")
        .margin
}

/// One cold least-grip solve of [`WEIGHT`] (the warm start off) on the
/// loaded system; returns the grip.
pub fn grip_cold(solver: &mut ContactForceSolver<Shipped>) -> Option<f64> {
    let n_nu = solver.system().n_nu();
    solver.set_warm_start(false);
    solver
        .forces(
            &WEIGHT[..n_nu],
            &grasp_kernel::controller::ForceRequest::GRIP,
        )
        .expect("contact forces")
        .grip
}

/// Cycle `k` of a controller holding a unit weight whose direction turns by
/// 1 degree per cycle (about x, from -z), warm-started from cycle `k - 1`;
/// returns the grip.
pub fn grip_warm(solver: &mut ContactForceSolver<Shipped>, k: usize) -> Option<f64> {
    let th = (k as f64).to_radians();
    let g = [0.0, th.sin(), -th.cos(), 0.0, 0.0, 0.0];
    let n_nu = solver.system().n_nu();
    solver.set_warm_start(true);
    solver
        .forces(&g[..n_nu], &grasp_kernel::controller::ForceRequest::GRIP)
        .expect("contact forces")
        .grip
}

// ---- microlp on the same programs ------------------------------------------

/// microlp at its tightest feasibility tolerance (1e-10; its default 1e-7
/// leaves its d* only that good, see `kernel/tests/form_closure.rs`).
fn microlp_options() -> microlp::SolveOptions {
    let mut opts = microlp::SolveOptions::default();
    opts.tolerances.feasibility = 1e-10;
    opts
}

/// LP1 (28.36–28.40) exactly as printed, in lambda (free) and d, built and
/// solved by microlp; returns d* (the formulation of
/// `kernel/tests/form_closure.rs`).
pub fn microlp_lp1(sys: &caps::System) -> f64 {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let nc = sys.n_c();
    let g = |a: usize, i: usize| sys.g.get(a, sys.blocks()[i].offset);
    let mut pb = Problem::new(OptimizationDirection::Maximize);
    let lam: Vec<_> = (0..nc)
        .map(|_| pb.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    let d = pb.add_var(1.0, (0.0, f64::INFINITY)); // (28.39)
    for a in 0..sys.n_nu() {
        let terms: Vec<_> = (0..nc).map(|i| (lam[i], g(a, i))).collect();
        pb.add_constraint(terms.as_slice(), ComparisonOp::Eq, 0.0); // (28.37)
    }
    for &l in &lam {
        pb.add_constraint([(l, 1.0), (d, -1.0)], ComparisonOp::Ge, 0.0); // (28.38)
    }
    let ones: Vec<_> = lam.iter().map(|&l| (l, 1.0)).collect();
    pb.add_constraint(ones.as_slice(), ComparisonOp::Le, nc as f64); // (28.40)
    pb.solve_with(microlp_options())
        .expect("LP1 is feasible and bounded")
        .solution()
        .map_or(f64::NAN, |s| s.objective())
}

/// The composite face matrix F (28.45) of `sys`, rows of length l, built
/// once outside the timed region of the microlp peer (the kernel's LP2 builds
/// its faces inside; giving microlp them for free favours the peer).
pub fn face_rows(sys: &caps::System, cone: &ConeSettings) -> Vec<Vec<f64>> {
    let mut f = Box::new(Mat::<{ 8 * caps::MAT }>::new());
    cone::friction_constraints(sys, cone, &mut f).expect("faces");
    (0..f.rows()).map(|r| f.row(r).to_vec()).collect()
}

/// LP2 exactly as printed (the formulation of
/// `kernel/tests/force_closure.rs`), built from G and the face rows `f` and
/// solved by microlp; returns d*.
pub fn microlp_lp2(sys: &caps::System, f: &[Vec<f64>]) -> f64 {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let mut p = Problem::new(OptimizationDirection::Maximize);
    let lam: Vec<_> = (0..sys.l())
        .map(|_| p.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY)))
        .collect();
    let d = p.add_var(1.0, (0.0, f64::INFINITY));
    for a in 0..sys.n_nu() {
        let terms: Vec<_> = (0..sys.l()).map(|k| (lam[k], sys.g.get(a, k))).collect();
        p.add_constraint(&terms, ComparisonOp::Eq, 0.0);
    }
    for row in f {
        let mut terms: Vec<_> = lam
            .iter()
            .zip(row)
            .filter(|(_, v)| **v != 0.0)
            .map(|(&l, &v)| (l, v))
            .collect();
        terms.push((d, -1.0));
        p.add_constraint(&terms, ComparisonOp::Ge, 0.0);
    }
    let e: Vec<_> = sys.blocks().iter().map(|b| (lam[b.offset], 1.0)).collect();
    p.add_constraint(&e, ComparisonOp::Le, sys.n_c() as f64);
    match p.solve_with(microlp_options()) {
        Ok(microlp::SolveOutcome::Solution(s)) => s.objective(),
        _ => f64::NAN,
    }
}

/// The scaling sweep: contact counts 2..=16 (the capacity).
pub const SCALING_CONTACTS: core::ops::RangeInclusive<usize> = 2..=caps::CONTACTS;
/// The scaling sweep: joint counts (8 HF contacts, the joints dealt round-robin).
pub const SCALING_JOINTS: &[usize] = &[1, 2, 4, 8, 12, 16, 24, 32];
/// Contacts of the joint sweep.
pub const SCALING_JOINTS_CONTACTS: usize = 8;
/// Joints per contact in the contact sweep (2 n_c joints: two per finger).
pub const SCALING_JOINTS_PER_CONTACT: usize = 2;
