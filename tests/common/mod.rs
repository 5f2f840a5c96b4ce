//! What the workspace's corpus tests share: the workspace root and the project's corpus files.
#![allow(dead_code)] // not every test binary uses both

use std::path::{Path, PathBuf};

/// The workspace root (the corpus and the snapshots are below it; `../shared` beside it).
pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every `*.rib` file in `corpus/`, sorted by name.
pub fn corpus_files() -> Vec<PathBuf> {
    let dir = root().join("corpus");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|entry| entry.expect("corpus entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "rib") && p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no .rib files in {}", dir.display());
    files
}
