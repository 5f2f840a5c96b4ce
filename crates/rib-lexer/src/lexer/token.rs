//! The lexer's vocabulary: tokens, the facts about malformed input, the numbers of an array, and what one
//! step of scanning did.

use rib_ast::RequestId;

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
    /// The 0377 byte: the end of a RunProgram stream (as Aqsis's and Pixie's RunProgram readers take it).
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

/// A byte that may stand in a request name (§1.8 NAME).
#[inline]
pub fn is_name_byte(b: u8) -> bool {
    (0x21..=0x7e).contains(&b) && !matches!(b, b'"' | b'#' | b'[' | b']')
}
