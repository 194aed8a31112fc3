//! `grasp-bench`: the non-criterion half of the benchmark suite.
//!
//! ```text
//! grasp-bench icount STAGE CASE N     run STAGE on CASE N times (under callgrind: scripts/icount.sh)
//! grasp-bench stages                  list the STAGE CASE pairs icount.sh counts
//!                                     (also: full-exact, exact; CASE@mu1=X sets contact 1's mu)
//! grasp-bench export OUT.json         the grasps and the kernel's answers, for benches/peers/pipeline.py
//! grasp-bench scaling [TARGET] [OUT]  criterion's scaling medians -> OUT/scaling.csv, OUT/scaling.svg
//! grasp-bench readme [TARGET] [OUT] [README]
//!                                     rewrite README's section between <!-- bench:start --> and <!-- bench:end -->
//! ```
//!
//! TARGET defaults to `$CARGO_TARGET_DIR` or `target`; OUT to `docs/bench`.

use core::hint::black_box;
use std::process::ExitCode;

use grasp_benches::report;
use grasp_benches::{
    Workspaces, case, clarabel_lp2, contact_forces, dmatrix, face_rows, full_analysis, grip_cold,
    grip_warm, load_solver, lp1, lp2, lp3, microlp_lp1, microlp_lp2, nalgebra_subspaces, stack,
};
use grasp_kernel::closure::{self, Lp1Variant};
use grasp_kernel::exact;
use grasp_kernel::subspace;
use grasp_kernel::svd::SvdWorkspace;

fn target_dir(arg: Option<&String>) -> String {
    arg.cloned()
        .or_else(|| std::env::var("CARGO_TARGET_DIR").ok())
        .unwrap_or_else(|| "target".into())
}

/// Runs `stage` on `name` `n` times; returns a checksum so nothing is optimised away.
fn icount(stage: &str, name: &str, n: usize) -> Result<f64, String> {
    let k = case(name);
    let mut ws = Workspaces::new();
    k.grasp
        .system_into(&grasp_benches::S, &mut ws.sys)
        .map_err(|e| e.to_string())?;
    let sys = ws.sys.clone();
    let s = &grasp_benches::S;
    let mut sum = 0.0;
    match stage {
        "frames" => (0..n).for_each(|_| {
            sum += black_box(&k.grasp)
                .frames(s)
                .map_or(0.0, |f| f.len() as f64);
        }),
        "gt" => (0..n).for_each(|_| {
            let _ = black_box(&k.grasp).complete_grasp_matrix_t(s, &mut ws.complete);
            sum += ws.complete.get(0, 0);
        }),
        "jt" => (0..n).for_each(|_| {
            let _ = black_box(&k.grasp).complete_hand_jacobian(s, &mut ws.complete);
            sum += ws.complete.max_abs();
        }),
        "selection" => (0..n).for_each(|_| {
            let _ = black_box(&k.grasp).system_into(s, &mut ws.sys);
            sum += ws.sys.g.get(0, 0);
        }),
        "svd" => {
            let m = stack(&sys);
            let mut svd: Box<SvdWorkspace<4096>> = Box::new(SvdWorkspace::new());
            for _ in 0..n {
                sum += svd
                    .compute(black_box(m.as_ref()), s)
                    .map_or(0.0, |i| i.rank as f64);
            }
        }
        "nalgebra-svd" => {
            let d = dmatrix(stack(&sys).as_ref());
            for _ in 0..n {
                sum += black_box(d.clone()).svd(true, true).singular_values[0];
            }
        }
        "subspaces" => (0..n).for_each(|_| {
            sum += subspace::analyze(black_box(sys.as_ref()), s, &mut ws.sub)
                .map_or(0.0, |r| r.rank.g as f64);
        }),
        "nalgebra-subspaces" => (0..n).for_each(|_| {
            sum += nalgebra_subspaces(black_box(&sys.g), black_box(&sys.j))[0] as f64;
        }),
        "lp1" => (0..n).for_each(|_| sum += lp1(black_box(&sys), &mut ws.lp1)),
        "microlp-lp1" => (0..n).for_each(|_| sum += microlp_lp1(black_box(&sys))),
        "form_closure" => (0..n).for_each(|_| {
            sum += closure::form_closure(
                black_box(sys.as_ref()),
                None,
                Lp1Variant::Standard,
                s,
                &grasp_benches::LP,
                &mut ws.lp1,
            )
            .map_or(0.0, |r| r.rank_gn as f64);
        }),
        "lp2" => (0..n).for_each(|_| {
            sum += lp2(black_box(&sys), &k.cone, &mut ws.force).unwrap_or(0.0);
        }),
        "microlp-lp2" => {
            let f = face_rows(&sys, &k.cone);
            (0..n).for_each(|_| sum += microlp_lp2(black_box(&sys), &f));
        }
        "clarabel-lp2" => {
            let f = face_rows(&sys, &k.cone);
            (0..n).for_each(|_| sum += clarabel_lp2(black_box(&sys), &f));
        }
        "lp3" => (0..n).for_each(|_| sum += lp3(black_box(&sys), &mut ws.force).unwrap_or(0.0)),
        "contact_forces" => {
            load_solver(&sys, &k.cone, &mut ws.solver);
            for _ in 0..n {
                sum += contact_forces(black_box(&mut ws.solver)).unwrap_or(0.0);
            }
        }
        "grip_cold" => {
            load_solver(&sys, &k.cone, &mut ws.solver);
            for _ in 0..n {
                sum += grip_cold(black_box(&mut ws.solver)).unwrap_or(0.0);
            }
        }
        "grip_warm" => {
            load_solver(&sys, &k.cone, &mut ws.solver);
            for i in 0..n {
                sum += grip_warm(black_box(&mut ws.solver), i).unwrap_or(0.0);
            }
        }
        "full" => (0..n).for_each(|_| {
            sum += full_analysis(black_box(&k), &mut ws).subspaces.rank.g as f64;
        }),
        "full-exact" => {
            ws.analyzer.set_exact(true);
            (0..n).for_each(|_| {
                sum += full_analysis(black_box(&k), &mut ws).subspaces.rank.g as f64;
            });
        }
        "exact" => {
            // The exact verdict alone, from the subspaces (no LP2 to reuse:
            // every bracket LP is solved).
            let sub = subspace::analyze(sys.as_ref(), s, &mut ws.sub).map_err(|e| e.to_string())?;
            for _ in 0..n {
                sum += exact::exact_closure(
                    black_box(sys.as_ref()),
                    &sub,
                    s,
                    &k.cone,
                    &grasp_benches::LP,
                    &mut ws.force,
                )
                .map_or(0.0, |e| e.generators.unwrap_or(0) as f64);
            }
        }
        _ => return Err(format!("unknown stage {stage}")),
    }
    Ok(sum)
}

fn run(args: &[String]) -> Result<(), String> {
    match args.first().map(String::as_str) {
        Some("icount") => {
            let [_, stage, name, n] = args else {
                return Err("usage: grasp-bench icount STAGE CASE N".into());
            };
            let n: usize = n.parse().map_err(|_| format!("bad N {n}"))?;
            let sum = icount(stage, name, n)?;
            println!("{stage} {name} {n} checksum {sum}");
            Ok(())
        }
        Some("stages") => {
            for (stage, name) in report::icount_stages() {
                println!("{stage} {name}");
            }
            Ok(())
        }
        Some("export") => {
            let out = args.get(1).ok_or("usage: grasp-bench export OUT.json")?;
            let json = report::export_cases()?;
            std::fs::write(out, json).map_err(|e| format!("{out}: {e}"))
        }
        Some("scaling") => {
            let target = target_dir(args.get(1));
            let out = args.get(2).map_or("docs/bench", String::as_str);
            let fits = report::scaling(&target, out)?;
            for f in fits {
                println!("{}", f.sentence());
            }
            Ok(())
        }
        Some("readme") => {
            let target = target_dir(args.get(1));
            let out = args.get(2).map_or("docs/bench", String::as_str);
            let readme = args.get(3).map_or("README.md", String::as_str);
            report::readme(&target, out, readme)
        }
        _ => Err(
            "usage: grasp-bench icount|stages|export|scaling|readme (see --help in the source)"
                .into(),
        ),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("grasp-bench: {e}");
            ExitCode::from(2)
        }
    }
}
