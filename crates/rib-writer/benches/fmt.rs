//! `rib fmt` speed on the output of `../shared/bench/gen_big.py 200000` (issue 5's targets: ASCII -> ASCII at
//! least 300 MB/s, ASCII -> binary at least 400 MB/s of input), next to the plain parse of the same bytes in
//! the same run. Run: `cargo bench -p rib-writer`. The file is read from `$RIB_BENCH_FILE`, else
//! `bench-data/big.rib` (written by gen_big.py when missing); the bench is skipped when neither can be had.

use divan::counter::BytesCount;
use divan::Bencher;
use rib_lexer::Parser;
use rib_writer::{Encoding, Format, RibWriter};
use std::path::PathBuf;
use std::sync::OnceLock;

/// The allocator of the `rib` binary, so that these figures are what `rib fmt` does.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn input() -> Option<&'static [u8]> {
    static DATA: OnceLock<Option<Vec<u8>>> = OnceLock::new();
    DATA.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
        let path = std::env::var_os("RIB_BENCH_FILE")
            .map(PathBuf::from)
            .unwrap_or_else(|| root.join("bench-data/big.rib"));
        if !path.exists() {
            std::fs::create_dir_all(path.parent()?).ok()?;
            let status = std::process::Command::new("python3")
                .arg(root.join("../shared/bench/gen_big.py"))
                .arg("200000")
                .arg(&path)
                .status()
                .ok()?;
            if !status.success() {
                return None;
            }
        }
        std::fs::read(&path).ok()
    })
    .as_deref()
}

fn main() {
    if input().is_none() {
        eprintln!("fmt bench: no bench-data/big.rib and no gen_big.py to write it; skipped");
        return;
    }
    divan::main();
}

/// The typed parse alone: the baseline the fmt figures are read against.
#[divan::bench(sample_count = 10)]
fn parse(b: Bencher) {
    let data = input().unwrap();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let mut n = 0usize;
        for item in Parser::from_bytes(divan::black_box(data)) {
            n += item.is_ok() as usize;
        }
        n
    });
}

fn fmt(data: &[u8], format: &Format) -> usize {
    let mut w = RibWriter::new(Sink(0), format);
    for item in Parser::from_bytes(divan::black_box(data)) {
        w.request(&item.unwrap().value).unwrap();
    }
    w.finish().unwrap().0
}

/// Parse and print formatted ASCII on one thread, into a sink that counts bytes.
#[divan::bench(sample_count = 10)]
fn fmt_ascii(b: Bencher) {
    let data = input().unwrap();
    b.counter(BytesCount::of_slice(data))
        .bench(|| fmt(data, &Format::default()));
}

/// Parse and encode as binary RIB, on one thread (what `rib fmt --encoding binary` does).
#[divan::bench(sample_count = 10)]
fn fmt_binary(b: Bencher) {
    let data = input().unwrap();
    let format = Format {
        encoding: Encoding::Binary,
        ..Format::default()
    };
    b.counter(BytesCount::of_slice(data))
        .bench(|| fmt(data, &format));
}

/// Counts what is written.
struct Sink(usize);

impl std::io::Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0 += divan::black_box(buf).len();
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

fn fmt_parallel(data: &[u8], format: &Format) -> usize {
    let mut w = rib_writer::ParallelWriter::new(Sink(0), format);
    for item in Parser::from_bytes(divan::black_box(data)) {
        w.request(item.unwrap()).unwrap();
    }
    w.finish().unwrap().0
}

/// What `rib fmt` does (with two cores or more): parsing on this thread, formatting on two others.
#[divan::bench(sample_count = 10)]
fn fmt_ascii_threads(b: Bencher) {
    let data = input().unwrap();
    b.counter(BytesCount::of_slice(data))
        .bench(|| fmt_parallel(data, &Format::default()));
}

/// Parsing on this thread, encoding on another: measured slower than `fmt_binary` (the hand-over costs more
/// than the encoding), so `rib fmt --encoding binary` does not do it.
#[divan::bench(sample_count = 10)]
fn fmt_binary_threads(b: Bencher) {
    let data = input().unwrap();
    let format = Format {
        encoding: Encoding::Binary,
        ..Format::default()
    };
    b.counter(BytesCount::of_slice(data))
        .bench(|| fmt_parallel(data, &format));
}

fn parsed() -> &'static [rib_ast::Request] {
    static REQS: OnceLock<Vec<rib_ast::Request>> = OnceLock::new();
    REQS.get_or_init(|| {
        Parser::from_bytes(input().unwrap())
            .map(|i| i.unwrap().value)
            .collect()
    })
}

/// Formatting alone, from requests parsed beforehand (counter: bytes of the input they came from).
#[divan::bench(sample_count = 10)]
fn print_ascii_only(b: Bencher) {
    let data = input().unwrap();
    let reqs = parsed();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let mut w = RibWriter::new(Sink(0), &Format::default());
        for r in reqs {
            w.request(r).unwrap();
        }
        w.finish().unwrap().0
    });
}
