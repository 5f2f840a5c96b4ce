//! Lint speed on the output of `../shared/bench/gen_big.py 200000`, against the plain parse of the same bytes
//! in the same run (issue 4's targets: lint within 1.3x of the parse, and at least 400 MB/s).
//! Run: `cargo bench -p ri-validate --bench lint`.

use divan::counter::BytesCount;
use divan::Bencher;
use ri_validate::{Options, Validator};
use rib_lexer::Parser;

#[path = "../../rib-lexer/benches/common/input.rs"]
mod input;
use input::input;

fn main() {
    divan::main();
}

/// The typed parse alone: every request built, then dropped.
#[divan::bench(sample_count = 10)]
fn parse(b: Bencher) {
    let data = input();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let mut n = 0usize;
        for item in Parser::from_bytes(divan::black_box(data)) {
            n += item.is_ok() as usize;
        }
        n
    });
}

/// The parse with every request through the validator, as `rib lint` runs it (diagnostics collected).
#[divan::bench(sample_count = 10)]
fn lint(b: Bencher) {
    let data = input();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let mut v = Validator::new(Options {
            follow_archives: true,
            ..Options::default()
        });
        let mut out = Vec::new();
        let parser = rib_input::Expander::new(
            Parser::from_bytes(divan::black_box(data)),
            "big.rib",
            std::path::PathBuf::from("."),
            Vec::new(),
        );
        let mut parser = parser;
        while parser.next_with(|item| v.item(item, &mut out)) {}
        v.finish(&mut out);
        assert!(
            out.is_empty(),
            "gen_big.py output lints clean: {:?}",
            out.first()
        );
        out.len()
    });
}
