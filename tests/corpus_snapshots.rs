//! Snapshot tests over the project's own RIB corpus (`corpus/*.rib`).
//!
//! Each corpus file is run through `rib json` exactly as a user would run it, and one text per file is
//! snapshotted: the exit status, then stdout (the NDJSON request stream), then stderr (the diagnostics, with the
//! file named relative to the workspace root so the snapshots do not depend on where the checkout lives).
//!
//! A second test checks that the corpus, taken together, uses every request of the request table that has a RIB
//! binding, plus `ArchiveRecord` (what `#` and `##` comment lines become).

mod common;
use common::{corpus_files, root};

use std::collections::BTreeSet;
use std::path::Path;

fn stem(path: &Path) -> String {
    path.file_stem()
        .expect("file name")
        .to_string_lossy()
        .into_owned()
}

/// `rib json` over one file: the exit status, stdout and stderr as one text.
fn json_text(path: &Path) -> String {
    let relative = format!(
        "corpus/{}",
        path.file_name().expect("file name").to_string_lossy()
    );
    let input = rib_cli::input::open(&path.to_string_lossy()).map(|mut input| {
        // Diagnostics name the file as `corpus/x.rib`, whatever the checkout location.
        input.name = relative.clone();
        input
    });
    let mut out: Vec<u8> = Vec::new();
    let mut err: Vec<u8> = Vec::new();
    let status = rib_cli::commands::json::run_inputs(std::iter::once(input), &mut out, &mut err);
    format!(
        "exit status: {} ({status:?})\n--- stdout ---\n{}--- stderr ---\n{}",
        status as i32,
        String::from_utf8_lossy(&out),
        String::from_utf8_lossy(&err),
    )
}

#[test]
fn corpus_json_snapshots() {
    let mut failed = Vec::new();
    for path in corpus_files() {
        let name = stem(&path);
        let text = json_text(&path);
        let mut settings = insta::Settings::clone_current();
        settings.set_snapshot_path("snapshots/corpus");
        settings.set_prepend_module_to_snapshot(false);
        settings.set_input_file(&path);
        settings.set_description(format!("rib json corpus/{name}.rib"));
        // Check every file, then report all the ones that differ, not just the first.
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            settings.bind(|| insta::assert_snapshot!(name.as_str(), text));
        }));
        if result.is_err() {
            failed.push(name);
        }
    }
    assert!(
        failed.is_empty(),
        "{} corpus snapshot(s) differ: {}",
        failed.len(),
        failed.join(", ")
    );
}

#[test]
fn every_snapshot_has_a_corpus_file() {
    let names: BTreeSet<String> = corpus_files().iter().map(|p| stem(p)).collect();
    let dir = root().join("tests/snapshots/corpus");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return; // No snapshots yet: the first run with INSTA_UPDATE writes them.
    };
    let orphans: Vec<String> = entries
        .map(|entry| entry.expect("snapshot entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "snap"))
        .map(|p| stem(&p))
        .filter(|name| !names.contains(name))
        .collect();
    assert!(
        orphans.is_empty(),
        "snapshots in {} without a corpus file (delete them): {}",
        dir.display(),
        orphans.join(", ")
    );
}

#[test]
fn corpus_uses_every_request() {
    let mut seen: BTreeSet<Vec<u8>> = BTreeSet::new();
    for path in corpus_files() {
        let file = std::fs::File::open(&path)
            .unwrap_or_else(|e| panic!("opening {}: {e}", path.display()));
        for request in rib_lexer::Parser::new(std::io::BufReader::new(file)).flatten() {
            seen.insert(request.value.name().to_vec());
        }
    }
    let missing: Vec<&str> = rib_ast::REQUESTS
        .iter()
        .filter(|spec| spec.has_binding() || spec.id == rib_ast::RequestId::ArchiveRecord)
        .map(|spec| spec.name)
        .filter(|name| !seen.contains(name.as_bytes()))
        .collect();
    assert!(
        missing.is_empty(),
        "requests that no corpus file uses (in its parsed output): {}",
        missing.join(", ")
    );
}
