//! The `rib` command: argument parsing and wiring; the work lives in the library crates (ripgrep style).

use clap::{Parser, Subcommand};
use rib_cli::{commands, input};
use std::io;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "rib",
    version,
    about = "Tools for RenderMan Interface Bytestream (RIB) files"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the typed request stream as NDJSON, one request per line.
    Json {
        /// RIB files to read; `-` reads standard input.
        #[arg(required = true, value_name = "FILE")]
        files: Vec<String>,
    },
    /// Count requests by name, frames, primitives, values and bytes (a parse-only pass).
    Stats {
        /// RIB files to read; `-` reads standard input.
        #[arg(required = true, value_name = "FILE")]
        files: Vec<String>,
        /// Print one JSON array instead of a table.
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let stdout = io::stdout();
    let mut out = io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let mut err = io::stderr();
    let status = match &cli.command {
        Command::Json { files } => {
            commands::json::run(files.iter().map(|f| input::open(f)), &mut out, &mut err)
        }
        Command::Stats { files, json } => commands::stats::run(
            files.iter().map(|f| input::open(f)),
            *json,
            &mut out,
            &mut err,
        ),
    };
    ExitCode::from(status as u8)
}
