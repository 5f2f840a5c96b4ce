//! ASCII RIB: the lexer (tokens with byte ranges, no allocation per token) and the streaming parser that turns
//! tokens into typed requests from the rib-ast table.
//!
//! Where the bytes come from (gzip, archives, procedurals) is the input layer's business: `rib-input`.
//!
//! Architecture invariant: the lexer knows nothing of requests; the parser knows requests only through
//! `rib_ast::REQUESTS`. Neither prints.

pub mod lexer;
pub mod parser;

pub use parser::{parse_bytes, Parser};
// The stream vocabulary lives in rib-ast; re-exported for the parser's users.
pub use rib_ast::{ErrorKind, Found, Item, ParseError, Severity};
