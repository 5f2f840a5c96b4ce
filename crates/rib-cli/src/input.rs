//! Opening inputs: files or standard input (`-`), as a byte stream for the parser.

use std::fs::File;
use std::io::{self, Read};

/// A named input.
pub struct Input {
    pub name: String,
    pub reader: Box<dyn Read>,
}

impl Input {
    /// An input over bytes in memory (tests, archives).
    pub fn from_bytes(name: &str, bytes: Vec<u8>) -> Self {
        Input {
            name: name.to_string(),
            reader: Box::new(io::Cursor::new(bytes)),
        }
    }
}

/// Opens a file, or standard input for `-`. The error names the path.
pub fn open(path: &str) -> io::Result<Input> {
    let with_path = |e: io::Error| io::Error::new(e.kind(), format!("{path}: {e}"));
    if path == "-" {
        return Ok(Input {
            name: "<stdin>".into(),
            reader: Box::new(io::stdin()),
        });
    }
    let f = File::open(path).map_err(with_path)?;
    if f.metadata().map_err(with_path)?.is_dir() {
        return Err(with_path(io::Error::new(
            io::ErrorKind::InvalidInput,
            "is a directory",
        )));
    }
    Ok(Input {
        name: path.to_string(),
        reader: Box::new(f),
    })
}
