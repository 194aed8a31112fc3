//! `grasp forces`: the contact forces and joint loads holding a fixture's
//! object against an external wrench, from
//! [`grasp_kernel::ContactForceSolver::forces`]: the least grip (default)
//! or the margin objective, with a safety factor on friction, force limits
//! and joint-torque limits. The JSON object `forces` of docs/report.md.

use grasp_kernel::caps::Shipped;
use grasp_kernel::controller::{Blocking, ContactLimits, ForceRequest, Objective, TorqueBound};
use grasp_kernel::{ContactForceSolver, Resist, Settings};
use serde_json::{Value, json};

use crate::fixture::{Fixture, FixtureError};
use crate::report::Report;

/// What `grasp forces` was asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcesArgs {
    /// The external wrench g (n_nu values).
    pub wrench: Vec<f64>,
    /// "grip" or "margin".
    pub objective: String,
    /// The safety factor s >= 1.
    pub safety: f64,
    /// Lower bound on every normal force.
    pub f_min: Option<f64>,
    /// Upper bound on every normal force.
    pub f_max: Option<f64>,
    /// Joint-torque limits: one value for every joint, or n_q values.
    pub tau_max: Option<Vec<f64>>,
    /// Normal-force budget of the margin objective.
    pub budget: Option<f64>,
}

/// One solve's answer, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcesReport {
    /// "grip" or "margin".
    pub objective: &'static str,
    /// The wrench g.
    pub wrench: Vec<f64>,
    /// The safety factor.
    pub safety: f64,
    /// The budget (margin objective).
    pub budget: Option<f64>,
    /// The status.
    pub status: Resist,
    /// lambda (l).
    pub lambda: Vec<f64>,
    /// tau = J^T lambda (n_q).
    pub tau: Vec<f64>,
    /// Sum of the normal forces, when the LP had a verified optimum.
    pub grip: Option<f64>,
    /// d* of the margin objective.
    pub margin: Option<f64>,
    /// Per contact: |lambda_t| / (mu lambda_n) on the exact cone.
    pub friction_use: Vec<Option<f64>>,
    /// Per contact: the limits at their bounds.
    pub contact_limits: Vec<ContactLimits>,
    /// Per joint: the torque limit met.
    pub joint_limits: Vec<Option<TorqueBound>>,
    /// When cannot resist: the families of limits violated.
    pub reason: Option<Blocking>,
}

/// Parses a comma-separated list of numbers for `key` (`--wrench`,
/// `--tau-max`).
pub fn parse_list(file: &str, key: &str, text: &str) -> Result<Vec<f64>, FixtureError> {
    text.split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| usage(file, key, format!("`{text}`: {e}")))
}

/// A command-line error about `key`.
pub fn usage(file: &str, key: &str, message: String) -> FixtureError {
    FixtureError {
        file: file.into(),
        key: key.into(),
        line: None,
        message,
    }
}

/// Solves for the contact forces of `args` on the system of `report`
/// (the fixture's cone and the default tolerances).
pub fn solve(
    report: &Report,
    fx: &Fixture,
    args: &ForcesArgs,
    settings: &Settings,
) -> Result<ForcesReport, FixtureError> {
    let s = &report.system;
    let (n_c, n_q) = (s.n_c(), s.n_q());
    let bad = |key: &str, m: String| usage(&fx.file, key, m);
    if args.wrench.len() != fx.space.n_nu() {
        return Err(bad(
            "--wrench",
            format!(
                "{} values given, n_nu = {}",
                args.wrench.len(),
                fx.space.n_nu()
            ),
        ));
    }
    let objective = match (args.objective.as_str(), args.budget) {
        ("grip", None) => Objective::Grip,
        ("grip", Some(_)) => {
            return Err(bad("--budget", "applies to --objective margin only".into()));
        }
        ("margin", b) => {
            let norm = args.wrench.iter().map(|x| x * x).sum::<f64>().sqrt();
            Objective::Margin {
                budget: b.unwrap_or(n_c as f64 * norm.max(1.0)),
            }
        }
        (o, _) => return Err(bad("--objective", format!("`{o}`: grip or margin"))),
    };
    let f_min = args.f_min.map(|v| vec![v; n_c]).unwrap_or_default();
    let f_max = args.f_max.map(|v| vec![v; n_c]).unwrap_or_default();
    let tau_max = match args.tau_max.as_deref() {
        None => vec![],
        Some([t]) => vec![*t; n_q],
        Some(t) if t.len() == n_q => t.to_vec(),
        Some(t) => {
            return Err(bad(
                "--tau-max",
                format!("{} values given: one, or n_q = {n_q}", t.len()),
            ));
        }
    };
    let mut solver: Box<ContactForceSolver<Shipped>> = Box::new(ContactForceSolver::new());
    let config = grasp_kernel::Config {
        tolerances: *settings,
        cone: fx.cone,
        lp: grasp_kernel::SimplexSettings::DEFAULT,
    };
    let err = |e: grasp_kernel::Error| fx.kernel_error(&e);
    solver.set_config(config).map_err(err)?;
    solver.load_system(s.as_ref()).map_err(err)?;
    let request = ForceRequest {
        objective,
        safety: args.safety,
        f_min: &f_min,
        f_max: &f_max,
        tau_max: &tau_max,
    };
    let f = solver
        .forces(&args.wrench, &request)
        .map_err(|e| bad(option_of(&e), e.to_string()))?;
    Ok(ForcesReport {
        objective: objective.name(),
        wrench: args.wrench.clone(),
        safety: args.safety,
        budget: match objective {
            Objective::Margin { budget } => Some(budget),
            Objective::Grip => None,
        },
        status: f.status,
        lambda: f.lambda().to_vec(),
        tau: f.tau().to_vec(),
        grip: f.grip,
        margin: f.margin,
        friction_use: f.friction_use().to_vec(),
        contact_limits: f.contact_limits().to_vec(),
        joint_limits: f.joint_limits().to_vec(),
        reason: f.reason,
    })
}

/// `grasp forces FILE ...`: loads the fixture (its warnings on stderr),
/// runs the analysis and the solve, and returns the text to print (the
/// report's JSON with the key `forces` when `json`).
pub fn run(
    file: &std::path::Path,
    args: &ForcesArgs,
    json: bool,
    settings: &Settings,
) -> Result<String, FixtureError> {
    let fx = Fixture::load(file)?;
    for w in &fx.warnings {
        eprintln!("warning: {w}");
    }
    let mut report = crate::pipeline::analyze(&fx, settings)?;
    let f = solve(&report, &fx, args, settings)?;
    Ok(if json {
        report.forces = Some(f);
        format!("{}\n", report.to_json(false))
    } else {
        format!("{}: {}", fx.name, f.to_text())
    })
}

/// The command-line option a kernel error of the solve is about.
fn option_of(e: &grasp_kernel::Error) -> &'static str {
    use grasp_kernel::Error;
    match e {
        Error::BadLimit { name: "f_min", .. } => "--fmin",
        Error::BadLimit { name: "f_max", .. } => "--fmax",
        Error::BadLimit {
            name: "tau_max", ..
        } => "--tau-max",
        Error::BadLimit { name: "safety", .. } => "--safety",
        Error::BadArgument { name: "budget" } => "--budget",
        _ => "--wrench",
    }
}

impl ForcesReport {
    /// The active limits: (limit, 1-based contact or joint, bound side).
    fn active(&self) -> Vec<(&'static str, usize, Option<&'static str>)> {
        let mut out = Vec::new();
        for (i, c) in self.contact_limits.iter().enumerate() {
            for (on, name) in [
                (c.friction, "friction"),
                (c.f_min, "f_min"),
                (c.f_max, "f_max"),
            ] {
                if on {
                    out.push((name, i + 1, None));
                }
            }
        }
        for (j, b) in self.joint_limits.iter().enumerate() {
            if let Some(b) = b {
                let side = match b {
                    TorqueBound::Lower => "lower",
                    TorqueBound::Upper => "upper",
                };
                out.push(("tau_max", j + 1, Some(side)));
            }
        }
        out
    }

    /// The reason's families of limits, in a fixed order.
    fn reasons(&self) -> Option<Vec<&'static str>> {
        match self.status {
            Resist::CannotResist => {
                let b = self.reason.unwrap_or_default();
                Some(
                    [
                        (b.equilibrium, "equilibrium"),
                        (b.friction, "friction"),
                        (b.force_limits, "force_limits"),
                        (b.torque_limits, "torque_limits"),
                        (b.budget, "budget"),
                    ]
                    .into_iter()
                    .filter_map(|(on, name)| on.then_some(name))
                    .collect(),
                )
            }
            Resist::Solver(_) => Some(vec!["solver"]),
            Resist::Inaccurate => Some(vec!["inaccurate"]),
            Resist::Resisted => None,
        }
    }

    /// The JSON object `forces` (docs/report.md).
    pub fn to_json(&self) -> Value {
        let active: Vec<Value> = self
            .active()
            .into_iter()
            .map(|(limit, index, side)| match side {
                Some(s) => json!({ "limit": limit, "index": index, "bound": s }),
                None => json!({ "limit": limit, "index": index }),
            })
            .collect();
        let mut v = json!({
            "objective": self.objective,
            "status": self.status.key(),
            "g": self.wrench,
            "safety": self.safety,
            "budget": self.budget,
            "lambda": self.lambda,
            "tau": self.tau,
            "grip": self.grip,
            "margin": self.margin,
            "friction_use": self.friction_use,
            "active": active,
        });
        if let (Some(r), Some(obj)) = (self.reasons(), v.as_object_mut()) {
            obj.insert("reason".into(), json!(r));
        }
        v
    }

    /// Readable text.
    pub fn to_text(&self) -> String {
        let num = |x: Option<f64>| x.map_or("none".into(), |v| format!("{v:.6}"));
        let mut out = format!(
            "external wrench g = {:?}, objective {}, safety factor {}{}\n  {}",
            self.wrench,
            self.objective,
            self.safety,
            self.budget
                .map_or(String::new(), |b| format!(", normal-force budget {b}")),
            crate::report::resist_name(self.status),
        );
        out.push_str(&format!(" (grip = sum of normal forces {}", num(self.grip)));
        if self.objective == "margin" {
            out.push_str(&format!(", margin d* = {}", num(self.margin)));
        }
        out.push_str(")\n");
        if let Some(r) = self.reasons() {
            out.push_str(&format!("  blocked by: {}\n", r.join(", ")));
        }
        out.push_str(&format!(
            "  lambda = {:?}\n  tau = J^T lambda = {:?}\n",
            crate::report::round(&self.lambda),
            crate::report::round(&self.tau)
        ));
        let uses: Vec<String> = self
            .friction_use
            .iter()
            .enumerate()
            .map(|(i, u)| format!("contact {} {}", i + 1, num(*u)))
            .collect();
        out.push_str(&format!(
            "  friction use |f_t| / (mu f_n): {}\n",
            uses.join(", ")
        ));
        let active: Vec<String> = self
            .active()
            .into_iter()
            .map(|(limit, i, side)| match side {
                Some(s) => format!("{limit} ({s}) at joint {i}"),
                None => format!("{limit} at contact {i}"),
            })
            .collect();
        out.push_str(&format!(
            "  limits at their bounds: {}\n",
            if active.is_empty() {
                "none".into()
            } else {
                active.join(", ")
            }
        ));
        out
    }
}
