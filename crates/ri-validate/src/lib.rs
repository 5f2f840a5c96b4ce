//! A streaming validator of typed RIB requests: it tracks the graphics state its rules need (the block stack,
//! live light and object handles, the open motion block, the token dictionary, attributes resources and named
//! coordinate systems) and emits diagnostics with
//! stable codes (see [`codes::CODES`]), passing the requests on unchanged.
//!
//! ```
//! use ri_validate::{Options, Validator};
//! let mut v = Validator::new(Options::default());
//! let mut out = Vec::new();
//! for item in rib_lexer::parse_bytes(b"WorldBegin\nAttributeBegin\nTransformBegin\nAttributeEnd\nWorldEnd\n") {
//!     v.item(&item, &mut out);
//! }
//! v.finish(&mut out);
//! assert_eq!(out[0].code.code, "E0008");
//! ```
//!
//! Architecture invariant: it never changes or drops a request, and it knows requests only through the
//! `rib_ast::REQUESTS` table (modes, block roles, flags) and the typed request structs.

pub mod codes;
mod counts;
pub mod diagnostic;
mod motion;
mod names;
mod params;
mod tags;
mod transform;
mod validator;

pub use codes::{Code, Severity, CODES};
pub use diagnostic::{position, Diagnostic};
pub use validator::{Options, Validator};

/// Lints a whole buffer (tests, small inputs): every diagnostic in stream order. With
/// `options.follow_archives`, ReadArchive names are looked for from the current folder.
pub fn lint_bytes(bytes: &[u8], options: Options) -> Vec<Diagnostic> {
    let mut v = Validator::new(options);
    let mut out = Vec::new();
    let parser = rib_lexer::Parser::from_bytes(bytes);
    if options.follow_archives {
        let dir = std::env::current_dir().unwrap_or_default();
        for item in rib_input::Expander::new(parser, "<bytes>", dir, Vec::new()) {
            v.item(&item, &mut out);
        }
    } else {
        for item in parser {
            v.item(&item, &mut out);
        }
    }
    v.finish(&mut out);
    out
}
