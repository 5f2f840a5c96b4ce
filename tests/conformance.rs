//! Conformance over the real RIB files in ../shared/corpus (other projects' files, read in place, never
//! copied): every ASCII file parses to the end, with no errors but the known ones listed here, each with the
//! reason the file is wrong. Prints how many files and requests it parsed. Passes with a notice when the
//! folder is not there.

use rib_lexer::{Parser, Severity};
use std::path::{Path, PathBuf};

/// Files with errors, how many, and a phrase every one of their error messages contains.
const KNOWN_ERRORS: &[(&str, usize, &str, &str)] = &[
    (
        "aqsis__aqsis/testing__regression__RIBs__Bugs__Bug1546943__Bug1546943.rib",
        1,
        "after Quantize",
        "the Liquid exporter ended a comment with a lone CR (a line end, §1.2), so the rest of that line, \
         `\"string compression\" [\"lzw\"]`, stands after Quantize, which takes no parameter list",
    ),
    (
        "s-cherepanov__ricpp/ricpp2__RibSamples__rmandecl.rib",
        12,
        "Declare expects a string for declaration",
        "Declare without its declaration string; the type is only in the comment after it",
    ),
];

fn shared_corpus() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus");
    p.join("MANIFEST.tsv").exists().then_some(p)
}

#[test]
fn shared_corpus_parses() {
    let Some(root) = shared_corpus() else {
        println!("notice: ../shared/corpus is not here; conformance over real files skipped");
        return;
    };
    let manifest = std::fs::read_to_string(root.join("MANIFEST.tsv")).unwrap();
    let mut lines = manifest.lines();
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (file_col, enc_col, notes_col) = (col("file"), col("encoding"), col("notes"));
    let (mut files, mut requests, mut warnings, mut skipped) = (0, 0, 0, vec![]);
    let mut failures = vec![];
    for line in lines {
        let f: Vec<&str> = line.split('\t').collect();
        let (name, encoding, notes) = (f[file_col], f[enc_col], f[notes_col]);
        if encoding != "ascii" {
            // Binary and gzip input come with the binary decoder.
            skipped.push(name.to_string());
            continue;
        }
        let bytes = std::fs::read(root.join(name)).unwrap();
        let mut errors = vec![];
        for item in Parser::from_bytes(&bytes) {
            match item {
                Ok(_) => requests += 1,
                Err(e) if e.severity == Severity::Warning => warnings += 1,
                Err(e) => errors.push(format!("{}:{}: {}", e.span.line, e.span.col, e.message)),
            }
        }
        files += 1;
        let known = KNOWN_ERRORS.iter().find(|k| k.0 == name);
        let marked_invalid = notes.to_ascii_lowercase().contains("invalid");
        match known {
            Some(&(_, n, phrase, _))
                if errors.len() != n || !errors.iter().all(|e| e.contains(phrase)) =>
            {
                failures.push(format!(
                    "{name}: expected {n} errors with \"{phrase}\", got {errors:#?}"
                ));
            }
            None if marked_invalid && errors.is_empty() => failures.push(format!(
                "{name}: marked invalid in MANIFEST.tsv ({notes}) but parsed clean"
            )),
            None if !marked_invalid && !errors.is_empty() => {
                failures.push(format!("{name}: {errors:#?}"))
            }
            _ => {}
        }
    }
    println!(
        "conformance: {files} ASCII files, {requests} requests, {warnings} warnings (dialect), {} known-bad \
         files; {} binary/gzip files left to the binary decoder",
        KNOWN_ERRORS.len(),
        skipped.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(files >= 40, "only {files} ASCII files found");
}
