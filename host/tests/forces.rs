//! `grasp forces`: on every chapter fixture with a gravity wrench (both
//! objectives), the report matches the schema and a resisted answer is
//! checked here from the report's own G and J: G lambda = -g, tau = J^T
//! lambda, the grip is the sum of the normal components, and each friction
//! use is at most 1 / s. The README's worked example ("Holding an object")
//! against its hand calculation.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod common;

use common::{fixtures_dir, grasp};
use serde_json::Value;

/// `grasp forces FILE --json ARGS`, parsed.
fn forces(file: &std::path::Path, args: &[&str]) -> Value {
    common::json_of("forces", file, args)
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(nums).collect()
}

/// Checks a resisted answer against the report's G, J and contacts.
fn check_resisted(case: &str, report: &Value, safety: f64) {
    let f = &report["forces"];
    let (g, lambda, tau) = (nums(&f["g"]), nums(&f["lambda"]), nums(&f["tau"]));
    let gm = matrix(&report["G"]);
    let scale = 1.0 + lambda.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    for (a, row) in gm.iter().enumerate() {
        let s: f64 = row.iter().zip(&lambda).map(|(x, y)| x * y).sum();
        assert!(
            (s + g[a]).abs() < 1e-8 * scale,
            "{case}: (G lambda + g)[{a}] = {}",
            s + g[a]
        );
    }
    let jm = matrix(&report["J"]);
    for (q, t) in tau.iter().enumerate() {
        let s: f64 = jm.iter().zip(&lambda).map(|(row, x)| row[q] * x).sum();
        assert!((s - t).abs() < 1e-9 * scale, "{case}: tau[{q}]");
    }
    let mut grip = 0.0;
    for c in report["contacts"].as_array().unwrap() {
        let first = c["columns"][0].as_u64().unwrap() as usize - 1;
        grip += lambda[first];
    }
    let reported = f["grip"].as_f64().unwrap();
    assert!(
        (grip - reported).abs() < 1e-9 * scale,
        "{case}: grip {reported}, sum {grip}"
    );
    if f["objective"] == "grip" {
        for u in f["friction_use"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(Value::as_f64)
        {
            assert!(
                u <= 1.0 / safety + 1e-7,
                "{case}: friction use {u} > 1 / {safety}"
            );
        }
    }
}

#[test]
fn forces_on_every_fixture_with_gravity() {
    let v = common::report_validator();
    let (mut n, mut resisted) = (0, 0);
    for e in std::fs::read_dir(fixtures_dir()).unwrap() {
        let p = e.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        let planar = text.contains("space = \"planar\"");
        // Gravity on a unit mass, z up (planar: y up).
        let w = if planar {
            "0,-9.81,0"
        } else {
            "0,0,-9.81,0,0,0"
        };
        for args in [
            vec!["--wrench", w],
            vec!["--wrench", w, "--safety", "1.5", "--tau-max", "100"],
            vec!["--wrench", w, "--objective", "margin"],
        ] {
            let case = format!("{} {args:?}", p.display());
            let r = forces(&p, &args);
            common::assert_valid(&v, &case, &r);
            let f = &r["forces"];
            match f["status"].as_str().unwrap() {
                "resisted" => {
                    resisted += 1;
                    let s = if args.contains(&"1.5") { 1.5 } else { 1.0 };
                    check_resisted(&case, &r, s);
                    assert!(f.get("reason").is_none(), "{case}");
                }
                "cannot_resist" => assert!(!f["reason"].as_array().unwrap().is_empty(), "{case}"),
                other => panic!("{case}: status {other}"),
            }
        }
        n += 1;
    }
    assert!(
        n >= 25 && resisted >= 20,
        "{n} fixtures, {resisted} resisted"
    );
}

/// README "Holding an object": a 0.5 kg cube in the parallel jaw at s =
/// 1.5. By hand: each pad carries W / 2 = 2.4525 N tangentially and needs
/// lambda_n = s (W / 2) / mu = 1.5 * 2.4525 / 0.5 = 7.3575 N; grip 14.715 N;
/// each prismatic jaw carries its pad's normal force, tau = (7.3575, 7.3575).
#[test]
fn the_readme_parallel_jaw() {
    let p = fixtures_dir().join("newcomer-parallel-jaw-cube.toml");
    let r = forces(&p, &["--wrench", "0,-4.905,0,0,0,0", "--safety", "1.5"]);
    let f = &r["forces"];
    assert_eq!(f["status"], "resisted");
    let grip = f["grip"].as_f64().unwrap();
    assert!((grip - 14.715).abs() < 1e-9, "grip {grip}");
    for t in nums(&f["tau"]) {
        assert!((t - 7.3575).abs() < 1e-9, "tau {t}");
    }
    let lambda = nums(&f["lambda"]);
    for (k, e) in [7.3575, 2.4525, 0.0, 0.0, 7.3575, 2.4525, 0.0, 0.0]
        .iter()
        .enumerate()
    {
        assert!((lambda[k] - e).abs() < 1e-9, "lambda[{k}] = {}", lambda[k]);
    }
    // The text the README shows.
    let out = grasp(&[
        "forces",
        p.to_str().unwrap(),
        "--wrench",
        "0,-4.905,0,0,0,0",
        "--safety",
        "1.5",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let readme = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"),
    )
    .unwrap();
    assert!(readme.contains(&text), "README's output is stale:\n{text}");
    // A jaw limited below 7.3575 N cannot hold it.
    let r = forces(
        &p,
        &[
            "--wrench",
            "0,-4.905,0,0,0,0",
            "--safety",
            "1.5",
            "--tau-max",
            "7",
        ],
    );
    assert_eq!(r["forces"]["status"], "cannot_resist");
}

#[test]
fn bad_arguments_are_usage_errors() {
    let p = fixtures_dir().join("newcomer-parallel-jaw-cube.toml");
    let f = p.to_str().unwrap();
    for (args, needle) in [
        (vec!["--wrench", "0,1"], "n_nu = 6"),
        (
            vec!["--wrench", "0,-1,0,0,0,0", "--budget", "3"],
            "--objective margin",
        ),
        (
            vec!["--wrench", "0,-1,0,0,0,0", "--tau-max", "1,2,3"],
            "n_q = 2",
        ),
        (
            vec!["--wrench", "0,-1,0,0,0,0", "--safety", "0.5"],
            "safety",
        ),
        (
            vec!["--wrench", "0,-1,0,0,0,0", "--fmax", "-1"],
            "contact 1: f_max",
        ),
    ] {
        let mut all = vec!["forces", f];
        all.extend_from_slice(&args);
        let out = grasp(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
