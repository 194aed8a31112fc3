//! Helpers shared by the `grasp` binary's integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `grasp` binary.
pub fn grasp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grasp"))
        .args(args)
        .output()
        .expect("run grasp")
}

/// The committed chapter fixtures.
pub fn fixtures_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures")
}

/// Writes `text` to `name` (may contain a subdirectory) in this process's
/// scratch directory.
pub fn tmp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("grasp-tests-{}", std::process::id()));
    let p = dir.join(name);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(&p, text).unwrap();
    p
}

/// `grasp analyze CASE.toml --json EXTRA..` on `text`: (exit code, stdout,
/// stderr, file name).
pub fn analyze(case: &str, text: &str, extra: &[&str]) -> (Option<i32>, String, String, String) {
    let file = format!("{case}.toml");
    let p = tmp(&file, text);
    let mut args = vec!["analyze", p.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    let out = grasp(&args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        file,
    )
}

/// Exit 2, empty stdout, one stderr line naming the file and every needle.
pub fn rejects_text(case: &str, text: &str, extra: &[&str], needles: &[&str]) {
    let (code, out, err, file) = analyze(case, text, extra);
    assert_eq!(code, Some(2), "{case}: {err}");
    assert!(out.is_empty(), "{case}: partial report: {out}");
    assert!(err.starts_with("error: "), "{case}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{case}: {err}");
    assert!(err.contains(&file), "{case}: file not named: {err}");
    assert!(!err.contains("panicked"), "{case}: {err}");
    for n in needles {
        assert!(err.contains(n), "{case}: `{n}` missing in: {err}");
    }
}

/// The report's JSON Schema (docs/report.schema.json), compiled.
pub fn report_validator() -> jsonschema::Validator {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/report.schema.json");
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
    jsonschema::validator_for(&schema).expect("the schema compiles")
}

/// Asserts `report` validates, listing every error with its place.
pub fn assert_valid(v: &jsonschema::Validator, case: &str, report: &serde_json::Value) {
    let errors: Vec<String> = v
        .iter_errors(report)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect();
    assert!(errors.is_empty(), "{case}: {errors:#?}");
}

/// `grasp SUBCOMMAND FILE --json ARGS`, expected to succeed, parsed.
pub fn json_of(subcommand: &str, file: &Path, args: &[&str]) -> serde_json::Value {
    let mut all = vec![subcommand, file.to_str().unwrap(), "--json"];
    all.extend_from_slice(args);
    let out = grasp(&all);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{all:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}
