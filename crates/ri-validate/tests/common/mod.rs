//! The tests' way of linting bytes, as `rib lint` does: through the input layer (`rib_input::Stream`) with
//! archives, inline archives and procedurals on, every Procedural "DelayedReadArchive" expanded and no program
//! run (RunProgram and DynamicLoad are left as they are). Archives are looked for from the current folder.

use ri_validate::{Diagnostic, Options, Validator};
use rib_ast::{ExpandProcedural, Procedural, Span};

/// `rib lint`'s answer: read every DelayedReadArchive, expand nothing else.
pub struct DelayedOnly;

impl ExpandProcedural for DelayedOnly {
    fn detail(&mut self, p: &Procedural, _: Span) -> Option<f64> {
        (p.subdivfunc.as_bytes() == b"DelayedReadArchive").then_some(f64::INFINITY)
    }
}

/// Every diagnostic of a whole buffer, in stream order.
pub fn lint_bytes(bytes: &[u8], options: Options) -> Vec<Diagnostic> {
    let input = rib_input::Options {
        archives: true,
        inline_archives: true,
        procedurals: true,
        ..rib_input::Options::default()
    };
    let mut stream = rib_input::Stream::from_bytes("<bytes>", bytes, input);
    let mut v = Validator::new(options);
    let mut out = Vec::new();
    while stream.next_with(&mut DelayedOnly, |item| v.item(item, &mut out)) {}
    v.finish(&mut out);
    out
}
