//! What a diff says: changes, each a run of one side's requests.

use rib_ast::{Request, Spanned};

/// A request with its span, as the stream gives it.
pub type Req = Spanned<Request>;

/// What a change does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// Requests of the first stream that the second does not have.
    Delete,
    /// Requests of the second stream that the first does not have.
    Insert,
}

/// One change: requests of one side, whole nodes (a request, or a block with all of it).
pub struct Change<'a> {
    pub op: Op,
    /// The index in the first stream's requests of the first one deleted, or of the one an insertion goes
    /// before.
    pub at_a: usize,
    /// The same in the second stream: of the first one inserted, or of the one a deletion's place is before.
    pub at_b: usize,
    pub requests: &'a [Req],
    /// The blocks the change is in, outermost first: the opening request of each side.
    pub path: &'a [(Req, Req)],
}
