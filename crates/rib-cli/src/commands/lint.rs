//! `rib lint`: the parser's stream through `ri_validate::Validator`, each diagnostic printed as it comes
//! (nothing is held but the diagnostics of one request) by the one printer (`crate::report`).

use crate::input::Input;
pub use crate::report::Format;
use crate::report::Reporter;
use crate::ExitStatus;
use ri_validate::{Diagnostic, Options, Severity, Validator};
use rib_lexer::{Expander, Parser};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The arguments of `rib lint`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// RIB files to check; `-` reads standard input.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<String>,
    /// `human`: reports with source lines on standard error; `json`: one array on standard output;
    /// `sarif`: one SARIF 2.1.0 log on standard output.
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Stop after N errors.
    #[arg(long, value_name = "N")]
    pub max_errors: Option<usize>,
    /// `--deny warnings`: warnings count as errors (exit status 1).
    #[arg(long, value_enum, value_name = "WHAT")]
    pub deny: Vec<Deny>,
    /// Read every file as a fragment (an archive): it starts as if inside WorldBegin. Without this, a
    /// file is read as a fragment when its first deciding request is legal only inside a world.
    #[arg(long)]
    pub fragment: bool,
    /// A folder to look for ReadArchive files in, after the including file's folder and the top file's
    /// (may be given more than once).
    #[arg(long, value_name = "DIR")]
    pub archive_path: Vec<PathBuf>,
}

/// What `--deny` takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Deny {
    Warnings,
}

/// `rib lint` as the command line gives it.
pub fn run(args: &Args, out: &mut dyn Write, err: &mut dyn Write) -> ExitStatus {
    let opts = LintOptions {
        format: args.format,
        max_errors: args.max_errors,
        deny_warnings: args.deny.contains(&Deny::Warnings),
        color: crate::report::color_on_stderr(),
        fragment: args.fragment,
        archive_path: args.archive_path.clone(),
    };
    run_inputs(
        args.files.iter().map(|f| crate::input::open(f)),
        &opts,
        out,
        err,
    )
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
/// could not be written. ReadArchive is followed (rib_lexer::Expander); lint never runs anything the input
/// names (RunProgram and DynamicLoad are data).
pub fn run_inputs(
    inputs: impl IntoIterator<Item = io::Result<Input>>,
    opts: &LintOptions,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> ExitStatus {
    let mut status = ExitStatus::Clean;
    let mut printer = Reporter::new(opts.format, opts.color);
    let mut counts = Counts::default();
    let mut files = 0usize;
    let mut buf = Vec::new();
    if printer.begin(out).is_err() {
        return ExitStatus::Trouble;
    }
    'inputs: for inp in inputs {
        let Some(inp) = super::opened(inp, err, &mut status) else {
            continue;
        };
        files += 1;
        printer.next_input();
        let mut v = Validator::new(Options {
            fragment: opts.fragment,
            follow_archives: true,
        });
        let dir = match inp.name.as_str() {
            "<stdin>" => PathBuf::from("."),
            name => Path::new(name)
                .parent()
                .map(Path::to_path_buf)
                .unwrap_or_default(),
        };
        let mut parser = Expander::new(
            Parser::new(inp.reader),
            &inp.name,
            dir,
            opts.archive_path.clone(),
        );
        let mut done = false;
        while !done {
            if !parser.next_with(|item| v.item(item, &mut buf)) {
                v.finish(&mut buf);
                done = true;
            }
            for mut d in buf.drain(..) {
                let counted = counts.add(&d, opts.deny_warnings);
                // `--deny warnings`: a denied warning is reported as the error it now is (as rustc's -D).
                if counted {
                    d.severity = Severity::Error;
                }
                if let Err(e) = printer.diagnostic(parser.files(), &d, out, err) {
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
        if let Err(e) = printer.end(out).and_then(|_| out.flush()) {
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
