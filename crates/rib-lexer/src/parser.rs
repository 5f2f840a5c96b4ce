//! The streaming request parser: a pull parser over any `Read` that yields one typed request at a time. It
//! holds one window of input (grown only to fit the longest token) and the request being built, never the
//! stream. After an error it resynchronizes at the next request name (RIB-FACTS §1.6, Aqsis' model).

use crate::lexer::{LexError, Lexer, Numbers, Step, Token, TokenKind};
use rib_ast::{
    lookup, ArchiveRecord, Arg, ArgSpec, ArgType, BasisValue, Declaration, ErrorKind, Found,
    Handle, Item, Param, ParamList, ParseError, RString, Request, RequestId, RequestSpec, Severity,
    Span, Spanned, UnknownRequest, Value,
};
use rib_binary::BinError;
use std::collections::VecDeque;
use std::io::{self, Read};

const CHUNK: usize = 256 * 1024;

/// The current token. Its window range is valid until the next token is lexed.
type Tok = Token;

/// What went wrong inside a request, before resynchronizing.
struct Failure {
    span: Span,
    message: String,
    kind: ErrorKind,
}

enum ArrayVal {
    Empty,
    Ints(Vec<i32>),
    Floats(Vec<f32>),
    Strs(Vec<RString>),
}

impl ArrayVal {
    /// The array as floats (integers converted), or None for strings.
    fn into_floats(self) -> Option<Vec<f32>> {
        match self {
            ArrayVal::Empty => Some(Vec::new()),
            ArrayVal::Ints(v) => Some(v.into_iter().map(|i| i as f32).collect()),
            ArrayVal::Floats(v) => Some(v),
            ArrayVal::Strs(_) => None,
        }
    }
    fn found(&self) -> Found {
        match self {
            ArrayVal::Empty => Found::EmptyArray,
            ArrayVal::Ints(_) => Found::IntegerArray,
            ArrayVal::Floats(_) => Found::RealArray,
            ArrayVal::Strs(_) => Found::StringArray,
        }
    }
    fn describe(&self) -> &'static str {
        match self {
            ArrayVal::Empty => "an empty array",
            ArrayVal::Ints(_) => "an array of integers",
            ArrayVal::Floats(_) => "an array of real numbers",
            ArrayVal::Strs(_) => "an array of strings",
        }
    }
}

/// A streaming RIB parser.
pub struct Parser<R> {
    reader: R,
    buf: Vec<u8>,
    filled: usize,
    pos: usize,
    base: u64,
    eof: bool,
    lex: Lexer,
    cur: Tok,
    /// Whether `cur` holds a token not yet consumed.
    peeked: bool,
    /// Comments met inside a request, emitted after it; and read errors.
    pending: VecDeque<Item>,
    /// Warnings about the request being read.
    warnings: Vec<Failure>,
    /// Tokens that stand after a complete request: reported after it.
    trailing: Option<Failure>,
    /// Whether the positional argument after the one being read is a numeric array.
    next_is_array: bool,
    /// Whether a 0377 byte ended the stream.
    ended: bool,
    /// The 0377 byte is the expected end (RunProgram's output): nothing after it is read or reported.
    marker_ends: bool,
    read_error: Option<io::Error>,
    last_end: u64,
    args: Vec<Arg>,
    nums: Numbers,
    floats: Vec<f32>,
    strs: Vec<RString>,
}

impl<'a> Parser<&'a [u8]> {
    /// A parser over bytes in memory.
    pub fn from_bytes(bytes: &'a [u8]) -> Self {
        Parser::new(bytes)
    }
}

/// Parses a whole buffer: every request and error, in stream order.
pub fn parse_bytes(bytes: &[u8]) -> Vec<Item> {
    Parser::from_bytes(bytes).collect()
}

impl<R: Read> Parser<R> {
    /// A parser for a stream that a 0377 byte ends by design (a RunProgram's answer, RIB-FACTS §3 Procedural
    /// notes): it stops there without reading on or warning.
    pub fn ending_at_marker(reader: R) -> Self {
        let mut p = Parser::new(reader);
        p.marker_ends = true;
        p
    }

    /// Whether a 0377 byte ended the stream (rather than the end of the input).
    pub fn ended_at_marker(&self) -> bool {
        self.ended
    }
}

impl<R: Read> Iterator for Parser<R> {
    type Item = Item;
    fn next(&mut self) -> Option<Item> {
        self.next_item()
    }
}

impl<R: Read> Parser<R> {
    pub fn new(reader: R) -> Self {
        Parser {
            reader,
            buf: vec![0; CHUNK],
            filled: 0,
            pos: 0,
            base: 0,
            eof: false,
            lex: Lexer::new(),
            cur: Tok {
                kind: TokenKind::Eof,
                start: 0,
                end: 0,
                line: 1,
                col: 1,
            },
            peeked: false,
            pending: VecDeque::new(),
            warnings: Vec::new(),
            trailing: None,
            next_is_array: false,
            ended: false,
            marker_ends: false,
            read_error: None,
            last_end: 0,
            args: Vec::new(),
            nums: Numbers::default(),
            floats: Vec::new(),
            strs: Vec::new(),
        }
    }

    /// Bytes of decoded input consumed so far.
    pub fn offset(&self) -> u64 {
        self.base + self.pos as u64
    }

    /// Drops `buf[..keep_from]` and reads more input behind what is left.
    #[cold]
    fn fill(&mut self, keep_from: usize) {
        if keep_from > 0 {
            self.buf.copy_within(keep_from..self.filled, 0);
            self.filled -= keep_from;
            self.base += keep_from as u64;
        }
        self.pos -= keep_from.min(self.pos);
        if self.filled == self.buf.len() {
            // One token is longer than the window: grow to fit it.
            let n = self.buf.len() * 2;
            self.buf.resize(n, 0);
        }
        loop {
            match self.reader.read(&mut self.buf[self.filled..]) {
                Ok(0) => {
                    self.eof = true;
                    return;
                }
                Ok(n) => {
                    self.filled += n;
                    return;
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => {
                    self.read_error = Some(e);
                    self.eof = true;
                    return;
                }
            }
        }
    }

    /// Lexes the next token, comments included, into `cur`.
    fn lex_raw(&mut self) {
        loop {
            match self.lex.next_into(
                &self.buf[..self.filled],
                self.base,
                self.pos,
                self.eof,
                &mut self.cur,
            ) {
                Step::Token => {
                    self.pos = self.cur.end;
                    return;
                }
                Step::Eof => {
                    let (line, col) = self.lex.position(self.base + self.filled as u64);
                    self.cur = Tok {
                        kind: TokenKind::Eof,
                        start: self.filled,
                        end: self.filled,
                        line,
                        col,
                    };
                    if let Some(e) = self.read_error.take() {
                        let span = self.span();
                        self.pending.push_back(Err(ParseError {
                            span,
                            message: format!("read error: {e}"),
                            request: None,
                            severity: Severity::Error,
                            kind: ErrorKind::ReadError(e.kind()),
                        }));
                    }
                    return;
                }
                Step::NeedMore(resume) => self.fill(resume),
            }
        }
    }

    /// Peeks the next token, comments included.
    #[inline]
    fn peek_raw(&mut self) -> TokenKind {
        if !self.peeked {
            self.lex_raw();
            self.peeked = true;
        }
        self.cur.kind
    }

    /// Peeks the next token inside a request: comments are set aside, to be emitted after the request.
    #[inline]
    fn peek(&mut self) -> TokenKind {
        loop {
            let k = self.peek_raw();
            if matches!(k, TokenKind::Comment | TokenKind::Structure) {
                self.peeked = false;
                let r = self.record();
                self.pending.push_back(Ok(r));
                continue;
            }
            return k;
        }
    }

    /// Consumes the current token.
    #[inline]
    fn bump(&mut self) {
        self.peeked = false;
        self.last_end = self.base + self.cur.end as u64;
    }

    /// The current token's span.
    fn span(&self) -> Span {
        let t = &self.cur;
        Span {
            offset: self.base + t.start as u64,
            len: (t.end - t.start) as u64,
            line: t.line,
            col: t.col,
            file: 0,
        }
    }

    /// A span from `start` (an earlier token's span) to the end of the last consumed token.
    fn span_from(&self, start: Span) -> Span {
        Span {
            len: self.last_end.saturating_sub(start.offset),
            ..start
        }
    }

    fn text(&self) -> &[u8] {
        &self.buf[self.cur.start..self.cur.end]
    }

    fn record(&self) -> Spanned<Request> {
        let t = &self.cur;
        let structure = t.kind == TokenKind::Structure;
        let skip = if structure { 2 } else { 1 };
        let kind = if structure {
            ArchiveRecord::STRUCTURE
        } else {
            ArchiveRecord::COMMENT
        };
        let text = RString::from(&self.buf[t.start + skip..t.end]);
        Spanned {
            value: Request::ArchiveRecord(ArchiveRecord {
                type_: kind.into(),
                text,
            }),
            span: self.span(),
        }
    }

    /// The 0377 byte ends the stream, as in Aqsis and Pixie (RIB-FACTS §8 item 19); what follows it is not
    /// read, and a warning says so.
    fn end_of_stream(&mut self) -> Option<Item> {
        let span = self.span();
        self.ended = true;
        self.peeked = false;
        if self.marker_ends {
            // RIB-FACTS §3 Procedural notes: the end of one RunProgram answer; the program now waits for the
            // next request, so reading on would block.
            return None;
        }
        if self.pos == self.filled && !self.eof {
            self.fill(self.pos);
        }
        if self.pos < self.filled {
            return Some(Err(ParseError {
                span,
                message: "the stream ends at this 0377 byte (RunProgram's end marker); what follows is not read"
                    .into(),
                request: None,
                severity: Severity::Warning,
                kind: ErrorKind::EndMarker,
            }));
        }
        None
    }

    fn next_item(&mut self) -> Option<Item> {
        if let Some(p) = self.pending.pop_front() {
            return Some(p);
        }
        if self.ended {
            return None;
        }
        if let Some((start, id)) = self.binary_request() {
            let result = self.parse_known(id.spec());
            return self.finish_item(start, Some(id), result);
        }
        match self.peek_raw() {
            TokenKind::Eof => return self.pending.pop_front(),
            TokenKind::EndOfStream => return self.end_of_stream(),
            TokenKind::Comment | TokenKind::Structure => {
                self.peeked = false;
                return Some(Ok(self.record()));
            }
            TokenKind::Name | TokenKind::Request(_) | TokenKind::EncodedName => {}
            _ => {
                let what = format!("expected a request name, found {}", self.describe());
                let f = self.fail(
                    None,
                    what,
                    ErrorKind::ExpectedRequest {
                        found: self.found(),
                    },
                );
                self.bump();
                self.skip_to_name();
                return Some(Err(ParseError {
                    span: f.span,
                    message: f.message,
                    request: None,
                    severity: Severity::Error,
                    kind: f.kind,
                }));
            }
        }
        let start = self.span();
        self.bump();
        let id = match self.cur.kind {
            TokenKind::Request(id) => Some(id),
            TokenKind::EncodedName => None,
            _ => lookup(self.text()),
        };
        let result = match id {
            Some(id) => self.parse_known(id.spec()),
            None => {
                let name = match self.cur.kind {
                    TokenKind::EncodedName => RString::new(&self.lex.string),
                    _ => RString::from(self.text()),
                };
                self.parse_unknown(name)
            }
        };
        self.finish_item(start, id, result)
    }

    /// A request read (or not) after its name at `start`: the item, with the warnings and trailing error it
    /// brought queued around it.
    #[inline(always)]
    fn finish_item(
        &mut self,
        start: Span,
        id: Option<RequestId>,
        result: Result<Request, Failure>,
    ) -> Option<Item> {
        let item = match result {
            // The common case first, built straight into the return value.
            Ok(value) if self.trailing.is_none() && self.warnings.is_empty() => {
                return Some(Ok(Spanned {
                    value,
                    span: self.span_from(start),
                }));
            }
            Ok(value) => {
                let item = Ok(Spanned {
                    value,
                    span: self.span_from(start),
                });
                if let Some(f) = self.trailing.take() {
                    self.skip_to_name();
                    self.pending.push_front(Err(ParseError {
                        span: f.span,
                        message: f.message,
                        request: id,
                        severity: Severity::Error,
                        kind: f.kind,
                    }));
                }
                item
            }
            Err(f) => {
                self.trailing = None;
                self.skip_to_name();
                Err(ParseError {
                    span: f.span,
                    message: f.message,
                    request: id,
                    severity: Severity::Error,
                    kind: f.kind,
                })
            }
        };
        if self.warnings.is_empty() {
            return Some(item);
        }
        // Warnings first, then the request, then the comments met inside it.
        self.pending.push_front(item);
        for w in self.warnings.drain(..).rev() {
            let w = ParseError {
                span: w.span,
                message: w.message,
                request: id,
                severity: Severity::Warning,
                kind: w.kind,
            };
            self.pending.push_front(Err(w));
        }
        self.pending.pop_front()
    }

    /// A binary request reference (0246) to a defined request of the table, straight from the window (RIB-FACTS
    /// §2.2): its span and request, consumed. Anything else is left to the token path.
    #[inline(always)]
    fn binary_request(&mut self) -> Option<(Span, RequestId)> {
        if self.peeked {
            return None;
        }
        let p = self.pos;
        let (id, end) = rib_binary::quick_request(&self.buf[..self.filled], p, &self.lex.defs)?;
        let offset = self.base + p as u64;
        self.pos = end;
        self.last_end = self.base + end as u64;
        // Binary tokens are placed by byte offset (line 0), as the lexer places them.
        Some((Span::new(offset, (end - p) as u64), id))
    }

    /// Whether the window holds, unpeeked, a binary reference to a defined request: the next request starts
    /// there (what `peek` would say, without making the token).
    #[inline(always)]
    fn at_binary_request(&self) -> bool {
        !self.peeked
            && rib_binary::is_request_ref(&self.buf[..self.filled], self.pos, &self.lex.defs)
    }

    /// Skips tokens up to the next request name (comments are kept).
    fn skip_to_name(&mut self) {
        loop {
            match self.peek() {
                k if k.ends_request() => return,
                _ => self.bump(),
            }
        }
    }

    /// The current token as a message shows it.
    fn describe(&self) -> String {
        match self.cur.kind {
            TokenKind::Request(id) => id.name().to_string(),
            TokenKind::EncodedName => String::from_utf8_lossy(&self.lex.string).into_owned(),
            TokenKind::FloatArray => format!("a float array of {}", self.lex.floats.len()),
            TokenKind::EndOfStream => "the end-of-stream byte 0377".into(),
            TokenKind::Int(_) | TokenKind::Float(_)
                if self.buf.get(self.cur.start).is_some_and(|&b| b >= 0x80) =>
            {
                match self.cur.kind {
                    TokenKind::Int(v) => v.to_string(),
                    TokenKind::Float(v) => format!("{v:?}"),
                    _ => unreachable!(),
                }
            }
            TokenKind::Name | TokenKind::Int(_) | TokenKind::Float(_) => {
                String::from_utf8_lossy(self.text()).into_owned()
            }
            TokenKind::Str => {
                let s = String::from_utf8_lossy(&self.lex.string);
                if s.chars().count() > 40 {
                    format!("\"{}...\"", s.chars().take(40).collect::<String>())
                } else {
                    format!("\"{s}\"")
                }
            }
            TokenKind::LBracket => "[".into(),
            TokenKind::RBracket => "]".into(),
            TokenKind::Comment | TokenKind::Structure => "a comment".into(),
            TokenKind::Error(e) => self.lex_message(e),
            TokenKind::Eof => "end of input".into(),
        }
    }

    fn lex_message(&self, e: LexError) -> String {
        let text = String::from_utf8_lossy(self.text());
        match e {
            LexError::InvalidNumber => format!("invalid number `{text}`"),
            LexError::IntOverflow => format!("integer `{text}` does not fit in 32 bits"),
            LexError::RealOverflow => {
                format!("real number `{text}` is too large for a 32-bit float")
            }
            LexError::UnterminatedString => "unterminated string".into(),
            LexError::UnexpectedByte(b) => format!("unexpected byte 0x{b:02x}"),
            LexError::Binary => match &self.lex.bin_error {
                Some(e) => format!("{e} [RISpec error {}]", e.rispec_name()),
                None => "malformed binary token".into(),
            },
        }
    }

    /// The kind of a malformed token's diagnostic.
    fn lex_kind(&self, e: LexError) -> ErrorKind {
        match e {
            LexError::InvalidNumber => ErrorKind::InvalidNumber,
            LexError::IntOverflow => ErrorKind::NumberOverflow { real: false },
            LexError::RealOverflow => ErrorKind::NumberOverflow { real: true },
            LexError::UnterminatedString => ErrorKind::UnterminatedString,
            LexError::UnexpectedByte(b) => ErrorKind::UnexpectedByte(b),
            LexError::Binary => match &self.lex.bin_error {
                Some(
                    e @ (BinError::NoInput
                    | BinError::Truncated { .. }
                    | BinError::StringPastEnd { .. }
                    | BinError::FloatArrayPastEnd { .. }),
                ) => ErrorKind::TruncatedBinary {
                    rispec: e.rispec_name(),
                },
                Some(e) => ErrorKind::BadBinary {
                    rispec: e.rispec_name(),
                },
                None => ErrorKind::BadBinary { rispec: "badtoken" },
            },
        }
    }

    /// The current token as a diagnostic's kind names it.
    fn found(&self) -> Found {
        match self.cur.kind {
            TokenKind::Int(_) => Found::Integer,
            TokenKind::Float(_) => Found::Real,
            TokenKind::Str => Found::String,
            TokenKind::LBracket => Found::OpenBracket,
            TokenKind::RBracket => Found::CloseBracket,
            TokenKind::FloatArray => Found::RealArray,
            TokenKind::Name | TokenKind::Request(_) | TokenKind::EncodedName => Found::Request,
            TokenKind::EndOfStream | TokenKind::Eof => Found::EndOfInput,
            // A malformed token reports its own kind (see `fail`): what it maps to here is never seen.
            TokenKind::Comment | TokenKind::Structure | TokenKind::Error(_) => Found::Comment,
        }
    }

    /// A failure at the current token, of `kind`. A malformed token reports itself instead (its message and
    /// kind), and a `]` that closes nothing is a stray bracket whatever was expected there.
    fn fail(&self, spec: Option<&RequestSpec>, what: String, kind: ErrorKind) -> Failure {
        let span = self.span();
        match self.cur.kind {
            TokenKind::Error(e) => {
                let m = self.lex_message(e);
                let message = match spec {
                    Some(s) => format!("{m} in {}", s.name),
                    None => m,
                };
                Failure {
                    span,
                    message,
                    kind: self.lex_kind(e),
                }
            }
            TokenKind::RBracket => Failure {
                span,
                message: what,
                kind: ErrorKind::StrayBracket,
            },
            _ => Failure {
                span,
                message: what,
                kind,
            },
        }
    }

    /// What is wrong when argument `a` is not at the current token: it is missing (the request ends here), or
    /// the token has the wrong type.
    fn missing_or_type(&self, a: &ArgSpec) -> ErrorKind {
        if self.cur.kind.ends_request() {
            ErrorKind::ArgumentCount { argument: a.name }
        } else {
            ErrorKind::ArgumentType {
                argument: a.name,
                expected: a.ty,
                found: self.found(),
            }
        }
    }

    fn expected(&self, spec: &RequestSpec, a: &ArgSpec) -> Failure {
        let what = format!(
            "{} expects {} for {}, found {}",
            spec.name,
            a.ty.describe(),
            a.name,
            self.describe()
        );
        self.fail(Some(spec), what, self.missing_or_type(a))
    }

    /// Whether the next token can start an argument of type `ty` (for optional tails).
    fn starts(&mut self, ty: ArgType) -> bool {
        match self.peek() {
            TokenKind::Int(_) => matches!(
                ty,
                ArgType::Int
                    | ArgType::Float
                    | ArgType::GroupFloat
                    | ArgType::LooseFloats
                    | ArgType::Handle
            ),
            TokenKind::Float(_) => matches!(
                ty,
                ArgType::Float | ArgType::GroupFloat | ArgType::LooseFloats
            ),
            TokenKind::Str => matches!(ty, ArgType::Str | ArgType::Handle | ArgType::Basis),
            TokenKind::LBracket | TokenKind::FloatArray => {
                !matches!(ty, ArgType::Str | ArgType::Handle)
            }
            _ => false,
        }
    }

    fn take_string(&mut self) -> RString {
        RString::new(&self.lex.string)
    }

    #[inline(always)]
    fn parse_known(&mut self, spec: &'static RequestSpec) -> Result<Request, Failure> {
        self.args.clear();
        let args = spec.args;
        let mut i = 0;
        while i < args.len() {
            let a = &args[i];
            if a.optional && (i == 0 || !args[i - 1].optional) && !self.starts(a.ty) {
                break;
            }
            if is_numeric(a.ty) {
                let n = args[i..]
                    .iter()
                    .take_while(|x| is_numeric(x.ty) && x.optional == a.optional)
                    .count();
                self.numeric_run(spec, &args[i..i + n])?;
                i += n;
                continue;
            }
            self.next_is_array = matches!(
                args.get(i + 1).map(|x| x.ty),
                Some(ArgType::Ints | ArgType::Floats)
            );
            let arg = self.arg(spec, a)?;
            self.args.push(arg);
            i += 1;
        }
        let params = if spec.params {
            self.params(spec)?
        } else {
            self.end_of(spec)?
        };
        Request::from_vec(spec.id, &mut self.args, params).ok_or_else(|| Failure {
            span: Span::default(),
            message: format!("internal: {} arguments", spec.name),
            kind: ErrorKind::Syntax,
        })
    }

    /// One positional argument other than a group of floats.
    fn arg(&mut self, spec: &RequestSpec, a: &ArgSpec) -> Result<Arg, Failure> {
        if matches!(a.ty, ArgType::Floats | ArgType::LooseFloats) {
            if let Some(v) = self.binary_float_arg() {
                return Ok(Arg::Floats(v));
            }
        }
        let k = self.peek();
        let arg = match (a.ty, k) {
            (ArgType::Str, TokenKind::Str) => Arg::Str(self.take_string()),
            (ArgType::Handle, TokenKind::Str) => Arg::Handle(Handle::Str(self.take_string())),
            (ArgType::Handle, TokenKind::Int(v)) => Arg::Handle(Handle::Int(v)),
            (ArgType::Basis, TokenKind::Str) => Arg::Basis(BasisValue::Name(self.take_string())),
            (ArgType::Basis, TokenKind::LBracket | TokenKind::FloatArray) => {
                return Ok(Arg::Basis(BasisValue::Matrix(self.fixed(spec, a)?)))
            }
            (ArgType::Matrix, TokenKind::LBracket | TokenKind::FloatArray) => {
                return Ok(Arg::Matrix(self.fixed(spec, a)?))
            }
            (ArgType::Bound, TokenKind::LBracket | TokenKind::FloatArray) => {
                return Ok(Arg::Bound(self.fixed(spec, a)?))
            }
            (
                ArgType::Ints | ArgType::Floats | ArgType::Strs | ArgType::LooseFloats,
                TokenKind::LBracket | TokenKind::FloatArray,
            ) => {
                let start = self.span();
                let v = self.array(Some(spec))?;
                return match (a.ty, v) {
                    (ArgType::Ints, ArrayVal::Empty) => Ok(Arg::Ints(Vec::new())),
                    (ArgType::Strs, ArrayVal::Empty) => Ok(Arg::Strs(Vec::new())),
                    (ArgType::Ints, ArrayVal::Ints(v)) => Ok(Arg::Ints(v)),
                    (ArgType::Strs, ArrayVal::Strs(v)) => Ok(Arg::Strs(v)),
                    (
                        ArgType::Floats | ArgType::LooseFloats,
                        v @ (ArrayVal::Empty | ArrayVal::Ints(_) | ArrayVal::Floats(_)),
                    ) => Ok(Arg::Floats(v.into_floats().unwrap_or_default())),
                    (_, v) => Err(Failure {
                        span: self.span_from(start),
                        message: format!(
                            "{} expects {} for {}, found {}",
                            spec.name,
                            a.ty.describe(),
                            a.name,
                            v.describe()
                        ),
                        kind: ErrorKind::ArgumentType {
                            argument: a.name,
                            expected: a.ty,
                            found: v.found(),
                        },
                    }),
                };
            }
            (ArgType::Strs, TokenKind::Str) => {
                self.warnings.push(Failure {
                    span: self.span(),
                    message: format!(
                        "{} takes an array of strings for {}, found one string without brackets; read as an array \
                         of one, as RiCPP does",
                        spec.name, a.name
                    ),
                    kind: ErrorKind::MissingBrackets,
                });
                Arg::Strs(vec![self.take_string()])
            }
            (ArgType::Ints | ArgType::Floats, TokenKind::Int(_) | TokenKind::Float(_)) => {
                let first = self.span();
                self.loose_numbers();
                if self.next_is_array
                    && !matches!(self.peek(), TokenKind::LBracket | TokenKind::FloatArray)
                {
                    // Two loose arrays in a row (`ColorSamples 1 1 1 1 1 1`): where the first ends is anyone's
                    // guess.
                    let what = format!(
                        "{} expects {} for {}, found loose numbers",
                        spec.name,
                        a.ty.describe(),
                        a.name
                    );
                    return Err(Failure {
                        span: self.span_from(first),
                        message: what,
                        kind: ErrorKind::ArgumentType {
                            argument: a.name,
                            expected: a.ty,
                            found: Found::Numbers,
                        },
                    });
                }
                if a.ty == ArgType::Ints && self.nums.real {
                    return Err(Failure {
                        span: self.span_from(first),
                        message: format!(
                            "{} expects an array of integers for {}, found real numbers",
                            spec.name, a.name
                        ),
                        kind: ErrorKind::ArgumentType {
                            argument: a.name,
                            expected: a.ty,
                            found: Found::Real,
                        },
                    });
                }
                self.warnings.push(Failure {
                    span: self.span_from(first),
                    message: format!(
                        "{} takes {} for {}, found numbers without brackets; read as an array, as RiCPP does",
                        spec.name,
                        a.ty.describe(),
                        a.name
                    ),
                    kind: ErrorKind::MissingBrackets,
                });
                return Ok(if a.ty == ArgType::Ints {
                    Arg::Ints(self.nums.ints.clone())
                } else if self.nums.real {
                    Arg::Floats(self.nums.floats.clone())
                } else {
                    Arg::Floats(self.nums.ints.iter().map(|&i| i as f32).collect())
                });
            }
            (ArgType::LooseFloats, TokenKind::Int(_) | TokenKind::Float(_)) => {
                // Loose floats run to the first token that is not a number (§1.7 rule 2).
                self.floats.clear();
                loop {
                    match self.peek() {
                        TokenKind::Int(v) => self.floats.push(v as f32),
                        TokenKind::Float(v) => self.floats.push(v),
                        _ => break,
                    }
                    self.bump();
                }
                return Ok(Arg::Floats(self.floats.as_slice().to_vec()));
            }
            _ => return Err(self.expected(spec, a)),
        };
        self.bump();
        Ok(arg)
    }

    /// A run of numeric positional arguments. Loose, or for a group of §1.7 rules 1-2 all in one pair of
    /// brackets. RiCPP also reads brackets around other runs and around parts of a run (`Format [640 480 1]`,
    /// `Hyperboloid [1 2 3] [4 5 6] 45`): those are kept, with a warning.
    fn numeric_run(&mut self, spec: &RequestSpec, run: &[ArgSpec]) -> Result<(), Failure> {
        let n = run.len();
        let names = || run.iter().map(|a| a.name).collect::<Vec<_>>().join(" ");
        let count = || {
            if n == 1 {
                "1 number".to_string()
            } else {
                format!("{n} numbers")
            }
        };
        self.peek();
        let first = self.span();
        let mut open = false;
        let mut brackets = 0;
        let mut standard = true;
        let mut k = 0;
        while k < n {
            match self.peek() {
                TokenKind::LBracket if !open => {
                    standard &= k == 0 && brackets == 0;
                    brackets += 1;
                    open = true;
                    self.bump();
                    continue;
                }
                TokenKind::RBracket if open => {
                    standard = false;
                    open = false;
                    self.bump();
                    continue;
                }
                TokenKind::FloatArray if !open => {
                    // A binary float array is a whole bracketed group (§2.2 0310).
                    let m = self.lex.floats.len();
                    if m > n - k || run[k..k + m].iter().any(|a| a.ty == ArgType::Int) {
                        let what = format!(
                            "{} expects {} ({}), found a float array of {m}",
                            spec.name,
                            count(),
                            names()
                        );
                        let kind = match run[k..].iter().take(m).find(|a| a.ty == ArgType::Int) {
                            Some(a) => ErrorKind::ArgumentType {
                                argument: a.name,
                                expected: a.ty,
                                found: Found::RealArray,
                            },
                            None => ErrorKind::ArgumentCount {
                                argument: run[n - 1].name,
                            },
                        };
                        return Err(self.fail(Some(spec), what, kind));
                    }
                    standard &= k == 0 && brackets == 0 && m == n;
                    brackets += 1;
                    self.args
                        .extend(self.lex.floats.iter().map(|&f| Arg::Float(f)));
                    self.bump();
                    k += m;
                    continue;
                }
                TokenKind::Int(v) => self.args.push(match run[k].ty {
                    ArgType::Int => Arg::Int(v),
                    _ => Arg::Float(v as f32),
                }),
                TokenKind::Float(v) if run[k].ty != ArgType::Int => self.args.push(Arg::Float(v)),
                TokenKind::Float(_) => return Err(self.expected(spec, &run[k])),
                _ if n == 1 && !open => return Err(self.expected(spec, &run[k])),
                _ if brackets > 0 => {
                    // Point at the numbers read, from the first bracket.
                    let what = format!(
                        "{} expects {} ({}), found {k} in brackets",
                        spec.name,
                        count(),
                        names()
                    );
                    let kind = ErrorKind::ArgumentCount {
                        argument: run[k].name,
                    };
                    if let TokenKind::Error(_) = self.cur.kind {
                        return Err(self.fail(Some(spec), what, kind));
                    }
                    return Err(Failure {
                        span: self.span_from(first),
                        message: what,
                        kind,
                    });
                }
                _ => {
                    let what = format!(
                        "{} expects {} ({}), found {k} before {}",
                        spec.name,
                        count(),
                        names(),
                        self.describe()
                    );
                    return Err(self.fail(Some(spec), what, self.missing_or_type(&run[k])));
                }
            }
            self.bump();
            k += 1;
        }
        if open {
            match self.peek() {
                TokenKind::RBracket => self.bump(),
                TokenKind::Int(_) | TokenKind::Float(_) => {
                    return Err(Failure {
                        span: self.span_from(first),
                        message: format!(
                            "{} expects {} ({}), found more in brackets",
                            spec.name,
                            count(),
                            names()
                        ),
                        kind: ErrorKind::ArgumentCount {
                            argument: run[n - 1].name,
                        },
                    })
                }
                _ => {
                    let what = format!(
                        "{} expects {} ({}), found no closing ] before {}",
                        spec.name,
                        count(),
                        names(),
                        self.describe()
                    );
                    return Err(self.fail(Some(spec), what, ErrorKind::UnclosedArray));
                }
            }
        }
        let group = run.iter().all(|a| a.ty == ArgType::GroupFloat);
        if brackets > 0 && !(standard && group) {
            let what = if group {
                format!(
                    "brackets around part of the {} of {}: RISpec allows them only around all of them (§1.7 rule 1); \
                     read as RiCPP does",
                    count(),
                    spec.name
                )
            } else {
                format!(
                    "brackets around {} of {}: RISpec does not allow them here (§1.7); read as RiCPP does",
                    names(),
                    spec.name
                )
            };
            self.warnings.push(Failure {
                span: self.span_from(first),
                message: what,
                kind: ErrorKind::ExtraBrackets,
            });
        }
        Ok(())
    }

    /// Exactly `N` numbers in brackets (matrices, bounds).
    fn fixed<const N: usize>(
        &mut self,
        spec: &RequestSpec,
        a: &ArgSpec,
    ) -> Result<[f32; N], Failure> {
        let start = self.span();
        let v = self.array(Some(spec))?;
        let found = v.describe();
        let bad = |p: &Self, found: String, kind| Failure {
            span: p.span_from(start),
            message: format!(
                "{} expects {} for {}, found {found}",
                spec.name,
                a.ty.describe(),
                a.name
            ),
            kind,
        };
        let wrong_type = ErrorKind::ArgumentType {
            argument: a.name,
            expected: a.ty,
            found: v.found(),
        };
        let Some(v) = v.into_floats() else {
            return Err(bad(self, found.to_string(), wrong_type));
        };
        v.try_into().map_err(|v: Vec<f32>| {
            let kind = ErrorKind::ArgumentCount { argument: a.name };
            bad(self, format!("{} numbers", v.len()), kind)
        })
    }

    /// A bracketed array (§1.5): numbers or strings, not both; one real makes the whole array real.
    fn array(&mut self, spec: Option<&RequestSpec>) -> Result<ArrayVal, Failure> {
        let open = self.cur;
        self.bump();
        if open.kind == TokenKind::FloatArray {
            // A binary float array is a whole bracketed array (§2.2 0310).
            return Ok(ArrayVal::Floats(self.lex.floats.clone()));
        }
        self.nums.clear();
        self.strs.clear();
        loop {
            if !self.peeked && self.strs.is_empty() {
                // The hot loop: numbers straight from the window.
                let (pos, last) = self.lex.number_run(
                    &self.buf[..self.filled],
                    self.base,
                    self.pos,
                    self.eof,
                    &mut self.nums,
                );
                self.pos = pos;
                if let Some(end) = last {
                    self.last_end = self.base + end as u64;
                }
                if self.nums.closed {
                    self.last_end = self.base + pos as u64;
                    break;
                }
            }
            match self.peek() {
                TokenKind::RBracket => {
                    self.bump();
                    break;
                }
                TokenKind::Float(v) if self.strs.is_empty() => self.nums.push_float(v),
                TokenKind::Int(v) if self.strs.is_empty() => self.nums.push_int(v),
                TokenKind::Str if self.nums.is_empty() => {
                    let s = self.take_string();
                    self.strs.push(s);
                }
                TokenKind::Float(_) | TokenKind::Int(_) | TokenKind::Str => {
                    return Err(self.mixed(spec))
                }
                TokenKind::LBracket => {
                    let what = in_request(spec, "arrays do not nest".into());
                    return Err(self.fail(spec, what, ErrorKind::NestedArray));
                }
                k if k.ends_request() => {
                    let what = format!(
                        "array opened at {}:{} is not closed before {}",
                        open.line,
                        open.col,
                        self.describe()
                    );
                    return Err(self.fail(spec, in_request(spec, what), ErrorKind::UnclosedArray));
                }
                // A binary float array inside brackets (or a malformed token, which reports itself).
                _ => return Err(self.fail(spec, String::new(), ErrorKind::NestedArray)),
            }
            self.bump();
        }
        Ok(if !self.strs.is_empty() {
            ArrayVal::Strs(std::mem::take(&mut self.strs))
        } else if self.nums.real {
            ArrayVal::Floats(self.nums.floats.as_slice().to_vec())
        } else if !self.nums.ints.is_empty() {
            ArrayVal::Ints(self.nums.ints.as_slice().to_vec())
        } else {
            ArrayVal::Empty
        })
    }

    fn mixed(&self, spec: Option<&RequestSpec>) -> Failure {
        Failure {
            span: self.span(),
            message: in_request(spec, "array mixes strings and numbers".into()),
            kind: ErrorKind::MixedArray,
        }
    }

    /// A parameter list (§5.1): string tokens, each followed by a value, up to the next request name.
    fn params(&mut self, spec: &RequestSpec) -> Result<ParamList, Failure> {
        let mut list = Vec::new();
        loop {
            if !self.peeked
                && self.buf[..self.filled]
                    .get(self.pos)
                    .is_some_and(|&b| b >= 0x90)
            {
                if let Some(p) = self.binary_param() {
                    list.push(p);
                    continue;
                }
                if self.at_binary_request() {
                    break;
                }
            }
            match self.peek() {
                k if k.ends_request() => break,
                TokenKind::Str => {
                    self.bump();
                    let token = self.take_string();
                    let value = self.value(Some(spec), &token)?;
                    let decl = Declaration::parse_inline(token.as_bytes()).ok().flatten();
                    list.push(Param { token, decl, value });
                }
                _ => {
                    if list.is_empty()
                        && matches!(
                            self.cur.kind,
                            TokenKind::Int(_)
                                | TokenKind::Float(_)
                                | TokenKind::LBracket
                                | TokenKind::FloatArray
                        )
                    {
                        if let (Some(Arg::Handle(Handle::Str(h))), Some(handle)) = (
                            self.args.last(),
                            spec.args.iter().find(|a| a.ty == ArgType::Handle),
                        ) {
                            // `LightSource "ambientlight" "intensity" 0.5`: the handle is missing (§8 item 9);
                            // taking the parameter name as the handle would mis-assign everything after it.
                            let what = format!(
                                "{} read \"{}\" as its handle, then found {} where a parameter name belongs: is \
                                 the handle missing?",
                                spec.name,
                                h.to_string_lossy(),
                                self.describe()
                            );
                            let kind = ErrorKind::ArgumentCount {
                                argument: handle.name,
                            };
                            return Err(self.fail(Some(spec), what, kind));
                        }
                    }
                    let what = format!(
                        "{} expects a parameter name (a string) or the next request, found {}",
                        spec.name,
                        self.describe()
                    );
                    let kind = ErrorKind::ExpectedParameterName {
                        found: self.found(),
                    };
                    self.trailing = Some(self.fail(Some(spec), what, kind));
                    break;
                }
            }
        }
        Ok(ParamList(list))
    }

    /// The binary counterpart of [`Lexer::number_run`]: a parameter of binary tokens straight from the window
    /// (RIB-FACTS §2.2), a string reference (0317, 0320) or short string (0220-0237) and then a float array
    /// (0310-0313), both whole in the window, without the token round trips. Anything else (ASCII, other
    /// values, a token the window cuts, an undefined reference, a count over the limit) is left to the
    /// general path, which reads the same parameter or reports it.
    #[inline(always)]
    fn binary_param(&mut self) -> Option<Param> {
        let buf = &self.buf[..self.filled];
        let (name, at) = rib_binary::quick_string(buf, self.pos, &self.lex.defs)?;
        let (floats, end) = binary_floats(buf, at)?;
        let token = RString::new(name);
        let decl = Declaration::parse_inline(token.as_bytes()).ok().flatten();
        self.pos = end;
        self.last_end = self.base + end as u64;
        Some(Param {
            token,
            decl,
            value: Value::Floats(floats),
        })
    }

    /// A binary float array (0310-0313) whole in the window at the current position, consumed: what the token
    /// path makes of it as an argument of floats, without the token round trip.
    #[inline(always)]
    fn binary_float_arg(&mut self) -> Option<Vec<f32>> {
        if self.peeked {
            return None;
        }
        let (floats, end) = binary_floats(&self.buf[..self.filled], self.pos)?;
        self.pos = end;
        self.last_end = self.base + end as u64;
        Some(floats)
    }

    /// A parameter value: a scalar or a bracketed array (§1.7 rule 6).
    fn value(&mut self, spec: Option<&RequestSpec>, token: &RString) -> Result<Value, Failure> {
        let v = match self.peek() {
            TokenKind::Int(_) | TokenKind::Float(_) => return Ok(self.loose_value(spec, token)),
            TokenKind::Str => Value::Str(self.take_string()),
            TokenKind::LBracket | TokenKind::FloatArray => {
                return Ok(match self.array(spec)? {
                    ArrayVal::Empty => Value::Floats(Vec::new()),
                    ArrayVal::Ints(v) => Value::Ints(v),
                    ArrayVal::Floats(v) => Value::Floats(v),
                    ArrayVal::Strs(v) => Value::Strs(v),
                })
            }
            _ => {
                let owner = spec.map_or(String::new(), |s| format!(" of {}", s.name));
                let what = format!(
                    "parameter \"{}\"{owner} has no value before {}",
                    token.to_string_lossy(),
                    self.describe()
                );
                return Err(self.fail(spec, what, ErrorKind::ParameterWithoutValue));
            }
        };
        self.bump();
        Ok(v)
    }

    /// Numbers without brackets, up to the first token that is not one, into `nums`; how many.
    fn loose_numbers(&mut self) -> usize {
        self.nums.clear();
        let mut n = 0;
        loop {
            match self.peek() {
                TokenKind::Int(v) => self.nums.push_int(v),
                TokenKind::Float(v) => self.nums.push_float(v),
                _ => return n,
            }
            self.bump();
            n += 1;
        }
    }

    /// A number as a parameter value. More numbers after it are a loose array, which RISpec does not allow
    /// (§1.7 rule 6) and RiCPP reads as an array: kept, with a warning.
    fn loose_value(&mut self, spec: Option<&RequestSpec>, token: &RString) -> Value {
        let first = self.span();
        let n = self.loose_numbers();
        let nums = &self.nums;
        if n == 1 {
            return if nums.real {
                Value::Float(nums.floats[0])
            } else {
                Value::Int(nums.ints[0])
            };
        }
        let owner = spec.map_or(String::new(), |s| format!(" of {}", s.name));
        let message = format!(
            "parameter \"{}\"{owner} has {n} numbers without brackets: RISpec allows one value without brackets \
             (§1.7 rule 6); read as an array, as RiCPP does",
            token.to_string_lossy()
        );
        self.warnings.push(Failure {
            span: self.span_from(first),
            message,
            kind: ErrorKind::MissingBrackets,
        });
        if nums.real {
            Value::Floats(nums.floats.clone())
        } else {
            Value::Ints(nums.ints.clone())
        }
    }

    /// The end of a request without a parameter list: the next token must start a request.
    fn end_of(&mut self, spec: &RequestSpec) -> Result<ParamList, Failure> {
        if self.at_binary_request() {
            return Ok(ParamList::new());
        }
        match self.peek() {
            k if k.ends_request() => Ok(ParamList::new()),
            _ => {
                let takes = if spec.args.is_empty() {
                    "it takes no arguments".to_string()
                } else {
                    let names: Vec<_> = spec.args.iter().map(|a| a.name).collect();
                    format!("its arguments are {}", names.join(" "))
                };
                let what = format!(
                    "unexpected {} after {} ({takes})",
                    self.describe(),
                    spec.name
                );
                // The request is complete (§1.8: it ends at its last argument): keep it, and report and skip
                // what follows as its own error.
                let kind = ErrorKind::ExtraTokens {
                    found: self.found(),
                };
                self.trailing = Some(self.fail(Some(spec), what, kind));
                Ok(ParamList::new())
            }
        }
    }

    /// A request the table does not know: every value up to the next request name, kept as written. The
    /// parameter list is the longest tail of string/value pairs.
    fn parse_unknown(&mut self, name: RString) -> Result<Request, Failure> {
        let mut values = Vec::new();
        loop {
            match self.peek() {
                k if k.ends_request() => break,
                TokenKind::RBracket => {
                    let what = format!("unexpected ] in {}", name.to_string_lossy());
                    return Err(self.fail(None, what, ErrorKind::StrayBracket));
                }
                // One value at a time: numbers stay as written (no RiCPP loose-array reading here).
                TokenKind::Int(v) => {
                    self.bump();
                    values.push(Value::Int(v));
                }
                TokenKind::Float(v) => {
                    self.bump();
                    values.push(Value::Float(v));
                }
                _ => values.push(self.value(None, &name)?),
            }
        }
        let mut split = values.len();
        while split >= 2 && matches!(values[split - 2], Value::Str(_)) {
            split -= 2;
        }
        let mut params = Vec::new();
        let mut tail = values.split_off(split).into_iter();
        while let (Some(Value::Str(token)), Some(value)) = (tail.next(), tail.next()) {
            let decl = Declaration::parse_inline(token.as_bytes()).ok().flatten();
            params.push(Param { token, decl, value });
        }
        Ok(Request::Unknown(UnknownRequest {
            name,
            args: values,
            params: ParamList(params),
        }))
    }
}

/// The values of a binary float array (RIB-FACTS §2.2 0310-0313) at `buf[at]` and the index after it, when
/// the whole array is in `buf` and within the size limit (else the token path reads or reports it).
#[inline(always)]
fn binary_floats(buf: &[u8], at: usize) -> Option<(Vec<f32>, usize)> {
    let (payload, end) = rib_binary::quick_float_array(buf, at)?;
    let mut floats = Vec::with_capacity(payload.len() / 4);
    rib_binary::decode_floats_into(payload, &mut floats);
    Some((floats, end))
}

fn is_numeric(ty: ArgType) -> bool {
    matches!(ty, ArgType::Int | ArgType::Float | ArgType::GroupFloat)
}

fn in_request(spec: Option<&RequestSpec>, what: String) -> String {
    match spec {
        Some(s) => format!("{what} in {}", s.name),
        None => what,
    }
}
