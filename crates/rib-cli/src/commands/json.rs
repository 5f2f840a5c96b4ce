use crate::input::Input;
use crate::json::push_request;
use crate::ExitStatus;
use rib_lexer::Parser;
use std::io::{self, Write};

/// The arguments of `rib json`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// RIB files to read; `-` reads standard input.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<String>,
}

/// `rib json` as the command line gives it.
pub fn run(args: &Args, out: &mut dyn Write, err: &mut dyn Write) -> ExitStatus {
    run_inputs(args.files.iter().map(|f| crate::input::open(f)), out, err)
}

/// `rib json`: the typed stream of each input as NDJSON on `out`; errors on `err`.
pub fn run_inputs(
    inputs: impl IntoIterator<Item = io::Result<Input>>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> ExitStatus {
    let mut status = ExitStatus::Clean;
    let mut line = String::new();
    for inp in inputs {
        let Some(inp) = super::opened(inp, err, &mut status) else {
            continue;
        };
        for item in Parser::new(inp.reader) {
            match item {
                Ok(r) => {
                    line.clear();
                    push_request(&mut line, &r.value, &r.span);
                    line.push('\n');
                    if let Err(e) = out.write_all(line.as_bytes()) {
                        return write_failed(err, e);
                    }
                }
                Err(e) => {
                    if let Err(e) = out.flush() {
                        return write_failed(err, e);
                    }
                    super::report(err, &inp.name, &e);
                    if e.is_error() {
                        status = status.max(ExitStatus::Errors);
                    }
                }
            }
        }
    }
    if let Err(e) = out.flush() {
        return write_failed(err, e);
    }
    status
}

fn write_failed(err: &mut dyn Write, e: io::Error) -> ExitStatus {
    if e.kind() == io::ErrorKind::BrokenPipe {
        return ExitStatus::Clean;
    }
    let _ = writeln!(err, "rib: writing output: {e}");
    ExitStatus::Trouble
}
