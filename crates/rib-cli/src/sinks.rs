//! The library crates' consumers as pipeline sinks.

use crate::pipeline::{Out, Sink};
use ri_validate::Validator;
use rib_ast::{Item, Procedural, Span};
use std::io;

/// The validator as `rib lint` runs it: every DelayedReadArchive is expanded (any of them could be drawn,
/// so all are checked); nothing is run.
pub struct Lint(pub Validator);

impl Sink for Lint {
    fn item(&mut self, item: &Item, out: &mut Out) -> io::Result<()> {
        self.0.item(item, &mut out.diagnostics);
        Ok(())
    }
    fn finish(&mut self, out: &mut Out) -> io::Result<()> {
        self.0.finish(&mut out.diagnostics);
        Ok(())
    }
    fn reports_parse_errors(&self) -> bool {
        true
    }
    fn expand(&mut self, p: &Procedural, _span: Span) -> Option<Option<f64>> {
        Some((p.subdivfunc.as_bytes() == b"DelayedReadArchive").then_some(f64::INFINITY))
    }
}
