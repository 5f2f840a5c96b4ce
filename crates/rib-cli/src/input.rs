//! Opening inputs: files or standard input (`-`), gzip inflated by its magic bytes (rib_input::Source).

use rib_input::Source;
use std::io::{self, Read};
use std::path::Path;

/// A named input.
pub struct Input {
    pub name: String,
    pub reader: Box<dyn Read>,
}

impl Input {
    /// An input over bytes in memory (tests, archives).
    pub fn from_bytes(name: &str, bytes: Vec<u8>) -> io::Result<Self> {
        Ok(Input {
            name: name.to_string(),
            reader: Box::new(Source::new(io::Cursor::new(bytes))?),
        })
    }
}

/// Opens a file, or standard input for `-`. The error names the path.
pub fn open(path: &str) -> io::Result<Input> {
    let with_path = |e: io::Error| io::Error::new(e.kind(), format!("{path}: {e}"));
    let source = if path == "-" {
        Source::new(io::stdin())
    } else {
        Source::open(Path::new(path))
    };
    let name = if path == "-" {
        "<stdin>".to_string()
    } else {
        path.to_string()
    };
    Ok(Input {
        name,
        reader: Box::new(source.map_err(with_path)?),
    })
}
