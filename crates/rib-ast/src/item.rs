//! The stream's items: what every source (the parser, the input layer) hands its consumers (the validator, the
//! renderer, the writers), and what a consumer may be asked of a procedural the source could expand.

use crate::{Procedural, Request, RequestId, Span, Spanned};
use std::fmt;

/// How bad a diagnostic is: a parse diagnostic or a rule's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// The input is read, with the meaning one implementation's dialect gives it, or something the stream
    /// names could not be followed; the stream goes on.
    Warning,
    /// The request could not be read (a parse error: it is not in the stream) or breaks a rule.
    Error,
}

impl Severity {
    pub const fn name(self) -> &'static str {
        match self {
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

/// A parse diagnostic: where, and what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// The offending token (or the end of input).
    pub span: Span,
    pub message: String,
    /// The request being read, when the diagnostic is inside one.
    pub request: Option<RequestId>,
    pub severity: Severity,
    pub kind: ErrorKind,
}

/// What a [`ParseError`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The bytes do not read as RIB (or read only in a dialect: a warning).
    Syntax,
    /// A ReadArchive the input layer was asked to follow could not be read (not found, unreadable, or an
    /// include cycle): a warning just after the ReadArchive request, spanning it.
    ArchiveNotRead,
    /// A procedural the input layer was asked to expand was not (RunProgram not allowed or failed, DynamicLoad,
    /// an unknown procedural, a DelayedReadArchive file not found, expansions nested too deep): a warning just
    /// after the Procedural request, spanning it.
    ProceduralNotExpanded,
}

impl ParseError {
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParseError {}

/// One item of the stream: a request with its span, or a diagnostic. A warning comes just before the request
/// it is about.
pub type Item = Result<Spanned<Request>, ParseError>;

/// The consumer's part in expanding procedurals: the input layer hands a `Procedural` request on like any
/// other, then asks this whether to expand it in place (Procedural "DelayedReadArchive" and "RunProgram",
/// RISpec 3.2 §5.7). A renderer answers from the bound on screen; a checker may expand every one.
pub trait ExpandProcedural {
    /// The level of detail to expand `p` at (the area of its bound in raster pixels, as RunProgram is told),
    /// or None to leave it unexpanded (off screen, in a frame not rendered, inside an object definition).
    fn detail(&mut self, p: &Procedural, span: Span) -> Option<f64>;
}

/// Expands no procedural (a consumer with no opinion: the formatter, the JSON printer).
pub struct NeverExpand;

impl ExpandProcedural for NeverExpand {
    fn detail(&mut self, _: &Procedural, _: Span) -> Option<f64> {
        None
    }
}
