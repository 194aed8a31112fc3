//! `worst_case`: the simplex's pivot counts over seeded random grasps, per
//! LP, at the shipped capacity and at the chapter's sizes (the README's
//! worst-case table; `grasp_host::worst_case` has the families).
//!
//! ```text
//! worst_case [N [BLAND_AFTER]]    N grasps per family (default 10000): the table
//!                                 (BLAND_AFTER: that `SimplexSettings::bland_after`
//!                                 instead of the default)
//! worst_case one FAMILY K [REPEAT]
//!                                 grasp K of FAMILY (e.g. 16sf-32q), REPEAT times (default 1);
//!                                 under callgrind: the instructions of one grasp
//! worst_case family FAMILY N      grasps 0..N of FAMILY, nothing printed but their count:
//!                                 under callgrind with a dump after each of `Runner`'s
//!                                 four calls, the instructions of each
//!                                 (`scripts/worst-case-icount.sh`)
//! worst_case families             the families' names, one per line
//! ```

use std::process::ExitCode;

use grasp_host::worst_case::{Runner, STAGES, Shape, shapes, solves, summary};
use grasp_kernel::simplex::SimplexSettings;

fn table(n: usize, bland_after: Option<usize>) -> Result<(), String> {
    let mut runner = Runner::new();
    if let Some(b) = bland_after {
        runner.set_lp(SimplexSettings {
            bland_after: b,
            ..SimplexSettings::DEFAULT
        })?;
    }
    println!(
        "| grasps | LP | solves | median pivots | p99 | max | max / median | iteration limit | worst grasp |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---|");
    for shape in shapes() {
        let name = shape.name();
        let all = solves(&shape, n, &mut runner)?;
        for (stage, label) in STAGES.iter().enumerate() {
            let s = summary(&all, stage);
            let p = s.pivots;
            if p.count == 0 {
                continue;
            }
            println!(
                "| {name} | {label} | {} | {} | {} | {} | {:.2} | {} | `one {name} {}` |",
                p.count,
                p.median,
                p.p99,
                p.max,
                p.max as f64 / p.median.max(1) as f64,
                s.iteration_limit,
                s.worst,
            );
        }
    }
    Ok(())
}

fn one(name: &str, k: usize, repeat: usize) -> Result<(), String> {
    let shape = family_named(name)?;
    let g = shape.grasp(k);
    let mut runner = Runner::new();
    let mut last = Vec::new();
    for _ in 0..repeat {
        last = runner.run(&g)?;
    }
    for s in &last {
        println!(
            "{} {} pivots {} d {:?}",
            STAGES[s.stage], s.result.status, s.result.pivots, s.d
        );
    }
    Ok(())
}

/// The family called `name` (e.g. `16sf-32q`).
fn family_named(name: &str) -> Result<Shape, String> {
    shapes()
        .find(|s| s.name() == name)
        .ok_or_else(|| format!("unknown family {name}"))
}

fn family(name: &str, n: usize) -> Result<(), String> {
    let shape = family_named(name)?;
    let mut runner = Runner::new();
    let all = solves(&shape, n, &mut runner)?;
    println!("{name}: {n} grasps, {} solves", all.len());
    Ok(())
}

fn run(args: &[String]) -> Result<(), String> {
    let num = |s: Option<&String>, default: usize| {
        s.map_or(Ok(default), |s| {
            s.parse().map_err(|_| format!("bad number {s}"))
        })
    };
    match args.first().map(String::as_str) {
        Some("one") => {
            let name = args
                .get(1)
                .ok_or("usage: worst_case one FAMILY K [REPEAT]")?;
            one(name, num(args.get(2), 0)?, num(args.get(3), 1)?)
        }
        Some("families") => {
            shapes().for_each(|s| println!("{}", s.name()));
            Ok(())
        }
        Some("family") => {
            let name = args.get(1).ok_or("usage: worst_case family FAMILY N")?;
            family(name, num(args.get(2), 100)?)
        }
        _ => {
            let bland = args.get(1).map(|b| num(Some(b), 0)).transpose()?;
            table(num(args.first(), 10_000)?, bland)
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("worst_case: {e}");
            ExitCode::from(2)
        }
    }
}
