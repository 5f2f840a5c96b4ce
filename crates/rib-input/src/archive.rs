//! Following ReadArchive: a request source that reads the archives a stream names, in place, so that every
//! consumer behind it (the validator, the renderer) sees the same expansion. The ReadArchive request itself is
//! passed on first, then the archive's items; each item's span names its file (`Span::file`, an index into
//! [`Expander::files`], 0 being the top stream), and each file records the ReadArchive it was read from, so
//! that a report can show the include chain.
//!
//! Search order for a relative name (the rule): the including file's folder, the top file's folder,
//! then the extra folders given (`rib lint --archive-path`). An archive that cannot be read (not found,
//! unreadable, a cycle, too deep) is a warning item ([`ErrorKind::ArchiveNotRead`]) just after its ReadArchive,
//! and the stream goes on. Each archive has its own parser, so binary definitions (RIB-FACTS §2 0314-0316) are
//! scoped to the archive that made them. ReadArchive inside an ArchiveBegin block is recorded, not run, and a
//! ReadArchive of an inline archive's name (ArchiveBegin "name") is not looked for on disk.

use crate::source::Source;
use rib_ast::{ErrorKind, Item, ParseError, Severity};
use rib_ast::{Request, Span, Spanned};
use rib_lexer::Parser;
use std::collections::HashSet;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Archives nested deeper than this are not read (a guard behind the cycle check).
pub const MAX_DEPTH: usize = 64;

/// One file of the expansion.
#[derive(Clone, Debug)]
pub struct ArchiveFile {
    /// The name to show: the top stream's name, or the archive's path as found.
    pub name: String,
    /// The folder relative names in this file are looked up in first.
    pub dir: PathBuf,
    /// The ReadArchive that read this file (its span's `file` is the including file); None for the top stream.
    pub from: Option<Span>,
}

struct Nested {
    parser: Parser<Box<dyn Read>>,
    file: u32,
    /// The canonical path, for the cycle check.
    canonical: PathBuf,
    /// ArchiveBegin blocks open in this file.
    recording: u32,
}

/// The top stream's parser with the archives it reads.
pub struct Expander<R: Read> {
    top: Parser<R>,
    top_recording: u32,
    nested: Vec<Nested>,
    files: Vec<ArchiveFile>,
    extra: Vec<PathBuf>,
    /// Names of inline archives (ArchiveBegin) seen so far.
    inline: HashSet<Box<[u8]>>,
    /// An item to hand out before reading on (the warning of an archive that could not be read).
    pending: Option<Item>,
    /// The top file's canonical path, when it is a file (a cycle through it is a cycle too).
    top_canonical: Option<PathBuf>,
}

impl<R: Read> Expander<R> {
    /// `name` is what reports call the top stream; `dir` is its folder (the current folder for standard
    /// input); `extra` are further folders to search.
    pub fn new(top: Parser<R>, name: &str, dir: PathBuf, extra: Vec<PathBuf>) -> Self {
        Expander {
            top,
            top_recording: 0,
            nested: Vec::new(),
            files: vec![ArchiveFile {
                name: name.to_string(),
                dir,
                from: None,
            }],
            extra,
            inline: HashSet::new(),
            pending: None,
            top_canonical: Path::new(name).canonicalize().ok(),
        }
    }

    /// Every file read so far: index 0 is the top stream; `Span::file` indexes this.
    pub fn files(&self) -> &[ArchiveFile] {
        &self.files
    }

    /// The include chain of a span, innermost first: the ReadArchive spans that led to its file.
    pub fn include_chain(&self, span: &Span) -> Vec<Span> {
        chain(&self.files, span)
    }

    fn current_file(&self) -> u32 {
        self.nested.last().map_or(0, |n| n.file)
    }

    /// Where a relative name is looked for, in order.
    fn candidates(&self, name: &Path) -> Vec<PathBuf> {
        let mut dirs: Vec<&Path> = vec![&self.files[self.current_file() as usize].dir];
        dirs.push(&self.files[0].dir);
        dirs.extend(self.extra.iter().map(PathBuf::as_path));
        candidates(name, &dirs)
    }

    /// Opens the archive a ReadArchive names, or says why not.
    fn follow(&mut self, raw: &[u8], span: Span) -> Result<(), String> {
        let text = String::from_utf8_lossy(raw);
        if self.nested.len() >= MAX_DEPTH {
            return Err(format!(
                "ReadArchive \"{text}\": archives nest deeper than {MAX_DEPTH}; not read"
            ));
        }
        let name = PathBuf::from(text.as_ref());
        let candidates = self.candidates(&name);
        let Some(path) = candidates.iter().find(|p| p.is_file()) else {
            let tried: Vec<String> = candidates.iter().map(|p| p.display().to_string()).collect();
            return Err(format!(
                "ReadArchive \"{text}\": archive not found (looked in {})",
                tried.join(", ")
            ));
        };
        let canonical = path.canonicalize().unwrap_or_else(|_| path.clone());
        if self.top_canonical.as_ref() == Some(&canonical)
            || self.nested.iter().any(|n| n.canonical == canonical)
        {
            return Err(format!(
                "ReadArchive \"{text}\": {} is already being read (an include cycle); not read again",
                path.display()
            ));
        }
        let source = Source::open(path)
            .map_err(|e| format!("ReadArchive \"{text}\": {}: {e}", path.display()))?;
        let id = u32::try_from(self.files.len()).map_err(|_| "too many archives".to_string())?;
        self.files.push(ArchiveFile {
            name: path.display().to_string(),
            dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
            from: Some(span),
        });
        self.nested.push(Nested {
            parser: Parser::new(Box::new(source) as Box<dyn Read>),
            file: id,
            canonical,
            recording: 0,
        });
        Ok(())
    }

    /// Watches the requests that matter here: ArchiveBegin/End (recording) and ReadArchive (following).
    fn look(&mut self, r: &Spanned<Request>) {
        let recording = match self.nested.last_mut() {
            Some(n) => &mut n.recording,
            None => &mut self.top_recording,
        };
        match &r.value {
            Request::ArchiveBegin(a) => {
                *recording += 1;
                self.inline.insert(Box::from(a.name.as_bytes()));
            }
            Request::ArchiveEnd(_) => {
                *recording = recording.saturating_sub(1);
            }
            Request::ReadArchive(a) if *recording == 0 => {
                let name = a.filename.as_bytes();
                if self.inline.contains(name) {
                    return;
                }
                if let Err(message) = self.follow(name, r.span) {
                    self.pending = Some(Err(ParseError {
                        span: r.span,
                        message,
                        request: r.value.id(),
                        severity: Severity::Warning,
                        kind: ErrorKind::ArchiveNotRead,
                    }));
                }
            }
            _ => {}
        }
    }
}

/// Where an archive named `name` is looked for, in order: `name` itself when it is absolute, else `name` in
/// each of `dirs` (the search order is the caller's order of `dirs`), each folder once. Used by
/// ReadArchive here and by the renderer's Procedural "DelayedReadArchive".
pub fn candidates(name: &Path, dirs: &[&Path]) -> Vec<PathBuf> {
    if name.is_absolute() {
        return vec![name.to_path_buf()];
    }
    let mut seen = HashSet::new();
    dirs.iter()
        .filter(|d| seen.insert(d.to_path_buf()))
        .map(|d| d.join(name))
        .collect()
}

/// The include chain of a span over a file table, innermost first.
pub fn chain(files: &[ArchiveFile], span: &Span) -> Vec<Span> {
    let mut out = Vec::new();
    let mut file = span.file;
    while let Some(from) = files.get(file as usize).and_then(|f| f.from) {
        out.push(from);
        if out.len() > MAX_DEPTH {
            break;
        }
        file = from.file;
    }
    out
}

fn stamp(item: &mut Item, file: u32) {
    match item {
        Ok(r) => r.span.file = file,
        Err(e) => e.span.file = file,
    }
}

impl<R: Read> Iterator for Expander<R> {
    type Item = Item;

    #[inline]
    fn next(&mut self) -> Option<Item> {
        // The common case: no archive open, nothing pending. The item goes out as the parser made it (no
        // stamp: the top stream is file 0), so that it is not copied on the way.
        if self.nested.is_empty() && self.pending.is_none() {
            // Not `?`: the Option is handed on as it is (a `?` copies the item out and back in).
            let item = self.top.next();
            if let Some(Ok(r)) = &item {
                if watched(&r.value) {
                    self.look(r);
                }
            }
            return item;
        }
        self.next_slow()
    }
}

/// The requests [`Expander::look`] acts on.
#[inline]
fn watched(r: &Request) -> bool {
    matches!(
        r,
        Request::ReadArchive(_) | Request::ArchiveBegin(_) | Request::ArchiveEnd(_)
    )
}

impl<R: Read> Expander<R> {
    /// The next item, lent to `f` instead of moved out (the fast loop of a consumer that only reads items,
    /// like the validator: no copy of the item on the way); false at the end of the stream.
    #[inline]
    pub fn next_with(&mut self, f: impl FnOnce(&Item)) -> bool {
        if self.nested.is_empty() && self.pending.is_none() {
            let next = self.top.next();
            let Some(item) = &next else {
                return false;
            };
            f(item);
            if let Ok(r) = item {
                if watched(&r.value) {
                    self.look(r);
                }
            }
            return true;
        }
        match self.next_slow() {
            Some(item) => {
                f(&item);
                true
            }
            None => false,
        }
    }

    #[cold]
    fn next_slow(&mut self) -> Option<Item> {
        if let Some(p) = self.pending.take() {
            return Some(p);
        }
        loop {
            let Some(n) = self.nested.last_mut() else {
                return self.next();
            };
            let file = n.file;
            match n.parser.next() {
                Some(mut item) => {
                    stamp(&mut item, file);
                    if let Ok(r) = &item {
                        if watched(&r.value) {
                            self.look(r);
                        }
                    }
                    return Some(item);
                }
                None => {
                    self.nested.pop();
                }
            }
        }
    }
}
