//! Snapshots of `rib deps` over the project's corpus (`corpus/*.rib`, one snapshot a file: the exit status,
//! stdout, stderr) and over every file of `../shared/corpus` (one snapshot, MANIFEST.tsv order), run as a
//! user runs it from the workspace root, so that paths read `corpus/...`.

mod common;
use common::{corpus_files, root};

use rib_cli::commands::deps;

fn args(file: &str, json: bool) -> deps::Args {
    deps::Args {
        files: vec![file.to_string()],
        json,
        missing: true,
        frame: None,
        archive_path: Vec::new(),
        shader_path: Vec::new(),
        texture_path: Vec::new(),
        procedural_path: Vec::new(),
    }
}

/// `rib deps --missing FILE` (FILE relative to the workspace root): the exit status, stdout, stderr.
fn deps_text(file: &str, json: bool) -> String {
    // The paths are relative to the workspace root, as the snapshots show them; programs are not looked for
    // on this machine's PATH (the snapshots would name where its `echo` is). Every test here sets the same.
    std::env::set_current_dir(root()).unwrap();
    std::env::set_var("PATH", "");
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let status = deps::run(&args(file, json), &mut out, &mut err);
    format!(
        "exit status: {} ({status:?})\n--- stdout ---\n{}--- stderr ---\n{}",
        status as i32,
        String::from_utf8_lossy(&out),
        String::from_utf8_lossy(&err),
    )
}

#[test]
fn corpus_deps_snapshots() {
    let mut failed = Vec::new();
    let mut listed = 0;
    for path in corpus_files() {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let text = deps_text(&format!("corpus/{name}.rib"), false);
        listed += usize::from(!text.contains(": 0 dependencies"));
        let mut settings = insta::Settings::clone_current();
        settings.set_snapshot_path("snapshots/deps");
        settings.set_prepend_module_to_snapshot(false);
        settings.set_input_file(&path);
        settings.set_description(format!("rib deps --missing corpus/{name}.rib"));
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            settings.bind(|| insta::assert_snapshot!(name.as_str(), text));
        }));
        if result.is_err() {
            failed.push(name);
        }
    }
    assert!(failed.is_empty(), "deps snapshots differ: {failed:?}");
    assert!(listed >= 10, "only {listed} corpus files name a dependency");
}

#[test]
fn corpus_deps_json_of_the_archive_file() {
    // The JSON form of one file whose archives nest, to hold its fields.
    let text = deps_text("corpus/lint-archive-ok.rib", true);
    insta::with_settings!({snapshot_path => "snapshots/deps", prepend_module_to_snapshot => false}, {
        insta::assert_snapshot!("lint-archive-ok.json", text);
    });
}

#[test]
fn shared_corpus_deps_snapshot() {
    let shared = root().join("../shared/corpus");
    let Ok(manifest) = std::fs::read_to_string(shared.join("MANIFEST.tsv")) else {
        println!("notice: ../shared/corpus is not here; deps over real files skipped");
        return;
    };
    let mut text = String::new();
    for line in manifest.lines().skip(1) {
        let file = line.split('\t').next().unwrap();
        let one = deps_text(&format!("../shared/corpus/{file}"), false);
        // stdout only: the diagnostics are lint's snapshot's business; the exit status stays.
        let (status, rest) = one.split_once('\n').unwrap();
        let stdout = rest
            .strip_prefix("--- stdout ---\n")
            .and_then(|r| r.split("--- stderr ---\n").next())
            .unwrap();
        text.push_str(&format!("{status}\n{stdout}"));
    }
    insta::with_settings!({snapshot_path => "snapshots/deps", prepend_module_to_snapshot => false,
        description => "rib deps --missing over every file of ../shared/corpus (MANIFEST.tsv order)"}, {
        insta::assert_snapshot!("shared-corpus", text);
    });
}
