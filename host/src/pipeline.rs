//! Runs the kernel on a fixture through its front door: one
//! [`Analyzer`] for the full analysis, one [`ContactForceSolver`] for an
//! external wrench. The results go into a [`Report`], which only renders.

use grasp_kernel::caps::Shipped;
use grasp_kernel::{
    Analysis, Analyzer, Config, ContactForceSolver, Mat, Matrices, Real, Settings, Space, caps,
};

use crate::fixture::{Fixture, FixtureError, Source};
use crate::report::{Report, WrenchReport, columns};

/// The kernel's configuration for a fixture in the scalar `R`: the given
/// tolerances for `f64` (the host's settings), the scalar's own defaults
/// otherwise ([`Real::CONFIG`]: `Config::F32`), the fixture's cone, the
/// scalar's simplex defaults.
pub fn config<R: Real>(fx: &Fixture, settings: &Settings) -> Config {
    let tolerances = if R::NAME == "f64" {
        *settings
    } else {
        R::CONFIG.tolerances
    };
    Config {
        tolerances,
        cone: fx.cone,
        lp: R::CONFIG.lp,
    }
}

/// A fixture's f64 values rounded to the scalar `R` (exact for `f64`).
fn to_r<R: Real>(v: &[f64]) -> Vec<R> {
    v.iter().map(|&x| R::from_f64(x)).collect()
}

/// Loads `fx` into `analyzer` (its inputs rounded to the analyzer's scalar)
/// and runs the full analysis.
pub fn run<R: Real>(
    fx: &Fixture,
    settings: &Settings,
    analyzer: &mut Analyzer<Shipped, R>,
) -> Result<Analysis, FixtureError> {
    let err = |e: grasp_kernel::Error| fx.kernel_error(&e);
    analyzer
        .set_config(config::<R>(fx, settings))
        .map_err(err)?;
    analyzer.set_form_rows(fx.rows.as_deref()).map_err(err)?;
    analyzer.set_exact(true);
    match &fx.source {
        Source::Geometry(g) => {
            let g = g.convert::<R>().map_err(err)?;
            analyzer.analyze(&g).copied()
        }
        Source::Matrices { g, j, contacts } => {
            let (g, j): (Vec<Vec<R>>, Vec<Vec<R>>) = (
                g.iter().map(|r| to_r(r)).collect(),
                j.iter().map(|r| to_r(r)).collect(),
            );
            let gr: Vec<&[R]> = g.iter().map(|r| r.as_slice()).collect();
            let jr: Vec<&[R]> = j.iter().map(|r| r.as_slice()).collect();
            let contacts: Vec<_> = contacts
                .iter()
                .map(|&(m, mu, t)| (m, R::from_f64(mu), R::from_f64(t)))
                .collect();
            let m = Matrices {
                space: fx.space,
                g: &gr,
                j: &jr,
                contacts: &contacts,
            };
            analyzer.analyze_matrices(&m).copied()
        }
    }
    .map_err(err)
}

/// Complete G~^T and J~ of a geometry fixture (28.14).
type Complete = (Box<Mat<{ caps::MAT }>>, Box<Mat<{ caps::MAT }>>);

fn complete(fx: &Fixture, settings: &Settings) -> Result<Option<Complete>, FixtureError> {
    match &fx.source {
        Source::Geometry(g) => {
            let mut gt = Box::new(Mat::new());
            let mut jt = Box::new(Mat::new());
            g.complete_grasp_matrix_t(settings, &mut gt)
                .map_err(|e| fx.kernel_error(&e))?;
            g.complete_hand_jacobian(settings, &mut jt)
                .map_err(|e| fx.kernel_error(&e))?;
            Ok(Some((gt, jt)))
        }
        Source::Matrices { .. } => Ok(None),
    }
}

/// Runs every analysis the kernel offers on `fx` (`grasp analyze`).
pub fn analyze(fx: &Fixture, settings: &Settings) -> Result<Report, FixtureError> {
    analyze_in::<f64>(fx, settings)
}

/// [`analyze`] with the kernel in the scalar `R` (`grasp analyze --f32`:
/// `f32`, with its own defaults). The report is the same: the kernel's
/// values widened to `f64` exactly (as computed); the complete matrices and
/// the quality measures (`f64`-only parts of the kernel) are computed in
/// `f64` from the fixture and from the system the kernel built.
pub fn analyze_in<R: Real>(fx: &Fixture, settings: &Settings) -> Result<Report, FixtureError> {
    let mut analyzer: Box<Analyzer<Shipped, R>> = Box::new(Analyzer::new());
    let analysis = run(fx, settings, &mut analyzer)?;
    let complete = complete(fx, settings)?;
    let mut system = Box::new(caps::System::new());
    system
        .copy_from(analyzer.system())
        .map_err(|e| fx.kernel_error(&e))?;
    let defaulted_tangents = system
        .blocks()
        .iter()
        .enumerate()
        .filter(|(_, b)| b.tangent_defaulted && fx.space == Space::Spatial && b.len > 1)
        .map(|(i, _)| i + 1)
        .collect();
    let measures = crate::measures::Measures::compute(
        &system,
        &analysis.subspaces.rank,
        &fx.cone,
        fx.stiffness.as_ref(),
        settings,
    )
    .map_err(|e| fx.kernel_error(&e))?;
    let ws = analyzer.bases();
    let bases = vec![
        ("J", columns(ws.null_j())),
        ("GT", columns(ws.null_gt())),
        ("G", columns(ws.null_g())),
        ("JT", columns(ws.null_jt())),
        ("G_JT", columns(ws.null_g_jt())),
    ];
    Ok(Report {
        scalar: R::NAME,
        measures,
        form: analysis.form_closure,
        rows: fx.rows.as_ref().map(|r| r.iter().map(|k| k + 1).collect()),
        force: analysis.force_closure,
        exact: analysis.exact,
        wrench: None,
        forces: None,
        warnings: fx.warnings.clone(),
        subspaces: analysis.subspaces,
        bases,
        name: fx.name.clone(),
        space: fx.space,
        system,
        complete,
        defaulted_tangents,
    })
}

/// Solves for the contact forces and joint loads resisting `wrench` (n_nu
/// values, (f, m)) with the sum of normal forces at most `budget` (default
/// n_c max(1, |g|)), on the system of `report`.
pub fn resist(
    report: &mut Report,
    fx: &Fixture,
    wrench: &[f64],
    budget: Option<f64>,
    settings: &Settings,
) -> Result<(), FixtureError> {
    resist_in::<f64>(report, fx, wrench, budget, settings)
}

/// [`resist`] with the solver in the scalar `R` (the report's system, which
/// for `R = f32` holds f32 values exactly, rounded back to `R`).
pub fn resist_in<R: Real>(
    report: &mut Report,
    fx: &Fixture,
    wrench: &[f64],
    budget: Option<f64>,
    settings: &Settings,
) -> Result<(), FixtureError> {
    let s = &report.system;
    let norm = wrench.iter().map(|x| x * x).sum::<f64>().sqrt();
    let budget = budget.unwrap_or(s.n_c() as f64 * norm.max(1.0));
    let err = |e: grasp_kernel::Error| FixtureError {
        file: fx.file.clone(),
        key: "--wrench".into(),
        line: None,
        message: e.to_string(),
    };
    let mut solver: Box<ContactForceSolver<Shipped, R>> = Box::new(ContactForceSolver::new());
    solver
        .set_config(config::<R>(fx, settings))
        .map_err(|e| fx.kernel_error(&e))?;
    let mut sys: Box<grasp_kernel::System<{ caps::CONTACTS }, { caps::MAT }, R>> =
        Box::new(grasp_kernel::System::new());
    sys.copy_from(s.as_ref()).map_err(|e| fx.kernel_error(&e))?;
    solver
        .load_system(sys.as_ref())
        .map_err(|e| fx.kernel_error(&e))?;
    let f = solver.resist(&to_r::<R>(wrench), budget).map_err(err)?;
    report.wrench = Some(WrenchReport {
        wrench: wrench.to_vec(),
        budget,
        status: f.status,
        margin: f.margin,
        lambda: f.lambda().iter().map(|x| x.to_f64()).collect(),
        tau: f.tau().iter().map(|x| x.to_f64()).collect(),
    });
    Ok(())
}
