//! Source excerpts for human reports: the lines around a diagnostic's spans, re-read from its file (plain
//! files by seeking, gzip files by inflating forward again), as a miette source.

use ri_validate::Diagnostic;
use rib_ast::Span;
use rib_input::ArchiveFile;
use std::collections::HashMap;
use std::fmt;
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// The files of one input (the top file and its archives), each opened again on demand to show source lines.
#[derive(Default)]
pub(crate) struct Sources {
    open: HashMap<u32, Option<Reread>>,
}

impl Sources {
    pub(crate) fn get(&mut self, files: &[ArchiveFile], file: u32) -> Option<&mut Reread> {
        // An inline archive's replay shows the lines of the file its definition is in.
        let file = files.get(file as usize).map_or(file, |f| f.source);
        self.open
            .entry(file)
            .or_insert_with(|| Reread::open(&files.get(file as usize)?.name))
            .as_mut()
    }
}

/// A file opened again to read the lines around a span: plain files by seeking; gzip files by inflating
/// forward again (span offsets are in the inflated stream), keeping the last [`KEEP`] bytes so that the
/// lines before a span and the labels near it need no restart, and giving up after [`RESTARTS`] restarts.
pub(crate) struct Reread {
    backing: Backing,
}

enum Backing {
    Plain(File),
    Gzip {
        path: PathBuf,
        stream: Option<rib_input::Source>,
        /// Inflated bytes consumed so far.
        pos: u64,
        /// The last bytes before `pos`.
        kept: Vec<u8>,
        restarts: u32,
    },
}

/// Inflated bytes kept behind the read position of a gzip file.
const KEEP: usize = 1 << 17;
/// Restarts of a gzip file's inflation (a span before the kept bytes) before excerpts are given up.
const RESTARTS: u32 = 8;

/// Bytes read on each side of a span to find its context lines.
const WINDOW: u64 = 2048;
/// Context lines shown before and after a span.
const CONTEXT: usize = 1;

impl Reread {
    fn open(name: &str) -> Option<Reread> {
        if name == "<stdin>" {
            return None;
        }
        let path = Path::new(name);
        let mut file = File::open(path).ok()?;
        if !file.metadata().ok()?.is_file() {
            return None;
        }
        let mut magic = [0u8; 2];
        let backing = if file.read_exact(&mut magic).is_ok() && magic == [0x1f, 0x8b] {
            Backing::Gzip {
                path: path.to_path_buf(),
                stream: None,
                pos: 0,
                kept: Vec::new(),
                restarts: 0,
            }
        } else {
            Backing::Plain(file)
        };
        Some(Reread { backing })
    }

    fn read_at(&mut self, start: u64, len: u64) -> io::Result<Vec<u8>> {
        match &mut self.backing {
            Backing::Plain(file) => {
                file.seek(SeekFrom::Start(start))?;
                let mut data = Vec::new();
                file.take(len).read_to_end(&mut data)?;
                Ok(data)
            }
            Backing::Gzip {
                path,
                stream,
                pos,
                kept,
                restarts,
            } => {
                let kept_start = *pos - kept.len() as u64;
                if start < kept_start || stream.is_none() {
                    if stream.is_some() {
                        *restarts += 1;
                        if *restarts > RESTARTS {
                            return Err(io::Error::other("gzip excerpts given up"));
                        }
                    }
                    *stream = Some(rib_input::Source::open(path)?);
                    *pos = 0;
                    kept.clear();
                }
                let s = stream.as_mut().expect("opened");
                let kept_start = *pos - kept.len() as u64;
                // Inflate up to the end of the range, keeping what comes after the kept window's start.
                let end = start.saturating_add(len);
                let mut buf = vec![0u8; 1 << 16];
                while *pos < end {
                    let want = (end - *pos).min(buf.len() as u64) as usize;
                    let n = s.read(&mut buf[..want])?;
                    if n == 0 {
                        break;
                    }
                    kept.extend_from_slice(&buf[..n]);
                    *pos += n as u64;
                }
                let from = (start.max(kept_start) - kept_start) as usize;
                let to = (end.min(*pos) - kept_start) as usize;
                let data = kept.get(from..to.max(from)).unwrap_or_default().to_vec();
                // Keep only the last KEEP bytes (but never less than the range just read).
                if kept.len() > KEEP.max(to - from) {
                    let cut = kept.len() - KEEP.max(to - from);
                    kept.drain(..cut);
                }
                Ok(data)
            }
        }
    }

    /// The lines around one span: (first byte, its 0-based line, end byte).
    fn range(&mut self, span: &Span) -> io::Result<(u64, usize, u64)> {
        let line_start = span
            .offset
            .saturating_sub(u64::from(span.col.saturating_sub(1)));
        let back = line_start.min(WINDOW);
        let chunk = line_start - back;
        let before = self.read_at(chunk, back)?;
        // Walk back one line at a time: `before[..pos]` ends with the newline that ends the line above `start`.
        let (mut start, mut lines_before, mut pos) = (line_start, 0, before.len());
        while lines_before < CONTEXT && pos > 0 && before[pos - 1] == b'\n' {
            match before[..pos - 1].iter().rposition(|&b| b == b'\n') {
                Some(j) => {
                    start = chunk + j as u64 + 1;
                    pos = j + 1;
                }
                None if chunk == 0 => {
                    start = 0;
                    pos = 0;
                }
                // A context line longer than the window: show fewer.
                None => break,
            }
            lines_before += 1;
        }
        let first_line = (span.line as usize - 1).saturating_sub(lines_before);
        let shown = span.len.min(WINDOW);
        let after = self.read_at(span.offset, shown + WINDOW)?;
        let mut end = span.offset + after.len() as u64;
        let mut newlines = 0;
        for (i, &b) in after.iter().enumerate().skip(shown as usize) {
            if b == b'\n' {
                newlines += 1;
                if newlines > CONTEXT {
                    end = span.offset + i as u64;
                    break;
                }
            }
        }
        Ok((start, first_line, end))
    }

    pub(crate) fn excerpt(&mut self, name: &str, d: &Diagnostic) -> io::Result<Excerpt> {
        let mut spans: Vec<(Span, Option<String>, bool)> = vec![(d.span, None, true)];
        spans.extend(
            d.labels
                .iter()
                .filter(|(s, _)| s.line > 0 && s.file == d.span.file)
                .map(|(s, l)| (*s, Some(l.clone()), false)),
        );
        let mut ranges = Vec::new();
        for (s, _, _) in &spans {
            ranges.push(self.range(s)?);
        }
        ranges.sort();
        let mut merged: Vec<(u64, usize, u64)> = Vec::new();
        for r in ranges {
            match merged.last_mut() {
                Some(m) if r.0 <= m.2 => m.2 = m.2.max(r.2),
                _ => merged.push(r),
            }
        }
        let mut windows = Vec::new();
        for (start, line, end) in merged {
            let mut data = self.read_at(start, end - start)?;
            // A lone CR ends a line for the lexer (old Mac files); miette splits lines at LF only.
            for i in 0..data.len() {
                if data[i] == b'\r' && data.get(i + 1) != Some(&b'\n') {
                    data[i] = b'\n';
                }
            }
            windows.push(Window { start, line, data });
        }
        let mut x = Excerpt {
            name: name.to_string(),
            windows,
            labels: Vec::new(),
        };
        // A request can span many lines (a mesh): mark only the first line of it.
        for (s, label, primary) in spans {
            let len = x.first_line_len(&s);
            let span = miette::SourceSpan::new((s.offset as usize).into(), len);
            x.labels.push(if primary {
                miette::LabeledSpan::new_primary_with_span(label, span)
            } else {
                miette::LabeledSpan::new_with_span(label, span)
            });
        }
        Ok(x)
    }
}

struct Window {
    start: u64,
    /// 0-based line number of its first byte.
    line: usize,
    data: Vec<u8>,
}

/// The lines of a file around the spans of one diagnostic, as a miette source.
pub(crate) struct Excerpt {
    name: String,
    windows: Vec<Window>,
    labels: Vec<miette::LabeledSpan>,
}

impl Excerpt {
    fn window(&self, offset: usize) -> Option<&Window> {
        self.windows.iter().find(|w| {
            let s = w.start as usize;
            offset >= s && offset <= s + w.data.len()
        })
    }

    fn first_line_len(&self, s: &Span) -> usize {
        let Some(w) = self.window(s.offset as usize) else {
            return 0;
        };
        let from = (s.offset - w.start) as usize;
        let rest = &w.data[from..];
        let len = rest
            .iter()
            .position(|&b| b == b'\n' || b == b'\r')
            .unwrap_or(rest.len());
        len.min(s.len as usize)
            .max(usize::from(s.len > 0 && len == 0))
    }
}

impl miette::SourceCode for Excerpt {
    fn read_span<'a>(
        &'a self,
        span: &miette::SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn miette::SpanContents<'a> + 'a>, miette::MietteError> {
        let w = self
            .window(span.offset())
            .ok_or(miette::MietteError::OutOfBounds)?;
        let local_off = span.offset() - w.start as usize;
        let len = span.len().min(w.data.len() - local_off);
        let local = miette::SourceSpan::new(local_off.into(), len);
        let c = w.data.as_slice().read_span(&local, before, after)?;
        Ok(Box::new(miette::MietteSpanContents::new_named(
            self.name.clone(),
            c.data(),
            miette::SourceSpan::new(
                (c.span().offset() + w.start as usize).into(),
                c.span().len(),
            ),
            c.line() + w.line,
            c.column(),
            c.line_count(),
        )))
    }
}

/// A diagnostic with the excerpt it is shown with.
pub(crate) struct Report<'a> {
    pub(crate) d: &'a Diagnostic,
    pub(crate) source: &'a Excerpt,
}

impl fmt::Debug for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.d, f)
    }
}

impl fmt::Display for Report<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self.d, f)
    }
}

impl std::error::Error for Report<'_> {}

impl miette::Diagnostic for Report<'_> {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        miette::Diagnostic::code(self.d)
    }
    fn severity(&self) -> Option<miette::Severity> {
        miette::Diagnostic::severity(self.d)
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        miette::Diagnostic::help(self.d)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        Some(Box::new(self.source.labels.iter().cloned()))
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(self.source)
    }
}
