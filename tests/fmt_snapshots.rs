//! Snapshot tests of `rib fmt` as a user runs it: every file of `corpus/`, and a selection of the real files
//! of `../shared/corpus` (ASCII, binary and gzip; skipped with a notice when that folder is not there). Each
//! snapshot holds the exit status, standard output (the formatted file) and standard error.
//!
//! Update with `INSTA_UPDATE=always cargo test -p rib-workspace-tests --test fmt_snapshots`, then review.

mod common;
use common::{corpus_files, root};

use rib_cli::commands::fmt::{run, Args, EncodingArg};

/// The real files snapshotted: small ones covering binary, gzip, frames, CSG, curves, subdivision, NURBS
/// trims, motion, archives and another implementation's dialect.
const SHARED: &[&str] = &[
    "aqsis__aqsis/examples__features__archives__bike.rib",
    "aqsis__aqsis/examples__features__motionblur__camera.rib",
    "aqsis__aqsis/examples__features__solidmodeling__csg.rib",
    "aqsis__aqsis/examples__features__subdivision__creases.rib",
    "aqsis__aqsis/examples__procedurals__menger__menger.rib",
    "aqsis__aqsis/ribfiles__torus_bin.rib",
    "aqsis__aqsis/ribfiles__torus_gzip.rib.gz",
    "aqsis__aqsis/ribfiles__trim_test.rib",
    "aqsis__aqsis/testing__regression__RIBs__Curves__catmull-rom.rib",
    "aqsis__aqsis/examples__point_based_gi__cornellbox__all_passes.rib",
    "s-cherepanov__ricpp/ricpp2__RibSamples__testascii.rib",
    "s-cherepanov__ricpp/ricpp2__RibSamples__testbin.rib",
    "s-cherepanov__ricpp/ribsamples__hermite.rib",
    "syoyo__lucille/tests__ribparse__multiple_display_20081119.rib",
];

fn args(file: &str) -> Args {
    Args {
        files: vec![file.to_string()],
        output: None,
        write: false,
        check: false,
        encoding: EncodingArg::Ascii,
        gzip: None,
        indent: 2,
        tabs: false,
        width: 100,
        frames: None,
        inline: Default::default(),
    }
}

/// `rib fmt FILE` with FILE relative to the workspace root, as the diagnostics name it.
fn fmt_text(relative: &str) -> String {
    let full = root().join(relative);
    let mut a = args(&full.to_string_lossy());
    a.files = vec![full.to_string_lossy().into_owned()];
    let mut out = Vec::new();
    let mut err = Vec::new();
    let status = run(&a, &mut out, &mut err);
    let err = String::from_utf8_lossy(&err).replace(&*full.to_string_lossy(), relative);
    format!(
        "exit status: {} ({status:?})\n--- stdout ---\n{}--- stderr ---\n{err}",
        status as i32,
        String::from_utf8_lossy(&out),
    )
}

fn snapshot(name: &str, relative: &str, failed: &mut Vec<String>) {
    let text = fmt_text(relative);
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots/fmt_corpus");
    settings.set_prepend_module_to_snapshot(false);
    settings.set_description(format!("rib fmt {relative}"));
    settings.set_omit_expression(true);
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        settings.bind(|| insta::assert_snapshot!(name, text));
    }));
    if result.is_err() {
        failed.push(name.to_string());
    }
}

#[test]
fn fmt_snapshots_of_the_corpus() {
    let mut failed = Vec::new();
    for path in corpus_files() {
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let relative = format!("corpus/{}", path.file_name().unwrap().to_string_lossy());
        snapshot(&stem, &relative, &mut failed);
    }
    assert!(
        failed.is_empty(),
        "{} snapshot(s) differ: {}",
        failed.len(),
        failed.join(", ")
    );
}

#[test]
fn fmt_snapshots_of_real_files() {
    if !root().join("../shared/corpus/MANIFEST.tsv").exists() {
        println!("notice: ../shared/corpus is not here; real-file fmt snapshots skipped");
        return;
    }
    let mut failed = Vec::new();
    for f in SHARED {
        let name = format!("shared-{}", f.replace('/', "--"));
        snapshot(&name, &format!("../shared/corpus/{f}"), &mut failed);
    }
    assert!(
        failed.is_empty(),
        "{} snapshot(s) differ: {}",
        failed.len(),
        failed.join(", ")
    );
}

/// A snapshot whose corpus file is gone is an error (delete it).
#[test]
fn every_fmt_snapshot_has_its_file() {
    let dir = root().join("tests/snapshots/fmt_corpus");
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return;
    };
    let corpus: Vec<String> = corpus_files()
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    let shared: Vec<String> = SHARED
        .iter()
        .map(|f| format!("shared-{}", f.replace('/', "--")))
        .collect();
    let orphans: Vec<String> = entries
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "snap"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .filter(|n| !corpus.contains(n) && !shared.contains(n))
        .collect();
    assert!(
        orphans.is_empty(),
        "fmt snapshots without a file: {}",
        orphans.join(", ")
    );
}
