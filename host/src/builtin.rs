//! The chapter fixtures compiled into the binary, so `grasp validate` works
//! from any directory.

use crate::fixture::{Fixture, FixtureError};

/// (file name, contents) of every fixture in `fixtures/`.
pub const FILES: &[(&str, &str)] = &[
    (
        "box-seven-contacts.toml",
        include_str!("../../fixtures/box-seven-contacts.toml"),
    ),
    (
        "cube-one-face.toml",
        include_str!("../../fixtures/cube-one-face.toml"),
    ),
    (
        "example-1-fig-28-13.toml",
        include_str!("../../fixtures/example-1-fig-28-13.toml"),
    ),
    (
        "example-1-hf-hf.toml",
        include_str!("../../fixtures/example-1-hf-hf.toml"),
    ),
    (
        "example-1-hf-sf.toml",
        include_str!("../../fixtures/example-1-hf-sf.toml"),
    ),
    (
        "example-1-part-6-mu-074-076.toml",
        include_str!("../../fixtures/example-1-part-6-mu-074-076.toml"),
    ),
    (
        "example-1-part-6-mu-076-074.toml",
        include_str!("../../fixtures/example-1-part-6-mu-076-074.toml"),
    ),
    (
        "example-1-part-6-mu-076-076.toml",
        include_str!("../../fixtures/example-1-part-6-mu-076-076.toml"),
    ),
    (
        "example-1-planar.toml",
        include_str!("../../fixtures/example-1-planar.toml"),
    ),
    (
        "example-1-sf-hf.toml",
        include_str!("../../fixtures/example-1-sf-hf.toml"),
    ),
    (
        "example-1-sf-sf.toml",
        include_str!("../../fixtures/example-1-sf-sf.toml"),
    ),
    (
        "example-2-friction-mu-074.toml",
        include_str!("../../fixtures/example-2-friction-mu-074.toml"),
    ),
    (
        "example-2-friction-mu-076.toml",
        include_str!("../../fixtures/example-2-friction-mu-076.toml"),
    ),
    (
        "example-2-hf-l6-0975.toml",
        include_str!("../../fixtures/example-2-hf-l6-0975.toml"),
    ),
    (
        "example-2-hf.toml",
        include_str!("../../fixtures/example-2-hf.toml"),
    ),
    (
        "example-2-locked-pwof2.toml",
        include_str!("../../fixtures/example-2-locked-pwof2.toml"),
    ),
    (
        "example-2-locked.toml",
        include_str!("../../fixtures/example-2-locked.toml"),
    ),
    (
        "example-2-pwof.toml",
        include_str!("../../fixtures/example-2-pwof.toml"),
    ),
    (
        "example-3-hyperstatic.toml",
        include_str!("../../fixtures/example-3-hyperstatic.toml"),
    ),
    (
        "example-4-disc-1.toml",
        include_str!("../../fixtures/example-4-disc-1.toml"),
    ),
    (
        "example-4-disc-2.toml",
        include_str!("../../fixtures/example-4-disc-2.toml"),
    ),
    (
        "example-4-disc-3.toml",
        include_str!("../../fixtures/example-4-disc-3.toml"),
    ),
    (
        "planar-four-contact-closed.toml",
        include_str!("../../fixtures/planar-four-contact-closed.toml"),
    ),
    (
        "planar-four-contact-open.toml",
        include_str!("../../fixtures/planar-four-contact-open.toml"),
    ),
    (
        "sphere-frictionless.toml",
        include_str!("../../fixtures/sphere-frictionless.toml"),
    ),
];

/// Parses every built-in fixture.
pub fn fixtures() -> Result<Vec<Fixture>, FixtureError> {
    FILES
        .iter()
        .map(|(name, text)| Fixture::parse(&format!("fixtures/{name}"), text))
        .collect()
}
