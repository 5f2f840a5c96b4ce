use super::number::{number, number_general};
use super::*;

fn lex_all(s: &[u8]) -> Vec<(TokenKind, Vec<u8>)> {
    let mut lx = Lexer::new();
    let mut pos = 0;
    let mut out = vec![];
    while let Lexed::Token(t) = lx.next(s, 0, pos, true) {
        let text = if t.kind == TokenKind::Str {
            lx.string.clone()
        } else {
            s[t.start..t.end].to_vec()
        };
        out.push((t.kind, text));
        pos = t.end;
    }
    out
}

fn one(s: &str) -> TokenKind {
    let v = lex_all(s.as_bytes());
    assert_eq!(v.len(), 1, "{s}: {v:?}");
    v[0].0
}

#[test]
fn real_forms() {
    for (s, v) in [
        ("12.", 12.0),
        (".34", 0.34),
        ("56.78", 56.78),
        ("-.34", -0.34),
        ("+12.", 12.0),
        ("1e5", 1e5),
        ("42e-10", 42e-10),
        ("12.e10", 12e10),
        (".34E+10", 0.34e10),
        ("1.e5", 1e5),
        ("0.E1", 0.0),
        ("0E55", 0.0),
        ("3.4028235e38", f32::MAX),
        ("0.1", 0.1),
        ("123456789.123", 123456789.123),
        ("1.00000000000000000000001", 1.0),
        ("12345678901234567890123.0", 12345678901234567890123.0),
    ] {
        assert_eq!(one(s), TokenKind::Float(v), "{s}");
    }
    assert_eq!(one("-.0"), TokenKind::Float(-0.0));
    match one("-.0") {
        TokenKind::Float(f) => assert!(f.is_sign_negative()),
        _ => unreachable!(),
    }
}

#[test]
fn fast_path_agrees_with_general_path() {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    for _ in 0..200_000 {
        let r = next();
        let digits = (r % 12) as usize;
        let mag = 10f64.powi((r >> 8) as i32 % 12 - 4);
        let x = ((r >> 20) as f64 / (1u64 << 44) as f64 - 0.5) * mag;
        let s = match r % 3 {
            0 => format!("{x:.digits$} "),
            1 => format!("{} ", (x * 1000.0) as i64),
            _ => format!("{x} "),
        };
        let b = s.as_bytes();
        assert_eq!(number(b, 0, true), number_general(b, 0, true), "{s}");
    }
}

#[test]
fn number_run_agrees_with_token_path() {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut text = String::new();
    for n in 0..50_000 {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let digits = (seed % 10) as usize;
        let x = ((seed >> 16) as f64 / (1u64 << 48) as f64 - 0.5)
            * 10f64.powi((seed >> 8) as i32 % 9 - 3);
        let sep = [" ", "  ", "\n", " "][n % 4];
        text.push_str(&match seed % 5 {
            0 => format!("{}{sep}", (x * 100.0) as i64),
            1 => format!("{x:e}{sep}"),
            _ => format!("{x:.digits$}{sep}"),
        });
    }
    text.push(']');
    let buf = text.as_bytes();
    let mut nums = Numbers::default();
    let mut lx = Lexer::new();
    let mut pos = 0;
    // Alternate the run with the token path, as the parser does, until the closing bracket.
    loop {
        let (p, _) = lx.number_run(buf, 0, pos, true, &mut nums);
        pos = p;
        if nums.closed {
            break;
        }
        match lx.next(buf, 0, pos, true) {
            Lexed::Token(Token {
                kind: TokenKind::Float(v),
                end,
                ..
            }) => {
                nums.push_float(v);
                pos = end;
            }
            Lexed::Token(Token {
                kind: TokenKind::Int(v),
                end,
                ..
            }) => {
                nums.push_int(v);
                pos = end;
            }
            Lexed::Token(Token {
                kind: TokenKind::RBracket,
                ..
            }) => break,
            other => panic!("{other:?}"),
        }
    }
    let via_run: Vec<u32> = nums.floats.iter().map(|f| f.to_bits()).collect();
    let mut via_tokens = vec![];
    let mut lx = Lexer::new();
    let mut pos = 0;
    while let Lexed::Token(t) = lx.next(buf, 0, pos, true) {
        match t.kind {
            TokenKind::Float(v) => via_tokens.push(v.to_bits()),
            TokenKind::Int(v) => via_tokens.push((v as f32).to_bits()),
            _ => {}
        }
        pos = t.end;
    }
    assert_eq!(via_run.len(), via_tokens.len());
    assert_eq!(via_run, via_tokens);
    // And every token agrees with the correctly rounded parse.
    for w in text.split_ascii_whitespace() {
        let w = w.trim_end_matches(']');
        if w.is_empty() {
            continue;
        }
        let exact: f32 = w.parse().unwrap();
        let t = one(w);
        let got = match t {
            TokenKind::Float(v) => v,
            TokenKind::Int(v) => v as f32,
            _ => panic!("{w}"),
        };
        assert_eq!(got.to_bits(), exact.to_bits(), "{w}");
    }
}

#[test]
fn name_end_matches_the_byte_rule() {
    for b in 0..=255u8 {
        for at in 0..12 {
            let mut buf = vec![b'A'; 12];
            buf[at] = b;
            let want = if is_name_byte(b) { 12 } else { at };
            assert_eq!(name_end(&buf, 0), want, "byte {b:#x} at {at}");
        }
    }
}

#[test]
fn long_numbers_in_arrays_take_the_general_path() {
    // Found by the fuzzer: 17 integer digits and 7 fraction digits overflowed the fast path's mantissa.
    let mut lx = Lexer::new();
    let mut nums = Numbers::default();
    let buf = b"11234567890123456.7890120 -5 ]";
    let (pos, _) = lx.number_run(buf, 0, 0, true, &mut nums);
    assert_eq!(pos, buf.len());
    assert_eq!(nums.floats, vec![11234567890123456.7890120f32, -5.0]);
}

#[test]
fn tokens_stay_small() {
    // The parser copies the current token on every step; a payload in an error variant once tripled it.
    assert!(
        std::mem::size_of::<TokenKind>() <= 8,
        "{}",
        std::mem::size_of::<TokenKind>()
    );
}

#[test]
fn int_forms() {
    assert_eq!(one("-0"), TokenKind::Int(0));
    assert_eq!(one("+5"), TokenKind::Int(5));
    assert_eq!(one("2147483647"), TokenKind::Int(i32::MAX));
    assert_eq!(one("-2147483648"), TokenKind::Int(i32::MIN));
    assert_eq!(one("2147483648"), TokenKind::Error(LexError::IntOverflow));
    assert_eq!(one("4294967295"), TokenKind::Error(LexError::IntOverflow));
    assert_eq!(one("1e39"), TokenKind::Error(LexError::RealOverflow));
    assert_eq!(one("-3.5e38"), TokenKind::Error(LexError::RealOverflow));
    assert_eq!(one("1e-50"), TokenKind::Float(0.0));
    assert_eq!(
        one("99999999999999999999999"),
        TokenKind::Error(LexError::IntOverflow)
    );
}

#[test]
fn invalid_numbers() {
    for s in [".", "-", "+", "-.", "+.", "1e", "1e+", "01a3", "1x"] {
        assert_eq!(one(s), TokenKind::Error(LexError::InvalidNumber), "{s}");
    }
}

#[test]
fn numbers_split_on_signs() {
    let v = lex_all(b"1-2 3+4 1.5.5");
    let kinds: Vec<_> = v.iter().map(|t| t.0).collect();
    assert_eq!(
        kinds,
        vec![
            TokenKind::Int(1),
            TokenKind::Int(-2),
            TokenKind::Int(3),
            TokenKind::Int(4),
            TokenKind::Float(1.5),
            TokenKind::Float(0.5)
        ]
    );
}

#[test]
fn strings_and_escapes() {
    let s = |x: &[u8]| {
        let v = lex_all(x);
        assert_eq!(v.len(), 1, "{v:?}");
        assert_eq!(v[0].0, TokenKind::Str);
        v[0].1.clone()
    };
    assert_eq!(s(br#""a\nb\rc\td\be\ff""#), b"a\nb\rc\td\x08e\x0cf");
    assert_eq!(s(br#""\\ \" \z""#), b"\\ \" z");
    assert_eq!(s(br#""\101\12\7\0089""#), b"A\n\x07\x0089");
    assert_eq!(s(b"\"jo\\\nined\""), b"joined");
    assert_eq!(s(b"\"jo\\\r\nined\""), b"joined");
    assert_eq!(s(b"\"jo\\\rined\""), b"joined");
    assert_eq!(s(b"\"a\r\nb\rc\nd\""), b"a\nb\nc\nd");
    assert_eq!(s(b"\"\""), b"");
    assert_eq!(s(b"\"#not a comment\""), b"#not a comment");
    assert_eq!(one("\"abc"), TokenKind::Error(LexError::UnterminatedString));
    assert_eq!(
        one("\"abc\\"),
        TokenKind::Error(LexError::UnterminatedString)
    );
}

#[test]
fn delimiters_need_no_space() {
    let v = lex_all(b"Sphere[1 -1 1 360]\"a\"\"b\"#c\n##d");
    let kinds: Vec<_> = v.iter().map(|t| t.0).collect();
    assert_eq!(
        kinds,
        vec![
            TokenKind::Name,
            TokenKind::LBracket,
            TokenKind::Int(1),
            TokenKind::Int(-1),
            TokenKind::Int(1),
            TokenKind::Int(360),
            TokenKind::RBracket,
            TokenKind::Str,
            TokenKind::Str,
            TokenKind::Comment,
            TokenKind::Structure,
        ]
    );
    assert_eq!(v[0].1, b"Sphere");
    assert_eq!(v[9].1, b"#c");
}

#[test]
fn lines_and_columns() {
    let src = b"A\r\nB\rC\n  D \"x\ny\" E";
    let mut lx = Lexer::new();
    let mut pos = 0;
    let mut got = vec![];
    while let Lexed::Token(t) = lx.next(src, 0, pos, true) {
        got.push((t.line, t.col));
        pos = t.end;
    }
    assert_eq!(got, vec![(1, 1), (2, 1), (3, 1), (4, 3), (4, 5), (5, 4)]);
}

#[test]
fn need_more_at_window_end() {
    let mut lx = Lexer::new();
    for s in [
        &b"Sphe"[..],
        b"1.5",
        b"\"abc",
        b"#comm",
        b"\"a\\",
        b"\"\\12",
        b"\r",
        b"1e",
    ] {
        assert!(
            matches!(lx.next(s, 0, 0, false), Lexed::NeedMore { resume: 0 }),
            "{s:?}"
        );
    }
    assert_eq!(lx.next(b"  ", 0, 0, false), Lexed::NeedMore { resume: 2 });
}
