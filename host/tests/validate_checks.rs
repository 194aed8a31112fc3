//! `grasp validate DIR`'s comparisons can fail: a committed fixture copied
//! into a scratch directory with one `[expect]` value made wrong (a basis, a
//! verdict, d*, a rank) makes `validate` exit 1 with a `MISMATCH` row naming
//! the check; the unmodified copy passes (exit 0), so the failure is the
//! edit's.

mod common;

use common::{fixtures_dir, grasp};
use std::path::PathBuf;

/// A scratch directory holding only `name.toml` with `text`.
fn fixture_dir(case: &str, name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir()
        .join(format!("grasp-validate-{}", std::process::id()))
        .join(case);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(format!("{name}.toml")), text).unwrap();
    dir
}

/// The committed fixture `name` with `from` replaced by `to` (exactly once).
fn edited(name: &str, from: &str, to: &str) -> String {
    let path = fixtures_dir().join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text.matches(from).count(),
        1,
        "{}: `{from}` must occur exactly once",
        path.display()
    );
    text.replacen(from, to, 1)
}

/// `grasp validate DIR`: (exit code, stdout).
fn validate(dir: &std::path::Path) -> (Option<i32>, String) {
    let out = grasp(&["validate", dir.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

/// The table rows of `stdout` that report a mismatch.
fn mismatches(stdout: &str) -> Vec<&str> {
    stdout
        .lines()
        .filter(|l| l.trim_end().ends_with("MISMATCH"))
        .collect()
}

/// Validating `name` with `from` -> `to` fails on exactly one check, the row
/// of `quantity` (returned); without the edit it passes.
fn wrong_value_fails(case: &str, name: &str, from: &str, to: &str, quantity: &str) -> String {
    let good = fixture_dir(&format!("{case}-good"), name, &edited(name, from, from));
    let (code, out) = validate(&good);
    assert_eq!(code, Some(0), "{case}: the unedited fixture fails:\n{out}");
    assert!(mismatches(&out).is_empty(), "{out}");

    let bad = fixture_dir(case, name, &edited(name, from, to));
    let (code, out) = validate(&bad);
    assert_eq!(
        code,
        Some(1),
        "{case}: validate accepted the wrong value:\n{out}"
    );
    let rows = mismatches(&out);
    assert_eq!(rows.len(), 1, "{case}: one check should fail:\n{out}");
    let cols: Vec<&str> = rows[0].split_whitespace().collect();
    assert_eq!(cols.get(1).copied(), Some(quantity), "{case}: {}", rows[0]);
    assert!(
        out.contains("1 failed"),
        "{case}: the summary does not count the failure:\n{out}"
    );
    rows[0].to_string()
}

#[test]
fn wrong_rank_fails() {
    let _ = wrong_value_fails(
        "rank",
        "planar-four-contact-closed",
        "rank = { G = 3 }",
        "rank = { G = 2 }",
        "rank.G",
    );
}

#[test]
fn wrong_form_closure_verdict_fails() {
    let _ = wrong_value_fails(
        "verdict",
        "planar-four-contact-closed",
        "form_closure = true",
        "form_closure = false",
        "form_closure",
    );
}

#[test]
fn wrong_force_closure_verdict_fails() {
    let _ = wrong_value_fails(
        "force-verdict",
        "example-1-sf-hf",
        "force_closure = true",
        "force_closure = false",
        "force_closure",
    );
}

/// d* = 0.75 (the fixture's comment derives it); 0.75 + 1e-8 is outside
/// validate's 1e-9 and must fail, so must a value far off.
#[test]
fn wrong_form_closure_d_fails() {
    for (k, to) in ["form_closure_d = 0.75000001", "form_closure_d = 0.5"]
        .into_iter()
        .enumerate()
    {
        let _ = wrong_value_fails(
            &format!("d-{k}"),
            "planar-four-contact-closed",
            "form_closure_d = 0.75",
            to,
            "form_closure.d",
        );
    }
}

/// N(G) of Example 1 (28.67) is spanned by (0.57, -0.42, 0, 0, 0.57, 0.42, 0);
/// with the sign of one entry flipped the published vector is at distance
/// ~0.6 from the computed subspace, far above the bound 0.01 sqrt(7).
#[test]
fn wrong_basis_fails() {
    let _ = wrong_value_fails(
        "basis",
        "example-1-sf-hf",
        "vectors = [[0.57, -0.42, 0.0, 0.0, 0.57, 0.42, 0.0]]",
        "vectors = [[0.57, 0.42, 0.0, 0.0, 0.57, 0.42, 0.0]]",
        "N(G)",
    );
}

/// G^T of Example 1 (28.65) with one entry off by 0.01: far above the
/// fixture's matrix tolerance (1e-9).
#[test]
fn wrong_matrix_fails() {
    let _ = wrong_value_fails(
        "matrix",
        "example-1-sf-hf",
        "  [0.8, 0.6, 0.0, 0.0, 0.0, 0.0],",
        "  [0.8, 0.61, 0.0, 0.0, 0.0, 0.0],",
        "G^T",
    );
}

/// A published matrix of the wrong shape fails, and the row shows both
/// shapes: G^T of Example 1 is 7 x 6; without its first row, 6 x 6.
#[test]
fn wrong_matrix_shape_fails() {
    let row = wrong_value_fails(
        "shape",
        "example-1-sf-hf",
        "  [0.8, 0.6, 0.0, 0.0, 0.0, 0.0],\n",
        "",
        "G^T",
    );
    assert!(row.contains("6 x 6") && row.contains("7 x 6"), "{row}");
}

/// `rank.GJ` is compared: the computed rank(GJ) (read from `grasp analyze
/// --json`; what is under test is validate's lookup of the key, not the
/// rank) passes, one more fails.
#[test]
fn rank_gj_is_compared() {
    let name = "planar-four-contact-closed";
    let path = fixtures_dir().join(format!("{name}.toml"));
    let out = grasp(&["analyze", path.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let gj = v["rank"]["GJ"].as_u64().unwrap();
    let from = "rank = { G = 3 }";
    let good = fixture_dir(
        "gj-good",
        name,
        &edited(name, from, &format!("rank = {{ G = 3, GJ = {gj} }}")),
    );
    let (code, out) = validate(&good);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("rank.GJ"), "{out}");
    let _ = wrong_value_fails(
        "gj",
        name,
        from,
        &format!("rank = {{ G = 3, GJ = {} }}", gj + 1),
        "rank.GJ",
    );
}

/// `validate --markdown`: one row per fixture with the number of checks,
/// the kinds compared and the result. The fixture's [expect] has dims (4
/// checks), rank.G, form_closure and form_closure_d: 7 checks of 3 kinds.
#[test]
fn markdown_summarises_each_fixture() {
    let name = "planar-four-contact-closed";
    let from = "rank = { G = 3 }";
    let good = fixture_dir("md-good", name, &edited(name, from, from));
    let bad = fixture_dir("md-bad", name, &edited(name, from, "rank = { G = 2 }"));
    for (dir, result, code) in [(good, "all agree", 0), (bad, "1 MISMATCH", 1)] {
        let out = grasp(&["validate", dir.to_str().unwrap(), "--markdown"]);
        assert_eq!(out.status.code(), Some(code));
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.starts_with(
                "| fixture | checks | quantities compared | result |\n|---|---|---|---|\n"
            ),
            "{text}"
        );
        let row = format!("| {name} | 7 | dims, rank, form_closure | {result} |");
        assert!(text.contains(&row), "`{row}` missing in:\n{text}");
    }
}
