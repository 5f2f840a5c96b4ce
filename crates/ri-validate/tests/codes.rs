//! The code table is the single source of the docs page and of its examples: every wrong example gives its
//! code, every right example lints clean, and docs/lint-codes.md is what `codes::markdown()` writes.

mod common;
use common::lint_bytes;
use ri_validate::{codes, Options, CODES};
use std::path::Path;

fn summary(src: &str) -> Vec<String> {
    lint_bytes(src.as_bytes(), Options::default())
        .iter()
        .map(|d| format!("{} {}", d.code.code, d.message))
        .collect()
}

#[test]
fn wrong_examples_give_their_code_and_right_ones_are_clean() {
    let mut failures = Vec::new();
    for c in CODES {
        let wrong = summary(c.wrong);
        if !wrong.iter().any(|d| d.starts_with(c.code)) {
            failures.push(format!("{}: wrong example gives {wrong:?}", c.code));
        }
        let right = summary(c.right);
        if !right.is_empty() {
            failures.push(format!("{}: right example gives {right:?}", c.code));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn codes_are_unique_and_well_formed() {
    for (i, c) in CODES.iter().enumerate() {
        let prefix = match c.severity {
            ri_validate::Severity::Error => 'E',
            ri_validate::Severity::Warning => 'W',
        };
        assert!(
            c.code.starts_with(prefix) && c.code.len() == 5,
            "{}",
            c.code
        );
        assert!(
            CODES[..i]
                .iter()
                .all(|d| d.code != c.code && d.name != c.name),
            "{}",
            c.code
        );
        assert_eq!(codes::by_code(c.code).map(|d| d.name), Some(c.name));
    }
}

#[test]
fn docs_page_is_up_to_date() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/lint-codes.md");
    let text = codes::markdown();
    if std::env::var_os("UPDATE_LINT_DOCS").is_some() {
        std::fs::write(&path, &text).unwrap();
        return;
    }
    let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        on_disk == text,
        "docs/lint-codes.md is out of date: run UPDATE_LINT_DOCS=1 cargo test -p ri-validate --test codes"
    );
}
