//! `rib diff A B`: a semantic diff of two RIB streams (ASCII, binary or gzip alike), requests compared as typed
//! values and aligned by block structure (crate::diff); each side's requests printed as `rib fmt` writes
//! them, with their place. Exit 0: the same; 1: different; 2: an input could not be opened or read.

use crate::diff::{self, Change, Op, Req, Tolerance};
use crate::input::{self, Input};
use crate::json::{push_request, push_str};
use crate::report::Reporter;
use crate::ExitStatus;
use ri_validate::{Diagnostic, Severity};
use rib_ast::{NeverExpand, Request};
use rib_input::Stream;
use rib_writer::{AsciiOptions, AsciiWriter};
use std::cell::RefCell;
use std::io::{self, Write};

/// The arguments of `rib diff`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The first RIB file (ASCII, binary or gzip); `-` reads standard input.
    #[arg(value_name = "A")]
    pub a: String,
    /// The second RIB file; `-` reads standard input.
    #[arg(value_name = "B")]
    pub b: String,
    /// Numbers within EPS of each other are the same: |a - b| <= EPS * max(1, |a|, |b|) (absolute below 1,
    /// relative above). 0 (the default) asks for equal values; `1` and `1.0` are always equal.
    #[arg(long, value_name = "EPS", default_value_t = 0.0, value_parser = tolerance)]
    pub tolerance: f64,
    /// Compare comments (`#...`) and structure lines (`##...`) too; without it they are ignored, as layout is.
    #[arg(long)]
    pub comments: bool,
    /// Print one JSON object a change (NDJSON) instead of the unified-diff-like text.
    #[arg(long)]
    pub json: bool,
}

fn tolerance(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t >= 0.0 && t.is_finite() => Ok(t),
        _ => Err(format!("not a number >= 0: {s}")),
    }
}

/// Runs `rib diff` as the command line gives it.
pub fn run(args: &Args, out: &mut dyn Write, err: &mut dyn Write) -> ExitStatus {
    if args.a == "-" && args.b == "-" {
        let _ = writeln!(
            err,
            "rib diff: only one of A and B can be standard input (-)"
        );
        return ExitStatus::Trouble;
    }
    let mut status = ExitStatus::Clean;
    let a = super::opened(input::open(&args.a), err, &mut status);
    let b = super::opened(input::open(&args.b), err, &mut status);
    let (Some(a), Some(b)) = (a, b) else {
        return ExitStatus::Trouble;
    };
    diff_inputs(a, b, args, out, err)
}

/// `rib diff` over two opened inputs: the changes on `out`, parse diagnostics on `err`.
pub fn diff_inputs(
    a: Input,
    b: Input,
    args: &Args,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> ExitStatus {
    let diags = RefCell::new(Diags {
        reporter: Reporter::new(
            crate::report::Format::Human,
            crate::report::color_on_stderr(),
        ),
        err,
        errors: 0,
    });
    let names = [a.name.clone(), b.name.clone()];
    let side = |inp: Input| Requests {
        stream: input::stream(inp.reader, &inp.name, rib_input::Options::default()),
        comments: args.comments,
        diags: &diags,
    };
    let mut printer = Printer {
        names: &names,
        json: args.json,
        out,
        started: false,
        after: None,
    };
    let result = diff::diff(side(a), side(b), Tolerance(args.tolerance), &mut |c| {
        printer.change(c)
    })
    .and_then(|s| printer.out.flush().map(|()| s));
    let diags = diags.into_inner();
    match result {
        _ if diags.errors > 0 => ExitStatus::Trouble,
        Ok(s) if s.same() => ExitStatus::Clean,
        Ok(_) => ExitStatus::Errors,
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => ExitStatus::Errors,
        Err(e) => {
            let _ = writeln!(diags.err, "rib: writing output: {e}");
            ExitStatus::Trouble
        }
    }
}

/// The one printer's reports of both sides' parse diagnostics, and how many were errors.
struct Diags<'w> {
    reporter: Reporter,
    err: &'w mut dyn Write,
    errors: usize,
}

/// One side's requests: parse diagnostics reported as they come, comments left out unless asked for.
struct Requests<'d, 'w> {
    stream: Stream,
    comments: bool,
    diags: &'d RefCell<Diags<'w>>,
}

impl Iterator for Requests<'_, '_> {
    type Item = Req;
    fn next(&mut self) -> Option<Req> {
        loop {
            match self.stream.next(&mut NeverExpand)? {
                Ok(r) if !self.comments && matches!(r.value, Request::ArchiveRecord(_)) => {}
                Ok(r) => return Some(r),
                Err(e) => {
                    let d = Diagnostic::from_parse(&e);
                    let mut g = self.diags.borrow_mut();
                    let g = &mut *g;
                    g.errors += (d.severity == Severity::Error) as usize;
                    let _ = g
                        .reporter
                        .diagnostic(self.stream.files(), &d, &mut io::sink(), g.err);
                }
            }
        }
    }
}

/// Prints changes as text or NDJSON.
struct Printer<'n, 'o> {
    names: &'n [String; 2],
    json: bool,
    out: &'o mut dyn Write,
    /// The `---`/`+++` header is written.
    started: bool,
    /// Where the last change left off in each stream, and the blocks it was in (a change that goes on from
    /// there stays in the same hunk).
    after: Option<(usize, usize, Vec<String>)>,
}

/// A request as `rib fmt` writes it at `depth`, and the depth after it; a request with no ASCII form (a NaN)
/// is named with the reason.
fn formatted(r: &Request, depth: usize, width: usize) -> (String, usize) {
    let opts = AsciiOptions {
        width,
        ..AsciiOptions::default()
    };
    let mut w = AsciiWriter::in_memory(opts, 128);
    w.set_depth(depth);
    match w.request(r) {
        Ok(()) => {
            let after = w.depth();
            let text = String::from_utf8_lossy(&w.into_buffer()).into_owned();
            (text, after)
        }
        Err(e) => {
            let name = String::from_utf8_lossy(r.name());
            (format!("{name} ({e})\n"), depth)
        }
    }
}

/// `file:line`, or `file: byte N` in binary input.
fn place(file: &str, r: &Req) -> String {
    if r.span.line > 0 {
        format!("{file}:{}", r.span.line)
    } else {
        format!("{file}: byte {}", r.span.offset)
    }
}

impl Printer<'_, '_> {
    fn change(&mut self, c: &Change) -> io::Result<()> {
        let path: Vec<String> = c
            .path
            .iter()
            .map(|(a, _)| formatted(&a.value, 0, usize::MAX).0.trim().to_string())
            .collect();
        if self.json {
            return self.json_change(c, &path);
        }
        if !self.started {
            writeln!(self.out, "--- {}\n+++ {}", self.names[0], self.names[1])?;
            self.started = true;
        }
        let goes_on =
            matches!(&self.after, Some((a, b, p)) if *a == c.at_a && *b == c.at_b && *p == path);
        if !goes_on {
            let within = if path.is_empty() {
                "top level".to_string()
            } else {
                path.join(" > ")
            };
            writeln!(self.out, "@@ {within} @@")?;
        }
        let (sign, file) = match c.op {
            Op::Delete => ('-', &self.names[0]),
            Op::Insert => ('+', &self.names[1]),
        };
        let mut depth = 0;
        let mut text = String::new();
        for r in c.requests {
            let at = place(file, r);
            let (lines, after) = formatted(&r.value, depth, AsciiOptions::default().width);
            depth = after;
            for (k, line) in lines.lines().enumerate() {
                text.push(sign);
                if k == 0 {
                    text.push_str(&at);
                    text.push_str(": ");
                } else {
                    text.extend(std::iter::repeat_n(' ', at.len() + 2));
                }
                text.push_str(line);
                text.push('\n');
            }
        }
        self.out.write_all(text.as_bytes())?;
        let n = c.requests.len();
        self.after = Some(match c.op {
            Op::Delete => (c.at_a + n, c.at_b, path),
            Op::Insert => (c.at_a, c.at_b + n, path),
        });
        Ok(())
    }

    /// `{"op":"delete","file":...,"at_a":N,"at_b":N,"path":[...],"requests":[...]}`.
    fn json_change(&mut self, c: &Change, path: &[String]) -> io::Result<()> {
        let (op, file) = match c.op {
            Op::Delete => ("delete", &self.names[0]),
            Op::Insert => ("insert", &self.names[1]),
        };
        let mut s = format!("{{\"op\":\"{op}\",\"file\":");
        push_str(&mut s, file);
        s.push_str(&format!(
            ",\"at_a\":{},\"at_b\":{},\"path\":[",
            c.at_a, c.at_b
        ));
        for (i, p) in path.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            push_str(&mut s, p);
        }
        s.push_str("],\"requests\":[");
        for (i, r) in c.requests.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            push_request(&mut s, &r.value, &r.span);
        }
        s.push_str("]}\n");
        self.out.write_all(s.as_bytes())
    }
}
