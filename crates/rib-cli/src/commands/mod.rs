pub mod fmt;
pub mod frames;
pub mod json;
pub mod lint;
pub mod render;
pub mod stats;

use crate::input::Input;
use crate::ExitStatus;
use rib_ast::{ParseError, Severity};
use std::io::{self, Write};

/// `file:line:col: error: message` (a byte offset where there is no line, as in binary input).
pub fn report(err: &mut dyn Write, file: &str, e: &ParseError) {
    let level = match e.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let _ = if e.span.line > 0 {
        writeln!(
            err,
            "{file}:{}:{}: {level}: {}",
            e.span.line, e.span.col, e.message
        )
    } else {
        writeln!(
            err,
            "{file}: byte {}: {level}: {}",
            e.span.offset, e.message
        )
    };
}

/// The opened input, or None after saying why it could not be opened (which makes the exit status 2).
pub fn opened(
    inp: io::Result<Input>,
    err: &mut dyn Write,
    status: &mut ExitStatus,
) -> Option<Input> {
    match inp {
        Ok(i) => Some(i),
        Err(e) => {
            let _ = writeln!(err, "rib: {e}");
            *status = ExitStatus::Trouble;
            None
        }
    }
}
