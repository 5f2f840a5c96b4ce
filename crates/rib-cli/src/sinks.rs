//! The library crates' consumers as pipeline sinks.

use crate::pipeline::{Out, Sink};
use ri_validate::Validator;
use rib_ast::{Item, Procedural, Span};
use std::io;

/// The validator as `rib lint` runs it: every DelayedReadArchive is expanded (any of them could be drawn,
/// so all are checked); nothing is run.
pub struct Lint(pub Validator);

impl Sink for Lint {
    fn item(&mut self, item: &Item, out: &mut Out) -> io::Result<()> {
        self.0.item(item, &mut out.diagnostics);
        Ok(())
    }
    fn finish(&mut self, out: &mut Out) -> io::Result<()> {
        self.0.finish(&mut out.diagnostics);
        Ok(())
    }
    fn reports_parse_errors(&self) -> bool {
        true
    }
    fn expand(&mut self, p: &Procedural, _span: Span) -> Option<Option<f64>> {
        Some((p.subdivfunc.as_bytes() == b"DelayedReadArchive").then_some(f64::INFINITY))
    }
}

/// `--inline` and `--archive-path` of the commands that print or count a stream (json, stats, fmt).
#[derive(clap::Args, Clone, Debug, Default)]
pub struct InlineArgs {
    /// Read each ReadArchive's archive (a file, or an inline ArchiveBegin block of that name) in its place:
    /// the output is the stream with the archives' requests instead of the ReadArchive requests that name
    /// them. An archive that cannot be read keeps its ReadArchive, with a warning. Procedurals are left as
    /// they are.
    #[arg(long)]
    pub inline: bool,
    /// With --inline: a folder to look for archives in, after the including file's folder, the top file's
    /// and the file's `Option "searchpath" "archive"` (may be given more than once).
    #[arg(long, value_name = "DIR", requires = "inline")]
    pub archive_path: Vec<std::path::PathBuf>,
}

impl InlineArgs {
    /// What the input layer is to expand.
    pub fn options(&self) -> rib_input::Options {
        rib_input::Options {
            archives: self.inline,
            inline_archives: self.inline,
            archive_path: self.archive_path.clone(),
            ..rib_input::Options::default()
        }
    }
}

/// A sink behind which each ReadArchive the input layer read in place is left out (`--inline`): a
/// ReadArchive is held until the next item says whether it was read (an `ArchiveNotRead` warning about it
/// keeps it). One inside an inline archive's definition is kept: the input layer reads it at each replay.
pub struct Inline<S: Sink> {
    pub inner: S,
    /// `--inline` was given (else everything is handed on).
    on: bool,
    held: Option<Item>,
    /// ArchiveBegin blocks open (a definition being recorded).
    defining: u32,
}

impl<S: Sink> Inline<S> {
    pub fn new(inner: S, args: &InlineArgs) -> Self {
        Inline {
            inner,
            on: args.inline,
            held: None,
            defining: 0,
        }
    }

    /// Hands on the held ReadArchive when `next` says it was not read; drops it otherwise.
    fn settle(&mut self, next: Option<&Item>, out: &mut Out) -> io::Result<()> {
        let Some(held) = self.held.take() else {
            return Ok(());
        };
        let not_read = matches!(next, Some(Err(e)) if e.kind == rib_ast::ErrorKind::ArchiveNotRead
            && held.as_ref().is_ok_and(|r| r.span == e.span));
        if not_read {
            self.inner.take(held, out)?;
        }
        Ok(())
    }

    /// Whether `item` is a ReadArchive to hold (and the definitions' nesting, as it goes by).
    fn hold(&mut self, item: &Item) -> bool {
        if !self.on {
            return false;
        }
        match item {
            Ok(r) => match &r.value {
                rib_ast::Request::ArchiveBegin(_) => {
                    self.defining += 1;
                    false
                }
                rib_ast::Request::ArchiveEnd(_) => {
                    self.defining = self.defining.saturating_sub(1);
                    false
                }
                rib_ast::Request::ReadArchive(_) => self.defining == 0,
                _ => false,
            },
            Err(_) => false,
        }
    }
}

impl<S: Sink> Sink for Inline<S> {
    fn item(&mut self, item: &Item, out: &mut Out) -> io::Result<()> {
        self.settle(Some(item), out)?;
        if self.hold(item) {
            self.held = Some(item.clone());
            return Ok(());
        }
        self.inner.item(item, out)
    }
    fn take(&mut self, item: Item, out: &mut Out) -> io::Result<()> {
        self.settle(Some(&item), out)?;
        if self.hold(&item) {
            self.held = Some(item);
            return Ok(());
        }
        self.inner.take(item, out)
    }
    fn keeps_items(&self) -> bool {
        self.inner.keeps_items()
    }
    fn finish(&mut self, out: &mut Out) -> io::Result<()> {
        self.settle(None, out)?;
        self.inner.finish(out)
    }
    fn reports_parse_errors(&self) -> bool {
        self.inner.reports_parse_errors()
    }
}
