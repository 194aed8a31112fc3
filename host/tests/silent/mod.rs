//! No silent wrong answers (issue 19): every input that used to give a
//! wrong or meaningless answer without a word is now an error or a warning,
//! each tested with its message. Part of the `bad_input` test binary.

use crate::common::{analyze, fixtures_dir, grasp, rejects_text, tmp};
use crate::{BASE, MATRICES, accepts, rejects};

/// (exit code, stdout, stderr) of `grasp ARGS`.
fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = grasp(args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn hf_or_sf_without_mu_is_an_error() {
    rejects(
        "hf-no-mu",
        "model = \"HF\"\nmu = 0.5\n",
        "model = \"HF\"\n",
        &["contact.1.mu", "HF contact needs `mu`", "mu = 0.0", "PwoF"],
    );
    rejects(
        "sf-no-mu",
        "model = \"SF\"\nmu = 0.5\n",
        "model = \"SF\"\n",
        &["contact.2.mu", "SF contact needs `mu`"],
    );
    rejects_text(
        "matrices-no-mu",
        &MATRICES.replacen("model = \"HF\"\nmu = 0.5\n", "model = \"HF\"\n", 1),
        &[],
        &["contact.1.mu", "needs `mu`"],
    );
    // mu = 0 written is accepted, and a PwoF contact needs no mu.
    accepts("hf-mu-0", &BASE.replacen("mu = 0.5", "mu = 0.0", 1), &[]);
    accepts(
        "pwof-no-mu",
        &BASE.replacen("model = \"HF\"\nmu = 0.5\n", "model = \"PwoF\"\n", 1),
        &[],
    );
}

/// A planar base fixture: every vector has two components, a revolute axis three.
const PLANAR: &str = r#"name = "planar"
space = "planar"
object_origin = [0.0, 0.0]

[[contact]]
point = [-1.0, 0.0]
normal = [1.0, 0.0]
tangent = [0.0, 1.0]
model = "HF"
mu = 0.5

[[joint]]
kind = "revolute"
origin = [-2.0, 0.0]
axis = [0.0, 0.0, 1.0]
contacts = [1]

[[joint]]
kind = "prismatic"
axis = [1.0, 0.0]
contacts = [1]
"#;

#[test]
fn wrong_component_count_at_every_vector_key() {
    let spatial = [
        (
            "point = [-1.0, 0.0, 0.0]",
            "point = [-1.0, 0.0]",
            "contact.1.point",
        ),
        (
            "normal = [1.0, 0.0, 0.0]",
            "normal = [1.0, 0.0]",
            "contact.1.normal",
        ),
        (
            "tangent = [0.0, 1.0, 0.0]",
            "tangent = [0.0, 1.0]",
            "contact.1.tangent",
        ),
        (
            "origin = [-2.0, 0.0, 0.0]",
            "origin = [-2.0, 0.0]",
            "joint.1.origin",
        ),
        (
            "axis = [0.0, 0.0, 1.0]",
            "axis = [0.0, 0.0]",
            "joint.1.axis",
        ),
        (
            "space = \"spatial\"",
            "space = \"spatial\"\nobject_origin = [0.0, 0.0]",
            "object_origin",
        ),
    ];
    for (k, (from, to, key)) in spatial.into_iter().enumerate() {
        rejects(
            &format!("spatial-count-{k}"),
            from,
            to,
            &[key, "expected 3 numbers, found 2"],
        );
    }
    accepts("planar", PLANAR, &[]);
    let planar = [
        (
            "point = [-1.0, 0.0]",
            "point = [-1.0, 0.0, 0.0]",
            "contact.1.point",
            "2",
            "3",
        ),
        (
            "normal = [1.0, 0.0]",
            "normal = [1.0, 0.0, 0.0]",
            "contact.1.normal",
            "2",
            "3",
        ),
        (
            "tangent = [0.0, 1.0]",
            "tangent = [0.0, 1.0, 0.0]",
            "contact.1.tangent",
            "2",
            "3",
        ),
        (
            "origin = [-2.0, 0.0]",
            "origin = [-2.0, 0.0, 0.0]",
            "joint.1.origin",
            "2",
            "3",
        ),
        (
            "axis = [0.0, 0.0, 1.0]",
            "axis = [0.0, 1.0]",
            "joint.1.axis",
            "3",
            "2",
        ),
        (
            "axis = [1.0, 0.0]",
            "axis = [1.0, 0.0, 0.0]",
            "joint.2.axis",
            "2",
            "3",
        ),
        (
            "object_origin = [0.0, 0.0]",
            "object_origin = [0.0, 0.0, 0.0]",
            "object_origin",
            "2",
            "3",
        ),
    ];
    for (k, (from, to, key, want, found)) in planar.into_iter().enumerate() {
        assert!(PLANAR.contains(from), "{from}");
        rejects_text(
            &format!("planar-count-{k}"),
            &PLANAR.replacen(from, to, 1),
            &[],
            &[key, &format!("expected {want} numbers, found {found}")],
        );
    }
}

#[test]
fn an_outward_normal_warns_naming_the_contact() {
    // Contact 2 at (1, 0, 0) with normal +x points away from the origin.
    let text = BASE.replacen("normal = [-1.0, 0.0, 0.0]", "normal = [1.0, 0.0, 0.0]", 1);
    let (code, out, err, _) = analyze("outward", &text, &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("warning: contact 2: the normal points away from the object origin"),
        "{err}"
    );
    assert!(!err.contains("contact 1"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let w = v["warnings"].as_array().expect("warnings");
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].as_str().unwrap().starts_with("contact 2:"), "{w:?}");
    // The text report warns on stderr too; inward normals do not warn.
    let p = tmp("outward-text.toml", &text);
    let (code, _, err) = run(&["analyze", p.to_str().unwrap()]);
    assert_eq!(code, Some(0));
    assert!(err.contains("contact 2: the normal points away"), "{err}");
    let (_, out, err, _) = analyze("inward", BASE, &[]);
    assert!(err.is_empty(), "{err}");
    assert!(!out.contains("warnings"), "{out}");
}

/// Column `k` (0-based) of a sweep's CSV rows.
fn column(csv: &str, k: usize) -> Vec<&str> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').nth(k).unwrap())
        .collect()
}

/// `grasp sweep fixtures/FILE ARGS` (ARGS split at spaces).
fn sweep(file: &str, args: &str) -> (Option<i32>, String, String) {
    let p = fixtures_dir().join(file);
    let mut all = vec!["sweep", p.to_str().unwrap()];
    all.extend(args.split_whitespace());
    run(&all)
}

#[test]
fn sweep_generators_must_be_integers() {
    let (code, out, err) = sweep(
        "example-3-hyperstatic.toml",
        "--set cone.generators --from 4 --to 5 --steps 3",
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("cone.generators = 4.5: not an integer"),
        "{err}"
    );
    let (code, out, err) = sweep(
        "example-3-hyperstatic.toml",
        "--set cone.generators --from 4 --to 6 --steps 3",
    );
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(column(&out, 0), ["4", "5", "6"]);
}

#[test]
fn sweeping_a_value_that_cannot_change_the_result_warns() {
    // sphere-frictionless: every contact is PwoF, so mu is not used.
    let (code, out, err) = sweep(
        "sphere-frictionless.toml",
        "--set contact.1.mu --from 0 --to 1 --steps 3",
    );
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains(
            "warning: --set contact.1.mu: contact 1 is PwoF, whose mu cannot change the result"
        ),
        "{err}"
    );
    let rest: Vec<&str> = out
        .lines()
        .skip(1)
        .map(|l| l.split_once(',').unwrap().1)
        .collect();
    assert!(rest.windows(2).all(|w| w[0] == w[1]), "{out}");
    // Torsion of an HF contact (example-1-sf-hf's contact 2) warns as well.
    let (_, _, err) = sweep(
        "example-1-sf-hf.toml",
        "--set contact.2.torsion --from 0 --to 1 --steps 2",
    );
    assert!(
        err.contains("contact 2 is HF, whose torsion cannot change"),
        "{err}"
    );
}

#[test]
fn set_may_be_repeated() {
    // Example 1 Part 6: frictional form closure needs mu_1 > 0.75 and
    // mu_2 > 0.75. Starting from mu = (0.74, 0.76), raising mu_2 alone never
    // closes; raising both to 0.76 does.
    let both = "--set contact.1.mu --set contact.2.mu --from 0.74 --to 0.76 --steps 2";
    let (code, out, err) = sweep("example-1-part-6-mu-074-076.toml", both);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(column(&out, 4), ["false", "true"], "{out}");
    let one = "--set contact.2.mu --from 0.74 --to 0.76 --steps 2";
    let (_, out, _) = sweep("example-1-part-6-mu-074-076.toml", one);
    assert_eq!(column(&out, 4), ["false", "false"], "{out}");
}

#[test]
fn validate_counts_skipped_fixtures_and_exits_2_when_nothing_is_checked() {
    let a = tmp("skip-none/a.toml", BASE);
    tmp(
        "skip-none/b.toml",
        &BASE.replace("name = \"base\"", "name = \"b\""),
    );
    let dir = a.parent().unwrap().to_str().unwrap().to_string();
    let (code, out, err) = run(&["validate", &dir]);
    assert_eq!(code, Some(2), "{out}{err}");
    assert!(
        out.contains("0 checks") && out.contains("2 skipped (no [expect] table)"),
        "{out}"
    );
    assert!(err.contains("nothing was checked"), "{err}");
    let with = format!("{BASE}\n[expect]\ndims = {{ n_nu = 6, n_c = 2, l = 7, n_q = 1 }}\n");
    let a = tmp("skip-some/a.toml", &with);
    tmp("skip-some/b.toml", BASE);
    let dir = a.parent().unwrap().to_str().unwrap().to_string();
    let (code, out, err) = run(&["validate", &dir]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(
        out.contains("1 fixtures, 4 checks: 4 passed, 0 failed; 1 skipped"),
        "{out}"
    );
    assert!(out.contains("b.toml"), "{out}");
}

#[test]
fn an_empty_file_says_so_and_lists_the_required_keys() {
    for (case, text) in [("empty-0", ""), ("empty-comments", "# nothing yet\n\n")] {
        rejects_text(
            case,
            text,
            &[],
            &[
                "the file is empty",
                "`name`",
                "`space`",
                "[[contact]]",
                "`model`",
                "docs/fixtures.md",
            ],
        );
    }
    rejects_text(
        "missing-space",
        "name = \"x\"\n",
        &[],
        &["missing field `space`", "a fixture needs `name`, `space`"],
    );
}

#[test]
fn no_joints_prints_j_as_no_joints() {
    let text = &BASE[..BASE.find("[[joint]]").unwrap()];
    let p = tmp("no-joints.toml", text);
    let (code, out, err) = run(&["analyze", p.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("J =\n  (no joints)\n"), "{out}");
    assert!(!out.contains("[ ]"), "{out}");
    assert!(out.contains("a grasp without joints never has it"), "{out}");
}

#[test]
fn verdicts_say_what_they_mean_and_why_not() {
    let p = fixtures_dir().join("box-seven-contacts.toml");
    let (_, out, _) = run(&["analyze", p.to_str().unwrap()]);
    assert!(
        out.contains("the classical, object-only force closure"),
        "{out}"
    );
    assert!(out.contains("(Definition 10, LP3)"), "{out}");
    let fc = out
        .lines()
        .find(|l| l.starts_with("force closure:"))
        .unwrap();
    assert!(
        fc.contains("force closure: no") && fc.contains("; no: dim N(G) ∩ N(J^T) = 1 > 0"),
        "{fc}"
    );
    assert!(fc.contains("the grasp has no joints"), "{fc}");
    let p = fixtures_dir().join("example-1-part-6-mu-074-076.toml");
    let (_, out, _) = run(&["analyze", p.to_str().unwrap()]);
    let ffc = out
        .lines()
        .find(|l| l.starts_with("frictional form closure:"))
        .unwrap();
    assert!(
        ffc.contains("no (LP2 d* = 0.000000; no: LP2's d* is 0"),
        "{ffc}"
    );
    let fc = out
        .lines()
        .find(|l| l.starts_with("force closure:"))
        .unwrap();
    assert!(fc.contains("no: no frictional form closure"), "{fc}");
}

#[test]
fn an_sf_contact_without_torsion_warns_naming_the_contact() {
    // BASE's contact 2 is SF with torsion 0.1: no warning. Without it (the
    // default 0) or with torsion = 0 written, LP2's torsion rows m_n >= d
    // and -m_n >= d force d* <= 0: a warning, and frictional form closure
    // fails (with 0.1 it holds).
    let (code, out, err, _) = analyze("sf-torsion", BASE, &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(!err.contains("torsion"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["force_closure"]["frictional_form_closure"], true, "{out}");
    for (name, text, default) in [
        (
            "sf-no-torsion",
            BASE.replacen("torsion = 0.1\n", "", 1),
            true,
        ),
        (
            "sf-torsion-0",
            BASE.replacen("torsion = 0.1", "torsion = 0.0", 1),
            false,
        ),
    ] {
        let (code, out, err, _) = analyze(name, &text, &[]);
        assert_eq!(code, Some(0), "{err}");
        let want = "warning: contact 2: an SF contact with torsion = 0";
        assert!(err.contains(want), "{err}");
        assert_eq!(err.contains("(the default)"), default, "{err}");
        assert!(!err.contains("contact 1"), "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let w = v["warnings"].as_array().expect("warnings");
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(
            v["force_closure"]["frictional_form_closure"], false,
            "{out}"
        );
        assert!(
            v["force_closure"]["d_lp2"].as_f64().unwrap() <= 0.0,
            "{out}"
        );
    }
    // A fixture of matrices warns too: one SF contact at the origin with
    // frame (x, y, z), G its four unit wrenches.
    let text = r#"name = "m-sf"
space = "spatial"

[[contact]]
model = "SF"
mu = 0.5

[matrices]
G = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0],
     [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]]
"#;
    let (code, out, err, _) = analyze("m-sf-no-torsion", text, &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("warning: contact 1: an SF contact with torsion = 0 (the default)"),
        "{err}"
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(1), "{out}");
}
