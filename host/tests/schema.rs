//! `docs/report.schema.json` describes `grasp analyze --json` exactly: every
//! fixture's report (plain, `--bases`, `--wrench`, and one with a warning)
//! validates against it, and the schema rejects an unknown or a missing key,
//! so a key added to the report without documenting it fails here.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod common;

use common::{assert_valid, fixtures_dir, tmp};
use serde_json::Value;

fn validator() -> jsonschema::Validator {
    common::report_validator()
}

/// `grasp analyze FILE --json ARGS`, parsed.
fn report(file: &std::path::Path, args: &[&str]) -> Value {
    common::json_of("analyze", file, args)
}

#[test]
fn every_fixture_report_matches_the_schema() {
    let v = validator();
    let mut n = 0;
    for e in std::fs::read_dir(fixtures_dir()).unwrap() {
        let p = e.unwrap().path();
        let plain = report(&p, &[]);
        assert_valid(&v, &format!("{}", p.display()), &plain);
        assert_valid(
            &v,
            &format!("{} --bases", p.display()),
            &report(&p, &["--bases"]),
        );
        // A weight along -z (planar: -y), resisted or not: either is a report.
        let w = if plain["space"] == "spatial" {
            "0,0,-1,0,0,0"
        } else {
            "0,-1,0"
        };
        let with = report(&p, &["--bases", "--wrench", w]);
        assert!(with.get("wrench").is_some());
        assert_valid(&v, &format!("{} --wrench", p.display()), &with);
        n += 1;
    }
    assert!(n >= 25, "{n} fixtures");
}

#[test]
fn a_report_with_warnings_matches_the_schema() {
    let text = "name = \"outward\"\nspace = \"planar\"\n\
                [[contact]]\npoint = [1.0, 0.0]\nnormal = [1.0, 0.0]\nmodel = \"HF\"\nmu = 0.5\n";
    let p = tmp("schema/outward.toml", text);
    let r = report(&p, &[]);
    assert_eq!(r["warnings"].as_array().unwrap().len(), 1, "{r}");
    assert_valid(&validator(), "outward", &r);
}

#[test]
fn the_schema_rejects_unknown_and_missing_keys() {
    let v = validator();
    let r = report(&fixtures_dir().join("example-1-sf-hf.toml"), &[]);
    assert!(v.is_valid(&r));
    let mut extra = r.clone();
    extra["undocumented"] = Value::from(1);
    assert!(!v.is_valid(&extra), "an unknown top-level key must fail");
    let mut inner = r.clone();
    inner["force_closure"]["undocumented"] = Value::from(true);
    assert!(!v.is_valid(&inner), "an unknown nested key must fail");
    let mut missing = r.clone();
    missing.as_object_mut().unwrap().remove("rank");
    assert!(!v.is_valid(&missing), "a missing key must fail");
    let mut wrong = r;
    wrong["space"] = Value::from("3d");
    assert!(!v.is_valid(&wrong), "a wrong value must fail");
}
