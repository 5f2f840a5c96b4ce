//! Parse speed on the output of `../shared/bench/gen_big.py 200000` (issue 2's target: at least 500 MB/s),
//! next to a plain byte scan of the same buffer. Run: `cargo bench -p rib-lexer --bench parse`.
//! The file is read from `$RIB_BENCH_FILE`, else `bench-data/big.rib` (written by gen_big.py when missing).

use divan::counter::BytesCount;
use divan::Bencher;
use rib_lexer::Parser;
use std::sync::OnceLock;

/// The allocator of the `rib` binary, so that these figures are what `rib json` and `rib fmt` do.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[path = "common/input.rs"]
mod input;
use input::input;

fn main() {
    divan::main();
}

/// The floor: touch every byte once (count line feeds).
#[divan::bench(sample_count = 10)]
fn byte_scan(b: Bencher) {
    let data = input();
    b.counter(BytesCount::of_slice(data))
        .bench(|| data.iter().filter(|&&c| c == b'\n').count());
}

/// The typed parse: every request built, then dropped (what `rib stats` does minus counting).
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

/// 4M reals spelled like gen_big.py's (`%.5f`), space-separated, then `]`.
fn numbers() -> &'static [u8] {
    static NUMS: OnceLock<Vec<u8>> = OnceLock::new();
    NUMS.get_or_init(|| {
        let mut s = String::new();
        let mut x = 12345u64;
        for _ in 0..4_000_000 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = (x >> 11) as f64 / (1u64 << 53) as f64 * 12.0 - 6.0;
            s.push_str(&format!("{v:.5} "));
        }
        s.push(']');
        s.into_bytes()
    })
}

/// Numbers alone, through the lexer's hand-written array loop.
#[divan::bench(sample_count = 10)]
fn number_run(b: Bencher) {
    let data = numbers();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let mut lx = rib_lexer::lexer::Lexer::new();
        let mut nums = rib_lexer::lexer::Numbers::default();
        nums.floats.reserve(4_000_000);
        lx.number_run(divan::black_box(data), 0, 0, true, &mut nums);
        nums.floats.len()
    });
}

/// The same numbers through nom (`float` after `multispace0`): the alternative to the hand-written loop.
#[divan::bench(sample_count = 10)]
fn number_run_nom(b: Bencher) {
    use nom::character::complete::multispace0;
    use nom::number::complete::float;
    use nom::sequence::preceded;
    use nom::Parser as _;
    let data = numbers();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let mut out: Vec<f32> = Vec::with_capacity(4_000_000);
        let mut rest = divan::black_box(data);
        let mut p = preceded(multispace0::<&[u8], nom::error::Error<&[u8]>>, float);
        while let Ok((r, v)) = p.parse(rest) {
            out.push(v);
            rest = r;
        }
        out.len()
    });
}

/// The binary decoder alone over the same requests encoded as binary (tokens, float arrays converted, no
/// requests built): what `rib_binary::decode` costs, against the ASCII `parse` of the same requests.
#[divan::bench(sample_count = 10)]
fn binary_decode(b: Bencher) {
    let data = input();
    let bin = binary_input();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let buf = divan::black_box(bin);
        let (mut pos, mut n) = (0usize, 0usize);
        let mut floats = Vec::new();
        while pos < buf.len() {
            // The encoder writes integer arrays with ASCII brackets (binary RIB has no integer arrays).
            if buf[pos] < 0x80 {
                n += usize::from(matches!(buf[pos], b'[' | b']'));
                pos += 1;
                continue;
            }
            match rib_binary::decode(buf, pos, true) {
                rib_binary::Decoded::Token { token, end } => {
                    if let rib_binary::BinToken::FloatArray { payload, .. } = token {
                        floats.clear();
                        rib_binary::decode_floats_into(payload, &mut floats);
                    }
                    n += 1;
                    pos = end;
                }
                _ => break,
            }
        }
        assert_eq!(
            pos,
            buf.len(),
            "the encoder's output is binary tokens and brackets only"
        );
        n + floats.len()
    });
}

fn binary_input() -> &'static [u8] {
    static BIN: OnceLock<Vec<u8>> = OnceLock::new();
    BIN.get_or_init(|| {
        let mut enc = rib_binary::Encoder::new();
        for item in Parser::from_bytes(input()) {
            enc.request(&item.unwrap().value).unwrap();
        }
        enc.into_output()
    })
}

/// The same requests encoded as binary RIB (rib-binary's encoder): decode and parse. Counter: bytes of the
/// ASCII file, so that MB/s compare the same requests (issue 3's target: at least 2x the ASCII parse).
#[divan::bench(sample_count = 10)]
fn binary_parse(b: Bencher) {
    let data = input();
    let bin = binary_input();
    b.counter(BytesCount::of_slice(data)).bench(|| {
        let mut n = 0usize;
        for item in Parser::from_bytes(divan::black_box(bin)) {
            n += item.is_ok() as usize;
        }
        n
    });
}
