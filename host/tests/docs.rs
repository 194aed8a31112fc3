//! The documentation a newcomer reads is true: every TOML block of
//! docs/fixtures.md parses, its complete example is a fixture that
//! `grasp validate` passes, and the README links only to files in the
//! repository.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic
)]

mod common;

use std::path::Path;

use common::{grasp, tmp};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

/// The ```toml blocks of a Markdown file, with the heading above each.
fn toml_blocks(md: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut heading = String::new();
    let mut block: Option<String> = None;
    for line in md.lines() {
        match (&mut block, line.trim_start()) {
            (None, l) if l.starts_with('#') => heading = l.to_string(),
            (None, "```toml") => block = Some(String::new()),
            (Some(b), "```") => {
                out.push((heading.clone(), std::mem::take(b)));
                block = None;
            }
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            _ => {}
        }
    }
    out
}

#[test]
fn every_toml_block_of_the_fixture_reference_parses() {
    let md = std::fs::read_to_string(root().join("docs/fixtures.md")).unwrap();
    let blocks = toml_blocks(&md);
    assert!(blocks.len() >= 8, "{} blocks", blocks.len());
    for (heading, b) in &blocks {
        b.parse::<toml::Table>()
            .unwrap_or_else(|e| panic!("{heading}: {e}\n{b}"));
    }
}

#[test]
fn the_complete_example_validates() {
    let md = std::fs::read_to_string(root().join("docs/fixtures.md")).unwrap();
    let (_, text) = toml_blocks(&md)
        .into_iter()
        .find(|(h, _)| h.contains("A complete example"))
        .expect("a complete example");
    let p = tmp("docs-example/example.toml", &text);
    let out = grasp(&["validate", p.parent().unwrap().to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("3 checks: 3 passed"), "{stdout}");
}

#[test]
fn the_readme_links_only_to_files_in_the_repository() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(
        !readme.contains("../shared"),
        "the README points outside the repository"
    );
    // Markdown links and images: ](target)
    let mut n = 0;
    for part in readme.split("](").skip(1) {
        let target = part.split(')').next().unwrap();
        if target.starts_with("http") || target.starts_with('#') {
            continue;
        }
        assert!(
            root().join(target).exists(),
            "README links to missing {target}"
        );
        n += 1;
    }
    assert!(n >= 5, "{n} links");
    for doc in [
        "docs/fixtures.md",
        "docs/report.md",
        "docs/chapter-notes.md",
    ] {
        assert!(readme.contains(doc), "the README does not link {doc}");
    }
}
