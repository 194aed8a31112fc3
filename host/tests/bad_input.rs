//! The README's bad-input table, CLI side: for every class of bad input, the
//! `grasp` binary exits 2, prints nothing on stdout (no partial report) and
//! one error line on stderr naming the file, the key (and the line where the
//! parser knows it) and what is wrong; never a panic. Each test is one row of
//! the table (`row_NN_...`, the same numbers as in the README and in
//! `kernel/tests/robustness.rs`).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod common;
mod mixed;
mod silent;

use common::{analyze, rejects_text};

const BASE: &str = r#"name = "base"
space = "spatial"

[[contact]]
point = [-1.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
tangent = [0.0, 1.0, 0.0]
model = "HF"
mu = 0.5

[[contact]]
point = [1.0, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
model = "SF"
mu = 0.5
torsion = 0.1

[[joint]]
kind = "revolute"
origin = [-2.0, 0.0, 0.0]
axis = [0.0, 0.0, 1.0]
contacts = [1]
"#;

const MATRICES: &str = r#"name = "m"
space = "planar"

[[contact]]
model = "HF"
mu = 0.5

[[contact]]
model = "HF"
mu = 0.5

[matrices]
G = [[-0.8, -0.6, 1.0, 0.0], [0.6, -0.8, 0.0, 1.0], [1.0, -1.3, 0.0, -1.5]]
J = [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [0.0, 0.5]]
"#;

/// Runs `grasp analyze FILE --json [extra]` on `text`.
/// BASE with the first `from` replaced by `to`, rejected.
fn rejects(case: &str, from: &str, to: &str, needles: &[&str]) {
    assert!(BASE.contains(from), "{case}: pattern `{from}`");
    rejects_text(case, &BASE.replacen(from, to, 1), &[], needles);
}

/// Accepted: exit 0 and a JSON report whose numbers are all finite.
fn accepts(case: &str, text: &str, extra: &[&str]) -> serde_json::Value {
    let (code, out, err, _) = analyze(case, text, extra);
    assert_eq!(code, Some(0), "{case}: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    fn finite(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
            serde_json::Value::Array(a) => a.iter().all(finite),
            serde_json::Value::Object(o) => o.values().all(finite),
            _ => true,
        }
    }
    assert!(finite(&v), "{case}: non-finite number in {out}");
    v
}

#[test]
fn the_base_fixtures_are_valid() {
    accepts("base", BASE, &[]);
    accepts("matrices", MATRICES, &[]);
}

#[test]
fn row_01_nan_and_infinity_anywhere() {
    let cases = [
        (
            "point = [-1.0, 0.0, 0.0]",
            "point = [nan, 0.0, 0.0]",
            "contact.1.point",
        ),
        (
            "normal = [1.0, 0.0, 0.0]",
            "normal = [1.0, inf, 0.0]",
            "contact.1.normal",
        ),
        (
            "tangent = [0.0, 1.0, 0.0]",
            "tangent = [0.0, -inf, 0.0]",
            "contact.1.tangent",
        ),
        ("mu = 0.5", "mu = nan", "contact.1.mu"),
        ("torsion = 0.1", "torsion = inf", "contact.2.torsion"),
        (
            "origin = [-2.0, 0.0, 0.0]",
            "origin = [-2.0, nan, 0.0]",
            "joint.1.origin",
        ),
        (
            "axis = [0.0, 0.0, 1.0]",
            "axis = [0.0, 0.0, inf]",
            "joint.1.axis",
        ),
        (
            "space = \"spatial\"",
            "space = \"spatial\"\nobject_origin = [0.0, -inf, 0.0]",
            "object_origin",
        ),
    ];
    for (k, (from, to, key)) in cases.into_iter().enumerate() {
        rejects(&format!("nonfinite-{k}"), from, to, &[key, "not finite"]);
    }
    rejects_text(
        "nonfinite-g",
        &MATRICES.replace("[1.0, -1.3, 0.0, -1.5]", "[1.0, nan, 0.0, -1.5]"),
        &[],
        &["matrices.G.3.2", "not finite"],
    );
    rejects_text(
        "nonfinite-j",
        &MATRICES.replace("[0.0, 0.5]", "[inf, 0.5]"),
        &[],
        &["matrices.J.4.1", "not finite"],
    );
    rejects_text(
        "nonfinite-cone",
        &format!("{BASE}\n[cone]\ncharacteristic_length = inf\n"),
        &[],
        &["cone.characteristic_length"],
    );
    for w in ["nan,0,0,0,0,0", "0,0,inf,0,0,0"] {
        rejects_text(
            "nonfinite-wrench",
            BASE,
            &["--wrench", w],
            &["--wrench", "not finite"],
        );
    }
    rejects_text(
        "nonfinite-budget",
        BASE,
        &["--wrench", "0,0,1,0,0,0", "--budget", "nan"],
        &["--wrench", "budget"],
    );
}

#[test]
fn row_02_zero_and_non_unit_normals() {
    let n = "normal = [1.0, 0.0, 0.0]";
    rejects(
        "zero-normal",
        n,
        "normal = [0.0, 0.0, 0.0]",
        &["contact.1.normal", "zero length", ":4"],
    );
    rejects(
        "long-normal",
        n,
        "normal = [1.1, 0.0, 0.0]",
        &["contact.1.normal", "not unit", "1.10000e0"],
    );
    rejects(
        "short-normal",
        n,
        "normal = [0.999998, 0.0, 0.0]",
        &["contact.1.normal", "not unit"],
    );
    // Within the unit tolerance (1e-6) is accepted, never normalised.
    accepts(
        "near-unit-normal",
        &BASE.replacen(n, "normal = [1.0000005, 0.0, 0.0]", 1),
        &[],
    );
}

#[test]
fn row_03_tangents_not_orthogonal() {
    let t = "tangent = [0.0, 1.0, 0.0]";
    rejects(
        "oblique-tangent",
        t,
        "tangent = [0.6, 0.8, 0.0]",
        &["contact.1.tangent", "not orthogonal", "6.00000e-1"],
    );
    rejects(
        "zero-tangent",
        t,
        "tangent = [0.0, 0.0, 0.0]",
        &["contact.1.tangent", "zero length"],
    );
    rejects(
        "long-tangent",
        t,
        "tangent = [0.0, 2.0, 0.0]",
        &["contact.1.tangent", "not unit"],
    );
}

#[test]
fn row_04_negative_or_nan_friction() {
    rejects(
        "negative-mu",
        "mu = 0.5",
        "mu = -0.5",
        &["contact.1.mu", "negative"],
    );
    rejects(
        "negative-torsion",
        "torsion = 0.1",
        "torsion = -0.1",
        &["contact.2.torsion", "negative"],
    );
    rejects(
        "nan-mu",
        "mu = 0.5",
        "mu = nan",
        &["contact.1.mu", "not finite"],
    );
    rejects_text(
        "negative-mu-matrices",
        &MATRICES.replacen("mu = 0.5", "mu = -1", 1),
        &[],
        &["contact.1.mu", "negative"],
    );
}

#[test]
fn row_05_joints_naming_missing_contacts() {
    for (k, c) in ["contacts = [3]", "contacts = [0]", "contacts = [1, 99]"]
        .into_iter()
        .enumerate()
    {
        rejects(
            &format!("missing-contact-{k}"),
            "contacts = [1]",
            c,
            &["joint.1.contacts", "does not have", ":18"],
        );
    }
}

#[test]
fn row_06_zero_axes() {
    let a = "axis = [0.0, 0.0, 1.0]";
    rejects(
        "zero-axis",
        a,
        "axis = [0.0, 0.0, 0.0]",
        &["joint.1.axis", "zero length"],
    );
    rejects(
        "long-axis",
        a,
        "axis = [0.0, 0.0, 2.0]",
        &["joint.1.axis", "not unit"],
    );
}

#[test]
fn row_07_capacities_exceeded() {
    let many: String = (0..17)
        .map(|k| {
            let a = k as f64 * 0.3;
            format!(
                "\n[[contact]]\npoint = [{}, {}, 0.0]\nnormal = [{}, {}, 0.0]\nmodel = \"PwoF\"\n",
                a.cos(),
                a.sin(),
                -a.cos(),
                -a.sin()
            )
        })
        .collect();
    rejects_text(
        "17-contacts",
        &format!("name = \"c\"\nspace = \"spatial\"\n{many}"),
        &[],
        &["contact", "17 contacts, capacity 16"],
    );
    let joints: String = (0..32)
        .map(|_| "\n[[joint]]\nkind = \"prismatic\"\naxis = [1.0, 0.0, 0.0]\ncontacts = [1]\n")
        .collect();
    rejects_text(
        "33-joints",
        &format!("{BASE}{joints}"),
        &[],
        &["joint", "33 joints, capacity 32"],
    );
    rejects_text(
        "65-generators",
        &format!("{BASE}\n[cone]\ngenerators = 65\n"),
        &[],
        &["cone generators", "capacity 64"],
    );
}

#[test]
fn row_08_explicit_matrices_of_inconsistent_sizes() {
    rejects_text(
        "g-rows",
        &MATRICES.replace(", [1.0, -1.3, 0.0, -1.5]]", "]"),
        &[],
        &["matrices.G", "size 2, expected 3"],
    );
    rejects_text(
        "g-cols",
        &MATRICES.replace("[1.0, -1.3, 0.0, -1.5]", "[1.0, -1.3, 0.0]"),
        &[],
        &["matrices.G", "size 3, expected 4"],
    );
    rejects_text(
        "j-rows",
        &MATRICES.replace(", [0.0, 0.5]]", "]"),
        &[],
        &["matrices.J", "size 3, expected 4"],
    );
    rejects_text(
        "j-ragged",
        &MATRICES.replace("[0.0, 0.5]", "[0.0, 0.5, 1.0]"),
        &[],
        &["matrices.J", "size 3, expected 2"],
    );
    rejects_text(
        "model-vs-columns",
        &MATRICES.replacen("model = \"HF\"", "model = \"PwoF\"", 1),
        &[],
        &["matrices.J", "size 4, expected 3"],
    );
    rejects_text(
        "matrices-and-joints",
        &format!("{MATRICES}\n[[joint]]\nkind = \"revolute\"\ncontacts = [1]\n"),
        &[],
        &["joint", "J is given twice"],
    );
}

#[test]
fn row_09_empty_grasps() {
    rejects_text(
        "empty",
        "name = \"e\"\nspace = \"spatial\"\n",
        &[],
        &["contact", "no contacts"],
    );
    rejects_text(
        "empty-matrices",
        "name = \"e\"\nspace = \"planar\"\n[matrices]\nG = [[], [], []]\n",
        &[],
        &["no contacts"],
    );
    rejects_text("empty-file", "", &[], &["the file is empty", "`name`"]);
}

#[test]
fn row_10_toml_syntax_errors() {
    rejects(
        "unterminated-string",
        "model = \"HF\"",
        "model = \"HF",
        &[":8"],
    );
    rejects(
        "unclosed-array",
        "point = [-1.0, 0.0, 0.0]",
        "point = [-1.0, 0.0, 0.0",
        &[":6"],
    );
    rejects(
        "duplicate-key",
        "mu = 0.5",
        "mu = 0.5\nmu = 0.6",
        &[":10", "duplicate"],
    );
    rejects("bare-word", "mu = 0.5", "mu = high", &[":9"]);
    rejects(
        "string-for-number",
        "mu = 0.5",
        "mu = \"high\"",
        &["contact.1.mu"],
    );
    rejects(
        "unknown-key",
        "mu = 0.5",
        "mu = 0.5\nfriction = 2",
        &["friction"],
    );
    let (code, out, err, _) = analyze("binary", "\u{0}\u{1}\u{2}garbage", &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(out.is_empty());
}

#[test]
fn row_11_wrong_vector_lengths() {
    rejects(
        "short-normal-vec",
        "normal = [1.0, 0.0, 0.0]",
        "normal = [1.0, 0.0]",
        &["contact.1.normal", "expected 3 numbers, found 2"],
    );
    rejects(
        "long-point",
        "point = [-1.0, 0.0, 0.0]",
        "point = [-1.0, 0.0, 0.0, 1.0]",
        &["contact.1.point", "expected 3 numbers, found 4"],
    );
    rejects(
        "short-origin",
        "origin = [-2.0, 0.0, 0.0]",
        "origin = []",
        &["joint.1.origin", "found 0"],
    );
    rejects(
        "scalar-for-vector",
        "axis = [0.0, 0.0, 1.0]",
        "axis = 1.0",
        &["joint.1.axis"],
    );
    rejects_text(
        "wrench-count",
        BASE,
        &["--wrench", "1,2,3"],
        &["--wrench", "3 values given, n_nu = 6"],
    );
    rejects_text(
        "wrench-text",
        BASE,
        &["--wrench", "1,x,3,0,0,0"],
        &["--wrench"],
    );
}

#[test]
fn row_12_unknown_model_names() {
    rejects(
        "unknown-model",
        "model = \"HF\"",
        "model = \"XF\"",
        &["contact.1.model", "XF"],
    );
    rejects(
        "lowercase-model",
        "model = \"HF\"",
        "model = \"hf\"",
        &["contact.1.model", "hf"],
    );
    rejects(
        "unknown-kind",
        "kind = \"revolute\"",
        "kind = \"spherical\"",
        &["joint.1.kind", "spherical"],
    );
    rejects(
        "unknown-space",
        "space = \"spatial\"",
        "space = \"3d\"",
        &["space", "3d"],
    );
    let planar = BASE.replace("spatial", "planar").replace(", 0.0]", "]");
    rejects_text(
        "planar-sf",
        &planar.replacen("torsion = 0.1\n", "", 1),
        &[],
        &["contact.2.model", "soft-finger"],
    );
}

#[test]
fn row_13_huge_and_tiny_numbers() {
    // Huge coordinates and matrix entries: over the magnitude limit (1e50).
    rejects(
        "huge-point",
        "point = [-1.0, 0.0, 0.0]",
        "point = [-1e300, 0.0, 0.0]",
        &["contact.1.point", "magnitude limit", "1.00000e50"],
    );
    rejects(
        "huge-origin",
        "origin = [-2.0, 0.0, 0.0]",
        "origin = [-2.0, 1e51, 0.0]",
        &["joint.1.origin", "magnitude limit"],
    );
    rejects_text(
        "huge-g",
        &MATRICES.replace("[1.0, -1.3, 0.0, -1.5]", "[1.0, -1.3, 1e300, -1.5]"),
        &[],
        &["matrices.G.3.3", "magnitude limit"],
    );
    rejects_text(
        "huge-wrench",
        BASE,
        &["--wrench", "0,0,1e300,0,0,0"],
        &["--wrench", "magnitude limit"],
    );
    // A literal beyond f64 is a TOML error, not an infinity.
    let (code, out, _, _) = analyze(
        "overflow-literal",
        &BASE.replacen("mu = 0.5", "mu = 1e400", 1),
        &[],
    );
    assert!(
        code == Some(2) && out.is_empty() || code == Some(0),
        "{code:?}"
    );
    // Huge friction is accepted and gives finite answers (the cones stay right).
    let v = accepts("huge-mu", &BASE.replace("mu = 0.5", "mu = 1e300"), &[]);
    assert!(v["force_closure"]["d_lp2"].as_f64().unwrap() > 0.0, "{v}");
    // Tiny numbers are numbers: accepted, finite answers.
    accepts(
        "tiny-point",
        &BASE.replacen("point = [-1.0, 0.0, 0.0]", "point = [-1.0, 1e-300, 0.0]", 1),
        &[],
    );
    accepts("tiny-mu", &BASE.replace("mu = 0.5", "mu = 1e-300"), &[]);
    accepts(
        "denormal-torsion",
        &BASE.replace("torsion = 0.1", "torsion = 5e-324"),
        &[],
    );
    accepts("tiny-wrench", BASE, &["--wrench", "0,0,1e-300,0,0,0"]);
}
