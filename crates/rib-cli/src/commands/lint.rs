//! `rib lint`: the parser's stream through `ri_validate::Validator`, each diagnostic printed as it comes
//! (nothing is held but the diagnostics of one request). Human output is a miette report with the lines around
//! each span, re-read from the file; JSON output is one array on `out`.

use crate::input::Input;
use crate::json::push_str;
use crate::ExitStatus;
use ri_validate::{Diagnostic, Options, Severity, Validator};
use rib_ast::{ExpandProcedural, Procedural, Span};
use rib_input::{ArchiveFile, Stream};
use std::collections::{HashMap, HashSet};
use std::fmt::{self, Write as _};
use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// miette reports on `err` (with source lines when the file can be re-read).
    Human,
    /// One JSON array of diagnostics on `out`.
    Json,
    /// One SARIF 2.1.0 log on `out` (crate::sarif).
    Sarif,
}

#[derive(Clone, Debug)]
pub struct LintOptions {
    pub format: Format,
    /// Stop after this many errors (over all inputs).
    pub max_errors: Option<usize>,
    /// Warnings count as errors for the exit status and `max_errors`.
    pub deny_warnings: bool,
    /// Colour in human output.
    pub color: bool,
    /// Read every input as a fragment (see `ri_validate::Options`).
    pub fragment: bool,
    /// Folders to look for archives in after the including file's and the top file's.
    pub archive_path: Vec<PathBuf>,
}

impl Default for LintOptions {
    fn default() -> Self {
        LintOptions {
            format: Format::Human,
            max_errors: None,
            deny_warnings: false,
            color: false,
            fragment: false,
            archive_path: Vec::new(),
        }
    }
}

/// `rib lint`: exit status 0 with no errors, 1 with errors, 2 when an input could not be opened or output
/// could not be written. The input layer (rib_input::Stream) follows ReadArchive, replays inline archives and
/// reads every Procedural "DelayedReadArchive" (what `rib render` draws where the bound is on screen); lint
/// never runs anything the input names (RunProgram and DynamicLoad are data).
pub fn run(
    inputs: impl IntoIterator<Item = io::Result<Input>>,
    opts: &LintOptions,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> ExitStatus {
    let mut status = ExitStatus::Clean;
    let mut printer = Printer::new(opts);
    let mut counts = Counts::default();
    let mut files = 0usize;
    let mut buf = Vec::new();
    let start = match opts.format {
        Format::Json => "[".to_string(),
        Format::Sarif => crate::sarif::header(),
        Format::Human => String::new(),
    };
    if out.write_all(start.as_bytes()).is_err() {
        return ExitStatus::Trouble;
    }
    'inputs: for inp in inputs {
        let Some(inp) = super::opened(inp, err, &mut status) else {
            continue;
        };
        files += 1;
        let mut sources = Sources::default();
        let mut v = Validator::new(Options {
            fragment: opts.fragment,
        });
        let dir = match inp.name.as_str() {
            "<stdin>" => PathBuf::from("."),
            name => Path::new(name)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
        };
        let input = rib_input::Options {
            archives: true,
            inline_archives: true,
            procedurals: true,
            allow_programs: false,
            archive_path: opts.archive_path.clone(),
        };
        let mut parser = Stream::new(inp.reader, &inp.name, dir, input);
        let mut repeats = Repeats::default();
        let mut done = false;
        while !done {
            if !parser.next_with(&mut DelayedOnly, |item| v.item(item, &mut buf)) {
                v.finish(&mut buf);
                done = true;
            }
            let recording = parser.recording_inline();
            for mut d in buf.drain(..) {
                if !repeats.first(parser.files(), recording, &d) {
                    continue;
                }
                let counted = counts.add(&d, opts.deny_warnings);
                // `--deny warnings`: a denied warning is reported as the error it now is (as rustc's -D).
                if counted {
                    d.severity = Severity::Error;
                }
                if let Err(e) = printer.print(parser.files(), &d, &mut sources, out, err) {
                    if e.kind() != io::ErrorKind::BrokenPipe {
                        let _ = writeln!(err, "rib: writing output: {e}");
                        return ExitStatus::Trouble;
                    }
                    return status;
                }
                if counted && opts.max_errors.is_some_and(|n| counts.errors >= n) {
                    let _ = writeln!(
                        err,
                        "rib lint: stopping after {} error{} (--max-errors)",
                        counts.errors,
                        plural(counts.errors)
                    );
                    break 'inputs;
                }
            }
        }
    }
    if opts.format != Format::Human {
        let end: &[u8] = match opts.format {
            Format::Sarif => crate::sarif::FOOTER.as_bytes(),
            _ if printer.first => b"]\n",
            _ => b"\n]\n",
        };
        if let Err(e) = out.write_all(end).and_then(|_| out.flush()) {
            if e.kind() != io::ErrorKind::BrokenPipe {
                let _ = writeln!(err, "rib: writing output: {e}");
                return ExitStatus::Trouble;
            }
        }
    } else if counts.errors + counts.warnings > 0 {
        let _ = writeln!(
            err,
            "rib lint: {} error{}, {} warning{} in {files} file{}",
            counts.errors,
            plural(counts.errors),
            counts.warnings,
            plural(counts.warnings),
            plural(files)
        );
    }
    if counts.errors > 0 {
        status = status.max(ExitStatus::Errors);
    }
    status
}

/// `rib lint`'s answer to procedurals: read every DelayedReadArchive (whatever its bound), expand nothing else.
struct DelayedOnly;

impl ExpandProcedural for DelayedOnly {
    fn detail(&mut self, p: &Procedural, _: Span) -> Option<f64> {
        (p.subdivfunc.as_bytes() == b"DelayedReadArchive").then_some(f64::INFINITY)
    }
}

/// The diagnostics of inline archives shown so far. An inline archive's requests are checked where it is
/// defined (as a recorded block: their contents and nesting) and again at each ReadArchive that replays them
/// (rib_input::Stream hands a replay on with its definition's spans, in a file of its own whose `source` is
/// the definition's file): the same rule with the same message at the same place of the same text is shown
/// (and counted) the first time only. Folding here, where the file table is, keeps the validator free of any
/// knowledge of replays; only diagnostics inside a definition or a replay are remembered, so a file without
/// inline archives costs nothing.
#[derive(Default)]
struct Repeats(HashSet<(&'static str, Span, String)>);

impl Repeats {
    /// Whether `d` is new; `recording`: the request it is about is inside an inline archive's definition.
    fn first(&mut self, files: &[ArchiveFile], recording: bool, d: &Diagnostic) -> bool {
        let replayed = files
            .get(d.span.file as usize)
            .is_some_and(|f| f.source != d.span.file);
        if !recording && !replayed {
            return true;
        }
        let at = rib_input::archive::origin(files, &d.span);
        self.0.insert((d.code.code, at, d.message.clone()))
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

#[derive(Default)]
struct Counts {
    errors: usize,
    warnings: usize,
}

impl Counts {
    /// Counts one diagnostic; true when it counts as an error.
    fn add(&mut self, d: &Diagnostic, deny_warnings: bool) -> bool {
        if d.severity == Severity::Error || deny_warnings {
            self.errors += 1;
            true
        } else {
            self.warnings += 1;
            false
        }
    }
}

struct Printer {
    format: Format,
    handler: miette::GraphicalReportHandler,
    first: bool,
    line: String,
}

impl Printer {
    fn new(opts: &LintOptions) -> Self {
        let theme = if opts.color {
            miette::GraphicalTheme::unicode()
        } else {
            miette::GraphicalTheme::unicode_nocolor()
        };
        Printer {
            format: opts.format,
            handler: miette::GraphicalReportHandler::new_themed(theme)
                .with_width(100)
                .with_links(false),
            first: true,
            line: String::new(),
        }
    }

    fn print(
        &mut self,
        files: &[ArchiveFile],
        d: &Diagnostic,
        sources: &mut Sources,
        out: &mut dyn Write,
        err: &mut dyn Write,
    ) -> io::Result<()> {
        self.line.clear();
        let file = file_name(files, &d.span);
        match self.format {
            Format::Json => {
                if !self.first {
                    self.line.push(',');
                }
                self.line.push('\n');
                push_json(&mut self.line, files, d);
                self.first = false;
                out.write_all(self.line.as_bytes())
            }
            Format::Sarif => {
                crate::sarif::push_result(&mut self.line, files, d, self.first);
                self.first = false;
                out.write_all(self.line.as_bytes())
            }
            Format::Human => {
                let excerpt = match sources.get(files, d.span.file) {
                    Some(s) if d.span.line > 0 => s.excerpt(file, d).ok(),
                    _ => None,
                };
                match excerpt {
                    Some(x) => {
                        let report = Report { d, source: &x };
                        if self.handler.render_report(&mut self.line, &report).is_err() {
                            self.line.clear();
                            plain(&mut self.line, files, d);
                        } else {
                            push_chain(&mut self.line, files, d);
                        }
                    }
                    None => plain(&mut self.line, files, d),
                }
                err.write_all(self.line.as_bytes())
            }
        }
    }
}

/// The name of the file a span is in.
fn file_name<'a>(files: &'a [ArchiveFile], span: &Span) -> &'a str {
    files
        .get(span.file as usize)
        .map_or("?", |f| f.name.as_str())
}

/// `file:line:col` of a span, in its own file.
fn location(files: &[ArchiveFile], span: &Span) -> String {
    format!("{}:{}", file_name(files, span), ri_validate::position(span))
}

/// The include chain of a diagnostic in an archive: one note a ReadArchive, innermost first.
fn push_chain(s: &mut String, files: &[ArchiveFile], d: &Diagnostic) {
    for from in rib_input::archive::chain(files, &d.span) {
        let _ = writeln!(
            s,
            "  note: in the archive read at {}",
            location(files, &from)
        );
    }
}

/// `file:line:col: error[E0003]: message` and a help line; a byte offset where there is no line.
fn plain(s: &mut String, files: &[ArchiveFile], d: &Diagnostic) {
    let file = file_name(files, &d.span);
    let level = d.severity.name();
    let code = d.code.code;
    let _ = if d.span.line > 0 {
        writeln!(
            s,
            "{file}:{}:{}: {level}[{code}]: {}",
            d.span.line, d.span.col, d.message
        )
    } else {
        writeln!(
            s,
            "{file}: byte {}: {level}[{code}]: {}",
            d.span.offset, d.message
        )
    };
    for (span, label) in &d.labels {
        let at = if span.file == d.span.file {
            ri_validate::position(span)
        } else {
            location(files, span)
        };
        let _ = writeln!(s, "  note: {at}: {label}");
    }
    if let Some(h) = &d.help {
        let _ = writeln!(s, "  help: {h}");
    }
    push_chain(s, files, d);
}

/// One diagnostic as a JSON object: file, line, column, offset, severity, code, message, help, and for a
/// diagnostic in an archive, `included_from`: the ReadArchive requests that led to it, innermost first.
fn push_json(s: &mut String, files: &[ArchiveFile], d: &Diagnostic) {
    s.push_str("{\"file\":");
    push_str(s, file_name(files, &d.span));
    let _ = write!(
        s,
        ",\"line\":{},\"column\":{},\"offset\":{},\"severity\":\"{}\",\"code\":\"{}\",\"message\":",
        d.span.line,
        d.span.col,
        d.span.offset,
        d.severity.name(),
        d.code.code
    );
    push_str(s, &d.message);
    s.push_str(",\"help\":");
    match &d.help {
        Some(h) => push_str(s, h),
        None => s.push_str("null"),
    }
    let chain = rib_input::archive::chain(files, &d.span);
    if !chain.is_empty() {
        s.push_str(",\"included_from\":[");
        for (i, from) in chain.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            s.push_str("{\"file\":");
            push_str(s, file_name(files, from));
            let _ = write!(
                s,
                ",\"line\":{},\"column\":{},\"offset\":{}}}",
                from.line, from.col, from.offset
            );
        }
        s.push(']');
    }
    s.push('}');
}

/// The files of one input (the top file and its archives), each opened again on demand to show source lines.
#[derive(Default)]
struct Sources {
    open: HashMap<u32, Option<Reread>>,
}

impl Sources {
    fn get(&mut self, files: &[ArchiveFile], file: u32) -> Option<&mut Reread> {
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
struct Reread {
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

    fn excerpt(&mut self, name: &str, d: &Diagnostic) -> io::Result<Excerpt> {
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
            windows.push(Window {
                start,
                line,
                data: self.read_at(start, end - start)?,
            });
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
struct Excerpt {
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
struct Report<'a> {
    d: &'a Diagnostic,
    source: &'a Excerpt,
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
