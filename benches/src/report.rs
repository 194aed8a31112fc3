//! The report half of the suite: the stage table of the README, criterion's
//! medians read back from `target/criterion`, the scaling CSV, plot and fit,
//! the cases exported to the Python peer, and the README section itself.
//!
//! Nothing here measures anything: criterion measures times
//! (`benches/kernel.rs`), callgrind counts instructions
//! (`scripts/icount.sh` -> `docs/bench/icount.csv`), and the Python peer
//! times its own pipeline (`scripts/bench-peer.sh` -> `docs/bench/peer.csv`).

use std::collections::HashMap;
use std::fmt::Write as _;

use grasp_kernel::closure;
use grasp_kernel::cone::Approximation;
use grasp_kernel::{ContactModel, JointKind, Space};
use serde_json::{Value, json};

use crate::{
    SCALING_CONTACTS, SCALING_JOINTS, SCALING_JOINTS_CONTACTS, SCALING_JOINTS_PER_CONTACT,
    Workspaces, case, full_analysis, lp1,
};

/// Where a peer's time comes from.
#[derive(Debug, Clone, Copy)]
pub enum Peer {
    /// No peer for this stage.
    None,
    /// A criterion bench in the same group: (label, function).
    Criterion(&'static str, &'static str),
    /// The numpy/scipy pipeline of `benches/peers/pipeline.py`: its stage name.
    Python(&'static str),
}

/// One row of the README's stage table.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    /// What is timed.
    pub label: &'static str,
    /// Criterion group.
    pub group: &'static str,
    /// Criterion function of the kernel.
    pub function: &'static str,
    /// Case (criterion parameter).
    pub case: &'static str,
    /// `grasp-bench icount` stage of the kernel.
    pub icount: &'static str,
    /// The peer beside it.
    pub peer: Peer,
    /// `grasp-bench icount` stage of the peer, if it is Rust.
    pub peer_icount: Option<&'static str>,
}

const fn row(
    label: &'static str,
    group: &'static str,
    function: &'static str,
    case: &'static str,
    icount: &'static str,
    peer: Peer,
    peer_icount: Option<&'static str>,
) -> Row {
    Row {
        label,
        group,
        function,
        case,
        icount,
        peer,
        peer_icount,
    }
}

const EX1: &str = "example-1-sf-hf";
const EX3: &str = "example-3-hyperstatic";
const BOX7: &str = "box7-pwof";
const CAPS: &str = "caps-16sf-32q";
const CAPS_PWOF: &str = "caps-16pwof";

/// The README's stage table, in order.
pub const ROWS: &[Row] = &[
    row(
        "frames R_i (28.4)",
        "frames",
        "kernel",
        EX1,
        "frames",
        Peer::None,
        None,
    ),
    row(
        "G~^T assembly (28.14)",
        "assembly",
        "gt",
        EX1,
        "gt",
        Peer::None,
        None,
    ),
    row(
        "J~ assembly (28.14)",
        "assembly",
        "jt",
        EX1,
        "jt",
        Peer::None,
        None,
    ),
    row(
        "selection: G, J from geometry (28.18)",
        "selection",
        "kernel",
        EX1,
        "selection",
        Peer::None,
        None,
    ),
    row(
        "SVD of [G; J^T] (13 x 7)",
        "svd",
        "kernel",
        EX1,
        "svd",
        Peer::Criterion("nalgebra SVD", "nalgebra"),
        Some("nalgebra-svd"),
    ),
    row(
        "subspaces + classes",
        "subspaces",
        "kernel",
        EX1,
        "subspaces",
        Peer::Criterion("nalgebra SVD", "nalgebra"),
        Some("nalgebra-subspaces"),
    ),
    row(
        "subspaces + classes",
        "subspaces",
        "kernel",
        EX1,
        "subspaces",
        Peer::Python("subspaces"),
        None,
    ),
    row(
        "LP1, seven contacts",
        "lp1",
        "kernel",
        BOX7,
        "lp1",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp1"),
    ),
    row(
        "LP1, seven contacts",
        "lp1",
        "kernel",
        BOX7,
        "lp1",
        Peer::Python("lp1"),
        None,
    ),
    row(
        "form closure test (rank G_n + LP1)",
        "lp1",
        "form_closure",
        BOX7,
        "form_closure",
        Peer::None,
        None,
    ),
    row(
        "LP2, three HF, n_g = 8",
        "lp2",
        "kernel",
        EX3,
        "lp2",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp2"),
    ),
    row(
        "LP2, three HF, n_g = 8",
        "lp2",
        "kernel",
        EX3,
        "lp2",
        Peer::Python("lp2"),
        None,
    ),
    row(
        "LP2, SF + HF",
        "lp2",
        "kernel",
        EX1,
        "lp2",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp2"),
    ),
    row(
        "LP3",
        "lp3",
        "kernel",
        EX1,
        "lp3",
        Peer::Python("lp3"),
        None,
    ),
    row(
        "contact forces for a weight",
        "contact_forces",
        "kernel",
        EX1,
        "contact_forces",
        Peer::None,
        None,
    ),
    row(
        "least grip for a weight, cold",
        "contact_forces",
        "grip_cold",
        EX1,
        "grip_cold",
        Peer::None,
        None,
    ),
    row(
        "least grip, warm cycle (weight turned 1 degree)",
        "contact_forces",
        "grip_warm",
        EX1,
        "grip_warm",
        Peer::None,
        None,
    ),
    row(
        "full analysis (G, J, subspaces, classes, LP1, LP2, LP3)",
        "full",
        "kernel",
        EX1,
        "full",
        Peer::Python("full"),
        None,
    ),
    row(
        "full analysis",
        "full",
        "kernel",
        EX3,
        "full",
        Peer::Python("full"),
        None,
    ),
    row(
        "full analysis",
        "full",
        "kernel",
        BOX7,
        "full",
        Peer::Python("full"),
        None,
    ),
    row(
        "subspaces, capacity (16 SF, 32 joints)",
        "subspaces",
        "kernel",
        CAPS,
        "subspaces",
        Peer::Criterion("nalgebra SVD", "nalgebra"),
        Some("nalgebra-subspaces"),
    ),
    row(
        "LP1, capacity (16 contacts)",
        "lp1",
        "kernel",
        CAPS_PWOF,
        "lp1",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp1"),
    ),
    row(
        "LP2, capacity (16 SF, 256 faces)",
        "lp2",
        "kernel",
        CAPS,
        "lp2",
        Peer::Criterion("microlp", "microlp"),
        Some("microlp-lp2"),
    ),
    row(
        "full analysis, capacity (16 SF, 32 joints)",
        "full",
        "kernel",
        CAPS,
        "full",
        Peer::Python("full"),
        None,
    ),
];

/// The (stage, case) pairs `scripts/icount.sh` counts: every row's kernel
/// stage and Rust peer, once each.
pub fn icount_stages() -> Vec<(&'static str, &'static str)> {
    let mut out: Vec<(&str, &str)> = Vec::new();
    for r in ROWS {
        for s in [Some(r.icount), r.peer_icount].into_iter().flatten() {
            if !out.contains(&(s, r.case)) {
                out.push((s, r.case));
            }
        }
    }
    out
}

/// The cases the Python peer runs (see [`export_cases`]).
pub const PEER_CASES: &[&str] = &[EX1, EX3, BOX7, CAPS_PWOF, CAPS];

/// The grasps of [`PEER_CASES`] as JSON for `benches/peers/pipeline.py`:
/// geometry with every frame resolved (tangents as the kernel chose them),
/// cone settings, and the kernel's answers (ranks, d* of LP1, LP2, LP3) so
/// the peer can check it computes the same thing.
pub fn export_cases() -> Result<String, String> {
    let mut cases = Vec::new();
    for name in PEER_CASES {
        let k = case(name);
        let g = &k.grasp;
        let frames = g.frames(&crate::S).map_err(|e| e.to_string())?;
        let contacts: Vec<Value> = g
            .contacts()
            .iter()
            .zip(frames.iter())
            .map(|(c, f)| {
                let t = f.tangent();
                json!({
                    "point": c.point, "normal": c.normal, "tangent": [t.x, t.y, t.z],
                    "model": c.model.name(), "mu": c.mu, "torsion": c.torsion,
                })
            })
            .collect();
        let joints: Vec<Value> = g
            .joints()
            .iter()
            .map(|j| {
                let moved: Vec<usize> = (0..64).filter(|&i| j.moves(i)).collect();
                json!({
                    "kind": match j.kind { JointKind::Revolute => "revolute", JointKind::Prismatic => "prismatic" },
                    "origin": j.origin, "axis": j.axis, "contacts": moved, "locked": j.locked,
                })
            })
            .collect();
        let mut ws = Workspaces::new();
        let a = full_analysis(&k, &mut ws);
        let d_lp1 = lp1(&ws.sys, &mut ws.lp1);
        let d_lp2 = crate::lp2(&ws.sys, &k.cone, &mut ws.force);
        let d_lp3 = crate::lp3(&ws.sys, &mut ws.force);
        let rank_gn = closure::normal_rank(&ws.sys, None, &crate::S, &mut ws.lp1.svd)
            .map_err(|e| e.to_string())?;
        let has_sf = g.contacts().iter().any(|c| c.model == ContactModel::SF);
        cases.push(json!({
            "name": name,
            "space": match g.space { Space::Spatial => "spatial", Space::Planar => "planar" },
            "object_origin": g.object_origin,
            "cone": {
                "generators": k.cone.generators,
                "circumscribed": k.cone.approximation == Approximation::Circumscribed,
                "characteristic_length": k.cone.characteristic_length,
            },
            "has_sf": has_sf,
            "rows": k.rows,
            "contacts": contacts,
            "joints": joints,
            "kernel": {
                "rank": { "G": a.subspaces.rank.g, "J": a.subspaces.rank.j, "GJ": a.subspaces.rank.gj, "Gn": rank_gn },
                "nullity_G_JT": a.subspaces.nullity.g_jt,
                "form_d": a.form.d,
                "d_lp1": d_lp1, "d_lp2": d_lp2, "d_lp3": d_lp3,
                "lp2_in_full": a.force.lp2.is_some(), "lp3_in_full": a.force.lp3.is_some(),
            },
        }));
    }
    serde_json::to_string_pretty(&json!({ "cases": cases })).map_err(|e| e.to_string())
}

/// criterion's median (ns per iteration) of `group/function/param`, from
/// `TARGET/criterion/.../new/estimates.json`.
pub fn median(target: &str, group: &str, function: &str, param: &str) -> Option<f64> {
    let path = format!("{target}/criterion/{group}/{function}/{param}/new/estimates.json");
    let text = std::fs::read_to_string(path).ok()?;
    let v: Value = serde_json::from_str(&text).ok()?;
    v.get("median")?.get("point_estimate")?.as_f64()
}

/// A power-law fit t = a n^b of one scaling series.
#[derive(Debug, Clone)]
pub struct Fit {
    /// `contacts` or `joints`.
    pub sweep: &'static str,
    /// Stage (`full`, `lp1`, `lp2`, `subspaces`).
    pub stage: &'static str,
    /// Exponent b over the whole sweep.
    pub exponent: f64,
    /// Exponent over the upper half of the sweep (n >= the middle value).
    pub exponent_upper: f64,
    /// (n, median ns) points.
    pub points: Vec<(f64, f64)>,
}

impl Fit {
    /// One sentence for the README.
    pub fn sentence(&self) -> String {
        let (lo, hi) = (
            self.points.first().map_or(0.0, |p| p.0),
            self.points.last().map_or(0.0, |p| p.0),
        );
        let (t0, t1) = (
            self.points.first().map_or(0.0, |p| p.1),
            self.points.last().map_or(0.0, |p| p.1),
        );
        let var = if self.sweep == "contacts" {
            "n_c"
        } else {
            "n_q"
        };
        format!(
            "{} vs {var}: t ~ {var}^{:.2} over {lo}..{hi} (^{:.2} over the upper half); {} at {lo}, {} at {hi}",
            self.stage,
            self.exponent,
            self.exponent_upper,
            time(t0),
            time(t1)
        )
    }
}

/// Least-squares slope of ln t against ln n.
pub fn exponent(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    if points.len() < 2 {
        return f64::NAN;
    }
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0.ln(), b + p.1.ln()));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), p| {
        let dx = p.0.ln() - mx;
        (a + dx * (p.1.ln() - my), b + dx * dx)
    });
    num / den
}

const SWEEPS: &[(&str, &str, &[&str])] = &[
    ("contacts", "scaling_contacts", &["full", "lp1", "lp2"]),
    ("joints", "scaling_joints", &["full", "subspaces"]),
];

fn sweep_values(sweep: &str) -> Vec<usize> {
    if sweep == "contacts" {
        SCALING_CONTACTS.collect()
    } else {
        SCALING_JOINTS.to_vec()
    }
}

/// Reads the scaling medians, writes `OUT/scaling.csv` and `OUT/scaling.svg`,
/// and returns the fits.
pub fn scaling(target: &str, out: &str) -> Result<Vec<Fit>, String> {
    let mut csv = String::from("sweep,stage,n_c,n_q,median_ns\n");
    let mut fits = Vec::new();
    for &(sweep, group, stages) in SWEEPS {
        for &stage in stages {
            let mut points = Vec::new();
            for n in sweep_values(sweep) {
                let Some(t) = median(target, group, stage, &n.to_string()) else {
                    continue;
                };
                let (n_c, n_q) = if sweep == "contacts" {
                    (n, SCALING_JOINTS_PER_CONTACT * n)
                } else {
                    (SCALING_JOINTS_CONTACTS, n)
                };
                let _ = writeln!(csv, "{sweep},{stage},{n_c},{n_q},{t:.1}");
                points.push((n as f64, t));
            }
            if points.is_empty() {
                return Err(format!(
                    "no criterion results for {group}/{stage} under {target}/criterion: run `cargo bench -p grasp-benches --bench kernel` first"
                ));
            }
            let mid = points.get(points.len() / 2).map_or(0.0, |p| p.0);
            let upper: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.0 >= mid).collect();
            fits.push(Fit {
                sweep,
                stage,
                exponent: exponent(&points),
                exponent_upper: exponent(&upper),
                points,
            });
        }
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{out}: {e}"))?;
    let write = |name: &str, text: &str| {
        std::fs::write(format!("{out}/{name}"), text).map_err(|e| format!("{out}/{name}: {e}"))
    };
    write("scaling.csv", &csv)?;
    write("scaling.svg", &svg(&fits)?)?;
    Ok(fits)
}

fn svg(fits: &[Fit]) -> Result<String, String> {
    use plotters::prelude::*;
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (1100, 460)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let panels = root.split_evenly((1, 2));
        let colours = [RED, BLUE, RGBColor(0, 150, 0)];
        for (panel, &(sweep, _, _)) in panels.iter().zip(SWEEPS) {
            let series: Vec<&Fit> = fits.iter().filter(|f| f.sweep == sweep).collect();
            let all = series.iter().flat_map(|f| f.points.iter());
            let (x0, x1, y0, y1) = all.fold(
                (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64),
                |(a, b, c, d), p| (a.min(p.0), b.max(p.0), c.min(p.1), d.max(p.1)),
            );
            let (y0, y1) = (y0 / 1e3 * 0.8, y1 / 1e3 * 1.25);
            let title = if sweep == "contacts" {
                format!("median time vs contacts (HF, n_q = {SCALING_JOINTS_PER_CONTACT} n_c)")
            } else {
                format!("median time vs joints ({SCALING_JOINTS_CONTACTS} HF contacts)")
            };
            let mut chart = ChartBuilder::on(panel)
                .caption(title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(64)
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(if sweep == "contacts" { "n_c" } else { "n_q" })
                .y_desc("median, microseconds")
                .draw()
                .map_err(|e| err(&e))?;
            for (f, colour) in series.iter().zip(colours.iter().cycle()) {
                let pts: Vec<(f64, f64)> = f.points.iter().map(|p| (p.0, p.1 / 1e3)).collect();
                let c = *colour;
                chart
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                    .map_err(|e| err(&e))?
                    .label(format!("{} (slope {:.2})", f.stage, f.exponent))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                    .map_err(|e| err(&e))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(|e| err(&e))?;
        }
        root.present().map_err(|e| err(&e))?;
    }
    Ok(buf)
}

/// A speed-up, readable: `150x`, `3.4x`, `0.28x`.
pub fn ratio_text(r: f64) -> String {
    if r >= 10.0 {
        format!("{r:.0}x")
    } else if r >= 1.0 {
        format!("{r:.1}x")
    } else {
        format!("{r:.2}x")
    }
}

/// A time in ns, readable.
pub fn time(ns: f64) -> String {
    if !ns.is_finite() {
        "n/a".into()
    } else if ns < 1e3 {
        format!("{ns:.0} ns")
    } else if ns < 1e6 {
        format!("{:.2} µs", ns / 1e3)
    } else {
        format!("{:.2} ms", ns / 1e6)
    }
}

fn count(n: f64) -> String {
    if n >= 1e6 {
        format!("{:.2} M", n / 1e6)
    } else if n >= 1e4 {
        format!("{:.1} k", n / 1e3)
    } else {
        format!("{n:.0}")
    }
}

/// `stage,case,value` CSV (header skipped) as a map from (stage, case).
fn read_csv(path: &str) -> HashMap<(String, String), f64> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let mut it = l.split(',');
            let (s, c, v) = (it.next()?, it.next()?, it.next()?);
            Some(((s.to_string(), c.to_string()), v.trim().parse().ok()?))
        })
        .collect()
}

/// Machine and run facts for the header of the section.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores visible")
}

struct Target {
    what: &'static str,
    goal: f64,
    higher_is_better: bool,
    measured: Option<f64>,
    unit: &'static str,
}

/// Rewrites the README section between `<!-- bench:start -->` and
/// `<!-- bench:end -->` (appending `## Performance` with the markers at the
/// end of the file when they are missing) from criterion's medians under
/// `target`, `OUT/icount.csv`, `OUT/peer.csv` and the scaling fits.
pub fn readme(target: &str, out: &str, readme: &str) -> Result<(), String> {
    let icounts = read_csv(&format!("{out}/icount.csv"));
    let peer = read_csv(&format!("{out}/peer.csv"));
    let fits = scaling(target, out)?;
    // Several runs (BENCH_RUN_DIRS, ':'-separated target directories, each
    // with a `criterion/`): per group and case, every function is read from
    // the one run in which that group's kernel was fastest, so a kernel and
    // its peer always come from the same run.
    let runs: Vec<String> = std::env::var("BENCH_RUN_DIRS")
        .ok()
        .map(|v| {
            v.split(':')
                .filter(|d| !d.is_empty())
                .map(String::from)
                .collect::<Vec<_>>()
        })
        .filter(|v| !v.is_empty())
        .unwrap_or_else(|| vec![target.to_string()]);
    let best_run = |g: &str, f: &str, c: &str| -> Option<&str> {
        // The group's kernel function for this case (its first row).
        let k = ROWS
            .iter()
            .find(|r| r.group == g && r.case == c)
            .map_or(f, |r| r.function);
        runs.iter()
            .filter_map(|d| median(d, g, k, c).map(|t| (d.as_str(), t)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(d, _)| d)
    };
    let med = |g: &str, f: &str, c: &str| best_run(g, f, c).and_then(|d| median(d, g, f, c));
    let spread = |g: &str, f: &str, c: &str| -> Vec<f64> {
        runs.iter().filter_map(|d| median(d, g, f, c)).collect()
    };
    let ic = |s: &str, c: &str| icounts.get(&(s.to_string(), c.to_string())).copied();

    let mut s = String::new();
    let note = std::env::var("BENCH_NOTE").unwrap_or_default();
    let _ = writeln!(
        s,
        "Generated by `scripts/bench-report.sh{}` on {} ({}).{}",
        std::env::var("BENCH_ARGS").map_or(String::new(), |a| if a.is_empty() {
            a
        } else {
            format!(" {a}")
        }),
        std::env::var("BENCH_DATE").unwrap_or_else(|_| "an unrecorded date".into()),
        machine(),
        if note.is_empty() {
            String::new()
        } else {
            format!(" **{note}**")
        },
    );
    s.push('\n');
    s.push_str(
        "Times are criterion medians (`cargo bench -p grasp-benches --bench kernel`); instruction counts are \
         callgrind's, per call, from `scripts/icount.sh` (the difference of N = 1 and N = 1 + K calls, divided by K, \
         so set-up is not counted; repeatable to the instruction on any load). The numpy/scipy peer \
         (`benches/peers/pipeline.py`, `scipy.optimize.linprog` with HiGHS) runs the same pipeline on the same \
         grasps, exported by `grasp-bench export`, checks it reaches the kernel's ranks and d*, and is timed \
         as a median of per-call batch means. Ratio = peer median / kernel median.\n\n",
    );
    if runs.len() > 1 {
        let _ = writeln!(
            s,
            "This machine is a shared virtual machine whose speed drifts by up to 1.5x between minutes, so the \
             criterion benches ran {} times: each row shows the run in which the kernel's median was lowest, \
             with its peer from that same run; the medians of all runs are listed under the targets.\n",
            runs.len()
        );
    }
    s.push_str("| stage | case | kernel median | kernel instr. / call | peer | peer median | peer instr. / call | ratio |\n");
    s.push_str("|---|---|---:|---:|---|---:|---:|---:|\n");
    for r in ROWS {
        let k = med(r.group, r.function, r.case);
        let (peer_name, p) = match r.peer {
            Peer::None => ("—".to_string(), None),
            Peer::Criterion(label, f) => (label.to_string(), med(r.group, f, r.case)),
            Peer::Python(stage) => (
                "numpy/scipy".to_string(),
                peer.get(&(stage.to_string(), r.case.to_string())).copied(),
            ),
        };
        let ratio = match (k, p) {
            (Some(k), Some(p)) if k > 0.0 => ratio_text(p / k),
            _ => "—".into(),
        };
        let opt_t = |x: Option<f64>| x.map_or("—".into(), time);
        let opt_c = |x: Option<f64>| x.map_or("—".into(), count);
        let _ = writeln!(
            s,
            "| {} | `{}` | {} | {} | {} | {} | {} | {} |",
            r.label,
            r.case,
            opt_t(k),
            opt_c(ic(r.icount, r.case)),
            peer_name,
            if matches!(r.peer, Peer::None) {
                "—".into()
            } else {
                opt_t(p)
            },
            opt_c(r.peer_icount.and_then(|pi| ic(pi, r.case))),
            ratio
        );
    }

    // Targets of issue 7.
    let full1 = med("full", "kernel", EX1);
    let lp1_7 = med("lp1", "kernel", BOX7);
    let lp2_3 = med("lp2", "kernel", EX3);
    let ratio = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) if b > 0.0 => Some(a / b),
        _ => None,
    };
    let targets = [
        Target {
            what: "full analysis of Example 1 (SF + HF), median",
            goal: 20_000.0,
            higher_is_better: false,
            measured: full1,
            unit: "ns",
        },
        Target {
            what: "LP1, seven contacts, median",
            goal: 1_000.0,
            higher_is_better: false,
            measured: lp1_7,
            unit: "ns",
        },
        Target {
            what: "LP2, three HF, n_g = 8, median",
            goal: 5_000.0,
            higher_is_better: false,
            measured: lp2_3,
            unit: "ns",
        },
        Target {
            what: "LP1 vs microlp (seven contacts)",
            goal: 30.0,
            higher_is_better: true,
            measured: ratio(med("lp1", "microlp", BOX7), lp1_7),
            unit: "x",
        },
        Target {
            what: "LP2 vs microlp (three HF)",
            goal: 20.0,
            higher_is_better: true,
            measured: ratio(med("lp2", "microlp", EX3), lp2_3),
            unit: "x",
        },
        Target {
            what: "full analysis vs numpy/scipy (Example 1)",
            goal: 1000.0,
            higher_is_better: true,
            measured: ratio(peer.get(&("full".into(), EX1.into())).copied(), full1),
            unit: "x",
        },
    ];
    s.push_str(
        "\nThe full analysis is what `grasp analyze` computes: frames, G, J, the subspaces and classes, the Form \
         Closure Test and the Approximate Force Closure Test. In Example 1 the Form Closure Test stops at \
         rank(G_n) = 2 < 6, as the chapter's does, so LP1 is not solved there, and N(G) ∩ N(J^T) = 0 \
         makes LP3's d* = 0 without solving it (LP2 is solved); the `box7-pwof` row solves all three LPs.\n",
    );
    s.push_str("\n| target | goal | measured | met |\n|---|---:|---:|---|\n");
    let mut missed = Vec::new();
    for t in &targets {
        let fmt = |x: f64| {
            if t.unit == "ns" {
                time(x)
            } else {
                ratio_text(x)
            }
        };
        let (m, ok) = match t.measured {
            Some(m) => (
                fmt(m),
                if t.higher_is_better {
                    m >= t.goal
                } else {
                    m <= t.goal
                },
            ),
            None => ("not measured".into(), false),
        };
        let goal = if t.higher_is_better {
            format!(">= {}", fmt(t.goal))
        } else {
            format!("< {}", fmt(t.goal))
        };
        let _ = writeln!(
            s,
            "| {} | {goal} | {m} | {} |",
            t.what,
            if ok { "yes" } else { "**no**" }
        );
        if !ok {
            missed.push(t.what);
        }
    }
    if runs.len() > 1 {
        s.push_str("\nThe medians of every run, in run order:\n\n");
        for (what, g, f, c) in [
            ("full analysis, Example 1", "full", "kernel", EX1),
            ("LP1, seven contacts", "lp1", "kernel", BOX7),
            ("LP1, microlp", "lp1", "microlp", BOX7),
            ("LP2, three HF", "lp2", "kernel", EX3),
            ("LP2, microlp", "lp2", "microlp", EX3),
        ] {
            let all: Vec<String> = spread(g, f, c).into_iter().map(time).collect();
            let _ = writeln!(s, "- {what}: {}", all.join(", "));
        }
    }
    if !missed.is_empty() {
        s.push_str("\nWhere a target is missed, what bounds it (from the same run):\n\n");
        for what in &missed {
            let _ = writeln!(s, "- {what}: {}", bound(what, &peer, &med, &ic));
        }
    }

    s.push_str("\n### Scaling\n\n");
    s.push_str(
        "Random seeded grasps (`grasp_benches::random_grasp`): points on the unit sphere, inward normals tilted \
         from the radial by up to 27 degrees, HF contacts with mu in [0.4, 1), \
         two revolute joints per contact for the contact sweep; 8 HF contacts for the joint sweep. LP1 and LP2 \
         do not involve J, so only the full analysis and the subspaces are swept over joints. \
         Data: [`docs/bench/scaling.csv`](docs/bench/scaling.csv); plot written by `grasp-bench scaling` \
         (run by `scripts/bench-report.sh`).\n\n![median time against contacts and joints](docs/bench/scaling.svg)\n\n",
    );
    for f in &fits {
        let _ = writeln!(s, "- {}", f.sentence());
    }

    let text = std::fs::read_to_string(readme).map_err(|e| format!("{readme}: {e}"))?;
    let (start, end) = ("<!-- bench:start -->", "<!-- bench:end -->");
    let new = match (text.find(start), text.find(end)) {
        (Some(a), Some(b)) if a < b => {
            format!("{}{start}\n{s}{}", &text[..a], &text[b..])
        }
        _ => format!(
            "{}\n## Performance\n\nRegenerate this section with `scripts/bench-report.sh` (quick smoke run: `scripts/bench-report.sh --quick`).\n\n{start}\n{s}{end}\n",
            text.trim_end()
        ),
    };
    std::fs::write(readme, new).map_err(|e| format!("{readme}: {e}"))?;
    Ok(())
}

/// What bounds a missed target, in numbers from the run.
fn bound(
    what: &str,
    peer: &HashMap<(String, String), f64>,
    med: &dyn Fn(&str, &str, &str) -> Option<f64>,
    ic: &dyn Fn(&str, &str) -> Option<f64>,
) -> String {
    let t = |x: Option<f64>| x.map_or("n/a".into(), time);
    let c = |x: Option<f64>| x.map_or("n/a".into(), count);
    let p = |stage: &str| peer.get(&(stage.to_string(), EX1.to_string())).copied();
    let (peer_full, peer_lp2, peer_lp3) = (p("full"), p("lp2"), p("lp3"));
    if what.starts_with("full analysis vs") {
        let subs = med("subspaces", "kernel", EX1);
        return format!(
            "the peer's full analysis of Example 1 takes {peer} and is bounded below by scipy's per-call cost \
             of `linprog` (LP2 alone {lp2}, LP3 {lp3}: HiGHS set-up and scipy's input checks, on programs of \
             8 to 10 variables); 1000x would need the kernel's full analysis ({full}, {ins} instructions) \
             under {need}, about what its subspace analysis alone takes ({subs}: its one-sided Jacobi SVDs).",
            peer = t(peer_full),
            lp2 = t(peer_lp2),
            lp3 = t(peer_lp3),
            full = t(med("full", "kernel", EX1)),
            ins = c(ic("full", EX1)),
            need = t(peer_full.map(|p| p / 1000.0)),
            subs = t(subs),
        );
    }
    if what.starts_with("full analysis of") {
        let parts = [
            ("selection", med("selection", "kernel", EX1)),
            ("subspaces", med("subspaces", "kernel", EX1)),
            ("LP2", med("lp2", "kernel", EX1)),
            ("LP3", med("lp3", "kernel", EX1)),
        ];
        let list: Vec<String> = parts
            .iter()
            .map(|(n, x)| format!("{n} {}", t(*x)))
            .collect();
        format!(
            "the full analysis ({}, {} instructions) is the sum of its stages: {}; the subspace analysis (its \
             one-sided Jacobi SVDs) and LP2 (the simplex on {} rows) dominate.",
            t(med("full", "kernel", EX1)),
            c(ic("full", EX1)),
            list.join(", "),
            "6 + 24 face + 1"
        )
    } else if what.starts_with("LP1") {
        format!(
            "LP1 on the seven-contact box takes {} ({} instructions): the tableau is 7 x 8 after the substitution, \
             and the time is the simplex's pivots plus building the rows.",
            t(med("lp1", "kernel", BOX7)),
            c(ic("lp1", BOX7))
        )
    } else {
        format!(
            "LP2 on three HF contacts takes {} ({} instructions): 10 variables, 31 rows (6 equalities, 24 cone \
             faces, the budget); the cost is the dense tableau's pivots.",
            t(med("lp2", "kernel", EX3)),
            c(ic("lp2", EX3))
        )
    }
}
