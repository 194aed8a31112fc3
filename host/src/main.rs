//! `grasp`: analyze a fixture, find the contact forces holding it, validate the chapter's examples, sweep a
//! parameter, draw a grasp.

use std::fmt::Display;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use grasp_host::fixture::{Fixture, FixtureError};
use grasp_host::forces::{self, ForcesArgs};
use grasp_host::{builtin, draw, pipeline, sweep, validate};
use grasp_kernel::Settings;

#[derive(Parser)]
#[command(
    name = "grasp",
    version,
    about = "Grasp analysis after the Handbook of Robotics, ch. 28"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Full report for one fixture.
    Analyze(AnalyzeArgs),
    /// The contact forces and joint loads holding the object against an
    /// external wrench: the least grip (default) or the forces deepest
    /// inside the friction cones for a budget, with a safety factor on
    /// friction and optional force and joint-torque limits.
    Forces(ForcesCli),
    /// Re-run the analysis while one value varies (e.g. --set contact.1.mu
    /// reproduces Fig. 28.13): one CSV row per step on stdout or in --csv.
    Sweep(SweepArgs),
    /// A Markdown table of the grasp-quality measures of every fixture.
    Quality {
        /// Directory of fixtures; default: the chapter fixtures built into the binary.
        dir: Option<PathBuf>,
    },
    /// Draw the grasp as SVG: object origin, contacts, normals, friction
    /// cones, joint axes (three orthographic views, planar: one).
    Draw {
        /// Fixture file (TOML).
        file: PathBuf,
        /// Write the SVG here.
        #[arg(long)]
        svg: PathBuf,
    },
    /// Check every fixture with an `[expect]` table against its published values.
    Validate(ValidateArgs),
}

/// The arguments of `grasp analyze`.
#[derive(Args)]
struct AnalyzeArgs {
    /// Fixture file (TOML).
    file: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Also print orthonormal bases of N(J), N(G^T), N(G), N(J^T), N(G) ∩ N(J^T).
    #[arg(long)]
    bases: bool,
    /// External wrench g on the object, n_nu comma-separated values in the
    /// order (fx, fy, fz, mx, my, mz) (planar: fx, fy, mz): also print the
    /// contact forces lambda (G lambda = -g, deepest inside the cones) and
    /// the joint loads tau = J^T lambda.
    #[arg(long, allow_hyphen_values = true)]
    wrench: Option<String>,
    /// Bound on the sum of the normal contact forces for --wrench
    /// (default n_c * max(1, |g|)).
    #[arg(long)]
    budget: Option<f64>,
    /// Run the single-precision (f32) kernel, with its own tolerances
    /// (grasp_kernel::Config::F32): the same report, values printed as
    /// computed, and the decisions within the verdict band of their
    /// threshold flagged as marginal.
    #[arg(long)]
    f32: bool,
}

/// The arguments of `grasp forces`.
#[derive(Args)]
struct ForcesCli {
    /// Fixture file (TOML).
    file: PathBuf,
    /// External wrench g on the object, n_nu comma-separated values in the
    /// order (fx, fy, fz, mx, my, mz) (planar: fx, fy, mz).
    #[arg(long, allow_hyphen_values = true)]
    wrench: String,
    /// grip: the least sum of normal forces; margin: deepest inside the
    /// cones with the normal forces summing to at most --budget.
    #[arg(long, default_value = "grip", value_parser = ["grip", "margin"])]
    objective: String,
    /// Safety factor s >= 1: every mu (and b upsilon) is divided by s.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    safety: f64,
    /// Lower bound on every normal force (default 0 for grip).
    #[arg(long, allow_hyphen_values = true)]
    fmin: Option<f64>,
    /// Upper bound on every normal force.
    #[arg(long, allow_hyphen_values = true)]
    fmax: Option<f64>,
    /// Joint-load limits |(J^T lambda)_j| <= T: one value for every
    /// joint, or n_q comma-separated values.
    #[arg(long, allow_hyphen_values = true)]
    tau_max: Option<String>,
    /// Bound on the sum of the normal forces, margin objective only
    /// (default n_c * max(1, |g|)).
    #[arg(long, allow_hyphen_values = true)]
    budget: Option<f64>,
    /// Print the report as one JSON object (with the key `forces`)
    /// instead of text.
    #[arg(long)]
    json: bool,
}

/// The arguments of `grasp sweep`.
#[derive(Args)]
struct SweepArgs {
    /// Fixture file (TOML).
    file: PathBuf,
    /// What varies: contact.N.mu, contact.N.torsion, cone.generators,
    /// cone.characteristic_length. May be repeated: every key given is set
    /// to the same value at each step (e.g. every contact's mu at once).
    #[arg(long, required = true)]
    set: Vec<String>,
    /// First value.
    #[arg(long, allow_hyphen_values = true)]
    from: f64,
    /// Last value.
    #[arg(long, allow_hyphen_values = true)]
    to: f64,
    /// Number of values, both ends included.
    #[arg(long)]
    steps: usize,
    /// Write the CSV here instead of stdout.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also write an SVG plot of d* against the value.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// A quality measure to add to the CSV and the plot (repeatable):
    /// sigma_min_G, isotropy_G, ellipsoid_volume, sigma_min_HO,
    /// uniformity_HO, epsilon_l1, epsilon_linf, gws_volume.
    #[arg(long)]
    measure: Vec<String>,
}

/// The arguments of `grasp validate`.
#[derive(Args)]
struct ValidateArgs {
    /// Directory of fixtures; default: the chapter fixtures built into the binary.
    dir: Option<PathBuf>,
    /// Print a one-row-per-fixture Markdown summary instead of every check.
    #[arg(long)]
    markdown: bool,
}

fn load_dir(dir: &Path) -> Result<Vec<Fixture>, FixtureError> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| FixtureError {
            file: dir.display().to_string(),
            key: String::new(),
            line: None,
            message: e.to_string(),
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths.iter().map(|p| Fixture::load(p)).collect()
}

/// Prints each warning on stderr.
fn warn(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}

fn run(cli: Cli) -> Result<ExitCode, FixtureError> {
    let settings = Settings::DEFAULT;
    match cli.command {
        Command::Analyze(a) => analyze(a, &settings),
        Command::Forces(f) => forces_cmd(f, &settings),
        Command::Sweep(w) => sweep_cmd(w, &settings),
        Command::Quality { dir } => {
            let fixtures = match dir {
                Some(d) => load_dir(&d)?,
                None => builtin::fixtures()?,
            };
            emit(grasp_host::measures::markdown(&fixtures, &settings)?);
            Ok(ExitCode::SUCCESS)
        }
        Command::Draw { file, svg } => {
            let fx = Fixture::load(&file)?;
            warn(&fx.warnings);
            let picture = draw::svg(&fx, &settings)?;
            std::fs::write(&svg, picture).map_err(|e| FixtureError {
                file: file.display().to_string(),
                key: "--svg".into(),
                line: None,
                message: format!("{}: {e}", svg.display()),
            })?;
            Ok(ExitCode::SUCCESS)
        }
        Command::Validate(v) => validate_cmd(v, &settings),
    }
}

/// `grasp analyze`.
fn analyze(a: AnalyzeArgs, settings: &Settings) -> Result<ExitCode, FixtureError> {
    let AnalyzeArgs {
        file,
        json,
        bases,
        wrench,
        budget,
        f32,
    } = a;
    let fx = Fixture::load(&file)?;
    warn(&fx.warnings);
    let mut report = if f32 {
        pipeline::analyze_in::<f32>(&fx, settings)?
    } else {
        pipeline::analyze(&fx, settings)?
    };
    if let Some(w) = wrench {
        let name = file.display().to_string();
        let g = forces::parse_list(&name, "--wrench", &w)?;
        if g.len() != fx.space.n_nu() {
            return Err(forces::usage(
                &name,
                "--wrench",
                format!("{} values given, n_nu = {}", g.len(), fx.space.n_nu()),
            ));
        }
        if f32 {
            pipeline::resist_in::<f32>(&mut report, &fx, &g, budget, settings)?;
        } else {
            pipeline::resist(&mut report, &fx, &g, budget, settings)?;
        }
    }
    if json {
        emit(format_args!("{}\n", report.to_json(bases)));
    } else {
        emit(report.to_text(bases));
    }
    Ok(ExitCode::SUCCESS)
}

/// `grasp forces`.
fn forces_cmd(f: ForcesCli, settings: &Settings) -> Result<ExitCode, FixtureError> {
    let name = f.file.display().to_string();
    let args = ForcesArgs {
        wrench: forces::parse_list(&name, "--wrench", &f.wrench)?,
        objective: f.objective,
        safety: f.safety,
        f_min: f.fmin,
        f_max: f.fmax,
        tau_max: f
            .tau_max
            .map(|t| forces::parse_list(&name, "--tau-max", &t))
            .transpose()?,
        budget: f.budget,
    };
    emit(forces::run(&f.file, &args, f.json, settings)?);
    Ok(ExitCode::SUCCESS)
}

/// `grasp sweep`.
fn sweep_cmd(w: SweepArgs, settings: &Settings) -> Result<ExitCode, FixtureError> {
    let fx = Fixture::load(&w.file)?;
    warn(&fx.warnings);
    let bad = |key: &str, m: String| FixtureError {
        file: w.file.display().to_string(),
        key: key.into(),
        line: None,
        message: m,
    };
    let keys = w
        .set
        .iter()
        .map(|s| sweep::Key::parse(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|m| bad("--set", m))?;
    warn(&sweep::ineffective(&fx, &keys));
    if !(w.from.is_finite() && w.to.is_finite()) || w.steps == 0 {
        return Err(bad(
            "--steps",
            "need finite --from/--to and --steps >= 1".into(),
        ));
    }
    let measures = grasp_host::measures::indices(&w.measure).map_err(|m| bad("--measure", m))?;
    let rows = sweep::run(&fx, &keys, &sweep::values(w.from, w.to, w.steps), settings)?;
    let text = sweep::csv(&rows, &measures);
    let write = |p: &Path, s: &str| {
        std::fs::write(p, s).map_err(|e| bad("", format!("{}: {e}", p.display())))
    };
    match &w.csv {
        Some(p) => write(p, &text)?,
        None => emit(text),
    }
    if let Some(p) = &w.svg {
        let set = w.set.join(", ");
        let title = format!("{}: d* vs {set}", fx.name);
        let marks = grasp_host::threshold::sweep_thresholds(&fx, &keys, &rows, settings)?;
        let plot =
            sweep::svg(&rows, &set, &title, &measures, &marks).map_err(|m| bad("--svg", m))?;
        write(p, &plot)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `grasp validate`: exit 0 when every check passes, 1 when one fails, 2
/// when nothing was checked.
fn validate_cmd(v: ValidateArgs, settings: &Settings) -> Result<ExitCode, FixtureError> {
    let fixtures = match v.dir {
        Some(d) => load_dir(&d)?,
        None => builtin::fixtures()?,
    };
    let mut all = Vec::new();
    for fx in fixtures.iter().filter(|f| f.expect.is_some()) {
        let report = pipeline::analyze(fx, settings)?;
        all.extend(validate::checks(fx, &report));
    }
    if v.markdown {
        emit(validate::markdown(&all));
    } else {
        emit(validate::table(&all));
    }
    let bad = all.iter().filter(|c| !c.ok).count();
    let n_fx = fixtures.iter().filter(|f| f.expect.is_some()).count();
    let skipped: Vec<&str> = fixtures
        .iter()
        .filter(|f| f.expect.is_none())
        .map(|f| f.file.as_str())
        .collect();
    let skip_note = if skipped.is_empty() {
        String::new()
    } else {
        format!(
            "; {} skipped (no [expect] table): {}",
            skipped.len(),
            skipped.join(", ")
        )
    };
    emit(format_args!(
        "\n{} fixtures, {} checks: {} passed, {} failed{skip_note}\n",
        n_fx,
        all.len(),
        all.len() - bad,
        bad
    ));
    if all.is_empty() {
        eprintln!(
            "error: nothing was checked: {} fixtures, none with an [expect] value{skip_note}",
            fixtures.len()
        );
        return Ok(ExitCode::from(2));
    }
    Ok(if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// Writes to standard output. A reader that closed the pipe early (`grasp
/// analyze ... | head`) ends the output quietly instead of a panic; any
/// other write error is reported on standard error.
fn emit(text: impl Display) {
    let mut out = io::stdout().lock();
    if let Err(e) = write!(out, "{text}").and_then(|()| out.flush())
        && e.kind() != io::ErrorKind::BrokenPipe
    {
        eprintln!("error: writing the output: {e}");
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
