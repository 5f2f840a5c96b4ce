//! The one pipeline every command runs: the input layer's items, in stream order, through a chain of sinks
//! (the validator, the renderer, a writer, the frame filter, `rib stats`, the JSON printer), with every
//! diagnostic printed as it comes by the one printer ([`crate::report`]).
//!
//! ```text
//! bytes -> rib-input (gzip/binary sniffing, archives, procedurals) -> items -> sink, sink, ... -> report
//! ```
//!
//! Nothing is held but the item being handed on and the diagnostics it caused; a sink that keeps items
//! (the threaded formatter's batches) is given them by value instead of a copy.

use crate::report::{Format, Reporter};
use ri_validate::{Diagnostic, Severity};
use rib_ast::{ExpandProcedural, Item, Procedural, Span};
use rib_input::{ArchiveFile, Stream};
use std::cell::RefCell;
use std::collections::HashSet;
use std::io::{self, Write};

/// What a sink hands back besides its work, printed right after the item that caused it: diagnostics first,
/// then the other messages in the order they were said.
#[derive(Default)]
pub struct Out {
    pub diagnostics: Vec<Diagnostic>,
    pub messages: Vec<Message>,
}

/// A message without a code.
pub enum Message {
    /// `file:line:col: warning: ...` (what the renderer does not support) or `error: ...` (a request the
    /// output encoding cannot write; counted as an error).
    Note(Span, Severity, String),
    /// A line for standard error as it is (`--stats`, an output that could not be written).
    Line(String),
}

impl Out {
    pub fn warn(&mut self, span: Span, message: String) {
        self.messages
            .push(Message::Note(span, Severity::Warning, message));
    }
    pub fn error(&mut self, span: Span, message: String) {
        self.messages
            .push(Message::Note(span, Severity::Error, message));
    }
    pub fn line(&mut self, line: String) {
        self.messages.push(Message::Line(line));
    }
}

/// A consumer of the stream.
pub trait Sink {
    /// One item, lent.
    fn item(&mut self, item: &Item, out: &mut Out) -> io::Result<()>;
    /// One item, given: the last sink of a pipeline that [`keeps_items`](Sink::keeps_items) is handed them
    /// so, without a copy.
    fn take(&mut self, item: Item, out: &mut Out) -> io::Result<()> {
        self.item(&item, out)
    }
    /// Whether this sink keeps the items it is given (then the stream moves them out to it).
    fn keeps_items(&self) -> bool {
        false
    }
    /// The end of the stream.
    fn finish(&mut self, out: &mut Out) -> io::Result<()>;
    /// Whether the sink turns parse diagnostics into reports itself (the validator does, with their codes
    /// and its own bookkeeping); when none does, the pipeline reports them.
    fn reports_parse_errors(&self) -> bool {
        false
    }
    /// The sink's say on expanding a procedural the stream could expand: `Some(answer)` (the first sink
    /// with a say decides), or None for no say.
    fn expand(&mut self, _p: &Procedural, _span: Span) -> Option<Option<f64>> {
        None
    }
    /// Whether the sink has all it wants (`rib render --sweep` needs the first frame only): reading stops
    /// after the item that made one say so, without `finish`.
    fn satisfied(&self) -> bool {
        false
    }
}

/// What the printed diagnostics added up to, and when to stop.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tally {
    pub errors: usize,
    pub warnings: usize,
    /// Warnings count as errors (`--deny warnings`) and are printed as errors.
    pub deny_warnings: bool,
    /// Stop reading after this many errors (`--max-errors`).
    pub max_errors: Option<usize>,
}

impl Tally {
    /// Counts one diagnostic (raising a denied warning to an error); true when it counts as an error.
    fn add(&mut self, d: &mut Diagnostic) -> bool {
        if d.severity == Severity::Error || self.deny_warnings {
            d.severity = Severity::Error;
            self.errors += 1;
            true
        } else {
            self.warnings += 1;
            false
        }
    }

    fn full(&self) -> bool {
        self.max_errors.is_some_and(|n| self.errors >= n)
    }
}

/// How a run ended.
#[derive(Debug)]
pub enum Ended {
    /// The stream was read to its end and every sink finished.
    Done,
    /// `--max-errors` was reached: reading stopped there.
    MaxErrors,
    /// The reader of standard output went away (`rib ... | head`): stop quietly, as ripgrep does.
    BrokenPipe,
    /// Writing failed.
    Failed(io::Error),
}

/// The printer and the tally, with where they print.
pub struct Reporting<'a> {
    pub reporter: Reporter,
    pub tally: Tally,
    /// The diagnostics of inline archives shown so far.
    pub repeats: Repeats,
    /// JSON and SARIF diagnostics (standard output).
    pub out: &'a mut dyn Write,
    /// Human reports (standard error).
    pub err: &'a mut dyn Write,
    /// Errors only (`--quiet`): warnings are counted, not printed.
    pub errors_only: bool,
}

impl<'a> Reporting<'a> {
    /// Human reports on `err` (colour on a terminal), for the commands whose output is not diagnostics.
    pub fn human(err: &'a mut dyn Write) -> Self {
        Reporting::new(
            Format::Human,
            crate::report::color_on_stderr(),
            Tally::default(),
            err,
        )
    }

    /// Nothing printed: the tally alone.
    pub fn quiet(tally: Tally) -> Reporting<'static> {
        // `io::Sink` has no size: leaking one allocates nothing.
        Reporting::new(Format::Human, false, tally, Box::leak(Box::new(io::sink())))
    }

    /// Human reports on `err`; JSON and SARIF go nowhere (use a `Reporting` of your own for those).
    fn new(format: Format, color: bool, tally: Tally, err: &'a mut dyn Write) -> Self {
        Reporting {
            reporter: Reporter::new(format, color),
            tally,
            repeats: Repeats::default(),
            out: Box::leak(Box::new(io::sink())),
            err,
            errors_only: false,
        }
    }

    /// Prints what the sinks said about one item; false when reading should stop (`--max-errors`).
    /// The common case, once an item: nothing said, nothing to do.
    #[inline(always)]
    fn flush(&mut self, items: &Stream, said: &mut Out) -> io::Result<bool> {
        if said.diagnostics.is_empty() && said.messages.is_empty() {
            return Ok(true);
        }
        self.print(items, said)
    }

    #[inline(never)]
    fn print(&mut self, items: &Stream, said: &mut Out) -> io::Result<bool> {
        let files = items.files();
        let recording = items.recording_inline();
        let mut go_on = true;
        for mut d in said.diagnostics.drain(..) {
            if !self.repeats.first(files, recording, &d) {
                continue;
            }
            let counted = self.tally.add(&mut d);
            if !counted && self.errors_only {
                continue;
            }
            self.reporter.diagnostic(files, &d, self.out, self.err)?;
            if counted && self.tally.full() {
                go_on = false;
                break;
            }
        }
        for m in said.messages.drain(..) {
            match m {
                Message::Note(span, severity, text) => {
                    if severity == Severity::Error {
                        self.tally.errors += 1;
                    } else if self.errors_only {
                        continue;
                    }
                    self.reporter
                        .note(files, &span, severity, &text, self.err)?;
                }
                Message::Line(line) => writeln!(self.err, "{line}")?,
            }
        }
        Ok(go_on)
    }
}

/// The diagnostics of inline archives shown so far. An inline archive's requests are checked where it is
/// defined (as a recorded block: their contents and nesting) and again at each ReadArchive that replays them
/// (rib_input::Stream hands a replay on with its definition's spans, in a file of its own whose `source` is
/// the definition's file): the same rule with the same message at the same place of the same text is shown
/// (and counted) the first time only. Folding here, where the file table is, keeps the validator free of any
/// knowledge of replays; only diagnostics inside a definition or a replay are remembered, so a stream
/// without inline archives costs nothing.
#[derive(Default)]
pub struct Repeats(HashSet<(&'static str, Span, String)>);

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

/// The sinks' say on procedurals, asked between items.
struct Ask<'s, 'a>(&'s RefCell<&'s mut [&'a mut dyn Sink]>);

impl ExpandProcedural for Ask<'_, '_> {
    fn detail(&mut self, p: &Procedural, span: Span) -> Option<f64> {
        let mut sinks = self.0.borrow_mut();
        sinks.iter_mut().find_map(|s| s.expand(p, span)).flatten()
    }
}

/// Runs `items` through `sinks` in order, printing every diagnostic as it comes.
pub fn run(items: &mut Stream, sinks: &mut [&mut dyn Sink], report: &mut Reporting) -> Ended {
    let pipeline_reports = !sinks.iter().any(|s| s.reports_parse_errors());
    let keeps = sinks.last().is_some_and(|s| s.keeps_items());
    let mut said = Out::default();
    let sinks = RefCell::new(sinks);
    let mut failed: Option<io::Error> = None;
    loop {
        let more = if keeps {
            match items.next(&mut Ask(&sinks)) {
                Some(item) => {
                    if pipeline_reports {
                        parse_report(&item, &mut said);
                    }
                    let mut s = sinks.borrow_mut();
                    let (last, rest) = s.split_last_mut().expect("a sink");
                    let r = rest
                        .iter_mut()
                        .try_for_each(|s| s.item(&item, &mut said))
                        .and_then(|()| last.take(item, &mut said));
                    if let Err(e) = r {
                        failed = Some(e);
                    }
                    true
                }
                None => false,
            }
        } else {
            items.next_with(&mut Ask(&sinks), |item| {
                if pipeline_reports {
                    parse_report(item, &mut said);
                }
                let r = sinks
                    .borrow_mut()
                    .iter_mut()
                    .try_for_each(|s| s.item(item, &mut said));
                if let Err(e) = r {
                    failed = Some(e);
                }
            })
        };
        if !more {
            break;
        }
        if let Some(e) = failed.take() {
            return ended(e);
        }
        match report.flush(items, &mut said) {
            Ok(true) => {}
            Ok(false) => return Ended::MaxErrors,
            Err(e) => return ended(e),
        }
        if sinks.borrow().iter().any(|s| s.satisfied()) {
            return Ended::Done;
        }
    }
    for s in sinks.borrow_mut().iter_mut() {
        if let Err(e) = s.finish(&mut said) {
            return ended(e);
        }
    }
    match report.flush(items, &mut said) {
        Ok(true) => Ended::Done,
        Ok(false) => Ended::MaxErrors,
        Err(e) => ended(e),
    }
}

fn ended(e: io::Error) -> Ended {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Ended::BrokenPipe
    } else {
        Ended::Failed(e)
    }
}

/// A parse diagnostic as a report, for pipelines with no validator.
fn parse_report(item: &Item, said: &mut Out) {
    if let Err(e) = item {
        said.diagnostics.push(Diagnostic::from_parse(e));
    }
}

/// Runs one input through `sinks` with human reports on `err` (the commands whose output is not
/// diagnostics: json, stats, fmt, frames): the exit status its diagnostics and writes give.
pub fn run_human(
    items: &mut Stream,
    sinks: &mut [&mut dyn Sink],
    err: &mut dyn Write,
) -> crate::ExitStatus {
    let mut report = Reporting::human(&mut *err);
    let ended = run(items, sinks, &mut report);
    let tally = report.tally;
    status(ended, &tally, err)
}

/// Runs `items` through `sinks` printing nothing (a second pass over an input already reported).
pub fn run_quiet(items: &mut Stream, sinks: &mut [&mut dyn Sink]) -> Ended {
    run(items, sinks, &mut Reporting::quiet(Tally::default()))
}

/// The exit status of a run: 2 when writing failed (said on `err`), 1 with errors, else 0.
pub fn status(ended: Ended, tally: &Tally, err: &mut dyn Write) -> crate::ExitStatus {
    use crate::ExitStatus;
    match ended {
        Ended::Failed(e) => {
            let _ = writeln!(err, "rib: writing output: {e}");
            ExitStatus::Trouble
        }
        Ended::BrokenPipe => ExitStatus::Clean,
        Ended::Done | Ended::MaxErrors if tally.errors > 0 => ExitStatus::Errors,
        Ended::Done | Ended::MaxErrors => ExitStatus::Clean,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records what it is handed and how.
    #[derive(Default)]
    struct Record {
        keeps: bool,
        lent: usize,
        given: usize,
        finished: bool,
        say: Option<Option<f64>>,
        asked: usize,
    }

    impl Sink for Record {
        fn item(&mut self, _: &Item, _: &mut Out) -> io::Result<()> {
            self.lent += 1;
            Ok(())
        }
        fn take(&mut self, _: Item, _: &mut Out) -> io::Result<()> {
            self.given += 1;
            Ok(())
        }
        fn keeps_items(&self) -> bool {
            self.keeps
        }
        fn finish(&mut self, _: &mut Out) -> io::Result<()> {
            self.finished = true;
            Ok(())
        }
        fn expand(&mut self, _: &Procedural, _: Span) -> Option<Option<f64>> {
            self.asked += 1;
            self.say
        }
    }

    fn stream(text: &str) -> Stream {
        let options = rib_input::Options {
            procedurals: true,
            ..rib_input::Options::default()
        };
        Stream::from_bytes("<test>", text.as_bytes(), options)
    }

    fn run_quietly(items: &mut Stream, sinks: &mut [&mut dyn Sink]) -> (Ended, Tally) {
        let mut report = Reporting::quiet(Tally::default());
        let ended = run(items, sinks, &mut report);
        (ended, report.tally)
    }

    const TEXT: &str = "WorldBegin\nSphere 1 -1\nProcedural \"DynamicLoad\" [\"x.so\" \"\"] [-1 1 -1 1 -1 1]\nWorldEnd\n";

    #[test]
    fn the_last_sink_that_keeps_items_is_given_them_and_the_others_are_lent_them() {
        let (mut first, mut last) = (
            Record::default(),
            Record {
                keeps: true,
                ..Record::default()
            },
        );
        let (ended, tally) = run_quietly(&mut stream(TEXT), &mut [&mut first, &mut last]);
        assert!(matches!(ended, Ended::Done));
        // WorldBegin, the parse error, the Procedural, WorldEnd.
        assert_eq!((first.lent, first.given), (4, 0));
        assert_eq!((last.lent, last.given), (0, 4));
        assert!(first.finished && last.finished);
        // No sink reports parse errors: the pipeline did (one error).
        assert_eq!(tally.errors, 1);
    }

    #[test]
    fn the_first_sink_with_a_say_decides_a_procedural() {
        let mut silent = Record::default();
        let mut decides = Record {
            say: Some(Some(10.0)),
            ..Record::default()
        };
        let mut never_asked = Record {
            say: Some(None),
            ..Record::default()
        };
        let (_, tally) = run_quietly(
            &mut stream(TEXT),
            &mut [&mut silent, &mut decides, &mut never_asked],
        );
        assert_eq!((silent.asked, decides.asked, never_asked.asked), (1, 1, 0));
        // Asked to expand a DynamicLoad, the input layer says it cannot (W0005).
        assert_eq!(tally.warnings, 1);
        // With no say at all, nothing is expanded and nothing is said.
        let mut none = Record::default();
        let (_, tally) = run_quietly(&mut stream(TEXT), &mut [&mut none]);
        assert_eq!((none.asked, tally.warnings), (1, 0));
    }

    #[test]
    fn max_errors_stops_reading() {
        let text = "Sphere 1\nSphere 2\nSphere 3\nWorldBegin\n";
        let mut sink = Record::default();
        let mut report = Reporting::quiet(Tally {
            max_errors: Some(2),
            ..Tally::default()
        });
        let ended = run(&mut stream(text), &mut [&mut sink], &mut report);
        assert!(matches!(ended, Ended::MaxErrors));
        assert_eq!(report.tally.errors, 2);
        assert!(!sink.finished, "the stream was not read to its end");
    }
}
