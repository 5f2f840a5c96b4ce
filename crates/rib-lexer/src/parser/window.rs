//! The window of input and the current token: refilling the buffer, lexing, peeking and consuming tokens,
//! spans, and the binary request references and float arrays read straight from the window.

use super::state::{Parser, Tok};
use crate::lexer::{Step, TokenKind};
use rib_ast::{
    ArchiveRecord, ErrorKind, ParseError, RString, Request, RequestId, Severity, Span, Spanned,
};
use std::io::{self, Read};

impl<R: Read> Parser<R> {
    /// Drops `buf[..keep_from]` and reads more input behind what is left.
    #[cold]
    pub(super) fn fill(&mut self, keep_from: usize) {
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
    pub(super) fn lex_raw(&mut self) {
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
    pub(super) fn peek_raw(&mut self) -> TokenKind {
        if !self.peeked {
            self.lex_raw();
            self.peeked = true;
        }
        self.cur.kind
    }

    /// Peeks the next token inside a request: comments are set aside, to be emitted after the request.
    #[inline]
    pub(super) fn peek(&mut self) -> TokenKind {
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
    pub(super) fn bump(&mut self) {
        self.peeked = false;
        self.last_end = self.base + self.cur.end as u64;
    }

    /// The current token's span.
    pub(super) fn span(&self) -> Span {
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
    pub(super) fn span_from(&self, start: Span) -> Span {
        Span {
            len: self.last_end.saturating_sub(start.offset),
            ..start
        }
    }

    pub(super) fn text(&self) -> &[u8] {
        &self.buf[self.cur.start..self.cur.end]
    }

    pub(super) fn record(&self) -> Spanned<Request> {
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

    /// A binary request reference (0246) to a defined request of the table, straight from the window (RISpec
    /// 3.2 Appendix C.2): its span and request, consumed. Anything else is left to the token path.
    #[inline(always)]
    pub(super) fn binary_request(&mut self) -> Option<(Span, RequestId)> {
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
    pub(super) fn at_binary_request(&self) -> bool {
        !self.peeked
            && rib_binary::is_request_ref(&self.buf[..self.filled], self.pos, &self.lex.defs)
    }

    /// Skips tokens up to the next request name (comments are kept).
    pub(super) fn skip_to_name(&mut self) {
        loop {
            match self.peek() {
                k if k.ends_request() => return,
                _ => self.bump(),
            }
        }
    }

    pub(super) fn take_string(&mut self) -> RString {
        RString::new(&self.lex.string)
    }
}

/// The values of a binary float array (RISpec 3.2 Appendix C.2, 0310-0313) at `buf[at]` and the index after it, when
/// the whole array is in `buf` and within the size limit (else the token path reads or reports it).
#[inline(always)]
pub(super) fn binary_floats(buf: &[u8], at: usize) -> Option<(Vec<f32>, usize)> {
    let (payload, end) = rib_binary::quick_float_array(buf, at)?;
    let mut floats = Vec::with_capacity(payload.len() / 4);
    rib_binary::decode_floats_into(payload, &mut floats);
    Some((floats, end))
}
