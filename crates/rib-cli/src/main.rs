//! The `rib` command: argument parsing and wiring; the work lives in the library crates (ripgrep style).

use clap::{Parser, Subcommand, ValueEnum};
use rib_cli::commands::lint::{Format, LintOptions};
use rib_cli::{commands, input};
use std::io::{self, IsTerminal};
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
    /// Check files against the rules of RIB: block structure and modes, options after WorldBegin, light and
    /// object handles, motion blocks, transformation arguments, unknown requests, declarations and parameter
    /// values. Every diagnostic has a code (see docs/lint-codes.md). Never runs anything the file names.
    Lint {
        /// RIB files to check; `-` reads standard input.
        #[arg(required = true, value_name = "FILE")]
        files: Vec<String>,
        /// `human`: reports with source lines on standard error; `json`: one array on standard output;
        /// `sarif`: one SARIF 2.1.0 log on standard output.
        #[arg(long, value_enum, default_value_t = OutputFormat::Human)]
        format: OutputFormat,
        /// Stop after N errors.
        #[arg(long, value_name = "N")]
        max_errors: Option<usize>,
        /// `--deny warnings`: warnings count as errors (exit status 1).
        #[arg(long, value_enum, value_name = "WHAT")]
        deny: Vec<Deny>,
        /// Read every file as a fragment (an archive): it starts as if inside WorldBegin. Without this, a
        /// file is read as a fragment when its first deciding request is legal only inside a world.
        #[arg(long)]
        fragment: bool,
        /// A folder to look for ReadArchive files in, after the including file's folder and the top file's
        /// (may be given more than once).
        #[arg(long, value_name = "DIR")]
        archive_path: Vec<std::path::PathBuf>,
    },
    /// Pretty-print RIB: one request a line, indented by block, floats in the shortest form that reads back
    /// the same; or convert between ASCII, binary and gzip.
    Fmt(commands::fmt::Args),
    /// List the frames of a file with their byte ranges and request counts, or split them into files.
    Frames(commands::frames::Args),
    /// Render every frame (or one) to its Display outputs with the bundled micro-renderer.
    Render(commands::render::Args),
}

#[derive(Clone, Copy, ValueEnum)]
enum OutputFormat {
    Human,
    Json,
    Sarif,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Deny {
    Warnings,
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
        Command::Json { files } => {
            commands::json::run(files.iter().map(|f| input::open(f)), &mut out, &mut err)
        }
        Command::Stats { files, json } => commands::stats::run(
            files.iter().map(|f| input::open(f)),
            *json,
            &mut out,
            &mut err,
        ),
        Command::Lint {
            files,
            format,
            max_errors,
            deny,
            fragment,
            archive_path,
        } => {
            let opts = LintOptions {
                format: match format {
                    OutputFormat::Human => Format::Human,
                    OutputFormat::Json => Format::Json,
                    OutputFormat::Sarif => Format::Sarif,
                },
                max_errors: *max_errors,
                deny_warnings: deny.contains(&Deny::Warnings),
                color: io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none(),
                fragment: *fragment,
                archive_path: archive_path.clone(),
            };
            commands::lint::run(
                files.iter().map(|f| input::open(f)),
                &opts,
                &mut out,
                &mut err,
            )
        }
        Command::Fmt(args) => commands::fmt::run(args, &mut out, &mut err),
        Command::Frames(args) => commands::frames::run(args, &mut out, &mut err),
        Command::Render(args) => commands::render::run(args, &mut out, &mut err),
    };
    ExitCode::from(status as u8)
}
