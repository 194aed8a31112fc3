//! The chapter fixtures compiled into the binary, so `grasp validate` works
//! from any directory.

use crate::fixture::{Fixture, FixtureError};

/// (file name, contents) of every fixture in `fixtures/`.
pub const FILES: &[(&str, &str)] = &[
    (
        "example-1-hf-hf.toml",
        include_str!("../../fixtures/example-1-hf-hf.toml"),
    ),
    (
        "example-1-hf-sf.toml",
        include_str!("../../fixtures/example-1-hf-sf.toml"),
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
];

/// Parses every built-in fixture.
pub fn fixtures() -> Result<Vec<Fixture>, FixtureError> {
    FILES
        .iter()
        .map(|(name, text)| Fixture::parse(&format!("fixtures/{name}"), text))
        .collect()
}
