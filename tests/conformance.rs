//! Conformance over the real RIB files in ../shared/corpus (other projects' files, read in place, never
//! copied): every ASCII file parses to the end, with no errors but the known ones listed here, each with the
//! reason the file is wrong. Prints how many files and requests it parsed. Passes with a notice when the
//! folder is not there.

use rib_ast::{Handle, Request, Value};
use rib_input::Source;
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
            skipped.push(name.to_string());
        }
        let source = Source::open(&root.join(name)).unwrap();
        let mut errors = vec![];
        for item in Parser::new(source) {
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
                "conformance: {files} files ({} of them binary or gzip), {requests} requests, {warnings} warnings \
         (dialect), {} known-bad files",
                skipped.len(),
        KNOWN_ERRORS.len()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(files >= 50, "only {files} files found");
    assert!(
        skipped.len() >= 5,
        "only {} binary/gzip files found",
        skipped.len()
    );
}

fn requests(root: &Path, name: &str) -> Vec<rib_ast::Spanned<Request>> {
    Parser::new(Source::open(&root.join(name)).unwrap())
        .map(|i| i.unwrap_or_else(|e| panic!("{name}: {e:?}")))
        .collect()
}

/// The requests of a file as the twins share them: without comments and `version` (the binary files carry
/// other header lines), numbers as f32 bits whether written as scalars or one-element arrays, integers or
/// reals (the ASCII twins bracket single values the binary ones do not), and light handles left out (the
/// Aqsis twins number their lights differently).
fn twin_key(r: &Request) -> Option<String> {
    use std::fmt::Write;
    if matches!(r, Request::ArchiveRecord(_) | Request::Version(_)) {
        return None;
    }
    fn nums(s: &mut String, v: &Value) {
        match v {
            Value::Str(x) => write!(s, "{x:?}").unwrap(),
            Value::Strs(x) => write!(s, "{x:?}").unwrap(),
            _ => {
                for f in v.to_floats().unwrap() {
                    write!(s, "{:08x},", f.to_bits()).unwrap();
                }
            }
        }
    }
    let mut s = String::from_utf8_lossy(r.name()).into_owned();
    r.for_each_arg(|spec, a| {
        s.push(' ');
        match a {
            rib_ast::ArgRef::Handle(Handle::Int(_)) => s.push('h'),
            rib_ast::ArgRef::Int(i) => nums(&mut s, &Value::Int(i)),
            rib_ast::ArgRef::Float(f) => nums(&mut s, &Value::Float(f)),
            rib_ast::ArgRef::Floats(f) => nums(&mut s, &Value::Floats(f.to_vec())),
            rib_ast::ArgRef::Ints(i) => nums(&mut s, &Value::Ints(i.to_vec())),
            other => write!(s, "{}={other:?}", spec.name).unwrap(),
        }
    });
    for p in r.params().into_iter().flat_map(|p| p.iter()) {
        write!(s, " {:?}=", p.token).unwrap();
        nums(&mut s, &p.value);
    }
    Some(s)
}

#[test]
fn binary_and_gzip_twins_give_the_ascii_requests() {
    let Some(root) = shared_corpus() else {
        println!("notice: ../shared/corpus is not here; binary twins skipped");
        return;
    };
    let pairs = [
        (
            "aqsis__aqsis/ribfiles__torus_bin.rib",
            "aqsis__aqsis/ribfiles__torus_gzip.rib.gz",
        ),
        (
            "aqsis__aqsis/ribfiles__torus_bin_gzip.rib.gz",
            "aqsis__aqsis/ribfiles__torus_gzip.rib.gz",
        ),
        (
            "s-cherepanov__ricpp/ricpp2__RibSamples__testbin.rib",
            "s-cherepanov__ricpp/ricpp2__RibSamples__testascii.rib",
        ),
    ];
    for (bin, ascii) in pairs {
        let b: Vec<String> = requests(&root, bin)
            .iter()
            .filter_map(|r| twin_key(&r.value))
            .collect();
        let a: Vec<String> = requests(&root, ascii)
            .iter()
            .filter_map(|r| twin_key(&r.value))
            .collect();
        assert!(a.len() > 10, "{ascii}: {} requests", a.len());
        assert_eq!(b, a, "{bin} vs {ascii}");
    }
    // The gzip of the binary file is the binary file, to the byte: same requests, same spans.
    assert_eq!(
        requests(&root, "aqsis__aqsis/ribfiles__torus_bin.rib"),
        requests(&root, "aqsis__aqsis/ribfiles__torus_bin_gzip.rib.gz")
    );
}
