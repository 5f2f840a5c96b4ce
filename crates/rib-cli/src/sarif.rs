//! `rib lint --format sarif`: SARIF 2.1.0 (the OASIS static-analysis results format that code-scanning services
//! read), written as a stream: the header and every rule of the code table first, then one result per
//! diagnostic as it comes, then the closing brackets.
//!
//! Choices: columns are byte columns of ASCII RIB, declared as `unicodeCodePoints` (the same for ASCII text);
//! binary input has no lines, so its regions give only `byteOffset` and `byteLength`; the help line goes in the
//! result's `properties.help`; labels and the include chain of an archive are `relatedLocations`.

use crate::json::push_str;
use ri_validate::{Diagnostic, Severity, CODES};
use rib_ast::Span;
use rib_input::ArchiveFile;
use std::fmt::Write as _;

/// The SARIF level of a severity.
fn level(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
    }
}

/// A path as a relative URI reference: bytes outside the unreserved set and `/` are percent-encoded.
pub fn uri(path: &str) -> String {
    let path = path.replace('\\', "/");
    let mut s = String::with_capacity(path.len());
    for b in path.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                s.push(b as char)
            }
            _ => {
                let _ = write!(s, "%{b:02X}");
            }
        }
    }
    s
}

/// Everything before the first result: the log, the run, the tool with every rule.
pub fn header() -> String {
    let mut s = String::from(
        "{\"$schema\":\"https://json.schemastore.org/sarif-2.1.0.json\",\"version\":\"2.1.0\",\"runs\":[{\
         \"tool\":{\"driver\":{\"name\":\"rib\",\"version\":",
    );
    push_str(&mut s, env!("CARGO_PKG_VERSION"));
    s.push_str(",\"rules\":[");
    for (i, c) in CODES.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str("\n{\"id\":");
        push_str(&mut s, c.code);
        s.push_str(",\"name\":");
        push_str(&mut s, c.name);
        s.push_str(",\"shortDescription\":{\"text\":");
        push_str(&mut s, c.title);
        s.push_str("},\"fullDescription\":{\"text\":");
        push_str(&mut s, c.explanation);
        s.push_str("},\"help\":{\"text\":");
        push_str(&mut s, &format!("Wrong:\n{}\nRight:\n{}", c.wrong, c.right));
        let _ = write!(
            s,
            "}},\"defaultConfiguration\":{{\"level\":\"{}\"}}}}",
            level(c.severity)
        );
    }
    s.push_str("]}},\"columnKind\":\"unicodeCodePoints\",\"results\":[");
    s
}

/// After the last result.
pub const FOOTER: &str = "\n]}]}\n";

fn push_location(s: &mut String, files: &[ArchiveFile], span: &Span, message: Option<&str>) {
    let name = files
        .get(span.file as usize)
        .map_or("?", |f| f.name.as_str());
    s.push_str("{\"physicalLocation\":{\"artifactLocation\":{\"uri\":");
    push_str(s, &uri(name));
    s.push_str("},\"region\":{");
    if span.line > 0 {
        let _ = write!(
            s,
            "\"startLine\":{},\"startColumn\":{},",
            span.line, span.col
        );
    }
    let _ = write!(
        s,
        "\"byteOffset\":{},\"byteLength\":{}}}}}",
        span.offset, span.len
    );
    if let Some(m) = message {
        s.push_str(",\"message\":{\"text\":");
        push_str(s, m);
        s.push('}');
    }
    s.push('}');
}

/// One result (`first`: no comma before it).
pub fn push_result(s: &mut String, files: &[ArchiveFile], d: &Diagnostic, first: bool) {
    if !first {
        s.push(',');
    }
    s.push_str("\n{\"ruleId\":");
    push_str(s, d.code.code);
    let index = CODES
        .iter()
        .position(|c| c.code == d.code.code)
        .unwrap_or(0);
    let _ = write!(
        s,
        ",\"ruleIndex\":{index},\"level\":\"{}\",\"message\":{{\"text\":",
        level(d.severity)
    );
    push_str(s, &d.message);
    s.push_str("},\"locations\":[");
    push_location(s, files, &d.span, None);
    s.push(']');
    let chain = rib_input::archive::chain(files, &d.span);
    if !d.labels.is_empty() || !chain.is_empty() {
        s.push_str(",\"relatedLocations\":[");
        let mut first = true;
        let mut sep = |s: &mut String| {
            if !first {
                s.push(',');
            }
            first = false;
        };
        for (span, label) in &d.labels {
            sep(s);
            push_location(s, files, span, Some(label));
        }
        for from in &chain {
            sep(s);
            push_location(s, files, from, Some("the archive is read here"));
        }
        s.push(']');
    }
    if let Some(h) = &d.help {
        s.push_str(",\"properties\":{\"help\":");
        push_str(s, h);
        s.push('}');
    }
    s.push('}');
}
