//! The input layer: where a stream's bytes come from and everything a stream names that brings more of them.
//! `source.rs` sniffs gzip; `archive.rs` follows ReadArchive; `procedural.rs` runs Procedural "RunProgram".
//!
//! Architecture invariant: the consumers (the validator, the renderer, the writers) see only items; every
//! expansion is decided here, and a program a file names runs only when the caller allows it.

pub mod archive;
pub mod procedural;
pub mod source;

pub use archive::{ArchiveFile, Expander};
pub use source::Source;
