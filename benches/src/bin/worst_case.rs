//! `worst_case`: the simplex's pivot counts over seeded random grasps, per
//! LP, at the shipped capacity and at the chapter's sizes (the README's
//! worst-case table).
//!
//! ```text
//! worst_case [N]                   N grasps per family (default 10000): the table
//! worst_case one capacity|chapter K [REPEAT]
//!                                  grasp K of the family, REPEAT times (default 1; under
//!                                  callgrind: the instructions of the worst grasps)
//! ```
//!
//! "chapter" is the six families of [`worst_case::CHAPTER`] in turn: grasp K
//! of it is grasp K / 6 of family K mod 6.

use std::process::ExitCode;

use grasp_host::random::random_grasp;
use grasp_host::worst_case::{
    self, CAPACITY, CHAPTER, Runner, STAGES, Shape, Solve, pivot_spread,
};

/// Family `name`'s grasp k: its shape and index within it.
fn member(name: &str, k: usize) -> Result<(Shape, usize), String> {
    match name {
        "capacity" => Ok((CAPACITY, k)),
        "chapter" => Ok((CHAPTER[k % CHAPTER.len()], k / CHAPTER.len())),
        _ => Err(format!("unknown family {name} (capacity, chapter)")),
    }
}

/// The family's solves, each tagged with the grasp it came from.
fn family(name: &str, n: usize, runner: &mut Runner) -> Result<Vec<(usize, Solve)>, String> {
    let mut out = Vec::new();
    for k in 0..n {
        let (shape, i) = member(name, k)?;
        let g = random_grasp(shape.n_c, shape.n_q, shape.model, worst_case::seed(&shape, i));
        out.extend(runner.run(&g)?.into_iter().map(|s| (k, s)));
    }
    Ok(out)
}

fn table(n: usize) -> Result<(), String> {
    let mut runner = Runner::new();
    println!("| grasps | LP | solves | median pivots | p99 | max | max / median | iteration limit | worst grasp |");
    println!("|---|---|---:|---:|---:|---:|---:|---:|---|");
    for name in ["capacity", "chapter"] {
        let tagged = family(name, n, &mut runner)?;
        let plain: Vec<Solve> = tagged.iter().map(|(_, s)| *s).collect();
        for (stage, label) in STAGES.iter().enumerate() {
            let (sp, limit) = pivot_spread(&plain, stage);
            if sp.count == 0 {
                continue;
            }
            let worst = tagged
                .iter()
                .filter(|(_, s)| s.stage == stage)
                .max_by_key(|(_, s)| s.result.pivots)
                .map_or(0, |(k, _)| *k);
            println!(
                "| {name} | {label} | {} | {} | {} | {} | {:.2} | {limit} | `one {name} {worst}` |",
                sp.count,
                sp.median,
                sp.p99,
                sp.max,
                sp.max as f64 / sp.median.max(1) as f64,
            );
        }
    }
    Ok(())
}

fn one(name: &str, k: usize, repeat: usize) -> Result<(), String> {
    let (shape, i) = member(name, k)?;
    let g = random_grasp(shape.n_c, shape.n_q, shape.model, worst_case::seed(&shape, i));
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

fn run(args: &[String]) -> Result<(), String> {
    let num = |s: Option<&String>, default: usize| {
        s.map_or(Ok(default), |s| s.parse().map_err(|_| format!("bad number {s}")))
    };
    match args.first().map(String::as_str) {
        Some("one") => {
            let name = args.get(1).ok_or("usage: worst_case one FAMILY K [REPEAT]")?;
            one(name, num(args.get(2), 0)?, num(args.get(3), 1)?)
        }
        _ => table(num(args.first(), 10_000)?),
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
