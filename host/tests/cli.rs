//! The `grasp` binary end to end: JSON for every fixture, exit codes, and a
//! named error (never a panic or a partial report) for every malformed input.

mod common;

use common::{fixtures_dir, grasp, rejects_text, tmp};

#[test]
fn analyze_json_for_every_fixture() {
    let mut n = 0;
    for e in std::fs::read_dir(fixtures_dir()).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let out = grasp(&["analyze", p.to_str().unwrap(), "--json"]);
        assert!(
            out.status.success(),
            "{}: {}",
            p.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
        let d = &v["dims"];
        let (n_nu, l, n_q) = (
            d["n_nu"].as_u64().unwrap() as usize,
            d["l"].as_u64().unwrap() as usize,
            d["n_q"].as_u64().unwrap() as usize,
        );
        let g = v["G"].as_array().unwrap();
        assert_eq!(g.len(), n_nu);
        assert!(g.iter().all(|r| r.as_array().unwrap().len() == l));
        let j = v["J"].as_array().unwrap();
        if n_q > 0 {
            assert_eq!(j.len(), l);
            assert!(j.iter().all(|r| r.as_array().unwrap().len() == n_q));
        }
        assert!(v["name"].is_string());
        n += 1;
    }
    // Every shipped fixture was analysed (the next test proves the shipped
    // set is exactly the directory), and none of the 25 committed ones was lost.
    assert_eq!(n, grasp_host::builtin::FILES.len(), "analysed {n} fixtures");
    assert!(n >= 25, "found {n} fixtures, 25 are committed");
}

#[test]
fn builtin_fixtures_are_exactly_the_fixture_directory() {
    let mut on_disk: Vec<String> = std::fs::read_dir(fixtures_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    on_disk.sort();
    let mut built: Vec<String> = grasp_host::builtin::FILES
        .iter()
        .map(|(n, _)| n.to_string())
        .collect();
    built.sort();
    assert_eq!(on_disk, built, "regenerate host/src/builtin.rs");
    for (name, text) in grasp_host::builtin::FILES {
        let disk = std::fs::read_to_string(fixtures_dir().join(name)).unwrap();
        assert_eq!(&disk, text);
    }
}

#[test]
fn validate_builtin_passes_and_a_wrong_expectation_fails() {
    let out = grasp(&["validate"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains(" 0 failed"));
    assert!(text.contains("example-3-hyperstatic"));

    let good = std::fs::read_to_string(fixtures_dir().join("example-3-hyperstatic.toml")).unwrap();
    let bad = good.replace("l = 9, n_q = 3", "l = 9, n_q = 4");
    assert_ne!(good, bad);
    let dir = tmp("wrong/example-3-wrong.toml", "");
    std::fs::write(&dir, bad).unwrap();
    let out = grasp(&["validate", dir.parent().unwrap().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("dims.n_q") && text.contains("MISMATCH"),
        "{text}"
    );
}

const BASE: &str = r#"name = "bad"
space = "spatial"

[[contact]]
point = [-1.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
model = "HF"
mu = 0.5

[[contact]]
point = [1.0, 0.0, 0.0]
normal = [-1.0, 0.0, 0.0]
model = "HF"
mu = 0.5

[[joint]]
kind = "revolute"
origin = [-2.0, 0.0, 0.0]
axis = [0.0, 0.0, 1.0]
contacts = [1]
"#;

/// Runs `analyze` on BASE with one replacement and checks exit 2, an empty
/// stdout and a message naming the file and every `needles` string.
fn rejects(case: &str, from: &str, to: &str, needles: &[&str]) {
    let text = if from.is_empty() {
        format!("{BASE}{to}")
    } else {
        assert!(BASE.contains(from), "{case}: pattern");
        BASE.replacen(from, to, 1)
    };
    rejects_text(case, &text, &[], needles);
}

#[test]
fn malformed_inputs_exit_2_with_a_named_error() {
    let n1 = "normal = [1.0, 0.0, 0.0]";
    rejects(
        "nan-normal",
        n1,
        "normal = [nan, 0.0, 0.0]",
        &["contact.1.normal", "not finite", ":4"],
    );
    rejects(
        "inf-point",
        "point = [1.0, 0.0, 0.0]",
        "point = [inf, 0.0, 0.0]",
        &["contact.2.point", "not finite"],
    );
    rejects(
        "zero-normal",
        n1,
        "normal = [0.0, 0.0, 0.0]",
        &["contact.1.normal", "zero length"],
    );
    rejects(
        "non-unit-normal",
        n1,
        "normal = [1.1, 0.0, 0.0]",
        &["contact.1.normal", "not unit"],
    );
    rejects(
        "tangent-not-orthogonal",
        n1,
        "normal = [1.0, 0.0, 0.0]\ntangent = [0.6, 0.8, 0.0]",
        &["contact.1.tangent", "orthogonal"],
    );
    rejects(
        "negative-mu",
        "mu = 0.5",
        "mu = -0.5",
        &["contact.1.mu", "negative"],
    );
    rejects(
        "nan-mu",
        "mu = 0.5",
        "mu = nan",
        &["contact.1.mu", "not finite"],
    );
    rejects(
        "missing-contact",
        "contacts = [1]",
        "contacts = [3]",
        &["joint.1.contacts", "contact 3"],
    );
    rejects(
        "zero-axis",
        "axis = [0.0, 0.0, 1.0]",
        "axis = [0.0, 0.0, 0.0]",
        &["joint.1.axis", "zero length"],
    );
    rejects(
        "short-vector",
        n1,
        "normal = [1.0, 0.0]",
        &["contact.1.normal", "expected 3 numbers"],
    );
    rejects(
        "unknown-model",
        "model = \"HF\"",
        "model = \"XF\"",
        &["contact.1.model", "XF"],
    );
    rejects(
        "unknown-key",
        "mu = 0.5",
        "mu = 0.5\nfriction = 2",
        &["friction"],
    );
    rejects("missing-key", "space = \"spatial\"\n", "", &["space"]);
    rejects("syntax", "model = \"HF\"", "model = \"HF", &[":7"]);
    rejects(
        "string-for-number",
        "mu = 0.5",
        "mu = \"high\"",
        &["contact.1.mu"],
    );
    let planar = BASE.replace("spatial", "planar").replace(", 0.0]", "]");
    rejects_text(
        "planar-sf",
        &planar.replacen("\"HF\"", "\"SF\"", 1),
        &[],
        &["contact.1.model", "soft-finger"],
    );
    rejects_text(
        "planar-z",
        &planar.replacen("[-1.0, 0.0]", "[-1.0, 0.0, 0.5]", 1),
        &[],
        &["contact.1.point", "expected 2 numbers, found 3"],
    );
    let many: String = (0..17)
        .map(|k| {
            let a = k as f64 * 0.3;
            format!(
                "[[contact]]\npoint = [{}, {}, 0.0]\nnormal = [{}, {}, 0.0]\nmodel = \"PwoF\"\n",
                a.cos(),
                a.sin(),
                -a.cos(),
                -a.sin()
            )
        })
        .collect();
    rejects("too-many-contacts", "", &many, &["contact", "capacity 16"]);
    let joints: String = (0..32)
        .map(|_| "[[joint]]\nkind = \"prismatic\"\naxis = [1.0, 0.0, 0.0]\ncontacts = [1]\n")
        .collect();
    rejects("too-many-joints", "", &joints, &["joint", "capacity 32"]);
}

#[test]
fn the_base_fixture_is_valid_and_an_empty_grasp_is_not() {
    let p = tmp("base.toml", BASE);
    let out = grasp(&["analyze", p.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let p = tmp("empty.toml", "name = \"e\"\nspace = \"planar\"\n");
    let out = grasp(&["analyze", p.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no contacts"));
    let out = grasp(&["analyze"]);
    assert_eq!(out.status.code(), Some(2), "usage error");
    let out = grasp(&["analyze", "/nonexistent/x.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.toml"));
}

/// Fig. 28.13 through the CLI: the CSV columns of SPEC.md section 4, d* = 0
/// below mu_1 = 0.75, positive above, non-decreasing, flat from mu_1 = mu_2 = 2.
#[test]
fn sweep_reproduces_figure_28_13() {
    let f = fixtures_dir().join("example-1-fig-28-13.toml");
    let csv = tmp("sweep/fig.csv", "");
    let svg = tmp("sweep/fig.svg", "");
    let out = grasp(&[
        "sweep",
        f.to_str().unwrap(),
        "--set",
        "contact.1.mu",
        "--from",
        "0",
        "--to",
        "3",
        "--steps",
        "31",
        "--csv",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "value,lp1_d,lp2_d,form_closure,frictional_form_closure,force_closure,\
         exact,exact_generators,d_inscribed,d_circumscribed"
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 31);
    let mut last = 0.0;
    let mut at_2 = 0.0;
    for r in &rows {
        let mu: f64 = r[0].parse().unwrap();
        assert_eq!(r[1], "", "LP1 is not computed: rank(G_n) = 2");
        let d: f64 = r[2].parse().unwrap();
        if mu < 0.75 - 1e-9 {
            assert!(
                d.abs() < 1e-9 && r[4] == "false" && r[5] == "false",
                "{r:?}"
            );
        } else if mu > 0.75 + 1e-9 {
            assert!(d > 0.0 && r[4] == "true" && r[5] == "true", "{r:?}");
        }
        assert!(d >= last - 1e-9);
        if (mu - 2.0).abs() < 1e-9 {
            at_2 = d;
        }
        if mu > 2.0 {
            assert!((d - at_2).abs() < 1e-9);
        }
        last = d;
    }
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.starts_with("<svg") && plot.contains("contact.1.mu") && plot.contains("d*"));
    // Bad keys are usage errors.
    let out = grasp(&[
        "sweep",
        f.to_str().unwrap(),
        "--set",
        "contact.9.mu",
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("contact 9 does not exist"));
    let out = grasp(&[
        "sweep",
        f.to_str().unwrap(),
        "--set",
        "contact.1.colour",
        "--from",
        "0",
        "--to",
        "1",
        "--steps",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn analyze_wrench_prints_forces_and_joint_loads() {
    let f = fixtures_dir().join("example-1-sf-hf.toml");
    let out = grasp(&[
        "analyze",
        f.to_str().unwrap(),
        "--json",
        "--wrench",
        "0,-1,0,0,0,0",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = &v["wrench"];
    assert_eq!(w["status"], "resisted");
    let lambda: Vec<f64> = w["lambda"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let g: Vec<Vec<f64>> = serde_json::from_value(v["G"].clone()).unwrap();
    // G lambda = -g = (0, 1, 0, 0, 0, 0), recomputed from the printed G.
    for (a, row) in g.iter().enumerate() {
        let s: f64 = row.iter().zip(&lambda).map(|(x, y)| x * y).sum();
        let want = if a == 1 { 1.0 } else { 0.0 };
        assert!((s - want).abs() < 1e-9, "row {a}: {s}");
    }
    assert_eq!(w["tau"].as_array().unwrap().len(), 5);
    let out = grasp(&["analyze", f.to_str().unwrap(), "--wrench", "1,2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--wrench"));
}

/// A reader that stops early (`grasp validate | head -1`) ends the output
/// quietly: exit 0 and nothing on stderr, not a panic about a broken pipe.
/// The pipe's read end is closed before the program writes its table.
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_grasp"))
        .arg("validate")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(out.status.success(), "{:?}: {stderr}", out.status);
}
