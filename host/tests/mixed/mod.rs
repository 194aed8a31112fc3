//! Mixed input (issue 19): `[matrices] J` alone beside the `[[contact]]`
//! geometry (G from the contacts, J from the user's own kinematics) and
//! `[matrices] G` alone beside `[[joint]]` (J from the joints), with sizes
//! checked against each other. Part of the `bad_input` test binary.
//!
//! The expected values are Example 1's published G^T (28.65) and J (28.66):
//! the mixed fixtures must reproduce every `[expect]` value of
//! `example-1-sf-hf.toml`, checked by `grasp validate`.

use crate::common::{fixtures_dir, grasp, rejects_text, tmp};
use crate::{BASE, accepts};

/// example-1-sf-hf.toml as a TOML table.
fn example_1() -> toml::Table {
    let p = fixtures_dir().join("example-1-sf-hf.toml");
    std::fs::read_to_string(p).unwrap().parse().unwrap()
}

/// The `[expect]` matrix `key` of `t`.
fn expected(t: &toml::Table, key: &str) -> Vec<Vec<f64>> {
    t["expect"][key]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_float().unwrap())
                .collect()
        })
        .collect()
}

fn transpose(m: &[Vec<f64>]) -> Vec<Vec<f64>> {
    (0..m[0].len())
        .map(|j| m.iter().map(|r| r[j]).collect())
        .collect()
}

fn matrix_value(m: &[Vec<f64>]) -> toml::Value {
    toml::Value::Array(
        m.iter()
            .map(|r| toml::Value::Array(r.iter().map(|&x| toml::Value::Float(x)).collect()))
            .collect(),
    )
}

/// `grasp validate` on a directory holding only `text`: every check passes.
fn validates(case: &str, text: &str) {
    let p = tmp(&format!("{case}/{case}.toml"), text);
    let out = grasp(&["validate", p.parent().unwrap().to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{case}: {stdout}");
    assert!(
        stdout.contains("0 failed") && !stdout.contains(" 0 checks"),
        "{stdout}"
    );
    assert!(
        stdout.contains("G^T") && stdout.contains("force_closure"),
        "{stdout}"
    );
}

#[test]
fn j_alone_beside_the_contact_geometry() {
    let mut t = example_1();
    let j = expected(&t, "J");
    t.remove("joint");
    let mut m = toml::Table::new();
    m.insert("J".into(), matrix_value(&j));
    t.insert("matrices".into(), toml::Value::Table(m));
    validates("mixed-j", &toml::to_string(&t).unwrap());
}

#[test]
fn g_alone_beside_the_joints() {
    let mut t = example_1();
    let g = transpose(&expected(&t, "GT"));
    let mut m = toml::Table::new();
    m.insert("G".into(), matrix_value(&g));
    t.insert("matrices".into(), toml::Value::Table(m));
    validates("mixed-g", &toml::to_string(&t).unwrap());
}

/// BASE (HF + SF, l = 7, one joint) with a `[matrices]` table `m`.
fn with(m: &str, joints: bool) -> String {
    let base = if joints {
        BASE.to_string()
    } else {
        BASE[..BASE.find("[[joint]]").unwrap()].to_string()
    };
    format!("{base}\n[matrices]\n{m}\n")
}

#[test]
fn mixed_sizes_are_checked_with_clear_errors() {
    let j7 = "J = [[1.0], [0.0], [0.0], [0.0], [0.0], [0.0], [0.0]]";
    accepts("mixed-j-ok", &with(j7, false), &[]);
    rejects_text(
        "mixed-j-rows",
        &with("J = [[1.0], [0.0], [0.0]]", false),
        &[],
        &["matrices.J", "J has 3 rows; the contact models give l = 7"],
    );
    rejects_text(
        "mixed-j-ragged",
        &with(
            "J = [[1.0], [0.0], [0.0], [0.0], [0.0], [0.0], [0.0, 1.0]]",
            false,
        ),
        &[],
        &["matrices.J", "J row 7 has 2 columns, row 1 has 1"],
    );
    rejects_text(
        "mixed-j-twice",
        &with(j7, true),
        &[],
        &["joint", "J is given twice"],
    );
    let row = "[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]";
    let g6 = format!("G = [{}]", [row; 6].join(", "));
    accepts("mixed-g-ok", &with(&g6, true), &[]);
    rejects_text(
        "mixed-g-rows",
        &with(&format!("G = [{}]", [row; 5].join(", ")), true),
        &[],
        &["matrices.G", "G has 5 rows; the grasp has n_nu = 6"],
    );
    rejects_text(
        "mixed-g-cols",
        &with(&g6.replacen(", 0.0]", "]", 1), true),
        &[],
        &[
            "matrices.G",
            "G row 1 has 6 columns; the contact models give l = 7",
        ],
    );
    rejects_text(
        "mixed-g-no-geometry",
        "name = \"m\"\nspace = \"planar\"\n[[contact]]\nmodel = \"PwoF\"\n\
         [[joint]]\nkind = \"revolute\"\norigin = [0.0, 0.0]\ncontacts = [1]\n\
         [matrices]\nG = [[1.0], [0.0], [0.0]]\n",
        &[],
        &["contact.1.point", "missing"],
    );
    // G and J together take no geometry: a point there would be unused.
    rejects_text(
        "matrices-unused-point",
        &with(&format!("{g6}\n{j7}"), false),
        &[],
        &["contact.1.point", "would be unused"],
    );
    rejects_text(
        "matrices-empty",
        &with("", false),
        &[],
        &["matrices", "needs G, J or both"],
    );
}
