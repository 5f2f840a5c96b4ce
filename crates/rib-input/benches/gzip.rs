//! Gzip input speed on the output of `../shared/bench/gen_big.py 200000`, compressed (level 6): `Source`
//! inflating on its second thread, and the parse behind it (moved here from rib-lexer's parse bench with the
//! input layer). Run: `cargo bench -p rib-input --bench gzip`.

use divan::counter::BytesCount;
use divan::Bencher;
use rib_input::Source;
use rib_lexer::Parser;
use std::sync::OnceLock;

/// The allocator of the `rib` binary, so that these figures are what `rib json` and `rib fmt` do.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[path = "../../rib-lexer/benches/common/input.rs"]
mod input;
use input::input;

fn main() {
    divan::main();
}

/// The same file gzip-compressed (level 6): inflate and parse. Counter: bytes of the decoded stream.
#[divan::bench(sample_count = 10)]
fn gzip_parse(b: Bencher) {
    static GZ: OnceLock<Vec<u8>> = OnceLock::new();
    let data = input();
    let gz = GZ.get_or_init(|| {
        use std::io::Write;
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(6));
        e.write_all(data).unwrap();
        e.finish().unwrap()
    });
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let src = Source::new(std::io::Cursor::new(divan::black_box(gz.as_slice()))).unwrap();
        let mut n = 0usize;
        for item in Parser::new(src) {
            n += item.is_ok() as usize;
        }
        n
    });
}
