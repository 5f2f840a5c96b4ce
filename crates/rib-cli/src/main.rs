//! The `rib` command: argument parsing and wiring; the work lives in the library crates (ripgrep style).

use clap::{Parser, Subcommand};
use rib_cli::commands;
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
    Json(commands::json::Args),
    /// Count requests by name, frames, primitives, values and bytes (a parse-only pass).
    Stats(commands::stats::Args),
    /// Check files against the rules of RIB: block structure and modes, options after WorldBegin, light and
    /// object handles, motion blocks, transformation arguments, unknown requests, declarations and parameter
    /// values. Every diagnostic has a code (see docs/lint-codes.md). Never runs anything the file names.
    Lint(commands::lint::Args),
    /// Pretty-print RIB: one request a line, indented by block, floats in the shortest form that reads back
    /// the same; or convert between ASCII, binary and gzip.
    Fmt(commands::fmt::Args),
    /// List the frames of a file with their byte ranges and request counts, or split them into files.
    Frames(commands::frames::Args),
    /// Render every frame (or one) to its Display outputs with the bundled micro-renderer.
    Render(commands::render::Args),
    /// Compare two files as typed requests (numbers by value, comments and layout ignored), aligned by block
    /// structure; exit 0 when they are the same, 1 when they differ, 2 when one cannot be read.
    Diff(commands::diff::Args),
}

/// mimalloc: `rib fmt` frees each batch of requests long after allocating it (after the formatting threads
/// are done with it), which glibc's small per-size caches do not hold: the parsing thread of `rib fmt` on the
/// first 120k requests of gen_big 200000 ran 322M instructions with glibc and 289M with mimalloc (callgrind).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let stdout = io::stdout();
    let mut out = io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let mut err = io::stderr();
    let status = match &cli.command {
        Command::Json(args) => commands::json::run(args, &mut out, &mut err),
        Command::Stats(args) => commands::stats::run(args, &mut out, &mut err),
        Command::Lint(args) => commands::lint::run(args, &mut out, &mut err),
        Command::Fmt(args) => commands::fmt::run(args, &mut out, &mut err),
        Command::Frames(args) => commands::frames::run(args, &mut out, &mut err),
        Command::Render(args) => commands::render::run(args, &mut out, &mut err),
        Command::Diff(args) => commands::diff::run(args, &mut out, &mut err),
    };
    ExitCode::from(status as u8)
}
