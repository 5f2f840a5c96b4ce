/// Where something was read: a byte range in the decoded stream (after gzip inflation), with the 1-based line
/// and byte column of its start for ASCII input (0 where the start is not on a line, as in binary input), and
/// the file it is in: 0 for the stream being read, another number for an archive that stream read (the input
/// layer's file table, `rib_input::archive`, gives its path and where it was read from).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    pub offset: u64,
    pub len: u64,
    pub line: u32,
    pub col: u32,
    pub file: u32,
}

impl Span {
    pub const fn new(offset: u64, len: u64) -> Self {
        Span {
            offset,
            len,
            line: 0,
            col: 0,
            file: 0,
        }
    }
    pub const fn end(&self) -> u64 {
        self.offset + self.len
    }
}

/// A value with the span it was read from.
#[derive(Clone, Debug, PartialEq)]
pub struct Spanned<T> {
    pub value: T,
    pub span: Span,
}
