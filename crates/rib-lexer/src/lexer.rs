//! The ASCII token scanner (RIB-FACTS §1). It works on a byte window and never allocates per token: names are
//! ranges of the window, numbers are values, and a string's decoded bytes land in one reused buffer.
//! It never prints and never builds messages; the parser turns its facts into diagnostics.
//! A byte >= 0200 at a token boundary is a binary token (§2.1): rib-binary decodes it, and the lexer
//! resolves it against the stream's definitions, so ASCII and binary mix token by token.

use rib_ast::RequestId;
use rib_binary::{BinError, BinToken, Decoded, Define, Definitions, RequestName};

/// What a token is. Text of names and comments is the window range `start..end` (comments without `#`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TokenKind {
    Name,
    Int(i32),
    Float(f32),
    /// A string; its decoded bytes are in [`Lexer::string`].
    Str,
    LBracket,
    RBracket,
    /// `#text` (§1.2).
    Comment,
    /// `##text` (§1.2).
    Structure,
    /// A binary request reference (0246) to a request of the table.
    Request(RequestId),
    /// A binary request reference to a name the table does not know; the name is in [`Lexer::string`].
    EncodedName,
    /// A binary float array (0310-0313), a whole bracketed array; its values are in [`Lexer::floats`].
    FloatArray,
    /// The 0377 byte: the end of a RunProgram stream (RIB-FACTS §8 item 19).
    EndOfStream,
    Error(LexError),
    /// The end of input (never in a [`Token`] from [`Lexer::next`]; the parser's marker).
    Eof,
}

impl TokenKind {
    /// A token that starts a request or ends the stream: where the previous request ends.
    #[inline]
    pub fn ends_request(self) -> bool {
        matches!(
            self,
            TokenKind::Name
                | TokenKind::Request(_)
                | TokenKind::EncodedName
                | TokenKind::Eof
                | TokenKind::EndOfStream
        )
    }
}

/// Facts about malformed input, as tokens (rustc_lexer style).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LexError {
    /// `.`, `-`, `1e`, `01a3` (§1.3 "invalid").
    InvalidNumber,
    /// An integer literal outside i32 (§1.3 "Overflow": never wrap).
    IntOverflow,
    /// A real literal beyond the f32 range (RIB reals are 32-bit; ASCII RIB has no infinity).
    RealOverflow,
    /// A string with no closing quote before the end of input.
    UnterminatedString,
    /// A control byte outside any token.
    UnexpectedByte(u8),
    /// A malformed binary token or a reference to an undefined code (§2.2); what it is, is in
    /// [`Lexer::bin_error`] (kept out of the token so that tokens stay small).
    Binary,
}

/// A token: its kind, its range in the current window, and where it starts (1-based line and byte column).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Token {
    pub kind: TokenKind,
    pub start: usize,
    pub end: usize,
    pub line: u32,
    pub col: u32,
}

/// The numbers of one array being read: integers until the first real, then all as reals (§1.5).
#[derive(Debug, Default)]
pub struct Numbers {
    pub ints: Vec<i32>,
    pub floats: Vec<f32>,
    /// Whether a real has been seen (the values are in `floats`).
    pub real: bool,
    /// Whether [`Lexer::number_run`] stopped by taking the closing `]`.
    pub closed: bool,
}

impl Numbers {
    pub fn clear(&mut self) {
        self.ints.clear();
        self.floats.clear();
        self.real = false;
        self.closed = false;
    }
    pub fn push_int(&mut self, v: i32) {
        if self.real {
            self.floats.push(v as f32);
        } else {
            self.ints.push(v);
        }
    }
    pub fn push_float(&mut self, v: f32) {
        if !self.real {
            self.real = true;
            self.floats.extend(self.ints.iter().map(|&i| i as f32));
            self.ints.clear();
        }
        self.floats.push(v);
    }
    pub fn is_empty(&self) -> bool {
        self.ints.is_empty() && self.floats.is_empty()
    }
}

/// What [`Lexer::space`] found.
enum Space {
    Skipped(usize),
    /// A token starts here.
    Token,
    NeedMore,
    End,
}

/// What a binary token came to.
enum Binary {
    Token(TokenKind, usize),
    /// A definition, applied: lexing goes on at this position.
    Defined(usize),
    NeedMore,
}

/// What [`Lexer::next_into`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// The token is written.
    Token,
    /// The window ends inside a token: refill and ask again from here (whitespace before it is consumed).
    NeedMore(usize),
    Eof,
}

/// Result of asking for the next token.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lexed {
    Token(Token),
    /// The window ends inside a token: refill and ask again from `resume` (whitespace before it is consumed).
    NeedMore {
        resume: usize,
    },
    Eof,
}

/// Scanner state that outlives one window: line tracking and the string buffer.
#[derive(Debug)]
pub struct Lexer {
    /// Decoded bytes of the last string token.
    pub string: Vec<u8>,
    /// Values of the last binary float array.
    pub floats: Vec<f32>,
    /// The stream's binary request and string definitions (§2.2 0314-0320).
    pub defs: Definitions,
    /// The error of the last `LexError::Binary` token.
    pub bin_error: Option<BinError>,
    line: u32,
    /// Absolute offset of the first byte of the current line.
    line_start: u64,
    /// Fraction digits of the last real read by [`Lexer::number_run`] (0 to 7).
    frac_guess: usize,
    /// Whether the last string may hold line breaks (it took the general path).
    string_breaks: bool,
}

impl Default for Lexer {
    fn default() -> Self {
        Lexer {
            string: Vec::new(),
            floats: Vec::new(),
            defs: Definitions::new(),
            bin_error: None,
            line: 1,
            line_start: 0,
            frac_guess: 5,
            string_breaks: false,
        }
    }
}

const ONES: u64 = 0x0101_0101_0101_0101;
const HIGHS: u64 = 0x8080_8080_8080_8080;

/// The high bit of each byte of `x` below `n` (exact for the lowest such byte; bytes above it may be marked
/// by borrows).
#[inline(always)]
fn bytes_below(x: u64, n: u8) -> u64 {
    x.wrapping_sub(ONES * n as u64) & !x & HIGHS
}

/// The end of a request name that continues at `i`: the first byte that is not a name byte (§1.8), 8 bytes at
/// a time.
#[inline(always)]
fn name_end(buf: &[u8], mut i: usize) -> usize {
    while let Some(w) = buf.get(i..i + 8) {
        let x = u64::from_le_bytes(w.try_into().unwrap());
        let stop = bytes_below(x, 0x21) // whitespace and control bytes
            | ((x | x.wrapping_add(ONES)) & HIGHS) // 0x7f and above
            | bytes_below(x ^ (ONES * 0x22), 2) // `"` and `#`
            | bytes_below(x ^ (ONES * 0x5b), 1) // `[`
            | bytes_below(x ^ (ONES * 0x5d), 1); // `]`
        if stop != 0 {
            return i + (stop.trailing_zeros() / 8) as usize;
        }
        i += 8;
    }
    while i < buf.len() && is_name_byte(buf[i]) {
        i += 1;
    }
    i
}

/// A byte that may stand in a request name (§1.8 NAME).
#[inline]
pub fn is_name_byte(b: u8) -> bool {
    (0x21..=0x7e).contains(&b) && !matches!(b, b'"' | b'#' | b'[' | b']')
}

const POW10: [f32; 11] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];

impl Lexer {
    pub fn new() -> Self {
        Self::default()
    }

    /// Line and column of an absolute offset on the current line or later on it (used for end-of-input).
    pub fn position(&self, abs: u64) -> (u32, u32) {
        (self.line, (abs.saturating_sub(self.line_start) + 1) as u32)
    }

    /// Scans the next token of `buf[pos..]`. `base` is the absolute offset of `buf[0]`; `eof` says that no
    /// bytes follow the window.
    pub fn next(&mut self, buf: &[u8], base: u64, pos: usize, eof: bool) -> Lexed {
        let mut tok = Token {
            kind: TokenKind::Eof,
            start: 0,
            end: 0,
            line: 0,
            col: 0,
        };
        match self.next_into(buf, base, pos, eof, &mut tok) {
            Step::Token => Lexed::Token(tok),
            Step::NeedMore(resume) => Lexed::NeedMore { resume },
            Step::Eof => Lexed::Eof,
        }
    }

    /// [`Lexer::next`], writing the token into `out` (the parser's current token) instead of returning it.
    #[inline(always)]
    pub fn next_into(
        &mut self,
        buf: &[u8],
        base: u64,
        mut pos: usize,
        eof: bool,
        out: &mut Token,
    ) -> Step {
        'token: loop {
            loop {
                match self.space(buf, base, pos, eof) {
                    Space::Skipped(p) => pos = p,
                    Space::Token => break,
                    Space::NeedMore => return Step::NeedMore(pos),
                    Space::End => return Step::Eof,
                }
            }
            let start = pos;
            let b = buf[pos];
            let kind_end = match b {
                b'[' => Some((TokenKind::LBracket, pos + 1)),
                b']' => Some((TokenKind::RBracket, pos + 1)),
                b'"' => self.string(buf, pos, eof),
                b'#' => comment(buf, pos, eof),
                b'0'..=b'9' | b'+' | b'-' | b'.' => number(buf, pos, eof),
                0x80..=0xff => match self.binary(buf, pos, eof) {
                    Binary::Token(kind, end) => Some((kind, end)),
                    Binary::Defined(end) => {
                        // A definition emits no token (§2.2): go on after it.
                        pos = end;
                        continue 'token;
                    }
                    Binary::NeedMore => None,
                },
                _ if is_name_byte(b) => {
                    let e = name_end(buf, pos + 1);
                    if e == buf.len() && !eof {
                        None
                    } else {
                        Some((TokenKind::Name, e))
                    }
                }
                _ => Some((TokenKind::Error(LexError::UnexpectedByte(b)), pos + 1)),
            };
            let Some((kind, end)) = kind_end else {
                return Step::NeedMore(start);
            };
            if b >= 0x80 {
                // Binary tokens are not on a line: their place is their byte offset.
                *out = Token {
                    kind,
                    start,
                    end,
                    line: 0,
                    col: 0,
                };
                return Step::Token;
            }
            *out = Token {
                kind,
                start,
                end,
                line: self.line,
                col: (base + start as u64 - self.line_start + 1) as u32,
            };
            if kind == TokenKind::Str && self.string_breaks {
                // Line breaks inside the string, counted once the string is complete.
                self.count_lines(&buf[start..end], base + start as u64);
            }
            return Step::Token;
        }
    }

    /// The hot loop of numeric arrays: scans whitespace and numbers from `pos`, appending integers to `ints`
    /// until the first real, then everything to `floats` (§1.5: one real makes the array real). Stops, with
    /// the whitespace before it consumed, at anything else, at an invalid number, or where the window ends
    /// inside a number. Returns the stop position and the end of the last number taken.
    pub fn number_run(
        &mut self,
        buf: &[u8],
        base: u64,
        mut pos: usize,
        eof: bool,
        out: &mut Numbers,
    ) -> (usize, Option<usize>) {
        let Numbers {
            ints,
            floats,
            real,
            closed,
        } = out;
        let mut last = None;
        loop {
            // The common case, with no bounds checks: `-1.23456 ` with 32 bytes of window to spare. The
            // vector is a local here so that its length stays in a register.
            let mut fl = std::mem::take(floats);
            let mut is_real = *real;
            let mut last_here = last;
            // The guess as a local, with its masks, so that they stay in registers.
            let mut guess = self.frac_guess;
            let mut guess_mask = low_bytes(guess + 1);
            let mut guess_bits = 0x80u64 << (8 * guess);
            while let Some(w) = buf.get(pos..pos + 32) {
                let mut j = 0;
                while j < 8 && w[j] == b' ' {
                    j += 1;
                }
                let neg = w[j] == b'-';
                let mut k = j + (neg as usize | (w[j] == b'+') as usize);
                let d0 = k;
                let mut mant: u64 = 0;
                while k < 18 && w[k].is_ascii_digit() {
                    mant = mant * 10 + (w[k] - b'0') as u64;
                    k += 1;
                }
                let int_digits = k - d0;
                if w[k] != b'.' {
                    // An integer, or not a plain number at all: the general way.
                    break;
                }
                k += 1;
                let f0 = k;
                // Fraction digits by SWAR. Files print reals with a fixed number of decimals, so the count
                // is guessed from the last number and only checked: the next position does not wait on the
                // data.
                let chunk = u64::from_le_bytes(w[f0..f0 + 8].try_into().unwrap());
                let non = non_digits(chunk);
                let frac = if (non & guess_mask) == guess_bits {
                    guess
                } else {
                    let n = (non.trailing_zeros() / 8) as usize;
                    guess = n.min(7);
                    guess_mask = low_bytes(guess + 1);
                    guess_bits = 0x80 << (8 * guess);
                    n
                };
                k = f0 + frac;
                // At most 7 fraction digits, 1 to 15 digits in all (so that `mant` stays exact in f64), then a
                // space, `]` or LF.
                if frac >= 8
                    || (int_digits + frac).wrapping_sub(1) > 14
                    || !matches!(w[k], b' ' | b']' | b'\n')
                {
                    break;
                }
                mant = mant * POW10_U64[frac] + digits_value(chunk, frac);
                // mant < 2^50: the signed conversion is exact and one instruction.
                let x = mant as i64 as f64 * INV10[frac];
                if (x.to_bits() & 0x1fff_ffff).wrapping_sub(0x1000_0000 - 8) <= 16 {
                    break;
                }
                if !is_real {
                    is_real = true;
                    fl.extend(ints.iter().map(|&i| i as f32));
                    ints.clear();
                }
                fl.push(f32::from_bits((x as f32).to_bits() | ((neg as u32) << 31)));
                pos += k;
                last_here = Some(pos);
            }
            *floats = fl;
            *real = is_real;
            last = last_here;
            self.frac_guess = guess;
            match self.space(buf, base, pos, eof) {
                Space::Skipped(p) => {
                    pos = p;
                    continue;
                }
                Space::NeedMore | Space::End => return (pos, last),
                Space::Token => {}
            }
            match buf[pos] {
                b'0'..=b'9' | b'+' | b'-' | b'.' => match number(buf, pos, eof) {
                    Some((TokenKind::Float(v), end)) => {
                        if !*real {
                            *real = true;
                            floats.extend(ints.iter().map(|&i| i as f32));
                            ints.clear();
                        }
                        floats.push(v);
                        pos = end;
                        last = Some(end);
                    }
                    Some((TokenKind::Int(v), end)) => {
                        if *real {
                            floats.push(v as f32);
                        } else {
                            ints.push(v);
                        }
                        pos = end;
                        last = Some(end);
                    }
                    _ => return (pos, last),
                },
                b']' => {
                    // The closing bracket: taken here, which saves a token round trip per array.
                    *closed = true;
                    return (pos + 1, last);
                }
                _ => return (pos, last),
            }
        }
    }

    fn binary_error(&mut self, e: BinError) -> TokenKind {
        self.bin_error = Some(e);
        TokenKind::Error(LexError::Binary)
    }

    /// A binary token at `buf[pos]` (a byte >= 0200), resolved against the stream's definitions.
    #[inline(always)]
    fn binary(&mut self, buf: &[u8], pos: usize, eof: bool) -> Binary {
        // The codes a request stream is mostly made of, whole in the window (rib-binary's quick reads):
        // anything else, an undefined reference, or a token cut by the window's end takes the general
        // decoder, which gives the same tokens.
        match buf[pos] {
            0xa6 => {
                if let Some((id, end)) = rib_binary::quick_request(buf, pos, &self.defs) {
                    return Binary::Token(TokenKind::Request(id), end);
                }
            }
            0xc8..=0xcb => {
                if let Some((payload, end)) = rib_binary::quick_float_array(buf, pos) {
                    self.floats.clear();
                    rib_binary::decode_floats_into(payload, &mut self.floats);
                    return Binary::Token(TokenKind::FloatArray, end);
                }
            }
            _ => {
                if let Some((s, end)) = rib_binary::quick_string(buf, pos, &self.defs) {
                    self.string.clear();
                    self.string.extend_from_slice(s);
                    return Binary::Token(TokenKind::Str, end);
                }
            }
        }
        self.binary_general(buf, pos, eof)
    }

    /// [`Lexer::binary`] for every code, through rib-binary's decoder.
    #[inline(never)]
    fn binary_general(&mut self, buf: &[u8], pos: usize, eof: bool) -> Binary {
        let (token, end) = match rib_binary::decode(buf, pos, eof) {
            Decoded::NeedMore => return Binary::NeedMore,
            Decoded::Error { error, end } => return Binary::Token(self.binary_error(error), end),
            Decoded::Token { token, end } => (token, end),
        };
        let kind = match token {
            BinToken::Int(v) => TokenKind::Int(v),
            BinToken::Float(v) => TokenKind::Float(v),
            BinToken::Str(s) => {
                self.string.clear();
                self.string.extend_from_slice(s);
                TokenKind::Str
            }
            BinToken::StrRef(n) => match self.defs.string(n) {
                Ok(s) => {
                    self.string.clear();
                    self.string.extend_from_slice(s);
                    TokenKind::Str
                }
                Err(e) => self.binary_error(e),
            },
            BinToken::FloatArray { payload, .. } => {
                self.floats.clear();
                rib_binary::decode_floats_into(payload, &mut self.floats);
                TokenKind::FloatArray
            }
            BinToken::RequestRef(code) => match self.defs.request(code) {
                Ok(RequestName::Known(id)) => TokenKind::Request(*id),
                Ok(RequestName::Unknown(name)) => {
                    self.string.clear();
                    self.string.extend_from_slice(name);
                    TokenKind::EncodedName
                }
                Err(e) => self.binary_error(e),
            },
            BinToken::EndOfStream => TokenKind::EndOfStream,
            BinToken::DefineRequest(_) | BinToken::DefineString(_) => {
                let define = token.as_define().expect("a definition");
                return self.definition(buf, define, end, eof);
            }
        };
        Binary::Token(kind, end)
    }

    /// The string that completes a definition (0314-0316): the next token, binary or ASCII, must be one
    /// (§2.2; a define followed by anything else is a protocolbotch, §1.9).
    fn definition(&mut self, buf: &[u8], define: Define, mut at: usize, eof: bool) -> Binary {
        while at < buf.len() && matches!(buf[at], b' ' | b'\t' | b'\n' | b'\r') {
            at += 1;
        }
        let end = match buf.get(at) {
            None if !eof => return Binary::NeedMore,
            Some(&b) if b >= 0x80 => match rib_binary::decode(buf, at, eof) {
                Decoded::NeedMore => return Binary::NeedMore,
                Decoded::Token {
                    token: BinToken::Str(s),
                    end,
                } => {
                    self.string.clear();
                    self.string.extend_from_slice(s);
                    end
                }
                Decoded::Token { token, .. } => {
                    let error = BinError::DefineWithoutString {
                        define,
                        found: token.describe(),
                    };
                    return Binary::Token(self.binary_error(error), at);
                }
                Decoded::Error { error, end } => {
                    return Binary::Token(self.binary_error(error), end)
                }
            },
            Some(b'"') => match self.string(buf, at, eof) {
                None => return Binary::NeedMore,
                Some((TokenKind::Str, end)) => end,
                Some((kind, end)) => return Binary::Token(kind, end),
            },
            _ => {
                let found = if at < buf.len() {
                    "an ASCII token"
                } else {
                    "the end of input"
                };
                let error = BinError::DefineWithoutString { define, found };
                return Binary::Token(self.binary_error(error), at);
            }
        };
        match self.defs.complete(define, &self.string) {
            Ok(()) => Binary::Defined(end),
            Err(e) => Binary::Token(self.binary_error(e), end),
        }
    }

    /// One step over whitespace at `pos`, counting lines: LF, CRLF and a lone CR each end a line.
    #[inline(always)]
    fn space(&mut self, buf: &[u8], base: u64, pos: usize, eof: bool) -> Space {
        let Some(&b) = buf.get(pos) else {
            return if eof { Space::End } else { Space::NeedMore };
        };
        match b {
            // Space and tab (§1.1), and FF/VT as C's isspace has them (RISpec's list is UNCONFIRMED; we chose
            // lenience).
            b' ' | b'\t' | 0x0b | 0x0c => Space::Skipped(pos + 1),
            b'\n' => {
                self.line += 1;
                self.line_start = base + pos as u64 + 1;
                Space::Skipped(pos + 1)
            }
            b'\r' => {
                match buf.get(pos + 1) {
                    Some(b'\n') => {}
                    None if !eof => return Space::NeedMore,
                    _ => {
                        self.line += 1;
                        self.line_start = base + pos as u64 + 1;
                    }
                }
                Space::Skipped(pos + 1)
            }
            _ => Space::Token,
        }
    }

    fn count_lines(&mut self, s: &[u8], abs: u64) {
        for i in memchr::memchr2_iter(b'\n', b'\r', s) {
            if s[i] == b'\r' && s.get(i + 1) == Some(&b'\n') {
                continue;
            }
            self.line += 1;
            self.line_start = abs + i as u64 + 1;
        }
    }

    /// A string token (§1.4): escapes, octal, line continuation; raw CR and CRLF become LF, as Aqsis and C text
    /// streams read them.
    fn string(&mut self, buf: &[u8], start: usize, eof: bool) -> Option<(TokenKind, usize)> {
        let out = &mut self.string;
        out.clear();
        // Short plain strings ("P", "Cs", "plastic") by a byte loop: no escapes, no line breaks.
        let body = start + 1;
        let mut i = body;
        while i < buf.len() && i < body + 32 {
            match buf[i] {
                b'"' => {
                    out.extend_from_slice(&buf[body..i]);
                    self.string_breaks = false;
                    return Some((TokenKind::Str, i + 1));
                }
                b'\\' | b'\r' | b'\n' => break,
                _ => i += 1,
            }
        }
        self.string_breaks = true;
        let mut i = body;
        loop {
            let Some(j) = memchr::memchr3(b'"', b'\\', b'\r', &buf[i..]) else {
                return if eof {
                    Some((TokenKind::Error(LexError::UnterminatedString), buf.len()))
                } else {
                    None
                };
            };
            let j = i + j;
            out.extend_from_slice(&buf[i..j]);
            match buf[j] {
                b'"' => return Some((TokenKind::Str, j + 1)),
                b'\r' => {
                    out.push(b'\n');
                    i = j + 1;
                    match buf.get(i) {
                        Some(b'\n') => i += 1,
                        None if !eof => return None,
                        _ => {}
                    }
                }
                _ => {
                    // Backslash escape.
                    let Some(&c) = buf.get(j + 1) else {
                        return if eof {
                            Some((TokenKind::Error(LexError::UnterminatedString), buf.len()))
                        } else {
                            None
                        };
                    };
                    i = j + 2;
                    match c {
                        b'n' => out.push(b'\n'),
                        b'r' => out.push(b'\r'),
                        b't' => out.push(b'\t'),
                        b'b' => out.push(0x08),
                        b'f' => out.push(0x0c),
                        b'0'..=b'7' => {
                            // 1 to 3 octal digits; 8 and 9 end the sequence. A value over 0377 keeps its low 8
                            // bits (the spec says nothing; C compilers do the same).
                            let mut v: u32 = (c - b'0') as u32;
                            let mut k = 0;
                            while k < 2 {
                                match buf.get(i) {
                                    Some(&d @ b'0'..=b'7') => {
                                        v = v * 8 + (d - b'0') as u32;
                                        i += 1;
                                        k += 1;
                                    }
                                    None if !eof => return None,
                                    _ => break,
                                }
                            }
                            out.push(v as u8);
                        }
                        b'\n' => {}
                        b'\r' => match buf.get(i) {
                            Some(b'\n') => i += 1,
                            None if !eof => return None,
                            _ => {}
                        },
                        // `\\`, `\"`, and any other character: the backslash is dropped.
                        other => out.push(other),
                    }
                }
            }
        }
    }
}

fn comment(buf: &[u8], start: usize, eof: bool) -> Option<(TokenKind, usize)> {
    let end = match memchr::memchr2(b'\n', b'\r', &buf[start..]) {
        Some(j) => start + j,
        None if eof => buf.len(),
        None => return None,
    };
    if buf.get(start + 1) == Some(&b'#') {
        Some((TokenKind::Structure, end))
    } else {
        Some((TokenKind::Comment, end))
    }
}

/// A number (§1.3): int or real by spelling. Returns None when the window ends inside it.
#[inline(never)]
fn number(buf: &[u8], start: usize, eof: bool) -> Option<(TokenKind, usize)> {
    // Fast path for the common spellings `-12`, `3.25`, `-.5`: at most 8 digits on each side of the point, no
    // exponent, followed by a delimiter. Everything else goes the general way.
    // Signs are random in real data: step over them without a branch.
    let neg = buf[start] == b'-';
    let mut i = start + (neg as usize | (buf[start] == b'+') as usize);
    let mut mant: u64 = 0;
    let d0 = i;
    while i < buf.len() && buf[i].is_ascii_digit() {
        mant = mant.wrapping_mul(10).wrapping_add((buf[i] - b'0') as u64);
        i += 1;
    }
    let mut ndig = i - d0;
    let mut frac = 0usize;
    let mut real = false;
    if i < buf.len() && buf[i] == b'.' {
        real = true;
        i += 1;
        let f0 = i;
        while i < buf.len() && buf[i].is_ascii_digit() {
            mant = mant.wrapping_mul(10).wrapping_add((buf[i] - b'0') as u64);
            i += 1;
        }
        frac = i - f0;
        ndig += frac;
        if frac > 8 {
            return number_general(buf, start, eof);
        }
    }
    if i < buf.len() && ndig > 0 && ndig <= 19 && !is_name_byte_not_sign(buf[i]) {
        if !real {
            if mant <= (1u64 << 31) - (!neg as u64) {
                let v = if neg {
                    (mant as i64).wrapping_neg()
                } else {
                    mant as i64
                };
                return Some((TokenKind::Int(v as i32), i));
            }
        } else if ndig <= 15 {
            // mant < 2^50 is exact in f64; the product with the f64 reciprocal is within 2 ulps of the true
            // quotient, so rounding it to f32 is correct unless it lies next to an f32 rounding midpoint, where
            // the general (correctly rounded) path decides.
            let x = mant as f64 * INV10[frac];
            let low = x.to_bits() & 0x1fff_ffff;
            if low.wrapping_sub(0x1000_0000 - 8) > 16 {
                let v = f32::from_bits((x as f32).to_bits() | ((neg as u32) << 31));
                return Some((TokenKind::Float(v), i));
            }
        }
    }
    number_general(buf, start, eof)
}

const INV10: [f64; 9] = [1.0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];

const POW10_U64: [u64; 8] = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000, 10_000_000];

/// The high bit of each byte of `chunk` that is not an ASCII digit. Borrows and carries move only toward
/// later bytes, past the first non-digit, so the lowest set bit is exact.
#[inline(always)]
fn non_digits(chunk: u64) -> u64 {
    let b = chunk.wrapping_sub(0x3030_3030_3030_3030);
    let a = chunk.wrapping_add(0x4646_4646_4646_4646);
    (a | b) & 0x8080_8080_8080_8080
}

/// A mask of the low `n` bytes (n from 1 to 8).
#[inline(always)]
fn low_bytes(n: usize) -> u64 {
    u64::MAX >> (64 - 8 * n)
}

/// The value of the first `n` (0 to 7) bytes of `chunk`, all ASCII digits.
#[inline(always)]
fn digits_value(chunk: u64, n: usize) -> u64 {
    // Move the n digits to the top bytes: the low bytes become leading zeros.
    let mut v = ((chunk.wrapping_sub(0x3030_3030_3030_3030)) & 0x0f0f_0f0f_0f0f_0f0f)
        .wrapping_shl(8 * (8 - n as u32));
    v = v.wrapping_mul(2561) >> 8;
    v = (v & 0x00ff_00ff_00ff_00ff).wrapping_mul(6_553_601) >> 16;
    v = (v & 0x0000_ffff_0000_ffff).wrapping_mul(42_949_672_960_001) >> 32;
    v * (n != 0) as u64
}

/// A byte that would continue a number's word: a name byte other than a sign or a point.
#[inline(always)]
fn is_name_byte_not_sign(b: u8) -> bool {
    is_name_byte(b) && !matches!(b, b'+' | b'-' | b'.')
}

#[inline(never)]
fn number_general(buf: &[u8], start: usize, eof: bool) -> Option<(TokenKind, usize)> {
    let mut i = start;
    let neg = buf[i] == b'-';
    if buf[i] == b'-' || buf[i] == b'+' {
        i += 1;
    }
    let mut mant: u64 = 0;
    let mut sig = 0u32; // significant digits in `mant`
    let mut dropped = 0i32; // integer digits past 19 significant ones
    let mut digits = 0u32;
    while let Some(&d) = buf.get(i) {
        if !d.is_ascii_digit() {
            break;
        }
        if sig < 19 {
            mant = mant * 10 + (d - b'0') as u64;
            if mant != 0 {
                sig += 1;
            }
        } else {
            dropped += 1;
        }
        digits += 1;
        i += 1;
    }
    let mut is_real = false;
    let mut frac = 0i32;
    if buf.get(i) == Some(&b'.') {
        is_real = true;
        i += 1;
        while let Some(&d) = buf.get(i) {
            if !d.is_ascii_digit() {
                break;
            }
            if sig < 19 {
                mant = mant * 10 + (d - b'0') as u64;
                if mant != 0 {
                    sig += 1;
                }
                frac += 1;
            }
            digits += 1;
            i += 1;
        }
    }
    let mut exp: i32 = 0;
    let mut bad = digits == 0;
    if matches!(buf.get(i), Some(b'e' | b'E')) && digits > 0 {
        is_real = true;
        i += 1;
        let mut eneg = false;
        if matches!(buf.get(i), Some(b'+' | b'-')) {
            eneg = buf[i] == b'-';
            i += 1;
        }
        let mut ed = 0;
        while let Some(&d) = buf.get(i) {
            if !d.is_ascii_digit() {
                break;
            }
            exp = exp.saturating_mul(10).saturating_add((d - b'0') as i32);
            ed += 1;
            i += 1;
        }
        if ed == 0 {
            bad = true;
        }
        if eneg {
            exp = -exp;
        }
    }
    if i == buf.len() && !eof {
        return None;
    }
    // A number runs into a name character: `01a3` is one invalid token, not a number and a name (§1.3).
    if i < buf.len() && is_name_byte(buf[i]) && !matches!(buf[i], b'+' | b'-' | b'.') {
        bad = true;
        while i < buf.len() && is_name_byte(buf[i]) {
            i += 1;
        }
        if i == buf.len() && !eof {
            return None;
        }
    }
    if bad {
        return Some((TokenKind::Error(LexError::InvalidNumber), i));
    }
    if !is_real {
        let limit = if neg { 1u64 << 31 } else { (1u64 << 31) - 1 };
        if dropped > 0 || mant > limit {
            return Some((TokenKind::Error(LexError::IntOverflow), i));
        }
        let v = if neg {
            (mant as i64).wrapping_neg()
        } else {
            mant as i64
        };
        return Some((TokenKind::Int(v as i32), i));
    }
    let e10 = exp.saturating_sub(frac).saturating_add(dropped);
    // Clinger's fast path: an exact mantissa and an exact power of ten give a correctly rounded quotient.
    let v = if mant <= (1 << 24) && (-10..=10).contains(&e10) {
        let m = mant as f32;
        let v = if e10 < 0 {
            m / POW10[(-e10) as usize]
        } else {
            m * POW10[e10 as usize]
        };
        if neg {
            -v
        } else {
            v
        }
    } else {
        match fast_float2::parse::<f32, _>(&buf[start..i]) {
            Ok(v) if v.is_infinite() => return Some((TokenKind::Error(LexError::RealOverflow), i)),
            Ok(v) => v,
            Err(_) => return Some((TokenKind::Error(LexError::InvalidNumber), i)),
        }
    };
    Some((TokenKind::Float(v), i))
}

#[cfg(test)]
mod tests {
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
}
