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

/// `rib lint`'s answer to procedurals: read every DelayedReadArchive, expand nothing else.
struct DelayedOnly;

impl rib_ast::ExpandProcedural for DelayedOnly {
    fn detail(&mut self, p: &rib_ast::Procedural, _: rib_ast::Span) -> Option<f64> {
        (p.subdivfunc.as_bytes() == b"DelayedReadArchive").then_some(f64::INFINITY)
    }
}

/// The parse with every request through the validator, as `rib lint` runs it (through the input layer with
/// archives, inline archives and procedurals on; diagnostics collected).
#[divan::bench(sample_count = 10)]
fn lint(b: Bencher) {
    let data = input();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let mut v = Validator::new(Options::default());
        let mut out = Vec::new();
        let options = rib_input::Options {
            archives: true,
            inline_archives: true,
            procedurals: true,
            ..rib_input::Options::default()
        };
        let mut stream = rib_input::Stream::new(
            divan::black_box(data),
            "big.rib",
            std::path::PathBuf::from("."),
            options,
        );
        while stream.next_with(&mut DelayedOnly, |item| v.item(item, &mut out)) {}
        v.finish(&mut out);
        assert!(
            out.is_empty(),
            "gen_big.py output lints clean: {:?}",
            out.first()
        );
        out.len()
    });
}
