//! ASCII RIB: the lexer (tokens with byte ranges, no allocation per token) and the streaming parser that turns
//! tokens into typed requests from the rib-ast table.
//!
//! Architecture invariant: the lexer knows nothing of requests; the parser knows requests only through
//! `rib_ast::REQUESTS`. Neither prints.

pub mod archive;
pub mod lexer;
pub mod parser;
pub mod procedural;
pub mod source;

pub use archive::{ArchiveFile, Expander};
pub use parser::{parse_bytes, Parser};
// The stream vocabulary lives in rib-ast; re-exported for the parser's users.
pub use rib_ast::{ErrorKind, Found, Item, ParseError, Severity};
pub use source::Source;
